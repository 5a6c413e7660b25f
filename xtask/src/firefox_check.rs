//! `cargo xtask firefox`, a stage of `cargo xtask test`: the browser tests that matter most,
//! in Firefox ESR (Debian's) through geckodriver (crates.io), in a virtual X server with Mesa's
//! software GL (`xvfb-run`, `LIBGL_ALWAYS_SOFTWARE=1`), all installed by the stage when missing
//! ([`crate::tools::ensure_firefox`]). Firefox takes the page's WebGL2 path. On the served
//! `dist/`:
//!
//! - start-up: the first frame drawn, no error banner, CodeMirror and the formulas loaded;
//! - ID: the built-in computed torque brings the joints' errors below 0.1 deg in 10 s;
//! - a script: the shipped solution applied drives the joints the same way; a broken one is
//!   marked at its line in the editor while the run goes on;
//! - the guide: step 2 walked as the guide says, its 3 checks passed and shown as passed;
//! - links: the lab's link opened in a second Firefox (a fresh profile) brings back its cells
//!   and its script;
//!
//! and the page stays within its Content-Security-Policy throughout.

use std::time::{Duration, Instant};

use crate::axe_check::{act, open_page};
use crate::webdriver::{Browser, PageStart};

/// The shipped solution.
const SOLUTION: &str = include_str!("../../assets/scripts/computed_torque.rhai");
/// A script with a syntax error on line 2.
const BROKEN: &str = "fn control(s) {\n    let u = s.phi +;\n    u\n}\n";
/// The joints' errors (deg) ID must reach.
const ERROR_DEG: f64 = 0.1;

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: firefox: {what}");
    Err(())
}

fn say(what: &str) {
    eprintln!("xtask: firefox: {what}");
}

fn eval(browser: &Browser, expr: &str) -> Result<String, ()> {
    browser.run(&format!("return String({expr});"))
}

fn number(browser: &Browser, expr: &str) -> Result<f64, ()> {
    let text = eval(browser, expr)?;
    text.parse()
        .or_else(|_| fail(format!("{expr} is {text:?}, not a number")))
}

/// `text` as a JS string literal.
fn js(text: &str) -> String {
    serde_json::Value::String(text.to_string()).to_string()
}

/// The largest |error| of joints 1 and 2 after ID on and 10 s, deg (the arm reset first).
fn id_run(browser: &Browser) -> Result<f64, ()> {
    act(
        browser,
        "ID on for 10 s",
        "idlab.setRunning(false); idlab.reset(); \
         const f = document.getElementById('friction'); if (f.checked) f.click(); \
         idlab.press('id-toggle'); \
         for (let i = 0; i < 100; i++) idlab.step(0.1);",
    )?;
    let e = number(
        browser,
        "(() => { const e = idlab.state().error; return Math.max(Math.abs(e[0]), Math.abs(e[1])); })()",
    )?;
    act(
        browser,
        "ID off",
        "if (idlab.state().id_on) idlab.press('id-toggle'); idlab.setRunning(true);",
    )?;
    Ok(e)
}

fn start_up(browser: &Browser) -> Result<(), ()> {
    browser.open("")?;
    match browser.wait_for_start()? {
        PageStart::Ready {
            backend,
            first_frame_ms,
        } => say(&format!(
            "start-up: first frame on {backend} after {first_frame_ms:.0} ms"
        )),
        PageStart::Error(message) => {
            return fail(format!("the page shows its error banner: {message}"));
        }
    }
    // Then as the other stages open it, with the editor and the formulas loaded.
    open_page(browser, "?backend=webgl2")?;
    say(&format!(
        "start-up: {} with CodeMirror and the formulas",
        eval(browser, "document.body.dataset.backend")?
    ));
    Ok(())
}

