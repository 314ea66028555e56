//! wgpu renderer for speculum: scenes with mirrors drawn the real-time way,
//! by rendering the scene again from reflected viewpoints, into a caller's
//! frame ([`Renderer::prepare`] once, [`Renderer::draw`] every frame, into
//! the caller's encoder and texture, on the caller's device if it likes:
//! [`GpuContext::from_existing`], `examples/own_device.rs`) or to an
//! offscreen RGBA8 image ([`render_scene`]).
//!
//! # Conventions
//!
//! ```text
//! world       right-handed, column vectors, column-major matrices (glam)
//! clip        clip = projection * view * world; wgpu clip space: z / w in [0, 1]
//!             (DepthOrder::Standard) or reversed (DepthOrder::Reversed)
//! pixels      (0, 0) is the top-left pixel; Rgba8Unorm, linear, c -> round(clamp(c) * 255)
//! winding     counter-clockwise front faces; flipped in passes whose view mirrors the world
//! shading     unlit, or colour * (ambient + (1 - ambient) * max(0, dot(N, L))) with N the
//!             world-space normal: an object shades the same seen directly or in a mirror
//! depth       Depth32FloatStencil8 with reversed Z (near -> 1) where the device has
//!             DEPTH32FLOAT_STENCIL8, else Depth24PlusStencil8 with standard depth; 8 stencil bits
//! ```
//!
//! # Crate root and `low_level`
//!
//! The root holds what a program that draws scenes needs: [`Renderer`],
//! [`PreparedScene`], [`FrameTarget`], [`FrameCamera`], [`FrameReport`],
//! the stereo frame's [`StereoTarget`], [`StereoReport`] and [`StereoMode`],
//! [`GpuContext`] (and how it is made: [`ContextOptions`], [`Backend`]),
//! [`RenderOptions`] with [`Technique`], [`ClipMethod`], [`Overlay`],
//! [`CurvedOptions`], the one-call [`render_scene`] family, the [`Rgba8Image`](speculum_scene::Rgba8Image)
//! it returns and [`GpuError`]. The engine's parts (pipeline cache and
//! keys, the recorder, uniform blocks and arrays, meshes, the GPU scene,
//! drawables and their layout, creation counts, the direct
//! [`Renderer::render_direct`] path's types) are re-exported in
//! [`low_level`], as vello does.
//!
//! # Layers
//!
//! Each layer imports only the layers below it (a folder per layer; no
//! module imports one that imports it back):
//!
//! ```text
//! render.rs, renderer.rs    render_scene*: a scene to an image; the Renderer: prepare, draw,
//!                           draw_stereo
//! frame/, prepared.rs       one frame into the caller's encoder (check, plan, technique
//!                           inputs, record; a stereo frame: both eyes planned, each
//!                           recorded); a scene uploaded once
//! technique/                the drawing (a plan and what it is drawn from), the recording
//!                           and the shared draws, then one module per technique
//! prepare/                  scene -> drawables, their layout, ray-cast buffers, virtual vertices
//! draw/                     meshes, shading, uniform blocks, draw state, shaders, pipelines,
//!                           the GPU scene, the recorder
//! gpu/                      context, formats, targets + readback, uniform arrays, profiler,
//!                           creation counts
//! options.rs, camera.rs,    plain data: techniques and options, cameras, the error type
//! error.rs
//! ```
//!
//! # Example
//!
//! ```
//! use speculum::glam::{Mat4, Vec3};
//! use speculum_wgpu::low_level::{CameraMatrices, DrawObject, FrameSettings, Mesh};
//! use speculum_wgpu::{GpuContext, Renderer};
//!
//! let Ok(ctx) = GpuContext::from_env() else {
//!     return; // no adapter on this machine: `speculum trace` renders on the CPU
//! };
//! let mut renderer = Renderer::new(&ctx).unwrap();
//! // View: the eye at z = 5 looking down -z. Projection: fov_y 90 degrees,
//! // aspect 1, near 1, far 10, z / w in [0, 1].
//! let view = Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0));
//! let (n, f) = (1.0f32, 10.0f32);
//! let projection = Mat4::from_cols_array(&[
//!     1.0, 0.0, 0.0, 0.0,
//!     0.0, 1.0, 0.0, 0.0,
//!     0.0, 0.0, f / (n - f), -1.0,
//!     0.0, 0.0, n * f / (n - f), 0.0,
//! ]);
//! let red_box = DrawObject { mesh: Mesh::cuboid(Vec3::ZERO, Vec3::ONE), color: [1.0, 0.0, 0.0] };
//! let image = renderer
//!     .render_direct(&CameraMatrices { view, projection }, &[red_box], &FrameSettings::new(32, 32))
//!     .unwrap();
//! assert_eq!(image.pixel(16, 16), Some([255, 0, 0, 255]));
//! assert_eq!(image.pixel(0, 0), Some([0, 0, 0, 255]));
//! ```
//!
//! # How a plan is executed
//!
//! [`Renderer::prepare`] uploads the drawables once ([`PreparedScene`],
//! laid out by [`low_level::DrawableLayout`]: objects, mirror polygons in their
//! reflectance, the same polygons in black and in the background colour).
//! Every [`Renderer::draw`] plans the frame with the core's planner (pass 0
//! is the camera, each other pass a mirror path with its view
//! `V * R_a * R_b ...`, oblique projection, winding parity, world clip
//! plane, scissor, stencil reference and portal frustum), writes one
//! [`low_level::PassUniforms`] block per pass into the renderer's uniform buffer, then
//! records the chosen [`Technique`] into the caller's encoder
//! ([`render_scene`] is prepare, draw and readback):
//!
//! - **stencil** (`technique/stencil.rs`): one target, the tree drawn depth first
//!   with the depth-count stencil scheme (Valve's `PortalRender`, McReynolds
//!   & Blythe 11.1.5): mark the mirror (INCR), fill its pixels with the
//!   background and far depth, draw the child, reset depth, draw the mirror
//!   again modulating the child's colours by its reflectance (DECR, writing
//!   its depth). Depth `n` needs `n + 1` stencil values (8 bits).
//! - **texture** (`technique/texture.rs`): each pass rendered into a
//!   texture holding its scissor rectangle (kept between frames, grown when
//!   too small), children first; the parent draws the mirror sampling it
//!   through [`speculum::projective_texture_matrix_rect`].
//! - **background** (`technique/background.rs`): one level, mirrors apart on
//!   screen: reflection, depth clear, mirror modulated, a background that
//!   fills the rest, the scene; other plans are refused.
//! - **stencil-first** (`technique/stencil_first.rs`): pass 0 drawn first, then every
//!   first-level mirror marked in the stencil with its own reference, then
//!   each first-level reflection with the stencil test on for the whole
//!   pass (the depth count below it, in its own range of references).
//! - **clip-planes** (`technique/clip_planes.rs`): no stencil; each pass
//!   clipped by up to 8 hardware clip distances to its mirror's cone
//!   ([`speculum::plan_clip_planes`]), composed deepest first, siblings
//!   back to front ([`speculum::plan::back_to_front`]): window filled with
//!   the background, the child drawn, depth reset, the mirror modulating
//!   it; then the parent's scene.
//!
//! Sphere mirrors and water surfaces (the scene's `sphere_mirrors` and
//! `water`) are drawn one of two ways ([`CurvedMethod`]). Virtual vertices
//! (`prepare/virtual_vertex.rs`, `technique/virtual_vertex.rs`): the surface marked in the
//! stencil, then the scene's
//! objects, refined, with every vertex moved to its virtual vertex in the
//! vertex shader (an f32 port of the core's solvers), the result modulated
//! by the reflectance or transmittance; the lecture's method, exact up to
//! the tessellation, for one convex sphere mirror or water surface without
//! planar mirrors in the stencil technique. Ray casting (`prepare/raycast.rs`): the
//! surface drawn in every pass with the objects, each of its pixels
//! following its own reflected or refracted ray through the whole scene,
//! for everything else (concave mirrors, mixes with planar mirrors or each
//! other, every technique). The default, [`CurvedMethod::Auto`], picks
//! virtual vertices where they apply.
//!
//! In every technique a mirror without a child pass (past `max_bounces`,
//! pruned, or seen from behind) is drawn opaque black, and a pass does not
//! draw its own mirror (it lies on the pass's near plane).
//!
//! Portals (the scene's `portals`) are planned with the mirrors
//! ([`speculum::plan::build_world`]) and drawn as mirrors are, in every
//! technique: the parent draws the portal's entry rectangle (a planar
//! surface after the mirrors in [`low_level::DrawableLayout`], coloured by
//! its transmittance) to mark, fill and close over the child pass, which
//! draws the world with its own matrices (view `V * X_BA`, the oblique near
//! plane on the exit) and skips the exit it looks out of. A portal without
//! a child pass (past `max_bounces`, pruned, or seen from behind) is black,
//! as the tracer's pixel there. Background-fill draws one level of them,
//! as of mirrors; clip-planes orders a portal's pass among its siblings by
//! the entry's plane. Scenes with portals and
//! sphere mirrors or water are refused ([`GpuError::TechniqueNotApplicable`]):
//! the curved surfaces' shaders do not follow rays through portals.
//!
//! Stereo frames ([`Renderer::draw_stereo`], [`render_scene_stereo`]): the
//! two eyes planned as one tree ([`speculum::plan::StereoPlan`]), each eye
//! drawn from its share ([`speculum::plan::StereoPlan::eye_plan`]) as a
//! mono frame is, into its own target (two views, or the two layers of one
//! texture: [`StereoTarget`]), in its own render passes
//! ([`StereoMode::PerEye`]), or, into the two layers of one texture on a
//! device with `MULTIVIEW`, both eyes in one render pass
//! ([`StereoMode::Multiview`], where the technique draws in one pass, with
//! one sample, no glossy mirror, and both eyes' plans with the same
//! passes; each layer then holds what the per-eye frame draws there, byte
//! for byte). The plan, the mesh fitting and the uploads are made once;
//! each eye has its own pass uniforms and texture pool. An eye's image is
//! its mono frame's byte for byte, but where a sphere's tessellation for
//! both eyes differs from the one for that eye alone.
//!
//! Glossy mirrors (a mirror's `roughness > 0`) are drawn by every
//! technique, at every sample count: the mirror reads its reflection's
//! texture and depth and averages 8 or 16 GGX directions (visible normals,
//! weight `G1`; [`speculum::glossy_taps`]), each read where the
//! reflected ray meets what the pass drew, so the blur widens with the
//! distance to the reflected surface and stretches at grazing angles
//! ([`speculum::glossy_tap`]); beyond roughness 0.25 its 8 taps are read
//! from a pyramid of the reflection, each blurred over its share of the
//! lobe, so a rough mirror costs what a barely rough one does (error
//! against the tracer in
//! docs/techniques.md, "Glossy mirrors"). The texture technique has that
//! texture already; the others render a glossy mirror's reflection (with
//! its own reflections) into one as the texture technique does, before
//! their render pass, because the filter reads the reflection around each
//! pixel, beyond the mirror's outline, and draw the mirror from it where a
//! sharp mirror would mark, fill and close. The reflections keep one
//! sample (the filter reads their depth); the mirror itself has the
//! frame's. A magnifying glossy mirror is refused by name
//! ([`check_scene_for`], checked by every frame: [`GpuError::Unsupported`]).
//!
//! Shiny mirrors (a `surface` in the scene: colour or texture, `mix`) work
//! in every technique: where a plain mirror modulates its reflection by its
//! reflectance, a shiny one blends `dst * (mix * reflectance) + (1 - mix) * S`
//! ([`low_level::BlendMode::ModulateConstantAdd`], [`low_level::ShaderKind::Surface`]); the
//! texture technique computes the same in one draw from both textures.
//! `S` is the surface shaded like an object with the mirror's normal, its
//! texture sampled bilinearly by hand exactly as the reference tracer does.
//! Without a child pass a shiny mirror shows `(1 - mix) * S` in front. With MSAA every
//! sample carries its own stencil and depth, so the same sequences work at
//! 4 samples.

