//! Rendering a scene file's scene to an image: the entry point of
//! `speculum render`, a thin wrapper over the per-frame API.
//!
//! ```text
//! 1 scene (width/height overridden, fov kept); its camera as a FrameCamera
//! 2 Renderer::prepare (kept by the renderer for the next frame of the same scene);
//!   render_prepared takes a scene prepared already
//! 3 Renderer::draw into an Rgba8Unorm texture of the image's size, submitted
//! 4 the RGBA8 image read back: round(clamp(c) * 255), no sRGB
//! ```

use speculum_scene::{Scene, SceneCamera};

use crate::camera::FrameCamera;
use crate::error::GpuError;
use crate::frame::target::{FrameTarget, StereoReport, StereoTarget};
use crate::gpu::context::GpuContext;
use crate::gpu::formats::COLOR_FORMAT;
use crate::gpu::profiler::PassTiming;
use crate::gpu::target::{copyable_texture, read_texture};
use crate::options::{CurvedOptions, RenderOptions};
use crate::prepared::PreparedScene;
use crate::renderer::Renderer;
use speculum_scene::Rgba8Image;

/// A rendered image and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOutput {
    /// RGBA8, rows top to bottom.
    pub image: Rgba8Image,
    /// GPU times (empty unless profiling on an adapter with timestamps).
    pub timings: Vec<PassTiming>,
    /// Passes in the plan, the camera's included.
    pub passes: usize,
}

/// Renders `scene` with `options` on `ctx`.
///
/// # Errors
///
/// Every failure is a [`GpuError`]: a bad size or sample count, clip
/// distances on an adapter without them, a technique that does not apply to
/// the scene, a planner error, or a wgpu error.
///
/// ```
/// use speculum_scene::Scene;
/// use speculum_wgpu::{GpuContext, RenderOptions, render_scene};
/// let Ok(ctx) = GpuContext::from_env() else { return };
/// let scene = Scene::from_json_str(r#"{
///   "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 16, "height": 16},
///   "background": [0, 0, 1], "max_bounces": 1,
///   "objects": [{"kind": "box", "center": [0, 0, 0], "half_extents": [0.5, 0.5, 0.5],
///                "color": [1, 0, 0]}] }"#, "doc.json").unwrap();
/// let out = render_scene(&ctx, &scene, &RenderOptions::default()).unwrap();
/// assert_eq!(out.image.pixel(8, 8), Some([255, 0, 0, 255]));
/// assert_eq!(out.image.pixel(0, 0), Some([0, 0, 255, 255]));
/// assert_eq!(out.passes, 1);
/// ```
pub fn render_scene(
    ctx: &GpuContext,
    scene: &Scene,
    options: &RenderOptions,
) -> Result<RenderOutput, GpuError> {
    let mut renderer = Renderer::new(ctx)?;
    render_scene_with(&mut renderer, scene, options)
}

/// [`render_scene`] with a renderer that keeps its pipelines, its frame
/// textures and the last scene it prepared between calls (for repeated
/// frames, as in animations and benchmarks: a scene that differs from the
/// last one only in its camera is not uploaded again).
pub fn render_scene_with(
    renderer: &mut Renderer,
    scene: &Scene,
    options: &RenderOptions,
) -> Result<RenderOutput, GpuError> {
    render_scene_curved(renderer, scene, options, &CurvedOptions::default())
}

