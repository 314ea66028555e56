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
//! # Layers
//!
//! Each layer imports only the layers below it (a folder per layer; no
//! module imports one that imports it back):
//!
//! ```text
//! render.rs, renderer.rs    render_scene*: a scene to an image; the Renderer: prepare, draw
//! frame.rs, prepared.rs     one frame into the caller's encoder; a scene uploaded once
//! technique/                frame queries + shared draws, then one module per technique
//! prepare/                  scene -> drawables, their layout, ray-cast buffers, virtual vertices
//! draw/                     meshes, shading, uniform blocks, draw state, shaders, pipelines,
//!                           the GPU scene, the recorder
//! gpu/                      context, formats, targets + readback, uniform arrays, profiler,
//!                           creation counts
//! options.rs, camera.rs,    plain data: techniques and options, cameras, the error type
//! error.rs
//! ```
//!
//! | module | what |
//! |---|---|
//! | [`render`] | [`render_scene`], [`render_scene_with`], [`render_scene_curved`]: a scene to an image, over prepare + draw + readback |
//! | [`renderer`] | [`Renderer`]: [`Renderer::prepare`], [`Renderer::draw`], and the low-level [`Renderer::record_frame`] / [`Renderer::render_direct`] |
//! | [`frame`] | one frame: [`FrameTarget`], [`FrameReport`]; checks, planning, uniforms, attachments, dispatch by technique |
//! | [`prepared`] | [`PreparedScene`]: what depends on the scene alone, uploaded once |
//! | [`technique::frame`], [`technique::draws`] | the frame a technique draws and the draws techniques share |
//! | [`technique::stencil`], [`technique::stencil_first`], [`technique::texture`], [`technique::background`], [`technique::clip_planes`], [`technique::virtual_vertex`] | one module per technique |
//! | [`prepare::drawables`], [`prepare::bounds`], [`prepare::layout`] | [`SceneDrawables`] (one [`MirrorDrawable`] per mirror), culling [`Bounds`], the typed [`DrawableLayout`] |
//! | [`prepare::raycast`], [`prepare::virtual_vertex`] | the ray-cast scene buffer and covering meshes; the virtual-vertex method's scope and refinement |
//! | [`draw::mesh`] | [`Mesh`]: boxes, UV spheres ([`SphereTessellation::for_sphere`]), polygons, [`subdivide`] |
//! | [`draw::state`], [`draw::pipeline`], [`draw::shaders`] | [`PipelineKey`] / [`DrawState`], the [`PipelineCache`], the WGSL sources |
//! | [`draw::blocks`], [`draw::shading`] | [`PassUniforms`], [`ObjectUniforms`]; the scene's [`Shading`] checked |
//! | [`draw::gpu_scene`], [`draw::recorder`] | the uploaded [`GpuScene`]; [`Recorder`]: the draw operations of a render pass |
//! | [`gpu::context`], [`gpu::formats`] | [`GpuContext`] (backend choice, `WGPU_BACKEND`, features; headless or [`GpuContext::for_window`]), [`DepthOrder`], colour formats |
//! | [`gpu::target`], [`gpu::uniform_array`], [`gpu::profiler`], [`gpu::created`] | [`RenderTarget`] and [`Image`] readback, [`UniformArray`], [`GpuProfiler`], [`Created`] |
//! | [`options`], [`camera`], [`error`] | [`Technique`], [`RenderOptions`], [`Overlay`] (the depth and isolation views), [`CurvedOptions`]; [`FrameCamera`], [`CameraMatrices`]; [`GpuError`] |
//! | [`testing`] | GPU tests that skip loudly, or fail under `SPECULUM_REQUIRE_GPU=1` |
//!
//! # Example
//!
//! ```
//! use speculum::glam::{Mat4, Vec3};
//! use speculum_wgpu::{CameraMatrices, DrawObject, FrameSettings, GpuContext, Mesh, Renderer};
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
//! laid out by [`DrawableLayout`]: objects, mirror polygons in their
//! reflectance, the same polygons in black and in the background colour).
//! Every [`Renderer::draw`] plans the frame with the core's planner (pass 0
//! is the camera, each other pass a mirror path with its view
//! `V * R_a * R_b ...`, oblique projection, winding parity, world clip
//! plane, scissor, stencil reference and portal frustum), writes one
//! [`PassUniforms`] block per pass into the renderer's uniform buffer, then
//! records the chosen [`Technique`] into the caller's encoder
//! ([`render_scene`] is prepare, draw and readback):
//!
//! - **stencil** ([`technique::stencil`]): one target, the tree drawn depth first
//!   with the depth-count stencil scheme (Valve's `PortalRender`, McReynolds
//!   & Blythe 11.1.5): mark the mirror (INCR), fill its pixels with the
//!   background and far depth, draw the child, reset depth, draw the mirror
//!   again modulating the child's colours by its reflectance (DECR, writing
//!   its depth). Depth `n` needs `n + 1` stencil values (8 bits).
//! - **texture** ([`technique::texture`]): each pass rendered into a
//!   texture holding its scissor rectangle (kept between frames, grown when
//!   too small), children first; the parent draws the mirror sampling it
//!   through [`speculum::projective_texture_matrix_rect`].
//! - **background** ([`technique::background`]): one level, mirrors apart on
//!   screen: reflection, depth clear, mirror modulated, a background that
//!   fills the rest, the scene; other plans are refused.
//! - **stencil-first** ([`technique::stencil_first`]): pass 0 drawn first, then every
//!   first-level mirror marked in the stencil with its own reference, then
//!   each first-level reflection with the stencil test on for the whole
//!   pass (the depth count below it, in its own range of references).
//! - **clip-planes** ([`technique::clip_planes`]): no stencil; each pass
//!   clipped by up to 8 hardware clip distances to its mirror's cone
//!   ([`speculum::plan_clip_planes`]), composed deepest first, siblings
//!   back to front ([`speculum::plan::back_to_front`]): window filled with
//!   the background, the child drawn, depth reset, the mirror modulating
//!   it; then the parent's scene.
//!
//! Sphere mirrors and water surfaces (the scene's `sphere_mirrors` and
//! `water`) are drawn one of two ways ([`CurvedMethod`]). Virtual vertices
//! ([`prepare::virtual_vertex`], [`technique::virtual_vertex`]): the surface marked in the stencil, then the scene's
//! objects, refined, with every vertex moved to its virtual vertex in the
//! vertex shader (an f32 port of the core's solvers), the result modulated
//! by the reflectance or transmittance; the lecture's method, exact up to
//! the tessellation, for one convex sphere mirror or water surface without
//! planar mirrors in the stencil technique. Ray casting ([`prepare::raycast`]): the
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
//! Shiny mirrors (a `surface` in the scene: colour or texture, `mix`) work
//! in every technique: where a plain mirror modulates its reflection by its
//! reflectance, a shiny one blends `dst * (mix * reflectance) + (1 - mix) * S`
//! ([`BlendMode::ModulateConstantAdd`], [`ShaderKind::Surface`]); the
//! texture technique computes the same in one draw from both textures.
//! `S` is the surface shaded like an object with the mirror's normal, its
//! texture sampled bilinearly by hand exactly as the reference tracer does.
//! Without a child pass a shiny mirror shows `(1 - mix) * S` in front. With MSAA every
//! sample carries its own stencil and depth, so the same sequences work at
//! 4 samples.

