//! `cargo xtask keyboard`, a stage of `cargo xtask test`: the served `dist/` used with the
//! keyboard alone in headless Chromium. From the top of the page, Tab is pressed (WebDriver key
//! actions, as a user's key presses) until the focus has been everywhere: every visible
//! control with an id must be reached, in the page's own order (document order: no tabindex
//! jumps), each with a visible focus ring (an outline of 2 px or more; for the code editor, its
//! frame's). In the editor Tab must indent (the text changes, Ctrl-Z takes it back), and
//! Escape then Tab must leave it for the next control, as the panel says (`#script-keys`).
//! Then the shortcut keys the header documents (the buttons' access keys, Alt in Chromium on
//! Linux) must do what they say: P pauses, S steps one control period, I turns ID on and off,
//! A applies the script. Last, the text a screen reader gets: the polite live region
//! `#announce` says ID on and off and a script's error with its line, and the arm's summary
//! (the 3D view's description) follows the arm.

use std::collections::HashSet;

use crate::axe_check::{act, open_page};
use crate::webdriver::Browser;

/// WebDriver's keys.
const TAB: &str = "\u{E004}";
const ESCAPE: &str = "\u{E00C}";
const ALT: &str = "\u{E00A}";
const CONTROL: &str = "\u{E009}";
/// The shipped solution, for guide step 2.
const SOLUTION: &str = include_str!("../../assets/scripts/computed_torque.rhai");
/// A script with a syntax error on line 2.
const BROKEN: &str = "fn control(s) {\n    let u = s.phi +;\n    u\n}\n";
/// Most Tab presses one walk may take.
const MAX_TABS: usize = 300;
/// Thinnest outline that counts as a focus ring, CSS px.
const MIN_RING_PX: f64 = 2.0;

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: keyboard: {what}");
    Err(())
}

fn say(what: &str) {
    eprintln!("xtask: keyboard: {what}");
}

fn eval(browser: &Browser, expr: &str) -> Result<String, ()> {
    browser.run(&format!("return String({expr});"))
}

/// The visible controls with an id, in document order (the editor's host stands for
/// CodeMirror's content in its shadow root).
const CONTROLS: &str = "return JSON.stringify([...document.querySelectorAll(\
    'button[id], input[id], select[id], textarea[id], a[id], summary[id], #script-editor')]\
    .filter(e => !e.disabled && !e.closest('[hidden]') && e.getClientRects().length > 0 \
        && getComputedStyle(e).visibility !== 'hidden' && e.type !== 'hidden' \
        && !(e.closest('details:not([open])') && e.tagName !== 'SUMMARY'))\
    .map(e => e.id));";

/// What has the focus, `id|ring`: its id (`script-editor` for CodeMirror's content, `body`
/// for none) and its outline (`3px solid rgb(...)`, or `none`).
const FOCUSED: &str = "const ring = (el) => { const s = getComputedStyle(el); \
      return s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) >= MIN \
        ? s.outlineWidth + ' ' + s.outlineStyle + ' ' + s.outlineColor : 'none'; }; \
    const a = document.activeElement; \
    if (!a || a === document.body) return 'body|none'; \
    if (a.id === 'script-editor') { \
      const c = a.shadowRoot && a.shadowRoot.activeElement; \
      if (!c || !c.classList.contains('cm-content')) return 'script-editor (not its content)|none'; \
      return 'script-editor|' + ring(a.shadowRoot.querySelector('.cm-editor')); } \
    return (a.id || ('<' + a.tagName.toLowerCase() + ' ' + a.className + '>')) + '|' + ring(a);";

fn focused(browser: &Browser) -> Result<(String, String), ()> {
    let text = browser.run(&FOCUSED.replace("MIN", &MIN_RING_PX.to_string()))?;
    let (id, ring) = text.split_once('|').unwrap_or((&text, "none"));
    Ok((id.to_string(), ring.to_string()))
}

/// Where the walk went wrong, if anywhere: `reached` (in Tab order) against `controls` (in
/// document order): an id reached out of the page's order, or controls never reached.
pub fn walk_faults(controls: &[String], reached: &[String]) -> Vec<String> {
    let mut faults = Vec::new();
    let index = |id: &str| controls.iter().position(|c| c == id);
    let mut last: Option<(usize, &str)> = None;
    for id in reached {
        let Some(i) = index(id) else { continue };
        if let Some((j, before)) = last {
            if i < j {
                faults.push(format!(
                    "#{id} comes after #{before} though it is before it on the page"
                ));
            }
        }
        last = Some((i, id));
    }
    let seen: HashSet<&str> = reached.iter().map(String::as_str).collect();
    let missing: Vec<&str> = controls
        .iter()
        .map(String::as_str)
        .filter(|c| !seen.contains(c))
        .collect();
    if !missing.is_empty() {
        faults.push(format!("never reached by Tab: #{}", missing.join(", #")));
    }
    faults
}

