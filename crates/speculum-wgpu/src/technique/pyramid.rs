//! A glossy reflection's pyramid: the reflection's rectangle averaged down
//! by halves, level after level, so that each tap of a rough mirror's
//! filter (`glossy.wgsl`, [`speculum::glossy_taps`]) reads the reflection
//! blurred over the share of the lobe it stands for, and a few taps cover
//! a wide lobe.
//!
//! ```text
//! level 0      a copy of the reflection's rectangle w x h (from its render target's top-left corner)
//! level k      ceil(w / 2^k) x ceil(h / 2^k): texel (i, j) = the mean of level k-1's texels
//!              (2i, 2j), (2i+1, 2j), (2i, 2j+1), (2i+1, 2j+1), the rectangle's edge repeated
//!              past it (pyramid.wgsl); so the mean of the 2^k x 2^k reflection texels whose
//!              centre is 2^k (i + 1/2, j + 1/2)
//! levels       0 to L, L = min(8, ceil(log2(max(W, H)))) (at least 1) for the render target's
//!              W x H (W >= w, H >= h: the target is kept between frames and only grows)
//! atlas        one texture of one mip level, (W' + W'/2) x H' for W x H rounded up to multiples
//!              of 2^L: level 0 at (0, 0), level k >= 1 at (W', H' - H' / 2^(k-1))
//! ```
//!
//! A pyramid is made for a reflection texture when a mirror first reads it
//! prefiltered, and only where its atlas fits the device's largest texture
//! ([`Pyramid::fits`]; otherwise the mirror reads 16 point taps).
//!
//! Read bilinearly at a point between its texels, level `k >= 1` is the
//! reflection blurred by a kernel of variance about `4^k / 4 - 1/12`
//! texels² per axis (the box's `(4^k - 1) / 12` and the bilinear tent's
//! `4^k / 6` on average); level 0 read at a texel's centre is that texel.
//!
//! The levels lie side by side in one image, not in mip levels: a tap's
//! level is a number that differs from pixel to pixel, and OpenGL ES
//! (wgpu's GL backend, on llvmpipe) reads a mip level chosen per pixel
//! as if the pixels of a 2 x 2 quad shared it. Each level is drawn into
//! a scratch image, reading the level above, then copied into the atlas
//! (a texture cannot be read while drawn into).

use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::formats::COLOR_FORMAT;
use crate::gpu::target::RenderTarget;

/// The most levels a pyramid has below the reflection itself: level 8
/// averages 256 x 256 texels.
pub(crate) const MAX_LEVELS: u32 = 8;

const PYRAMID_WGSL: &str = include_str!("../draw/shaders/pyramid.wgsl");

/// The levels of the pyramid of a `width` x `height` rectangle: enough to
/// average it down to one texel, at most [`MAX_LEVELS`], at least 1.
pub(crate) fn level_count(width: u32, height: u32) -> u32 {
    let side = width.max(height).max(2);
    // ceil(log2(side)) for side >= 2.
    (u32::BITS - (side - 1).leading_zeros()).min(MAX_LEVELS)
}

/// The size of level `k` of a `width` x `height` rectangle:
/// `ceil(width / 2^k) x ceil(height / 2^k)`.
pub(crate) fn level_size((width, height): (u32, u32), k: u32) -> (u32, u32) {
    let up = |n: u32| n.div_ceil(1 << k);
    (up(width), up(height))
}

/// Where level `k` starts in the atlas of a (rounded) `base` size.
pub(crate) fn level_origin(base: (u32, u32), k: u32) -> (u32, u32) {
    if k == 0 {
        (0, 0)
    } else {
        (base.0, base.1 - (base.1 >> (k - 1)))
    }
}

/// The per-level uniforms of `pyramid.wgsl`: where the level above lies
/// and its size, where this level lies.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LevelUniforms {
    source: [u32; 4],
    dest: [u32; 4],
}

