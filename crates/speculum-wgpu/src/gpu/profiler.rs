//! GPU timings of render passes with timestamp queries.
//!
//! ```text
//! each profiled pass writes a timestamp at its beginning and one at its end
//! duration_ns = (end - begin) * queue.get_timestamp_period()   (ns per tick)
//! ```
//!
//! Only where the device has `Features::TIMESTAMP_QUERY`
//! ([`crate::Capabilities::timestamps`]); otherwise [`GpuProfiler::new`]
//! returns `None` and passes run unprofiled.

use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::target::read_buffer;

/// The GPU time one render pass took.
#[derive(Debug, Clone, PartialEq)]
pub struct PassTiming {
    /// The label given to [`GpuProfiler::timestamp_writes`].
    pub label: String,
    /// Nanoseconds between the pass's first and last timestamp.
    pub nanoseconds: f64,
}

/// Timestamp queries for up to `capacity` passes per frame.
#[derive(Debug)]
pub struct GpuProfiler {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    capacity: u32,
    labels: Vec<String>,
    period_ns: f64,
}

impl GpuProfiler {
    /// A profiler for up to `capacity` passes, or `None` without timestamp
    /// queries.
    pub fn new(ctx: &GpuContext, capacity: u32) -> Result<Option<GpuProfiler>, GpuError> {
        if !ctx.capabilities().timestamps {
            return Ok(None);
        }
        let capacity = capacity.clamp(1, wgpu::QUERY_SET_MAX_QUERIES / 2);
        let bytes = u64::from(capacity) * 2 * u64::from(wgpu::QUERY_SIZE);
        ctx.scoped("create timestamp queries", |_| {
            Some(GpuProfiler {
                queries: ctx.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("speculum pass timestamps"),
                    ty: wgpu::QueryType::Timestamp,
                    count: capacity * 2,
                }),
                resolve: ctx.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("speculum timestamp resolve buffer"),
                    size: bytes,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                }),
                readback: ctx.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("speculum timestamp readback buffer"),
                    size: bytes,
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                }),
                capacity,
                labels: Vec::new(),
                period_ns: f64::from(ctx.queue().get_timestamp_period()),
            })
        })
    }

    /// The timestamp writes for the next pass, or `None` when `capacity`
    /// passes are already profiled this frame.
    pub fn timestamp_writes(&mut self, label: &str) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let slot = u32::try_from(self.labels.len()).ok()?;
        if slot >= self.capacity {
            return None;
        }
        self.labels.push(label.to_owned());
        Some(wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(2 * slot),
            end_of_pass_write_index: Some(2 * slot + 1),
        })
    }

    /// Forgets the passes labelled since the last read (their commands were
    /// never submitted).
    pub(crate) fn discard(&mut self) {
        self.labels.clear();
    }

    /// Resolves this frame's queries; record after the profiled passes.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let used = self.labels.len() as u32 * 2;
        if used == 0 {
            return;
        }
        encoder.resolve_query_set(&self.queries, 0..used, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(
            &self.resolve,
            0,
            &self.readback,
            0,
            u64::from(used) * u64::from(wgpu::QUERY_SIZE),
        );
    }

    /// Reads the durations after the frame was submitted, and starts a new
    /// frame.
    pub fn read(&mut self, ctx: &GpuContext) -> Result<Vec<PassTiming>, GpuError> {
        let labels = std::mem::take(&mut self.labels);
        if labels.is_empty() {
            return Ok(Vec::new());
        }
        let bytes = read_buffer(ctx, &self.readback)?;
        let ticks: Vec<u64> = bytes
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect();
        Ok(labels
            .into_iter()
            .enumerate()
            .map(|(i, label)| {
                let (begin, end) = (ticks[2 * i], ticks[2 * i + 1]);
                PassTiming {
                    label,
                    nanoseconds: end.saturating_sub(begin) as f64 * self.period_ns,
                }
            })
            .collect())
    }
}
