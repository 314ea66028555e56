//! Occlusion queries between frames: which mirrors passed no sample when
//! they were last marked ([`crate::RenderOptions::occlusion_queries`]).
//!
//! ```text
//! frame N    each marked mirror's draw counts its samples in query q; the counts are
//!            resolved and copied into a free readback buffer of a ring of three, which
//!            the encoder maps when it is submitted (map_buffer_on_submit)
//! frame N+k  a non-blocking device poll; the newest mapped buffer's counts replace the
//!            results, keyed by mirror path (pass ids change from frame to frame), and the
//!            buffer is unmapped for reuse
//! results    hidden(path): the path's mirror was marked in the results' frame and passed
//!            no sample; a path not in the results is not hidden
//! ```
//!
//! The results are therefore at least one frame old, and up to three with
//! three frames in flight. The query set, its resolve buffer and the ring
//! grow (to the next power of two) only when a frame marks more mirrors
//! than they hold; a steady frame creates nothing. When all three readback
//! buffers are still waiting for their frames (encoders not yet submitted
//! or not yet finished on the GPU), that frame counts nothing and skips
//! nothing. Results older than 8 draws are forgotten; a buffer whose
//! encoder was dropped without being submitted is made anew after 16.

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use crate::error::GpuError;
use crate::gpu::context::GpuContext;

/// How many readback buffers are in flight at most.
const RING: usize = 3;

/// The least number of queries allocated.
const MIN_QUERIES: u32 = 16;

/// Results older than this many draws are forgotten (nothing hidden).
const MAX_AGE: u64 = 8;

/// A readback buffer recorded this many draws ago and still not mapped is
/// taken for lost (its encoder was dropped unsubmitted) and made anew.
const LOST_AFTER: u64 = 16;

/// States of a readback buffer.
const FREE: u8 = 0;
const RECORDED: u8 = 1;
const MAPPED: u8 = 2;
const FAILED: u8 = 3;

#[derive(Debug)]
struct Readback {
    buffer: wgpu::Buffer,
    state: Arc<AtomicU8>,
    /// The mirror path of each query, in query order.
    paths: Vec<Vec<usize>>,
    /// The frame it was recorded in.
    frame: u64,
}

#[derive(Debug)]
struct Sized {
    capacity: u32,
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    ring: Vec<Readback>,
}

/// The occlusion queries of one prepared scene and the latest results.
#[derive(Debug, Default)]
pub(crate) struct OcclusionQueries {
    sized: Option<Sized>,
    /// Whether each path's mirror passed a sample, in the newest results.
    results: HashMap<Vec<usize>, bool>,
    /// The frame the results are from.
    results_frame: Option<u64>,
    /// Frames recorded so far.
    frame: u64,
}

