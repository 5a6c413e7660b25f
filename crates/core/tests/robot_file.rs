//! Robot files: the presets in assets/robots load back as the presets, every preset
//! round-trips through the file format, and every bad file is rejected with the right
//! `ModelError` and a message that names the link and the field.
#![cfg(feature = "serde")]
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use idlab_core::json::{robot_from_json, robot_to_json};
use idlab_core::{crba, forward_kinematics, presets, ModelError, Robot, Workspace};
use serde_json::{json, Value};

const TOL: f64 = 1e-15;

fn assets_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/robots")
}

/// D(q) of both robots at a few configurations, compared entry by entry.
fn assert_same_dynamics(a: &Robot, b: &Robot, what: &str) {
    assert_eq!(a.dof(), b.dof(), "{what}: dof");
    assert_eq!(a.name(), b.name(), "{what}: name");
    assert!(
        (a.gravity() - b.gravity()).amax() <= TOL,
        "{what}: gravity {} vs {}",
        a.gravity(),
        b.gravity()
    );
    let n = a.dof();
    let configurations: Vec<Vec<f64>> = vec![
        vec![0.0; n],
        (0..n).map(|k| 0.3 - 0.17 * k as f64).collect(),
        (0..n).map(|k| -1.1 + 0.41 * k as f64).collect(),
        (0..n)
            .map(|k| if k % 2 == 0 { 2.0 } else { -0.05 })
            .collect(),
    ];
    let mut wa = Workspace::new(a);
    let mut wb = Workspace::new(b);
    for q in &configurations {
        forward_kinematics(a, &mut wa, q);
        crba(a, &mut wa);
        forward_kinematics(b, &mut wb, q);
        crba(b, &mut wb);
        let scale = wa.d.amax().max(1.0);
        let diff = (&wa.d - &wb.d).amax();
        assert!(
            diff <= TOL * scale,
            "{what}: D differs by {diff:e} at q = {q:?}"
        );
    }
}

/// Every parameter of every link equal within TOL.
fn assert_same_parameters(a: &Robot, b: &Robot, what: &str) {
    for (k, (la, lb)) in a.links().iter().zip(b.links()).enumerate() {
        let link = k + 1;
        assert_eq!(la.joint, lb.joint, "{what} link {link}: joint");
        let close = |x: f64, y: f64| (x - y).abs() <= TOL * x.abs().max(1.0);
        for (field, x, y) in [
            ("theta", la.theta, lb.theta),
            ("d", la.d, lb.d),
            ("a", la.a, lb.a),
            ("alpha", la.alpha, lb.alpha),
            ("mass", la.mass, lb.mass),
            ("gear_ratio", la.motor.gear_ratio, lb.motor.gear_ratio),
            ("km", la.motor.km, lb.motor.km),
            ("kb", la.motor.kb, lb.motor.kb),
            ("jm", la.motor.jm, lb.motor.jm),
            ("bm", la.motor.bm, lb.motor.bm),
            ("resistance", la.motor.resistance, lb.motor.resistance),
            ("v_max", la.motor.v_max, lb.motor.v_max),
            ("i_max", la.motor.i_max, lb.motor.i_max),
            ("coulomb", la.motor.coulomb, lb.motor.coulomb),
        ] {
            assert!(close(x, y), "{what} link {link}: {field} {x} vs {y}");
        }
        assert_eq!(
            la.motor.current_rate_max, lb.motor.current_rate_max,
            "{what} link {link}: current_rate_max"
        );
        assert!((la.com - lb.com).amax() <= TOL, "{what} link {link}: com");
        assert!(
            (la.inertia - lb.inertia).amax() <= TOL,
            "{what} link {link}: inertia {} vs {}",
            la.inertia,
            lb.inertia
        );
        assert_eq!(la.limits, lb.limits, "{what} link {link}: limits");
    }
}

