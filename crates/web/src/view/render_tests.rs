//! Rendering checked in a real browser: the scene is drawn into a texture, copied to a buffer
//! and read back, and each link's colour must be where `Frame::project` puts its centre. Run on
//! both backends (`cargo xtask test-web`, or `wasm-pack test --headless --chrome` in
//! crates/web; WebGPU needs Chromium's `--enable-unsafe-webgpu`, set in webdriver.json).

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::{presets, Orientation};
use idlab_render::{
    pose_origin, srgb_to_linear, wgpu, Renderer, Rgba, TracePoint, Viewport, AMBIENT, AXIS_COLORS,
};
use nalgebra::Point3;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;

use crate::browser::timer::sleep_ms;
use crate::view::arm::{LINK1, LINK2};
use crate::view::gpu::{self, Backend, Want};
use crate::view::scene::{Scene, BACKGROUND};
use idlab_core::presets::TABLE_TOP_Z_M;

wasm_bindgen_test_configure!(run_in_browser);

/// Read-back size; a row of 320 RGBA pixels is 1280 bytes, a multiple of wgpu's 256.
pub(crate) const WIDTH: u32 = 320;
pub(crate) const HEIGHT: u32 = 240;
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Largest linear-light residual of a pixel from the nearest shade of the expected colour.
const SHADE_TOL: f32 = 0.06;

/// Draws `scenes` one after the other with one renderer on the backend `want` into an
/// offscreen texture and returns the RGBA bytes of the last.
pub(crate) async fn render_pixels(scenes: &[&Scene], want: Want) -> (Backend, Vec<u8>) {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .expect("a document");
    let canvas: web_sys::HtmlCanvasElement = document
        .create_element("canvas")
        .expect("a canvas")
        .dyn_into()
        .expect("an HtmlCanvasElement");
    canvas.set_width(WIDTH);
    canvas.set_height(HEIGHT);
    let g = gpu::start(canvas, want)
        .await
        .unwrap_or_else(|e| panic!("{want:?}: {e}"));
    let texture = g.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("read-back target"),
        size: wgpu::Extent3d {
            width: WIDTH,
            height: HEIGHT,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let mut renderer = Renderer::new(&g.device, &g.queue, FORMAT);
    renderer.resize(WIDTH, HEIGHT);
    for scene in scenes {
        renderer.render(&view, &scene.frame());
    }

    let bytes_per_row = WIDTH * 4;
    let size = u64::from(bytes_per_row * HEIGHT);
    let buffer = g.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read-back"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = g
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(bytes_per_row),
                rows_per_image: Some(HEIGHT),
            },
        },
        wgpu::Extent3d {
            width: WIDTH,
            height: HEIGHT,
            depth_or_array_layers: 1,
        },
    );
    g.queue.submit([encoder.finish()]);

    // Map callbacks fire only from device.poll on WebGL, and GL fences advance only between
    // tasks: poll, then yield to the event loop, until mapped.
    let mapped: Rc<RefCell<Option<Result<(), wgpu::BufferAsyncError>>>> =
        Rc::new(RefCell::new(None));
    let flag = mapped.clone();
    buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        *flag.borrow_mut() = Some(r);
    });
    for _ in 0..1000 {
        g.device
            .poll(wgpu::PollType::Poll)
            .expect("a non-blocking poll does not time out");
        if mapped.borrow().is_some() {
            break;
        }
        sleep_ms(5).await;
    }
    let result = mapped
        .borrow_mut()
        .take()
        .expect("the read-back buffer was never mapped");
    result.expect("mapping the read-back buffer");
    let data = buffer
        .slice(..)
        .get_mapped_range()
        .expect("the mapped range")
        .to_vec();
    buffer.unmap();
    (g.backend, data)
}

fn pixel(data: &[u8], [x, y]: [f32; 2]) -> [f32; 3] {
    // Pixel i covers [i, i + 1): the one under a continuous coordinate is its floor.
    let (x, y) = (x.floor() as usize, y.floor() as usize);
    assert!(
        x < WIDTH as usize && y < HEIGHT as usize,
        "pixel ({x}, {y}) outside the target"
    );
    let i = (y * WIDTH as usize + x) * 4;
    [0, 1, 2].map(|c| srgb_to_linear(f32::from(data[i + c]) / 255.0))
}

