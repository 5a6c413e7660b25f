//! `window.idlab`: the lab from the browser console or an instructor's script. Values cross
//! the boundary with serde-wasm-bindgen; errors come back as exceptions whose message says what
//! and where.
//!
//! ```js
//! idlab.setCell("wn-1", "8");  idlab.press("id-toggle");  idlab.step(2.0);
//! idlab.state().error;         // [deg, deg, m]
//! idlab.loadScenario({ robot: "scara-vertical", reference: { circle: { center: [0.6, 0.2], radius: 0.15, period_s: 4 } } });
//! idlab.exportLog();           // the CSV text
//! ```

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::lab::scenario::Scenario;
use wasm_bindgen::prelude::*;

use crate::state::PageState;

/// Longest step one call may ask for, s of simulated time.
pub const MAX_STEP_S: f64 = 600.0;

/// The script handle installed as `window.idlab`.
#[wasm_bindgen]
pub struct ScriptApi {
    state: Rc<RefCell<PageState>>,
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

impl ScriptApi {
    /// A handle on the page's state.
    pub fn new(state: Rc<RefCell<PageState>>) -> ScriptApi {
        ScriptApi { state }
    }
}

#[wasm_bindgen]
impl ScriptApi {
    /// The live values (`t_s`, `q`, `pen`, `error`, `r`, `aq`, `u`, `m`, `c`, `b`, `phi`,
    /// `voltage`, `current`, `id_on`, `pen_touching`) plus `running`, `stopped` and `cells`.
    pub fn state(&self) -> Result<JsValue, JsError> {
        #[derive(serde::Serialize)]
        struct State<'a> {
            #[serde(flatten)]
            readouts: idlab_core::lab::Readouts,
            running: bool,
            stopped: Option<String>,
            cells: &'a idlab_core::lab::Cells,
            trace_points: usize,
            log_rows: usize,
        }
        let mut s = self.state.borrow_mut();
        let readouts = s.lab.readouts();
        let value = State {
            readouts,
            running: s.running,
            stopped: s.stopped.clone(),
            cells: s.lab.cells(),
            trace_points: s.lab.session().trace().len(),
            log_rows: s.lab.session().log().len(),
        };
        // Plain objects (not Maps), as scripts expect.
        serde::Serialize::serialize(&value, &serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Advances the simulation by `seconds` of simulated time now, whatever the clock.
    pub fn step(&self, seconds: f64) -> Result<(), JsError> {
        if !(seconds.is_finite() && (0.0..=MAX_STEP_S).contains(&seconds)) {
            return Err(JsError::new(&format!(
                "step: seconds must be in [0, {MAX_STEP_S}], got {seconds}"
            )));
        }
        let mut s = self.state.borrow_mut();
        s.advance(seconds, now_ms);
        s.shown_t_s = -1.0;
        match &s.stopped {
            Some(e) => Err(JsError::new(e)),
            None => Ok(()),
        }
    }

    /// Types `text` into the cell `id` (as the page does); throws with the reason if refused.
    #[wasm_bindgen(js_name = setCell)]
    pub fn set_cell(&self, id: &str, text: &str) -> Result<(), JsError> {
        let cell: idlab_core::lab::Cell = id
            .parse()
            .map_err(|e| JsError::new(&format!("setCell: {e}")))?;
        let result = self.state.borrow_mut().lab.set_cell(cell, text);
        if let Some(document) = web_sys::window().and_then(|w| w.document()) {
            if let Some(input) = document
                .get_element_by_id(id)
                .and_then(|e| wasm_bindgen::JsCast::dyn_into::<web_sys::HtmlInputElement>(e).ok())
            {
                input.set_value(text);
            }
            crate::sheet::mark(
                &document,
                id,
                result.as_ref().err().map(|e| e.message.as_str()),
            );
        }
        result.map_err(|e| JsError::new(&e.to_string()))
    }

    /// Presses the button `id`.
    pub fn press(&self, id: &str) -> Result<(), JsError> {
        let mut s = self.state.borrow_mut();
        s.shown_t_s = -1.0;
        let button: idlab_core::lab::Button = id
            .parse()
            .map_err(|e| JsError::new(&format!("press: {e}")))?;
        s.lab
            .press(button)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Pauses (false) or runs (true) the clock.
    #[wasm_bindgen(js_name = setRunning)]
    pub fn set_running(&self, running: bool) {
        self.state.borrow_mut().running = running;
    }

    /// Loads a scenario (an object or its JSON text, as `idlab simulate --scenario` reads).
    #[wasm_bindgen(js_name = loadScenario)]
    pub fn load_scenario(&self, scenario: JsValue) -> Result<(), JsError> {
        let parsed = match scenario.as_string() {
            Some(text) => Scenario::from_json(&text).map_err(|e| JsError::new(&e.to_string()))?,
            None => serde_wasm_bindgen::from_value::<Scenario>(scenario)
                .map_err(|e| JsError::new(&format!("scenario: {e}")))?,
        };
        let mut s = self.state.borrow_mut();
        s.lab
            .load_scenario(&parsed)
            .map_err(|e| JsError::new(&e.to_string()))?;
        s.stopped = None;
        s.shown_t_s = -1.0;
        Ok(())
    }

    /// The run's log as CSV (header `t,q1..,q_d1..,qd1..,u1..,V1..,I1..,pen_x,pen_y,pen_z`).
    #[wasm_bindgen(js_name = exportLog)]
    pub fn export_log(&self) -> String {
        self.state.borrow().lab.session().log().to_csv()
    }

    /// Back to rest at q = 0 with the PIDs on.
    pub fn reset(&self) {
        self.state.borrow_mut().reset();
    }

    /// Main-thread milliseconds per animation frame so far (stepping, sheet, charts and
    /// drawing), averaged over every frame drawn.
    #[wasm_bindgen(js_name = frameMs)]
    pub fn frame_ms(&self) -> f64 {
        let s = self.state.borrow();
        if s.frames > 0 {
            s.frame_ms / s.frames as f64
        } else {
            0.0
        }
    }

    /// Physics steps per second of real time measured in this browser so far.
    #[wasm_bindgen(js_name = stepsPerSecond)]
    pub fn steps_per_second(&self) -> f64 {
        let s = self.state.borrow();
        if s.step_ms > 0.0 {
            s.steps_run as f64 / (s.step_ms / 1000.0)
        } else {
            0.0
        }
    }
}

/// Installs `window.idlab`.
pub fn install(state: Rc<RefCell<PageState>>) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or_else(|| JsValue::from_str("no window"))?;
    let api = JsValue::from(ScriptApi::new(state));
    js_sys::Reflect::set(&window, &JsValue::from_str("idlab"), &api).map(|_| ())
}
