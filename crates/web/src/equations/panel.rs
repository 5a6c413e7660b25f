//! The "Equations" panel (`#equations`, the guide's step 1): the SCARA's M, C, phi and B in
//! closed form as the seed writes them ([`crate::equations::tex`]), and under each term a table
//! of its entries at the current state, each entry twice: the closed form's value
//! ([`crate::equations::closed_form`], in Rust, from the model's parameters) and the core's (its own
//! algorithms, the numbers `#mat-M`, `#mat-C`, `#vec-phi` and `#mat-B` show while ID runs),
//! to the same digits as the live panel. The phi shown follows the Vertical cell.
//!
//! The panel is built at mount with each formula's TeX source as plain text; the bundle
//! `web/js/math.js` ([`crate::equations::typeset`]: the MathML KaTeX wrote for each formula at
//! build time) is imported after the first frame and draws every formula once. The numbers are plain spans, rewritten every [`REFRESH_MS`]
//! (not every frame, and never re-typeset). Without the bundle (the wasm-bindgen test runner serves none) the
//! TeX stays as text and the numbers still run; `<body data-equations>` says which:
//! "text", "katex", or "text: why".

use std::cell::RefCell;
use std::rc::{Rc, Weak};

use idlab_core::{all_terms, Orientation, Workspace};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element};

use crate::browser::dom;
use crate::equations::closed_form::{ClosedTerms, ScaraConstants};
use crate::equations::tex::{Term, BLOCKS, LEGEND, MOTION_TEX};
use crate::equations::typeset;
use crate::format::fixed;
use crate::shell::ids::Region;
use crate::shell::outputs::{MATRIX_DECIMALS, VECTOR_DECIMALS};
use crate::shell::page::Page;

/// How often the numbers are rewritten, ms.
pub const REFRESH_MS: i32 = 250;
/// `<body data-equations>`: how the formulas are drawn.
pub const STATE_ATTR: &str = "data-equations";
/// Class of a closed form's value span; `data-term` names the entry ("M-1-2", "phi-3").
pub const CLOSED_CLASS: &str = "eq-closed";
/// Class of the core's value span, beside it.
pub const CORE_CLASS: &str = "eq-core";
/// Class of a formula's element (its TeX in `data-tex`).
pub const TEX_CLASS: &str = "eq-tex";
/// Class on an entry whose two values differ at the digits shown.
const DIFFERS_CLASS: &str = "eq-differs";

/// Decimals of a term's entries, as the live panel shows them.
pub fn decimals(term: Term) -> usize {
    match term {
        Term::Phi => VECTOR_DECIMALS,
        _ => MATRIX_DECIMALS,
    }
}

/// One entry's two value spans.
struct Entry {
    term: Term,
    row: usize,
    col: usize,
    closed: Element,
    core: Element,
    cell: Element,
}

struct Inner {
    page: Weak<RefCell<Page>>,
    entries: Vec<Entry>,
    /// The two phi blocks: (vertical, element).
    phi_blocks: Vec<(bool, Element)>,
    /// Every formula's element (its TeX in `data-tex`), for the typesetting.
    formulas: Vec<Element>,
    status: Element,
    ws: Option<(String, Workspace)>,
}

/// The panel: its spans and the refresh timer. Dropping it stops the timer.
pub struct Equations {
    inner: Rc<RefCell<Inner>>,
    timer: Option<(i32, Closure<dyn FnMut()>)>,
}

fn make(
    document: &Document,
    tag: &str,
    class: &str,
    text: Option<&str>,
) -> Result<Element, String> {
    let el = document
        .create_element(tag)
        .map_err(|e| format!("cannot create <{tag}>: {e:?}"))?;
    if !class.is_empty() {
        el.set_class_name(class);
    }
    if text.is_some() {
        el.set_text_content(text);
    }
    Ok(el)
}

fn append(parent: &Element, child: &Element) -> Result<(), String> {
    parent
        .append_child(child)
        .map(|_| ())
        .map_err(|e| format!("cannot build the equations panel: {e:?}"))
}

fn formula(document: &Document, tex: &str, all: &mut Vec<Element>) -> Result<Element, String> {
    let el = make(document, "div", TEX_CLASS, Some(tex))?;
    dom::set_attribute(&el, "data-tex", Some(tex));
    all.push(el.clone());
    Ok(el)
}

