//! Just enough of Rust's lexical structure for the layer check: comments and literals blanked,
//! `#[cfg(test)] mod name { ... }` blocks skipped, and the crate-level names a file's paths
//! start from (`crate::X`, `crate::{X, Y::..}`, and `super::..::X` once it leaves the crate's
//! top module).

/// A crate-level name a path reaches, and the line it is on (1-based).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CrateName {
    pub name: String,
    pub line: usize,
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// If a raw string (`r"`, `r#"`, `br#"`, `cr"`, ...) starts at `i`: its number of `#`s.
fn raw_string_hashes(c: &[char], i: usize) -> Option<usize> {
    if c[i] != 'r' {
        return None;
    }
    let prefix = if i >= 1 && matches!(c[i - 1], 'b' | 'c') {
        i - 1
    } else {
        i
    };
    if prefix > 0 && is_ident(c[prefix - 1]) {
        return None;
    }
    let hashes = c[i + 1..].iter().take_while(|&&h| h == '#').count();
    (c.get(i + 1 + hashes) == Some(&'"')).then_some(hashes)
}

/// `src` with every comment (doc comments included) and every string, raw string and char
/// literal replaced by spaces; newlines stay, so lines keep their numbers. Lifetimes stay.
pub fn blank(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    let mut out = c.clone();
    let mut i = 0;
    while i < c.len() {
        let start = i;
        if c[i] == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    (depth, i) = (depth + 1, i + 2);
                } else if c[i] == '*' && at(i + 1) == '/' {
                    (depth, i) = (depth - 1, i + 2);
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if let Some(hashes) = raw_string_hashes(&c, i) {
            i += hashes + 2;
            while i < c.len() && !(c[i] == '"' && (1..=hashes).all(|k| at(i + k) == '#')) {
                i += 1;
            }
            i += hashes + 1;
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else if c[i] == '\'' && at(i + 1) == '\\' {
            // '\n', '\'', '\u{7f}': past the escaped character to the closing quote.
            i += 3;
            while i < c.len() && c[i] != '\'' {
                i += 1;
            }
            i += 1;
        } else if c[i] == '\'' && at(i + 2) == '\'' {
            i += 3;
        } else {
            // Code, or a lifetime's quote.
            i += 1;
            continue;
        }
        for ch in &mut out[start..i.min(c.len())] {
            if *ch != '\n' {
                *ch = ' ';
            }
        }
    }
    out.into_iter().collect()
}

/// A token of blanked source: an identifier (or number), `::`, or one punctuation character.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok {
    Ident(String),
    PathSep,
    Punct(char),
}

/// The tokens of blanked source, each with its line.
pub(super) fn tokens(blanked: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = blanked.chars().collect();
    let (mut out, mut line, mut i) = (Vec::new(), 1, 0);
    while i < c.len() {
        if c[i] == '\n' {
            line += 1;
            i += 1;
        } else if c[i].is_whitespace() {
            i += 1;
        } else if is_ident(c[i]) {
            let start = i;
            while i < c.len() && is_ident(c[i]) {
                i += 1;
            }
            out.push((Tok::Ident(c[start..i].iter().collect()), line));
        } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
            out.push((Tok::PathSep, line));
            i += 2;
        } else {
            out.push((Tok::Punct(c[i]), line));
            i += 1;
        }
    }
    out
}

pub(super) fn ident(t: Option<&(Tok, usize)>, word: &str) -> bool {
    matches!(t, Some((Tok::Ident(w), _)) if w == word)
}

pub(super) fn punct(t: Option<&(Tok, usize)>, p: char) -> bool {
    matches!(t, Some((Tok::Punct(q), _)) if *q == p)
}

pub(super) fn path_sep(t: Option<&(Tok, usize)>) -> bool {
    matches!(t, Some((Tok::PathSep, _)))
}

/// The index past the bracket that closes the one at `open` (`[` or `{`); the end if none.
fn past_close(t: &[(Tok, usize)], open: usize) -> usize {
    let (l, r) = match t.get(open) {
        Some((Tok::Punct('['), _)) => ('[', ']'),
        _ => ('{', '}'),
    };
    let mut depth = 0;
    for (k, (tok, _)) in t.iter().enumerate().skip(open) {
        match tok {
            Tok::Punct(p) if *p == l => depth += 1,
            Tok::Punct(p) if *p == r => {
                depth -= 1;
                if depth == 0 {
                    return k + 1;
                }
            }
            _ => {}
        }
    }
    t.len()
}

