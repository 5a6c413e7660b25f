//! `idlab check --format gradescope` follows Gradescope's autograder results.json
//! specification (every field's name and JSON type), and `idlab grade` grades a folder of
//! submissions, good, wrong and hostile, into one results.json per student and a gradebook.csv,
//! grading nothing twice when started again.
#![allow(clippy::unwrap_used)]

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::*;
use serde_json::Value;

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

const SOLUTION: &str = "assets/scripts/computed_torque.rhai";
const GRAVITY: &str = "assets/scripts/gravity.rhai";
const GRAVITY_MISSING: &str = "crates/script/tests/laws/gravity-missing.rhai";
const DAMPING_SIGN: &str = "crates/script/tests/laws/damping-sign.rhai";

/// The top-level fields of results.json the specification names.
const TOP_FIELDS: [&str; 11] = [
    "score",
    "execution_time",
    "output",
    "output_format",
    "test_output_format",
    "test_name_format",
    "visibility",
    "stdout_visibility",
    "extra_data",
    "tests",
    "leaderboard",
];
/// The fields of one test the specification names.
const TEST_FIELDS: [&str; 11] = [
    "score",
    "max_score",
    "status",
    "name",
    "name_format",
    "number",
    "output",
    "output_format",
    "tags",
    "visibility",
    "extra_data",
];
const VISIBILITIES: [&str; 4] = ["visible", "hidden", "after_due_date", "after_published"];

/// Checks `v` against the specification: every field a known one of the right JSON type, the
/// score the passed tests' points. Returns the tests.
fn assert_gradescope(v: &Value) -> Vec<Value> {
    let top = v
        .as_object()
        .unwrap_or_else(|| panic!("not an object: {v}"));
    for key in top.keys() {
        assert!(TOP_FIELDS.contains(&key.as_str()), "unknown field {key}");
    }
    assert!(top["score"].is_number(), "score: {}", top["score"]);
    assert!(top["execution_time"].is_number());
    assert!(top["execution_time"].as_f64().unwrap() >= 0.0);
    assert!(top["output"].is_string());
    assert!(VISIBILITIES.contains(&top["visibility"].as_str().unwrap()));
    let tests = top["tests"].as_array().unwrap().clone();
    assert!(!tests.is_empty());
    let mut passed_points = 0.0;
    let mut numbers = Vec::new();
    for t in &tests {
        let o = t
            .as_object()
            .unwrap_or_else(|| panic!("a test is not an object: {t}"));
        for key in o.keys() {
            assert!(
                TEST_FIELDS.contains(&key.as_str()),
                "unknown test field {key}"
            );
        }
        assert!(o["name"].is_string(), "{t}");
        assert!(o["number"].is_string(), "{t}");
        assert!(o["score"].is_number(), "{t}");
        assert!(o["max_score"].is_number(), "{t}");
        assert!(o["output"].is_string(), "{t}");
        assert!(VISIBILITIES.contains(&o["visibility"].as_str().unwrap()));
        let tags = o["tags"].as_array().unwrap();
        assert_eq!(tags.len(), 1, "{t}");
        assert!(tags[0].is_string());
        assert!(o["extra_data"].is_object());
        let (score, max) = (
            o["score"].as_f64().unwrap(),
            o["max_score"].as_f64().unwrap(),
        );
        match o["status"].as_str().unwrap() {
            "passed" => {
                assert_eq!(score, max, "{t}");
                passed_points += max;
            }
            "failed" => assert_eq!(score, 0.0, "{t}"),
            other => panic!("status {other}"),
        }
        numbers.push(o["number"].as_str().unwrap().to_string());
    }
    let mut unique = numbers.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(
        unique.len(),
        numbers.len(),
        "numbers are unique: {numbers:?}"
    );
    assert_eq!(top["score"].as_f64().unwrap(), passed_points);
    tests
}

