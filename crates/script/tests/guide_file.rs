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
fn the_documented_guide_reads_its_thresholds_and_names_apply_and_grade_the_same_numbers() {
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
    // The same measurement under either guide; the solution is computed torque, so it passes
    // the stricter 0.01 too (each reading is the law's distance from computed torque's own run).
    for (strict, id) in results.iter().zip(["2c-set-point", "2d-critical-damping"]) {
        let default = same(id);
        assert_eq!(strict.threshold, 0.01);
        assert_eq!(strict.measured, default.measured);
        assert!(strict.passed && default.passed, "{strict:?}");
    }
    // The guide's own name for a check replaces the check's wording.
    assert_eq!(
        results[1].name,
        "every joint within 0.01 of its step of the ideal transient"
    );
    // A law that the shipped thresholds fail by a little passes a loose guide: the threshold
    // is the guide's.
    let law = read("crates/script/tests/laws/coriolis-missing.rhai");
    let graded = |g: &Guide| {
        run_guide_with(
            g,
            &GuideScripts {
                control: Source {
                    name: "coriolis-missing.rhai",
                    text: &law,
                },
                gravity: None,
            },
        )
        .unwrap()
    };
    let strict = graded(&guide);
    assert!(!strict[1].passed, "{:?}", strict[1]);
    let m = strict[1].measured.unwrap();
    let loose = documented().replace(
        "\"threshold\": 0.01,\n",
        &format!("\"threshold\": {},\n", m * 2.0),
    );
    let loose = graded(&Guide::from_json(&loose).unwrap());
    assert!(loose[1].passed, "{:?}", loose[1]);
    assert_eq!(loose[1].measured, strict[1].measured);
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
