//! `cargo xtask js`: the page's JavaScript from npm, bundled offline at build time.
//!
//! The packages are pinned in `web/package.json` and `web/package-lock.json` and installed
//! by `npm ci` into `web/node_modules/` (out of git), once per version of the lock file. Every
//! `*.js` file directly in `web/js/` is an entry: esbuild bundles each (its imports included,
//! minified, ES module) into `target/js/` under the same name, and Trunk copies that folder to
//! `dist/js/` (`<link data-trunk rel="copy-dir">` in `web/index.html`). The page imports a
//! bundle by its name (`crates/web/src/bundle.rs`), so adding a library is: add the package,
//! write its entry, import it from the page.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::page::fnv1a;
use crate::root;
use crate::tools::ensure_npm;

/// The npm project: package.json, package-lock.json and node_modules/.
const PROJECT: &str = "web";
/// The entries, one bundle each.
const ENTRIES: &str = "web/js";
/// Where the bundles go (Trunk copies it into `dist/js/`).
const OUT: &str = "target/js";
/// In node_modules: the hash of the lock file it was installed from.
const STAMP: &str = ".idlab-lock-hash";

/// The bundles' folder.
pub fn out_dir() -> PathBuf {
    root().join(OUT)
}

/// The `*.js` files directly in `dir`, sorted by name.
pub fn entry_files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "js"))
        .collect();
    files.sort();
    files
}

/// esbuild's arguments for bundling `entries` into `out`: each entry with what it imports,
/// minified, as an ES module (the page imports it), license comments kept at the end.
pub fn esbuild_args(entries: &[PathBuf], out: &Path) -> Vec<String> {
    let mut args: Vec<String> = entries
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    args.extend(
        [
            "--bundle",
            "--minify",
            "--format=esm",
            "--target=es2020",
            "--legal-comments=eof",
            "--log-level=warning",
        ]
        .map(String::from),
    );
    args.push(format!("--outdir={}", out.display()));
    args
}

/// The stamp an install from `lock` leaves: the lock file's hash.
pub fn lock_stamp(lock: &[u8]) -> String {
    format!("{:016x}", fnv1a(lock))
}

fn esbuild_bin(project: &Path) -> PathBuf {
    project.join("node_modules").join(".bin").join("esbuild")
}

/// `npm ci` in `web/` unless node_modules was installed from this very lock file (and has
/// esbuild). `--prefer-offline`: npm's cache first, the registry only for what it lacks.
pub fn install() -> Result<(), ()> {
    let project = root().join(PROJECT);
    let lock = std::fs::read(project.join("package-lock.json"))
        .map_err(|e| eprintln!("xtask: js: read web/package-lock.json: {e}"))?;
    let stamp = lock_stamp(&lock);
    let stamp_file = project.join("node_modules").join(STAMP);
    let have = std::fs::read_to_string(&stamp_file).unwrap_or_default();
    if have.trim() == stamp && esbuild_bin(&project).exists() {
        return Ok(());
    }
    ensure_npm()?;
    let args = ["ci", "--prefer-offline", "--no-audit", "--no-fund"];
    eprintln!("xtask: (in web/) $ npm {}", args.join(" "));
    match Command::new("npm")
        .args(args)
        .current_dir(&project)
        .status()
    {
        Ok(s) if s.success() => {}
        other => {
            eprintln!("xtask: js: npm ci failed ({other:?})");
            return Err(());
        }
    }
    std::fs::write(&stamp_file, stamp)
        .map_err(|e| eprintln!("xtask: js: write {}: {e}", stamp_file.display()))
}

/// `cargo xtask js`: installs the packages if needed, then bundles every entry of `web/js/`
/// into `target/js/` (emptied first, so a removed entry leaves no stale bundle).
pub fn bundle() -> Result<(), ()> {
    install()?;
    let entries = entry_files(&root().join(ENTRIES));
    let out = out_dir();
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out)
        .map_err(|e| eprintln!("xtask: js: create {}: {e}", out.display()))?;
    if entries.is_empty() {
        eprintln!("xtask: js: no entries in {ENTRIES}");
        return Ok(());
    }
    // The formulas' MathML, which `web/js/math.js` imports, and their font
    // (xtask/src/math_prerender.rs).
    crate::math_prerender::write(&out)?;
    let args = esbuild_args(&entries, &out);
    let esbuild = esbuild_bin(&root().join(PROJECT));
    eprintln!("xtask: $ {} {}", esbuild.display(), args.join(" "));
    match Command::new(&esbuild).args(&args).status() {
        Ok(s) if s.success() => {}
        other => {
            eprintln!("xtask: js: esbuild failed ({other:?})");
            return Err(());
        }
    }
    // Each bundle, and the stylesheet esbuild writes beside an entry that imports CSS.
    let mut outputs: Vec<PathBuf> = std::fs::read_dir(&out)
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    outputs.sort();
    for path in &outputs {
        let raw = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        let gz = std::fs::File::open(path)
            .and_then(crate::page::gzip_len)
            .unwrap_or(0);
        eprintln!(
            "xtask: js: {}: {:.1} KB raw, {:.1} KB gzipped",
            path.display(),
            raw as f64 / 1000.0,
            gz as f64 / 1000.0
        );
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn every_js_file_directly_in_the_folder_is_an_entry_in_name_order() {
        let dir = std::env::temp_dir().join(format!("idlab-xtask-js-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("lib")).unwrap();
        for name in ["zeta.js", "alpha.js", "notes.md", "lib/helper.js"] {
            std::fs::write(dir.join(name), "export {};").unwrap();
        }
        let entries = entry_files(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        let names: Vec<_> = entries
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["alpha.js", "zeta.js"]);
        assert!(entry_files(Path::new("/no/such/dir")).is_empty());
    }

    #[test]
    fn esbuild_bundles_each_entry_as_a_minified_module_into_the_out_dir() {
        let entries = [PathBuf::from("web/js/a.js"), PathBuf::from("web/js/b.js")];
        let args = esbuild_args(&entries, Path::new("target/js"));
        assert_eq!(&args[..2], ["web/js/a.js", "web/js/b.js"]);
        for flag in ["--bundle", "--minify", "--format=esm", "--outdir=target/js"] {
            assert!(args.iter().any(|a| a == flag), "{flag} in {args:?}");
        }
    }

    #[test]
    fn the_stamp_changes_with_the_lock_file() {
        assert_eq!(lock_stamp(b"{}"), lock_stamp(b"{}"));
        assert_ne!(lock_stamp(b"{}"), lock_stamp(b"{ }"));
        assert_eq!(lock_stamp(b"").len(), 16);
    }

    #[test]
    fn the_workspace_has_a_locked_npm_project_and_at_least_one_entry() {
        let project = root().join(PROJECT);
        let lock = std::fs::read_to_string(project.join("package-lock.json")).unwrap();
        let lock: serde_json::Value = serde_json::from_str(&lock).unwrap();
        // esbuild is pinned in the lock (its Linux binary arrives inside the package).
        assert!(lock["packages"]["node_modules/esbuild"]["version"].is_string());
        assert!(!entry_files(&root().join(ENTRIES)).is_empty());
    }
}