fn gradescope(args: &[&str]) -> (Option<i32>, Value) {
    let mut all = vec!["check", "--format", "gradescope"];
    all.extend_from_slice(args);
    let out = idlab(&all);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.trim_end().lines().count(), 1, "one line: {stdout}");
    (
        out.status.code(),
        serde_json::from_str(stdout.trim()).unwrap(),
    )
}

#[test]
fn the_solution_earns_every_point_in_gradescopes_format() {
    let (solution, gravity) = (repo(SOLUTION), repo(GRAVITY));
    let (code, v) = gradescope(&["--script", &solution, "--gravity-script", &gravity]);
    assert_eq!(code, Some(0), "{v}");
    let tests = assert_gradescope(&v);
    assert_eq!(tests.len(), 13);
    assert!(tests.iter().all(|t| t["status"] == "passed"));
    let max: f64 = tests.iter().map(|t| t["max_score"].as_f64().unwrap()).sum();
    assert_eq!(v["score"].as_f64().unwrap(), max);
    assert_eq!(tests[0]["number"], "2c.1");
    assert_eq!(tests[0]["tags"][0], "2c-set-point");
    assert!(tests[0]["name"].as_str().unwrap().starts_with("2c: "));
    // The seed and the conditions, the same as --json's.
    let json = ok_json_any(&["check", "--script", &solution, "--json"]);
    let output = v["output"].as_str().unwrap();
    assert!(output.contains("Seed 1."), "{output}");
    assert!(
        output.contains(json["conditions"].as_str().unwrap()),
        "{output}"
    );
}

/// `check --json`'s object whatever its exit status.
fn ok_json_any(args: &[&str]) -> Value {
    let out = idlab(args);
    serde_json::from_str(String::from_utf8(out.stdout).unwrap().trim()).unwrap()
}

#[test]
fn a_wrong_law_fails_with_its_hint_in_the_failed_tests_output() {
    let law = repo(GRAVITY_MISSING);
    let (code, v) = gradescope(&["--script", &law, "--seed", "7"]);
    assert_eq!(code, Some(1), "{v}");
    let tests = assert_gradescope(&v);
    assert!(v["output"].as_str().unwrap().contains("Seed 7."));
    let json = ok_json_any(&["check", "--script", &law, "--json", "--seed", "7"]);
    let mut failed = 0;
    for (t, c) in tests.iter().zip(json["checks"].as_array().unwrap()) {
        assert_eq!(t["tags"][0], c["id"]);
        assert_eq!(t["status"] == "passed", c["passed"] == true);
        if c["passed"] == false {
            failed += 1;
            let hint = c["hint"].as_str().unwrap_or_else(|| panic!("no hint: {c}"));
            let output = t["output"].as_str().unwrap();
            assert!(output.contains(hint), "{output:?} lacks {hint:?}");
            assert!(output.starts_with("measured "), "{output}");
        }
    }
    assert!(failed >= 1);
    assert!(tests[0]["output"]
        .as_str()
        .unwrap()
        .contains("gravity is not compensated"));
}

#[test]
fn json_is_the_same_as_format_json_and_markdown_the_default() {
    let solution = repo(SOLUTION);
    let a = idlab(&["check", "--script", &solution, "--json"]);
    let b = idlab(&["check", "--script", &solution, "--format", "json"]);
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(a.stdout, b.stdout);
    let md = idlab(&["check", "--script", &solution]);
    assert!(String::from_utf8(md.stdout)
        .unwrap()
        .starts_with("# idlab check: "));
    let both = bad(&[
        "check", "--script", &solution, "--json", "--format", "markdown",
    ]);
    assert_names(&both, &["--json", "--format"]);
    let unknown = bad(&["check", "--script", &solution, "--format", "xml"]);
    assert_names(&unknown, &["xml"]);
}

