//! The running page in a real browser: the one frame loop with a 3D view (WebGL2 and WebGPU)
//! or without one, the backend it reports, destroy, and the mouse drag on the canvas.

use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::HtmlCanvasElement;

use idlab_core::lab::{Button, Switch};

use crate::shell::app::App;
use crate::shell::ids::{Control, Output, Region};
use crate::shell::test_page::*;
use crate::view::gpu::{Backend, Want};

wasm_bindgen_test_configure!(run_in_browser);

/// The view's canvas, laid out at 640 x 480 CSS px.
fn sized_canvas() -> HtmlCanvasElement {
    let canvas: HtmlCanvasElement = element(Region::View).dyn_into().expect("a canvas");
    for (name, value) in [
        ("width", "640px"),
        ("height", "480px"),
        ("display", "block"),
    ] {
        canvas.style().set_property(name, value).expect("a style");
    }
    canvas
}

/// The loop draws, ticks the clock, refreshes the sheet, and stops on destroy.
async fn the_loop_draws_and_refreshes_until_destroyed(want: Want, expected: Backend) {
    let m = mounted();
    sized_canvas();
    let page = m.page.clone();
    page.borrow_mut().running = true;
    let mut app = App::start(m, &document(), want).await;
    assert_eq!(app.backend(), Some(expected));
    assert_eq!(text(Output::Backend), expected.label());
    let body = document().body().expect("a body");
    assert_eq!(
        body.get_attribute("data-backend").as_deref(),
        Some(expected.label())
    );
    sleep_ms(400).await;
    assert!(app.frames() > 0.0, "no frame presented");
    assert!(page.borrow().frames.frames() > 0, "no frame handled");
    let t = page.borrow().lab.session().t_s();
    assert!(t > 0.0, "the clock did not run");
    // The sheet shows the time within a control period of the lab's.
    let shown: f64 = text(Output::SimTime).parse().expect("a time");
    let period = page.borrow().lab.session().config().control_period_s;
    assert!(
        (t - shown).abs() <= period + 0.01,
        "#sim-time {shown} s, lab {t} s"
    );

    app.destroy();
    let (frames, t) = (app.frames(), page.borrow().lab.session().t_s());
    sleep_ms(200).await;
    assert_eq!(app.frames(), frames, "frames drawn after destroy");
    assert_eq!(
        page.borrow().lab.session().t_s(),
        t,
        "the clock ran after destroy"
    );
}

#[wasm_bindgen_test]
async fn the_loop_draws_and_refreshes_until_destroyed_on_webgl2() {
    the_loop_draws_and_refreshes_until_destroyed(Want::WebGl2, Backend::WebGl2).await;
}

#[wasm_bindgen_test]
async fn the_loop_draws_and_refreshes_until_destroyed_on_webgpu() {
    the_loop_draws_and_refreshes_until_destroyed(Want::WebGpu, Backend::WebGpu).await;
}

/// A paused lab under a still camera is drawn once, not on every frame (the loop goes on
/// handling frames); a camera move, the DH frames and a resized canvas are each drawn once.
async fn an_idle_view_is_drawn_only_when_it_changes(want: Want) {
    let m = mounted();
    let canvas = sized_canvas();
    let page = m.page.clone();
    page.borrow_mut().running = false;
    let app = App::start(m, &document(), want).await;
    sleep_ms(300).await;
    let drawn = app.frames();
    assert!(drawn >= 1.0, "no frame presented");
    let handled = page.borrow().frames.frames();
    sleep_ms(300).await;
    assert!(page.borrow().frames.frames() > handled, "the loop stopped");
    assert_eq!(app.frames(), drawn, "a still view was drawn again");

    let camera = page.borrow().camera;
    page.borrow_mut().camera_request = Some(idlab_render::Camera {
        yaw_rad: camera.yaw_rad + 0.3,
        ..camera
    });
    sleep_ms(300).await;
    assert_eq!(app.frames(), drawn + 1.0, "the camera move");
    toggle(Control::DhFrames, true);
    sleep_ms(300).await;
    assert_eq!(app.frames(), drawn + 2.0, "the DH frames");
    canvas
        .style()
        .set_property("width", "500px")
        .expect("a style");
    sleep_ms(300).await;
    assert_eq!(app.frames(), drawn + 3.0, "the resized canvas");
    drop(app);
}

#[wasm_bindgen_test]
async fn an_idle_view_is_drawn_only_when_it_changes_on_webgl2() {
    an_idle_view_is_drawn_only_when_it_changes(Want::WebGl2).await;
}

#[wasm_bindgen_test]
async fn an_idle_view_is_drawn_only_when_it_changes_on_webgpu() {
    an_idle_view_is_drawn_only_when_it_changes(Want::WebGpu).await;
}

