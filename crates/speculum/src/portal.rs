//! Portals: a rigid motion where a mirror has a reflection.
//!
//! ```text
//! entry A, exit B: rectangles with frames (r, u, n), r = cross(u, n), centres c_A, c_B
//! X_AB(x) = c_B + R (x - c_A)        R = [-r_B, u_B, -n_B] [r_A, u_A, n_A]^T
//!           R r_A = -r_B,  R u_A = u_B,  R n_A = -n_B      (half a turn about the up axis)
//! det R = +1                         a rotation: no winding flip
//! X_BA = X_AB^-1                     (R^T = [-r_A, u_A, -n_A] [r_B, u_B, n_B]^T)
//!
//! a ray hitting A's front at p along d continues from X_AB(p) along R d,
//! leaving B's front (dot(R d, n_B) = -dot(d, n_A) > 0)
//!
//! the pass through A, seen from a pass with view V and eye e:
//!   view         V X_BA                 (what lies beyond B, brought in front of A's back)
//!   virtual eye  X_AB(e)                behind B: X_AB maps A's front half-space to B's back
//!   clip plane   B's plane, front kept  (the near plane of the oblique projection)
//!   frustum      from X_AB(e) through B's rectangle
//!   region       A's rectangle projected with the parent pass, inside the parent's region
//! a chain A, C composes as reflections do: view V X_BA X_DC, eye X_CD(X_AB(e))
//! ```
//!
//! A point `x` on the continued ray is `X_AB(p) + l R d = X_AB(p + l d)`:
//! the viewer sees it where `p + l d`, the ray prolonged beyond A, is,
//! that is at `X_BA(x)`. So the pass draws the world moved by `X_BA`,
//! with view `V X_BA`, and its eye, the point that view maps to the
//! origin, is `X_AB(e)`.

use crate::glam::{Mat3, Mat4, Vec3};

use crate::Rectangle;

/// The rigid motion `X_AB` taking a ray that enters `entry` to where it
/// leaves `exit`: `entry`'s centre to `exit`'s, its right to `exit`'s left,
/// its up to `exit`'s up, its normal to the opposite of `exit`'s.
///
/// ```text
/// X_AB(x) = c_B + R (x - c_A)        R = [-r_B, u_B, -n_B] [r_A, u_A, n_A]^T,  det R = +1
/// a ray at p along d into A's front leaves B's front at X_AB(p) along R d
/// the pass through A: view V X_BA, virtual eye X_AB(e), near plane on B
/// ```
///
/// (derived in `docs/math.md`, section 10). For rectangles of the same size it maps
/// `entry`'s corners onto `exit`'s, corner 0 to 1, 1 to 0, 2 to 3 and 3 to 2
/// ([`Rectangle::corners`]).
///
/// ```
/// use speculum::{Rectangle, portal_transform, glam::{Vec2, Vec3}};
/// // Entry on the wall z = -3 facing +z; exit on the wall x = 3 facing -x.
/// let a = Rectangle::new(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec3::Y, Vec2::ONE).unwrap();
/// let b = Rectangle::new(Vec3::new(3.0, 1.0, 0.0), Vec3::NEG_X, Vec3::Y, Vec2::ONE).unwrap();
/// let x = portal_transform(&a, &b);
/// assert_eq!(x.transform_point3(a.center), b.center);
/// // A ray into A (along -z) leaves B along B's normal, -x.
/// assert!(x.transform_vector3(Vec3::NEG_Z).abs_diff_eq(Vec3::NEG_X, 1e-6));
/// assert!((x.determinant() - 1.0).abs() < 1e-6);
/// ```
pub fn portal_transform(entry: &Rectangle, exit: &Rectangle) -> Mat4 {
    let from = Mat3::from_cols(entry.right, entry.up, entry.normal);
    let to = Mat3::from_cols(-exit.right, exit.up, -exit.normal);
    let rotation = to * from.transpose();
    let translation = exit.center - rotation * entry.center;
    Mat4::from_cols(
        rotation.x_axis.extend(0.0),
        rotation.y_axis.extend(0.0),
        rotation.z_axis.extend(0.0),
        translation.extend(1.0),
    )
}

/// The view of the pass through `entry` to `exit`, seen in a pass with
/// view `view`: `view * X_BA`, the world beyond the exit drawn where the
/// viewer sees it through the entry.
///
/// ```
/// use speculum::{Rectangle, look_at, portal_eye, portal_view, glam::{Vec2, Vec3}};
/// let a = Rectangle::new(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec3::Y, Vec2::ONE).unwrap();
/// let b = Rectangle::new(Vec3::new(3.0, 1.0, 0.0), Vec3::NEG_X, Vec3::Y, Vec2::ONE).unwrap();
/// let eye = Vec3::new(0.0, 1.0, 2.0);
/// let view = look_at(eye, Vec3::new(0.0, 1.0, -3.0), Vec3::Y).unwrap();
/// // The virtual eye is where the pass's view puts the origin, behind B.
/// let virtual_eye = portal_eye(eye, &a, &b);
/// let through = portal_view(view, &a, &b);
/// assert!(through.transform_point3(virtual_eye).length() < 1e-5);
/// assert!(b.plane().signed_distance(virtual_eye) < 0.0);
/// ```
pub fn portal_view(view: Mat4, entry: &Rectangle, exit: &Rectangle) -> Mat4 {
    view * portal_transform(exit, entry)
}

/// The virtual eye of the pass through `entry` to `exit` for a viewer at
/// `eye`: `X_AB(eye)`, behind the exit when `eye` is in front of the entry.
pub fn portal_eye(eye: Vec3, entry: &Rectangle, exit: &Rectangle) -> Vec3 {
    portal_transform(entry, exit).transform_point3(eye)
}