/// The value table of `term`: one cell per entry, the closed form's value and the core's.
fn value_table(
    document: &Document,
    term: Term,
    entries: &mut Vec<Entry>,
) -> Result<Element, String> {
    let table = make(document, "table", "eq-vals", None)?;
    let (rows, cols) = term.shape();
    for row in 0..rows {
        let tr = make(document, "tr", "", None)?;
        for col in 0..cols {
            let cell = make(document, "td", "", None)?;
            let key = term.entry_key(row, col);
            let closed = make(document, "span", CLOSED_CLASS, None)?;
            let core = make(document, "span", CORE_CLASS, None)?;
            for span in [&closed, &core] {
                dom::set_attribute(span, "data-term", Some(&key));
                append(&cell, span)?;
            }
            append(&tr, &cell)?;
            entries.push(Entry {
                term,
                row,
                col,
                closed,
                core,
                cell,
            });
        }
        append(&table, &tr)?;
    }
    Ok(table)
}

/// Builds the panel's content in `#equations`.
fn build(document: &Document, page: Weak<RefCell<Page>>) -> Result<Inner, String> {
    let host = dom::element(document, Region::Equations)?;
    let intro = make(
        document,
        "p",
        "hint",
        Some(
            "The SCARA's model in closed form, as the seed derives it. Under each term: \
              every entry at the current state, the closed form's value (left) beside the \
              core's (right; the live panel's M, C, \u{3c6}, B while ID runs). They agree to \
              the digits shown.",
        ),
    )?;
    append(&host, &intro)?;
    let mut formulas = Vec::new();
    append(&host, &formula(document, MOTION_TEX, &mut formulas)?)?;
    let mut entries = Vec::new();
    let mut phi_blocks = Vec::new();
    for term in Term::ALL {
        let section = make(document, "section", "eq-term", None)?;
        dom::set_attribute(&section, "data-term", Some(term.key()));
        for block in BLOCKS.iter().filter(|b| b.term == term) {
            let figure = make(document, "figure", "eq-block", None)?;
            append(
                &figure,
                &make(document, "figcaption", "", Some(block.caption))?,
            )?;
            for tex in block.tex {
                append(&figure, &formula(document, tex, &mut formulas)?)?;
            }
            if let Some(vertical) = block.vertical {
                dom::set_attribute(&figure, "data-vertical", Some(&vertical.to_string()));
                phi_blocks.push((vertical, figure.clone()));
            }
            append(&section, &figure)?;
        }
        append(&section, &value_table(document, term, &mut entries)?)?;
        append(&host, &section)?;
    }
    append(&host, &make(document, "p", "hint", Some(LEGEND))?)?;
    let status = make(document, "div", "status", None)?;
    dom::set_attribute(&status, "role", Some("status"));
    append(&host, &status)?;
    Ok(Inner {
        page,
        entries,
        phi_blocks,
        formulas,
        status,
        ws: None,
    })
}

fn value(terms: &ClosedTerms, term: Term, row: usize, col: usize) -> f64 {
    match term {
        Term::M => terms.m[row][col],
        Term::C => terms.c[row][col],
        Term::Phi => terms.phi[row],
        Term::B => terms.b[row][col],
    }
}

