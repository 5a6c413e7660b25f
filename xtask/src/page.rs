//! `cargo xtask build`: the page's release `dist/` and the size of its wasm.

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

use flate2::{write::GzEncoder, Compression};

use crate::root;
use crate::tools::{path_with_binaryen, setup_web};

/// The release build's output, under the workspace root.
const DIST: &str = "dist";

/// The release `dist/` directory.
pub fn dist() -> PathBuf {
    root().join(DIST)
}

/// The release `dist/`, if it has been built (it has an index.html); says how to build it
/// otherwise.
pub fn built_dist() -> Result<PathBuf, ()> {
    let dist = dist();
    if dist.join("index.html").exists() {
        Ok(dist)
    } else {
        eprintln!(
            "xtask: {} has no index.html; run `cargo xtask build`",
            dist.display()
        );
        Err(())
    }
}

/// `cargo xtask build`: the JavaScript bundles ([`crate::js::bundle`]), then a release
/// `dist/` whose paths are relative (`--public-url ./`), so it works from any sub-path (GitHub
/// Pages) and requests nothing from other hosts.
pub fn build() -> Result<(), ()> {
    setup_web(false)?;
    crate::js::bundle()?;
    eprintln!("xtask: $ trunk build --release --public-url ./");
    let status = Command::new("trunk")
        .args(["build", "--release", "--public-url", "./"])
        .current_dir(root())
        .env("PATH", path_with_binaryen())
        // Trunk's log on stderr with xtask's own, so that `bench --page --json` prints JSON
        // alone on stdout.
        .stdout(std::process::Stdio::from(std::io::stderr()))
        .status();
    match status {
        Ok(s) if s.success() => {}
        other => {
            eprintln!("xtask: trunk build failed ({other:?})");
            return Err(());
        }
    }
    externalize_start_script(&dist())?;
    report_sizes(&dist());
    within_budget(first_frame_total(&dist()).1)
}

/// The page's size budget: what the browser loads before the page's first frame, gzipped
/// (under 1.5 MB). The parts a student uses later ([`AFTER_FIRST_FRAME`]) load on demand
/// and are reported apart.
pub const PAGE_BUDGET_GZ: u64 = 1_500_000;

/// The files of `dist/` the page fetches only once it has drawn its first frame
/// (`<body data-first-frame-ms>`): CodeMirror (the editor starts as a plain text box) and
/// KaTeX with its font (the equations panel). The screenshot stage checks, from the
/// browser's own resource timing, that each of them is fetched after the first frame.
pub const AFTER_FIRST_FRAME: [&str; 3] = ["js/editor.js", "js/math.js", "js/math.woff2"];

/// Whether `path` (under `dir`) is one of [`AFTER_FIRST_FRAME`].
fn after_first_frame(dir: &Path, path: &Path) -> bool {
    path.strip_prefix(dir).is_ok_and(|rel| {
        let rel = rel.to_string_lossy().replace('\\', "/");
        AFTER_FIRST_FRAME.contains(&rel.as_str())
    })
}

/// Err, saying by how much, when the gzipped total `gz` is over [`PAGE_BUDGET_GZ`]: the
/// release build fails rather than ship a page over its budget.
pub fn within_budget(gz: u64) -> Result<(), ()> {
    if gz <= PAGE_BUDGET_GZ {
        eprintln!(
            "xtask: the page is {gz} bytes gzipped, within its {PAGE_BUDGET_GZ} byte budget ({} to spare)",
            PAGE_BUDGET_GZ - gz
        );
        Ok(())
    } else {
        eprintln!(
            "xtask: the page is {gz} bytes gzipped, over its {PAGE_BUDGET_GZ} byte budget by {}",
            gz - PAGE_BUDGET_GZ
        );
        Err(())
    }
}

/// Trunk writes its start-up code as an inline `<script type="module">` in `index.html`,
/// which the page's strict Content-Security-Policy (no `'unsafe-inline'`) refuses; this moves
/// each inline script into a file of `dist/` named after its content and points a
/// `<script type="module" src>` at it.
fn externalize_start_script(dist: &Path) -> Result<(), ()> {
    let index = dist.join("index.html");
    let html = std::fs::read_to_string(&index)
        .map_err(|e| eprintln!("xtask: read {}: {e}", index.display()))?;
    let (html, files) = externalize_inline_scripts(&without_wasm_preload(&html));
    for (name, code) in &files {
        std::fs::write(dist.join(name), code).map_err(|e| eprintln!("xtask: write {name}: {e}"))?;
        eprintln!("xtask: moved an inline script of index.html into {name}");
    }
    std::fs::write(&index, html).map_err(|e| eprintln!("xtask: write index.html: {e}"))
}