pub mod camera;
pub mod draw;
pub mod error;
pub mod frame;
pub mod gpu;
pub mod options;
pub mod prepare;
pub mod prepared;
pub mod render;
pub mod renderer;
pub mod technique;
#[doc(hidden)]
pub mod testing;

pub use camera::{CameraMatrices, FrameCamera};
pub use draw::blocks::{ObjectUniforms, PassUniforms};
pub use draw::gpu_scene::{DrawObject, GpuScene, MeshRange};
pub use draw::mesh::{
    FULLSCREEN_TRIANGLE, MAX_SPHERE_RINGS, MAX_SUBDIVISIONS, Mesh, SPHERE_TOLERANCE_PX,
    SphereTessellation, Vertex, subdivide, subdivision_counts,
};
pub use draw::pipeline::{Layouts, PipelineCache};
pub use draw::recorder::{PassInputs, PassTarget, Recorder};
pub use draw::shading::validate as validate_shading;
pub use draw::state::{BlendMode, CullMode, DrawState, PipelineKey, ShaderKind, StencilMode};
pub use error::{GpuError, INSTALL_HINT};
pub use frame::{FrameReport, FrameTarget};
pub use gpu::context::{Backend, Capabilities, ContextOptions, GpuContext, WindowContext};
pub use gpu::created::Created;
pub use gpu::formats::{COLOR_FORMAT, DEPTH_STENCIL_FORMAT, DepthOrder, is_color_target_format};
pub use gpu::profiler::{GpuProfiler, PassTiming};
pub use gpu::target::{Image, RenderTarget, read_texture};
pub use gpu::uniform_array::UniformArray;
pub use options::{ClipMethod, CurvedMethod, CurvedOptions, Overlay, RenderOptions, Technique};
pub use prepare::bounds::Bounds;
pub use prepare::drawables::{Detail, MirrorDrawable, SceneDrawables};
pub use prepare::layout::DrawableLayout;
pub use prepared::PreparedScene;
pub use render::{RenderOutput, render_scene, render_scene_curved, render_scene_with};
pub use renderer::{FrameSettings, LoadMode, Renderer};
pub use speculum_scene::{Light, Shading};
pub use technique::texture::TexturePool;
