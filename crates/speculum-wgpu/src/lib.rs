//! Headless wgpu renderer for speculum: scenes with planar mirrors drawn the
//! real-time way, by rendering the scene again from reflected viewpoints, to
//! an offscreen RGBA8 image.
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
//! depth       Depth24PlusStencil8: 8 stencil bits
//! ```
//!
//! # Modules
//!
//! | module | what |
//! |---|---|
//! | [`context`] | [`GpuContext`]: backend choice (`WGPU_BACKEND`), adapter, device, optional `CLIP_DISTANCES` / `TIMESTAMP_QUERY`, wgpu errors as [`GpuError`] |
//! | [`geometry`] | [`Mesh`]: boxes, UV spheres with a bounded silhouette error, mirror polygons, the full-screen triangle |
//! | [`pipeline`] | [`PipelineKey`] / [`DrawState`] and the [`PipelineCache`] |
//! | [`uniforms`] | per-pass and per-drawable uniform blocks |
//! | [`gpu_scene`] | [`DrawObject`] and the uploaded [`GpuScene`] |
//! | [`recorder`] | [`Recorder`]: the draw operations a plan executor uses |
//! | [`target`] | [`RenderTarget`] (MSAA 1 or 4, resolve, depth-stencil) and [`Image`] readback |
//! | [`renderer`] | [`Renderer`]: [`Renderer::render_direct`] and [`Renderer::record_frame`] |
//! | [`scene_adapter`] | [`SceneDrawables`]: a `speculum_scene::Scene` as meshes, bounds and shading |
//! | [`render`] | [`render_scene`]: plan a scene and draw it with a [`Technique`] |
//! | `stencil` | the stencil technique's recursion |
//! | [`profiler`] | [`GpuProfiler`]: per-pass GPU times from timestamp queries |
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
//! # How a plan is executed (phase 2)
//!
//! The core's planner gives a tree of passes: pass 0 is the camera, each other
//! pass a mirror path with its view `V * R_a * R_b ...`, oblique projection,
//! winding parity, world clip plane, scissor, stencil reference and weight.
//! All passes' blocks are uploaded at once ([`uniforms::PassUniforms`], one per
//! plan pass); the drawables (objects, then mirror polygons coloured by
//! reflectance) once ([`GpuScene`]); then one render pass on one target
//! records the whole tree with [`Recorder`] operations.
//!
//! **Stencil technique** (the depth-count scheme of Valve's `PortalRender`,
//! McReynolds & Blythe 11.1.5; `reference/notes.md`). Depth first, with a
//! pass at level `L` (its stencil reference) and `D = DepthOrder`:
//!
//! ```text
//! draw(pass at level L):
//!   draw objects                       stencil EQUAL L, depth D.nearer, write
//!   for each child mirror m (level L + 1):
//!     1 mark    draw_mirror(m)         stencil EQUAL_INCREMENT ref L, colour off,
//!                                      depth D.nearer_or_equal, no depth write
//!     2 open    reset_depth            stencil EQUAL ref L + 1 (far depth inside the mark)
//!     3 inside  use_pass(child); draw(child at level L + 1)
//!               flip_winding = child.flips_winding; clip_distance where the device has
//!               it (the block's clip plane), else the oblique projection clips;
//!               scissor = child.scissor
//!     4 close   use_pass(pass); reset_depth stencil EQUAL ref L + 1;
//!               draw_mirror(m) stencil EQUAL_DECREMENT ref L + 1, depth
//!               D.nearer_or_equal + write, blend Modulate (colour = reflectance):
//!               dst * reflectance, and the mirror's depth is back for the
//!               siblings and the rest of level L
//! ```
//!
//! Depth `n` needs `n + 1` stencil values (8 bits: up to 255 bounces). A
//! mirror seen from behind is drawn opaque black by `fs_mirror`'s back face;
//! past `max_bounces` a mirror is drawn black (colour 0, Replace) instead of
//! being opened. With MSAA every sample carries its own stencil and depth, so
//! the same sequence works at 4 samples.
//!
//! **Texture technique**: each pass is rendered into its own [`RenderTarget`]
//! (children first), then the parent draws the mirror polygon sampling that
//! texture with the core's projective texture matrix; this needs a textured
//! mirror shader added to `pipeline.rs` (a third bind group).
//!
//! **Background technique**: reflected scene first (stencil off, clip by the
//! mirror plane), then the mirror polygon with blend Modulate, then a
//! "background" polygon that fills the rest (stencil REPLACE marks the mirror,
//! `reset_depth` where stencil is 0), then the scene.

pub mod context;
pub mod depth_order;
pub mod error;
pub mod geometry;
pub mod gpu_scene;
pub mod pipeline;
pub mod profiler;
pub mod recorder;
pub mod render;
pub mod renderer;
pub mod scene_adapter;
pub mod shading;
mod stencil;
pub mod target;
#[doc(hidden)]
pub mod testing;
pub mod uniforms;

pub use context::{Backend, Capabilities, ContextOptions, GpuContext};
pub use depth_order::DepthOrder;
pub use error::{GpuError, INSTALL_HINT};
pub use geometry::{FULLSCREEN_TRIANGLE, Mesh, SphereTessellation, Vertex};
pub use gpu_scene::{DrawObject, GpuScene, MeshRange};
pub use pipeline::{
    BlendMode, CullMode, DrawState, PipelineCache, PipelineKey, ShaderKind, StencilMode,
};
pub use profiler::{GpuProfiler, PassTiming};
pub use recorder::{PixelRect, Recorder};
pub use render::{
    ClipMethod, RenderOptions, RenderOutput, Technique, render_scene, render_scene_with,
};
pub use renderer::{CameraMatrices, FrameSettings, LoadMode, Renderer};
pub use scene_adapter::{Bounds, SceneDrawables};
pub use shading::Shading;
pub use target::{COLOR_FORMAT, DEPTH_STENCIL_FORMAT, Image, RenderTarget};
pub use uniforms::{ObjectUniforms, PassUniforms};
