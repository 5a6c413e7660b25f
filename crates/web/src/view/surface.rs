//! The 3D view: the canvas's surface (wgpu's `SurfaceWrapper`: configure on resize, acquire a
//! texture and reconfigure when it is outdated or lost), the renderer and the scene it draws.

use idlab_core::lab::Lab;
use idlab_render::{wgpu, FrameKey, Renderer, Viewport};
use web_sys::HtmlCanvasElement;

use crate::browser::dom;
use crate::view::gpu::{self, Backend, Gpu, Want};
use crate::view::scene::Scene;

/// The canvas, its surface and the surface's configuration.
struct Surface {
    canvas: HtmlCanvasElement,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    configured: bool,
}

impl Surface {
    /// Sizes the canvas's drawing buffer and configures the surface for `w` x `h` px, unless
    /// it already is; true if it changed.
    fn resize(&mut self, device: &wgpu::Device, w: u32, h: u32) -> bool {
        if self.configured && (w, h) == (self.config.width, self.config.height) {
            return false;
        }
        self.canvas.set_width(w);
        self.canvas.set_height(h);
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(device, &self.config);
        self.configured = true;
        true
    }

    /// The texture to draw into now; None (after reconfiguring, when the surface was outdated
    /// or lost) if there is none this frame.
    fn acquire(&mut self, device: &wgpu::Device) -> Option<wgpu::SurfaceTexture> {
        match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => Some(t),
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(device, &self.config);
                None
            }
            _ => None,
        }
    }
}

/// The GPU drawing the scene on the page's canvas.
pub struct View {
    device: wgpu::Device,
    queue: wgpu::Queue,
    backend: Backend,
    surface: Surface,
    renderer: Renderer,
    /// The bodies, the trace and the camera.
    pub scene: Scene,
    max_dim: u32,
    presented: u64,
    /// What the picture on the canvas shows: a frame that matches it is not drawn again.
    on_screen: FrameKey,
}

impl View {
    /// Starts the GPU on `canvas` (see [`gpu::start`]) to draw `scene`.
    pub async fn start(
        canvas: HtmlCanvasElement,
        want: Want,
        scene: Scene,
    ) -> Result<View, String> {
        let Gpu {
            surface,
            adapter,
            device,
            queue,
            backend,
            format,
        } = gpu::start(canvas.clone(), want).await?;
        let w = canvas.client_width().max(1) as u32;
        let h = canvas.client_height().max(1) as u32;
        let mut config = surface
            .get_default_config(&adapter, w, h)
            .ok_or_else(|| "the canvas cannot be used with this adapter".to_string())?;
        config.format = format;
        let renderer = Renderer::new(&device, &queue, format);
        let max_dim = device.limits().max_texture_dimension_2d;
        Ok(View {
            device,
            queue,
            backend,
            surface: Surface {
                canvas,
                surface,
                config,
                configured: false,
            },
            renderer,
            scene,
            max_dim,
            presented: 0,
            on_screen: FrameKey::default(),
        })
    }

    /// The API drawing the view.
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// The drawable's size, px, as last configured.
    pub fn viewport(&self) -> Viewport {
        self.renderer.viewport()
    }

    /// Frames presented so far.
    pub fn presented(&self) -> u64 {
        self.presented
    }

    /// The canvas's drawing-buffer size: its CSS size times the device pixel ratio, capped at
    /// the device's texture limit.
    fn wanted_size(&self) -> (u32, u32) {
        let dpr = dom::device_pixel_ratio();
        let canvas = &self.surface.canvas;
        let css_w = canvas.client_width().max(1) as f64;
        let css_h = canvas.client_height().max(1) as f64;
        let w = ((css_w * dpr).round() as u32).clamp(1, self.max_dim);
        let h = ((css_h * dpr).round() as u32).clamp(1, self.max_dim);
        (w, h)
    }

    /// Draws `lab` as it is now: the scene follows it, the surface follows the canvas's size,
    /// and the first frame presented is marked on `<body data-first-frame-ms>`. A frame that
    /// shows what the canvas already shows (a paused lab under a still camera, at the same
    /// size) is not drawn: an idle page leaves the GPU idle (on a machine drawing in software,
    /// the cores to the lab's work).
    pub fn paint(&mut self, lab: &Lab) {
        self.scene.sync(lab);
        let (w, h) = self.wanted_size();
        if self.surface.resize(&self.device, w, h) {
            self.renderer.resize(w, h);
            self.on_screen.clear();
        }
        let frame = self.scene.frame();
        if self.on_screen.matches(&frame) {
            return;
        }
        let Some(texture) = self.surface.acquire(&self.device) else {
            self.on_screen.clear();
            return;
        };
        let target = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        self.renderer.render(&target, &frame);
        self.queue.present(texture);
        self.on_screen.set(&frame);
        self.presented += 1;
        if self.presented == 1 {
            mark_first_frame();
        }
    }
}

/// Records on `<body data-first-frame-ms>` when the first frame was drawn (ms since
/// navigation), for the start-up budget.
fn mark_first_frame() {
    if let Some(body) = dom::document().and_then(|d| d.body()) {
        let ms = format!("{:.0}", dom::now_ms());
        dom::set_attribute(&body, "data-first-frame-ms", Some(&ms));
    }
}
