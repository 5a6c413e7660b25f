//! `window.idlab`: the lab from the browser console or an instructor's script. Ids are parsed
//! into the core's types at this boundary; values cross it with serde-wasm-bindgen; errors come
//! back as exceptions whose message says what and where. A script goes through the same
//! functions as the page's widgets, so the page shows what the script did.
//!
//! ```js
//! idlab.setCell("wn-1", "8");  idlab.press("id-toggle");  idlab.step(2.0);
//! idlab.state().error;         // [deg, deg, m]
//! idlab.loadScenario({ robot: "scara-vertical", reference: { circle: { center: [0.6, 0.2], radius: 0.15, period_s: 4 } } });
//! idlab.exportLog();           // the CSV text
//! idlab.setScript("fn control(s) { s.phi }");  document.getElementById("script-apply").click();
//! idlab.state().script;        // { status: "off" | "running" | "error", message, line, col }
//! idlab.setGuideStep(2);  idlab.state().guide[1].checks;  // [{ id, name, passed, value, threshold, ... }]
//! const url = idlab.link();    // ...#lab=v1.<data>: reopens this lab (idlab.openLink(url) too)
//! ```

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::lab::scenario::Scenario;
use idlab_core::lab::{Button, Cell, Cells, Readouts};
use wasm_bindgen::prelude::*;

use crate::browser::dom;
use crate::format::without_position;
use crate::ghost;
use crate::guide;
use crate::link::codec::LinkState;
use crate::link::restore;
use crate::link::share;
use crate::script;
use crate::sheet;
use crate::shell::outputs;
use crate::shell::page::Page;

/// Longest step one call may ask for, s of simulated time.
pub const MAX_STEP_S: f64 = 600.0;

/// `idlab.state().script`.
#[derive(serde::Serialize)]
struct ScriptSnapshot<'a> {
    status: &'static str,
    message: &'a str,
    line: Option<usize>,
    col: Option<usize>,
}

/// `idlab.state().ghost`: the ghost run's controller (`#compare-with`'s value, null for none),
/// why it cannot run, and both runs' metrics over the ghost's run.
#[derive(serde::Serialize)]
struct GhostSnapshot<'a> {
    controller: Option<String>,
    label: Option<String>,
    error: Option<&'a str>,
    #[serde(flatten)]
    compared: Option<crate::ghost::run::Compared>,
}

/// What `idlab.state()` returns.
#[derive(serde::Serialize)]
struct Snapshot<'a> {
    #[serde(flatten)]
    readouts: Readouts,
    running: bool,
    stopped: Option<String>,
    cells: &'a Cells,
    trace_points: usize,
    log_rows: usize,
    script: ScriptSnapshot<'a>,
    guide: Vec<guide::panel::StepSnapshot>,
    ghost: GhostSnapshot<'a>,
    /// What a link of the page carries now (`idlab.link()`'s content).
    setup: LinkState,
}

/// A value of a link that was not applied (`idlab.openLink`'s report).
#[derive(serde::Serialize)]
struct Refusal<'a> {
    cell: &'a str,
    message: &'a str,
}

/// What `idlab.openLink` returns.
#[derive(serde::Serialize)]
struct LinkReport<'a> {
    refused: Vec<Refusal<'a>>,
    ignored: &'a [String],
}

/// The script handle installed as `window.idlab`.
#[wasm_bindgen]
pub struct ScriptApi {
    page: Rc<RefCell<Page>>,
}

impl ScriptApi {
    /// A handle on the page.
    pub fn new(page: Rc<RefCell<Page>>) -> ScriptApi {
        ScriptApi { page }
    }
}

fn document() -> Result<web_sys::Document, JsError> {
    dom::document().ok_or_else(|| JsError::new("no document"))
}

