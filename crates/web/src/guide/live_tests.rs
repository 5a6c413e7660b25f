//! The live guide on the page's own lab (no browser): the shipped solution, run through the
//! four steps as a student does, turns every check green; the starting point leaves step 2
//! red with its value; progress survives a save and restore.

use super::*;
use crate::script::examples;
use crate::shell::page::Page;
use idlab_core::lab::{Axis, Button, Cell, Switch};
use idlab_core::sim::{ForceKind, PointForce};
use nalgebra::Vector3;

fn clock() -> f64 {
    0.0
}

fn script(id: &str) -> &'static str {
    examples::find(id, false).unwrap().text
}

fn press(p: &mut Page, b: Button) {
    p.lab.press(b).unwrap();
    p.sheet_changed();
}

fn cell(p: &mut Page, c: Cell, text: &str) {
    p.lab.set_cell(c, text).unwrap();
    p.sheet_changed();
}

fn switch(p: &mut Page, s: Switch, on: bool) {
    p.lab.set_switch(s, on).unwrap();
    p.sheet_changed();
}

/// RotUp to `deg` and Vertical to match; then the hinge comes to rest.
fn orient(p: &mut Page, deg: &str, vertical: bool) {
    cell(p, Cell::RotUp, deg);
    press(p, Button::RotUpSet);
    switch(p, Switch::Vertical, vertical);
    p.advance(6.0, clock);
}

/// The states of the checks whose id starts with `prefix`.
fn states<'a>(p: &'a Page, prefix: &str) -> Vec<(&'static str, &'a CheckState)> {
    p.guide
        .guide()
        .checks()
        .map(|(_, c)| c.measure.id)
        .zip(p.guide.states())
        .filter(|(id, _)| id.starts_with(prefix))
        .collect()
}

fn assert_passed(p: &Page, prefix: &str) {
    let s = states(p, prefix);
    assert!(!s.is_empty(), "{prefix}");
    for (id, st) in s {
        assert!(st.passed, "{id}: {st:?}");
        assert!(st.value.is_some() && st.threshold.is_some(), "{id}: {st:?}");
    }
}

/// Step 2 with `text` as the script, as the guide says: friction off (the model knows none),
/// a 1 ms control period (the continuous transient).
fn id_steps(p: &mut Page, text: &str) {
    switch(p, Switch::Friction, false);
    cell(p, Cell::ControlPeriod, "1");
    p.apply_script(text).unwrap();
    p.guide.set_step(1).unwrap();
    orient(p, "0", false);
    press(p, Button::IdToggle);
    p.advance(10.5, clock);
    press(p, Button::IdToggle);
}

/// A push across link 2 at its end, `seconds` long.
fn push(p: &mut Page, seconds: f64) {
    let q = p.lab.session().q().to_vec();
    let a = q[0] + q[1];
    p.lab.session_mut().set_force(Some(PointForce {
        link: 1,
        point: Vector3::zeros(),
        kind: ForceKind::Constant(Vector3::new(-a.sin(), a.cos(), 0.0) * 1.5),
    }));
    p.advance(seconds, clock);
    p.lab.session_mut().set_force(None);
}

#[test]
fn the_solution_run_through_the_four_steps_turns_every_check_green() {
    let mut p = Page::new();
    id_steps(&mut p, script("computed_torque"));
    assert_passed(&p, "2");
    // Step 3: vertical; the script, then the joint PIDs to the same point for contrast. At
    // 2 ms, as the guide says: at 1 ms the vertical run runs away on the page's plant (joint 2
    // beyond 1e3 rad/s within 0.04 s of ID on; `a_vertical_run_at_1_ms_runs_away_at_2_ms_not`).
    p.guide.set_step(2).unwrap();
    cell(&mut p, Cell::ControlPeriod, "2");
    orient(&mut p, "90", true);
    press(&mut p, Button::IdToggle);
    p.advance(10.5, clock);
    press(&mut p, Button::IdToggle);
    for (axis, v) in [(Axis::X, "0.6"), (Axis::Y, "0.4"), (Axis::Z, "0")] {
        cell(&mut p, Cell::Ik(axis), v);
    }
    press(&mut p, Button::IkGo);
    p.advance(5.5, clock);
    assert_passed(&p, "3");
    // Step 4: the gravity-only script, horizontal then vertical, pushed once, on SimTwo's
    // plant again (as `idlab check`'s step 4: its friction holds the pen axis, which the
    // plant's g = 9.81 against the model's 9.8 would otherwise let drift 0.4 mm/s).
    switch(&mut p, Switch::Friction, true);
    p.apply_script(script("gravity")).unwrap();
    p.guide.set_step(3).unwrap();
    for (deg, vertical) in [("0", false), ("90", true)] {
        orient(&mut p, deg, vertical);
        press(&mut p, Button::IdToggle);
        p.advance(1.2, clock);
        push(&mut p, 0.5);
        p.advance(3.0, clock);
        press(&mut p, Button::IdToggle);
    }
    assert_passed(&p, "4");
    let red: Vec<&str> = states(&p, "")
        .into_iter()
        .filter(|(_, s)| !s.passed)
        .map(|(id, _)| id)
        .collect();
    assert!(red.is_empty(), "every check green, these red: {red:?}");
}

