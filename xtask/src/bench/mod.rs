//! `cargo xtask bench`: the core's and the script engine's benchmarks, then the page's budgets measured in headless
//! Chromium.

mod budgets;
mod grade;
mod lab_run;
mod peer;
mod script;

use budgets::bench_page;
use peer::{captured, median_peer, median_rows, print_comparison};

/// `cargo xtask bench [--native|--page] [--json] [--cpu-native] [--peer BIN [--rounds N]] [--no-build] [filter]`: the
/// core's benchmarks (ns per call; a filter keeps the rows whose robot, routine or controller
/// contains it, and skips the page), then the page's budgets from a release `dist/` in
/// headless Chromium.
///
/// The native benches end with the row `grade` ([`grade`]): a class of 60 submissions graded by
/// the release `idlab grade`, as students per minute and the seconds a class of 300 takes; the
/// filter `grade` runs it alone (the core's and the script engine's benches are then skipped),
/// `--no-build` grades with the `target/release/idlab` already built.
///
/// `--json` prints one JSON object per line instead of tables: the core's rows as
/// `{"robot","routine","ns"}` (routines `fk`, `crba`, `coriolis`, `gravity`, `rnea`,
/// `forward_dynamics`, each including the forward kinematics, and more) and
/// `{"robot","routine":"lab_step","controller","ns","steps_per_s"}`, and the page's budgets
/// (only with `--page`) as `{"backend",...}`. `--peer BIN` runs the peer benchmark `BIN`
/// (`/work/shared/bench/build-pinocchio.sh` prints its path) and the core's bench in turn,
/// `--rounds N` times (3 by default) and the peer once more, so that both come from one run on
/// a noisy machine; it prints the medians (the peer's line first, every line with its `runs`),
/// or a table of idlab against the peer.
///
/// `--cpu-native` builds the core's bench for this machine's processor (`-C
/// target-cpu=native`, in `target/cpu-native/`, so that the usual build stays as it is): the
/// peer is built with `-march=native`, so this compares like with like. Rust never fuses a
/// product and a sum into one rounding on its own, so the results are the same bits.
pub fn bench(extra: &[String]) -> Result<(), ()> {
    let (mut native, mut page, mut build_first, mut json) = (true, true, true, false);
    let mut page_asked = false;
    let mut peer = None;
    let mut rounds = PEER_ROUNDS;
    let mut filter = Vec::new();
    let mut args = extra.iter();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--native" => page = false,
            "--page" => {
                native = false;
                page_asked = true;
            }
            "--no-build" => build_first = false,
            "--cpu-native" => {
                // The native benches only; inherited by the cargo commands this task runs.
                page = false;
                std::env::set_var("RUSTFLAGS", "-C target-cpu=native");
                std::env::set_var("CARGO_TARGET_DIR", crate::root().join("target/cpu-native"));
            }
            "--json" => json = true,
            "--peer" => match args.next() {
                Some(bin) => peer = Some(bin.clone()),
                None => {
                    eprintln!("xtask: bench: --peer needs the peer binary's path");
                    return Err(());
                }
            },
            "--rounds" => match args.next().and_then(|r| r.parse().ok()) {
                Some(r) => rounds = r,
                None => {
                    eprintln!("xtask: bench: --rounds needs a number");
                    return Err(());
                }
            },
            other => filter.push(other),
        }
    }
    if json && !page_asked {
        // The page's budgets come as JSON only when asked for (`--page --json`).
        page = false;
    }
    if native && !grade::only(&filter) {
        bench_native(&filter, json, peer.as_deref(), rounds)?;
        // The script engine's bench: ns per `control` call, a simulated second with a script.
        if peer.is_none() && !json {
            let mut args = vec!["bench", "-p", "idlab-script", "--bench", "script"];
            if !filter.is_empty() {
                args.push("--");
                args.extend(filter.iter().copied());
            }
            crate::run("cargo", &args)?;
        }
    }
    // Students graded per minute by the release `idlab grade` (`bench grade` runs it alone).
    if native && peer.is_none() && grade::kept(&filter) {
        grade::bench_grade(build_first, json)?;
    }
    if page && filter.is_empty() {
        bench_page(build_first, json)?;
    }
    Ok(())
}

/// Rounds of the comparison with `--peer` unless `--rounds N` says otherwise: the peer and the
/// core alternate, the peer once more at the end, and each number is the median of its runs.
const PEER_ROUNDS: usize = 3;

/// The core's bench (`cargo bench -p idlab-core --bench dynamics`), with the peer around it.
fn bench_native(filter: &[&str], json: bool, peer: Option<&str>, rounds: usize) -> Result<(), ()> {
    let mut args = vec!["bench", "-p", "idlab-core", "--bench", "dynamics", "--"];
    if json || peer.is_some() {
        args.push("--json");
    }
    args.extend(filter.iter().copied());
    let Some(peer) = peer else {
        return crate::run("cargo", &args);
    };
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for _ in 0..rounds.max(1) {
        theirs.push(captured(peer, &[])?);
        ours.push(captured("cargo", &args)?);
    }
    theirs.push(captured(peer, &[])?);
    let ours = median_rows(&ours);
    let theirs = median_peer(&theirs);
    if json {
        for p in &theirs {
            println!("{}", p.json);
        }
        for r in &ours {
            println!("{}", r.json);
        }
    } else {
        print_comparison(&ours, &theirs);
    }
    Ok(())
}
