//! `cargo xtask bench`: the core's and the script engine's benchmarks, then the page's budgets measured in headless
//! Chromium.

use std::process::{Command, Stdio};

use crate::page::{build, dist, wasm_sizes};
use crate::webdriver::{Browser, PageStart};

/// `cargo xtask bench [--native|--page] [--json] [--peer BIN [--rounds N]] [--no-build] [filter]`: the
/// core's benchmarks (ns per call; a filter keeps the rows whose robot, routine or controller
/// contains it, and skips the page), then the page's budgets from a release `dist/` in
/// headless Chromium.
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
    if native {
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

/// Stdout of a command (stderr goes to ours), or Err when it fails.
fn captured(program: &str, args: &[&str]) -> Result<String, ()> {
    eprintln!("xtask: $ {program} {}", args.join(" "));
    match Command::new(program)
        .args(args)
        .stderr(Stdio::inherit())
        .output()
    {
        Ok(out) if out.status.success() => Ok(String::from_utf8_lossy(&out.stdout).into_owned()),
        Ok(out) => {
            eprintln!(
                "xtask: `{program} {}` failed ({})",
                args.join(" "),
                out.status
            );
            Err(())
        }
        Err(e) => {
            eprintln!("xtask: cannot run `{program}`: {e}");
            Err(())
        }
    }
}

/// The peer's keys for the core's routine names, in the peer's order.
const PEER_KEYS: [(&str, &str); 5] = [
    ("crba", "crba_ns"),
    ("coriolis", "coriolis_ns"),
    ("gravity", "gravity_ns"),
    ("rnea", "rnea_ns"),
    ("forward_dynamics", "aba_ns"),
];

fn json_lines(text: &str) -> impl Iterator<Item = serde_json::Value> + '_ {
    text.lines().filter_map(|l| serde_json::from_str(l).ok())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// One of the core's rows, its numbers the medians over the runs.
struct Row {
    robot: String,
    routine: String,
    controller: String,
    ns: f64,
    json: String,
}

fn median_rows(runs: &[String]) -> Vec<Row> {
    let parsed: Vec<Vec<serde_json::Value>> =
        runs.iter().map(|r| json_lines(r).collect()).collect();
    let key = |v: &serde_json::Value| {
        let s = |k: &str| v[k].as_str().unwrap_or("").to_string();
        (s("robot"), s("routine"), s("controller"))
    };
    let mut rows = Vec::new();
    for first in parsed.first().map_or(&[][..], Vec::as_slice) {
        let (robot, routine, controller) = key(first);
        let same: Vec<&serde_json::Value> = parsed
            .iter()
            .flatten()
            .filter(|v| key(v) == (robot.clone(), routine.clone(), controller.clone()))
            .collect();
        let ns = median(same.iter().filter_map(|v| v["ns"].as_f64()).collect());
        let runs = same.len();
        let json = if controller.is_empty() {
            format!("{{\"robot\":\"{robot}\",\"routine\":\"{routine}\",\"ns\":{ns:.1},\"runs\":{runs}}}")
        } else {
            let steps = median(
                same.iter()
                    .filter_map(|v| v["steps_per_s"].as_f64())
                    .collect(),
            );
            format!(
                "{{\"robot\":\"{robot}\",\"routine\":\"{routine}\",\"controller\":\"{controller}\",\"ns\":{ns:.1},\"steps_per_s\":{steps:.0},\"runs\":{runs}}}"
            )
        };
        rows.push(Row {
            robot,
            routine,
            controller,
            ns,
            json,
        });
    }
    rows
}

/// The peer's numbers per robot, medians over its runs.
struct PeerRow {
    robot: String,
    ns: Vec<(&'static str, f64)>,
    json: String,
}

fn median_peer(runs: &[String]) -> Vec<PeerRow> {
    let lines: Vec<serde_json::Value> = runs.iter().flat_map(|r| json_lines(r)).collect();
    let mut robots: Vec<String> = Vec::new();
    for l in &lines {
        if let Some(r) = l["robot"].as_str() {
            if !robots.iter().any(|x| x == r) {
                robots.push(r.to_string());
            }
        }
    }
    robots
        .into_iter()
        .map(|robot| {
            let mine: Vec<&serde_json::Value> = lines
                .iter()
                .filter(|l| l["robot"] == robot.as_str())
                .collect();
            let peer = mine[0]["peer"].as_str().unwrap_or("peer").to_string();
            let ns: Vec<(&'static str, f64)> = PEER_KEYS
                .iter()
                .map(|&(routine, key)| {
                    (
                        routine,
                        median(mine.iter().filter_map(|l| l[key].as_f64()).collect()),
                    )
                })
                .collect();
            let fields: String = PEER_KEYS
                .iter()
                .zip(&ns)
                .map(|((_, key), (_, v))| format!(",\"{key}\":{v:.1}"))
                .collect();
            let json = format!(
                "{{\"peer\":\"{peer}\",\"robot\":\"{robot}\"{fields},\"runs\":{}}}",
                mine.len()
            );
            PeerRow { robot, ns, json }
        })
        .collect()
}

/// A table of the core's rows with the peer's median where it has the routine.
fn print_comparison(ours: &[Row], theirs: &[PeerRow]) {
    println!(
        "{:<18} {:<18} {:<16} {:>10} {:>14} {:>10}",
        "robot", "routine", "controller", "idlab ns", "pinocchio ns", "speed-up"
    );
    for row in ours {
        let peer = theirs
            .iter()
            .find(|p| p.robot == row.robot)
            .and_then(|p| p.ns.iter().find(|(r, _)| *r == row.routine))
            .map(|&(_, v)| v);
        let (peer_ns, ratio) = match peer {
            Some(p) => (format!("{p:.1}"), format!("{:.2}x", p / row.ns)),
            None => (String::new(), String::new()),
        };
        let steps = if row.controller.is_empty() {
            String::new()
        } else {
            format!("  {:.2} M steps/s", 1e3 / row.ns)
        };
        println!(
            "{:<18} {:<18} {:<16} {:>10.1} {peer_ns:>14} {ratio:>10}{steps}",
            row.robot, row.routine, row.controller, row.ns
        );
    }
}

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
}

/// Frames the frame-time measurement waits for.
const MEASURED_FRAMES: usize = 120;

/// Measures the page on `backend`: first frame, the page's own animation-frame callback
/// (timed by wrapping `window.requestAnimationFrame`, which the page calls every frame) over
/// [`MEASURED_FRAMES`] frames, then `idlab.step(20)` and `idlab.stepsPerSecond()`.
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
    let frames_script = format!(
        r#"const done = arguments[arguments.length - 1];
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
    let steps = browser.run(
        "const t0 = performance.now(); idlab.step(20); const ms = performance.now() - t0; \
         return [idlab.stepsPerSecond(), 20000 / ms].join('|');",
    )?;
    let s: Vec<f64> = steps.split('|').filter_map(|x| x.parse().ok()).collect();
    if s.len() != 2 {
        eprintln!("xtask: bench: unexpected step measurement `{steps}`");
        return Err(());
    }
    Ok(PageBudgets {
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
    let backends = ["webgl2", "webgpu"];
    let mut measured = Vec::new();
    for b in backends {
        eprintln!("xtask: bench: measuring the page on {b}");
        measured.push(measure_page(b)?);
    }
    if json {
        for (b, m) in backends.iter().zip(&measured) {
            println!(
                "{{\"backend\":\"{b}\",\"wasm_bytes\":{raw},\"wasm_gzip_bytes\":{},\"first_frame_ms\":{:.1},\"frame_interval_ms\":{:.2},\"frame_ms_mean\":{:.3},\"steps_per_s\":{:.0},\"step_speed\":{:.2}}}",
                gz.map_or_else(|| "null".to_string(), |g| g.to_string()),
                m.first_frame_ms,
                m.frame_interval_ms,
                m.frame_ms[0],
                m.steps_per_second,
                m.step_speed
            );
        }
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
            "< 1.5 MB".into(),
        ),
    ];
    let per = |f: &dyn Fn(&PageBudgets) -> String| -> (String, String) {
        (f(&measured[0]), f(&measured[1]))
    };
    let mut row = |name: &str, f: &dyn Fn(&PageBudgets) -> String, aim: &str| {
        let (a, b) = per(f);
        rows.push((name.to_string(), a, b, aim.to_string()));
    };
    row(
        "navigation to first frame",
        &|m| format!("{:.0} ms", m.first_frame_ms),
        "",
    );
    row(
        "frame interval (mean)",
        &|m| {
            format!(
                "{:.1} ms = {:.0} fps",
                m.frame_interval_ms,
                1000.0 / m.frame_interval_ms
            )
        },
        "16.7 ms = 60 fps",
    );
    row("frames measured", &|m| m.frames.to_string(), "");
    row(
        "main-thread ms/frame mean",
        &|m| format!("{:.2} ms", m.frame_ms[0]),
        "< 16.7 ms",
    );
    row(
        "main-thread ms/frame p95, max",
        &|m| format!("{:.1}, {:.1} ms", m.frame_ms[1], m.frame_ms[2]),
        "",
    );
    row(
        "sim steps/s (stepsPerSecond)",
        &|m| format!("{:.0}", m.steps_per_second),
        "1000 = 1x, 10000 = 10x",
    );
    row(
        "idlab.step(20) speed",
        &|m| format!("{:.1}x real time", m.step_speed),
        "",
    );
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
    println!("page budgets (headless Chromium, SwiftShader; {MEASURED_FRAMES} frames at the lab's start, running at 1x)");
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
