//! The "Control script" panel in a real browser, with the plain editor that stands in for
//! CodeMirror (the test runner serves no bundle; `cargo xtask editor` drives CodeMirror on the
//! served page): typing, Apply, ID, the status and the mark, `window.idlab`'s script calls,
//! and the text kept in localStorage.

use idlab_core::lab::{Button, Cell, Mode, Switch};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;
use web_sys::{HtmlSelectElement, HtmlTextAreaElement, KeyboardEvent, KeyboardEventInit};

use crate::script::editor;
use crate::script::examples::{self, EXAMPLES};
use crate::script::panel::{saved, BACKUP_KEY};
use crate::shell::ids::{Control, Output, Region};
use crate::shell::test_page::*;

wasm_bindgen_test_configure!(run_in_browser);

/// The plain editor's textarea.
fn area() -> HtmlTextAreaElement {
    editor::plain(&element(Region::ScriptEditor)).expect("the plain editor")
}

/// Types `text` into the editor (its value, then a bubbling `input` event, as typing does).
fn type_script(text: &str) {
    let a = area();
    a.set_value(text);
    let init = web_sys::EventInit::new();
    init.set_bubbles(true);
    let event = web_sys::Event::new_with_event_init_dict("input", &init).expect("an event");
    a.dispatch_event(&event).expect("dispatched");
}

fn key(el: &HtmlTextAreaElement, key: &str, ctrl: bool) -> bool {
    let init = KeyboardEventInit::new();
    init.set_key(key);
    init.set_ctrl_key(ctrl);
    init.set_bubbles(true);
    init.set_cancelable(true);
    let event = KeyboardEvent::new_with_keyboard_event_init_dict("keydown", &init).expect("a key");
    el.dispatch_event(&event).expect("dispatched")
}

/// `idlab.state().script.<field>` as text.
fn script_field(field: &str) -> String {
    let state = api("state", &[]).expect("state()");
    let script = js_sys::Reflect::get(&state, &"script".into()).expect("state().script");
    let v = js_sys::Reflect::get(&script, &field.into()).expect("a field");
    v.as_string()
        .or_else(|| v.as_f64().map(|n| n.to_string()))
        .unwrap_or_else(|| "null".to_string())
}

fn solution() -> &'static str {
    examples::find("computed_torque", false)
        .expect("shipped")
        .text
}

#[wasm_bindgen_test]
fn a_script_typed_and_applied_drives_the_arm_through_id() {
    let m = mounted();
    // The plant without the Coulomb friction its model lacks (a steady error of about 1 deg).
    toggle(Switch::Friction, false);
    type_script(solution());
    assert_eq!(saved().as_deref(), Some(solution()), "saved as typed");
    click(Control::ScriptApply);
    assert_eq!(script_field("status"), "off");
    assert!(text(Output::ScriptStatus).starts_with("Applied"));
    click(Button::IdToggle);
    assert_eq!(script_field("status"), "running");
    assert!(m.page.borrow().script.driving());
    run(&m.page, 10.0);
    let r = m.page.borrow_mut().lab.readouts();
    assert!(
        r.error[0].abs() < 0.1 && r.error[1].abs() < 0.1,
        "{:?}",
        r.error
    );
    click(Button::IdToggle);
    assert_eq!(script_field("status"), "off");
    assert_eq!(m.page.borrow().lab.mode(), Mode::Pid);
    click(Control::ScriptStop);
    click(Button::IdToggle);
    assert!(
        !m.page.borrow().script.driving(),
        "Stop: ID is the built-in"
    );
}

#[wasm_bindgen_test]
fn a_syntax_error_is_marked_at_its_line_and_the_run_goes_on() {
    let m = mounted();
    let broken = "fn control(s) {\n    let u = s.phi +;\n    u\n}\n";
    type_script(broken);
    // Ctrl-Enter in the editor applies.
    assert!(!key(&area(), "Enter", true), "Ctrl-Enter is taken");
    assert_eq!(script_field("status"), "error");
    assert_eq!(script_field("line"), "2");
    assert!(script_field("message").starts_with("script.rhai:2:"));
    assert!(text(Output::ScriptStatus).contains("script.rhai:2:"));
    assert!(has_class(Output::ScriptStatus, "error"));
    assert!(area().class_list().contains("bad"));
    // The error's line is selected in the text box.
    let (start, end) = (area().selection_start(), area().selection_end());
    assert_eq!(
        (start.ok().flatten(), end.ok().flatten()),
        (Some(16), Some(36))
    );
    let t0 = m.page.borrow().lab.session().t_s();
    run(&m.page, 0.5);
    assert!(m.page.borrow().lab.session().t_s() > t0 + 0.4);
    assert_eq!(area().value(), broken, "the text is kept");
}

