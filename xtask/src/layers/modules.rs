//! The module check of every crate with a floor table (the core, the script engine, the
//! page): no import circle, and no arrow up a floor.
//!
//! Circles are counted between siblings: an arrow from `a::x` to `b::y` is an arrow from `a`
//! to `b` (their folders under the common parent), and an arrow between a folder and its own
//! files (`mod.rs` and the files beside it, `use super::*` in a test file) is inside one unit,
//! so no arrow. Each set of modules that reach one another is one circle, shown from its
//! first module. [`KNOWN_CIRCLES`] lists those the check found when it was written in crates
//! other sessions were changing: each is a note while it lasts (and a note once gone, to drop
//! it from the list); any other circle fails.
//!
//! Floors: each module has one (the crate's table, lowest first), and a module may name only
//! modules on its own floor or lower ones. The crate root (`lib.rs`, the facade) is exempt.

use std::path::Path;

use super::graph::{self, Arrow, Graph, Module};
use super::Report;

/// A crate's floors: (name, what sits there), lowest first.
pub type Floors = &'static [(&'static str, &'static str)];

/// The page's floors (ARCHITECTURE.md quotes them). `pure` is what `cargo test` compiles
/// natively; the rest is `wasm32` only.
pub const WEB_FLOORS: Floors = &[
    (
        "pure",
        "every module compiled natively too (no DOM): the page state, ids, scene, chart data, \
         the applied script, the guide's checks, the ghost run, the link format, the closed forms",
    ),
    (
        "browser",
        "browser/: DOM helpers and listeners, downloads, the one timer, bundle imports",
    ),
    (
        "panels",
        "the wasm32 part of every other folder: the sheet, charts, script, guide, ghost, link and \
         equations panels, the view's surface and input, shell's readouts and panic screen",
    ),
    (
        "shell",
        "shell::app, shell::runner, shell::api: start-up, the frame loop, window.idlab",
    ),
    (
        "tests",
        "test modules (cfg(test)), native or in the browser",
    ),
];

/// The script engine's floors (ARCHITECTURE.md quotes them), by top-level module.
pub const SCRIPT_FLOORS: Floors = &[
    (
        "engine",
        "error, linalg, budget, state, api, calls, script: Rhai, its API and its limits",
    ),
    ("runner", "runner: a script run as the lab's controller"),
    (
        "check",
        "check, guide: grading a script on trials, the lab guide",
    ),
];

/// The core's floors: its layers ([`super::LAYERS`], checked by folder in `layers.rs`); here
/// only its circles are checked.
const CORE_FLOORS: Floors = &[];

/// Import circles found when the check was written, in crates being changed elsewhere: the
/// crate and the modules of the circle (sorted). Notes while they last; a new one fails.
pub const KNOWN_CIRCLES: [(&str, &[&str]); 4] = [
    ("core", &["model::joint_frame", "model::robot"]),
    (
        "script",
        &["api", "budget", "calls", "linalg", "script", "state"],
    ),
    ("script", &["api::model", "api::sheet", "api::watch"]),
    ("script", &["check", "guide"]),
];

/// The crates checked: (name under `crates/`, floor table, floor of a module or None if
/// exempt, Err(why) if it is in no floor).
type FloorOf = fn(&str, &Module) -> Result<Option<usize>, String>;
const CRATES: [(&str, Floors, FloorOf); 3] = [
    ("core", CORE_FLOORS, no_floor),
    ("script", SCRIPT_FLOORS, script_floor),
    ("web", WEB_FLOORS, web_floor),
];

fn no_floor(_: &str, _: &Module) -> Result<Option<usize>, String> {
    Ok(None)
}

fn web_floor(module: &str, m: &Module) -> Result<Option<usize>, String> {
    Ok(Some(if module.is_empty() {
        return Ok(None);
    } else if m.test {
        4
    } else if !m.wasm32 {
        0
    } else if module == "browser" || module.starts_with("browser::") {
        1
    } else if matches!(module, "shell::app" | "shell::runner" | "shell::api") {
        3
    } else {
        2
    }))
}

fn script_floor(module: &str, m: &Module) -> Result<Option<usize>, String> {
    if module.is_empty() || m.test {
        return Ok(None);
    }
    let top = module.split("::").next().unwrap_or(module);
    match top {
        "error" | "linalg" | "budget" | "state" | "api" | "calls" | "script" => Ok(Some(0)),
        "runner" => Ok(Some(1)),
        "check" | "guide" => Ok(Some(2)),
        _ => Err(format!("{top} is in no floor of the script crate")),
    }
}

/// The two siblings an arrow runs between (under their common parent); None for an arrow
/// between a folder and its own files.
fn siblings(from: &str, to: &str) -> Option<(String, String)> {
    let (f, t): (Vec<&str>, Vec<&str>) = (from.split("::").collect(), to.split("::").collect());
    let (f, t) = (
        if from.is_empty() { vec![] } else { f },
        if to.is_empty() { vec![] } else { t },
    );
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    if common == f.len() || common == t.len() {
        return None;
    }
    Some((f[..=common].join("::"), t[..=common].join("::")))
}

