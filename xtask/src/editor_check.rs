//! `cargo xtask editor`, a stage of `cargo xtask test`: the "Control script" panel of the
//! served `dist/` in headless Chromium, with the real CodeMirror bundle. A script is typed into
//! the editor as key presses, applied with Ctrl-Enter, ID is clicked, and the joint errors must
//! fall below 0.1 deg; broken scripts (a syntax error typed in, then a NaN, a wrong length,
//! `loop {}` and a runaway recursion) must mark their line with the message while the
//! simulation keeps running; the text survives a reload; and the page stays within its
//! Content-Security-Policy throughout.

use std::time::{Duration, Instant};

use crate::webdriver::{Browser, PageStart};

/// How long CodeMirror's bundle may take to load.
const EDITOR_TIMEOUT: Duration = Duration::from_secs(30);
/// The joints' errors (deg) the typed computed torque must reach.
const ERROR_DEG: f64 = 0.1;

/// The issue's computed-torque example, typed flat (the editor keeps a line's indentation on
/// Enter, so typed indentation would add up; Rhai does not mind).
const TYPED: [&str; 6] = [
    "fn control(s) {",
    "let K0 = diag(s.wn) * diag(s.wn);",
    "let K1 = 2.0 * diag(s.wn);",
    "let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);",
    "s.M * aq + s.C * s.qd + s.B * s.qd + s.phi",
    "}",
];
/// A syntax error on line 2, typed.
const SYNTAX_ERROR: [&str; 4] = ["fn control(s) {", "let u = s.phi +;", "u", "}"];

/// WebDriver keys: Enter, Control (held until NULL), NULL, Delete.
const ENTER: &str = "\u{E007}";
const CONTROL: &str = "\u{E009}";
const NULL: &str = "\u{E000}";
const DELETE: &str = "\u{E017}";

/// The script given through `idlab.setScript` that fail during the run: the text, the line
/// and a word the message must hold.
const RUN_ERRORS: [(&str, usize, &str); 4] = [
    (
        "fn control(s) {\n    if s.t > 0.1 {\n        return [0.0 / 0.0, 0.0, 0.0];\n    }\n    s.phi\n}\n",
        3,
        "NaN",
    ),
    (
        "fn control(s) {\n    let u = s.phi;\n    [u[0], u[1]]\n}\n",
        3,
        "2 values",
    ),
    (
        "fn control(s) {\n    let n = 0;\n    loop {\n        n += 1;\n    }\n}\n",
        4,
        "operations",
    ),
    (
        "fn down(k) {\n    down(k + 1)\n}\nfn control(s) {\n    down(0);\n    s.phi\n}\n",
        2,
        "recursion",
    ),
];

/// The keys that replace the editor's whole text with `lines`, typed.
pub fn keys_replacing_with(lines: &[&str]) -> String {
    format!("{CONTROL}a{NULL}{DELETE}{}", lines.join(ENTER))
}

/// The keys of Ctrl-Enter.
pub fn ctrl_enter() -> String {
    format!("{CONTROL}{ENTER}{NULL}")
}

/// A failed check: says what, and ends the stage.
fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: editor: {what}");
    Err(())
}

/// Evaluates a JS expression in the page, as text.
fn eval(browser: &Browser, expr: &str) -> Result<String, ()> {
    browser.run(&format!("return String({expr});"))
}

fn number(browser: &Browser, expr: &str) -> Result<f64, ()> {
    let text = eval(browser, expr)?;
    text.parse()
        .or_else(|_| fail(format!("{expr} is {text:?}, not a number")))
}

