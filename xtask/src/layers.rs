//! `cargo xtask layers`: the core's layer folders depend only downwards, every crate's modules
//! (the core's, the script engine's, the page's) form no import circle and name nothing above
//! their floor ([`modules`]), and the crates depend only along the allowed arrows.
//!
//! A file under layer L (`crates/core/src/L/..`, or the root file `L.rs`) may name `crate::X`
//! (in `use` items and paths in code, and through `super::`s that leave its folder) only when
//! X is L itself, a lower layer, or `math`. Naming a root re-export (`crate::Robot`,
//! `crate::dynamics`) from a layer hides the arrow, so it is a violation too. Exempt: lib.rs
//! (the facade), comments (doc comments and their intra-doc links included), string
//! literals, `#[cfg(test)] mod .. { }` blocks and `crates/core/tests`. A test module in a
//! file of its own (`#[cfg(test)] mod tests;`) obeys the rule like any file. A root file or
//! folder outside [`LAYERS`] is reported as a note, not a failure.
//!
//! The crates: each workspace member's `[dependencies]` and `[build-dependencies]` (also
//! under `[target.'cfg(..)']`, renamed ones by their `package`) may not hold the crates
//! [`FORBIDDEN_ARROWS`] lists; `[dev-dependencies]` are tests, so exempt.

use std::path::{Path, PathBuf};

mod graph;
mod lex;
mod modules;

/// The core's layers, lowest first: a file of one may name only its own layer and those
/// above it in this table (ARCHITECTURE.md quotes it).
pub const LAYERS: [(&str, &str); 7] = [
    (
        "math",
        "math.rs, a root file: float shims, usable by every layer",
    ),
    ("model", "robot, workspace, presets, robot files, errors"),
    (
        "algorithm",
        "kinematics, crba, rnea, ... one per file, scara IK",
    ),
    ("reference", "trajectories"),
    ("control", "controllers (use reference's ReferenceSample)"),
    (
        "sim",
        "the session: time stepping, log, friction, pen, metrics",
    ),
    ("lab", "the SimTwo sheet, with lab/scenario/"),
];

/// The crate arrows that may not exist: a crate (`*`: every crate) and what it may not
/// depend on.
pub const FORBIDDEN_ARROWS: [(&str, &[&str]); 5] = [
    (
        "idlab-render",
        &["idlab-core", "idlab-script", "idlab-web", "idlab-cli"],
    ),
    (
        "idlab-core",
        &["idlab-render", "idlab-script", "idlab-web", "idlab-cli"],
    ),
    ("idlab-script", &["idlab-render", "idlab-web", "idlab-cli"]),
    ("idlab-cli", &["idlab-web", "idlab-render"]),
    ("*", &["idlab-web", "idlab-cli"]),
];

/// The core's sources, under the workspace root.
const CORE_SRC: &str = "crates/core/src";

/// What the check found.
#[derive(Debug, Default)]
pub struct Report {
    /// Files read: the layers' sources and the members' Cargo.toml.
    pub checked: usize,
    /// `layers: note: ..` lines (not failures).
    pub notes: Vec<String>,
    /// `path:line: ..` lines (failures).
    pub violations: Vec<String>,
}

/// `cargo xtask layers`: prints the notes and violations; Err if there is any violation.
pub fn layers() -> Result<(), ()> {
    let report = check(&crate::root());
    for line in report.notes.iter().chain(&report.violations) {
        println!("{line}");
    }
    match report.violations.len() {
        0 => {
            println!("layers: {} files checked, no violations", report.checked);
            Ok(())
        }
        n => {
            println!("layers: {} files checked, {n} violations", report.checked);
            Err(())
        }
    }
}

/// Checks the core's sources and the crates' arrows of the workspace at `root`.
pub fn check(root: &Path) -> Report {
    let mut report = Report::default();
    check_sources(root, &mut report);
    modules::check(root, &mut report);
    check_manifests(root, &mut report);
    report
}

/// Every .rs file under `dir`, sorted.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

fn layer_index(name: &str) -> Option<usize> {
    LAYERS.iter().position(|(layer, _)| *layer == name)
}

