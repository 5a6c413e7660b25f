//! `cargo xtask charts`: the served page's charts, as a student reads them, in headless
//! Chromium (the real `dist/` with its uPlot bundle and its Content-Security-Policy; the
//! wasm-bindgen test runner serves no bundle). Against the run's own log (`idlab.exportLog()`):
//! each legend shows the newest value; hovering reads the value at the time under the cursor,
//! on every chart at once; leaving goes back to the newest; a drag zooms the time axis, which
//! stays while the run goes on, and a double click goes back; Freeze holds the charts, Clear
//! empties them; the PNG export works; and no CSP violation.

use std::time::{Duration, Instant};

use crate::webdriver::{Browser, PageStart};

/// The helpers the checks run in the page: a chart's legend as (label, value) rows, one
/// legend value, mouse events on a chart's plot area (with a movement: uPlot ignores a
/// motionless move while dragging).
const HELPERS: &str = r#"
const host = id => document.getElementById(id);
const legend = id => Array.from(host(id).querySelectorAll('.u-legend .u-series')).map(r =>
  [r.querySelector('.u-label')?.textContent ?? '', r.querySelector('.u-value')?.textContent ?? '']);
const value = (id, label) => { const r = legend(id).find(([l]) => l === label); return r ? r[1] : 'missing'; };
const mouse = (id, type, fx, fy) => {
  const over = host(id).querySelector('.u-over');
  const r = over.getBoundingClientRect();
  const e = new MouseEvent(type, { bubbles: true, cancelable: true, button: 0, buttons: type === 'mouseup' ? 0 : 1,
    clientX: r.left + fx * r.width, clientY: r.top + fy * r.height, movementX: 3, view: window });
  over.dispatchEvent(e);
};
"#;

/// How long the charts may take to load and show data.
const LOAD_TIMEOUT: Duration = Duration::from_secs(20);

/// The page's reply to `body` (after [`HELPERS`]).
fn run(browser: &Browser, body: &str) -> Result<String, ()> {
    browser.run(&format!("{HELPERS}\n{body}"))
}

/// A number the legend shows, or Err saying where.
fn number(text: &str, what: &str) -> Result<f64, ()> {
    text.trim()
        .parse()
        .map_err(|_| eprintln!("xtask: charts: {what} shows `{text}`, not a number"))
}

/// The log as rows of numbers (the CSV's header dropped).
fn log_rows(browser: &Browser) -> Result<Vec<Vec<f64>>, ()> {
    let csv = browser.run("return idlab.exportLog();")?;
    Ok(csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').filter_map(|v| v.parse().ok()).collect())
        .collect())
}

/// True if `shown` (the legend's text, 4 significant figures or 3 decimals) reads `want`.
pub fn reads(shown: f64, want: f64) -> bool {
    (shown - want).abs() <= 5e-4 + 6e-4 * want.abs()
}

fn check(ok: bool, what: &str) -> Result<(), ()> {
    if ok {
        eprintln!("xtask: charts: ok: {what}");
        Ok(())
    } else {
        eprintln!("xtask: charts: FAILED: {what}");
        Err(())
    }
}

/// The shown time window "min|max" of a chart.
fn window(browser: &Browser, id: &str) -> Result<(f64, f64), ()> {
    let w = run(
        browser,
        &format!("return host('{id}').dataset.window || '';"),
    )?;
    let (a, b) = w.split_once('|').unwrap_or(("", ""));
    Ok((
        number(a, "the window's start")?,
        number(b, "the window's end")?,
    ))
}

