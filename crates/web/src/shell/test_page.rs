//! Browser-test helpers: the page's markup mounted in the test document, and a student's hands
//! on it (typing into cells, clicking, ticking boxes, reading what the page shows), all by the
//! typed ids.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::{JsCast, JsValue};
use web_sys::{Document, Element, HtmlElement, HtmlInputElement};

use crate::shell::app::{mount, Mounted};
use crate::shell::ids::PageId;
use crate::shell::page::Page;

/// The one wait, for the tests as for the page.
pub use crate::browser::timer::sleep_ms;

/// The page students get: its `<body>` is mounted, so the ids under test are theirs.
const PAGE: &str = include_str!("../../../../web/index.html");
/// Id of the container the page is mounted in (beside the test harness's output); the tests'
/// own, not the page's.
const CONTAINER_ID: &str = "lab-under-test";

/// The test document.
pub fn document() -> Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a document")
}

/// Puts the page's `<body>` into the test document (replacing the last test's) and binds a
/// fresh lab to it, paused.
pub fn mounted() -> Mounted {
    let doc = document();
    let open = PAGE.find("<body>").expect("the page has a <body>") + "<body>".len();
    let close = PAGE.find("</body>").expect("the page closes <body>");
    if let Some(old) = doc.get_element_by_id(CONTAINER_ID) {
        old.remove();
    }
    let container = doc.create_element("div").expect("a div");
    container.set_id(CONTAINER_ID);
    container.set_inner_html(&PAGE[open..close]);
    doc.body()
        .expect("a body")
        .append_child(&container)
        .expect("appended");
    let m = mount(&doc).expect("the sheet binds");
    m.page.borrow_mut().running = false;
    m
}

/// The element `id`.
pub fn element(id: impl PageId) -> Element {
    document()
        .get_element_by_id(id.id())
        .unwrap_or_else(|| panic!("no #{}", id.id()))
}

/// The `<input>` `id`.
pub fn input(id: impl PageId) -> HtmlInputElement {
    element(id).dyn_into().expect("an <input>")
}

fn dispatch(el: &Element, event: &str) {
    let event = web_sys::Event::new(event).expect("an event");
    el.dispatch_event(&event).expect("dispatched");
}

/// Types `text` into a cell and leaves it (a `change` event).
pub fn type_into(id: impl PageId, text: &str) {
    let el = input(id);
    el.set_value(text);
    dispatch(&el, "change");
}

/// Moves a slider or picks a colour (an `input` event).
pub fn slide(id: impl PageId, value: &str) {
    let el = input(id);
    el.set_value(value);
    dispatch(&el, "input");
}

/// Ticks or unticks a box.
pub fn toggle(id: impl PageId, on: bool) {
    let el = input(id);
    el.set_checked(on);
    dispatch(&el, "change");
}

/// Clicks a button.
pub fn click(id: impl PageId) {
    let el: HtmlElement = element(id).dyn_into().expect("an HTML element");
    el.click();
}

/// The text the element shows.
pub fn text(id: impl PageId) -> String {
    element(id).text_content().unwrap_or_default()
}

/// The text of element `id` (by its raw id: the derived `<id>-msg` spans).
pub fn text_of(raw_id: &str) -> String {
    document()
        .get_element_by_id(raw_id)
        .and_then(|e| e.text_content())
        .unwrap_or_default()
}

/// True if the element has `class`.
pub fn has_class(id: impl PageId, class: &str) -> bool {
    element(id).class_list().contains(class)
}

/// The numbers in a `<table>`'s cells, row by row.
pub fn table_cells(id: impl PageId) -> Vec<String> {
    let cells = element(id).query_selector_all("td").expect("a selector");
    (0..cells.length())
        .filter_map(|i| cells.item(i)?.text_content())
        .collect()
}

/// Calls `window.idlab.<name>(args...)`; Err with the exception's message if it throws.
pub fn api(name: &str, args: &[JsValue]) -> Result<JsValue, String> {
    let window = web_sys::window().expect("a window");
    let api = js_sys::Reflect::get(&window, &"idlab".into()).expect("window.idlab");
    let f: js_sys::Function = js_sys::Reflect::get(&api, &name.into())
        .expect("a method")
        .dyn_into()
        .unwrap_or_else(|_| panic!("idlab.{name} is not a function"));
    let args: js_sys::Array = args.iter().collect();
    f.apply(&api, &args).map_err(|e| {
        js_sys::Reflect::get(&e, &"message".into())
            .ok()
            .and_then(|m| m.as_string())
            .unwrap_or_else(|| format!("{e:?}"))
    })
}

/// Runs `seconds` of simulated time.
pub fn run(page: &Rc<RefCell<Page>>, seconds: f64) {
    page.borrow_mut().advance(seconds, || 0.0);
}
