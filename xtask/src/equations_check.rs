//! `cargo xtask equations`: the "Equations" panel of the served `dist/` in headless Chromium.
//! Every formula must be drawn (after the first frame) from the MathML KaTeX wrote at build
//! time (`xtask/src/math_prerender.rs`): one block `<math>` each, laid out with a size; the
//! formulas' font (`js/math.woff2`, STIX Two Math cut to their glyphs) is loaded, is the one
//! font the page fetches, and nothing comes from another origin; with ID driving the arm, every
//! entry's closed-form value must equal the live panel's `#mat-M`, `#mat-C`, `#vec-phi`,
//! `#mat-B` to the digits shown, horizontal and then vertical (the phi block shown follows the
//! Vertical cell); and the page stays within its Content-Security-Policy throughout.
//!
//! Every script here is synchronous and polled: nothing waits on a page-side promise (an
//! earlier version waited on `document.fonts.ready`, which once outlasted WebDriver's script
//! timeout).

use std::time::{Duration, Instant};

use crate::webdriver::{Browser, PageStart};

/// How long the page may take to import the bundle and draw the formulas, after the first
/// frame.
const TYPESET_TIMEOUT: Duration = Duration::from_secs(60);
/// Longer than the panel's refresh (250 ms in crates/web/src/equations.rs): the numbers are
/// rewritten within it.
const REFRESH_WAIT: Duration = Duration::from_millis(700);

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: equations: {what}");
    Err(())
}

fn eval(browser: &Browser, expr: &str) -> Result<String, ()> {
    browser.run(&format!("return String({expr});"))
}

