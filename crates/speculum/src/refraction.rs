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
//! increasing and concave, and both the paraxial guess `x / (a + b / m)`
//! and the asymptotic one `(x - b / sqrt(m^2 - 1)) / a` are below the root;
//! from the larger, three Halley steps (cubic convergence) reach it to
//! rounding, which a Newton step checks, with a safeguarded iteration
//! behind them for the rare point where they do not.
//!
//! [`RefractionView`] does the per-eye part once, for the many points a
//! renderer refracts per frame.
//!
//! Every point has exactly one refraction point, also with the eye in the
//! denser medium: a point in the rarer medium is seen through Snell's
//! window, at an eye-side angle below the critical angle. Total internal
//! reflection is a property of view rays, not of points: the eye's rays
//! beyond [`critical_angle`] see no refracted scene (there
//! [`refract_direction`] returns `None`), and a renderer masks those pixels.

use core::fmt;

use crate::glam::{Mat4, Vec3, Vec4};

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
/// This prepares a [`RefractionView`] and refracts one point with it; for
/// many points seen from one eye, prepare the view once.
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
#[inline]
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
    // Non-finite input first, whichever argument it is in.
    if !eye.is_finite() || !point.is_finite() {
        return Err(RefractionError::NonFinite);
    }
    RefractionView::new(interface, n1, n2, eye)?.refract(point)
}

/// A flat refracting interface seen from one eye, prepared for refracting
/// many points: what [`refraction_virtual_vertex`] computes from the
/// interface, the indices and the eye alone is done once here, and
/// [`refract`](Self::refract) does the per-point solve
/// ([`refraction_virtual_vertex`] is this view made and used once, so the
/// results are the same).
///
/// A renderer drawing an object under water for one eye makes one view per
/// interface and calls [`refract`](Self::refract) per vertex. The view is
/// small, `Copy`, and allocates nothing.
///
/// ```
/// use speculum::{Plane, RefractionView, refraction_virtual_vertex, glam::Vec3};
/// // Water y = 0 with relative index 4/3 (n1 = 3, n2 = 4), eye 3 above.
/// let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let eye = Vec3::new(0.0, 3.0, 0.0);
/// let view = RefractionView::new(&water, 3.0, 4.0, eye).unwrap();
/// // The fish 4 below and 7 across appears at depth 2.25 (worked in
/// // `refraction_virtual_vertex`), seen through S = (4, 0, 0).
/// let r = view.refract(Vec3::new(7.0, -4.0, 0.0)).unwrap();
/// assert!(r.point.abs_diff_eq(Vec3::new(4.0, 0.0, 0.0), 1e-5));
/// assert!(r.virtual_vertex.abs_diff_eq(Vec3::new(7.0, -2.25, 0.0), 1e-5));
/// // Straight below the eye: depth times n1 / n2 = 3/4.
/// let r = view.refract(Vec3::new(0.0, -2.0, 0.0)).unwrap();
/// assert!(r.virtual_vertex.abs_diff_eq(Vec3::new(0.0, -1.5, 0.0), 1e-6));
/// // Any point: the same answer as the one-off function.
/// let x = Vec3::new(-2.5, -1.0, 6.0);
/// let once = refraction_virtual_vertex(&water, 3.0, 4.0, eye, x).unwrap();
/// assert!(view.refract(x).unwrap().virtual_vertex.abs_diff_eq(once.virtual_vertex, 1e-6));
/// // The eye may not be on the interface.
/// assert_eq!(RefractionView::new(&water, 3.0, 4.0, Vec3::new(1.0, 0.0, 2.0)),
///            Err(speculum::RefractionError::EyeOnInterface));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefractionView {
    normal: D3,
    offset: f64,
    /// `dot(N, E) + d`, not zero.
    eye_side: f64,
    /// The unit normal towards the eye; heights are measured along it.
    up: D3,
    /// The eye's height above the interface, `|dot(N, E) + d| > 0`.
    height: f64,
    /// The eye's foot on the interface.
    eye_foot: D3,
    /// `n = n2 / n1`.
    ratio: f64,
    /// `m = max(n, 1 / n) >= 1`, the ratio of the denser index to the rarer.
    m: f64,
    /// `1 / sqrt(m^2 - 1)` (infinite for `m = 1`), for the solver's start.
    inv_sqrt_k: f64,
}

