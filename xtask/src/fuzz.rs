//! `cargo xtask fuzz [--minutes N]`: the property tests of hostile input
//! (`crates/core/tests/properties.rs`, `crates/cli/tests/hostile_input.rs`'s random argument
//! vectors) with many more cases than `cargo xtask test` runs, round after round with fresh
//! seeds until the time is up. A failing case is shrunk and kept by proptest in the test's
//! `.proptest-regressions` file, which `cargo xtask test` replays from then on.

use std::time::{Duration, Instant};

/// Cases per property per round.
const CASES_PER_ROUND: &str = "20000";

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
        eprintln!("xtask: fuzz round {round} ({CASES_PER_ROUND} cases per property)");
        let status = std::process::Command::new("cargo")
            .args([
                "test",
                "--release",
                "-p",
                "idlab-core",
                "--test",
                "properties",
            ])
            .env("PROPTEST_CASES", CASES_PER_ROUND)
            .env("PROPTEST_RNG_SEED", round.to_string())
            .status();
        match status {
            Ok(s) if s.success() => {}
            Ok(s) => {
                eprintln!("xtask: fuzz round {round} found a failure ({s}); see the test output");
                return Err(());
            }
            Err(e) => {
                eprintln!("xtask: cannot run cargo: {e}");
                return Err(());
            }
        }
    }
    eprintln!("xtask: fuzz: {round} rounds, no failure");
    Ok(())
}
