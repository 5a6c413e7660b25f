//! The lab in a real browser, driven through the page's element ids as a student (or an
//! instructor's script) would: the sheet's HTML is mounted, cells are typed into and buttons
//! clicked with DOM events, and the live values are read back from the page.

use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{Document, HtmlElement, HtmlInputElement};

use crate::app::{mount, Mounted};

wasm_bindgen_test_configure!(run_in_browser);

/// The page's markup (its `<main>`), so the ids under test are the ones students get.
const PAGE: &str = include_str!("../../../web/index.html");

fn document() -> Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a document")
}

/// Puts the page's `<main>` into the test document (in a container of its own, beside the
/// test harness's output) and binds a fresh lab to it, paused.
fn mounted() -> Mounted {
    let doc = document();
    let start = PAGE.find("<main").expect("the page has a <main>");
    let end = PAGE.find("</main>").expect("the page closes <main>") + "</main>".len();
    if let Some(old) = doc.get_element_by_id("lab-under-test") {
        old.remove();
    }
    let container = doc.create_element("div").expect("a div");
    container.set_id("lab-under-test");
    container.set_inner_html(&PAGE[start..end]);
    doc.body()
        .expect("a body")
        .append_child(&container)
        .expect("appended");
    let m = mount(&doc).expect("the sheet binds");
    m.page.borrow_mut().running = false;
    m
}

fn type_into(id: &str, text: &str) {
    let input: HtmlInputElement = document()
        .get_element_by_id(id)
        .unwrap_or_else(|| panic!("no #{id}"))
        .dyn_into()
        .expect("an input");
    input.set_value(text);
    let event = web_sys::Event::new("change").expect("an event");
    input.dispatch_event(&event).expect("dispatched");
}

fn toggle(id: &str, on: bool) {
    let input: HtmlInputElement = document()
        .get_element_by_id(id)
        .unwrap_or_else(|| panic!("no #{id}"))
        .dyn_into()
        .expect("an input");
    input.set_checked(on);
    let event = web_sys::Event::new("change").expect("an event");
    input.dispatch_event(&event).expect("dispatched");
}

fn click(id: &str) {
    let el: HtmlElement = document()
        .get_element_by_id(id)
        .unwrap_or_else(|| panic!("no #{id}"))
        .dyn_into()
        .expect("an element");
    el.click();
}

fn text(id: &str) -> String {
    document()
        .get_element_by_id(id)
        .unwrap_or_else(|| panic!("no #{id}"))
        .text_content()
        .unwrap_or_default()
}

fn number(id: &str) -> f64 {
    let t = text(id);
    t.trim()
        .parse()
        .unwrap_or_else(|_| panic!("#{id} shows {t:?}"))
}

/// Runs `seconds` of simulated time and refreshes the sheet, as the animation loop does.
fn run(m: &Mounted, seconds: f64) {
    let mut page = m.page.borrow_mut();
    page.advance(seconds, || 0.0);
    page.shown_t_s = -1.0;
    crate::sheet::refresh(&document(), &mut page);
}

#[wasm_bindgen_test]
fn id_on_in_vertical_orientation_without_friction_brings_the_errors_below_a_tenth_of_a_degree() {
    let m = mounted();
    toggle("vertical", true);
    toggle("friction", false);
    click("id-toggle");
    assert_eq!(text("id-state"), "ON");
    run(&m, 10.0);
    for k in 1..=2 {
        let e = number(&format!("error-{k}"));
        assert!(e.abs() < 0.1, "#error-{k} = {e} deg");
    }
    assert!(number("error-3").abs() < 1e-4);
    assert!((number("pen-x") - 0.6).abs() < 1e-3 && (number("pen-y") - 0.4).abs() < 1e-3);
}

