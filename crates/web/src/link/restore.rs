//! A page and a link's state, both ways, without the DOM: [`capture`] reads what a link
//! carries from the page; [`restore`] puts a link's state on a fresh lab through the sheet's
//! own calls (`Lab::set_cell`, `set_switch`, `press`, the script's Apply), so that a value in
//! a link is checked, and refused with the same message, as the same value typed. A refused
//! value is not applied (the default stays) and is reported; the rest of the link applies.

use std::collections::BTreeMap;

use idlab_core::lab::{Button, Cell, CellError, Lab, Switch};
use idlab_core::model::presets::{Orientation, PlantOptions};
use idlab_core::SessionConfig;
use idlab_render::{Camera, MAX_DISTANCE_M, MAX_PITCH_RAD, MIN_DISTANCE_M};

use crate::colour::{color_hex, parse_color};
use crate::ghost::run::GhostController;
use crate::link::codec::{CameraState, CompareState, IdState, LinkState, PageState, ScriptState};
use crate::script::scripted::Scripted;
use crate::shell::page::{Page, SPEED_RANGE};

/// Farthest a link's camera may look from the lab's origin, m.
pub const CAMERA_TARGET_MAX_M: f64 = 20.0;

/// What [`restore`] did not apply.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Restored {
    /// The link's values refused, by the control's page id (`wn-1`, `script`, `camera`), with
    /// the reason the sheet gives for the same value typed.
    pub refused: Vec<CellError>,
    /// The link's parts this idlab does not know (ignored).
    pub ignored: Vec<String>,
    /// The editor's text the link asks for (the DOM side puts it in the editor).
    pub editor_text: Option<String>,
}

impl Restored {
    fn refuse(&mut self, id: &str, message: impl Into<String>) {
        let message = message.into();
        if !self
            .refused
            .iter()
            .any(|e| e.cell == id && e.message == message)
        {
            self.refused.push(CellError {
                cell: id.to_string(),
                message,
            });
        }
    }

    fn take(&mut self, result: Result<(), CellError>) {
        if let Err(e) = result {
            self.refuse(&e.cell, e.message);
        }
    }
}

/// Rounds an angle read back from radians to 1e-9 deg (90 deg stays 90, not 90.000...01).
fn round_deg(deg: f64) -> f64 {
    (deg * 1e9).round() / 1e9
}

/// What a link of the page now carries; `editor_text` is the control script editor's text.
pub fn capture(page: &Page, editor_text: Option<&str>) -> LinkState {
    let lab = &page.lab;
    let cells = Cell::ALL
        .into_iter()
        .map(|c| (c.id().to_string(), lab.cells().value(c)))
        .collect();
    let switches = Switch::ALL
        .into_iter()
        .map(|s| (s.id().to_string(), lab.switch(s)))
        .collect();
    let on = lab.id_on();
    let active = lab.active();
    let c = page.camera;
    LinkState {
        rot_up_deg: round_deg(lab.rot_up_reference_rad().to_degrees()).clamp(0.0, 90.0),
        cells,
        switches,
        id: IdState {
            on,
            wn: on.then_some(active.wn),
            setpoint: on.then_some(active.setpoint),
        },
        script: ScriptState {
            text: editor_text.map(str::to_string),
            applied: page.script.applied_text().map(str::to_string),
        },
        camera: Some(CameraState {
            yaw_rad: c.yaw_rad.into(),
            pitch_rad: c.pitch_rad.into(),
            distance_m: c.distance_m.into(),
            target: [c.target.x.into(), c.target.y.into(), c.target.z.into()],
        }),
        page: PageState {
            speed: page.speed,
            running: page.running,
            dh_frames: page.dh_frames,
            pen_color: Some(color_hex(lab.session().pen_color())),
        },
        guide_step: Some(page.guide.step() + 1),
        compare_with: page.ghost.controller().map(compare_state),
    }
}

/// The ghost's controller as a link holds it: an uploaded script with its name and text.
fn compare_state(controller: &GhostController) -> CompareState {
    let value = controller.value();
    let (name, text) = match controller {
        GhostController::Script { name, text } if value == "file" => {
            (Some(name.clone()), Some(text.clone()))
        }
        _ => (None, None),
    };
    CompareState {
        controller: value,
        name,
        text,
    }
}

