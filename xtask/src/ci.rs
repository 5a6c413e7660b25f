//! `cargo xtask test`: everything CI checks, stage by stage, with each stage's time.

use std::time::Instant;

use crate::run;
use crate::{
    axe_check, browser_tests, charts_check, csp, docs, editor_check, equations_check,
    firefox_check, ghost_check, grade_check, guide_shots, keyboard_check, layers, layout_check,
    link_check, page, screenshot, tools,
};

/// One stage of `cargo xtask test`: its name and what it runs.
type Stage = (&'static str, Box<dyn Fn() -> Result<(), ()>>);

/// A stage that runs `cargo args`.
fn cargo(args: &'static [&'static str]) -> Box<dyn Fn() -> Result<(), ()>> {
    Box::new(move || run("cargo", args))
}

/// The served dist/ must reach its first frame on `backend`, without the error banner; the
/// picture stays in artifacts/ (CI uploads it).
fn shoot(backend: &'static str) -> Box<dyn Fn() -> Result<(), ()>> {
    Box::new(move || screenshot::shoot(backend, &screenshot::screenshot_path(backend)).map(|_| ()))
}

/// The stages of `cargo xtask test`, in order: cheapest first, after the page's tools (and
/// Chromium) are installed.
fn stages() -> Vec<Stage> {
    vec![
        ("format", cargo(&["fmt", "--all", "--check"])),
        ("layers", Box::new(layers::layers)),
        (
            "docs (the book built, every link resolves)",
            Box::new(docs::docs),
        ),
        (
            "setup-web (tools, Chromium)",
            Box::new(|| tools::setup_web(true)),
        ),
        (
            "clippy (native)",
            cargo(&[
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]),
        ),
        (
            "clippy (wasm32, idlab-web)",
            cargo(&[
                "clippy",
                "-p",
                "idlab-web",
                "--target",
                "wasm32-unknown-unknown",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]),
        ),
        ("native tests", cargo(&["test", "--workspace"])),
        // The proof that the core is no_std: a target that has no std at all.
        (
            "no_std build (thumbv7em)",
            cargo(&[
                "build",
                "-p",
                "idlab-core",
                "--no-default-features",
                "--features",
                "serde",
                "--target",
                "thumbv7em-none-eabihf",
            ]),
        ),
        (
            "core build (wasm32)",
            cargo(&[
                "build",
                "-p",
                "idlab-core",
                "--target",
                "wasm32-unknown-unknown",
            ]),
        ),
        // The page will run students' scripts too: the engine must build for the browser.
        (
            "script engine build (wasm32)",
            cargo(&[
                "build",
                "-p",
                "idlab-script",
                "--target",
                "wasm32-unknown-unknown",
            ]),
        ),
        ("browser tests", Box::new(browser_tests::web_tests)),
        ("release dist/", Box::new(page::build)),
        ("screenshot (WebGL2)", shoot("webgl2")),
        ("screenshot (WebGPU)", shoot("webgpu")),
        (
            "CSP (a planted inline script is blocked)",
            Box::new(csp::planted_inline_script_is_blocked),
        ),
        (
            "charts (legend, hover, zoom on the served page)",
            Box::new(charts_check::charts),
        ),
        (
            "control script editor (typed into the served page)",
            Box::new(editor_check::check),
        ),
        (
            "equations (MathML from KaTeX, its font, closed forms vs the live panel)",
            Box::new(equations_check::check),
        ),
        (
            "links (reopened in a fresh profile, bad ones refused)",
            Box::new(link_check::check),
        ),
        (
            "ghost run (the page's metrics vs idlab simulate)",
            Box::new(ghost_check::check),
        ),
        (
            "grade (the page grades scripts as idlab check does)",
            Box::new(grade_check::check_page),
        ),
        (
            "guide (the shipped guide walked, a screenshot per step)",
            Box::new(guide_shots::check),
        ),
        (
            "axe (WCAG 2.1 AA in 9 states, dark and light)",
            Box::new(axe_check::check),
        ),
        (
            "keyboard (Tab reaches every control, the editor lets go)",
            Box::new(keyboard_check::check),
        ),
        (
            "layout (phones, tablets, 200 % zoom: no sideways scrolling)",
            Box::new(layout_check::check),
        ),
        (
            "Firefox (start-up, ID, a script, the guide, links)",
            Box::new(firefox_check::check),
        ),
    ]
}

