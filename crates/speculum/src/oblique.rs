//! Clipping at the mirror plane: Eric Lengyel's oblique near plane, and the
//! world-space plane for hardware clip distances.
//!
//! ```text
//! C: clip plane in view space, kept geometry where dot(C, x) > 0, the camera
//!    (the view-space origin) strictly on the negative side: C.w < 0.
//! P: perspective projection, rows M1 M2 M3 M4 (M3 depth, M4 = (0, 0, -1, 0)):
//!
//!     | a 0 c 0 |
//!     | 0 b e 0 |     q = ((sx + c) / a, (sy + e) / b, -1, (z_far + A) / B)
//!     | 0 0 A B |     the view-space frustum corner opposite the plane
//!     | 0 0 -1 0|     (z_far: far depth in NDC, 1 for GL and 0..1, 0 for reversed;
//!                      sx = sgn(C.x / a), sy = sgn(C.y / b): the signs of the plane in
//!                      clip space, which are Lengyel's sgn C.x, sgn C.y when a, b > 0)
//!
//! new depth row, with M4.q = 1:
//!   NegOneToOne   M3' = 2 C / (C.q) - M4       plane -> -1, q -> +1
//!   ZeroToOne     M3' = C / (C.q)              plane ->  0, q -> +1
//!   ReverseZ      M3' = M4 - C / (C.q)         plane -> +1, q ->  0
//! ```
//!
//! Only the depth row changes, so `x`, `y` and `w` (the screen position and
//! the texture coordinates of the projected-texture technique) are exactly
//! those of `P`. The costs: the far plane tilts (it passes through `q`), depth
//! precision drops as the plane turns away from the view direction, depth is
//! no longer linearised by `P`'s near/far (fog, SSAO and SSR that read depth
//! need the original `P`), and the matrix degenerates as the camera nears the
//! plane (`C.w -> 0`). A common remedy for geometry lying exactly on the
//! mirror plane is a small bias: [`offset_plane`] moves the plane along its
//! normal before the matrix is built.

use core::fmt;

use crate::glam::{Mat4, Vec4};

use crate::{DepthRange, Plane, math::abs};

/// Why an oblique projection could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObliqueError {
    /// The projection is not a perspective projection of the form
    /// documented in [`oblique_near_plane`] (orthographic, skewed, singular
    /// or non-finite).
    NotPerspective,
    /// The clip plane has a zero normal or a non-finite component.
    InvalidPlane,
    /// The camera is on or in front of the clip plane (`C.w >= 0`): the plane
    /// cannot serve as a near plane.
    CameraNotBehindPlane,
    /// The plane does not reach the far corner of the frustum (`C.q <= 0`):
    /// all of the view volume would be clipped.
    PlaneOutsideFrustum,
}

impl fmt::Display for ObliqueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ObliqueError::NotPerspective => "the projection is not a perspective projection",
            ObliqueError::InvalidPlane => "the clip plane is degenerate or not finite",
            ObliqueError::CameraNotBehindPlane => {
                "the camera is not strictly on the negative side of the clip plane"
            }
            ObliqueError::PlaneOutsideFrustum => "the clip plane leaves nothing of the view volume",
        })
    }
}

impl core::error::Error for ObliqueError {}

