//! The "Equations" panel's formulas typeset at build time (part of `cargo xtask js`, before
//! esbuild): every TeX source of `crates/web/src/equations_tex.rs` (compiled into xtask as
//! it is, so the list cannot drift from the page's) goes to `web/prerender/math.mjs`, which
//! runs KaTeX under node and writes `target/prerender/mathml.json` (source -> MathML), which
//! the `web/js/math.js` bundle imports, and the font the MathML is drawn with: STIX Two Math
//! (from npm) cut to the characters the formulas draw, [`FONT`] beside the bundles (named by
//! `@font-face` in `web/style.css`). The page then ships no KaTeX and a font of about 13 KB,
//! and a formula KaTeX refuses, or a character the font lacks, fails the build, not the page.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::root;

#[allow(dead_code)]
#[path = "../../crates/web/src/equations/tex.rs"]
mod equations_tex;

/// Where the sources and their MathML go (imported by `web/js/math.js`).
const OUT: &str = "target/prerender";
/// The node program, in the npm project (it loads KaTeX from `web/node_modules`).
const SCRIPT: &str = "web/prerender/math.mjs";

/// Every formula the panel shows, in order: eq. 24, then each block's lines.
pub fn sources() -> Vec<&'static str> {
    let mut all = vec![equations_tex::MOTION_TEX];
    for block in equations_tex::BLOCKS.iter() {
        all.extend(block.tex.iter().copied());
    }
    all
}

/// The cut font, in the bundles' folder (`dist/js/`).
pub const FONT: &str = "math.woff2";

/// The MathML file the bundle imports.
pub fn mathml_path() -> PathBuf {
    root().join(OUT).join("mathml.json")
}

fn write_sources(dir: &Path) -> Result<PathBuf, ()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| eprintln!("xtask: js: create {}: {e}", dir.display()))?;
    let path = dir.join("tex.json");
    let json = serde_json::to_string(&sources()).map_err(|e| eprintln!("xtask: js: {e}"))?;
    std::fs::write(&path, json)
        .map_err(|e| eprintln!("xtask: js: write {}: {e}", path.display()))?;
    Ok(path)
}

/// Checks what node wrote: one MathML string per source, each a block `<math>`.
pub fn check_output(json: &str, sources: &[&str]) -> Result<usize, String> {
    let map: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(json).map_err(|e| format!("not a JSON object: {e}"))?;
    for tex in sources {
        let Some(mathml) = map.get(*tex).and_then(|v| v.as_str()) else {
            return Err(format!("no MathML for {tex:?}"));
        };
        if !mathml.contains("<math") || !mathml.contains("display=\"block\"") {
            return Err(format!("not a display <math> for {tex:?}: {mathml:.80}"));
        }
    }
    Ok(map.len())
}

/// Typesets every source into [`mathml_path`], and writes the font into `js_out`.
pub fn write(js_out: &Path) -> Result<(), ()> {
    let dir = root().join(OUT);
    let input = write_sources(&dir)?;
    let output = mathml_path();
    let _ = std::fs::remove_file(&output);
    let script = root().join(SCRIPT);
    let font = js_out.join(FONT);
    eprintln!(
        "xtask: $ node {} {} {} {}",
        script.display(),
        input.display(),
        output.display(),
        font.display()
    );
    match Command::new("node")
        .arg(&script)
        .arg(&input)
        .arg(&output)
        .arg(&font)
        .status()
    {
        Ok(s) if s.success() => {}
        other => {
            eprintln!("xtask: js: typesetting the formulas failed ({other:?})");
            return Err(());
        }
    }
    let json = std::fs::read_to_string(&output)
        .map_err(|e| eprintln!("xtask: js: read {}: {e}", output.display()))?;
    let n = check_output(&json, &sources()).map_err(|e| eprintln!("xtask: js: {e}"))?;
    eprintln!(
        "xtask: js: {n} formulas typeset to MathML ({} bytes)",
        json.len()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_formula_of_the_panel_is_a_source_once() {
        let all = sources();
        let lines: usize = equations_tex::BLOCKS.iter().map(|b| b.tex.len()).sum();
        assert_eq!(all.len(), lines + 1);
        let mut unique = all.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), all.len());
    }

    #[test]
    fn the_output_check_names_a_missing_or_inline_formula() {
        let srcs = ["a", "b"];
        let good = r#"{"a":"<span class=\"katex\"><math display=\"block\"></math></span>","b":"<math display=\"block\"></math>"}"#;
        assert_eq!(check_output(good, &srcs), Ok(2));
        let missing = r#"{"a":"<math display=\"block\"></math>"}"#;
        assert!(check_output(missing, &srcs).is_err_and(|e| e.contains("\"b\"")));
        let inline = r#"{"a":"<math display=\"block\"></math>","b":"<math></math>"}"#;
        assert!(check_output(inline, &srcs).is_err_and(|e| e.contains("\"b\"")));
        assert!(check_output("[1]", &srcs).is_err());
    }
}
