//! The code editor in `#script-editor`: a plain `<textarea>` at once (so the panel works from
//! the first frame, and for good where the bundle cannot load, as in the wasm-bindgen test
//! runner), replaced by CodeMirror from the bundle `editor.js` ([`upgrade`]) as soon as it
//! has loaded, with the textarea's text. Which one it is stays in here: the panel reads and
//! writes the text and the error mark through [`text`], [`set_text`] and [`mark`].
//!
//! The CodeMirror handle lives on the host element (a JS property), so there is no global
//! state; both editors tell the page by events on the host ([`CHANGE`], [`APPLY`]).

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlTextAreaElement};

use crate::browser::bundle;
use crate::browser::dom;
use crate::browser::timer::sleep_ms;

/// The bundle that wraps CodeMirror (`web/js/editor.js`).
pub const BUNDLE: &str = "editor.js";
/// Fired on the host after every edit.
pub const CHANGE: &str = "editor-change";
/// Fired on the host on Ctrl-Enter.
pub const APPLY: &str = "editor-apply";
/// The host's property holding CodeMirror's handle, once it has loaded.
const HANDLE: &str = "idlabEditor";
/// The class of the plain textarea.
pub const PLAIN_CLASS: &str = "script-plain";
/// `<body data-editor>`: "plain" until CodeMirror has loaded, then "codemirror" (or
/// "plain: why" if it cannot).
pub const EDITOR_ATTR: &str = "data-editor";

/// CodeMirror's handle on `host`, if it has loaded.
fn handle(host: &Element) -> Option<JsValue> {
    js_sys::Reflect::get(host, &JsValue::from_str(HANDLE))
        .ok()
        .filter(|h| h.is_object())
}

/// The plain textarea in `host`, if it is still there.
pub fn plain(host: &Element) -> Option<HtmlTextAreaElement> {
    host.query_selector(&format!("textarea.{PLAIN_CLASS}"))
        .ok()
        .flatten()
        .and_then(|el| el.dyn_into::<HtmlTextAreaElement>().ok())
}

/// Calls `handle.method(args...)`.
fn call(handle: &JsValue, method: &str, args: &[JsValue]) -> Result<JsValue, String> {
    let f = js_sys::Reflect::get(handle, &JsValue::from_str(method))
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .ok_or_else(|| format!("the editor has no {method}()"))?;
    let args: js_sys::Array = args.iter().collect();
    f.apply(handle, &args)
        .map_err(|e| format!("editor.{method}(): {e:?}"))
}

fn set_body_editor(document: &Document, what: &str) {
    if let Some(body) = document.body() {
        dom::set_attribute(&body, EDITOR_ATTR, Some(what));
    }
}

/// Puts a plain textarea holding `text` into `host` (the editor until [`upgrade`]).
pub fn mount_plain(document: &Document, host: &Element, text: &str) -> Result<(), String> {
    let area = document
        .create_element("textarea")
        .ok()
        .and_then(|el| el.dyn_into::<HtmlTextAreaElement>().ok())
        .ok_or("cannot make a textarea")?;
    area.set_class_name(PLAIN_CLASS);
    area.set_value(text);
    area.set_spellcheck(false);
    dom::set_attribute(&area, "aria-label", Some("Control script"));
    dom::set_attribute(&area, "wrap", Some("off"));
    host.replace_children_with_node_1(&area);
    set_body_editor(document, "plain");
    Ok(())
}

/// How long the editor waits for the page's first frame before it loads anyway, ms.
const FIRST_FRAME_WAIT_MS: i32 = 10_000;
/// How often it looks, ms.
const POLL_MS: i32 = 100;

/// Until the page has drawn its first frame (`<body data-first-frame-ms>`) or knows it has
/// no view (`data-backend="none"`), at most [`FIRST_FRAME_WAIT_MS`]: the editor is not what
/// the student sees first, so its bundle waits for the 3D view.
async fn after_first_frame(document: &Document) {
    let mut waited = 0;
    while waited < FIRST_FRAME_WAIT_MS {
        let body = document.body();
        let drawn = body.as_ref().is_some_and(|b| {
            b.has_attribute("data-first-frame-ms")
                || b.get_attribute("data-backend").as_deref() == Some("none")
        });
        if drawn {
            return;
        }
        sleep_ms(POLL_MS).await;
        waited += POLL_MS;
    }
}

