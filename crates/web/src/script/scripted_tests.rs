//! The page's script logic (`scripted.rs`) natively: Apply, ID, Stop, and every failure
//! falling back to the PIDs while the run goes on.
#![allow(clippy::unwrap_used)]

use std::time::{Duration, Instant};

use idlab_core::control::Controller;
use idlab_core::lab::{Button, Lab, Mode};
use idlab_core::presets::{Orientation, PlantOptions};
use idlab_core::SessionConfig;

use crate::script::examples::find;
use crate::script::scripted::{Status, APPLIED, RUNNING, STOPPED};
use crate::shell::page::Page;

fn clock() -> f64 {
    0.0
}

fn solution() -> &'static str {
    find("computed_torque", false).unwrap().text
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// A page with `text` applied and ID on.
fn driven(text: &str) -> Page {
    let mut page = Page::new();
    page.apply_script(text).unwrap();
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    page
}

#[test]
fn the_shipped_solution_through_id_gives_the_built_in_run() {
    // The solution, and the lab's SimTwo Control procedure in Rhai (its Pascal names).
    for (vertical, id) in [
        (false, "computed_torque"),
        (true, "computed_torque"),
        (false, "simtwo_control"),
        (true, "simtwo_control"),
    ] {
        // The robot upright (RotUp 90 deg) with the Vertical phi, or flat with the flat one;
        // without the plant's Coulomb friction (which the model lacks and a PD outer loop
        // leaves as a steady error of about a degree).
        let lab = || {
            let orientation = if vertical {
                Orientation::Vertical
            } else {
                Orientation::Horizontal
            };
            let options = PlantOptions {
                coulomb: false,
                ..PlantOptions::default()
            };
            Lab::configured(orientation, options, SessionConfig::default()).unwrap()
        };
        let mut scripted = Page::new();
        scripted.lab = lab();
        scripted
            .apply_script(find(id, false).unwrap().text)
            .unwrap();
        scripted.lab.press(Button::IdToggle).unwrap();
        scripted.sheet_changed();
        assert_eq!(scripted.script.status().status, Status::Running);
        assert_eq!(scripted.script.status().message, RUNNING);
        let mut built_in = Page::new();
        built_in.lab = lab();
        built_in.lab.press(Button::IdToggle).unwrap();
        // In a frame's steps, as the page advances (a frame's calls share a time budget).
        for _ in 0..100 {
            scripted.advance(0.1, clock);
            built_in.advance(0.1, clock);
        }
        assert!(scripted.stopped.is_none());
        assert_eq!(
            scripted.script.status().status,
            Status::Running,
            "{id}: {:?}",
            scripted.script.status()
        );
        let (a, b) = (scripted.lab.readouts(), built_in.lab.readouts());
        for k in 0..3 {
            assert!(
                (a.q[k] - b.q[k]).abs() < 1e-9,
                "{id}, vertical {vertical}: {a:?} {b:?}"
            );
        }
        // The joints' errors (deg, deg, m) are below 0.1 deg.
        assert!(max_abs(&a.error[..2]) < 0.1, "{:?}", a.error);
        // The script's commands, not the built-in controller, went to the motors.
        assert!(matches!(
            scripted.lab.session().controller(),
            Controller::Manual(_)
        ));
    }
}

#[test]
fn id_switches_between_the_pids_and_the_script_and_stop_gives_the_built_in() {
    let mut page = Page::new();
    page.apply_script(solution()).unwrap();
    assert_eq!(page.script.status().status, Status::Off);
    assert_eq!(page.script.status().message, APPLIED);
    assert!(!page.script.driving());
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    assert!(page.script.driving());
    page.advance(0.5, clock);
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    assert!(!page.script.driving());
    assert_eq!(page.lab.mode(), Mode::Pid);
    assert!(
        page.lab.pids_on(),
        "ID off: the joint PIDs (the axis controllers) take over"
    );
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    assert!(page.script.driving());
    page.advance(0.2, clock);
    page.stop_script();
    assert_eq!(page.script.status().message, STOPPED);
    assert!(!page.script.applied());
    assert_eq!(page.lab.mode(), Mode::InverseDynamics);
    assert!(matches!(
        page.lab.session().controller(),
        Controller::ComputedTorque(_)
    ));
}

#[test]
fn a_syntax_error_is_marked_and_changes_nothing_else() {
    let mut page = Page::new();
    let before = page.script.version();
    let e = page
        .apply_script("fn control(s) {\n    let u = s.phi +;\n    u\n}\n")
        .unwrap_err();
    assert!(e.to_string().starts_with("script.rhai:2:"), "{e}");
    let status = page.script.status();
    assert_eq!(status.status, Status::Error);
    assert_eq!(status.line, Some(2));
    assert!(status.col.is_some());
    assert!(page.script.version() > before);
    assert!(!page.script.applied());
    page.advance(0.5, clock);
    assert!((page.lab.session().t_s() - 0.5).abs() < 1e-9);
    assert_eq!(page.lab.mode(), Mode::Pid);
}

