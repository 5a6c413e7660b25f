//! The page's JavaScript bundles (`cargo xtask js`: one esbuild bundle per entry of `web/js/`,
//! served as `js/<name>` beside index.html), imported when the page first needs one. Each
//! bundle wraps one library behind a small API of its own (`web/js/editor.js`: the code
//! editor), so that the rest of the crate does not know which library it is.
//!
//! A page without the bundle (the wasm-bindgen test runner serves none) gets an `Err` and does
//! without: every caller has a plain fallback.

use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;

#[wasm_bindgen(inline_js = "export function import_bundle(name) { \
    return import(new URL('js/' + name, document.baseURI).href); }")]
extern "C" {
    /// `import()` of `js/<name>` relative to the page (not to this snippet's own URL).
    #[wasm_bindgen(catch)]
    fn import_bundle(name: &str) -> Result<js_sys::Promise, JsValue>;
}

/// The module object of the bundle `name` (e.g. `"editor.js"`), or why it cannot be had.
pub async fn import(name: &str) -> Result<JsValue, String> {
    let promise = import_bundle(name).map_err(|e| describe(name, &e))?;
    JsFuture::from(promise)
        .await
        .map_err(|e| describe(name, &e))
}

/// The exported function `export` of a bundle's module object.
pub fn function(module: &JsValue, export: &str) -> Result<js_sys::Function, String> {
    js_sys::Reflect::get(module, &JsValue::from_str(export))
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .ok_or_else(|| format!("the bundle exports no function {export}"))
}

fn describe(name: &str, e: &JsValue) -> String {
    let why = js_sys::Reflect::get(e, &JsValue::from_str("message"))
        .ok()
        .and_then(|m| m.as_string())
        .or_else(|| e.as_string())
        .unwrap_or_else(|| "unknown error".to_string());
    format!("cannot load js/{name}: {why}")
}
