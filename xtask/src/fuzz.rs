//! `cargo xtask fuzz [--minutes N]`: the property tests of hostile input with many more cases
//! than `cargo xtask test` runs, round after round with fresh seeds until the time is up: robot
//! files, scenarios and sheet edits (`crates/core/tests/properties.rs`), students' scripts
//! (`crates/script/tests/fuzz.rs`), scripts that grow memory and compute under a small budget
//! (`crates/script/tests/hostile_fuzz.rs`) and the command line's argument vectors
//! (`crates/cli/tests/argument_vectors.rs`). A failing case is shrunk and kept by proptest in
//! the test's `proptest-regressions/` file, which `cargo xtask test` replays from then on.

use std::time::{Duration, Instant};

/// Each target: package, test, and cases per property per round (a CLI case is a process).
const TARGETS: [(&str, &str, &str); 4] = [
    ("idlab-core", "properties", "20000"),
    ("idlab-script", "fuzz", "4000"),
    ("idlab-script", "hostile_fuzz", "1000"),
    ("idlab-cli", "argument_vectors", "400"),
];

/// Runs rounds of the property tests in release mode until `--minutes` (default 30) pass.
pub fn fuzz(args: &[String]) -> Result<(), ()> {
    let minutes = match args {
        [] => 30.0,
        [flag, value] if flag == "--minutes" => value.parse::<f64>().map_err(|_| {
            eprintln!("xtask: fuzz --minutes {value}: not a number");
        })?,
        _ => {
            eprintln!("xtask: usage: cargo xtask fuzz [--minutes N]");
            return Err(());
        }
    };
    let until = Instant::now() + Duration::from_secs_f64(minutes.max(0.0) * 60.0);
    let mut round = 0u64;
    while Instant::now() < until || round == 0 {
        round += 1;
        for (package, test, cases) in TARGETS {
            eprintln!("xtask: fuzz round {round}: {package} {test} ({cases} cases per property)");
            let status = std::process::Command::new("cargo")
                .args(["test", "--release", "-p", package, "--test", test])
                .env("PROPTEST_CASES", cases)
                .env("PROPTEST_RNG_SEED", round.to_string())
                .status();
            match status {
                Ok(s) if s.success() => {}
                Ok(s) => {
                    eprintln!(
                        "xtask: fuzz round {round} found a failure in {package} {test} ({s}); see the test output"
                    );
                    return Err(());
                }
                Err(e) => {
                    eprintln!("xtask: cannot run cargo: {e}");
                    return Err(());
                }
            }
        }
    }
    eprintln!("xtask: fuzz: {round} rounds, no failure");
    Ok(())
}
