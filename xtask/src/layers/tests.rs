//! The layer check on small workspaces built in the temp dir.

use super::*;

/// A workspace in the temp dir, removed on drop.
struct Tree(PathBuf);

impl Tree {
    /// A cleanly layered workspace: every arrow points down, or stays in its folder.
    fn clean(name: &str) -> Tree {
        static TREES: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
        let n = TREES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "idlab-xtask-layers-{name}-{}-{n}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        let tree = Tree(dir);
        tree.file(
            "Cargo.toml",
            "[workspace]\nmembers = [\"crates/core\", \"crates/render\", \"crates/cli\", \"crates/web\"]\n\n\
             [workspace.dependencies]\nidlab-core = { path = \"crates/core\" }\n",
        );
        tree.manifest(
            "core",
            "[dependencies]\nlibm = \"0.2\"\n\n[dev-dependencies]\n# Tests are exempt.\nidlab-cli = { path = \"../cli\" }\n",
        );
        tree.manifest("render", "[dependencies]\nnalgebra = \"0.35\"\n");
        tree.manifest("cli", "[dependencies]\nidlab-core = { workspace = true }\n");
        tree.manifest(
            "web",
            "[dependencies]\nidlab-core = { workspace = true }\nidlab-render = { path = \"../render\" }\n\n\
             [target.'cfg(target_arch = \"wasm32\")'.dependencies]\nwasm-bindgen = \"0.2\"\n",
        );
        let files = [
            // The facade may name anything.
            ("lib.rs", "pub mod lab;\npub use sim::Session;\npub fn dynamics() { crate::algorithm::crba(); }\n"),
            ("math.rs", "pub fn sqrt(x: f64) -> f64 { x }\n"),
            ("model/mod.rs", "mod robot;\npub use robot::Robot;\n"),
            ("model/robot.rs", "use crate::math::sqrt;\npub struct Robot;\n"),
            ("algorithm/mod.rs", "mod crba;\nmod kinematics;\npub use crba::crba;\n"),
            ("algorithm/kinematics.rs", "use crate::model::Robot;\n"),
            (
                "algorithm/crba.rs",
                "//! CRBA.\nuse super::kinematics;\nuse crate::{math::sqrt, model::Robot};\npub fn crba() {}\n",
            ),
            ("reference/mod.rs", "use super::algorithm::crba;\npub struct ReferenceSample;\n"),
            ("control/mod.rs", "use crate::reference::ReferenceSample;\nmod pid;\n"),
            ("control/pid.rs", "use super::super::model::Robot;\npub struct Pid;\n"),
            ("sim/mod.rs", "mod session;\npub use session::Session;\n"),
            ("sim/session.rs", "use crate::control::Pid;\nuse crate::sim::session;\n"),
            ("lab/mod.rs", "use crate::sim::Session;\npub mod scenario;\npub struct Lab;\n"),
            (
                "lab/scenario/mod.rs",
                "use super::Lab;\nuse super::super::sim::Session;\nuse crate::lab::Lab;\n",
            ),
        ];
        for (path, text) in files {
            tree.file(&format!("{CORE_SRC}/{path}"), text);
        }
        tree
    }

    fn file(&self, path: &str, text: &str) {
        let path = self.0.join(path);
        std::fs::create_dir_all(path.parent().expect("a parent")).expect("temp dir");
        std::fs::write(path, text).expect("write");
    }

    fn manifest(&self, krate: &str, deps: &str) {
        let text = format!("[package]\nname = \"idlab-{krate}\"\nversion = \"0.1.0\"\n\n{deps}");
        self.file(&format!("crates/{krate}/Cargo.toml"), &text);
    }

    fn check(&self) -> Report {
        check(&self.0)
    }
}

