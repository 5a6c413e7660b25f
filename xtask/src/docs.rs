//! `cargo xtask docs`: the book (`docs/`, mdBook) built into `target/book/`, then every
//! relative link of the book and of the README checked: each must name a file that exists and,
//! with a `#`, a heading of it (the anchor mdBook and GitHub give it); a chapter's link must
//! stay inside `docs/` (the published book holds nothing else); every chapter in `docs/`
//! must be listed in `SUMMARY.md`; and a repository path written as code (`crates/...`,
//! `xtask/...`, ...) must exist, so the book follows the files when they move.

use std::collections::{BTreeMap, HashSet};
use std::fmt;
use std::path::{Component, Path, PathBuf};

use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

use crate::{root, run, tools};

/// The book's folder, under the workspace root.
const BOOK: &str = "docs";
/// The top folders of the repository whose paths, written as code in the text, are checked.
/// (Not `.github/`: the instructors' chapter names paths in the students' repositories.)
const REPO_FOLDERS: [&str; 6] = ["crates/", "xtask/", "assets/", "web/", "bench/", "docs/"];
/// Where the book is built, under the workspace root (the Pages workflow copies it to
/// `dist/book/`).
const OUT: &str = "target/book";

/// Builds the book with the pinned mdBook, then checks the links of the book and the README.
pub fn docs() -> Result<(), ()> {
    let root = root();
    tools::ensure_mdbook()?;
    let book = root.join(BOOK);
    let out = root.join(OUT);
    run(
        "mdbook",
        &[
            "build",
            &book.to_string_lossy(),
            "--dest-dir",
            &out.to_string_lossy(),
        ],
    )?;
    let broken = check_links(&root);
    if broken.is_empty() {
        eprintln!(
            "xtask: the book is in {}; every link of the book and the README resolves",
            out.join("index.html").display()
        );
        return Ok(());
    }
    for b in &broken {
        eprintln!("xtask: {b}");
    }
    eprintln!("xtask: {} broken link(s)", broken.len());
    Err(())
}

/// A link that does not resolve, or a chapter the book leaves out.
#[derive(Debug, PartialEq, Eq)]
pub struct Broken {
    /// The markdown file, relative to the workspace root.
    pub file: PathBuf,
    /// 1-based line of the link (0 for a problem of the whole file).
    pub line: usize,
    /// The link as written.
    pub link: String,
    /// What is wrong.
    pub why: String,
}

impl fmt::Display for Broken {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: ({}) {}",
            self.file.display(),
            self.line,
            self.link,
            self.why
        )
    }
}

/// The parser's options as mdBook 0.5 sets them (so headings and links read the same).
fn options() -> Options {
    Options::ENABLE_TABLES
        | Options::ENABLE_FOOTNOTES
        | Options::ENABLE_STRIKETHROUGH
        | Options::ENABLE_TASKLISTS
        | Options::ENABLE_HEADING_ATTRIBUTES
}

/// A heading's anchor as mdBook (and, for these texts, GitHub) makes it: lower case, letters,
/// digits, `_` and `-` kept, white space to `-`, everything else dropped.
fn anchor_of(text: &str) -> String {
    text.trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| {
            if c.is_alphanumeric() || c == '_' || c == '-' {
                Some(c)
            } else if c.is_whitespace() {
                Some('-')
            } else {
                None
            }
        })
        .collect()
}

/// What one markdown file holds for the check: its links and the repository paths it names
/// as code (with their lines), and its anchors.
struct Scanned {
    links: Vec<(usize, String)>,
    paths: Vec<(usize, String)>,
    anchors: HashSet<String>,
}

/// Folders that builds and installs make, not git: a path into one is not checked (a fresh
/// clone has none of them when the book is checked).
const BUILT: [&str; 4] = ["node_modules", "target/", "dist/", "artifacts/"];

