//! The "Control script" panel: the editor ([`crate::script::editor`]) in `#script-editor`, Apply
//! (`#script-apply`, Ctrl-Enter), Stop (`#script-stop`), the shipped scripts
//! (`#script-examples`), download and upload of a `.rhai` file, and the status line
//! (`#script-status`) with the error's line marked in the editor (and each warning's); under it
//! the console (`#script-console`: what the script prints, with Clear and Copy) and the table
//! of the values it watches (`#script-values`, "Your values"), and while it drives, the sheet's
//! `#vec-r-*` and `#vec-aq-*` show its own r and aq when it watches them (marked `yours`).
//! What the buttons do to the lab is [`crate::script::scripted`]'s; here is only the DOM.
//!
//! Nothing the student typed is lost: every edit is saved in `localStorage` ([`STORAGE_KEY`])
//! and comes back on reload; loading an example keeps the text it replaces under
//! [`BACKUP_KEY`] (and in CodeMirror, Ctrl-Z brings it back).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement, HtmlSelectElement, KeyboardEvent};

use crate::browser::dom::{self, Listeners};
use crate::browser::files;
use crate::format::fixed;
use crate::script::editor;
use crate::script::examples;
use crate::script::scripted::{Status, SCRIPT_NAME};
use crate::shell::ids::{Control, Output, Region, JOINTS};
use crate::shell::page::Page;
use idlab_script::linalg::format_number;
use idlab_script::WatchValue;

/// Where the editor's text is saved.
pub const STORAGE_KEY: &str = "idlab.script";
/// Where the text an example replaced is kept.
pub const BACKUP_KEY: &str = "idlab.script.before-example";
/// `#script-status`'s attribute holding the status version it shows.
const VERSION_ATTR: &str = "data-version";
/// What the script prints.
pub const CONSOLE_ID: &str = "script-console";
/// Empties the console.
pub const CONSOLE_CLEAR_ID: &str = "script-console-clear";
/// Copies the console's text.
pub const CONSOLE_COPY_ID: &str = "script-console-copy";
/// The watched values' table ("Your values").
pub const VALUES_ID: &str = "script-values";
/// Decimals of the script's own r and aq in the sheet (the sheet's own for r, aq, u).
const VECTOR_DECIMALS: usize = 3;
/// The class of a sheet cell that shows the script's own value.
pub const YOURS_CLASS: &str = "yours";
/// The console and the values table are drawn at most this often, ms, however often the
/// script prints.
pub const REDRAW_MS: f64 = 100.0;
/// The attribute holding when an element was last drawn, ms.
const DRAWN_ATTR: &str = "data-drawn-ms";

fn storage() -> Option<web_sys::Storage> {
    dom::window()?.local_storage().ok().flatten()
}

/// The saved text, if any.
pub fn saved() -> Option<String> {
    storage()?.get_item(STORAGE_KEY).ok().flatten()
}

/// Saves `text` under `key` (a full or refused storage is logged, not fatal).
fn save_as(key: &str, text: &str) {
    if let Some(s) = storage() {
        if let Err(e) = s.set_item(key, text) {
            dom::warn("cannot save the script in localStorage", &e);
        }
    }
}

/// Keeps `text` where an example's replaced text is kept (a link's script replaces it too).
pub fn keep_backup(text: &str) {
    save_as(BACKUP_KEY, text);
}

fn host(document: &Document) -> Result<Element, String> {
    dom::element(document, Region::ScriptEditor)
}

/// The editor's text.
pub fn text(document: &Document) -> String {
    host(document).map(|h| editor::text(&h)).unwrap_or_default()
}

/// Puts `text` into the editor as if typed (and saves it).
pub fn set_text(document: &Document, text: &str) -> Result<(), String> {
    editor::set_text(&host(document)?, text);
    save_as(STORAGE_KEY, text);
    Ok(())
}

