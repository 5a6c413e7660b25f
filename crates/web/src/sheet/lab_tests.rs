//! The binding in a real browser: id -> Lab call -> what the page shows. The page's markup is
//! mounted and driven with DOM events as a student (or a script) would, and every check
//! compares the page with what the lab itself holds. The physics behind the numbers is proven
//! natively (crates/core/tests/lab.rs); here only the wiring is.

use idlab_core::lab::{Axis, Button, Cell, Joint, Mode, Switch};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

use crate::colour::color_hex;
use crate::format::{cell_text, fixed, speed_text};
use crate::sheet::panel::BAD;
use crate::shell::ids::{message_id, Control, Output};
use crate::shell::outputs::{
    ERROR_DECIMALS, JOINT_DECIMALS, MATRIX_DECIMALS, POSITION_DECIMALS, ROTATION_DECIMALS,
    TIME_DECIMALS, VECTOR_DECIMALS,
};
use crate::shell::page_check::every_id;
use crate::shell::test_page::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn every_id_has_an_element_of_its_kind_on_the_page() {
    let _m = mounted();
    for (id, kind) in every_id() {
        let el = document()
            .get_element_by_id(id)
            .unwrap_or_else(|| panic!("the page has no #{id}"));
        let tag = el.tag_name().to_ascii_lowercase();
        let input_type = el.get_attribute("type");
        assert!(
            kind.matches(&tag, input_type.as_deref()),
            "#{id} is <{tag} type={input_type:?}>, not {kind:?}"
        );
    }
}

#[wasm_bindgen_test]
fn dropping_the_mount_removes_every_listener() {
    let m = mounted();
    let page = m.page.clone();
    let wn = page.borrow().lab.cells().value(Cell::Wn(Joint::J1));
    drop(m);
    click(Button::IdToggle);
    type_into(Cell::Wn(Joint::J1), &cell_text(wn + 1.0));
    toggle(Switch::Vertical, true);
    click(Control::RunToggle);
    let page = page.borrow();
    assert_eq!(
        page.lab.mode(),
        Mode::Pid,
        "a removed click listener still ran"
    );
    assert_eq!(page.lab.cells().value(Cell::Wn(Joint::J1)), wn);
    assert!(!page.lab.switch(Switch::Vertical));
    assert!(!page.running);
}

#[wasm_bindgen_test]
fn bind_writes_the_labs_cells_and_switches_into_the_inputs() {
    let m = mounted();
    let page = m.page.borrow();
    for cell in Cell::ALL {
        let shown = input(cell).value();
        assert_eq!(shown, cell_text(page.lab.cells().value(cell)), "#{cell}");
        let back: f64 = shown.parse().unwrap_or(f64::NAN);
        assert_eq!(back, page.lab.cells().value(cell), "#{cell} reads back");
    }
    for switch in Switch::ALL {
        assert_eq!(
            input(switch).checked(),
            page.lab.switch(switch),
            "#{switch}"
        );
    }
    let pen = color_hex(page.lab.session().pen_color());
    assert_eq!(input(Control::PenColor).value(), pen);
    assert_eq!(text(Output::SpeedValue), speed_text(page.speed));
}

#[wasm_bindgen_test]
fn a_bad_cell_is_red_with_the_labs_reason_and_the_lab_keeps_its_value() {
    let m = mounted();
    let cell = Cell::Wn(Joint::J1);
    let before = m.page.borrow().lab.cells().value(cell);
    let reason = m
        .page
        .borrow()
        .lab
        .clone()
        .set_cell(cell, "abc")
        .expect_err("the lab refuses a non-number")
        .message;
    type_into(cell, "abc");
    assert!(has_class(cell, BAD));
    assert_eq!(
        element(cell).get_attribute("aria-invalid").as_deref(),
        Some("true")
    );
    assert_eq!(text_of(&message_id(cell)), reason);
    assert_eq!(m.page.borrow().lab.cells().value(cell), before);
    assert_eq!(
        input(cell).value(),
        "abc",
        "the typed text stays to be corrected"
    );

    type_into(cell, "7");
    assert!(!has_class(cell, BAD));
    assert_eq!(element(cell).get_attribute("aria-invalid"), None);
    assert_eq!(text_of(&message_id(cell)), "");
    assert_eq!(m.page.borrow().lab.cells().value(cell), 7.0);
}

