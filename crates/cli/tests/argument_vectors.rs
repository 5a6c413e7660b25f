//! Random argument vectors through the built `idlab` binary: every subcommand's flags, read
//! from its own `--help` (so a new flag is fuzzed as soon as it exists), with values drawn
//! from numbers that are absurd, malformed or fine, files that are missing, empty, garbage or
//! a folder, and words that are not flags at all. Whatever comes in, the command ends within
//! its time bound with status 0, 1 or 2, never a signal or a panic, and a refusal (status 2)
//! is exactly one line on stderr with nothing on stdout.
//!
//! `cargo xtask test` runs a few cases; `cargo xtask fuzz` many more (`PROPTEST_CASES`). A
//! failing vector is shrunk and kept by proptest in `proptest-regressions/`.
#![allow(clippy::unwrap_used)]

mod common;

use std::io::Read;
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use common::TempFile;
use proptest::prelude::*;

/// Longest a fuzzed command may run (a debug build under a loaded machine included).
const TIME_BOUND: Duration = Duration::from_secs(120);

const SUBCOMMANDS: [&str; 4] = ["simulate", "dynamics", "compare", "check"];

/// A flag as its `--help` shows it: the name and the value's placeholder (`S`, `Q1,Q2,Q3`,
/// `FILE`, ...; `None` for a switch).
type Flag = (String, Option<String>);

/// The flags a subcommand requires: those of its `--help`'s usage line outside brackets.
fn required_of(sub: &str) -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_idlab"))
        .args([sub, "--help"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let usage = text.lines().find(|l| l.starts_with("Usage:")).unwrap_or("");
    usage
        .split_whitespace()
        .filter(|w| w.starts_with("--"))
        .map(String::from)
        .collect()
}

fn all_required() -> &'static Vec<Vec<String>> {
    static REQUIRED: OnceLock<Vec<Vec<String>>> = OnceLock::new();
    REQUIRED.get_or_init(|| SUBCOMMANDS.iter().map(|s| required_of(s)).collect())
}

/// A subcommand's long flags, read from its `--help`.
fn flags_of(sub: &str) -> Vec<Flag> {
    let out = Command::new(env!("CARGO_BIN_EXE_idlab"))
        .args([sub, "--help"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{sub} --help: {out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    let flags: Vec<Flag> = text
        .lines()
        .filter_map(|line| {
            let at = line.find("--")?;
            // Only the flag column: a line that starts (after an optional short flag) with it.
            let head = line[..at].trim();
            if !(head.is_empty() || head.ends_with(',')) {
                return None;
            }
            let rest = &line[at..];
            let name: String = rest.chars().take_while(|c| !c.is_whitespace()).collect();
            let after = rest[name.len()..].trim_start();
            let placeholder = after
                .strip_prefix('<')
                .and_then(|p| p.split('>').next())
                .map(String::from);
            (name.len() > 2 && name != "--help").then_some((name, placeholder))
        })
        .collect();
    assert!(!flags.is_empty(), "{sub} --help lists no flags:\n{text}");
    flags
}

fn all_flags() -> &'static Vec<Vec<Flag>> {
    static FLAGS: OnceLock<Vec<Vec<Flag>>> = OnceLock::new();
    FLAGS.get_or_init(|| SUBCOMMANDS.iter().map(|s| flags_of(s)).collect())
}

/// Files a flag's value may name, all in the temp directory: an output flag (`--csv`) may
/// write over any of them, so each case starts from fresh contents ([`Files::reset`]) and no
/// file of the repository is ever named.
struct Files {
    garbage: TempFile,
    empty: TempFile,
    json_array: TempFile,
    endless_script: TempFile,
    script: TempFile,
    robot: TempFile,
}

impl Files {
    fn all(&self) -> [(&TempFile, &str); 6] {
        [
            (&self.garbage, "\u{feff}{\"links\": [1, 2,\u{0}\n\u{1b}[31m"),
            (&self.empty, ""),
            (&self.json_array, "[[0.6, 0.2], [0.5, 0.1, 0.0], []]"),
            (&self.endless_script, "fn control(s) { loop {} }"),
            (
                &self.script,
                include_str!("../../../assets/scripts/computed_torque.rhai"),
            ),
            (
                &self.robot,
                include_str!("../../../assets/robots/scara-horizontal.json"),
            ),
        ]
    }

    fn reset(&self) {
        for (file, contents) in self.all() {
            std::fs::write(&file.0, contents).unwrap();
        }
    }
}

fn files() -> &'static Files {
    static FILES: OnceLock<Files> = OnceLock::new();
    FILES.get_or_init(|| {
        let f = Files {
            garbage: TempFile::empty("garbage"),
            empty: TempFile::empty("empty"),
            json_array: TempFile::empty("array.json"),
            endless_script: TempFile::empty("endless.rhai"),
            script: TempFile::empty("computed_torque.rhai"),
            robot: TempFile::empty("robot.json"),
        };
        f.reset();
        f
    })
}

/// A number: mostly of the size the lab uses, sometimes absurd or not a number at all.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (-3.0f64..3.0).prop_map(|x| format!("{x:.3}")),
        2 => prop::sample::select(vec![
            "0", "-0", "1e-300", "1e308", "-1e308", "NaN", "inf", "-inf", "1e", "0x10", "", "é",
            "100", "1e-9", "0.04", "0.001", "20", "600", "601",
        ])
        .prop_map(String::from),
        1 => any::<f64>().prop_map(|x| format!("{x}")),
    ]
}