/// A folder in the temp directory with a name no other test uses; removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("idlab-grade-test-{}-{n}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
    fn join(&self, p: &str) -> PathBuf {
        self.0.join(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn copy(from: &str, to: &Path) {
    std::fs::copy(repo(from), to).unwrap();
}

/// The test class: the solution, two wrong laws, a folder with both scripts, a script that
/// never returns, an empty file, binary garbage and a 10 MB file.
fn submissions() -> TempDir {
    let dir = TempDir::new("submissions");
    copy(SOLUTION, &dir.join("solution.rhai"));
    copy(GRAVITY_MISSING, &dir.join("gravity_missing.rhai"));
    copy(DAMPING_SIGN, &dir.join("damping_sign.rhai"));
    std::fs::create_dir(dir.join("folder_student")).unwrap();
    copy(SOLUTION, &dir.join("folder_student/control.rhai"));
    copy(GRAVITY, &dir.join("folder_student/gravity.rhai"));
    std::fs::write(dir.join("looping.rhai"), "fn control(s) { loop {} }\n").unwrap();
    std::fs::write(dir.join("empty.rhai"), "").unwrap();
    let garbage: Vec<u8> = (0..4096u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(dir.join("garbage.rhai"), garbage).unwrap();
    let mut huge = String::from("fn control(s) {\n");
    while huge.len() < 10 * 1024 * 1024 {
        huge.push_str("    let x = 1.0 + 2.0 * 3.0; // padding padding padding padding\n");
    }
    huge.push_str("    [0.0, 0.0, 0.0]\n}\n");
    std::fs::write(dir.join("huge.rhai"), huge).unwrap();
    // Not a student: hidden, and not a script.
    std::fs::write(dir.join(".DS_Store"), "x").unwrap();
    std::fs::write(dir.join("README.txt"), "x").unwrap();
    dir
}

/// A CSV line's fields (quoted fields with "" for a quote).
fn fields(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut field)),
            (c, _) => field.push(c),
        }
    }
    out.push(field);
    out
}

/// The gradebook as one map per student, column name to value.
fn gradebook(out: &TempDir) -> BTreeMap<String, BTreeMap<String, String>> {
    let text = std::fs::read_to_string(out.join("gradebook.csv")).unwrap();
    let mut lines = text.lines();
    let header = fields(lines.next().unwrap());
    assert_eq!(header[..4], ["student", "score", "max_score", "status"]);
    assert_eq!(header.last().unwrap(), "first_error");
    assert!(header.contains(&String::from("2c-set-point")));
    assert!(header.contains(&String::from("2c-set-point measured")));
    lines
        .map(|l| {
            let f = fields(l);
            assert_eq!(f.len(), header.len(), "{l}");
            let row: BTreeMap<String, String> = header.iter().cloned().zip(f).collect();
            (row["student"].clone(), row)
        })
        .collect()
}

fn grade(args: &[&str]) -> Output {
    let mut all = vec!["grade"];
    all.extend_from_slice(args);
    idlab(&all)
}

fn mtimes(out: &TempDir, names: &[&str]) -> Vec<std::time::SystemTime> {
    names
        .iter()
        .map(|n| {
            std::fs::metadata(out.join(n).join("results.json"))
                .unwrap()
                .modified()
                .unwrap()
        })
        .collect()
}

