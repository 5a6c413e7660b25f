//! `web/index.html` against the id tables: every `id="..."` in the markup is one the crate
//! knows (the core's cells, buttons and switches, or the page's [`crate::shell::ids`]), every known id
//! is in the markup on an element of the right kind, and the sheet's defaults are not written a
//! second time (no `value` on a cell, no `checked` on a switch: the page writes them from
//! `Cells::default()` and the lab's switches at bind time).

use std::collections::BTreeMap;

use idlab_core::lab::{Button, Cell, Switch};

use crate::shell::ids::{Chart, Control, Output, Region};

/// What element an id must name (the native check reads it from the markup, the browser test
/// from the live DOM).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    /// `<input>` for text (no `type`, or `type="text"`): a sheet cell.
    TextInput,
    /// `<input type="checkbox">`: a switch.
    Checkbox,
    /// `<input type="range">`.
    Slider,
    /// `<input type="color">`.
    ColorPicker,
    /// `<input type="file">`.
    FileInput,
    /// `<select>`.
    Select,
    /// `<button>`.
    Button,
    /// `<canvas>`.
    Canvas,
    /// `<div>`: a container the page fills (a chart).
    Div,
    /// Any element the page writes text or rows into, or a container.
    Any,
}

impl ElementKind {
    /// True if an element `<tag type=...>` is of this kind (`tag` in lower case).
    pub fn matches(self, tag: &str, input_type: Option<&str>) -> bool {
        let input = |want: &str| tag == "input" && input_type.unwrap_or("text") == want;
        match self {
            ElementKind::TextInput => input("text"),
            ElementKind::Checkbox => input("checkbox"),
            ElementKind::Slider => input("range"),
            ElementKind::ColorPicker => input("color"),
            ElementKind::FileInput => input("file"),
            ElementKind::Select => tag == "select",
            ElementKind::Button => tag == "button",
            ElementKind::Canvas => tag == "canvas",
            ElementKind::Div => tag == "div",
            ElementKind::Any => true,
        }
    }
}

/// Every id the page must have, with the kind of element it names: the lab's cells, buttons
/// and switches, then the page's controls, outputs, regions and charts.
pub fn every_id() -> Vec<(&'static str, ElementKind)> {
    let mut ids = Vec::new();
    ids.extend(Cell::ALL.map(|c| (c.id(), ElementKind::TextInput)));
    ids.extend(Button::ALL.map(|b| (b.id(), ElementKind::Button)));
    ids.extend(Switch::ALL.map(|s| (s.id(), ElementKind::Checkbox)));
    ids.extend(Control::ALL.map(|c| {
        let kind = match c {
            Control::Speed => ElementKind::Slider,
            Control::PenColor => ElementKind::ColorPicker,
            Control::DhFrames => ElementKind::Checkbox,
            Control::ScriptExamples | Control::CompareWith | Control::ScriptPlot => {
                ElementKind::Select
            }
            Control::ScriptUpload | Control::GuideUpload | Control::CompareUpload => {
                ElementKind::FileInput
            }
            _ => ElementKind::Button,
        };
        (c.id(), kind)
    }));
    ids.extend(Output::ALL.map(|o| (o.id(), ElementKind::Any)));
    ids.extend(Region::ALL.map(|r| {
        let kind = match r {
            Region::View => ElementKind::Canvas,
            Region::ScriptChart => ElementKind::Div,
            _ => ElementKind::Any,
        };
        (r.id(), kind)
    }));
    ids.extend(Chart::ALL.map(|c| (c.id(), ElementKind::Div)));
    ids
}

/// One start tag of the markup: its name (lower case) and attributes (names lower case; a
/// bare attribute has an empty value).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tag<'a> {
    /// Element name.
    pub name: String,
    /// Attributes in order.
    pub attrs: Vec<(String, &'a str)>,
}

impl<'a> Tag<'a> {
    /// The value of attribute `name`, if present.
    pub fn attr(&self, name: &str) -> Option<&'a str> {
        self.attrs.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }
}