impl RefractionView {
    /// The interface with index `n1` on the eye's side and `n2` on the
    /// other, seen from `eye`. The interface's orientation does not matter;
    /// its normal is taken as unit, as [`Plane`] guarantees.
    ///
    /// # Errors
    ///
    /// [`RefractionError::InvalidIndex`],
    /// [`RefractionError::InvalidInterface`], [`RefractionError::NonFinite`]
    /// (the eye) or [`RefractionError::EyeOnInterface`]. Never panics.
    #[inline(always)]
    pub fn new(
        interface: &Plane,
        n1: f32,
        n2: f32,
        eye: Vec3,
    ) -> Result<RefractionView, RefractionError> {
        if !valid_index(n1) || !valid_index(n2) {
            return Err(RefractionError::InvalidIndex);
        }
        if !interface.normal.is_finite() || !interface.d.is_finite() {
            return Err(RefractionError::InvalidInterface);
        }
        if !eye.is_finite() {
            return Err(RefractionError::NonFinite);
        }
        // Unit by `Plane`'s guarantee (to f32 rounding, which is the precision
        // of the input anyway).
        if interface.normal == Vec3::ZERO {
            return Err(RefractionError::InvalidInterface);
        }
        let normal = D3::from_vec3(interface.normal);
        let offset = interface.d as f64;
        let e = D3::from_vec3(eye);
        let se = normal.dot(e) + offset;
        if se == 0.0 {
            return Err(RefractionError::EyeOnInterface);
        }
        // Towards the eye; heights measured along it.
        let up = if se > 0.0 { normal } else { normal * -1.0 };
        let h = abs64(se);
        let (n1, n2) = (n1 as f64, n2 as f64);
        let n = n2 / n1;
        // m and 1 / sqrt(m^2 - 1) from the indices, side by side (no division
        // waits for another): with lo <= hi the indices, m = hi / lo and
        // m^2 - 1 = (hi - lo)(hi + lo) / lo^2.
        let (lo, hi) = if n2 >= n1 { (n1, n2) } else { (n2, n1) };
        let m = hi / lo;
        let inv_sqrt_k = lo / sqrt64((hi - lo) * (hi + lo));
        Ok(RefractionView {
            normal,
            offset,
            eye_side: se,
            up,
            height: h,
            eye_foot: e - up * h,
            ratio: n,
            m,
            inv_sqrt_k,
        })
    }

    /// The refraction of `point` (X): the same as
    /// [`refraction_virtual_vertex`] with this view's interface, indices and
    /// eye.
    ///
    /// # Errors
    ///
    /// [`RefractionError::NonFinite`], [`RefractionError::SameSide`] or
    /// [`RefractionError::OutOfRange`]. Never panics.
    // Always inlined: called once per vertex, the result then stays in
    // registers; returned through memory it can stall the caller's loads of
    // it (store forwarding), which cost more than the solve in the benches.
    #[inline(always)]
    pub fn refract(&self, point: Vec3) -> Result<Refraction, RefractionError> {
        match self.refract_fast(point) {
            Some(done) => done,
            // The coordinates apart: a `Vec3` argument goes through memory,
            // and the fast path's loads of it from there can stall.
            None => self.refract_general(point.x, point.y, point.z),
        }
    }

    /// The common case with nothing but the straight path: the result, or
    /// `None` to leave the point to [`Self::refract_general`] (non-finite
    /// input, a point straight below or above the eye, no convergence in
    /// the fixed steps, a result near the limits of `f32`). What it returns
    /// is what the general path would return.
    #[inline(always)]
    fn refract_fast(&self, point: Vec3) -> Option<Result<Refraction, RefractionError>> {
        let x = D3::from_vec3(point);
        // Non-finite only if the point is (0 * inf is NaN).
        let sx = self.normal.dot(x) + self.offset;
        if !sx.is_finite() {
            return None;
        }
        if sx == 0.0 {
            return Some(Ok(Refraction {
                point,
                virtual_vertex: point,
            }));
        }
        if (self.eye_side > 0.0) == (sx > 0.0) {
            return Some(Err(RefractionError::SameSide));
        }
        let (up, h, m) = (self.up, self.height, self.m);
        let depth = abs64(sx);
        let point_foot = x + up * depth;
        let across = point_foot - self.eye_foot;
        let dist = across.length();
        if !(dist > 0.0) {
            return None;
        }
        let (s, apparent) = if self.ratio >= 1.0 {
            // Eye in the rarer medium: tau = tan theta1.
            let (tau, r) = fast_rarer_tangent(h, depth, m, dist, self.inv_sqrt_k)?;
            (self.eye_foot + across * (h * tau / dist), depth / r)
        } else {
            // Eye in the denser medium: tau = tan theta2, m = n1 / n2.
            let (tau, r) = fast_rarer_tangent(depth, h, m, dist, self.inv_sqrt_k)?;
            (point_foot - across * (depth * tau / dist), depth * r)
        };
        let v = point_foot - up * apparent;
        // Within f32 for sure (NaN fails too; rounding near the limit is the
        // general path's).
        let big = abs64(s.x) + abs64(s.y) + abs64(s.z) + abs64(v.x) + abs64(v.y) + abs64(v.z);
        if !(big < F32_SAFE) {
            return None;
        }
        Some(Ok(Refraction {
            point: s.to_vec3(),
            virtual_vertex: v.to_vec3(),
        }))
    }

