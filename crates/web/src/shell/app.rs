//! Start-up and the page's handle: [`mount`] binds the sheet, the page's controls and
//! `window.idlab` to a new lab (no GPU needed); [`App::start`] adds the 3D view when the browser
//! can draw it (or says why not) and the frame loop; dropping the [`App`] (or [`destroy`]) stops
//! the loop and removes every listener.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use web_sys::Document;

use crate::browser::dom::{self, Listeners};
use crate::charts::panel::{Charts, SharedCharts};
use crate::equations::panel::Equations;
use crate::link::share;
use crate::shell::ids::{Control, Output, Region};
use crate::shell::page::Page;
use crate::shell::runner::{FrameLoop, Runner};
use crate::shell::{api, panic};
use crate::view::gpu::{self, Backend, Want};
use crate::view::input;
use crate::view::scene::Scene;
use crate::view::surface::View;
use crate::{ghost, guide, script, sheet};

/// The page's lab without its view: the page state, the bound sheet and controls, and
/// `window.idlab`.
pub struct Mounted {
    /// The lab and its clock.
    pub page: Rc<RefCell<Page>>,
    /// The charts (loading their bundle, drawn, or saying why not).
    pub charts: SharedCharts,
    /// The "Equations" panel (its numbers on a timer of their own).
    pub equations: Equations,
    listeners: Listeners,
}

/// Binds the sheet and the page's controls in `document` to a new lab and installs
/// `window.idlab` (no GPU needed).
pub fn mount(document: &Document) -> Result<Mounted, String> {
    let page = Rc::new(RefCell::new(Page::new()));
    let mut listeners = Listeners::default();
    let charts = Charts::start(document, &page.borrow().lab);
    sheet::panel::bind(document, &page, &mut listeners)?;
    sheet::controls::bind(document, &page, &charts, &mut listeners)?;
    script::panel::bind(document, &page, &mut listeners)?;
    guide::panel::bind(document, &page, &mut listeners)?;
    ghost::panel::bind(document, &page, &mut listeners)?;
    // A link in the address is restored here, before the view and its first frame.
    share::bind(document, &page, &mut listeners)?;
    api::install(page.clone())?;
    let equations = Equations::start(document, &page)?;
    Ok(Mounted {
        page,
        charts,
        equations,
        listeners,
    })
}

/// The running page. Dropping it (or [`App::destroy`]) stops the frame loop and removes every
/// listener.
#[wasm_bindgen]
pub struct App {
    page: Rc<RefCell<Page>>,
    runner: Rc<RefCell<Runner>>,
    frame_loop: Option<FrameLoop>,
    listeners: Option<Listeners>,
    equations: Option<Equations>,
}

/// Says which backend draws the view (or "none") in `#backend` and `<body data-backend>`.
fn show_backend(document: &Document, label: &str) {
    dom::set_text(document, Output::Backend, label);
    if let Some(body) = document.body() {
        dom::set_attribute(&body, "data-backend", Some(label));
    }
}

impl App {
    /// Starts the frame loop on a mounted lab, with the 3D view on `#view` if the browser
    /// draws with `want`; without it the sheet and charts run and the banner says why.
    pub async fn start(mounted: Mounted, document: &Document, want: Want) -> App {
        let Mounted {
            page,
            charts,
            equations,
            mut listeners,
        } = mounted;
        let view = match dom::canvas(document, Region::View) {
            Ok(canvas) => {
                let scene = {
                    let session = page.borrow();
                    let session = session.lab.session();
                    Scene::new(session.plant().clone(), session.q())
                };
                let started = View::start(canvas, want, scene).await;
                started.map_err(|e| format!("{} ({e})", gpu::NO_GPU_MESSAGE))
            }
            Err(e) => Err(format!("The page is incomplete: {e}.")),
        };
        let view = match view {
            Ok(view) => {
                show_backend(document, view.backend().label());
                Some(view)
            }
            Err(message) => {
                show_backend(document, "none");
                panic::show_error(&format!("{message} The sheet and charts still run."));
                None
            }
        };
        let runner = Rc::new(RefCell::new(Runner::new(
            page.clone(),
            document.clone(),
            view,
            charts,
        )));
        if let Err(e) = bind_view(document, &runner, &mut listeners) {
            panic::show_error(&format!("The 3D view takes no input: {e}."));
        }
        let frame_loop = FrameLoop::start(Rc::downgrade(&runner));
        App {
            page,
            runner,
            frame_loop: Some(frame_loop),
            listeners: Some(listeners),
            equations: Some(equations),
        }
    }