/// [`render_scene_with`] with the method for sphere mirrors and water
/// surfaces, and the tessellation of geometry seen in them by virtual
/// vertices, set by `curved` (see `prepare::virtual_vertex` and `prepare::raycast`).
///
/// # Errors
///
/// Those of [`render_scene`], and for a scene with a sphere mirror or a
/// water surface: with [`crate::CurvedMethod::VirtualVertex`],
/// [`GpuError::TechniqueNotApplicable`] for a scene or technique it cannot
/// draw exactly and [`GpuError::MissingFeature`] without `CLIP_DISTANCES`;
/// [`GpuError::InvalidInput`] for a `max_edge` that is not positive when
/// virtual vertices are used; when ray casting, [`GpuError::MissingFeature`]
/// on an adapter without storage buffers in fragment shaders and
/// [`GpuError::InvalidInput`] for a scene too large to bind.
pub fn render_scene_curved(
    renderer: &mut Renderer,
    scene: &Scene,
    options: &RenderOptions,
    curved: &CurvedOptions,
) -> Result<RenderOutput, GpuError> {
    let ctx = renderer.context().clone();
    let scene = sized(&ctx, scene, options)?;
    let mut prepared = renderer.take_prepared(&scene, curved)?;
    let out = render_prepared(renderer, &mut prepared, &scene.camera, options);
    renderer.keep_prepared(prepared);
    out
}

/// Renders `prepared` seen by `camera` (its eye, target, field of view,
/// near, far and size; `options`' width and height are ignored) with
/// `options` into an image: [`render_scene_curved`] of a scene prepared
/// already, for a program that keeps its prepared scene, or changed it
/// after preparing (as the measurement switch
/// [`low_level::GlossyFilter`](crate::low_level::GlossyFilter)).
///
/// # Errors
///
/// Those of [`render_scene_curved`] and [`Renderer::draw`].
pub fn render_prepared(
    renderer: &mut Renderer,
    prepared: &mut PreparedScene,
    camera: &SceneCamera,
    options: &RenderOptions,
) -> Result<RenderOutput, GpuError> {
    let ctx = renderer.context().clone();
    let (width, height) = (camera.width, camera.height);
    check_size(&ctx, width, height)?;
    let texture = image_texture(&ctx, width, height)?;
    let view = ctx.create_texture_view(&texture, &wgpu::TextureViewDescriptor::default());
    let frame_camera = FrameCamera::of_scene(camera)?;
    let frame_options = one_frame(options);
    let drawn = ctx.scoped("record frame", |device| {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("speculum frame encoder"),
        });
        let report = renderer.draw(
            &mut encoder,
            prepared,
            &FrameTarget::new(&view),
            &frame_camera,
            &frame_options,
        )?;
        ctx.queue().submit([encoder.finish()]);
        Ok::<_, GpuError>(report)
    });
    let report = drawn??;
    let timings: Vec<PassTiming> = if report.timed {
        renderer.read_timings()?
    } else {
        Vec::new()
    };
    renderer.set_timings(timings.clone());
    Ok(RenderOutput {
        image: read_texture(&ctx, &texture)?,
        timings,
        passes: report.passes,
    })
}

/// A stereo image and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct StereoOutput {
    /// The two eyes side by side (2W x H, the left eye in the left half),
    /// RGBA8, rows top to bottom.
    pub image: Rgba8Image,
    /// The frame's report: the pair's plan and each eye's frame.
    pub report: StereoReport,
}