/// Why step 3 says 2 ms: ID on at 1 ms in the vertical orientation runs away on the page's
/// plant (SimTwo's motor model), at 2 ms it settles.
#[test]
fn a_vertical_run_at_1_ms_runs_away_at_2_ms_not() {
    for (period, runs_away) in [("1", true), ("2", false)] {
        let mut p = Page::new();
        switch(&mut p, Switch::Friction, false);
        cell(&mut p, Cell::ControlPeriod, period);
        p.apply_script(script("computed_torque")).unwrap();
        orient(&mut p, "90", true);
        press(&mut p, Button::IdToggle);
        p.advance(2.0, clock);
        assert_eq!(
            p.stopped.is_some(),
            runs_away,
            "{period} ms: {:?}",
            p.stopped
        );
    }
}

#[test]
fn the_starting_point_leaves_step_2_red_with_its_value() {
    let mut p = Page::new();
    id_steps(&mut p, script("starting_point"));
    let s = states(&p, "2c-set-point");
    let (_, st) = s[0];
    assert!(!st.passed, "{st:?}");
    let v = st.value.unwrap();
    assert!(v > 1.0, "zero torque leaves the arm far off: {v}");
    assert_eq!(st.threshold, Some(0.1));
}

#[test]
fn at_simtwos_40_ms_the_transient_is_measured_and_not_critically_damped() {
    let mut p = Page::new();
    switch(&mut p, Switch::Friction, false);
    p.apply_script(script("computed_torque")).unwrap();
    p.guide.set_step(1).unwrap();
    press(&mut p, Button::IdToggle);
    p.advance(10.5, clock);
    let s = states(&p, "2");
    let by = |id: &str| s.iter().find(|(i, _)| *i == id).unwrap().1.clone();
    assert!(by("2c-set-point").passed, "{:?}", by("2c-set-point"));
    let damping = by("2d-critical-damping");
    assert!(
        !damping.passed && damping.value.unwrap() > 0.1,
        "{damping:?}"
    );
    assert!(damping.note.contains("e(0.5 s)/e(0)"), "{damping:?}");
}

#[test]
fn checks_wait_for_their_step_and_orientation() {
    let mut p = Page::new();
    switch(&mut p, Switch::Friction, false);
    p.apply_script(script("computed_torque")).unwrap();
    // Step 1 is current: nothing is read.
    press(&mut p, Button::IdToggle);
    p.advance(10.5, clock);
    assert!(p.guide.states().iter().all(|s| s.value.is_none()));
    // Step 3 in the horizontal orientation: not its run either.
    press(&mut p, Button::IdToggle);
    p.guide.set_step(2).unwrap();
    press(&mut p, Button::IdToggle);
    p.advance(10.5, clock);
    assert!(p.guide.states().iter().all(|s| s.value.is_none()));
    assert!(p.guide.set_step(4).is_err(), "four steps");
}

#[test]
fn progress_survives_a_save_and_restore_of_the_same_guide_only() {
    let mut p = Page::new();
    id_steps(&mut p, script("computed_torque"));
    let saved = p.guide.save();
    let mut fresh = LiveGuide::default();
    fresh.restore(&saved);
    assert_eq!(fresh.step(), 1);
    for (a, b) in p.guide.states().iter().zip(fresh.states()) {
        assert_eq!(a.passed, b.passed);
        if a.passed {
            assert_eq!(a.value, b.value);
        }
    }
    let mut other = LiveGuide::new(
        Guide::from_json(
            r#"{"title": "other", "steps": [{"title": "a", "do": "b", "watch": ""}]}"#,
        )
        .unwrap(),
    );
    other.restore(&saved);
    assert_eq!(other.step(), 0);
    for damaged in ["", "idlab guide progress 1\n", &saved.replace('1', "x")] {
        let mut g = LiveGuide::default();
        g.restore(damaged);
        assert!(g.states().iter().all(|s| !s.passed), "{damaged}");
    }
}
