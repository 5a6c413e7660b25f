//! # idlab-web
//!
//! The page's wasm-bindgen entry. Thin: it binds the sheet's HTML panels to the core's
//! [`idlab_core::lab::Lab`], draws the charts from the session's log, installs `window.idlab`
//! for scripts, and runs one animation loop (eframe's `AppRunner` shape: logic, then paint if
//! there is a 3D view) that draws the renderer's [`idlab_render::Frame`] with wgpu (WebGPU, else
//! WebGL2). Physics, control and the sheet's semantics live in `idlab-core`.
//!
//! Natively this crate is its pure part, tested with `cargo test`: the page ids ([`ids`]), the
//! clock ([`page`], [`frames`]), the scene and its trace ([`scene`], [`trace_sync`]), the drag
//! geometry ([`drag`]), the chart data ([`chart_data`]), number formats ([`format`]) and the lab
//! guide's live checks ([`guide_live`]). What
//! touches the browser is compiled for `wasm32` only:
//!
//! - [`app`]: start-up, the `App` handle, destroy;
//! - [`runner`]: the one frame loop; [`view`]: surface, renderer and scene; [`gpu`]: wgpu start;
//! - [`dom`]: the one listener registry, element lookups, the clock;
//! - [`sheet`], [`outputs`], [`controls`]: the lab's controls, what the page shows, the page's
//!   own controls; [`charts`]: the charts (the uPlot bundle, fed one buffer per chart) and the
//!   exports; [`input`]: pointer and wheel on the view;
//! - [`api`]: `window.idlab`; [`panic`]: the error banner; [`guide_panel`]: the lab guide;
//! - [`bundle`]: the page's JavaScript bundles from npm (`web/js/`), imported when needed.

pub mod chart_data;
pub mod closed_form;
pub mod drag;
pub mod equations_tex;
pub mod examples;
pub mod format;
pub mod frames;
pub mod ghost;
pub mod ghost_scene;
pub mod ghost_table;
pub mod gpu;
pub mod guide_grade;
pub mod guide_live;
pub mod ids;
pub mod link;
pub mod link_restore;
pub mod page;
pub mod scene;
pub mod script_text;
pub mod scripted;
pub mod trace_sync;

#[cfg(target_arch = "wasm32")]
pub mod api;
#[cfg(target_arch = "wasm32")]
pub mod app;
#[cfg(target_arch = "wasm32")]
pub mod bundle;
#[cfg(target_arch = "wasm32")]
pub mod charts;
#[cfg(target_arch = "wasm32")]
pub mod controls;
#[cfg(target_arch = "wasm32")]
pub mod dom;
#[cfg(target_arch = "wasm32")]
pub mod editor;
#[cfg(target_arch = "wasm32")]
pub mod equations;
#[cfg(target_arch = "wasm32")]
pub mod equations_typeset;
#[cfg(target_arch = "wasm32")]
pub mod ghost_panel;
#[cfg(target_arch = "wasm32")]
pub mod guide_panel;
#[cfg(target_arch = "wasm32")]
pub mod input;
#[cfg(target_arch = "wasm32")]
pub mod outputs;
#[cfg(target_arch = "wasm32")]
pub mod panic;
#[cfg(target_arch = "wasm32")]
pub mod runner;
#[cfg(target_arch = "wasm32")]
pub mod script_panel;
#[cfg(target_arch = "wasm32")]
pub mod share;
#[cfg(target_arch = "wasm32")]
pub mod sheet;
#[cfg(target_arch = "wasm32")]
pub mod view;

#[cfg(test)]
mod page_check;
#[cfg(test)]
mod scripted_tests;

#[cfg(all(test, target_arch = "wasm32"))]
mod browser_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod equations_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod ghost_browser_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod guide_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod lab_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod link_browser_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod script_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod test_page;
#[cfg(all(test, target_arch = "wasm32"))]
mod view_tests;

/// Module start (wasm-bindgen calls it when the page loads the module): the panic hook, then
/// the lab on the page. Not in test builds, whose harness has no lab page.
#[cfg(all(target_arch = "wasm32", not(test)))]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    panic::install();
    wasm_bindgen_futures::spawn_local(app::run());
}
