//! A panic or a fatal start-up error shows a banner on the page instead of a frozen canvas.

use wasm_bindgen::JsCast;
use web_sys::HtmlElement;

use crate::browser::dom;
use crate::shell::ids::Output;

/// Shows `message` in the page's error banner (made if the page lacks one) and logs it to the
/// console.
pub fn show_error(message: &str) {
    web_sys::console::error_1(&message.into());
    let Some(document) = dom::document() else {
        return;
    };
    let banner = match dom::element(&document, Output::ErrorBanner) {
        Ok(b) => b,
        Err(_) => {
            let Ok(b) = document.create_element("div") else {
                return;
            };
            b.set_id(Output::ErrorBanner.id());
            dom::set_attribute(&b, "role", Some("alert"));
            if let Some(body) = document.body() {
                if let Err(e) = body.prepend_with_node_1(&b) {
                    dom::warn("cannot show the error banner", &e);
                }
            }
            b
        }
    };
    banner.set_text_content(Some(message));
    if let Some(b) = banner.dyn_ref::<HtmlElement>() {
        b.set_hidden(false);
    }
}

/// Installs the panic hook: every panic message lands in the banner (and the console).
pub fn install() {
    std::panic::set_hook(Box::new(|info| {
        show_error(&format!(
            "The lab stopped because of an internal error; reload the page to start again. ({info})"
        ));
    }));
}