#[wasm_bindgen_test]
fn id_toggle_turns_the_id_state_on_and_the_lab_to_inverse_dynamics() {
    let m = mounted();
    assert_eq!(m.page.borrow().lab.mode(), Mode::Pid);
    click(Button::IdToggle);
    assert_eq!(m.page.borrow().lab.mode(), Mode::InverseDynamics);
    assert_eq!(text(Output::IdState), "ON");
    assert!(has_class(Output::IdState, "on"));
    click(Button::IdToggle);
    assert_eq!(m.page.borrow().lab.mode(), Mode::Pid);
    assert_eq!(text(Output::IdState), "OFF");
    assert!(!has_class(Output::IdState, "on"));
}

#[wasm_bindgen_test]
fn dk_go_fills_the_pen_outputs_with_the_labs_dk() {
    let m = mounted();
    type_into(Cell::Dk(Joint::J1), "30");
    click(Button::DkGo);
    let page = m.page.borrow();
    let dk = page.lab.dk().expect("DK answered");
    for (k, axis) in [Axis::X, Axis::Y, Axis::Z].into_iter().enumerate() {
        assert_eq!(
            text(Output::DkPen(axis)),
            fixed(dk.pen[k], POSITION_DECIMALS)
        );
    }
    let r03: Vec<String> = dk
        .r03
        .iter()
        .flatten()
        .map(|v| fixed(*v, ROTATION_DECIMALS))
        .collect();
    assert_eq!(table_cells(Output::DkR03), r03);
    assert_eq!(page.lab.cells().value(Cell::Dk(Joint::J1)), 30.0);
}

#[wasm_bindgen_test]
fn ik_go_shows_the_labs_solution_or_its_reason() {
    let m = mounted();
    click(Button::IkGo);
    let q = m
        .page
        .borrow()
        .lab
        .ik()
        .expect("the default IK point is reachable");
    let shown = [q[0].to_degrees(), q[1].to_degrees(), q[2]];
    for (k, j) in [Joint::J1, Joint::J2, Joint::J3].into_iter().enumerate() {
        assert_eq!(text(Output::IkQ(j)), fixed(shown[k], JOINT_DECIMALS[k]));
    }
    assert_eq!(text(Output::IkMsg), "");

    type_into(Cell::Ik(Axis::X), "3");
    let reason = m
        .page
        .borrow()
        .lab
        .clone()
        .press(Button::IkGo)
        .expect_err("out of reach")
        .message;
    click(Button::IkGo);
    assert_eq!(text(Output::IkMsg), reason);
    assert_eq!(text(Output::IkQ(Joint::J1)), "");
}

#[wasm_bindgen_test]
fn the_step_button_runs_one_control_period_and_the_sheet_shows_the_labs_time() {
    let m = mounted();
    m.page.borrow_mut().running = true;
    click(Control::StepOnce);
    let (t, running) = {
        let page = m.page.borrow();
        (page.lab.session().t_s(), page.running)
    };
    assert!(!running, "Step pauses");
    assert!(t > 0.0);
    assert_eq!(text(Output::SimTime), fixed(t, TIME_DECIMALS));
    assert_eq!(text(Control::RunToggle), "Run");
    api("step", &[JsValue::from(0.5)]).expect("a step");
    let t = m.page.borrow().lab.session().t_s();
    assert_eq!(text(Output::SimTime), fixed(t, TIME_DECIMALS));
}

#[wasm_bindgen_test]
fn the_live_values_show_the_labs_readouts() {
    let m = mounted();
    click(Button::DkGo);
    api("step", &[JsValue::from(0.3)]).expect("a step");
    let r = m.page.borrow_mut().lab.readouts();
    for (k, j) in [Joint::J1, Joint::J2, Joint::J3].into_iter().enumerate() {
        let rows = [
            (Output::Q(j), r.q[k], JOINT_DECIMALS[k]),
            (Output::Error(j), r.error[k], ERROR_DECIMALS[k]),
            (Output::R(j), r.r[k], VECTOR_DECIMALS),
            (Output::Aq(j), r.aq[k], VECTOR_DECIMALS),
            (Output::U(j), r.u[k], VECTOR_DECIMALS),
        ];
        for (id, v, decimals) in rows {
            assert_eq!(text(id), fixed(v, decimals), "#{id}");
        }
    }
    for (k, a) in [Axis::X, Axis::Y, Axis::Z].into_iter().enumerate() {
        assert_eq!(text(Output::Pen(a)), fixed(r.pen[k], POSITION_DECIMALS));
    }
    for (id, m) in [
        (Output::MatM, r.m),
        (Output::MatC, r.c),
        (Output::MatB, r.b),
    ] {
        let want: Vec<String> = m
            .iter()
            .flatten()
            .map(|v| fixed(*v, MATRIX_DECIMALS))
            .collect();
        assert_eq!(table_cells(id), want, "#{id}");
    }
    let phi: Vec<String> = r.phi.iter().map(|v| fixed(*v, VECTOR_DECIMALS)).collect();
    assert_eq!(table_cells(Output::Phi), phi);
}