#[wasm_bindgen_test]
fn pid_alone_droops_as_its_gains_predict_and_vertical_switches_gravity() {
    let m = mounted();
    toggle("vertical", true);
    click("change-ref");
    assert_eq!(text("id-state"), "OFF");
    run(&m, 10.0);
    let droop = -number("error-1");
    assert!((7.0..8.5).contains(&droop), "joint 1 droops {droop} deg");
    // phi shows gravity on joint 1 when vertical, none when horizontal.
    let phi_1 = |doc: &Document| -> f64 {
        let t = doc
            .query_selector("#vec-phi td")
            .ok()
            .flatten()
            .and_then(|e| e.text_content())
            .unwrap_or_default();
        t.trim().parse().unwrap_or(f64::NAN)
    };
    assert!(phi_1(&document()).abs() > 0.5);
    toggle("vertical", false);
    run(&m, 0.1);
    assert_eq!(phi_1(&document()), 0.0);
}

#[wasm_bindgen_test]
fn a_bad_cell_turns_red_with_a_reason_and_the_old_value_stays() {
    let m = mounted();
    type_into("wn-1", "abc");
    let cell = document().get_element_by_id("wn-1").expect("#wn-1");
    assert!(cell.class_list().contains("bad"));
    assert!(
        text("wn-1-msg").contains("not a number"),
        "{}",
        text("wn-1-msg")
    );
    assert_eq!(m.page.borrow().lab.cells().wn[0], 5.0);
    type_into("setpoint-x", "1.5");
    assert!(text("setpoint-x-msg").contains("out of reach"));
    assert_eq!(m.page.borrow().lab.cells().setpoint[0], 0.6);
    // The simulation keeps running.
    run(&m, 0.2);
    assert!(number("sim-time") > 0.19);
    type_into("wn-1", "7");
    assert!(!cell.class_list().contains("bad"));
    assert_eq!(text("wn-1-msg"), "");
    assert_eq!(m.page.borrow().lab.cells().wn[0], 7.0);
}

#[wasm_bindgen_test]
fn the_dk_and_ik_buttons_fill_their_outputs() {
    let _m = mounted();
    click("dk-go");
    let (a, b) = (50f64.to_radians(), 30f64.to_radians());
    assert!((number("dk-x") - (0.6 * a.cos() + 0.4 * b.cos())).abs() < 1e-4);
    assert!((number("dk-y") - (0.6 * a.sin() + 0.4 * b.sin())).abs() < 1e-4);
    assert!((number("dk-z") + 0.12).abs() < 1e-4);
    assert!(
        text("dk-r03").contains("-1.000"),
        "R03 shows {}",
        text("dk-r03")
    );
    click("ik-go");
    let (q1, q2) = (number("ik-q1").to_radians(), number("ik-q2").to_radians());
    let x = 0.6 * q1.cos() + 0.4 * (q1 + q2).cos();
    let y = 0.6 * q1.sin() + 0.4 * (q1 + q2).sin();
    assert!(
        (x - 0.6).abs() < 1e-3 && (y - 0.2).abs() < 1e-3,
        "IK gives ({x}, {y})"
    );
    type_into("ik-x", "3");
    click("ik-go");
    assert!(
        text("ik-msg").contains("out of reach"),
        "{}",
        text("ik-msg")
    );
}

#[wasm_bindgen_test]
fn the_trace_grows_while_the_pen_is_down() {
    let m = mounted();
    type_into("control-period", "10");
    click("pen-down");
    run(&m, 2.0);
    let before = m.page.borrow().lab.session().trace().len();
    click("dk-go");
    run(&m, 3.0);
    let after = m.page.borrow().lab.session().trace().len();
    assert!(after > before + 100, "trace {before} -> {after}");
    click("trace-clear");
    assert_eq!(m.page.borrow().lab.session().trace().len(), 0);
}

