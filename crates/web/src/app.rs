//! The page's handle: mounts the sheet and the script API on the lab, starts the GPU on the
//! canvas, owns the animation loop (fixed-step physics with a capped accumulator), stops on
//! destroy. Without a GPU the sheet still runs; the view says what it needs.

use std::cell::RefCell;
use std::rc::{Rc, Weak};

use idlab_core::sim::{ForceKind, PointForce};
use idlab_core::Orientation;
use idlab_render::{wgpu, Camera, Renderer, TracePoint, Viewport};
use nalgebra::{Point3, Vector3};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, HtmlCanvasElement};

use crate::gpu::{self, Backend, Gpu, Want};
use crate::input::{self, CameraHost, Listeners};
use crate::scene::{self, Scene};
use crate::sheet::{self, Sheet};
use crate::state::PageState;

/// Stiffness of the mouse-drag spring, N/m (SimTwo drags bodies through a soft spring).
pub const DRAG_STIFFNESS_N_PER_M: f64 = 30.0;
/// Damping of the mouse-drag spring, N s/m.
pub const DRAG_DAMPING_N_S_PER_M: f64 = 1.0;
/// Charts redraw at most this often, ms.
const CHART_INTERVAL_MS: f64 = 100.0;

/// Id of the 3D view's canvas.
pub const CANVAS_ID: &str = "view";
/// Id of the button that puts the camera back to its home view.
pub const VIEW_RESET_ID: &str = "view-reset";
/// Id of the element that shows the backend in use.
pub const BACKEND_ID: &str = "backend";

/// A link held by the mouse: which, where on it (in its frame), and the plane the cursor moves
/// the spring's end in (through the grabbed point, facing the camera; lab frame).
struct Drag {
    link: usize,
    point_local: Vector3<f64>,
    plane_point: Point3<f32>,
    plane_normal: Vector3<f32>,
}

struct State {
    page: Rc<RefCell<PageState>>,
    document: Document,
    drag: Option<Drag>,
    trace_synced: u64,
    trace_clears: u64,
    last_ms: Option<f64>,
    last_chart_ms: f64,
    gpu: Gpu,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    scene: Scene,
    canvas: HtmlCanvasElement,
    max_dim: u32,
    configured: bool,
    frames: u64,
    raf: Option<Closure<dyn FnMut(f64)>>,
    raf_id: Option<i32>,
}

impl CameraHost for State {
    fn camera(&mut self) -> &mut Camera {
        &mut self.scene.camera
    }

    fn viewport(&self) -> Viewport {
        self.renderer.viewport()
    }

    fn rot_up_rad(&self) -> f32 {
        self.scene.rot_up_rad
    }

    fn grab(&mut self, pixel: [f32; 2]) -> bool {
        let viewport = self.renderer.viewport();
        let Some(hit) = self.scene.frame().pick(pixel, viewport) else {
            return false;
        };
        let link = match hit.body {
            scene::LINK1 => 0,
            scene::LINK2 => 1,
            scene::PEN => 2,
            _ => return false,
        };
        // The grabbed point in the link's own frame (frame link + 1, at its distal joint).
        let ws = self.scene.workspace();
        let p = hit.point_lab.coords.cast::<f64>();
        let point_local = ws.rot[link + 1].transpose() * (p - ws.pos[link + 1]);
        let lab_from_world = self.scene.frame().world_from_lab().transpose();
        let normal = lab_from_world.transform_vector(&self.scene.camera.back());
        self.drag = Some(Drag {
            link,
            point_local,
            plane_point: hit.point_lab,
            plane_normal: normal,
        });
        true
    }

    fn drag_to(&mut self, pixel: [f32; 2]) {
        let Some(drag) = &self.drag else { return };
        let viewport = self.renderer.viewport();
        let Some((origin_w, dir_w)) = self.scene.camera.ray(pixel, viewport) else {
            return;
        };
        let lab_from_world = self.scene.frame().world_from_lab().transpose();
        let origin = lab_from_world.transform_point(&origin_w);
        let dir = lab_from_world.transform_vector(&dir_w);
        let denom = dir.dot(&drag.plane_normal);
        if denom.abs() < 1e-6 {
            return;
        }
        let t = (drag.plane_point - origin).dot(&drag.plane_normal) / denom;
        let target = (origin + dir * t).coords.cast::<f64>();
        let force = PointForce {
            link: drag.link,
            point: drag.point_local,
            kind: ForceKind::Spring {
                target,
                stiffness: DRAG_STIFFNESS_N_PER_M,
                damping: DRAG_DAMPING_N_S_PER_M,
            },
        };
        self.page
            .borrow_mut()
            .lab
            .session_mut()
            .set_force(Some(force));
    }

