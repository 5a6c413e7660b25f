//! The lab's sheet in the DOM (compiled for `wasm32` only): its cells, buttons and switches
//! bound to the lab ([`panel`]), and the page's own controls beside it ([`controls`]).

pub mod controls;
pub mod panel;

#[cfg(test)]
mod lab_tests;
