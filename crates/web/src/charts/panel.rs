//! The live time charts: one per [`Chart`], drawn by the page's chart bundle (`web/js/charts.js`,
//! uPlot behind a small API, imported through [`crate::browser::bundle`]); the numbers come from
//! [`crate::charts::data`]. And the exports: the log as CSV, the charts as one PNG.
//!
//! The bridge is one call per chart and refresh: the chart's [`Columns`] (time, then each
//! series, end to end) are copied with one memcpy into a `Float64Array` kept for the chart's
//! life, and `setData(buffer, rows, gaps)` hands it over. Nothing is allocated per point, and
//! only the buffer's view per refresh.
//!
//! Without the bundle (the wasm-bindgen test runner serves none, or the load failed) the charts
//! say why in `#chart-status` and everything else runs: updates and the PNG do nothing or say
//! so; the CSV needs no chart.

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::lab::Lab;
use idlab_core::sim::Log;
use idlab_core::JointKind;
use js_sys::{Array, Float64Array, Function, Object, Reflect};
use wasm_bindgen::prelude::*;
use web_sys::Document;

use crate::browser::{bundle, dom, files};
use crate::charts::data::{ChartSpec, Columns, Shown, VISIBLE_SAMPLES};
use crate::shell::ids::{Chart, Output};

/// The chart bundle, as `cargo xtask js` names it.
pub const BUNDLE: &str = "charts.js";
/// The PNG's background (the charts' own).
pub const PNG_BACKGROUND: &str = "#15171b";

/// One chart on the page: its spec, its numbers, its buffer and the bundle's handle.
struct Live {
    spec: ChartSpec,
    columns: Columns,
    shown: Shown,
    buffer: Float64Array,
    handle: JsValue,
    set_data: Function,
}

impl Drop for Live {
    fn drop(&mut self) {
        if let Ok(destroy) = bundle::function(&self.handle, "destroy") {
            if let Err(e) = destroy.call0(&self.handle) {
                dom::warn("cannot destroy a chart", &e);
            }
        }
    }
}

/// Where the charts are.
enum State {
    /// The bundle is being imported.
    Loading,
    /// Every chart, in [`Chart::ALL`]'s order, and the bundle's PNG export.
    Ready {
        charts: Vec<Live>,
        export_png: Function,
    },
    /// Why there are none.
    Failed(String),
}

/// The page's charts. Shared (`Rc<RefCell<..>>`) by the runner, which updates them, and the
/// page's buttons (Clear, Export PNG); dropping it destroys every chart.
pub struct Charts {
    state: State,
}

/// The charts as the page shares them.
pub type SharedCharts = Rc<RefCell<Charts>>;

/// The joint kinds of the lab's controller model (the charts' units follow them).
pub fn kinds(lab: &Lab) -> Vec<JointKind> {
    lab.session()
        .model()
        .links()
        .iter()
        .map(|l| l.joint)
        .collect()
}

/// The spec as the bundle takes it: `{ title, unit, series: [{ label, color, dash }] }`.
fn spec_object(spec: &ChartSpec) -> Result<Object, JsValue> {
    let o = Object::new();
    Reflect::set(&o, &"title".into(), &spec.title.into())?;
    Reflect::set(&o, &"unit".into(), &spec.unit.as_str().into())?;
    let series = Array::new();
    for s in &spec.series {
        let e = Object::new();
        Reflect::set(&e, &"label".into(), &s.label.as_str().into())?;
        Reflect::set(&e, &"color".into(), &s.color().into())?;
        Reflect::set(&e, &"dash".into(), &s.dashed.into())?;
        series.push(&e);
    }
    Reflect::set(&o, &"series".into(), &series)?;
    Ok(o)
}

fn js_error(what: &str, e: &JsValue) -> String {
    let why = Reflect::get(e, &"message".into())
        .ok()
        .and_then(|m| m.as_string())
        .or_else(|| e.as_string())
        .unwrap_or_else(|| "unknown error".into());
    format!("{what}: {why}")
}

