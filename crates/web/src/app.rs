//! The page's handle: starts the GPU on the canvas, owns the animation loop, stops on destroy.

use std::cell::RefCell;
use std::rc::{Rc, Weak};

use idlab_core::{presets, Orientation};
use idlab_render::{wgpu, Camera, Renderer, Viewport};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

use crate::gpu::{self, Backend, Gpu, Want};
use crate::input::{self, CameraHost, Listeners};
use crate::scene::{self, Scene};

/// Id of the 3D view's canvas.
pub const CANVAS_ID: &str = "view";
/// Id of the element that shows the backend in use.
pub const BACKEND_ID: &str = "backend";

struct State {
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
    /// Starts the GPU on `canvas` and the animation loop.
    pub async fn start(canvas: HtmlCanvasElement, want: Want) -> Result<Lab, String> {
        let gpu = gpu::start(canvas.clone(), want).await?;
        let w = canvas.client_width().max(1) as u32;
        let h = canvas.client_height().max(1) as u32;
        let mut config = gpu
            .surface
            .get_default_config(&gpu.adapter, w, h)
            .ok_or_else(|| "the canvas cannot be used with this adapter".to_string())?;
        config.format = gpu.format;
        let renderer = Renderer::new(&gpu.device, &gpu.queue, gpu.format);
        // Until the simulation drives it, the arm holds the pen over the sheet's set point.
        let robot = presets::scara(Orientation::Horizontal);
        let q = scene::pose_at(&robot, scene::SET_POINT_M).unwrap_or([0.0; 3]);
        let scene = Scene::new(robot, &q);
        let max_dim = gpu.device.limits().max_texture_dimension_2d;
        let state = Rc::new(RefCell::new(State {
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
        let tick = Closure::<dyn FnMut(f64)>::new(move |_t: f64| {
            let Some(state) = weak.upgrade() else {
                return;
            };
            let mut s = state.borrow_mut();
            s.draw();
            s.raf_id = s.raf.as_ref().and_then(request_frame);
        });
        {
            let mut s = state.borrow_mut();
            s.raf_id = request_frame(&tick);
            s.raf = Some(tick);
        }
        let listeners = {
            let canvas = state.borrow().canvas.clone();
            input::camera_controls(&canvas, Rc::downgrade(&state))
        };
        Ok(Lab {
            state,
            listeners: Some(listeners),
        })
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

thread_local! {
    static LAB: RefCell<Option<Lab>> = const { RefCell::new(None) };
}

/// Page start-up: finds the canvas, starts the lab, shows the backend or why it cannot run.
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
    match Lab::start(canvas, Want::from_query(&search)).await {
        Ok(lab) => {
            set_backend(lab.backend().label());
            LAB.with(|l| *l.borrow_mut() = Some(lab));
        }
        Err(e) => {
            set_backend("none");
            crate::panic::show_error(&format!("{} ({e})", gpu::NO_GPU_MESSAGE));
        }
    }
}

/// Stops the page's lab (for instructors' scripts and tests).
#[wasm_bindgen]
pub fn destroy() {
    LAB.with(|l| l.borrow_mut().take());
}
