//! Spherical mirrors: the reflection point (Alhazen's problem) and the
//! virtual vertex that draws a point's reflection by rasterization.
//!
//! ```text
//! sphere      centre C, radius r > 0
//! eye E, scene point X; P on the sphere, n the unit normal at P
//!
//! P lies in the plane through C, E and X (any plane containing the line
//! when they are collinear). In that plane, in the frame whose x axis
//! bisects the directions from C to E and to X (angle theta between them):
//!
//!   E = e (cos theta/2, -sin theta/2),   X = x (cos theta/2, sin theta/2)
//!   n(t) = ((1 - t^2), 2 t) / (1 + t^2),   P = r n(t),   t = tan(phi / 2)
//!
//! law of reflection (n bisects the lines PE, PX): Im[(E - P)(X - P) conj(n)^2] = 0,
//! times (1 + t^2)^2 a quartic in t:
//!
//!   Q(t) = A (t^4 - 1) + B t^3 + D t
//!   A = r (x - e) sin(theta/2)
//!   B = 4 e x + 2 r (e + x) cos(theta/2)
//!   D = 2 r (e + x) cos(theta/2) - 4 e x
//!
//! the arc between the directions of E and X is t in [-T, T], T = tan(theta/4) <= 1
//!
//! virtual vertex   V = P + |X - P| normalize(P - E)
//!                  (= X mirrored in the tangent plane at P; |V - E| = |E - P| + |P - X|)
//! ```
//!
//! **Convex** ([`SphereSide::Convex`], E and X outside): the reflection
//! point lies on the arc between the directions of E and X, on the part of
//! it that both E and X see (`dot(n, E - P) > 0` and `dot(n, X - P) > 0`).
//! There `Q` has exactly one root, and `Q >= 0` at the end towards E,
//! `Q <= 0` at the end towards X; a safeguarded Newton iteration (a Newton
//! step when it stays inside the bracket, bisection otherwise), started on
//! the bisector `t = 0`, finds it in f64. When no part of the arc is seen
//! from both, X has no reflection: [`SphereError::NotVisible`]. In front
//! of that sits a straight path for the common case: Halley's method from
//! a series estimate of the root (usually one step), whose result is kept
//! only when it converged on the arc to a point seen from both (then, by
//! the uniqueness above, it is the root), and a test that says
//! `NotVisible` at once when the two caps clearly do not meet.
//!
//! **Concave** ([`SphereSide::Concave`], E strictly inside, X inside or on
//! the sphere): every root of `Q` on the circle is a reflection point, and
//! there are two to four (Alhazen's problem). The roots are the critical
//! points of the light path length `L(P) = |E - P| + |P - X|` (Fermat).
//! This module picks the **shortest light path**, the global minimum of
//! `L`: the image whose virtual vertex is nearest the eye (`|V - E| = L`).
//! Mirroring any P outside the short arc in the line C-X (or C-E) shortens
//! one leg and keeps the other, so the minimum lies on the arc `[-T, T]`;
//! the roots there are found exactly by isolating them between the roots of
//! `Q'` (which are isolated between the roots of `Q'' = 6 t (2 A t + B)`),
//! and the one with the least `L` is kept. In front of that sits a
//! straight path for the common case: when `Q'` keeps one sign on the arc
//! (decided from its values at the ends and at the roots of `Q''`), `Q` has
//! a single root there, which is then the shortest path, found by Halley's
//! method. Two images of equal path length
//! (a symmetric configuration) are a tie, resolved towards the eye's side
//! (the smaller `t`); the chosen image jumps there, as it must for any
//! single choice, so tessellated geometry can tear along that curve.
//!
//! The virtual vertex's screen position is what matches ray tracing; its
//! depth is a convention (the length of the light path). The map X -> V is
//! not linear: reflected geometry must be tessellated finely.

mod error;
mod roots;

pub use error::SphereError;

use crate::glam::Vec3;
use roots::{
    Quartic, convex_root, fast_concave_root, fast_convex_root, quick_convex_root, seen_by_both,
    shortest_path_root, unit_at,
};

use crate::math::{D3, sqrt64};

/// Which side of the sphere reflects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SphereSide {
    /// The outside: a silvered ball, seen by an eye outside it.
    Convex,
    /// The inside: a concave mirror, seen by an eye inside the sphere.
    Concave,
}

