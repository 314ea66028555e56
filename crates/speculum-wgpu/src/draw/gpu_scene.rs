//! Drawables uploaded to the GPU: every mesh in one vertex and one index
//! buffer, every colour in one uniform array.
//!
//! ```text
//! drawable k < object_count      object k           (drawn with the Scene shader)
//! drawable object_count + m      mirror polygon m   (drawn with the Mirror shader)
//! surface of mirror drawable m    its shiny surface (speculum_scene::Surface) in the
//!                                 drawable's block; its texture as an Rgba8Unorm texture
//!                                 (texel = byte / 255, alpha 1), or a 1 x 1 black stand-in
//! ```
//!
//! A plan executor uploads once per frame and draws the same buffers in every
//! pass; only the pass block (camera, clip plane) changes between passes.

use std::sync::atomic::{AtomicU64, Ordering};

use speculum_scene::{Surface, SurfaceBase};

use crate::draw::blocks::ObjectUniforms;
use crate::draw::mesh::{Mesh, Vertex};
use crate::draw::pipeline::{Layouts, no_storage_buffers};
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::uniform_array::UniformArray;

static NEXT_SCENE_ID: AtomicU64 = AtomicU64::new(0);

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
    /// Per mirror drawable: its surface texture (or the stand-in).
    surface_views: Vec<wgpu::TextureView>,
    /// Per mirror drawable: group 2 of [`crate::low_level::ShaderKind::Surface`].
    pub(crate) surface_bind_groups: Vec<wgpu::BindGroup>,
    /// Group 2 of [`crate::low_level::ShaderKind::RayCast`] and its buffer, once
    /// [`GpuScene::set_ray_cast_scene`] uploaded it.
    pub(crate) ray_cast_bind_group: Option<wgpu::BindGroup>,
    ray_cast_buffer: Option<wgpu::Buffer>,
    /// The device the buffers live on.
    ctx: GpuContext,
    /// Unique among the scenes of this process.
    id: u64,
    object_count: usize,
}

impl GpuScene {
    /// Uploads `objects` then `mirrors`, none of them shiny.
    pub fn upload(
        ctx: &GpuContext,
        layouts: &Layouts,
        objects: &[DrawObject],
        mirrors: &[DrawObject],
    ) -> Result<GpuScene, GpuError> {
        Self::upload_with_surfaces(ctx, layouts, objects, mirrors, &[])
    }

    /// Uploads `objects` then `mirrors`; `surfaces[m]` (where present) is
    /// the shiny surface of mirror drawable `m`, drawn by
    /// [`crate::low_level::Recorder::draw_mirror_surface`] and
    /// [`crate::low_level::Recorder::draw_textured_mirror`]. The first
    /// `surfaces.len()` mirror drawables are the weights of reflections
    /// (what the depth overlay, [`crate::Overlay::Depth`], makes neutral);
    /// the others are flat colours.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] naming `mirrors[m].surface` for a texture
    /// larger than the device allows or a non-finite uv map, and the errors
    /// of [`GpuScene::upload`].
    pub fn upload_with_surfaces(
        ctx: &GpuContext,
        layouts: &Layouts,
        objects: &[DrawObject],
        mirrors: &[DrawObject],
        surfaces: &[Option<Surface>],
    ) -> Result<GpuScene, GpuError> {
        Self::upload_with_fills(ctx, layouts, objects, mirrors, surfaces, 0..0)
    }

    /// [`GpuScene::upload_with_surfaces`], with the mirror drawables
    /// `window_fills` marked as window fills: background-coloured polygons
    /// a parent pass draws for a child (overlaid as the child's fills by
    /// [`crate::Overlay`]).
    ///
    /// # Errors
    ///
    /// Those of [`GpuScene::upload_with_surfaces`], and
    /// [`GpuError::InvalidInput`] for a range past the mirror drawables.
    pub fn upload_with_fills(
        ctx: &GpuContext,
        layouts: &Layouts,
        objects: &[DrawObject],
        mirrors: &[DrawObject],
        surfaces: &[Option<Surface>],
        window_fills: core::ops::Range<usize>,
    ) -> Result<GpuScene, GpuError> {
        if window_fills.end > mirrors.len() {
            return Err(GpuError::InvalidInput {
                what: "window_fills".into(),
                reason: format!("{window_fills:?} for {} mirror drawables", mirrors.len()),
            });
        }
        if surfaces.len() > mirrors.len() {
            return Err(GpuError::InvalidInput {
                what: "surfaces".into(),
                reason: format!(
                    "{} surfaces for {} mirror drawables",
                    surfaces.len(),
                    mirrors.len()
                ),
            });
        }
        let (vertices, indices, ranges) = pack(objects, mirrors)?;
        let colors: Vec<ObjectUniforms> = objects
            .iter()
            .chain(mirrors)
            .map(|o| ObjectUniforms::new(o.color))
            .collect();
        let mut colors = colors;
        for m in window_fills {
            let block = &mut colors[objects.len() + m];
            *block = block.as_window_fill();
        }
        for (m, surface) in surfaces.iter().enumerate() {
            let block = &mut colors[objects.len() + m];
            *block = block.as_weight();
            if let Some(surface) = surface {
                if !(surface.uv_u.is_finite() && surface.uv_v.is_finite()) {
                    return Err(GpuError::InvalidInput {
                        what: format!("mirrors[{m}].surface"),
                        reason: "non-finite uv map".into(),
                    });
                }
                let block = &mut colors[objects.len() + m];
                *block = block.with_surface(surface);
            }
        }
        let (surface_views, surface_bind_groups) =
            upload_surface_textures(ctx, layouts, mirrors.len(), surfaces)?;
        let colors = UniformArray::new(ctx, "speculum drawable colours", &colors)?;
        ctx.scoped("upload scene", |_| {
            let (vertices, indices) = geometry_buffers(ctx, &vertices, &indices);
            GpuScene {
                vertices,
                indices,
                color_bind_group: colors.bind_group(
                    ctx,
                    &layouts.object,
                    "speculum drawable colours bind group",
                ),
                colors,
                ranges,
                surface_views,
                surface_bind_groups,
                ray_cast_bind_group: None,
                ray_cast_buffer: None,
                ctx: ctx.clone(),
                id: NEXT_SCENE_ID.fetch_add(1, Ordering::Relaxed),
                object_count: objects.len(),
            }
        })
    }