/// A value for a flag whose `--help` placeholder is `placeholder`.
fn value_for(placeholder: Option<&str>) -> BoxedStrategy<String> {
    let files = || {
        prop::sample::select(vec![0usize, 1, 2, 3, 4, 5, 6, 7]).prop_map(|k| match k {
            0..=5 => files().all()[k].0.path().to_string(),
            6 => "/".to_string(),
            _ => "/nonexistent/idlab".to_string(),
        })
    };
    match placeholder {
        Some("FILE") => files().boxed(),
        Some(p) if p.contains(',') && !p.contains(':') => {
            // A list: usually as many numbers as the placeholder names, sometimes not.
            let count = p.split(',').count();
            (prop_oneof![4 => Just(count), 1 => 0..6usize])
                .prop_flat_map(|k| prop::collection::vec(number(), k))
                .prop_map(|v| v.join(","))
                .boxed()
        }
        Some("ROBOT") => prop::sample::select(vec![
            "scara-horizontal",
            "scara-vertical",
            "puma560",
            "planar-2r",
            "pid",
            "",
        ])
        .prop_map(String::from)
        .boxed(),
        Some(p) if p.chars().all(|c| c.is_ascii_uppercase() || c == '_') => {
            let words = prop::sample::select(vec![
                "scara-horizontal",
                "scara-vertical",
                "puma560",
                "planar-2r",
                "pid",
                "computed-torque",
                "gravity",
                "pd-gravity",
                "task-space",
                "simtwo",
                "default",
                "textbook",
                "positive",
                "negative",
                "circle:0.6,0,0.1,4",
                "circle:a",
            ])
            .prop_map(String::from);
            prop_oneof![3 => number(), 1 => words].boxed()
        }
        _ => prop::sample::select(vec![
            "scara-horizontal",
            "scara-vertical",
            "puma560",
            "planar-2r",
            "pid",
            "computed-torque",
            "gravity",
            "pd-gravity",
            "task-space",
            "simtwo",
            "default",
            "textbook",
            "positive",
            "negative",
            "circle:0.6,0,0.1,4",
            "circle:0.6,0,5,4",
            "circle:a",
            "nope",
            "",
        ])
        .prop_map(String::from)
        .boxed(),
    }
}

/// A whole argument vector: a subcommand (or a stray word), then flags and values, most of
/// them well formed so that the run gets past the parser, some not.
fn vector() -> impl Strategy<Value = Vec<String>> {
    let sub = prop_oneof![
        12 => (0..SUBCOMMANDS.len()).prop_map(Some),
        1 => Just(None),
    ];
    sub.prop_flat_map(|sub| {
        let flags = all_flags()[sub.unwrap_or(0)].clone();
        let n = flags.len();
        // Distinct flags (a repeated one is a refusal the parser already tests), in any order.
        let picked =
            prop::sample::subsequence((0..n).collect::<Vec<_>>(), 0..=n.min(6)).prop_shuffle();
        // Mostly with the flags the subcommand requires (else the parser refuses them all).
        let required: Vec<usize> = all_required()[sub.unwrap_or(0)]
            .iter()
            .filter_map(|r| flags.iter().position(|(f, _)| f == r))
            .collect();
        let picked = (picked, 0u8..6).prop_map(move |(mut picked, coin)| {
            if coin > 0 {
                for r in &required {
                    if !picked.contains(r) {
                        picked.push(*r);
                    }
                }
            }
            picked
        });
        let flags = std::sync::Arc::new(flags);
        picked.prop_flat_map(move |picked| {
            let items: Vec<_> = picked
                .into_iter()
                .map(|k| {
                    let (name, placeholder) = flags[k].clone();
                    (0u8..24, value_for(placeholder.as_deref())).prop_map(move |(mode, value)| {
                        match mode {
                            // A flag that is not one, a value with no flag, a value-taking
                            // flag left without its value, the flag=value form.
                            0 => vec![format!("--{}", value.replace(' ', "-"))],
                            1 => vec![value],
                            2 => vec![name.clone()],
                            3 => vec![format!("{name}={value}")],
                            _ if placeholder.is_none() => vec![name.clone()],
                            _ => vec![name.clone(), value],
                        }
                    })
                })
                .collect();
            (Just(sub), items)
        })
    })
    .prop_map(|(sub, items)| {
        let mut args = vec![sub.map_or("frobnicate", |s| SUBCOMMANDS[s]).to_string()];
        args.extend(items.into_iter().flatten());
        // A long run that is allowed (up to the 600 s bound) is work, not a hang: keep it to 2 s
        // (`compare` runs every experiment for it), and values past the bound as they are.
        let mut long = false;
        for a in args.iter_mut() {
            let (prefix, value) = match a.strip_prefix("--duration=") {
                Some(v) => ("--duration=", v.to_string()),
                None if long => ("", a.clone()),
                None => {
                    long = a == "--duration";
                    continue;
                }
            };
            long = false;
            if value.parse::<f64>().is_ok_and(|d| d > 2.0 && d <= 600.0) {
                *a = format!("{prefix}2");
            }
        }
        // Keep the long runs the vector did not ask for short.
        if sub.is_some_and(|s| s == 0 || s == 2)
            && !args.iter().any(|a| a.starts_with("--duration"))
        {
            args.extend(["--duration".to_string(), "0.05".to_string()]);
        }
        args
    })
}