/// A reflection in a spherical mirror: where it happens and the virtual
/// vertex that places the reflected point on screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereReflection {
    /// The reflection point P, on the sphere.
    pub point: Vec3,
    /// The unit normal at P on the reflecting side: outward for
    /// [`SphereSide::Convex`], inward (towards the centre) for
    /// [`SphereSide::Concave`]. It bisects the directions from P to the eye
    /// and to the scene point.
    pub normal: Vec3,
    /// The virtual vertex `V = P + |X - P| normalize(P - E)`: on the eye's
    /// ray through P, as far beyond P as the scene point is from P.
    pub virtual_vertex: Vec3,
}

/// The reflection of `point` (X) in the sphere mirror (`center`, `radius`)
/// seen from `eye` (E): the reflection point P, its normal and the virtual
/// vertex `V = P + |X - P| normalize(P - E)`. See the module docs for the
/// method and, for [`SphereSide::Concave`], which of the up to four
/// reflections is returned (the shortest light path).
///
/// Solved in f64; P is on the sphere and satisfies the law of reflection
/// to about f32 precision. A scene point on the sphere is its own
/// reflection (`P = V = X`) when the eye sees it.
///
/// This prepares a [`SphereMirrorView`] and reflects one point with it;
/// for many points seen from one eye, prepare the view once.
///
/// # Errors
///
/// [`SphereError`]: invalid sphere or non-finite input, the eye or the
/// point on the wrong side of the sphere, no reflection (convex: the point
/// is behind the sphere), the indeterminate concave case E = X = C, or a
/// result beyond `f32`. Never panics.
///
/// ```
/// use speculum::{SphereSide, sphere_reflection_point, glam::Vec3};
/// // Unit ball at the origin; eye and point symmetric about the y axis:
/// // the reflection point is on the axis, and V = P + |X - P| (P - E)/|P - E|
/// // = (0, 1, 0) + 2 sqrt2 (-1, -1, 0)/sqrt2 = (-2, -1, 0).
/// let r = sphere_reflection_point(Vec3::ZERO, 1.0, Vec3::new(2.0, 3.0, 0.0),
///                                 Vec3::new(-2.0, 3.0, 0.0), SphereSide::Convex).unwrap();
/// assert!(r.point.abs_diff_eq(Vec3::Y, 1e-6));
/// assert!(r.normal.abs_diff_eq(Vec3::Y, 1e-6));
/// assert!(r.virtual_vertex.abs_diff_eq(Vec3::new(-2.0, -1.0, 0.0), 1e-5));
///
/// // A point straight behind the ball has no reflection.
/// let hidden = sphere_reflection_point(Vec3::ZERO, 1.0, Vec3::new(0.0, 3.0, 0.0),
///                                      Vec3::new(0.0, -3.0, 0.0), SphereSide::Convex);
/// assert_eq!(hidden, Err(speculum::SphereError::NotVisible));
/// ```
#[inline]
pub fn sphere_reflection_point(
    center: Vec3,
    radius: f32,
    eye: Vec3,
    point: Vec3,
    side: SphereSide,
) -> Result<SphereReflection, SphereError> {
    if !center.is_finite() || !radius.is_finite() || !(radius > 0.0) {
        return Err(SphereError::InvalidSphere);
    }
    // Non-finite input first, whichever argument it is in.
    if !eye.is_finite() || !point.is_finite() {
        return Err(SphereError::NonFinite);
    }
    SphereMirrorView::new(center, radius, eye, side)?.reflect(point)
}

