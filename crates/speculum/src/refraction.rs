//! Refraction at a flat interface (a water surface): the exact virtual
//! vertex under Snell's law, its paraxial approximation as one matrix, and
//! the vector form of Snell's law.
//!
//! ```text
//! interface dot(N, x) + d = 0; index n1 on the eye's side, n2 on the object's
//! eye E at height h above it, object X at depth d below it, horizontal distance x
//! theta1, theta2: angles from the normal on the eye's and the object's side
//!
//!   Snell           n1 sin theta1 = n2 sin theta2
//!   path            h tan theta1 + d tan theta2 = x
//!   with t = tan theta1, n = n2 / n1:
//!                   tan theta2 = t / sqrt(n^2 + (n^2 - 1) t^2)
//!                   h t + d t / sqrt(n^2 + (n^2 - 1) t^2) = x     (increasing in t: one root)
//!
//! refraction point  S = foot(E) + h t u       (u: horizontal unit vector towards X)
//! virtual vertex    V = the point of the eye's ray E -> S on the normal through X:
//!                   depth d_v = d tan theta2 / tan theta1 = d / sqrt(n^2 + (n^2 - 1) t^2)
//!                   (d n1 / n2 at normal incidence)
//!
//! paraxial          x' = x + (n1/n2 - 1) (dot(N, x) + d) N    (depth scaled by n1/n2,
//!                   det n1/n2 > 0: no winding flip)
//! its depth error   (d n1/n2 - d_v) / d_v = cos theta2 / cos theta1 - 1
//! ```
//!
//! The solve uses the tangent of the angle in the *rarer* medium as the
//! unknown (`t` above when the eye is in the rarer medium; the same
//! equation with the roles of eye and object swapped and `n` replaced by
//! `n1 / n2` when it is in the denser one). With `m >= 1` the ratio of the
//! indices, `F(tau) = a tau + b tau / sqrt(m^2 + (m^2 - 1) tau^2) - x` is
//! increasing and concave, and the paraxial guess `tau0 = x / (a + b / m)`
//! has `F(tau0) <= 0`: Newton's method from there climbs monotonically to
//! the root, quadratically at the end, with no safeguard needed.
//!
//! Every point has exactly one refraction point, also with the eye in the
//! denser medium: a point in the rarer medium is seen through Snell's
//! window, at an eye-side angle below the critical angle. Total internal
//! reflection is a property of view rays, not of points: the eye's rays
//! beyond [`critical_angle`] see no refracted scene (there
//! [`refract_direction`] returns `None`), and a renderer masks those pixels.

use core::fmt;

use glam::{Mat4, Vec3, Vec4};

use crate::Plane;
use crate::math::{D3, abs64, asin, cos, sin, sqrt, sqrt64};

/// The refraction of a point seen through a flat interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refraction {
    /// The refraction point S on the interface, where the light from the
    /// point to the eye crosses it.
    pub point: Vec3,
    /// The virtual vertex V: on the eye's ray through S and on the
    /// interface normal through the scene point, at the apparent depth.
    pub virtual_vertex: Vec3,
}

/// Why a refraction could not be computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefractionError {
    /// An index of refraction is not finite and positive.
    InvalidIndex,
    /// The interface plane has a zero or non-finite normal or offset.
    InvalidInterface,
    /// The eye or the scene point has a non-finite coordinate.
    NonFinite,
    /// The eye is on the interface: its rays along the interface have no
    /// refraction point.
    EyeOnInterface,
    /// The eye and the scene point are on the same side of the interface:
    /// the point is seen directly, not through it.
    SameSide,
    /// The result does not fit in `f32` (a point seen at grazing angles
    /// from the denser medium has a virtual vertex far away).
    OutOfRange,
}

impl fmt::Display for RefractionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RefractionError::InvalidIndex => "an index of refraction is not finite and positive",
            RefractionError::InvalidInterface => "the interface plane is degenerate or not finite",
            RefractionError::NonFinite => "the eye or the scene point is not finite",
            RefractionError::EyeOnInterface => "the eye is on the interface",
            RefractionError::SameSide => {
                "the eye and the scene point are on the same side of the interface"
            }
            RefractionError::OutOfRange => "the refraction does not fit in f32",
        })
    }
}

