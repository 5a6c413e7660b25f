//! A crate's module graph, read from its sources: the modules (from `lib.rs` down its `mod`
//! declarations, `#[path]` included), whether each is compiled for `wasm32` only or for tests
//! only, and the arrows: module A names module B when a path in A (a `use` item, or a
//! `crate::`, `super::` or `self::` path in code) reaches into B. A name re-exported by a
//! `pub use` counts as the module that defines it (the facade is not an arrow), and a
//! `pub use` item is no arrow itself. Comments, literals and `#[cfg(test)] mod .. { }` blocks
//! are skipped, as in the core's check.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::lex::{self, Tok};

/// One module of the crate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Module {
    /// Its file, under the crate's `src`.
    pub file: PathBuf,
    /// Compiled for `wasm32` only (`#[cfg(target_arch = "wasm32")]`, or in a `wasm32_only!`
    /// block, here or on a parent).
    pub wasm32: bool,
    /// Compiled for tests only (`#[cfg(test)]`, here or on a parent).
    pub test: bool,
}

/// Module `from` names module `to` on `line` of `from`'s file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Arrow {
    pub from: String,
    pub to: String,
    pub line: usize,
}

/// The modules, by path (`""` is the crate root, `view::scene` a module), and the arrows
/// between them, each (from, to) once, at its first line.
#[derive(Debug, Default)]
pub struct Graph {
    pub modules: BTreeMap<String, Module>,
    pub arrows: Vec<Arrow>,
}

fn join(module: &str, name: &str) -> String {
    if module.is_empty() {
        name.to_string()
    } else {
        format!("{module}::{name}")
    }
}

/// A `mod name;` declaration found in a file, with what its attributes say.
struct Declared {
    name: String,
    path: Option<String>,
    wasm32: bool,
    test: bool,
}

/// The out-of-line `mod` declarations of a (rustfmt-formatted) file: each `mod x;` line, with
/// the attribute lines just above it and whether it sits in a `wasm32_only! { .. }` block.
fn declarations(text: &str) -> Vec<Declared> {
    let (mut out, mut attrs, mut in_block) = (Vec::new(), Vec::<String>::new(), false);
    for line in text.lines() {
        let l = line.trim();
        if l.starts_with("wasm32_only!") && l.ends_with('{') {
            in_block = true;
            continue;
        }
        if in_block && line.starts_with('}') {
            in_block = false;
            continue;
        }
        if l.starts_with("#[") {
            attrs.push(l.to_string());
            continue;
        }
        let decl = l
            .strip_prefix("pub(crate) ")
            .or_else(|| l.strip_prefix("pub(super) "))
            .or_else(|| l.strip_prefix("pub "))
            .unwrap_or(l);
        if let Some(name) = decl.strip_prefix("mod ").and_then(|r| r.strip_suffix(';')) {
            let attr = |needle: &str| attrs.iter().any(|a| a.contains(needle));
            let path = attrs.iter().find_map(|a| {
                let rest = a.strip_prefix("#[path = \"")?;
                Some(rest[..rest.find('"')?].to_string())
            });
            out.push(Declared {
                name: name.trim().to_string(),
                path,
                wasm32: in_block || attr("target_arch = \"wasm32\""),
                test: attr("cfg(test)") || attr("cfg(all(test"),
            });
        }
        attrs.clear();
    }
    out
}

/// The file a declaration in `file` (of a module whose own files sit in `dir`) names.
fn child_file(src: &Path, file: &Path, d: &Declared) -> PathBuf {
    let here = file.parent().unwrap_or(Path::new(""));
    if let Some(p) = &d.path {
        return here.join(p);
    }
    let stem = file.file_stem().map(|s| s.to_string_lossy().into_owned());
    let dir = match stem.as_deref() {
        Some("mod" | "lib") => here.to_path_buf(),
        Some(stem) => here.join(stem),
        None => here.to_path_buf(),
    };
    let flat = dir.join(format!("{}.rs", d.name));
    if src.join(&flat).is_file() {
        flat
    } else {
        dir.join(&d.name).join("mod.rs")
    }
}

