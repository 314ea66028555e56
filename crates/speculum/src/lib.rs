//! # speculum
//!
//! The math of real-time planar mirrors, as renderers draw them: by
//! rendering the scene again from a reflected viewpoint, masked to the
//! mirror, clipped at its plane, recursively.
//!
//! - [`Plane`], [`reflection_matrix`], [`reflected_view`]: the mirrored camera.
//! - [`oblique_near_plane`]: Lengyel's oblique near plane for each
//!   [`DepthRange`]; [`clip_distance_plane`] for hardware clip distances.
//! - [`PortalFrustum`]: culling to what is visible through a mirror.
//! - [`scissor_rect`], [`screen_polygon`]: a mirror's pixels, clipped in
//!   homogeneous space.
//! - [`projective_texture_matrix`]: the projected-texture technique.
//! - [`magnified_reflected_view`], [`magnified_reflected_eye`]: the lecture's
//!   magnification trick (the reflected scene moved along the mirror's normal).
//! - [`sphere_reflection_point`], [`refraction_virtual_vertex`],
//!   [`paraxial_refraction_matrix`]: virtual vertices for spherical mirrors
//!   and flat refracting interfaces (water).
//! - [`mesh_outline`] (feature `alloc`): the convex polygon a flat mirror
//!   mesh of an engine's stands for.
//! - [`portal_transform`], [`portal_view`], [`portal_eye`]: portals, a
//!   rigid motion where a mirror has a reflection.
//! - [`Ggx`]: the GGX microfacet lobe of a rough (glossy) mirror: its
//!   normal distribution, Smith masking, and visible-normal sampling with
//!   the estimator's weight, the math of a mirror's `roughness`;
//!   [`glossy_tap`]: where a renderer reads its reflected pass's image for
//!   each GGX direction to draw a rough mirror (distance- and view-dependent).
//! - [`plan`] (feature `alloc`): the interreflection planner, the tree of
//!   passes through mirrors and portals up to n surfaces deep
//!   ([`plan::build`] from a [`plan::Camera`] and [`plan::Mirror`]s,
//!   [`plan::build_world`] with [`plan::Portal`]s and occluders too,
//!   and of a pair of cameras for a headset's two eyes in one tree, a
//!   [`plan::StereoPlan`]);
//!   [`plan::back_to_front`] orders sibling passes for composing their
//!   windows without a stencil.
//!
//! The techniques are those of the lecture slides *Advanced Shading
//! Techniques*, on reflection: planar reflectors (the stencil and
//! projected-texture techniques), interreflections up to n bounces, curved
//! reflectors and refraction. Where these docs say "the lecture", they mean
//! those slides.
//!
//! ## Conventions
//!
//! ```text
//! handedness    right-handed world and view space; the camera looks down -z, +y up
//! vectors       column vectors, x' = M x; matrices column-major (glam)
//! angles        radians
//! planes        dot(n, x) + d = 0, unit n, front (reflecting) side where n points
//! pixels        origin top-left, x right, y down
//! ```
//!
//! Depth conventions, which every function that depends on one takes
//! explicitly:
//!
//! | [`DepthRange`] | near -> far (NDC) | APIs |
//! |---|---|---|
//! | `NegOneToOne` | -1 -> 1 | OpenGL, WebGL |
//! | `ZeroToOne` | 0 -> 1 | WebGPU, Vulkan, Direct3D, Metal |
//! | `ReverseZ` | 1 -> 0 | reversed 0..1 depth (compare GREATER) |
//!
//! ## Quick example
//!
//! ```
//! use speculum::{DepthRange, Plane, look_at, mirror_clip_plane, oblique_near_plane,
//!                perspective, reflected_view, glam::Vec3};
//!
//! let view = look_at(Vec3::new(0.0, 2.0, 5.0), Vec3::new(0.0, 0.3, 0.0), Vec3::Y).unwrap();
//! let proj = perspective(60f32.to_radians(), 4.0 / 3.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
//! let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
//!
//! // The camera that sees what the floor mirror shows, clipped at the floor.
//! let mirrored = reflected_view(view, &floor);
//! let clip = mirror_clip_plane(mirrored, &floor).unwrap();
//! let proj_clipped = oblique_near_plane(proj, clip, DepthRange::ZeroToOne).unwrap();
//! // Draw the scene with proj_clipped * mirrored, front faces flipped,
//! // masked to the floor's pixels.
//! # let _ = proj_clipped;
//! ```
//!
//! The planner lists every such pass, up to n bounces (feature `alloc`):
//!
//! ```
//! use speculum::{DepthRange, look_at, plan, glam::{UVec2, Vec2, Vec3}};
//! use speculum::plan::{Budgets, Camera, Mirror};
//!
//! let view = look_at(Vec3::new(0.0, 2.0, 5.0), Vec3::new(0.0, 0.3, 0.0), Vec3::Y).unwrap();
//! let camera = Camera::perspective(view, 60f32.to_radians(), 0.1, 100.0, UVec2::new(640, 480),
//!                                  DepthRange::ZeroToOne).unwrap();
//! // A 6 x 6 floor mirror facing up (+y), its "up" edge towards -z.
//! let floor = Mirror::rectangle(Vec3::ZERO, Vec3::Y, Vec3::NEG_Z, Vec2::splat(3.0),
//!                               Vec3::splat(0.8)).unwrap();
//! let passes = plan::build(&camera, &[floor], 2, &Budgets::default()).unwrap();
//! // The camera, then the floor's reflection (a floor cannot see itself).
//! assert_eq!(passes.passes().len(), 2);
//! assert_eq!(passes.passes()[1].mirror_path, vec![0]);
//! assert!(passes.passes()[1].flips_winding);
//! ```
//!
//! ## glam versions: your glam is the core's glam
//!
//! The core's API is in glam's types, and `speculum::glam` is the glam it
//! was built with: glam 0.34 by default, or an older one by a feature.
//!
//! | feature | `speculum::glam` | who turns it on |
//! |---|---|---|
//! | (none: the default) | glam 0.34, the newest | |
//! | `glam-0-33` | glam 0.33 | a user of glam 0.33 |
//! | `glam-0-32` | glam 0.32 (0.32.1 is Bevy 0.19's) | `speculum-bevy`; a user of glam 0.32, or of Bevy without the plugin |
//!
//! When a build turns on more than one, the oldest wins (an older glam is
//! only ever asked for on purpose). So an app with `bevy`, `speculum-bevy`
//! and a plain `speculum` in its manifest, resolved fresh, has one glam in
//! the API of Bevy and the core, and passes Bevy's own `Vec3` into the core
//! and gets Bevy's `Mat4` back with no conversion and no step of its own. A
//! user of the newest glam writes nothing: `glam = "0.34"` and `speculum`
//! share it.
//!
//! The features are not additive: turning on an older glam changes the
//! types of the API for the whole build. A library built on speculum should
//! therefore name the core's glam only as `speculum::glam` (never a glam of
//! its own), so that it compiles whichever glam the app's build picks.
//!
//! Why features and not a range of glam versions: Cargo picks the newest
//! release for each requirement on its own, so a range gives a fresh Bevy
//! app a glam 0.34 for the core beside Bevy's 0.32.1 (two glams: `expected
//! glam::Mat4, found a different glam::Mat4`). Each glam is a dependency of
//! its own minor version (no two can resolve to the same release); glam
//! 0.34 is always built, and an older one only when its feature is on.
//!
//! ```
//! use speculum::glam;
//!
//! // Code of the user's, in the user's glam types (with Bevy: bevy::math).
//! fn f(m: glam::Mat4) -> glam::Mat4 {
//!     m
//! }
//!
//! // The mirror y = 1: y -> 2 - y.
//! let r = f(speculum::reflection_matrix(
//!     &speculum::Plane::from_point_normal(glam::Vec3::Y, glam::Vec3::Y).unwrap(),
//! ));
//! assert_eq!(r.transform_point3(glam::Vec3::new(3.0, 5.0, -4.0)), glam::Vec3::new(3.0, -3.0, -4.0));
//! ```
//!
//! With Bevy, the same call in Bevy's types (compiled as a doctest of
//! `speculum-bevy`, and by CI in a fresh app outside the workspace that has
//! only the dependency lines of `speculum-bevy`'s README):
//!
//! ```text
//! use bevy::math::{Mat4, Vec3};
//! let r: Mat4 = speculum::reflection_matrix(
//!     &speculum::Plane::from_point_normal(Vec3::Y, Vec3::Y).unwrap(),
//! );
//! ```
//!
//! Each glam is tested: 0.34 by the workspace's tests, 0.33 and 0.32 by
//! `scripts/glam-range` (the core's own tests with `glam-0-33` and with
//! `glam-0-32`), and 0.32.1 in a user's types by the crate
//! `speculum-glam-check` (a user's `glam = "=0.32.1"` `Vec3` in and `Mat4`
//! out) and by speculum-bevy's tests.
//!
//! ## Feature flags
//!
//! - `std` (default): use the standard library's float functions; implies
//!   `alloc`. Enables glam's default features (its `std`, its integer and
//!   `f64` types).
//! - `libm`: use `libm` for float functions, for `no_std` targets
//!   (`default-features = false, features = ["libm"]`); turns on glam's
//!   `libm` and `u32` (`UVec2` is in this API).
//! - `alloc`: the [`plan`] module, which allocates its pass tree.
//! - `glam-0-32`, `glam-0-33`: the API in glam 0.32's (Bevy 0.19's) or
//!   0.33's types instead of glam 0.34's; see "glam versions" above.
//!
//! One of `std` and `libm` must be enabled.
//!
//! ## Errors
//!
//! Nothing here panics on input. Constructors return `Option` (degenerate or
//! non-finite input has no answer); operations that can fail for several
//! reasons return a `Result` with a small error enum.