#[test]
fn every_asset_loads_as_its_preset() {
    for name in presets::NAMES {
        let path = assets_dir().join(format!("{name}.json"));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let loaded = robot_from_json(&text).unwrap_or_else(|e| panic!("{name}.json: {e}"));
        let preset = presets::by_name(name).unwrap();
        assert_same_dynamics(&loaded, &preset, name);
        assert_same_parameters(&loaded, &preset, name);
        // With serde_json's float_roundtrip the file's decimals give the preset's f64s exactly.
        assert_eq!(loaded, preset, "{name}");
    }
}

#[test]
fn every_asset_file_is_a_preset() {
    let mut files: Vec<String> = std::fs::read_dir(assets_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut names: Vec<String> = presets::NAMES.iter().map(|s| s.to_string()).collect();
    names.sort();
    assert_eq!(files, names);
}

#[test]
fn the_scara_assets_use_boxes() {
    for name in ["scara-horizontal", "scara-vertical", "planar-2r"] {
        let text = std::fs::read_to_string(assets_dir().join(format!("{name}.json"))).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        for link in v["links"].as_array().unwrap() {
            assert!(link.get("box").is_some(), "{name}: {link}");
            assert!(link.get("inertia").is_none(), "{name}: {link}");
        }
    }
}

#[test]
fn every_preset_round_trips() {
    for name in presets::NAMES {
        let preset = presets::by_name(name).unwrap();
        let text = robot_to_json(&preset);
        let back = robot_from_json(&text).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(back, preset, "{name}");
        assert_same_dynamics(&back, &preset, name);
        // Writing again gives the same text.
        assert_eq!(robot_to_json(&back), text, "{name}");
    }
}

// ---- Bad files -----------------------------------------------------------------------------

/// A valid two-link robot: link 1 with a full tensor and limits, link 2 with a box.
fn base() -> Value {
    let motor = json!({
        "gear_ratio": 1, "km": 0.56, "kb": 0.56, "jm": 0, "bm": 0.1, "resistance": 0.12,
        "v_max": 24, "i_max": 20, "coulomb": 0.03
    });
    json!({
        "name": "test-arm",
        "gravity": [0, 0, -9.8],
        "links": [
            {
                "joint": "revolute", "theta": 0, "d": 0, "a": 0.6, "alpha": 0,
                "mass": 0.2, "com": [-0.3, 0, 0],
                "inertia": [[0.001, 0, 0], [0, 0.006, 0], [0, 0, 0.006]],
                "motor": motor.clone(),
                "limits": { "min": -3, "max": 3 }
            },
            {
                "joint": "prismatic", "a": 0.4,
                "mass": 0.2, "com": [-0.2, 0, 0], "box": [0.4, 0.04, 0.04],
                "motor": motor
            }
        ]
    })
}

/// Loads `v` as written by serde_json's pretty printer (several lines, as people write them).
fn load(v: &Value) -> Result<Robot, ModelError> {
    robot_from_json(&serde_json::to_string_pretty(v).unwrap())
}

/// The base with one change at `link` (1-based) made by `f`.
fn with_link(link: usize, f: impl FnOnce(&mut serde_json::Map<String, Value>)) -> Value {
    let mut v = base();
    f(v["links"][link - 1].as_object_mut().unwrap());
    v
}

/// Rejects `v` and checks the message names every one of `words`.
fn rejected(v: &Value, words: &[&str]) -> ModelError {
    let e = load(v).expect_err("the file must be rejected");
    let msg = e.to_string();
    assert!(!msg.is_empty());
    assert!(!msg.contains('\n'), "one line: {msg:?}");
    for w in words {
        assert!(msg.contains(w), "message {msg:?} does not name {w:?}");
    }
    e
}

#[test]
fn the_base_is_valid() {
    let r = load(&base()).unwrap();
    assert_eq!(r.dof(), 2);
    assert_eq!(r.links()[0].limits.unwrap().max, 3.0);
}

#[test]
fn unknown_top_level_key() {
    let mut v = base();
    v["colour"] = json!("red");
    let e = rejected(&v, &["colour", "unknown field"]);
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
}

#[test]
fn unknown_link_key() {
    let v = with_link(2, |l| {
        l.insert("lenght".into(), json!(0.4));
    });
    let e = rejected(&v, &["link 2", "lenght", "unknown field"]);
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
}

#[test]
fn unknown_motor_key() {
    let v = with_link(1, |l| {
        l["motor"]
            .as_object_mut()
            .unwrap()
            .insert("torque_constant".into(), json!(0.5));
    });
    let e = rejected(&v, &["link 1", "motor", "torque_constant", "unknown field"]);
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
}

#[test]
fn unknown_limits_key() {
    let v = with_link(1, |l| {
        l["limits"]
            .as_object_mut()
            .unwrap()
            .insert("mid".into(), json!(0));
    });
    let e = rejected(&v, &["link 1", "limits", "mid"]);
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
}

/// JSON has no NaN or infinity; a literal too large for f64 (1e999) is rejected by serde_json
/// ("number out of range") rather than read as infinity, and the message says where.
#[test]
fn huge_literal_is_rejected_not_infinite() {
    let text = serde_json::to_string_pretty(&base()).unwrap().replacen(
        "\"mass\": 0.2",
        "\"mass\": 1e999",
        1,
    );
    assert!(text.contains("1e999"));
    let e = robot_from_json(&text).unwrap_err();
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
    let msg = e.to_string();
    for w in ["link 1", "mass", "out of range", "line"] {
        assert!(msg.contains(w), "{msg:?} does not name {w:?}");
    }

    let text = serde_json::to_string_pretty(&base())
        .unwrap()
        .replacen("\"bm\": 0.1", "\"bm\": -1e999", 2)
        .replacen("\"bm\": -1e999", "\"bm\": 0.1", 1);
    let msg = robot_from_json(&text).unwrap_err().to_string();
    for w in ["link 2", "motor.bm", "out of range"] {
        assert!(msg.contains(w), "{msg:?} does not name {w:?}");
    }

    // The literal NaN is not JSON at all.
    let text = serde_json::to_string(&base())
        .unwrap()
        .replacen("-9.8", "NaN", 1);
    let e = robot_from_json(&text).unwrap_err();
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
    assert!(e.to_string().contains("gravity"), "{e}");
}

/// Non-finite numbers can only come through the Rust API; Robot::new names the field.
#[test]
fn non_finite_through_the_api() {
    let r = load(&base()).unwrap();
    let mut link = r.links()[1].clone();
    link.mass = f64::INFINITY;
    let e = r.with_link(1, link).unwrap_err();
    assert!(
        matches!(&e, ModelError::NonFinite { field } if field == "link 2 mass"),
        "{e:?}"
    );
    assert!(e.to_string().contains("link 2 mass"));
    let e = r
        .with_gravity(nalgebra::Vector3::new(0.0, f64::NAN, 0.0))
        .unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e:?}");
    assert!(e.to_string().contains("gravity"));
}