/// A path a file names: its segments as written, the name a `use` binds (`None` for a path in
/// code), whether it is a `pub use` (a re-export), and its line.
#[derive(Debug)]
struct Named {
    segments: Vec<String>,
    bound: Option<String>,
    reexport: bool,
    line: usize,
}

/// Parses the use tree at `i` under `prefix`; the index past it.
fn use_tree(
    t: &[(Tok, usize)],
    mut i: usize,
    prefix: &[String],
    reexport: bool,
    out: &mut Vec<Named>,
) -> usize {
    let mut segments = prefix.to_vec();
    loop {
        match t.get(i) {
            Some((Tok::Ident(w), line)) => {
                segments.push(w.clone());
                i += 1;
                if lex::path_sep(t.get(i)) {
                    i += 1;
                    continue;
                }
                let mut bound = segments.last().cloned();
                if lex::ident(t.get(i), "as") {
                    bound = match t.get(i + 1) {
                        Some((Tok::Ident(alias), _)) => Some(alias.clone()),
                        _ => bound,
                    };
                    i += 2;
                }
                if segments.last().is_some_and(|s| s == "self") {
                    segments.pop();
                    if bound.as_deref() == Some("self") {
                        bound = segments.last().cloned();
                    }
                }
                out.push(Named {
                    segments,
                    bound,
                    reexport,
                    line: *line,
                });
                return i;
            }
            Some((Tok::Punct('{'), _)) => {
                i += 1;
                while i < t.len() && !lex::punct(t.get(i), '}') {
                    let next = use_tree(t, i, &segments, reexport, out);
                    i = if lex::punct(t.get(next), ',') {
                        next + 1
                    } else {
                        next.max(i + 1)
                    };
                }
                return i + 1;
            }
            Some((Tok::Punct('*'), line)) => {
                out.push(Named {
                    segments,
                    bound: Some("*".to_string()),
                    reexport,
                    line: *line,
                });
                return i + 1;
            }
            _ => return i + 1,
        }
    }
}

