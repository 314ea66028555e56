//! The roots of the reflection problem in the plane of incidence (the
//! module docs of `sphere_mirror` derive them): the quartic `Q(t)` in the
//! half-angle tangent, its convex and concave fast paths, the bracketed
//! Newton-bisection and the shortest-path choice among up to four roots.

use crate::math::{abs64, sqrt64};

use super::error::SphereError;

/// Both E (`eye`) and X (`point`) see the point `r n` of the circle:
/// `dot(n, E - P) > 0` and `dot(n, X - P) > 0`.
#[inline(always)]
pub(super) fn seen_by_both(
    r: f64,
    eye: (f64, f64),
    point: (f64, f64),
    (nx, ny): (f64, f64),
) -> bool {
    let (px, py) = (r * nx, r * ny);
    let seen_by_eye = (eye.0 - px) * nx + (eye.1 - py) * ny > 0.0;
    let seen_by_point = (point.0 - px) * nx + (point.1 - py) * ny > 0.0;
    seen_by_eye && seen_by_point
}

/// The convex fast path's root of `q` (scaled by any positive factor),
/// `|t| <= half_num / half_den` at every step, or `None`.
///
/// The start is the reflection point to fifth order in `t1 = A / D`
/// (Newton's step from the bisector, where `Q'' = 0`; `A` is small: it
/// vanishes for `e = x` and as `r / e`, `r / x` go to zero). With
/// `beta = B / D`, reverting the series of `D t + B t^3 + A t^4 = A`:
///
/// ```text
/// t = t1 - beta t1^3 + (3 beta^2 - 1) t1^5 + O(t1^7)
/// ```
///
/// From there one Halley step usually suffices: it is accepted at once
/// when the error it leaves, about `C step^3` with
/// `C = (Q''/2Q')^2 - Q'''/(6 Q')` (bounded here by the sum of the
/// magnitudes), is below 1e-15 (an error in `t` of 1e-15 moves P by about
/// 2e-15 r); otherwise the iteration goes on, as in [`fast_convex_root`],
/// until a step is below 1e-6, which leaves about `C 1e-18`.
#[inline(always)]
pub(super) fn quick_convex_root(q: &Quartic, half_num: f64, half_den: f64) -> Option<f64> {
    let inv_d = 1.0 / q.d;
    let t1 = q.a * inv_d;
    let beta = q.b * inv_d;
    let t12 = t1 * t1;
    let mut t = t1 * (1.0 + t12 * ((3.0 * beta * beta - 1.0) * t12 - beta));
    for i in 0..8 {
        // Halley's step (cubic convergence; Q'' is cheap for a quartic).
        let (f, df) = q.eval(t);
        let (_, ddf) = q.eval_derivative(t);
        let inv = 1.0 / (2.0 * df * df - f * ddf);
        let step = 2.0 * f * df * inv;
        let converged = if i == 0 {
            // C |step|^3 from Q', Q'', Q''' at the start: 1 / (4 Q'^2) is
            // inv / 2 up to the f Q'' term, which |step| <= 1e-3 keeps small.
            let d3 = 24.0 * q.a * t + 6.0 * q.b;
            let c = (0.5 * ddf * ddf + abs64(d3 * df) * (1.0 / 3.0)) * abs64(inv);
            let s = abs64(step);
            s <= 1e-3 && c * s * s * s <= 1e-15
        } else {
            abs64(step) <= 1e-6
        };
        t -= step;
        if !(abs64(t) * half_den <= half_num) {
            return None;
        }
        if converged {
            return Some(t);
        }
    }
    None
}

