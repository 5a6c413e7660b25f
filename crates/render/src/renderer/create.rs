//! Building a renderer: the shader, the pipelines (solids, trace dots, axes over the scene), their bind
//! groups and first buffers, and the render targets.

use super::*;
use crate::mesh;

impl Renderer {
    /// Builds the pipelines for targets of `format` (multisampled [`SAMPLE_COUNT`] times).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
    ) -> Renderer {
        Renderer::with_sample_count(device, queue, format, SAMPLE_COUNT)
    }

    /// As [`Renderer::new`] with a chosen multisample count (1 or 4).
    pub fn with_sample_count(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Renderer {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("idlab scene"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../scene.wgsl").into()),
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("idlab globals"),
            size: GLOBALS_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("idlab globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(GLOBALS_BYTES),
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("idlab globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("idlab scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });

        let solid_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let instance_attributes = wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
            6 => Float32x4, 7 => Float32x4
        ];
        let trace_corner = wgpu::vertex_attr_array![0 => Float32x2];
        let trace_instance = wgpu::vertex_attr_array![1 => Float32x2, 2 => Float32x3];
        // Over everything (the axes): no depth test, no depth write.
        let depth = |over: bool| wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(!over),
            depth_compare: Some(if over {
                wgpu::CompareFunction::Always
            } else {
                wgpu::CompareFunction::LessEqual
            }),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        };
        let target = |blend| {
            [Some(wgpu::ColorTargetState {
                format,
                blend: Some(blend),
                write_mask: wgpu::ColorWrites::ALL,
            })]
        };
        let targets = target(wgpu::BlendState::REPLACE);
        let blended = target(wgpu::BlendState::ALPHA_BLENDING);
        let multisample = wgpu::MultisampleState {
            count: sample_count,
            mask: !0,
            alpha_to_coverage_enabled: false,
        };
        // Depth as `depth(over)`, or tested but not written for a translucent pass.
        let pipeline = |label,
                        vs,
                        fs,
                        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
                        cull,
                        over: bool,
                        translucent: bool| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: cull,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    depth_write_enabled: Some(!over && !translucent),
                    ..depth(over)
                }),
                multisample,
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: if translucent { &blended } else { &targets },
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let solid_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: 24,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &solid_attributes,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: (SOLID_FLOATS * 4) as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &instance_attributes,
            }),
        ];
        let solid_pipeline = pipeline(
            "idlab solids",
            "vs_solid",
            "fs_solid",
            &solid_buffers,
            Some(wgpu::Face::Back),
            false,
            false,
        );
        let ghost_pipeline = pipeline(
            "idlab ghost",
            "vs_solid",
            "fs_solid",
            &solid_buffers,
            Some(wgpu::Face::Back),
            false,
            true,
        );
        let axes_pipeline = pipeline(
            "idlab axes",
            "vs_solid",
            "fs_flat",
            &solid_buffers,
            Some(wgpu::Face::Back),
            true,
            false,
        );
        let trace_pipeline = pipeline(
            "idlab trace",
            "vs_trace",
            "fs_trace",
            &[
                Some(wgpu::VertexBufferLayout {
                    array_stride: 8,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &trace_corner,
                }),
                Some(wgpu::VertexBufferLayout {
                    array_stride: (TRACE_FLOATS * 4) as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &trace_instance,
                }),
            ],
            None,
            false,
            false,
        );

        let cube = mesh::cube();
        let cylinder = mesh::cylinder();
        let mut vertices = cube.vertices.clone();
        vertices.extend_from_slice(&cylinder.vertices);
        // WebGL2 has neither base vertex nor base instance: the cylinder's indices are offset
        // here, and its instances get their own buffer slice at draw time.
        let base = cube.vertex_count() as u16;
        let mut indices = cube.indices.clone();
        indices.extend(cylinder.indices.iter().map(|i| i + base));
        let cube_range = 0..cube.indices.len() as u32;
        let cylinder_range = cube_range.end..indices.len() as u32;
        let mut bytes = Vec::new();
        to_bytes(&vertices, &mut bytes);
        let mesh_vertices = Self::buffer_with(
            device,
            queue,
            "idlab meshes",
            wgpu::BufferUsages::VERTEX,
            &bytes,
        );
        let mesh_indices = Self::buffer_with(
            device,
            queue,
            "idlab mesh indices",
            wgpu::BufferUsages::INDEX,
            &u16_bytes(&indices),
        );
        to_bytes(&[-1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0], &mut bytes);
        let quad = Self::buffer_with(
            device,
            queue,
            "idlab dot",
            wgpu::BufferUsages::VERTEX,
            &bytes,
        );
        let quad_indices = Self::buffer_with(
            device,
            queue,
            "idlab dot indices",
            wgpu::BufferUsages::INDEX,
            &u16_bytes(&[0, 1, 2, 0, 2, 3]),
        );
        let solids = Self::vertex_buffer(
            device,
            "idlab solids",
            INITIAL_SOLIDS * (SOLID_FLOATS as u64) * 4,
        );

        Renderer {
            device: device.clone(),
            queue: queue.clone(),
            format,
            sample_count,
            solid_pipeline,
            trace_pipeline,
            axes_pipeline,
            ghost_pipeline,
            globals,
            bind_group,
            mesh_vertices,
            mesh_indices,
            cube: cube_range,
            cylinder: cylinder_range,
            quad,
            quad_indices,
            solids,
            solids_capacity: INITIAL_SOLIDS,
            trace: TraceBuffer::new(device, "idlab trace"),
            ghost_trace: TraceBuffer::new(device, "idlab ghost trace"),
            targets: None,
            viewport: Viewport {
                width: 0,
                height: 0,
            },
            scratch: Vec::new(),
            bytes,
        }
    }

    pub(super) fn buffer_with(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        label: &str,
        usage: wgpu::BufferUsages,
        bytes: &[u8],
    ) -> wgpu::Buffer {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: bytes.len() as u64,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&buffer, 0, bytes);
        buffer
    }

    pub(super) fn vertex_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }
}