/// A spherical mirror seen from one eye, prepared for reflecting many
/// points: what [`sphere_reflection_point`] computes from the sphere and
/// the eye alone is done once here, and [`reflect`](Self::reflect) does
/// the per-point solve ([`sphere_reflection_point`] is this view made and
/// used once, so the results are the same).
///
/// A renderer drawing a reflected mesh for one eye makes one view per
/// sphere and calls [`reflect`](Self::reflect) per vertex. The view is
/// small, `Copy`, and allocates nothing.
///
/// ```
/// use speculum::{SphereMirrorView, SphereSide, sphere_reflection_point, glam::Vec3};
/// // Unit ball at the origin, eye at (2, 3, 0).
/// let eye = Vec3::new(2.0, 3.0, 0.0);
/// let view = SphereMirrorView::new(Vec3::ZERO, 1.0, eye, SphereSide::Convex).unwrap();
/// // The point mirror-symmetric to the eye about the y axis reflects at
/// // P = (0, 1, 0), V = (-2, -1, 0) (worked in `sphere_reflection_point`).
/// let r = view.reflect(Vec3::new(-2.0, 3.0, 0.0)).unwrap();
/// assert!(r.point.abs_diff_eq(Vec3::Y, 1e-6));
/// assert!(r.virtual_vertex.abs_diff_eq(Vec3::new(-2.0, -1.0, 0.0), 1e-5));
/// // Any other point: the same answer as the one-off function.
/// let x = Vec3::new(-1.5, 0.5, 2.0);
/// assert_eq!(view.reflect(x),
///            sphere_reflection_point(Vec3::ZERO, 1.0, eye, x, SphereSide::Convex));
/// // The eye must be on the reflecting side.
/// assert_eq!(SphereMirrorView::new(Vec3::ZERO, 1.0, Vec3::ZERO, SphereSide::Convex),
///            Err(speculum::SphereError::EyeNotOutside));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereMirrorView {
    center: D3,
    radius: f64,
    side: SphereSide,
    /// `e = |E - C|`.
    eye_dist: f64,
    /// The unit vector from C towards E (zero when E = C, concave only).
    toward_eye: D3,
    /// `e^2 - r^2` (convex; the squared length of the eye's tangents).
    eye_tangent2: f64,
}

impl SphereMirrorView {
    /// The mirror (`center`, `radius`) on the given `side`, seen from `eye`.
    ///
    /// # Errors
    ///
    /// [`SphereError::InvalidSphere`], [`SphereError::NonFinite`] (the eye),
    /// [`SphereError::EyeNotOutside`] (convex) or
    /// [`SphereError::EyeNotInside`] (concave). Never panics.
    #[inline(always)]
    pub fn new(
        center: Vec3,
        radius: f32,
        eye: Vec3,
        side: SphereSide,
    ) -> Result<SphereMirrorView, SphereError> {
        if !center.is_finite() || !radius.is_finite() || !(radius > 0.0) {
            return Err(SphereError::InvalidSphere);
        }
        if !eye.is_finite() {
            return Err(SphereError::NonFinite);
        }
        let c = D3::from_vec3(center);
        let r = radius as f64;
        let de = D3::from_vec3(eye) - c;
        let e = de.length();
        let inside = match side {
            SphereSide::Convex => !(e > r),
            SphereSide::Concave => !(e < r),
        };
        if inside {
            return Err(match side {
                SphereSide::Convex => SphereError::EyeNotOutside,
                SphereSide::Concave => SphereError::EyeNotInside,
            });
        }
        let toward_eye = if e > 0.0 {
            de * (1.0 / e)
        } else {
            D3::new(0.0, 0.0, 0.0)
        };
        Ok(SphereMirrorView {
            center: c,
            radius: r,
            side,
            eye_dist: e,
            toward_eye,
            eye_tangent2: (e - r) * (e + r),
        })
    }

    /// The reflection of `point` (X): the same as
    /// [`sphere_reflection_point`] with this view's sphere, eye and side.
    ///
    /// # Errors
    ///
    /// [`SphereError::NonFinite`], [`SphereError::PointInside`] (convex),
    /// [`SphereError::PointOutside`] (concave), [`SphereError::NotVisible`]
    /// (convex: the point is behind the sphere),
    /// [`SphereError::Indeterminate`] (concave, E = X = C) or
    /// [`SphereError::OutOfRange`]. Never panics.
    // Always inlined: called once per vertex, the result then stays in
    // registers; returned through memory it can stall the caller's loads of
    // it (store forwarding), which cost more than the solve in the benches.
    #[inline(always)]
    pub fn reflect(&self, point: Vec3) -> Result<SphereReflection, SphereError> {
        if self.side == SphereSide::Convex
            && let Some(done) = self.reflect_convex_fast(point)
        {
            return done;
        }
        // The coordinates apart: a `Vec3` argument goes through memory, and
        // the fast path's loads of it from there can stall.
        self.reflect_general(point.x, point.y, point.z)
    }

