//! `cargo xtask guide-shots`, a stage of `cargo xtask test`: the shipped lab guide
//! (`assets/guides/simtwo-lab.json`) walked on the served `dist/` in headless Chromium as a
//! student does it, through the page's widgets and `window.idlab`: the shipped solution
//! chosen in `#script-examples` and applied for steps 2 and 3, the gravity script for step 4,
//! link 2 dragged with the mouse on the canvas (found by its colour in a screenshot), the
//! clock paused and runs fast-forwarded with `idlab.step`. After each of the four steps, a
//! screenshot of the whole page (the window as tall as the page, `#guide` in view) goes to
//! `artifacts/guide-step-N.png` (not blank), and every check of that step must be passed in
//! `idlab.state().guide` and green in `#guide-checks`; each is printed with its value and
//! threshold. The checks start red in the fresh profile: the walk is what turns them green.

use std::path::PathBuf;

use serde_json::json;

use crate::editor_check::wait_for_codemirror;
use crate::root;
use crate::webdriver::{Browser, PageStart};

mod read;

/// The guide the page ships (and shows without `?guide=`).
pub const GUIDE: &str = include_str!("../../assets/guides/simtwo-lab.json");
/// The shipped solution and gravity scripts, as `#script-examples` must load them.
const SOLUTION: (&str, &str) = (
    "computed_torque",
    include_str!("../../assets/scripts/computed_torque.rhai"),
);
const GRAVITY: (&str, &str) = ("gravity", include_str!("../../assets/scripts/gravity.rhai"));
/// The window (as the other stages' `--window-size`), and the tallest it is made for
/// `#guide` to fit, CSS px.
const WIDTH: u32 = 1280;
const HEIGHT: u32 = 800;
const MAX_HEIGHT: u32 = 4000;
/// Fewest blue pixels that count as link 2 on the canvas.
const LINK2_MIN_PIXELS: usize = 40;
/// The drag: how far the mouse moves link 2, CSS px (as the page's own drag test).
const DRAG_PX: (i64, i64) = (60, -40);

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: guide-shots: {what}");
    Err(())
}

fn say(what: &str) {
    eprintln!("xtask: guide-shots: {what}");
}

/// A JS expression's value, as text.
fn eval(browser: &Browser, expr: &str) -> Result<String, ()> {
    browser.run(&format!("return String({expr});"))
}

/// Runs JS statements; a throw (a refused cell, a stopped run) fails the stage, saying `what`.
fn act(browser: &Browser, what: &str, js: &str) -> Result<(), ()> {
    let script = format!(
        "try {{ {js} }} catch (e) {{ return 'threw: ' + (e && e.message || e); }} return 'ok';"
    );
    match browser.run(&script)?.as_str() {
        "ok" => Ok(()),
        other => fail(format!("{what}: {other}")),
    }
}

/// Where step `n`'s screenshot goes: `artifacts/guide-step-<n>.png`.
pub fn shot_path(n: usize) -> PathBuf {
    root().join("artifacts").join(format!("guide-step-{n}.png"))
}

/// Waits for three animation frames (the view then shows the session's pose); the script
/// ends on its own after 20 s, so a page that stopped drawing fails here with a message.
fn frames(browser: &Browser) -> Result<(), ()> {
    let script = "const done = arguments[arguments.length - 1]; let n = 0; \
        const timer = setTimeout(() => done('no frame in 20 s'), 20000); \
        const tick = () => { if (++n >= 3) { clearTimeout(timer); done('ok'); } \
            else requestAnimationFrame(tick); }; \
        requestAnimationFrame(tick);";
    match browser.run_async(script)?.as_str() {
        "ok" => Ok(()),
        other => fail(format!("waiting for the view to draw: {other}")),
    }
}

/// A switch (`#friction`, `#vertical`) clicked into state `on`, as a student ticks it.
fn switch(browser: &Browser, id: &str, on: bool) -> Result<(), ()> {
    let js = format!(
        "const b = document.getElementById('{id}'); if (b.checked !== {on}) b.click(); \
         if (b.checked !== {on}) throw new Error('#{id} stays ' + b.checked);"
    );
    act(browser, &format!("#{id} to {on}"), &js)
}