/// Waits for CodeMirror to replace the plain editor (`<body data-editor="codemirror">`).
pub fn wait_for_codemirror(browser: &Browser) -> Result<(), ()> {
    let started = Instant::now();
    loop {
        let editor = eval(browser, "document.body.dataset.editor")?;
        if editor == "codemirror" {
            return Ok(());
        }
        if editor.starts_with("plain:") || started.elapsed() > EDITOR_TIMEOUT {
            return fail(format!("CodeMirror did not load: data-editor = {editor:?}"));
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The editor's content element (inside its shadow root).
fn content(browser: &Browser) -> Result<String, ()> {
    browser.element_by_script(
        "return document.getElementById('script-editor').shadowRoot.querySelector('.cm-content');",
    )
}

/// `idlab.state().script` as (status, line, message).
fn script_state(browser: &Browser) -> Result<(String, String, String), ()> {
    let text = eval(
        browser,
        "(() => { const s = idlab.state().script; return [s.status, s.line, s.message].join('|'); })()",
    )?;
    let mut parts = text.splitn(3, '|');
    let mut next = || parts.next().unwrap_or("").to_string();
    Ok((next(), next(), next()))
}

/// The simulation keeps running: its clock moves on in real time, and nothing stopped it.
fn keeps_running(browser: &Browser) -> Result<(), ()> {
    let before = number(browser, "idlab.state().t_s")?;
    std::thread::sleep(Duration::from_millis(600));
    let after = number(browser, "idlab.state().t_s")?;
    let stopped = eval(browser, "idlab.state().stopped")?;
    if after <= before + 0.1 || stopped != "null" {
        return fail(format!(
            "the simulation stopped: t {before} -> {after} s, stopped = {stopped}"
        ));
    }
    Ok(())
}

/// The editor marks line `line` with a message holding `word`.
fn marked(browser: &Browser, line: usize, word: &str) -> Result<(), ()> {
    let (status, at, message) = script_state(browser)?;
    if status != "error" || at != line.to_string() || !message.contains(word) {
        return fail(format!(
            "expected an error at line {line} with {word:?}: {status} at {at}: {message}"
        ));
    }
    let shown = eval(
        browser,
        "(() => { const r = document.getElementById('script-editor').shadowRoot; \
          const l = r.querySelector('.cm-error-line'); const m = r.querySelector('.cm-error-message'); \
          if (!l || !m) return 'none'; \
          const n = [...r.querySelectorAll('.cm-line')].indexOf(l) + 1; \
          return n + '|' + m.textContent; })()",
    )?;
    let (n, text) = shown.split_once('|').unwrap_or((&shown, ""));
    if n != line.to_string() || !text.contains(&message) {
        return fail(format!(
            "the editor marks {shown:?}, not line {line} with {message:?}"
        ));
    }
    Ok(())
}

/// The largest |error| of joints 1 and 2, deg.
fn joint_error_deg(browser: &Browser) -> Result<f64, ()> {
    number(
        browser,
        "(() => { const e = idlab.state().error; return Math.max(Math.abs(e[0]), Math.abs(e[1])); })()",
    )
}

fn id_on(browser: &Browser) -> Result<(), ()> {
    browser.click(&browser.find("#id-toggle")?)?;
    if eval(browser, "idlab.state().id_on")? != "true" {
        return fail("ID did not turn on".to_string());
    }
    Ok(())
}

/// `cargo xtask editor`: the checks above, on the built `dist/`.
pub fn check() -> Result<(), ()> {
    let browser = Browser::start()?;
    browser.open("?backend=webgl2")?;
    if let PageStart::Error(message) = browser.wait_for_start()? {
        return fail(format!("the page shows its error banner: {message}"));
    }
    wait_for_codemirror(&browser)?;
    let editor = content(&browser)?;

    // The plant without the Coulomb friction its model lacks (it leaves about 1 deg).
    if eval(&browser, "document.getElementById('friction').checked")? == "true" {
        browser.click(&browser.find("#friction")?)?;
    }
    // A script typed in, applied with Ctrl-Enter, run by ID.
    browser.type_keys(&editor, &keys_replacing_with(&TYPED))?;
    let typed = TYPED.join("\n");
    if eval(&browser, "idlab.script()")? != typed {
        return fail("the editor does not hold what was typed".to_string());
    }
    browser.type_keys(&editor, &ctrl_enter())?;
    let (status, _, message) = script_state(&browser)?;
    if status != "off" || !message.starts_with("Applied") {
        return fail(format!("Ctrl-Enter did not apply: {status}: {message}"));
    }
    id_on(&browser)?;
    // ID takes the arm to the set point: a large error at first, then below 0.1 deg.
    browser.run("idlab.step(0.2); return '';")?;
    let early = joint_error_deg(&browser)?;
    browser.run("idlab.step(9.8); return '';")?;
    let (status, _, message) = script_state(&browser)?;
    let after = joint_error_deg(&browser)?;
    eprintln!(
        "xtask: editor: the typed script ({status}): |e| {early:.3} deg at 0.2 s, {after:.5} deg at 10 s"
    );
    if early < 10.0 * ERROR_DEG {
        return fail(format!(
            "ID did not move the set point: |e| = {early} deg at 0.2 s"
        ));
    }
    if status != "running" || after >= ERROR_DEG {
        return fail(format!(
            "the typed script left |e| = {after} deg ({status}: {message})"
        ));
    }

    // A syntax error typed in: marked at its line; the PIDs hold the arm; the clock runs on.
    browser.type_keys(&editor, &keys_replacing_with(&SYNTAX_ERROR))?;
    browser.type_keys(&editor, &ctrl_enter())?;
    marked(&browser, 2, "script.rhai:2:")?;
    keeps_running(&browser)?;
    if eval(&browser, "idlab.script()")? != SYNTAX_ERROR.join("\n") {
        return fail("the broken text was not kept".to_string());
    }

    // Errors during the run.
    for (text, line, word) in RUN_ERRORS {
        // Paused while ID goes on: a script that fails at its first call would otherwise fail
        // in the next animation frame, before ID's state is read.
        let set = format!(
            "idlab.setRunning(false); idlab.setScript({}); return '';",
            json_string(text)
        );
        browser.run(&set)?;
        browser.click(&browser.find("#script-apply")?)?;
        id_on(&browser)?;
        browser.run("idlab.step(1); return '';")?;
        marked(&browser, line, word)?;
        if eval(&browser, "idlab.state().id_on")? != "false" {
            return fail("the PIDs did not take over after a run error".to_string());
        }
        browser.run("idlab.setRunning(true); return '';")?;
        keeps_running(&browser)?;
    }

    // The text survives a reload.
    let last = eval(&browser, "idlab.script()")?;
    browser.open("?backend=webgl2")?;
    browser.wait_for_start()?;
    wait_for_codemirror(&browser)?;
    if eval(&browser, "idlab.script()")? != last {
        return fail("the script did not survive a reload".to_string());
    }
    browser.no_csp_violation("editor")?;
    eprintln!("xtask: editor: typed, applied, marked, reloaded; no CSP violation");
    Ok(())
}

/// `text` as a JS string literal.
fn json_string(text: &str) -> String {
    serde_json::Value::String(text.to_string()).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replacing_keys_select_all_delete_then_type_the_lines() {
        let keys = keys_replacing_with(&["a", "b"]);
        assert_eq!(keys, "\u{E009}a\u{E000}\u{E017}a\u{E007}b");
        assert_eq!(ctrl_enter(), "\u{E009}\u{E007}\u{E000}");
    }

    #[test]
    fn the_typed_script_is_the_issues_example_and_the_broken_one_breaks_at_line_2() {
        assert!(TYPED[0].starts_with("fn control(s)"));
        assert!(SYNTAX_ERROR[1].ends_with("+;"));
        assert_eq!(json_string("a\n\"b\""), "\"a\\n\\\"b\\\"\"");
    }
}
