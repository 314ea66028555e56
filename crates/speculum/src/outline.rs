//! The outline of a flat, convex triangle mesh: the polygon a renderer's
//! mirror mesh (a quad, a subdivided plane, a fan) stands for.
//!
//! ```text
//! N        sum over triangles (a, b, c) of (b - a) x (c - a)   twice the signed area, along the
//!          front normal: the side from which the triangles run counter-clockwise
//! plane    through the centroid of the vertices the triangles use, normal N / |N|
//! outline  the convex hull of those vertices in that plane, counter-clockwise seen from
//!          the front, without vertices in the middle of an edge
//! accepted when every used vertex is in the plane (PLANARITY_TOLERANCE of the extent) and
//!          the triangles cover the hull once: |hull area - |N| / 2| <= COVERAGE_TOLERANCE
//!          of the hull area (a dent, a hole, a fold or a flipped triangle breaks that),
//!          plus the perimeter times the distance under which a point counts as on an edge
//! ```
//!
//! The outline is what [`crate::plan::Mirror::new`] takes: its vertices run
//! counter-clockwise seen from the reflecting side, and are the mesh's own
//! positions.

use alloc::vec::Vec;
use core::fmt;

use crate::glam::{Vec2, Vec3};

use crate::{CONVEXITY_TOLERANCE, MAX_POLYGON_VERTICES, PLANARITY_TOLERANCE, convex_hull};

/// How far the triangles' area may differ from their hull's, as a fraction
/// of the hull's area (f32 rounding of a large mesh's sums stays far below).
pub const COVERAGE_TOLERANCE: f32 = 1e-3;

/// Why a mesh has no convex outline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutlineError {
    /// The mesh has no triangle.
    NoTriangles,
    /// A triangle names a vertex the mesh does not have.
    IndexOutOfRange {
        /// The triangle.
        triangle: usize,
        /// The vertex index it names.
        index: u32,
    },
    /// A vertex a triangle uses is not finite.
    NonFinite {
        /// The vertex.
        index: usize,
    },
    /// The triangles have no area (or their windings cancel out).
    Degenerate,
    /// A vertex is off the mesh's plane.
    NonPlanar {
        /// The vertex.
        index: usize,
    },
    /// The triangles do not cover their convex hull exactly once: the mesh
    /// is not convex, has a hole, overlaps itself or has a triangle wound
    /// the other way.
    NotConvex,
    /// The outline has more than [`MAX_POLYGON_VERTICES`] corners.
    TooManyCorners {
        /// How many it has.
        corners: usize,
    },
}

impl fmt::Display for OutlineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            OutlineError::NoTriangles => f.write_str("the mesh has no triangles"),
            OutlineError::IndexOutOfRange { triangle, index } => write!(
                f,
                "triangle {triangle} names vertex {index}, which the mesh does not have"
            ),
            OutlineError::NonFinite { index } => write!(f, "vertex {index} is not finite"),
            OutlineError::Degenerate => f.write_str("the triangles have no area"),
            OutlineError::NonPlanar { index } => {
                write!(f, "vertex {index} is not in the plane of the mesh")
            }
            OutlineError::NotConvex => f.write_str(
                "the triangles do not cover a convex polygon exactly once (a dent, a hole, an \
                 overlap or a triangle wound the other way)",
            ),
            OutlineError::TooManyCorners { corners } => write!(
                f,
                "the outline has {corners} corners, more than {MAX_POLYGON_VERTICES}"
            ),
        }
    }
}

impl core::error::Error for OutlineError {}

