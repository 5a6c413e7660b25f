//! A watched number or Vector on a chart: `#script-plot` offers the names the script watches
//! (numbers and Vectors), and the chosen one is drawn in `#script-chart` by the page's chart
//! bundle (uPlot, `web/js/charts.js`, as the other charts), one curve per element, over the
//! last [`crate::script::scripted::PLOT_SAMPLES`] calls.

use std::cell::RefCell;
use std::rc::Rc;

use idlab_script::WatchValue;
use js_sys::{Array, Float64Array, Object, Reflect};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlSelectElement};

use crate::browser::{bundle, dom};
use crate::shell::page::Page;

/// The page's chart bundle (the other charts' own, `web/js/charts.js`).
const CHARTS_BUNDLE: &str = "charts.js";
/// The menu of the watched names.
pub const PLOT_ID: &str = "script-plot";
/// The chart's host.
pub const CHART_ID: &str = "script-chart";
/// The host's property holding the chart's handle.
const HANDLE: &str = "idlabChart";
/// The menu's attribute holding the names it offers.
const NAMES_ATTR: &str = "data-names";
/// The host's attribute holding the plot version it shows.
const VERSION_ATTR: &str = "data-version";
/// The curves' colours, element by element.
const COLOURS: [&str; 6] = [
    "#f59a33", "#4cc27f", "#6cb6ff", "#ff8080", "#c792ea", "#e0e0e0",
];

/// The names a chart can plot: the watched numbers and Vectors, in the script's order.
fn plottable(page: &Page) -> Vec<(String, usize)> {
    page.script
        .watched()
        .iter()
        .filter_map(|w| match &w.value {
            WatchValue::Number(_) => Some((w.name.clone(), 1)),
            WatchValue::Vector(v) => Some((w.name.clone(), v.len())),
            WatchValue::Matrix { .. } => None,
        })
        .collect()
}

/// Keeps the menu's options to the watched names (the chosen one stays chosen).
fn show_menu(document: &Document, page: &Page) {
    let Some(select) = document
        .get_element_by_id(PLOT_ID)
        .and_then(|e| e.dyn_into::<HtmlSelectElement>().ok())
    else {
        return;
    };
    let names = plottable(page);
    let key = names
        .iter()
        .map(|(n, _)| n.as_str())
        .collect::<Vec<_>>()
        .join(",");
    if select.get_attribute(NAMES_ATTR).as_deref() == Some(key.as_str()) {
        return;
    }
    dom::set_attribute(&select, NAMES_ATTR, Some(&key));
    // The first option ("Plot a watched value...") stays.
    while select.length() > 1 {
        select.remove_with_index(1);
    }
    for (name, _) in &names {
        let Ok(option) = document.create_element("option") else {
            return;
        };
        dom::set_attribute(&option, "value", Some(name));
        option.set_text_content(Some(name));
        if select.append_child(&option).is_err() {
            return;
        }
    }
    select.set_value(page.script.plot().unwrap_or(""));
}

fn handle(host: &Element) -> Option<JsValue> {
    Reflect::get(host, &JsValue::from_str(HANDLE))
        .ok()
        .filter(|h| h.is_object())
}

/// Hands the plotted value's calls to the chart, when they changed.
fn show_chart(document: &Document, page: &Page) {
    let Some(host) = document.get_element_by_id(CHART_ID) else {
        return;
    };
    let Some(h) = handle(&host) else {
        return;
    };
    let version = page.script.plot_version().to_string();
    if host.get_attribute(VERSION_ATTR).as_deref() == Some(version.as_str()) {
        return;
    }
    dom::set_attribute(&host, VERSION_ATTR, Some(&version));
    let width = Reflect::get(&h, &"width".into())
        .ok()
        .and_then(|w| w.as_f64())
        .unwrap_or(1.0) as usize;
    let samples: Vec<&(f64, Vec<f64>)> = page
        .script
        .plot_history()
        .filter(|(_, v)| v.len() == width)
        .collect();
    let rows = samples.len();
    // Columns end to end: t, then each element.
    let mut values = Vec::with_capacity((width + 1) * rows);
    values.extend(samples.iter().map(|(t, _)| *t));
    let mut gaps = false;
    for k in 0..width {
        for (_, v) in &samples {
            gaps |= !v[k].is_finite();
            values.push(v[k]);
        }
    }
    let buffer = Float64Array::new_with_length(values.len() as u32);
    buffer.copy_from(&values);
    let args = Array::of3(&buffer, &(rows as f64).into(), &gaps.into());
    if let Ok(set_data) = bundle::function(&h, "setData") {
        if let Err(e) = set_data.apply(&h, &args) {
            dom::warn("cannot update the watched value's chart", &e);
        }
    }
}

