//! Occluders: opaque convex volumes behind which the planner may find a
//! candidate pass hidden.
//!
//! ```text
//! box      [min, max], min < max on every axis (axis-aligned, world space)
//! sphere   |x - center| <= radius, radius > 0
//! ```
//!
//! An occluder is opaque from outside: a ray that reaches its surface from
//! outside stops there (the reference tracer treats the scene's boxes and
//! spheres so). The planner only ever uses what is inside one: for a
//! sphere seen from an eye outside it, the disc its outline touches
//! (a 16-gon inscribed in that circle, so inside the ball).

use crate::glam::{Vec3, Vec4};

use super::solid::Solid;
use crate::Plane;
use crate::math::{abs, cos, sin, sqrt};

/// How many vertices the inscribed polygon of a sphere's outline has.
const SPHERE_SEGMENTS: usize = 16;

/// The shape of an [`Occluder`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OccluderShape {
    /// The axis-aligned box `[min, max]`.
    Aabb {
        /// The smallest corner.
        min: Vec3,
        /// The largest corner.
        max: Vec3,
    },
    /// The ball `|x - center| <= radius`.
    Sphere {
        /// The centre.
        center: Vec3,
        /// The radius, positive.
        radius: f32,
    },
}

/// An opaque convex volume: light that meets it from outside stops there.
///
/// # Guarantees
///
/// Finite coordinates, a box's `min < max` on every axis, a sphere's
/// radius positive and finite.
///
/// ```
/// use speculum::plan::{Occluder, OccluderShape};
/// use speculum::glam::Vec3;
/// let wall = Occluder::aabb(Vec3::new(-2.0, 0.0, -0.1), Vec3::new(2.0, 3.0, 0.1)).unwrap();
/// assert_eq!(wall.bounds(), (Vec3::new(-2.0, 0.0, -0.1), Vec3::new(2.0, 3.0, 0.1)));
/// // A flat box, an inverted one or a zero radius is no occluder.
/// assert!(Occluder::aabb(Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0)).is_none());
/// assert!(Occluder::sphere(Vec3::ZERO, 0.0).is_none());
/// let ball = Occluder::sphere(Vec3::new(0.0, 1.0, 0.0), 0.5).unwrap();
/// assert!(matches!(ball.shape(), OccluderShape::Sphere { radius, .. } if radius == 0.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Occluder {
    shape: OccluderShape,
}

impl Occluder {
    /// The box `[min, max]`; `None` unless every coordinate is finite and
    /// `min < max` on every axis.
    pub fn aabb(min: Vec3, max: Vec3) -> Option<Occluder> {
        (min.is_finite() && max.is_finite() && min.cmplt(max).all()).then_some(Occluder {
            shape: OccluderShape::Aabb { min, max },
        })
    }

    /// The ball of `radius` around `center`; `None` unless both are finite
    /// and the radius is positive.
    pub fn sphere(center: Vec3, radius: f32) -> Option<Occluder> {
        (center.is_finite() && radius.is_finite() && radius > 0.0).then_some(Occluder {
            shape: OccluderShape::Sphere { center, radius },
        })
    }

    /// Its shape.
    pub fn shape(&self) -> OccluderShape {
        self.shape
    }

