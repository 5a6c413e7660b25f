//! `cargo xtask`: idlab's one task runner.
//!
//! - `setup`: installs what the other tasks need (rust targets and components).
//! - `test`: what CI runs: format, clippy (native and wasm32), every native test, the no_std
//!   and wasm builds, the browser tests, the release `dist/` and screenshots of it served.
//! - `bench [--native|--page] [--no-build] [filter]`: the core's benchmarks (ns per call,
//!   session steps per second), then the page's budgets (wasm size, first frame, frame time,
//!   steps per second in the browser).
//! - `setup-web`: installs the page's tools (wasm target, wasm-bindgen CLI, Trunk, wasm-opt,
//!   wasm-pack, Chromium), each checked first.
//! - `build`: the page's release `dist/` (relative paths: works from any sub-path).
//! - `serve [--port N] [--no-build]`: builds `dist/` and serves it on 127.0.0.1.
//! - `test-web`: the browser tests (headless Chromium, WebGL2 and WebGPU).
//! - `screenshot [--backend webgl2|webgpu]`: the served page in headless Chromium, as a PNG in
//!   `artifacts/`, with the time to the first frame.

use std::process::{Command, ExitCode};
use std::time::Instant;

mod web;

/// Rust targets the tests build for: the page's and a bare-metal one that proves `no_std`.
const TARGETS: [&str; 2] = ["wasm32-unknown-unknown", "thumbv7em-none-eabihf"];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = args.first().map(String::as_str).unwrap_or("help");
    let result = match task {
        "setup" => setup(),
        "test" => setup().and_then(|()| test()),
        "bench" => bench(&args[1..]),
        "setup-web" => web::setup_web(true),
        "build" => web::build(),
        "serve" => web::serve(&args[1..]),
        "test-web" => web::web_tests(),
        "screenshot" => web::screenshot(&args[1..]),
        "help" | "--help" | "-h" => {
            println!(
                "usage: cargo xtask <setup|setup-web|test|test-web|bench|build|serve|screenshot>\n  bench [--native|--page] [--no-build] [filter]\n  serve [--port N] [--no-build]\n  screenshot [--backend webgl2|webgpu] [--out FILE] [--no-build]"
            );
            Ok(())
        }
        other => {
            eprintln!("xtask: unknown task `{other}`; try setup, setup-web, test, test-web, bench, build, serve or screenshot");
            Err(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(()) => ExitCode::FAILURE,
    }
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

fn output(program: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(program).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Installs the rust targets and components the tests need, when missing.
fn setup() -> Result<(), ()> {
    let installed = output("rustup", &["target", "list", "--installed"]).unwrap_or_default();
    let missing: Vec<&str> = TARGETS
        .iter()
        .copied()
        .filter(|t| !installed.lines().any(|l| l.trim() == *t))
        .collect();
    if !missing.is_empty() {
        let mut args = vec!["target", "add"];
        args.extend(missing);
        run("rustup", &args)?;
    }
    let components = output("rustup", &["component", "list", "--installed"]).unwrap_or_default();
    for c in ["rustfmt", "clippy"] {
        if !components.lines().any(|l| l.starts_with(c)) {
            run("rustup", &["component", "add", c])?;
        }
    }
    Ok(())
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
fn test() -> Result<(), ()> {
    let started = Instant::now();
    let mut times = Vec::new();
    let result = test_stages(&mut times);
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

fn test_stages(t: &mut Vec<(&'static str, f64)>) -> Result<(), ()> {
    stage(t, "format", || run("cargo", &["fmt", "--all", "--check"]))?;
    stage(t, "setup-web (tools, Chromium)", || web::setup_web(true))?;
    stage(t, "clippy (native)", || {
        run(
            "cargo",
            &[
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ],
        )
    })?;
    stage(t, "clippy (wasm32, idlab-web)", || {
        run(
            "cargo",
            &[
                "clippy",
                "-p",
                "idlab-web",
                "--target",
                "wasm32-unknown-unknown",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ],
        )
    })?;
    stage(t, "native tests", || run("cargo", &["test", "--workspace"]))?;
    // The proof that the core is no_std: a target that has no std at all.
    stage(t, "no_std build (thumbv7em)", || {
        run(
            "cargo",
            &[
                "build",
                "-p",
                "idlab-core",
                "--no-default-features",
                "--features",
                "serde",
                "--target",
                "thumbv7em-none-eabihf",
            ],
        )
    })?;
    stage(t, "core build (wasm32)", || {
        run(
            "cargo",
            &[
                "build",
                "-p",
                "idlab-core",
                "--target",
                "wasm32-unknown-unknown",
            ],
        )
    })?;
    stage(t, "browser tests", web::web_tests)?;
    stage(t, "release dist/", web::build)?;
    // The served dist/ must reach its first frame on both backends, without the error banner;
    // the pictures stay in artifacts/ (CI uploads them).
    for backend in ["webgl2", "webgpu"] {
        let name = if backend == "webgl2" {
            "screenshot (WebGL2)"
        } else {
            "screenshot (WebGPU)"
        };
        stage(t, name, || {
            web::shoot(backend, &web::screenshot_path(backend)).map(|_| ())
        })?;
    }
    Ok(())
}

/// `cargo xtask bench [--native|--page] [--no-build] [filter]`: the core's benchmarks (ns
/// per call; a filter keeps the rows whose name contains it, and skips the page), then the
/// page's budgets from a release `dist/` in headless Chromium.
fn bench(extra: &[String]) -> Result<(), ()> {
    let (mut native, mut page, mut build_first) = (true, true, true);
    let mut filter = Vec::new();
    for a in extra {
        match a.as_str() {
            "--native" => page = false,
            "--page" => native = false,
            "--no-build" => build_first = false,
            other => filter.push(other),
        }
    }
    if native {
        let mut args = vec!["bench", "-p", "idlab-core", "--bench", "dynamics"];
        if !filter.is_empty() {
            args.push("--");
            args.extend(filter.iter().copied());
        }
        run("cargo", &args)?;
    }
    if page && filter.is_empty() {
        web::bench_page(build_first)?;
    }
    Ok(())
}
