//! The page's budgets: a release `dist/` in headless Chromium, its wasm size, first frame,
//! frame time and steps per second.

use super::lab_run::{self, Batches, LabRun, LAB_RUN, QUIET_PROBE};
use super::script::measure_script;
use crate::page::{all_sizes, build, dist, first_frame_total, page_total, wasm_sizes};
use crate::webdriver::{Browser, PageStart};

/// One backend's page budgets, measured in headless Chromium.
#[derive(Debug, Default, Clone)]
pub struct PageBudgets {
    /// ms from navigation start to the first rendered frame (fresh profile, cold cache).
    pub first_frame_ms: f64,
    /// Mean interval between the page's animation frames, ms.
    pub frame_interval_ms: f64,
    /// Main-thread ms of the page's animation-frame callback (step, sheet, charts, draw):
    /// mean, 95th percentile and max over the measured frames.
    pub frame_ms: [f64; 3],
    /// Frames measured.
    pub frames: usize,
    /// `idlab.stepsPerSecond()` after `idlab.step(20)`.
    pub steps_per_second: f64,
    /// Simulated seconds per real second during `idlab.step(20)`.
    pub step_speed: f64,
    /// The native bench's lab run, in batches, with the host's probe beside them (summed up
    /// by [`LabRun::of`] once every backend is measured).
    pub batches: Batches,
}

/// Frames the frame-time measurement waits for.
const MEASURED_FRAMES: usize = 120;

/// Measures the page on `backend`: first frame, `idlab.step(20)` and `idlab.stepsPerSecond()`
/// on the page as it opens, the lab run's steps per second (paused, [`LAB_RUN`]), then the
/// page's own animation-frame callback (timed by wrapping `window.requestAnimationFrame`,
/// which the page calls every frame) over [`MEASURED_FRAMES`] frames of that run going at 1x
/// (the arm moves, so every frame is drawn: a still arm is not drawn again).
pub fn measure_page(backend: &str) -> Result<PageBudgets, ()> {
    let browser = Browser::start()?;
    browser.open(&format!("?backend={backend}"))?;
    let first_frame_ms = match browser.wait_for_start()? {
        PageStart::Ready {
            backend: shown,
            first_frame_ms,
        } => {
            if !shown.eq_ignore_ascii_case(backend) {
                eprintln!("xtask: bench: asked for {backend}, the page runs {shown}");
                return Err(());
            }
            first_frame_ms
        }
        PageStart::Error(msg) => {
            eprintln!("xtask: bench: the page shows its error banner: {msg}");
            return Err(());
        }
    };
    let steps = browser.run(
        "const t0 = performance.now(); idlab.step(20); const ms = performance.now() - t0; \
         return [idlab.stepsPerSecond(), 20000 / ms].join('|');",
    )?;
    let s: Vec<f64> = steps.split('|').filter_map(|x| x.parse().ok()).collect();
    if s.len() != 2 {
        eprintln!("xtask: bench: unexpected step measurement `{steps}`");
        return Err(());
    }
    let batches = lab_run::measure(&browser)?;
    let frames_script = format!(
        r#"const done = arguments[arguments.length - 1];
idlab.loadScenario({LAB_RUN});
idlab.setRunning(true);
const n = {MEASURED_FRAMES};
const original = window.requestAnimationFrame;
const busy = [], gaps = [];
let last = null;
window.requestAnimationFrame = function (cb) {{
  return original.call(window, function (ts) {{
    const t0 = performance.now();
    try {{ cb(ts); }} finally {{
      if (busy.length < n) {{
        busy.push(performance.now() - t0);
        if (last !== null) gaps.push(ts - last);
        last = ts;
      }}
    }}
  }});
}};
const started = performance.now();
(function poll() {{
  if (busy.length >= n || performance.now() - started > 20000) {{
    window.requestAnimationFrame = original;
    if (busy.length === 0) {{ done('none'); return; }}
    const mean = a => a.reduce((s, x) => s + x, 0) / Math.max(a.length, 1);
    const sorted = busy.slice().sort((a, b) => a - b);
    const p95 = sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * 0.95))];
    done([busy.length, mean(gaps), mean(busy), p95, sorted[sorted.length - 1]].join('|'));
  }} else setTimeout(poll, 50);
}})();"#
    );
    let frames = browser.run_async(&frames_script)?;
    if frames == "none" {
        eprintln!("xtask: bench: the page requested no animation frame in 20 s");
        return Err(());
    }
    let f: Vec<f64> = frames.split('|').filter_map(|x| x.parse().ok()).collect();
    if f.len() != 5 {
        eprintln!("xtask: bench: unexpected frame measurement `{frames}`");
        return Err(());
    }
    Ok(PageBudgets {
        batches,
        first_frame_ms,
        frame_interval_ms: f[1],
        frame_ms: [f[2], f[3], f[4]],
        frames: f[0] as usize,
        steps_per_second: s[0],
        step_speed: s[1],
    })
}