/// Convex, the common case: Halley's method on `Q` from the bisector `t = 0`,
/// unguarded, accepted only if it converges on the arc `[-half, half]` to a
/// point seen from both E and X. On that part of the arc the reflection
/// point is unique, so this is the root the bracketed solve would find;
/// anything else (no convergence in a few steps, off the arc, not seen)
/// goes to [`convex_root`].
pub(super) fn fast_convex_root(
    q: &Quartic,
    half: f64,
    r: f64,
    eye: (f64, f64),
    point: (f64, f64),
) -> Option<f64> {
    let mut t = 0.0f64;
    for _ in 0..8 {
        // Halley's step (cubic convergence; Q'' is cheap for a quartic).
        let (f, df) = q.eval(t);
        let (_, ddf) = q.eval_derivative(t);
        let step = 2.0 * f * df / (2.0 * df * df - f * ddf);
        t -= step;
        if !(abs64(t) <= half) {
            return None;
        }
        if abs64(step) <= 1e-6 {
            // Cubic convergence: the error left is about step^3.
            let (nx, ny) = unit_at(t);
            let (px, py) = (r * nx, r * ny);
            let seen_by_eye = (eye.0 - px) * nx + (eye.1 - py) * ny > 0.0;
            let seen_by_point = (point.0 - px) * nx + (point.1 - py) * ny > 0.0;
            return (seen_by_eye && seen_by_point).then_some(t);
        }
    }
    None
}

/// Convex: the root of `q` on the part of the arc seen from both E and X,
/// bracketed exactly (see the module docs), or [`SphereError::NotVisible`].
pub(super) fn convex_root(
    q: &Quartic,
    half: f64,
    r: f64,
    e: f64,
    x: f64,
    cs: f64,
    sn: f64,
) -> Result<f64, SphereError> {
    // The arc seen from both: E sees |phi + theta/2| < alpha_E,
    // X sees |phi - theta/2| < alpha_X, cos alpha = r / distance.
    let (ca_e, sa_e) = (r / e, sqrt64((e - r) * (e + r)) / e);
    let (ca_x, sa_x) = (r / x, sqrt64((x - r) * (x + r)) / x);
    // tan of half of theta/2 - alpha_X and of -theta/2 + alpha_E.
    let t_x = half_tan(cs * ca_x + sn * sa_x, sn * ca_x - cs * sa_x);
    let t_e = half_tan(cs * ca_e + sn * sa_e, cs * sa_e - sn * ca_e);
    let lo = t_x.max(-half);
    let hi = t_e.min(half);
    if !(lo <= hi) {
        return Err(SphereError::NotVisible);
    }
    Ok(root_in(|t| q.eval(t), lo, hi, 0.0f64.max(lo).min(hi)))
}

/// `Q(t) = a (t^4 - 1) + b t^3 + d t` (see the module docs).
pub(super) struct Quartic {
    pub(super) a: f64,
    pub(super) b: f64,
    pub(super) d: f64,
}

impl Quartic {
    /// `(Q, Q')`.
    pub(super) fn eval(&self, t: f64) -> (f64, f64) {
        let t2 = t * t;
        let f = self.a * (t2 * t2 - 1.0) + t * (self.b * t2 + self.d);
        let df = t2 * (4.0 * self.a * t + 3.0 * self.b) + self.d;
        (f, df)
    }

    /// `(Q', Q'')`.
    pub(super) fn eval_derivative(&self, t: f64) -> (f64, f64) {
        let t2 = t * t;
        let df = t2 * (4.0 * self.a * t + 3.0 * self.b) + self.d;
        let ddf = 6.0 * t * (2.0 * self.a * t + self.b);
        (df, ddf)
    }
}

/// The unit vector at half-angle tangent `t`: `((1 - t^2), 2 t) / (1 + t^2)`.
pub(super) fn unit_at(t: f64) -> (f64, f64) {
    let t2 = t * t;
    let k = 1.0 / (1.0 + t2);
    ((1.0 - t2) * k, 2.0 * t * k)
}

/// `tan(beta / 2)` from `cos beta`, `sin beta`, for `cos beta > -1`.
pub(super) fn half_tan(cos: f64, sin: f64) -> f64 {
    sin / (1.0 + cos)
}

