//! Input on the canvas: drag a link to push it through a spring (SimTwo's body drag), drag
//! elsewhere or Ctrl-drag to orbit, right- or shift-drag to pan, wheel or pinch to zoom,
//! double-click to reset the view. Listeners are owned by [`Listeners`] and removed when it
//! drops.

use std::cell::RefCell;
use std::rc::Rc;

use idlab_render::{Camera, Viewport};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{AddEventListenerOptions, EventTarget, HtmlCanvasElement, PointerEvent, WheelEvent};

/// Zoom per wheel pixel (the distance scales by exp(delta * this)).
const WHEEL_ZOOM_PER_PX: f64 = 0.0015;

/// One registered listener: where, for which event, and the closure JS calls.
type Registration = (
    EventTarget,
    &'static str,
    Closure<dyn FnMut(web_sys::Event)>,
);

/// Event listeners registered on one target; removed from it on drop.
#[derive(Default)]
pub struct Listeners {
    registered: Vec<Registration>,
}

impl Listeners {
    /// Adds `handler` for `event` on `target` (not passive, so it may prevent defaults).
    pub fn add(
        &mut self,
        target: &EventTarget,
        event: &'static str,
        handler: impl FnMut(web_sys::Event) + 'static,
    ) {
        let closure = Closure::<dyn FnMut(web_sys::Event)>::new(handler);
        let options = AddEventListenerOptions::new();
        options.set_passive(false);
        let _ = target.add_event_listener_with_callback_and_add_event_listener_options(
            event,
            closure.as_ref().unchecked_ref(),
            &options,
        );
        self.registered.push((target.clone(), event, closure));
    }
}

impl Drop for Listeners {
    fn drop(&mut self) {
        for (target, event, closure) in self.registered.drain(..) {
            let _ =
                target.remove_event_listener_with_callback(event, closure.as_ref().unchecked_ref());
        }
    }
}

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

/// What the handlers need: the camera to move and the canvas's size in physical px.
pub trait CameraHost {
    /// The camera to steer.
    fn camera(&mut self) -> &mut Camera;
    /// The drawable's size, px.
    fn viewport(&self) -> Viewport;
    /// The orientation angle, for the reset view.
    fn rot_up_rad(&self) -> f32;
    /// Grabs the body under `pixel` (physical px); false if there is none to hold.
    fn grab(&mut self, _pixel: [f32; 2]) -> bool {
        false
    }
    /// Moves the held body's spring end under `pixel`.
    fn drag_to(&mut self, _pixel: [f32; 2]) {}
    /// Lets the held body go.
    fn release(&mut self) {}
}

/// Wires orbit, pan, zoom and reset on `canvas` to the host's camera.
pub fn camera_controls<H: CameraHost + 'static>(
    canvas: &HtmlCanvasElement,
    host: std::rc::Weak<RefCell<H>>,
) -> Listeners {
    let mut listeners = Listeners::default();
    let gesture = Rc::new(RefCell::new(Gesture::default()));
    let target: &EventTarget = canvas.as_ref();
    let dpr = || web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());

    {
        let gesture = gesture.clone();
        let canvas = canvas.clone();
        let host = host.clone();
        listeners.add(target, "pointerdown", move |e| {
            let Some(e) = e.dyn_ref::<PointerEvent>() else {
                return;
            };
            let _ = canvas.set_pointer_capture(e.pointer_id());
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
        });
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
            let viewport = h.viewport();
            let k = dpr();
            if g.holding {
                h.drag_to([(x * k) as f32, (y * k) as f32]);
                return;
            }
            match (before, g.centre_and_spread()) {
                // Two fingers: pinch zooms, the midpoint pans.
                (Some((cx0, cy0, s0)), Some((cx1, cy1, s1))) => {
                    if s1 > 1.0 && s0 > 1.0 {
                        h.camera().zoom((s0 / s1) as f32);
                    }
                    h.camera()
                        .pan(((cx1 - cx0) * k) as f32, ((cy1 - cy0) * k) as f32, viewport);
                }
                _ if g.pan => h.camera().pan((dx * k) as f32, (dy * k) as f32, viewport),
                _ => h.camera().orbit(dx as f32, dy as f32),
            }
        });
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
        });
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
                host.borrow_mut().camera().zoom(factor as f32);
            }
        });
    }
    {
        let host = host.clone();
        listeners.add(target, "dblclick", move |_| {
            if let Some(host) = host.upgrade() {
                let mut h = host.borrow_mut();
                let rot_up = h.rot_up_rad();
                h.camera().reset(rot_up);
            }
        });
    }
    listeners.add(target, "contextmenu", |e| e.prevent_default());
    listeners
}
