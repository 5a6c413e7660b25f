//! The guide file: the shipped one reads as the seed's four steps; bad files are refused with
//! the field's path.
#![allow(clippy::unwrap_used)]

use super::*;
use crate::check::catalogue::MEASURES;

fn refused(text: &str) -> GuideError {
    Guide::from_json(text).unwrap_err()
}

const ONE_STEP: &str = r#"{"title": "t", "steps": [{"title": "s", "do": "d", "watch": "w",
  "checks": [{"check": "2c-set-point", "threshold": 0.05}]}]}"#;

#[test]
fn the_shipped_guide_has_the_seeds_four_steps_and_every_check_once() {
    let g = Guide::from_json(LAB_GUIDE_JSON).unwrap();
    assert_eq!(g, Guide::lab());
    let titles: Vec<&str> = g.steps.iter().map(|s| s.title.as_str()).collect();
    assert_eq!(titles.len(), 4);
    for (title, word) in titles
        .iter()
        .zip(["Analyse", "Horizontal", "Vertical", "Gravity"])
    {
        assert!(title.contains(word), "{title}");
    }
    assert!(g.steps[0].checks.is_empty());
    let ids: Vec<&str> = g.checks().map(|(_, c)| c.measure.id).collect();
    let all: Vec<&str> = MEASURES.iter().map(|m| m.id).collect();
    assert_eq!(
        ids, all,
        "the shipped guide grades every check, in the catalogue's order"
    );
    // Its thresholds are the checks' defaults, so `idlab check` keeps its numbers.
    for (_, c) in g.checks() {
        assert_eq!(c.threshold(), c.measure.threshold, "{}", c.measure.id);
    }
    for (i, _) in g.checks() {
        assert!((1..4).contains(&i));
    }
}

#[test]
fn a_guide_sets_its_own_thresholds_and_names() {
    let g = Guide::from_json(ONE_STEP).unwrap();
    let c = &g.steps[0].checks[0];
    assert_eq!(c.threshold(), Some(0.05));
    assert!(c.label().contains("0.05"), "{}", c.label());
    let named = ONE_STEP.replace("\"threshold\"", "\"name\": \"mine\", \"threshold\"");
    assert_eq!(
        Guide::from_json(&named).unwrap().steps[0].checks[0].label(),
        "mine"
    );
}

#[test]
fn bad_fields_are_refused_with_their_path() {
    let cases: [(String, &str, &str); 9] = [
        (
            ONE_STEP.replace("0.05", "-1"),
            "steps[0].checks[0].threshold",
            "> 0",
        ),
        (
            ONE_STEP.replace("0.05", "\"0.1\""),
            "steps[0].checks[0].threshold",
            "invalid type",
        ),
        (
            ONE_STEP.replace("2c-set-point", "2z"),
            "steps[0].checks[0].check",
            "3d-overshoot",
        ),
        (
            ONE_STEP.replace("\"watch\"", "\"wacth\""),
            "steps[0].wacth",
            "unknown field",
        ),
        (
            ONE_STEP.replace("\"title\": \"s\"", "\"title\": \" \""),
            "steps[0].title",
            "empty",
        ),
        (
            ONE_STEP.replace(
                "{\"check\": \"2c-set-point\", \"threshold\": 0.05}",
                "[\"2c-set-point\", 0.05]",
            ),
            "steps[0].checks[0]",
            "an array where an object",
        ),
        (
            ONE_STEP.replace(
                "\"threshold\": 0.05",
                "\"threshold\": 0.05}, {\"check\": \"2c-set-point\"",
            ),
            "steps[0].checks[1].check",
            "already graded at steps[0].checks[0]",
        ),
        (
            ONE_STEP.replace(
                "2c-set-point\", \"threshold\": 0.05",
                "3e-beats-pid\", \"threshold\": 1",
            ),
            "steps[0].checks[0].threshold",
            "takes none",
        ),
        (
            String::from(r#"{"title": "t", "steps": []}"#),
            "steps",
            "at least one step",
        ),
    ];
    for (text, path, says) in cases {
        let e = refused(&text);
        assert_eq!(e.path, path, "{e}\n{text}");
        let shown = e.to_string();
        assert!(
            shown.starts_with(&format!("guide file: {path}: ")),
            "{shown}"
        );
        assert!(shown.contains(says), "{shown}");
    }
}

#[test]
fn broken_files_are_refused_not_panicked_on() {
    assert!(refused("[1, 2]").message.contains("JSON array"));
    assert!(refused("").to_string().starts_with("guide file: "));
    assert!(refused("{\"title\": \"t\", \"steps\": [")
        .to_string()
        .contains("EOF"));
    assert!(refused("{\"steps\": []}").message.contains("title"));
    // Every cut of the shipped file is either a guide or an error, never a panic.
    for cut in (0..LAB_GUIDE_JSON.len()).step_by(97) {
        if let Some(part) = LAB_GUIDE_JSON.get(..cut) {
            assert!(Guide::from_json(part).is_err(), "{cut}");
        }
    }
    assert!(
        Guide::from_json(&format!("\u{feff}{ONE_STEP}")).is_ok(),
        "a BOM is ignored"
    );
}