    fn release(&mut self) {
        self.drag = None;
        self.page.borrow_mut().lab.session_mut().set_force(None);
    }
}

impl State {
    /// The canvas's drawing-buffer size: its CSS size times the device pixel ratio, capped at
    /// the device's texture limit.
    fn wanted_size(&self) -> (u32, u32) {
        let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
        let css_w = self.canvas.client_width().max(1) as f64;
        let css_h = self.canvas.client_height().max(1) as f64;
        let w = ((css_w * dpr).round() as u32).clamp(1, self.max_dim);
        let h = ((css_h * dpr).round() as u32).clamp(1, self.max_dim);
        (w, h)
    }

    /// One animation frame: advance the clock, refresh the sheet and charts, draw the view.
    fn frame(&mut self, now_ms: f64) {
        let start = now();
        let dt_s = self.last_ms.map_or(0.0, |last| (now_ms - last) / 1000.0);
        self.last_ms = Some(now_ms);
        {
            let page_rc = self.page.clone();
            let mut page = page_rc.borrow_mut();
            page.tick(dt_s, now);
            sheet::refresh(&self.document, &mut page);
            if !page.charts_frozen && now_ms - self.last_chart_ms >= CHART_INTERVAL_MS {
                self.last_chart_ms = now_ms;
                crate::charts::draw_all(&self.document, page.lab.session().log());
            }
            self.sync_scene(&page);
        }
        self.draw();
        let mut page = self.page.borrow_mut();
        page.frames += 1;
        page.frame_ms += now() - start;
    }

    /// Poses the bodies from the plant's joints, turns the scene with the orientation and
    /// appends new trace points (rewriting the trace when it was cleared or trimmed).
    fn sync_scene(&mut self, page: &PageState) {
        let session = page.lab.session();
        let rgb = session.pen_color();
        self.scene.pen_color = [
            f32::from(rgb[0]) / 255.0,
            f32::from(rgb[1]) / 255.0,
            f32::from(rgb[2]) / 255.0,
            1.0,
        ];
        self.scene.set_pose(session.q());
        self.scene.rot_up_rad = match page.lab.orientation() {
            Orientation::Horizontal => 0.0,
            Orientation::Vertical => core::f32::consts::FRAC_PI_2,
        };
        let trace = session.trace();
        let added = session.trace_added();
        let new = ((added - self.trace_synced) as usize).min(trace.len());
        let to_point = |p: &idlab_core::sim::TracePoint| TracePoint {
            x: p.x_m as f32,
            y: p.y_m as f32,
            rgb: p.color.map(|c| f32::from(c) / 255.0),
        };
        let cap = session.config().trace_capacity;
        if session.trace_clears() != self.trace_clears || self.scene.trace.len() > cap + cap / 4 {
            // Cleared, or grown well past what the session keeps: start again from its points.
            self.scene.trace.clear();
            self.scene.trace.extend(trace.iter().map(to_point));
            self.scene.trace_generation += 1;
            self.trace_clears = session.trace_clears();
        } else if new > 0 {
            self.scene
                .trace
                .extend(trace.iter().skip(trace.len() - new).map(to_point));
        }
        self.trace_synced = added;
    }

    fn draw(&mut self) {
        let (w, h) = self.wanted_size();
        if !self.configured || (w, h) != (self.config.width, self.config.height) {
            self.configure(w, h);
        }
        let texture = match self.gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.configure(w, h);
                return;
            }
            _ => return,
        };
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        self.renderer.render(&view, &self.scene.frame());
        self.gpu.queue.present(texture);
        self.frames += 1;
        if self.frames == 1 {
            mark_first_frame();
        }
    }

    fn configure(&mut self, w: u32, h: u32) {
        self.canvas.set_width(w);
        self.canvas.set_height(h);
        self.config.width = w;
        self.config.height = h;
        self.gpu.surface.configure(&self.gpu.device, &self.config);
        self.configured = true;
        self.renderer.resize(w, h);
    }
}

/// Records on `<body data-first-frame-ms>` when the first frame was drawn (ms since
/// navigation), for the start-up budget.
fn mark_first_frame() {
    let Some(window) = web_sys::window() else {
        return;
    };
    let ms = window.performance().map_or(0.0, |p| p.now());
    if let Some(body) = window.document().and_then(|d| d.body()) {
        let _ = body.set_attribute("data-first-frame-ms", &format!("{ms:.0}"));
    }
}

