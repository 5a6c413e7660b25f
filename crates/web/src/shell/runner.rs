//! The page's one frame loop (eframe's `AppRunner`): each animation frame runs [`Runner::logic`]
//! (the clock, the sheet, the charts at most every [`CHART_INTERVAL_MS`]) and then, if there is
//! a 3D view, paints it. Without a GPU the same loop runs with no view. The runner is also the
//! camera's and the drag's host for the canvas's input.

use std::cell::RefCell;
use std::rc::{Rc, Weak};

use idlab_render::{Camera, Viewport};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::Document;

use crate::browser::dom;
use crate::charts::panel::SharedCharts;
use crate::charts::throttle::Throttle;
use crate::ghost;
use crate::script;
use crate::shell::announce;
use crate::shell::ids::Output;
use crate::shell::outputs;
use crate::shell::page::Page;
use crate::view::drag::Grab;
use crate::view::input::CameraHost;
use crate::view::surface::View;

/// Charts redraw at most this often, ms.
pub const CHART_INTERVAL_MS: f64 = 100.0;

/// Main-thread time a frame gives the applied script's grade, ms (a grade takes about a
/// second of it: some 60 frames).
const GRADE_MS_PER_FRAME: f64 = 8.0;

/// What one animation frame works on.
pub struct Runner {
    page: Rc<RefCell<Page>>,
    document: Document,
    view: Option<View>,
    held: Option<Grab>,
    last_ms: Option<f64>,
    charts: SharedCharts,
    chart_throttle: Throttle,
    /// The page as the announcer last saw it (None before the first look).
    observed: Option<announce::Observed>,
}

impl Runner {
    /// A runner of `page` in `document`, drawing into `view` if there is one, and `charts`.
    pub fn new(
        page: Rc<RefCell<Page>>,
        document: Document,
        view: Option<View>,
        charts: SharedCharts,
    ) -> Runner {
        Runner {
            page,
            document,
            view,
            held: None,
            last_ms: None,
            charts,
            chart_throttle: Throttle::new(CHART_INTERVAL_MS),
            observed: None,
        }
    }

    /// The 3D view, if the page has one.
    pub fn view(&self) -> Option<&View> {
        self.view.as_ref()
    }

    /// One animation frame at `now_ms` (the frame's timestamp): logic, then paint; its
    /// main-thread time goes into the page's [`crate::shell::frames::FrameHistory`].
    pub fn frame(&mut self, now_ms: f64) {
        let start = dom::now_ms();
        self.logic(now_ms);
        let mut page = self.page.borrow_mut();
        if let Some(view) = &mut self.view {
            view.scene.show_dh_frames = page.dh_frames;
            view.scene.ghost.sync(&page.ghost);
            // A camera a link asked for; otherwise the page keeps the view's (for links).
            if let Some(camera) = page.camera_request.take() {
                view.scene.camera = camera;
            }
            page.camera = view.scene.camera;
            view.paint(&page.lab);
        }
        page.frames.on_frame(dom::now_ms() - start);
    }

    /// Advances the clock by the time since the last frame, refreshes the sheet (once per
    /// control period) and redraws the charts (throttled, unless frozen).
    pub fn logic(&mut self, now_ms: f64) {
        let dt_s = self.last_ms.map_or(0.0, |last| (now_ms - last) / 1000.0);
        self.last_ms = Some(now_ms);
        let mut page = self.page.borrow_mut();
        page.tick(dt_s, dom::now_ms);
        page.grade.advance(GRADE_MS_PER_FRAME, dom::now_ms);
        outputs::refresh(&self.document, &mut page);
        script::panel::show(&self.document, &page);
        crate::guide::panel::show(&self.document, &page);
        if self.chart_throttle.due(now_ms) {
            // What changed since the last look, for the screen reader's live region.
            let now = announce::observe(&page);
            if let Some(before) = &self.observed {
                let said = announce::announcements(before, &now);
                if !said.is_empty() {
                    dom::set_text(&self.document, Output::Announce, &said.join(" "));
                }
            }
            self.observed = Some(now);
            ghost::panel::show(&self.document, &page);
            if !page.charts_frozen {
                self.charts.borrow_mut().update(&page.lab, &page.ghost);
            }
        }
    }
}

impl CameraHost for Runner {
    fn camera(&mut self) -> Option<(&mut Camera, Viewport)> {
        let view = self.view.as_mut()?;
        let viewport = view.viewport();
        Some((&mut view.scene.camera, viewport))
    }

    fn reset_camera(&mut self) {
        if let Some(view) = &mut self.view {
            let rot_up = view.scene.rot_up_rad;
            view.scene.camera.reset(rot_up);
        }
    }

    fn grab(&mut self, pixel: [f32; 2]) -> bool {
        let Some(view) = &self.view else {
            return false;
        };
        self.held = Grab::at(&view.scene, pixel, view.viewport());
        self.held.is_some()
    }

    fn drag_to(&mut self, pixel: [f32; 2]) {
        let (Some(view), Some(held)) = (&self.view, &self.held) else {
            return;
        };
        if let Some(target) = held.target(&view.scene, pixel, view.viewport()) {
            let force = held.spring(target);
            self.page
                .borrow_mut()
                .lab
                .session_mut()
                .set_force(Some(force));
        }
    }

    fn release(&mut self) {
        self.held = None;
        self.page.borrow_mut().lab.session_mut().set_force(None);
    }
}

/// The animation-frame request: the closure the browser calls and the pending request's id.
struct Request {
    closure: Option<Closure<dyn FnMut(f64)>>,
    id: Option<i32>,
}

/// Calls [`Runner::frame`] on every animation frame until dropped.
pub struct FrameLoop {
    request: Rc<RefCell<Request>>,
}

fn request_frame(closure: &Closure<dyn FnMut(f64)>) -> Option<i32> {
    let window = dom::window()?;
    match window.request_animation_frame(closure.as_ref().unchecked_ref()) {
        Ok(id) => Some(id),
        Err(e) => {
            dom::warn("cannot request an animation frame", &e);
            None
        }
    }
}

impl FrameLoop {
    /// Starts the loop; it stops when dropped or when the runner is gone.
    pub fn start(runner: Weak<RefCell<Runner>>) -> FrameLoop {
        let request = Rc::new(RefCell::new(Request {
            closure: None,
            id: None,
        }));
        let weak_request = Rc::downgrade(&request);
        let closure = Closure::<dyn FnMut(f64)>::new(move |t_ms: f64| {
            let Some(runner) = runner.upgrade() else {
                return;
            };
            runner.borrow_mut().frame(t_ms);
            if let Some(request) = weak_request.upgrade() {
                let mut r = request.borrow_mut();
                r.id = r.closure.as_ref().and_then(request_frame);
            }
        });
        {
            let mut r = request.borrow_mut();
            r.id = request_frame(&closure);
            r.closure = Some(closure);
        }
        FrameLoop { request }
    }
}

impl Drop for FrameLoop {
    fn drop(&mut self) {
        let mut r = self.request.borrow_mut();
        if let (Some(id), Some(window)) = (r.id.take(), dom::window()) {
            if let Err(e) = window.cancel_animation_frame(id) {
                dom::warn("cannot cancel the animation frame", &e);
            }
        }
        r.closure = None;
    }
}
