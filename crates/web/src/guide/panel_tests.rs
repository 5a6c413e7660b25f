//! The "Lab guide" panel in a real browser, driven through `window.idlab` and the sheet's ids as
//! a student (or an instructor's script) does: the shipped solution through the four steps
//! turns every check green in `idlab.state().guide` and in `#guide-checks`; the starting point
//! leaves step 2 red with its value shown; a bad guide is refused with its path and the guide
//! shown stays; progress comes back after a reload (a new mount reading `localStorage`).

use idlab_core::lab::Switch;
use idlab_core::sim::{ForceKind, PointForce};
use nalgebra::Vector3;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

use crate::guide::panel::{progress_key, CHECK_ATTR, STEP_ATTR};
use crate::script::examples;
use crate::shell::ids::{Control, Output, Region};
use crate::shell::test_page::*;
use idlab_script::guide::Guide;

wasm_bindgen_test_configure!(run_in_browser);

fn shipped(id: &str) -> &'static str {
    examples::find(id, false).expect("shipped").text
}

fn call(name: &str, args: &[JsValue]) -> JsValue {
    api(name, args).unwrap_or_else(|e| panic!("idlab.{name}: {e}"))
}

fn cell(id: &str, value: &str) {
    call("setCell", &[id.into(), value.into()]);
}

fn press(id: &str) {
    call("press", &[id.into()]);
}

fn step(seconds: f64) {
    call("step", &[seconds.into()]);
}

/// A fresh page with no saved guide progress (earlier tests share this browser's storage).
fn fresh() -> crate::shell::app::Mounted {
    if let Some(s) = web_sys::window().and_then(|w| w.local_storage().ok().flatten()) {
        s.remove_item(&progress_key(&Guide::lab())).ok();
        s.remove_item(crate::guide::panel::FILE_KEY).ok();
    }
    mounted()
}

fn apply(text: &str) {
    call("setScript", &[text.into()]);
    click(Control::ScriptApply);
}

fn orient(deg: &str, vertical: bool) {
    cell("rotup", deg);
    press("rotup-set");
    toggle(Switch::Vertical, vertical);
    step(6.0);
}

/// `idlab.state().guide` as (id, passed, value, threshold) per check, in order.
fn checks() -> Vec<(String, bool, Option<f64>, Option<f64>)> {
    let guide = js_sys::Reflect::get(&call("state", &[]), &"guide".into()).expect("guide");
    let steps: js_sys::Array = guide.into();
    let get = |v: &JsValue, k: &str| js_sys::Reflect::get(v, &k.into()).expect(k);
    let mut out = Vec::new();
    for s in steps.iter() {
        let checks: js_sys::Array = get(&s, "checks").into();
        for c in checks.iter() {
            out.push((
                get(&c, "id").as_string().expect("an id"),
                get(&c, "passed").as_bool().expect("passed"),
                get(&c, "value").as_f64(),
                get(&c, "threshold").as_f64(),
            ));
        }
    }
    out
}

/// The row of check `id` in `#guide-checks`: its class and its value cell's text.
fn row(id: &str) -> (String, String) {
    let tr = element(Region::GuideChecks)
        .query_selector(&format!("tr[{CHECK_ATTR}=\"{id}\"]"))
        .expect("a selector")
        .unwrap_or_else(|| panic!("no row for {id}"));
    let value = tr
        .query_selector(".guide-value")
        .expect("a selector")
        .and_then(|td| td.text_content())
        .unwrap_or_default();
    (tr.class_name(), value)
}

/// Step 2 with the script `text`, as the guide says: friction off (the model knows none), a
/// 1 ms control period.
fn step_2(text: &str) {
    toggle(Switch::Friction, false);
    cell("control-period", "1");
    apply(text);
    call("setGuideStep", &[2.into()]);
    orient("0", false);
    press("id-toggle");
    step(10.5);
}

fn assert_green(prefix: &str) {
    let all = checks();
    let some: Vec<_> = all.iter().filter(|c| c.0.starts_with(prefix)).collect();
    assert!(!some.is_empty(), "{prefix}");
    for (id, passed, value, threshold) in some {
        assert!(*passed, "{id}: {value:?} against {threshold:?}");
        assert!(value.is_some() && threshold.is_some(), "{id}");
        let (class, shown) = row(id);
        assert_eq!(class, "passed", "{id}");
        assert_ne!(shown, "-", "{id}: the value is shown");
    }
}