#![no_std]
#![deny(missing_docs)]
// `!(x > limit)` is the crate's idiom for "reject unless provably fine": it
// is true for NaN, where `x <= limit` would be false and let NaN through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("speculum needs one of the features `std` or `libm` for its float functions");

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

// `speculum::glam`, the glam the API is in (see "glam versions"): the
// oldest glam feature turned on, else glam 0.34. Every module names it as
// `crate::glam`.
#[cfg(not(any(feature = "glam-0-32", feature = "glam-0-33")))]
pub use glam;
#[cfg(feature = "glam-0-32")]
pub use glam_0_32 as glam;
#[cfg(all(feature = "glam-0-33", not(feature = "glam-0-32")))]
pub use glam_0_33 as glam;

mod aabb;
mod camera;
mod ggx;
mod glossy_filter;
mod magnify;
mod math;
mod oblique;
mod plane;
mod polygon;
mod portal;
mod portal_frustum;
mod projective_texture;
mod reflection;
mod refraction;
mod scissor;
mod sphere_mirror;
mod view;

#[cfg(feature = "alloc")]
mod clip_planes;
#[cfg(feature = "alloc")]
mod hull;
#[cfg(feature = "alloc")]
mod outline;
#[cfg(feature = "alloc")]
pub mod plan;
#[cfg(feature = "alloc")]
pub use clip_planes::{
    MAX_CLIP_DISTANCES, child_clip_planes, clip_polygon_to_planes, plan_clip_planes,
    plan_clip_planes_with_portals, portal_clip_planes,
};
#[cfg(feature = "alloc")]
pub use hull::convex_hull;
#[cfg(feature = "alloc")]
pub use outline::{COVERAGE_TOLERANCE, OutlineError, mesh_outline};

