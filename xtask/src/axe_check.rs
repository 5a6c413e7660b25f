//! `cargo xtask axe`, a stage of `cargo xtask test`: axe-core (npm, pinned in
//! `web/package.json` as a development dependency: a test tool, never bundled into `dist/`)
//! run on the served `dist/` in headless Chromium, in the states a student meets: the page as
//! it opens, each step of the lab guide, ID on with a script applied, a script's error, the
//! ghost run, and everything the sheet can show at once (the DH frames' legend, the link
//! field and its status, a refused cell, IK's message, the frozen charts). Each state is
//! checked under the dark colour scheme and again with `prefers-color-scheme: light`
//! emulated (Chrome DevTools Protocol through chromedriver), against the rules tagged
//! [`TAGS`] (WCAG 2.0 and 2.1, levels A and AA). Any violation fails the stage, printed with
//! its rule, its help text and the elements it found.
//!
//! axe's own script is injected over WebDriver (`execute/sync`): WebDriver's scripts run
//! outside the page's Content-Security-Policy, which forbids inline scripts, so the page is
//! checked as it ships. Before the states, a probe proves the check can fail: an input with no
//! label is planted, axe must report it, and it is removed.

use std::time::{Duration, Instant};

use serde_json::Value;

use crate::editor_check::wait_for_codemirror;
use crate::root;
use crate::webdriver::{Browser, PageStart};

/// The rules' tags: WCAG 2.0 and 2.1, levels A and AA.
pub const TAGS: [&str; 4] = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"];
/// axe's browser build, from the npm package `web/package-lock.json` pins.
const AXE_JS: &str = "web/node_modules/axe-core/axe.min.js";
/// The shipped solution, applied for the "ID on" state.
const SOLUTION: &str = include_str!("../../assets/scripts/computed_torque.rhai");
/// A script with a syntax error on line 2.
const BROKEN: &str = "fn control(s) {\n    let u = s.phi +;\n    u\n}\n";
/// How long the formulas may take to be typeset (they load after the first frame).
const TYPESET_TIMEOUT: Duration = Duration::from_secs(30);

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: axe: {what}");
    Err(())
}

fn say(what: &str) {
    eprintln!("xtask: axe: {what}");
}

/// Runs JS statements in the page; a throw fails the stage, saying `what`.
pub fn act(browser: &Browser, what: &str, js: &str) -> Result<(), ()> {
    let script = format!(
        "try {{ {js} }} catch (e) {{ return 'threw: ' + (e && e.message || e); }} return 'ok';"
    );
    match browser.run(&script)?.as_str() {
        "ok" => Ok(()),
        other => fail(format!("{what}: {other}")),
    }
}

/// One violation axe reported: its rule, impact, help and the elements (CSS paths).
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    pub rule: String,
    pub impact: String,
    pub help: String,
    pub nodes: Vec<String>,
}

/// What one run of axe found: the violations and how many rules passed.
#[derive(Debug, Clone, PartialEq)]
pub struct AxeResult {
    pub violations: Vec<Violation>,
    pub passes: usize,
}

/// Reads the JSON [`RUN_AXE`] returns.
pub fn parse_result(json: &str) -> Result<AxeResult, String> {
    let v: Value = serde_json::from_str(json).map_err(|e| format!("axe's result {json}: {e}"))?;
    if let Some(e) = v["error"].as_str() {
        return Err(format!("axe.run failed: {e}"));
    }
    let Some(list) = v["violations"].as_array() else {
        return Err(format!("axe's result has no violations list: {json}"));
    };
    let text = |x: &Value| x.as_str().unwrap_or("").to_string();
    let violations = list
        .iter()
        .map(|r| Violation {
            rule: text(&r["id"]),
            impact: text(&r["impact"]),
            help: text(&r["help"]),
            nodes: r["nodes"]
                .as_array()
                .map(|n| {
                    n.iter()
                        .zip(
                            r["details"]
                                .as_array()
                                .into_iter()
                                .flatten()
                                .chain(std::iter::repeat(&Value::Null)),
                        )
                        .map(|(n, d)| match d.as_str() {
                            Some(d) if !d.is_empty() => format!("{} ({d})", node_text(n)),
                            _ => node_text(n),
                        })
                        .collect()
                })
                .unwrap_or_default(),
        })
        .collect();
    let passes = v["passes"].as_u64().unwrap_or(0) as usize;
    Ok(AxeResult { violations, passes })
}