/// The ghost's controller of a link's `compare_with`, or why it is refused.
fn ghost_of(state: &CompareState, hide_solution: bool) -> Result<GhostController, String> {
    if state.controller == "file" {
        let text = state
            .text
            .clone()
            .ok_or("compare with a file: the link holds no script text")?;
        let name = state
            .name
            .clone()
            .unwrap_or_else(|| String::from("link.rhai"));
        return Ok(GhostController::Script { name, text });
    }
    GhostController::from_value(&state.controller, hide_solution).ok_or_else(|| {
        format!(
            "compare with {:?}: expected pid, computed-torque, file or example:<id> of a \
             shipped script",
            state.controller
        )
    })
}

/// Types `v` into `cell` as the sheet's input would carry it (f64's shortest exact text).
fn type_cell(lab: &mut Lab, cell: Cell, v: f64) -> Result<(), CellError> {
    lab.set_cell(cell, &v.to_string())
}

/// The link's cells by their typed id (unknown ids go to `restored.ignored`).
fn link_cells(state: &LinkState, restored: &mut Restored) -> Vec<(Cell, f64)> {
    let mut cells = Vec::new();
    for (id, v) in &state.cells {
        match id.parse::<Cell>() {
            Ok(c) => cells.push((c, *v)),
            Err(_) => restored.ignored.push(format!("cells.{id}")),
        }
    }
    cells
}

/// The set point among `cells`, filling missing axes from `lab`'s.
fn setpoint_of(cells: &[(Cell, f64)], lab: &Lab) -> Option<[f64; 3]> {
    let mut p = lab.cells().setpoint;
    let mut any = false;
    for (c, v) in cells {
        if let Cell::SetPoint(a) = c {
            p[a.index()] = *v;
            any = true;
        }
    }
    any.then_some(p)
}

/// Types every cell of `cells` (the set point as one point).
fn type_cells(lab: &mut Lab, cells: &[(Cell, f64)], restored: &mut Restored) {
    if let Some(p) = setpoint_of(cells, lab) {
        restored.take(lab.set_setpoint(p));
    }
    for (c, v) in cells {
        if !matches!(c, Cell::SetPoint(_)) {
            restored.take(type_cell(lab, *c, *v));
        }
    }
}

/// A fresh lab standing on RotUp at `deg`, with `switches` (missing ones at their defaults).
fn fresh_lab(state: &LinkState, restored: &mut Restored) -> Lab {
    // The nearer end of the hinge's travel (a refused angle: the default, horizontal).
    let orientation = if state.rot_up_deg > 45.0 && state.rot_up_deg <= 90.0 {
        Orientation::Vertical
    } else {
        Orientation::Horizontal
    };
    let defaults = Lab::new();
    let mut lab = Lab::configured(
        orientation,
        PlantOptions::default(),
        SessionConfig::default(),
    )
    .unwrap_or_default();
    if lab.cells().rot_up_deg != state.rot_up_deg {
        restored.take(lab.stand_at_rot_up(state.rot_up_deg));
    }
    for id in state.switches.keys() {
        if id.parse::<Switch>().is_err() {
            restored.ignored.push(format!("switches.{id}"));
        }
    }
    for s in Switch::ALL {
        let want = state
            .switches
            .get(s.id())
            .copied()
            .unwrap_or_else(|| defaults.switch(s));
        if lab.switch(s) != want {
            if let Err(e) = lab.set_switch(s, want) {
                restored.refuse(s.id(), e.to_string());
            }
        }
    }
    lab
}

/// The camera a link asks for, checked: finite, within the view's zoom and pitch, looking at
/// a point near the lab.
fn camera_of(c: &CameraState) -> Result<Camera, String> {
    let values = [
        c.yaw_rad,
        c.pitch_rad,
        c.distance_m,
        c.target[0],
        c.target[1],
        c.target[2],
    ];
    if values.iter().any(|v| !v.is_finite()) {
        return Err("every value must be a finite number".into());
    }
    let (lo, hi) = (f64::from(MIN_DISTANCE_M), f64::from(MAX_DISTANCE_M));
    if !(lo..=hi).contains(&c.distance_m) {
        return Err(format!(
            "distance_m must be in [{lo}, {hi}] m, got {}",
            c.distance_m
        ));
    }
    let pitch = f64::from(MAX_PITCH_RAD);
    if c.pitch_rad.abs() > pitch {
        return Err(format!(
            "pitch_rad must be within +-{pitch} rad, got {}",
            c.pitch_rad
        ));
    }
    if c.target.iter().any(|v| v.abs() > CAMERA_TARGET_MAX_M) || c.yaw_rad.abs() > 1e6 {
        return Err(format!(
            "the target must be within {CAMERA_TARGET_MAX_M} m of the lab, and yaw a plain angle"
        ));
    }
    let mut camera = Camera::home(0.0);
    camera.yaw_rad = c.yaw_rad as f32;
    camera.pitch_rad = c.pitch_rad as f32;
    camera.distance_m = c.distance_m as f32;
    camera.target = [c.target[0] as f32, c.target[1] as f32, c.target[2] as f32].into();
    Ok(camera)
}