impl OcclusionQueries {
    /// Takes in the results that have arrived, without waiting.
    pub(crate) fn collect(&mut self, ctx: &GpuContext) {
        self.frame += 1;
        if self
            .results_frame
            .is_some_and(|f| self.frame.saturating_sub(f) > MAX_AGE)
        {
            self.results.clear();
            self.results_frame = None;
        }
        let Some(sized) = &mut self.sized else {
            return;
        };
        // Runs the callbacks of finished maps; never blocks.
        let _ = ctx.device().poll(wgpu::PollType::Poll);
        let mut newest: Option<usize> = None;
        for (i, r) in sized.ring.iter().enumerate() {
            match r.state.load(Ordering::Acquire) {
                MAPPED if newest.is_none_or(|n| sized.ring[n].frame < r.frame) => {
                    newest = Some(i);
                }
                _ => {}
            }
        }
        if let Some(i) = newest {
            let r = &sized.ring[i];
            let bytes = r
                .buffer
                .slice(0..r.paths.len() as u64 * u64::from(wgpu::QUERY_SIZE))
                .get_mapped_range();
            if let Ok(bytes) = bytes
                && self.results_frame.is_none_or(|f| f < r.frame)
            {
                self.results = r
                    .paths
                    .iter()
                    .zip(bytes.chunks_exact(8))
                    .map(|(path, c)| {
                        let samples =
                            u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]);
                        (path.clone(), samples > 0)
                    })
                    .collect();
                self.results_frame = Some(r.frame);
            }
        }
        let bytes = u64::from(sized.capacity) * u64::from(wgpu::QUERY_SIZE);
        for (i, r) in sized.ring.iter_mut().enumerate() {
            match r.state.load(Ordering::Acquire) {
                MAPPED => {
                    r.buffer.unmap();
                    r.state.store(FREE, Ordering::Release);
                }
                FAILED => r.state.store(FREE, Ordering::Release),
                RECORDED if self.frame.saturating_sub(r.frame) > LOST_AFTER => {
                    // Its callback went with a dropped encoder: a new buffer
                    // and state (the old callback, if it ever runs, sets the
                    // old state).
                    *r = readback(ctx, i, bytes);
                }
                _ => {}
            }
        }
    }

    /// Whether `path`'s mirror passed no sample when it was last marked.
    pub(crate) fn hidden(&self, path: &[usize]) -> bool {
        self.results.get(path) == Some(&false)
    }

    /// Makes room for a frame that marks up to `count` mirrors (growing the
    /// query set and its buffers if needed) and says whether a readback
    /// buffer is free for it: without one the frame counts nothing.
    pub(crate) fn reserve(&mut self, ctx: &GpuContext, count: u32) -> Result<bool, GpuError> {
        if self.sized.as_ref().is_none_or(|s| s.capacity < count) {
            let capacity = count
                .max(MIN_QUERIES)
                .checked_next_power_of_two()
                .unwrap_or(count)
                .min(wgpu::QUERY_SET_MAX_QUERIES);
            if capacity < count {
                return Err(GpuError::InvalidInput {
                    what: "occlusion queries".into(),
                    reason: format!(
                        "{count} mirrors marked in one frame; a query set holds at most {}",
                        wgpu::QUERY_SET_MAX_QUERIES
                    ),
                });
            }
            let bytes = u64::from(capacity) * u64::from(wgpu::QUERY_SIZE);
            let sized = ctx.scoped("create occlusion queries", |_| Sized {
                capacity,
                set: ctx.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("speculum occlusion queries"),
                    ty: wgpu::QueryType::Occlusion,
                    count: capacity,
                }),
                resolve: ctx.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("speculum occlusion resolve buffer"),
                    size: bytes,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                }),
                ring: (0..RING).map(|i| readback(ctx, i, bytes)).collect(),
            })?;
            // Buffers still waiting are dropped with the old set; their
            // results are lost, the newest results stay.
            self.sized = Some(sized);
        }
        Ok(self.sized.as_ref().is_some_and(|s| {
            s.ring
                .iter()
                .any(|r| r.state.load(Ordering::Acquire) == FREE)
        }))
    }

    /// The query set, once [`OcclusionQueries::reserve`] made it.
    pub(crate) fn query_set(&self) -> Option<&wgpu::QuerySet> {
        self.sized.as_ref().map(|s| &s.set)
    }

    /// Resolves this frame's queries (query `q` for `paths[q]`) into a free
    /// readback buffer that `encoder` maps when it is submitted. Record
    /// after the render pass that ran the queries.
    pub(crate) fn finish(&mut self, encoder: &mut wgpu::CommandEncoder, paths: Vec<Vec<usize>>) {
        let Some(sized) = &mut self.sized else {
            return;
        };
        let Some(r) = sized
            .ring
            .iter_mut()
            .find(|r| r.state.load(Ordering::Acquire) == FREE)
        else {
            return;
        };
        let count = paths.len() as u32;
        if count == 0 || count > sized.capacity {
            return;
        }
        let bytes = u64::from(count) * u64::from(wgpu::QUERY_SIZE);
        encoder.resolve_query_set(&sized.set, 0..count, &sized.resolve, 0);
        encoder.copy_buffer_to_buffer(&sized.resolve, 0, &r.buffer, 0, bytes);
        r.state.store(RECORDED, Ordering::Release);
        let state = Arc::clone(&r.state);
        encoder.map_buffer_on_submit(&r.buffer, wgpu::MapMode::Read, 0..bytes, move |result| {
            state.store(
                if result.is_ok() { MAPPED } else { FAILED },
                Ordering::Release,
            );
        });
        r.paths = paths;
        r.frame = self.frame;
    }
}

/// Readback buffer `i` of the ring, `bytes` long, free.
fn readback(ctx: &GpuContext, i: usize, bytes: u64) -> Readback {
    Readback {
        buffer: ctx.create_buffer(&wgpu::BufferDescriptor {
            label: Some(
                [
                    "speculum occlusion readback 0",
                    "speculum occlusion readback 1",
                    "speculum occlusion readback 2",
                ][i % RING],
            ),
            size: bytes,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        }),
        state: Arc::new(AtomicU8::new(FREE)),
        paths: Vec::new(),
        frame: 0,
    }
}
