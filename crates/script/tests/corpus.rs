//! The grader's own test: a corpus of control laws (`tests/laws/`), each wrong one with the
//! checks it must fail and the mistake its diagnosis must name, each right one written its
//! own way, graded at the default seed and at two others.
//!
//! Every law's header says what it is:
//! ```text
//! // law: wrong
//! // mistake: gravity-missing
//! // fails: 2c-set-point, 3c-set-point
//! // wrong-in: both
//! ```
//! or `// law: right`. A wrong law must fail every check it lists, every inverse-dynamics
//! check it fails must carry a hint naming its mistake, and a law wrong in both orientations
//! must fail a check of step 2 (the student learns it there) and one of step 3. A right law
//! must pass every check.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use idlab_script::check::{grade, GuideScripts, Source, DEFAULT_SEED};
use idlab_script::guide::Guide;

/// The seeds every law is graded at.
const SEEDS: [u64; 3] = [DEFAULT_SEED, 7, 123_456];

#[derive(Debug)]
struct Law {
    file: String,
    text: String,
    right: bool,
    mistake: Option<String>,
    fails: Vec<String>,
    wrong_in: Option<String>,
}

fn field<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    text.lines()
        .take_while(|l| l.starts_with("//"))
        .find_map(|l| l.strip_prefix(&format!("// {key}:")))
        .map(str::trim)
}

fn laws() -> Vec<Law> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/laws");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            let file = p.file_name().unwrap().to_string_lossy().into_owned();
            let kind = field(&text, "law").unwrap_or_else(|| panic!("{file}: no // law:"));
            assert!(kind == "right" || kind == "wrong", "{file}: law {kind:?}");
            let list = |key| {
                field(&text, key)
                    .map(|v| v.split(',').map(|s| s.trim().to_string()).collect())
                    .unwrap_or_default()
            };
            Law {
                right: kind == "right",
                mistake: field(&text, "mistake").map(str::to_string),
                fails: list("fails"),
                wrong_in: field(&text, "wrong-in").map(str::to_string),
                file,
                text,
            }
        })
        .collect()
}

fn gravity() -> String {
    let path = format!(
        "{}/../../assets/scripts/gravity.rhai",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).unwrap()
}

/// What is wrong with one law's grade at one seed, if anything.
fn judge(law: &Law, seed: u64, gravity: &str) -> Vec<String> {
    let report = grade(
        &Guide::lab(),
        &GuideScripts {
            control: Source {
                name: &law.file,
                text: &law.text,
            },
            gravity: Some(Source {
                name: "gravity.rhai",
                text: gravity,
            }),
        },
        seed,
    )
    .unwrap_or_else(|e| panic!("{}: {e}", law.file));
    let at = |what: String| format!("{} (seed {seed}): {what}", law.file);
    let failed: Vec<_> = report.results.iter().filter(|r| !r.passed).collect();
    let mut problems = Vec::new();
    if law.right {
        for r in &failed {
            problems.push(at(format!("a right law fails {}: {}", r.id, r.note)));
        }
        return problems;
    }
    let mistake = law.mistake.as_deref().unwrap_or("?");
    for id in &law.fails {
        match report.results.iter().find(|r| r.id == id) {
            Some(r) if r.passed => problems.push(at(format!("passes {id}, which it must fail"))),
            Some(_) => {}
            None => problems.push(at(format!("{id} is not graded"))),
        }
    }
    for r in failed.iter().filter(|r| r.step != "4") {
        let named = r.hint.as_ref().and_then(|h| h.cause).map(|c| c.id());
        if named != Some(mistake) {
            problems.push(at(format!(
                "{} names {named:?}, not {mistake}: {:?}",
                r.id,
                r.hint.as_ref().map(|h| &h.text)
            )));
        }
    }
    let fails_step = |p: char| failed.iter().any(|r| r.step.starts_with(p));
    match law.wrong_in.as_deref() {
        Some("both") if !(fails_step('2') && fails_step('3')) => problems.push(at(String::from(
            "wrong in both orientations, but not failed at both steps 2 and 3",
        ))),
        Some("horizontal") if !fails_step('2') => problems.push(at(String::from(
            "wrong horizontal, but no step-2 check fails",
        ))),
        Some("vertical") if !fails_step('3') => problems.push(at(String::from(
            "wrong vertical, but no step-3 check fails",
        ))),
        Some("both" | "horizontal" | "vertical") => {}
        other => problems.push(at(format!("wrong-in {other:?}"))),
    }
    problems
}

#[test]
fn every_wrong_law_fails_with_its_mistake_named_and_every_right_law_passes() {
    let laws = laws();
    let wrong = laws.iter().filter(|l| !l.right).count();
    let right = laws.len() - wrong;
    assert!(
        wrong >= 25 && right >= 6,
        "{wrong} wrong, {right} right laws"
    );
    let gravity = gravity();
    let jobs: Vec<(&Law, u64)> = laws.iter().flat_map(|l| SEEDS.map(|s| (l, s))).collect();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let chunk = jobs.len().div_ceil(threads);
    let problems: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .chunks(chunk)
            .map(|part| {
                let gravity = &gravity;
                scope.spawn(move || {
                    part.iter()
                        .flat_map(|(law, seed)| judge(law, *seed, gravity))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// The corpus names every mistake the issue lists, so none of them can fall out of it.
#[test]
fn the_corpus_holds_every_listed_mistake() {
    let laws = laws();
    for mistake in [
        "inertia-missing",
        "coriolis-missing",
        "damping-missing",
        "gravity-missing",
        "gravity-sign",
        "error-sign",
        "coriolis-sign",
        "k1-wn",
        "k0-wn",
        "k0-2wn",
        "gains-fixed",
        "gains-joint1",
        "inertia-inverse",
        "coriolis-transposed",
        "gravity-orientation",
        "k1-zero",
        "pd-gravity",
        "outer-loop-missing",
        "zero-torque",
        "time-special-cased",
        "reference-special-cased",
        "gains-cached",
    ] {
        assert!(
            laws.iter().any(|l| l.mistake.as_deref() == Some(mistake)),
            "no law of {mistake}"
        );
    }
}