/// Replaces the textarea with CodeMirror (keeping its text) once the page has drawn its first
/// frame; on failure the textarea stays and `<body data-editor>` says why.
pub async fn upgrade(document: Document, host: Element) {
    after_first_frame(&document).await;
    match load(&host).await {
        Ok(()) => set_body_editor(&document, "codemirror"),
        Err(e) => {
            dom::warn(
                "the code editor did not load; a plain text box stands in",
                &e.clone().into(),
            );
            set_body_editor(&document, &format!("plain: {e}"));
        }
    }
}

async fn load(host: &Element) -> Result<(), String> {
    let module = bundle::import(BUNDLE).await?;
    let create = bundle::function(&module, "createEditor")?;
    // The text as it is now (the student may have typed while the bundle loaded).
    let text = text(host);
    let h = create
        .call2(&JsValue::NULL, host, &JsValue::from_str(&text))
        .map_err(|e| format!("createEditor: {e:?}"))?;
    js_sys::Reflect::set(host, &JsValue::from_str(HANDLE), &h)
        .map_err(|_| "cannot keep the editor's handle".to_string())?;
    if let Some(area) = plain(host) {
        area.remove();
    }
    Ok(())
}

/// The editor's text.
pub fn text(host: &Element) -> String {
    if let Some(h) = handle(host) {
        if let Some(t) = call(&h, "text", &[]).ok().and_then(|t| t.as_string()) {
            return t;
        }
    }
    plain(host).map(|a| a.value()).unwrap_or_default()
}

/// Replaces the editor's text (undoable in CodeMirror).
pub fn set_text(host: &Element, text: &str) {
    if let Some(h) = handle(host) {
        if let Err(e) = call(&h, "setText", &[JsValue::from_str(text)]) {
            dom::warn("cannot set the script", &e.into());
        }
    } else if let Some(area) = plain(host) {
        area.set_value(text);
    }
}

/// Marks the error's line with its message (`Some((line, col, message))`), or clears it.
pub fn mark(host: &Element, error: Option<(usize, usize, &str)>) {
    if let Some(h) = handle(host) {
        let result = match error {
            Some((line, col, message)) => call(
                &h,
                "markError",
                &[
                    JsValue::from_f64(line as f64),
                    JsValue::from_f64(col as f64),
                    JsValue::from_str(message),
                ],
            ),
            None => call(&h, "clearError", &[]),
        };
        if let Err(e) = result {
            dom::warn("cannot mark the script's error", &e.into());
        }
        return;
    }
    let Some(area) = plain(host) else {
        return;
    };
    dom::set_class(&area, "bad", error.is_some());
    if let Some((line, _, _)) = error {
        // Select the line, so that it shows where the error is.
        let value = area.value();
        let (start, end) = crate::script::text::line_span(&value, line);
        if let Err(e) = area.set_selection_range(start as u32, end as u32) {
            dom::warn("cannot select the error's line", &e);
        }
    }
}

/// Marks each warning's line with its message (`script.rhai:LINE:COL: warning: ...`), or
/// clears them (an empty list). The plain textarea has no marks: its warnings are in the
/// console.
pub fn warnings(host: &Element, warnings: &[idlab_script::ScriptWarning]) {
    let Some(h) = handle(host) else {
        return;
    };
    let list: js_sys::Array = warnings
        .iter()
        .map(|w| {
            let o = js_sys::Object::new();
            for (key, value) in [
                ("line", JsValue::from_f64(w.line as f64)),
                ("col", JsValue::from_f64(w.col as f64)),
                (
                    "message",
                    JsValue::from_str(&format!("warning: {}", w.message)),
                ),
            ] {
                let _ = js_sys::Reflect::set(&o, &key.into(), &value);
            }
            JsValue::from(o)
        })
        .collect();
    if let Err(e) = call(&h, "markWarnings", &[list.into()]) {
        dom::warn("cannot mark the script's warnings", &e.into());
    }
}

/// The plain textarea's own keys: Tab indents (4 spaces), Ctrl-Enter applies (true).
pub fn plain_key(area: &HtmlTextAreaElement, key: &str, ctrl: bool) -> bool {
    if key == "Enter" && ctrl {
        return true;
    }
    if key == "Tab" && !ctrl {
        let value = area.value();
        let start = area.selection_start().ok().flatten().unwrap_or(0) as usize;
        let end = area.selection_end().ok().flatten().unwrap_or(0) as usize;
        let (text, caret) = crate::script::text::insert_indent(&value, start, end);
        area.set_value(&text);
        if let Err(e) = area.set_selection_range(caret as u32, caret as u32) {
            dom::warn("cannot move the caret", &e);
        }
    }
    false
}