#[wasm_bindgen]
impl ScriptApi {
    /// The live values (`t_s`, `q`, `pen`, `error`, `r`, `aq`, `u`, `m`, `c`, `b`, `phi`,
    /// `voltage`, `current`, `id_on`, `pids_on`, `phi_mismatch`, `pen_touching`) plus
    /// `running`, `stopped`, `cells`, `trace_points`, `log_rows`, `script` (`{ status:
    /// "off" | "running" | "error", message, line, col }`), `guide` (the lab guide's steps
    /// `{ title, current, graded, hint, checks: [{ id, name, passed, value, threshold,
    /// comparison, unit, note, graded, hint, cause }] }`, value null until measured; graded,
    /// hint and cause: the applied script's grade as `idlab check` gives it, null until
    /// graded)) and `setup` (what `link()`
    /// carries: `crate::link::codec::LinkState`).
    pub fn state(&self) -> Result<JsValue, JsError> {
        let editor = script::panel::text(&document()?);
        let mut page = self.page.borrow_mut();
        let readouts = page.lab.readouts();
        let setup = restore::capture(&page, Some(&editor));
        let status = page.script.status();
        let snapshot = Snapshot {
            readouts,
            running: page.running,
            stopped: page.stopped.clone(),
            cells: page.lab.cells(),
            trace_points: page.lab.session().trace().len(),
            log_rows: page.lab.session().log().len(),
            script: ScriptSnapshot {
                status: status.status.as_str(),
                message: &status.message,
                line: status.line,
                col: status.col,
            },
            guide: guide::panel::snapshot(&page),
            ghost: GhostSnapshot {
                controller: page.ghost.controller().map(|c| c.value()),
                label: page.ghost.controller().map(|c| c.label()),
                error: page.ghost.error(),
                compared: page.ghost.compared(&page.lab),
            },
            setup,
        };
        // Plain objects (not Maps), as scripts expect.
        serde::Serialize::serialize(
            &snapshot,
            &serde_wasm_bindgen::Serializer::json_compatible(),
        )
        .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Finishes the applied script's grade now (the page otherwise grades a few milliseconds
    /// per frame); `state().guide`'s `graded` and `hint` then hold it. Returns false when no
    /// script is applied (nothing to grade).
    #[wasm_bindgen(js_name = finishGrade)]
    pub fn finish_grade(&self) -> Result<bool, JsError> {
        let document = document()?;
        let mut page = self.page.borrow_mut();
        page.grade.finish();
        guide::panel::show(&document, &page);
        Ok(page.grade.report().is_some())
    }

    /// Advances the simulation by `seconds` of simulated time now, whatever the clock.
    pub fn step(&self, seconds: f64) -> Result<(), JsError> {
        if !(seconds.is_finite() && (0.0..=MAX_STEP_S).contains(&seconds)) {
            return Err(JsError::new(&format!(
                "step: seconds must be in [0, {MAX_STEP_S}], got {seconds}"
            )));
        }
        let document = document()?;
        let mut page = self.page.borrow_mut();
        page.advance(seconds, dom::now_ms);
        outputs::refresh_now(&document, &mut page);
        script::panel::show(&document, &page);
        guide::panel::show(&document, &page);
        ghost::panel::show(&document, &page);
        match &page.stopped {
            Some(e) => Err(JsError::new(e)),
            None => Ok(()),
        }
    }

    /// Types `text` into the cell `id` (as the page does); throws with the reason if refused.
    #[wasm_bindgen(js_name = setCell)]
    pub fn set_cell(&self, id: &str, text: &str) -> Result<(), JsError> {
        let cell: Cell = id
            .parse()
            .map_err(|e| JsError::new(&format!("setCell: {e}")))?;
        let document = document()?;
        sheet::panel::edit_cell(&document, &mut self.page.borrow_mut(), cell, text)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Presses the button `id` (as the page does); throws with the reason if refused.
    pub fn press(&self, id: &str) -> Result<(), JsError> {
        let button: Button = id
            .parse()
            .map_err(|e| JsError::new(&format!("press: {e}")))?;
        let document = document()?;
        sheet::panel::press(&document, &mut self.page.borrow_mut(), button)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Pauses (false) or runs (true) the clock.
    #[wasm_bindgen(js_name = setRunning)]
    pub fn set_running(&self, running: bool) {
        self.page.borrow_mut().running = running;
    }

    /// Loads a scenario (an object or its JSON text, as `idlab simulate --scenario` reads);
    /// the sheet's inputs then show the scenario's cells and switches.
    #[wasm_bindgen(js_name = loadScenario)]
    pub fn load_scenario(&self, scenario: JsValue) -> Result<(), JsError> {
        let parsed = match scenario.as_string() {
            Some(text) => Scenario::from_json(&text).map_err(|e| JsError::new(&e.to_string()))?,
            None => {
                // An object: read as its JSON text, so that an error names the field as the
                // file's do (`plant.g: ...`), without the position in a text nobody wrote.
                let text = js_sys::JSON::stringify(&scenario)
                    .ok()
                    .and_then(|t| t.as_string())
                    .ok_or_else(|| {
                        JsError::new("scenario: neither JSON text nor an object JSON can hold")
                    })?;
                Scenario::from_json(&text)
                    .map_err(|e| JsError::new(without_position(&e.to_string())))?
            }
        };
        let document = document()?;
        let mut page = self.page.borrow_mut();
        page.lab
            .load_scenario(&parsed)
            .map_err(|e| JsError::new(&e.to_string()))?;
        page.clear_stop();
        page.sheet_changed();
        sheet::panel::show_cells(&document, &page.lab)
            .map_err(|e| JsError::new(&format!("loadScenario: {e}")))?;
        outputs::show_kinematics(&document, &page.lab);
        outputs::refresh_now(&document, &mut page);
        Ok(())
    }

    /// The link that reopens the lab as it is now: the page's address with
    /// `#lab=v1.<data>` (cells, switches, RotUp, ID, the script, the camera, the page's
    /// settings; `state().setup` shows what it holds).
    pub fn link(&self) -> Result<String, JsError> {
        share::link_url(&document()?, &self.page.borrow()).map_err(|e| JsError::new(&e))
    }

    /// Opens a link (the whole address, its `#lab=...` fragment, or what follows `lab=`) as
    /// the page does at start-up; returns `{ refused: [{ cell, message }], ignored: [..] }`,
    /// or throws why the link cannot be read (the page then stays as it is).
    #[wasm_bindgen(js_name = openLink)]
    pub fn open_link(&self, link: &str) -> Result<JsValue, JsError> {
        let fragment = link.split_once('#').map_or(link, |(_, f)| f);
        let value = crate::link::codec::find(fragment).unwrap_or(fragment);
        let document = document()?;
        let restored = share::open(&document, &mut self.page.borrow_mut(), value)
            .map_err(|e| JsError::new(&e.to_string()))?;
        let report = LinkReport {
            refused: restored
                .refused
                .iter()
                .map(|e| Refusal {
                    cell: &e.cell,
                    message: &e.message,
                })
                .collect(),
            ignored: &restored.ignored,
        };
        serde::Serialize::serialize(&report, &serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// The run's log as CSV (header `t,q1..,q_d1..,qd1..,u1..,V1..,I1..,pen_x,pen_y,pen_z`).
    #[wasm_bindgen(js_name = exportLog)]
    pub fn export_log(&self) -> String {
        self.page.borrow().lab.session().log().to_csv()
    }

    /// Puts `text` into the control script's editor, as if typed (saved, not applied: press
    /// `#script-apply`, or Ctrl-Enter in the editor).
    #[wasm_bindgen(js_name = setScript)]
    pub fn set_script(&self, text: &str) -> Result<(), JsError> {
        let document = document()?;
        script::panel::set_text(&document, text)
            .map_err(|e| JsError::new(&format!("setScript: {e}")))
    }

    /// The control script's text, as the editor holds it.
    pub fn script(&self) -> Result<String, JsError> {
        Ok(script::panel::text(&document()?))
    }

    /// Chooses the ghost run's controller as `#compare-with` does: `"none"`, `"pid"`,
    /// `"computed-torque"` or `"example:<id>"` of a shipped script; with `script` text, that
    /// script (named `value`) instead. Throws for an unknown value.
    #[wasm_bindgen(js_name = compareWith)]
    pub fn compare_with(&self, value: &str, script: Option<String>) -> Result<(), JsError> {
        let document = document()?;
        let mut page = self.page.borrow_mut();
        match script {
            Some(text) => {
                ghost::panel::choose_script(&document, &mut page, value, &text);
                Ok(())
            }
            None => ghost::panel::choose(&document, &mut page, value).map_err(|e| JsError::new(&e)),
        }
    }

    /// Back to rest at q = 0 with the PIDs on.
    pub fn reset(&self) {
        self.page.borrow_mut().reset();
    }

    /// The lab guide's current step, 1-based.
    #[wasm_bindgen(js_name = guideStep)]
    pub fn guide_step(&self) -> usize {
        guide::panel::step(&self.page.borrow()) + 1
    }

    /// Makes step `n` (1-based) of the lab guide current; throws past the last step.
    #[wasm_bindgen(js_name = setGuideStep)]
    pub fn set_guide_step(&self, n: usize) -> Result<(), JsError> {
        let Some(k) = n.checked_sub(1) else {
            return Err(JsError::new("setGuideStep: steps count from 1, got 0"));
        };
        let document = document()?;
        guide::panel::set_step(&document, &mut self.page.borrow_mut(), k)
            .map_err(|e| JsError::new(&format!("setGuideStep: {e}")))
    }

    /// Loads a lab guide (its JSON text, or an object), as `#guide-upload` does; throws with
    /// the field's path if refused (the guide shown stays).
    #[wasm_bindgen(js_name = loadGuide)]
    pub fn load_guide(&self, guide: JsValue) -> Result<(), JsError> {
        let text = match guide.as_string() {
            Some(t) => t,
            None => js_sys::JSON::stringify(&guide)
                .ok()
                .and_then(|t| t.as_string())
                .ok_or_else(|| JsError::new("loadGuide: neither JSON text nor an object"))?,
        };
        let document = document()?;
        guide::panel::load(&document, &mut self.page.borrow_mut(), "loadGuide", &text)
            .map_err(|e| JsError::new(&e))
    }

    /// Main-thread milliseconds per animation frame so far (stepping, sheet, charts and
    /// drawing), averaged over every frame handled.
    #[wasm_bindgen(js_name = frameMs)]
    pub fn frame_ms(&self) -> f64 {
        self.page.borrow().frames.mean_frame_ms()
    }

    /// Physics steps per second of real time measured in this browser so far.
    #[wasm_bindgen(js_name = stepsPerSecond)]
    pub fn steps_per_second(&self) -> f64 {
        self.page.borrow().frames.steps_per_second()
    }
}

/// Installs `window.idlab`.
pub fn install(page: Rc<RefCell<Page>>) -> Result<(), String> {
    let window = dom::window().ok_or("no window")?;
    let api = JsValue::from(ScriptApi::new(page));
    js_sys::Reflect::set(&window, &JsValue::from_str("idlab"), &api)
        .map(|_| ())
        .map_err(|_| "cannot install window.idlab".to_string())
}
