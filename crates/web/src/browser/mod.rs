//! The browser, for every panel (compiled for `wasm32` only): the DOM helpers, the one
//! listener registry and the clock ([`dom`]), downloads ([`files`]), the one wait ([`timer`])
//! and the page's JavaScript bundles from npm (`web/js/`), imported when needed ([`bundle`]).

pub mod bundle;
pub mod dom;
pub mod files;
pub mod timer;