/// The repository path a code span names, if it is one: it starts with one of
/// [`REPO_FOLDERS`] and is a plain path (no space, wildcard or placeholder), with a
/// `:LINE` suffix dropped.
fn repo_path(code: &str) -> Option<&str> {
    if !REPO_FOLDERS.iter().any(|f| code.starts_with(f))
        || code.contains(|c: char| c.is_whitespace() || "*<>{}[]$".contains(c))
        || BUILT.iter().any(|b| code.contains(b))
    {
        return None;
    }
    Some(match code.rsplit_once(':') {
        Some((path, line)) if line.chars().all(|c| c.is_ascii_digit()) => path,
        _ => code,
    })
}

/// The links and heading anchors of a markdown text; code blocks and code spans hold none.
fn scan(text: &str) -> Scanned {
    let line_of = |offset: usize| text[..offset].matches('\n').count() + 1;
    let mut links = Vec::new();
    let mut paths = Vec::new();
    let mut anchors = HashSet::new();
    // The heading being read: its explicit id, if any, and its text so far.
    let mut heading: Option<(Option<String>, String)> = None;
    for (event, range) in Parser::new_ext(text, options()).into_offset_iter() {
        match event {
            Event::Start(Tag::Link { dest_url, .. } | Tag::Image { dest_url, .. }) => {
                links.push((line_of(range.start), dest_url.into_string()));
            }
            Event::Start(Tag::Heading { id, .. }) => {
                heading = Some((id.map(|i| i.into_string()), String::new()));
            }
            Event::Code(t) => {
                if let Some(p) = repo_path(&t) {
                    paths.push((line_of(range.start), p.to_string()));
                }
                if let Some((_, s)) = heading.as_mut() {
                    s.push_str(&t);
                }
            }
            Event::Text(t) => {
                if let Some((_, s)) = heading.as_mut() {
                    s.push_str(&t);
                }
            }
            Event::End(TagEnd::Heading(_)) => {
                if let Some((id, s)) = heading.take() {
                    let base = id.unwrap_or_else(|| anchor_of(&s));
                    // A repeated heading gets `-1`, `-2`, ... as mdBook numbers them.
                    let mut unique = base.clone();
                    let mut n = 0;
                    while !anchors.insert(unique.clone()) {
                        n += 1;
                        unique = format!("{base}-{n}");
                    }
                }
            }
            _ => {}
        }
    }
    // A reference-style link (`[x][ref]` with `[ref]: target`) arrives above as its target.
    Scanned {
        links,
        paths,
        anchors,
    }
}

/// Whether `link` leaves the repository's files: a URL with a scheme (`https:`, `mailto:`).
fn is_external(link: &str) -> bool {
    let before = link.split(['/', '#', '?']).next().unwrap_or("");
    before.contains(':')
}

/// `path` with `.` and `..` folded, without touching the file system.
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other),
        }
    }
    out
}

/// The markdown files the check reads: the README and every `.md` under the book's folder,
/// relative to `root`, in name order.
fn markdown_files(root: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            return;
        };
        let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
        entries.sort();
        for path in entries {
            let rel = dir.join(path.file_name().unwrap_or_default());
            if path.is_dir() {
                walk(root, &rel, out);
            } else if rel.extension().is_some_and(|e| e == "md") {
                out.push(rel);
            }
        }
    }
    let mut files = vec![PathBuf::from("README.md")];
    walk(root, Path::new(BOOK), &mut files);
    files.retain(|f| root.join(f).is_file());
    files
}