    /// Convex, the common case, with nothing but the straight path: the
    /// result, or `None` to leave the point to [`Self::reflect_general`]
    /// (non-finite input, a point inside, collinear input, a point near the
    /// edge of visibility, no convergence in a few steps). What it returns
    /// is what the general path would return, up to rounding: the same
    /// checks, and a root only when it is verified to be the one on the part
    /// of the arc seen from both E and X.
    #[inline(always)]
    fn reflect_convex_fast(&self, point: Vec3) -> Option<Result<SphereReflection, SphereError>> {
        let r = self.radius;
        let e = self.eye_dist;
        let u = self.toward_eye;
        let dx = D3::from_vec3(point) - self.center;
        let x = dx.length();
        let xc = dx.dot(u);
        let w = dx - u * xc;
        let xs = w.length();
        // Non-finite input makes x NaN or infinite and fails one of these;
        // the general path names the error.
        if !(x >= r) || !(xs > 1e-9 * x) {
            return None;
        }
        // Hidden: the caps E and X see (half-angles alpha_E, alpha_X, with
        // cos alpha = r / distance) do not meet on the arc between them,
        // theta > alpha_E + alpha_X, which multiplied out is
        // sqrt((e^2 - r^2)(x^2 - r^2)) < r^2 - e xc. Only clear cases here
        // (the margin is far above rounding); the general path decides the rest.
        let gap = r * r - e * xc - 1e-9 * (e * x);
        if gap > 0.0 && self.eye_tangent2 * ((x - r) * (x + r)) < gap * gap {
            return Some(Err(SphereError::NotVisible));
        }
        let (h1, h2) = if xc >= 0.0 {
            (x + xc, xs)
        } else {
            (xs, x - xc)
        };
        let hl = sqrt64(h1 * h1 + h2 * h2);
        // Q times hl, from the unnormalised (h1, h2): the same roots,
        // without waiting for the division by hl.
        let rc = 2.0 * r * (e + x) * h1;
        let ex4 = 4.0 * e * x * hl;
        let q = Quartic {
            a: r * (x - e) * h2,
            b: ex4 + rc,
            d: rc - ex4,
        };
        // |t| <= half = tan(theta / 4) = h2 / (hl + h1).
        let t = quick_convex_root(&q, h2, hl + h1)?;
        // One division for 1 / hl and 1 / xs.
        let k = 1.0 / (hl * xs);
        let (cs, sn) = (h1 * xs * k, h2 * xs * k);
        let eye2 = (e * cs, -e * sn);
        let point2 = (x * cs, x * sn);
        let (nx, ny) = unit_at(t);
        if !seen_by_both(r, eye2, point2, (nx, ny)) {
            return None;
        }
        let v = w * (hl * k);
        let b1 = u * cs + v * sn;
        let b2 = v * cs - u * sn;
        Some(self.finish(b1, b2, point2, (nx, ny)))
    }

    /// Every case, by the method of the module docs: the setup, then
    /// Halley from the bisector with the bracketed solve behind it (convex)
    /// or the shortest light path (concave).
    #[inline(never)]
    fn reflect_general(&self, x: f32, y: f32, z: f32) -> Result<SphereReflection, SphereError> {
        let point = Vec3::new(x, y, z);
        if !point.is_finite() {
            return Err(SphereError::NonFinite);
        }
        let r = self.radius;
        let e = self.eye_dist;
        let dx = D3::from_vec3(point) - self.center;
        let x = dx.length();
        match self.side {
            SphereSide::Convex => {
                if !(x >= r) {
                    return Err(SphereError::PointInside);
                }
            }
            SphereSide::Concave => {
                if !(x <= r) {
                    return Err(SphereError::PointOutside);
                }
                if e == 0.0 && x == 0.0 {
                    return Err(SphereError::Indeterminate);
                }
            }
        }

        let Frame {
            b1,
            b2,
            eye2,
            point2,
            q,
            half,
            cs,
            sn,
        } = self.frame(dx, x);
        let t = match self.side {
            SphereSide::Convex => match fast_convex_root(&q, half, r, eye2, point2) {
                Some(t) => t,
                None => convex_root(&q, half, r, e, x, cs, sn)?,
            },
            SphereSide::Concave => match fast_concave_root(&q, half) {
                Some(t) => t,
                None => shortest_path_root(&q, half, r, eye2, point2),
            },
        };
        self.finish(b1, b2, point2, unit_at(t))
    }

