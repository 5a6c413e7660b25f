//! `cargo xtask test-web`: the browser tests of crates/web (wasm-bindgen-test under wasm-pack).

use std::process::Command;

use crate::root;
use crate::tools::{setup_web, CHROMEDRIVER};

/// The browser tests of crates/web in headless Chromium, on WebGL2 and WebGPU
/// (crates/web/webdriver.json adds `--enable-unsafe-webgpu`). wasm-pack runs offline with
/// Debian's chromedriver and the installed wasm-bindgen CLI (its "failed to get wasm-pack
/// version" warning is harmless).
pub fn web_tests() -> Result<(), ()> {
    setup_web(true)?;
    let args = [
        "test",
        "--headless",
        "--chrome",
        "--chromedriver",
        CHROMEDRIVER,
        "--mode",
        "no-install",
        "crates/web",
    ];
    eprintln!("xtask: $ wasm-pack {}", args.join(" "));
    let status = Command::new("wasm-pack")
        .args(args)
        .current_dir(root())
        .env("WASM_BINDGEN_TEST_TIMEOUT", "120")
        .status();
    match status {
        Ok(s) if s.success() => Ok(()),
        other => {
            eprintln!("xtask: browser tests failed ({other:?})");
            Err(())
        }
    }
}
