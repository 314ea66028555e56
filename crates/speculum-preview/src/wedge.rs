//! [`Wedge`]: the slice of a cone from an apex through a convex polygon, as
//! the diagram draws it: two lines from the apex through the polygon's
//! angular extremes.
//!
//! ```text
//! apex a, points p_i (projected to the ground plane), reference r = mean(p_i) - a
//! angle_i = atan2(cross(r, p_i - a), dot(r, p_i - a))
//! left  = the p_i of largest angle (counter-clockwise side), right = the smallest
//! inside(q)  <=>  cross(right - a, q - a) >= 0  and  cross(q - a, left - a) >= 0
//! ```
//!
//! The projection of a 3D cone from apex `E` through a convex polygon is the
//! 2D cone from the projected `E` spanned by the projected vertices, so a
//! point inside the portal frustum projects inside its wedge.

use speculum_scene::glam::Vec2;

use crate::footprint::hull_of;

/// A 2D cone from `apex`, bounded by the rays through `right` and `left`
/// (counter-clockwise from `right` to `left`, less than half a turn).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wedge {
    /// The cone's apex.
    pub apex: Vec2,
    /// The point on the counter-clockwise boundary ray.
    pub left: Vec2,
    /// The point on the clockwise boundary ray.
    pub right: Vec2,
}

impl Wedge {
    /// The wedge from `apex` through `points`. `None` when the apex lies
    /// inside (or on) the points' convex hull, so that no wedge of less
    /// than half a turn contains them, or when there are no points.
    ///
    /// ```
    /// use speculum_preview::Wedge;
    /// use speculum_preview::glam::Vec2;
    /// // A segment from (-1, 2) to (1, 2) seen from the origin.
    /// let w = Wedge::through(Vec2::ZERO, &[Vec2::new(-1.0, 2.0), Vec2::new(1.0, 2.0)]).unwrap();
    /// assert_eq!((w.left, w.right), (Vec2::new(-1.0, 2.0), Vec2::new(1.0, 2.0)));
    /// assert!(w.contains(Vec2::new(0.0, 10.0), 0.0));
    /// assert!(!w.contains(Vec2::new(3.0, 2.0), 0.0));
    /// ```
    pub fn through(apex: Vec2, points: &[Vec2]) -> Option<Wedge> {
        if points.is_empty() || !apex.is_finite() {
            return None;
        }
        let hull = hull_of(points.to_vec());
        if hull.len() >= 3 && inside_convex(&hull, apex) {
            return None;
        }
        let mean = hull.iter().copied().sum::<Vec2>() / hull.len() as f32;
        let r = mean - apex;
        if r.length_squared() == 0.0 {
            return None;
        }
        let angle = |p: Vec2| {
            let d = p - apex;
            r.perp_dot(d).atan2(r.dot(d))
        };
        let mut left = hull[0];
        let mut right = hull[0];
        for &p in &hull {
            if angle(p) > angle(left) {
                left = p;
            }
            if angle(p) < angle(right) {
                right = p;
            }
        }
        // A segment through the apex (apex on the hull's line) spans half a turn.
        let spans_half_turn = (right - apex).perp_dot(left - apex) <= 0.0 && left != right;
        (!spans_half_turn).then_some(Wedge { apex, left, right })
    }

    /// Whether `q` lies inside the cone, within `tolerance` world units of
    /// its boundary lines.
    pub fn contains(&self, q: Vec2, tolerance: f32) -> bool {
        let d = q - self.apex;
        let (l, r) = (self.left - self.apex, self.right - self.apex);
        let dist_right = r.perp_dot(d) / r.length().max(f32::MIN_POSITIVE);
        let dist_left = d.perp_dot(l) / l.length().max(f32::MIN_POSITIVE);
        // Also in front of the apex: a point behind it on the far side of
        // both lines would satisfy neither, but check the bisector for safety.
        let bisector = l.normalize_or_zero() + r.normalize_or_zero();
        dist_right >= -tolerance && dist_left >= -tolerance && bisector.dot(d) >= -tolerance
    }

    /// The half-angle of the cone, radians.
    pub fn half_angle(&self) -> f32 {
        let (l, r) = (self.left - self.apex, self.right - self.apex);
        0.5 * r.perp_dot(l).atan2(r.dot(l))
    }

    /// The boundary points at distance `length` from the apex: `(left, right)`.
    pub fn ends(&self, length: f32) -> (Vec2, Vec2) {
        let l = (self.left - self.apex).normalize_or_zero();
        let r = (self.right - self.apex).normalize_or_zero();
        (self.apex + l * length, self.apex + r * length)
    }
}

/// Whether `p` lies inside or on the counter-clockwise convex polygon.
fn inside_convex(poly: &[Vec2], p: Vec2) -> bool {
    let n = poly.len();
    (0..n).all(|i| (poly[(i + 1) % n] - poly[i]).perp_dot(p - poly[i]) >= 0.0)
}
