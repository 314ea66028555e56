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
//! from both, X has no reflection: [`SphereError::NotVisible`].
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
//! and the one with the least `L` is kept. Two images of equal path length
//! (a symmetric configuration) are a tie, resolved towards the eye's side
//! (the smaller `t`); the chosen image jumps there, as it must for any
//! single choice, so tessellated geometry can tear along that curve.
//!
//! The virtual vertex's screen position is what matches ray tracing; its
//! depth is a convention (the length of the light path). The map X -> V is
//! not linear: reflected geometry must be tessellated finely.

use core::fmt;

use glam::Vec3;

use crate::math::{D3, abs64, sqrt64};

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

/// Why a point has no reflection in a spherical mirror.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SphereError {
    /// The centre is not finite or the radius is not finite and positive.
    InvalidSphere,
    /// The eye or the scene point has a non-finite coordinate.
    NonFinite,
    /// Convex mirror: the eye is not strictly outside the sphere.
    EyeNotOutside,
    /// Concave mirror: the eye is not strictly inside the sphere.
    EyeNotInside,
    /// Convex mirror: the scene point is inside the sphere.
    PointInside,
    /// Concave mirror: the scene point is outside the sphere.
    PointOutside,
    /// Convex mirror: no point of the sphere is seen from both the eye and
    /// the scene point (the point is behind the sphere): it has no
    /// reflection.
    NotVisible,
    /// Concave mirror with the eye and the scene point both at the centre:
    /// every point of the sphere reflects one into the other.
    Indeterminate,
    /// The result does not fit in `f32`.
    OutOfRange,
}

impl fmt::Display for SphereError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SphereError::InvalidSphere => {
                "the sphere's centre is not finite or its radius is not finite and positive"
            }
            SphereError::NonFinite => "the eye or the scene point is not finite",
            SphereError::EyeNotOutside => "convex mirror: the eye is not outside the sphere",
            SphereError::EyeNotInside => "concave mirror: the eye is not inside the sphere",
            SphereError::PointInside => "convex mirror: the scene point is inside the sphere",
            SphereError::PointOutside => "concave mirror: the scene point is outside the sphere",
            SphereError::NotVisible => {
                "convex mirror: no point of the sphere is seen from both the eye and the scene point"
            }
            SphereError::Indeterminate => {
                "concave mirror: the eye and the scene point are both at the centre"
            }
            SphereError::OutOfRange => "the reflection does not fit in f32",
        })
    }
}

impl core::error::Error for SphereError {}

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
    if !eye.is_finite() || !point.is_finite() {
        return Err(SphereError::NonFinite);
    }
    let c = D3::from_vec3(center);
    let r = radius as f64;
    let de = D3::from_vec3(eye) - c;
    let dx = D3::from_vec3(point) - c;
    let (e, x) = (de.length(), dx.length());
    match side {
        SphereSide::Convex => {
            if !(e > r) {
                return Err(SphereError::EyeNotOutside);
            }
            if !(x >= r) {
                return Err(SphereError::PointInside);
            }
        }
        SphereSide::Concave => {
            if !(e < r) {
                return Err(SphereError::EyeNotInside);
            }
            if !(x <= r) {
                return Err(SphereError::PointOutside);
            }
            if e == 0.0 && x == 0.0 {
                return Err(SphereError::Indeterminate);
            }
        }
    }

    // The plane of C, E, X: u towards E (towards X when E = C), v the
    // in-plane perpendicular on X's side, X = (xc, xs) with xs >= 0.
    let u = if e > 0.0 {
        de * (1.0 / e)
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

    let t = match side {
        SphereSide::Convex => match fast_convex_root(&q, half, r, eye2, point2) {
            Some(t) => t,
            None => convex_root(&q, half, r, e, x, cs, sn)?,
        },
        SphereSide::Concave => shortest_path_root(&q, half, r, eye2, point2),
    };

    let (nx, ny) = unit_at(t);
    // V = X mirrored in the tangent plane at P, which at the root is
    // P + |X - P| normalize(P - E) (the law of reflection), without roots.
    let k = 2.0 * ((point2.0 - r * nx) * nx + (point2.1 - r * ny) * ny);
    let v2 = (point2.0 - k * nx, point2.1 - k * ny);
    let n3 = b1 * nx + b2 * ny;
    let p3 = c + n3 * r;
    let v3 = c + b1 * v2.0 + b2 * v2.1;
    let normal = match side {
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

/// Convex, the common case: Halley's method on `Q` from the bisector `t = 0`,
/// unguarded, accepted only if it converges on the arc `[-half, half]` to a
/// point seen from both E and X. On that part of the arc the reflection
/// point is unique, so this is the root the bracketed solve would find;
/// anything else (no convergence in a few steps, off the arc, not seen)
/// goes to [`convex_root`].
fn fast_convex_root(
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
fn convex_root(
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
struct Quartic {
    a: f64,
    b: f64,
    d: f64,
}

impl Quartic {
    /// `(Q, Q')`.
    fn eval(&self, t: f64) -> (f64, f64) {
        let t2 = t * t;
        let f = self.a * (t2 * t2 - 1.0) + t * (self.b * t2 + self.d);
        let df = t2 * (4.0 * self.a * t + 3.0 * self.b) + self.d;
        (f, df)
    }

    /// `(Q', Q'')`.
    fn eval_derivative(&self, t: f64) -> (f64, f64) {
        let t2 = t * t;
        let df = t2 * (4.0 * self.a * t + 3.0 * self.b) + self.d;
        let ddf = 6.0 * t * (2.0 * self.a * t + self.b);
        (df, ddf)
    }
}

/// The unit vector at half-angle tangent `t`: `((1 - t^2), 2 t) / (1 + t^2)`.
fn unit_at(t: f64) -> (f64, f64) {
    let t2 = t * t;
    let k = 1.0 / (1.0 + t2);
    ((1.0 - t2) * k, 2.0 * t * k)
}

/// `tan(beta / 2)` from `cos beta`, `sin beta`, for `cos beta > -1`.
fn half_tan(cos: f64, sin: f64) -> f64 {
    sin / (1.0 + cos)
}

fn dist2(a: (f64, f64), b: (f64, f64)) -> f64 {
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
fn root_in(f: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64, start: f64) -> f64 {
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
fn shortest_path_root(q: &Quartic, half: f64, r: f64, eye: (f64, f64), point: (f64, f64)) -> f64 {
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
