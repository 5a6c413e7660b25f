//! # idlab-web
//!
//! The page's wasm-bindgen entry. Thin: it binds the sheet's HTML panels to the core's
//! [`idlab_core::lab::Lab`], draws the charts from the session's log, installs `window.idlab`
//! for scripts, and runs one animation loop (eframe's `AppRunner` shape: logic, then paint if
//! there is a 3D view) that draws the renderer's [`idlab_render::Frame`] with wgpu (WebGPU, else
//! WebGL2). Physics, control and the sheet's semantics live in `idlab-core`.
//!
//! One folder per part of the page. In each, the logic without the DOM is compiled everywhere
//! and tested natively with `cargo test`; what touches the browser is compiled for `wasm32`
//! only, said once in the folder's `mod.rs` ([`wasm32_only!`]) and tested in headless browsers
//! (`cargo xtask test-web`):
//!
//! - [`shell`]: the page's state ([`shell::page::Page`]), its ids and frame accounting; in the
//!   browser, start-up, the one frame loop, `window.idlab`, the panic screen and the readouts;
//! - [`browser`] (`wasm32`): the DOM helpers and listener registry, downloads, the one timer,
//!   the JavaScript bundles' import;
//! - [`view`]: the 3D scene, the ghost's arm, the pen trace and the drag geometry; in the
//!   browser, the surface, the GPU start and pointer input;
//! - [`sheet`] (`wasm32`): the lab's sheet and the page's own controls;
//! - [`charts`]: the chart data and the redraw throttle; in the browser, the uPlot charts;
//! - [`script`]: the shipped scripts and the applied script; in the browser, the editor and
//!   the "Control script" panel;
//! - [`guide`]: the lab guide's live checks and grading; in the browser, its panel;
//! - [`ghost`]: the ghost run and its metrics table; in the browser, its panel;
//! - [`link`]: the page's links (the format, capture and restore); in the browser, Share;
//! - [`equations`]: the closed forms and their TeX; in the browser, the panel and typesetting;
//! - [`format`], [`colour`]: numbers and colours as the page writes and reads them.

/// Items compiled for `wasm32` only (the browser's part of a folder), said once per folder.
macro_rules! wasm32_only {
    ($($item:item)*) => {
        $(#[cfg(target_arch = "wasm32")] $item)*
    };
}

pub mod charts;
pub mod colour;
pub mod equations;
pub mod format;
pub mod ghost;
pub mod guide;
pub mod link;
pub mod script;
pub mod shell;
pub mod view;

wasm32_only! {
    pub mod browser;
    pub mod sheet;
}

/// Module start (wasm-bindgen calls it when the page loads the module): the panic hook, then
/// the lab on the page. Not in test builds, whose harness has no lab page.
#[cfg(all(target_arch = "wasm32", not(test)))]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    shell::panic::install();
    wasm_bindgen_futures::spawn_local(shell::app::run());
}
