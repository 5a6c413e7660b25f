//! The page bench's lab run: the native bench's lab row stepped in the paused page, batch by
//! batch, with a probe of the host's state timed between the batches.
//!
//! The machine's speed for the step changes by up to 2x from second to second, natively as
//! much as in the page, with nothing else running in this machine: something outside it
//! shares the cores' level-2 caches (docs/performance.md, "The step in the browser, alone"). A pointer chase
//! through 384 KB (inside the 512 KB level-2 cache of a core) slows with it, by as much; one
//! through 16 KB does not. So the probe says for each batch whether the host was quiet, and
//! the bench gives the batches timed on a quiet host beside all of them.

use super::peer::median;
use crate::webdriver::Browser;

/// The native bench's lab row (`cargo bench -p idlab-core --bench dynamics -- lab`, computed
/// torque): the horizontal SCARA on SimTwo's plant (friction on), computed torque at wn 5 and
/// 40 ms, the pen down on a circle from (0.3, -0.6, 0.075), 1 ms steps, as a scenario. In the
/// page the plant stands on RotUp's hinge, as every lab run does.
pub const LAB_RUN: &str = r#"{"robot":"scara-horizontal","controller":{"kind":"computed-torque","wn":[5,5,5]},"reference":{"circle":{"center":[0.6,0.2],"z":-0.075,"radius":0.15,"period_s":4}},"q0":[0.3,-0.6,0.075],"duration_s":600}"#;

/// Timed `idlab.step(LAB_RUN_BATCH_S)` calls on [`LAB_RUN`], after [`LAB_RUN_SETTLE_S`] and
/// [`LAB_RUN_QUIET_MS`].
const LAB_RUN_BATCHES: usize = 25;

/// Simulated seconds per timed call: 20,000 steps, about 20 ms at 1 M steps/s, so that the
/// page's clock (0.1 ms steps in Chromium without cross-origin isolation) and the call's own
/// cost (the panels' refresh, [`Batches::call_ms`]) are each about 1 % of a batch or less.
/// With 4 s calls (the first version) both were several percent.
const LAB_RUN_BATCH_S: f64 = 20.0;

/// Simulated seconds before the timed calls: the arm onto the circle, the engine's code for
/// the run compiled by its optimizing tier. With the batches this stays inside the run's 600 s.
const LAB_RUN_SETTLE_S: f64 = 30.0;
const _: () = assert!(LAB_RUN_SETTLE_S + LAB_RUN_BATCHES as f64 * LAB_RUN_BATCH_S < 600.0);

/// Real ms the paused page is left before the timed calls: it draws the loaded lab once and
/// then nothing (the view and the charts draw only what changed), so that the GPU's work on
/// what it drew (SwiftShader's threads, on the machine's other core) is done before the first
/// batch. The lab run is timed before the frames of the moving arm, whose drawing outlasted a
/// 1 s wait on WebGL2.
const LAB_RUN_QUIET_MS: u32 = 2000;

/// A batch counts as timed on a quiet host when the probe, on both sides of it, took at most
/// 1 / 0.75 of the bench's fastest probe (either backend's run). Batch by batch (docs/performance.md, "The step in the browser, alone"),
/// in node: the probe at 89-100 % of its best beside steps at 0.95-1.04 M steps/s, at 33-75 %
/// beside 0.42-0.75 M; in the page (its first, shorter version): 65-100 % beside 1.0-1.25 M,
/// 37-60 % beside 0.52-0.65 M.
pub const QUIET_PROBE: f64 = 0.75;

/// A lab run as the page timed it: each batch's steps per second and the probe's ms before
/// the first batch, between each two and after the last (one more than the batches).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Batches {
    steps_per_s: Vec<f64>,
    probe_ms: Vec<f64>,
    /// ms of one `idlab.step(0)` on that run: what every `idlab.step` call costs beside its
    /// steps (the sheet's, the script's, the guide's and the ghost's panels refreshed once).
    pub call_ms: f64,
}

impl Batches {
    /// `None` unless both lists are there, in those numbers, finite and positive.
    pub fn new(steps_per_s: Vec<f64>, probe_ms: Vec<f64>, call_ms: f64) -> Option<Batches> {
        let good = |v: &[f64]| !v.is_empty() && v.iter().all(|x| x.is_finite() && *x > 0.0);
        let fits = good(&steps_per_s) && good(&probe_ms) && probe_ms.len() == steps_per_s.len() + 1;
        fits.then_some(Batches {
            steps_per_s,
            probe_ms,
            call_ms,
        })
    }