    /// The axis-aligned bounds `(min, max)`.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match self.shape {
            OccluderShape::Aabb { min, max } => (min, max),
            OccluderShape::Sphere { center, radius } => {
                (center - Vec3::splat(radius), center + Vec3::splat(radius))
            }
        }
    }

    /// The largest absolute coordinate of its bounds.
    pub(crate) fn magnitude(&self) -> f32 {
        let (lo, hi) = self.bounds();
        lo.abs().max(hi.abs()).max_element()
    }

    /// The largest of `dot(q, (x, 1))` over the bounds: the occluder has no
    /// point where it is larger.
    pub(crate) fn max_distance(&self, q: Vec4) -> f32 {
        let (lo, hi) = self.bounds();
        let n = q.truncate();
        n.dot(Vec3::select(n.cmpge(Vec3::ZERO), hi, lo)) + q.w
    }

    /// Whether the occluder provably keeps more than `margin` away from the
    /// convex polygon `polygon` (conservative: `false` when it cannot tell).
    ///
    /// ```text
    /// box:     a separating axis among the box's three, the polygon's normal and the
    ///          polygon's in-plane edge normals, with a gap > margin
    /// sphere:  distance from the centre to the polygon > radius + margin
    /// ```
    pub(crate) fn apart_from(&self, polygon: &[Vec3], margin: f32) -> bool {
        let Some(plane) = Plane::from_polygon(polygon) else {
            return false;
        };
        let k = polygon.len();
        let centroid = polygon.iter().fold(Vec3::ZERO, |a, v| a + *v) / k as f32;
        // The outward in-plane normal of each edge, as a plane through it.
        let edge = |i: usize| {
            let (a, b) = (polygon[i], polygon[(i + 1) % k]);
            let mut out = (b - a).cross(plane.normal);
            if out.dot(centroid - a) > 0.0 {
                out = -out;
            }
            Plane::from_point_normal(a, out)
        };
        match self.shape {
            OccluderShape::Aabb { min, max } => {
                for axis in 0..3 {
                    let (lo, hi) = polygon
                        .iter()
                        .fold((f32::INFINITY, f32::NEG_INFINITY), |r, v| {
                            (r.0.min(v[axis]), r.1.max(v[axis]))
                        });
                    if lo > max[axis] + margin || hi < min[axis] - margin {
                        return true;
                    }
                }
                // The box's nearest and farthest corners along a plane's normal.
                let ahead = |p: &Plane| {
                    let near = Vec3::select(p.normal.cmpge(Vec3::ZERO), min, max);
                    p.signed_distance(near) > margin
                };
                ahead(&plane)
                    || ahead(&plane.flipped())
                    || (0..k).filter_map(edge).any(|p| ahead(&p))
            }
            OccluderShape::Sphere { center, radius } => {
                let s = plane.signed_distance(center);
                let q = center - plane.normal * s;
                let inside = (0..k).filter_map(edge).all(|p| p.signed_distance(q) <= 0.0);
                let distance = if inside {
                    abs(s)
                } else {
                    (0..k)
                        .map(|i| segment_distance(center, polygon[i], polygon[(i + 1) % k]))
                        .fold(f32::INFINITY, f32::min)
                };
                distance > radius + margin
            }
        }
    }

    /// A convex solid inside the occluder that hides, from `eye`, as much
    /// as the occluder does (or nearly): the box itself; for a sphere, the
    /// inscribed polygon of its outline circle. `None` when the eye is not
    /// outside it by more than `margin`.
    ///
    /// ```text
    /// sphere (c, r), eye e, dist = |c - e|, u = (c - e) / dist:
    /// outline circle  centre c - u r^2 / dist,  radius r sqrt(1 - r^2 / dist^2)  (shrunk by 1e-4)
    /// ```
    pub(crate) fn solid(&self, eye: Vec3, margin: f32) -> Option<Solid> {
        match self.shape {
            OccluderShape::Aabb { min, max } => {
                let outside = eye.cmplt(min - Vec3::splat(margin)).any()
                    || eye.cmpgt(max + Vec3::splat(margin)).any();
                outside.then(|| Solid::aabb(min, max))
            }
            OccluderShape::Sphere { center, radius } => {
                let to = center - eye;
                let dist = to.length();
                if !(dist > radius + margin) {
                    return None;
                }
                let u = to / dist;
                let ratio = radius / dist;
                let c = center - u * (radius * ratio);
                let rho = radius * sqrt(1.0 - ratio * ratio) * (1.0 - 1e-4);
                let helper = if abs(u.x) <= abs(u.y) && abs(u.x) <= abs(u.z) {
                    Vec3::X
                } else if abs(u.y) <= abs(u.z) {
                    Vec3::Y
                } else {
                    Vec3::Z
                };
                let e1 = u.cross(helper).normalize();
                let e2 = u.cross(e1);
                let mut ring = [Vec3::ZERO; SPHERE_SEGMENTS];
                for (i, v) in ring.iter_mut().enumerate() {
                    let a = i as f32 * (core::f32::consts::TAU / SPHERE_SEGMENTS as f32);
                    *v = c + (e1 * cos(a) + e2 * sin(a)) * rho;
                }
                ring.iter()
                    .all(|v| v.is_finite())
                    .then(|| Solid::polygon(&ring))
            }
        }
    }
}

/// The distance from `p` to the segment `[a, b]`.
fn segment_distance(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let e = b - a;
    let len2 = e.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(e) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + e * t)).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [Vec3; 4] = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];

    #[test]
    fn boxes_apart_from_a_square() {
        let b = |lo: [f32; 3], hi: [f32; 3]| {
            Occluder::aabb(Vec3::from_array(lo), Vec3::from_array(hi)).unwrap()
        };
        // In front of the square z = 0 by 0.5: apart for margins below 0.5.
        assert!(b([-2.0, -2.0, 0.5], [2.0, 2.0, 1.0]).apart_from(&SQUARE, 0.1));
        assert!(!b([-2.0, -2.0, 0.5], [2.0, 2.0, 1.0]).apart_from(&SQUARE, 0.6));
        // Through the square's plane but beside it (x > 1.2): apart by an axis.
        assert!(b([1.2, -2.0, -1.0], [2.0, 2.0, 1.0]).apart_from(&SQUARE, 0.1));
        // Through its middle: not apart.
        assert!(!b([-0.1, -0.1, -1.0], [0.1, 0.1, 1.0]).apart_from(&SQUARE, 0.0));
    }

    #[test]
    fn spheres_apart_from_a_square() {
        let s = |c: [f32; 3], r: f32| Occluder::sphere(Vec3::from_array(c), r).unwrap();
        // Above the middle at height 1: distance 1.
        assert!(s([0.0, 0.0, 1.0], 0.9).apart_from(&SQUARE, 0.05));
        assert!(!s([0.0, 0.0, 1.0], 0.9).apart_from(&SQUARE, 0.2));
        // Beside the corner (1, 1, 0), in the plane: distance sqrt(2) from (2, 2, 0).
        assert!(s([2.0, 2.0, 0.0], 1.4).apart_from(&SQUARE, 0.0));
        assert!(!s([2.0, 2.0, 0.0], 1.42).apart_from(&SQUARE, 0.0));
    }

    #[test]
    fn a_sphere_outline_is_inside_the_ball() {
        // Eye at distance 2 from a unit ball: the outline circle is at
        // distance r^2 / d = 0.5 from the centre, radius sqrt(1 - 1/4).
        let ball = Occluder::sphere(Vec3::ZERO, 1.0).unwrap();
        let solid = ball.solid(Vec3::new(0.0, 0.0, 2.0), 0.0).unwrap();
        // The outline is the inscribed 16-gon: every one of its corners is
        // checked below (an empty outline would pass the loop unchecked).
        assert_eq!(solid.points().len(), 16);
        for p in solid.points() {
            assert!(p.length() < 1.0);
            assert!((p.z - 0.5).abs() < 1e-6);
            assert!((p.truncate().length() - 0.75f32.sqrt()).abs() < 1e-3);
        }
        // An eye inside has no outline.
        assert!(ball.solid(Vec3::new(0.0, 0.0, 0.5), 0.0).is_none());
    }
}
