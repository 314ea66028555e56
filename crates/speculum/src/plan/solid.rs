//! Convex solids as lists of convex faces, cut by planes: what is left of
//! an occluder between a pass's eye and a mirror.
//!
//! ```text
//! plane q = (n, d) as a Vec4; kept side dot(q, (x, 1)) >= 0
//! cut(S, q)   each face clipped by q (Sutherland-Hodgman), plus the cap: the points made
//!             on q, in order around their centroid (a convex polygon in q)
//! ```
//!
//! The faces of a cut solid are the faces of `S` ∩ `{q >= 0}`, so its
//! vertices are that intersection's vertices (to rounding), and their
//! convex hull is the intersection. A single polygon is a solid with one
//! face (its cut has no cap: the cut points are the ends of a segment).

use alloc::vec::Vec;

use crate::glam::{Vec3, Vec4};

/// A convex solid (or a convex polygon, a solid with one face).
#[derive(Clone, Debug, Default)]
pub(crate) struct Solid {
    points: Vec<Vec3>,
    /// `(start, len)` ranges of `points`, one per face.
    faces: Vec<(usize, usize)>,
}

impl Solid {
    /// The box `[min, max]`.
    pub(crate) fn aabb(min: Vec3, max: Vec3) -> Solid {
        let c = |x: bool, y: bool, z: bool| {
            Vec3::new(
                if x { max.x } else { min.x },
                if y { max.y } else { min.y },
                if z { max.z } else { min.z },
            )
        };
        let mut solid = Solid::default();
        // Per axis, the face at min and the one at max (winding does not matter).
        for axis in 0..3 {
            for high in [false, true] {
                let corner = |u: bool, v: bool| match axis {
                    0 => c(high, u, v),
                    1 => c(u, high, v),
                    _ => c(u, v, high),
                };
                solid.push_face(&[
                    corner(false, false),
                    corner(true, false),
                    corner(true, true),
                    corner(false, true),
                ]);
            }
        }
        solid
    }

    /// The convex polygon `points` (in order) as a one-face solid.
    pub(crate) fn polygon(points: &[Vec3]) -> Solid {
        let mut solid = Solid::default();
        solid.push_face(points);
        solid
    }

    fn push_face(&mut self, face: &[Vec3]) {
        if face.len() >= 3 {
            self.faces.push((self.points.len(), face.len()));
            self.points.extend_from_slice(face);
        }
    }

    /// The vertices of all faces (each shared vertex once per face).
    pub(crate) fn points(&self) -> &[Vec3] {
        &self.points
    }

    /// Whether nothing is left.
    pub(crate) fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// Cuts away the part where `dot(q, (x, 1)) < 0`.
    pub(crate) fn cut(&mut self, q: Vec4) {
        let dist = |p: Vec3| q.dot(p.extend(1.0));
        if self.points.iter().all(|p| dist(*p) >= 0.0) {
            return;
        }
        let mut out = Solid::default();
        let mut cap = Vec::new();
        let mut face = Vec::new();
        for &(start, len) in &self.faces {
            let f = &self.points[start..start + len];
            face.clear();
            for (i, &cur) in f.iter().enumerate() {
                let next = f[(i + 1) % len];
                let (dc, dn) = (dist(cur), dist(next));
                if dc >= 0.0 {
                    face.push(cur);
                    if dc == 0.0 {
                        cap.push(cur);
                    }
                }
                if (dc >= 0.0) != (dn >= 0.0) {
                    let x = cur + (next - cur) * (dc / (dc - dn));
                    face.push(x);
                    cap.push(x);
                }
            }
            out.push_face(&face);
        }
        if cap.len() >= 3 {
            order_around(&mut cap, q.truncate());
            out.push_face(&cap);
        }
        *self = out;
    }
}

/// Sorts points of a plane with normal `n` by angle around their centroid
/// (a pseudo-angle: monotone in the angle, no trigonometry).
fn order_around(points: &mut [Vec3], n: Vec3) {
    let c = points.iter().fold(Vec3::ZERO, |a, p| a + *p) / points.len() as f32;
    let helper = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vec3::X
    } else if n.y.abs() <= n.z.abs() {
        Vec3::Y
    } else {
        Vec3::Z
    };
    let e1 = n.cross(helper);
    let e2 = n.cross(e1);
    let key = |p: &Vec3| {
        let (x, y) = ((*p - c).dot(e1), (*p - c).dot(e2));
        let s = x.abs() + y.abs();
        if !(s > 0.0) {
            return 0.0;
        }
        // In [0, 4): 1 - x / s on the upper half, 3 + x / s on the lower.
        if y >= 0.0 { 1.0 - x / s } else { 3.0 + x / s }
    };
    points.sort_by(|a, b| key(a).total_cmp(&key(b)));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cut_box_keeps_its_part() {
        // The unit cube cut by x <= 0.5 (q = (-1, 0, 0, 0.5)): its vertices
        // lie in x in [0, 0.5], and the cap is the square x = 0.5.
        let mut s = Solid::aabb(Vec3::ZERO, Vec3::ONE);
        s.cut(Vec4::new(-1.0, 0.0, 0.0, 0.5));
        assert!(s.points().iter().all(|p| p.x <= 0.5 + 1e-6));
        assert!(
            s.points()
                .iter()
                .any(|p| (*p - Vec3::new(0.5, 1.0, 1.0)).length() < 1e-6)
        );
        // Cutting again by x >= 0.75 leaves nothing.
        s.cut(Vec4::new(1.0, 0.0, 0.0, -0.75));
        assert!(s.is_empty());
    }

    #[test]
    fn a_cut_polygon_has_no_cap() {
        let mut s = Solid::polygon(&[
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 2.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ]);
        s.cut(Vec4::new(-1.0, 0.0, 0.0, 1.0));
        // The square x <= 1: one face of 4 vertices.
        assert_eq!(s.points().len(), 4);
        assert!(s.points().iter().all(|p| p.x <= 1.0));
    }
}
