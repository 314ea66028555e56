//! What a renderer keeps between frames besides its pipelines: the pass
//! uniforms, the depth-stencil (and multisampled colour) attachments, the
//! texture technique's pool and the profiler; each made again only when it
//! no longer fits. A multiview frame has its own pass uniforms (both eyes'
//! blocks, bound twice) and a depth-stencil of two layers.

use crate::draw::blocks::PassUniforms;
use crate::draw::pipeline::PipelineCache;
use crate::draw::recorder::PassTarget;
use crate::error::GpuError;
use crate::frame::target::FrameTarget;
use crate::gpu::context::GpuContext;
use crate::gpu::formats::DepthOrder;
use crate::gpu::profiler::GpuProfiler;
use crate::gpu::target::copyable_texture;
use crate::gpu::uniform_array::UniformArray;
use crate::technique::texture::TexturePool;

/// The most passes profiled in one frame.
pub(crate) const PROFILED_PASSES: u32 = 256;

/// The renderer's own textures of a frame: depth-stencil and, with MSAA,
/// the multisampled colour that resolves into the caller's target; of two
/// layers (viewed as a 2D array) for a multiview frame.
#[derive(Debug)]
pub(super) struct Attachments {
    /// Width, height, colour format, samples and layers.
    key: (u32, u32, wgpu::TextureFormat, u32, u32),
    depth_stencil: wgpu::TextureView,
    multisampled: Option<wgpu::TextureView>,
}

impl Attachments {
    /// The frame's render pass target: the caller's `target` (through the
    /// multisampled texture with MSAA) cleared to `clear`, the depth-stencil
    /// to the far depth of `depth` and stencil 0, counting occlusion into
    /// `occlusion_queries`.
    pub(super) fn pass_target<'a>(
        &'a self,
        target: &FrameTarget<'a>,
        clear: [f32; 3],
        depth: DepthOrder,
        occlusion_queries: Option<&'a wgpu::QuerySet>,
    ) -> PassTarget<'a> {
        let [r, g, b] = clear;
        let clear = wgpu::Color {
            r: f64::from(r),
            g: f64::from(g),
            b: f64::from(b),
            a: 1.0,
        };
        let color = match &self.multisampled {
            None => wgpu::RenderPassColorAttachment {
                view: target.view,
                depth_slice: None,
                resolve_target: None,
                ops: keep(wgpu::LoadOp::Clear(clear)),
            },
            // The multisampled texture keeps its samples between the render
            // passes of one frame; the caller's target gets their average.
            Some(multisampled) => wgpu::RenderPassColorAttachment {
                view: multisampled,
                depth_slice: None,
                resolve_target: Some(target.view),
                ops: keep(wgpu::LoadOp::Clear(clear)),
            },
        };
        let (width, height, format, samples, _) = self.key;
        PassTarget {
            color,
            depth_stencil: wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_stencil,
                depth_ops: Some(keep(wgpu::LoadOp::Clear(depth.far()))),
                stencil_ops: Some(keep(wgpu::LoadOp::Clear(0))),
            },
            format,
            samples,
            size: (width, height),
            occlusion_queries,
        }
    }
}

/// Everything a renderer keeps between frames besides its pipelines.
#[derive(Debug, Default)]
pub(crate) struct FrameResources {
    /// What each view of a frame draws with: `[0]` a mono frame's and a
    /// stereo frame's left eye's, `[1]` the right eye's (made at the first
    /// stereo frame). An eye has its own, as the two eyes are recorded into
    /// one encoder and each writes its uniforms before the submission.
    pub(super) views: [ViewResources; 2],
    /// The pass uniforms of a multiview frame (made at the first one):
    /// both eyes' blocks, bound to group 0 of
    /// [`crate::draw::pipeline::Layouts::pass_multiview`].
    pub(super) multiview: Option<(UniformArray, wgpu::BindGroup)>,
    pub(super) attachments: Option<Attachments>,
    /// What a multisampled stereo eye drawn per eye into one layer of a
    /// layered target resolves into (made at the first such frame), then
    /// copied into its layer ([`FrameResources::layer_resolve`]).
    pub(super) layer_resolve: Option<LayerResolve>,
    pub(crate) profiler: Option<GpuProfiler>,
}

