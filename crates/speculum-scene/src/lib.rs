//! # speculum-scene
//!
//! The speculum JSON scene format (version 1), its validation, the resolved
//! geometry every backend shares, and the CPU reference ray tracer that
//! defines what a correct image is.
//!
//! The format is specified in `shared/scene-format.md`; this crate is its
//! implementation:
//!
//! - [`format`](mod@format): serde types of the file as written ([`SceneDesc`] and its
//!   parts), `deny_unknown_fields` everywhere, plus the `mesh` object kind;
//! - [`Scene`]: a validated scene ([`Scene::load`], [`Scene::from_json_str`],
//!   [`SceneDesc::resolve`]) with mirrors as world-space convex polygons
//!   (counter-clockwise seen from the front) and unit normals, the camera,
//!   and meshes as world-space triangles;
//! - [`SceneError`]: names the file, the field path (`mirrors[1].half_size`)
//!   and for JSON syntax the line and column; unknown fields name the
//!   fields of that object kind and the nearest one, type errors say what
//!   the format wants ("an array of 3 numbers");
//! - [`warning`]: [`Scene::warnings`], what a valid scene probably did not
//!   mean (a mirror that faces nothing, so only its black back can show);
//! - [`limits`]: [`Limits`] on every file a scene names (only regular
//!   files, sizes, texture dimensions, triangle counts, decoded bytes),
//!   checked before the bytes are read or decoded, and the one opener
//!   ([`Limits::open`]) that every loader uses;
//! - [`trace`]: the reference ray tracer ([`Tracer`]), single rays with their
//!   bounces, how they ended ([`RayStop`]) and where ([`Traced::last_hit`]),
//!   and multi-threaded rendering ([`TraceOptions`]) with optional
//!   supersampling and glossy mirrors (GGX `roughness`) estimated by
//!   deterministic visible-normal sampling;
//! - [`LinearImage`]: linear RGB `f32` pixels, 8-bit conversion
//!   `round(clamp(c, 0, 1) * 255)`, atomic PNG writing.
//!
//! # Conventions
//!
//! ```text
//! world: right-handed; vectors [x, y, z]; colours linear RGB in [0, 1]
//! pixels: (0, 0) top-left, x right, y down; a pixel's ray goes through its centre
//! camera: vertical fov; aspect = width / height; near/far are view depths
//! mirror: front = the side its unit normal points to; vertices CCW seen from the front
//! ```
//!
//! # Example
//!
//! ```
//! use speculum_scene::{Scene, TraceOptions, Tracer, glam::Vec3};
//!
//! // A 3x3 image of a red box straight ahead on a grey background.
//! let scene = Scene::from_json_str(r#"{
//!   "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
//!              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 3, "height": 3},
//!   "background": [0.5, 0.5, 0.5],
//!   "max_bounces": 1,
//!   "objects": [{"kind": "box", "center": [0, 0, 0], "half_extents": [0.5, 0.5, 0.5],
//!                "color": [1, 0, 0]}] }"#, "example.json")?;
//! let tracer = Tracer::new(&scene);
//! let image = tracer.render(&TraceOptions::default());
//! // The centre pixel looks straight down -z at the box's front face.
//! assert_eq!(image.get(1, 1), Some(Vec3::new(1.0, 0.0, 0.0)));
//! // The corner pixel's ray passes beside the box.
//! assert_eq!(image.get(0, 0), Some(Vec3::splat(0.5)));
//! assert_eq!(&image.to_rgb8()[..3], &[128, 128, 128]);
//! # Ok::<(), speculum_scene::SceneError>(())
//! ```
//!
//! # Feature flags
//!
//! None. The crate needs `std` (files, threads).

pub use speculum::glam;

pub mod compare;
mod convert;
pub mod error;
pub mod format;
mod gltf_file;
mod gltf_mesh;
pub mod image;
pub mod limits;
mod mesh;
mod rgba8;
pub mod scene;
pub mod surface;
pub mod trace;
mod validate;
pub mod warning;
mod wording;

pub use convert::PlanOptions;
pub use error::{SceneError, SceneErrorKind};
pub use format::{
    CameraDesc, LightDesc, MirrorDesc, ObjectDesc, ObjectKind, PortalDesc, ScaleDesc, SceneDesc,
    ShadingDesc, SurfaceDesc, TransformDesc,
};
pub use image::{ImageError, LinearImage, to_u8, write_rgb8_png};
pub use limits::{Limits, MAX_IMAGE_SIZE};
pub use rgba8::Rgba8Image;
pub use scene::{
    CameraBasis, Light, MeshFile, Object, Portal, Scene, SceneCamera, SceneMirror, Shading, Shape,
    SphereMirror, Triangle, Water,
};
pub use surface::{Surface, SurfaceBase, Texture, TextureError};
pub use trace::{
    Bounce, DEFAULT_ROUGH_SAMPLES, MAX_ROUGH_SAMPLES, MAX_SAMPLES, Ray, RayStop,
    SECONDARY_RAY_EPSILON, SurfaceId, TraceOptions, Traced, Tracer,
};
pub use validate::{MAX_BOUNCES, PARALLEL_TOLERANCE};
pub use warning::SceneWarning;