pub(super) fn dist2(a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (a.0 - b.0, a.1 - b.1);
    sqrt64(dx * dx + dy * dy)
}

/// Converged when a step or the bracket is this small (t is in [-1, 1]; an
/// error of 1e-14 in t moves P by about 2e-14 r).
const TOLERANCE: f64 = 1e-14;

/// A root of `f` (given as `(f, f')`) in `[lo, hi]`, where `f(lo)` and
/// `f(hi)` differ in sign, by Newton steps from `start` that fall back to
/// bisection when they leave the bracket. If the ends have the same sign
/// (rounding at a root on an end), the end with the smaller `|f|`.
pub(super) fn root_in(f: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64, start: f64) -> f64 {
    let (flo, _) = f(lo);
    let (fhi, _) = f(hi);
    if flo == 0.0 {
        return lo;
    }
    if fhi == 0.0 {
        return hi;
    }
    if (flo > 0.0) == (fhi > 0.0) {
        return if abs64(flo) <= abs64(fhi) { lo } else { hi };
    }
    let rising = fhi > 0.0;
    let mut t = start;
    for _ in 0..128 {
        let (ft, dft) = f(t);
        if ft == 0.0 {
            return t;
        }
        if (ft > 0.0) == rising {
            hi = t;
        } else {
            lo = t;
        }
        let newton = t - ft / dft;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if abs64(next - t) <= TOLERANCE || hi - lo <= TOLERANCE {
            return next;
        }
        t = next;
    }
    t
}

/// Concave case: among the roots of `q` on `[-half, half]`, the one with the
/// shortest light path `|E - P| + |P - X|` (ties: the smaller `t`).
pub(super) fn shortest_path_root(
    q: &Quartic,
    half: f64,
    r: f64,
    eye: (f64, f64),
    point: (f64, f64),
) -> f64 {
    if !(half > 0.0) {
        return 0.0;
    }
    // Q' is monotone between the roots of Q'' = 6 t (2 a t + b).
    let mut knots2 = [-half, 0.0, 0.0, half];
    let mut n2 = 1;
    let push_inner = |k: &mut [f64; 4], n: &mut usize, t: f64| {
        if t > -half && t < half {
            k[*n] = t;
            *n += 1;
        }
    };
    push_inner(&mut knots2, &mut n2, 0.0);
    if q.a != 0.0 {
        push_inner(&mut knots2, &mut n2, -q.b / (2.0 * q.a));
    }
    if n2 == 3 && knots2[1] > knots2[2] {
        knots2.swap(1, 2);
    }
    knots2[n2] = half;
    let knots2 = &knots2[..=n2];

    // Q is monotone between the roots of Q'.
    let mut knots1 = [0.0f64; 5];
    knots1[0] = -half;
    let mut n1 = 1;
    for pair in knots2.windows(2) {
        let (lo, hi) = (pair[0], pair[1]);
        let (dlo, _) = q.eval_derivative(lo);
        let (dhi, _) = q.eval_derivative(hi);
        if (dlo > 0.0) != (dhi > 0.0) || dlo == 0.0 || dhi == 0.0 {
            let t = root_in(|t| q.eval_derivative(t), lo, hi, 0.5 * (lo + hi));
            if t > knots1[n1 - 1] && t < half {
                knots1[n1] = t;
                n1 += 1;
            }
        }
    }
    knots1[n1] = half;
    let knots1 = &knots1[..=n1];

    let path = |t: f64| {
        let (nx, ny) = unit_at(t);
        let p = (r * nx, r * ny);
        dist2(p, eye) + dist2(p, point)
    };
    // The ends are candidates too, in case rounding hides a root on an end;
    // in exact arithmetic L decreases at -half and increases at half.
    let mut best = -half;
    let mut best_len = path(-half);
    for pair in knots1.windows(2) {
        let (lo, hi) = (pair[0], pair[1]);
        let (flo, _) = q.eval(lo);
        let (fhi, _) = q.eval(hi);
        if (flo > 0.0) != (fhi > 0.0) || flo == 0.0 || fhi == 0.0 {
            let t = root_in(|t| q.eval(t), lo, hi, 0.5 * (lo + hi));
            let len = path(t);
            if len < best_len {
                best = t;
                best_len = len;
            }
        }
    }
    if path(half) < best_len {
        best = half;
    }
    best
}

