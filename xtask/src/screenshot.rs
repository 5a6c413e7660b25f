//! `cargo xtask screenshot`: the served `dist/` in headless Chromium, as a PNG, with the time
//! to its first frame.

use std::path::{Path, PathBuf};

use crate::page::build;
use crate::root;
use crate::webdriver::{Browser, PageStart};

/// `cargo xtask screenshot [--backend webgl2|webgpu] [--out FILE] [--no-build]`: builds
/// `dist/`, then [`shoot`]s it.
pub fn screenshot(args: &[String]) -> Result<(), ()> {
    let mut backend = String::from("webgl2");
    let mut out = None;
    let mut build_first = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match (a.as_str(), it.clone().next()) {
            ("--backend", Some(b)) => {
                backend = b.clone();
                it.next();
            }
            ("--out", Some(o)) => {
                out = Some(PathBuf::from(o));
                it.next();
            }
            ("--no-build", _) => build_first = false,
            (other, _) => {
                eprintln!("xtask: screenshot: bad option `{other}` (--backend webgl2|webgpu, --out FILE, --no-build)");
                return Err(());
            }
        }
    }
    let out = out.unwrap_or_else(|| screenshot_path(&backend));
    if build_first {
        build()?;
    }
    shoot(&backend, &out).map(|_| ())
}

/// Where the screenshot of `backend` goes by default: `artifacts/page-<backend>.png`.
pub fn screenshot_path(backend: &str) -> PathBuf {
    root().join("artifacts").join(format!("page-{backend}.png"))
}

/// Opens the served `dist/` on `backend` (`webgl2` or `webgpu`) in headless Chromium, waits
/// for the first rendered frame, prints the time to it and saves a PNG to `out`. Fails if the
/// page shows its error banner (the PNG, showing it, is still written), draws no frame within
/// a minute, or starts on another backend than asked. Returns the ms to the first frame.
pub fn shoot(backend: &str, out: &Path) -> Result<f64, ()> {
    let browser = Browser::start()?;
    browser.open(&format!("?backend={backend}"))?;
    let start = browser.wait_for_start()?;
    // A few more frames so that the canvas has been presented.
    std::thread::sleep(std::time::Duration::from_millis(300));
    // The page runs under its strict Content-Security-Policy without a single violation.
    browser.no_csp_violation(&format!("screenshot on {backend}"))?;
    let bytes = browser.screenshot(out)?;
    eprintln!("xtask: wrote {} ({bytes} bytes)", out.display());
    match start {
        PageStart::Ready {
            backend: shown,
            first_frame_ms,
        } => {
            eprintln!(
                "xtask: first frame on {shown} after {first_frame_ms} ms from navigation start"
            );
            if !shown.eq_ignore_ascii_case(backend) {
                eprintln!("xtask: screenshot: asked for {backend}, the page runs {shown}");
                return Err(());
            }
            Ok(first_frame_ms)
        }
        PageStart::Error(msg) => {
            eprintln!("xtask: screenshot: the page shows its error banner: {msg}");
            Err(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screenshots_go_to_artifacts_by_backend() {
        let p = screenshot_path("webgpu");
        assert!(p.ends_with("artifacts/page-webgpu.png"), "{}", p.display());
        assert_eq!(p.parent().and_then(Path::parent), Some(root().as_path()));
    }
}
