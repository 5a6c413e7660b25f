//! KaTeX's stylesheet and fonts for the "Equations" panel (part of `cargo xtask js`): KaTeX's
//! own `katex.min.css` with only the `@font-face` rules of the faces the panel's formulas use,
//! each naming its woff2 file alone (no woff, no ttf), written to `target/js/katex.css`, and
//! those woff2 files copied to `target/js/fonts/`. Trunk copies both into `dist/js/`, so the
//! page loads the fonts from its own origin and ships nothing it does not use.
//!
//! [`FACES`] is what the formulas of `crates/web/src/equations_tex.rs` need (KaTeX's classes in
//! their output: `mathnormal` is KaTeX_Math italic, the sized delimiters of the 3-row matrices
//! are Size1 to Size3, the sum is Size2, the rest KaTeX_Main). The page's equations check
//! (`cargo xtask equations`) fails if a formula uses a KaTeX face that is not loaded.

use std::path::Path;

/// The woff2 files shipped (KaTeX's names, without the extension).
pub const FACES: [&str; 5] = [
    "KaTeX_Main-Regular",
    "KaTeX_Math-Italic",
    "KaTeX_Size1-Regular",
    "KaTeX_Size2-Regular",
    "KaTeX_Size3-Regular",
];

/// Where KaTeX keeps its dist files, under the npm project.
const DIST: &str = "node_modules/katex/dist";
/// The stylesheet written beside the bundles.
pub const STYLESHEET: &str = "katex.css";
/// The fonts' folder beside the bundles (as KaTeX's CSS names it).
pub const FONT_DIR: &str = "fonts";

/// `css` with every `@font-face` rule dropped except those whose woff2 file is in `faces`, and
/// those with their `src` cut down to the woff2 url; and the woff2 file names kept.
pub fn filter_font_faces(css: &str, faces: &[&str]) -> (String, Vec<String>) {
    const RULE: &str = "@font-face{";
    let mut out = String::with_capacity(css.len());
    let mut kept = Vec::new();
    let mut rest = css;
    while let Some(start) = rest.find(RULE) {
        out.push_str(&rest[..start]);
        let body_start = start + RULE.len();
        let Some(len) = rest[body_start..].find('}') else {
            // An unterminated rule: leave the tail as it is.
            rest = &rest[start..];
            break;
        };
        let body = &rest[body_start..body_start + len];
        rest = &rest[body_start + len + 1..];
        let face = faces
            .iter()
            .find(|f| body.contains(&format!("{FONT_DIR}/{f}.woff2")));
        if let Some(face) = face {
            let declarations: Vec<&str> = body
                .split(';')
                .filter(|d| !d.trim_start().starts_with("src:"))
                .collect();
            let file = format!("{face}.woff2");
            out.push_str(&format!(
                "{RULE}{};src:url({FONT_DIR}/{file}) format(\"woff2\")}}",
                declarations.join(";")
            ));
            kept.push(file);
        }
    }
    out.push_str(rest);
    (out, kept)
}

/// Writes the filtered stylesheet and copies the kept fonts from the npm project `project`
/// into `out` (the bundles' folder).
pub fn write(project: &Path, out: &Path) -> Result<(), ()> {
    let dist = project.join(DIST);
    let css_path = dist.join("katex.min.css");
    let css = std::fs::read_to_string(&css_path)
        .map_err(|e| eprintln!("xtask: js: read {}: {e}", css_path.display()))?;
    let (css, kept) = filter_font_faces(&css, &FACES);
    if kept.len() != FACES.len() {
        eprintln!("xtask: js: KaTeX's stylesheet names {kept:?}, not every one of {FACES:?}");
        return Err(());
    }
    let fonts = out.join(FONT_DIR);
    std::fs::create_dir_all(&fonts)
        .map_err(|e| eprintln!("xtask: js: create {}: {e}", fonts.display()))?;
    std::fs::write(out.join(STYLESHEET), css)
        .map_err(|e| eprintln!("xtask: js: write {STYLESHEET}: {e}"))?;
    for file in &kept {
        let from = dist.join(FONT_DIR).join(file);
        std::fs::copy(&from, fonts.join(file))
            .map_err(|e| eprintln!("xtask: js: copy {}: {e}", from.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSS: &str = concat!(
        "@font-face{font-display:block;font-family:KaTeX_AMS;font-style:normal;font-weight:400;",
        "src:url(fonts/KaTeX_AMS-Regular.woff2) format(\"woff2\"),url(fonts/KaTeX_AMS-Regular.woff) format(\"woff\")}",
        "@font-face{font-display:block;font-family:KaTeX_Main;font-style:normal;font-weight:400;",
        "src:url(fonts/KaTeX_Main-Regular.woff2) format(\"woff2\"),url(fonts/KaTeX_Main-Regular.ttf) format(\"truetype\")}",
        ".katex{font:normal 1.21em KaTeX_Main,Times New Roman,serif}"
    );

    #[test]
    fn only_the_named_faces_stay_and_only_with_their_woff2() {
        let (css, kept) = filter_font_faces(CSS, &["KaTeX_Main-Regular"]);
        assert_eq!(kept, ["KaTeX_Main-Regular.woff2"]);
        assert_eq!(
            css,
            "@font-face{font-display:block;font-family:KaTeX_Main;font-style:normal;\
             font-weight:400;src:url(fonts/KaTeX_Main-Regular.woff2) format(\"woff2\")}\
             .katex{font:normal 1.21em KaTeX_Main,Times New Roman,serif}"
        );
        assert!(!css.contains("AMS") && !css.contains(".ttf") && !css.contains(".woff)"));
    }

    #[test]
    fn no_face_named_drops_every_font_face_and_keeps_the_rest() {
        let (css, kept) = filter_font_faces(CSS, &[]);
        assert!(kept.is_empty());
        assert_eq!(
            css,
            ".katex{font:normal 1.21em KaTeX_Main,Times New Roman,serif}"
        );
    }
}