impl Drop for Tree {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn the_table_starts_with_math_and_names_each_layer_once() {
    assert_eq!(LAYERS[0].0, "math");
    for (i, (layer, _)) in LAYERS.iter().enumerate() {
        assert_eq!(layer_index(layer), Some(i), "{layer}");
    }
}

#[test]
fn a_clean_layering_passes() {
    let r = Tree::clean("clean").check();
    assert_eq!(r.violations, Vec::<String>::new());
    assert_eq!(r.notes, Vec::<String>::new());
    // 13 sources (lib.rs is exempt) and 4 manifests.
    assert_eq!(r.checked, 17);
}

#[test]
fn a_planted_upward_use_fails_with_file_and_line() {
    let tree = Tree::clean("planted");
    tree.file(
        "crates/core/src/algorithm/crba.rs",
        "//! CRBA.\nuse crate::model::Robot;\nuse crate::sim::Session;\npub fn crba() {}\n",
    );
    assert_eq!(
        tree.check().violations,
        ["crates/core/src/algorithm/crba.rs:3: algorithm names crate::sim (sim sits above)"]
    );
}

#[test]
fn upward_names_through_groups_supers_and_code_fail_too() {
    let tree = Tree::clean("ways");
    tree.file(
        "crates/core/src/algorithm/rnea.rs",
        "use crate::{model::Robot, lab::{Lab, scenario}};\nuse super::super::control::Pid;\n\
         pub fn rnea() { let _ = crate::reference::ReferenceSample; }\n",
    );
    tree.file("crates/core/src/model/mod.rs", "use super::algorithm;\n");
    assert_eq!(
        tree.check().violations,
        [
            "crates/core/src/algorithm/rnea.rs:1: algorithm names crate::lab (lab sits above)",
            "crates/core/src/algorithm/rnea.rs:2: algorithm names crate::control (control sits above)",
            "crates/core/src/algorithm/rnea.rs:3: algorithm names crate::reference (reference sits above)",
            "crates/core/src/model/mod.rs:1: model names crate::algorithm (algorithm sits above)",
        ]
    );
}

#[test]
fn naming_a_root_re_export_from_a_layer_fails() {
    let tree = Tree::clean("reexport");
    tree.file(
        "crates/core/src/control/pid.rs",
        "use crate::Robot;\npub fn f() {\n    crate::forward_kinematics();\n}\n",
    );
    let r = tree.check();
    let why = "a root re-export (use its full layer path, crate::<layer>::..)";
    assert_eq!(
        r.violations,
        [
            format!("crates/core/src/control/pid.rs:1: control names crate::Robot, {why}"),
            format!(
                "crates/core/src/control/pid.rs:3: control names crate::forward_kinematics, {why}"
            ),
        ]
    );
}

#[test]
fn forbidden_crate_arrows_fail_with_manifest_and_line() {
    let tree = Tree::clean("arrows");
    // Line 6: the first dependency after the 4-line [package] header and [dependencies].
    tree.manifest(
        "render",
        "[dependencies]\nidlab-core = { path = \"../core\" }\n",
    );
    tree.manifest(
        "core",
        "[dependencies]\nlibm = \"0.2\"\n\n[target.'cfg(unix)'.dependencies]\nweb = { package = \"idlab-web\", path = \"../web\" }\n",
    );
    tree.manifest("cli", "[dependencies.idlab-render]\npath = \"../render\"\n");
    let r = tree.check();
    assert_eq!(
        r.violations,
        [
            "crates/core/Cargo.toml:9: idlab-core depends on idlab-web (idlab-core may depend on none of idlab-render, idlab-script, idlab-web, idlab-cli)",
            "crates/render/Cargo.toml:6: idlab-render depends on idlab-core (idlab-render may depend on none of idlab-core, idlab-script, idlab-web, idlab-cli)",
            "crates/cli/Cargo.toml:5: idlab-cli depends on idlab-render (idlab-cli may depend on none of idlab-web, idlab-render)",
        ]
    );
    tree.manifest("web", "[dependencies]\nidlab-cli = { path = \"../cli\" }\n");
    tree.manifest("cli", "[dependencies]\nidlab-core = { workspace = true }\n");
    assert!(tree.check().violations.contains(
        &"crates/web/Cargo.toml:6: idlab-web depends on idlab-cli (nothing depends on idlab-cli)"
            .to_string()
    ));
}

#[test]
fn the_script_crate_depends_on_the_core_only_and_the_core_not_on_it() {
    let tree = Tree::clean("script");
    tree.file(
        "Cargo.toml",
        "[workspace]\nmembers = [\"crates/core\", \"crates/script\", \"crates/cli\"]\n",
    );
    tree.manifest(
        "script",
        "[dependencies]\nidlab-core = { path = \"../core\" }\n",
    );
    tree.manifest(
        "cli",
        "[dependencies]\nidlab-core = { path = \"../core\" }\nidlab-script = { path = \"../script\" }\n",
    );
    assert_eq!(tree.check().violations, Vec::<String>::new());
    tree.manifest(
        "core",
        "[dependencies]\nidlab-script = { path = \"../script\" }\n",
    );
    tree.manifest(
        "script",
        "[dependencies]\nidlab-core = { path = \"../core\" }\nidlab-cli = { path = \"../cli\" }\n",
    );
    assert_eq!(
        tree.check().violations,
        [
            "crates/core/Cargo.toml:6: idlab-core depends on idlab-script (idlab-core may depend on none of idlab-render, idlab-script, idlab-web, idlab-cli)",
            "crates/script/Cargo.toml:7: idlab-script depends on idlab-cli (idlab-script may depend on none of idlab-render, idlab-web, idlab-cli)",
        ]
    );
}

#[test]
fn comments_strings_and_test_modules_are_ignored() {
    let tree = Tree::clean("comments");
    let text = r####"//! Needs [`crate::sim::Session`] to run, on paper.
use crate::model::Robot;
/// See [`crate::lab::Lab`].
/* use crate::sim::Session;
   /* nested: crate::lab */ still a comment: crate::control */
pub fn crba() {
    let quote = '"'; // a quote char must not open a string
    let s = "use crate::sim::Session;
        crate::lab::Lab";
    let raw = r#"crate::control "x" ::"#;
    let bytes = b"crate::sim";
    let _ = (quote, s, raw, bytes);
}
#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use crate::sim::Session;
    fn t() { let _ = crate::lab::Lab; }
}
pub fn after() { let _ = crate::reference::ReferenceSample; }
"####;
    tree.file("crates/core/src/algorithm/crba.rs", text);
    // Only the real path in the code, on its own line, counts.
    assert_eq!(
        tree.check().violations,
        ["crates/core/src/algorithm/crba.rs:20: algorithm names crate::reference (reference sits above)"]
    );
}

