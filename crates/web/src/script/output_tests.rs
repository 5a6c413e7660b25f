//! The script's own output in a real browser: the console (`#script-console`) under a print
//! in every 1 ms period for 60 simulated s, the watched aq in the sheet's `#vec-aq-*` and in
//! "Your values", a typo'd field's "did you mean", and `7/10`'s warning at its line.
#![allow(clippy::unwrap_used)]

use idlab_core::lab::{Button, Lab};
use idlab_core::presets::{Orientation, PlantOptions};
use idlab_core::SessionConfig;
use wasm_bindgen_test::*;
use web_sys::HtmlTextAreaElement;

use crate::browser::dom;
use crate::script::editor;
use crate::script::panel::{self, CONSOLE_ID, VALUES_ID, YOURS_CLASS};
use crate::shell::ids::{Control, Output, Region, JOINTS};
use crate::shell::test_page::*;

wasm_bindgen_test_configure!(run_in_browser);

fn area() -> HtmlTextAreaElement {
    editor::plain(&element(Region::ScriptEditor)).expect("the plain editor")
}

/// Types `text` into the editor and applies it.
fn apply(text: &str) {
    let a = area();
    a.set_value(text);
    click(Control::ScriptApply);
}

fn console_text() -> String {
    text_of(CONSOLE_ID)
}

#[wasm_bindgen_test]
async fn a_print_every_millisecond_for_a_minute_keeps_the_page_at_real_time() {
    let m = mounted();
    let config = SessionConfig {
        control_period_s: 0.001,
        ..SessionConfig::default()
    };
    m.page.borrow_mut().lab =
        Lab::configured(Orientation::Vertical, PlantOptions::default(), config).unwrap();
    apply("fn control(s) {\n    print(`q1 = ${s.q[0]}`);\n    s.phi\n}\n");
    click(Button::IdToggle);
    assert!(m.page.borrow().script.driving());
    let doc = document();
    // 60 simulated s as 3750 frames of 16 ms, each frame's work timed as the page does it.
    let start = dom::now_ms();
    let mut slowest_ms: f64 = 0.0;
    for _ in 0..3750 {
        let frame = dom::now_ms();
        m.page.borrow_mut().advance(0.016, || 0.0);
        panel::show(&doc, &m.page.borrow());
        slowest_ms = slowest_ms.max(dom::now_ms() - frame);
    }
    let wall_ms = dom::now_ms() - start;
    let t = m.page.borrow().lab.session().t_s();
    assert!((t - 60.0).abs() < 1e-6, "t = {t}");
    assert!(
        wall_ms < 60_000.0,
        "60 simulated s took {wall_ms} ms: slower than real time"
    );
    // A click waits at most one frame's work.
    assert!(slowest_ms < 100.0, "the slowest frame took {slowest_ms} ms");
    let clicked = dom::now_ms();
    click(Control::RunToggle);
    assert!(dom::now_ms() - clicked < 100.0);
    // The console shows the last lines, stamped with their time (drawn at most every 100 ms:
    // wait for the next draw).
    sleep_ms(150).await;
    panel::show(&doc, &m.page.borrow());
    let shown = console_text();
    let last = shown.lines().last().unwrap_or_default().to_string();
    assert!(last.starts_with("t = 59.999 s  q1 = "), "{last}");
    assert_eq!(shown.lines().count(), crate::script::console::KEPT_LINES);
}

#[wasm_bindgen_test]
async fn watch_aq_puts_the_scripts_aq_in_the_sheet_marked_as_yours() {
    let m = mounted();
    apply(
        "fn control(s) {\n\
         let K0 = diag(s.wn) * diag(s.wn);\n\
         let K1 = 2.0 * diag(s.wn);\n\
         let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);\n\
         watch(\"aq\", aq);\n\
         s.M * aq + s.C * s.qd + s.B * s.qd + s.phi\n\
         }\n",
    );
    click(Button::IdToggle);
    run(&m.page, 0.5);
    sleep_ms(150).await;
    let doc = document();
    panel::show(&doc, &m.page.borrow());
    let page = m.page.borrow();
    // The call's state: the log's last row (t, q, q_d, qd at the sample).
    let row = page.lab.session().log().rows().last().unwrap().to_vec();
    let wn = page.lab.active().wn;
    let aq = page.script.watched_vector("aq", 3).expect("aq watched");
    for (k, j) in JOINTS.into_iter().enumerate() {
        let want = wn[k] * wn[k] * (row[4 + k] - row[1 + k]) - 2.0 * wn[k] * row[7 + k];
        assert!(
            (aq[k] - want).abs() <= 1e-12 * want.abs().max(1.0),
            "aq[{k}]"
        );
        assert_eq!(text(Output::Aq(j)), crate::format::fixed(aq[k], 3));
        assert!(has_class(Output::Aq(j), YOURS_CLASS));
        assert!(!has_class(Output::R(j), YOURS_CLASS), "r is not watched");
    }
    let values = document()
        .get_element_by_id(VALUES_ID)
        .unwrap()
        .query_selector("td[data-watch=aq]")
        .unwrap()
        .expect("a row for aq");
    assert!(values.text_content().unwrap().starts_with('['));
}

#[wasm_bindgen_test]
fn a_typod_field_gets_did_you_mean() {
    let _m = mounted();
    apply("fn control(s) {\n    s.M * s.qdd + s.phi\n}\n");
    let status = text(Output::ScriptStatus);
    assert!(
        status.starts_with("script.rhai:2:13: s has no field qdd: did you mean `s.qd`?"),
        "{status}"
    );
}

#[wasm_bindgen_test]
async fn an_integer_division_is_warned_at_its_line() {
    let m = mounted();
    apply("fn control(s) {\n    let zeta = 7/10;\n    s.phi\n}\n");
    sleep_ms(150).await;
    panel::show(&document(), &m.page.borrow());
    assert!(
        console_text()
            .contains("script.rhai:2:16: warning: 7/10 is 0 in integer arithmetic; write 7.0/10.0"),
        "{}",
        console_text()
    );
}

#[wasm_bindgen_test]
fn the_labs_control_procedure_gives_the_built_in_run_in_the_page() {
    use idlab_core::lab::Switch;
    // The page's lab driven through its panel: the script applied, ID clicked.
    let m = mounted();
    toggle(Switch::Friction, false);
    apply(
        crate::script::examples::find("simtwo_control", false)
            .unwrap()
            .text,
    );
    click(Button::IdToggle);
    assert!(m.page.borrow().script.driving());
    // The same lab under the built-in computed torque, beside it.
    let mut built_in = crate::shell::page::Page::new();
    built_in.lab.set_switch(Switch::Friction, false).unwrap();
    built_in.lab.press(Button::IdToggle).unwrap();
    built_in.sheet_changed();
    for _ in 0..50 {
        run(&m.page, 0.1);
        built_in.advance(0.1, || 0.0);
    }
    let scripted = m.page.borrow_mut().lab.readouts();
    let built_in = built_in.lab.readouts();
    assert!((scripted.t_s - built_in.t_s).abs() < 1e-9);
    for k in 0..3 {
        assert!(
            (scripted.q[k] - built_in.q[k]).abs() < 1e-9,
            "q[{k}]: script {} built-in {}",
            scripted.q[k],
            built_in.q[k]
        );
    }
}