pub use aabb::transformed_aabb;
pub use camera::{
    DepthRange, infinite_far, look_at, perspective, perspective_infinite, perspective_near_far,
    stereo_views,
};
pub use ggx::{Ggx, GgxSample, ggx_reflect, vndf_disc_point};
pub use glossy_filter::{
    GlossyTap, GlossyTaps, MAX_GLOSSY_TAPS, glossy_tap, glossy_taps, hammersley, tangent_frame,
};
pub use magnify::{
    magnification_plane, magnified_reflected_eye, magnified_reflected_view, magnified_window_point,
    max_magnify,
};
pub use oblique::{
    ObliqueError, clip_distance_plane, mirror_clip_plane, oblique_near_plane, offset_plane,
};
pub use plane::{COPLANAR_TOLERANCE, Plane};
pub use polygon::{
    CONVEXITY_TOLERANCE, MAX_POLYGON_VERTICES, PLANARITY_TOLERANCE, PolygonError, Rectangle,
    convex_polygon_plane, polygon_fan, rectangle_corners,
};
pub use portal::{portal_eye, portal_transform, portal_view};
pub use portal_frustum::{Containment, MAX_FRUSTUM_PLANES, PortalFrustum};
pub use projective_texture::{
    TextureOrigin, projective_texture_matrix, projective_texture_matrix_rect,
};
pub use reflection::{
    reflect_plane, reflect_point, reflect_vector, reflection_affine, reflection_chain,
    reflection_matrix,
};
pub use refraction::{
    Refraction, RefractionError, RefractionView, critical_angle, paraxial_depth_error,
    paraxial_refraction_matrix, refract_direction, refraction_virtual_vertex,
};
pub use scissor::{
    MAX_CLIPPED_VERTICES, ScissorRect, ScreenPolygon, crop_to_rect, rect_of_points, scissor_rect,
    screen_polygon,
};
pub use sphere_mirror::{
    SphereError, SphereMirrorView, SphereReflection, SphereSide, sphere_reflection_point,
};
pub use view::{flips_winding, reflected_eye, reflected_view, reflected_view_proper};

#[cfg(test)]
mod glam_version {
    // `speculum::glam` is the oldest glam turned on: these compile only if
    // the types are the same (`glam` is 0.34's crate, `glam_0_33` and
    // `glam_0_32` the older ones').
    #[cfg(not(any(feature = "glam-0-32", feature = "glam-0-33")))]
    #[test]
    fn the_default_is_glam_0_34() {
        let v: ::glam::Vec3 = crate::glam::Vec3::X;
        assert_eq!(v.x, 1.0);
    }

    #[cfg(all(feature = "glam-0-33", not(feature = "glam-0-32")))]
    #[test]
    fn glam_0_33_is_the_apis() {
        let v: glam_0_33::Vec3 = crate::glam::Vec3::X;
        assert_eq!(v.x, 1.0);
    }

    #[cfg(feature = "glam-0-32")]
    #[test]
    fn glam_0_32_wins() {
        let v: glam_0_32::Vec3 = crate::glam::Vec3::X;
        assert_eq!(v.x, 1.0);
    }
}