/// Runs the binary on `args` with its output read and a time bound.
fn run(args: &[String]) -> (Option<i32>, String, String) {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_idlab"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = stdout.read_to_end(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = stderr.read_to_end(&mut s);
        s
    });
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > TIME_BOUND {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{args:?} still running after {TIME_BOUND:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let out = String::from_utf8_lossy(&out.join().unwrap()).into_owned();
    let err = String::from_utf8_lossy(&err.join().unwrap()).into_owned();
    (status.code(), out, err)
}

proptest! {
    // 64 cases here (each is a process); `cargo xtask fuzz` sets PROPTEST_CASES.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64),
        ..ProptestConfig::default()
    })]

    #[test]
    fn any_argument_vector_ends_with_a_status_and_a_clear_message(args in vector()) {
        files().reset();
        let (code, stdout, stderr) = run(&args);
        prop_assert!(code.is_some(), "{args:?}: killed by a signal; stderr {stderr:?}");
        let code = code.unwrap_or(-1);
        prop_assert!(matches!(code, 0..=2), "{args:?}: status {code}; stderr {stderr:?}");
        prop_assert!(!stderr.contains("panicked"), "{args:?}: a panic: {stderr:?}");
        if code == 2 {
            prop_assert!(stdout.is_empty(), "{args:?}: status 2 with stdout {stdout:?}");
            let line = stderr.strip_suffix('\n').unwrap_or(&stderr);
            prop_assert!(!line.trim().is_empty(), "{args:?}: status 2 and no message");
            // clap's usage errors carry a usage block; ours are one line.
            let usage = line.contains("Usage:");
            prop_assert!(usage || !line.contains('\n'), "{args:?}: more than one line: {stderr:?}");
        }
        if code == 1 {
            prop_assert!(!stderr.trim().is_empty() || stdout.contains("\"error\""),
                "{args:?}: status 1 and nothing said: {stdout:?} {stderr:?}");
        }
    }
}

/// The help parser finds the flags the book documents (docs/cli.md) (so the fuzzing above reaches them).
#[test]
fn the_flags_come_from_each_subcommand_s_help() {
    let simulate: Vec<&str> = all_flags()[0].iter().map(|(n, _)| n.as_str()).collect();
    for flag in [
        "--wn",
        "--dt",
        "--control-period",
        "--script",
        "--q0",
        "--no-friction",
    ] {
        assert!(simulate.contains(&flag), "{flag} missing from {simulate:?}");
    }
    let takes = |n: &str| {
        all_flags()[0]
            .iter()
            .find(|(f, _)| f == n)
            .map(|(_, v)| v.clone())
    };
    assert_eq!(takes("--dt"), Some(Some("S".to_string())));
    assert_eq!(takes("--joint-target"), Some(Some("Q1,Q2,Q3".to_string())));
    assert_eq!(takes("--no-friction"), Some(None));
    let dynamics: Vec<&str> = all_flags()[1].iter().map(|(n, _)| n.as_str()).collect();
    assert!(dynamics.contains(&"--qdd"), "{dynamics:?}");
    assert!(
        all_required()[1].contains(&"--q".to_string()),
        "{:?}",
        all_required()
    );
    assert!(all_required()[0].is_empty(), "{:?}", all_required());
}