#[test]
fn root_files_outside_the_layers_are_notes_not_failures() {
    let tree = Tree::clean("notes");
    tree.file("crates/core/src/robot.rs", "use crate::sim::Session;\n");
    tree.file(
        "crates/core/src/control/pid.rs",
        "use crate::robot::Robot;\n",
    );
    let r = tree.check();
    assert_eq!(r.violations, Vec::<String>::new());
    assert_eq!(
        r.notes,
        [
            "layers: note: crates/core/src/control/pid.rs:1: control names crate::robot, which is in no layer folder",
            "layers: note: crates/core/src/robot.rs is in no layer folder",
        ]
    );
}

#[test]
fn a_layer_may_be_a_root_file_too() {
    let tree = Tree::clean("rootfile");
    let _ = std::fs::remove_dir_all(tree.0.join("crates/core/src/reference"));
    // reference.rs is the layer's module file: 1 deep, so its super is the crate root.
    tree.file(
        "crates/core/src/reference.rs",
        "use super::algorithm::crba;\nuse super::sim::Session;\n",
    );
    assert_eq!(
        tree.check().violations,
        ["crates/core/src/reference.rs:2: reference names crate::sim (sim sits above)"]
    );
}

/// A small page crate in feature folders, cleanly floored: pure parts, a browser folder, a
/// panel, a test module.
fn web(tree: &Tree) {
    let files = [
        (
            "lib.rs",
            "pub mod ghost;\npub mod view;\n\nwasm32_only! {\n    pub mod browser;\n}\n\npub use view::scene::Scene;\n",
        ),
        ("view/mod.rs", "pub mod ghost_arm;\npub mod scene;\n"),
        (
            "view/scene.rs",
            "use crate::view::ghost_arm::GhostArm;\npub struct Scene;\n\n#[cfg(test)]\n#[path = \"scene_tests.rs\"]\nmod tests;\n",
        ),
        ("view/scene_tests.rs", "use super::*;\nuse crate::ghost::panel;\n"),
        ("view/ghost_arm.rs", "use crate::ghost::run::Ghost;\npub struct GhostArm;\n"),
        (
            "ghost/mod.rs",
            "pub mod run;\n\nwasm32_only! {\n    pub mod panel;\n}\n",
        ),
        ("ghost/run.rs", "pub struct Ghost;\n"),
        (
            "ghost/panel.rs",
            "use super::run::Ghost;\nuse crate::browser::dom;\nuse crate::Scene;\n",
        ),
        ("browser/mod.rs", "pub mod dom;\n"),
        ("browser/dom.rs", "pub fn set() {}\n"),
    ];
    for (path, text) in files {
        tree.file(&format!("crates/web/src/{path}"), text);
    }
}

#[test]
fn the_pages_feature_folders_pass_when_floored() {
    let tree = Tree::clean("web");
    web(&tree);
    let r = tree.check();
    assert_eq!(r.violations, Vec::<String>::new());
    // 17 as before, and the page's 10 modules (lib.rs, mod.rs files and the test file too).
    assert_eq!(r.checked, 17 + 10);
}

#[test]
fn a_planted_circle_in_the_page_fails_as_the_old_scene_and_ghost_arm_did() {
    let tree = Tree::clean("web-circle");
    web(&tree);
    tree.file(
        "crates/web/src/view/ghost_arm.rs",
        "use crate::ghost::run::Ghost;\nuse super::scene::Scene;\npub struct GhostArm;\n",
    );
    assert_eq!(
        tree.check().violations,
        [
            "import circle in web between view::ghost_arm, view::scene: \
          view::ghost_arm [pure] -> view::scene [pure] (crates/web/src/view/ghost_arm.rs:2), \
          view::scene [pure] -> view::ghost_arm [pure] (crates/web/src/view/scene.rs:1)"
        ]
    );
}

