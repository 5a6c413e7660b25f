//! The script engine's cost, natively (`cargo bench -p idlab-script`, also run by
//! `cargo xtask bench`): ns per `control` call of the shipped computed-torque script (the
//! reference sample, all_terms, the state s, the Rhai call and reading its command), and the
//! wall time of one simulated second with the script as the controller at 40 ms and at 1 ms,
//! beside the built-in computed torque's.
//!
//! A plain harness as the core's: batches sized to about 20 ms, the median batch.

use std::hint::black_box;
use std::time::Instant;

use idlab_core::lab::scenario::Scenario;
use idlab_core::Session;
use idlab_script::{Script, ScriptRunner};

const BATCHES: usize = 15;
const BATCH_TARGET_S: f64 = 0.02;
const WN: [f64; 3] = [5.0; 3];

/// Median seconds per call of `f` over [`BATCHES`] batches.
fn time(mut f: impl FnMut()) -> f64 {
    let mut iters = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..iters {
            f();
        }
        let dt = t.elapsed().as_secs_f64();
        if dt > BATCH_TARGET_S / 4.0 {
            iters = ((iters as f64) * BATCH_TARGET_S / dt).max(1.0) as usize;
            break;
        }
        iters *= 4;
    }
    let mut per_call: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..iters {
                f();
            }
            t.elapsed().as_secs_f64() / iters as f64
        })
        .collect();
    per_call.sort_by(|a, b| a.total_cmp(b));
    per_call[BATCHES / 2]
}

fn solution() -> Script {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/scripts/computed_torque.rhai"
    );
    let text = std::fs::read_to_string(path).expect("the shipped solution");
    Script::compile("computed_torque.rhai", &text).expect("it compiles")
}

fn scenario(period_s: f64) -> Scenario {
    Scenario {
        control_period_s: period_s,
        duration_s: 1.0,
        ..Scenario::default()
    }
}

fn session(period_s: f64) -> Session {
    scenario(period_s)
        .build()
        .expect("the default scenario builds")
}

fn main() {
    let filter = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let wanted = |name: &str| filter.as_deref().is_none_or(|f| name.contains(f));
    println!("idlab-script (the shipped computed-torque script, vertical SCARA, default scenario)");
    if wanted("control call") {
        let mut s = session(0.04);
        // A state away from rest: run a little first.
        s.run_for(0.3).expect("runs");
        let mut runner = ScriptRunner::new(solution(), &s, &WN);
        let per_call = time(|| {
            black_box(runner.command(black_box(&s)).expect("the call succeeds"));
        });
        println!(
            "  control call (reference, all_terms, s, call, command)  {:>10.0} ns",
            per_call * 1e9
        );
        let compile = time(|| {
            black_box(solution());
        });
        println!(
            "  compile and check the script                         {:>10.0} ns",
            compile * 1e9
        );
    }
    for (name, period) in [
        ("simulated second at 40 ms", 0.04),
        ("simulated second at 1 ms", 0.001),
    ] {
        if !wanted(name) {
            continue;
        }
        let scripted = time(|| {
            let mut s = session(period);
            let mut runner = ScriptRunner::new(solution(), &s, &WN);
            runner.run_for(&mut s, 1.0).expect("the run succeeds");
            black_box(s.q()[0]);
        });
        let built_in = time(|| {
            let mut s = session(period);
            s.run_for(1.0).expect("the run succeeds");
            black_box(s.q()[0]);
        });
        println!(
            "  {name}: script {:>8.2} ms, built-in computed torque {:>8.2} ms",
            scripted * 1e3,
            built_in * 1e3
        );
    }
}
