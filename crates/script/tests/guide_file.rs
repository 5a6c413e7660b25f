//! The guide file: the example in docs/file-formats.md reads, and grades with its own
//! thresholds (a stricter one fails the shipped solution); the shipped solution passes the
//! shipped guide; the starting point fails step 2.
#![allow(clippy::unwrap_used)]

use idlab_script::check::{run_guide_with, CheckResult, GuideScripts, Source};
use idlab_script::guide::Guide;

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn grade(guide: &Guide, control: &str) -> Vec<CheckResult> {
    let text = read(&format!("assets/scripts/{control}"));
    let gravity = read("assets/scripts/gravity.rhai");
    run_guide_with(
        guide,
        &GuideScripts {
            control: Source {
                name: control,
                text: &text,
            },
            gravity: Some(Source {
                name: "gravity.rhai",
                text: &gravity,
            }),
        },
    )
    .unwrap()
}

/// The ```json guide block of docs/file-formats.md.
fn documented() -> String {
    let doc = read("docs/file-formats.md");
    let start = doc.find("```json guide\n").unwrap() + "```json guide\n".len();
    doc[start..][..doc[start..].find("```").unwrap()].to_string()
}

#[test]
fn the_documented_guide_reads_and_its_stricter_thresholds_fail_the_solution() {
    let guide = Guide::from_json(&documented()).unwrap();
    let results = grade(&guide, "computed_torque.rhai");
    let ids: Vec<&str> = results.iter().map(|r| r.id).collect();
    assert_eq!(
        ids,
        ["2c-set-point", "2d-critical-damping"],
        "the guide's checks only"
    );
    let shipped = grade(&Guide::lab(), "computed_torque.rhai");
    let same = |id: &str| shipped.iter().find(|r| r.id == id).unwrap().clone();
    // The shipped solution's set-point error (about 0.014 deg over the last second at 40 ms)
    // passes the shipped 0.1 deg and fails the documented 0.01 deg: the same number.
    let (strict, default) = (&results[0], same("2c-set-point"));
    assert_eq!(strict.threshold, 0.01);
    assert_eq!(strict.measured, default.measured);
    assert!(default.passed && !strict.passed, "{strict:?}");
    let m = strict.measured.unwrap();
    assert!(m > 0.01 && m < 0.1, "{m}");
    // The guide's own name for a check replaces the check's wording.
    assert_eq!(results[1].name, "e(0.5 s)/e(0) within 0.01 of 0.287");
    let (d_strict, d_default) = (&results[1], same("2d-critical-damping"));
    assert_eq!(d_strict.measured, d_default.measured);
    assert_eq!(d_strict.passed, d_strict.measured.unwrap() <= 0.01);
    // A threshold below what the solution measures fails it, and only that check.
    let below = documented().replace(
        "\"threshold\": 0.01,\n",
        &format!("\"threshold\": {},\n", d_strict.measured.unwrap() / 2.0),
    );
    let again = grade(&Guide::from_json(&below).unwrap(), "computed_torque.rhai");
    assert!(!again[1].passed, "{:?}", again[1]);
    let loose = documented().replace("\"threshold\": 0.01 }", "\"threshold\": 0.1 }");
    let loose = grade(&Guide::from_json(&loose).unwrap(), "computed_torque.rhai");
    assert!(loose[0].passed, "{:?}", loose[0]);
}

#[test]
fn the_shipped_guide_passes_the_solution_and_fails_the_starting_point_at_step_2() {
    let guide = Guide::lab();
    let results = grade(&guide, "computed_torque.rhai");
    assert_eq!(results.len(), 13);
    assert!(results.iter().all(|r| r.passed), "{results:#?}");
    let start = grade(&guide, "starting_point.rhai");
    let set_point = start.iter().find(|r| r.id == "2c-set-point").unwrap();
    assert!(
        !set_point.passed && set_point.measured.unwrap() > 1.0,
        "{set_point:?}"
    );
}