/// Drives the page with `text` for 2 s; the status must be an error at `line`, the PIDs must
/// hold the arm and the clock must have run the whole 2 s.
fn fails_at(text: &str, line: usize, what: &str) {
    let mut page = driven(text);
    let started = Instant::now();
    page.advance(2.0, clock);
    assert!(started.elapsed() < Duration::from_secs(20), "no hang");
    let status = page.script.status().clone();
    assert_eq!(status.status, Status::Error, "{status:?}");
    assert_eq!(status.line, Some(line), "{status:?}");
    assert!(
        status.message.contains(what),
        "{what} in {}",
        status.message
    );
    assert!(page.stopped.is_none(), "the simulation keeps running");
    assert!((page.lab.session().t_s() - 2.0).abs() < 1e-9);
    assert_eq!(page.lab.mode(), Mode::Pid, "the PIDs took over");
    // They hold the arm where the error left it.
    let held = page.lab.pid_target();
    page.advance(1.0, clock);
    let q = page.lab.session().q();
    assert!((q[0] - held[0]).abs() < 0.05, "{q:?} {held:?}");
    assert_eq!(page.script.status().status, Status::Error, "the mark stays");
}

#[test]
fn run_errors_mark_their_line_and_the_pids_hold_the_arm() {
    // A NaN in the command after a while.
    fails_at(
        "fn control(s) {\n    if s.t > 0.5 {\n        return [0.0 / 0.0, 0.0, 0.0];\n    }\n    s.phi\n}\n",
        3,
        "NaN",
    );
    // A wrong-length result.
    fails_at(
        "fn control(s) {\n    let u = s.phi;\n    [u[0], u[1]]\n}\n",
        3,
        "2 values",
    );
    // An endless loop, stopped by the operation limit.
    fails_at(
        "fn control(s) {\n    let n = 0;\n    loop {\n        n += 1;\n    }\n}\n",
        4,
        "operations",
    );
}

#[test]
fn id_on_again_restarts_a_failed_script_and_a_new_apply_replaces_it() {
    let mut page = driven("fn control(s) {\n    [1.0, 2.0]\n}\n");
    page.advance(0.1, clock);
    assert_eq!(page.script.status().status, Status::Error);
    assert!(page.script.applied(), "still applied: ID runs it again");
    page.apply_script(solution()).unwrap();
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    assert_eq!(page.script.status().status, Status::Running);
    page.advance(1.0, clock);
    assert_eq!(page.script.status().status, Status::Running);
}

#[test]
fn a_refused_apply_while_driving_hands_the_arm_to_the_pids() {
    let mut page = driven(solution());
    page.advance(0.5, clock);
    page.apply_script("fn control(s) {").unwrap_err();
    assert!(!page.script.driving());
    assert_eq!(page.lab.mode(), Mode::Pid);
    page.advance(0.5, clock);
    assert!(page.stopped.is_none());
}

#[test]
fn reset_leaves_the_script_applied_but_not_driving() {
    let mut page = driven(solution());
    page.advance(0.3, clock);
    page.reset();
    assert!(page.script.applied());
    assert!(!page.script.driving());
    assert_eq!(page.script.status().message, APPLIED);
}

#[test]
fn a_script_that_would_hang_a_frame_is_stopped_and_the_pids_take_over() {
    // Within every count of the budget (about 180 000 operations a call), but called every
    // millisecond far slower than real time: ten simulated seconds asked for in one advance
    // would take minutes.
    let slow = "fn control(s) {\n    let x = 0;\n    for i in 0..60000 {\n        x += 1;\n    }\n    s.phi\n}\n";
    let config = SessionConfig {
        control_period_s: 0.001,
        ..SessionConfig::default()
    };
    let mut page = Page::new();
    page.lab = Lab::configured(Orientation::Vertical, PlantOptions::default(), config).unwrap();
    page.apply_script(slow).unwrap();
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    let start = Instant::now();
    page.advance(10.0, clock);
    let took = start.elapsed();
    let status = page.script.status();
    assert_eq!(status.status, Status::Error, "{status:?}");
    assert!(status.message.contains("frame"), "{status:?}");
    assert!(matches!(status.line, Some(3 | 4)), "{status:?}");
    assert!(!page.script.driving());
    assert_eq!(page.lab.mode(), Mode::Pid, "the PIDs took over");
    // The frame's budget, the replay that finds the line, and the PIDs' rest of the run.
    assert!(
        took < crate::script::scripted::advance_budget(10.0) * 2 + Duration::from_secs(2),
        "{took:?}"
    );
    // The run went on to its end under the PIDs.
    assert!((page.lab.session().t_s() - 10.0).abs() < 1e-6);
}

/// A frame's budget is the frame's; an advance of many simulated seconds at once (as
/// `idlab.step(10.5)`) gets real time for them on top.
#[test]
fn the_budget_of_an_advance_follows_the_simulated_time_asked() {
    use crate::script::scripted::{advance_budget, FRAME_SCRIPT_BUDGET};
    assert_eq!(advance_budget(0.0), FRAME_SCRIPT_BUDGET);
    assert!(advance_budget(1.0 / 60.0) < FRAME_SCRIPT_BUDGET + Duration::from_millis(17));
    assert_eq!(
        advance_budget(10.5),
        FRAME_SCRIPT_BUDGET + Duration::from_millis(10_500)
    );
    assert_eq!(advance_budget(f64::NAN), FRAME_SCRIPT_BUDGET);
}

