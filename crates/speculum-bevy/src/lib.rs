//! # speculum-bevy
//!
//! Recursive planar mirrors and portals in Bevy 0.19, planned by
//! speculum's core: mirrors and portals that see each other up to
//! `max_bounces`, passes pruned when they are too small, too dim, over
//! budget or hidden behind [`Occluder`]s, and objects left out of a pass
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
//! ## Portals and occluders
//!
//! A [`Portal`] on a flat rectangle mesh shows, on its front, what the
//! front of the portal entity it leads to looks out on (the scene format's
//! portals); portals and mirrors see each other, a passage counting as a
//! bounce. An [`Occluder`] (the world box of an axis-aligned cuboid's
//! mesh, or a box or ball given in world space) lets the planner leave out
//! the passes hidden behind it; the image is the same, with fewer passes.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use speculum_bevy::{Occluder, Portal};
//!
//! fn setup(mut commands: Commands, mut meshes: ResMut<Assets<Mesh>>) {
//!     // A door on the wall z = -3 facing +z, and one on the wall x = 3
//!     // facing -x: each leads to the other (a Rectangle faces +z, its up
//!     // side is the entity's +y).
//!     let door = meshes.add(Rectangle::new(1.0, 2.0));
//!     let blue = commands
//!         .spawn((Mesh3d(door.clone()), Transform::from_xyz(0.0, 1.0, -3.0)))
//!         .id();
//!     let orange = commands
//!         .spawn((
//!             Mesh3d(door),
//!             Transform::from_xyz(3.0, 1.0, 0.0)
//!                 .with_rotation(Quat::from_rotation_y(-std::f32::consts::FRAC_PI_2)),
//!         ))
//!         .id();
//!     commands.entity(blue).insert(Portal::new(orange));
//!     commands.entity(orange).insert(Portal {
//!         to: blue,
//!         transmittance: Vec3::new(1.0, 0.8, 0.6),
//!     });
//!     // A wall: passes behind it are not drawn.
//!     commands.spawn((
//!         Mesh3d(meshes.add(Cuboid::new(4.0, 3.0, 0.2))),
//!         Transform::from_xyz(0.0, 1.5, 1.0),
//!         Occluder::MeshBounds,
//!     ));
//! }
//! ```
//!
//! ## How it draws
//!
//! The projected-texture technique, every frame, in `PostUpdate` (after
//! transforms propagate, before Bevy computes camera matrices):
//!
//! - The main camera (the [`SpeculumCamera`], or the one active 3D camera),
//!   the world polygons of the [`Mirror`] entities' meshes
//!   ([`speculum::mesh_outline`]), the world rectangles of the [`Portal`]
//!   entities' meshes ([`world_portal`]) and the [`Occluder`]s' world boxes
//!   and balls go to [`speculum::plan::build_world`] with the
//!   [`SpeculumSettings`], in Bevy's depth convention
//!   ([`speculum::DepthRange::ReverseZ`], infinite far).
//! - Each reflection pass gets a camera of its own ([`PassCamera`]), kept
//!   between frames and spawned or despawned only when the number of passes
//!   changes: the pass's view as its transform, the planner's oblique
//!   projection cropped to the pass's scissor rectangle as a custom
//!   projection ([`PassProjection`]) into a texture (`Rgba16Float`) that
//!   holds only that rectangle (its sides rounded up to a step of a quarter
//!   of their power of two, so that a rectangle changing by a few pixels
//!   keeps its texture; [`SpeculumFrame::textures_resized`] counts the
//!   times it changed), culling inverted on odd depth, deepest passes first
//!   (camera order `-depth`), and its own render layer.
//! - A mirror in pass `q` is drawn with a [`MirrorMaterial`] that samples
//!   the texture of `q`'s child through that mirror with
//!   [`speculum::projective_texture_matrix_rect`] (scaled to the
//!   rectangle's share of its texture), so a mirror seen in a mirror
//!   shows its own deeper pass: the mirror entity itself in the main camera,
//!   a copy ([`PassMirror`]) on the pass's layer in reflection passes. Past
//!   the last bounce, or where the pass was pruned, the reflection is black.
//! - A portal is drawn as a mirror is, over the pass through it weighted by
//!   its transmittance (that pass's camera looks out of the exit, the exit
//!   plane its oblique near plane, and the exit hidden in it); black without
//!   a pass (past the last bounce, pruned, or seen from behind).
//! - After Bevy's visibility check, each pass camera keeps only the meshes
//!   whose world box meets the pass's portal frustum
//!   ([`speculum::PortalFrustum::test_aabb`]).
//!
//! [`SpeculumFrame`] holds the frame's plan and what was drawn (the passes
//! through portals among them), pruned (hidden behind occluders among
//! them) and culled, and the frame's problems ([`SpeculumProblem`]: what
//! stopped planning, the mirror, portal and occluder entities left out,
//! each named), each also logged once.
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
//! [`spawn_scene`] spawns a [`speculum_scene::Scene`] (camera, boxes and
//! spheres, which are also its occluders, as for `speculum plan`, meshes,
//! planar mirrors, portals, background), and [`render_scene`]
//! renders one without a window into 8-bit RGB with the scene format's
//! pixel rule.

mod frame;
mod headless;
mod materials;
mod mirror;
mod occluder;
mod passes;
mod plugin;
mod portal;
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
pub use occluder::{Occluder, OccluderError};
pub use passes::{PassCamera, PassMirror, SpeculumCamera};
pub use plugin::SpeculumPlugin;
pub use portal::{Portal, PortalMeshError, world_portal};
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