/// Without a canvas to draw on, the same loop runs the sheet, and the banner says why.
#[wasm_bindgen_test]
async fn without_a_view_the_same_loop_runs_the_sheet() {
    let m = mounted();
    element(Region::View).remove();
    let page = m.page.clone();
    page.borrow_mut().running = true;
    let app = App::start(m, &document(), Want::Best).await;
    assert_eq!(app.backend(), None);
    assert_eq!(text(Output::Backend), "none");
    assert!(
        text(Output::ErrorBanner).contains("still run"),
        "{}",
        text(Output::ErrorBanner)
    );
    sleep_ms(300).await;
    assert!(page.borrow().frames.frames() > 0, "no frame handled");
    let t = page.borrow().lab.session().t_s();
    assert!(t > 0.0, "the clock did not run");
    let period = page.borrow().lab.session().config().control_period_s;
    let shown: f64 = text(Output::SimTime).parse().expect("a time");
    assert!(
        (t - shown).abs() <= period + 0.01,
        "#sim-time {shown} s, lab {t} s"
    );
    drop(app);
}

/// The view's DH frames checkbox: off at start, the view draws the four frames once ticked and
/// none once unticked.
#[wasm_bindgen_test]
async fn the_dh_frames_checkbox_shows_and_hides_the_frames() {
    let m = mounted();
    sized_canvas();
    let page = m.page.clone();
    let app = App::start(m, &document(), Want::WebGl2).await;
    sleep_ms(100).await;
    assert!(!input(Control::DhFrames).checked());
    assert_eq!(app.axes_drawn(), Some(0));
    toggle(Control::DhFrames, true);
    assert!(page.borrow().dh_frames);
    sleep_ms(200).await;
    assert_eq!(app.axes_drawn(), Some(4), "frames 0..3");
    toggle(Control::DhFrames, false);
    sleep_ms(200).await;
    assert_eq!(app.axes_drawn(), Some(0));
    drop(app);
}

/// Where the chart bundle cannot load (this test runner serves none), the charts say why, the
/// PNG export says it failed, and the lab, Clear and the CSV go on.
#[wasm_bindgen_test]
async fn without_the_chart_bundle_the_charts_say_why_and_the_page_runs() {
    let m = mounted();
    let charts = m.charts.clone();
    let page = m.page.clone();
    for _ in 0..100 {
        if charts.borrow().failure().is_some() {
            break;
        }
        sleep_ms(20).await;
    }
    let why = charts.borrow().failure().map(str::to_string);
    assert!(
        why.as_deref().is_some_and(|w| w.contains("charts.js")),
        "{why:?}"
    );
    assert!(!charts.borrow().ready());
    assert!(!element(Output::ChartStatus).has_attribute("hidden"));
    assert!(
        text(Output::ChartStatus).contains("unavailable"),
        "{}",
        text(Output::ChartStatus)
    );
    run(&page, 0.5);
    click(Control::ChartClear);
    assert_eq!(
        page.borrow().lab.session().log().len(),
        0,
        "Clear empties the log"
    );
    click(Control::ExportPng);
    assert!(
        text(Output::SimStatus).contains("Export PNG failed"),
        "{}",
        text(Output::SimStatus)
    );
    assert!(
        element(Output::ErrorBanner).has_attribute("hidden"),
        "no banner"
    );
    drop(m);
}

fn pointer(kind: &str, canvas: &HtmlCanvasElement, x: f32, y: f32) {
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
    let canvas = sized_canvas();
    toggle(Switch::GravityOnly, true);
    click(Button::IdToggle);
    let page = m.page.clone();
    let app = App::start(m, &document(), Want::WebGl2).await;
    assert_eq!(
        app.backend(),
        Some(Backend::WebGl2),
        "the view starts on WebGL2"
    );
    // Let a few frames draw (the clock is paused: the arm stays put).
    sleep_ms(300).await;
    let at = app
        .body_pixel_css(crate::view::arm::LINK2)
        .expect("link 2 is on screen");
    let q_before = page.borrow().lab.session().q().to_vec();
    pointer("pointerdown", &canvas, at[0], at[1]);
    pointer("pointermove", &canvas, at[0] + 60.0, at[1] - 40.0);
    assert!(
        page.borrow().lab.session().force().is_some(),
        "the drag holds link 2"
    );
    run(&page, 1.0);
    let moved = page.borrow().lab.session().q().to_vec();
    // Without the drag nothing moves (no gravity on the horizontal arm, friction holds it).
    let shift = (moved[0] - q_before[0]).abs() + (moved[1] - q_before[1]).abs();
    assert!(shift > 0.02, "the drag moved the arm by {shift} rad");
    pointer("pointerup", &canvas, at[0] + 60.0, at[1] - 40.0);
    assert!(page.borrow().lab.session().force().is_none(), "released");
    run(&page, 1.0);
    let settled = page.borrow().lab.session().q().to_vec();
    run(&page, 1.0);
    let after = page.borrow().lab.session().q().to_vec();
    let drift = (after[0] - settled[0]).abs() + (after[1] - settled[1]).abs();
    assert!(drift < 1e-3, "it drifted {drift} rad after release");
    assert_eq!(text(Output::IdState), "ON");
    drop(app);
}