impl Inner {
    /// Rewrites every entry's two values at the lab's current state.
    fn refresh(&mut self, page: &Page) {
        let lab = &page.lab;
        let vertical = lab.orientation() == Orientation::Vertical;
        for (v, el) in &self.phi_blocks {
            dom::set_attribute(el, "hidden", if *v == vertical { None } else { Some("") });
        }
        let session = lab.session();
        let model = session.model();
        let (q, qd) = (session.q(), session.qd());
        let (Some(q3), Some(qd3)) = (to3(q), to3(qd)) else {
            return;
        };
        let closed = ScaraConstants::from_robot(model).map(|k| k.terms(vertical, &q3, &qd3));
        // The core's terms, in a workspace of the panel's own (made again if the model changes).
        let fits = self
            .ws
            .as_ref()
            .is_some_and(|(name, _)| name == model.name());
        if !fits {
            self.ws = Some((model.name().to_string(), Workspace::new(model)));
        }
        let Some((_, ws)) = self.ws.as_mut() else {
            return;
        };
        all_terms(model, ws, q, qd);
        let core = ClosedTerms {
            m: rows(&ws.m),
            c: rows(&ws.c),
            phi: [ws.phi[0], ws.phi[1], ws.phi[2]],
            b: rows(&ws.b),
        };
        for e in &self.entries {
            let d = decimals(e.term);
            let core_text = fixed(value(&core, e.term, e.row, e.col), d);
            let closed_text = closed.as_ref().map_or_else(
                |_| "--".to_string(),
                |t| fixed(value(t, e.term, e.row, e.col), d),
            );
            e.closed.set_text_content(Some(&closed_text));
            e.core.set_text_content(Some(&core_text));
            dom::set_class(
                &e.cell,
                DIFFERS_CLASS,
                closed.is_ok() && closed_text != core_text,
            );
        }
        let note = match &closed {
            Ok(_) if lab.id_on() => String::new(),
            Ok(_) => "ID is off: the live panel keeps what ID wrote last; these are the terms now."
                .to_string(),
            Err(why) => format!("No closed form shown: {why}."),
        };
        self.status.set_text_content(Some(&note));
        dom::set_attribute(
            &self.status,
            "hidden",
            if note.is_empty() { Some("") } else { None },
        );
    }
}

fn to3(v: &[f64]) -> Option<[f64; 3]> {
    Some([*v.first()?, *v.get(1)?, *v.get(2)?])
}

fn rows(m: &nalgebra::DMatrix<f64>) -> [[f64; 3]; 3] {
    let at = |r: usize, c: usize| {
        if r < m.nrows() && c < m.ncols() {
            m[(r, c)]
        } else {
            0.0
        }
    };
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| at(r, c)))
}

/// Says how the formulas are drawn on `<body data-equations>`.
fn set_state(document: &Document, what: &str) {
    if let Some(body) = document.body() {
        dom::set_attribute(&body, STATE_ATTR, Some(what));
    }
}

impl Equations {
    /// Builds the panel in `#equations`, shows the current state, starts its refresh timer and,
    /// after the first frame, the typesetting. A page without `#equations` gets the reason.
    pub fn start(document: &Document, page: &Rc<RefCell<Page>>) -> Result<Equations, String> {
        let inner = Rc::new(RefCell::new(build(document, Rc::downgrade(page))?));
        set_state(document, "text");
        let equations = Equations {
            timer: start_timer(Rc::downgrade(&inner)),
            inner,
        };
        equations.refresh();
        let (doc, formulas) = (document.clone(), equations.inner.borrow().formulas.clone());
        wasm_bindgen_futures::spawn_local(async move {
            match typeset::after_first_frame(&doc, &formulas).await {
                Ok(()) => set_state(&doc, "katex"),
                Err(why) => set_state(&doc, &format!("text: {why}")),
            }
        });
        Ok(equations)
    }

    /// Rewrites the numbers now (the timer does it every [`REFRESH_MS`]).
    pub fn refresh(&self) {
        refresh_inner(&self.inner);
    }
}

fn refresh_inner(inner: &Rc<RefCell<Inner>>) {
    let Ok(mut inner) = inner.try_borrow_mut() else {
        return;
    };
    let Some(page) = inner.page.upgrade() else {
        return;
    };
    // Busy (the frame loop holds the page): the next tick shows it.
    let Ok(page) = page.try_borrow() else {
        return;
    };
    inner.refresh(&page);
}

fn start_timer(inner: Weak<RefCell<Inner>>) -> Option<(i32, Closure<dyn FnMut()>)> {
    let closure = Closure::<dyn FnMut()>::new(move || {
        if let Some(inner) = inner.upgrade() {
            refresh_inner(&inner);
        }
    });
    let window = dom::window()?;
    match window.set_interval_with_callback_and_timeout_and_arguments_0(
        closure.as_ref().unchecked_ref(),
        REFRESH_MS,
    ) {
        Ok(id) => Some((id, closure)),
        Err(e) => {
            dom::warn("cannot start the equations' timer", &e);
            None
        }
    }
}

impl Drop for Equations {
    fn drop(&mut self) {
        if let (Some((id, _)), Some(window)) = (self.timer.take(), dom::window()) {
            window.clear_interval_with_handle(id);
        }
    }
}
