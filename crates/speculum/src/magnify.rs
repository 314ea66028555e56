//! The lecture's magnification / minification trick: translating the
//! reflected scene perpendicular to the mirror.
//!
//! ```text
//! mirror      s(x) = dot(n, x) + d, unit n towards the viewer (front side), R its reflection
//! offset t    the scene's `magnify`; t > 0 brings the virtual scene towards the viewer
//!
//! point map   M x = R x + t n = T(t n) R x          (the virtual point of x)
//! view        V' = V T(t n) R = V M
//! M M = I     M is the reflection in the plane s(x) = t / 2: offset_plane(mirror, t / 2)
//! eye         e' = M^-1 e = M e = R e + t n          (s(e') = t - s(e))
//! clip        M x is behind the mirror (s(M x) = t - s(x) <= 0) when s(x) >= t:
//!             keep offset_plane(mirror, t); the virtual eye is behind it when s(e) > 0
//! window      a point w of the mirror (s(w) = 0) goes to M w = w + t n, in the clip plane:
//!             the pass's rays start on the mirror polygon moved by t n
//! t = 0       M = R, and every function here returns exactly what the plain
//!             reflection gives (no translation is applied)
//! ```
//!
//! `t > 0` moves the virtual scene towards the viewer (it looks larger, like
//! a slightly concave mirror), `t < 0` away from it (smaller, like a slightly
//! convex one). It is a hack: no planar mirror shows this. Objects with
//! `0 <= s(x) < t` (in front of a magnifying mirror, nearer than `t`) are not
//! reflected; a minifying one (`t < 0`) also reflects what lies up to `|t|`
//! behind it.
//!
//! The portal of such a pass is the frustum from `e'` through the *moved*
//! polygon `P + t n`, not through `P`: the ray of the camera through a point
//! `w` of `P` is, mapped back by `M`, the ray from `e'` through `M w = w + t n`
//! (see `docs/math.md`, "Magnifying mirrors").

use crate::glam::{Mat4, Vec3};

use crate::{Plane, offset_plane, reflect_point, reflected_view};

/// The mirrored view with the virtual scene translated by `offset` along the
/// mirror's normal (see the module docs): `view * T(offset n) * R`. With
/// `offset == 0` it is exactly [`reflected_view`].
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
    if offset == 0.0 {
        return reflected_view(view, mirror);
    }
    reflected_view(
        view * Mat4::from_translation(mirror.normal * offset),
        mirror,
    )
}

/// The virtual eye of [`magnified_reflected_view`]: `R e + offset n`, the
/// point the magnified view sees from (`M` is an involution, so it is also
/// `M e`). With `offset == 0` it is exactly [`reflect_point`]`(mirror, eye)`.
///
/// ```
/// use speculum::{Plane, magnified_reflected_eye, magnified_reflected_view, glam::{Mat4, Vec3}};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// // The eye 2 above the floor; its image 2 below, lifted by 0.5.
/// let e = magnified_reflected_eye(Vec3::new(1.0, 2.0, 0.0), &floor, 0.5);
/// assert_eq!(e, Vec3::new(1.0, -1.5, 0.0));
/// // The magnified view of a camera at (1, 2, 0) has its origin there.
/// let view = Mat4::from_translation(-Vec3::new(1.0, 2.0, 0.0));
/// let v = magnified_reflected_view(view, &floor, 0.5);
/// assert!(v.transform_point3(e).length() < 1e-6);
/// ```
pub fn magnified_reflected_eye(eye: Vec3, mirror: &Plane, offset: f32) -> Vec3 {
    let image = reflect_point(mirror, eye);
    if offset == 0.0 {
        image
    } else {
        image + mirror.normal * offset
    }
}

/// The plane whose reflection is the magnified point map `M x = R x + t n`:
/// [`offset_plane`]`(mirror, offset / 2)`. Plane sets of a parent pass (its
/// portal frustum) map into a magnified child by reflecting in it. With
/// `offset == 0` it is `*mirror`.
///
/// ```
/// use speculum::{Plane, magnification_plane, reflect_point, glam::Vec3};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let half = magnification_plane(&floor, 0.5);
/// // R (0, 2, 0) + 0.5 y = (0, -1.5, 0): the reflection in y = 0.25.
/// assert_eq!(reflect_point(&half, Vec3::new(0.0, 2.0, 0.0)), Vec3::new(0.0, -1.5, 0.0));
/// ```
pub fn magnification_plane(mirror: &Plane, offset: f32) -> Plane {
    offset_plane(mirror, offset * 0.5)
}

/// A point of the mirror as the magnified pass starts from it: `w + offset
/// n` (`M w` for `w` in the mirror's plane), in the clip plane
/// [`offset_plane`]`(mirror, offset)`. With `offset == 0` it is `w`.
///
/// ```
/// use speculum::{Plane, magnified_window_point, offset_plane, glam::Vec3};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let w = magnified_window_point(Vec3::new(1.0, 0.0, 2.0), &floor, 0.5);
/// assert_eq!(w, Vec3::new(1.0, 0.5, 2.0));
/// assert_eq!(offset_plane(&floor, 0.5).signed_distance(w), 0.0);
/// ```
pub fn magnified_window_point(w: Vec3, mirror: &Plane, offset: f32) -> Vec3 {
    if offset == 0.0 {
        w
    } else {
        w + mirror.normal * offset
    }
}

/// The largest `|offset|` a mirror polygon takes: its extent, the largest
/// distance of a vertex from the centroid (0 for no vertices). The trick
/// stands for a slight curvature, and within this bound every magnified
/// pass keeps its coordinates (virtual eye, clip plane, window) within the
/// scale of the mirror's own, so that the `f32` matrices neither overflow
/// nor lose the mirror's precision.
///
/// ```
/// use speculum::{max_magnify, glam::Vec3};
/// // A 6 x 8 rectangle: half its diagonal is 5.
/// let r = [Vec3::new(-3.0, -4.0, 0.0), Vec3::new(3.0, -4.0, 0.0),
///          Vec3::new(3.0, 4.0, 0.0), Vec3::new(-3.0, 4.0, 0.0)];
/// assert_eq!(max_magnify(&r), 5.0);
/// ```
pub fn max_magnify(vertices: &[Vec3]) -> f32 {
    if vertices.is_empty() {
        return 0.0;
    }
    let centroid = vertices.iter().fold(Vec3::ZERO, |a, v| a + *v) / vertices.len() as f32;
    vertices
        .iter()
        .map(|v| (*v - centroid).length())
        .fold(0.0f32, f32::max)
}
