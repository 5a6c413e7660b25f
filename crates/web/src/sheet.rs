//! The sheet: SimTwo's cells, buttons and live values as HTML panels, bound to the lab.
//!
//! Every widget has a stable id (tests and instructors' scripts drive them). A cell edit goes
//! to [`idlab_core::lab::Lab::set_cell`]; a refused one turns the cell red with the reason
//! beside it and the last good value stays in force. Listeners are owned by [`Sheet`] and
//! removed when it is dropped.

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::lab::{Button, Cell, Readouts, Switch};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, Event, EventTarget, HtmlInputElement};

use crate::state::PageState;

/// Class of a refused cell.
pub const BAD: &str = "bad";

struct Listener {
    target: EventTarget,
    kind: &'static str,
    closure: Closure<dyn FnMut(Event)>,
}

impl Drop for Listener {
    fn drop(&mut self) {
        let _ = self
            .target
            .remove_event_listener_with_callback(self.kind, self.closure.as_ref().unchecked_ref());
    }
}

/// The bound sheet; dropping it removes every listener.
pub struct Sheet {
    _listeners: Vec<Listener>,
}

fn element(document: &Document, id: &str) -> Result<Element, String> {
    document
        .get_element_by_id(id)
        .ok_or_else(|| format!("the page has no element #{id}"))
}

fn input(document: &Document, id: &str) -> Result<HtmlInputElement, String> {
    element(document, id)?
        .dyn_into::<HtmlInputElement>()
        .map_err(|_| format!("#{id} is not an <input>"))
}

fn listen(
    listeners: &mut Vec<Listener>,
    target: &Element,
    kind: &'static str,
    handler: impl FnMut(Event) + 'static,
) -> Result<(), String> {
    let closure = Closure::<dyn FnMut(Event)>::new(handler);
    let target: EventTarget = target.clone().into();
    target
        .add_event_listener_with_callback(kind, closure.as_ref().unchecked_ref())
        .map_err(|_| format!("cannot listen to {kind}"))?;
    listeners.push(Listener {
        target,
        kind,
        closure,
    });
    Ok(())
}

/// The message element of a cell (`#<id>-msg`), made beside it on first use.
fn message_element(document: &Document, id: &str) -> Option<Element> {
    let msg_id = format!("{id}-msg");
    if let Some(el) = document.get_element_by_id(&msg_id) {
        return Some(el);
    }
    let cell = document.get_element_by_id(id)?;
    let el = document.create_element("span").ok()?;
    el.set_id(&msg_id);
    el.set_class_name("msg");
    el.set_attribute("role", "status").ok()?;
    cell.parent_node()?.append_child(&el).ok()?;
    Some(el)
}

/// Shows a cell as good (`None`) or refused with the reason.
pub fn mark(document: &Document, id: &str, error: Option<&str>) {
    let Some(cell) = document.get_element_by_id(id) else {
        return;
    };
    let list = cell.class_list();
    match error {
        Some(text) => {
            let _ = list.add_1(BAD);
            let _ = cell.set_attribute("aria-invalid", "true");
            if let Some(msg) = message_element(document, id) {
                msg.set_text_content(Some(text));
            }
        }
        None => {
            let _ = list.remove_1(BAD);
            let _ = cell.remove_attribute("aria-invalid");
            if let Some(msg) = document.get_element_by_id(&format!("{id}-msg")) {
                msg.set_text_content(None);
            }
        }
    }
}

fn set_text(document: &Document, id: &str, text: &str) {
    if let Some(el) = document.get_element_by_id(id) {
        el.set_text_content(Some(text));
    }
}