#[test]
fn a_class_is_graded_into_a_gradebook_and_nothing_twice() {
    let subs = submissions();
    let out = TempDir::new("out");
    let dir = out.join("results");
    let dir_s = dir.to_str().unwrap();
    let start = std::time::Instant::now();
    let run = grade(&[
        subs.path(),
        "--out",
        dir_s,
        "--timeout",
        "20",
        "--jobs",
        "2",
    ]);
    let took = start.elapsed();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    assert!(stdout.contains("8 students, 8 graded now"), "{stdout}");
    eprintln!("idlab grade: 8 students in {took:?}");
    let results = TempDir(dir.clone());
    let book = gradebook(&results);
    let names = [
        "damping_sign",
        "empty",
        "folder_student",
        "garbage",
        "gravity_missing",
        "huge",
        "looping",
        "solution",
    ];
    assert_eq!(book.keys().cloned().collect::<Vec<_>>(), names);
    let num = |n: &str, col: &str| book[n][col].parse::<f64>().unwrap();
    let status = |n: &str| book[n]["status"].as_str();
    // The solution earns all of its 7 points, the folder with step 4 all of its 13.
    assert_eq!(status("solution"), "graded");
    assert_eq!(num("solution", "score"), num("solution", "max_score"));
    assert_eq!(num("solution", "max_score"), 7.0);
    assert_eq!(status("folder_student"), "graded");
    assert_eq!(num("folder_student", "score"), 13.0);
    assert_eq!(num("folder_student", "max_score"), 13.0);
    assert_eq!(book["folder_student"]["4-vertical-stays"], "pass");
    assert_eq!(book["solution"]["4-vertical-stays"], "");
    assert_eq!(book["solution"]["2c-set-point"], "pass");
    assert!(book["solution"]["first_error"].is_empty());
    let best = names.iter().map(|n| num(n, "score")).fold(0.0, f64::max);
    assert_eq!(best, num("folder_student", "score"));
    for law in ["gravity_missing", "damping_sign"] {
        assert_eq!(status(law), "graded");
        assert!(num(law, "score") < num("solution", "score"), "{law}");
        assert_eq!(book[law]["2c-set-point"], "fail", "{law}");
        assert!(book[law]["2c-set-point measured"].parse::<f64>().unwrap() > 0.1);
        assert!(
            book[law]["first_error"].starts_with("2c-set-point: "),
            "{law}"
        );
    }
    assert!(book["gravity_missing"]["first_error"].contains("gravity is not compensated"));
    // The loop is stopped by the script's own limits on each call: graded, every check
    // failed.
    assert_eq!(status("looping"), "graded");
    assert_eq!(num("looping", "score"), 0.0);
    assert_eq!(book["looping"]["2c-set-point"], "fail");
    assert!(book["looping"]["first_error"].starts_with("2c-set-point: "));
    for bad in ["empty", "garbage"] {
        assert_eq!(status(bad), "compile-error", "{bad}");
        assert_eq!(num(bad, "score"), 0.0, "{bad}");
        assert_eq!(num(bad, "max_score"), 7.0, "{bad}");
        assert!(!book[bad]["first_error"].is_empty(), "{bad}");
        assert_eq!(book[bad]["2c-set-point"], "", "{bad}");
    }
    assert!(book["garbage"]["first_error"].contains("UTF-8"));
    // The 10 MB body is refused before it is parsed (the size bound, 1 MiB), with the limit.
    assert_eq!(status("huge"), "compile-error");
    assert_eq!(num("huge", "score"), 0.0);
    assert!(
        book["huge"]["first_error"].contains("MiB")
            || book["huge"]["first_error"].contains("bytes"),
        "{}",
        book["huge"]["first_error"]
    );
    // Every student's results.json is Gradescope's, its score the gradebook's.
    for n in names {
        let text = std::fs::read_to_string(dir.join(n).join("results.json")).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["score"].as_f64().unwrap(), num(n, "score"), "{n}");
        assert!(v["output"].is_string() && v["visibility"] == "visible");
        if status(n) == "graded" {
            assert_gradescope(&v);
        } else {
            assert!(v["output"]
                .as_str()
                .unwrap()
                .contains(&book[n]["first_error"]));
        }
    }
    // No temporary file is left.
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "{left:?}");

    // Started again: nothing is graded, the gradebook is the same.
    let before = mtimes(&results, &names);
    let csv = std::fs::read_to_string(dir.join("gradebook.csv")).unwrap();
    let again = grade(&[subs.path(), "--out", dir_s, "--timeout", "20"]);
    assert_eq!(again.status.code(), Some(0), "{again:?}");
    let stdout = String::from_utf8_lossy(&again.stdout);
    assert!(
        stdout.contains("0 graded now") && stdout.contains("8 already graded"),
        "{stdout}"
    );
    assert_eq!(mtimes(&results, &names), before);
    assert_eq!(
        std::fs::read_to_string(dir.join("gradebook.csv")).unwrap(),
        csv
    );

    // A student whose results are gone (a run stopped before them) is graded alone.
    std::fs::remove_file(dir.join("solution/results.json")).unwrap();
    let third = grade(&[subs.path(), "--out", dir_s]);
    let stdout = String::from_utf8_lossy(&third.stdout);
    assert!(
        stdout.contains("1 graded now") && stdout.contains("7 already graded"),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("gradebook.csv")).unwrap(),
        csv
    );
}

