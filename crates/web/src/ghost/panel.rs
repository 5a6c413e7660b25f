//! The "Compare with" panel: `#compare-with` chooses the ghost run's controller (none, the joint
//! PIDs, the built-in computed torque, a shipped script, or a file from `#compare-upload`), and
//! `#compare-metrics` shows the two runs' metrics side by side (refreshed with the charts), or
//! why there is no ghost (a script that does not compile: `ghost.rhai:LINE:COL: what`).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use web_sys::{Document, HtmlInputElement, HtmlSelectElement};

use crate::browser::dom::{self, Listeners};
use crate::charts;
use crate::ghost::run::GhostController;
use crate::ghost::table;
use crate::script::examples;
use crate::shell::ids::{Control, Output};
use crate::shell::page::Page;

/// The `#compare-with` value of "no ghost".
pub const NONE: &str = "none";
/// The `#compare-with` value of an uploaded file.
pub const FILE: &str = "file";

fn select(document: &Document) -> Result<HtmlSelectElement, String> {
    dom::element(document, Control::CompareWith)?
        .dyn_into::<HtmlSelectElement>()
        .map_err(|_| format!("#{} is not a <select>", Control::CompareWith.id()))
}

/// Adds the shipped scripts to the menu, before its "file" option.
fn fill(
    document: &Document,
    select: &HtmlSelectElement,
    hide_solution: bool,
) -> Result<(), String> {
    let file = file_option(select);
    for example in examples::offered(hide_solution) {
        let option = document
            .create_element("option")
            .map_err(|_| "cannot make an option")?;
        let value = format!("example:{}", example.id);
        dom::set_attribute(&option, "value", Some(value.as_str()));
        let label = format!("Script: {}", example.label);
        option.set_text_content(Some(label.as_str()));
        let before: Option<&web_sys::Node> = file.as_deref();
        select
            .insert_before(&option, before)
            .map_err(|_| "cannot fill #compare-with")?;
    }
    Ok(())
}

/// Chooses the ghost's controller as the page's menu does (`none`, `pid`, `computed-torque`,
/// `example:<id>`); an unknown value is refused with what is known.
pub fn choose(document: &Document, page: &mut Page, value: &str) -> Result<(), String> {
    let hide_solution = hide_solution();
    let controller = match value {
        NONE => None,
        other => Some(
            GhostController::from_value(other, hide_solution).ok_or_else(|| {
                format!(
                    "compare with {other:?}: expected none, pid, computed-torque or example:<id> \
                 of a shipped script"
                )
            })?,
        ),
    };
    page.ghost.choose(controller, &page.lab);
    if let Ok(select) = select(document) {
        select.set_value(value);
    }
    show(document, page);
    Ok(())
}

/// A script's text (an upload, or `idlab.compareWith`'s) as the ghost's controller.
pub fn choose_script(document: &Document, page: &mut Page, name: &str, text: &str) {
    page.ghost.choose(
        Some(GhostController::Script {
            name: name.to_string(),
            text: text.to_string(),
        }),
        &page.lab,
    );
    if let Ok(select) = select(document) {
        if let Some(option) = file_option(&select) {
            let label = format!("Your file: {name}");
            option.set_text_content(Some(label.as_str()));
            dom::set_attribute(&option, "hidden", None);
        }
        select.set_value(FILE);
    }
    show(document, page);
}

/// The menu's option of an uploaded file.
fn file_option(select: &HtmlSelectElement) -> Option<web_sys::Element> {
    select
        .query_selector(&format!("option[value=\"{FILE}\"]"))
        .ok()
        .flatten()
}

/// Shows the ghost's controller in `#compare-with` as the page has it (after a link chose it).
pub fn sync(document: &Document, page: &Page) {
    let Ok(select) = select(document) else {
        return;
    };
    match page.ghost.controller() {
        None => select.set_value(NONE),
        Some(controller) => {
            let value = controller.value();
            if value == FILE {
                if let (Some(option), GhostController::Script { name, .. }) =
                    (file_option(&select), controller)
                {
                    let label = format!("Your file: {name}");
                    option.set_text_content(Some(label.as_str()));
                    dom::set_attribute(&option, "hidden", None);
                }
            }
            select.set_value(&value);
        }
    }
    show(document, page);
}

/// True when the address hides the solution (`?solution=hide`).
pub fn hide_solution() -> bool {
    let query = dom::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    examples::solution_hidden(&query)
}

fn upload(document: &Document, page: &Rc<RefCell<Page>>, input: &HtmlInputElement) {
    let (document, page) = (document.clone(), page.clone());
    dom::read_upload(
        input,
        "cannot read the ghost's script",
        move |name, text| {
            choose_script(&document, &mut page.borrow_mut(), &name, &text);
        },
    );
}

/// Binds the menu and the file input to `page`.
pub fn bind(
    document: &Document,
    page: &Rc<RefCell<Page>>,
    listeners: &mut Listeners,
) -> Result<(), String> {
    let menu = select(document)?;
    fill(document, &menu, hide_solution())?;
    {
        let (doc, el, page) = (document.clone(), menu.clone(), page.clone());
        listeners.add(menu.as_ref(), "change", move |_| {
            let value = el.value();
            let mut page = page.borrow_mut();
            if value == FILE {
                // Chosen again from the menu: the last uploaded file, if it is still the ghost's.
                show(&doc, &page);
                return;
            }
            if let Err(e) = choose(&doc, &mut page, &value) {
                dom::warn(&e, &wasm_bindgen::JsValue::NULL);
            }
        })?;
    }
    {
        let input = dom::input(document, Control::CompareUpload)?;
        let (doc, el, page) = (document.clone(), input.clone(), page.clone());
        listeners.add(input.as_ref(), "change", move |_| upload(&doc, &page, &el))?;
    }
    show(document, &page.borrow());
    Ok(())
}

/// Redraws `#compare-metrics`: the two runs side by side, the ghost's error, or a hint.
pub fn show(document: &Document, page: &Page) {
    let Ok(table) = dom::element(document, Output::CompareMetrics) else {
        return;
    };
    table.set_text_content(None);
    let row = |cells: &[&str], header: bool| {
        let tr = document.create_element("tr").ok()?;
        for (k, text) in cells.iter().enumerate() {
            let tag = if header || k == 0 { "th" } else { "td" };
            let cell = document.create_element(tag).ok()?;
            cell.set_text_content(Some(text));
            tr.append_child(&cell).ok()?;
        }
        table.append_child(&tr).ok()
    };
    let ghost = &page.ghost;
    let Some(controller) = ghost.controller() else {
        row(
            &["No ghost run: choose a controller to compare with."],
            true,
        );
        return;
    };
    if let Some(e) = ghost.error() {
        let message = format!("Ghost ({}): {e}", controller.label());
        row(&[message.as_str()], true);
        dom::set_attribute(&table, "data-error", Some(e));
    } else {
        dom::set_attribute(&table, "data-error", None);
    }
    let Some(compared) = ghost.compared(&page.lab) else {
        return;
    };
    let kinds = charts::panel::kinds(&page.lab);
    let title = format!("over {:.2} s", compared.t_s);
    let label = format!("ghost: {}", controller.label());
    row(&[title.as_str(), "this run", label.as_str()], true);
    for cells in table::rows(&compared, &kinds) {
        let [a, b, c] = &cells;
        row(&[a.as_str(), b.as_str(), c.as_str()], false);
    }
}
