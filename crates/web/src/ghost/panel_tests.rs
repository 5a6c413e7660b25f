//! The ghost run in a real browser: chosen in `#compare-with`, it runs in step with the page's
//! run, and `idlab.state().ghost` and `#compare-metrics` give the metrics of the scenario
//! `idlab simulate` runs for the same settings (computed here from the core in one piece); a
//! broken uploaded script names its line; and the ghost arm is drawn translucent: over the table
//! its pixels are the blend, at its alpha, of what is behind it and of the same arm drawn opaque.

use idlab_core::lab::scenario::{
    ControllerKind, ControllerSpec, ReferenceSpec, RobotPreset, Scenario,
};
use idlab_core::lab::{Button, Cell, Joint};
use idlab_core::sim::metrics::metrics;
use idlab_core::{presets, Orientation};
use idlab_render::Viewport;
use idlab_script::{Script, ScriptRunner};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;
use web_sys::HtmlSelectElement;

use crate::ghost::table;
use crate::script::examples;
use crate::shell::ids::{Control, Output};
use crate::shell::test_page::*;
use crate::view::arm::LINK1;
use crate::view::ghost_arm::GHOST_COLOR;
use crate::view::gpu::Want;
use crate::view::render_tests::{render_pixels, HEIGHT, WIDTH};
use crate::view::scene::Scene;

wasm_bindgen_test_configure!(run_in_browser);

/// Picks `value` in `#compare-with` (a `change` event, as a student's choice).
fn compare_with(value: &str) {
    let select: HtmlSelectElement = element(Control::CompareWith).dyn_into().expect("a select");
    select.set_value(value);
    assert_eq!(select.value(), value, "#compare-with offers {value}");
    select
        .dispatch_event(&web_sys::Event::new("change").expect("an event"))
        .expect("dispatched");
}

fn ghost_state() -> JsValue {
    let state = api("state", &[]).expect("state()");
    js_sys::Reflect::get(&state, &"ghost".into()).expect("state().ghost")
}