/// The convex outline of a flat triangle mesh, counter-clockwise seen from
/// the side from which its triangles run counter-clockwise; see the module
/// docs. `positions` may hold vertices no triangle uses (they are ignored).
///
/// ```
/// use speculum::{mesh_outline, glam::Vec3};
/// // A unit quad in the plane y = 0 made of two triangles facing +y, with
/// // an unused vertex.
/// let positions = [
///     Vec3::new(-1.0, 0.0, -1.0), Vec3::new(-1.0, 0.0, 1.0),
///     Vec3::new(1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, -1.0), Vec3::splat(9.0),
/// ];
/// let outline = mesh_outline(&positions, &[[0, 1, 2], [0, 2, 3]]).unwrap();
/// assert_eq!(outline.len(), 4);
/// let plane = speculum::convex_polygon_plane(&outline).unwrap();
/// assert!((plane.normal - Vec3::Y).length() < 1e-6);
/// // An L of three quads is not convex.
/// let l = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, -1.0), Vec3::NEG_Z,
///          Vec3::new(2.0, 0.0, 0.0), Vec3::new(2.0, 0.0, -1.0),
///          Vec3::new(0.0, 0.0, -2.0), Vec3::new(1.0, 0.0, -2.0)];
/// let tris = [[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2], [3, 2, 7], [3, 7, 6]];
/// assert_eq!(mesh_outline(&l, &tris), Err(speculum::OutlineError::NotConvex));
/// ```
///
/// # Errors
///
/// See [`OutlineError`].
pub fn mesh_outline(positions: &[Vec3], triangles: &[[u32; 3]]) -> Result<Vec<Vec3>, OutlineError> {
    if triangles.is_empty() {
        return Err(OutlineError::NoTriangles);
    }
    let mut used = alloc::vec![false; positions.len()];
    let mut twice_area = Vec3::ZERO;
    for (t, tri) in triangles.iter().enumerate() {
        let mut v = [Vec3::ZERO; 3];
        for (k, &index) in tri.iter().enumerate() {
            let p = positions
                .get(index as usize)
                .copied()
                .ok_or(OutlineError::IndexOutOfRange { triangle: t, index })?;
            if !p.is_finite() {
                return Err(OutlineError::NonFinite {
                    index: index as usize,
                });
            }
            used[index as usize] = true;
            v[k] = p;
        }
        twice_area += (v[1] - v[0]).cross(v[2] - v[0]);
    }
    let indices: Vec<usize> = (0..positions.len()).filter(|&i| used[i]).collect();
    let count = indices.len() as f32;
    let centroid = indices.iter().fold(Vec3::ZERO, |a, &i| a + positions[i]) / count;
    let extent = indices
        .iter()
        .map(|&i| (positions[i] - centroid).length())
        .fold(0.0f32, f32::max);
    let normal = twice_area.try_normalize().ok_or(OutlineError::Degenerate)?;
    if !(extent > 0.0 && extent.is_finite()) {
        return Err(OutlineError::Degenerate);
    }
    // As convex_polygon_plane: the tolerance also allows for the rounding of
    // coordinates far from the origin.
    let magnitude = indices
        .iter()
        .map(|&i| positions[i].abs().max_element())
        .fold(0.0f32, f32::max);
    let noise = 16.0 * f32::EPSILON * magnitude;
    let planarity = (PLANARITY_TOLERANCE * extent).max(noise);
    // The vertex farthest from the plane is the one to name.
    let off = |i: usize| (positions[i] - centroid).dot(normal).abs();
    if let Some(&index) = indices.iter().max_by(|&&a, &&b| off(a).total_cmp(&off(b)))
        && !(off(index) <= planarity)
    {
        return Err(OutlineError::NonPlanar { index });
    }
    // A right-handed basis of the plane (u x v = normal), so that
    // counter-clockwise in (u, v) is counter-clockwise seen from the front.
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    let flat: Vec<(Vec2, usize)> = indices
        .iter()
        .map(|&i| {
            let d = positions[i] - centroid;
            (Vec2::new(d.dot(u), d.dot(v)), i)
        })
        .collect();
    // Corners closer than CONVEXITY_TOLERANCE of the extent (or two ulps of
    // the coordinates) to the line of their neighbours are points on an
    // edge, a subdivided plane's; leaving them out moves the outline by at
    // most that much, its area by at most that times the perimeter.
    let on_edge = (2.0 * f32::EPSILON * magnitude).max(CONVEXITY_TOLERANCE * extent);
    let corners: Vec<Vec2> = flat.iter().map(|&(p, _)| p).collect();
    let hull: Vec<(Vec2, usize)> = convex_hull(&corners, on_edge * extent)
        .into_iter()
        .map(|k| flat[k])
        .collect();
    let hull_area = twice_polygon_area(&hull) / 2.0;
    let mesh_area = twice_area.length() / 2.0;
    let perimeter: f32 = (0..hull.len())
        .map(|i| (hull[(i + 1) % hull.len()].0 - hull[i].0).length())
        .sum();
    if !((hull_area - mesh_area).abs() <= COVERAGE_TOLERANCE * hull_area + on_edge * perimeter) {
        return Err(OutlineError::NotConvex);
    }
    if hull.len() > MAX_POLYGON_VERTICES {
        return Err(OutlineError::TooManyCorners {
            corners: hull.len(),
        });
    }
    Ok(hull.iter().map(|&(_, i)| positions[i]).collect())
}

fn twice_polygon_area(polygon: &[(Vec2, usize)]) -> f32 {
    let k = polygon.len();
    (0..k)
        .map(|i| polygon[i].0.perp_dot(polygon[(i + 1) % k].0))
        .sum()
}