/// Apply: the editor's text to the lab; the status (and the mark) show the result.
pub fn apply(document: &Document, page: &mut Page) {
    let text = text(document);
    save_as(STORAGE_KEY, &text);
    // A refusal shows in the status line and at its line in the editor.
    page.apply_script(&text).ok();
    show(document, page);
    if let Ok(host) = host(document) {
        editor::warnings(&host, page.script.warnings());
    }
}

/// True when `el` was drawn less than [`REDRAW_MS`] ago (else it is stamped as drawn now).
fn drawn_lately(el: &Element, now_ms: f64) -> bool {
    let last = el
        .get_attribute(DRAWN_ATTR)
        .and_then(|t| t.parse::<f64>().ok());
    if last.is_some_and(|t| (0.0..REDRAW_MS).contains(&(now_ms - t))) {
        return true;
    }
    dom::set_attribute(el, DRAWN_ATTR, Some(&format!("{now_ms:.0}")));
    false
}

/// The console: redrawn when something new was printed, at most every [`REDRAW_MS`], scrolled
/// to its last line.
fn show_console(document: &Document, page: &Page, now_ms: f64) {
    let Some(el) = document.get_element_by_id(CONSOLE_ID) else {
        return;
    };
    let console = page.script.console();
    let version = console.version().to_string();
    if el.get_attribute(VERSION_ATTR).as_deref() == Some(version.as_str())
        || drawn_lately(&el, now_ms)
    {
        return;
    }
    dom::set_attribute(&el, VERSION_ATTR, Some(&version));
    el.set_text_content(Some(&console.text()));
    el.set_scroll_top(el.scroll_height());
}