/// `html` without Trunk's `<link rel="preload" ... as="fetch" type="application/wasm">`. In
/// headless Chromium (156) on the loopback server that preload (crossorigin, with integrity)
/// sometimes never completes, and the start-up's own fetch of the same file then waits on it
/// for ever: no first frame and no error, three first loads in four in one measurement, none
/// in five without it. The start-up script fetches the wasm itself a few ms later anyway.
pub fn without_wasm_preload(html: &str) -> String {
    let mut out = String::with_capacity(html.len());
    let mut rest = html;
    while let Some(open) = rest.find("<link rel=\"preload\"") {
        let Some(end) = rest[open..].find('>').map(|k| open + k + 1) else {
            break;
        };
        let tag = &rest[open..end];
        out.push_str(&rest[..open]);
        if !(tag.contains("type=\"application/wasm\"") && tag.contains("as=\"fetch\"")) {
            out.push_str(tag);
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// `html` with every inline `<script ...>code</script>` (no `src`) replaced by
/// `<script ... src="./start-HASH.js"></script>`, and the files to write (name, code).
pub fn externalize_inline_scripts(html: &str) -> (String, Vec<(String, String)>) {
    let mut out = String::with_capacity(html.len());
    let mut files = Vec::new();
    let mut rest = html;
    while let Some(open) = rest.find("<script") {
        let Some(tag_end) = rest[open..].find('>').map(|k| open + k) else {
            break;
        };
        let tag = &rest[open..tag_end];
        let Some(close) = rest[tag_end..].find("</script>").map(|k| tag_end + k) else {
            break;
        };
        let code = &rest[tag_end + 1..close];
        out.push_str(&rest[..open]);
        if tag.contains(" src=") || code.trim().is_empty() {
            out.push_str(&rest[open..close + "</script>".len()]);
        } else {
            let name = format!("start-{:016x}.js", fnv1a(code.as_bytes()));
            out.push_str(&format!("{tag} src=\"./{name}\"></script>"));
            files.push((name, code.to_string()));
        }
        rest = &rest[close + "</script>".len()..];
    }
    out.push_str(rest);
    (out, files)
}

/// FNV-1a, 64 bits: a content name that changes when the code does.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Counts the bytes written through it.
struct Counter(u64);

impl Write for Counter {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0 += buf.len() as u64;
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// The size in bytes of `data` gzipped at level 9 (as `gzip -9`; deflate implementations
/// differ by a few bytes in a thousand).
pub fn gzip_len(mut data: impl Read) -> io::Result<u64> {
    let mut gz = GzEncoder::new(Counter(0), Compression::best());
    io::copy(&mut data, &mut gz)?;
    Ok(gz.finish()?.0)
}

/// Each .wasm in `dir` with its raw and gzipped (level 9) size in bytes.
pub fn wasm_sizes(dir: &Path) -> Vec<(PathBuf, u64, Option<u64>)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "wasm") {
            let raw = entry.metadata().map(|m| m.len()).unwrap_or(0);
            let gz = std::fs::File::open(&path).and_then(gzip_len).ok();
            out.push((path, raw, gz));
        }
    }
    out
}

/// Every file under `dir` (recursively, sorted by path) with its raw and gzipped (level 9)
/// size in bytes: what the page downloads in all.
pub fn all_sizes(dir: &Path) -> Vec<(PathBuf, u64, u64)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let raw = entry.metadata().map(|m| m.len()).unwrap_or(0);
                let gz = std::fs::File::open(&path).and_then(gzip_len).unwrap_or(raw);
                out.push((path, raw, gz));
            }
        }
    }
    out.sort();
    out
}

/// The extensions of what the browser loads: code, styles and any font they name (the page
/// ships none now: its formulas are MathML, drawn with the browser's own math font).
pub const PAGE_EXTENSIONS: [&str; 4] = ["wasm", "js", "css", "woff2"];

/// What the browser loads of `dir`: the [`PAGE_EXTENSIONS`] files of [`all_sizes`] (the
/// JavaScript bundles in `js/`, their fonts, wasm-bindgen's `snippets/` included), sorted by
/// path.
pub fn page_files(dir: &Path) -> Vec<(PathBuf, u64, u64)> {
    all_sizes(dir)
        .into_iter()
        .filter(|(path, _, _)| {
            path.extension()
                .is_some_and(|e| PAGE_EXTENSIONS.iter().any(|x| e == *x))
        })
        .collect()
}

/// The sum of [`page_files`]: (raw, gzipped) bytes.
pub fn page_total(dir: &Path) -> (u64, u64) {
    page_files(dir)
        .iter()
        .fold((0, 0), |(r, g), (_, raw, gz)| (r + raw, g + gz))
}

