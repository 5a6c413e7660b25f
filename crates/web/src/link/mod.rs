//! The page's links: the lab's state as a link and back ([`codec`]), captured from the page and
//! restored into it ([`restore`]); in the browser, Share and the link opened ([`share`]).

pub mod codec;
pub mod restore;

wasm32_only! {
    pub mod share;
    #[cfg(test)]
    mod share_tests;
}