/// A watched value as the table shows it: a number, `[a, b, c]`, or a Matrix's rows.
fn value_text(value: &WatchValue) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format_number(*x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match value {
        WatchValue::Number(x) => format_number(*x),
        WatchValue::Vector(v) => format!("[{}]", list(v)),
        WatchValue::Matrix { cols, values, .. } => format!(
            "[{}]",
            values
                .chunks((*cols).max(1))
                .map(|r| format!("[{}]", list(r)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// "Your values": one row per watched name, at most every [`REDRAW_MS`].
fn show_values(document: &Document, page: &Page, now_ms: f64) {
    let Some(table) = document.get_element_by_id(VALUES_ID) else {
        return;
    };
    if drawn_lately(&table, now_ms) {
        return;
    }
    let watched = page.script.watched();
    dom::set_attribute(&table, "data-count", Some(&watched.len().to_string()));
    table.set_text_content(None);
    for w in watched {
        let (Ok(tr), Ok(th), Ok(td)) = (
            document.create_element("tr"),
            document.create_element("th"),
            document.create_element("td"),
        ) else {
            return;
        };
        th.set_text_content(Some(&w.name));
        td.set_text_content(Some(&value_text(&w.value)));
        dom::set_attribute(&td, "data-watch", Some(&w.name));
        if tr.append_child(&th).is_err()
            || tr.append_child(&td).is_err()
            || table.append_child(&tr).is_err()
        {
            return;
        }
    }
}

/// The sheet's r and aq: the script's own while it drives and watches them, marked as yours.
fn show_own_vectors(document: &Document, page: &Page) {
    for (name, cell) in [("r", Output::R as fn(_) -> Output), ("aq", Output::Aq)] {
        let own = page.script.watched_vector(name, JOINTS.len());
        for (k, j) in JOINTS.into_iter().enumerate() {
            let Ok(el) = dom::element(document, cell(j)) else {
                continue;
            };
            match own {
                Some(v) => {
                    el.set_text_content(Some(&fixed(v[k], VECTOR_DECIMALS)));
                    dom::set_attribute(
                        &el,
                        "title",
                        Some(&format!("your script's {name} (watch(\"{name}\", ...))")),
                    );
                }
                None if el.class_list().contains(YOURS_CLASS) => {
                    dom::set_attribute(&el, "title", None);
                }
                None => continue,
            }
            dom::set_class(&el, YOURS_CLASS, own.is_some());
        }
    }
}

/// The console, the values table and the sheet's own r and aq (every frame; each draws only
/// when it has to).
pub fn show_output(document: &Document, page: &Page) {
    let now = dom::now_ms();
    show_console(document, page, now);
    show_values(document, page, now);
    show_own_vectors(document, page);
    crate::script::watch_chart::show(document, page);
}

/// Copies `text` to the clipboard (`navigator.clipboard.writeText`), if the browser lets the
/// page.
fn copy_text(text: &str) {
    let Some(window) = dom::window() else {
        return;
    };
    let clipboard = js_sys::Reflect::get(&window.navigator(), &"clipboard".into())
        .ok()
        .filter(|c| c.is_object());
    let write = clipboard.as_ref().and_then(|c| {
        js_sys::Reflect::get(c, &"writeText".into())
            .ok()
            .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
    });
    match (clipboard, write) {
        (Some(c), Some(f)) => {
            if let Err(e) = f.call1(&c, &text.into()) {
                dom::warn("cannot copy the console", &e);
            }
        }
        _ => dom::warn("cannot copy the console", &"no clipboard".into()),
    }
}

/// Writes the script's status into `#script-status` and marks (or clears) the error's line in
/// the editor, when the status changed since it was last shown.
pub fn show(document: &Document, page: &Page) {
    show_output(document, page);
    let Ok(line) = dom::element(document, Output::ScriptStatus) else {
        return;
    };
    let version = page.script.version().to_string();
    if line.get_attribute(VERSION_ATTR).as_deref() == Some(version.as_str()) {
        return;
    }
    dom::set_attribute(&line, VERSION_ATTR, Some(&version));
    let status = page.script.status();
    let error = status.status == Status::Error;
    let text = if error && page.script.applied() {
        format!(
            "{} The joint PIDs hold the arm; ID on runs the script again.",
            status.message
        )
    } else if error {
        format!("{} Not applied.", status.message)
    } else {
        status.message.clone()
    };
    line.set_text_content(Some(&text));
    dom::set_class(&line, "error", error);
    dom::set_attribute(&line, "data-status", Some(status.status.as_str()));
    if let Ok(host) = host(document) {
        let mark = match (status.line, status.col) {
            (Some(l), Some(c)) if error => Some((l, c, status.message.as_str())),
            _ => None,
        };
        editor::mark(&host, mark);
    }
}

/// Fills `#script-examples` with the shipped scripts (without the solution when the URL says
/// `?solution=hide`).
fn fill_examples(document: &Document, hide_solution: bool) -> Result<(), String> {
    let select = dom::element(document, Control::ScriptExamples)?;
    for example in examples::offered(hide_solution) {
        let option = document
            .create_element("option")
            .map_err(|_| "cannot make an option")?;
        dom::set_attribute(&option, "value", Some(example.id));
        option.set_text_content(Some(example.label));
        select
            .append_child(&option)
            .map_err(|_| "cannot fill #script-examples")?;
    }
    Ok(())
}

/// The example chosen in the menu goes into the editor (the text it replaces is kept).
fn load_example(document: &Document, select: &HtmlSelectElement, hide_solution: bool) {
    if let Some(example) = examples::find(&select.value(), hide_solution) {
        save_as(BACKUP_KEY, &text(document));
        if let Err(e) = set_text(document, example.text) {
            dom::warn("cannot load the example", &e.into());
        }
    }
    select.set_value("");
}

/// The chosen `.rhai` file goes into the editor.
fn upload(document: &Document, input: &HtmlInputElement) {
    let document = document.clone();
    dom::read_upload(input, "cannot read the file", move |_, text| {
        if let Err(e) = set_text(&document, &text) {
            dom::warn("cannot load the file", &e.into());
        }
    });
}

/// Binds the panel to `page`: the editor with the saved text (or the starting point), the
/// buttons, the menu and the file input. CodeMirror replaces the plain editor when its bundle
/// has loaded.
pub fn bind(
    document: &Document,
    page: &Rc<RefCell<Page>>,
    listeners: &mut Listeners,
) -> Result<(), String> {
    let host = host(document)?;
    let start = saved().unwrap_or_else(|| examples::starting_point().to_string());
    editor::mount_plain(document, &host, &start)?;
    let query = dom::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let hide_solution = examples::solution_hidden(&query);
    fill_examples(document, hide_solution)?;
    for control in [Control::ScriptApply, Control::ScriptStop] {
        let (page, doc) = (page.clone(), document.clone());
        listeners.on(document, control, "click", move |_| {
            let mut page = page.borrow_mut();
            if control == Control::ScriptApply {
                apply(&doc, &mut page);
            } else {
                page.stop_script();
                show(&doc, &page);
            }
        })?;
    }
    {
        let doc = document.clone();
        listeners.on(document, Control::ScriptDownload, "click", move |_| {
            let text = text(&doc);
            if let Err(e) = files::download_text(&doc, &text, "text/plain", SCRIPT_NAME) {
                dom::warn("cannot download the script", &e.into());
            }
        })?;
    }
    {
        let select = dom::element(document, Control::ScriptExamples)?
            .dyn_into::<HtmlSelectElement>()
            .map_err(|_| format!("#{} is not a <select>", Control::ScriptExamples.id()))?;
        let (doc, el) = (document.clone(), select.clone());
        listeners.add(select.as_ref(), "change", move |_| {
            load_example(&doc, &el, hide_solution);
        })?;
    }
    {
        let input = dom::input(document, Control::ScriptUpload)?;
        let (doc, el) = (document.clone(), input.clone());
        listeners.add(input.as_ref(), "change", move |_| upload(&doc, &el))?;
    }
    // Either editor: every edit is saved; Ctrl-Enter applies.
    {
        let doc = document.clone();
        listeners.add(host.as_ref(), editor::CHANGE, move |_| {
            save_as(STORAGE_KEY, &text(&doc));
        })?;
        let doc = document.clone();
        listeners.add(host.as_ref(), "input", move |_| {
            save_as(STORAGE_KEY, &text(&doc));
        })?;
        let (on_apply, doc) = (page.clone(), document.clone());
        listeners.add(host.as_ref(), editor::APPLY, move |_| {
            apply(&doc, &mut on_apply.borrow_mut());
        })?;
        let (page, doc, el) = (page.clone(), document.clone(), host.clone());
        listeners.add(host.as_ref(), "keydown", move |event| {
            // Only the plain textarea's keys (CodeMirror handles its own).
            let Some(area) = editor::plain(&el) else {
                return;
            };
            let Some(key) = event.dyn_ref::<KeyboardEvent>() else {
                return;
            };
            let on_area = event
                .target()
                .is_some_and(|t| t.loose_eq(&area.clone().into()));
            if !on_area || !matches!(key.key().as_str(), "Tab" | "Enter") {
                return;
            }
            let ctrl = key.ctrl_key() || key.meta_key();
            if key.key() == "Tab" && (ctrl || key.shift_key() || key.alt_key()) {
                return;
            }
            if key.key() == "Enter" && !ctrl {
                return;
            }
            event.prevent_default();
            if editor::plain_key(&area, &key.key(), ctrl) {
                apply(&doc, &mut page.borrow_mut());
            } else {
                save_as(STORAGE_KEY, &area.value());
            }
        })?;
    }
    for (id, copy) in [(CONSOLE_CLEAR_ID, false), (CONSOLE_COPY_ID, true)] {
        let Some(button) = document.get_element_by_id(id) else {
            continue;
        };
        let (page, doc) = (page.clone(), document.clone());
        listeners.add(button.as_ref(), "click", move |_| {
            let page = page.borrow();
            if copy {
                copy_text(&page.script.console().text());
            } else {
                page.script.clear_console();
                show_output(&doc, &page);
            }
        })?;
    }
    crate::script::watch_chart::bind(document, page, listeners)?;
    show(document, &page.borrow());
    wasm_bindgen_futures::spawn_local(editor::upgrade(document.clone(), host));
    Ok(())
}