#[cfg(target_os = "linux")]
#[test]
fn a_student_out_of_memory_is_recorded_as_crashed_and_the_rest_graded() {
    let subs = TempDir::new("memory");
    copy(SOLUTION, &subs.join("solution.rhai"));
    std::fs::create_dir(subs.join("no_control")).unwrap();
    copy(GRAVITY, &subs.join("no_control/gravity.rhai"));
    let out = TempDir::new("memory-out");
    let run = grade(&[subs.path(), "--out", out.path(), "--memory-limit-mb", "16"]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let book = gradebook(&out);
    assert_eq!(book["solution"]["status"], "crashed", "{book:?}");
    assert!(
        book["solution"]["first_error"].contains("killed by signal"),
        "{book:?}"
    );
    assert_eq!(book["solution"]["score"].parse::<f64>().unwrap(), 0.0);
    assert_eq!(book["no_control"]["status"], "compile-error");
    assert!(book["no_control"]["first_error"].contains("control.rhai"));
}

#[test]
fn a_student_past_the_timeout_is_killed_and_recorded_as_timed_out() {
    let subs = TempDir::new("timeout");
    copy(SOLUTION, &subs.join("slow.rhai"));
    let out = TempDir::new("timeout-out");
    // Grading the solution takes some 0.5 s in a debug build: 10 ms is far past it.
    let run = grade(&[subs.path(), "--out", out.path(), "--timeout", "0.01"]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let book = gradebook(&out);
    assert_eq!(book["slow"]["status"], "timed-out", "{book:?}");
    assert!(
        book["slow"]["first_error"].contains("timed out"),
        "{book:?}"
    );
    assert_eq!(book["slow"]["score"].parse::<f64>().unwrap(), 0.0);
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("slow/results.json")).unwrap())
            .unwrap();
    assert_eq!(v["score"], 0.0);
    assert!(v["output"].as_str().unwrap().contains("timed-out"), "{v}");
}

#[test]
fn an_out_folder_inside_the_submissions_or_equal_to_an_input_is_refused() {
    let subs = TempDir::new("refused");
    copy(SOLUTION, &subs.join("solution.rhai"));
    let inside = subs.join("results");
    let line = bad(&["grade", subs.path(), "--out", inside.to_str().unwrap()]);
    assert_names(&line, &["--out", "inside the submissions folder"]);
    assert!(!inside.exists());
    let line = bad(&["grade", subs.path(), "--out", subs.path()]);
    assert_names(&line, &["--out", "inside the submissions folder"]);
    let guide = TempFile::new(
        "guide.json",
        &std::fs::read_to_string(repo("assets/guides/simtwo-lab.json")).unwrap(),
    );
    let line = bad(&[
        "grade",
        subs.path(),
        "--out",
        guide.path(),
        "--guide",
        guide.path(),
    ]);
    assert_names(&line, &["--out", "is the input"]);
    let line = bad(&[
        "grade",
        subs.join("solution.rhai").to_str().unwrap(),
        "--out",
        "x",
    ]);
    assert_names(&line, &["not a folder of submissions"]);
    let line = bad(&["grade", subs.path(), "--out", "x", "--timeout", "0"]);
    assert_names(&line, &["--timeout"]);
    let line = bad(&["grade", subs.path()]);
    assert_names(&line, &["--out"]);
}

#[test]
fn the_help_tells_the_layout_of_the_submissions() {
    let out = Command::new(env!("CARGO_BIN_EXE_idlab"))
        .args(["grade", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8(out.stdout).unwrap();
    for word in [
        "NAME.rhai",
        "control.rhai",
        "gravity.rhai",
        "--jobs",
        "--timeout",
        "gradebook.csv",
    ] {
        assert!(help.contains(word), "{word}: {help}");
    }
}