/// ID pressed, and it must then be `on`.
fn id(browser: &Browser, on: bool) -> Result<(), ()> {
    act(browser, "pressing ID", "idlab.press('id-toggle');")?;
    let now = eval(browser, "idlab.state().id_on")?;
    if now != on.to_string() {
        return fail(format!("ID is {now} after pressing it, not {on}"));
    }
    Ok(())
}

/// RotUp set to `deg`, the Vertical cell to `vertical`, and 6 s for the table to turn.
fn orient(browser: &Browser, deg: &str, vertical: bool) -> Result<(), ()> {
    act(
        browser,
        &format!("RotUp {deg}"),
        &format!("idlab.setCell('rotup', '{deg}'); idlab.press('rotup-set');"),
    )?;
    switch(browser, "vertical", vertical)?;
    act(browser, "6 s for the table to turn", "idlab.step(6);")
}

/// A shipped script chosen in `#script-examples` (it must fill the editor with the shipped
/// file's text) and applied with `#script-apply`.
fn apply_example(browser: &Browser, (value, text): (&str, &str)) -> Result<(), ()> {
    act(
        browser,
        &format!("choosing {value} in #script-examples"),
        &format!(
            "const s = document.getElementById('script-examples'); s.value = '{value}'; \
             s.dispatchEvent(new Event('change'));"
        ),
    )?;
    if eval(browser, "idlab.script()")? != text {
        return fail(format!(
            "#script-examples' {value} did not put the shipped script into the editor"
        ));
    }
    browser.click(&browser.find("#script-apply")?)?;
    let message = eval(browser, "idlab.state().script.message")?;
    if !message.starts_with("Applied") {
        return fail(format!("{value} was not applied: {message}"));
    }
    say(&format!("{value} chosen and applied: {message}"));
    Ok(())
}

/// How far `#guide` reaches below the window after it is scrolled into view, CSS px.
const GUIDE_BELOW: &str = "(() => { const g = document.getElementById('guide'); \
    g.scrollIntoView({ block: 'start' }); \
    return Math.max(0, g.getBoundingClientRect().bottom - innerHeight); })()";

/// The screenshot of step `n`: the page fills its window (the sheet's column scrolls), so
/// the window is the whole page; `#guide` is scrolled into view, the window made taller if
/// the panel does not fit (then back to `normal`), the PNG written, read back and not
/// blank. Prints its path and size.
fn shoot(browser: &Browser, n: usize, normal: (u32, u32)) -> Result<(), ()> {
    let below = eval(browser, GUIDE_BELOW)?.parse::<f64>().unwrap_or(0.0);
    let taller = below >= 1.0;
    if taller {
        let h = (f64::from(normal.1) + below + 16.0).min(f64::from(MAX_HEIGHT));
        browser.set_window_size(normal.0, h as u32)?;
        eval(browser, GUIDE_BELOW)?;
    }
    frames(browser)?;
    let seen = eval(
        browser,
        "(() => { const r = document.getElementById('guide').getBoundingClientRect(); \
          return [r.top, r.bottom, innerHeight].map(Math.round).join(','); })()",
    )?;
    let r: Vec<f64> = seen.split(',').filter_map(|x| x.parse().ok()).collect();
    if r.len() != 3 || r[0] < 0.0 || r[1] > r[2] || r[1] <= r[0] {
        return fail(format!(
            "step {n}: #guide (top, bottom, window height: {seen}) is not all in the window"
        ));
    }
    let out = shot_path(n);
    let bytes = browser.screenshot(&out)?;
    if taller {
        browser.set_window_size(normal.0, normal.1)?;
        frames(browser)?;
    }
    let png = std::fs::read(&out).or_else(|e| fail(format!("{}: {e}", out.display())))?;
    let picture = read::decode(&png).or_else(|e| fail(format!("{}: {e}", out.display())))?;
    if read::blank(&picture) {
        return fail(format!("{} is blank", out.display()));
    }
    say(&format!(
        "wrote {} ({bytes} bytes, {}x{} px; #guide at {seen} px: top, bottom, window)",
        out.display(),
        picture.width,
        picture.height
    ));
    Ok(())
}

/// `idlab.state().guide`, read.
fn guide(browser: &Browser) -> Result<Vec<read::Step>, ()> {
    let json = browser.run("return JSON.stringify(idlab.state().guide);")?;
    read::steps(&json).or_else(fail)
}

