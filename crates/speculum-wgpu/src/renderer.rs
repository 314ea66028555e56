//! The renderer: pipelines and the resources frames reuse, the per-frame
//! API, and the low-level draw path.
//!
//! ```text
//! prepare         a scene uploaded once (PreparedScene)
//! draw            one frame of a prepared scene into the caller's encoder and target, from
//!                 any camera (crate::frame); steady frames create no GPU object
//! read_timings    after the caller submitted a profiled frame: its render passes' GPU times
//! render_direct   clear to background, draw every object once with the camera,
//!                 read back: the image of a scene without mirrors
//! record_frame    one render pass on a target with a set of pass blocks; the body
//!                 issues Recorder operations (the low-level entry point)
//! ```

use speculum_scene::{Scene, Shading};

use crate::camera::{CameraMatrices, FrameCamera};
use crate::draw::blocks::PassUniforms;
use crate::draw::gpu_scene::{DrawObject, GpuScene};
use crate::draw::pipeline::PipelineCache;
use crate::draw::recorder::{PassInputs, PassTarget, Recorder};
use crate::draw::state::DrawState;
use crate::error::GpuError;
use crate::frame::resources::{FrameResources, PROFILED_PASSES};
use crate::frame::target::{FrameReport, FrameTarget, StereoReport, StereoTarget};
use crate::gpu::context::GpuContext;
use crate::gpu::formats::{COLOR_FORMAT, DepthOrder};
use crate::gpu::profiler::{GpuProfiler, PassTiming};
use crate::gpu::target::RenderTarget;
use crate::gpu::uniform_array::UniformArray;
use crate::options::{CurvedOptions, RenderOptions};
use crate::prepared::PreparedScene;
use speculum_scene::Rgba8Image;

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
///
/// ```
/// use speculum_scene::Scene;
/// use speculum_wgpu::{FrameCamera, FrameTarget, GpuContext, RenderOptions, Renderer};
/// let Ok(ctx) = GpuContext::from_env() else { return };
/// let scene = Scene::from_json_str(r#"{
///   "camera": {"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 32, "height": 24},
///   "background": [0, 0, 0], "max_bounces": 2,
///   "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
///                "half_size": [2, 2], "reflectance": [0.8, 0.8, 0.8]}] }"#, "doc.json").unwrap();
/// let mut renderer = Renderer::new(&ctx).unwrap();
/// let mut prepared = renderer.prepare(&scene).unwrap();          // once per scene
/// let texture = ctx.device().create_texture(&wgpu::TextureDescriptor {
///     label: Some("my frame"),
///     size: wgpu::Extent3d { width: 64, height: 48, depth_or_array_layers: 1 },
///     mip_level_count: 1, sample_count: 1, dimension: wgpu::TextureDimension::D2,
///     format: wgpu::TextureFormat::Rgba8UnormSrgb,
///     usage: wgpu::TextureUsages::RENDER_ATTACHMENT, view_formats: &[],
/// });
/// let view = texture.create_view(&Default::default());
/// for step in 0..3 {                                             // every frame
///     let eye = speculum::glam::Vec3::new(0.3 * step as f32, 1.0, 4.0);
///     let camera = FrameCamera::look_at(eye, speculum::glam::Vec3::ZERO,
///                                       speculum::glam::Vec3::Y, 60.0, 0.1, 100.0).unwrap();
///     let mut encoder = ctx.device().create_command_encoder(&Default::default());
///     let report = renderer
///         .draw(&mut encoder, &mut prepared, &FrameTarget::new(&view), &camera,
///               &RenderOptions::default())
///         .unwrap();
///     assert_eq!(report.passes, 2); // the camera and the floor's reflection
///     ctx.queue().submit([encoder.finish()]);
/// }
/// ```
#[derive(Debug)]
pub struct Renderer {
    ctx: GpuContext,
    pipelines: PipelineCache,
    frame: FrameResources,
    timings: Vec<PassTiming>,
    /// The last scene `render_scene_with` drew, prepared, for repeated
    /// frames of one scene.
    last: Option<PreparedScene>,
}

impl Renderer {
    /// The most passes profiled in one frame.
    pub const PROFILED_PASSES: u32 = PROFILED_PASSES;

