//! A page through a link and back: the same setup, the same run; values a typed cell would
//! refuse are refused with the cell's message.

use super::*;
use crate::link::codec::{decode, encode, KEY};
use idlab_core::lab::{Axis, Joint};

fn clock() -> f64 {
    0.0
}

/// A page a student has worked on: vertical, cells typed (wn read by ID, then retyped without
/// Change Ref), switches, a script applied and another in the editor, the camera moved.
fn worked_on() -> (Page, String) {
    let mut page = Page::new();
    let lab = &mut page.lab;
    lab.stand_at_rot_up(90.0).unwrap();
    lab.set_switch(Switch::Vertical, true).unwrap();
    lab.set_switch(Switch::Friction, false).unwrap();
    lab.set_switch(Switch::PidCriticallyDamped, true).unwrap();
    lab.set_cell(Cell::Wn(Joint::J1), "7").unwrap();
    lab.set_cell(Cell::SetPoint(Axis::X), "0.5").unwrap();
    lab.set_cell(Cell::ControlPeriod, "20").unwrap();
    lab.set_cell(Cell::Payload, "0.3").unwrap();
    lab.set_cell(Cell::Volt(Joint::J2), "-12.5").unwrap();
    lab.set_cell(Cell::Dk(Joint::J1), "33.25").unwrap();
    lab.press(Button::IdToggle).unwrap();
    lab.set_cell(Cell::Wn(Joint::J2), "9").unwrap();
    lab.set_cell(Cell::SetPoint(Axis::Y), "0.3").unwrap();
    page.sheet_changed();
    page.apply_script("fn control(s) {\n    s.M * (s.qdd_d + diag(s.wn) * diag(s.wn) * (s.q_d - s.q) + 2.0 * diag(s.wn) * (s.qd_d - s.qd)) + s.C * s.qd + s.B * s.qd + s.phi\n}\n")
        .unwrap();
    page.set_speed(0.5);
    page.dh_frames = true;
    page.running = false;
    page.lab.set_pen_color([10, 200, 30]);
    page.camera.orbit(40.0, -25.0);
    page.camera.zoom(0.7);
    page.guide.set_step(2).unwrap();
    let ghost = crate::ghost::run::GhostController::Script {
        name: String::from("mine.rhai"),
        text: String::from("fn control(s) { s.phi }\n"),
    };
    page.ghost.choose(Some(ghost), &page.lab);
    (
        page,
        "// being edited\nfn control(s) { s.phi }\n".to_string(),
    )
}

/// Through the text of a link, as the page does it.
fn through_link(state: &LinkState) -> LinkState {
    let link = encode(state).unwrap();
    decode(link.strip_prefix(KEY).unwrap()).unwrap().state
}

