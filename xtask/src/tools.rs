//! The installers: `setup` (rust targets and components) and `setup-web` (the page's tools,
//! each checked before it is installed).
//!
//! Offline machines reach only the package registries, so every tool comes from one:
//! rustup, crates.io (wasm-bindgen-cli, trunk, wasm-pack, mdbook), npm (binaryen's wasm-opt, and the
//! page's JavaScript through `web/package-lock.json`, [`crate::js`]) and Debian (chromium,
//! chromium-driver).

use std::path::{Path, PathBuf};

use crate::{output, root, run};

/// Rust targets the tests build for: the page's and a bare-metal one that proves `no_std`.
const TARGETS: [&str; 2] = ["wasm32-unknown-unknown", "thumbv7em-none-eabihf"];
/// Trunk: 0.22 needs a newer rustc than this workspace's toolchain.
const TRUNK_VERSION: &str = "0.21.14";
/// mdBook, which builds the book (`cargo xtask docs`): about 8 min to `cargo install` on 2
/// cores.
pub const MDBOOK_VERSION: &str = "0.5.4";
/// binaryen from npm (Debian's 108 is too old for wasm-bindgen's output); Trunk.toml pins
/// `wasm_opt = "version_132"` to match.
const BINARYEN_VERSION: &str = "132.0.0";
/// Where the npm binaryen lives, under the workspace's target dir.
const BINARYEN_DIR: &str = "target/tools/binaryen";
/// Debian's Chromium.
pub const CHROMIUM: &str = "/usr/bin/chromium";
/// Debian's chromedriver (Chromium's WebDriver).
pub const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// Installs the rust targets and components the tests need, when missing.
pub fn setup() -> Result<(), ()> {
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

/// The version of `package` a Cargo.lock text pins (the first, if several).
fn locked_version_in(lock: &str, package: &str) -> Option<String> {
    let lock: toml::Table = lock.parse().ok()?;
    lock.get("package")?
        .as_array()?
        .iter()
        .find(|p| p.get("name").and_then(toml::Value::as_str) == Some(package))?
        .get("version")?
        .as_str()
        .map(str::to_string)
}

/// The wasm-bindgen version the lock file pins; the CLI must match it exactly.
fn locked_version(package: &str) -> Option<String> {
    let lock = std::fs::read_to_string(root().join("Cargo.lock")).ok()?;
    locked_version_in(&lock, package)
}

/// The version word of a tool's `--version` text: its second word, without a leading `v`
/// (`trunk 0.21.14` -> `0.21.14`, `mdbook v0.5.4` -> `0.5.4`).
fn version_word(text: &str) -> Option<String> {
    let word = text.split_whitespace().nth(1)?;
    Some(word.strip_prefix('v').unwrap_or(word).to_string())
}

/// The version a tool prints for `--version`, if it runs.
fn tool_version(program: &str) -> Option<String> {
    version_word(&output(program, &["--version"])?)
}

/// `cargo install` of an exact version, first with the crate's own lock file; if that does
/// not resolve (the registry here lacks a few locked versions, e.g. webpki-roots 1.0.11 for
/// wasm-bindgen-cli 0.2.130), once more resolving afresh.
fn cargo_install(krate: &str, version: Option<&str>) -> Result<(), ()> {
    cargo_install_with(krate, version, &[])
}

/// [`cargo_install`] with `extra` arguments (features) after the crate's name and version.
fn cargo_install_with(krate: &str, version: Option<&str>, extra: &[&str]) -> Result<(), ()> {
    let mut args = vec!["install", krate];
    if let Some(v) = version {
        args.extend(["--version", v]);
    }
    args.extend(extra);
    let mut locked = args.clone();
    locked.push("--locked");
    if run("cargo", &locked).is_ok() {
        return Ok(());
    }
    eprintln!(
        "xtask: `cargo install {krate} --locked` failed; retrying without the crate's lock file"
    );
    run("cargo", &args)
}

fn ensure_wasm_target() -> Result<(), ()> {
    let installed = output("rustup", &["target", "list", "--installed"]).unwrap_or_default();
    if installed
        .lines()
        .any(|l| l.trim() == "wasm32-unknown-unknown")
    {
        return Ok(());
    }
    run("rustup", &["target", "add", "wasm32-unknown-unknown"])
}

fn ensure_wasm_bindgen() -> Result<(), ()> {
    let Some(want) = locked_version("wasm-bindgen") else {
        eprintln!("xtask: no wasm-bindgen in Cargo.lock; run `cargo generate-lockfile`");
        return Err(());
    };
    match tool_version("wasm-bindgen") {
        Some(v) if v == want => Ok(()),
        have => {
            eprintln!(
                "xtask: wasm-bindgen CLI {} found, {want} needed",
                have.as_deref().unwrap_or("not")
            );
            cargo_install("wasm-bindgen-cli", Some(&want))
        }
    }
}

fn ensure_trunk() -> Result<(), ()> {
    if tool_version("trunk").as_deref() == Some(TRUNK_VERSION) {
        return Ok(());
    }
    cargo_install("trunk", Some(TRUNK_VERSION))
}

/// mdBook at [`MDBOOK_VERSION`], installed from crates.io unless that version is on PATH.
pub fn ensure_mdbook() -> Result<(), ()> {
    match tool_version("mdbook") {
        Some(v) if v == MDBOOK_VERSION => Ok(()),
        have => {
            eprintln!(
                "xtask: mdbook {} found, {MDBOOK_VERSION} needed",
                have.as_deref().unwrap_or("not")
            );
            // The book is only built here: without mdBook's `serve` and `watch` (a web server
            // and a file watcher: tokio, axum, notify) it builds in far less time.
            cargo_install_with(
                "mdbook",
                Some(MDBOOK_VERSION),
                &["--no-default-features", "--features", "search"],
            )
        }
    }
}

fn ensure_wasm_pack() -> Result<(), ()> {
    if tool_version("wasm-pack").is_some() {
        return Ok(());
    }
    // crates.io's wasm-pack (the npm package downloads a binary, which fails offline).
    cargo_install("wasm-pack", None)
}

/// The npm binaryen's bin directory (holding wasm-opt).
fn binaryen_bin() -> PathBuf {
    root().join(BINARYEN_DIR).join("node_modules").join(".bin")
}

fn ensure_binaryen() -> Result<(), ()> {
    let wasm_opt = binaryen_bin().join("wasm-opt");
    let major = BINARYEN_VERSION
        .split('.')
        .next()
        .unwrap_or(BINARYEN_VERSION);
    let have = output(&wasm_opt.to_string_lossy(), &["--version"]).unwrap_or_default();
    if have.contains(&format!("version {major}")) {
        return Ok(());
    }
    ensure_npm()?;
    let dir = root().join(BINARYEN_DIR);
    if std::fs::create_dir_all(&dir).is_err() {
        eprintln!("xtask: cannot create {}", dir.display());
        return Err(());
    }
    let package = format!("binaryen@{BINARYEN_VERSION}");
    run(
        "npm",
        &[
            "install",
            "--prefix",
            &dir.to_string_lossy(),
            "--no-audit",
            "--no-fund",
            &package,
        ],
    )
    .inspect_err(|()| {
        eprintln!("xtask: wasm-opt comes from npm; install node and npm (`apt-get install npm`)")
    })
}

/// npm (for binaryen's wasm-opt and the page's JavaScript), Debian's if missing.
pub fn ensure_npm() -> Result<(), ()> {
    if output("npm", &["--version"]).is_some() {
        return Ok(());
    }
    eprintln!("xtask: npm not found (wasm-opt and the page's JavaScript come from npm); installing Debian's npm");
    apt_install(&["npm"], false)
}

fn is_root() -> bool {
    output("id", &["-u"]).is_some_and(|u| u.trim() == "0")
}

/// `apt-get update` then `apt-get install -y packages` (through sudo unless root), with the
/// packages' recommendations or without.
fn apt_install(packages: &[&str], recommends: bool) -> Result<(), ()> {
    let apt = |args: &[&str]| {
        if is_root() {
            run("apt-get", args)
        } else {
            let mut with = vec!["apt-get"];
            with.extend_from_slice(args);
            run("sudo", &with)
        }
    };
    apt(&["update"])?;
    let mut args = vec!["install", "-y"];
    if !recommends {
        args.push("--no-install-recommends");
    }
    args.extend_from_slice(packages);
    apt(&args)
}

/// Debian's chromium and chromium-driver, when /usr/bin/chromium is missing.
pub fn ensure_chromium() -> Result<(), ()> {
    if Path::new(CHROMIUM).exists() && Path::new(CHROMEDRIVER).exists() {
        return Ok(());
    }
    // With recommendations: fonts-liberation for the page's text in screenshots.
    apt_install(&["chromium", "chromium-driver"], true)
}

/// Debian's Firefox ESR (for the Firefox stage, [`crate::firefox_check`]).
pub const FIREFOX: &str = "/usr/bin/firefox-esr";
/// geckodriver (Firefox's WebDriver) from crates.io; Debian has none.
const GECKODRIVER_VERSION: &str = "0.37.1";

/// Firefox ESR and Xvfb (Debian's; Firefox's own headless mode finds no GL driver on a
/// machine without a display, so it runs in a virtual X server), and geckodriver at
/// [`GECKODRIVER_VERSION`] from crates.io (`cargo install`, about 4 min once); each only
/// when missing. Returns geckodriver's path.
pub fn ensure_firefox() -> Result<PathBuf, ()> {
    if !(Path::new(FIREFOX).exists() && Path::new("/usr/bin/xvfb-run").exists()) {
        apt_install(&["firefox-esr", "xvfb", "xauth"], false)?;
    }
    let cargo_bin = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .unwrap_or_else(|| PathBuf::from(".cargo"))
        .join("bin")
        .join("geckodriver");
    let have = output(&cargo_bin.to_string_lossy(), &["--version"]).unwrap_or_default();
    if !have.starts_with(&format!("geckodriver {GECKODRIVER_VERSION}")) {
        cargo_install("geckodriver", Some(GECKODRIVER_VERSION))?;
    }
    Ok(cargo_bin)
}

/// Everything the page's build needs (wasm target, wasm-bindgen CLI at the locked version,
/// Trunk, wasm-opt, the page's npm packages); with `browser`, also wasm-pack and Chromium for
/// the browser tests, and mdBook for the book.
pub fn setup_web(browser: bool) -> Result<(), ()> {
    ensure_wasm_target()?;
    ensure_wasm_bindgen()?;
    ensure_trunk()?;
    ensure_binaryen()?;
    crate::js::install()?;
    if browser {
        ensure_wasm_pack()?;
        ensure_chromium()?;
        ensure_mdbook()?;
    }
    Ok(())
}

/// PATH with the npm binaryen first, so Trunk finds wasm-opt 132 rather than Debian's.
pub fn path_with_binaryen() -> String {
    let old = std::env::var("PATH").unwrap_or_default();
    format!("{}:{old}", binaryen_bin().display())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_locked_version_is_read_from_the_lock_file() {
        let lock = r#"
version = 4

[[package]]
name = "wasm-bindgen"
version = "0.2.130"
source = "registry+https://github.com/rust-lang/crates.io-index"

[[package]]
name = "wasm-bindgen-futures"
version = "0.4.80"
"#;
        assert_eq!(
            locked_version_in(lock, "wasm-bindgen").as_deref(),
            Some("0.2.130")
        );
        assert_eq!(
            locked_version_in(lock, "wasm-bindgen-futures").as_deref(),
            Some("0.4.80")
        );
        assert_eq!(locked_version_in(lock, "trunk"), None);
    }

    #[test]
    fn the_workspace_lock_pins_the_wasm_bindgen_the_workspace_asks_for() {
        // Cargo.toml pins wasm-bindgen exactly (`=X`); the lock, from which the CLI's version
        // is read, must hold that X, or the CLI installed would not match the crate.
        let manifest: toml::Table = std::fs::read_to_string(root().join("Cargo.toml"))
            .expect("Cargo.toml")
            .parse()
            .expect("Cargo.toml is TOML");
        let asked = manifest["workspace"]["dependencies"]["wasm-bindgen"]
            .as_str()
            .expect("wasm-bindgen = \"=X\" in [workspace.dependencies]");
        let exact = asked.strip_prefix('=').expect("an exact pin, `=X`");
        assert_eq!(locked_version("wasm-bindgen").as_deref(), Some(exact));
    }

    #[test]
    fn a_tools_version_is_its_second_word_without_a_v() {
        assert_eq!(version_word("trunk 0.21.14").as_deref(), Some("0.21.14"));
        assert_eq!(version_word("mdbook v0.5.4\n").as_deref(), Some("0.5.4"));
        assert_eq!(
            version_word("wasm-bindgen 0.2.130 (abc)").as_deref(),
            Some("0.2.130")
        );
        assert_eq!(version_word("mdbook"), None);
    }
}