/// The menu and the chart (every frame; each draws only when it has to).
pub fn show(document: &Document, page: &Page) {
    show_menu(document, page);
    show_chart(document, page);
}

/// `{ title, unit, series: [{ label, color, dash }] }` for `name` of `width` numbers.
fn spec(name: &str, width: usize) -> Result<Object, JsValue> {
    let o = Object::new();
    Reflect::set(&o, &"title".into(), &format!("watch(\"{name}\")").into())?;
    Reflect::set(&o, &"unit".into(), &"".into())?;
    let series = Array::new();
    for k in 0..width {
        let e = Object::new();
        let label = if width == 1 {
            name.to_string()
        } else {
            format!("{name}[{k}]")
        };
        Reflect::set(&e, &"label".into(), &label.into())?;
        Reflect::set(&e, &"color".into(), &COLOURS[k % COLOURS.len()].into())?;
        Reflect::set(&e, &"dash".into(), &false.into())?;
        series.push(&e);
    }
    Reflect::set(&o, &"series".into(), &series)?;
    Ok(o)
}

/// Replaces the chart in `host` by one of `name` (`width` curves), or removes it.
async fn remake(host: Element, plotted: Option<(String, usize)>) -> Result<(), String> {
    if let Some(old) = handle(&host) {
        if let Ok(destroy) = bundle::function(&old, "destroy") {
            let _ = destroy.call0(&old);
        }
        let _ = Reflect::set(&host, &JsValue::from_str(HANDLE), &JsValue::UNDEFINED);
    }
    host.set_text_content(None);
    dom::set_attribute(&host, VERSION_ATTR, None);
    let Some((name, width)) = plotted else {
        dom::set_attribute(&host, "hidden", Some(""));
        return Ok(());
    };
    dom::set_attribute(&host, "hidden", None);
    let module = bundle::import(CHARTS_BUNDLE).await?;
    let create = bundle::function(&module, "createChart")?;
    let options = spec(&name, width).map_err(|e| format!("the chart's options: {e:?}"))?;
    let h = create
        .call2(&JsValue::NULL, &host, &options)
        .map_err(|e| format!("cannot make #{CHART_ID}: {e:?}"))?;
    Reflect::set(&h, &"width".into(), &(width as f64).into())
        .map_err(|_| "cannot keep the chart's width".to_string())?;
    Reflect::set(&host, &JsValue::from_str(HANDLE), &h)
        .map_err(|_| "cannot keep the chart's handle".to_string())?;
    Ok(())
}

/// Binds the menu: a name chosen is plotted from the next call on.
pub fn bind(
    document: &Document,
    page: &Rc<RefCell<Page>>,
    listeners: &mut dom::Listeners,
) -> Result<(), String> {
    let (Some(select), Some(host)) = (
        document
            .get_element_by_id(PLOT_ID)
            .and_then(|e| e.dyn_into::<HtmlSelectElement>().ok()),
        document.get_element_by_id(CHART_ID),
    ) else {
        return Ok(());
    };
    let (page, el) = (page.clone(), select.clone());
    listeners.add(select.as_ref(), "change", move |_| {
        let name = el.value();
        let mut page = page.borrow_mut();
        let width = plottable(&page)
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, w)| w);
        let plotted = width.map(|w| (name.clone(), w));
        page.script
            .set_plot(plotted.as_ref().map(|(n, _)| n.as_str()));
        let host = host.clone();
        wasm_bindgen_futures::spawn_local(async move {
            if let Err(e) = remake(host, plotted).await {
                dom::warn("cannot plot the watched value", &e.into());
            }
        });
    })?;
    Ok(())
}
