//! Drawables uploaded to the GPU: every mesh in one vertex and one index
//! buffer, every colour in one uniform array.
//!
//! ```text
//! drawable k < object_count      object k           (drawn with the Scene shader)
//! drawable object_count + m      mirror polygon m   (drawn with the Mirror shader)
//! ```
//!
//! A plan executor uploads once per frame and draws the same buffers in every
//! pass; only the pass block (camera, clip plane) changes between passes.

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::geometry::{Mesh, Vertex};
use crate::pipeline::Layouts;
use crate::uniforms::{ObjectUniforms, UniformArray};

/// Something to draw: a mesh and its colour (linear RGB; for a mirror, the
/// colour its front is drawn in, usually its reflectance).
#[derive(Debug, Clone, PartialEq)]
pub struct DrawObject {
    /// World-space triangles.
    pub mesh: Mesh,
    /// Linear RGB in `[0, 1]`.
    pub color: [f32; 3],
}

/// Where a drawable's triangles are in the shared buffers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeshRange {
    /// First index in the index buffer.
    pub first_index: u32,
    /// Number of indices.
    pub index_count: u32,
    /// Added to every index.
    pub base_vertex: i32,
}

/// Objects and mirror polygons on the GPU.
#[derive(Debug)]
pub struct GpuScene {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) ranges: Vec<MeshRange>,
    pub(crate) colors: UniformArray,
    pub(crate) color_bind_group: wgpu::BindGroup,
    object_count: usize,
}

impl GpuScene {
    /// Uploads `objects` then `mirrors`.
    pub fn upload(
        ctx: &GpuContext,
        layouts: &Layouts,
        objects: &[DrawObject],
        mirrors: &[DrawObject],
    ) -> Result<GpuScene, GpuError> {
        let mut vertices: Vec<Vertex> = Vec::new();
        let mut indices: Vec<u32> = Vec::new();
        let mut ranges = Vec::with_capacity(objects.len() + mirrors.len());
        let mut colors = Vec::with_capacity(objects.len() + mirrors.len());
        let all = objects
            .iter()
            .enumerate()
            .map(|(i, o)| ("objects", i, o))
            .chain(mirrors.iter().enumerate().map(|(i, o)| ("mirrors", i, o)));
        for (list, i, object) in all {
            if !object.color.iter().all(|c| c.is_finite()) {
                return Err(GpuError::InvalidInput {
                    what: format!("{list}[{i}].color"),
                    reason: format!("non-finite component in {:?}", object.color),
                });
            }
            let too_big = || GpuError::InvalidInput {
                what: format!("{list}[{i}].mesh"),
                reason: "the scene has more vertices or indices than one draw can address".into(),
            };
            ranges.push(MeshRange {
                first_index: u32::try_from(indices.len()).map_err(|_| too_big())?,
                index_count: u32::try_from(object.mesh.indices().len()).map_err(|_| too_big())?,
                base_vertex: i32::try_from(vertices.len()).map_err(|_| too_big())?,
            });
            vertices.extend_from_slice(object.mesh.vertices());
            indices.extend_from_slice(object.mesh.indices());
            colors.push(ObjectUniforms::new(object.color));
        }
        // Keep buffers non-empty (an empty scene still binds them).
        if vertices.is_empty() {
            vertices.push(Vertex {
                position: [0.0; 3],
                normal: [0.0; 3],
            });
        }
        while indices.len() < 4 {
            indices.push(0);
        }
        let colors = UniformArray::new(ctx, "speculum drawable colours", &colors)?;
        ctx.scoped("upload scene", |device| {
            let buffer = |label, bytes: &[u8], usage| {
                let b = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: bytes.len() as u64,
                    usage: usage | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                ctx.queue().write_buffer(&b, 0, bytes);
                b
            };
            GpuScene {
                vertices: buffer(
                    "speculum vertices",
                    bytemuck::cast_slice(&vertices),
                    wgpu::BufferUsages::VERTEX,
                ),
                indices: buffer(
                    "speculum indices",
                    bytemuck::cast_slice(&indices),
                    wgpu::BufferUsages::INDEX,
                ),
                color_bind_group: colors.bind_group(
                    device,
                    &layouts.object,
                    "speculum drawable colours bind group",
                ),
                colors,
                ranges,
                object_count: objects.len(),
            }
        })
    }

    /// Number of objects.
    pub fn object_count(&self) -> usize {
        self.object_count
    }

    /// Number of mirror polygons.
    pub fn mirror_count(&self) -> usize {
        self.ranges.len() - self.object_count
    }

    /// The buffer range of drawable `index` (objects first, then mirrors).
    pub fn range(&self, index: usize) -> Option<MeshRange> {
        self.ranges.get(index).copied()
    }
}