    /// Uploads new meshes for the same drawables (the same objects and
    /// mirrors, in the same order and colours, tessellated anew): a new
    /// vertex and index buffer, everything else kept.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] when the counts differ from the upload's,
    /// and the errors of [`GpuScene::upload`].
    pub fn replace_meshes(
        &mut self,
        objects: &[DrawObject],
        mirrors: &[DrawObject],
    ) -> Result<(), GpuError> {
        if objects.len() != self.object_count || objects.len() + mirrors.len() != self.ranges.len()
        {
            return Err(GpuError::InvalidInput {
                what: "GpuScene::replace_meshes".into(),
                reason: format!(
                    "{} objects and {} mirrors for a scene uploaded with {} and {}",
                    objects.len(),
                    mirrors.len(),
                    self.object_count,
                    self.mirror_count()
                ),
            });
        }
        let (vertices, indices, ranges) = pack(objects, mirrors)?;
        let ctx = self.ctx.clone();
        let (vertex_buffer, index_buffer) = ctx.scoped("upload meshes", |_| {
            geometry_buffers(&ctx, &vertices, &indices)
        })?;
        self.vertices = vertex_buffer;
        self.indices = index_buffer;
        self.ranges = ranges;
        Ok(())
    }

    /// A number no other scene uploaded by this process has: what caches
    /// of bind groups that refer to the scene's textures are keyed by.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Whether the scene was uploaded to `ctx`'s device.
    pub fn is_on(&self, ctx: &GpuContext) -> bool {
        self.ctx.same_device(ctx)
    }

    /// Uploads the scene buffer that [`crate::low_level::ShaderKind::RayCast`] draws
    /// read (`prepare::raycast::scene_buffer`).
    ///
    /// # Errors
    ///
    /// [`GpuError::MissingFeature`] on a device without storage buffers in
    /// fragment shaders, [`GpuError::InvalidInput`] for a buffer larger
    /// than the device binds, and wgpu errors.
    pub fn set_ray_cast_scene(
        &mut self,
        ctx: &GpuContext,
        layouts: &Layouts,
        slots: &[[u32; 4]],
    ) -> Result<(), GpuError> {
        let bytes: &[u8] = bytemuck::cast_slice(slots);
        check_ray_cast(ctx, bytes.len() as u64)?;
        let layout = layouts
            .world
            .as_ref()
            .ok_or_else(|| no_storage_buffers(ctx))?;
        let (buffer, group) = ctx.scoped("upload ray-cast scene", |_| {
            let buffer = ctx.create_buffer(&wgpu::BufferDescriptor {
                label: Some("speculum ray-cast scene"),
                size: bytes.len() as u64,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            ctx.queue().write_buffer(&buffer, 0, bytes);
            let group = ctx.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("speculum ray-cast scene bind group"),
                layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 3,
                    resource: buffer.as_entire_binding(),
                }],
            });
            (buffer, group)
        })?;
        self.ray_cast_buffer = Some(buffer);
        self.ray_cast_bind_group = Some(group);
        Ok(())
    }

    /// Overwrites slot `index` of the ray-cast scene buffer (a frame's
    /// settings in its header, such as `max_bounces`): a write, no new
    /// buffer. Nothing happens without a ray-cast scene.
    pub fn write_ray_cast_slot(&self, index: usize, slot: [u32; 4]) {
        if let Some(buffer) = &self.ray_cast_buffer {
            self.ctx.queue().write_buffer(
                buffer,
                (index * 16) as u64,
                bytemuck::cast_slice(&[slot]),
            );
        }
    }

    /// Number of objects.
    pub fn object_count(&self) -> usize {
        self.object_count
    }

    /// Number of mirror polygons.
    pub fn mirror_count(&self) -> usize {
        self.ranges.len() - self.object_count
    }

    /// Mirror `m`'s surface texture (or the stand-in of a mirror without
    /// one), as the textured and glossy mirror shaders bind it.
    pub(crate) fn surface_view(&self, m: usize) -> Result<&wgpu::TextureView, GpuError> {
        self.surface_views
            .get(m)
            .ok_or_else(|| GpuError::InvalidInput {
                what: format!("mirror {m}"),
                reason: format!("the scene has {} mirrors", self.mirror_count()),
            })
    }

    /// The buffer range of drawable `index` (objects first, then mirrors).
    pub fn range(&self, index: usize) -> Option<MeshRange> {
        self.ranges.get(index).copied()
    }
}

