//! The lecture's magnification / minification trick: translating the
//! reflected scene perpendicular to the mirror.
//!
//! ```text
//! V' = V T(t n) R          n: the mirror's unit normal, t: the offset
//! ```
//!
//! `t > 0` moves the virtual scene towards the viewer (it looks larger, like
//! a slightly concave mirror), `t < 0` away from it (smaller, like a slightly
//! convex one). It is a hack: no planar mirror shows this, and the reference
//! tracer does not. The clip plane moves too: the virtual point `R x + t n`
//! is behind the mirror when `-s(x) + t <= 0`, so keep `s(x) >= t`, the
//! plane [`offset_plane`](crate::offset_plane)`(mirror, t)`.

use glam::Mat4;

use crate::{Plane, reflected_view};

/// The mirrored view with the virtual scene translated by `offset` along the
/// mirror's normal (see the module docs).
///
/// ```
/// use speculum::{Plane, magnified_reflected_view, reflected_view, glam::{Mat4, Vec3}};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let v = magnified_reflected_view(Mat4::IDENTITY, &floor, 0.5);
/// // The point (0, 2, 0) is imaged at (0, -2, 0), then lifted to (0, -1.5, 0).
/// assert_eq!(v.transform_point3(Vec3::new(0.0, 2.0, 0.0)), Vec3::new(0.0, -1.5, 0.0));
/// assert_eq!(magnified_reflected_view(Mat4::IDENTITY, &floor, 0.0), reflected_view(Mat4::IDENTITY, &floor));
/// ```
pub fn magnified_reflected_view(view: Mat4, mirror: &Plane, offset: f32) -> Mat4 {
    reflected_view(
        view * Mat4::from_translation(mirror.normal * offset),
        mirror,
    )
}
