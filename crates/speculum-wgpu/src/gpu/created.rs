//! Counts of the GPU objects this crate has created on a context: the debug
//! counter behind the promise that a steady-state frame creates none.
//!
//! ```text
//! every buffer, texture, texture view, bind group, render pipeline, shader module and
//! query set this crate makes goes through a GpuContext::create_* method, which counts it
//! (a unit test scans the sources for wgpu create calls made anywhere else)
//! Created::since(earlier)   what was created between two snapshots
//! ```

use std::sync::atomic::{AtomicU64, Ordering};

/// How many GPU objects of each kind this crate created on one
/// [`crate::GpuContext`] (and its clones), from [`crate::GpuContext::created`].
///
/// ```
/// use speculum_wgpu::low_level::Created;
/// let before = Created { buffers: 2, bind_groups: 1, ..Created::default() };
/// let after = Created { buffers: 2, bind_groups: 3, ..Created::default() };
/// assert_eq!(after.since(&before), Created { bind_groups: 2, ..Created::default() });
/// assert_eq!(after.since(&before).total(), 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Created {
    /// Buffers (vertex, index, uniform, storage, readback).
    pub buffers: u64,
    /// Textures.
    pub textures: u64,
    /// Texture views.
    pub texture_views: u64,
    /// Bind groups.
    pub bind_groups: u64,
    /// Bind group and pipeline layouts.
    pub layouts: u64,
    /// Render pipelines.
    pub pipelines: u64,
    /// Shader modules.
    pub shader_modules: u64,
    /// Query sets.
    pub query_sets: u64,
}

impl Created {
    /// All objects together.
    pub fn total(&self) -> u64 {
        self.buffers
            + self.textures
            + self.texture_views
            + self.bind_groups
            + self.layouts
            + self.pipelines
            + self.shader_modules
            + self.query_sets
    }

    /// What was created after `earlier` (a snapshot of the same context).
    pub fn since(&self, earlier: &Created) -> Created {
        Created {
            buffers: self.buffers.saturating_sub(earlier.buffers),
            textures: self.textures.saturating_sub(earlier.textures),
            texture_views: self.texture_views.saturating_sub(earlier.texture_views),
            bind_groups: self.bind_groups.saturating_sub(earlier.bind_groups),
            layouts: self.layouts.saturating_sub(earlier.layouts),
            pipelines: self.pipelines.saturating_sub(earlier.pipelines),
            shader_modules: self.shader_modules.saturating_sub(earlier.shader_modules),
            query_sets: self.query_sets.saturating_sub(earlier.query_sets),
        }
    }
}

/// What a context counts; shared by its clones.
#[derive(Debug, Default)]
pub(crate) struct Counter {
    counts: [AtomicU64; 8],
}

/// The kinds [`Counter`] counts, as indices.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Kind {
    Buffer = 0,
    Texture = 1,
    TextureView = 2,
    BindGroup = 3,
    Layout = 4,
    Pipeline = 5,
    ShaderModule = 6,
    QuerySet = 7,
}

impl Counter {
    pub(crate) fn note(&self, kind: Kind) {
        self.counts[kind as usize].fetch_add(1, Ordering::Relaxed);
    }

    pub(crate) fn snapshot(&self) -> Created {
        let c = |k: Kind| self.counts[k as usize].load(Ordering::Relaxed);
        Created {
            buffers: c(Kind::Buffer),
            textures: c(Kind::Texture),
            texture_views: c(Kind::TextureView),
            bind_groups: c(Kind::BindGroup),
            layouts: c(Kind::Layout),
            pipelines: c(Kind::Pipeline),
            shader_modules: c(Kind::ShaderModule),
            query_sets: c(Kind::QuerySet),
        }
    }
}