fn check_sources(root: &Path, report: &mut Report) {
    let src = root.join(CORE_SRC);
    let mut files = Vec::new();
    if let Err(e) = rust_files(&src, &mut files) {
        report
            .violations
            .push(format!("{CORE_SRC}: cannot read: {e}"));
        return;
    }
    // Root modules that are in no layer (before the regroup): named from a layer, a note.
    let unlayered = |name: &str| {
        name != "lib"
            && layer_index(name).is_none()
            && (src.join(format!("{name}.rs")).is_file() || src.join(name).is_dir())
    };
    for path in files {
        let rel = path.strip_prefix(&src).unwrap_or(&path);
        let shown = Path::new(CORE_SRC).join(rel).display().to_string();
        let parts: Vec<String> = rel
            .iter()
            .map(|p| p.to_string_lossy().into_owned())
            .collect();
        if parts == ["lib.rs"] {
            continue;
        }
        let top = parts[0].trim_end_matches(".rs");
        let Some(own) = layer_index(top) else {
            report
                .notes
                .push(format!("layers: note: {shown} is in no layer folder"));
            continue;
        };
        let layer = LAYERS[own].0;
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) => {
                report.violations.push(format!("{shown}: cannot read: {e}"));
                continue;
            }
        };
        report.checked += 1;
        // Module depth: sim.rs and sim/mod.rs are 1 deep, sim/session.rs 2.
        let depth =
            parts.len() - usize::from(parts.len() > 1 && parts[parts.len() - 1] == "mod.rs");
        for lex::CrateName { name, line } in lex::crate_names(&text, depth) {
            let at = format!("{shown}:{line}");
            match layer_index(&name) {
                Some(i) if i <= own => {}
                Some(_) => report
                    .violations
                    .push(format!("{at}: {layer} names crate::{name} ({name} sits above)")),
                None if unlayered(&name) => report.notes.push(format!(
                    "layers: note: {at}: {layer} names crate::{name}, which is in no layer folder"
                )),
                None => report.violations.push(format!(
                    "{at}: {layer} names crate::{name}, a root re-export (use its full layer path, crate::<layer>::..)"
                )),
            }
        }
    }
}

/// The dependency tables of a manifest that count as arrows.
fn dependency_tables(manifest: &toml::Table) -> Vec<&toml::Table> {
    let kinds = ["dependencies", "build-dependencies"];
    let mut tables: Vec<&toml::Table> = kinds
        .iter()
        .filter_map(|k| manifest.get(*k)?.as_table())
        .collect();
    if let Some(targets) = manifest.get("target").and_then(toml::Value::as_table) {
        for target in targets.values().filter_map(toml::Value::as_table) {
            tables.extend(kinds.iter().filter_map(|k| target.get(*k)?.as_table()));
        }
    }
    tables
}

/// The crate a dependency entry names: its `package` if renamed (here or in the workspace's
/// `[workspace.dependencies]`), else its key.
fn package_of(key: &str, entry: &toml::Value, workspace: Option<&toml::Table>) -> String {
    let renamed = |v: &toml::Value| v.get("package")?.as_str().map(str::to_string);
    renamed(entry)
        .or_else(|| {
            let shared = workspace?.get("dependencies")?.get(key)?;
            renamed(shared)
        })
        .unwrap_or_else(|| key.to_string())
}

/// The line (1-based) where `key` is declared in a manifest's text; 1 if not found.
fn line_of(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with(['=', '.']))
                || l.starts_with('[') && l.contains(&format!("dependencies.{key}]"))
        })
        .map_or(1, |i| i + 1)
}

fn read_toml(path: &Path) -> Result<(String, toml::Table), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read: {e}"))?;
    let table = text.parse().map_err(|e| format!("not TOML: {e}"))?;
    Ok((text, table))
}

fn check_manifests(root: &Path, report: &mut Report) {
    let workspace = match read_toml(&root.join("Cargo.toml")) {
        Ok((_, t)) => t,
        Err(e) => return report.violations.push(format!("Cargo.toml: {e}")),
    };
    let shared = workspace.get("workspace").and_then(toml::Value::as_table);
    let members: Vec<String> = shared
        .and_then(|w| w.get("members")?.as_array())
        .map(|m| {
            m.iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    for member in members {
        let shown = format!("{member}/Cargo.toml");
        let (text, manifest) = match read_toml(&root.join(&shown)) {
            Ok(m) => m,
            Err(e) => {
                report.violations.push(format!("{shown}: {e}"));
                continue;
            }
        };
        report.checked += 1;
        let name = manifest
            .get("package")
            .and_then(|p| p.get("name")?.as_str())
            .unwrap_or(&member)
            .to_string();
        for deps in dependency_tables(&manifest) {
            for (key, entry) in deps {
                let dep = package_of(key, entry, shared);
                let rule = FORBIDDEN_ARROWS.iter().find(|(from, banned)| {
                    (*from == name || *from == "*") && banned.contains(&dep.as_str())
                });
                if let Some((from, banned)) = rule.filter(|_| dep != name) {
                    let why = if *from == "*" {
                        format!("nothing depends on {dep}")
                    } else {
                        format!("{name} may depend on none of {}", banned.join(", "))
                    };
                    report.violations.push(format!(
                        "{shown}:{}: {name} depends on {dep} ({why})",
                        line_of(&text, key)
                    ));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
