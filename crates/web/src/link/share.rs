//! The page's links ([`crate::link::codec`]) in the DOM: `#share-link` makes the link of the lab as it
//! is, shows it in `#share-link-url` and copies it; a page opened with `#lab=v1.<data>` (or
//! whose fragment changes to one) restores it before its first frame
//! ([`crate::link::restore::restore`]), and `#link-status` says what became of it: opened,
//! opened with some values refused (those cells red with the cell's message), or not opened
//! and why (a newer format, a truncated or damaged link), the page then keeping its default
//! lab and the script this browser saved.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::JsValue;
use web_sys::Document;

use crate::browser::dom::{self, Listeners};
use crate::link::codec::{self, LinkError};
use crate::link::restore::{self, Restored};
use crate::shell::ids::{Control, Output};
use crate::shell::outputs;
use crate::shell::page::Page;
use crate::{ghost, guide, script, sheet};
use idlab_core::lab::{Cell, Switch};

/// `#link-status`'s `data-state`: the link opened, opened with values refused, or refused.
pub const OPENED: &str = "opened";
/// See [`OPENED`].
pub const PARTLY: &str = "partly";
/// See [`OPENED`].
pub const REFUSED: &str = "refused";

/// The page's address without its fragment.
fn base_url() -> Result<String, String> {
    let location = dom::window().ok_or("no window")?.location();
    let part = |r: Result<String, JsValue>| r.map_err(|_| "cannot read the page's address");
    Ok(format!(
        "{}{}{}",
        part(location.origin())?,
        part(location.pathname())?,
        part(location.search())?
    ))
}

/// The link that reopens the lab as it is now.
pub fn link_url(document: &Document, page: &Page) -> Result<String, String> {
    let text = script::panel::text(document);
    let state = restore::capture(page, Some(&text));
    let value = codec::encode(&state).map_err(|e| e.to_string())?;
    Ok(format!("{}#{value}", base_url()?))
}

/// Writes `#link-status` (hidden when `text` is None).
fn show_status(document: &Document, text: Option<&str>, state: &str) {
    let Ok(el) = dom::element(document, Output::LinkStatus) else {
        return;
    };
    el.set_text_content(text);
    dom::set_attribute(&el, "hidden", if text.is_some() { None } else { Some("") });
    dom::set_attribute(&el, "data-state", Some(state));
    dom::set_class(&el, "error", state != OPENED);
}

/// `#share-link`: the link into `#share-link-url`, selected, and onto the clipboard when the
/// browser allows it.
fn share(document: &Document, page: &Page) {
    let url = match link_url(document, page) {
        Ok(url) => url,
        Err(e) => {
            show_status(document, Some(&format!("No link: {e}.")), REFUSED);
            return;
        }
    };
    if let Ok(field) = dom::input(document, Output::ShareLinkUrl) {
        field.set_value(&url);
        field.set_hidden(false);
        field.select();
    }
    let copied = copy(&url);
    let doc = document.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let copied = match copied {
            Some(promise) => wasm_bindgen_futures::JsFuture::from(promise).await.is_ok(),
            None => false,
        };
        let text = if copied {
            "Link copied (it is also in the field beside the button)."
        } else {
            "The link is in the field beside the button: copy it from there."
        };
        show_status(&doc, Some(text), OPENED);
    });
}

/// `navigator.clipboard.writeText(text)`, if the browser has it.
fn copy(text: &str) -> Option<js_sys::Promise> {
    let window = dom::window()?;
    let navigator = js_sys::Reflect::get(&window, &"navigator".into()).ok()?;
    let clipboard = js_sys::Reflect::get(&navigator, &"clipboard".into()).ok()?;
    let write: js_sys::Function = js_sys::Reflect::get(&clipboard, &"writeText".into())
        .ok()?
        .dyn_into()
        .ok()?;
    write.call1(&clipboard, &text.into()).ok()?.dyn_into().ok()
}

/// What `#link-status` says after a link opened.
fn opened_message(restored: &Restored) -> String {
    let mut text = String::from("Opened the lab from its link.");
    if !restored.refused.is_empty() {
        let list: Vec<String> = restored.refused.iter().map(ToString::to_string).collect();
        text.push_str(&format!(
            " Not applied (the defaults stay): {}.",
            list.join("; ")
        ));
    }
    if !restored.ignored.is_empty() {
        text.push_str(&format!(
            " Ignored, unknown to this idlab: {}.",
            restored.ignored.join(", ")
        ));
    }
    text
}

/// Opens the link `value` (what follows `lab=`) on the page: the lab restored and shown, or
/// the page left as it is with the reason in `#link-status`.
pub fn open(document: &Document, page: &mut Page, value: &str) -> Result<Restored, LinkError> {
    let decoded = match codec::decode(value) {
        Ok(d) => d,
        Err(e) => {
            let text = format!(
                "The lab link was not opened: {e}. The page keeps the lab it had (just opened: \
                 its default lab) and the script this browser saved."
            );
            show_status(document, Some(&text), REFUSED);
            return Err(e);
        }
    };
    let mut restored = restore::restore(page, &decoded.state, ghost::panel::hide_solution());
    restored.ignored.extend(decoded.ignored);
    if let Err(e) = sheet::panel::show_cells(document, &page.lab) {
        dom::warn("cannot show the link's cells", &e.into());
    }
    for e in &restored.refused {
        if let Ok(cell) = e.cell.parse::<Cell>() {
            sheet::panel::mark(document, cell, Some(e.message.as_str()));
        } else if let Ok(switch) = e.cell.parse::<Switch>() {
            sheet::panel::mark(document, switch, Some(e.message.as_str()));
        }
    }
    if let Some(text) = &restored.editor_text {
        let before = script::panel::text(document);
        if before != *text {
            script::panel::keep_backup(&before);
            if let Err(e) = script::panel::set_text(document, text) {
                dom::warn("cannot put the link's script in the editor", &e.into());
            }
        }
    }
    if let Err(e) = sheet::controls::show_controls(document, page) {
        dom::warn("cannot show the link's settings", &e.into());
    }
    script::panel::show(document, page);
    ghost::panel::sync(document, page);
    guide::panel::show(document, page);
    outputs::show_kinematics(document, &page.lab);
    outputs::refresh_now(document, page);
    let state = if restored.refused.is_empty() {
        OPENED
    } else {
        PARTLY
    };
    show_status(document, Some(&opened_message(&restored)), state);
    Ok(restored)
}

/// Opens the link in the page's address, if it has one.
fn open_from_location(document: &Document, page: &Rc<RefCell<Page>>) {
    let hash = dom::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default();
    if let Some(value) = codec::find(&hash) {
        // The outcome is on the page (#link-status); a refused link leaves the page as it is.
        open(document, &mut page.borrow_mut(), value).ok();
    }
}

/// Binds `#share-link` and the fragment's changes, then opens the address's link (at start-up:
/// before the first frame).
pub fn bind(
    document: &Document,
    page: &Rc<RefCell<Page>>,
    listeners: &mut Listeners,
) -> Result<(), String> {
    {
        let (page, doc) = (page.clone(), document.clone());
        listeners.on(document, Control::ShareLink, "click", move |_| {
            share(&doc, &page.borrow());
        })?;
    }
    if let Some(window) = dom::window() {
        let (page, doc) = (page.clone(), document.clone());
        listeners.add(window.as_ref(), "hashchange", move |_| {
            open_from_location(&doc, &page);
        })?;
    }
    open_from_location(document, page);
    Ok(())
}
