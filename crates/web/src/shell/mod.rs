//! The page as a whole: its state ([`page::Page`]: the lab, the script, the clock, the page's
//! switches), its ids ([`ids`]) and frame accounting ([`frames`]); in the browser, start-up and
//! destroy ([`app`]), the one frame loop ([`runner`]), `window.idlab` ([`api`]), the panic
//! screen ([`panic`]) and what the page shows of the lab ([`outputs`]); the arm's summary and
//! the screen reader's announcements ([`announce`]).

pub mod announce;
pub mod frames;
pub mod ids;
pub mod page;

#[cfg(test)]
pub(crate) mod page_check;

wasm32_only! {
    pub mod api;
    pub mod app;
    pub mod outputs;
    pub mod panic;
    pub mod runner;
    #[cfg(test)]
    pub(crate) mod test_page;
}