impl core::error::Error for RefractionError {}

fn valid_index(n: f32) -> bool {
    n.is_finite() && n > 0.0
}

/// The exact refraction of `point` (X) seen from `eye` (E) through the flat
/// `interface`, with index `n1` on the eye's side and `n2` on the point's:
/// the refraction point S and the virtual vertex V (see the module docs
/// for the equations and the solver). The interface's orientation does not
/// matter; its normal is taken as unit, as [`Plane`] guarantees.
///
/// What holds (and what the tests check against ray tracing): the ray from
/// E through V meets the interface at S; the refracted ray at S passes
/// through X; `n1 sin theta1 = n2 sin theta2` at S; `V - X` is along the
/// normal, with the depth ratio `tan theta2 / tan theta1`. Unlike a mirror,
/// `|V - S| != |X - S|` in general: a refracted point has no exact image.
/// A point on the interface is its own refraction (`S = V = X`).
///
/// # Errors
///
/// [`RefractionError`]: invalid indices or interface, non-finite input,
/// the eye on the interface, both on the same side, or a result beyond
/// `f32`. Never panics.
///
/// ```
/// use speculum::{Plane, refraction_virtual_vertex, glam::Vec3};
/// // Water y = 0 with relative index 4/3 (n1 = 3, n2 = 4). Eye 3 above,
/// // fish 4 below and 7 across: sin theta1 = 0.8 (tan 4/3) refracts to
/// // sin theta2 = 0.6 (tan 3/4), so S is 3 * 4/3 = 4 across, and the fish
/// // appears at depth 4 * (3/4) / (4/3) = 2.25.
/// let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let r = refraction_virtual_vertex(&water, 3.0, 4.0, Vec3::new(0.0, 3.0, 0.0),
///                                   Vec3::new(7.0, -4.0, 0.0)).unwrap();
/// assert!(r.point.abs_diff_eq(Vec3::new(4.0, 0.0, 0.0), 1e-5));
/// assert!(r.virtual_vertex.abs_diff_eq(Vec3::new(7.0, -2.25, 0.0), 1e-5));
/// ```
pub fn refraction_virtual_vertex(
    interface: &Plane,
    n1: f32,
    n2: f32,
    eye: Vec3,
    point: Vec3,
) -> Result<Refraction, RefractionError> {
    if !valid_index(n1) || !valid_index(n2) {
        return Err(RefractionError::InvalidIndex);
    }
    if !interface.normal.is_finite() || !interface.d.is_finite() {
        return Err(RefractionError::InvalidInterface);
    }
    if !eye.is_finite() || !point.is_finite() {
        return Err(RefractionError::NonFinite);
    }
    // Unit by `Plane`'s guarantee (to f32 rounding, which is the precision
    // of the input anyway).
    if interface.normal == Vec3::ZERO {
        return Err(RefractionError::InvalidInterface);
    }
    let normal = D3::from_vec3(interface.normal);
    let offset = interface.d as f64;
    let (e, x) = (D3::from_vec3(eye), D3::from_vec3(point));
    let se = normal.dot(e) + offset;
    let sx = normal.dot(x) + offset;
    if se == 0.0 {
        return Err(RefractionError::EyeOnInterface);
    }
    if sx == 0.0 {
        return Ok(Refraction {
            point,
            virtual_vertex: point,
        });
    }
    if (se > 0.0) == (sx > 0.0) {
        return Err(RefractionError::SameSide);
    }
    // Towards the eye; heights measured along it.
    let up = if se > 0.0 { normal } else { normal * -1.0 };
    let (h, depth) = (abs64(se), abs64(sx));
    let eye_foot = e - up * h;
    let point_foot = x + up * depth;
    let across = point_foot - eye_foot;
    let dist = across.length();
    let n = n2 as f64 / n1 as f64;

    let (s, apparent) = if dist == 0.0 {
        (eye_foot, depth / n)
    } else {
        let toward = across * (1.0 / dist);
        if n >= 1.0 {
            // Eye in the rarer medium: tau = tan theta1.
            let tau = solve_rarer_tangent(h, depth, n, dist);
            let s = eye_foot + toward * (h * tau);
            (s, depth / sqrt64(n * n + (n * n - 1.0) * tau * tau))
        } else {
            // Eye in the denser medium: tau = tan theta2, m = n1 / n2.
            let m = 1.0 / n;
            let tau = solve_rarer_tangent(depth, h, m, dist);
            let s = point_foot - toward * (depth * tau);
            (s, depth * sqrt64(m * m + (m * m - 1.0) * tau * tau))
        }
    };
    let v = point_foot - up * apparent;
    let out = Refraction {
        point: s.to_vec3(),
        virtual_vertex: v.to_vec3(),
    };
    if out.point.is_finite() && out.virtual_vertex.is_finite() {
        Ok(out)
    } else {
        Err(RefractionError::OutOfRange)
    }
}

