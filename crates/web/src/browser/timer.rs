//! The page's one wait: a promise on the event loop's timer.

use wasm_bindgen::JsValue;

use crate::browser::dom;

/// Waits `ms` on the event loop (animation frames and other timers run meanwhile). Without a
/// window or a timer it goes on at once.
pub async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(w) = dom::window() {
            if w.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
                .is_ok()
            {
                return;
            }
        }
        // No timer: go on at once.
        if let Err(e) = resolve.call0(&JsValue::NULL) {
            dom::warn("cannot resolve a wait", &e);
        }
    });
    if let Err(e) = wasm_bindgen_futures::JsFuture::from(promise).await {
        dom::warn("a wait failed", &e);
    }
}