/// Every broken link of the README and the book under `root`, and every chapter that
/// `SUMMARY.md` leaves out.
pub fn check_links(root: &Path) -> Vec<Broken> {
    let files = markdown_files(root);
    let mut scanned = BTreeMap::new();
    for f in &files {
        match std::fs::read_to_string(root.join(f)) {
            Ok(text) => {
                scanned.insert(f.clone(), scan(&text));
            }
            Err(e) => eprintln!("xtask: cannot read {}: {e}", f.display()),
        }
    }
    let book = Path::new(BOOK);
    let summary = book.join("SUMMARY.md");
    let mut broken = Vec::new();
    // The chapters SUMMARY.md links to.
    let mut listed = HashSet::new();
    for (file, s) in &scanned {
        for (line, path) in &s.paths {
            if !root.join(path).exists() {
                broken.push(Broken {
                    file: file.clone(),
                    line: *line,
                    link: path.clone(),
                    why: format!("names {path}, which does not exist"),
                });
            }
        }
        let in_book = file.starts_with(book);
        let dir = file.parent().unwrap_or(Path::new(""));
        for (line, link) in &s.links {
            let bad = |why: String| Broken {
                file: file.clone(),
                line: *line,
                link: link.clone(),
                why,
            };
            if is_external(link) {
                continue;
            }
            let (path, anchor) = match link.split_once('#') {
                Some((p, a)) => (p, Some(a)),
                None => (link.as_str(), None),
            };
            if path.starts_with('/') {
                broken.push(bad(
                    "an absolute path: it breaks under the site's sub-path; write it relative"
                        .into(),
                ));
                continue;
            }
            let target = if path.is_empty() {
                file.clone()
            } else {
                normalize(&dir.join(path))
            };
            if in_book && !target.starts_with(book) {
                broken.push(bad(format!(
                    "{} is outside {BOOK}/: the published book does not hold it (name the \
                     file in code, or link it by its full address)",
                    target.display()
                )));
                continue;
            }
            if !root.join(&target).exists() {
                broken.push(bad(format!("{} does not exist", target.display())));
                continue;
            }
            if *file == summary {
                listed.insert(target.clone());
            }
            let Some(anchor) = anchor.filter(|a| !a.is_empty()) else {
                continue;
            };
            match scanned.get(&target) {
                Some(t) if t.anchors.contains(anchor) => {}
                Some(_) => broken.push(bad(format!(
                    "{} has no heading whose anchor is #{anchor}",
                    target.display()
                ))),
                // An anchor into a file that is not markdown (or not read) is not checked.
                None => {}
            }
        }
    }
    if scanned.contains_key(&summary) {
        for file in scanned.keys() {
            if file.starts_with(book) && *file != summary && !listed.contains(file) {
                broken.push(Broken {
                    file: file.clone(),
                    line: 0,
                    link: String::new(),
                    why: "a chapter that SUMMARY.md does not list: the book leaves it out".into(),
                });
            }
        }
    }
    broken
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// A workspace of markdown files in a fresh temporary folder.
    struct Tree(PathBuf);

    impl Tree {
        fn new(name: &str, files: &[(&str, &str)]) -> Tree {
            let dir = std::env::temp_dir()
                .join(format!("idlab-xtask-docs-{name}-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            for (path, text) in files {
                let p = dir.join(path);
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(p, text).unwrap();
            }
            Tree(dir)
        }
    }

    impl Drop for Tree {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// A small book whose links all resolve; each test plants one fault in it.
    fn book(extra: &[(&'static str, &'static str)]) -> Vec<(&'static str, &'static str)> {
        let mut files = vec![
            (
                "README.md",
                "# idlab\n\nSee [the page](docs/page.md#scripting-the-page-windowidlab), \
                 [the map](ARCHITECTURE.md), [a site](https://example.org/x.md) and \
                 ![a picture](docs/images/page.png).\n",
            ),
            ("ARCHITECTURE.md", "# Architecture\n"),
            ("docs/images/page.png", "png"),
            (
                "docs/SUMMARY.md",
                "# Summary\n\n- [The page](page.md)\n- [Testing](testing.md)\n",
            ),
            (
                "docs/page.md",
                "# The page\n\n## Scripting the page: `window.idlab`\n\n## Notes\n\n## Notes\n\n\
                 Back to [the top](#the-page), the second [notes](#notes-1), \
                 [tests](testing.md#the-stages).\n\n```md\n[not a link](nowhere.md)\n```\n\n\
                 and `[nor this](nowhere.md)`.\n",
            ),
            ("docs/testing.md", "# Testing\n\n## The stages\n"),
        ];
        files.extend_from_slice(extra);
        files
    }

    fn broken(name: &str, extra: &[(&'static str, &'static str)]) -> Vec<Broken> {
        let tree = Tree::new(name, &book(extra));
        check_links(&tree.0)
    }

    #[test]
    fn a_book_whose_links_all_resolve_passes() {
        assert_eq!(broken("good", &[]), []);
    }

    #[test]
    fn a_planted_link_to_a_missing_file_is_reported_with_its_file_and_line() {
        let found = broken(
            "missing",
            &[(
                "docs/testing.md",
                "# Testing\n\n## The stages\n\nSee [the bench](bench.md).\n",
            )],
        );
        assert_eq!(
            found,
            [Broken {
                file: PathBuf::from("docs/testing.md"),
                line: 5,
                link: "bench.md".into(),
                why: "docs/bench.md does not exist".into(),
            }]
        );
    }

    #[test]
    fn a_link_to_a_missing_heading_is_reported() {
        let found = broken(
            "anchor",
            &[(
                "README.md",
                "# idlab\n\n[window.idlab](docs/page.md#window-idlab) [ok](docs/page.md#notes)\n",
            )],
        );
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].link, "docs/page.md#window-idlab");
        assert!(found[0].why.contains("no heading"), "{}", found[0].why);
    }

    #[test]
    fn a_chapter_linking_out_of_the_book_is_reported_even_when_the_file_exists() {
        let found = broken(
            "outside",
            &[(
                "docs/testing.md",
                "# Testing\n\n## The stages\n\n[the map](../ARCHITECTURE.md)\n",
            )],
        );
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(found[0].why.contains("outside docs/"), "{}", found[0].why);
    }

    #[test]
    fn an_absolute_path_is_reported() {
        let found = broken(
            "absolute",
            &[("README.md", "# idlab\n\n[x](/docs/page.md)\n")],
        );
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(found[0].why.contains("absolute"), "{}", found[0].why);
    }

    #[test]
    fn a_chapter_missing_from_the_summary_is_reported() {
        let found = broken("unlisted", &[("docs/orphan.md", "# Orphan\n")]);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].file, PathBuf::from("docs/orphan.md"));
        assert!(found[0].why.contains("SUMMARY.md"), "{}", found[0].why);
    }

    #[test]
    fn paths_into_built_folders_are_not_repository_paths() {
        assert_eq!(repo_path("web/node_modules/"), None);
        assert_eq!(repo_path("crates/web/target/x"), None);
        assert_eq!(repo_path("web/index.html:12"), Some("web/index.html"));
    }

    #[test]
    fn a_repository_path_written_as_code_must_exist() {
        let found = broken(
            "paths",
            &[(
                "docs/testing.md",
                "# Testing\n\n## The stages\n\n`docs/page.md:3` exists, `docs/gone.rs` does \
                 not; `docs/*.md`, `web/js/<entry>.js` and `target/book` are not checked.\n",
            )],
        );
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].link, "docs/gone.rs");
        assert_eq!(found[0].line, 5);
    }

    #[test]
    fn anchors_are_made_as_mdbook_makes_them() {
        assert_eq!(
            anchor_of("Scripting the page: window.idlab"),
            "scripting-the-page-windowidlab"
        );
        assert_eq!(
            anchor_of("The applied script's grade"),
            "the-applied-scripts-grade"
        );
        assert_eq!(
            anchor_of("A ghost run: #compare-with"),
            "a-ghost-run-compare-with"
        );
        let s = scan("# A\n\n## A\n\n## B {#custom}\n");
        for a in ["a", "a-1", "custom"] {
            assert!(s.anchors.contains(a), "{a} in {:?}", s.anchors);
        }
    }

    #[test]
    fn urls_with_a_scheme_are_external() {
        assert!(is_external("https://rhai.rs"));
        assert!(is_external("mailto:x@example.org"));
        assert!(!is_external("page.md#a:b"));
        assert!(!is_external("docs/page.md"));
    }
}
