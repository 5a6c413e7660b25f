//! The native side: `wasm-step RUN` prints the same line as `run.mjs` does for the wasm.

use std::time::Instant;

/// Steps per timed batch, and batches.
const BATCH: u32 = 20_000;
const BATCHES: usize = 25;

fn main() {
    let which = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0);
    if wasm_step::setup(which) != 0 {
        eprintln!("wasm-step: no run {which} (0-3)");
        std::process::exit(2);
    }
    wasm_step::run(5 * BATCH);
    let mut ns: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t = Instant::now();
            wasm_step::run(BATCH);
            t.elapsed().as_nanos() as f64 / f64::from(BATCH)
        })
        .collect();
    ns.sort_by(f64::total_cmp);
    let pair = |f: extern "C" fn(u32) -> f64| {
        f(100_000);
        let t = Instant::now();
        std::hint::black_box(f(1_000_000));
        t.elapsed().as_nanos() as f64 / 1e6
    };
    println!(
        "native run {which}: step median {:.0} ns, best {:.0} ns ({:.3} M steps/s); sin_cos std {:.1} ns, libm {:.1} ns",
        ns[BATCHES / 2],
        ns[0],
        1e3 / ns[0],
        pair(wasm_step::std_sin_cos),
        pair(wasm_step::libm_sincos)
    );
}
