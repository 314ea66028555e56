//! Axis-aligned boxes under affine transforms: the world box of an object's
//! local box, as culling against a [`PortalFrustum`](crate::PortalFrustum)
//! needs it.
//!
//! ```text
//! corners   c_s = center + s * half      for the 8 sign vectors s in {-1, +1}^3
//! world box [min_s M c_s, max_s M c_s]   componentwise, M affine (last row 0 0 0 1)
//! ```
//!
//! The box is the tightest axis-aligned box around the transformed local
//! box (it holds every point the local box holds, transformed).

use crate::glam::{Mat4, Vec3};

/// The axis-aligned box around the box `[min, max]` transformed by the
/// affine `matrix`: the componentwise minimum and maximum of its eight
/// transformed corners. `min <= max` is the caller's to keep; the bounds of
/// a non-finite matrix or box mean nothing.
///
/// ```
/// use speculum::{transformed_aabb, glam::{Mat4, Vec3}};
/// // The unit box turned a quarter about +z then moved by x + 10: its x
/// // extent comes from y (-1..1), its y extent from x.
/// let m = Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0))
///     * Mat4::from_rotation_z(core::f32::consts::FRAC_PI_2);
/// let (min, max) = transformed_aabb(m, Vec3::new(0.0, -1.0, 0.0), Vec3::new(2.0, 1.0, 3.0));
/// assert!(min.abs_diff_eq(Vec3::new(9.0, 0.0, 0.0), 1e-5));
/// assert!(max.abs_diff_eq(Vec3::new(11.0, 2.0, 3.0), 1e-5));
/// ```
pub fn transformed_aabb(matrix: Mat4, min: Vec3, max: Vec3) -> (Vec3, Vec3) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for corner in 0..8u32 {
        let pick = |bit: u32, a: f32, b: f32| if corner & bit == 0 { a } else { b };
        let p = Vec3::new(
            pick(1, min.x, max.x),
            pick(2, min.y, max.y),
            pick(4, min.z, max.z),
        );
        let q = matrix.transform_point3(p);
        lo = lo.min(q);
        hi = hi.max(q);
    }
    (lo, hi)
}