/// Replaces the page's lab, script and settings with `state`'s, at rest at t = 0, and says
/// what was refused or ignored (see the module's doc).
pub fn restore(page: &mut Page, state: &LinkState, hide_solution: bool) -> Restored {
    let mut restored = Restored::default();
    let mut lab = fresh_lab(state, &mut restored);
    let cells = link_cells(state, &mut restored);
    if state.id.on {
        // ID reads wn and the set point when it goes on: first the values in force, then
        // the cells as the student left them (typed, maybe not yet read by Change Ref).
        let wn = state
            .id
            .wn
            .map(|wn| crate::shell::ids::JOINTS.into_iter().map(Cell::Wn).zip(wn));
        let mut in_force: Vec<(Cell, f64)> = cells
            .iter()
            .copied()
            .filter(|(c, _)| matches!(c, Cell::Wn(_) | Cell::SetPoint(_)))
            .collect();
        if let Some(wn) = wn {
            in_force.retain(|(c, _)| !matches!(c, Cell::Wn(_)));
            in_force.extend(wn);
        }
        if let Some(p) = state.id.setpoint {
            in_force.retain(|(c, _)| !matches!(c, Cell::SetPoint(_)));
            in_force.extend(
                crate::shell::ids::AXES
                    .into_iter()
                    .map(Cell::SetPoint)
                    .zip(p),
            );
        }
        type_cells(&mut lab, &in_force, &mut restored);
        restored.take(lab.press(Button::IdToggle));
    }
    type_cells(&mut lab, &cells, &mut restored);

    page.lab = lab;
    page.script = Scripted::default();
    page.stopped = None;
    page.notice = None;
    page.pending_s = 0.0;
    if let Some(text) = &state.script.applied {
        if let Err(e) = page.apply_script(text) {
            restored.refuse("script", e.to_string());
        }
    }
    restored.editor_text = state.script.text.clone();

    let p = &state.page;
    if p.speed.is_finite() && (SPEED_RANGE.0..=SPEED_RANGE.1).contains(&p.speed) {
        page.set_speed(p.speed);
    } else {
        restored.refuse(
            "speed",
            format!(
                "the speed must be in [{}, {}] x real time, got {}",
                SPEED_RANGE.0, SPEED_RANGE.1, p.speed
            ),
        );
    }
    page.running = p.running;
    page.dh_frames = p.dh_frames;
    if let Some(hex) = &p.pen_color {
        match parse_color(hex) {
            Some(rgb) => page.lab.set_pen_color(rgb),
            None => restored.refuse("pen-color", format!("{hex:?} is not a colour #rrggbb")),
        }
    }
    let home = Camera::home(page.lab.rot_up_rad() as f32);
    let camera = match state.camera.as_ref().map(camera_of) {
        Some(Ok(c)) => c,
        Some(Err(message)) => {
            restored.refuse("camera", message);
            home
        }
        None => home,
    };
    page.camera = camera;
    page.camera_request = Some(camera);
    if let Some(step) = state.guide_step {
        let set = match step.checked_sub(1) {
            Some(n) => page.guide.set_step(n),
            None => Err(String::from("the guide's steps count from 1, got 0")),
        };
        if let Err(message) = set {
            restored.refuse("guide", message);
        }
    }
    // The ghost starts from the restored lab, as one chosen in the menu would.
    let ghost = match state
        .compare_with
        .as_ref()
        .map(|c| ghost_of(c, hide_solution))
    {
        Some(Ok(controller)) => Some(controller),
        Some(Err(message)) => {
            restored.refuse("compare-with", message);
            None
        }
        None => None,
    };
    page.ghost.choose(ghost, &page.lab);
    page.invalidate();
    restored
}

/// The refusals by control id, for marking the cells (the last one of an id wins).
pub fn refused_by_id(restored: &Restored) -> BTreeMap<&str, &str> {
    restored
        .refused
        .iter()
        .map(|e| (e.cell.as_str(), e.message.as_str()))
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
#[path = "restore_tests.rs"]
mod tests;