#[wasm_bindgen_test]
fn the_solution_through_the_four_steps_turns_every_check_green() {
    let m = fresh();
    assert_eq!(call("guideStep", &[]).as_f64(), Some(1.0));
    step_2(shipped("computed_torque"));
    assert_green("2");
    press("id-toggle");
    call("setGuideStep", &[3.into()]);
    // At 2 ms, as the guide says (at 1 ms the vertical run runs away on the page's plant).
    cell("control-period", "2");
    orient("90", true);
    press("id-toggle");
    step(10.5);
    press("id-toggle");
    for (id, v) in [("ik-x", "0.6"), ("ik-y", "0.4"), ("ik-z", "0")] {
        cell(id, v);
    }
    press("ik-go");
    step(5.5);
    assert_green("3");
    // Step 4 on SimTwo's plant again, as the guide says (its friction holds the pen axis).
    toggle(Switch::Friction, true);
    apply(shipped("gravity"));
    call("setGuideStep", &[4.into()]);
    for (deg, vertical) in [("0", false), ("90", true)] {
        orient(deg, vertical);
        press("id-toggle");
        step(1.2);
        // A push across link 2 at its end, as the mouse's drag does with its spring.
        {
            let mut page = m.page.borrow_mut();
            let q = page.lab.session().q().to_vec();
            let a = q[0] + q[1];
            page.lab.session_mut().set_force(Some(PointForce {
                link: 1,
                point: Vector3::zeros(),
                kind: ForceKind::Constant(Vector3::new(-a.sin(), a.cos(), 0.0) * 1.5),
            }));
        }
        step(0.5);
        m.page.borrow_mut().lab.session_mut().set_force(None);
        step(3.0);
        press("id-toggle");
    }
    assert_green("4");
    let all = checks();
    assert_eq!(all.len(), 13);
    let red: Vec<&str> = all.iter().filter(|c| !c.1).map(|c| c.0.as_str()).collect();
    assert!(red.is_empty(), "every check green: {all:?}");
    // Every step's button says all its checks passed.
    let buttons = element(Region::GuideSteps)
        .query_selector_all(&format!("button[{STEP_ATTR}]"))
        .expect("a selector");
    assert_eq!(buttons.length(), 4);
    for i in 1..4 {
        let b: web_sys::Element = buttons
            .item(i)
            .expect("a button")
            .dyn_into()
            .expect("an element");
        let text = b.text_content().unwrap_or_default();
        assert!(
            text.contains('/') && b.class_name().contains("done"),
            "{text}"
        );
    }
    // A reload (a new mount over the same storage) keeps the progress.
    let _again = mounted();
    assert_eq!(call("guideStep", &[]).as_f64(), Some(4.0));
    assert_eq!(
        checks().iter().filter(|c| c.1).count(),
        13,
        "every check still passed after the reload: {:?}",
        checks()
    );
}

#[wasm_bindgen_test]
fn the_starting_point_leaves_step_2_red_with_its_value_shown() {
    let _m = fresh();
    step_2(shipped("starting_point"));
    let all = checks();
    let (_, passed, value, threshold) = all.iter().find(|c| c.0 == "2c-set-point").expect("2c");
    assert!(!passed);
    assert!(value.expect("measured") > 1.0, "{value:?}");
    assert_eq!(*threshold, Some(0.1));
    let (class, shown) = row("2c-set-point");
    assert_eq!(class, "failed");
    // deg for the revolute joints, mm for the pen axis: the check grades every joint.
    assert!(shown.ends_with(" deg (mm)") && shown != "-", "{shown}");
}

#[wasm_bindgen_test]
fn a_bad_guide_is_refused_with_its_path_and_the_guide_shown_stays() {
    let _m = fresh();
    let title = text(Output::GuideTitle);
    let bad = r#"{"title": "mine", "steps": [{"title": "a", "do": "b", "watch": "",
        "checks": [{"check": "2c-set-point", "threshold": "tight"}]}]}"#;
    let e = api("loadGuide", &[bad.into()]).expect_err("refused");
    assert!(e.contains("steps[0].checks[0].threshold"), "{e}");
    assert!(text(Output::GuideStatus).contains("steps[0].checks[0].threshold"));
    assert!(has_class(Output::GuideStatus, "error"));
    assert_eq!(text(Output::GuideTitle), title, "the last good guide stays");
    let good = bad.replace("\"tight\"", "0.01");
    call("loadGuide", &[good.as_str().into()]);
    assert_eq!(text(Output::GuideTitle), "mine");
    assert_eq!(checks().len(), 1);
    assert!(api("setGuideStep", &[2.into()]).is_err(), "one step only");
    let (class, shown) = row("2c-set-point");
    assert_eq!((class.as_str(), shown.as_str()), ("pending", "-"));
}
