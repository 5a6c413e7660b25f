//! Files the page offers for download: a link clicked in code, and text (a CSV, a script) as a
//! blob whose object URL is revoked once the download has had time to start.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::Document;

use crate::browser::dom;

/// How long a download's object URL lives before it is revoked, ms: long enough for the
/// browser to start the download (FileSaver.js waits as long), short of the page's life.
pub const OBJECT_URL_LIFE_MS: i32 = 40_000;

/// Offers `href` to the user as a download named `name`.
pub fn download(document: &Document, href: &str, name: &str) -> Result<(), String> {
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .ok()
        .and_then(|e| e.dyn_into().ok())
        .ok_or("cannot make a link")?;
    a.set_href(href);
    a.set_download(name);
    a.click();
    Ok(())
}

/// `text` as a download named `name` of type `mime`. The object URL is revoked once the
/// download has had time to start ([`OBJECT_URL_LIFE_MS`]); revoking it at once can cancel
/// the download.
pub fn download_text(
    document: &Document,
    text: &str,
    mime: &str,
    name: &str,
) -> Result<(), String> {
    let parts = js_sys::Array::new();
    parts.push(&text.into());
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)
        .map_err(|_| format!("cannot make {name}"))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)
        .map_err(|_| format!("cannot make a URL for {name}"))?;
    let clicked = download(document, &url, name);
    revoke_later(url);
    clicked
}

/// Revokes an object URL after [`OBJECT_URL_LIFE_MS`] (at once without a window).
fn revoke_later(url: String) {
    let revoke = {
        let url = url.clone();
        move || {
            if let Err(e) = web_sys::Url::revoke_object_url(&url) {
                dom::warn("cannot revoke a download's URL", &e);
            }
        }
    };
    let Some(window) = dom::window() else {
        revoke();
        return;
    };
    let callback = Closure::once_into_js(revoke);
    if let Err(e) = window.set_timeout_with_callback_and_timeout_and_arguments_0(
        callback.unchecked_ref(),
        OBJECT_URL_LIFE_MS,
    ) {
        dom::warn("cannot schedule a download URL's revocation", &e);
        if let Err(e) = web_sys::Url::revoke_object_url(&url) {
            dom::warn("cannot revoke a download's URL", &e);
        }
    }
}