    /// The plane's frame and the quartic for the point `C + dx`, `x = |dx|`
    /// (see the module docs), once the point passed the side's checks.
    #[inline(always)]
    fn frame(&self, dx: D3, x: f64) -> Frame {
        let r = self.radius;
        let e = self.eye_dist;
        // The plane of C, E, X: u towards E (towards X when E = C), v the
        // in-plane perpendicular on X's side, X = (xc, xs) with xs >= 0.
        let u = if e > 0.0 {
            self.toward_eye
        } else {
            dx * (1.0 / x)
        };
        let xc = dx.dot(u);
        let w = dx - u * xc;
        let wl = w.length();
        let (v, xs) = if wl > 1e-9 * x {
            (w * (1.0 / wl), wl)
        } else {
            // Collinear: any plane containing the line.
            (u.any_orthogonal(), 0.0)
        };
        // (cos, sin) of theta/2 without cancellation: (x + xc, xs) and
        // (xs, x - xc) both point along it; use the longer.
        let (h1, h2) = if xc >= 0.0 {
            (x + xc, xs)
        } else {
            (xs, x - xc)
        };
        let hl = sqrt64(h1 * h1 + h2 * h2);
        let (cs, sn) = if hl > 0.0 {
            (h1 / hl, h2 / hl)
        } else {
            (1.0, 0.0)
        };
        let b1 = u * cs + v * sn;
        let b2 = v * cs - u * sn;
        let eye2 = (e * cs, -e * sn);
        let point2 = (x * cs, x * sn);
        let q = Quartic {
            a: r * (x - e) * sn,
            b: 4.0 * e * x + 2.0 * r * (e + x) * cs,
            d: 2.0 * r * (e + x) * cs - 4.0 * e * x,
        };
        let half = sn / (1.0 + cs);

        Frame {
            b1,
            b2,
            eye2,
            point2,
            q,
            half,
            cs,
            sn,
        }
    }

    /// The reflection from the unit normal `n` at P in the plane's frame
    /// (`b1` along the bisector, `b2` towards X), X there being `point2`.
    #[inline(always)]
    fn finish(
        &self,
        b1: D3,
        b2: D3,
        point2: (f64, f64),
        (nx, ny): (f64, f64),
    ) -> Result<SphereReflection, SphereError> {
        let r = self.radius;
        // V = X mirrored in the tangent plane at P, which at the root is
        // P + |X - P| normalize(P - E) (the law of reflection), without roots.
        let k = 2.0 * ((point2.0 - r * nx) * nx + (point2.1 - r * ny) * ny);
        let v2 = (point2.0 - k * nx, point2.1 - k * ny);
        let n3 = b1 * nx + b2 * ny;
        let p3 = self.center + n3 * r;
        let v3 = self.center + b1 * v2.0 + b2 * v2.1;
        let normal = match self.side {
            SphereSide::Convex => n3,
            SphereSide::Concave => n3 * -1.0,
        };
        let out = SphereReflection {
            point: p3.to_vec3(),
            normal: normal.to_vec3(),
            virtual_vertex: v3.to_vec3(),
        };
        if out.point.is_finite() && out.normal.is_finite() && out.virtual_vertex.is_finite() {
            Ok(out)
        } else {
            Err(SphereError::OutOfRange)
        }
    }
}

/// The plane of C, E and X in the module docs' frame: `b1` along the
/// bisector, `b2` towards X; E and X there; the quartic; `half = T`; and
/// `(cos, sin)` of `theta / 2`.
struct Frame {
    b1: D3,
    b2: D3,
    eye2: (f64, f64),
    point2: (f64, f64),
    q: Quartic,
    half: f64,
    cs: f64,
    sn: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::abs64;