/// The root of `F(tau) = a tau + b tau / sqrt(m^2 + (m^2 - 1) tau^2) - x`
/// for `a, b, x > 0`, `m >= 1`: Newton from the paraxial guess, which is
/// below the root; `F` is concave, so the iterates rise monotonically. It
/// stops after a step below 1e-7 of `tau`: convergence is quadratic, so the
/// error left is of the order of the square of that step.
fn solve_rarer_tangent(a: f64, b: f64, m: f64, x: f64) -> f64 {
    let m2 = m * m;
    let mut tau = x * m / (a * m + b);
    for _ in 0..64 {
        let inv = 1.0 / sqrt64(m2 + (m2 - 1.0) * tau * tau);
        let f = a * tau + b * tau * inv - x;
        if !(f < 0.0) {
            break;
        }
        let df = a + b * m2 * inv * inv * inv;
        let step = -f / df;
        tau += step;
        if !(step > 1e-7 * tau) {
            break;
        }
    }
    tau
}

/// The paraxial refraction map as one 4x4 matrix (column vectors): depth
/// along the interface normal scaled by `n1 / n2`, the apparent depth at
/// normal incidence, exact there and increasingly wrong at oblique angles
/// (see [`paraxial_depth_error`]).
///
/// ```text
/// M = I + k N N^T, translation k d N,   k = n1/n2 - 1
/// x' = x + k (dot(N, x) + d) N,   det M = n1/n2 > 0 (no winding flip)
/// ```
///
/// `None` when an index is not finite and positive or the plane is not
/// finite.
///
/// ```
/// use speculum::{Plane, paraxial_refraction_matrix, glam::Vec3};
/// let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// // n1 = 3, n2 = 4: depth times 3/4.
/// let m = paraxial_refraction_matrix(&water, 3.0, 4.0).unwrap();
/// assert_eq!(m.transform_point3(Vec3::new(1.0, -4.0, 2.0)), Vec3::new(1.0, -3.0, 2.0));
/// assert!((m.determinant() - 0.75).abs() < 1e-6);
/// ```
pub fn paraxial_refraction_matrix(interface: &Plane, n1: f32, n2: f32) -> Option<Mat4> {
    if !valid_index(n1) || !valid_index(n2) {
        return None;
    }
    let (nv, d) = (interface.normal, interface.d);
    if !nv.is_finite() || !d.is_finite() {
        return None;
    }
    let k = n1 / n2 - 1.0;
    let m = Mat4::from_cols(
        Vec4::new(1.0 + k * nv.x * nv.x, k * nv.x * nv.y, k * nv.x * nv.z, 0.0),
        Vec4::new(k * nv.x * nv.y, 1.0 + k * nv.y * nv.y, k * nv.y * nv.z, 0.0),
        Vec4::new(k * nv.x * nv.z, k * nv.y * nv.z, 1.0 + k * nv.z * nv.z, 0.0),
        (k * d * nv).extend(1.0),
    );
    m.is_finite().then_some(m)
}