    /// Every case, by the method of the module docs.
    #[inline(never)]
    fn refract_general(&self, x: f32, y: f32, z: f32) -> Result<Refraction, RefractionError> {
        let point = Vec3::new(x, y, z);
        if !point.is_finite() {
            return Err(RefractionError::NonFinite);
        }
        let x = D3::from_vec3(point);
        let sx = self.normal.dot(x) + self.offset;
        if sx == 0.0 {
            return Ok(Refraction {
                point,
                virtual_vertex: point,
            });
        }
        if (self.eye_side > 0.0) == (sx > 0.0) {
            return Err(RefractionError::SameSide);
        }
        let (up, h, n, m) = (self.up, self.height, self.ratio, self.m);
        let depth = abs64(sx);
        let point_foot = x + up * depth;
        let across = point_foot - self.eye_foot;
        let dist = across.length();

        let (s, apparent) = if dist == 0.0 {
            (self.eye_foot, depth / n)
        } else {
            let toward = across * (1.0 / dist);
            if n >= 1.0 {
                // Eye in the rarer medium: tau = tan theta1.
                let (tau, r) = solve_rarer_tangent(h, depth, m, dist, self.inv_sqrt_k);
                let s = self.eye_foot + toward * (h * tau);
                (s, depth / r)
            } else {
                // Eye in the denser medium: tau = tan theta2, m = n1 / n2.
                let (tau, r) = solve_rarer_tangent(depth, h, m, dist, self.inv_sqrt_k);
                let s = point_foot - toward * (depth * tau);
                (s, depth * r)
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
}

/// Below this an `f64` certainly rounds to a finite `f32`.
const F32_SAFE: f64 = f32::MAX as f64;

/// The root of `F(tau) = a tau + b tau / sqrt(m^2 + (m^2 - 1) tau^2) - x`
/// for `a, b, x > 0`, `m >= 1` (`inv_sqrt_k = 1 / sqrt(m^2 - 1)`), and
/// `R = sqrt(m^2 + (m^2 - 1) tau^2)` there.
///
/// `F` is increasing (`F' >= a`) and concave, and `G(tau) = F(tau) + x -
/// a tau` lies below both its tangent at 0, `b tau / m`, and its asymptote,
/// `b / sqrt(m^2 - 1)`: so the roots of `a tau + b tau / m = x` (the
/// paraxial guess) and of `a tau + b / sqrt(m^2 - 1) = x` are both below
/// the root, and the larger is the start. The root is below `x / a`, where
/// `F > 0`.
///
/// [`fast_rarer_tangent`] first: three Halley steps from the start,
/// verified. Otherwise (rarely) Halley's
/// method again from the start, kept inside the bracket of the signs of `F`
/// seen so far by a bisection when a step would leave it, stopping after a
/// step below 1e-6 of `tau` (the error left is of the order of its cube).
fn solve_rarer_tangent(a: f64, b: f64, m: f64, x: f64, inv_sqrt_k: f64) -> (f64, f64) {
    if let Some(done) = fast_rarer_tangent(a, b, m, x, inv_sqrt_k) {
        return done;
    }
    let m2 = m * m;
    let k = m2 - 1.0;
    let (mut lo, mut hi) = (rarer_tangent_start(a, b, m, x, inv_sqrt_k), x / a);
    let mut tau = lo;
    for _ in 0..64 {
        let (f, df, ddf, r2) = rarer_tangent_eval(a, b, m, x, tau);
        if f < 0.0 {
            lo = tau;
        } else if f > 0.0 {
            hi = tau;
        } else {
            break;
        }
        let next = tau - halley(f, df, ddf, r2);
        let next = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        let moved = abs64(next - tau);
        tau = next;
        if !(moved > 1e-6 * tau) {
            break;
        }
    }
    (tau, sqrt64(m2 + k * tau * tau))
}

/// [`solve_rarer_tangent`]'s straight path, or `None`: three Halley steps
/// from the start (whose error is at most about half of `tau`; the
/// convergence is cubic), accepted when Newton's step before the last,
/// `|F / F'|`, was below 1e-6 of `tau`: since `F' >= a > 0` and `F` is
/// concave, only a point that close to the one root passes (a small Halley
/// step alone does not suffice: it also vanishes where `F F''` is huge),
/// and the last step then leaves an error of the order of 1e-18 `tau`.
#[inline(always)]
fn fast_rarer_tangent(a: f64, b: f64, m: f64, x: f64, inv_sqrt_k: f64) -> Option<(f64, f64)> {
    let mut tau = rarer_tangent_start(a, b, m, x, inv_sqrt_k);
    let mut near = false;
    for i in 0..3 {
        let (f, df, ddf, r2) = rarer_tangent_eval(a, b, m, x, tau);
        if i == 2 {
            // |F / F'| = |F R| R^2 / (F' R^3).
            near = abs64(f) * r2 <= 1e-6 * tau * df;
        }
        tau -= halley(f, df, ddf, r2);
    }
    near.then(|| (tau, sqrt64(m * m + (m * m - 1.0) * tau * tau)))
}

/// The larger of the two lower bounds of [`solve_rarer_tangent`]: compared
/// multiplied out, so that only one is divided.
#[inline(always)]
fn rarer_tangent_start(a: f64, b: f64, m: f64, x: f64, inv_sqrt_k: f64) -> f64 {
    // paraxial x m / (a m + b), asymptote (x - b / sqrt(m^2 - 1)) / a.
    let (pn, pd) = (x * m, a * m + b);
    let an = x - b * inv_sqrt_k;
    if an * pd > pn * a { an / a } else { pn / pd }
}

/// `F R`, `F' R^3` (> 0), `F'' R^5` and `R^2` at `tau`
/// (`R = sqrt(m^2 + (m^2 - 1) tau^2)`): polynomials in `tau` and `R`.
#[inline(always)]
fn rarer_tangent_eval(a: f64, b: f64, m: f64, x: f64, tau: f64) -> (f64, f64, f64, f64) {
    let m2 = m * m;
    let k = m2 - 1.0;
    let r2 = m2 + k * tau * tau;
    let r = sqrt64(r2);
    let f = (a * tau - x) * r + b * tau;
    let df = a * r2 * r + b * m2;
    let ddf = -3.0 * b * m2 * k * tau;
    (f, df, ddf, r2)
}

/// Halley's step, `2 F F' / (2 F'^2 - F F'')`, from [`rarer_tangent_eval`]'s
/// terms (the powers of `R` cancel but for `R^2`).
#[inline(always)]
fn halley(f: f64, df: f64, ddf: f64, r2: f64) -> f64 {
    2.0 * f * df * r2 / (2.0 * df * df - f * ddf)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_rarer_tangent_is_a_root_where_it_answers() {
        // The safeguarded iteration runs only when the fast path declines,
        // so check the fast path's answers against the equation itself:
        // F(tau) = a tau + b tau / sqrt(m^2 + (m^2 - 1) tau^2) - x = 0, and
        // R = sqrt(m^2 + (m^2 - 1) tau^2), over a grid of heights, depths,
        // index ratios and offsets (x from grazing-close to far).
        let mut answered = 0;
        for &a in &[0.01, 0.3, 1.0, 4.0] {
            for &b in &[0.05, 0.5, 2.0, 10.0] {
                for &m in &[1.0001, 1.05, 1.333, 1.5, 2.4] {
                    for &x in &[1e-4, 0.01, 0.3, 1.0, 5.0, 40.0, 1e3] {
                        let inv_sqrt_k = 1.0 / sqrt64(m * m - 1.0);
                        let Some((tau, r)) = fast_rarer_tangent(a, b, m, x, inv_sqrt_k) else {
                            continue;
                        };
                        answered += 1;
                        let want_r = sqrt64(m * m + (m * m - 1.0) * tau * tau);
                        let f = a * tau + b * tau / want_r - x;
                        assert!(abs64(f) <= 1e-12 * x, "a {a} b {b} m {m} x {x}: F = {f}");
                        assert!(abs64(r - want_r) <= 1e-12 * want_r);
                    }
                }
            }
        }
        assert!(answered > 400, "the fast path answered {answered} of 560");
    }
}