/// A number for a sheet cell: fixed decimals, no "-0.000".
pub fn num(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Fills a `<table>` with a grid of numbers, one slice per row.
fn fill_table(document: &Document, id: &str, rows: &[&[f64]], decimals: usize) {
    let Some(table) = document.get_element_by_id(id) else {
        return;
    };
    let mut html = String::new();
    for row in rows {
        html.push_str("<tr>");
        for v in row.iter() {
            html.push_str("<td>");
            html.push_str(&num(*v, decimals));
            html.push_str("</td>");
        }
        html.push_str("</tr>");
    }
    table.set_inner_html(&html);
}

/// Writes the live values into the sheet.
pub fn show(document: &Document, r: &Readouts) {
    let groups: [(&str, [f64; 3], [usize; 3]); 6] = [
        ("q", r.q, [2, 2, 4]),
        ("error", r.error, [3, 3, 5]),
        ("vec-r", r.r, [3, 3, 3]),
        ("vec-aq", r.aq, [3, 3, 3]),
        ("vec-u", r.u, [3, 3, 3]),
        ("pen", r.pen, [4, 4, 4]),
    ];
    for (prefix, values, decimals) in groups {
        for k in 0..3 {
            let id = if prefix == "pen" {
                format!("pen-{}", ["x", "y", "z"][k])
            } else {
                format!("{prefix}-{}", k + 1)
            };
            set_text(document, &id, &num(values[k], decimals[k]));
        }
    }
    for (id, m) in [("mat-M", &r.m), ("mat-C", &r.c), ("mat-B", &r.b)] {
        fill_table(document, id, &[&m[0], &m[1], &m[2]], 4);
    }
    fill_table(
        document,
        "vec-phi",
        &[&r.phi[0..1], &r.phi[1..2], &r.phi[2..3]],
        3,
    );
    set_text(document, "id-state", if r.id_on { "ON" } else { "OFF" });
    if let Some(el) = document.get_element_by_id("id-state") {
        let _ = el.class_list().toggle_with_force("on", r.id_on);
    }
    set_text(document, "sim-time", &num(r.t_s, 2));
}

fn show_kinematics(document: &Document, state: &PageState) {
    if let Some(dk) = state.lab.dk() {
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            set_text(document, &format!("dk-{axis}"), &num(dk.pen[k], 4));
        }
        let r = &dk.r03;
        fill_table(document, "dk-r03", &[&r[0], &r[1], &r[2]], 3);
    }
    match state.lab.ik() {
        Some(q) => {
            let shown = [q[0].to_degrees(), q[1].to_degrees(), q[2]];
            for k in 0..3 {
                set_text(
                    document,
                    &format!("ik-q{}", k + 1),
                    &num(shown[k], [2, 2, 4][k]),
                );
            }
        }
        None => {
            for k in 1..=3 {
                set_text(document, &format!("ik-q{k}"), "");
            }
        }
    }
}

fn show_status(document: &Document, state: &PageState) {
    let (running, stopped) = (state.running, state.stopped.clone());
    set_text(
        document,
        "run-toggle",
        if running { "Pause" } else { "Run" },
    );
    if let Some(el) = document.get_element_by_id("sim-status") {
        match stopped {
            Some(text) => {
                el.set_text_content(Some(&format!(
                    "Stopped: {text}. Press Reset to start again."
                )));
                let _ = el.remove_attribute("hidden");
            }
            None => {
                el.set_text_content(None);
                let _ = el.set_attribute("hidden", "");
            }
        }
    }
}

