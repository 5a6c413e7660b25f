//! The lab guide: its live checks on the student's run ([`live`]) and the applied script
//! graded as `idlab check` grades it ([`grade`]); in the browser, its panel ([`panel`]).

pub mod grade;
pub mod live;

wasm32_only! {
    pub mod panel;
    #[cfg(test)]
    mod panel_tests;
}
