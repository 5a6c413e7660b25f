//! The ghost run ("compare with"): a second session beside the student's ([`run`]) and its
//! metrics table ([`table`]); in the browser, its panel ([`panel`]). The view draws it with
//! [`crate::view::ghost_arm`].

pub mod run;
pub mod table;

wasm32_only! {
    pub mod panel;
    #[cfg(test)]
    mod panel_tests;
}