/// The sum of the [`page_files`] the page loads before its first frame (all but
/// [`AFTER_FIRST_FRAME`]): (raw, gzipped) bytes, what [`PAGE_BUDGET_GZ`] bounds.
pub fn first_frame_total(dir: &Path) -> (u64, u64) {
    page_files(dir)
        .iter()
        .filter(|(path, _, _)| !after_first_frame(dir, path))
        .fold((0, 0), |(r, g), (_, raw, gz)| (r + raw, g + gz))
}

/// One line of [`report_sizes`].
fn size_line(path: &Path, raw: u64, gz: Option<u64>) -> String {
    let mb = |b: u64| b as f64 / 1_000_000.0;
    match gz {
        Some(gz) => format!(
            "xtask: {}: {:.2} MB raw, {:.2} MB gzipped",
            path.display(),
            mb(raw),
            mb(gz)
        ),
        None => format!("xtask: {}: {:.2} MB raw", path.display(), mb(raw)),
    }
}

/// Prints each file the browser loads from `dir` with its raw and gzipped (level 9) size,
/// and their total.
fn report_sizes(dir: &Path) {
    for (path, raw, gz) in page_files(dir) {
        eprintln!("{}", size_line(&path, raw, Some(gz)));
    }
    let (raw, gz) = page_total(dir);
    eprintln!(
        "{}",
        size_line(&dir.join("(wasm + js + css + fonts)"), raw, Some(gz))
    );
    let (raw, gz) = first_frame_total(dir);
    eprintln!(
        "{}",
        size_line(&dir.join("(before the first frame)"), raw, Some(gz))
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::read::GzDecoder;

    /// A pseudo-random (incompressible) byte string.
    fn noise(n: usize) -> Vec<u8> {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x as u8
            })
            .collect()
    }

    #[test]
    fn gzip_len_is_the_length_of_a_gzip_stream_that_decodes_back() {
        let data = [b"idlab ".repeat(10_000), noise(10_000)].concat();
        let len = gzip_len(&data[..]).expect("gzip in memory");
        let mut gz = GzEncoder::new(Vec::new(), Compression::best());
        gz.write_all(&data).expect("gzip in memory");
        let stream = gz.finish().expect("gzip in memory");
        assert_eq!(len, stream.len() as u64);
        let mut back = Vec::new();
        GzDecoder::new(&stream[..])
            .read_to_end(&mut back)
            .expect("gunzip");
        assert_eq!(back, data);
        // The repeated text shrinks to almost nothing, the noise not at all.
        assert!(len > 10_000 && len < 10_500, "{len}");
    }

    #[test]
    fn the_wasm_preload_goes_and_other_links_stay() {
        let html = "<head><link rel=\"modulepreload\" href=\"./a.js\"><link rel=\"preload\" href=\"./a_bg.wasm\" crossorigin=\"anonymous\" as=\"fetch\" type=\"application/wasm\"><link rel=\"preload\" href=\"./f.woff2\" as=\"font\"></head>";
        let out = without_wasm_preload(html);
        assert_eq!(
            out,
            "<head><link rel=\"modulepreload\" href=\"./a.js\"><link rel=\"preload\" href=\"./f.woff2\" as=\"font\"></head>"
        );
        assert_eq!(without_wasm_preload(&out), out);
    }

    #[test]
    fn inline_scripts_move_to_files_and_others_stay() {
        let html = "<head><script src=\"./csp-watch.js\"></script>\n<script type=\"module\">\nimport init from './a.js';\nawait init();\n</script></head><body>x</body>";
        let (out, files) = externalize_inline_scripts(html);
        assert_eq!(files.len(), 1);
        let (name, code) = &files[0];
        assert!(
            name.starts_with("start-") && name.ends_with(".js"),
            "{name}"
        );
        assert!(code.contains("await init();"));
        assert!(
            out.contains(&format!(
                "<script type=\"module\" src=\"./{name}\"></script>"
            )),
            "{out}"
        );
        assert!(out.contains("<script src=\"./csp-watch.js\"></script>"));
        assert!(
            !out.contains("import init"),
            "no inline code is left: {out}"
        );
        assert!(out.ends_with("<body>x</body>"));
        // The same code, the same name; other code, another.
        let (_, again) = externalize_inline_scripts(html);
        assert_eq!(again[0].0, *name);
        let (_, other) = externalize_inline_scripts("<script>let a = 2;</script>");
        assert_ne!(other[0].0, *name);
    }

    #[test]
    fn an_empty_input_is_a_gzip_header_and_trailer() {
        // 10 bytes of header, 2 of an empty deflate block, 8 of CRC and length.
        assert_eq!(gzip_len(io::empty()).expect("gzip in memory"), 20);
    }

    #[test]
    fn wasm_sizes_lists_only_the_wasm_files() {
        let dir = std::env::temp_dir().join(format!("idlab-xtask-sizes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        std::fs::write(dir.join("app_bg.wasm"), noise(4000)).expect("write");
        std::fs::write(dir.join("index.html"), "<!doctype html>").expect("write");
        let sizes = wasm_sizes(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(sizes.len(), 1);
        let (path, raw, gz) = &sizes[0];
        assert!(path.ends_with("app_bg.wasm"));
        assert_eq!(*raw, 4000);
        let gz = gz.expect("gzipped size");
        assert!(gz > 4000 && gz < 4100, "noise does not compress: {gz}");
    }

    #[test]
    fn all_sizes_counts_every_file_in_sub_folders_too() {
        let dir = std::env::temp_dir().join(format!("idlab-xtask-all-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("js")).expect("temp dir");
        std::fs::write(dir.join("index.html"), "<!doctype html>").expect("write");
        std::fs::write(dir.join("js").join("charts.js"), noise(3000)).expect("write");
        let sizes = all_sizes(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        let names: Vec<_> = sizes
            .iter()
            .map(|(p, _, _)| {
                p.file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        assert_eq!(names, ["index.html", "charts.js"]);
        assert_eq!(sizes[1].1, 3000);
        assert!(sizes[1].2 > 3000, "noise does not compress");
    }

    #[test]
    fn the_budget_holds_at_its_limit_and_fails_one_byte_over() {
        assert!(within_budget(PAGE_BUDGET_GZ).is_ok());
        assert!(within_budget(PAGE_BUDGET_GZ + 1).is_err());
        assert!(within_budget(0).is_ok());
    }

    #[test]
    fn the_page_total_counts_wasm_js_css_and_fonts_in_every_folder() {
        let dir = std::env::temp_dir().join(format!("idlab-xtask-page-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("js")).expect("temp dir");
        std::fs::write(dir.join("a_bg.wasm"), noise(3000)).expect("write");
        std::fs::write(dir.join("a.js"), noise(1000)).expect("write");
        std::fs::write(dir.join("js").join("editor.js"), noise(2000)).expect("write");
        std::fs::write(dir.join("style.css"), noise(500)).expect("write");
        std::fs::write(dir.join("index.html"), noise(700)).expect("write");
        std::fs::create_dir_all(dir.join("js").join("fonts")).expect("temp dir");
        std::fs::write(dir.join("js").join("fonts").join("f.woff2"), noise(400)).expect("write");
        std::fs::write(dir.join("js").join("fonts").join("f.ttf"), noise(900)).expect("write");
        let files = page_files(&dir);
        let (raw, gz) = page_total(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(files.len(), 5, "{files:?}");
        assert_eq!(
            raw, 6900,
            "the html and a font the CSS does not name are not counted"
        );
        // Noise does not compress: a little more than the raw bytes, 20 bytes of frame each.
        assert!(gz > raw && gz < raw + 5 * 100, "{gz}");
    }

    #[test]
    fn the_first_frame_total_leaves_out_what_loads_after_it() {
        let dir = std::env::temp_dir().join(format!("idlab-xtask-first-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("js")).expect("temp dir");
        std::fs::write(dir.join("a_bg.wasm"), noise(3000)).expect("write");
        std::fs::write(dir.join("js").join("charts.js"), noise(1000)).expect("write");
        std::fs::write(dir.join("js").join("editor.js"), noise(2000)).expect("write");
        std::fs::write(dir.join("js").join("math.js"), noise(500)).expect("write");
        std::fs::write(dir.join("js").join("math.woff2"), noise(400)).expect("write");
        // A file of the same name elsewhere is loaded at start and counted.
        std::fs::write(dir.join("editor.js"), noise(700)).expect("write");
        let all = page_total(&dir);
        let first = first_frame_total(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(all.0, 7600);
        assert_eq!(first.0, 4700, "wasm, charts.js and the top-level editor.js");
        assert!(first.1 < all.1);
    }

    #[test]
    fn size_lines_read_in_megabytes() {
        assert_eq!(
            size_line(Path::new("dist/a_bg.wasm"), 2_345_678, Some(834_567)),
            "xtask: dist/a_bg.wasm: 2.35 MB raw, 0.83 MB gzipped"
        );
        assert_eq!(
            size_line(Path::new("dist/a_bg.wasm"), 1_000_000, None),
            "xtask: dist/a_bg.wasm: 1.00 MB raw"
        );
    }
}
