//! The students' control scripts: the shipped examples ([`examples`]), the applied script
//! ([`scripted`]) and the editor's text edits ([`text`]); in the browser, the editor
//! ([`editor`]) and the "Control script" panel ([`panel`]).

pub mod console;
pub mod examples;
pub mod scripted;
pub mod text;

#[cfg(test)]
mod scripted_tests;

wasm32_only! {
    pub mod editor;
    pub mod panel;
    pub mod watch_chart;
    #[cfg(test)]
    mod panel_tests;
    #[cfg(test)]
    mod output_tests;
}