/// A single-sample colour texture of one size and format, and its view.
#[derive(Debug)]
pub(super) struct LayerResolve {
    key: (u32, u32, wgpu::TextureFormat),
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl FrameResources {
    /// The texture (and its view) a multisampled eye of a `size` stereo
    /// frame of `format`, drawn per eye into one layer of a layered target,
    /// resolves into before it is copied into its layer: resolving into a
    /// view of layer 1 left layer 1 empty and overwrote layer 0 on lavapipe
    /// (Mesa 22.3.6; `tests/stereo.rs`, `layers_hold_what_two_views_hold`).
    /// Made again only when the size or format changes.
    pub(super) fn layer_resolve(
        &mut self,
        ctx: &GpuContext,
        (width, height): (u32, u32),
        format: wgpu::TextureFormat,
    ) -> Result<(wgpu::Texture, wgpu::TextureView), GpuError> {
        let key = (width, height, format);
        if self.layer_resolve.as_ref().is_none_or(|r| r.key != key) {
            let made = ctx.scoped("create the stereo eye's resolve texture", |_| {
                let label = "speculum stereo eye resolve";
                let texture = copyable_texture(ctx, label, (width, height), format);
                let view = ctx.create_texture_view(&texture, &Default::default());
                LayerResolve { key, texture, view }
            })?;
            self.layer_resolve = Some(made);
        }
        let made = self
            .layer_resolve
            .as_ref()
            .ok_or_else(|| GpuError::InvalidInput {
                what: "stereo eye resolve texture".into(),
                reason: "not made".into(),
            })?;
        Ok((made.texture.clone(), made.view.clone()))
    }
}

/// The pass uniforms and the texture technique's pool of one view.
#[derive(Debug, Default)]
pub(super) struct ViewResources {
    pub(super) uniforms: Option<(UniformArray, wgpu::BindGroup)>,
    pub(super) textures: TexturePool,
}

/// `load`, then stored.
fn keep<T>(load: wgpu::LoadOp<T>) -> wgpu::Operations<T> {
    wgpu::Operations {
        load,
        store: wgpu::StoreOp::Store,
    }
}

/// Writes `blocks` into the renderer's uniform buffer, made or grown (with
/// its bind group) only when it is missing or too small. With `multiview`
/// the bind group is of [`crate::draw::pipeline::Layouts::pass_multiview`]
/// (the buffer at both bindings), else of `Layouts::pass`.
pub(super) fn write_uniforms<'u>(
    uniforms: &'u mut Option<(UniformArray, wgpu::BindGroup)>,
    ctx: &GpuContext,
    pipelines: &PipelineCache,
    blocks: &[PassUniforms],
    multiview: bool,
) -> Result<(&'u UniformArray, &'u wgpu::BindGroup), GpuError> {
    let layouts = pipelines.layouts();
    let (layout, bindings, label) = if multiview {
        let layout = layouts
            .pass_multiview
            .as_ref()
            .ok_or_else(|| GpuError::InvalidInput {
                what: "multiview frame".into(),
                reason: "the device was created without Features::MULTIVIEW".into(),
            })?;
        (layout, 2, "speculum multiview pass bind group")
    } else {
        (&layouts.pass, 1, "speculum pass bind group")
    };
    let bind = |array: &UniformArray| {
        ctx.scoped("bind pass uniforms", |_| {
            array.bind_group_of(ctx, layout, label, bindings)
        })
    };
    match uniforms {
        Some((array, group)) => {
            if array.write(ctx, blocks)? {
                *group = bind(array)?;
            }
        }
        None => {
            let array = UniformArray::new(ctx, "speculum pass uniforms", blocks)?;
            let group = bind(&array)?;
            *uniforms = Some((array, group));
        }
    }
    let (array, group) = uniforms.as_ref().ok_or_else(|| GpuError::InvalidInput {
        what: "frame uniforms".into(),
        reason: "not written".into(),
    })?;
    Ok((array, group))
}

/// The depth-stencil (and multisampled colour) textures for a `width` x
/// `height` target of `format` at `samples`, of `layers` layers (1, or 2
/// for a multiview frame), made again only when one of those changes.
pub(super) fn fit_attachments<'a>(
    attachments: &'a mut Option<Attachments>,
    ctx: &GpuContext,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    samples: u32,
    layers: u32,
) -> Result<&'a Attachments, GpuError> {
    let key = (width, height, format, samples, layers);
    if attachments.as_ref().is_none_or(|a| a.key != key) {
        let made = ctx.scoped("create frame attachments", |_| {
            let texture = |label, format, usage| {
                let t = ctx.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: layers,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                });
                let dimension = if layers > 1 {
                    wgpu::TextureViewDimension::D2Array
                } else {
                    wgpu::TextureViewDimension::D2
                };
                ctx.create_texture_view(
                    &t,
                    &wgpu::TextureViewDescriptor {
                        dimension: Some(dimension),
                        ..Default::default()
                    },
                )
            };
            Attachments {
                key,
                depth_stencil: texture(
                    "speculum frame depth-stencil",
                    ctx.capabilities().depth_stencil_format(),
                    wgpu::TextureUsages::RENDER_ATTACHMENT,
                ),
                multisampled: (samples > 1).then(|| {
                    texture(
                        "speculum frame multisampled colour",
                        format,
                        wgpu::TextureUsages::RENDER_ATTACHMENT,
                    )
                }),
            }
        })?;
        *attachments = Some(made);
    }
    attachments.as_ref().ok_or_else(|| GpuError::InvalidInput {
        what: "frame attachments".into(),
        reason: "not made".into(),
    })
}
