//! The "Control script" panel: the editor ([`crate::script::editor`]) in `#script-editor`, Apply
//! (`#script-apply`, Ctrl-Enter), Stop (`#script-stop`), the shipped scripts
//! (`#script-examples`), download and upload of a `.rhai` file, and the status line
//! (`#script-status`) with the error's line marked in the editor. What the buttons do to the
//! lab is [`crate::script::scripted`]'s; here is only the DOM.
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
use crate::script::editor;
use crate::script::examples;
use crate::script::scripted::{Status, SCRIPT_NAME};
use crate::shell::ids::{Control, Output, Region};
use crate::shell::page::Page;

/// Where the editor's text is saved.
pub const STORAGE_KEY: &str = "idlab.script";
/// Where the text an example replaced is kept.
pub const BACKUP_KEY: &str = "idlab.script.before-example";
/// `#script-status`'s attribute holding the status version it shows.
const VERSION_ATTR: &str = "data-version";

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
}

/// Writes the script's status into `#script-status` and marks (or clears) the error's line in
/// the editor, when the status changed since it was last shown.
pub fn show(document: &Document, page: &Page) {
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
    show(document, &page.borrow());
    wasm_bindgen_futures::spawn_local(editor::upgrade(document.clone(), host));
    Ok(())
}
