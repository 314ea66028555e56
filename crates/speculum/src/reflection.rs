//! Reflection through a plane.
//!
//! ```text
//! plane dot(n, x) + d = 0, |n| = 1
//!
//!     | I - 2 n n^T   -2 d n |        x' = x - 2 (dot(n, x) + d) n
//! R = |                      |
//!     |     0^T          1   |        R R = I,  det R = -1,  R^T = R^-1 on the linear part
//!
//! the lecture writes the offset with a point P on the plane: -2 d n = 2 dot(P, n) n.
//! A chain of m reflections has determinant (-1)^m.
//! ```

use crate::glam::{Affine3A, Mat3, Mat4, Vec3, Vec4};

use crate::Plane;

/// The 4x4 reflection through `plane` (column vectors, column-major).
///
/// ```text
/// R = [[I - 2 n n^T, -2 d n], [0, 1]]
/// ```
///
/// ```
/// use speculum::{Plane, reflection_matrix, glam::Vec3};
/// // Mirror x = 1 (n = +x, d = -1): the point (3, 0, 0) goes to (-1, 0, 0).
/// let mirror = Plane::from_point_normal(Vec3::X, Vec3::X).unwrap();
/// let r = reflection_matrix(&mirror);
/// assert_eq!(r.transform_point3(Vec3::new(3.0, 0.0, 0.0)), Vec3::new(-1.0, 0.0, 0.0));
/// assert_eq!(r.determinant(), -1.0);
/// ```
pub fn reflection_matrix(plane: &Plane) -> Mat4 {
    let n = plane.normal;
    let t = -2.0 * plane.d * n;
    Mat4::from_cols(
        Vec4::new(
            1.0 - 2.0 * n.x * n.x,
            -2.0 * n.x * n.y,
            -2.0 * n.x * n.z,
            0.0,
        ),
        Vec4::new(
            -2.0 * n.x * n.y,
            1.0 - 2.0 * n.y * n.y,
            -2.0 * n.y * n.z,
            0.0,
        ),
        Vec4::new(
            -2.0 * n.x * n.z,
            -2.0 * n.y * n.z,
            1.0 - 2.0 * n.z * n.z,
            0.0,
        ),
        t.extend(1.0),
    )
}

/// The reflection through `plane` as an affine transform (the same map as
/// [`reflection_matrix`], in glam's 3x4 form).
///
/// ```
/// use speculum::{Plane, reflection_affine, glam::Vec3};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let r = reflection_affine(&floor);
/// assert_eq!(r.transform_point3(Vec3::new(1.0, 2.0, 3.0)), Vec3::new(1.0, -2.0, 3.0));
/// ```
pub fn reflection_affine(plane: &Plane) -> Affine3A {
    let n = plane.normal;
    let linear = Mat3::IDENTITY - 2.0 * Mat3::from_cols(n * n.x, n * n.y, n * n.z);
    Affine3A::from_mat3_translation(linear, -2.0 * plane.d * n)
}

/// Reflects a point: `p - 2 (dot(n, p) + d) n`.
///
/// ```
/// use speculum::{Plane, reflect_point, glam::Vec3};
/// let wall = Plane::from_point_normal(Vec3::new(0.0, 0.0, -3.0), Vec3::Z).unwrap();
/// assert_eq!(reflect_point(&wall, Vec3::new(0.0, 2.0, 5.0)), Vec3::new(0.0, 2.0, -11.0));
/// ```
#[inline]
pub fn reflect_point(plane: &Plane, p: Vec3) -> Vec3 {
    p - 2.0 * plane.signed_distance(p) * plane.normal
}

/// Reflects a direction (no translation): `v - 2 dot(n, v) n`.
///
/// ```
/// use speculum::{Plane, reflect_vector, glam::Vec3};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// assert_eq!(reflect_vector(&floor, Vec3::new(1.0, -1.0, 0.0)), Vec3::new(1.0, 1.0, 0.0));
/// ```
#[inline]
pub fn reflect_vector(plane: &Plane, v: Vec3) -> Vec3 {
    v - 2.0 * plane.normal.dot(v) * plane.normal
}

/// Reflects the plane `other` through `mirror`: the plane of the mirrored
/// points, with the mirrored front side (the orientation flips with the
/// space: a point on `other`'s front side maps to the front side of the
/// result).
///
/// ```
/// use speculum::{Plane, reflect_plane, glam::Vec3};
/// let mirror = Plane::from_point_normal(Vec3::ZERO, Vec3::X).unwrap();
/// // x = 2 facing +x reflects to x = -2 facing -x.
/// let p = Plane::from_point_normal(Vec3::new(2.0, 0.0, 0.0), Vec3::X).unwrap();
/// let q = reflect_plane(&mirror, &p);
/// assert_eq!((q.normal, q.d), (-Vec3::X, -2.0));
/// ```
pub fn reflect_plane(mirror: &Plane, other: &Plane) -> Plane {
    // R^-T = R^T for a reflection, and R^T p = (n' , d') with
    // n' = n_o - 2 (n . n_o) n  and  d' = d_o - 2 d (n . n_o).
    let k = mirror.normal.dot(other.normal);
    Plane {
        normal: other.normal - 2.0 * k * mirror.normal,
        d: other.d - 2.0 * mirror.d * k,
    }
}

/// The composition of reflections through `planes`, applied to points in
/// order: first through `planes[0]`, then `planes[1]`, ...
///
/// ```text
/// M = R_{m-1} ... R_1 R_0,   det M = (-1)^m
/// ```
///
/// Note the order differs from a mirror path's view matrix: the view of the
/// path `[a, b]` is `V R_a R_b` (see [`crate::plan`]).
///
/// ```
/// use speculum::{Plane, reflection_chain, glam::Vec3};
/// // Two parallel mirrors x = 0 and x = 1 compose to a translation by 2.
/// let a = Plane::from_point_normal(Vec3::ZERO, Vec3::X).unwrap();
/// let b = Plane::from_point_normal(Vec3::X, -Vec3::X).unwrap();
/// let m = reflection_chain(&[a, b]);
/// assert_eq!(m.transform_point3(Vec3::new(0.25, 0.0, 0.0)), Vec3::new(2.25, 0.0, 0.0));
/// ```
pub fn reflection_chain(planes: &[Plane]) -> Mat4 {
    planes
        .iter()
        .fold(Mat4::IDENTITY, |acc, p| reflection_matrix(p) * acc)
}