/// Runs one stage of [`test`], printing how long it took.
fn stage(
    times: &mut Vec<(&'static str, f64)>,
    name: &'static str,
    f: impl FnOnce() -> Result<(), ()>,
) -> Result<(), ()> {
    eprintln!("xtask: == {name}");
    let started = Instant::now();
    let result = f();
    let s = started.elapsed().as_secs_f64();
    eprintln!(
        "xtask: == {name}: {} in {s:.0} s",
        if result.is_ok() { "ok" } else { "FAILED" }
    );
    times.push((name, s));
    result
}

/// Everything CI checks, cheapest first; installs the page's tools (and Chromium) first.
pub fn test() -> Result<(), ()> {
    run_stages(stages())
}

/// Runs `stages` in order up to the first that fails, then prints every stage's time; Err
/// if one failed.
fn run_stages(stages: Vec<Stage>) -> Result<(), ()> {
    let started = Instant::now();
    let mut times = Vec::new();
    let result = stages
        .into_iter()
        .try_for_each(|(name, f)| stage(&mut times, name, f));
    eprintln!("xtask: stage times:");
    for (name, s) in &times {
        eprintln!("xtask:   {s:>6.0} s  {name}");
    }
    eprintln!("xtask:   {:>6.0} s  total", started.elapsed().as_secs_f64());
    match result {
        Ok(()) => eprintln!("xtask: all checks passed"),
        Err(()) => eprintln!("xtask: checks FAILED"),
    }
    result
}

#[cfg(test)]
mod tests {
    use std::cell::RefCell;
    use std::collections::HashSet;
    use std::rc::Rc;

    use super::*;

    /// A stage that notes its name in `log` when it runs and then passes or fails.
    fn noted(log: &Rc<RefCell<Vec<&'static str>>>, name: &'static str, ok: bool) -> Stage {
        let log = Rc::clone(log);
        (
            name,
            Box::new(move || {
                log.borrow_mut().push(name);
                if ok {
                    Ok(())
                } else {
                    Err(())
                }
            }),
        )
    }

    #[test]
    fn the_stages_run_in_order_and_stop_at_the_first_failure() {
        let log = Rc::new(RefCell::new(Vec::new()));
        let all_pass = vec![noted(&log, "a", true), noted(&log, "b", true)];
        assert_eq!(run_stages(all_pass), Ok(()));
        assert_eq!(*log.borrow(), ["a", "b"]);

        log.borrow_mut().clear();
        let second_fails = vec![
            noted(&log, "a", true),
            noted(&log, "b", false),
            noted(&log, "c", true),
        ];
        assert_eq!(run_stages(second_fails), Err(()));
        assert_eq!(*log.borrow(), ["a", "b"], "c must not run after b failed");
    }

    #[test]
    fn every_stage_has_a_name_of_its_own_and_a_row_in_the_books_testing_table() {
        // CI's log and the stage-times table name stages by these names, and the book's
        // Testing chapter lists every stage by the same name.
        let names: Vec<&str> = stages().iter().map(|(name, _)| *name).collect();
        let unique: HashSet<&str> = names.iter().copied().collect();
        assert_eq!(unique.len(), names.len(), "a name used twice in {names:?}");
        let book =
            std::fs::read_to_string(crate::root().join("docs/testing.md")).unwrap_or_default();
        let rows: HashSet<&str> = book
            .lines()
            .filter_map(|l| l.strip_prefix("| "))
            .filter_map(|l| l.split(" |").next())
            .collect();
        let missing: Vec<&str> = names.into_iter().filter(|n| !rows.contains(n)).collect();
        assert!(
            missing.is_empty(),
            "stages without a row in docs/testing.md's table: {missing:?}"
        );
    }
}