/// An axe target (an array of selectors, nested arrays for shadow roots) as one text.
fn node_text(target: &Value) -> String {
    match target {
        Value::Array(parts) => parts.iter().map(node_text).collect::<Vec<_>>().join(" >> "),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The script that runs axe on the document with [`TAGS`] and returns its violations (rule,
/// impact, help, targets) and the number of rules that passed, as JSON.
fn run_axe_script() -> String {
    let tags = serde_json::to_string(&TAGS).unwrap_or_default();
    format!(
        "const done = arguments[arguments.length - 1]; \
         axe.run(document, {{ runOnly: {{ type: 'tag', values: {tags} }}, \
             resultTypes: ['violations'] }}) \
           .then(r => done(JSON.stringify({{ passes: r.passes.length, \
               violations: r.violations.map(v => ({{ id: v.id, impact: v.impact, help: v.help, \
                 nodes: v.nodes.map(n => n.target), \
                 details: v.nodes.map(n => {{ const c = (n.any[0] || n.all[0] || n.none[0] || {{}}).data; \
                   return c && c.fgColor ? c.fgColor + ' on ' + c.bgColor + ': ' + c.contrastRatio : ''; }}) }})) }}))) \
           .catch(e => done(JSON.stringify({{ error: String(e && e.message || e) }})));"
    )
}

/// axe in the page: injected unless already there (a reload drops it).
fn inject(browser: &Browser, axe: &str) -> Result<(), ()> {
    if browser.run("return typeof window.axe;")? == "object" {
        return Ok(());
    }
    browser.run(&format!("{axe}\n;return typeof window.axe;"))?;
    match browser.run("return typeof window.axe;")?.as_str() {
        "object" => Ok(()),
        other => fail(format!(
            "axe did not load into the page (window.axe: {other})"
        )),
    }
}

/// axe run once on the page as it is now.
pub fn run_axe(browser: &Browser, axe: &str) -> Result<AxeResult, ()> {
    inject(browser, axe)?;
    let json = browser.run_async(&run_axe_script())?;
    parse_result(&json).or_else(fail)
}

/// Emulates `prefers-color-scheme: scheme` (and reduced motion when asked) in this tab.
pub fn emulate(browser: &Browser, scheme: &str, reduced_motion: bool) -> Result<(), ()> {
    let motion = if reduced_motion {
        "reduce"
    } else {
        "no-preference"
    };
    browser.cdp(
        "Emulation.setEmulatedMedia",
        serde_json::json!({ "features": [
            { "name": "prefers-color-scheme", "value": scheme },
            { "name": "prefers-reduced-motion", "value": motion },
        ]}),
    )
}

/// Waits for two animation frames (the page's panels are drawn in its frame loop).
pub fn frames(browser: &Browser) -> Result<(), ()> {
    let script = "const done = arguments[arguments.length - 1]; let n = 0; \
        const timer = setTimeout(() => done('no frame in 20 s'), 20000); \
        const tick = () => { if (++n >= 2) { clearTimeout(timer); done('ok'); } \
            else requestAnimationFrame(tick); }; \
        requestAnimationFrame(tick);";
    match browser.run_async(script)?.as_str() {
        "ok" => Ok(()),
        other => fail(format!("waiting for frames: {other}")),
    }
}

/// Opens the page fresh (webgl2) and waits for its first frame, CodeMirror and the formulas.
pub fn open_page(browser: &Browser, query: &str) -> Result<(), ()> {
    browser.open(query)?;
    if let PageStart::Error(message) = browser.wait_for_start()? {
        return fail(format!("the page shows its error banner: {message}"));
    }
    wait_for_codemirror(browser)?;
    let started = Instant::now();
    while browser.run(
        "return String(document.querySelectorAll('#equations .eq-tex:not([data-typeset])').length === 0 \
         && document.querySelectorAll('#equations .eq-tex').length > 0);",
    )? != "true"
    {
        if started.elapsed() > TYPESET_TIMEOUT {
            return fail("the equations were not typeset within 30 s".to_string());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    Ok(())
}

/// What brings a state about, from where the state before left the page.
type SetUp = Box<dyn Fn(&Browser) -> Result<(), ()>>;
/// A state of the page and what brings it about.
type State = (&'static str, SetUp);

fn js_state(what: &'static str, js: String) -> SetUp {
    Box::new(move |b| act(b, what, &js))
}

/// The states checked, in order, each from where the one before left the page.
fn states() -> Vec<State> {
    let text = |s: &str| serde_json::Value::String(s.to_string()).to_string();
    let mut states: Vec<State> = vec![("as it opens", Box::new(|_| Ok(())))];
    for n in 1..=4 {
        let name: &'static str = [
            "guide step 1",
            "guide step 2",
            "guide step 3",
            "guide step 4",
        ][n - 1];
        states.push((name, js_state(name, format!("idlab.setGuideStep({n});"))));
    }
    states.push((
        "ID on with a script applied",
        js_state(
            "applying the solution, ID on",
            format!(
                "idlab.setGuideStep(2); idlab.setScript({}); \
                 document.getElementById('script-apply').click(); \
                 idlab.press('id-toggle'); idlab.step(1); idlab.finishGrade();",
                text(SOLUTION)
            ),
        ),
    ));
    states.push((
        "a script's error",
        js_state(
            "applying a broken script",
            format!(
                "idlab.setScript({}); document.getElementById('script-apply').click(); \
                 if (idlab.state().script.status !== 'error') throw new Error('no error shown');",
                text(BROKEN)
            ),
        ),
    ));
    states.push((
        "the ghost run",
        js_state(
            "the ghost run under the PIDs",
            "idlab.compareWith('pid'); idlab.step(1.5); \
             if (!document.querySelector('#compare-metrics tr')) throw new Error('no metrics');"
                .to_string(),
        ),
    ));
    states.push((
        "every panel open",
        js_state(
            "opening everything",
            "const c = (id) => document.getElementById(id); \
             if (!c('dh-frames').checked) c('dh-frames').click(); \
             c('share-link').click(); \
             if (c('share-link-url').hidden) throw new Error('no link field'); \
             try { idlab.setCell('ik-x', '5'); idlab.press('ik-go'); } catch (e) {} \
             try { idlab.setCell('wn-1', 'abc'); } catch (e) {} \
             c('chart-freeze').click(); \
             idlab.setRunning(false);"
                .to_string(),
        ),
    ));
    states
}

/// One state checked under `scheme`: the violations printed; returns how many.
fn check_state(browser: &Browser, axe: &str, name: &str, scheme: &str) -> Result<usize, ()> {
    frames(browser)?;
    let result = run_axe(browser, axe)?;
    say(&format!(
        "{name} ({scheme}): {} violations, {} rules passed",
        result.violations.len(),
        result.passes
    ));
    for v in &result.violations {
        say(&format!(
            "  {} ({}): {} on {} elements: {}",
            v.rule,
            v.impact,
            v.help,
            v.nodes.len(),
            v.nodes.join(", ")
        ));
    }
    if result.passes == 0 {
        return fail(format!("{name}: axe checked no rule"));
    }
    Ok(result.violations.iter().map(|v| v.nodes.len()).sum())
}

/// The probe: an input without a label planted in the sheet must be reported by axe's
/// `label` rule, or the check cannot fail.
fn probe(browser: &Browser, axe: &str) -> Result<(), ()> {
    act(
        browser,
        "planting an unlabelled input",
        "const i = document.createElement('input'); i.id = 'axe-probe'; \
         document.getElementById('panel-sim').appendChild(i);",
    )?;
    let result = run_axe(browser, axe)?;
    act(
        browser,
        "removing the probe",
        "document.getElementById('axe-probe').remove();",
    )?;
    let found = result
        .violations
        .iter()
        .any(|v| v.rule == "label" && v.nodes.iter().any(|n| n.contains("axe-probe")));
    if !found {
        return fail(format!(
            "axe did not report a planted unlabelled input: {:?}",
            result.violations
        ));
    }
    say("probe: a planted unlabelled input is reported (rule label)");
    Ok(())
}

/// `cargo xtask axe`: every state in [`states`], dark and light; Err on any violation.
pub fn check() -> Result<(), ()> {
    crate::js::install()?;
    let path = root().join(AXE_JS);
    let axe = std::fs::read_to_string(&path)
        .or_else(|e| fail(format!("{}: {e} (npm ci in web/)", path.display())))?;
    let browser = Browser::start()?;
    let mut total = 0;
    let mut checked = 0;
    for scheme in ["dark", "light"] {
        emulate(&browser, scheme, false)?;
        open_page(&browser, "?backend=webgl2")?;
        let seen = browser.run(&format!(
            "return String(matchMedia('(prefers-color-scheme: {scheme})').matches) + ' ' \
             + getComputedStyle(document.documentElement).backgroundColor;"
        ))?;
        if !seen.starts_with("true") {
            return fail(format!("the {scheme} scheme was not emulated: {seen}"));
        }
        say(&format!(
            "{scheme} scheme: the page's background is {}",
            &seen[5..]
        ));
        if scheme == "dark" {
            probe(&browser, &axe)?;
        }
        for (name, set_up) in states() {
            set_up(&browser)?;
            total += check_state(&browser, &axe, name, scheme)?;
            checked += 1;
        }
    }
    browser.no_csp_violation("axe")?;
    if total > 0 {
        return fail(format!(
            "{total} elements break WCAG 2.1 AA rules over {checked} states"
        ));
    }
    say(&format!(
        "0 violations in {checked} states (tags {})",
        TAGS.join(", ")
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_are_read_with_their_rules_and_targets() {
        let json = r##"{"passes": 31, "violations": [
            {"id": "label", "impact": "critical", "help": "Form elements must have labels",
             "nodes": [["#setpoint-x"], ["#script-editor", ".cm-scroller"]]}]}"##;
        let r = parse_result(json).expect("parsed");
        assert_eq!(r.passes, 31);
        assert_eq!(r.violations.len(), 1);
        assert_eq!(r.violations[0].rule, "label");
        assert_eq!(
            r.violations[0].nodes,
            ["#setpoint-x", "#script-editor >> .cm-scroller"]
        );
        assert!(parse_result(r#"{"error": "axe is not defined"}"#).is_err());
        assert!(parse_result("{}").is_err());
        assert!(parse_result("not json").is_err());
    }

    #[test]
    fn the_script_asks_for_the_wcag_21_aa_tags() {
        let s = run_axe_script();
        for tag in TAGS {
            assert!(s.contains(tag), "{tag}");
        }
        assert_eq!(states().len(), 9);
        assert_eq!(states()[0].0, "as it opens");
    }
}