    /// A renderer on `ctx`: compiles the shaders.
    pub fn new(ctx: &GpuContext) -> Result<Renderer, GpuError> {
        Ok(Renderer {
            ctx: ctx.clone(),
            pipelines: PipelineCache::new(ctx)?,
            frame: FrameResources::default(),
            timings: Vec::new(),
            last: None,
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

    /// Uploads `scene` for [`Renderer::draw`], with the default
    /// [`CurvedOptions`].
    ///
    /// # Errors
    ///
    /// Those of [`Renderer::prepare_with`].
    pub fn prepare(&self, scene: &Scene) -> Result<PreparedScene, GpuError> {
        self.prepare_with(scene, &CurvedOptions::default())
    }

    /// Uploads `scene` for [`Renderer::draw`]: meshes, mirror surfaces and
    /// their textures, the ray-cast scene buffer, and the objects refined
    /// for virtual vertices, as `curved` says.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] for geometry that cannot be drawn (an
    /// unvalidated scene), a texture larger than the device takes or a
    /// `max_edge` that is not positive where virtual vertices apply; wgpu
    /// errors.
    pub fn prepare_with(
        &self,
        scene: &Scene,
        curved: &CurvedOptions,
    ) -> Result<PreparedScene, GpuError> {
        PreparedScene::new(&self.ctx, self.pipelines.layouts(), scene, curved)
    }

    /// Records one frame of `prepared` into `encoder`, drawing into
    /// `target` (its size is the image size) from `camera`, as `options`
    /// say (their `width` and `height` must be `None` or the target's).
    ///
    /// The frame's uniforms are written with `Queue::write_buffer`: submit
    /// `encoder` before the next `draw` of this renderer. A steady frame
    /// (the same target size and format, the same options, meshes whose
    /// tessellation the camera's move did not change) creates no buffer,
    /// texture, bind group or pipeline; it makes one texture view, the
    /// check that the target was not destroyed ([`crate::GpuContext::created`]
    /// counts them).
    ///
    /// # Errors
    ///
    /// [`GpuError::ForeignScene`] for a scene prepared on another device,
    /// [`GpuError::InvalidTarget`] for a target of another format, usage or
    /// shape, or a destroyed one, and the errors of [`crate::render_scene`];
    /// nothing is recorded into `encoder` then.
    pub fn draw(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        prepared: &mut PreparedScene,
        target: &FrameTarget<'_>,
        camera: &FrameCamera,
        options: &RenderOptions,
    ) -> Result<FrameReport, GpuError> {
        crate::frame::draw(
            &self.ctx,
            &mut self.pipelines,
            &mut self.frame,
            encoder,
            prepared,
            target,
            camera,
            options,
        )
    }

    /// Records one stereo frame of `prepared` into `encoder`: the two
    /// `cameras` (`[left, right]`, e.g. [`FrameCamera::stereo_pair`]) planned
    /// together ([`speculum::plan::StereoPlan`]: a pass exists where either
    /// eye sees its surface, judged by both eyes' pixels), each eye drawn
    /// from its share ([`speculum::plan::StereoPlan::eye_plan`]) into its
    /// target, as [`Renderer::draw`] draws a mono frame with `options`.
    ///
    /// Where an eye's plan keeps the passes its mono plan keeps (always,
    /// unless the other eye keeps a pass that is under the budgets in this
    /// one), the eye's image is [`Renderer::draw`] of that camera byte for
    /// byte. Each eye is drawn in its own render passes
    /// ([`StereoMode::PerEye`](crate::StereoMode::PerEye)); the plan, the
    /// mesh fitting and the uploads are made once.
    ///
    /// ```
    /// use speculum_scene::Scene;
    /// use speculum_wgpu::{FrameCamera, GpuContext, RenderOptions, Renderer, StereoTarget};
    /// let Ok(ctx) = GpuContext::from_env() else { return };
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 32, "height": 24},
    ///   "background": [0, 0, 0], "max_bounces": 2,
    ///   "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
    ///                "half_size": [2, 2], "reflectance": [0.8, 0.8, 0.8]}] }"#, "doc.json").unwrap();
    /// let mut renderer = Renderer::new(&ctx).unwrap();
    /// let mut prepared = renderer.prepare(&scene).unwrap();
    /// // A headset's swapchain image: one texture, a layer per eye.
    /// let texture = ctx.device().create_texture(&wgpu::TextureDescriptor {
    ///     label: Some("eyes"),
    ///     size: wgpu::Extent3d { width: 64, height: 64, depth_or_array_layers: 2 },
    ///     mip_level_count: 1, sample_count: 1, dimension: wgpu::TextureDimension::D2,
    ///     format: wgpu::TextureFormat::Rgba8UnormSrgb,
    ///     usage: wgpu::TextureUsages::RENDER_ATTACHMENT, view_formats: &[],
    /// });
    /// let head = FrameCamera::of_scene(&scene.camera).unwrap();
    /// let eyes = head.stereo_pair(0.064).unwrap();
    /// let mut encoder = ctx.device().create_command_encoder(&Default::default());
    /// let report = renderer
    ///     .draw_stereo(&mut encoder, &mut prepared, &StereoTarget::Layers(&texture), &eyes,
    ///                  &RenderOptions::default())
    ///     .unwrap();
    /// assert_eq!(report.plan.passes().len(), 2); // the eyes and the floor's reflection
    /// assert_eq!(report.eyes[1].passes, 2);
    /// ctx.queue().submit([encoder.finish()]);
    /// ```
    ///
    /// # Errors
    ///
    /// Those of [`Renderer::draw`] for each eye's target;
    /// [`GpuError::InvalidTarget`] for targets of two sizes or formats, or a
    /// layered texture without two layers; [`GpuError::InvalidInput`] for
    /// cameras of different `fov_y_deg`, `near` or `far`, and for occlusion
    /// queries; [`GpuError::TechniqueNotApplicable`] for a curved surface
    /// drawn by virtual vertices (prepare with
    /// [`CurvedMethod::RayCast`](crate::CurvedMethod::RayCast)). Nothing is
    /// recorded into `encoder` when the check fails.
    pub fn draw_stereo(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        prepared: &mut PreparedScene,
        target: &StereoTarget<'_>,
        cameras: &[FrameCamera; 2],
        options: &RenderOptions,
    ) -> Result<StereoReport, GpuError> {
        crate::frame::draw_stereo(
            crate::frame::Parts {
                ctx: &self.ctx,
                pipelines: &mut self.pipelines,
                resources: &mut self.frame,
                encoder,
            },
            prepared,
            target,
            cameras,
            options,
        )
    }

    /// The GPU times of the render passes of the last profiled frame drawn
    /// by [`Renderer::draw`], once its encoder was submitted (waits for the
    /// GPU). Empty without timestamp queries, or when it was read already.
    pub fn read_timings(&mut self) -> Result<Vec<PassTiming>, GpuError> {
        match self.frame.profiler.as_mut() {
            Some(p) => p.read(&self.ctx),
            None => Ok(Vec::new()),
        }
    }

    /// The prepared scene `render_scene_with` keeps for `scene`: the last
    /// one when it was prepared from a scene that differs at most in its
    /// camera, with the same `curved`; else a new one. Taken out of the
    /// renderer: give it back with [`Renderer::keep_prepared`].
    pub(crate) fn take_prepared(
        &mut self,
        scene: &Scene,
        curved: &CurvedOptions,
    ) -> Result<PreparedScene, GpuError> {
        if let Some(last) = self.last.take() {
            let mut same = scene.clone();
            same.camera = last.scene().camera;
            if same == *last.scene() && last.curved_options() == curved {
                return Ok(last);
            }
        }
        self.prepare_with(scene, curved)
    }

    /// Keeps `prepared` for the next [`Renderer::take_prepared`].
    pub(crate) fn keep_prepared(&mut self, prepared: PreparedScene) {
        self.last = Some(prepared);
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

    /// Keeps `timings` as [`Renderer::last_timings`].
    pub(crate) fn set_timings(&mut self, timings: Vec<PassTiming>) {
        self.timings = timings;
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

    /// Renders `objects` from `camera`, without mirrors, and reads the image
    /// back.
    pub fn render_direct(
        &mut self,
        camera: &CameraMatrices,
        objects: &[DrawObject],
        settings: &FrameSettings,
    ) -> Result<Rgba8Image, GpuError> {
        camera.validate()?;
        crate::draw::shading::validate(&settings.shading)?;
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
        if profile_label.is_some() && self.frame.profiler.is_none() {
            self.frame.profiler = GpuProfiler::new(&self.ctx, PROFILED_PASSES)?;
        }
        let uniforms = UniformArray::new(&self.ctx, "speculum pass uniforms", passes)?;
        let ctx = self.ctx.clone();
        let pipelines = &mut self.pipelines;
        let profiler = &mut self.frame.profiler;
        ctx.scoped("record frame", |device| -> Result<(), GpuError> {
            let bind_group =
                uniforms.bind_group(&ctx, &pipelines.layouts().pass, "speculum pass bind group");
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
                let mut recorder = Recorder::begin(
                    &mut encoder,
                    PassTarget {
                        color: target.color_attachment(color_load),
                        depth_stencil: target.depth_stencil_attachment(depth_load, stencil_load),
                        format: COLOR_FORMAT,
                        samples: target.samples(),
                        size: (target.width(), target.height()),
                        occlusion_queries: None,
                    },
                    PassInputs {
                        pipelines,
                        scene,
                        pass_uniforms: &uniforms,
                        pass_bind_group: &bind_group,
                        right_eye_blocks: None,
                    },
                    timestamp_writes,
                );
                let result = body(&mut recorder);
                recorder.end();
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
        if let (Some(_), Some(p)) = (profile_label, self.frame.profiler.as_mut()) {
            self.timings.extend(p.read(&self.ctx)?);
        }
        Ok(())
    }
}
