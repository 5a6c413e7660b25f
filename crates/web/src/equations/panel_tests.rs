//! The "Equations" panel in a real browser: with ID driving the arm (moving, mid-transient),
//! every entry's closed-form value equals what the live panel shows in `#mat-M`, `#mat-C`,
//! `#vec-phi` and `#mat-B`, to the digits shown, with the horizontal phi and then with the
//! vertical one (the Vertical cell switches which phi block is shown); the core's value beside
//! it equals the live panel's too. (The formulas' MathML, typeset by KaTeX at build time,
//! is checked on the served page by `cargo xtask equations`; this runner serves no bundle.)

#![allow(clippy::unwrap_used)]

use idlab_core::lab::{Button, Switch};
use wasm_bindgen_test::*;
use web_sys::Element;

use crate::equations::panel::{CLOSED_CLASS, CORE_CLASS};
use crate::equations::tex::Term;
use crate::shell::app::Mounted;
use crate::shell::ids::{Output, Region};
use crate::shell::outputs;
use crate::shell::test_page::*;

wasm_bindgen_test_configure!(run_in_browser);

/// The live panel's table of `term`.
fn live_table(term: Term) -> Output {
    match term {
        Term::M => Output::MatM,
        Term::C => Output::MatC,
        Term::Phi => Output::Phi,
        Term::B => Output::MatB,
    }
}

/// The text of the `class` span of entry `key` in the panel.
fn span(class: &str, key: &str) -> String {
    let selector = format!("#equations .{class}[data-term=\"{key}\"]");
    document()
        .query_selector(&selector)
        .expect("a selector")
        .unwrap_or_else(|| panic!("no {selector}"))
        .text_content()
        .unwrap_or_default()
}

/// Refreshes the live panel and the equations at the same state.
fn refresh_both(m: &Mounted) {
    outputs::refresh_now(&document(), &mut m.page.borrow_mut());
    m.equations.refresh();
}

/// Every entry of every term: closed form == core == the live panel, as text.
fn assert_agree(orientation: &str) {
    for term in Term::ALL {
        let live = table_cells(live_table(term));
        let (rows, cols) = term.shape();
        assert_eq!(live.len(), rows * cols, "{term:?}: {live:?}");
        for r in 0..rows {
            for c in 0..cols {
                let key = term.entry_key(r, c);
                let shown = &live[r * cols + c];
                let closed = span(CLOSED_CLASS, &key);
                let core = span(CORE_CLASS, &key);
                assert_eq!(
                    &closed, shown,
                    "{orientation}: closed form {key} vs the live panel"
                );
                assert_eq!(&core, shown, "{orientation}: core {key} vs the live panel");
            }
        }
    }
}

fn phi_block(vertical: bool) -> Element {
    document()
        .query_selector(&format!("#equations figure[data-vertical=\"{vertical}\"]"))
        .expect("a selector")
        .expect("a phi block")
}

/// The largest |value| among the entries of `term` the live panel shows.
fn largest(term: Term) -> f64 {
    table_cells(live_table(term))
        .iter()
        .map(|t| t.parse::<f64>().unwrap_or(f64::NAN).abs())
        .fold(0.0, f64::max)
}

#[wasm_bindgen_test]
fn closed_forms_equal_the_live_panel_while_the_arm_moves_in_both_orientations() {
    let m = mounted();
    assert!(element(Region::Equations)
        .query_selector(".eq-tex")
        .unwrap()
        .is_some());
    click(Button::IdToggle);
    // 1 s in: q2 near its -90 deg (so h ~ sin q2 is not small) and both joints still moving.
    run(&m.page, 1.0);
    refresh_both(&m);
    {
        let page = m.page.borrow();
        let qd = page.lab.session().qd();
        assert!(page.lab.id_on(), "ID is on");
        assert!(
            qd[0].abs() > 0.05 && qd[1].abs() > 0.05,
            "the arm moves: qd = {qd:?}"
        );
    }
    assert!(
        largest(Term::C) > 1e-3,
        "C is not trivial: {:?}",
        table_cells(Output::MatC)
    );
    assert!(phi_block(true).has_attribute("hidden"));
    assert!(!phi_block(false).has_attribute("hidden"));
    assert_agree("horizontal");

    toggle(Switch::Vertical, true);
    run(&m.page, 0.2);
    refresh_both(&m);
    assert!(
        !phi_block(true).has_attribute("hidden"),
        "Vertical on shows the vertical phi"
    );
    assert!(phi_block(false).has_attribute("hidden"));
    let phi = table_cells(Output::Phi);
    assert!(
        phi[0].parse::<f64>().unwrap().abs() > 0.1,
        "the vertical phi: {phi:?}"
    );
    assert!(
        m.page.borrow().lab.session().qd()[0].abs() > 1e-3,
        "still moving"
    );
    assert_agree("vertical");
}

#[wasm_bindgen_test]
fn with_id_off_the_panel_still_shows_the_terms_now_and_says_the_live_panel_waits() {
    let m = mounted();
    run(&m.page, 0.1);
    refresh_both(&m);
    let status = element(Region::Equations)
        .query_selector(".status")
        .unwrap()
        .expect("a status line");
    assert!(
        status
            .text_content()
            .unwrap_or_default()
            .contains("ID is off"),
        "{:?}",
        status.text_content()
    );
    // At rest at q = 0: M's first entry is d11(0) + r1^2 Jm1, the same in both columns.
    let closed = span(CLOSED_CLASS, "M-1-1");
    assert_eq!(closed, span(CORE_CLASS, "M-1-1"));
    assert!(closed.parse::<f64>().unwrap() > 0.05, "{closed}");
}

#[wasm_bindgen_test]
async fn the_timer_rewrites_the_numbers_until_the_mount_is_dropped() {
    let m = mounted();
    let cell = || {
        document()
            .query_selector(&format!("#equations .{CLOSED_CLASS}[data-term=\"M-1-1\"]"))
            .unwrap()
            .expect("the M-1-1 span")
    };
    cell().set_text_content(Some("stale"));
    sleep_ms(3 * crate::equations::panel::REFRESH_MS).await;
    assert_ne!(
        span(CLOSED_CLASS, "M-1-1"),
        "stale",
        "the timer rewrites the numbers"
    );
    drop(m);
    cell().set_text_content(Some("stale"));
    sleep_ms(3 * crate::equations::panel::REFRESH_MS).await;
    assert_eq!(
        span(CLOSED_CLASS, "M-1-1"),
        "stale",
        "a dropped panel's timer still runs"
    );
}