/// In the editor: Tab indents (the text changes, the focus stays), Ctrl-Z undoes it, and
/// Escape then Tab moves the focus out.
fn leave_editor(browser: &Browser) -> Result<(), ()> {
    let before = eval(browser, "idlab.script()")?;
    browser.press_keys(&[TAB])?;
    let (still, _) = focused(browser)?;
    let indented = eval(browser, "idlab.script()")?;
    if still != "script-editor" || indented == before {
        return fail(format!(
            "Tab in the editor did not indent (focus on {still}, text changed: {})",
            indented != before
        ));
    }
    browser.press_keys(&[CONTROL, "z"])?;
    if eval(browser, "idlab.script()")? != before {
        return fail("Ctrl-Z did not take the indent back".to_string());
    }
    browser.press_keys(&[ESCAPE])?;
    browser.press_keys(&[TAB])?;
    let (after, _) = focused(browser)?;
    if after == "script-editor" {
        return fail("Escape then Tab did not leave the editor".to_string());
    }
    say(&format!(
        "the editor: Tab indents, Ctrl-Z undoes, Escape then Tab goes on to #{after}"
    ));
    Ok(())
}

/// Tab from the top until every control has been reached or the focus comes round again.
fn tab_walk(browser: &Browser) -> Result<(), ()> {
    let controls: Vec<String> = serde_json::from_str(&browser.run(CONTROLS)?)
        .or_else(|e| fail(format!("the controls' list: {e}")))?;
    act(
        browser,
        "focus to the top",
        "if (document.activeElement) document.activeElement.blur(); window.scrollTo(0, 0);",
    )?;
    let mut reached: Vec<String> = Vec::new();
    let mut rings = Vec::new();
    let mut left_editor = false;
    for _ in 0..MAX_TABS {
        browser.press_keys(&[TAB])?;
        let (id, mut ring) = focused(browser)?;
        if id == "script-editor" {
            // CodeMirror marks its frame focused a moment after the focus event.
            std::thread::sleep(std::time::Duration::from_millis(150));
            ring = focused(browser)?.1;
        }
        if id == "body" || reached.first() == Some(&id) {
            break;
        }
        if ring == "none" {
            rings.push(id.clone());
        }
        if id == "script-editor" && !left_editor {
            reached.push(id.clone());
            leave_editor(browser)?;
            left_editor = true;
            let (next, ring) = focused(browser)?;
            if ring == "none" {
                rings.push(next.clone());
            }
            reached.push(next);
            continue;
        }
        if reached.last() != Some(&id) {
            reached.push(id);
        }
    }
    say(&format!(
        "{} Tab stops reached; {} visible controls with an id",
        reached.len(),
        controls.len()
    ));
    let mut faults = walk_faults(&controls, &reached);
    if !rings.is_empty() {
        faults.push(format!("no visible focus ring on #{}", rings.join(", #")));
    }
    if !left_editor {
        faults.push("the walk never entered the code editor".to_string());
    }
    if !faults.is_empty() {
        return fail(faults.join("; "));
    }
    say(&format!(
        "all {} reached in the page's order, each with a focus ring",
        controls.len()
    ));
    Ok(())
}

/// An access key pressed (Alt+key) and `expr` then true.
fn shortcut(browser: &Browser, key: &str, what: &str, expr: &str) -> Result<(), ()> {
    browser.press_keys(&[ALT, key])?;
    if eval(browser, expr)? != "true" {
        return fail(format!("Alt+{key} did not {what}: {expr} is false"));
    }
    say(&format!("Alt+{key}: {what}"));
    Ok(())
}

/// The documented shortcuts, each doing what the header says.
fn shortcuts(browser: &Browser) -> Result<(), ()> {
    act(
        browser,
        "focus to the top",
        "if (document.activeElement) document.activeElement.blur();",
    )?;
    shortcut(browser, "p", "pause", "!idlab.state().running")?;
    let t = eval(browser, "idlab.state().t_s")?;
    shortcut(
        browser,
        "s",
        "step once",
        &format!("idlab.state().t_s > {t}"),
    )?;
    shortcut(browser, "i", "turn ID on", "idlab.state().id_on")?;
    shortcut(browser, "i", "turn ID off", "!idlab.state().id_on")?;
    shortcut(
        browser,
        "a",
        "apply the script",
        "idlab.state().script.message.startsWith('Applied')",
    )?;
    shortcut(browser, "p", "run again", "idlab.state().running")?;
    Ok(())
}