fn numbers(v: &JsValue, path: &[&str]) -> Vec<f64> {
    let mut v = v.clone();
    for key in path {
        v = js_sys::Reflect::get(&v, &(*key).into()).unwrap_or(JsValue::UNDEFINED);
    }
    js_sys::Array::from(&v)
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

#[wasm_bindgen_test]
fn the_ghosts_metrics_are_simulates_for_the_same_settings() {
    for value in ["pid", "computed-torque", "example:pd_gravity"] {
        let _page = mounted();
        type_into(Cell::Wn(Joint::J2), "7");
        type_into(Cell::SetPoint(idlab_core::lab::Axis::Y), "0.3");
        click(Button::IdToggle);
        compare_with(value);
        // idlab.step refreshes the page (the sheet, the script's status, the ghost's table).
        api("step", &[1.5.into()]).expect("step(1.5)");
        let kind = if value == "pid" {
            ControllerKind::Pid
        } else {
            ControllerKind::ComputedTorque
        };
        // `idlab simulate --robot scara-horizontal --wn 5,7,5 --target 0.6,0.3,0
        // --control-period 0.04 --duration 1.5` (and --controller or --script), written out.
        let s = Scenario {
            robot: RobotPreset::ScaraHorizontal,
            controller: ControllerSpec {
                kind,
                wn: Some(vec![5.0, 7.0, 5.0]),
                ..ControllerSpec::default()
            },
            reference: ReferenceSpec::Target([0.6, 0.3, 0.0]),
            control_period_s: 0.04,
            duration_s: 1.5,
            ..Scenario::default()
        };
        let want = match value.strip_prefix("example:") {
            None => metrics(&s.run().expect("the scenario runs")),
            Some(id) => {
                let mut session = s.build().expect("the scenario builds");
                let text = examples::find(id, false).expect("shipped").text;
                let script = Script::compile("x.rhai", text).expect("compiles");
                let mut runner = ScriptRunner::new(script, &session, &[5.0, 7.0, 5.0]);
                runner.run_for(&mut session, 1.5).expect("runs");
                metrics(&session)
            }
        };
        let ghost = ghost_state();
        let controller =
            js_sys::Reflect::get(&ghost, &"controller".into()).expect("a field of state().ghost");
        assert_eq!(controller.as_string().as_deref(), Some(value));
        for (key, values) in [
            ("final_error", &want.final_error),
            ("rms_error", &want.rms_error),
            ("max_abs_error", &want.max_abs_error),
            ("max_abs_u", &want.max_abs_u),
            ("saturated_s", &want.saturated_s),
        ] {
            assert_eq!(&numbers(&ghost, &["ghost", key]), values, "{value}: {key}");
        }
        // The table shows the same numbers, to its digits: its cells are (this run, ghost)
        // per metric row, the RMS error's second.
        let shown = table_cells(Output::CompareMetrics);
        let rms: Vec<String> = (0..3)
            .map(|k| {
                let v = want.rms_error[k];
                table::num(if k < 2 { v.to_degrees() } else { v * 1e3 })
            })
            .collect();
        assert_eq!(shown.get(3), Some(&rms.join(", ")), "{value}: {shown:?}");
    }
}

#[wasm_bindgen_test]
fn reset_restarts_the_ghost_and_none_removes_it() {
    let m = mounted();
    click(Button::IdToggle);
    compare_with("computed-torque");
    run(&m.page, 0.5);
    assert!(numbers(&ghost_state(), &["ghost", "rms_error"])[0] > 0.0);
    click(Control::SimReset);
    let t = js_sys::Reflect::get(&ghost_state(), &"t_s".into()).expect("a field of state().ghost");
    assert_eq!(t.as_f64(), Some(0.0), "the ghost restarted with the run");
    compare_with("none");
    let ghost = ghost_state();
    let controller = js_sys::Reflect::get(&ghost, &"controller".into()).expect("a field");
    assert!(
        controller.is_null() || controller.is_undefined(),
        "{controller:?}"
    );
    assert!(text(Output::CompareMetrics).contains("No ghost run"));
}

#[wasm_bindgen_test]
fn a_broken_ghost_script_names_its_line_and_the_run_goes_on() {
    let m = mounted();
    click(Button::IdToggle);
    api(
        "compareWith",
        &[
            "mine.rhai".into(),
            "fn control(s) {\n    s.phi +\n}\n".into(),
        ],
    )
    .expect("compareWith with a script");
    let error = js_sys::Reflect::get(&ghost_state(), &"error".into())
        .expect("a field of state().ghost")
        .as_string()
        .unwrap_or_default();
    assert!(error.starts_with("ghost.rhai:3:"), "{error}");
    assert!(text(Output::CompareMetrics).contains("ghost.rhai:3:"));
    run(&m.page, 0.2);
    assert!(
        m.page.borrow().lab.session().t_s() > 0.19,
        "the main run goes on"
    );
    assert!(api("compareWith", &["no-such".into()]).is_err());
}

/// Raw 8-bit sRGB channels at a pixel (the shader writes encoded values, and blends them).
fn raw(data: &[u8], [x, y]: [f32; 2]) -> [f32; 3] {
    let (x, y) = (x.floor() as usize, y.floor() as usize);
    assert!(
        x < WIDTH as usize && y < HEIGHT as usize,
        "({x}, {y}) outside"
    );
    let i = (y * WIDTH as usize + x) * 4;
    [0, 1, 2].map(|c| f32::from(data[i + c]) / 255.0)
}

async fn the_ghost_is_translucent(want: Want) {
    let robot = presets::scara(Orientation::Horizontal);
    let mut behind = Scene::new(robot.clone(), &[0.9, -0.5, 0.02]);
    behind.camera.reset(0.0);
    let ghost_q = [-0.7, 0.6, 0.02];
    let mut translucent = behind.clone();
    translucent.ghost.show_at(&robot, &ghost_q);
    let mut opaque = behind.clone();
    opaque.ghost.color = Some([GHOST_COLOR[0], GHOST_COLOR[1], GHOST_COLOR[2], 1.0]);
    opaque.ghost.show_at(&robot, &ghost_q);
    let viewport = Viewport {
        width: WIDTH,
        height: HEIGHT,
    };
    let frame = translucent.frame();
    let body = &frame.ghost.expect("the ghost is drawn").bodies[LINK1];
    let centre = frame
        .project(&idlab_render::pose_origin(&body.pose), viewport)
        .expect("the ghost's link 1 in front of the camera");
    let (_, b) = render_pixels(&[&behind], want).await;
    let (_, t) = render_pixels(&[&translucent], want).await;
    let (_, o) = render_pixels(&[&opaque], want).await;
    let (b, t, o) = (raw(&b, centre), raw(&t, centre), raw(&o, centre));
    let alpha = GHOST_COLOR[3];
    assert!(
        (0..3).any(|c| (o[c] - b[c]).abs() > 0.1),
        "{want:?}: the opaque ghost {o:?} differs from what is behind it {b:?}"
    );
    for c in 0..3 {
        let blend = alpha * o[c] + (1.0 - alpha) * b[c];
        assert!(
            (t[c] - blend).abs() <= 4.0 / 255.0,
            "{want:?}: channel {c} at {centre:?}: {} is not the {alpha} blend {} of behind {} \
             and opaque {}",
            t[c],
            blend,
            b[c],
            o[c]
        );
    }
}

#[wasm_bindgen_test]
async fn the_ghost_is_translucent_on_webgl2() {
    the_ghost_is_translucent(Want::WebGl2).await;
}

#[wasm_bindgen_test]
async fn the_ghost_is_translucent_on_webgpu() {
    the_ghost_is_translucent(Want::WebGpu).await;
}