/// The running lab. Dropping it (or [`Lab::destroy`]) stops the animation loop.
#[wasm_bindgen]
pub struct Lab {
    state: Rc<RefCell<State>>,
    listeners: Option<Listeners>,
}

impl Lab {
    /// Starts the GPU on `canvas` and the animation loop that drives `page`.
    pub async fn start(
        canvas: HtmlCanvasElement,
        want: Want,
        page: Rc<RefCell<PageState>>,
        document: Document,
    ) -> Result<Lab, String> {
        let gpu = gpu::start(canvas.clone(), want).await?;
        let w = canvas.client_width().max(1) as u32;
        let h = canvas.client_height().max(1) as u32;
        let mut config = gpu
            .surface
            .get_default_config(&gpu.adapter, w, h)
            .ok_or_else(|| "the canvas cannot be used with this adapter".to_string())?;
        config.format = gpu.format;
        let renderer = Renderer::new(&gpu.device, &gpu.queue, gpu.format);
        let (robot, q) = {
            let p = page.borrow();
            (
                p.lab.session().plant().clone(),
                p.lab.session().q().to_vec(),
            )
        };
        let scene = Scene::new(robot, &q);
        let max_dim = gpu.device.limits().max_texture_dimension_2d;
        let state = Rc::new(RefCell::new(State {
            page,
            document,
            drag: None,
            trace_synced: 0,
            trace_clears: 0,
            last_ms: None,
            last_chart_ms: f64::NEG_INFINITY,
            gpu,
            config,
            renderer,
            scene,
            canvas,
            max_dim,
            configured: false,
            frames: 0,
            raf: None,
            raf_id: None,
        }));
        let weak: Weak<RefCell<State>> = Rc::downgrade(&state);
        let tick = Closure::<dyn FnMut(f64)>::new(move |t_ms: f64| {
            let Some(state) = weak.upgrade() else {
                return;
            };
            let mut s = state.borrow_mut();
            s.frame(t_ms);
            s.raf_id = s.raf.as_ref().and_then(request_frame);
        });
        {
            let mut s = state.borrow_mut();
            s.raf_id = request_frame(&tick);
            s.raf = Some(tick);
        }
        let listeners = {
            let (canvas, document) = {
                let s = state.borrow();
                (s.canvas.clone(), s.document.clone())
            };
            let mut listeners = input::camera_controls(&canvas, Rc::downgrade(&state));
            if let Some(button) = document.get_element_by_id(VIEW_RESET_ID) {
                let weak = Rc::downgrade(&state);
                listeners.add(button.as_ref(), "click", move |_| {
                    if let Some(state) = weak.upgrade() {
                        let mut s = state.borrow_mut();
                        let rot_up = s.scene.rot_up_rad;
                        s.scene.camera.reset(rot_up);
                    }
                });
            }
            listeners
        };
        Ok(Lab {
            state,
            listeners: Some(listeners),
        })
    }

    /// Where the centre of scene body `body` appears on the canvas, in CSS px, as last drawn
    /// (for tests that point at a link).
    #[cfg(test)]
    pub(crate) fn body_pixel_css(&self, body: usize) -> Option<[f32; 2]> {
        let s = self.state.borrow();
        let frame = s.scene.frame();
        let centre = idlab_render::pose_origin(&frame.bodies.get(body)?.pose);
        let px = frame.project(&centre, s.renderer.viewport())?;
        let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio()) as f32;
        Some([px[0] / dpr, px[1] / dpr])
    }

    /// The API drawing the view.
    pub fn backend(&self) -> Backend {
        self.state.borrow().gpu.backend
    }
}

