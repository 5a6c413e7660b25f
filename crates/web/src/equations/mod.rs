//! The "Equations" panel: the SCARA's M, C, phi and B in closed form ([`closed_form`]) and
//! their TeX ([`tex`], also compiled into xtask's build-time typesetting); in the browser, the
//! panel ([`panel`]) and its typesetting ([`typeset`]).

pub mod closed_form;
pub mod tex;

wasm32_only! {
    pub mod panel;
    pub mod typeset;
    #[cfg(test)]
    mod panel_tests;
}