#[test]
fn the_memory_bomb_and_the_product_loop_stop_with_their_lines() {
    for (text, line, what) in [
        (
            "fn control(s) {\n    let a = [];\n    for i in 0..10000 {\n        a.push(zeros(10000));\n    }\n    s.phi\n}\n",
            [3, 4],
            "memory limit per call",
        ),
        (
            "fn control(s) {\n    let m = identity(100);\n    for i in 0..20000 {\n        m = m * m;\n    }\n    s.phi\n}\n",
            [3, 4],
            "flops",
        ),
    ] {
        let mut page = driven(text);
        page.advance(1.0, clock);
        let status = page.script.status();
        assert_eq!(status.status, Status::Error, "{status:?}");
        assert!(status.message.contains(what), "{status:?}");
        assert!(line.contains(&status.line.unwrap_or(0)), "{status:?}");
        assert_eq!(page.lab.mode(), Mode::Pid, "the PIDs took over");
    }
}

#[test]
fn prints_every_millisecond_for_a_minute_keep_the_last_lines_and_the_pace() {
    use crate::script::console::{KEPT_LINES, LINES_PER_CALL};
    let config = SessionConfig {
        control_period_s: 0.001,
        ..SessionConfig::default()
    };
    let mut page = Page::new();
    page.lab = Lab::configured(Orientation::Vertical, PlantOptions::default(), config).unwrap();
    // Seven lines a call, every call (1 ms), as a student's debugging print might.
    let script = "fn control(s) {\n\
                  for i in 0..7 { print(`q1 = ${s.q[0]} line ${i}`); }\n\
                  s.phi\n\
                  }\n";
    page.apply_script(script).unwrap();
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    let start = Instant::now();
    for _ in 0..600 {
        page.advance(0.1, clock);
    }
    let wall = start.elapsed();
    assert!(page.stopped.is_none());
    assert!((page.lab.session().t_s() - 60.0).abs() < 1e-6);
    // Well under real time natively (the page needs 1x).
    assert!(
        wall < Duration::from_secs(30),
        "{wall:?} for 60 simulated s"
    );
    let console = page.script.console();
    let lines: Vec<&str> = console.lines().collect();
    assert_eq!(lines.len(), KEPT_LINES);
    // The last call's lines: the first LINES_PER_CALL, then the note that the rest are left out.
    let last = &lines[KEPT_LINES - LINES_PER_CALL - 1..];
    for (i, line) in last[..LINES_PER_CALL].iter().enumerate() {
        assert!(
            line.starts_with("t = 59.999 s  q1 = ") && line.ends_with(&format!(" line {i}")),
            "{line}"
        );
    }
    assert_eq!(
        last[LINES_PER_CALL],
        "t = 59.999 s  (the rest of this call's lines are left out: at most 5 a call)"
    );
}

#[test]
fn watched_values_are_the_scripts_own_and_warnings_are_kept() {
    let script = "fn control(s) {\n\
                  let zeta = 7/10;\n\
                  let K0 = diag(s.wn) * diag(s.wn);\n\
                  let K1 = 2.0 * diag(s.wn);\n\
                  let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);\n\
                  watch(\"aq\", aq);\n\
                  watch(\"zeta\", zeta);\n\
                  s.M * aq + s.C * s.qd + s.B * s.qd + s.phi\n\
                  }\n";
    let mut page = driven(script);
    let warnings = page.script.warnings().to_vec();
    assert_eq!(warnings.len(), 1);
    assert_eq!((warnings[0].line, warnings[0].col), (2, 12));
    assert_eq!(
        warnings[0].message,
        "7/10 is 0 in integer arithmetic; write 7.0/10.0"
    );
    assert_eq!(
        page.script.console().lines().next(),
        Some("script.rhai:2:12: warning: 7/10 is 0 in integer arithmetic; write 7.0/10.0")
    );
    for _ in 0..25 {
        page.advance(0.04, clock);
        // The call's state is the log's last row (t, q, q_d, qd at the sample).
        let log = page.lab.session().log();
        let row = log.rows().last().unwrap().to_vec();
        let wn = page.lab.active().wn;
        let aq = page.script.watched_vector("aq", 3).unwrap();
        for k in 0..3 {
            let (q, q_d, qd) = (row[1 + k], row[4 + k], row[7 + k]);
            let want = wn[k] * wn[k] * (q_d - q) - 2.0 * wn[k] * qd;
            assert!(
                (aq[k] - want).abs() <= 1e-12 * want.abs().max(1.0),
                "aq[{k}] {} against {want}",
                aq[k]
            );
        }
        assert!(page.script.watched_vector("r", 3).is_none());
    }
    // Not driving: nothing watched to show.
    page.lab.press(Button::IdToggle).unwrap();
    page.sheet_changed();
    assert!(page.script.watched().is_empty());
}
