//! Input on the canvas: drag a link to push it through a spring (SimTwo's body drag), drag
//! elsewhere or Ctrl-drag to orbit, right- or shift-drag to pan, wheel or pinch to zoom,
//! double-click to reset the view. The listeners go into the caller's [`Listeners`].

use std::cell::RefCell;
use std::rc::{Rc, Weak};

use idlab_render::{Camera, Viewport};
use wasm_bindgen::JsCast;
use web_sys::{EventTarget, HtmlCanvasElement, PointerEvent, WheelEvent};

use crate::browser::dom::{self, Listeners};

/// Zoom per wheel pixel (the distance scales by exp(delta * this)).
const WHEEL_ZOOM_PER_PX: f64 = 0.0015;

/// The pointers down on the canvas and what a drag does.
#[derive(Debug, Default)]
struct Gesture {
    /// (pointer id, last x, last y) in CSS px.
    pointers: Vec<(i32, f64, f64)>,
    /// The drag pans instead of orbiting.
    pan: bool,
    /// The drag holds a link (the host applies the spring).
    holding: bool,
}

impl Gesture {
    fn centre_and_spread(&self) -> Option<(f64, f64, f64)> {
        match self.pointers.as_slice() {
            [(_, ax, ay), (_, bx, by), ..] => Some((
                0.5 * (ax + bx),
                0.5 * (ay + by),
                ((ax - bx).powi(2) + (ay - by).powi(2)).sqrt(),
            )),
            _ => None,
        }
    }
}

/// What the handlers need: the camera to move, the canvas's size in physical px, and the
/// drag.
pub trait CameraHost {
    /// The camera to steer and the drawable's size; None while there is no view.
    fn camera(&mut self) -> Option<(&mut Camera, Viewport)>;
    /// The camera back to its home view for the current orientation.
    fn reset_camera(&mut self);
    /// Grabs the body under `pixel` (physical px); false if there is none to hold.
    fn grab(&mut self, pixel: [f32; 2]) -> bool;
    /// Moves the held body's spring end under `pixel`.
    fn drag_to(&mut self, pixel: [f32; 2]);
    /// Lets the held body go.
    fn release(&mut self);
}

/// Wires orbit, pan, zoom, reset and the drag on `canvas` to the host.
pub fn camera_controls<H: CameraHost + 'static>(
    canvas: &HtmlCanvasElement,
    host: Weak<RefCell<H>>,
    listeners: &mut Listeners,
) -> Result<(), String> {
    let gesture = Rc::new(RefCell::new(Gesture::default()));
    let target: &EventTarget = canvas.as_ref();
    let dpr = dom::device_pixel_ratio;

    {
        let gesture = gesture.clone();
        let canvas = canvas.clone();
        let host = host.clone();
        listeners.add(target, "pointerdown", move |e| {
            let Some(e) = e.dyn_ref::<PointerEvent>() else {
                return;
            };
            // A synthetic pointer (a test's) cannot be captured; the drag works without.
            canvas.set_pointer_capture(e.pointer_id()).ok();
            let mut g = gesture.borrow_mut();
            g.pointers.retain(|p| p.0 != e.pointer_id());
            let (x, y) = (f64::from(e.offset_x()), f64::from(e.offset_y()));
            g.pointers.push((e.pointer_id(), x, y));
            g.pan = e.button() == 2 || e.shift_key();
            // A plain one-pointer drag on a link pushes it; Ctrl-drag always orbits.
            g.holding = false;
            if g.pointers.len() == 1 && e.button() == 0 && !e.shift_key() && !e.ctrl_key() {
                if let Some(host) = host.upgrade() {
                    let k = dpr();
                    g.holding = host.borrow_mut().grab([(x * k) as f32, (y * k) as f32]);
                }
            }
            e.prevent_default();
        })?;
    }
    {
        let gesture = gesture.clone();
        let host = host.clone();
        listeners.add(target, "pointermove", move |e| {
            let Some(e) = e.dyn_ref::<PointerEvent>() else {
                return;
            };
            let Some(host) = host.upgrade() else { return };
            let mut g = gesture.borrow_mut();
            let before = g.centre_and_spread();
            let Some(i) = g.pointers.iter().position(|p| p.0 == e.pointer_id()) else {
                return;
            };
            let (x, y) = (f64::from(e.offset_x()), f64::from(e.offset_y()));
            let (dx, dy) = (x - g.pointers[i].1, y - g.pointers[i].2);
            g.pointers[i] = (e.pointer_id(), x, y);
            let mut h = host.borrow_mut();
            let k = dpr();
            if g.holding {
                h.drag_to([(x * k) as f32, (y * k) as f32]);
                return;
            }
            let Some((camera, viewport)) = h.camera() else {
                return;
            };
            match (before, g.centre_and_spread()) {
                // Two fingers: pinch zooms, the midpoint pans.
                (Some((cx0, cy0, s0)), Some((cx1, cy1, s1))) => {
                    if s1 > 1.0 && s0 > 1.0 {
                        camera.zoom((s0 / s1) as f32);
                    }
                    camera.pan(((cx1 - cx0) * k) as f32, ((cy1 - cy0) * k) as f32, viewport);
                }
                _ if g.pan => camera.pan((dx * k) as f32, (dy * k) as f32, viewport),
                _ => camera.orbit(dx as f32, dy as f32),
            }
        })?;
    }
    for event in ["pointerup", "pointercancel"] {
        let gesture = gesture.clone();
        let host = host.clone();
        listeners.add(target, event, move |e| {
            let Some(e) = e.dyn_ref::<PointerEvent>() else {
                return;
            };
            let mut g = gesture.borrow_mut();
            g.pointers.retain(|p| p.0 != e.pointer_id());
            if g.holding {
                g.holding = false;
                if let Some(host) = host.upgrade() {
                    host.borrow_mut().release();
                }
            }
        })?;
    }
    {
        let host = host.clone();
        listeners.add(target, "wheel", move |e| {
            let Some(e) = e.dyn_ref::<WheelEvent>() else {
                return;
            };
            e.prevent_default();
            // Lines and pages count as 16 and 400 px.
            let scale = match e.delta_mode() {
                1 => 16.0,
                2 => 400.0,
                _ => 1.0,
            };
            if let Some(host) = host.upgrade() {
                let factor = (e.delta_y() * scale * WHEEL_ZOOM_PER_PX).exp();
                if let Some((camera, _)) = host.borrow_mut().camera() {
                    camera.zoom(factor as f32);
                }
            }
        })?;
    }
    {
        let host = host.clone();
        listeners.add(target, "dblclick", move |_| {
            if let Some(host) = host.upgrade() {
                host.borrow_mut().reset_camera();
            }
        })?;
    }
    listeners.add(target, "contextmenu", |e| e.prevent_default())
}
