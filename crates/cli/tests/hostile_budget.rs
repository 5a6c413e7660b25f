//! Hostile scripts against the command line (issue 24): every run of `simulate --script`,
//! `check --script` and `compare --script` under a 4 GB address-space limit ends with status 0,
//! 1 or 2 (never a signal: before the budget, a few lines of Vectors aborted the process), in
//! bounded time, with one message that names the limit, the line and the simulated time.
#![allow(clippy::unwrap_used)]

mod common;

use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::TempFile;

/// The address-space limit every run here is under, KiB (`ulimit -v`).
const ULIMIT_KB: u64 = 4_000_000;

/// The wall-clock budget of the guide file the sweep's `check` runs are graded with, ms.
const CHECK_WALL_MS: u64 = 4_000;

/// `idlab ARGS` under `ulimit -v`, with the time it took.
fn limited(args: &[&str]) -> (Output, Duration) {
    let start = Instant::now();
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {ULIMIT_KB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_idlab"))
        .args(args)
        .output()
        .unwrap();
    (out, start.elapsed())
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The lab's guide with a wall-clock budget of `wall_ms` for each script.
fn guide_with_wall(wall_ms: u64) -> TempFile {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/guides/simtwo-lab.json"
    ))
    .unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["limits"] = serde_json::json!({ "wall_ms": wall_ms });
    TempFile::new("guide.json", &v.to_string())
}

/// The four lines: 10 000 zeros(10000) in an array.
const ZEROS_BOMB: &str = "fn control(s) {\n    let a = [];\n    for i in 0..10000 {\n        a.push(zeros(10000));\n    }\n    s.phi\n}\n";

/// A loop of 100 x 100 matrix products: one operation each to Rhai, a million flops.
const PRODUCTS: &str = "fn control(s) {\n    let m = identity(100);\n    for i in 0..20000 {\n        m = m * m;\n    }\n    s.phi\n}\n";

/// Within every per-call limit (about 180 000 operations a call): only the run's compute or
/// the clock stops it.
const PLAIN_LOOP: &str = "fn control(s) {\n    let x = 0;\n    for i in 0..60000 {\n        x += 1;\n    }\n    s.phi\n}\n";

#[test]
fn the_memory_bomb_stops_with_its_line_in_simulate_and_check() {
    let script = TempFile::new("bomb.rhai", ZEROS_BOMB);
    for args in [
        vec!["simulate", "--script", script.path(), "--duration", "1"],
        vec!["check", "--script", script.path()],
    ] {
        let (out, took) = limited(&args);
        let err = stderr(&out);
        // check reports a stopped run as failed checks (1), simulate as its error (1).
        assert_eq!(out.status.code(), Some(1), "{args:?}: {out:?}");
        if args[0] == "simulate" {
            assert!(
                err.contains(&format!("{}:3:", script.path()))
                    || err.contains(&format!("{}:4:", script.path())),
                "{err}"
            );
            assert!(err.contains("at t = 0.000 s"), "{err}");
            assert!(err.contains("the memory limit per call"), "{err}");
        } else {
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(text.contains("the memory limit per call"), "{text}");
        }
        assert!(took < Duration::from_secs(30), "{args:?} took {took:?}");
    }
}

