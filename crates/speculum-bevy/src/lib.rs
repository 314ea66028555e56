//! # speculum-bevy
//!
//! Recursive planar mirrors in Bevy 0.19, planned by speculum's core:
//! mirrors that see mirrors up to `max_bounces`, passes pruned when they
//! are too small, too dim or over budget, and objects left out of a pass
//! when they are outside its portal frustum.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use speculum_bevy::{Mirror, SpeculumPlugin, SpeculumSettings};
//!
//! fn main() {
//!     App::new()
//!         .add_plugins((DefaultPlugins, SpeculumPlugin))
//!         .insert_resource(SpeculumSettings { max_bounces: 4, ..default() })
//!         .add_systems(Startup, setup)
//!         .run();
//! }
//!
//! fn setup(
//!     mut commands: Commands,
//!     mut meshes: ResMut<Assets<Mesh>>,
//!     mut materials: ResMut<Assets<StandardMaterial>>,
//! ) {
//!     // Two mirrors facing each other: a Plane3d mesh reflects on its +y side.
//!     for (z, turn) in [(-2.0, 1.0), (2.0, -1.0)] {
//!         commands.spawn((
//!             Mesh3d(meshes.add(Plane3d::default().mesh().size(3.0, 2.0))),
//!             Transform::from_xyz(0.0, 1.0, z)
//!                 .with_rotation(Quat::from_rotation_x(turn * std::f32::consts::FRAC_PI_2)),
//!             Mirror::new(Vec3::splat(0.9)),
//!         ));
//!     }
//!     commands.spawn((
//!         Mesh3d(meshes.add(Sphere::new(0.3))),
//!         MeshMaterial3d(materials.add(Color::srgb(1.0, 0.6, 0.1))),
//!         Transform::from_xyz(0.0, 1.0, 0.0),
//!     ));
//!     commands.spawn((PointLight::default(), Transform::from_xyz(0.0, 3.0, 0.0)));
//!     commands.spawn((Camera3d::default(), Transform::from_xyz(1.0, 1.5, 1.5)
//!         .looking_at(Vec3::new(0.0, 1.0, -2.0), Vec3::Y)));
//! }
//! ```
//!
//! ## How it draws
//!
//! The projected-texture technique, every frame, in `PostUpdate` (after
//! transforms propagate, before Bevy computes camera matrices):
//!
//! - The main camera (the [`SpeculumCamera`], or the one active 3D camera)
//!   and the world polygons of the [`Mirror`] entities' meshes
//!   ([`speculum::mesh_outline`]) go to [`speculum::plan::build`] with the
//!   [`SpeculumSettings`], in Bevy's depth convention
//!   ([`speculum::DepthRange::ReverseZ`], infinite far).
//! - Each reflection pass gets a camera of its own ([`PassCamera`]), kept
//!   between frames and spawned or despawned only when the number of passes
//!   changes: the pass's view as its transform, the planner's oblique
//!   projection cropped to the pass's scissor rectangle as a custom
//!   projection ([`PassProjection`]) over a viewport of that rectangle in a
//!   texture the main camera's size (`Rgba16Float`), culling inverted on odd
//!   depth, deepest passes first (camera order `-depth`), and its own
//!   render layer.
//! - A mirror in pass `q` is drawn with a [`MirrorMaterial`] that samples
//!   the texture of `q`'s child through that mirror with
//!   [`speculum::projective_texture_matrix`], so a mirror seen in a mirror
//!   shows its own deeper pass: the mirror entity itself in the main camera,
//!   a copy ([`PassMirror`]) on the pass's layer in reflection passes. Past
//!   the last bounce, or where the pass was pruned, the reflection is black.
//! - After Bevy's visibility check, each pass camera keeps only the meshes
//!   whose world box meets the pass's portal frustum
//!   ([`speculum::PortalFrustum::test_aabb`]).
//!
//! [`SpeculumFrame`] holds the frame's plan and what was drawn, pruned and
//! culled, and the frame's problems ([`SpeculumProblem`]: what stopped
//! planning, the mirror entities left out), each also logged once.
//!
//! ## Conventions and limits
//!
//! - Bevy's glam is the core's (see the core's "glam versions"): the
//!   core's functions take and return Bevy's `Vec3` and `Mat4`, with no
//!   conversion:
//!
//!   ```
//!   use bevy::math::{Mat4, Vec3};
//!   // The mirror y = 1: y -> 2 - y.
//!   let r: Mat4 = speculum::reflection_matrix(
//!       &speculum::Plane::from_point_normal(Vec3::Y, Vec3::Y).unwrap(),
//!   );
//!   assert_eq!(r.transform_point3(Vec3::new(3.0, 5.0, -4.0)), Vec3::new(3.0, -3.0, -4.0));
//!   ```
//! - The main camera needs a perspective projection in reversed Z (Bevy's
//!   `PerspectiveProjection` or [`ScenePerspective`]); render layers from
//!   [`SpeculumSettings::first_layer`] on are the plugin's.
//! - App systems that move "the camera" should filter out
//!   [`PassCamera`]s (`Without<PassCamera>`) or select [`SpeculumCamera`].
//! - A pass texture holds linear colour; the mirror material's output goes
//!   through the main camera's own colour path (tonemapping, the window's
//!   sRGB encoding) once, like the rest of the frame.
//!
//! ## Speculum scene files
//!
//! [`spawn_scene`] spawns a [`speculum_scene::Scene`] (camera, boxes,
//! spheres, meshes, planar mirrors, background), and [`render_scene`]
//! renders one without a window into 8-bit RGB with the scene format's
//! pixel rule.

mod frame;
mod headless;
mod materials;
mod mirror;
mod passes;
mod plugin;
mod problem;
mod projection;
mod settings;
mod spawn;

pub use frame::SpeculumFrame;
pub use headless::{
    HeadlessApp, HeadlessError, HeadlessOptions, HeadlessReport, MAX_FRAMES, render_scene,
};
pub use materials::{MirrorMaterial, MirrorParams, SceneObjectMaterial, SceneObjectParams};
pub use mirror::{Mirror, MirrorMeshError, MirrorSurface, world_mirror};
pub use passes::{PassCamera, PassMirror, SpeculumCamera};
pub use plugin::SpeculumPlugin;
pub use problem::SpeculumProblem;
pub use projection::{PassProjection, ScenePerspective};
pub use settings::SpeculumSettings;
pub use spawn::{
    SPHERE_SUBDIVISIONS, SpawnedScene, UnsupportedScene, check_supported, spawn_scene,
};
/// The scene crate that [`spawn_scene`] and [`render_scene`] take (scene
/// files, the reference tracer, the comparison with it), re-exported so
/// that an app needs no dependency line of its own for it.
pub use speculum_scene;
