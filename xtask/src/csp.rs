//! The page's strict Content-Security-Policy, proven both ways: the built `dist/` starts under
//! it with no violation (checked by every screenshot stage), and a copy of `dist/` with an
//! inline script planted in it gets that script blocked and reported (this check), so the
//! policy is really in force and the collector really sees violations.

use std::path::{Path, PathBuf};

use crate::page::built_dist;
use crate::webdriver::Browser;

/// What the planted script would do if it ran.
const PLANTED: &str = "<script>document.documentElement.dataset.planted = 'ran';</script>";

/// `cargo xtask test`'s CSP stage: plants an inline script in a copy of `dist/` and expects
/// the browser to refuse it, report it, and start the page all the same.
pub fn planted_inline_script_is_blocked() -> Result<(), ()> {
    let dist = built_dist()?;
    let copy = crate::root().join("target").join("csp-check");
    copy_dir(&dist, &copy).map_err(|e| eprintln!("xtask: csp: copy dist/: {e}"))?;
    let index = copy.join("index.html");
    let html = std::fs::read_to_string(&index).map_err(|e| eprintln!("xtask: csp: {e}"))?;
    let planted = plant(&html).ok_or_else(|| eprintln!("xtask: csp: index.html has no </head>"))?;
    std::fs::write(&index, planted).map_err(|e| eprintln!("xtask: csp: {e}"))?;
    let browser = Browser::serving(copy)?;
    browser.open("?backend=webgl2")?;
    let start = browser.wait_for_start()?;
    let ran = browser.run("return document.documentElement.dataset.planted || 'blocked';")?;
    let violations = browser.csp_violations()?;
    eprintln!("xtask: csp: planted inline script {ran}; violations {violations:?}; page {start:?}");
    if ran != "blocked" {
        eprintln!("xtask: csp: the planted inline script ran: the policy is not in force");
        return Err(());
    }
    if !violations.iter().any(|v| v.starts_with("script-src")) {
        eprintln!("xtask: csp: the planted script was not reported as a script-src violation");
        return Err(());
    }
    Ok(())
}

/// The page with an inline script planted at the end of its head.
fn plant(html: &str) -> Option<String> {
    let at = html.find("</head>")?;
    Some(format!("{}{PLANTED}{}", &html[..at], &html[at..]))
}

/// Copies `from` into a fresh `to`, sub-folders included (`js/`, wasm-bindgen's `snippets/`:
/// without them the page cannot start).
fn copy_dir(from: &Path, to: &PathBuf) -> std::io::Result<()> {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let kind = entry.file_type()?;
        if kind.is_file() {
            std::fs::copy(entry.path(), to.join(entry.file_name()))?;
        } else if kind.is_dir() {
            copy_dir(&entry.path(), &to.join(entry.file_name()))?;
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_copy_takes_the_sub_folders_too() {
        let base = std::env::temp_dir().join(format!("idlab-xtask-csp-{}", std::process::id()));
        let (from, to) = (base.join("from"), base.join("to"));
        std::fs::create_dir_all(from.join("snippets").join("a")).unwrap();
        std::fs::write(from.join("index.html"), "x").unwrap();
        std::fs::write(from.join("snippets").join("a").join("inline0.js"), "y").unwrap();
        copy_dir(&from, &to).unwrap();
        let copied = std::fs::read_to_string(to.join("snippets").join("a").join("inline0.js"));
        let _ = std::fs::remove_dir_all(&base);
        assert_eq!(copied.unwrap(), "y");
    }

    #[test]
    fn the_planted_script_goes_at_the_end_of_the_head() {
        let html = "<html><head><title>t</title></head><body></body></html>";
        let planted = plant(html).unwrap();
        assert!(planted.contains(&format!("{PLANTED}</head>")));
        assert_eq!(plant("<body></body>"), None);
    }
}
