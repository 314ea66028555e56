//! The mirror-polygon check of the validator: planar, strictly convex, one
//! consistent winding. Computed in `f64`, independently of the core crate.
//!
//! ```text
//! c     = average of the vertices
//! size  = max |v_i - c|                     (the polygon's radius)
//! N     = Newell normal, n = N / |N|        (|N| = 2 * area)
//! planar:  |dot(v_i - c, n)| <= PLANARITY_TOLERANCE * size        for every i
//! convex:  turn_k = dot(cross(v_k - v_{k-1}, v_{k+1} - v_k), n)
//!          turn_k / (|v_k - v_{k-1}| |v_{k+1} - v_k|) > CONVEXITY_TOLERANCE   for every k
//!          (the sine of every turn is positive: no reflex, straight or
//!          reversed corner), and every vertex lies strictly left of every
//!          edge it is not on, by more than CONVEXITY_TOLERANCE * size
//!          (the polygon winds around once: no star shapes)
//! ```

use crate::glam::{DVec3, Vec3};

/// Largest distance of a mirror-polygon vertex from the polygon's plane,
/// relative to the polygon's size (the largest vertex distance from the
/// centroid).
pub const PLANARITY_TOLERANCE: f64 = 1e-4;

/// Smallest sine of a corner's turning angle (and smallest relative distance
/// of a vertex from another edge's line) for a polygon to count as strictly
/// convex.
pub const CONVEXITY_TOLERANCE: f64 = 1e-6;

/// Why a polygon is not a valid mirror.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum PolygonProblem {
    TooFewVertices(usize),
    Degenerate,
    NonPlanar {
        index: usize,
        distance: f64,
        size: f64,
    },
    NonConvex {
        index: usize,
    },
    SelfIntersecting {
        index: usize,
    },
}

impl PolygonProblem {
    /// The message and, where one vertex is to blame, its index.
    pub(crate) fn describe(&self) -> (Option<usize>, String) {
        match self {
            PolygonProblem::TooFewVertices(n) => (None, format!("a polygon needs at least 3 vertices, got {n}")),
            PolygonProblem::Degenerate => (
                None,
                "the polygon has (almost) no area: its vertices coincide or lie on one line".to_owned(),
            ),
            PolygonProblem::NonPlanar { index, distance, size } => (
                Some(*index),
                format!(
                    "the polygon is not planar: this vertex is {distance:.3e} from the polygon's plane \
                     (allowed: {PLANARITY_TOLERANCE:e} x the polygon's size {size:.3e})"
                ),
            ),
            PolygonProblem::NonConvex { index } => (
                Some(*index),
                "the polygon is not strictly convex here: this corner is straight or turns the other way \
                 than the polygon's counter-clockwise winding"
                    .to_owned(),
            ),
            PolygonProblem::SelfIntersecting { index } => (
                Some(*index),
                "the polygon is not convex: it winds around more than once (this vertex is not inside \
                 all of its edges)"
                    .to_owned(),
            ),
        }
    }
}

