//! The GPU side: pipelines, buffers, and drawing a [`Frame`] into a texture view.

use std::ops::Range;

use nalgebra::{Matrix4, Vector3};

use crate::camera::Viewport;
use crate::frame::{srgb_to_linear, Body, Frame, Rgba, Shape};

mod create;
mod trace;

use trace::TraceBuffer;

/// Depth buffer format (WebGPU and WebGL2 both render to it, multisampled too).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
/// Multisampling of the scene (the count WebGPU guarantees for colour formats).
pub const SAMPLE_COUNT: u32 = 4;
/// Thickness of the drawing surface laid on the table top, m.
pub const SURFACE_THICKNESS_M: f32 = 0.001;
/// Height of trace dots above the drawing surface's top, m (clear of depth fighting).
pub const TRACE_LIFT_M: f32 = 0.001;
/// Smallest on-screen radius of a trace dot, px (a zoomed-out trace stays visible).
pub const MIN_DOT_RADIUS_PX: f32 = 0.75;
/// Ambient share of the lighting.
pub const AMBIENT: f32 = 0.35;

const GLOBALS_BYTES: u64 = 2 * 64 + 3 * 16;
const SOLID_FLOATS: usize = 24;
const TRACE_FLOATS: usize = 5;
const INITIAL_SOLIDS: u64 = 32;
const INITIAL_TRACE: u64 = 4096;

/// Draws [`Frame`]s. Knows nothing of the DOM: give it a device, a queue and the target's
/// format, tell it the target size with [`Renderer::resize`], and hand it a view to draw into.
#[derive(Debug)]
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    format: wgpu::TextureFormat,
    sample_count: u32,
    solid_pipeline: wgpu::RenderPipeline,
    trace_pipeline: wgpu::RenderPipeline,
    axes_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    mesh_vertices: wgpu::Buffer,
    mesh_indices: wgpu::Buffer,
    cube: Range<u32>,
    cylinder: Range<u32>,
    quad: wgpu::Buffer,
    quad_indices: wgpu::Buffer,
    solids: wgpu::Buffer,
    solids_capacity: u64,
    trace: TraceBuffer,
    ghost_trace: TraceBuffer,
    targets: Option<Targets>,
    viewport: Viewport,
    scratch: Vec<f32>,
    bytes: Vec<u8>,
}

#[derive(Debug)]
struct Targets {
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

fn to_bytes(floats: &[f32], out: &mut Vec<u8>) {
    out.clear();
    out.extend(floats.iter().flat_map(|f| f.to_le_bytes()));
}

fn u16_bytes(v: &[u16]) -> Vec<u8> {
    let mut out: Vec<u8> = v.iter().flat_map(|i| i.to_le_bytes()).collect();
    // Buffer writes must be a multiple of 4 bytes.
    out.resize(out.len().next_multiple_of(4), 0);
    out
}

fn linear(c: Rgba) -> Rgba {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        c[3],
    ]
}

impl Renderer {
    /// The target format the pipelines were built for.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// The size last given to [`Renderer::resize`].
    pub fn viewport(&self) -> Viewport {
        self.viewport
    }

