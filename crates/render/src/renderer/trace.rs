//! A pen trace on the GPU: its instance buffer, grown as needed, and the points uploaded so far
//! (only new ones are written; everything again after a clear). The renderer keeps one for the
//! main arm's trace and one for the ghost's.

use super::{to_bytes, Renderer, INITIAL_TRACE, TRACE_FLOATS};
use crate::frame::{srgb_to_linear, TracePoint};

#[derive(Debug)]
pub(super) struct TraceBuffer {
    pub(super) buffer: wgpu::Buffer,
    capacity: u64,
    pub(super) uploaded: usize,
    generation: u64,
}

impl TraceBuffer {
    pub(super) fn new(device: &wgpu::Device, label: &str) -> TraceBuffer {
        TraceBuffer {
            buffer: Renderer::vertex_buffer(
                device,
                label,
                INITIAL_TRACE * (TRACE_FLOATS as u64) * 4,
            ),
            capacity: INITIAL_TRACE,
            uploaded: 0,
            generation: u64::MAX,
        }
    }

    /// Uploads only the trace points added since the last frame; everything after a clear.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        trace: &[TracePoint],
        generation: u64,
        scratch: &mut Vec<f32>,
        bytes: &mut Vec<u8>,
    ) {
        let rewrite = generation != self.generation || trace.len() < self.uploaded;
        let grow = trace.len() as u64 > self.capacity;
        if grow {
            self.capacity = (trace.len() as u64).next_power_of_two();
            self.buffer = Renderer::vertex_buffer(
                device,
                "idlab trace",
                self.capacity * (TRACE_FLOATS as u64) * 4,
            );
        }
        let from = if rewrite || grow { 0 } else { self.uploaded };
        self.generation = generation;
        if from == trace.len() {
            self.uploaded = trace.len();
            return;
        }
        scratch.clear();
        for p in &trace[from..] {
            scratch.extend_from_slice(&[
                p.x,
                p.y,
                srgb_to_linear(p.rgb[0]),
                srgb_to_linear(p.rgb[1]),
                srgb_to_linear(p.rgb[2]),
            ]);
        }
        to_bytes(scratch, bytes);
        // Writes must be multiples of 4 bytes at 4-byte offsets: each point is 20 bytes.
        queue.write_buffer(&self.buffer, (from * TRACE_FLOATS * 4) as u64, bytes);
        self.uploaded = trace.len();
    }
}