/// Lengyel's oblique near plane: `projection` with its near plane replaced
/// by the view-space plane `clip_plane_view` (kept side `dot(C, x) > 0`,
/// camera on the negative side), for the depth convention `depth` (see the
/// module docs for the formula).
///
/// Works for finite and infinite far planes, and for off-centre frusta
/// (`P[0][2]`, `P[1][2]` non-zero). `projection` must have the w row
/// `(0, 0, -1, 0)` (right-handed, as [`perspective`](crate::perspective) makes).
///
/// # Errors
///
/// [`ObliqueError`] when the projection is not perspective, the plane is
/// degenerate, the camera is on or in front of the plane, or the plane clips
/// the whole view volume. It never returns a non-finite matrix.
///
/// ```
/// use speculum::{oblique_near_plane, perspective, DepthRange, glam::{Vec3, Vec4}};
/// let p = perspective(1.0, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
/// // A mirror 2 units ahead, kept side beyond it: -z - 2 > 0, C = (0, 0, -1, -2).
/// let c = Vec4::new(0.0, 0.0, -1.0, -2.0);
/// let o = oblique_near_plane(p, c, DepthRange::ZeroToOne).unwrap();
/// // Points on the plane get depth 0, the new near depth.
/// let on_plane = o.project_point3(Vec3::new(0.3, -0.2, -2.0));
/// assert!(on_plane.z.abs() < 1e-5);
/// // A fronto-parallel plane at distance 2 gives the projection with near = 2.
/// let expected = perspective(1.0, 1.0, 2.0, 100.0, DepthRange::ZeroToOne).unwrap();
/// assert!(o.abs_diff_eq(expected, 1e-4));
/// ```
pub fn oblique_near_plane(
    projection: Mat4,
    clip_plane_view: Vec4,
    depth: DepthRange,
) -> Result<Mat4, ObliqueError> {
    let p = projection;
    if !p.is_finite() {
        return Err(ObliqueError::NotPerspective);
    }
    // glam is column-major: p.col(j)[i] is row i, column j.
    let (a, c) = (p.x_axis.x, p.z_axis.x);
    let (b, e) = (p.y_axis.y, p.z_axis.y);
    let (depth_a, depth_b) = (p.z_axis.z, p.w_axis.z);
    let w_row = Vec4::new(p.x_axis.w, p.y_axis.w, p.z_axis.w, p.w_axis.w);
    let structural_zeros = [
        p.y_axis.x, p.w_axis.x, p.x_axis.y, p.w_axis.y, p.x_axis.z, p.y_axis.z,
    ];
    if w_row != Vec4::new(0.0, 0.0, -1.0, 0.0)
        || structural_zeros.iter().any(|&z| z != 0.0)
        || a == 0.0
        || b == 0.0
        || depth_b == 0.0
    {
        return Err(ObliqueError::NotPerspective);
    }
    let cp = clip_plane_view;
    if !cp.is_finite() || cp.truncate() == crate::glam::Vec3::ZERO {
        return Err(ObliqueError::InvalidPlane);
    }
    // No normalisation: both tests below are sign tests and the new row
    // C / (C.q) does not depend on C's scale.
    if !(cp.w < 0.0) {
        return Err(ObliqueError::CameraNotBehindPlane);
    }
    // The corner of the far face farthest along C: in clip space the plane is
    // P^-T C, whose x and y are C.x / a and C.y / b, so the corner's NDC x, y
    // are the signs of those (a or b is negative in a mirrored or y-flipped
    // projection, the Vulkan habit).
    let q = Vec4::new(
        (sign(cp.x) * sign(a) + c) / a,
        (sign(cp.y) * sign(b) + e) / b,
        -1.0,
        (depth.far_ndc() + depth_a) / depth_b,
    );
    let cq = cp.dot(q);
    if !(cq > 0.0) || !cq.is_finite() {
        return Err(ObliqueError::PlaneOutsideFrustum);
    }
    let scaled = cp * (1.0 / cq);
    let row = match depth {
        DepthRange::NegOneToOne => 2.0 * scaled - w_row,
        DepthRange::ZeroToOne => scaled,
        DepthRange::ReverseZ => w_row - scaled,
    };
    // The rest of the matrix was checked finite on entry.
    if !row.is_finite() || abs(row.w) > f32::MAX / 4.0 {
        return Err(ObliqueError::PlaneOutsideFrustum);
    }
    let mut out = p;
    out.x_axis.z = row.x;
    out.y_axis.z = row.y;
    out.z_axis.z = row.z;
    out.w_axis.z = row.w;
    Ok(out)
}

/// `sgn` with `sgn(0) = 0`, as Lengyel's corner choice needs (a zero
/// component selects the frustum's centre line, where either corner works).
fn sign(x: f32) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The view-space clip plane of a mirror for a pass rendered with
/// `pass_view` (for the mirror path `[.., m]`, `pass_view = V R_.. R_m` and
/// `mirror` is `m`'s world plane, front side reflecting): the kept side is
/// the front of the mirror in world space, and the pass's camera (the virtual
/// eye, behind the mirror) lies on the negative side, as
/// [`oblique_near_plane`] needs.
///
/// ```text
/// C = pass_view^-T (n, d)       C.w = signed distance of the virtual eye < 0
/// ```
///
/// `None` when `pass_view` is singular.
///
/// ```
/// use speculum::{Plane, look_at, mirror_clip_plane, reflected_view, glam::Vec3};
/// let view = look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
/// let mirror = Plane::from_point_normal(Vec3::new(0.0, 0.0, -1.0), Vec3::Z).unwrap();
/// let c = mirror_clip_plane(reflected_view(view, &mirror), &mirror).unwrap();
/// // The virtual eye at z = -7 is 6 units behind the mirror.
/// assert!((c.w + 6.0).abs() < 1e-5);
/// ```
pub fn mirror_clip_plane(pass_view: Mat4, mirror: &Plane) -> Option<Vec4> {
    mirror.transform(pass_view).map(|p| p.to_vec4())
}

/// The world-space plane for a hardware clip distance in a mirror pass:
/// the vertex shader writes `clip_distance = dot(plane, (x_world, 1))`, and
/// the rasteriser keeps `clip_distance >= 0`, the mirror's front (reflecting)
/// side, the geometry whose mirror images lie behind the mirror. Equivalent
/// to [`oblique_near_plane`] with [`mirror_clip_plane`], without touching
/// depth precision.
///
/// ```
/// use speculum::{Plane, clip_distance_plane, glam::{Vec3, Vec4}};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let p = clip_distance_plane(&floor);
/// assert_eq!(p.dot(Vec4::new(0.0, 2.0, 0.0, 1.0)), 2.0); // above the floor: kept
/// ```
#[inline]
pub fn clip_distance_plane(mirror: &Plane) -> Vec4 {
    mirror.to_vec4()
}

/// The plane moved by `offset` along its normal: `d -> d - offset`, so a
/// positive offset moves it towards its front side. A small negative offset
/// (behind the mirror surface, in world units) keeps geometry that touches
/// the mirror from flickering in and out of the reflection.
///
/// ```
/// use speculum::{Plane, offset_plane, glam::Vec3};
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// assert_eq!(offset_plane(&floor, -0.01).signed_distance(Vec3::ZERO), 0.01);
/// ```
#[inline]
pub fn offset_plane(plane: &Plane, offset: f32) -> Plane {
    Plane {
        normal: plane.normal,
        d: plane.d - offset,
    }
}
