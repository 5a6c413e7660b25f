//! The lexing of the layer check.

use super::*;

fn names(src: &str, depth: usize) -> Vec<(String, usize)> {
    crate_names(src, depth)
        .into_iter()
        .map(|n| (n.name, n.line))
        .collect()
}

#[test]
fn blanking_keeps_lines_lifetimes_and_code() {
    let src =
        "fn f<'a>(x: &'a str) -> char { // crate::sim\n    let s = \"crate::sim\n\"; '\"' }\n";
    let b = blank(src);
    assert_eq!(b.lines().count(), src.lines().count());
    assert!(b.contains("fn f<'a>(x: &'a str) -> char {"), "{b}");
    assert!(!b.contains("sim"), "{b}");
    assert!(b.contains("; ") && b.trim_end().ends_with('}'), "{b}");
}

#[test]
fn raw_strings_chars_and_nested_comments_are_blanked() {
    let src = r####"let a = r#"crate::sim "quoted""#; let b = br"crate::lab"; let c = '\''; let d = '\u{7f}';
/* outer /* inner crate::sim */ crate::lab */ let r#type = 1; crate::model"####;
    let b = blank(src);
    assert!(!b.contains("sim") && !b.contains("lab"), "{b}");
    assert!(b.contains("crate::model") && b.contains("let d ="), "{b}");
}

#[test]
fn paths_groups_and_globs_give_their_first_names() {
    let src = "use crate::model::Robot;\nuse crate::{math::sqrt, algorithm::{crba, rnea}, self};\nfn f() { crate::sim::step(); let x = crate::Robot::new(); }\nuse crate::*;\n";
    assert_eq!(
        names(src, 2),
        [
            ("model".to_string(), 1),
            ("math".to_string(), 2),
            ("algorithm".to_string(), 2),
            ("sim".to_string(), 3),
            ("Robot".to_string(), 3),
            ("*".to_string(), 4),
        ]
    );
}

#[test]
fn supers_count_only_once_they_leave_the_top_module() {
    let src = "use super::kinematics;\nuse super::super::sim::Session;\nmod inner { use super::super::lab; use super::super::super::control; }\n";
    // In algorithm/crba.rs (depth 2): super is algorithm, super::super the crate root.
    assert_eq!(
        names(src, 2),
        [("sim".to_string(), 2), ("control".to_string(), 3)]
    );
    // In algorithm/mod.rs (depth 1): super is already the crate root.
    assert_eq!(
        names(src, 1),
        [
            ("kinematics".to_string(), 1),
            ("sim".to_string(), 2),
            ("lab".to_string(), 3),
            ("control".to_string(), 3),
        ]
    );
}

#[test]
fn test_modules_are_skipped_and_other_cfg_items_are_not() {
    let src = "#[cfg(test)]\n#[allow(clippy::unwrap_used)]\nmod tests {\n    use super::*;\n    fn f() { crate::sim::x(); { } }\n}\n#[cfg(test)]\nuse crate::lab::Lab;\nmod real { fn g() { crate::control::y(); } }\n";
    assert_eq!(
        names(src, 1),
        [("lab".to_string(), 8), ("control".to_string(), 9)]
    );
}