fn parse_color(hex: &str) -> Option<[u8; 3]> {
    let h = hex.strip_prefix('#')?;
    if h.len() != 6 {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    Some([byte(0)?, byte(2)?, byte(4)?])
}

/// Binds every widget of the sheet to `state`.
pub fn bind(document: &Document, state: &Rc<RefCell<PageState>>) -> Result<Sheet, String> {
    let mut listeners = Vec::new();
    for cell_id in Cell::ALL {
        let id = cell_id.id();
        let cell = input(document, id)?;
        let (st, doc, el) = (state.clone(), document.clone(), cell.clone());
        listen(&mut listeners, &cell, "change", move |_| {
            let result = st.borrow_mut().lab.set_cell(cell_id, &el.value());
            mark(&doc, id, result.as_ref().err().map(|e| e.message.as_str()));
        })?;
    }
    for pressed in Button::ALL {
        let button = element(document, pressed.id())?;
        let (st, doc) = (state.clone(), document.clone());
        listen(&mut listeners, &button, "click", move |_| {
            let mut s = st.borrow_mut();
            let result = s.lab.press(pressed);
            if pressed == Button::IkGo {
                set_text(
                    &doc,
                    "ik-msg",
                    result
                        .as_ref()
                        .err()
                        .map(|e| e.message.as_str())
                        .unwrap_or(""),
                );
            }
            show_kinematics(&doc, &s);
            s.shown_t_s = -1.0;
            refresh(&doc, &mut s);
        })?;
    }
    for switch in Switch::ALL {
        let check = input(document, switch.id())?;
        let (st, el, doc) = (state.clone(), check.clone(), document.clone());
        listen(&mut listeners, &check, "change", move |_| {
            let on = el.checked();
            let mut s = st.borrow_mut();
            if let Err(e) = s.lab.set_switch(switch, on) {
                // The switch stays as the lab has it; the reason shows beside it.
                el.set_checked(s.lab.switch(switch));
                mark(&doc, switch.id(), Some(&e.to_string()));
            }
            s.shown_t_s = -1.0;
            refresh(&doc, &mut s);
        })?;
    }
    {
        let color = input(document, "pen-color")?;
        let (st, el) = (state.clone(), color.clone());
        listen(&mut listeners, &color, "input", move |_| {
            if let Some(rgb) = parse_color(&el.value()) {
                st.borrow_mut().lab.set_pen_color(rgb);
            }
        })?;
    }
    {
        let speed = input(document, "speed")?;
        let (st, el, doc) = (state.clone(), speed.clone(), document.clone());
        listen(&mut listeners, &speed, "input", move |_| {
            // The slider is logarithmic: 10^value, value in [-1, 1].
            if let Ok(v) = el.value().parse::<f64>() {
                let mut s = st.borrow_mut();
                s.set_speed(10f64.powf(v));
                set_text(&doc, "speed-value", &format!("{:.1}x", s.speed));
            }
        })?;
    }
    let now = || {
        web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now())
    };
    for id in ["run-toggle", "step-once", "sim-reset"] {
        let button = element(document, id)?;
        let (st, doc) = (state.clone(), document.clone());
        listen(&mut listeners, &button, "click", move |_| {
            let mut s = st.borrow_mut();
            match id {
                "run-toggle" => {
                    if s.stopped.is_none() {
                        s.running = !s.running;
                    }
                }
                "step-once" => {
                    s.running = false;
                    let period = s.lab.session().config().control_period_s;
                    s.advance(period, now);
                }
                _ => s.reset(),
            }
            s.shown_t_s = -1.0;
            show_status(&doc, &s);
        })?;
    }
    for id in ["chart-freeze", "chart-clear", "export-csv", "export-png"] {
        let button = element(document, id)?;
        let (st, doc, el) = (state.clone(), document.clone(), button.clone());
        listen(&mut listeners, &button, "click", move |_| {
            let mut s = st.borrow_mut();
            match id {
                "chart-freeze" => {
                    s.charts_frozen = !s.charts_frozen;
                    el.set_text_content(Some(if s.charts_frozen {
                        "Unfreeze"
                    } else {
                        "Freeze"
                    }));
                }
                "chart-clear" => {
                    s.lab.session_mut().clear_log();
                    crate::charts::draw_all(&doc, s.lab.session().log());
                }
                "export-csv" => {
                    let _ = crate::charts::download_csv(&doc, s.lab.session().log());
                }
                _ => {
                    if let Some(url) = crate::charts::png_data_url(&doc) {
                        let _ = crate::charts::download(&doc, &url, "idlab-charts.png");
                    }
                }
            }
        })?;
    }
    show_kinematics(document, &state.borrow());
    Ok(Sheet {
        _listeners: listeners,
    })
}

/// Refreshes the sheet when a control period has passed (or something changed).
pub fn refresh(document: &Document, state: &mut PageState) {
    let t = state.lab.session().t_s();
    let period = state.lab.session().config().control_period_s;
    if state.shown_t_s >= 0.0 && t - state.shown_t_s < period * 0.999 {
        return;
    }
    state.shown_t_s = t;
    let readouts = state.lab.readouts();
    show(document, &readouts);
    show_status(document, state);
}
