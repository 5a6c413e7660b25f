//! # idlab-web
//!
//! The page's wasm-bindgen entry. Thin: it binds the sheet's HTML panels to the core's
//! [`idlab_core::lab::Lab`] ([`sheet`]), draws the charts from the session's log, installs
//! `window.idlab` for scripts, starts wgpu on the canvas (WebGPU, else WebGL2), builds the
//! renderer's [`idlab_render::Frame`] from the core's forward kinematics ([`scene`]), and owns
//! the animation loop ([`state`]: fixed-step physics with a capped accumulator). Physics,
//! control and the sheet's semantics live in `idlab-core`.
//!
//! Everything that touches the browser is compiled for `wasm32` only; natively this crate is
//! just [`scene`], [`state`] and their tests, so `cargo test --workspace` and clippy run
//! anywhere.
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

pub mod scene;
pub mod state;

#[cfg(target_arch = "wasm32")]
pub mod api;
#[cfg(target_arch = "wasm32")]
pub mod app;
#[cfg(target_arch = "wasm32")]
pub mod charts;
#[cfg(target_arch = "wasm32")]
pub mod gpu;
#[cfg(target_arch = "wasm32")]
pub mod input;
#[cfg(target_arch = "wasm32")]
pub mod panic;
#[cfg(target_arch = "wasm32")]
pub mod sheet;

#[cfg(all(test, target_arch = "wasm32"))]
mod browser_tests;
#[cfg(all(test, target_arch = "wasm32"))]
mod lab_tests;

/// Module start (wasm-bindgen calls it when the page loads the module): the panic hook, then
/// the lab on the page's canvas. Not in test builds, whose harness has no lab page.
#[cfg(all(target_arch = "wasm32", not(test)))]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    panic::install();
    wasm_bindgen_futures::spawn_local(app::run());
}