/// The downsampling pipeline, one per texture pool (made when a glossy
/// mirror first needs a pyramid).
#[derive(Debug)]
pub(crate) struct Downsample {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

impl Downsample {
    /// Compiles `pyramid.wgsl` into a pipeline that writes [`COLOR_FORMAT`].
    pub(crate) fn new(ctx: &GpuContext) -> Result<Downsample, GpuError> {
        ctx.scoped("create glossy pyramid pipeline", |_| {
            let layout = ctx.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("speculum glossy pyramid layout"),
                entries: &[
                    wgpu::BindGroupLayoutEntry {
                        binding: 0,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Float { filterable: false },
                            view_dimension: wgpu::TextureViewDimension::D2,
                            multisampled: false,
                        },
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 1,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Buffer {
                            ty: wgpu::BufferBindingType::Uniform,
                            has_dynamic_offset: false,
                            min_binding_size: wgpu::BufferSize::new(core::mem::size_of::<
                                LevelUniforms,
                            >()
                                as u64),
                        },
                        count: None,
                    },
                ],
            });
            let pipeline_layout = ctx.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("speculum glossy pyramid pipeline layout"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            let module = ctx.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("speculum glossy pyramid shader"),
                source: wgpu::ShaderSource::Wgsl(PYRAMID_WGSL.into()),
            });
            let pipeline = ctx.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("speculum glossy pyramid pipeline"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_pyramid"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_pyramid"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            });
            Downsample { pipeline, layout }
        })
    }
}

/// The pyramid of one reflection texture (a [`RenderTarget`] of one
/// sample), kept with it between frames.
#[derive(Debug)]
pub(crate) struct Pyramid {
    /// Every level, side by side (the module docs), as the filter reads it.
    atlas: wgpu::Texture,
    atlas_view: wgpu::TextureView,
    /// Each level is drawn here, then copied into `atlas`.
    scratch: wgpu::Texture,
    scratch_view: wgpu::TextureView,
    /// The rounded base size the atlas is laid out for.
    base: (u32, u32),
    /// Per level 1 to L: its uniforms and the bind group that reads the
    /// atlas with them.
    levels: Vec<(wgpu::Buffer, wgpu::BindGroup)>,
}

/// The rounded base size and the atlas size of the pyramid of a `width`
/// x `height` render target.
fn atlas_size(width: u32, height: u32) -> ((u32, u32), (u32, u32)) {
    let count = level_count(width, height);
    // Level k then holds ceil(side / 2^k) for every side up to the base's.
    let round = |side: u32| side.div_ceil(1 << count) << count;
    let rounded = (round(width), round(height));
    (rounded, (rounded.0 + rounded.0 / 2, rounded.1))
}

impl Pyramid {
    /// Whether the pyramid of `base` fits the device's largest texture
    /// (its atlas is half again as wide as the render target, rounded up);
    /// where it does not, the filter reads point taps.
    pub(crate) fn fits(ctx: &GpuContext, base: &RenderTarget) -> bool {
        let (_, (w, h)) = atlas_size(base.width(), base.height());
        let max = ctx.capabilities().max_texture_side;
        w <= max && h <= max
    }