/// Concave, the common case: the shortest light path when `Q` is
/// monotone on the arc `[-half, half]`, or `None` to leave the point to
/// [`shortest_path_root`].
///
/// `Q' = t^2 (4 a t + 3 b) + d` is monotone between the roots `0` and
/// `t* = -b / (2 a)` of `Q''`, so its extremes on the arc are among its
/// values at `-half`, `0` (that is `d`), `t*` when inside (there
/// `Q' = b t*^2 + d = b^3 / (4 a^2) + d`) and `half`. When these all have
/// one sign, clear of rounding (at least `m = 1e-4 (4|a| + 3|b| + |d|)` in
/// magnitude), `Q` is strictly monotone on the arc with `|Q'| >= m`, so
/// with `Q(-half)` and `Q(half)` of opposite signs it has exactly one root
/// there: the only critical point of `L` on the arc, which is where the
/// global minimum lies (module docs), so the root the exact path keeps.
/// Halley's method from a series estimate of it (as for the convex
/// mirror, or the secant through the ends when that leaves the arc), kept
/// only on the arc, stops at a `t` with `|Q(t)| <= 1e-11 m`;
/// by the mean value theorem `|t - root| <= |Q(t)| / m`, that is 1e-11
/// plus the rounding of `Q` (about `2e-15 (|a| + |b| + |d|) / m`, below
/// 3e-11): P within about 1e-10 r of the exact path's root.
#[inline(always)]
pub(super) fn fast_concave_root(q: &Quartic, half: f64) -> Option<f64> {
    if !(half > 0.0) {
        return None;
    }
    let (a, b, d) = (q.a, q.b, q.d);
    let (f_lo, d_lo) = q.eval(-half);
    let (f_hi, d_hi) = q.eval(half);
    let rising = d > 0.0;
    let mut one_sign = (d_lo > 0.0) == rising && (d_hi > 0.0) == rising;
    let mut m = abs64(d).min(abs64(d_lo)).min(abs64(d_hi));
    if abs64(b) < 2.0 * abs64(a) * half {
        let d_star = b * b * b / (4.0 * a * a) + d;
        one_sign &= (d_star > 0.0) == rising;
        m = m.min(abs64(d_star));
    }
    let scale = 4.0 * abs64(a) + 3.0 * abs64(b) + abs64(d);
    // NaN fails every comparison and goes to the exact path.
    let brackets = if rising {
        f_lo < 0.0 && f_hi > 0.0
    } else {
        f_lo > 0.0 && f_hi < 0.0
    };
    if !(one_sign && m >= 1e-4 * scale && brackets) {
        return None;
    }
    let tol = 1e-11 * m;
    // The series start of `quick_convex_root` (d = Q'(0) is clear of 0),
    // or the secant through the ends when it leaves the arc.
    let inv_d = 1.0 / d;
    let t1 = a * inv_d;
    let beta = b * inv_d;
    let t12 = t1 * t1;
    let mut t = t1 * (1.0 + t12 * ((3.0 * beta * beta - 1.0) * t12 - beta));
    if !(abs64(t) < half) {
        t = half * (f_lo + f_hi) / (f_lo - f_hi);
    }
    for _ in 0..8 {
        let (f, df) = q.eval(t);
        if abs64(f) <= tol {
            return Some(t);
        }
        // Halley's step (cubic convergence; Q'' is cheap for a quartic).
        let ddf = 6.0 * t * (2.0 * a * t + b);
        t -= 2.0 * f * df / (2.0 * df * df - f * ddf);
        if !(abs64(t) <= half) {
            return None;
        }
    }
    None
}