    /// A fixed LCG in [-1, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 40) as f32 / (1u64 << 23) as f32 - 1.0
        }
        fn vec(&mut self, scale: f32) -> Vec3 {
            Vec3::new(self.next(), self.next(), self.next()) * scale
        }
    }

    #[test]
    fn the_convex_fast_path_agrees_with_the_general_path() {
        // `sphere_reflection_point` is the view used once, so comparing the
        // two public entry points proves nothing; the two internal paths
        // are computed differently (series start and one Halley step
        // against the bracketed solve), so compare them: wherever the fast
        // path answers, the general path must give the same kind of answer
        // and the same point and virtual vertex up to f32 rounding.
        let mut rng = Lcg(7);
        let (mut fast, mut hidden) = (0, 0);
        for _ in 0..20000 {
            let center = rng.vec(3.0);
            let radius = 0.2 + 1.5 * (rng.next() + 1.0);
            let eye = center
                + rng.vec(1.0).normalize_or(Vec3::X) * radius * (1.01 + 4.0 * (rng.next() + 1.0));
            let point = center
                + rng.vec(1.0).normalize_or(Vec3::Y) * radius * (1.0 + 3.0 * (rng.next() + 1.0));
            let view = SphereMirrorView::new(center, radius, eye, SphereSide::Convex).unwrap();
            let Some(quick) = view.reflect_convex_fast(point) else {
                continue;
            };
            let general = view.reflect_general(point.x, point.y, point.z);
            match (quick, general) {
                (Ok(q), Ok(g)) => {
                    fast += 1;
                    let scale = 1.0 + center.abs().max_element() + radius + point.distance(eye);
                    assert!(q.point.distance(g.point) <= 2e-6 * scale, "{q:?} {g:?}");
                    assert!(q.normal.distance(g.normal) <= 2e-6, "{q:?} {g:?}");
                    assert!(
                        q.virtual_vertex.distance(g.virtual_vertex) <= 4e-6 * scale,
                        "{q:?} {g:?}"
                    );
                }
                (Err(SphereError::NotVisible), Err(SphereError::NotVisible)) => hidden += 1,
                (q, g) => panic!("fast {q:?}, general {g:?} (eye {eye}, point {point})"),
            }
        }
        // The fast path is the common one, and both of its answers occur.
        assert!(fast > 8000 && hidden > 500, "fast {fast}, hidden {hidden}");
    }

    #[test]
    fn the_concave_fast_path_agrees_with_the_general_path() {
        // Both roots come from the same frame and quartic; the fast one is
        // Halley's method behind a monotonicity test, the general one
        // isolates every root on the arc and compares path lengths. Wherever
        // the fast path answers, the two must be the same root (up to the
        // rounding both carry, far below f32), and the reflections the same
        // up to f32 rounding. The near-mirror half has three roots on the arc
        // in about a third of its cases (counted by sampling Q's sign); a
        // fast path that skipped the test on Q' and took the direction of Q
        // from one end instead of from Q'(0) fails here.
        let mut rng = Lcg(11);
        let (mut tried, mut fast) = (0, 0);
        for i in 0..20000 {
            let center = rng.vec(3.0);
            let radius = 0.2 + 1.5 * (rng.next() + 1.0);
            // Every other case with both near the mirror, where the arc
            // often holds three reflections (two images and a saddle).
            let near = i % 2 == 0;
            let (lo, span) = if near { (0.6, 0.2) } else { (0.0, 0.5) };
            let eye = center
                + rng.vec(1.0).normalize_or(Vec3::X)
                    * radius
                    * (lo + 0.998 * span * (rng.next() + 1.0));
            // One point in ten on the sphere (up to f32 rounding: those
            // that land outside are skipped).
            let reach = if i % 10 == 1 {
                1.0
            } else {
                lo + span * (rng.next() + 1.0)
            };
            let point = center + rng.vec(1.0).normalize_or(Vec3::Y) * radius * reach;
            let view = SphereMirrorView::new(center, radius, eye, SphereSide::Concave).unwrap();
            let dx = D3::from_vec3(point) - view.center;
            let x = dx.length();
            if !(x <= view.radius) {
                continue;
            }
            tried += 1;
            let f = view.frame(dx, x);
            let general = shortest_path_root(&f.q, f.half, view.radius, f.eye2, f.point2);
            let Some(quick) = fast_concave_root(&f.q, f.half) else {
                continue;
            };
            fast += 1;
            assert!(
                abs64(quick - general) <= 1e-9,
                "fast {quick}, general {general} (eye {eye}, point {point})"
            );
            let q = view.finish(f.b1, f.b2, f.point2, unit_at(quick)).unwrap();
            let g = view.finish(f.b1, f.b2, f.point2, unit_at(general)).unwrap();
            let scale = 1.0 + center.abs().max_element() + radius;
            assert!(q.point.distance(g.point) <= 2e-6 * scale, "{q:?} {g:?}");
            assert!(q.normal.distance(g.normal) <= 2e-6, "{q:?} {g:?}");
            assert!(
                q.virtual_vertex.distance(g.virtual_vertex) <= 4e-6 * scale,
                "{q:?} {g:?}"
            );
        }
        // The fast path is the common one (10354 of 18983 when written).
        assert!(tried > 18000 && fast > 8000, "fast {fast} of {tried}");
    }
}