/// The start tags of `html`, comments skipped. Enough HTML for a hand-written page: quoted or
/// bare attribute values, no `>` outside quotes inside a tag.
pub fn start_tags(html: &str) -> Vec<Tag<'_>> {
    let mut tags = Vec::new();
    let mut rest = html;
    while let Some(open) = rest.find('<') {
        rest = &rest[open + 1..];
        if let Some(after) = rest.strip_prefix("!--") {
            rest = after.find("-->").map_or("", |end| &after[end + 3..]);
            continue;
        }
        if !rest.starts_with(|c: char| c.is_ascii_alphabetic()) {
            continue;
        }
        let name_end = rest
            .find(|c: char| c.is_ascii_whitespace() || c == '>' || c == '/')
            .unwrap_or(rest.len());
        let name = rest[..name_end].to_ascii_lowercase();
        let (attrs, after) = attributes(&rest[name_end..]);
        tags.push(Tag { name, attrs });
        rest = after;
    }
    tags
}

/// The attributes at the start of `s` (just after a tag name), and what follows the tag.
fn attributes(mut s: &str) -> (Vec<(String, &str)>, &str) {
    let mut attrs = Vec::new();
    loop {
        s = s.trim_start_matches(|c: char| c.is_ascii_whitespace() || c == '/');
        if s.is_empty() {
            return (attrs, s);
        }
        if let Some(after) = s.strip_prefix('>') {
            return (attrs, after);
        }
        let name_end = s
            .find(|c: char| c.is_ascii_whitespace() || c == '=' || c == '>' || c == '/')
            .unwrap_or(s.len());
        let name = s[..name_end].to_ascii_lowercase();
        s = s[name_end..].trim_start();
        let mut value = "";
        if let Some(after) = s.strip_prefix('=') {
            let after = after.trim_start();
            let (v, rest) = match after.chars().next() {
                Some(q @ ('"' | '\'')) => {
                    let body = &after[1..];
                    let end = body.find(q).unwrap_or(body.len());
                    (&body[..end], body.get(end + 1..).unwrap_or(""))
                }
                _ => {
                    let end = after
                        .find(|c: char| c.is_ascii_whitespace() || c == '>')
                        .unwrap_or(after.len());
                    (&after[..end], &after[end..])
                }
            };
            value = v;
            s = rest;
        }
        if name.is_empty() {
            // A stray character: skip it rather than loop.
            s = s.get(1..).unwrap_or("");
            continue;
        }
        attrs.push((name, value));
    }
}

/// What is wrong between a page's markup and the id tables.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct Mismatch {
    /// Ids in the markup that no table knows.
    pub unknown: Vec<String>,
    /// Known ids the markup lacks.
    pub missing: Vec<String>,
    /// Ids given to more than one element.
    pub duplicated: Vec<String>,
    /// Known ids on an element of the wrong kind: (id, what it is, what it should be).
    pub wrong_kind: Vec<(String, String, ElementKind)>,
    /// Defaults written in the markup: (id, attribute).
    pub defaults_in_markup: Vec<(String, String)>,
}

impl Mismatch {
    /// True when the markup and the tables agree.
    pub fn is_empty(&self) -> bool {
        *self == Mismatch::default()
    }
}

/// Compares the ids of `html` with `known` (id and element kind), both ways, and checks that
/// the ids in `no_value` carry no `value` and those in `no_checked` no `checked`.
pub fn compare(
    html: &str,
    known: &[(&str, ElementKind)],
    no_value: &[&str],
    no_checked: &[&str],
) -> Mismatch {
    let mut found: BTreeMap<&str, Vec<Tag<'_>>> = BTreeMap::new();
    for tag in start_tags(html) {
        if let Some(id) = tag.attr("id") {
            found.entry(id).or_default().push(tag);
        }
    }
    let kinds: BTreeMap<&str, ElementKind> = known.iter().copied().collect();
    let mut m = Mismatch::default();
    for (id, tags) in &found {
        if !kinds.contains_key(id) {
            m.unknown.push(id.to_string());
        }
        if tags.len() > 1 {
            m.duplicated.push(id.to_string());
        }
    }
    for (id, kind) in known {
        let Some(tag) = found.get(id).and_then(|t| t.first()) else {
            m.missing.push(id.to_string());
            continue;
        };
        if !kind.matches(&tag.name, tag.attr("type")) {
            let what = match tag.attr("type") {
                Some(t) => format!("<{} type={t}>", tag.name),
                None => format!("<{}>", tag.name),
            };
            m.wrong_kind.push((id.to_string(), what, *kind));
        }
        for (list, attr) in [(no_value, "value"), (no_checked, "checked")] {
            if list.contains(id) && tag.attr(attr).is_some() {
                m.defaults_in_markup
                    .push((id.to_string(), attr.to_string()));
            }
        }
    }
    m
}