#[test]
fn the_matrix_product_loop_stops_at_the_flops_limit_at_once() {
    let script = TempFile::new("products.rhai", PRODUCTS);
    let (out, took) = limited(&["simulate", "--script", script.path(), "--duration", "10"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert!(err.contains("flops"), "{err}");
    assert!(err.contains("at t = 0.000 s"), "{err}");
    // Before, 20 000 products a call ran for minutes per simulated second.
    assert!(took < Duration::from_secs(10), "{took:?}");
}

#[test]
fn check_of_a_plain_loop_is_bounded_by_the_guide_files_wall_budget() {
    // Before, check had no budget over its runs: 150 times slower than the solution.
    let script = TempFile::new("loop.rhai", PLAIN_LOOP);
    let guide = guide_with_wall(2_000);
    let (out, took) = limited(&[
        "check",
        "--script",
        script.path(),
        "--guide",
        guide.path(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("wall-clock time") || text.contains("compute limit"),
        "{text}"
    );
    // The clock (2 s), a replay (at most 2 s) and the runs' own physics.
    assert!(took < Duration::from_secs(12), "{took:?}");
}

#[test]
fn a_guide_file_past_a_hard_maximum_is_refused_by_field() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/guides/simtwo-lab.json"
    ))
    .unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["limits"] = serde_json::json!({ "flops": 1_000_000_000_000u64 });
    let guide = TempFile::new("guide.json", &v.to_string());
    let script = TempFile::new(
        "ct.rhai",
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/scripts/computed_torque.rhai"
        ))
        .unwrap(),
    );
    let line = common::bad(&["check", "--script", script.path(), "--guide", guide.path()]);
    common::assert_names(&line, &["limits.flops", "1000000000", "hard maximum"]);
}