    /// The pyramid of `base` (of one sample): levels for any rectangle
    /// that fits `base`.
    pub(crate) fn new(
        ctx: &GpuContext,
        downsample: &Downsample,
        base: &RenderTarget,
    ) -> Result<Pyramid, GpuError> {
        let count = level_count(base.width(), base.height());
        let (rounded, (width, height)) = atlas_size(base.width(), base.height());
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        ctx.scoped("create glossy pyramid", |_| {
            let make = |label, usage| {
                let texture = ctx.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: COLOR_FORMAT,
                    usage,
                    view_formats: &[],
                });
                let view = ctx.create_texture_view(
                    &texture,
                    &wgpu::TextureViewDescriptor {
                        label: Some(label),
                        ..Default::default()
                    },
                );
                (texture, view)
            };
            let (atlas, atlas_view) = make(
                "speculum glossy pyramid",
                wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            );
            let (scratch, scratch_view) = make(
                "speculum glossy pyramid scratch",
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            );
            let levels = (1..=count)
                .map(|_| {
                    let uniforms = ctx.create_buffer(&wgpu::BufferDescriptor {
                        label: Some("speculum glossy pyramid level uniforms"),
                        size: core::mem::size_of::<LevelUniforms>() as u64,
                        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    });
                    let group = ctx.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some("speculum glossy pyramid level bind group"),
                        layout: &downsample.layout,
                        entries: &[
                            wgpu::BindGroupEntry {
                                binding: 0,
                                resource: wgpu::BindingResource::TextureView(&atlas_view),
                            },
                            wgpu::BindGroupEntry {
                                binding: 1,
                                resource: uniforms.as_entire_binding(),
                            },
                        ],
                    });
                    (uniforms, group)
                })
                .collect();
            Pyramid {
                atlas,
                atlas_view,
                scratch,
                scratch_view,
                base: rounded,
                levels,
            }
        })
    }

    /// How many levels it has below the reflection (1 to [`MAX_LEVELS`]).
    pub(crate) fn levels(&self) -> u32 {
        self.levels.len() as u32
    }

    /// The rounded base size its atlas is laid out for ([`level_origin`]).
    pub(crate) fn base(&self) -> (u32, u32) {
        self.base
    }

    /// The atlas, for the glossy filter.
    pub(crate) fn view(&self) -> &wgpu::TextureView {
        &self.atlas_view
    }

    /// Records the levels of the reflection `base`'s rectangle `rect` (its
    /// width and height, in the top-left corner): its copy into level 0,
    /// then per level a render pass that averages the level above into the
    /// scratch image and the copy of that into the atlas.
    pub(crate) fn record(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        downsample: &Downsample,
        base: &RenderTarget,
        rect: (u32, u32),
    ) {
        let extent = |(width, height): (u32, u32)| wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        encoder.copy_texture_to_texture(
            base.resolved_texture().as_image_copy(),
            at(&self.atlas, (0, 0)),
            extent(rect),
        );
        for (k, (uniforms, group)) in (1..).zip(&self.levels) {
            let (source, target) = (level_size(rect, k - 1), level_size(rect, k));
            let (from, to) = (level_origin(self.base, k - 1), level_origin(self.base, k));
            let level = LevelUniforms {
                source: [from.0, from.1, source.0, source.1],
                dest: [to.0, to.1, 0, 0],
            };
            ctx.queue()
                .write_buffer(uniforms, 0, bytemuck::bytes_of(&level));
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("speculum glossy pyramid level"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.scratch_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&downsample.pipeline);
            pass.set_bind_group(0, group, &[]);
            pass.set_scissor_rect(to.0, to.1, target.0, target.1);
            pass.draw(0..3, 0..1);
            drop(pass);
            encoder.copy_texture_to_texture(
                at(&self.scratch, to),
                at(&self.atlas, to),
                extent(target),
            );
        }
    }
}

/// `texture` from the texel `(x, y)`, for a copy.
fn at(texture: &wgpu::Texture, (x, y): (u32, u32)) -> wgpu::TexelCopyTextureInfo<'_> {
    wgpu::TexelCopyTextureInfo {
        texture,
        mip_level: 0,
        origin: wgpu::Origin3d { x, y, z: 0 },
        aspect: wgpu::TextureAspect::All,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_average_the_rectangle_down_to_one_texel() {
        assert_eq!(level_count(1, 1), 1);
        assert_eq!(level_count(2, 1), 1);
        assert_eq!(level_count(3, 2), 2);
        assert_eq!(level_count(4, 4), 2);
        assert_eq!(level_count(5, 3), 3);
        assert_eq!(level_count(160, 120), 8);
        assert_eq!(level_count(1280, 720), MAX_LEVELS);
        for (w, h) in [(5, 3), (160, 120), (7, 1), (2, 2)] {
            let last = level_size((w, h), level_count(w, h));
            assert_eq!(last, (1, 1), "{w} x {h}");
        }
        assert_eq!(level_size((5, 3), 1), (3, 2));
        assert_eq!(level_size((5, 3), 2), (2, 1));
    }

    #[test]
    fn the_levels_lie_side_by_side_without_overlap() {
        // A 160 x 120 base (8 levels) rounds to 256 x 256: the atlas is
        // 384 x 256, level 1 at (256, 0), level 2 below it, and so on.
        let base = (256, 256);
        assert_eq!(level_origin(base, 0), (0, 0));
        assert_eq!(level_origin(base, 1), (256, 0));
        assert_eq!(level_origin(base, 2), (256, 128));
        assert_eq!(level_origin(base, 3), (256, 192));
        let mut rows = Vec::new();
        for k in 1..=8 {
            let (x, y) = level_origin(base, k);
            let (w, h) = level_size(base, k);
            assert!(x + w <= 384 && y + h <= 256, "level {k}");
            rows.push((y, y + h));
        }
        for pair in rows.windows(2) {
            assert!(pair[0].1 <= pair[1].0, "{rows:?}");
        }
    }
}