#[test]
fn a_circle_between_folders_fails_even_through_a_root_re_export() {
    let tree = Tree::clean("web-folders");
    web(&tree);
    // ghost's pure part names the scene through `crate::Scene`; view's ghost arm names ghost.
    tree.file(
        "crates/web/src/ghost/run.rs",
        "pub struct Ghost;\npub fn f() { let _ = crate::Scene; }\n",
    );
    assert_eq!(
        tree.check().violations,
        ["import circle in web between ghost, view: \
          ghost [pure] -> view [pure] (crates/web/src/ghost/run.rs:2), \
          view [pure] -> ghost [pure] (crates/web/src/view/ghost_arm.rs:1)"]
    );
}

#[test]
fn a_folders_pure_part_and_its_panel_are_two_units() {
    // ghost's panel names the view, the view's ghost arm names ghost's pure part: no circle.
    let tree = Tree::clean("web-units");
    web(&tree);
    tree.file(
        "crates/web/src/ghost/panel.rs",
        "use crate::view::scene::Scene;\nuse crate::browser::dom;\n",
    );
    assert_eq!(tree.check().violations, Vec::<String>::new());
}

#[test]
fn arrows_up_the_pages_floors_fail() {
    let tree = Tree::clean("web-floors");
    web(&tree);
    tree.file(
        "crates/web/src/browser/dom.rs",
        "use crate::ghost::panel;\npub fn set() {}\n",
    );
    // (The panel no longer names the browser, or the two would be a circle too.)
    tree.file("crates/web/src/ghost/panel.rs", "use super::run::Ghost;\n");
    tree.file(
        "crates/web/src/ghost/run.rs",
        "pub struct Ghost;\nuse crate::{browser::dom, ghost};\n",
    );
    assert_eq!(
        tree.check().violations,
        [
            "crates/web/src/browser/dom.rs:1: browser::dom (browser) names ghost::panel (panels sits above)",
            "crates/web/src/ghost/run.rs:2: ghost::run (pure) names browser::dom (browser sits above)",
        ]
    );
}

#[test]
fn the_script_crates_floors_and_a_module_in_none() {
    let tree = Tree::clean("script-floors");
    let files = [
        (
            "lib.rs",
            "mod api;\nmod runner;\npub mod check;\nmod extra;\n",
        ),
        ("api/mod.rs", "use crate::runner::Run;\n"),
        ("runner.rs", "use crate::api;\npub struct Run;\n"),
        ("check/mod.rs", "use crate::runner::Run;\n"),
        ("extra.rs", "\n"),
    ];
    for (path, text) in files {
        tree.file(&format!("crates/script/src/{path}"), text);
    }
    assert_eq!(
        tree.check().violations,
        [
            "import circle in script between api, runner: \
             api [engine] -> runner [runner] (crates/script/src/api/mod.rs:1), \
             runner [runner] -> api [engine] (crates/script/src/runner.rs:1)",
            "crates/script/src/extra.rs: extra is in no floor of the script crate",
            "crates/script/src/api/mod.rs:1: api (engine) names runner (runner sits above)",
        ]
    );
}

#[test]
fn a_known_circle_is_a_note_and_a_new_one_in_the_core_fails() {
    let tree = Tree::clean("core-circles");
    tree.file("crates/core/src/lib.rs", "pub mod model;\npub mod sim;\n");
    tree.file(
        "crates/core/src/model/mod.rs",
        "mod joint_frame;\nmod robot;\n",
    );
    tree.file(
        "crates/core/src/model/robot.rs",
        "use super::joint_frame::constants;\npub struct Link;\n",
    );
    tree.file(
        "crates/core/src/model/joint_frame.rs",
        "use super::robot::Link;\n",
    );
    tree.file("crates/core/src/sim/mod.rs", "mod a;\nmod b;\nuse a::A;\n");
    tree.file(
        "crates/core/src/sim/a.rs",
        "use crate::sim::b::B;\npub struct A;\n",
    );
    tree.file(
        "crates/core/src/sim/b.rs",
        "use super::a::A;\npub struct B;\n",
    );
    let r = tree.check();
    assert_eq!(
        r.violations,
        ["import circle in core between sim::a, sim::b: \
          sim::a -> sim::b (crates/core/src/sim/a.rs:1), sim::b -> sim::a (crates/core/src/sim/b.rs:1)"]
    );
    assert!(r.notes.contains(
        &"layers: note: import circle in core between model::joint_frame, model::robot: \
          model::joint_frame -> model::robot (crates/core/src/model/joint_frame.rs:1), \
          model::robot -> model::joint_frame (crates/core/src/model/robot.rs:1) (known, to break)"
            .to_string()
    ));
}
