//! The renderer: pipelines, frames, and the direct (mirror-free) draw path.
//!
//! ```text
//! render_direct   clear to background, draw every object once with the camera,
//!                 read back: the image of a scene without mirrors
//! record_frame    one render pass on a target with a set of pass blocks; the body
//!                 issues Recorder operations (the plan executor's entry point)
//! ```

use speculum::glam::Mat4;

use crate::context::GpuContext;
use crate::depth_order::DepthOrder;
use crate::error::GpuError;
use crate::gpu_scene::{DrawObject, GpuScene};
use crate::pipeline::{DrawState, PipelineCache};
use crate::profiler::{GpuProfiler, PassTiming};
use crate::recorder::Recorder;
use crate::shading::Shading;
use crate::target::{Image, RenderTarget};
use crate::uniforms::{PassUniforms, UniformArray};

/// A camera as the rasteriser sees it.
///
/// ```text
/// clip = projection * view * world    (column vectors, column-major)
/// z / w in [0, 1] (DepthOrder::Standard) or [1, 0] (DepthOrder::Reversed)
/// x / w = -1 is the left edge, y / w = +1 the top edge of the image
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraMatrices {
    /// World to view.
    pub view: Mat4,
    /// View to clip.
    pub projection: Mat4,
}

impl CameraMatrices {
    fn validate(&self) -> Result<(), GpuError> {
        for (what, m) in [
            ("camera.view", self.view),
            ("camera.projection", self.projection),
        ] {
            if !m.is_finite() {
                return Err(GpuError::InvalidInput {
                    what: what.into(),
                    reason: "non-finite matrix entry".into(),
                });
            }
        }
        Ok(())
    }
}

/// Image size, sampling, background, shading and depth convention of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Samples per pixel: 1 or 4.
    pub samples: u32,
    /// Linear RGB of pixels that show nothing.
    pub background: [f32; 3],
    /// The shading model.
    pub shading: Shading,
    /// The depth convention of the projection.
    pub depth: DepthOrder,
    /// Measure the GPU time of each render pass (where timestamps exist);
    /// see [`Renderer::last_timings`].
    pub profile: bool,
}

impl FrameSettings {
    /// `width` x `height`, one sample, black background, unlit, standard
    /// depth, no profiling.
    pub fn new(width: u32, height: u32) -> FrameSettings {
        FrameSettings {
            width,
            height,
            samples: 1,
            background: [0.0; 3],
            shading: Shading::Unlit,
            depth: DepthOrder::Standard,
            profile: false,
        }
    }
}

/// What a render pass starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadMode {
    /// Clear colour to `background`, depth to the far value, stencil to 0.
    Clear {
        /// Linear RGB.
        background: [f32; 3],
        /// Which far value.
        depth: DepthOrder,
    },
    /// Keep what the target holds.
    Keep,
}

/// Renders frames on one device.
#[derive(Debug)]
pub struct Renderer {
    ctx: GpuContext,
    pipelines: PipelineCache,
    profiler: Option<GpuProfiler>,
    timings: Vec<PassTiming>,
    /// The virtual-vertex method's refined objects of the last frame.
    pub(crate) curved_cache: crate::curved::CurvedCache,
}

impl Renderer {
    /// The most passes profiled in one frame.
    pub const PROFILED_PASSES: u32 = 256;

    /// A renderer on `ctx`: compiles the shaders.
    pub fn new(ctx: &GpuContext) -> Result<Renderer, GpuError> {
        Ok(Renderer {
            ctx: ctx.clone(),
            pipelines: PipelineCache::new(ctx)?,
            profiler: None,
            timings: Vec::new(),
            curved_cache: crate::curved::CurvedCache::default(),
        })
    }

    /// The context.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// The pipeline cache.
    pub fn pipelines(&mut self) -> &mut PipelineCache {
        &mut self.pipelines
    }

    /// GPU times of the passes recorded with a profile label since the last
    /// [`Renderer::clear_timings`] ([`Renderer::render_direct`] clears them
    /// first). Empty without timestamp queries.
    pub fn last_timings(&self) -> &[PassTiming] {
        &self.timings
    }

    /// Forgets the collected pass timings.
    pub fn clear_timings(&mut self) {
        self.timings.clear();
    }

    /// Uploads drawables for [`Renderer::record_frame`].
    pub fn upload_scene(
        &self,
        objects: &[DrawObject],
        mirrors: &[DrawObject],
    ) -> Result<GpuScene, GpuError> {
        GpuScene::upload(&self.ctx, self.pipelines.layouts(), objects, mirrors)
    }

    /// Uploads drawables with shiny mirror surfaces (see
    /// [`GpuScene::upload_with_surfaces`]).
    pub fn upload_scene_with_surfaces(
        &self,
        objects: &[DrawObject],
        mirrors: &[DrawObject],
        surfaces: &[Option<speculum_scene::Surface>],
    ) -> Result<GpuScene, GpuError> {
        GpuScene::upload_with_surfaces(
            &self.ctx,
            self.pipelines.layouts(),
            objects,
            mirrors,
            surfaces,
        )
    }

