//! `idlab dynamics --robot FILE.urdf`: a planar two-link arm written as URDF (joints about -y,
//! a fixed tool joint, a base offset and turned) gives the textbook closed forms of M, C qd and
//! phi; the UR5's URDF gives the shipped UR5; a bad URDF is refused on one line, exit 2.
#![allow(clippy::unwrap_used)]

mod common;
#[path = "../../urdf/tests/common/planar.rs"]
mod planar;

use common::*;
use serde_json::Value;

/// The bound.
const TOL: f64 = 1e-9;

fn rows(v: &Value, key: &str) -> Vec<Vec<f64>> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key}: {v}"))
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn csv(x: &[f64]) -> String {
    x.iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn dynamics_of_the_planar_urdf_is_the_closed_form() {
    let file = TempFile::new("arm.urdf", &planar::planar_urdf());
    let mut worst = 0.0_f64;
    for (q, qd) in [
        ([0.0, 0.0], [0.0, 0.0]),
        ([0.4, -0.9], [1.2, -0.7]),
        ([-1.3, 2.1], [-0.4, 2.5]),
        ([2.8, 0.3], [3.0, 1.0]),
    ] {
        let v = ok_json(&[
            "dynamics",
            "--robot",
            file.path(),
            "--q",
            &csv(&q),
            "--qd",
            &csv(&qd),
        ]);
        let (m, cqd, phi) = planar::planar_closed_forms(q, qd);
        let got_m = rows(&v, "M");
        let got_cqd = vector(&v, "Cqd");
        let got_phi = vector(&v, "phi");
        for a in 0..2 {
            for b in 0..2 {
                worst = worst.max((got_m[a][b] - m[a][b]).abs());
            }
            worst = worst.max((got_cqd[a] - cqd[a]).abs());
            worst = worst.max((got_phi[a] - phi[a]).abs());
        }
        // Ideal actuators: no motor damping.
        assert!(rows(&v, "B").iter().flatten().all(|&b| b == 0.0), "{v}");
    }
    assert!(worst <= TOL, "closed forms off by {worst:e}");
}

#[test]
fn a_urdf_without_the_extension_is_read_as_urdf() {
    let file = TempFile::new("arm.xml", &planar::planar_urdf());
    let v = ok_json(&[
        "dynamics",
        "--robot",
        file.path(),
        "--q",
        "0.4,-0.9",
        "--qd",
        "0,0",
    ]);
    let (m, _, _) = planar::planar_closed_forms([0.4, -0.9], [0.0, 0.0]);
    assert!((rows(&v, "M")[0][1] - m[0][1]).abs() <= TOL);
}

#[test]
fn the_ur5_urdf_gives_the_ur5_preset() {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/robots/ur5.urdf");
    let q = "0.3,-1.1,0.8,2.0,-0.6,1.4";
    let qd = "0.5,-0.2,1.0,0.3,-0.8,0.1";
    let a = ok_json(&["dynamics", "--robot", urdf, "--q", q, "--qd", qd]);
    let b = ok_json(&["dynamics", "--robot", "ur5", "--q", q, "--qd", qd]);
    for key in ["M", "C", "B"] {
        let (x, y) = (rows(&a, key), rows(&b, key));
        for (rx, ry) in x.iter().zip(&y) {
            for (u, w) in rx.iter().zip(ry) {
                assert!((u - w).abs() <= TOL, "{key}: {u} vs {w}");
            }
        }
    }
    for key in ["Cqd", "phi"] {
        for (u, w) in vector(&a, key).iter().zip(&vector(&b, key)) {
            assert!((u - w).abs() <= TOL, "{key}: {u} vs {w}");
        }
    }
}

#[test]
fn a_bad_urdf_is_refused_on_one_line() {
    let text = planar::planar_urdf().replace(
        "<joint name=\"elbow\" type=\"continuous\">",
        "<joint name=\"elbow\" type=\"floating\">",
    );
    let file = TempFile::new("bad.urdf", &text);
    let line = bad(&[
        "dynamics",
        "--robot",
        file.path(),
        "--q",
        "0,0",
        "--qd",
        "0,0",
    ]);
    assert_names(&line, &["--robot", file.path(), "'elbow'", "floating"]);
    let file = TempFile::new("broken.urdf", "<robot name=\"x\"><link name=\"a\">");
    let line = bad(&["dynamics", "--robot", file.path(), "--q", "0", "--qd", "0"]);
    assert_names(&line, &["--robot", "URDF"]);
}
