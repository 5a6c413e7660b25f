//! The page's links in a real browser: `idlab.link()` of a worked-on page opened in a freshly
//! mounted page gives the same `idlab.state()` setup and the same sheet; `#share-link` fills
//! its field with that link; a corrupted, truncated or newer link is refused with a message in
//! `#link-status` and the page stays as it was; a link's out-of-range wn is refused with the
//! cell's message, red on the cell. (`cargo xtask link` does the same across two browser
//! profiles on the served page, through the address bar.)

use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

use crate::link::share::{OPENED, PARTLY, REFUSED};
use crate::shell::ids::{Control, Output};
use crate::shell::test_page::*;
use idlab_core::lab::{Button, Cell, Joint, Switch};

wasm_bindgen_test_configure!(run_in_browser);

/// `JSON.stringify(x)`.
fn json(x: &JsValue) -> String {
    js_sys::JSON::stringify(x)
        .ok()
        .and_then(|s| s.as_string())
        .unwrap_or_default()
}

/// `idlab.state()[field]` as JSON text.
fn state_json(field: &str) -> String {
    let state = api("state", &[]).expect("state()");
    json(&js_sys::Reflect::get(&state, &field.into()).expect("a field"))
}

fn link_status() -> (String, String) {
    let el = element(Output::LinkStatus);
    (
        el.get_attribute("data-state").unwrap_or_default(),
        el.text_content().unwrap_or_default(),
    )
}

const SCRIPT: &str = "fn control(s) {\n    s.phi\n}\n";

#[wasm_bindgen_test]
fn a_link_reopens_the_same_lab_in_a_fresh_page() {
    let m = mounted();
    type_into(Cell::Wn(Joint::J1), "7.5");
    type_into(Cell::ControlPeriod, "20");
    toggle(Switch::Vertical, true);
    toggle(Switch::GravityOnly, true);
    type_into(Cell::RotUp, "90");
    click(Button::RotUpSet);
    api("setScript", &[SCRIPT.into()]).expect("setScript");
    click(Control::ScriptApply);
    click(Button::IdToggle);
    type_into(Cell::Wn(Joint::J2), "9");
    m.page.borrow_mut().camera.orbit(30.0, 12.0);
    let setup = state_json("setup");
    let cells = state_json("cells");
    let link = api("link", &[]).expect("link()").as_string().expect("text");
    assert!(link.contains("#lab=v1."), "{link}");
    drop(m);

    // A fresh page (a new lab, the default script) opens the link.
    let m = mounted();
    api("setScript", &["// another script".into()]).expect("setScript");
    assert_ne!(state_json("setup"), setup);
    let report = api("openLink", &[link.clone().into()]).expect("openLink");
    assert_eq!(json(&report), r#"{"refused":[],"ignored":[]}"#);
    // The hinge reopens at rest at its reference (the original was still turning there).
    let expected: serde_json::Value = serde_json::from_str(&setup).expect("json");
    let got: serde_json::Value = serde_json::from_str(&state_json("setup")).expect("json");
    assert_eq!(got, expected);
    assert_eq!(state_json("cells"), cells);
    assert_eq!(state_json("id_on"), "true");
    assert_eq!(input(Cell::Wn(Joint::J1)).value(), "7.5");
    assert_eq!(input(Cell::Wn(Joint::J2)).value(), "9");
    assert!(input(Switch::GravityOnly).checked());
    assert_eq!(
        api("script", &[]).expect("script()").as_string().as_deref(),
        Some(SCRIPT)
    );
    let script = api("state", &[]).expect("state");
    let status = js_sys::Reflect::get(&script, &"script".into()).expect("script");
    assert_eq!(
        json(&js_sys::Reflect::get(&status, &"status".into()).expect("status")),
        "\"running\""
    );
    assert_eq!(link_status().0, OPENED);
    assert!(m.page.borrow().camera_request.is_some());
}

#[wasm_bindgen_test]
fn share_link_shows_the_link_of_the_page() {
    let _m = mounted();
    type_into(Cell::Wn(Joint::J3), "12");
    click(Control::ShareLink);
    let field = input(Output::ShareLinkUrl);
    let link = api("link", &[]).expect("link()").as_string().expect("text");
    assert_eq!(field.value(), link);
    assert!(!field.hidden());
}

#[wasm_bindgen_test]
fn corrupted_truncated_and_newer_links_are_refused_with_a_message() {
    let _m = mounted();
    type_into(Cell::Wn(Joint::J1), "8");
    let link = api("link", &[]).expect("link()").as_string().expect("text");
    let cut = &link[..link.len() - 7];
    let at = link.len() - 20;
    let mut changed = link.clone().into_bytes();
    changed[at] = if changed[at] == b'A' { b'B' } else { b'A' };
    let changed = String::from_utf8(changed).expect("ascii");
    type_into(Cell::Wn(Joint::J1), "6");
    let cases = [
        (cut.to_string(), "cut short"),
        (changed, "damaged"),
        (
            "#lab=v7.abc".to_string(),
            "newer idlab (format v7); this page reads v1",
        ),
    ];
    for (bad, words) in cases {
        let e = api("openLink", &[bad.clone().into()]).expect_err("refused");
        assert!(e.contains(words), "{bad}: {e}");
        let (state, text) = link_status();
        assert_eq!(state, REFUSED);
        assert!(
            text.contains(words) && text.contains("default lab"),
            "{text}"
        );
        assert!(!element(Output::LinkStatus).has_attribute("hidden"));
        // The page is as it was.
        assert_eq!(input(Cell::Wn(Joint::J1)).value(), "6");
        assert!(state_json("cells").contains("\"wn\":[6,5,5]"));
    }
}

#[wasm_bindgen_test]
fn a_links_out_of_range_wn_is_refused_with_the_cells_message() {
    let m = mounted();
    // A link holding wn-1 = 500, made natively as the CLI or a hand would.
    let mut state = crate::link::restore::capture(&m.page.borrow(), None);
    state.cells.insert("wn-1".into(), 500.0);
    let value = crate::link::codec::encode(&state).expect("encoded");
    let report = api("openLink", &[format!("#{value}").into()]).expect("opened");
    let text = json(&report);
    assert!(
        text.contains(r#""cell":"wn-1""#) && text.contains("got 500"),
        "{text}"
    );
    assert_eq!(link_status().0, PARTLY);
    assert!(has_class(Cell::Wn(Joint::J1), "bad"));
    assert!(text_of("wn-1-msg").contains(&format!(
        "wn must be in (0, {}] rad/s, got 500",
        idlab_core::lab::WN_MAX
    )));
    assert_eq!(input(Cell::Wn(Joint::J1)).value(), "5");
    assert_eq!(m.page.borrow().lab.cells().wn[0], 5.0);
}
