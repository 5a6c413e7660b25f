//! `cargo xtask screenshot`: the served `dist/` in headless Chromium, as a PNG, with the time
//! to its first frame.

use std::path::{Path, PathBuf};

use crate::page::{build, AFTER_FIRST_FRAME};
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
            loaded_after_first_frame(&browser, first_frame_ms)?;
            Ok(first_frame_ms)
        }
        PageStart::Error(msg) => {
            eprintln!("xtask: screenshot: the page shows its error banner: {msg}");
            Err(())
        }
    }
}

/// The size budget counts only what loads before the first frame, leaving out
/// [`AFTER_FIRST_FRAME`]: checks, from the browser's resource timing (ms since navigation,
/// as `first_frame_ms`), that the editor's and KaTeX's bundles are fetched, and that each of
/// those files fetched was requested after the first frame.
fn loaded_after_first_frame(browser: &Browser, first_frame_ms: f64) -> Result<(), ()> {
    let mut seen = Vec::new();
    for _ in 0..150 {
        let list = browser.run(
            "return performance.getEntriesByType('resource')\
             .map(e => new URL(e.name).pathname + ' ' + e.startTime).join('\\n');",
        )?;
        seen = parse_resources(&list);
        let fetched = |f: &str| seen.iter().any(|(p, _)| p.ends_with(f));
        if fetched("js/editor.js") && fetched("js/math.js") {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let mut ok = true;
    for file in AFTER_FIRST_FRAME {
        let starts: Vec<f64> = seen
            .iter()
            .filter(|(p, _)| p.ends_with(&format!("/{file}")))
            .map(|&(_, t)| t)
            .collect();
        if starts.is_empty() && file.ends_with(".js") {
            eprintln!("xtask: screenshot: the page never fetched {file}");
            ok = false;
        }
        // The first frame is marked in whole ms.
        for t in starts {
            if t + 1.0 < first_frame_ms {
                eprintln!(
                    "xtask: screenshot: {file} was fetched at {t:.0} ms, before the first frame at {first_frame_ms} ms: it belongs in the page's size budget"
                );
                ok = false;
            } else {
                eprintln!("xtask: {file} fetched at {t:.0} ms, after the first frame");
            }
        }
    }
    ok.then_some(()).ok_or(())
}

/// `path start_ms` lines (the script of [`loaded_after_first_frame`]) as pairs.
fn parse_resources(list: &str) -> Vec<(String, f64)> {
    list.lines()
        .filter_map(|l| {
            let (path, t) = l.rsplit_once(' ')?;
            Some((path.to_string(), t.parse().ok()?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_lines_parse_to_paths_and_times() {
        let r = parse_resources("/js/editor.js 812.5\n/a b.js 3\nbad\n/x.js nan?");
        assert_eq!(
            r,
            vec![
                ("/js/editor.js".to_string(), 812.5),
                ("/a b.js".to_string(), 3.0)
            ]
        );
    }

    #[test]
    fn screenshots_go_to_artifacts_by_backend() {
        let p = screenshot_path("webgpu");
        assert!(p.ends_with("artifacts/page-webgpu.png"), "{}", p.display());
        assert_eq!(p.parent().and_then(Path::parent), Some(root().as_path()));
    }
}