/// Waits for `<body data-equations="katex">`.
fn wait_for_typeset(browser: &Browser) -> Result<(), ()> {
    let started = Instant::now();
    loop {
        let state = eval(browser, "document.body.dataset.equations")?;
        if state == "katex" {
            return Ok(());
        }
        if state.starts_with("text:") || started.elapsed() > TYPESET_TIMEOUT {
            return fail(format!(
                "the formulas were not drawn: data-equations = {state:?}"
            ));
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Every formula drawn from its build-time MathML (none left as text or refused), each a
/// block `<math>`, those shown with a laid-out size (the other orientation's phi is hidden;
/// the probe runs in both): their count, and what is wrong with the others.
const TYPESET_PROBE: &str = "const all = [...document.querySelectorAll('#equations .eq-tex')]; \
    const bad = all.filter(e => { \
      const m = e.querySelector('math[display=block]'); \
      if (e.dataset.typeset !== 'katex' || !m) return true; \
      if (e.closest('[hidden]')) return false; \
      const r = m.getBoundingClientRect(); return !(r.width > 10 && r.height > 5); }); \
    return all.length + '|' + bad.map(e => e.dataset.tex + ' (' + (e.title || 'not drawn') + ')').join('; ');";

/// The `@font-face` family of the formulas' font (`web/style.css`).
const FAMILY: &str = "idlab math";
/// Its file, beside the bundles.
const FONT_FILE: &str = "/js/math.woff2";

/// The status of the formulas' font face ("loaded" once drawn with it), or "none".
const FACE_PROBE: &str =
    "const f = [...document.fonts].filter(f => f.family.replace(/\"/g, '') === 'idlab math'); \
    return f.length ? f.map(x => x.status).join(',') : 'none';";

/// Waits until the formulas' font face has loaded.
fn wait_for_font(browser: &Browser) -> Result<(), ()> {
    let started = Instant::now();
    loop {
        let status = browser.run(FACE_PROBE)?;
        if status == "loaded" {
            return Ok(());
        }
        if status == "error" || started.elapsed() > TYPESET_TIMEOUT {
            return fail(format!("the font face {FAMILY:?} did not load: {status}"));
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// What the page fetched: font files, and anything from another origin (JSON).
const FETCH_PROBE: &str = "const res = performance.getEntriesByType('resource').map(r => r.name); \
    const fonts = res.filter(n => /\\.(woff2?|ttf|otf)(\\?|$)/.test(n)); \
    const foreign = res.filter(n => new URL(n).origin !== location.origin); \
    return JSON.stringify({ fonts, foreign });";

/// With the clock paused: every entry's closed value and core value against the live panel's
/// cell, as "key closed/core/live" for each mismatch; and the count compared.
const VALUE_PROBE: &str = "const tables = { M: 'mat-M', C: 'mat-C', phi: 'vec-phi', B: 'mat-B' }; \
    const bad = []; let n = 0; \
    for (const span of document.querySelectorAll('#equations .eq-closed')) { \
      const key = span.dataset.term; const parts = key.split('-'); \
      const cells = [...document.getElementById(tables[parts[0]]).querySelectorAll('td')].map(td => td.textContent); \
      const cols = parts.length === 3 ? 3 : 1; \
      const live = cells[(Number(parts[1]) - 1) * cols + (parts.length === 3 ? Number(parts[2]) - 1 : 0)]; \
      const core = document.querySelector('#equations .eq-core[data-term=\"' + key + '\"]').textContent; \
      n += 1; \
      if (span.textContent !== live || core !== live) bad.push(key + ' ' + span.textContent + '/' + core + '/' + live); \
    } \
    const shown = [...document.querySelectorAll('#equations figure[data-vertical]')].filter(f => !f.hidden).map(f => f.dataset.vertical); \
    return n + '|' + shown.join(',') + '|' + bad.join('; ');";

/// Runs the value probe: Err unless all 30 entries agree and the phi block shown is `vertical`'s.
fn values_agree(browser: &Browser, vertical: bool, what: &str) -> Result<(), ()> {
    std::thread::sleep(REFRESH_WAIT);
    let out = browser.run(VALUE_PROBE)?;
    let mut parts = out.splitn(3, '|');
    let (n, shown, bad) = (
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
    );
    if n != "30" || !bad.is_empty() {
        return fail(format!(
            "{what}: {n} entries compared, mismatches (closed/core/live): {bad}"
        ));
    }
    if shown != vertical.to_string() {
        return fail(format!("{what}: the phi blocks shown are {shown:?}"));
    }
    // C(q, qd) is zero at rest: its largest entry says the arm moves.
    let moving = eval(
        browser,
        "Math.max(...[...document.querySelectorAll('#mat-C td')].map(t => Math.abs(Number(t.textContent))))",
    )?;
    eprintln!(
        "xtask: equations: {what}: 30 entries agree with the live panel (|C| up to {moving})"
    );
    match moving.parse::<f64>() {
        Ok(v) if v > 1e-3 => Ok(()),
        _ => fail(format!("{what}: the arm does not move (|C| = {moving})")),
    }
}

/// Runs the typeset probe: the number of formulas, Err unless every one is drawn.
fn drawn(browser: &Browser, when: &str) -> Result<String, ()> {
    let typeset = browser.run(TYPESET_PROBE)?;
    let (count, bad) = typeset.split_once('|').unwrap_or((&typeset, ""));
    if !bad.is_empty() || count == "0" {
        return fail(format!("{when}: {count} formulas, not drawn: {bad}"));
    }
    Ok(count.to_string())
}

/// `cargo xtask equations`: the checks above, on the built `dist/`.
pub fn check() -> Result<(), ()> {
    let browser = Browser::start()?;
    browser.open("?backend=webgl2")?;
    if let PageStart::Error(message) = browser.wait_for_start()? {
        return fail(format!("the page shows its error banner: {message}"));
    }
    wait_for_typeset(&browser)?;
    let count = drawn(&browser, "at start")?;
    wait_for_font(&browser)?;
    let fetched = browser.run(FETCH_PROBE)?;
    let fetched: serde_json::Value = serde_json::from_str(&fetched)
        .map_err(|e| eprintln!("xtask: equations: {fetched}: {e}"))?;
    let (fonts, foreign) = (&fetched["fonts"], &fetched["foreign"]);
    eprintln!("xtask: equations: {count} formulas drawn from their MathML; fonts fetched {fonts}");
    let only_ours = fonts
        .as_array()
        .is_some_and(|a| a.len() == 1 && a[0].as_str().is_some_and(|f| f.ends_with(FONT_FILE)));
    if !only_ours {
        return fail(format!(
            "the page fetched {fonts}, not its one font {FONT_FILE}"
        ));
    }
    if foreign.as_array().is_none_or(|a| !a.is_empty()) {
        return fail(format!("resources from another origin: {foreign}"));
    }

    // ID drives the arm to the set point; paused mid-transient, the values must agree.
    if eval(&browser, "document.getElementById('vertical').checked")? == "true" {
        browser.click(&browser.find("#vertical")?)?;
    }
    browser.run("idlab.setRunning(false); return '';")?;
    browser.click(&browser.find("#id-toggle")?)?;
    if eval(&browser, "idlab.state().id_on")? != "true" {
        return fail("ID did not turn on".to_string());
    }
    // 1 s in: q2 near -90 deg (C ~ sin q2 is not small), both joints still moving.
    browser.run("idlab.step(1.0); return '';")?;
    values_agree(&browser, false, "horizontal phi")?;
    browser.click(&browser.find("#vertical")?)?;
    browser.run("idlab.step(0.2); return '';")?;
    values_agree(&browser, true, "vertical phi")?;
    drawn(&browser, "vertical")?;

    browser.no_csp_violation("equations")?;
    eprintln!(
        "xtask: equations: drawn with their font from this origin, values agree; no CSP violation"
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_probes_name_the_panels_classes_and_the_live_tables() {
        for class in ["eq-tex", "eq-closed", "eq-core"] {
            assert!(
                [TYPESET_PROBE, VALUE_PROBE]
                    .iter()
                    .any(|p| p.contains(class)),
                "{class}"
            );
        }
        for table in ["mat-M", "mat-C", "vec-phi", "mat-B"] {
            assert!(VALUE_PROBE.contains(table), "{table}");
        }
    }

    #[test]
    fn the_font_probed_is_the_one_the_stylesheet_and_the_build_name() {
        assert!(FACE_PROBE.contains(&format!("'{FAMILY}'")));
        assert_eq!(FONT_FILE, format!("/js/{}", crate::math_prerender::FONT));
        let css = std::fs::read_to_string(crate::root().join("web/style.css")).unwrap_or_default();
        let face = css
            .lines()
            .find(|l| l.starts_with("@font-face"))
            .unwrap_or_default();
        assert!(
            face.contains(&format!("font-family: \"{FAMILY}\"")),
            "{face}"
        );
        assert!(
            face.contains(&format!("url(\"{}\")", &FONT_FILE[1..])),
            "{face}"
        );
        assert!(css.contains(&format!("math {{ font-family: \"{FAMILY}\"")));
    }
}