/// The graph with every arrow moved to its siblings, each side named with its floor when the
/// crate has floors (`ghost [panels]`: a folder's browser part and its pure part are two
/// units); beside each moved arrow, the first real one under it.
fn sibling_graph(
    g: &Graph,
    floor: &dyn Fn(&str) -> Option<usize>,
    floors: Floors,
) -> (Graph, Vec<Arrow>) {
    let unit = |sibling: String, module: &str| match floor(module) {
        Some(f) if !floors.is_empty() => format!("{sibling} [{}]", floors[f].0),
        _ => sibling,
    };
    let mut out = Graph::default();
    let mut real = Vec::new();
    for a in &g.arrows {
        let Some((from, to)) = siblings(&a.from, &a.to) else {
            continue;
        };
        let (from, to) = (unit(from, &a.from), unit(to, &a.to));
        for name in [&from, &to] {
            out.modules.entry(name.clone()).or_insert_with(|| Module {
                file: Default::default(),
                wasm32: false,
                test: false,
            });
        }
        if !out.arrows.iter().any(|b| b.from == from && b.to == to) {
            out.arrows.push(Arrow {
                from,
                to,
                line: a.line,
            });
            real.push(a.clone());
        }
    }
    (out, real)
}

/// Checks the crates' modules under the workspace at `root`.
pub fn check(root: &Path, report: &mut Report) {
    for (krate, floors, floor_of) in CRATES {
        let src_rel = format!("crates/{krate}/src");
        let src = root.join(&src_rel);
        if !src.join("lib.rs").is_file() {
            continue;
        }
        let g = match graph::build(&src) {
            Ok(g) => g,
            Err(e) => {
                report.violations.push(format!("{src_rel}/{e}"));
                continue;
            }
        };
        if krate != "core" {
            report.checked += g.modules.len();
        }
        let shown = |module: &str| {
            g.modules.get(module).map_or(src_rel.clone(), |m| {
                format!("{src_rel}/{}", m.file.display())
            })
        };
        let floor = |module: &str| -> Result<Option<usize>, String> {
            g.modules
                .get(module)
                .map_or(Ok(None), |m| floor_of(module, m))
        };
        let (moved, real) = sibling_graph(&g, &|m| floor(m).ok().flatten(), floors);
        check_circles(krate, &moved, &real, &shown, report);
        for name in g.modules.keys() {
            if let Err(why) = floor(name) {
                report.violations.push(format!("{}: {why}", shown(name)));
            }
        }
        for a in &g.arrows {
            let (Ok(Some(from)), Ok(Some(to))) = (floor(&a.from), floor(&a.to)) else {
                continue;
            };
            if to > from {
                report.violations.push(format!(
                    "{}:{}: {} ({}) names {} ({} sits above)",
                    shown(&a.from),
                    a.line,
                    a.from,
                    floors[from].0,
                    a.to,
                    floors[to].0
                ));
            }
        }
    }
}

fn check_circles(
    krate: &str,
    moved: &Graph,
    real: &[Arrow],
    shown: &dyn Fn(&str) -> String,
    report: &mut Report,
) {
    let mut found = Vec::new();
    for (members, circle) in graph::circles(moved) {
        let steps: Vec<String> = circle
            .iter()
            .map(|s| {
                let k = moved.arrows.iter().position(|b| b == s).unwrap_or(0);
                let r = &real[k];
                format!("{} -> {} ({}:{})", s.from, s.to, shown(&r.from), r.line)
            })
            .collect();
        // The modules without their floors' names.
        let mut members: Vec<&str> = members
            .iter()
            .map(|m| m.split(" [").next().unwrap_or(m))
            .collect();
        members.dedup();
        let known = KNOWN_CIRCLES
            .iter()
            .any(|(k, m)| *k == krate && *m == members.as_slice());
        let line = format!(
            "import circle in {krate} between {}: {}",
            members.join(", "),
            steps.join(", ")
        );
        if known {
            report
                .notes
                .push(format!("layers: note: {line} (known, to break)"));
        } else {
            report.violations.push(line);
        }
        found.push(members.join(" "));
    }
    // A known circle whose modules are still there but no longer reach one another.
    let units: Vec<&str> = moved
        .modules
        .keys()
        .map(|m| m.split(" [").next().unwrap_or(m))
        .collect();
    let here = |m: &&[&str]| m.iter().any(|m| units.contains(m));
    for (k, m) in KNOWN_CIRCLES.iter().filter(|(k, m)| *k == krate && here(m)) {
        if !found.contains(&m.join(" ")) {
            report.notes.push(format!(
                "layers: note: the known circle in {k} between {} is gone: drop it from KNOWN_CIRCLES",
                m.join(", ")
            ));
        }
    }
}