/// How far a pixel (linear light) is from the nearest lambert shade k * colour, with k
/// between the ambient share and full light; and that k.
fn shade_residual(p: [f32; 3], color: Rgba) -> (f32, f32) {
    let c = [0, 1, 2].map(|i| srgb_to_linear(color[i]));
    let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let k = (dot(p, c) / dot(c, c)).clamp(AMBIENT * 0.9, 1.05);
    let r = [0, 1, 2].map(|i| p[i] - k * c[i]);
    (dot(r, r).sqrt(), k)
}

async fn links_appear_where_projected(want: Want, expected: Backend) {
    let mut scene = Scene::new(presets::scara(Orientation::Horizontal), &[0.9, -0.5, 0.02]);
    scene.camera.reset(0.0);
    let (backend, data) = render_pixels(&[&scene], want).await;
    assert_eq!(backend, expected);
    let frame = scene.frame();
    let viewport = Viewport {
        width: WIDTH,
        height: HEIGHT,
    };
    for (link, other) in [(LINK1, LINK2), (LINK2, LINK1)] {
        let body = &scene.arm.bodies[link];
        let centre = frame
            .project(&pose_origin(&body.pose), viewport)
            .expect("link centre in front of the camera");
        let p = pixel(&data, centre);
        let (residual, k) = shade_residual(p, body.color);
        assert!(
            residual < SHADE_TOL,
            "{expected:?}: link {link} at {centre:?} is {p:?} (linear), not a shade of {:?} \
             (residual {residual}, k {k})",
            body.color
        );
        let (other_residual, _) = shade_residual(p, scene.arm.bodies[other].color);
        assert!(
            other_residual > residual,
            "{expected:?}: link {link} looks like link {other}"
        );
    }
    // The top rows look past the table at the background, written exactly (8-bit sRGB).
    let corner = &data[(2 * WIDTH as usize + 2) * 4..][..3];
    let want = [0, 1, 2].map(|c| (BACKGROUND[c] * 255.0).round() as i32);
    for c in 0..3 {
        assert!(
            (i32::from(corner[c]) - want[c]).abs() <= 1,
            "{expected:?}: top-left corner is {corner:?}, not the background {want:?}"
        );
    }
}

/// A 2 cm patch of trace dots centred at (x, y) on the drawing surface.
fn patch(x: f32, y: f32, rgb: [f32; 3]) -> Vec<TracePoint> {
    let mut dots = Vec::new();
    for i in -3..=3 {
        for j in -3..=3 {
            let (dx, dy) = (i as f32 * 0.003, j as f32 * 0.003);
            dots.push(TracePoint {
                x: x + dx,
                y: y + dy,
                rgb,
            });
        }
    }
    dots
}

/// The trace is drawn on the table top where the projection says, in the pen's colour, and
/// points appended after a frame (uploaded incrementally) show as well as the first ones.
async fn trace_appears_on_the_table(want: Want) {
    let mut first = Scene::new(presets::scara(Orientation::Horizontal), &[0.9, -0.5, 0.02]);
    // The lab's 4 mm dots are half a pixel here: drawn at the minimum on-screen size.
    first.trace = patch(0.2, -0.3, [0.5, 0.0, 0.0]);
    let mut second = first.clone();
    second.trace.extend(patch(-0.25, -0.2, [0.0, 0.5, 0.0]));
    let (_, data) = render_pixels(&[&first, &second], want).await;
    let frame = second.frame();
    let viewport = Viewport {
        width: WIDTH,
        height: HEIGHT,
    };
    for (x, y, want_rgb) in [(0.2, -0.3, [128, 0, 0]), (-0.25, -0.2, [0, 128, 0])] {
        let top = Point3::new(x, y, TABLE_TOP_Z_M as f32);
        let at = frame.project(&top, viewport).expect("table point in view");
        let i = (at[1].floor() as usize * WIDTH as usize + at[0].floor() as usize) * 4;
        let got = &data[i..i + 3];
        for c in 0..3 {
            assert!(
                (i32::from(got[c]) - want_rgb[c]).abs() <= 2,
                "{want:?}: trace at ({x}, {y}) -> pixel {at:?} is {got:?}, not {want_rgb:?}"
            );
        }
    }
}

/// Distance from pixel `p` to the screen segment a-b, px.
fn to_segment(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = (dx * dx + dy * dy).max(1e-9);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0);
    let (cx, cy) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
    (cx * cx + cy * cy).sqrt()
}