/// Every path a file's code names (outside `#[cfg(test)] mod .. { }` blocks).
fn named_paths(src: &str) -> Vec<Named> {
    let t = lex::tokens(&lex::blank(src));
    let mut out = Vec::new();
    let mut i = 0;
    while i < t.len() {
        if let Some(next) = lex::skip_test_module(&t, i) {
            i = next;
            continue;
        }
        let after_sep = i > 0 && t[i - 1].0 == Tok::PathSep;
        match &t[i].0 {
            Tok::Ident(w) if w == "use" && !after_sep => {
                // `pub use`, `pub(crate) use`: a re-export.
                let reexport = (i >= 1 && lex::ident(t.get(i - 1), "pub"))
                    || (i >= 4 && lex::punct(t.get(i - 1), ')') && {
                        let open = t[..i].iter().rposition(|(tok, _)| *tok == Tok::Punct('('));
                        open.is_some_and(|o| o >= 1 && lex::ident(t.get(o - 1), "pub"))
                    });
                i = use_tree(&t, i + 1, &[], reexport, &mut out);
                continue;
            }
            Tok::Ident(w)
                if matches!(w.as_str(), "crate" | "super" | "self")
                    && !after_sep
                    && lex::path_sep(t.get(i + 1)) =>
            {
                let line = t[i].1;
                let mut segments = vec![w.clone()];
                let mut j = i + 1;
                while lex::path_sep(t.get(j)) {
                    match t.get(j + 1) {
                        Some((Tok::Ident(s), _)) => segments.push(s.clone()),
                        _ => break,
                    }
                    j += 2;
                }
                out.push(Named {
                    segments,
                    bound: None,
                    reexport: false,
                    line,
                });
                i = j.max(i + 1);
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// `segments` as written in module `at`, from the crate root; None for another crate's path.
fn absolute(
    modules: &BTreeMap<String, Module>,
    at: &str,
    segments: &[String],
) -> Option<Vec<String>> {
    let mut here: Vec<String> = if at.is_empty() {
        Vec::new()
    } else {
        at.split("::").map(str::to_string).collect()
    };
    let mut rest = segments;
    match rest.first().map(String::as_str) {
        Some("crate") => {
            here.clear();
            rest = &rest[1..];
        }
        Some("self") => rest = &rest[1..],
        Some("super") => {
            while rest.first().is_some_and(|s| s == "super") {
                here.pop()?;
                rest = &rest[1..];
            }
        }
        // A child module named as in 2018 paths (`use panel::X` in `mod.rs`).
        Some(first) if modules.contains_key(&join(at, first)) => {}
        _ => return None,
    }
    here.extend(rest.iter().cloned());
    Some(here)
}

/// The re-exports: (module, name it binds) -> the absolute path it stands for.
type Reexports = BTreeMap<(String, String), Vec<String>>;

/// The module an absolute path reaches: the deepest module along it, through re-exports.
fn resolve(
    modules: &BTreeMap<String, Module>,
    reexports: &Reexports,
    path: &[String],
    hops: usize,
) -> String {
    let mut at = String::new();
    for (k, segment) in path.iter().enumerate() {
        let child = join(&at, segment);
        if modules.contains_key(&child) {
            at = child;
            continue;
        }
        if hops < 16 {
            if let Some(target) = reexports.get(&(at.clone(), segment.clone())) {
                let mut through = target.clone();
                through.extend(path[k + 1..].iter().cloned());
                return resolve(modules, reexports, &through, hops + 1);
            }
        }
        break;
    }
    at
}

/// The module graph of the crate whose sources are `src` (its `lib.rs` the root).
pub fn build(src: &Path) -> Result<Graph, String> {
    let read = |file: &Path| {
        std::fs::read_to_string(src.join(file))
            .map_err(|e| format!("{}: cannot read: {e}", file.display()))
    };
    let mut graph = Graph::default();
    let mut texts = BTreeMap::new();
    let mut queue = vec![(
        String::new(),
        Module {
            file: PathBuf::from("lib.rs"),
            wasm32: false,
            test: false,
        },
    )];
    while let Some((name, module)) = queue.pop() {
        let text = read(&module.file)?;
        for d in declarations(&text) {
            let file = child_file(src, &module.file, &d);
            let child = Module {
                file,
                wasm32: module.wasm32 || d.wasm32,
                test: module.test || d.test,
            };
            queue.push((join(&name, &d.name), child));
        }
        texts.insert(name.clone(), text);
        graph.modules.insert(name, module);
    }
    let named: BTreeMap<&String, Vec<Named>> =
        texts.iter().map(|(m, t)| (m, named_paths(t))).collect();
    let mut reexports = Reexports::new();
    for (module, paths) in &named {
        for p in paths.iter().filter(|p| p.reexport) {
            let (Some(bound), Some(target)) =
                (&p.bound, absolute(&graph.modules, module, &p.segments))
            else {
                continue;
            };
            if bound != "*" {
                reexports.insert(((*module).clone(), bound.clone()), target);
            }
        }
    }
    let mut seen = BTreeSet::new();
    for (module, paths) in &named {
        for p in paths.iter().filter(|p| !p.reexport) {
            let Some(target) = absolute(&graph.modules, module, &p.segments) else {
                continue;
            };
            let to = resolve(&graph.modules, &reexports, &target, 0);
            if to != **module && seen.insert(((*module).clone(), to.clone())) {
                graph.arrows.push(Arrow {
                    from: (*module).clone(),
                    to,
                    line: p.line,
                });
            }
        }
    }
    Ok(graph)
}

/// The import circles: one per strongly connected set of modules (Tarjan's algorithm), as the
/// set's modules (sorted) and a list of arrows from its first module back to it.
pub fn circles(graph: &Graph) -> Vec<(Vec<String>, Vec<Arrow>)> {
    let names: Vec<&String> = graph.modules.keys().collect();
    let index: BTreeMap<&String, usize> = names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let n = names.len();
    let mut out_arrows: Vec<Vec<&Arrow>> = vec![Vec::new(); n];
    for a in &graph.arrows {
        if let (Some(&f), Some(_)) = (index.get(&a.from), index.get(&a.to)) {
            out_arrows[f].push(a);
        }
    }
    // Tarjan, iteratively.
    let (mut order, mut low) = (vec![usize::MAX; n], vec![0; n]);
    let (mut on_stack, mut stack, mut sets) = (vec![false; n], Vec::new(), Vec::new());
    let mut counter = 0;
    for root in 0..n {
        if order[root] != usize::MAX {
            continue;
        }
        let mut work = vec![(root, 0usize)];
        while let Some(&mut (v, ref mut next)) = work.last_mut() {
            if *next == 0 && order[v] == usize::MAX {
                order[v] = counter;
                low[v] = counter;
                counter += 1;
                stack.push(v);
                on_stack[v] = true;
            }
            if let Some(a) = out_arrows[v].get(*next) {
                *next += 1;
                let w = index[&a.to];
                if order[w] == usize::MAX {
                    work.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(order[w]);
                }
                continue;
            }
            work.pop();
            if let Some(&(u, _)) = work.last() {
                low[u] = low[u].min(low[v]);
            }
            if low[v] == order[v] {
                let mut set = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    set.push(w);
                    if w == v {
                        break;
                    }
                }
                if set.len() > 1 {
                    set.sort_unstable();
                    sets.push(set);
                }
            }
        }
    }
    sets.sort();
    // One circle per set: the shortest way from its first module back to it, inside the set.
    sets.iter()
        .map(|set| {
            let inside: BTreeSet<usize> = set.iter().copied().collect();
            let start = set[0];
            let mut came: BTreeMap<usize, &Arrow> = BTreeMap::new();
            let mut frontier = std::collections::VecDeque::from([start]);
            let mut back = None;
            while let Some(v) = frontier.pop_front() {
                for a in &out_arrows[v] {
                    let w = index[&a.to];
                    if w == start {
                        back = Some(*a);
                        break;
                    }
                    if inside.contains(&w) && !came.contains_key(&w) {
                        came.insert(w, a);
                        frontier.push_back(w);
                    }
                }
                if back.is_some() {
                    break;
                }
            }
            let mut circle = Vec::new();
            let mut at = back;
            while let Some(a) = at {
                circle.push(a.clone());
                let from = index[&a.from];
                at = (from != start).then(|| came[&from]);
            }
            circle.reverse();
            (set.iter().map(|&i| names[i].clone()).collect(), circle)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declarations_read_cfg_path_and_the_wasm32_block() {
        let text = "pub mod a;\n#[cfg(test)]\n#[path = \"a_tests.rs\"]\nmod tests;\n\
                    wasm32_only! {\n    pub mod panel;\n    #[cfg(test)]\n    mod panel_tests;\n}\n\
                    #[cfg(all(test, target_arch = \"wasm32\"))]\nmod browser;\n";
        let got: Vec<(String, Option<String>, bool, bool)> = declarations(text)
            .into_iter()
            .map(|d| (d.name, d.path, d.wasm32, d.test))
            .collect();
        let s = |v: &str| v.to_string();
        assert_eq!(
            got,
            [
                (s("a"), None, false, false),
                (s("tests"), Some(s("a_tests.rs")), false, true),
                (s("panel"), None, true, false),
                (s("panel_tests"), None, true, true),
                (s("browser"), None, true, true),
            ]
        );
    }

    #[test]
    fn use_trees_expand_with_self_aliases_and_the_pub_ones_are_re_exports() {
        let src = "use crate::a::{self, b::{C, D as E}, *};\npub use x::Y;\n\
                   pub(crate) use super::z;\nfn f() { crate::q::r(); }\n";
        let got: Vec<(String, Option<String>, bool, usize)> = named_paths(src)
            .into_iter()
            .map(|n| (n.segments.join("::"), n.bound, n.reexport, n.line))
            .collect();
        let s = |v: &str| Some(v.to_string());
        assert_eq!(
            got,
            [
                ("crate::a".to_string(), s("a"), false, 1),
                ("crate::a::b::C".to_string(), s("C"), false, 1),
                ("crate::a::b::D".to_string(), s("E"), false, 1),
                ("crate::a".to_string(), s("*"), false, 1),
                ("x::Y".to_string(), s("Y"), true, 2),
                ("super::z".to_string(), s("z"), true, 3),
                ("crate::q::r".to_string(), None, false, 4),
            ]
        );
    }
}