#[test]
fn mass_zero_and_negative() {
    for (link, mass) in [(1, 0.0), (2, 0.0), (1, -0.2), (2, -1.0)] {
        let v = with_link(link, |l| {
            l["mass"] = json!(mass);
        });
        let e = rejected(&v, &[&format!("link {link}"), "mass"]);
        assert!(
            matches!(e, ModelError::NonPositiveMass { link: l, mass: m } if l == link && m == mass),
            "{e:?}"
        );
    }
}

#[test]
fn non_symmetric_tensor() {
    let v = with_link(1, |l| {
        l["inertia"] = json!([[0.001, 0.0001, 0], [0, 0.006, 0], [0, 0, 0.006]]);
    });
    let e = rejected(&v, &["link 1", "inertia", "symmetric"]);
    assert!(
        matches!(
            e,
            ModelError::InertiaNotSymmetric {
                link: 1,
                row: 1,
                col: 2
            }
        ),
        "{e:?}"
    );
}

#[test]
fn tensor_with_a_negative_eigenvalue() {
    let v = with_link(1, |l| {
        l["inertia"] = json!([[0.004, 0, 0], [0, 0.006, 0], [0, 0, -0.001]]);
    });
    let e = rejected(&v, &["link 1", "inertia", "positive semi-definite"]);
    assert!(
        matches!(e, ModelError::InertiaNotPositiveSemiDefinite { link: 1, min_moment } if min_moment < 0.0),
        "{e:?}"
    );
    // Positive diagonal, but not positive semi-definite (eigenvalues 0.006 +- 0.01).
    let v = with_link(1, |l| {
        l["inertia"] = json!([[0.006, 0.01, 0], [0.01, 0.006, 0], [0, 0, 0.006]]);
    });
    let e = rejected(&v, &["link 1", "inertia"]);
    assert!(
        matches!(
            e,
            ModelError::InertiaNotPositiveSemiDefinite { link: 1, .. }
        ),
        "{e:?}"
    );
}