/// `cargo xtask bench --page [--no-build]`: builds `dist/`, measures it on WebGL2 and WebGPU
/// and prints the page's budgets as a table.
pub fn bench_page(build_first: bool, json: bool) -> Result<(), ()> {
    if build_first {
        build()?;
    }
    let sizes = wasm_sizes(&dist());
    let Some(&(_, raw, gz)) = sizes.first() else {
        eprintln!("xtask: bench: no .wasm in dist/; run `cargo xtask build`");
        return Err(());
    };
    let (total_raw, total_gz) = page_total(&dist());
    let (_, first_gz) = first_frame_total(&dist());
    let backends = ["webgl2", "webgpu"];
    let mut measured = Vec::new();
    for b in backends {
        eprintln!("xtask: bench: measuring the page on {b}");
        measured.push(measure_page(b)?);
    }
    // A quiet host is the fastest probe of either backend's run.
    let quiet_ms = measured
        .iter()
        .map(|m| m.batches.fastest_probe_ms())
        .fold(f64::INFINITY, f64::min);
    let runs: Vec<LabRun> = measured
        .iter()
        .map(|m| LabRun::of(&m.batches, quiet_ms))
        .collect();
    eprintln!("xtask: bench: timing the shipped computed-torque script in the page");
    let script = measure_script()?;
    if json {
        for ((b, m), r) in backends.iter().zip(&measured).zip(&runs) {
            println!(
                "{{\"backend\":\"{b}\",\"wasm_bytes\":{raw},\"wasm_gzip_bytes\":{},\"first_frame_ms\":{:.1},\"frame_interval_ms\":{:.2},\"frame_ms_mean\":{:.3},\"steps_per_s\":{:.0},\"step_speed\":{:.2},\"lab_run_steps_per_s\":{:.0},\"lab_run_best_steps_per_s\":{:.0},\"lab_run_call_ms\":{:.3},\"lab_run_probe_best_ms\":{:.1},\"lab_run_probe_pct\":{:.0},\"lab_run_probe_min_pct\":{:.0},\"lab_run_quiet_batches\":{},\"lab_run_quiet_steps_per_s\":{}}}",
                gz.map_or_else(|| "null".to_string(), |g| g.to_string()),
                m.first_frame_ms,
                m.frame_interval_ms,
                m.frame_ms[0],
                m.steps_per_second,
                m.step_speed,
                r.steps_per_s[0],
                r.steps_per_s[1],
                m.batches.call_ms,
                r.probe_best_ms,
                r.probe_pct[0],
                r.probe_pct[1],
                r.quiet_batches,
                r
                    .quiet_steps_per_s
                    .map_or_else(|| "null".to_string(), |v| format!("{v:.0}"))
            );
        }
        println!(
            "{{\"page_bytes\":{total_raw},\"page_gzip_bytes\":{total_gz},\"first_frame_gzip_bytes\":{first_gz},\"script_call_us\":{:.2},\"script_ms_per_sim_s_40ms\":{:.2},\"script_ms_per_sim_s_1ms\":{:.2},\"built_in_ms_per_sim_s_40ms\":{:.2},\"built_in_ms_per_sim_s_1ms\":{:.2}}}",
            script.call_us,
            script.scripted_ms_per_s[0],
            script.scripted_ms_per_s[1],
            script.built_in_ms_per_s[0],
            script.built_in_ms_per_s[1]
        );
        return Ok(());
    }
    let mb = |b: u64| format!("{:.2} MB", b as f64 / 1_000_000.0);
    let mut rows: Vec<(String, String, String, String)> = vec![
        (
            "release .wasm, raw".into(),
            mb(raw),
            "(the same file)".into(),
            String::new(),
        ),
        (
            "release .wasm, gzip -9".into(),
            gz.map_or_else(|| "?".into(), mb),
            "(the same file)".into(),
            String::new(),
        ),
        (
            "page wasm+js+css+woff2, raw".into(),
            mb(total_raw),
            "(the same files)".into(),
            String::new(),
        ),
        (
            "page wasm+js+css+woff2, gzip -9".into(),
            mb(total_gz),
            "(the same files)".into(),
            String::new(),
        ),
        (
            "loaded before the first frame, gzip -9".into(),
            mb(first_gz),
            "(all but the editor and KaTeX)".into(),
            "< 1.5 MB".into(),
        ),
    ];
    // What else the page loads: the JavaScript bundles (one row each) and everything in all.
    let files = all_sizes(&dist());
    for (path, raw, gz) in &files {
        let in_js = path.parent().is_some_and(|p| p.ends_with("js"));
        if in_js {
            let name = path.file_name().unwrap_or_default().to_string_lossy();
            rows.push((
                format!("js/{name}, raw / gzip -9"),
                format!(
                    "{:.1} / {:.1} KB",
                    *raw as f64 / 1000.0,
                    *gz as f64 / 1000.0
                ),
                "(the same file)".into(),
                String::new(),
            ));
        }
    }
    // The fonts the bundles' stylesheets name, if any, together.
    let fonts: Vec<_> = files
        .iter()
        .filter(|(p, _, _)| p.parent().is_some_and(|d| d.ends_with("fonts")))
        .collect();
    if !fonts.is_empty() {
        let raw: u64 = fonts.iter().map(|f| f.1).sum();
        let gz: u64 = fonts.iter().map(|f| f.2).sum();
        rows.push((
            format!("js/fonts/ ({} files), raw / gzip -9", fonts.len()),
            format!("{:.1} / {:.1} KB", raw as f64 / 1000.0, gz as f64 / 1000.0),
            "(the same files)".into(),
            String::new(),
        ));
    }
    let total_gz: u64 = files.iter().map(|f| f.2).sum();
    rows.push((
        "dist/ in all, gzip -9".into(),
        mb(total_gz),
        "(the same files)".into(),
        "< 1.5 MB".into(),
    ));
    // Each row from a backend's budgets and its lab run.
    let per = |f: &dyn Fn(&PageBudgets, &LabRun) -> String| -> (String, String) {
        (f(&measured[0], &runs[0]), f(&measured[1], &runs[1]))
    };
    let mut row = |name: &str, f: &dyn Fn(&PageBudgets, &LabRun) -> String, aim: &str| {
        let (a, b) = per(f);
        rows.push((name.to_string(), a, b, aim.to_string()));
    };
    row(
        "navigation to first frame",
        &|m, _| format!("{:.0} ms", m.first_frame_ms),
        "< 2000 ms",
    );
    row(
        "frame interval (mean)",
        &|m, _| {
            format!(
                "{:.1} ms = {:.0} fps",
                m.frame_interval_ms,
                1000.0 / m.frame_interval_ms
            )
        },
        "16.7 ms = 60 fps",
    );
    row("frames measured", &|m, _| m.frames.to_string(), "");
    row(
        "main-thread ms/frame mean",
        &|m, _| format!("{:.2} ms", m.frame_ms[0]),
        "< 16.7 ms",
    );
    row(
        "main-thread ms/frame p95, max",
        &|m, _| format!("{:.1}, {:.1} ms", m.frame_ms[1], m.frame_ms[2]),
        "",
    );
    row(
        "sim steps/s (stepsPerSecond)",
        &|m, _| format!("{:.0}", m.steps_per_second),
        "1000 = 1x, 10000 = 10x",
    );
    row(
        "idlab.step(20) speed",
        &|m, _| format!("{:.1}x real time", m.step_speed),
        "",
    );
    row(
        "lab run steps/s, median / best",
        &|_, r| {
            format!(
                "{:.0} / {:.0} k",
                r.steps_per_s[0] / 1000.0,
                r.steps_per_s[1] / 1000.0
            )
        },
        "native bench's run",
    );
    row(
        "host probe: best; median / min",
        &|_, r| {
            format!(
                "{:.1} ms; {:.0} / {:.0} %",
                r.probe_best_ms, r.probe_pct[0], r.probe_pct[1]
            )
        },
        "of the bench's best: 100 = quiet",
    );
    let quiet_aim = format!("batches, probe >= {:.0} %", 100.0 * QUIET_PROBE);
    row(
        "lab run on a quiet host, median",
        &|_, r| match r.quiet_steps_per_s {
            Some(v) => format!("{:.0} k ({} of {})", v / 1000.0, r.quiet_batches, r.batches),
            None => "none quiet".to_string(),
        },
        &quiet_aim,
    );
    row(
        "idlab.step(0) on that run",
        &|m, _| format!("{:.2} ms", m.batches.call_ms),
        "a call's cost beside its steps",
    );
    rows.push((
        "script control() call (1 ms)".into(),
        format!("{:.1} us", script.call_us),
        "(WebGL2 page)".into(),
        "scripted - built-in".into(),
    ));
    for (k, period) in ["40 ms", "1 ms"].into_iter().enumerate() {
        rows.push((
            format!("1 sim s at {period}: script"),
            format!("{:.1} ms", script.scripted_ms_per_s[k]),
            format!("built-in {:.1} ms", script.built_in_ms_per_s[k]),
            String::new(),
        ));
    }
    let widths = [30, 22, 22, 18];
    let line = |c: [&str; 4]| {
        println!(
            "{:<w0$} {:>w1$} {:>w2$}   {:<w3$}",
            c[0],
            c[1],
            c[2],
            c[3],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2],
            w3 = widths[3]
        );
    };
    println!();
    println!("page budgets (headless Chromium, SwiftShader; {MEASURED_FRAMES} frames of the lab run at 1x, drawn as the arm moves)");
    line(["budget", "WebGL2", "WebGPU", "aim"]);
    line([
        "-".repeat(30).as_str(),
        &"-".repeat(22),
        &"-".repeat(22),
        &"-".repeat(18),
    ]);
    for (name, a, b, aim) in &rows {
        line([name, a, b, aim]);
    }
    Ok(())
}