    /// (Re)allocates the depth and multisample targets for a `width` x `height` px target.
    pub fn resize(&mut self, width: u32, height: u32) {
        let viewport = Viewport { width, height };
        if viewport == self.viewport && self.targets.is_some() {
            return;
        }
        self.viewport = viewport;
        if width == 0 || height == 0 {
            self.targets = None;
            return;
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: self.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let msaa = (self.sample_count > 1).then(|| texture("idlab msaa", self.format));
        let depth = texture("idlab depth", DEPTH_FORMAT);
        self.targets = Some(Targets { msaa, depth });
    }

    /// Draws `frame` into `view` (a texture of the renderer's format and size).
    pub fn render(&mut self, view: &wgpu::TextureView, frame: &Frame<'_>) {
        if self.targets.is_none() {
            return;
        }
        let world_from_lab = frame.world_from_lab();
        let surface = world_from_lab * frame.table.surface_pose();

        // Globals.
        let view_proj = frame.camera.view_projection(self.viewport);
        let light = Vector3::new(0.35f32, -0.55, 0.76).normalize();
        self.scratch.clear();
        self.scratch.extend_from_slice(view_proj.as_slice());
        self.scratch.extend_from_slice(surface.as_slice());
        self.scratch
            .extend_from_slice(&[light.x, light.y, light.z, 0.0]);
        let encode = if self.format.is_srgb() { 0.0 } else { 1.0 };
        self.scratch.extend_from_slice(&[
            0.5 * frame.trace_dot_m,
            AMBIENT,
            encode,
            0.5 * SURFACE_THICKNESS_M + TRACE_LIFT_M,
        ]);
        let focal = frame.camera.projection(self.viewport.aspect())[(1, 1)];
        self.scratch.extend_from_slice(&[
            self.viewport.height as f32,
            focal,
            MIN_DOT_RADIUS_PX,
            0.0,
        ]);
        to_bytes(&self.scratch, &mut self.bytes);
        self.queue.write_buffer(&self.globals, 0, &self.bytes);

        // Solids: cubes first, then cylinders.
        self.scratch.clear();
        let table = &frame.table;
        let table_body = Body::cuboid(table.size, table.pose, table.color);
        let surface_body = Body::cuboid(
            [table.size[0], table.size[1], SURFACE_THICKNESS_M],
            table.surface_pose(),
            table.surface_color,
        );
        let mut cubes = 0u32;
        for b in [&table_body, &surface_body]
            .into_iter()
            .chain(frame.bodies.iter().filter(|b| b.shape == Shape::Box))
        {
            push_solid(&mut self.scratch, &world_from_lab, b);
            cubes += 1;
        }
        let mut cylinders = 0u32;
        for b in frame.bodies.iter().filter(|b| b.shape == Shape::Cylinder) {
            push_solid(&mut self.scratch, &world_from_lab, b);
            cylinders += 1;
        }
        // The axis bars last: cubes drawn over everything.
        let mut bars = 0u32;
        for axes in frame.axes {
            for b in &axes.bars() {
                push_solid(&mut self.scratch, &world_from_lab, b);
                bars += 1;
            }
        }
        // The ghost's arm after everything, cubes then cylinders, drawn translucent.
        let ghost_bodies = frame.ghost.map_or(&[][..], |g| g.bodies);
        let mut ghost_cubes = 0u32;
        for b in ghost_bodies.iter().filter(|b| b.shape == Shape::Box) {
            push_solid(&mut self.scratch, &world_from_lab, b);
            ghost_cubes += 1;
        }
        let mut ghost_cylinders = 0u32;
        for b in ghost_bodies.iter().filter(|b| b.shape == Shape::Cylinder) {
            push_solid(&mut self.scratch, &world_from_lab, b);
            ghost_cylinders += 1;
        }
        let count = u64::from(cubes + cylinders + bars + ghost_cubes + ghost_cylinders);
        if count > self.solids_capacity {
            self.solids_capacity = count.next_power_of_two();
            self.solids = Self::vertex_buffer(
                &self.device,
                "idlab solids",
                self.solids_capacity * (SOLID_FLOATS as u64) * 4,
            );
        }
        to_bytes(&self.scratch, &mut self.bytes);
        self.queue.write_buffer(&self.solids, 0, &self.bytes);

        self.trace.upload(
            &self.device,
            &self.queue,
            frame.trace,
            frame.trace_generation,
            &mut self.scratch,
            &mut self.bytes,
        );
        let (ghost_trace, ghost_generation) = frame
            .ghost
            .map_or((&[][..], 0), |g| (g.trace, g.trace_generation));
        self.ghost_trace.upload(
            &self.device,
            &self.queue,
            ghost_trace,
            ghost_generation,
            &mut self.scratch,
            &mut self.bytes,
        );

        // The clear colour bypasses the shader's encoding: linear for sRGB targets, as given
        // (sRGB values) otherwise.
        let bg = if self.format.is_srgb() {
            linear(frame.background)
        } else {
            frame.background
        };
        let clear = wgpu::Color {
            r: f64::from(bg[0]),
            g: f64::from(bg[1]),
            b: f64::from(bg[2]),
            a: f64::from(bg[3]),
        };
        let Some(targets) = &self.targets else {
            return;
        };
        let (attachment, resolve) = match &targets.msaa {
            Some(msaa) => (msaa, Some(view)),
            None => (view, None),
        };
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("idlab frame"),
            });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("idlab scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: attachment,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: if resolve.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_pipeline(&self.solid_pipeline);
            pass.set_vertex_buffer(0, self.mesh_vertices.slice(..));
            pass.set_vertex_buffer(1, self.solids.slice(..));
            pass.set_index_buffer(self.mesh_indices.slice(..), wgpu::IndexFormat::Uint16);
            pass.draw_indexed(self.cube.clone(), 0, 0..cubes);
            if cylinders > 0 {
                let offset = u64::from(cubes) * (SOLID_FLOATS as u64) * 4;
                pass.set_vertex_buffer(1, self.solids.slice(offset..));
                pass.draw_indexed(self.cylinder.clone(), 0, 0..cylinders);
            }
            for trace in [&self.trace, &self.ghost_trace] {
                if trace.uploaded > 0 {
                    pass.set_pipeline(&self.trace_pipeline);
                    pass.set_vertex_buffer(0, self.quad.slice(..));
                    pass.set_vertex_buffer(1, trace.buffer.slice(..));
                    pass.set_index_buffer(self.quad_indices.slice(..), wgpu::IndexFormat::Uint16);
                    pass.draw_indexed(0..6, 0, 0..trace.uploaded as u32);
                }
            }
            // The ghost: blended over what is drawn, depth-tested but not written.
            let solid_bytes = (SOLID_FLOATS as u64) * 4;
            let first_ghost = u64::from(cubes + cylinders + bars);
            if ghost_cubes + ghost_cylinders > 0 {
                pass.set_pipeline(&self.ghost_pipeline);
                pass.set_vertex_buffer(0, self.mesh_vertices.slice(..));
                pass.set_index_buffer(self.mesh_indices.slice(..), wgpu::IndexFormat::Uint16);
                if ghost_cubes > 0 {
                    pass.set_vertex_buffer(1, self.solids.slice(first_ghost * solid_bytes..));
                    pass.draw_indexed(self.cube.clone(), 0, 0..ghost_cubes);
                }
                if ghost_cylinders > 0 {
                    let offset = (first_ghost + u64::from(ghost_cubes)) * solid_bytes;
                    pass.set_vertex_buffer(1, self.solids.slice(offset..));
                    pass.draw_indexed(self.cylinder.clone(), 0, 0..ghost_cylinders);
                }
            }
            if bars > 0 {
                let offset = u64::from(cubes + cylinders) * (SOLID_FLOATS as u64) * 4;
                pass.set_pipeline(&self.axes_pipeline);
                pass.set_vertex_buffer(0, self.mesh_vertices.slice(..));
                pass.set_vertex_buffer(1, self.solids.slice(offset..));
                pass.set_index_buffer(self.mesh_indices.slice(..), wgpu::IndexFormat::Uint16);
                pass.draw_indexed(self.cube.clone(), 0, 0..bars);
            }
        }
        self.queue.submit([encoder.finish()]);
    }
}

fn push_solid(out: &mut Vec<f32>, world_from_lab: &Matrix4<f32>, b: &Body) {
    let m = world_from_lab * b.pose;
    out.extend_from_slice(m.as_slice());
    out.extend_from_slice(&[b.size[0], b.size[1], b.size[2], 0.0]);
    out.extend_from_slice(&linear(b.color));
}