/// Step `n` is current, holds the shipped guide's checks, every one passed (its numbers
/// agreeing) and green in `#guide-checks`; each check printed with its value and threshold.
fn verify(browser: &Browser, n: usize, expected: &[String]) -> Result<(), ()> {
    let steps = guide(browser)?;
    let Some(step) = steps.get(n - 1) else {
        return fail(format!("the page's guide has no step {n}"));
    };
    let ids: Vec<&str> = step.checks.iter().map(|c| c.id.as_str()).collect();
    if !step.current || ids != expected {
        return fail(format!(
            "step {n} (current: {}) has the checks {ids:?}, not the shipped guide's {expected:?}",
            step.current
        ));
    }
    say(&format!(
        "step {n} \"{}\": {} checks",
        step.title,
        ids.len()
    ));
    for c in &step.checks {
        say(&format!("  step {n}: {}", read::line(c)));
    }
    let problems = read::problems(step);
    if !problems.is_empty() {
        return fail(format!("step {n}: {}", problems.join("; ")));
    }
    let rows = eval(
        browser,
        "[...document.querySelectorAll('#guide-checks tr[data-check]')] \
           .map(r => r.dataset.check + ':' + r.className).join(',')",
    )?;
    let green: Vec<String> = ids.iter().map(|id| format!("{id}:passed")).collect();
    if rows != green.join(",") {
        return fail(format!("step {n}: #guide-checks shows {rows:?}"));
    }
    Ok(())
}

/// Drags link 2 with the mouse: found by its blue in a screenshot of the canvas, pressed,
/// moved by [`DRAG_PX`], held for 0.5 s of simulated time, let go. Prints how the joints moved.
fn drag_link_2(browser: &Browser, name: &str) -> Result<(), ()> {
    act(
        browser,
        "scrolling the view into the window",
        "document.getElementById('view').scrollIntoView({ block: 'nearest' });",
    )?;
    frames(browser)?;
    let probe = root().join("target").join("guide-shots-view.png");
    browser.screenshot(&probe)?;
    let png = std::fs::read(&probe).or_else(|e| fail(format!("{}: {e}", probe.display())))?;
    let picture = read::decode(&png).or_else(fail)?;
    let rect = eval(
        browser,
        "(() => { const r = document.getElementById('view').getBoundingClientRect(); \
          return [r.left, r.top, r.width, r.height, innerWidth].join(','); })()",
    )?;
    let r: Vec<f64> = rect.split(',').filter_map(|x| x.parse().ok()).collect();
    if r.len() != 5 || r[4] <= 0.0 {
        return fail(format!("the view's rectangle is {rect:?}"));
    }
    let scale = f64::from(picture.width) / r[4];
    let px = |v: f64| (v * scale).max(0.0).round() as u32;
    let Some((x, y)) = read::link2_pixel(
        &picture,
        [px(r[0]), px(r[1]), px(r[2]), px(r[3])],
        LINK2_MIN_PIXELS,
    ) else {
        return fail(format!(
            "{name}: link 2's blue is not on the canvas ({})",
            probe.display()
        ));
    };
    let (x, y) = (
        (f64::from(x) / scale).round() as i64,
        (f64::from(y) / scale).round() as i64,
    );
    let q0 = eval(browser, "JSON.stringify(idlab.state().q)")?;
    browser.mouse(json!([
        {"type": "pointerMove", "duration": 0, "x": x, "y": y, "origin": "viewport"},
        {"type": "pointerDown", "button": 0},
        {"type": "pointerMove", "duration": 0, "x": (x + DRAG_PX.0).max(1),
         "y": (y + DRAG_PX.1).max(1), "origin": "viewport"},
    ]))?;
    // Let go whatever the step did, so that a failure leaves no button pressed.
    let held = act(browser, "0.5 s of the drag", "idlab.step(0.5);");
    browser.mouse(json!([{"type": "pointerUp", "button": 0}]))?;
    held?;
    let q1 = eval(browser, "JSON.stringify(idlab.state().q)")?;
    let moved = read::revolute_change_deg(&q0, &q1).or_else(fail)?;
    say(&format!(
        "{name}: link 2 dragged at ({x}, {y}) px by {DRAG_PX:?}: q {q0} -> {q1} \
         (deg, deg, m): {moved:.2} deg"
    ));
    if moved < 1.0 {
        return fail(format!(
            "{name}: the drag at ({x}, {y}) px moved the arm {moved} deg: it did not hold link 2"
        ));
    }
    Ok(())
}

