//! The page's DOM plumbing, once: the one listener registry ([`Listeners`], eframe's
//! `add_event_listener` pattern: every listener is removed when its owner drops), element
//! lookups by typed id ([`PageId`]), text and attribute writes, and the clock ([`now_ms`]).

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{
    AddEventListenerOptions, Document, Element, Event, EventTarget, HtmlCanvasElement,
    HtmlInputElement, Window,
};

use crate::shell::ids::PageId;

/// The browser window, if there is one (not in a worker).
pub fn window() -> Option<Window> {
    web_sys::window()
}

/// The page's document.
pub fn document() -> Option<Document> {
    window()?.document()
}

/// Milliseconds since navigation (`performance.now()`), the page's one clock; 0 without one.
pub fn now_ms() -> f64 {
    window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// CSS px per device px.
pub fn device_pixel_ratio() -> f64 {
    window().map_or(1.0, |w| w.device_pixel_ratio())
}

/// Logs a failure that changes nothing the user sees (a listener that was already gone, an
/// attribute on a detached element) to the console, instead of dropping it silently.
pub fn warn(what: &str, error: &JsValue) {
    web_sys::console::warn_2(&JsValue::from_str(what), error);
}

/// The element with id `id`.
pub fn element(document: &Document, id: impl PageId) -> Result<Element, String> {
    document
        .get_element_by_id(id.id())
        .ok_or_else(|| format!("the page has no element #{}", id.id()))
}

/// The `<input>` with id `id`.
pub fn input(document: &Document, id: impl PageId) -> Result<HtmlInputElement, String> {
    element(document, id)?
        .dyn_into::<HtmlInputElement>()
        .map_err(|_| format!("#{} is not an <input>", id.id()))
}

/// The `<canvas>` with id `id`.
pub fn canvas(document: &Document, id: impl PageId) -> Result<HtmlCanvasElement, String> {
    element(document, id)?
        .dyn_into::<HtmlCanvasElement>()
        .map_err(|_| format!("#{} is not a <canvas>", id.id()))
}

/// Writes `text` into the element `id`, if the page has it (outputs are optional: a page
/// without the live values panel still runs).
pub fn set_text(document: &Document, id: impl PageId, text: &str) {
    if let Some(el) = document.get_element_by_id(id.id()) {
        el.set_text_content(Some(text));
    }
}

/// Sets (`Some`) or removes (`None`) an attribute.
pub fn set_attribute(el: &Element, name: &str, value: Option<&str>) {
    let result = match value {
        Some(v) => el.set_attribute(name, v),
        None => el.remove_attribute(name),
    };
    if let Err(e) = result {
        warn(&format!("cannot set the attribute {name}"), &e);
    }
}

/// Adds or removes a class.
pub fn set_class(el: &Element, class: &str, on: bool) {
    if let Err(e) = el.class_list().toggle_with_force(class, on) {
        warn(&format!("cannot set the class {class}"), &e);
    }
}

/// One registered listener: where, for which event, and the closure JS calls.
struct Registration {
    target: EventTarget,
    event: &'static str,
    closure: Closure<dyn FnMut(Event)>,
}

/// Event listeners; every one is removed from its target when this drops.
#[derive(Default)]
pub struct Listeners {
    registered: Vec<Registration>,
}

impl Listeners {
    /// Adds `handler` for `event` on `target` (not passive, so that it may prevent defaults).
    pub fn add(
        &mut self,
        target: &EventTarget,
        event: &'static str,
        handler: impl FnMut(Event) + 'static,
    ) -> Result<(), String> {
        let closure = Closure::<dyn FnMut(Event)>::new(handler);
        let options = AddEventListenerOptions::new();
        options.set_passive(false);
        target
            .add_event_listener_with_callback_and_add_event_listener_options(
                event,
                closure.as_ref().unchecked_ref(),
                &options,
            )
            .map_err(|_| format!("cannot listen to {event}"))?;
        self.registered.push(Registration {
            target: target.clone(),
            event,
            closure,
        });
        Ok(())
    }

    /// Adds `handler` for `event` on the element `id`.
    pub fn on(
        &mut self,
        document: &Document,
        id: impl PageId,
        event: &'static str,
        handler: impl FnMut(Event) + 'static,
    ) -> Result<(), String> {
        let el = element(document, id)?;
        self.add(el.as_ref(), event, handler)
    }
}

impl Drop for Listeners {
    fn drop(&mut self) {
        for r in self.registered.drain(..) {
            if let Err(e) = r
                .target
                .remove_event_listener_with_callback(r.event, r.closure.as_ref().unchecked_ref())
            {
                warn(&format!("cannot remove a {} listener", r.event), &e);
            }
        }
    }
}

/// Reads the file chosen in `input` as text and hands its name and text to `take`; a file that
/// cannot be read is warned about as `what`. The input is emptied afterwards, so that the same
/// file can be chosen again.
pub fn read_upload(
    input: &web_sys::HtmlInputElement,
    what: &'static str,
    take: impl FnOnce(String, String) + 'static,
) {
    let Some(file) = input.files().and_then(|f| f.get(0)) else {
        return;
    };
    let input = input.clone();
    wasm_bindgen_futures::spawn_local(async move {
        match wasm_bindgen_futures::JsFuture::from(file.text()).await {
            Ok(t) => take(file.name(), t.as_string().unwrap_or_default()),
            Err(e) => warn(what, &e),
        }
        input.set_value("");
    });
}