#[test]
fn a_page_reopens_with_the_same_setup_and_runs_the_same() {
    let (page, editor) = worked_on();
    let state = capture(&page, Some(&editor));
    assert!(state.id.on);
    assert_eq!(state.id.wn, Some([7.0, 5.0, 5.0]));
    assert_eq!(state.cells["wn-2"], 9.0);
    assert_eq!(state.rot_up_deg, 90.0);
    assert_eq!(state.guide_step, Some(3));
    let compare = state.compare_with.as_ref().expect("the ghost's controller");
    assert_eq!(compare.controller, "file");
    assert_eq!(compare.name.as_deref(), Some("mine.rhai"));

    let mut opened = Page::new();
    let restored = restore(&mut opened, &through_link(&state), false);
    assert_eq!(restored.refused, vec![], "nothing refused");
    assert!(restored.ignored.is_empty());
    assert_eq!(restored.editor_text.as_deref(), Some(editor.as_str()));
    assert_eq!(capture(&opened, Some(&editor)), state);
    assert_eq!(opened.camera_request, Some(page.camera));
    assert!(
        opened.script.driving(),
        "the applied script drives with ID on"
    );
    assert_eq!(opened.lab.active().wn, [7.0, 5.0, 5.0]);
    assert_eq!(opened.lab.cells().wn, [7.0, 9.0, 5.0]);
    assert!((opened.lab.rot_up_rad() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);

    // A second page from the same link runs exactly as the first.
    let mut again = Page::new();
    restore(
        &mut again,
        &through_link(&capture(&opened, Some(&editor))),
        false,
    );
    opened.advance(1.5, clock);
    again.advance(1.5, clock);
    assert!(opened.stopped.is_none(), "{:?}", opened.stopped);
    assert_eq!(opened.lab.session().q(), again.lab.session().q());
    assert_eq!(
        opened.lab.session().log().len(),
        again.lab.session().log().len()
    );
    // And it moved: the script drove the arm towards the set point.
    assert!(opened.lab.session().q()[0].abs() > 1e-3);
}

#[test]
fn a_default_page_reopens_as_a_default_page() {
    let page = Page::new();
    let state = capture(&page, None);
    let mut opened = Page::new();
    let restored = restore(&mut opened, &state, false);
    assert_eq!(restored, Restored::default());
    assert_eq!(capture(&opened, None), state);
    assert_eq!(opened.lab.cells(), page.lab.cells());
    assert!(!opened.lab.id_on());
}

#[test]
fn values_a_typed_cell_refuses_are_refused_with_its_message() {
    let mut state = capture(&Page::new(), None);
    state.cells.insert("wn-1".into(), 500.0);
    state.cells.insert("volt-3".into(), -500.0);
    state.cells.insert("setpoint-x".into(), 3.0);
    state.cells.insert("wn-9".into(), 1.0);
    state.switches.insert("turbo".into(), true);
    state.page.speed = 100.0;
    state.page.pen_color = Some("red".into());
    state.rot_up_deg = 120.0;
    state.camera = Some(CameraState {
        yaw_rad: 0.0,
        pitch_rad: 0.2,
        distance_m: 500.0,
        target: [0.0; 3],
    });
    let mut typed = Lab::new();
    let wn_message = typed
        .set_cell(Cell::Wn(Joint::J1), "500")
        .unwrap_err()
        .message;

    let mut page = Page::new();
    let restored = restore(&mut page, &through_link(&state), false);
    let by_id = refused_by_id(&restored);
    assert_eq!(
        by_id.get("wn-1"),
        Some(&wn_message.as_str()),
        "{restored:?}"
    );
    assert!(by_id["volt-3"].contains("within +-100 V"), "{by_id:?}");
    assert!(
        by_id["setpoint-x"].contains("set point (3, 0.4, 0) m"),
        "{by_id:?}"
    );
    assert!(by_id["rotup"].contains("[0, 90] deg"), "{by_id:?}");
    assert!(by_id["speed"].contains("got 100"), "{by_id:?}");
    assert!(by_id["pen-color"].contains("\"red\""), "{by_id:?}");
    assert!(by_id["camera"].contains("distance_m"), "{by_id:?}");
    assert_eq!(restored.ignored, vec!["switches.turbo", "cells.wn-9"]);
    // Nothing refused was applied: the defaults stay.
    let defaults = Lab::new();
    assert_eq!(page.lab.cells().wn, defaults.cells().wn);
    assert_eq!(page.lab.cells().volt, defaults.cells().volt);
    assert_eq!(page.lab.cells().setpoint, defaults.cells().setpoint);
    assert_eq!(page.lab.rot_up_rad(), 0.0);
    assert_eq!(page.speed, 1.0);
    assert_eq!(page.camera, Camera::home(0.0));
}

#[test]
fn a_link_with_a_broken_script_opens_with_the_built_in_and_says_where() {
    let mut state = capture(&Page::new(), Some("fn control(s) {\n  s.phi +\n}\n"));
    state.script.applied = Some("fn control(s) {\n  s.phi +\n}\n".into());
    state.id.on = true;
    let mut page = Page::new();
    let restored = restore(&mut page, &state, false);
    let by_id = refused_by_id(&restored);
    assert!(by_id["script"].starts_with("script.rhai:"), "{by_id:?}");
    assert!(!page.script.applied());
    assert!(page.lab.id_on(), "ID runs the built-in computed torque");
    assert_eq!(
        restored.editor_text.as_deref(),
        state.script.text.as_deref()
    );
}

#[test]
fn a_hinge_between_its_ends_reopens_at_rest_there() {
    let mut page = Page::new();
    page.lab.stand_at_rot_up(30.0).unwrap();
    let state = capture(&page, None);
    assert_eq!(state.rot_up_deg, 30.0);
    let mut opened = Page::new();
    assert!(restore(&mut opened, &state, false).refused.is_empty());
    assert!((opened.lab.rot_up_rad() - 30f64.to_radians()).abs() < 1e-12);
    assert_eq!(capture(&opened, None), state);
    // Without a camera in the link, the view's home for that orientation.
    let mut vertical = capture(&Page::new(), None);
    vertical.rot_up_deg = 90.0;
    vertical.camera = None;
    let mut opened = Page::new();
    restore(&mut opened, &vertical, false);
    assert_eq!(opened.camera, Camera::home(std::f32::consts::FRAC_PI_2));
}

#[test]
fn a_links_guide_step_and_ghost_are_checked_as_the_page_checks_them() {
    let mut state = LinkState {
        guide_step: Some(0),
        compare_with: Some(crate::link::codec::CompareState {
            controller: String::from("example:no-such-script"),
            ..Default::default()
        }),
        ..Default::default()
    };
    let mut page = Page::new();
    let restored = restore(&mut page, &state, false);
    let refused = refused_by_id(&restored);
    assert!(refused["guide"].contains("from 1"), "{refused:?}");
    assert!(
        refused["compare-with"].contains("no-such-script"),
        "{refused:?}"
    );
    assert_eq!(page.guide.step(), 0, "the step stays");
    assert!(
        page.ghost.controller().is_none(),
        "no ghost from a refused value"
    );

    state.guide_step = Some(99);
    state.compare_with = Some(crate::link::codec::CompareState {
        controller: String::from("file"),
        ..Default::default()
    });
    let restored = restore(&mut page, &state, false);
    let refused = refused_by_id(&restored);
    assert!(refused.contains_key("guide"), "{refused:?}");
    assert!(
        refused["compare-with"].contains("no script text"),
        "{refused:?}"
    );

    state.guide_step = Some(2);
    state.compare_with = Some(crate::link::codec::CompareState {
        controller: String::from("pid"),
        ..Default::default()
    });
    assert!(restore(&mut page, &state, false).refused.is_empty());
    assert_eq!(page.guide.step(), 1);
    assert_eq!(
        page.ghost.controller(),
        Some(&crate::ghost::run::GhostController::Pid)
    );
    assert_eq!(capture(&page, None).compare_with.unwrap().controller, "pid");
}