    /// The group-2 bind group of [`crate::ShaderKind::TexturedMirror`]:
    /// `target`'s resolved colour, the projective texture matrix that maps
    /// world points to its texture coordinates, and the surface texture of
    /// mirror drawable `mirror` of `scene` (its 1 x 1 stand-in for a plain
    /// mirror).
    pub fn reflection_binding(
        &self,
        target: &RenderTarget,
        texture_matrix: Mat4,
        scene: &GpuScene,
        mirror: usize,
    ) -> Result<wgpu::BindGroup, GpuError> {
        let surface = scene
            .surface_views
            .get(mirror)
            .ok_or_else(|| GpuError::InvalidInput {
                what: format!("mirror {mirror}"),
                reason: format!("the scene has {} mirrors", scene.mirror_count()),
            })?;
        if !texture_matrix.is_finite() {
            return Err(GpuError::InvalidInput {
                what: "texture matrix".into(),
                reason: "non-finite entry".into(),
            });
        }
        let layouts = self.pipelines.layouts();
        self.ctx
            .scoped("create reflection texture binding", |device| {
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("speculum texture matrix"),
                    size: 64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                self.ctx.queue().write_buffer(
                    &buffer,
                    0,
                    bytemuck::cast_slice(&texture_matrix.to_cols_array()),
                );
                let view = target
                    .resolved_texture()
                    .create_view(&wgpu::TextureViewDescriptor::default());
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("speculum reflection texture bind group"),
                    layout: &layouts.texture,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(&view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: buffer.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: wgpu::BindingResource::TextureView(surface),
                        },
                    ],
                })
            })
    }

    /// Renders `objects` from `camera`, without mirrors, and reads the image
    /// back.
    pub fn render_direct(
        &mut self,
        camera: &CameraMatrices,
        objects: &[DrawObject],
        settings: &FrameSettings,
    ) -> Result<Image, GpuError> {
        camera.validate()?;
        settings.shading.validate()?;
        self.clear_timings();
        let target =
            RenderTarget::new(&self.ctx, settings.width, settings.height, settings.samples)?;
        let scene = self.upload_scene(objects, &[])?;
        let passes = [PassUniforms::new(
            camera.view,
            camera.projection,
            None,
            &settings.shading,
        )];
        let state = DrawState::opaque(settings.depth);
        let profile = settings.profile.then_some("direct");
        self.record_frame(
            &target,
            &scene,
            &passes,
            LoadMode::Clear {
                background: settings.background,
                depth: settings.depth,
            },
            profile,
            |rec| {
                rec.use_pass(0)?;
                for k in 0..objects.len() {
                    rec.draw_object(k, &state)?;
                }
                Ok(())
            },
        )?;
        target.read_image(&self.ctx)
    }

    /// Records and submits one render pass on `target`: `passes` are uploaded
    /// as pass blocks, then `body` draws with a [`Recorder`]. With
    /// `profile_label`, the pass is timed (see [`Renderer::last_timings`]).
    /// wgpu errors of the whole frame come back as `Err`.
    pub fn record_frame(
        &mut self,
        target: &RenderTarget,
        scene: &GpuScene,
        passes: &[PassUniforms],
        load: LoadMode,
        profile_label: Option<&str>,
        body: impl FnOnce(&mut Recorder<'_>) -> Result<(), GpuError>,
    ) -> Result<(), GpuError> {
        if profile_label.is_some() && self.profiler.is_none() {
            self.profiler = GpuProfiler::new(&self.ctx, Self::PROFILED_PASSES)?;
        }
        let uniforms = UniformArray::new(&self.ctx, "speculum pass uniforms", passes)?;
        let ctx = self.ctx.clone();
        let pipelines = &mut self.pipelines;
        let profiler = &mut self.profiler;
        ctx.scoped("record frame", |device| -> Result<(), GpuError> {
            let bind_group = uniforms.bind_group(
                device,
                &pipelines.layouts().pass,
                "speculum pass bind group",
            );
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("speculum frame encoder"),
            });
            let (color_load, depth_load, stencil_load) = match load {
                LoadMode::Clear { background, depth } => (
                    wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(background[0]),
                        g: f64::from(background[1]),
                        b: f64::from(background[2]),
                        a: 1.0,
                    }),
                    wgpu::LoadOp::Clear(depth.far()),
                    wgpu::LoadOp::Clear(0),
                ),
                LoadMode::Keep => (wgpu::LoadOp::Load, wgpu::LoadOp::Load, wgpu::LoadOp::Load),
            };
            let timestamp_writes = match (profile_label, profiler.as_mut()) {
                (Some(label), Some(p)) => p.timestamp_writes(label),
                _ => None,
            };
            let body_result = {
                let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("speculum render pass"),
                    color_attachments: &[Some(target.color_attachment(color_load))],
                    depth_stencil_attachment: Some(
                        target.depth_stencil_attachment(depth_load, stencil_load),
                    ),
                    timestamp_writes,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                let mut recorder = Recorder {
                    pass,
                    pipelines,
                    scene,
                    pass_uniforms: &uniforms,
                    pass_bind_group: &bind_group,
                    samples: target.samples(),
                    size: (target.width(), target.height()),
                    current_pass: None,
                };
                let result = body(&mut recorder);
                // wgpu's GL backend resolves multisampled targets with a
                // framebuffer blit, which the scissor test still clips: end
                // every pass with the whole target as scissor.
                recorder.clear_scissor();
                result
            };
            // A failed body is not submitted: its timestamp slots are dropped.
            if let (Some(_), Some(p)) = (profile_label, profiler.as_mut()) {
                if body_result.is_err() {
                    p.discard();
                } else {
                    p.resolve(&mut encoder);
                }
            }
            body_result?;
            ctx.queue().submit([encoder.finish()]);
            Ok(())
        })??;
        if let (Some(_), Some(p)) = (profile_label, self.profiler.as_mut()) {
            self.timings.extend(p.read(&self.ctx)?);
        }
        Ok(())
    }
}
