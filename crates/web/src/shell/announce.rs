//! Text for what the page draws and for what changes: the arm's summary (its joints, the pen,
//! who drives it), shown in the "Live values" panel and describing the 3D view, and the
//! announcements a screen reader speaks from the page's live region (`#announce`): ID on or
//! off, a script's error with its line, a guide check that passes or fails. The browser part
//! ([`crate::shell::runner`]) observes the page a few times a second and writes what
//! [`announcements`] finds between two observations.

use idlab_core::lab::Readouts;

use crate::format::fixed;
use crate::script::scripted::Status;
use crate::shell::page::Page;

/// A guide check as the announcer sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckSeen {
    /// Its id (`2c-set-point`).
    pub id: String,
    /// Passed on the student's run.
    pub passed: bool,
    /// Measured on the student's run (a value, passing or not).
    pub measured: bool,
    /// The applied script's grade of it, once graded.
    pub graded: Option<bool>,
}

/// What the announcer compares between two looks at the page.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Observed {
    /// ID on.
    pub id_on: bool,
    /// The student's script drives the joints (with ID on).
    pub script_driving: bool,
    /// The script's error message, and its line, when it failed.
    pub script_error: Option<(Option<usize>, String)>,
    /// Every check of the guide, in its order.
    pub checks: Vec<CheckSeen>,
}

/// The page as the announcer sees it now.
pub fn observe(page: &Page) -> Observed {
    let status = page.script.status();
    let script_error =
        (status.status == Status::Error).then(|| (status.line, status.message.clone()));
    let checks = page
        .guide
        .guide()
        .checks()
        .zip(page.guide.states())
        .map(|((_, c), st)| {
            let id = c.measure.id;
            CheckSeen {
                id: id.to_string(),
                passed: st.passed,
                measured: st.value.is_some(),
                graded: page.grade.result(id).map(|r| r.passed),
            }
        })
        .collect();
    Observed {
        id_on: page.lab.id_on(),
        script_driving: page.script.driving(),
        script_error,
        checks,
    }
}

/// What changed from `before` to `now`, as sentences to speak (none when nothing did).
pub fn announcements(before: &Observed, now: &Observed) -> Vec<String> {
    let mut said = Vec::new();
    if now.id_on != before.id_on {
        said.push(if now.id_on {
            if now.script_driving {
                "ID on: your script drives the joints.".to_string()
            } else {
                "ID on: computed torque drives the joints.".to_string()
            }
        } else {
            "ID off: the joint PIDs hold the arm.".to_string()
        });
    }
    if now.script_error != before.script_error {
        if let Some((line, message)) = &now.script_error {
            said.push(match line {
                Some(l) => format!("Script error at line {l}: {message}"),
                None => format!("Script error: {message}"),
            });
        }
    }
    for c in &now.checks {
        // A check the last look did not know (a new guide) is no news.
        let Some(b) = before.checks.iter().find(|b| b.id == c.id) else {
            continue;
        };
        if c.passed && !b.passed {
            said.push(format!("Guide check {} passed.", c.id));
        } else if !c.passed && c.measured && !b.measured {
            said.push(format!("Guide check {}: not passed yet.", c.id));
        }
        if c.graded != b.graded {
            match c.graded {
                Some(true) => said.push(format!("Your script's grade: check {} passed.", c.id)),
                Some(false) => said.push(format!("Your script's grade: check {} failed.", c.id)),
                None => {}
            }
        }
    }
    said
}

/// The arm in one sentence: its joints, the pen's point and whether it touches the table, and
/// what drives the joints.
pub fn arm_summary(r: &Readouts, script_driving: bool) -> String {
    let driver = if r.id_on {
        if script_driving {
            "ID on (your script)"
        } else {
            "ID on (computed torque)"
        }
    } else if r.pids_on {
        "ID off (the joint PIDs)"
    } else {
        "ID off, PIDs off (manual voltages or torques)"
    };
    let pen = if r.pen_touching { "down" } else { "up" };
    format!(
        "Arm: q1 {} deg, q2 {} deg, q3 {} m; pen at x {}, y {}, z {} m, {pen}; {driver}.",
        fixed(r.q[0], 2),
        fixed(r.q[1], 2),
        fixed(r.q[2], 4),
        fixed(r.pen[0], 3),
        fixed(r.pen[1], 3),
        fixed(r.pen[2], 3),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(id: &str, passed: bool, measured: bool, graded: Option<bool>) -> CheckSeen {
        CheckSeen {
            id: id.to_string(),
            passed,
            measured,
            graded,
        }
    }

    #[test]
    fn nothing_changed_says_nothing() {
        let o = Observed {
            id_on: true,
            checks: vec![check("2c", false, true, None)],
            ..Observed::default()
        };
        assert!(announcements(&o, &o).is_empty());
    }

    #[test]
    fn id_on_and_off_say_who_drives() {
        let off = Observed::default();
        let on = Observed {
            id_on: true,
            ..Observed::default()
        };
        let script = Observed {
            id_on: true,
            script_driving: true,
            ..Observed::default()
        };
        assert_eq!(
            announcements(&off, &on),
            ["ID on: computed torque drives the joints."]
        );
        assert_eq!(
            announcements(&off, &script),
            ["ID on: your script drives the joints."]
        );
        assert_eq!(
            announcements(&on, &off),
            ["ID off: the joint PIDs hold the arm."]
        );
    }

    #[test]
    fn a_scripts_error_is_said_with_its_line_once() {
        let ok = Observed::default();
        let broken = Observed {
            script_error: Some((Some(2), "script.rhai:2:17: bad".to_string())),
            ..Observed::default()
        };
        assert_eq!(
            announcements(&ok, &broken),
            ["Script error at line 2: script.rhai:2:17: bad"]
        );
        assert!(announcements(&broken, &broken).is_empty());
        assert!(
            announcements(&broken, &ok).is_empty(),
            "a fixed script is not news"
        );
    }

    #[test]
    fn checks_passing_failing_and_graded_are_said_by_id() {
        let before = Observed {
            checks: vec![
                check("2c", false, false, None),
                check("2d", false, false, None),
                check("3c", false, true, None),
            ],
            ..Observed::default()
        };
        let now = Observed {
            checks: vec![
                check("2c", true, true, Some(true)),
                check("2d", false, true, Some(false)),
                check("3c", false, true, None),
                check("new", true, true, None),
            ],
            ..Observed::default()
        };
        assert_eq!(
            announcements(&before, &now),
            [
                "Guide check 2c passed.",
                "Your script's grade: check 2c passed.",
                "Guide check 2d: not passed yet.",
                "Your script's grade: check 2d failed.",
            ]
        );
    }

    fn readouts() -> Readouts {
        Readouts {
            q: [12.345, -45.0, 0.01234],
            pen: [0.6, 0.4, 0.0],
            pids_on: true,
            ..Readouts::default()
        }
    }

    #[test]
    fn the_arms_summary_names_joints_pen_and_driver() {
        let mut r = readouts();
        assert_eq!(
            arm_summary(&r, false),
            "Arm: q1 12.35 deg, q2 -45.00 deg, q3 0.0123 m; pen at x 0.600, y 0.400, z 0.000 m, up; ID off (the joint PIDs)."
        );
        r.id_on = true;
        r.pen_touching = true;
        let s = arm_summary(&r, true);
        assert!(s.ends_with("m, down; ID on (your script)."), "{s}");
        assert!(arm_summary(&r, false).ends_with("ID on (computed torque)."));
        r.id_on = false;
        r.pids_on = false;
        assert!(arm_summary(&r, false).contains("PIDs off"));
    }
}