#[wasm_bindgen]
impl Lab {
    /// "WebGPU" or "WebGL2".
    #[wasm_bindgen(js_name = backendName)]
    pub fn backend_name(&self) -> String {
        self.backend().label().to_string()
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> f64 {
        self.state.borrow().frames as f64
    }

    /// Stops the animation loop and removes the input listeners.
    pub fn destroy(&mut self) {
        self.listeners = None;
        let mut s = self.state.borrow_mut();
        if let (Some(id), Some(w)) = (s.raf_id.take(), web_sys::window()) {
            let _ = w.cancel_animation_frame(id);
        }
        s.raf = None;
    }
}

impl Drop for Lab {
    fn drop(&mut self) {
        self.destroy();
    }
}

fn request_frame(tick: &Closure<dyn FnMut(f64)>) -> Option<i32> {
    web_sys::window()?
        .request_animation_frame(tick.as_ref().unchecked_ref())
        .ok()
}

fn now() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// The lab without a 3D view (no WebGPU and no WebGL2): the clock, the sheet and the charts
/// still run.
struct Headless {
    page: Rc<RefCell<PageState>>,
    document: Document,
    last_ms: Option<f64>,
    raf: Option<Closure<dyn FnMut(f64)>>,
}

fn start_headless(page: Rc<RefCell<PageState>>, document: Document) -> Rc<RefCell<Headless>> {
    let state = Rc::new(RefCell::new(Headless {
        page,
        document,
        last_ms: None,
        raf: None,
    }));
    let weak = Rc::downgrade(&state);
    let tick = Closure::<dyn FnMut(f64)>::new(move |t_ms: f64| {
        let Some(state) = weak.upgrade() else { return };
        let mut h = state.borrow_mut();
        let dt = h.last_ms.map_or(0.0, |last| (t_ms - last) / 1000.0);
        h.last_ms = Some(t_ms);
        {
            let mut page = h.page.borrow_mut();
            page.tick(dt, now);
            sheet::refresh(&h.document, &mut page);
            if !page.charts_frozen {
                crate::charts::draw_all(&h.document, page.lab.session().log());
            }
        }
        if let Some(raf) = h.raf.as_ref() {
            let _ = request_frame(raf);
        }
    });
    let _ = request_frame(&tick);
    state.borrow_mut().raf = Some(tick);
    state
}

/// The page's lab without its view: the state, the bound sheet and `window.idlab`.
pub struct Mounted {
    /// The lab and its clock.
    pub page: Rc<RefCell<PageState>>,
    _sheet: Sheet,
}

/// Binds the sheet in `document` to a new lab and installs `window.idlab` (no GPU needed).
pub fn mount(document: &Document) -> Result<Mounted, String> {
    let page = Rc::new(RefCell::new(PageState::new()));
    let sheet = sheet::bind(document, &page)?;
    crate::api::install(page.clone()).map_err(|_| "cannot install window.idlab".to_string())?;
    Ok(Mounted {
        page,
        _sheet: sheet,
    })
}

thread_local! {
    static LAB: RefCell<Option<Lab>> = const { RefCell::new(None) };
    static MOUNTED: RefCell<Option<Mounted>> = const { RefCell::new(None) };
    static HEADLESS: RefCell<Option<Rc<RefCell<Headless>>>> = const { RefCell::new(None) };
}

/// Page start-up: mounts the sheet, then starts the view, or says why it cannot.
pub async fn run() {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let set_backend = |text: &str| {
        if let Some(el) = document.get_element_by_id(BACKEND_ID) {
            el.set_text_content(Some(text));
        }
        if let Some(body) = document.body() {
            let _ = body.set_attribute("data-backend", text);
        }
    };
    let page = match mount(&document) {
        Ok(m) => {
            let page = m.page.clone();
            MOUNTED.with(|cell| *cell.borrow_mut() = Some(m));
            page
        }
        Err(e) => {
            crate::panic::show_error(&format!("The page is incomplete: {e}."));
            return;
        }
    };
    let Some(canvas) = document
        .get_element_by_id(CANVAS_ID)
        .and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok())
    else {
        crate::panic::show_error(&format!("The page has no <canvas id=\"{CANVAS_ID}\">."));
        return;
    };
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    match Lab::start(
        canvas,
        Want::from_query(&search),
        page.clone(),
        document.clone(),
    )
    .await
    {
        Ok(lab) => {
            set_backend(lab.backend().label());
            LAB.with(|l| *l.borrow_mut() = Some(lab));
        }
        Err(e) => {
            set_backend("none");
            crate::panic::show_error(&format!(
                "{} ({e}) The sheet and charts still run.",
                gpu::NO_GPU_MESSAGE
            ));
            let headless = start_headless(page, document.clone());
            HEADLESS.with(|h| *h.borrow_mut() = Some(headless));
        }
    }
}

/// Stops the page's lab (for instructors' scripts and tests).
#[wasm_bindgen]
pub fn destroy() {
    LAB.with(|l| l.borrow_mut().take());
    HEADLESS.with(|h| {
        if let Some(h) = h.borrow_mut().take() {
            h.borrow_mut().raf = None;
        }
    });
    MOUNTED.with(|m| m.borrow_mut().take());
}