/// Waits up to 3 s for `#announce` (the live region) to hold `word`; its text.
fn announced(browser: &Browser, word: &str) -> Result<String, ()> {
    let started = std::time::Instant::now();
    loop {
        let text = eval(browser, "window.idlabSaid.join(' | ')")?;
        if text.contains(word) {
            return Ok(text);
        }
        if started.elapsed() > std::time::Duration::from_secs(3) {
            return fail(format!("#announce never said {word:?}; it says {text:?}"));
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// The text a screen reader reads for what is drawn and what changes: the live region is
/// polite, and says ID on and off, a script's error with its line, a guide check passing;
/// the arm's summary (the 3D view's description) follows the arm.
fn spoken(browser: &Browser) -> Result<(), ()> {
    let region = eval(
        browser,
        "(() => { const a = document.getElementById('announce');           return a.getAttribute('aria-live') + ' ' +             (document.getElementById('view').getAttribute('aria-describedby')); })()",
    )?;
    if region != "polite arm-summary" {
        return fail(format!(
            "#announce is not a polite live region or the view has no description: {region}"
        ));
    }
    // Everything the region says, kept (a later announcement replaces the text).
    act(
        browser,
        "listening to #announce",
        "const a = document.getElementById('announce'); window.idlabSaid = []; \
         new MutationObserver(() => window.idlabSaid.push(a.textContent)) \
           .observe(a, { childList: true, characterData: true, subtree: true });",
    )?;
    shortcut(browser, "i", "turn ID on", "idlab.state().id_on")?;
    announced(browser, "ID on")?;
    let summary = eval(
        browser,
        "document.getElementById('arm-summary').textContent",
    )?;
    if !(summary.starts_with("Arm: q1 ") && summary.contains("pen at") && summary.contains("ID on"))
    {
        return fail(format!(
            "the arm's summary does not follow the arm: {summary:?}"
        ));
    }
    say(&format!("the arm's summary: {summary:?}"));
    shortcut(browser, "i", "turn ID off", "!idlab.state().id_on")?;
    announced(browser, "ID off")?;
    act(
        browser,
        "a broken script applied",
        &format!(
            "idlab.setScript({}); document.getElementById('script-apply').click();",
            serde_json::Value::String(BROKEN.to_string())
        ),
    )?;
    announced(browser, "Script error at line 2")?;
    // Guide step 2 run as the guide says, with the shipped solution: its checks pass. In
    // steps of 0.1 s: the script's calls of one advance share the page's 250 ms budget.
    act(
        browser,
        "guide step 2 with the solution",
        &format!(
            "idlab.setRunning(false); idlab.reset(); idlab.setGuideStep(2); \
             const f = document.getElementById('friction'); \
             if (f.checked) f.click(); idlab.setCell('control-period', '1'); \
             idlab.setScript({}); document.getElementById('script-apply').click(); \
             idlab.press('id-toggle'); \
             for (let i = 0; i < 105; i++) idlab.step(0.1);",
            serde_json::Value::String(SOLUTION.to_string())
        ),
    )?;
    let said = announced(browser, "Guide check 2c-set-point passed")?;
    say(&format!("the live region said: {said}"));
    Ok(())
}

/// `cargo xtask keyboard`: the Tab walk, the editor's way out, the shortcuts.
pub fn check() -> Result<(), ()> {
    let browser = Browser::start()?;
    open_page(&browser, "?backend=webgl2")?;
    let hint = eval(
        &browser,
        "(document.getElementById('script-keys') || {}).textContent",
    )?;
    if !(hint.contains("Escape") && hint.contains("Tab")) {
        return fail(format!(
            "the script panel does not say how to leave the editor: {hint:?}"
        ));
    }
    tab_walk(&browser)?;
    shortcuts(&browser)?;
    spoken(&browser)?;
    browser.no_csp_violation("keyboard")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_walk_in_page_order_that_reaches_everything_has_no_fault() {
        let controls = ids(&["a", "b", "c"]);
        assert!(walk_faults(&controls, &ids(&["a", "x", "b", "c"])).is_empty());
    }

    #[test]
    fn a_control_missed_or_out_of_order_is_a_fault() {
        let controls = ids(&["a", "b", "c"]);
        let missed = walk_faults(&controls, &ids(&["a", "c"]));
        assert_eq!(missed, ["never reached by Tab: #b"]);
        let jumbled = walk_faults(&controls, &ids(&["a", "c", "b"]));
        assert_eq!(jumbled.len(), 1);
        assert!(jumbled[0].contains("#b comes after #c"), "{jumbled:?}");
    }
}