/// Waits (up to [`LOAD_TIMEOUT`]) until `probe` (a function body after [`HELPERS`]) returns
/// "yes": the page redraws the charts every 100 ms, but a loaded machine may take longer.
fn wait_until(browser: &Browser, what: &str, probe: &str) -> Result<(), ()> {
    let started = Instant::now();
    while run(browser, probe)? != "yes" {
        if started.elapsed() > LOAD_TIMEOUT {
            eprintln!("xtask: charts: FAILED: waiting for {what}");
            return Err(());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Ok(())
}

/// Waits until the charts show the log's newest sample.
fn caught_up(browser: &Browser) -> Result<(), ()> {
    wait_until(
        browser,
        "the charts to show the newest sample",
        "const csv = idlab.exportLog().trim().split('\\n'); const last = csv[csv.length - 1].split(',')[0]; \
         return Math.abs(Number(value('chart-q', 't (s)')) - Number(last)) < 0.001 ? 'yes' : 'no';",
    )
}

/// Gives the page time for a few chart refreshes (where nothing may change).
fn refresh() {
    std::thread::sleep(Duration::from_millis(600));
}

/// `cargo xtask charts` (a stage of `cargo xtask test`): on the built `dist/`.
pub fn charts() -> Result<(), ()> {
    let browser = Browser::start()?;
    browser.open("?backend=webgl2")?;
    if let PageStart::Error(msg) = browser.wait_for_start()? {
        eprintln!("xtask: charts: the page shows its error banner: {msg}");
        return Err(());
    }
    // Let the run log a while, with the charts loaded.
    let started = Instant::now();
    loop {
        let state = run(
            &browser,
            "const s = host('chart-status'); if (s && !s.hidden) return 'failed|' + s.textContent; \
             return document.querySelectorAll('.chart .uplot').length + '|' + value('chart-q', 'q1 (deg)');",
        )?;
        if let Some(why) = state.strip_prefix("failed|") {
            eprintln!("xtask: charts: {why}");
            return Err(());
        }
        let (count, v) = state.split_once('|').unwrap_or(("0", ""));
        if count == "7" && v.parse::<f64>().is_ok() {
            break;
        }
        if started.elapsed() > LOAD_TIMEOUT {
            eprintln!("xtask: charts: after {LOAD_TIMEOUT:?}: {count} charts, q1 shows `{v}`");
            return Err(());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    // Move the arm (DK's defaults) and pause, so that the values stand still.
    browser.run("idlab.press('dk-go'); idlab.step(1.5); idlab.setRunning(false); return '';")?;
    caught_up(&browser)?;

    // The legend's live values are the log's newest row (t, q1 in deg, V2, P1 = V1 I1).
    let rows = log_rows(&browser)?;
    let n = 3;
    let last = rows
        .last()
        .ok_or_else(|| eprintln!("xtask: charts: empty log"))?;
    let (q, v, i) = (1, 1 + 4 * n, 1 + 5 * n);
    let live_t = number(&run(&browser, "return value('chart-q', 't (s)');")?, "t")?;
    let live_q1 = number(
        &run(&browser, "return value('chart-q', 'q1 (deg)');")?,
        "q1",
    )?;
    let live_v2 = number(&run(&browser, "return value('chart-v', 'V2 (V)');")?, "V2")?;
    let live_p1 = number(&run(&browser, "return value('chart-p', 'P1 (W)');")?, "P1")?;
    check(
        reads(live_t, last[0]),
        &format!("live t {live_t} = newest {}", last[0]),
    )?;
    check(
        reads(live_q1, last[q].to_degrees()),
        &format!(
            "live q1 {live_q1} deg = newest {} deg",
            last[q].to_degrees()
        ),
    )?;
    check(
        reads(live_v2, last[v + 1]),
        &format!("live V2 {live_v2} = newest {}", last[v + 1]),
    )?;
    let p1 = last[v] * last[i];
    check(
        reads(live_p1, p1),
        &format!("live P1 {live_p1} W = V1 I1 {p1} W"),
    )?;

    // Hovering at 75 % of the plot (while DK moves the arm) reads an older sample, on every
    // chart at once.
    let hovered = run(
        &browser,
        "mouse('chart-q', 'mouseenter', 0.75, 0.5); mouse('chart-q', 'mousemove', 0.75, 0.5); \
         return [host('chart-q').dataset.readout, value('chart-q', 't (s)'), value('chart-q', 'q1 (deg)'), \
                 host('chart-v').dataset.readout, value('chart-v', 't (s)'), value('chart-v', 'V1 (V)'), \
                 value('chart-p', 'P1 (W)')].join('|');",
    )?;
    let h: Vec<&str> = hovered.split('|').collect();
    check(
        h.len() == 7 && h[0] == "hover" && h[3] == "hover",
        &format!("hover readouts {hovered}"),
    )?;
    let t_h = number(h[1], "the hovered t")?;
    let row = rows
        .iter()
        .min_by(|a, b| (a[0] - t_h).abs().total_cmp(&(b[0] - t_h).abs()))
        .ok_or(())?;
    check(
        t_h < live_t - 0.3,
        &format!("hovered t {t_h} s is older than the newest {live_t} s"),
    )?;
    check(
        reads(t_h, row[0]),
        &format!("hovered t {t_h} is a logged sample {}", row[0]),
    )?;
    let q1_h = number(h[2], "hovered q1")?;
    check(
        reads(q1_h, row[q].to_degrees()) && (q1_h - live_q1).abs() > 0.01,
        &format!(
            "hovered q1 {q1_h} deg = the log's {} deg at t {} (not the newest {live_q1})",
            row[q].to_degrees(),
            row[0]
        ),
    )?;
    check(
        number(h[4], "synced t")? == t_h,
        "the voltage chart reads the same time",
    )?;
    check(
        reads(number(h[5], "hovered V1")?, row[v]),
        &format!("hovered V1 {} V = the log's {} V", h[5], row[v]),
    )?;
    check(
        reads(number(h[6], "hovered P1")?, row[v] * row[i]),
        &format!(
            "hovered P1 {} W = the log's V1 I1 {} W",
            h[6],
            row[v] * row[i]
        ),
    )?;
    let left = run(
        &browser,
        "mouse('chart-q', 'mouseleave', 1.5, 0.5); \
         return host('chart-q').dataset.readout + '|' + value('chart-q', 'q1 (deg)');",
    )?;
    check(
        left.split_once('|')
            .is_some_and(|(r, v)| r == "live" && v.parse().is_ok_and(|v| reads(v, live_q1))),
        &format!("leaving goes back to the newest value: {left}"),
    )?;

    // A drag from 20 % to 50 % zooms the time axis; it stays while the run goes on; a double
    // click goes back to the live window.
    let (lo, hi) = window(&browser, "chart-q")?;
    run(
        &browser,
        "mouse('chart-q', 'mouseenter', 0.2, 0.5); mouse('chart-q', 'mousedown', 0.2, 0.5); \
         mouse('chart-q', 'mousemove', 0.35, 0.5); mouse('chart-q', 'mousemove', 0.5, 0.5); \
         mouse('chart-q', 'mouseup', 0.5, 0.5); mouse('chart-q', 'mouseleave', 1.5, 0.5); return '';",
    )?;
    let (zlo, zhi) = window(&browser, "chart-q")?;
    let want_lo = lo + 0.2 * (hi - lo);
    let want_hi = lo + 0.5 * (hi - lo);
    let tol = 0.03 * (hi - lo);
    check(
        (zlo - want_lo).abs() < tol && (zhi - want_hi).abs() < tol,
        &format!("the drag zoomed [{lo:.2}, {hi:.2}] s to [{zlo:.2}, {zhi:.2}] s (about [{want_lo:.2}, {want_hi:.2}])"),
    )?;
    browser.run("idlab.step(0.5); return '';")?;
    caught_up(&browser)?;
    let kept = window(&browser, "chart-q")?;
    let zoomed = run(&browser, "return host('chart-q').dataset.zoomed;")?;
    check(
        zoomed == "true" && kept == (zlo, zhi),
        &format!("the zoom stays as data arrives: {kept:?}"),
    )?;
    run(
        &browser,
        "mouse('chart-q', 'dblclick', 0.5, 0.5); return '';",
    )?;
    caught_up(&browser)?;
    let back = window(&browser, "chart-q")?;
    let newest = log_rows(&browser)?.last().map_or(f64::NAN, |r| r[0]);
    check(
        back.1 >= newest - 0.02 && back.0 < zlo,
        &format!("a double click goes back to the live window {back:?} (newest t {newest})"),
    )?;

    // Freeze holds the charts while the run goes on; Clear empties them.
    let t_before = run(
        &browser,
        "host('chart-freeze').click(); idlab.step(0.5); return value('chart-q', 't (s)');",
    )?;
    refresh();
    let t_frozen = run(&browser, "return value('chart-q', 't (s)');")?;
    check(
        t_frozen == t_before,
        &format!("frozen charts hold t {t_before} ({t_frozen})"),
    )?;
    run(&browser, "host('chart-freeze').click(); return '';")?;
    caught_up(&browser)?;
    let t_after = number(&run(&browser, "return value('chart-q', 't (s)');")?, "t")?;
    check(
        t_after > number(&t_before, "t")?,
        &format!("unfrozen, they follow again: t {t_after}"),
    )?;
    run(&browser, "host('chart-clear').click(); return '';")?;
    wait_until(
        &browser,
        "Clear to empty the charts (q1 showing `--`)",
        "return value('chart-q', 'q1 (deg)') === '--' && idlab.exportLog().trim().split('\\n').length === 1 ? 'yes' : 'no';",
    )?;
    eprintln!("xtask: charts: ok: Clear empties the log and the charts");

    // The PNG export draws (it says so in the status line when it cannot).
    browser.run("idlab.step(0.3); return '';")?;
    caught_up(&browser)?;
    let status = run(
        &browser,
        "host('export-png').click(); const s = document.getElementById('sim-status'); \
         return s.hidden ? '' : s.textContent;",
    )?;
    check(
        !status.contains("Export PNG failed"),
        &format!("PNG export: `{status}`"),
    )?;

    let violations = browser.csp_violations()?;
    check(
        violations.is_empty(),
        &format!("no CSP violation: {violations:?}"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_legend_reads_a_value_to_its_shown_precision_and_no_further() {
        assert!(reads(12.345, 12.3449));
        assert!(reads(-0.001, -0.0012));
        assert!(!reads(12.35, 12.30));
        assert!(!reads(0.0, 0.01));
    }
}
