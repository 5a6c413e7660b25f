//! The 3D view: the arm's bodies ([`arm`]), the scene the renderer draws ([`scene`]), the
//! ghost run's arm in it
//! ([`ghost_arm`]), the pen trace kept in step ([`trace_sync`]), the drag geometry ([`drag`])
//! and the GPU backend choice ([`gpu`]); in the browser, the canvas's surface ([`surface`])
//! and pointer and wheel input ([`input`]).

pub mod arm;
pub mod drag;
pub mod ghost_arm;
pub mod gpu;
pub mod scene;
pub mod trace_sync;

wasm32_only! {
    pub mod input;
    pub mod surface;
    #[cfg(test)]
    pub(crate) mod render_tests;
    #[cfg(test)]
    mod view_tests;
}