/// Where along an axis its colour is sampled (a fraction of the bar), and how far (px) the
/// frame's other bars must stay from that pixel for the sample to count.
const AXIS_SAMPLE: f32 = 0.7;
const AXIS_CLEAR_PX: f32 = 4.0;
/// The camera's distance to the frame looked at, m (its bars then span tens of pixels).
const AXIS_VIEW_M: f32 = 0.6;

/// The DH frames (seed Fig. 6) drawn on request: looking at each frame in turn, its x, y, z
/// bars show in red, green, blue where `Frame::project` puts a point along the kinematics'
/// axes, over the links; without the checkbox's flag those pixels show something else.
async fn dh_frames_appear_where_projected(want: Want) {
    let robot = Scene::new(presets::scara(Orientation::Horizontal), &[0.9, -0.5, 0.05]);
    assert_eq!(robot.arm.dh_frames.len(), 4, "frames 0..3");
    let viewport = Viewport {
        width: WIDTH,
        height: HEIGHT,
    };
    let bytes = |data: &[u8], at: [f32; 2]| {
        let i = (at[1].floor() as usize * WIDTH as usize + at[0].floor() as usize) * 4;
        [0, 1, 2].map(|c| i32::from(data[i + c]))
    };
    let mut checked = [[false; 3]; 4];
    for (i, axes) in robot.arm.dh_frames.iter().enumerate() {
        // This frame alone (frames 2 and 3 overlap on screen), looked at from close by.
        let mut shown = robot.clone();
        shown.arm.dh_frames = vec![*axes];
        shown.camera.target = axes.origin();
        shown.camera.distance_m = AXIS_VIEW_M;
        let mut hidden = shown.clone();
        shown.show_dh_frames = true;
        hidden.show_dh_frames = false;
        let (_, on) = render_pixels(&[&shown], want).await;
        let (_, off) = render_pixels(&[&hidden], want).await;
        let frame = shown.frame();
        let px = |p: Point3<f32>| frame.project(&p, viewport).expect("in front of the camera");
        for k in 0..3 {
            let at = px(axes.along(k, AXIS_SAMPLE));
            // Skip a sample that another bar of this frame covers on screen.
            let crossed = (0..3)
                .filter(|&m| m != k)
                .any(|m| to_segment(at, px(axes.origin()), px(axes.along(m, 1.0))) < AXIS_CLEAR_PX);
            if crossed {
                continue;
            }
            let want_rgb = [0, 1, 2].map(|c| (AXIS_COLORS[k][c] * 255.0).round() as i32);
            let got = bytes(&on, at);
            for c in 0..3 {
                assert!(
                    (got[c] - want_rgb[c]).abs() <= 3,
                    "{want:?}: frame {i} axis {k} at {at:?} is {got:?}, not {want_rgb:?}"
                );
            }
            let bare = bytes(&off, at);
            let diff: i32 = (0..3).map(|c| (bare[c] - want_rgb[c]).abs()).sum();
            assert!(
                diff > 30,
                "{want:?}: frame {i} axis {k} shows without the frames: {bare:?}"
            );
            checked[i][k] = true;
        }
    }
    for (i, f) in checked.iter().enumerate() {
        assert!(
            f.iter().filter(|&&c| c).count() >= 2,
            "{want:?}: frame {i} had too few axes to check: {checked:?}"
        );
    }
    for k in 0..3 {
        assert!(
            checked.iter().filter(|f| f[k]).count() >= 2,
            "{want:?}: axis {k} checked in too few frames: {checked:?}"
        );
    }
}

#[wasm_bindgen_test]
async fn dh_frames_appear_where_projected_on_webgl2() {
    dh_frames_appear_where_projected(Want::WebGl2).await;
}

#[wasm_bindgen_test]
async fn dh_frames_appear_where_projected_on_webgpu() {
    dh_frames_appear_where_projected(Want::WebGpu).await;
}

#[wasm_bindgen_test]
async fn trace_appears_on_the_table_on_webgl2() {
    trace_appears_on_the_table(Want::WebGl2).await;
}

#[wasm_bindgen_test]
async fn trace_appears_on_the_table_on_webgpu() {
    trace_appears_on_the_table(Want::WebGpu).await;
}

#[wasm_bindgen_test]
async fn links_appear_where_projected_on_webgl2() {
    links_appear_where_projected(Want::WebGl2, Backend::WebGl2).await;
}

#[wasm_bindgen_test]
async fn links_appear_where_projected_on_webgpu() {
    links_appear_where_projected(Want::WebGpu, Backend::WebGpu).await;
}