    /// The API drawing the view, if there is one.
    pub fn backend(&self) -> Option<Backend> {
        self.runner.borrow().view().map(View::backend)
    }

    /// The lab and its clock.
    pub fn page(&self) -> &Rc<RefCell<Page>> {
        &self.page
    }

    /// Where the centre of scene body `body` appears on the canvas, in CSS px, as last drawn
    /// (for tests that point at a link).
    #[cfg(test)]
    pub(crate) fn body_pixel_css(&self, body: usize) -> Option<[f32; 2]> {
        let runner = self.runner.borrow();
        let view = runner.view()?;
        let frame = view.scene.frame();
        let centre = idlab_render::pose_origin(&frame.bodies.get(body)?.pose);
        let px = frame.project(&centre, view.viewport())?;
        let dpr = dom::device_pixel_ratio() as f32;
        Some([px[0] / dpr, px[1] / dpr])
    }

    /// How many coordinate frames the view drew last (for the DH frames checkbox's test).
    #[cfg(test)]
    pub(crate) fn axes_drawn(&self) -> Option<usize> {
        Some(self.runner.borrow().view()?.scene.frame().axes.len())
    }
}

/// The canvas's pointer and wheel input and the view's Reset button, on the runner (the host
/// of the camera and the drag). Nothing to bind without a view.
fn bind_view(
    document: &Document,
    runner: &Rc<RefCell<Runner>>,
    listeners: &mut Listeners,
) -> Result<(), String> {
    if runner.borrow().view().is_none() {
        return Ok(());
    }
    let canvas = dom::canvas(document, Region::View)?;
    input::camera_controls(&canvas, Rc::downgrade(runner), listeners)?;
    let weak = Rc::downgrade(runner);
    listeners.on(document, Control::ViewReset, "click", move |_| {
        if let Some(runner) = weak.upgrade() {
            input::CameraHost::reset_camera(&mut *runner.borrow_mut());
        }
    })
}

#[wasm_bindgen]
impl App {
    /// "WebGPU", "WebGL2", or "none" without a view.
    #[wasm_bindgen(js_name = backendName)]
    pub fn backend_name(&self) -> String {
        self.backend().map_or("none", Backend::label).to_string()
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> f64 {
        self.runner.borrow().view().map_or(0, View::presented) as f64
    }

    /// Stops the frame loop and removes every listener.
    pub fn destroy(&mut self) {
        self.frame_loop = None;
        self.listeners = None;
        self.equations = None;
    }
}

impl Drop for App {
    fn drop(&mut self) {
        self.destroy();
    }
}

thread_local! {
    /// The page's app, kept alive for the page's life (until [`destroy`]).
    static APP: RefCell<Option<App>> = const { RefCell::new(None) };
}

/// Page start-up: mounts the sheet, then starts the view and the loop, or says why it cannot.
pub async fn run() {
    let Some(document) = dom::document() else {
        return;
    };
    let mounted = match mount(&document) {
        Ok(m) => m,
        Err(e) => {
            panic::show_error(&format!("The page is incomplete: {e}."));
            return;
        }
    };
    let search = dom::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let app = App::start(mounted, &document, Want::from_query(&search)).await;
    APP.with(|cell| *cell.borrow_mut() = Some(app));
}

/// Stops the page's lab (for instructors' scripts and tests).
#[wasm_bindgen]
pub fn destroy() {
    // Taken out first, so that the app drops after the borrow ends.
    let app = APP.with(|cell| cell.borrow_mut().take());
    drop(app);
}
