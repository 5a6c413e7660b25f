//! What the page shows of the lab: the live values, M, C, B and phi, ID's state, the time
//! (once per control period, [`refresh`]), DK's and IK's answers, and the status line.

use idlab_core::lab::{Lab, Readouts};
use web_sys::Document;

use crate::browser::dom;
use crate::format::fixed;
use crate::shell::announce;
use crate::shell::ids::{Control, Output, PageId, AXES, JOINTS};
use crate::shell::page::Page;

/// Decimals of q (deg, deg, m), IK's q and their likes.
pub const JOINT_DECIMALS: [usize; 3] = [2, 2, 4];
/// Decimals of the joint errors (deg, deg, m).
pub const ERROR_DECIMALS: [usize; 3] = [3, 3, 5];
/// Decimals of r, aq, u and phi.
pub const VECTOR_DECIMALS: usize = 3;
/// Decimals of M, C and B.
pub const MATRIX_DECIMALS: usize = 4;
/// Decimals of a position, m.
pub const POSITION_DECIMALS: usize = 4;
/// Decimals of R03.
pub const ROTATION_DECIMALS: usize = 3;
/// Decimals of the simulated time, s.
pub const TIME_DECIMALS: usize = 2;

/// Fills a `<table>` with a grid of numbers, one slice per row, through the DOM (no
/// `innerHTML`, so the page stays within a strict Content-Security-Policy and Trusted Types).
fn fill_table(document: &Document, id: impl PageId, rows: &[&[f64]], decimals: usize) {
    let Some(table) = document.get_element_by_id(id.id()) else {
        return;
    };
    table.set_text_content(None);
    for row in rows {
        let Ok(tr) = document.create_element("tr") else {
            return;
        };
        for v in row.iter() {
            let Ok(td) = document.create_element("td") else {
                return;
            };
            td.set_text_content(Some(&fixed(*v, decimals)));
            if tr.append_child(&td).is_err() {
                return;
            }
        }
        if table.append_child(&tr).is_err() {
            return;
        }
    }
}

/// Writes the live values into the sheet.
pub fn show_readouts(document: &Document, r: &Readouts) {
    for (k, j) in JOINTS.into_iter().enumerate() {
        let rows = [
            (Output::Q(j), r.q[k], JOINT_DECIMALS[k]),
            (Output::Error(j), r.error[k], ERROR_DECIMALS[k]),
            (Output::R(j), r.r[k], VECTOR_DECIMALS),
            (Output::Aq(j), r.aq[k], VECTOR_DECIMALS),
            (Output::U(j), r.u[k], VECTOR_DECIMALS),
        ];
        for (id, v, decimals) in rows {
            dom::set_text(document, id, &fixed(v, decimals));
        }
    }
    for (k, a) in AXES.into_iter().enumerate() {
        dom::set_text(
            document,
            Output::Pen(a),
            &fixed(r.pen[k], POSITION_DECIMALS),
        );
    }
    for (id, m) in [
        (Output::MatM, &r.m),
        (Output::MatC, &r.c),
        (Output::MatB, &r.b),
    ] {
        fill_table(document, id, &[&m[0], &m[1], &m[2]], MATRIX_DECIMALS);
    }
    let phi = &r.phi;
    fill_table(
        document,
        Output::Phi,
        &[&phi[0..1], &phi[1..2], &phi[2..3]],
        VECTOR_DECIMALS,
    );
    dom::set_text(
        document,
        Output::IdState,
        if r.id_on { "ON" } else { "OFF" },
    );
    if let Ok(el) = dom::element(document, Output::IdState) {
        dom::set_class(&el, "on", r.id_on);
    }
    dom::set_text(document, Output::SimTime, &fixed(r.t_s, TIME_DECIMALS));
    let warning = if r.phi_mismatch {
        "The robot stands one way (RotUp) and the controller's phi is the other's (Vertical)."
    } else {
        ""
    };
    dom::set_text(document, Output::PhiWarning, warning);
}

/// Writes DK's pen pose and IK's joints (or blanks, after a refused IK).
pub fn show_kinematics(document: &Document, lab: &Lab) {
    if let Some(dk) = lab.dk() {
        for (k, a) in AXES.into_iter().enumerate() {
            dom::set_text(
                document,
                Output::DkPen(a),
                &fixed(dk.pen[k], POSITION_DECIMALS),
            );
        }
        let r = &dk.r03;
        fill_table(
            document,
            Output::DkR03,
            &[&r[0], &r[1], &r[2]],
            ROTATION_DECIMALS,
        );
    }
    let shown = lab
        .ik()
        .map(|q| [q[0].to_degrees(), q[1].to_degrees(), q[2]]);
    for (k, j) in JOINTS.into_iter().enumerate() {
        let text = shown.map_or(String::new(), |q| fixed(q[k], JOINT_DECIMALS[k]));
        dom::set_text(document, Output::IkQ(j), &text);
    }
}

/// Pause or Run on the clock's button; the status line says why the run stopped, or what
/// page action failed.
pub fn show_status(document: &Document, page: &Page) {
    let label = if page.running { "Pause" } else { "Run" };
    dom::set_text(document, Control::RunToggle, label);
    let Ok(el) = dom::element(document, Output::SimStatus) else {
        return;
    };
    let text = match (&page.stopped, &page.notice) {
        (Some(stopped), _) => Some(format!("Stopped: {stopped}. Press Reset to start again.")),
        (None, Some(notice)) => Some(notice.clone()),
        (None, None) => None,
    };
    el.set_text_content(text.as_deref());
    dom::set_attribute(&el, "hidden", if text.is_some() { None } else { Some("") });
}

/// Refreshes the sheet when a control period of simulated time has passed or something
/// changed ([`Page::take_refresh`]).
pub fn refresh(document: &Document, page: &mut Page) {
    if page.take_refresh() {
        let readouts = page.lab.readouts();
        show_readouts(document, &readouts);
        let summary = announce::arm_summary(&readouts, page.script.driving());
        dom::set_text(document, Output::ArmSummary, &summary);
        show_status(document, page);
    }
}

/// Refreshes the sheet now.
pub fn refresh_now(document: &Document, page: &mut Page) {
    page.invalidate();
    refresh(document, page);
}
