//! The lab's controls on the page: every [`Cell`], [`Button`] and [`Switch`] of the core bound
//! to its element. A cell edit goes to [`Lab::set_cell`]; a refused one turns the cell red with
//! the reason beside it and the last good value stays in force. The inputs show what the lab
//! holds: [`show_cells`] writes every cell and switch from the lab at bind time and after a
//! scenario is loaded (so the defaults live only in `Cells::default()`).
//!
//! The script API goes through the same functions ([`edit_cell`], [`press`]), so a script and
//! a student see the same page.
//!
//! [`Lab::set_cell`]: idlab_core::lab::Lab::set_cell

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::lab::{Button, Cell, CellError, Lab, LabError, Switch};
use web_sys::{Document, Element};

use crate::browser::dom::{self, Listeners};
use crate::format::cell_text;
use crate::shell::ids::{message_id, Output, PageId};
use crate::shell::outputs;
use crate::shell::page::Page;

/// Class of a refused control.
pub const BAD: &str = "bad";

/// The message span of a refused control (`#<id>-msg`), made beside it on first use.
fn message_element(document: &Document, id: impl PageId) -> Option<Element> {
    let msg_id = message_id(id);
    if let Some(el) = document.get_element_by_id(&msg_id) {
        return Some(el);
    }
    let control = document.get_element_by_id(id.id())?;
    let el = document.create_element("span").ok()?;
    el.set_id(&msg_id);
    el.set_class_name("msg");
    dom::set_attribute(&el, "role", Some("status"));
    control.parent_node()?.append_child(&el).ok()?;
    Some(el)
}

/// Shows a control as good (`None`) or refused with the reason.
pub fn mark(document: &Document, id: impl PageId, error: Option<&str>) {
    let Some(control) = document.get_element_by_id(id.id()) else {
        return;
    };
    dom::set_class(&control, BAD, error.is_some());
    dom::set_attribute(&control, "aria-invalid", error.map(|_| "true"));
    match error {
        Some(text) => {
            if let Some(msg) = message_element(document, id) {
                msg.set_text_content(Some(text));
            }
        }
        None => {
            if let Some(msg) = document.get_element_by_id(&message_id(id)) {
                msg.set_text_content(None);
            }
        }
    }
}

/// Writes every cell and switch of `lab` into its input and clears the red marks.
pub fn show_cells(document: &Document, lab: &Lab) -> Result<(), String> {
    for cell in Cell::ALL {
        dom::input(document, cell)?.set_value(&cell_text(lab.cells().value(cell)));
        mark(document, cell, None);
    }
    for switch in Switch::ALL {
        dom::input(document, switch)?.set_checked(lab.switch(switch));
        mark(document, switch, None);
    }
    Ok(())
}

/// Types `text` into `cell` as the student does: the lab takes it or refuses it, and the cell
/// shows the text, red with the reason if refused.
pub fn edit_cell(
    document: &Document,
    page: &mut Page,
    cell: Cell,
    text: &str,
) -> Result<(), CellError> {
    let result = page.lab.set_cell(cell, text);
    if let Ok(input) = dom::input(document, cell) {
        if input.value() != text {
            input.set_value(text);
        }
    }
    mark(
        document,
        cell,
        result.as_ref().err().map(|e| e.message.as_str()),
    );
    page.invalidate();
    result
}

/// Presses `button`: the lab acts, IK's refusal shows in `#ik-msg`, and the kinematics outputs
/// and the sheet show the result at once.
pub fn press(document: &Document, page: &mut Page, button: Button) -> Result<(), CellError> {
    let result = page.lab.press(button);
    page.sheet_changed();
    if button == Button::IkGo {
        let message = result.as_ref().err().map_or("", |e| e.message.as_str());
        dom::set_text(document, Output::IkMsg, message);
    }
    outputs::show_kinematics(document, &page.lab);
    outputs::refresh_now(document, page);
    result
}

/// Sets `switch`: on refusal the box goes back to what the lab has, with the reason beside it.
pub fn set_switch(
    document: &Document,
    page: &mut Page,
    switch: Switch,
    on: bool,
) -> Result<(), LabError> {
    let result = page.lab.set_switch(switch, on);
    page.sheet_changed();
    if let Ok(input) = dom::input(document, switch) {
        input.set_checked(page.lab.switch(switch));
    }
    let reason = result.as_ref().err().map(|e| e.to_string());
    mark(document, switch, reason.as_deref());
    outputs::refresh_now(document, page);
    result
}

/// Binds every cell, button and switch of the lab to `page`, after writing the lab's values
/// into the inputs. Fails, naming it, if the page lacks a control.
pub fn bind(
    document: &Document,
    page: &Rc<RefCell<Page>>,
    listeners: &mut Listeners,
) -> Result<(), String> {
    show_cells(document, &page.borrow().lab)?;
    for cell in Cell::ALL {
        let input = dom::input(document, cell)?;
        let (page, doc, el) = (page.clone(), document.clone(), input.clone());
        listeners.add(input.as_ref(), "change", move |_| {
            // A refusal shows on the cell itself (red, with the reason).
            edit_cell(&doc, &mut page.borrow_mut(), cell, &el.value()).ok();
        })?;
    }
    for button in Button::ALL {
        let (page, doc) = (page.clone(), document.clone());
        listeners.on(document, button, "click", move |_| {
            // IK's refusal shows in #ik-msg; no other button is refused.
            press(&doc, &mut page.borrow_mut(), button).ok();
        })?;
    }
    for switch in Switch::ALL {
        let input = dom::input(document, switch)?;
        let (page, doc, el) = (page.clone(), document.clone(), input.clone());
        listeners.add(input.as_ref(), "change", move |_| {
            // A refusal shows beside the switch, which goes back to the lab's state.
            set_switch(&doc, &mut page.borrow_mut(), switch, el.checked()).ok();
        })?;
    }
    outputs::show_kinematics(document, &page.borrow().lab);
    Ok(())
}