/// The meshes of `objects` then `mirrors` in one vertex and one index
/// array, with each drawable's range.
#[allow(clippy::type_complexity)]
fn pack(
    objects: &[DrawObject],
    mirrors: &[DrawObject],
) -> Result<(Vec<Vertex>, Vec<u32>, Vec<MeshRange>), GpuError> {
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut indices: Vec<u32> = Vec::new();
    let mut ranges = Vec::with_capacity(objects.len() + mirrors.len());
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
    Ok((vertices, indices, ranges))
}

/// The vertex and index buffers holding `vertices` and `indices`.
fn geometry_buffers(
    ctx: &GpuContext,
    vertices: &[Vertex],
    indices: &[u32],
) -> (wgpu::Buffer, wgpu::Buffer) {
    let buffer = |label, bytes: &[u8], usage| {
        let b = ctx.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: bytes.len() as u64,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        ctx.queue().write_buffer(&b, 0, bytes);
        b
    };
    (
        buffer(
            "speculum vertices",
            bytemuck::cast_slice(vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        buffer(
            "speculum indices",
            bytemuck::cast_slice(indices),
            wgpu::BufferUsages::INDEX,
        ),
    )
}

/// Whether `ctx` can ray-cast: a read-only storage buffer in the fragment
/// stage holding `bytes`. `Err` says why not.
pub(crate) fn check_ray_cast(ctx: &GpuContext, bytes: u64) -> Result<(), GpuError> {
    let limits = ctx.device().limits();
    if limits.max_storage_buffers_per_shader_stage == 0 {
        return Err(no_storage_buffers(ctx));
    }
    let max = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if bytes > max {
        return Err(GpuError::InvalidInput {
            what: "scene".into(),
            reason: format!(
                "the ray-cast scene buffer needs {bytes} bytes, the device binds at most {max}: \
                 fewer or smaller meshes and textures, or `speculum trace`"
            ),
        });
    }
    Ok(())
}

/// The surface texture of each of `count` mirror drawables (the 1 x 1
/// stand-in where there is none) and its [`Layouts::surface`] bind group.
fn upload_surface_textures(
    ctx: &GpuContext,
    layouts: &Layouts,
    count: usize,
    surfaces: &[Option<Surface>],
) -> Result<(Vec<wgpu::TextureView>, Vec<wgpu::BindGroup>), GpuError> {
    let max = ctx.capabilities().max_texture_side;
    for (m, surface) in surfaces.iter().enumerate() {
        if let Some(Surface {
            base: SurfaceBase::Texture(t),
            ..
        }) = surface
            && (t.width == 0
                || t.height == 0
                || t.width > max
                || t.height > max
                || t.rgb.len() != t.width as usize * t.height as usize)
        {
            return Err(GpuError::InvalidInput {
                what: format!("mirrors[{m}].surface.texture"),
                reason: format!(
                    "{} is {} x {} texels ({} given) and this device takes textures of 1 to \
                     {max} texels a side",
                    t.file.display(),
                    t.width,
                    t.height,
                    t.rgb.len()
                ),
            });
        }
    }
    ctx.scoped("upload surface textures", |_| {
        let texture = |width: u32, height: u32, rgba: &[u8]| {
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let texture = ctx.create_texture(&wgpu::TextureDescriptor {
                label: Some("speculum surface texture"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            ctx.queue().write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                rgba,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * width),
                    rows_per_image: Some(height),
                },
                size,
            );
            ctx.create_texture_view(&texture, &wgpu::TextureViewDescriptor::default())
        };
        let stand_in = texture(1, 1, &[0, 0, 0, 255]);
        let views: Vec<wgpu::TextureView> = (0..count)
            .map(|m| match surfaces.get(m) {
                Some(Some(Surface {
                    base: SurfaceBase::Texture(t),
                    ..
                })) => {
                    let rgba: Vec<u8> =
                        t.rgb.iter().flat_map(|c| [c[0], c[1], c[2], 255]).collect();
                    texture(t.width, t.height, &rgba)
                }
                _ => stand_in.clone(),
            })
            .collect();
        let groups = views
            .iter()
            .map(|view| {
                ctx.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("speculum surface texture bind group"),
                    layout: &layouts.surface,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(view),
                    }],
                })
            })
            .collect();
        (views, groups)
    })
}