    /// The probe's fastest time in the run, ms.
    pub fn fastest_probe_ms(&self) -> f64 {
        self.probe_ms.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// A lab run's steps per second, and the host's state during it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LabRun {
    /// Median and best of every batch.
    pub steps_per_s: [f64; 2],
    /// The probe's fastest time in the run, ms: 6.5-7.0 ms here on a quiet host, from run to
    /// run; longer when the host was busy through the whole run.
    pub probe_best_ms: f64,
    /// The probe's speed beside each batch as a share of the quiet host's (the fastest probe
    /// of the whole bench), %: median and least over the batches.
    pub probe_pct: [f64; 2],
    /// Batches timed.
    pub batches: usize,
    /// Of them, those timed on a quiet host ([`QUIET_PROBE`]).
    pub quiet_batches: usize,
    /// Median of those batches; `None` when there was none.
    pub quiet_steps_per_s: Option<f64>,
}

impl LabRun {
    /// The run `b`, its host judged against `quiet_ms`, the probe's fastest time over every
    /// run of the bench (both backends): a run that the host slowed from start to end is then
    /// not taken for quiet.
    pub fn of(b: &Batches, quiet_ms: f64) -> LabRun {
        let own = b.fastest_probe_ms();
        let quiet_ms = quiet_ms.min(own);
        // Each batch is as quiet as the slower of the probes on its two sides.
        let share: Vec<f64> = b
            .probe_ms
            .windows(2)
            .map(|w| 100.0 * quiet_ms / w[0].max(w[1]))
            .collect();
        let quiet: Vec<f64> = b
            .steps_per_s
            .iter()
            .zip(&share)
            .filter(|(_, s)| **s >= 100.0 * QUIET_PROBE)
            .map(|(v, _)| *v)
            .collect();
        LabRun {
            steps_per_s: [median(b.steps_per_s.clone()), max(&b.steps_per_s)],
            probe_best_ms: own,
            probe_pct: [
                median(share.clone()),
                share.iter().copied().fold(f64::INFINITY, f64::min),
            ],
            batches: b.steps_per_s.len(),
            quiet_batches: quiet.len(),
            quiet_steps_per_s: (!quiet.is_empty()).then(|| median(quiet)),
        }
    }
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Loads [`LAB_RUN`] into the paused page, settles it, leaves it [`LAB_RUN_QUIET_MS`], then
/// times [`LAB_RUN_BATCHES`] calls of `idlab.step(LAB_RUN_BATCH_S)`, the probe before each
/// and after the last, and 50 `idlab.step(0)`; all in one script, so that the page draws no
/// frame between them.
pub fn measure(browser: &Browser) -> Result<Batches, ()> {
    // The probe: a chase through one cycle over 384 KB, a 64-byte line per hop, in an order
    // fixed by a xorshift so that every run chases the same; a million hops, 7-20 ms (the
    // page's clock moves in 0.1 ms).
    let reply = browser.run_async(&format!(
        "const done = arguments[arguments.length - 1]; \
         const lines = 384 * 16, a = new Int32Array(lines * 16), p = []; \
         for (let i = 0; i < lines; i++) p.push(i); \
         let x = 2463534242; \
         for (let i = lines - 1; i > 0; i--) {{ x ^= x << 13; x ^= x >>> 17; x ^= x << 5; \
           const j = (x >>> 0) % (i + 1); const t = p[i]; p[i] = p[j]; p[j] = t; }} \
         for (let i = 0; i < lines; i++) a[p[i] * 16] = p[(i + 1) % lines] * 16; \
         const probe = () => {{ let j = 0; const t0 = performance.now(); \
           for (let i = 0; i < 1000000; i++) j = a[j]; \
           const ms = performance.now() - t0; return j < 0 ? -1 : ms; }}; \
         for (let i = 0; i < 10; i++) probe(); \
         idlab.setRunning(false); idlab.loadScenario({LAB_RUN}); idlab.step({LAB_RUN_SETTLE_S}); \
         setTimeout(() => {{ const r = [], q = [probe()]; \
         for (let i = 0; i < {LAB_RUN_BATCHES}; i++) {{ const t0 = performance.now(); \
           idlab.step({LAB_RUN_BATCH_S}); r.push({LAB_RUN_BATCH_S} * 1000 / ((performance.now() - t0) / 1000)); \
           q.push(probe()); }} \
         const calls = 50, t0 = performance.now(); \
         for (let i = 0; i < calls; i++) idlab.step(0); \
         const call = (performance.now() - t0) / calls; \
         done([r.join(','), q.join(','), call].join('|')); }}, {LAB_RUN_QUIET_MS});"
    ))?;
    let numbers = |s: &str| -> Vec<f64> { s.split(',').filter_map(|x| x.parse().ok()).collect() };
    let parts: Vec<&str> = reply.split('|').collect();
    let run = match parts[..] {
        [r, q, call] => call
            .parse()
            .ok()
            .and_then(|call| Batches::new(numbers(r), numbers(q), call)),
        _ => None,
    };
    run.ok_or_else(|| eprintln!("xtask: bench: unexpected lab-run measurement `{reply}`"))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn run(steps: &[f64], probe: &[f64], quiet_ms: f64) -> LabRun {
        LabRun::of(
            &Batches::new(steps.to_vec(), probe.to_vec(), 0.3).unwrap(),
            quiet_ms,
        )
    }

    #[test]
    fn batches_beside_a_slow_probe_are_left_out_of_the_quiet_median() {
        // Five batches; the probe slow (2x) around the fourth and fifth.
        let steps = [1.10e6, 1.20e6, 1.00e6, 0.50e6, 0.55e6];
        let probe = [3.0, 3.1, 3.0, 3.2, 6.0, 6.2];
        let r = run(&steps, &probe, f64::INFINITY);
        assert_eq!(r.steps_per_s, [1.00e6, 1.20e6]);
        assert_eq!((r.batches, r.quiet_batches), (5, 3));
        assert_eq!(r.quiet_steps_per_s, Some(1.10e6));
        // Shares: 3/3.1, 3/3.1, 3/3.2, 3/6, 3/6.2.
        assert!((r.probe_pct[0] - 100.0 * 3.0 / 3.2).abs() < 1e-9);
        assert!((r.probe_pct[1] - 100.0 * 3.0 / 6.2).abs() < 1e-9);
        assert_eq!(r.probe_best_ms, 3.0);
    }

    #[test]
    fn a_batch_is_as_quiet_as_the_slower_probe_beside_it() {
        // The third probe slow: the batches on both sides of it are not quiet.
        let r = run(&[1.0e6, 2.0e6, 3.0e6], &[1.0, 1.0, 1.5, 1.0], f64::INFINITY);
        assert_eq!(r.quiet_batches, 1);
        assert_eq!(r.quiet_steps_per_s, Some(1.0e6));
        // Two quiet batches: their median is the mean of the two.
        let two = run(&[1.0e6, 2.0e6], &[1.0, 1.0, 1.0], f64::INFINITY);
        assert_eq!(two.quiet_steps_per_s, Some(1.5e6));
        // Exactly at the threshold counts as quiet.
        let at = run(&[1.0e6], &[1.0, 1.0 / QUIET_PROBE], f64::INFINITY);
        assert_eq!(at.quiet_batches, 1);
    }

    #[test]
    fn a_run_slowed_from_start_to_end_is_judged_against_the_quiet_run() {
        // Steady to itself, but twice the other run's fastest probe: nothing quiet.
        let (steps, probe) = ([0.56e6, 0.57e6], [11.0, 11.2, 11.1]);
        let alone = run(&steps, &probe, f64::INFINITY);
        assert_eq!(alone.quiet_batches, 2);
        let judged = run(&steps, &probe, 6.5);
        assert_eq!((judged.quiet_batches, judged.quiet_steps_per_s), (0, None));
        assert_eq!(judged.probe_best_ms, 11.0);
        assert!((judged.probe_pct[1] - 100.0 * 6.5 / 11.2).abs() < 1e-9);
        // A reference slower than the run's own probe is not used.
        assert_eq!(run(&steps, &probe, 20.0), alone);
    }

    #[test]
    fn replies_that_are_not_a_run_are_refused() {
        // The probe's count must be one more than the batches', every number finite and > 0.
        assert!(Batches::new(vec![1.0e6], vec![1.0, 1.0], 0.0).is_some());
        assert_eq!(Batches::new(vec![1.0e6], vec![1.0], 0.0), None);
        assert_eq!(Batches::new(vec![], vec![1.0], 0.0), None);
        assert_eq!(Batches::new(vec![1.0e6], vec![1.0, f64::NAN], 0.0), None);
        assert_eq!(Batches::new(vec![1.0e6], vec![1.0, -1.0], 0.0), None);
        assert_eq!(Batches::new(vec![f64::INFINITY], vec![1.0, 1.0], 0.0), None);
    }
}