#[wasm_bindgen_test]
fn the_script_api_steps_reads_and_exports() {
    let _m = mounted();
    let window = web_sys::window().expect("a window");
    let api = js_sys::Reflect::get(&window, &"idlab".into()).expect("window.idlab");
    let call = |name: &str, args: &js_sys::Array| -> wasm_bindgen::JsValue {
        let f: js_sys::Function = js_sys::Reflect::get(&api, &name.into())
            .expect("a method")
            .dyn_into()
            .expect("a function");
        f.apply(&api, args)
            .unwrap_or_else(|e| panic!("{name}: {e:?}"))
    };
    call("press", &js_sys::Array::of1(&"id-toggle".into()));
    call("step", &js_sys::Array::of1(&2.0.into()));
    let state = call("state", &js_sys::Array::new());
    let t = js_sys::Reflect::get(&state, &"t_s".into())
        .expect("t_s")
        .as_f64()
        .expect("a number");
    assert!((t - 2.0).abs() < 1e-6);
    let csv = call("exportLog", &js_sys::Array::new())
        .as_string()
        .expect("text");
    assert!(csv.starts_with("t,q1,q2,q3,q_d1"));
    assert!(csv.lines().count() > 40);
    // A bad cell through the API throws with the reason.
    let f: js_sys::Function = js_sys::Reflect::get(&api, &"setCell".into())
        .expect("setCell")
        .dyn_into()
        .expect("a function");
    let err = f
        .call2(&api, &"wn-2".into(), &"-1".into())
        .expect_err("refused");
    let message = js_sys::Reflect::get(&err, &"message".into())
        .ok()
        .and_then(|m| m.as_string())
        .unwrap_or_default();
    assert!(message.contains("wn-2"), "{message}");
}

async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .expect("a window")
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .expect("setTimeout");
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

fn pointer(kind: &str, canvas: &web_sys::HtmlCanvasElement, x: f32, y: f32) {
    let rect = canvas.get_bounding_client_rect();
    let init = web_sys::PointerEventInit::new();
    init.set_pointer_id(7);
    init.set_button(0);
    init.set_bubbles(true);
    init.set_client_x((rect.left() + f64::from(x)).round() as i32);
    init.set_client_y((rect.top() + f64::from(y)).round() as i32);
    let event = web_sys::PointerEvent::new_with_event_init_dict(kind, &init).expect("an event");
    canvas.dispatch_event(&event).expect("dispatched");
}

/// Guide step 4 with the mouse: while only gravity is compensated, dragging link 2 on the
/// canvas pulls it through the spring, and it stays where it is let go.
#[wasm_bindgen_test]
async fn dragging_a_link_pushes_it_and_releasing_lets_it_stay() {
    let m = mounted();
    let canvas: web_sys::HtmlCanvasElement = document()
        .get_element_by_id(crate::app::CANVAS_ID)
        .expect("the view's canvas")
        .dyn_into()
        .expect("a canvas");
    canvas
        .style()
        .set_property("width", "640px")
        .expect("style");
    canvas
        .style()
        .set_property("height", "480px")
        .expect("style");
    canvas
        .style()
        .set_property("display", "block")
        .expect("style");
    toggle("gravity-only", true);
    click("id-toggle");
    let lab = crate::app::Lab::start(
        canvas.clone(),
        crate::gpu::Want::WebGl2,
        m.page.clone(),
        document(),
    )
    .await
    .expect("the view starts on WebGL2");
    // Let a few frames draw (the clock is paused: the arm stays put).
    sleep_ms(300).await;
    let at = lab
        .body_pixel_css(crate::scene::LINK2)
        .expect("link 2 is on screen");
    let q_before = m.page.borrow().lab.session().q().to_vec();
    pointer("pointerdown", &canvas, at[0], at[1]);
    pointer("pointermove", &canvas, at[0] + 60.0, at[1] - 40.0);
    assert!(
        m.page.borrow().lab.session().force().is_some(),
        "the drag holds link 2"
    );
    run(&m, 1.0);
    let moved = m.page.borrow().lab.session().q().to_vec();
    // Without the drag nothing moves (no gravity on the horizontal arm, friction holds it).
    let shift = (moved[0] - q_before[0]).abs() + (moved[1] - q_before[1]).abs();
    assert!(shift > 0.02, "the drag moved the arm by {shift} rad");
    pointer("pointerup", &canvas, at[0] + 60.0, at[1] - 40.0);
    assert!(m.page.borrow().lab.session().force().is_none(), "released");
    run(&m, 1.0);
    let settled = m.page.borrow().lab.session().q().to_vec();
    run(&m, 1.0);
    let after = m.page.borrow().lab.session().q().to_vec();
    let drift = (after[0] - settled[0]).abs() + (after[1] - settled[1]).abs();
    assert!(drift < 1e-3, "it drifted {drift} rad after release");
    drop(lab);
}
