//! Oriented planes.
//!
//! ```text
//! plane:            dot(normal, x) + d = 0,   |normal| = 1
//! signed distance:  s(x) = dot(normal, x) + d   (> 0 on the front side, where normal points)
//! as a Vec4:        p = (normal, d),  s(x) = dot(p, (x, 1))
//! transform by M:   p' = M^-T p       (planes are covectors; points go x' = M x)
//! contains points:  |s(v)| <= COPLANAR_TOLERANCE * max(1, max_i max|v_i coordinate|)  for every v_i
//! ```

use crate::glam::{Mat4, Vec3, Vec4};

use crate::math::sqrt;

/// Tolerance of [`Plane::contains_points`]: absolute for coordinates up to
/// 1, relative to the largest coordinate beyond (about 84 f32 ulps of it).
pub const COPLANAR_TOLERANCE: f32 = 1e-5;

/// An oriented plane `dot(normal, x) + d = 0` with a unit `normal`.
///
/// The front side is the side the normal points to; for a mirror it is the
/// reflecting side.
///
/// # Guarantees
///
/// A `Plane` made by any of its constructors has a finite, unit-length
/// `normal` (to within float rounding) and a finite `d`. The fields are public
/// for convenience; code that writes them directly must keep that promise.
///
/// ```
/// use speculum::{Plane, glam::Vec3};
/// // The floor y = 0, reflecting upwards.
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// assert_eq!(floor.signed_distance(Vec3::new(3.0, 2.0, 1.0)), 2.0);
/// // A zero normal has no plane.
/// assert!(Plane::from_point_normal(Vec3::ZERO, Vec3::ZERO).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal, pointing to the front side.
    pub normal: Vec3,
    /// Offset: `d = -dot(normal, p)` for any point `p` on the plane.
    pub d: f32,
}

impl Plane {
    /// The plane `dot(normal, x) + d = 0`, normalising `(normal, d)` so that
    /// the normal has unit length. `None` when the normal is zero (or too
    /// small to normalise) or anything is non-finite.
    pub fn new(normal: Vec3, d: f32) -> Option<Plane> {
        if !normal.is_finite() || !d.is_finite() {
            return None;
        }
        let len2 = normal.length_squared();
        if !(len2 > 1e-30) || !len2.is_finite() {
            // Rescale to avoid overflow/underflow of the squared length.
            let m = normal.abs().max_element();
            if !(m > 0.0) || !m.is_finite() {
                return None;
            }
            return Plane::new(normal / m, d / m);
        }
        let len = sqrt(len2);
        let plane = Plane {
            normal: normal / len,
            d: d / len,
        };
        (plane.normal.is_finite() && plane.d.is_finite()).then_some(plane)
    }

    /// The plane through `point` with normal direction `normal` (any length).
    ///
    /// ```
    /// use speculum::{Plane, glam::Vec3};
    /// let wall = Plane::from_point_normal(Vec3::new(0.0, 0.0, -3.0), Vec3::new(0.0, 0.0, 2.0)).unwrap();
    /// assert_eq!(wall.normal, Vec3::Z);
    /// assert_eq!(wall.d, 3.0);
    /// ```
    pub fn from_point_normal(point: Vec3, normal: Vec3) -> Option<Plane> {
        if !point.is_finite() {
            return None;
        }
        let n = Plane::new(normal, 0.0)?.normal;
        Plane::new(n, -n.dot(point))
    }

    /// The plane through three points, front side the one from which
    /// `a, b, c` run counter-clockwise: `normal = (b - a) x (c - a)`.
    /// `None` when the points are (nearly) collinear: the angle between the
    /// edges is below about 1e-6 radians, or `|normal|` is within the
    /// rounding noise of the coordinates (`16 eps max|coordinate| |edge|`).
    ///
    /// ```
    /// use speculum::{Plane, glam::Vec3};
    /// let p = Plane::from_points(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
    /// assert_eq!(p.normal, Vec3::Z);
    /// ```
    pub fn from_points(a: Vec3, b: Vec3, c: Vec3) -> Option<Plane> {
        let n = (b - a).cross(c - a);
        let edge2 = (b - a).length_squared().max((c - a).length_squared());
        // Two limits: the angle at `a` must exceed about 1e-6 radians, and the
        // normal must stand clear of the rounding noise of the coordinates
        // (the points' f32 positions are off by up to half an ulp of their
        // magnitude, which for far-away points dwarfs a short edge).
        let noise = 16.0 * f32::EPSILON * a.abs().max(b.abs()).max(c.abs()).max_element();
        let limit2 = (1e-12 * edge2 * edge2).max(noise * noise * edge2);
        if !(n.length_squared() > limit2) {
            return None;
        }
        Plane::from_point_normal(a, n)
    }