/// [`compare`] with the crate's tables: every id, no `value` on a cell, no `checked` on a
/// switch.
pub fn check_page(html: &str) -> Mismatch {
    let cells: Vec<&str> = Cell::ALL.iter().map(|c| c.id()).collect();
    let switches: Vec<&str> = Switch::ALL.iter().map(|s| s.id()).collect();
    compare(html, &every_id(), &cells, &switches)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_kinds_read_the_input_type() {
        assert!(ElementKind::TextInput.matches("input", None));
        assert!(ElementKind::TextInput.matches("input", Some("text")));
        assert!(!ElementKind::TextInput.matches("input", Some("checkbox")));
        assert!(ElementKind::Checkbox.matches("input", Some("checkbox")));
        assert!(!ElementKind::Button.matches("input", Some("button")));
        assert!(ElementKind::Canvas.matches("canvas", None));
        assert!(ElementKind::Div.matches("div", None));
        assert!(!ElementKind::Div.matches("canvas", None));
        assert!(ElementKind::Any.matches("td", None));
    }

    /// The page students get.
    const PAGE: &str = include_str!("../../../../web/index.html");

    #[test]
    fn the_page_has_every_id_once_on_the_right_element_and_no_other() {
        let m = check_page(PAGE);
        assert!(
            m.is_empty(),
            "web/index.html and the id tables disagree: {m:#?}"
        );
    }

    #[test]
    fn every_id_has_a_kind_and_the_id_tables_are_all_there() {
        let with_kinds: Vec<&str> = every_id().into_iter().map(|(id, _)| id).collect();
        let all: Vec<&str> = crate::shell::ids::all_ids().collect();
        assert_eq!(with_kinds, all);
    }

    #[test]
    fn a_planted_extra_or_missing_id_is_found() {
        let known = [
            ("wn-1", ElementKind::TextInput),
            ("id-toggle", ElementKind::Button),
            ("vertical", ElementKind::Checkbox),
        ];
        let html = r#"<p><input id="wn-1" class="cell"> <button id="id-toggle">ID</button>
            <input id="vertical" type="checkbox"></p>"#;
        assert!(compare(html, &known, &["wn-1"], &["vertical"]).is_empty());

        // One extra id, one known id gone.
        let planted = r#"<input id="wn-1" class="cell"> <button id="id-toggel">ID</button>
            <input id="vertical" type="checkbox">"#;
        let m = compare(planted, &known, &[], &[]);
        assert_eq!(m.unknown, ["id-toggel"]);
        assert_eq!(m.missing, ["id-toggle"]);
    }

    #[test]
    fn wrong_kinds_duplicates_and_defaults_in_the_markup_are_found() {
        let known = [
            ("wn-1", ElementKind::TextInput),
            ("vertical", ElementKind::Checkbox),
            ("id-toggle", ElementKind::Button),
        ];
        let html = r#"<input id="wn-1" value="5"><input id='vertical' type=checkbox checked>
            <div id="id-toggle"></div><span id="wn-1"></span>"#;
        let m = compare(html, &known, &["wn-1"], &["vertical"]);
        assert_eq!(m.duplicated, ["wn-1"]);
        assert_eq!(
            m.wrong_kind,
            [(
                "id-toggle".to_string(),
                "<div>".to_string(),
                ElementKind::Button
            )]
        );
        assert_eq!(
            m.defaults_in_markup,
            [
                ("wn-1".to_string(), "value".to_string()),
                ("vertical".to_string(), "checked".to_string())
            ]
        );
    }

    #[test]
    fn ids_in_comments_and_other_attributes_do_not_count() {
        let html = r#"<!-- <b id="old"> --><td data-id="x" aria-describedby="y" id="q-1"></td>"#;
        let tags = start_tags(html);
        assert_eq!(tags.len(), 1);
        assert_eq!(tags[0].attr("id"), Some("q-1"));
        assert_eq!(tags[0].attr("data-id"), Some("x"));
    }
}