#[test]
fn tensor_breaking_the_triangle_inequality() {
    let v = with_link(1, |l| {
        l["inertia"] = json!([[1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]);
    });
    let e = rejected(&v, &["link 1", "inertia", "triangle inequality"]);
    assert!(
        matches!(e, ModelError::InertiaTriangleInequality { link: 1, .. }),
        "{e:?}"
    );
}

#[test]
fn both_inertia_and_box() {
    let v = with_link(1, |l| {
        l.insert("box".into(), json!([0.6, 0.04, 0.04]));
    });
    let e = rejected(&v, &["link 1", "inertia", "box"]);
    assert_eq!(e, ModelError::InertiaSpec { link: 1 });
}

#[test]
fn neither_inertia_nor_box() {
    let v = with_link(2, |l| {
        l.remove("box");
    });
    let e = rejected(&v, &["link 2", "inertia", "box"]);
    assert_eq!(e, ModelError::InertiaSpec { link: 2 });
}

#[test]
fn box_with_a_non_positive_size() {
    for size in [json!([0.4, 0, 0.04]), json!([-0.4, 0.04, 0.04])] {
        let v = with_link(2, |l| {
            l["box"] = size.clone();
        });
        let e = rejected(&v, &["link 2", "box"]);
        assert!(
            matches!(e, ModelError::NonPositiveBox { link: 2, .. }),
            "{e:?}"
        );
    }
}

#[test]
fn resistance_zero() {
    let v = with_link(2, |l| {
        l["motor"]["resistance"] = json!(0);
    });
    let e = rejected(&v, &["link 2", "motor", "resistance"]);
    assert!(
        matches!(
            e,
            ModelError::BadMotor {
                link: 2,
                field: "resistance",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn negative_km() {
    let v = with_link(1, |l| {
        l["motor"]["km"] = json!(-0.56);
    });
    let e = rejected(&v, &["link 1", "motor", "km"]);
    assert!(
        matches!(e, ModelError::BadMotor { link: 1, field: "km", value, .. } if value == -0.56),
        "{e:?}"
    );
}

#[test]
fn limits_min_above_max() {
    let v = with_link(1, |l| {
        l["limits"] = json!({ "min": 1.0, "max": -1.0 });
    });
    let e = rejected(&v, &["link 1", "limits", "min", "max"]);
    assert_eq!(
        e,
        ModelError::BadLimits {
            link: 1,
            min: 1.0,
            max: -1.0
        }
    );
}

#[test]
fn no_links() {
    let mut v = base();
    v["links"] = json!([]);
    let e = rejected(&v, &["no links"]);
    assert_eq!(e, ModelError::NoLinks);
}

#[test]
fn wrong_type_string_where_number() {
    let v = with_link(2, |l| {
        l["mass"] = json!("0.2");
    });
    let e = rejected(&v, &["link 2", "mass", "invalid type", "line"]);
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");

    let v = with_link(1, |l| {
        l["motor"]["v_max"] = json!("24 V");
    });
    let e = rejected(&v, &["link 1", "motor.v_max", "invalid type"]);
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");

    let v = with_link(1, |l| {
        l["inertia"][2][1] = json!("x");
    });
    rejected(&v, &["link 1", "inertia[2][1]", "invalid type"]);

    let mut v = base();
    v["gravity"][1] = json!(null);
    rejected(&v, &["gravity[1]", "invalid type"]);
}

#[test]
fn wrong_shapes_and_names() {
    // A vector of the wrong length.
    let v = with_link(2, |l| {
        l["com"] = json!([0, 0]);
    });
    rejected(&v, &["link 2", "com", "length"]);
    // An unknown joint type.
    let v = with_link(1, |l| {
        l["joint"] = json!("spherical");
    });
    rejected(&v, &["link 1", "joint", "spherical"]);
    // A link without a motor gets an ideal torque actuator, and is written back without one.
    let v = with_link(2, |l| {
        l.remove("motor");
    });
    let ideal = load(&v).unwrap();
    assert_eq!(ideal.links()[1].motor, idlab_core::Motor::IDEAL);
    assert_ne!(ideal.links()[0].motor, idlab_core::Motor::IDEAL);
    let text = robot_to_json(&ideal);
    let written: Value = serde_json::from_str(&text).unwrap();
    assert!(written["links"][1].get("motor").is_none(), "{text}");
    assert_eq!(robot_from_json(&text).unwrap(), ideal);
    // A missing required field names the link and the field.
    let v = with_link(1, |l| {
        l["motor"].as_object_mut().unwrap().remove("resistance");
    });
    rejected(&v, &["link 1", "motor", "resistance", "missing"]);
    // Not JSON at all.
    let e = robot_from_json("{ \"name\": ").unwrap_err();
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
}

#[test]
fn keys_inside_strings_do_not_confuse_the_location() {
    // Brackets, commas, colons and escaped quotes inside a string are not structure.
    let mut v = base();
    v["name"] = json!("arm [v2], \"big\": {x}");
    v["links"][1]["motor"]["km"] = json!("abc");
    let e = rejected(&v, &["link 2", "motor.km", "invalid type"]);
    assert!(matches!(e, ModelError::Json { .. }), "{e:?}");
    // All on one line too.
    let msg = robot_from_json(&serde_json::to_string(&v).unwrap())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("link 2 motor.km"), "{msg}");
}

/// The ```json block tagged `tag` in the repository's `docs/file-formats.md`.
fn documented_example(tag: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/file-formats.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let fence = format!("```json {tag}\n");
    let start = text
        .find(&fence)
        .unwrap_or_else(|| panic!("no {fence:?} block"))
        + fence.len();
    let len = text[start..].find("```").unwrap();
    text[start..start + len].to_string()
}

#[test]
fn the_documented_robot_file_loads_and_means_what_the_table_says() {
    let robot = robot_from_json(&documented_example("robot")).unwrap();
    assert_eq!(robot.name(), "two-link planar arm");
    assert_eq!(robot.dof(), 2);
    let (l1, l2) = (&robot.links()[0], &robot.links()[1]);
    // Link 1 gives a box, link 2 its tensor: the same 1 x 0.05 x 0.05 m rod of 1 kg.
    let rod = idlab_core::box_inertia(1.0, [1.0, 0.05, 0.05]);
    assert!((l1.inertia - rod).norm() < 1e-15);
    assert!((l2.inertia - rod).norm() < 1e-4);
    assert_eq!(l1.limits.map(|l| (l.min, l.max)), Some((-3.0, 3.0)));
    assert_eq!(l2.motor.coulomb, 0.05);
    assert_eq!(l1.motor.jm, 0.0, "jm defaults to 0");
    let mut ws = Workspace::new(&robot);
    forward_kinematics(&robot, &mut ws, &[0.0, 0.0]);
    assert!((ws.tool_position().x - 2.0).abs() < 1e-12, "a = 1 m each");
}
