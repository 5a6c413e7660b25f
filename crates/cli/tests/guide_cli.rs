//! `idlab check --guide`: a guide file's thresholds grade the script (a stricter one fails the
//! shipped solution at that check), a refused guide file exits 2 naming the field's path, and
//! the shipped guide is the default.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use serde_json::Value;

fn shipped(path: &str) -> String {
    format!("{}/../../assets/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn check_json(extra: &[&str]) -> (Option<i32>, Value) {
    let solution = shipped("scripts/computed_torque.rhai");
    let gravity = shipped("scripts/gravity.rhai");
    let mut args = vec![
        "check",
        "--script",
        solution.as_str(),
        "--gravity-script",
        gravity.as_str(),
        "--json",
    ];
    args.extend_from_slice(extra);
    let out = idlab(&args);
    let stdout = String::from_utf8(out.stdout).unwrap();
    (
        out.status.code(),
        serde_json::from_str(stdout.trim()).unwrap(),
    )
}

const STRICT: &str = r#"{"title": "strict", "steps": [
  {"title": "2", "do": "ID on", "watch": "",
   "checks": [{"check": "2d-overshoot"}, {"check": "4-horizontal-gives-way", "threshold": 20.0}]}]}"#;

#[test]
fn a_stricter_guide_fails_the_solution_at_that_check_only() {
    let guide = TempFile::new("strict.json", STRICT);
    let (code, v) = check_json(&["--guide", guide.path()]);
    assert_eq!(code, Some(1), "{v}");
    let checks = v["checks"].as_array().unwrap();
    let ids: Vec<&str> = checks.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(
        ids,
        ["2d-overshoot", "4-horizontal-gives-way"],
        "the guide's checks, its order"
    );
    assert_eq!(checks[0]["passed"], true);
    assert_eq!(checks[1]["passed"], false);
    assert_eq!(checks[1]["threshold"], 20.0);
    // The same measured number as with the shipped guide, which passes it.
    let (code, default) = check_json(&[]);
    assert_eq!(code, Some(0), "{default}");
    let same = default["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "4-horizontal-gives-way")
        .unwrap()
        .clone();
    assert_eq!(same["measured"], checks[1]["measured"]);
    assert_eq!(same["passed"], true);
    assert_eq!(same["threshold"], 2.0);
}

#[test]
fn the_shipped_guide_file_given_is_the_default() {
    let (_, given) = check_json(&["--guide", &shipped("guides/simtwo-lab.json")]);
    let (_, default) = check_json(&[]);
    assert_eq!(given, default);
}

#[test]
fn a_malformed_guide_exits_2_naming_the_field() {
    for (text, path) in [
        (STRICT.replace("20.0", "-2"), "steps[0].checks[1].threshold"),
        (
            STRICT.replace("2d-overshoot", "2d-overshot"),
            "steps[0].checks[0].check",
        ),
        (STRICT.replace("\"watch\": \"\",", ""), "steps[0]"),
        (String::from("[]"), "JSON array"),
        (STRICT[..40].to_string(), "EOF"),
    ] {
        let guide = TempFile::new("bad-guide.json", &text);
        let solution = shipped("scripts/computed_torque.rhai");
        let line = bad(&["check", "--script", &solution, "--guide", guide.path()]);
        assert!(
            line.starts_with(&format!("idlab: --guide {}: guide file: ", guide.path())),
            "{line}"
        );
        assert!(line.contains(path), "{path}: {line}");
    }
    let missing = bad(&[
        "check",
        "--script",
        &shipped("scripts/gravity.rhai"),
        "--guide",
        "/no/such.json",
    ]);
    assert!(missing.contains("--guide /no/such.json"), "{missing}");
}

/// Every output names the seed and the conditions it drew: the markdown table's header line
/// and the JSON's `seed` and `conditions` agree, and another seed draws other conditions.
#[test]
fn the_seed_and_its_conditions_are_in_every_output() {
    let solution = shipped("scripts/computed_torque.rhai");
    let markdown = |seed: &str| {
        let out = idlab(&["check", "--script", solution.as_str(), "--seed", seed]);
        String::from_utf8(out.stdout).unwrap()
    };
    let (_, json) = check_json(&["--seed", "7"]);
    assert_eq!(json["seed"], 7);
    let conditions = json["conditions"].as_str().unwrap();
    assert!(conditions.starts_with("seed 7: "), "{conditions}");
    let text = markdown("7");
    assert!(
        text.contains(&format!("Conditions, {conditions}.")),
        "{text}"
    );
    assert!(!markdown("8").contains(conditions));
}
