//! The "Equations" panel's typesetting: after the page's first frame, the bundle
//! `web/js/math.js` (the formulas' MathML, typeset by KaTeX at build time) is imported and
//! draws every formula of the panel once; without it the TeX source stays as text, and the
//! panel says why on `<body data-equations>`.

use wasm_bindgen::JsValue;
use web_sys::{Document, Element};

use crate::browser::timer::sleep_ms;
use crate::browser::{bundle, dom};

/// The typesetting bundle (`web/js/math.js`).
pub const BUNDLE: &str = "math.js";
/// How long the typesetting waits for the page's first frame before going ahead, ms.
const FIRST_FRAME_WAIT_MS: f64 = 10_000.0;
/// How often it looks, ms.
const POLL_MS: i32 = 100;

/// Waits until the page has drawn its first frame (`<body data-first-frame-ms>`) or knows it
/// has no view (`data-backend="none"`), at most [`FIRST_FRAME_WAIT_MS`], so that the bundle's
/// download does not delay the first frame.
async fn wait_for_first_frame(document: &Document) {
    let start = dom::now_ms();
    while dom::now_ms() - start < FIRST_FRAME_WAIT_MS {
        let drawn = document.body().is_some_and(|b| {
            b.has_attribute("data-first-frame-ms")
                || b.get_attribute("data-backend").as_deref() == Some("none")
        });
        if drawn {
            break;
        }
        sleep_ms(POLL_MS).await;
    }
}

/// Imports the MathML bundle after the first frame and typesets each of `formulas` (its TeX in
/// `data-tex`) once; Err(why) if the bundle could not be had (the formulas stay as text).
pub async fn after_first_frame(document: &Document, formulas: &[Element]) -> Result<(), String> {
    wait_for_first_frame(document).await;
    let typeset = match bundle::import(BUNDLE).await {
        Ok(module) => bundle::function(&module, "typeset"),
        Err(e) => Err(e),
    };
    let typeset = typeset?;
    for el in formulas {
        let tex = el.get_attribute("data-tex").unwrap_or_default();
        if let Err(e) = typeset.call2(&JsValue::NULL, el, &JsValue::from_str(&tex)) {
            dom::warn("cannot typeset a formula", &e);
        }
    }
    Ok(())
}
