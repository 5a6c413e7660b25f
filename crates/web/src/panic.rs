//! A panic or a fatal start-up error shows a banner on the page instead of a frozen canvas.

use wasm_bindgen::JsCast;
use web_sys::HtmlElement;

/// Id of the banner element (created if the page lacks one).
pub const BANNER_ID: &str = "error-banner";

/// Shows `message` in the page's error banner and logs it to the console.
pub fn show_error(message: &str) {
    web_sys::console::error_1(&message.into());
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let banner = match document.get_element_by_id(BANNER_ID) {
        Some(b) => b,
        None => {
            let Ok(b) = document.create_element("div") else {
                return;
            };
            b.set_id(BANNER_ID);
            let _ = b.set_attribute("role", "alert");
            if let Some(body) = document.body() {
                let _ = body.prepend_with_node_1(&b);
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