#[wasm_bindgen_test]
fn switches_reach_the_lab() {
    let m = mounted();
    for switch in Switch::ALL {
        let was = m.page.borrow().lab.switch(switch);
        toggle(switch, !was);
        assert_eq!(m.page.borrow().lab.switch(switch), !was, "#{switch}");
        assert_eq!(input(switch).checked(), !was);
        assert!(!has_class(switch, BAD));
    }
}

#[wasm_bindgen_test]
fn load_scenario_writes_its_cells_and_switches_into_the_page() {
    let m = mounted();
    type_into(Cell::Wn(Joint::J2), "-1");
    assert!(has_class(Cell::Wn(Joint::J2), BAD));
    assert!(!input(Switch::Vertical).checked());
    let scenario = r#"{"robot": "scara-vertical",
                       "controller": {"kind": "computed-torque", "wn": [6, 6, 6]}}"#;
    api("loadScenario", &[JsValue::from_str(scenario)]).expect("the scenario loads");
    assert_eq!(input(Cell::Wn(Joint::J1)).value(), "6");
    assert!(input(Switch::Vertical).checked());
    assert!(
        !has_class(Cell::Wn(Joint::J2), BAD),
        "the red mark is cleared"
    );
    assert_eq!(text_of(&message_id(Cell::Wn(Joint::J2))), "");
    let page = m.page.borrow();
    for cell in Cell::ALL {
        assert_eq!(
            input(cell).value(),
            cell_text(page.lab.cells().value(cell)),
            "#{cell}"
        );
    }
    assert_eq!(
        text(Output::IdState),
        "ON",
        "the scenario's controller is inverse dynamics"
    );
}

#[wasm_bindgen_test]
fn the_page_controls_drive_the_clock_and_the_charts() {
    let m = mounted();
    click(Control::RunToggle);
    assert!(m.page.borrow().running);
    assert_eq!(text(Control::RunToggle), "Pause");
    click(Control::ChartFreeze);
    assert!(m.page.borrow().charts_frozen);
    assert_eq!(text(Control::ChartFreeze), "Unfreeze");
    slide(Control::Speed, "0.3");
    // The slider is log10 of the speed (the browser snaps the value to its step).
    let slider: f64 = input(Control::Speed).value().parse().expect("a number");
    assert!(slider > 0.0);
    let speed = m.page.borrow().speed;
    assert!(
        (speed - 10f64.powf(slider)).abs() < 1e-9,
        "{speed}x at {slider}"
    );
    assert_eq!(text(Output::SpeedValue), speed_text(speed));
    slide(Control::PenColor, "#00ff00");
    assert_eq!(m.page.borrow().lab.session().pen_color(), [0, 255, 0]);
    run(&m.page, 0.5);
    assert!(m.page.borrow().lab.session().log().len() > 1);
    click(Control::ChartClear);
    assert_eq!(m.page.borrow().lab.session().log().len(), 0);
    click(Control::SimReset);
    assert_eq!(m.page.borrow().lab.session().t_s(), 0.0);
    assert_eq!(text(Output::SimTime), fixed(0.0, TIME_DECIMALS));
}

