//! The live time charts: what each chart shows, from the session's log ([`data`]), and the
//! throttle of their redraws ([`throttle`]); in the browser, the uPlot charts and the exports
//! ([`panel`]).

pub mod data;
pub mod throttle;

wasm32_only! {
    pub mod panel;
}