#[test]
fn a_script_of_thirty_thousand_functions_is_refused_at_once() {
    // Under 1 MiB; Rhai's parser took 24 s over a megabyte of functions, five times in check.
    let mut text = String::from("fn control(s) { s.phi }\n");
    for i in 0..30_000 {
        text.push_str(&format!("fn f{i}(x){{x}}\n"));
    }
    let script = TempFile::new("many.rhai", &text);
    for args in [
        vec!["simulate", "--script", script.path()],
        vec!["check", "--script", script.path()],
        vec!["compare", "--script", script.path()],
    ] {
        let (out, took) = limited(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
        assert!(stderr(&out).contains("30001 functions"), "{out:?}");
        assert!(took < Duration::from_secs(3), "{args:?}: {took:?}");
    }
}

#[test]
fn compare_of_two_thousand_runs_builds_each_when_it_starts() {
    // Each session reserves its pen trace (100 000 points) when built: 2 000 built before
    // the first run took more than the 4 GB and aborted.
    let mut args = vec!["compare", "--json", "--duration", "0.01"];
    args.extend(std::iter::repeat_n(["--controller", "pid"], 2000).flatten());
    let (out, _) = limited(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["runs"].as_array().unwrap().len(), 2000);
}

/// The sweep's scripts: the kinds and others of the same families.
fn hostile_scripts() -> Vec<(&'static str, String)> {
    let mut pad = String::from("fn control(s) {\n");
    for i in 0..1900 {
        pad.push_str(&format!("let a{i} = []; a{i}.pad(9999, 0);\n"));
    }
    pad.push_str("s.phi\n}\n");
    vec![
        ("zeros-bomb", ZEROS_BOMB.to_string()),
        ("products", PRODUCTS.to_string()),
        ("plain-loop", PLAIN_LOOP.to_string()),
        (
            "memory-history",
            "fn control(s) {\n    s.memory[\"x\" + s.memory.len()] = zeros(10000);\n    s.phi\n}\n"
                .to_string(),
        ),
        (
            "memory-array-history",
            "fn control(s) {\n    let h = s.memory.h ?? [];\n    h.push(identity(30));\n    s.memory.h = h;\n    s.phi\n}\n"
                .to_string(),
        ),
        (
            "string-doubling",
            "fn control(s) {\n    let t = \"x\";\n    loop { t += t; }\n}\n".to_string(),
        ),
        (
            "nested-arrays",
            "fn control(s) {\n    let a = [0];\n    loop { a = [a, a]; }\n}\n".to_string(),
        ),
        (
            "recursion",
            "fn f(n) { f(n + 1) + f(n + 1) }\nfn control(s) { f(0); s.phi }\n".to_string(),
        ),
        (
            "wide-recursion",
            "fn f(n) { if n > 14 { return zeros(10000); } let a = f(n + 1); let b = f(n + 1); a + b }\nfn control(s) { f(0); s.phi }\n"
                .to_string(),
        ),
        (
            "closures-capturing-matrices",
            "fn keep(m) { m }\nfn control(s) {\n    let fs = [];\n    for i in 0..10000 {\n        let m = identity(100);\n        fs.push(Fn(\"keep\").curry(m));\n    }\n    s.phi\n}\n"
                .to_string(),
        ),
        (
            "closure-cycle",
            "fn control(s) {\n    let a = [];\n    let f = || a.len();\n    a.push(f);\n    s.memory.f = a;\n    s.phi\n}\n"
                .to_string(),
        ),
        (
            "memory-holds-itself",
            "fn control(s) {\n    s.memory.me = s.memory;\n    print(s.memory);\n    s.phi\n}\n"
                .to_string(),
        ),
        (
            "map-growth",
            "fn control(s) {\n    let m = #{};\n    for i in 0..100000 { m[\"k\" + i] = zeros(100); }\n    s.phi\n}\n"
                .to_string(),
        ),
        ("many-pads", pad),
        (
            "huge-print",
            "fn control(s) {\n    let t = \"\\x1b[2J\";\n    while t.len() < 9000 { t += t; }\n    loop { print(t); print(identity(100)); }\n}\n"
                .to_string(),
        ),
        (
            "inverse-loop",
            "fn control(s) {\n    let m = identity(100);\n    loop { m = inverse(m); }\n}\n".to_string(),
        ),
        (
            "matrix-text",
            "fn control(s) {\n    let t = \"\";\n    loop { t = \"\" + identity(100); }\n}\n".to_string(),
        ),
    ]
}

#[test]
fn every_hostile_script_ends_with_0_1_or_2_in_bounded_time_under_a_4_gb_limit() {
    let guide = guide_with_wall(CHECK_WALL_MS);
    let scripts = hostile_scripts();
    let files: Vec<(&str, TempFile)> = scripts
        .iter()
        .map(|(name, text)| (*name, TempFile::new(&format!("{name}.rhai"), text)))
        .collect();
    let mut jobs: Vec<(String, Vec<String>, Duration)> = Vec::new();
    for (name, f) in &files {
        let p = f.path().to_string();
        // simulate and compare: the default budget (60 s of calls per script), 2 s runs.
        let default_wall = Duration::from_secs(60);
        jobs.push((
            format!("{name}: simulate"),
            ["simulate", "--script", &p, "--duration", "2"]
                .map(String::from)
                .to_vec(),
            2 * default_wall,
        ));
        jobs.push((
            format!("{name}: compare"),
            ["compare", "--script", &p, "--duration", "2"]
                .map(String::from)
                .to_vec(),
            2 * default_wall,
        ));
        // check: the guide's budget; twice it, and the solution's own runs beside.
        jobs.push((
            format!("{name}: check"),
            ["check", "--script", &p, "--guide", guide.path()]
                .map(String::from)
                .to_vec(),
            2 * Duration::from_millis(CHECK_WALL_MS) + Duration::from_secs(10),
        ));
    }
    // Two at a time (the machine's cores).
    let mut problems = Vec::new();
    let mut longest = (Duration::ZERO, String::new());
    for pair in jobs.chunks(2) {
        let results: Vec<_> = std::thread::scope(|scope| {
            let handles: Vec<_> = pair
                .iter()
                .map(|(label, args, bound)| {
                    scope.spawn(move || {
                        let args: Vec<&str> = args.iter().map(String::as_str).collect();
                        let (out, took) = limited(&args);
                        (label.clone(), out, took, *bound)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (label, out, took, bound) in results {
            if took > longest.0 {
                longest = (took, label.clone());
            }
            match out.status.code() {
                Some(0..=2) => {}
                Some(c) => problems.push(format!("{label}: exit {c}: {}", stderr(&out))),
                None => problems.push(format!("{label}: killed by a signal: {out:?}")),
            }
            if took > bound {
                problems.push(format!("{label}: took {took:?}, more than {bound:?}"));
            }
            // Never a panic, and no raw escape sequence on the terminal.
            let err = stderr(&out);
            if err.contains("panicked") || err.contains('\u{1b}') {
                problems.push(format!("{label}: stderr {err:?}"));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    eprintln!("longest: {} in {:?}", longest.1, longest.0);
}