/// Imports the bundle and makes every chart in its container, for joints of `kinds`.
async fn load(document: &Document, kinds: &[JointKind]) -> Result<State, String> {
    let module = bundle::import(BUNDLE).await?;
    let create = bundle::function(&module, "createChart")?;
    let export_png = bundle::function(&module, "exportPng")?;
    let mut charts = Vec::with_capacity(Chart::ALL.len());
    for chart in Chart::ALL {
        let host = dom::element(document, chart)?;
        let spec = ChartSpec::new(chart, kinds);
        let options = spec_object(&spec).map_err(|e| js_error("a chart's options", &e))?;
        let handle = create
            .call2(&JsValue::NULL, &host, &options)
            .map_err(|e| js_error(&format!("cannot make #{}", chart.id()), &e))?;
        let set_data = bundle::function(&handle, "setData")?;
        let columns = Columns::with_capacity(spec.series.len());
        let buffer =
            Float64Array::new_with_length(((spec.series.len() + 1) * VISIBLE_SAMPLES) as u32);
        charts.push(Live {
            spec,
            columns,
            shown: Shown::default(),
            buffer,
            handle,
            set_data,
        });
    }
    Ok(State::Ready { charts, export_png })
}

impl Charts {
    /// Starts importing the chart bundle and returns the charts (loading until it arrives; then
    /// drawn from `lab` at the next update, or failed with the reason in `#chart-status`).
    pub fn start(document: &Document, lab: &Lab) -> SharedCharts {
        let shared = Rc::new(RefCell::new(Charts {
            state: State::Loading,
        }));
        let weak = Rc::downgrade(&shared);
        let (document, kinds) = (document.clone(), kinds(lab));
        wasm_bindgen_futures::spawn_local(async move {
            let state = load(&document, &kinds).await.unwrap_or_else(State::Failed);
            if let State::Failed(why) = &state {
                show_status(
                    &document,
                    Some(&format!("The charts are unavailable: {why}.")),
                );
            }
            if let Some(charts) = weak.upgrade() {
                charts.borrow_mut().state = state;
            }
        });
        shared
    }

    /// True once every chart is on the page.
    pub fn ready(&self) -> bool {
        matches!(self.state, State::Ready { .. })
    }

    /// Why there are no charts, if the bundle failed.
    pub fn failure(&self) -> Option<&str> {
        match &self.state {
            State::Failed(why) => Some(why),
            _ => None,
        }
    }

    /// Redraws every chart from the newest rows of the lab's log, and the ghost run's
    /// errors over them.
    pub fn update(&mut self, lab: &Lab, ghost: &crate::ghost::run::Ghost) {
        let State::Ready { charts, .. } = &mut self.state else {
            return;
        };
        let kinds = kinds(lab);
        let log = lab.session().log();
        let ghost = ghost.session().map(|s| s.log()).zip(ghost.t0_s());
        for live in charts.iter_mut() {
            live.update(log, ghost, &kinds);
        }
    }

    /// The charts stacked in one PNG (titles, legends, plots), as a data URL.
    pub fn png_data_url(&self) -> Result<String, String> {
        let State::Ready { charts, export_png } = &self.state else {
            return Err(self
                .failure()
                .map_or("the charts are still loading".into(), |w| {
                    format!("there are no charts ({w})")
                }));
        };
        let handles: Array = charts.iter().map(|c| c.handle.clone()).collect();
        export_png
            .call2(&JsValue::NULL, &handles, &PNG_BACKGROUND.into())
            .map_err(|e| js_error("cannot draw the PNG", &e))?
            .as_string()
            .ok_or_else(|| "the PNG export returned no URL".into())
    }
}

impl Live {
    fn update(&mut self, log: &Log, ghost: Option<(&Log, f64)>, kinds: &[JointKind]) {
        self.columns.fill(&self.spec, log, kinds);
        self.columns.fill_ghost(&self.spec, ghost, kinds);
        if !self.shown.changed(&self.columns) {
            return;
        }
        let values = self.columns.as_slice();
        if values.len() > self.buffer.length() as usize {
            self.buffer = Float64Array::new_with_length(values.len() as u32);
        }
        let view = self.buffer.subarray(0, values.len() as u32);
        view.copy_from(values);
        let args = Array::of3(
            &view,
            &(self.columns.rows() as f64).into(),
            &self.columns.has_gaps().into(),
        );
        if let Err(e) = self.set_data.apply(&self.handle, &args) {
            dom::warn("cannot update a chart", &e);
        }
    }
}

/// Shows or hides the charts' status line.
fn show_status(document: &Document, text: Option<&str>) {
    let Ok(el) = dom::element(document, Output::ChartStatus) else {
        return;
    };
    el.set_text_content(text);
    dom::set_attribute(&el, "hidden", text.is_none().then_some(""));
}

/// The log as a CSV download.
pub fn download_csv(document: &Document, log: &Log) -> Result<(), String> {
    files::download_text(document, &log.to_csv(), "text/csv", "idlab-run.csv")
}
