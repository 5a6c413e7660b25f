//! Golden runs: the lab's set point, circle and RotUp runs, each log hashed, so that a change
//! meant to keep every result (a refactor of the hot path) is caught when it does not. The
//! hashes are in `golden_runs.txt` beside this file, which the CLI's test of `idlab simulate
//! --csv` reads too (`crates/cli/tests/golden_runs.rs`): the same runs through the command line
//! must give the same bytes.
#![allow(clippy::unwrap_used)]

use idlab_core::lab::scenario::{CircleSpec, ReferenceSpec, Scenario};
use idlab_core::lab::{Button, Cell, Lab, Switch};

#[path = "golden/hash.rs"]
mod hash;

use hash::{fnv1a, golden};

fn assert_golden(name: &str, csv: &str) {
    let rows = csv.lines().count();
    assert!(rows > 100, "{name}: only {rows} lines of log");
    let got = fnv1a(csv.as_bytes());
    assert_eq!(
        got,
        golden(name),
        "the {name} run's log changed ({rows} lines, {} bytes). If that is meant, put \
         `{name} {got:016x}` in crates/core/tests/golden_runs.txt and say why in the commit",
        csv.len()
    );
}

/// `idlab simulate`'s default: the vertical SCARA on SimTwo's plant, computed torque at
/// wn = 5 every 40 ms, the set point (0.6, 0.4, 0) m from q = 0, 5 s.
#[test]
fn set_point() {
    let session = Scenario::default().run().unwrap();
    assert!(session.error().is_none());
    assert_golden("set-point", &session.log().to_csv());
}

/// The same on `idlab compare`'s circle: centre (0.6, 0.2) m, radius 0.15 m, 4 s a turn, 8 s.
#[test]
fn circle() {
    let scenario = Scenario {
        reference: ReferenceSpec::Circle(CircleSpec {
            center: [0.6, 0.2],
            z: 0.0,
            radius: 0.15,
            period_s: 4.0,
        }),
        duration_s: 8.0,
        ..Scenario::default()
    };
    let session = scenario.run().unwrap();
    assert!(session.error().is_none());
    assert_golden("circle", &session.log().to_csv());
}

/// The guide's step 3 on the page's lab: RotUp set to 90 deg (the hinge's PID turns table and
/// robot up against its stop), the Vertical cell on, ID on, 5 s.
#[test]
fn rot_up() {
    let mut lab = Lab::new();
    lab.set_cell(Cell::RotUp, "90").unwrap();
    lab.press(Button::RotUpSet).unwrap();
    lab.set_switch(Switch::Vertical, true).unwrap();
    lab.press(Button::IdToggle).unwrap();
    lab.advance(5.0).unwrap();
    let angle = lab.rot_up_rad();
    assert!(
        (angle - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
        "RotUp at {angle} rad"
    );
    assert_golden("rot-up", &lab.session().log().to_csv());
}

#[test]
fn the_hash_tells_one_byte_apart() {
    assert_ne!(fnv1a(b"0.001,0.5"), fnv1a(b"0.001,0.4"));
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
}