mod camera;
mod draw;
mod error;
mod frame;
mod gpu;
mod options;
mod prepare;
mod prepared;
mod render;
mod renderer;
mod technique;
#[doc(hidden)]
pub mod testing;

pub use camera::FrameCamera;
pub use error::{GpuError, INSTALL_HINT};
pub use frame::target::{FrameReport, FrameTarget, StereoMode, StereoReport, StereoTarget};
pub use gpu::context::{
    Backend, Capabilities, ContextOptions, GpuContext, MultiviewRequest, WindowContext,
};
pub use gpu::formats::{COLOR_FORMAT, is_color_target_format};
pub use gpu::profiler::PassTiming;
pub use gpu::target::read_texture;
pub use options::{
    ClipMethod, CurvedMethod, CurvedOptions, Overlay, ParseTechniqueError, RenderOptions, Technique,
};
pub use prepared::{PreparedScene, check_scene, check_scene_for};
pub use render::{
    RenderOutput, StereoOutput, render_prepared, render_scene, render_scene_curved,
    render_scene_stereo, render_scene_with,
};
pub use renderer::Renderer;

/// The engine's parts, for programs that draw with them directly (as
/// [`Renderer::render_direct`] and [`Renderer::record_frame`] do): meshes
/// and the GPU scene, uniform blocks and arrays, pipeline keys and the
/// pipeline cache, the recorder, drawables and their layout, depth orders,
/// render targets, the profiler and creation counts.
pub mod low_level {
    pub use crate::camera::CameraMatrices;
    pub use crate::draw::blocks::{ObjectUniforms, PassUniforms};
    pub use crate::draw::gpu_scene::{DrawObject, GpuScene, MeshRange};
    pub use crate::draw::mesh::{
        FULLSCREEN_TRIANGLE, MAX_SPHERE_RINGS, MAX_SUBDIVISIONS, Mesh, SPHERE_TOLERANCE_PX,
        SphereTessellation, Vertex, nearest_distance_for_error, subdivide, subdivision_counts,
    };
    pub use crate::draw::pipeline::{Layouts, PipelineCache};
    pub use crate::draw::recorder::{PassInputs, PassTarget, Recorder};
    pub use crate::draw::shading::validate as validate_shading;
    pub use crate::draw::state::{
        BlendMode, CullMode, DrawState, PipelineKey, ShaderKind, StencilMode,
    };
    pub use crate::gpu::created::Created;
    pub use crate::gpu::formats::{DEPTH_STENCIL_FORMAT, DepthOrder};
    pub use crate::gpu::profiler::GpuProfiler;
    pub use crate::gpu::target::RenderTarget;
    pub use crate::gpu::uniform_array::UniformArray;
    #[doc(hidden)]
    pub use crate::options::GlossyFilter;
    pub use crate::prepare::bounds::Bounds;
    pub use crate::prepare::drawables::{
        Detail, LOD_RINGS, MirrorDrawable, SceneDrawables, SphereLod,
    };
    pub use crate::prepare::layout::DrawableLayout;
    pub use crate::renderer::{FrameSettings, LoadMode};
    pub use crate::technique::texture::TexturePool;
    pub use speculum_scene::{Light, Shading};
}