/// Renders `scene` for two eyes `ipd` apart
/// ([`speculum_scene::SceneCamera::stereo_pair`]: the eye and target moved
/// by `-r ipd/2` for the left eye, `+r ipd/2` for the right, `r` the
/// camera's right vector) with [`Renderer::draw_stereo`], side by side.
/// Where an eye's plan keeps its mono plan's passes, its half is
/// [`render_scene_curved`] of the scene with that eye's camera, byte for
/// byte.
///
/// # Errors
///
/// Those of [`render_scene_curved`] and [`Renderer::draw_stereo`], and
/// [`GpuError::InvalidInput`] for an `ipd` that is negative or not finite.
///
/// ```
/// use speculum_scene::Scene;
/// use speculum_wgpu::{CurvedOptions, GpuContext, RenderOptions, Renderer, render_scene_stereo};
/// let Ok(ctx) = GpuContext::from_env() else { return };
/// let scene = Scene::from_json_str(r#"{
///   "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 16, "height": 16},
///   "background": [0, 0, 1], "max_bounces": 1,
///   "objects": [{"kind": "box", "center": [0, 0, 0], "half_extents": [0.5, 0.5, 0.5],
///                "color": [1, 0, 0]}] }"#, "doc.json").unwrap();
/// let mut renderer = Renderer::new(&ctx).unwrap();
/// let out = render_scene_stereo(&mut renderer, &scene, 2.0, &RenderOptions::default(),
///                               &CurvedOptions::default()).unwrap();
/// assert_eq!((out.image.width(), out.image.height()), (32, 16));
/// // The box is left of the right eye's centre and right of the left eye's.
/// assert_eq!(out.image.pixel(8 + 3, 8), Some([255, 0, 0, 255]));
/// assert_eq!(out.image.pixel(16 + 8 - 4, 8), Some([255, 0, 0, 255]));
/// ```
pub fn render_scene_stereo(
    renderer: &mut Renderer,
    scene: &Scene,
    ipd: f32,
    options: &RenderOptions,
    curved: &CurvedOptions,
) -> Result<StereoOutput, GpuError> {
    let ctx = renderer.context().clone();
    let scene = sized(&ctx, scene, options)?;
    let pair = scene
        .camera
        .stereo_pair(ipd)
        .ok_or_else(|| GpuError::InvalidInput {
            what: "ipd".into(),
            reason: format!("the distance between the eyes must be finite and >= 0, got {ipd}"),
        })?;
    let cameras = [
        FrameCamera::of_scene(&pair[0])?,
        FrameCamera::of_scene(&pair[1])?,
    ];
    let mut prepared = renderer.take_prepared(&scene, curved)?;
    let (width, height) = (scene.camera.width, scene.camera.height);
    let textures = [
        image_texture(&ctx, width, height)?,
        image_texture(&ctx, width, height)?,
    ];
    let views = textures
        .each_ref()
        .map(|t| ctx.create_texture_view(t, &wgpu::TextureViewDescriptor::default()));
    let frame_options = one_frame(options);
    let drawn = ctx.scoped("record stereo frame", |device| {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("speculum stereo frame encoder"),
        });
        let target = StereoTarget::Views(views.each_ref().map(FrameTarget::new));
        let report = renderer.draw_stereo(
            &mut encoder,
            &mut prepared,
            &target,
            &cameras,
            &frame_options,
        )?;
        ctx.queue().submit([encoder.finish()]);
        Ok::<_, GpuError>(report)
    });
    renderer.keep_prepared(prepared);
    let report = drawn??;
    let [left, right] = [&textures[0], &textures[1]].map(|t| read_texture(&ctx, t));
    let image =
        Rgba8Image::side_by_side(&left?, &right?).ok_or_else(|| GpuError::InvalidInput {
            what: "stereo image".into(),
            reason: "the eyes' images differ in height".into(),
        })?;
    Ok(StereoOutput { image, report })
}

/// `scene` with `options`' width and height, if they are set, checked
/// against the device.
fn sized(ctx: &GpuContext, scene: &Scene, options: &RenderOptions) -> Result<Scene, GpuError> {
    let mut scene = scene.clone();
    if let Some(w) = options.width {
        scene.camera.width = w;
    }
    if let Some(h) = options.height {
        scene.camera.height = h;
    }
    check_size(ctx, scene.camera.width, scene.camera.height)?;
    Ok(scene)
}

/// A `width` x `height` image the device can draw.
fn check_size(ctx: &GpuContext, width: u32, height: u32) -> Result<(), GpuError> {
    let max = ctx.capabilities().max_texture_side;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(GpuError::InvalidSize { width, height, max });
    }
    Ok(())
}

/// The texture an image is drawn into and read back from.
fn image_texture(ctx: &GpuContext, width: u32, height: u32) -> Result<wgpu::Texture, GpuError> {
    ctx.scoped("create image texture", |_| {
        copyable_texture(ctx, "speculum image", (width, height), COLOR_FORMAT)
    })
}

/// The options of a frame drawn on its own: at its target's size, without
/// occlusion queries (results of an earlier frame, from another camera,
/// must not decide what this one draws).
fn one_frame(options: &RenderOptions) -> RenderOptions {
    RenderOptions {
        width: None,
        height: None,
        occlusion_queries: false,
        ..*options
    }
}