/// `cargo xtask guide-shots`: the walk above, on the built `dist/`.
pub fn check() -> Result<(), ()> {
    let expected = read::guide_checks(GUIDE).or_else(fail)?;
    let browser = Browser::start()?;
    browser.open("?backend=webgl2")?;
    if let PageStart::Error(message) = browser.wait_for_start()? {
        return fail(format!("the page shows its error banner: {message}"));
    }
    wait_for_codemirror(&browser)?;
    // Paused: only `idlab.step` moves the clock, so real time adds nothing to the runs.
    act(&browser, "pausing", "idlab.setRunning(false);")?;
    browser.set_window_size(WIDTH, HEIGHT)?;
    let normal = (WIDTH, HEIGHT);
    let start = guide(&browser)?;
    let passed = start.iter().flat_map(|s| &s.checks).filter(|c| c.passed);
    let (steps, passed) = (start.len(), passed.count());
    if steps != expected.len() || passed != 0 || eval(&browser, "idlab.guideStep()")? != "1" {
        return fail(format!(
            "a fresh page should show the shipped guide's {} steps at step 1, nothing passed: \
             {steps} steps, {passed} passed",
            expected.len()
        ));
    }

    // 1. Analyse the model: the page as it opens.
    act(&browser, "step 1", "idlab.setGuideStep(1);")?;
    shoot(&browser, 1, normal)?;
    verify(&browser, 1, &expected[0])?;

    // 2. Horizontal: the solution, no friction, 1 ms, ID for 10 s.
    switch(&browser, "friction", false)?;
    act(
        &browser,
        "control period 1 ms",
        "idlab.setCell('control-period', '1');",
    )?;
    apply_example(&browser, SOLUTION)?;
    act(&browser, "step 2", "idlab.setGuideStep(2);")?;
    orient(&browser, "0", false)?;
    id(&browser, true)?;
    act(&browser, "10.5 s of ID", "idlab.step(10.5);")?;
    shoot(&browser, 2, normal)?;
    verify(&browser, 2, &expected[1])?;

    // 3. Vertical at 2 ms, ID for 10 s; then the joint PIDs to the set point with IK Go.
    id(&browser, false)?;
    act(&browser, "step 3", "idlab.setGuideStep(3);")?;
    act(
        &browser,
        "control period 2 ms",
        "idlab.setCell('control-period', '2');",
    )?;
    orient(&browser, "90", true)?;
    id(&browser, true)?;
    act(&browser, "10.5 s of ID", "idlab.step(10.5);")?;
    id(&browser, false)?;
    act(
        &browser,
        "IK Go to (0.6, 0.4, 0) for 5.5 s",
        "idlab.setCell('ik-x', '0.6'); idlab.setCell('ik-y', '0.4'); \
         idlab.setCell('ik-z', '0'); idlab.press('ik-go'); idlab.step(5.5);",
    )?;
    shoot(&browser, 3, normal)?;
    verify(&browser, 3, &expected[2])?;

    // 4. Gravity only, with friction: held 1 s, link 2 dragged, 3 s left alone; both ways.
    switch(&browser, "friction", true)?;
    apply_example(&browser, GRAVITY)?;
    act(&browser, "step 4", "idlab.setGuideStep(4);")?;
    for (deg, vertical, name) in [("0", false, "horizontal"), ("90", true, "vertical")] {
        orient(&browser, deg, vertical)?;
        id(&browser, true)?;
        act(&browser, "1.2 s held", "idlab.step(1.2);")?;
        drag_link_2(&browser, name)?;
        act(&browser, "3 s left alone", "idlab.step(3);")?;
        id(&browser, false)?;
    }
    shoot(&browser, 4, normal)?;
    verify(&browser, 4, &expected[3])?;

    let all = guide(&browser)?;
    let checks: Vec<&read::Check> = all.iter().flat_map(|s| &s.checks).collect();
    let green = checks.iter().filter(|c| c.passed).count();
    let total: usize = expected.iter().map(Vec::len).sum();
    if green != total || checks.len() != total {
        return fail(format!(
            "{green} of {} checks passed, not {total}",
            checks.len()
        ));
    }
    let violations = browser.csp_violations()?;
    if !violations.is_empty() {
        return fail(format!("CSP violations: {violations:?}"));
    }
    say(&format!(
        "all {total} checks of the shipped guide passed; 4 screenshots"
    ));
    Ok(())
}

#[cfg(test)]
mod read_tests;