/// The relative depth error of [`paraxial_refraction_matrix`] against the
/// exact virtual vertex, for a point seen at the eye-side angle of
/// incidence `incidence` (radians, from the normal):
///
/// ```text
/// (d n1/n2 - d_v) / d_v = cos theta2 / cos theta1 - 1,   n1 sin theta1 = n2 sin theta2
/// ```
///
/// Positive when the paraxial image is too deep (eye in the rarer medium).
/// `None` for invalid indices, a non-finite angle, `|incidence| >= pi/2`, or
/// an angle beyond the critical angle (no refracted ray).
///
/// ```
/// use speculum::paraxial_depth_error;
/// // sin theta1 = 0.8 into relative index 4/3: sin theta2 = 0.6, so the
/// // error is 0.8 / 0.6 - 1 = 1/3.
/// let e = paraxial_depth_error(3.0, 4.0, 0.8f32.asin()).unwrap();
/// assert!((e - 1.0 / 3.0).abs() < 1e-5);
/// assert_eq!(paraxial_depth_error(1.0, 1.333, 0.0), Some(0.0));
/// ```
pub fn paraxial_depth_error(n1: f32, n2: f32, incidence: f32) -> Option<f32> {
    if !valid_index(n1) || !valid_index(n2) || !incidence.is_finite() {
        return None;
    }
    let cos1 = cos(incidence);
    if !(cos1 > 0.0) || !(incidence.abs() < core::f32::consts::FRAC_PI_2) {
        return None;
    }
    let sin2 = sin(incidence) * (n1 / n2);
    if !(sin2.abs() <= 1.0) {
        return None;
    }
    let cos2 = sqrt((1.0 - sin2) * (1.0 + sin2));
    let e = cos2 / cos1 - 1.0;
    e.is_finite().then_some(e)
}

/// The critical angle (radians, from the normal) for light going from
/// index `n1` into `n2`: `asin(n2 / n1)`, beyond which it is totally
/// reflected. `None` when `n1 <= n2` (no total internal reflection) or an
/// index is not finite and positive.
///
/// ```
/// use speculum::critical_angle;
/// // Water to air: asin(1 / 1.333) = 48.6 degrees.
/// let a = critical_angle(1.333, 1.0).unwrap();
/// assert!((a.to_degrees() - 48.6).abs() < 0.05);
/// assert_eq!(critical_angle(1.0, 1.333), None);
/// ```
pub fn critical_angle(n1: f32, n2: f32) -> Option<f32> {
    if !valid_index(n1) || !valid_index(n2) || !(n1 > n2) {
        return None;
    }
    Some(asin(n2 / n1))
}

/// Snell's law in vector form: the unit direction of the ray `incident`
/// (any length) refracted at a surface with normal `normal` (any length,
/// either orientation), going from index `n1` into `n2`.
///
/// ```text
/// i, N unit with dot(i, N) < 0 (N flipped if needed), eta = n1 / n2, c = -dot(i, N)
/// k = 1 - eta^2 (1 - c^2)          (k < 0: total internal reflection)
/// t = eta i + (eta c - sqrt(k)) N
/// ```
///
/// `None` on total internal reflection, a zero or non-finite vector, a ray
/// along the surface, or an index that is not finite and positive.
///
/// ```
/// use speculum::{refract_direction, glam::Vec3};
/// // sin theta1 = 0.8 into relative index 4/3 leaves at sin theta2 = 0.6.
/// let t = refract_direction(Vec3::new(0.8, -0.6, 0.0), Vec3::Y, 3.0, 4.0).unwrap();
/// assert!(t.abs_diff_eq(Vec3::new(0.6, -0.8, 0.0), 1e-6));
/// // From water into air beyond 48.6 degrees: totally reflected.
/// assert_eq!(refract_direction(Vec3::new(0.8, 0.6, 0.0), Vec3::Y, 1.333, 1.0), None);
/// ```
pub fn refract_direction(incident: Vec3, normal: Vec3, n1: f32, n2: f32) -> Option<Vec3> {
    if !valid_index(n1) || !valid_index(n2) {
        return None;
    }
    let i = incident.try_normalize()?;
    let mut nv = normal.try_normalize()?;
    let mut c = -i.dot(nv);
    if c < 0.0 {
        nv = -nv;
        c = -c;
    }
    if !(c > 0.0) {
        return None;
    }
    let eta = n1 / n2;
    let k = 1.0 - eta * eta * (1.0 - c * c);
    if !(k >= 0.0) {
        return None;
    }
    let t = eta * i + (eta * c - sqrt(k)) * nv;
    t.try_normalize()
}