    /// The best-fit plane of a polygon by Newell's method, front side the one
    /// from which the vertices run counter-clockwise; it passes through the
    /// vertices' centroid. `None` for fewer than three vertices or a polygon
    /// with (nearly) zero area. It does not check planarity or convexity; see
    /// [`convex_polygon_plane`](crate::convex_polygon_plane) for that.
    ///
    /// ```text
    /// n = sum_i (v_i - c) x (v_{i+1} - c),   c = centroid
    /// ```
    ///
    /// ```
    /// use speculum::{Plane, glam::Vec3};
    /// let quad = [Vec3::new(-1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, 1.0),
    ///             Vec3::new(1.0, 0.0, -1.0), Vec3::new(-1.0, 0.0, -1.0)];
    /// let p = Plane::from_polygon(&quad).unwrap();
    /// assert_eq!(p.normal, Vec3::Y);
    /// ```
    pub fn from_polygon(vertices: &[Vec3]) -> Option<Plane> {
        if vertices.len() < 3 || vertices.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let c = vertices.iter().fold(Vec3::ZERO, |acc, v| acc + *v) / vertices.len() as f32;
        let mut n = Vec3::ZERO;
        let mut extent2 = 0.0f32;
        let mut magnitude = c.abs().max_element();
        for (i, v) in vertices.iter().enumerate() {
            let w = vertices[(i + 1) % vertices.len()];
            n += (*v - c).cross(w - c);
            extent2 = extent2.max((*v - c).length_squared());
            magnitude = magnitude.max(v.abs().max_element());
        }
        // As in `from_points`: clear of both a relative-angle limit and the
        // rounding noise of the coordinates (one term per vertex).
        let noise = 16.0 * f32::EPSILON * magnitude * vertices.len() as f32;
        let limit2 = (1e-12 * extent2 * extent2).max(noise * noise * extent2);
        if !(n.length_squared() > limit2) {
            return None;
        }
        Plane::from_point_normal(c, n)
    }

    /// Signed distance `dot(normal, p) + d`: positive on the front side.
    #[inline]
    pub fn signed_distance(&self, p: Vec3) -> f32 {
        self.normal.dot(p) + self.d
    }

    /// Whether every point lies in the plane, to within
    /// [`COPLANAR_TOLERANCE`] times the points' scale (their largest
    /// absolute coordinate, at least 1):
    ///
    /// ```text
    /// scale = max(1, max_i max(|x_i|, |y_i|, |z_i|))
    /// in    |dot(normal, v_i) + d| <= COPLANAR_TOLERANCE * scale   for every i
    /// ```
    ///
    /// A renderer uses it to tell a mirror lying in another's plane (a pane
    /// of the same wall), which a pass clipped at that plane must not draw.
    /// `false` for an empty slice (no polygon) and for non-finite points.
    ///
    /// ```
    /// use speculum::{Plane, glam::Vec3};
    /// let wall = Plane::from_point_normal(Vec3::new(0.0, 0.0, -3.0), Vec3::Z).unwrap();
    /// // A pane of the wall z = -3, and one 1 mm in front of it: the scale is
    /// // 3, so the tolerance is 3e-5, and 1e-3 is well outside it.
    /// let pane = [Vec3::new(1.0, 0.0, -3.0), Vec3::new(2.0, 0.0, -3.0), Vec3::new(2.0, 1.0, -3.0)];
    /// assert!(wall.contains_points(&pane));
    /// let front = pane.map(|v| v + Vec3::new(0.0, 0.0, 1e-3));
    /// assert!(!wall.contains_points(&front));
    /// ```
    pub fn contains_points(&self, points: &[Vec3]) -> bool {
        if points.is_empty() || !points.iter().all(|v| v.is_finite()) {
            return false;
        }
        let scale = points
            .iter()
            .fold(1.0f32, |s, v| s.max(v.abs().max_element()));
        let limit = COPLANAR_TOLERANCE * scale;
        points
            .iter()
            .all(|v| self.signed_distance(*v).abs() <= limit)
    }

    /// The plane as a `Vec4` `(normal, d)`, so that `s(x) = dot(p, (x, 1))`.
    #[inline]
    pub fn to_vec4(&self) -> Vec4 {
        self.normal.extend(self.d)
    }

    /// The plane `dot(v.xyz, x) + v.w = 0`, normalised. `None` when
    /// `v.xyz` is zero or anything is non-finite.
    pub fn from_vec4(v: Vec4) -> Option<Plane> {
        Plane::new(v.truncate(), v.w)
    }

    /// The same plane with the other side in front.
    #[inline]
    pub fn flipped(&self) -> Plane {
        Plane {
            normal: -self.normal,
            d: -self.d,
        }
    }

    /// The closest point of the plane to `p`.
    #[inline]
    pub fn project_point(&self, p: Vec3) -> Vec3 {
        p - self.normal * self.signed_distance(p)
    }

    /// The image of this plane under the point transform `m` (points map as
    /// `x' = m x`): `p' = m^-T p`, renormalised. A point on the front side
    /// stays on the front side. `None` when `m` is singular or the result is
    /// degenerate.
    ///
    /// ```
    /// use speculum::{Plane, glam::{Mat4, Vec3}};
    /// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    /// let lifted = floor.transform(Mat4::from_translation(Vec3::new(0.0, 2.0, 0.0))).unwrap();
    /// assert_eq!(lifted.signed_distance(Vec3::new(0.0, 2.0, 0.0)), 0.0);
    /// ```
    pub fn transform(&self, m: Mat4) -> Option<Plane> {
        let det = m.determinant();
        if !(det.is_finite() && det != 0.0) {
            return None;
        }
        let p = m.inverse().transpose() * self.to_vec4();
        Plane::from_vec4(p)
    }
}