fn id_and_scripts(browser: &Browser) -> Result<(), ()> {
    let e = id_run(browser)?;
    if e >= ERROR_DEG {
        return fail(format!("computed torque left |e| = {e} deg after 10 s"));
    }
    say(&format!(
        "ID (computed torque): |e| = {e:.5} deg after 10 s"
    ));
    act(
        browser,
        "applying the solution",
        &format!(
            "idlab.setScript({}); document.getElementById('script-apply').click();",
            js(SOLUTION)
        ),
    )?;
    let message = eval(browser, "idlab.state().script.message")?;
    if !message.starts_with("Applied") {
        return fail(format!("the solution was not applied: {message}"));
    }
    let e = id_run(browser)?;
    if e >= ERROR_DEG {
        return fail(format!("the solution left |e| = {e} deg after 10 s"));
    }
    say(&format!(
        "a script (the solution): |e| = {e:.5} deg after 10 s"
    ));
    act(
        browser,
        "applying a broken script",
        &format!(
            "idlab.setScript({}); document.getElementById('script-apply').click();",
            js(BROKEN)
        ),
    )?;
    let mark = eval(
        browser,
        "(() => { const s = idlab.state().script; \
          const r = document.getElementById('script-editor').shadowRoot; \
          const l = r.querySelector('.cm-error-line'); \
          const n = l ? [...r.querySelectorAll('.cm-line')].indexOf(l) + 1 : 0; \
          return s.status + '|' + s.line + '|' + n; })()",
    )?;
    if mark != "error|2|2" {
        return fail(format!(
            "a broken script is not marked at line 2 (status|line|marked line: {mark})"
        ));
    }
    let t0 = number(browser, "idlab.state().t_s")?;
    std::thread::sleep(Duration::from_millis(600));
    let t1 = number(browser, "idlab.state().t_s")?;
    if t1 <= t0 {
        return fail(format!(
            "the run stopped after the broken script: t {t0} -> {t1} s"
        ));
    }
    say("a broken script: marked at line 2, the run goes on");
    Ok(())
}

fn guide(browser: &Browser) -> Result<(), ()> {
    act(
        browser,
        "guide step 2 with the solution",
        &format!(
            "idlab.setRunning(false); idlab.reset(); idlab.setGuideStep(2); \
             const f = document.getElementById('friction'); if (f.checked) f.click(); \
             idlab.setCell('control-period', '1'); \
             idlab.setScript({}); document.getElementById('script-apply').click(); \
             idlab.press('id-toggle'); \
             for (let i = 0; i < 105; i++) idlab.step(0.1);",
            js(SOLUTION)
        ),
    )?;
    let started = Instant::now();
    loop {
        let text = eval(
            browser,
            "(() => { const c = idlab.state().guide[1].checks; \
              const shown = document.querySelectorAll('#guide-checks tr.passed').length; \
              return c.filter(x => x.passed).length + '/' + c.length + '|' + shown; })()",
        )?;
        if text == "3/3|3" {
            say("the guide: step 2's 3 checks passed and shown as passed");
            break;
        }
        if started.elapsed() > Duration::from_secs(10) {
            return fail(format!(
                "guide step 2: passed/checks|shown passed = {text}, not 3/3|3"
            ));
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    // Paused, at the default period: a 1 ms period run live by a script in software GL can
    // keep a loaded machine's Firefox too busy to answer.
    act(
        browser,
        "ID off, 40 ms, paused",
        "if (idlab.state().id_on) idlab.press('id-toggle'); idlab.setCell('control-period', '40');",
    )
}

/// The lab's link in a second Firefox: its cells and script come back.
fn link(browser: &Browser) -> Result<(), ()> {
    act(
        browser,
        "a lab to link",
        "idlab.setCell('wn-1', '7'); idlab.setCell('setpoint-y', '0.3'); \
         idlab.setScript('// linked\\nfn control(s) { s.phi }\\n');",
    )?;
    let url = eval(browser, "idlab.link()")?;
    let Some((_, fragment)) = url.split_once('#') else {
        return fail(format!("the link has no fragment: {url}"));
    };
    let fresh = Browser::start_firefox()?;
    open_page(&fresh, &format!("?backend=webgl2#{fragment}"))?;
    let seen = eval(
        &fresh,
        "[document.getElementById('wn-1').value, document.getElementById('setpoint-y').value, \
          idlab.script().split('\\n')[0]].join('|')",
    )?;
    if seen != "7|0.3|// linked" {
        return fail(format!(
            "the link reopened wn-1|setpoint-y|script as {seen}, not 7|0.3|// linked"
        ));
    }
    fresh.no_csp_violation("firefox (the linked page)")?;
    say("links: reopened in a fresh profile with its cells and script");
    Ok(())
}

/// `cargo xtask firefox`: the checks above.
pub fn check() -> Result<(), ()> {
    let browser = Browser::start_firefox()?;
    let version = eval(&browser, "navigator.userAgent")?;
    say(&version);
    start_up(&browser)?;
    id_and_scripts(&browser)?;
    guide(&browser)?;
    link(&browser)?;
    browser.no_csp_violation("firefox")?;
    say("start-up, ID, a script, the guide and links work in Firefox");
    Ok(())
}
