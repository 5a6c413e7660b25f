//! `cargo xtask`: idlab's one task runner, one module per tool (as rerun's `re_dev_tools`).
//!
//! - `setup`: installs what the other tasks need (rust targets and components).
//! - `test`: what CI runs: format, the layer check, clippy (native and wasm32), every native
//!   test, the no_std and wasm builds, the browser tests, the release `dist/` and screenshots
//!   of it served ([`ci`]).
//! - `bench [--native|--page] [--json] [--cpu-native] [--peer BIN [--rounds N]] [--no-build] [filter]`: the
//!   core's and the script engine's benchmarks (ns per call, session steps per second; with
//!   `--peer` against Pinocchio in the same run), then the page's budgets (wasm size, first
//!   frame, frame time, steps per second in the browser) ([`bench`]).
//! - `setup-web`: installs the page's tools (wasm target, wasm-bindgen CLI, Trunk, wasm-opt,
//!   wasm-pack, Chromium), each checked first ([`tools`]).
//! - `build`: the page's release `dist/` (relative paths: works from any sub-path) ([`page`]).
//! - `js`: the page's JavaScript from npm (`web/package-lock.json`), one esbuild bundle per
//!   entry of `web/js/`, into `target/js/` (`build` runs it first) ([`js`]).
//! - `serve [--port N] [--no-build]`: builds `dist/` and serves it on 127.0.0.1 ([`serve`]).
//! - `test-web`: the browser tests (headless Chromium, WebGL2 and WebGPU) ([`browser_tests`]).
//! - `screenshot [--backend webgl2|webgpu]`: the served page in headless Chromium, as a PNG in
//!   `artifacts/`, with the time to the first frame ([`screenshot`], over [`webdriver`]).
//! - `layers`: the core's layer folders and the crates' arrows ([`layers`]).
//! - `docs`: the book (`docs/`, mdBook) built into `target/book/`, and every relative link of
//!   the book and the README checked ([`docs`]).
//! - `csp`: a copy of the built `dist/` with an inline script planted: it must be blocked and
//!   reported ([`csp`]; the screenshots check `dist/` itself runs without a violation).
//! - `charts`: the built `dist/`'s charts read as a student reads them: legend values, the
//!   hover readout, zoom and back, Freeze, Clear, PNG, against the run's log ([`charts_check`]).
//! - `editor`: the served `dist/`'s control script panel with CodeMirror: a script typed in
//!   and applied drives the arm; broken ones mark their line; the text survives a reload
//!   ([`editor_check`]).
//! - `equations`: the served `dist/`'s "Equations" panel: every formula drawn from the MathML
//!   KaTeX wrote at build time, its cut font loaded from this origin, the closed forms' values equal to the live
//!   panel's M, C, phi, B in both orientations ([`equations_check`]).
//! - `link`: the served `dist/`'s links: a lab's `idlab.link()` reopens the same setup in a
//!   fresh browser profile; changed, truncated and newer links are refused with a message
//!   ([`link_check`]).
//! - `ghost`: the served `dist/`'s ghost run under the PIDs, computed torque and a shipped
//!   script: its metrics equal what `idlab simulate` prints for the same settings
//!   ([`ghost_check`]).
//! - `grade`: the served `dist/` grades the starting script and five laws of the grader's
//!   corpus as `idlab check` does: the same pass/fail per check and step, the same hints
//!   ([`grade_check`]).
//! - `guide-shots`: the shipped lab guide walked on the served `dist/` with the shipped
//!   solution and gravity scripts and a mouse drag: after each of its 4 steps a screenshot of
//!   the page to `artifacts/guide-step-N.png` and every check of the step passed, printed with
//!   its value and threshold ([`guide_shots`]).
//! - `axe`: axe-core's WCAG 2.1 AA rules on the served `dist/` in the states a student meets
//!   (opening, each guide step, ID with a script, a script's error, the ghost run, everything
//!   shown), dark and light colour scheme: no violation ([`axe_check`]).
//! - `keyboard`: the served `dist/` by the keyboard alone: Tab reaches every visible control
//!   with an id in the page's order with a focus ring, Escape then Tab leaves the editor, the
//!   documented shortcuts work ([`keyboard_check`]).
//! - `layout`: the served `dist/` at 360 to 1024 px and at 200 % zoom without sideways
//!   scrolling, tap targets of 44 px on touch, screenshots at 390x844, 768x1024 and 1400x900
//!   on both backends in `artifacts/` ([`layout_check`]).
//! - `firefox`: start-up, ID, a script, the guide and links in Firefox ESR through
//!   geckodriver under Xvfb, installed when missing ([`firefox_check`]).
//! - `fuzz [--minutes N]`: the property tests of hostile input, many cases, for N minutes ([`fuzz`]).
//! - `autograder [--out DIR]`: Gradescope's `autograder.zip` (a static Linux x86_64 `idlab`,
//!   `setup.sh`, `run_autograder`, the guide) in `target/autograder/` ([`autograder`]).

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod autograder;
mod axe_check;
mod bench;
mod browser_tests;
mod charts_check;
mod ci;
mod csp;
mod docs;
mod editor_check;
mod equations_check;
mod firefox_check;
mod fuzz;
mod ghost_check;
mod grade_check;
mod guide_shots;
mod js;
mod keyboard_check;
mod layers;
mod layout_check;
mod link_check;
mod math_prerender;
mod page;
mod screenshot;
mod serve;
mod tools;
mod webdriver;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = args.first().map(String::as_str).unwrap_or("help");
    let result = match task {
        "setup" => tools::setup(),
        "test" => tools::setup().and_then(|()| ci::test()),
        "bench" => bench::bench(&args[1..]),
        "autograder" => autograder::autograder(&args[1..]),
        "setup-web" => tools::setup_web(true),
        "build" => page::build(),
        "js" => js::bundle(),
        "serve" => serve::serve(&args[1..]),
        "test-web" => browser_tests::web_tests(),
        "screenshot" => screenshot::screenshot(&args[1..]),
        "layers" => layers::layers(),
        "docs" => docs::docs(),
        "fuzz" => fuzz::fuzz(&args[1..]),
        "csp" => csp::planted_inline_script_is_blocked(),
        "charts" => charts_check::charts(),
        "editor" => editor_check::check(),
        "equations" => equations_check::check(),
        "link" => link_check::check(),
        "ghost" => ghost_check::check(),
        "grade" => grade_check::check_page(),
        "guide-shots" => guide_shots::check(),
        "axe" => axe_check::check(),
        "keyboard" => keyboard_check::check(),
        "layout" => layout_check::check(),
        "firefox" => firefox_check::check(),
        "help" | "--help" | "-h" => {
            println!(
                "usage: cargo xtask <setup|setup-web|test|test-web|bench|build|js|serve|screenshot|layers|docs|fuzz|csp|charts|editor|equations|link|ghost|grade|guide-shots|axe|keyboard|layout|firefox>\n  bench [--native|--page] [--json] [--cpu-native] [--peer BIN [--rounds N]] [--no-build] [filter]\n  serve [--port N] [--no-build]\n  screenshot [--backend webgl2|webgpu] [--out FILE] [--no-build]\n  fuzz [--minutes N]"
            );
            println!("  autograder [--out DIR]: Gradescope's autograder.zip (default target/autograder/)");
            Ok(())
        }
        other => {
            eprintln!("xtask: unknown task `{other}`; try setup, setup-web, test, test-web, bench, build, js, serve, screenshot, layers, docs, fuzz, csp, charts, editor, equations, link, ghost, grade, guide-shots, axe, keyboard, layout or firefox");
            Err(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(()) => ExitCode::FAILURE,
    }
}

/// The workspace root (xtask's parent directory).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Runs one command, echoing it; Err if it cannot start or fails.
fn run(program: &str, args: &[&str]) -> Result<(), ()> {
    eprintln!("xtask: $ {program} {}", args.join(" "));
    match Command::new(program).args(args).status() {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => {
            eprintln!("xtask: `{program} {}` failed ({s})", args.join(" "));
            Err(())
        }
        Err(e) => {
            eprintln!("xtask: cannot run `{program}`: {e}");
            Err(())
        }
    }
}

/// A command's stdout, if it ran and succeeded.
fn output(program: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(program).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}