#[wasm_bindgen_test]
fn a_run_error_falls_back_to_the_pids_and_is_marked() {
    let m = mounted();
    let nan = "fn control(s) {\n    if s.t > 0.1 {\n        return [0.0 / 0.0, 0.0, 0.0];\n    }\n    s.phi\n}\n";
    api("setScript", &[JsValue::from_str(nan)]).expect("setScript");
    assert_eq!(
        api("script", &[]).expect("script()").as_string().as_deref(),
        Some(nan)
    );
    click(Control::ScriptApply);
    click(Button::IdToggle);
    run(&m.page, 1.0);
    assert_eq!(script_field("status"), "error");
    assert_eq!(script_field("line"), "3");
    assert!(script_field("message").contains("NaN"));
    assert_eq!(m.page.borrow().lab.mode(), Mode::Pid);
    // The next frame's refresh shows it.
    crate::script::panel::show(&document(), &m.page.borrow());
    assert!(text(Output::ScriptStatus).contains("The joint PIDs hold the arm"));
    run(&m.page, 1.0);
    assert!(m.page.borrow().stopped.is_none());
    assert_eq!(area().value(), nan);
}

#[wasm_bindgen_test]
fn tab_indents_and_examples_load_keeping_the_old_text() {
    let _m = mounted();
    type_script("ab");
    let a = area();
    a.set_selection_range(1, 1).expect("caret");
    assert!(!key(&a, "Tab", false), "Tab is taken");
    assert_eq!(a.value(), "a    b");
    let select: HtmlSelectElement = element(Control::ScriptExamples)
        .dyn_into()
        .expect("a <select>");
    // The placeholder and every shipped script (the URL does not hide the solution here).
    assert_eq!(select.length() as usize, EXAMPLES.len() + 1);
    select.set_value("gravity");
    select
        .dispatch_event(&web_sys::Event::new("change").expect("an event"))
        .expect("dispatched");
    let gravity = examples::find("gravity", false).expect("shipped").text;
    assert_eq!(area().value(), gravity);
    assert_eq!(saved().as_deref(), Some(gravity));
    let backup = web_sys::window()
        .and_then(|w| w.local_storage().ok().flatten())
        .and_then(|s| s.get_item(BACKUP_KEY).ok().flatten());
    assert_eq!(backup.as_deref(), Some("a    b"));
    assert_eq!(select.value(), "", "the menu goes back to its placeholder");
}

#[wasm_bindgen_test]
fn the_saved_text_comes_back_on_the_next_mount() {
    let first = mounted();
    type_script("fn control(s) { s.phi }\n// kept\n");
    drop(first);
    let _second = mounted();
    assert_eq!(area().value(), "fn control(s) { s.phi }\n// kept\n");
}

/// Applies `text` through `idlab.setScript`, turns ID on and runs `seconds`: the wall time the
/// run took, ms (the page's own clock).
fn apply_and_run(
    page: &std::rc::Rc<std::cell::RefCell<crate::shell::page::Page>>,
    text: &str,
    seconds: f64,
) -> f64 {
    api("setScript", &[JsValue::from_str(text)]).expect("setScript");
    click(Control::ScriptApply);
    click(Button::IdToggle);
    let start = js_sys::Date::now();
    run(page, seconds);
    js_sys::Date::now() - start
}

#[wasm_bindgen_test]
fn the_memory_bomb_and_the_product_loop_are_stopped_in_the_browser_and_the_pids_take_over() {
    // The same budget as the command line's (the engine is shared): 10 000 zeros(10000) held
    // at once would exhaust the tab's memory, 20 000 products of 100 x 100 matrices hang it.
    // (script, its lines, the limit named, the control period in ms, the seconds run)
    for (text, lines, what, period_ms, seconds) in [
        (
            "fn control(s) {\n    let a = [];\n    for i in 0..10000 {\n        a.push(zeros(10000));\n    }\n    s.phi\n}\n",
            ["3", "4"],
            // Whichever comes first in the browser: the memory it holds or the frame's time.
            "memory limit per call|frame",
            "40",
            5.0,
        ),
        (
            "fn control(s) {\n    let m = identity(100);\n    for i in 0..20000 {\n        m = m * m;\n    }\n    s.phi\n}\n",
            ["3", "4"],
            "flops",
            "40",
            5.0,
        ),
        (
            // Within every count, but called every millisecond far slower than real time:
            // stopped by the budget of the advance (a frame's, and real time for the 1 s asked).
            "fn control(s) {\n    let x = 0;\n    for i in 0..60000 {\n        x += 1;\n    }\n    s.phi\n}\n",
            ["3", "4"],
            "frame",
            "1",
            1.0,
        ),
    ] {
        let m = mounted();
        type_into(Cell::ControlPeriod, period_ms);
        let took_ms = apply_and_run(&m.page, text, seconds);
        assert_eq!(script_field("status"), "error", "{text}");
        assert!(lines.contains(&script_field("line").as_str()), "{}", script_field("line"));
        let message = script_field("message");
        assert!(what.split('|').any(|w| message.contains(w)), "{message}");
        assert_eq!(m.page.borrow().lab.mode(), Mode::Pid, "the PIDs took over");
        // Responsive: the stop, its replay and the PIDs' rest of the 5 s within a few frames'
        // budgets.
        assert!(took_ms < 5000.0, "{took_ms} ms");
        // The page goes on: the next second runs under the PIDs.
        let start = js_sys::Date::now();
        run(&m.page, 1.0);
        assert!(js_sys::Date::now() - start < 2000.0);
        assert!(m.page.borrow().stopped.is_none());
    }
}