/// Checks a mirror polygon; returns its unit normal (the side from which the
/// vertices run counter-clockwise).
pub(crate) fn check_convex_polygon(vertices: &[Vec3]) -> Result<Vec3, PolygonProblem> {
    let n = vertices.len();
    if n < 3 {
        return Err(PolygonProblem::TooFewVertices(n));
    }
    let v: Vec<DVec3> = vertices.iter().map(|p| p.as_dvec3()).collect();
    let c = v.iter().copied().sum::<DVec3>() / n as f64;
    let size = v.iter().map(|p| (*p - c).length()).fold(0.0, f64::max);
    if !(size.is_finite() && size > 0.0) {
        return Err(PolygonProblem::Degenerate);
    }
    // Newell's method, relative to the centroid for precision.
    let mut newell = DVec3::ZERO;
    for i in 0..n {
        let a = v[i] - c;
        let b = v[(i + 1) % n] - c;
        newell += a.cross(b);
    }
    let area2 = newell.length();
    if !area2.is_finite() || area2 <= CONVEXITY_TOLERANCE * size * size {
        return Err(PolygonProblem::Degenerate);
    }
    let normal = newell / area2;
    for (index, p) in v.iter().enumerate() {
        let distance = (*p - c).dot(normal).abs();
        if distance > PLANARITY_TOLERANCE * size {
            return Err(PolygonProblem::NonPlanar {
                index,
                distance,
                size,
            });
        }
    }
    for k in 0..n {
        let prev = v[(k + n - 1) % n];
        let next = v[(k + 1) % n];
        let e0 = v[k] - prev;
        let e1 = next - v[k];
        let lengths = e0.length() * e1.length();
        let turn = e0.cross(e1).dot(normal);
        if !(lengths > 0.0 && turn / lengths > CONVEXITY_TOLERANCE) {
            return Err(PolygonProblem::NonConvex { index: k });
        }
    }
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        let e = b - a;
        let len = e.length();
        for (j, p) in v.iter().enumerate() {
            if j == i || j == (i + 1) % n {
                continue;
            }
            let left = e.cross(*p - a).dot(normal) / len;
            if left.is_nan() || left <= CONVEXITY_TOLERANCE * size {
                return Err(PolygonProblem::SelfIntersecting { index: j });
            }
        }
    }
    Ok(normal.as_vec3())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<Vec3> {
        vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn ccw_square_faces_plus_z_and_cw_faces_minus_z() {
        // Counter-clockwise seen from +z: the normal is +z.
        assert_eq!(check_convex_polygon(&square()), Ok(Vec3::Z));
        let mut cw = square();
        cw.reverse();
        assert_eq!(check_convex_polygon(&cw), Ok(Vec3::NEG_Z));
    }

    #[test]
    fn reflex_corner_is_reported_at_its_vertex() {
        // Push vertex 2 inside: (0.4, 0.4) makes the corner at 2 turn clockwise.
        let mut p = square();
        p[2] = Vec3::new(0.4, 0.4, 0.0);
        assert_eq!(
            check_convex_polygon(&p),
            Err(PolygonProblem::NonConvex { index: 2 })
        );
    }

    #[test]
    fn collinear_vertex_is_not_strictly_convex() {
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.5, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        ];
        assert_eq!(
            check_convex_polygon(&p),
            Err(PolygonProblem::NonConvex { index: 1 })
        );
    }

    #[test]
    fn lifted_vertex_is_non_planar() {
        // size = |(1,1,0.1)-(0.5,0.5,0.025)| ~ 0.71; 0.1 off is far above 1e-4 * size.
        let mut p = square();
        p[2].z = 0.1;
        assert!(matches!(
            check_convex_polygon(&p),
            Err(PolygonProblem::NonPlanar { .. })
        ));
        // 1e-6 off is within the tolerance.
        let mut q = square();
        q[2].z = 1e-6;
        assert!(check_convex_polygon(&q).is_ok());
    }

    #[test]
    fn pentagram_winds_twice() {
        // Every turn of a pentagram is a left turn, but it winds around twice.
        let p: Vec<Vec3> = (0..5)
            .map(|i| {
                let a = (i * 2) as f32 * core::f32::consts::TAU / 5.0;
                Vec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        assert!(matches!(
            check_convex_polygon(&p),
            Err(PolygonProblem::SelfIntersecting { .. })
        ));
    }

    #[test]
    fn degenerate_inputs() {
        assert_eq!(
            check_convex_polygon(&square()[..2]),
            Err(PolygonProblem::TooFewVertices(2))
        );
        assert_eq!(
            check_convex_polygon(&[Vec3::ONE; 4]),
            Err(PolygonProblem::Degenerate)
        );
        let line = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        assert_eq!(check_convex_polygon(&line), Err(PolygonProblem::Degenerate));
    }
}
