//! `cargo xtask`: idlab's one task runner.
//!
//! - `setup`: installs what the other tasks need (rust targets and components).
//! - `test`: what CI runs: format, clippy, every native test, the no_std and wasm builds.
//! - `bench`: the benchmarks, printing ns per call.
//! - `setup-web`: installs the page's tools (wasm target, wasm-bindgen CLI, Trunk, wasm-opt,
//!   wasm-pack, Chromium), each checked first.
//! - `build`: the page's release `dist/` (relative paths: works from any sub-path).
//! - `serve [--port N] [--no-build]`: builds `dist/` and serves it on 127.0.0.1.
//! - `test-web`: the browser tests (headless Chromium, WebGL2 and WebGPU).
//! - `screenshot [--backend webgl2|webgpu]`: the served page in headless Chromium, as a PNG in
//!   `artifacts/`, with the time to the first frame.

use std::process::{Command, ExitCode};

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
                "usage: cargo xtask <setup|setup-web|test|test-web|bench|build|serve|screenshot>"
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

/// Everything CI checks, in order of cost.
fn test() -> Result<(), ()> {
    run("cargo", &["fmt", "--all", "--check"])?;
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
    )?;
    run("cargo", &["test", "--workspace"])?;
    // The proof that the core is no_std: a target that has no std at all.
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
    )?;
    run(
        "cargo",
        &[
            "build",
            "-p",
            "idlab-core",
            "--target",
            "wasm32-unknown-unknown",
        ],
    )?;
    eprintln!("xtask: all checks passed");
    Ok(())
}

/// The benchmarks, printing ns per call (`cargo xtask bench [filter]`).
fn bench(extra: &[String]) -> Result<(), ()> {
    let mut args = vec!["bench", "-p", "idlab-core", "--bench", "dynamics"];
    if !extra.is_empty() {
        args.push("--");
        args.extend(extra.iter().map(String::as_str));
    }
    run("cargo", &args)
}