#[wasm_bindgen_test]
fn the_script_api_reaches_the_same_lab_and_page() {
    let m = mounted();
    api("press", &[JsValue::from_str(Button::IdToggle.id())]).expect("pressed");
    assert_eq!(text(Output::IdState), "ON");
    api("step", &[JsValue::from(0.2)]).expect("a step");
    let state = api("state", &[]).expect("the state");
    let t = js_sys::Reflect::get(&state, &"t_s".into())
        .ok()
        .and_then(|v| v.as_f64());
    assert_eq!(t, Some(m.page.borrow().lab.session().t_s()));
    let csv = api("exportLog", &[])
        .expect("the log")
        .as_string()
        .expect("text");
    let log_rows = m.page.borrow().lab.session().log().len();
    assert_eq!(csv.lines().count(), log_rows + 1, "a header and every row");
    let header = m.page.borrow().lab.session().log().header();
    assert_eq!(csv.lines().next(), Some(header.as_str()));

    let cell = Cell::Wn(Joint::J2);
    let err = api(
        "setCell",
        &[JsValue::from_str(cell.id()), JsValue::from_str("-1")],
    )
    .expect_err("refused");
    assert!(err.contains(cell.id()), "{err}");
    assert!(has_class(cell, BAD), "a script's refused cell is red too");
    assert_eq!(input(cell).value(), "-1");
    let err = api("press", &[JsValue::from_str("no-such-button")]).expect_err("unknown");
    assert!(err.contains("no-such-button"), "{err}");
    api("setRunning", &[JsValue::TRUE]).expect("set");
    assert!(m.page.borrow().running);
}

/// A student (or a script) at its worst: every kind of bad text in every cell, every button
/// and switch in a scrambled order, bad scenarios through `window.idlab`, for a while. The page
/// keeps answering, the lab keeps its last good values, the simulation keeps running (or says
/// why it stopped, and Reset brings it back), and the panic banner never shows.
#[wasm_bindgen_test]
fn the_page_survives_a_student_at_its_worst() {
    let m = mounted();
    let page = m.page.clone();
    let bad_texts = [
        "abc", "", "NaN", "inf", "-inf", "1e308", "-1e308", "0x10", "5,5", "€", "1e-320",
    ];
    let buttons = Button::ALL;
    let switches = Switch::ALL;
    // A small deterministic scramble (no RNG crate in the page).
    let mut state: u32 = 12345;
    let mut next = move |n: usize| {
        state = state.wrapping_mul(1_103_515_245).wrapping_add(12_345);
        (state >> 16) as usize % n
    };
    for round in 0..300 {
        match next(4) {
            0 => {
                let cell = Cell::ALL[next(Cell::ALL.len())];
                let before = page.borrow().lab.cells().clone();
                type_into(cell, bad_texts[next(bad_texts.len())]);
                let after = page.borrow().lab.cells().clone();
                // A refused edit changes nothing; an accepted one ("1e-320" is a number) is
                // the lab's own value.
                if has_class(cell, BAD) {
                    assert_eq!(after, before, "round {round}: #{cell} refused yet changed");
                }
            }
            1 => click(buttons[next(buttons.len())]),
            2 => toggle(switches[next(switches.len())], next(2) == 0),
            _ => run(&page, 0.05),
        }
    }
    for bad in [
        r#"{"dt_s": 1e-9, "control_period_s": 1e-9}"#,
        r#"{"controller": {"wn": [1e200, 5, 5]}}"#,
        r#"{"reference": {"target": [5, 0, 0]}}"#,
        r#"{"nonsense": 1}"#,
        "not json",
    ] {
        let t = page.borrow().lab.session().t_s();
        assert!(
            api("loadScenario", &[bad.into()]).is_err(),
            "{bad} was accepted"
        );
        assert_eq!(page.borrow().lab.session().t_s(), t, "{bad}: the run stays");
    }
    // The same as objects: the error names the field, and no line of a text nobody wrote.
    for (bad, field) in [
        (r#"{"duration_s": "3"}"#, "duration_s"),
        (r#"{"plant": {"g": "x"}}"#, "plant.g"),
        (r#"[null, "scara-horizontal"]"#, "JSON array"),
    ] {
        let object = js_sys::JSON::parse(bad).expect("test JSON");
        let e = api("loadScenario", &[object]).expect_err(bad);
        assert!(e.contains(field) && !e.contains(" line "), "{bad}: {e}");
    }
    // Still answering: Reset, a good scenario and a short run behave as on a fresh page.
    click(Control::SimReset);
    assert!(page.borrow().stopped.is_none(), "Reset clears a stop");
    api("loadScenario", &[r#"{"robot": "scara-horizontal"}"#.into()]).expect("a good scenario");
    let t = page.borrow().lab.session().t_s();
    run(&page, 0.2);
    assert!(
        page.borrow().lab.session().t_s() > t + 0.19,
        "the simulation runs"
    );
    let banner = element(Output::ErrorBanner);
    assert!(
        banner.has_attribute("hidden"),
        "the banner shows: {:?}",
        banner.text_content()
    );
}