/// If a `#[cfg(test)]` module with a body starts at `i`: the index past its closing brace.
pub(super) fn skip_test_module(t: &[(Tok, usize)], i: usize) -> Option<usize> {
    let text: String = t
        .iter()
        .skip(i)
        .take(7)
        .map(|(tok, _)| match tok {
            Tok::Ident(w) => w.clone(),
            Tok::PathSep => "::".to_string(),
            Tok::Punct(p) => p.to_string(),
        })
        .collect();
    if text != "#[cfg(test)]" {
        return None;
    }
    // Past further attributes and a visibility.
    let mut j = i + 7;
    while punct(t.get(j), '#') && punct(t.get(j + 1), '[') {
        j = past_close(t, j + 1);
    }
    if ident(t.get(j), "pub") {
        j += 1;
        if punct(t.get(j), '(') {
            while j < t.len() && !punct(t.get(j), ')') {
                j += 1;
            }
            j += 1;
        }
    }
    (ident(t.get(j), "mod") && punct(t.get(j + 2), '{')).then(|| past_close(t, j + 2))
}

/// The first names of a path's continuation at `i`: `X`, `*`, or each item of `{X::.., Y}`.
fn first_names(t: &[(Tok, usize)], i: usize, out: &mut Vec<CrateName>) {
    let mut push = |name: &str, line: usize| {
        if name != "self" {
            out.push(CrateName {
                name: name.to_string(),
                line,
            });
        }
    };
    match t.get(i) {
        Some((Tok::Ident(name), line)) => push(name, *line),
        Some((Tok::Punct('*'), line)) => push("*", *line),
        Some((Tok::Punct('{'), _)) => {
            let (mut depth, mut item_start) = (0, true);
            for (tok, line) in &t[i..] {
                match tok {
                    Tok::Punct('{') => depth += 1,
                    Tok::Punct('}') if depth == 1 => break,
                    Tok::Punct('}') => depth -= 1,
                    Tok::Punct(',') if depth == 1 => item_start = true,
                    Tok::Ident(name) if depth == 1 && item_start => {
                        push(name, *line);
                        item_start = false;
                    }
                    Tok::Punct('*') if depth == 1 && item_start => {
                        push("*", *line);
                        item_start = false;
                    }
                    _ => item_start = false,
                }
            }
        }
        _ => {}
    }
}

/// The crate-level names that the code of a file names, outside `#[cfg(test)] mod` blocks;
/// `depth` is the file's module depth (1 for `sim.rs` or `sim/mod.rs`, 2 for
/// `sim/session.rs`), which inline modules deepen for the `super::`s inside them.
pub fn crate_names(src: &str, depth: usize) -> Vec<CrateName> {
    let t = tokens(&blank(src));
    let mut out = Vec::new();
    // Brace depths at which inline modules opened.
    let (mut braces, mut modules) = (0usize, Vec::<usize>::new());
    let mut i = 0;
    while i < t.len() {
        if let Some(next) = skip_test_module(&t, i) {
            i = next;
            continue;
        }
        let after_sep = i > 0 && t[i - 1].0 == Tok::PathSep;
        match &t[i].0 {
            Tok::Punct('{') => braces += 1,
            Tok::Punct('}') => {
                if modules.last() == Some(&braces) {
                    modules.pop();
                }
                braces = braces.saturating_sub(1);
            }
            Tok::Ident(w) if w == "mod" && punct(t.get(i + 2), '{') => {
                modules.push(braces + 1);
            }
            Tok::Ident(w) if w == "crate" && !after_sep && path_sep(t.get(i + 1)) => {
                first_names(&t, i + 2, &mut out);
            }
            Tok::Ident(w) if w == "super" && !after_sep => {
                let mut j = i;
                let mut supers = 0;
                while ident(t.get(j), "super") && path_sep(t.get(j + 1)) {
                    supers += 1;
                    j += 2;
                }
                if supers > 0 && supers >= depth + modules.len() {
                    first_names(&t, j, &mut out);
                }
                i = j.max(i + 1);
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests;
