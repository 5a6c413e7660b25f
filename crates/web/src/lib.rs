//! # idlab-web
//!
//! The page's wasm-bindgen entry. Thin: it starts wgpu on the canvas (WebGPU, else WebGL2),
//! builds the renderer's [`idlab_render::Frame`] from the core's forward kinematics
//! ([`scene`]), and owns the animation loop. Physics and control live in `idlab-core`.
//!
//! Everything that touches the browser is compiled for `wasm32` only; natively this crate is
//! just [`scene`] and its tests, so `cargo test --workspace` and clippy run anywhere.
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

pub mod scene;

#[cfg(target_arch = "wasm32")]
pub mod app;
#[cfg(target_arch = "wasm32")]
pub mod gpu;
#[cfg(target_arch = "wasm32")]
pub mod input;
#[cfg(target_arch = "wasm32")]
pub mod panic;

#[cfg(all(test, target_arch = "wasm32"))]
mod browser_tests;

/// Module start (wasm-bindgen calls it when the page loads the module): the panic hook, then
/// the lab on the page's canvas. Not in test builds, whose harness has no lab page.
#[cfg(all(target_arch = "wasm32", not(test)))]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    panic::install();
    wasm_bindgen_futures::spawn_local(app::run());
}
