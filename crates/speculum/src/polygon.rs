//! Convex planar polygons: the shape of a mirror.
//!
//! ```text
//! vertices v_0 .. v_{k-1}, 3 <= k <= MAX_POLYGON_VERTICES
//! plane     Newell's normal, front side the one the vertices run counter-clockwise from
//! planar    |s(v_i)| <= max(PLANARITY_TOLERANCE * extent, noise)      for every vertex
//! convex    dot((v_{i+1} - v_i) x (v_j - v_i), n) / |v_{i+1} - v_i| >= -max(CONVEXITY_TOLERANCE * extent, noise)
//!           for every edge i and vertex j (every vertex on the inner side of every edge's line;
//!           this also rejects star polygons, whose turns all have one sign)
//! extent    the largest distance of a vertex from the centroid
//! noise     16 eps max|coordinate|: the rounding of the coordinates to f32
//! blame     PolygonError::vertex: the vertex an error is reported at (the same in
//!           the planner's messages and the scene validator's field paths)
//! ```
//!
//! The rectangle form of a mirror (the scene format's rule), counter-clockwise
//! seen from the side `normal` points to:
//!
//! ```text
//! n = normalize(normal)
//! u = normalize(up - n dot(up, n))          up, made orthogonal to n
//! r = cross(u, n)                           right: cross(r, u) = n
//! corners = [c - r hx - u hy, c + r hx - u hy, c + r hx + u hy, c - r hx + u hy]
//! ```

use core::fmt;

use crate::glam::{Vec2, Vec3};

use crate::Plane;

/// The most vertices a mirror polygon may have. It bounds the fixed-size
/// storage of [`PortalFrustum`](crate::PortalFrustum) and
/// [`scissor_rect`](crate::scissor_rect), which never allocate.
pub const MAX_POLYGON_VERTICES: usize = 16;

/// Relative planarity tolerance of [`convex_polygon_plane`].
pub const PLANARITY_TOLERANCE: f32 = 1e-4;

/// Relative convexity tolerance of [`convex_polygon_plane`] (collinear
/// vertices are accepted, inward dents are not).
pub const CONVEXITY_TOLERANCE: f32 = 1e-5;

/// Why a vertex list is not a mirror polygon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolygonError {
    /// Fewer than three vertices.
    TooFewVertices,
    /// More than [`MAX_POLYGON_VERTICES`].
    TooManyVertices,
    /// The vertex at this index has a non-finite coordinate.
    NonFinite {
        /// Index of the offending vertex.
        index: usize,
    },
    /// The polygon has (nearly) zero area.
    Degenerate,
    /// The vertex at this index lies off the polygon's plane.
    NonPlanar {
        /// Index of the offending vertex.
        index: usize,
    },
    /// The polygon is not convex: the vertex at `index` lies outside the
    /// edge from vertex `edge` to vertex `edge + 1` (indices mod the vertex
    /// count). Corners are checked first, so for a dent the corner that
    /// turns the wrong way is `vertex = edge + 1` (and `index = edge + 2`);
    /// when every corner turns the right way but the polygon winds round
    /// more than once (a star), `vertex = edge`.
    NonConvex {
        /// The vertex to blame ([`PolygonError::vertex`]): the corner that
        /// turns the wrong way, or for a star the first vertex of the edge.
        vertex: usize,
        /// Index of the first vertex of the edge.
        edge: usize,
        /// Index of the vertex on the wrong side.
        index: usize,
    },
}

impl PolygonError {
    /// The vertex the error is about, where there is one: the non-finite
    /// or off-plane vertex, or the convexity error's
    /// [`vertex`](PolygonError::NonConvex::vertex) (for a dent, the corner
    /// that turns the wrong way). The planner's messages and the scene
    /// validator's field paths (`mirrors[0].vertices[2]`) both name this one.
    ///
    /// ```
    /// use speculum::{convex_polygon_plane, glam::Vec3};
    /// // Vertex 2 lies inside the chord x + y = 2 of vertices 1 and 3: a dent at 2.
    /// let dented = [Vec3::new(0.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 1.0),
    ///               Vec3::new(0.8, 0.8, 1.0), Vec3::new(0.0, 2.0, 1.0)];
    /// let err = convex_polygon_plane(&dented).unwrap_err();
    /// assert_eq!(err.vertex(), Some(2));
    /// assert!(err.to_string().contains("vertex 2"), "{err}");
    /// ```
    pub fn vertex(&self) -> Option<usize> {
        match *self {
            PolygonError::NonFinite { index } | PolygonError::NonPlanar { index } => Some(index),
            PolygonError::NonConvex { vertex, .. } => Some(vertex),
            PolygonError::TooFewVertices
            | PolygonError::TooManyVertices
            | PolygonError::Degenerate => None,
        }
    }
}

impl fmt::Display for PolygonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            PolygonError::TooFewVertices => write!(f, "a polygon needs at least 3 vertices"),
            PolygonError::TooManyVertices => {
                write!(
                    f,
                    "a polygon may have at most {MAX_POLYGON_VERTICES} vertices"
                )
            }
            PolygonError::NonFinite { index } => write!(f, "vertex {index} is not finite"),
            PolygonError::Degenerate => write!(f, "the polygon has no area"),
            PolygonError::NonPlanar { index } => {
                write!(f, "vertex {index} is not in the polygon's plane")
            }
            PolygonError::NonConvex {
                vertex,
                edge,
                index,
            } if vertex != edge => write!(
                f,
                "the polygon is not convex: the corner at vertex {vertex} turns the wrong way \
                 (vertex {index} lies outside the edge from vertex {edge} to vertex {vertex})"
            ),
            PolygonError::NonConvex { edge, index, .. } => write!(
                f,
                "the polygon is not convex: it winds around more than once (vertex {index} lies \
                 outside the edge that starts at vertex {edge})"
            ),
        }
    }
}

impl core::error::Error for PolygonError {}

/// Checks that `vertices` form a convex planar polygon (see the module docs
/// for the tolerances) and returns its plane, front side the one from which
/// the vertices run counter-clockwise.
///
/// ```
/// use speculum::{convex_polygon_plane, PolygonError, glam::Vec3};
/// let wall = [Vec3::new(-2.0, 0.0, -3.0), Vec3::new(2.0, 0.0, -3.0),
///             Vec3::new(2.0, 2.5, -3.0), Vec3::new(-2.0, 2.5, -3.0)];
/// assert_eq!(convex_polygon_plane(&wall).unwrap().normal, Vec3::Z);
/// let dented = [Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 0.2, 0.0),
///               Vec3::new(2.0, 2.0, 0.0), Vec3::new(0.0, 2.0, 0.0)];
/// assert!(matches!(convex_polygon_plane(&dented), Err(PolygonError::NonConvex { .. })));
/// ```
pub fn convex_polygon_plane(vertices: &[Vec3]) -> Result<Plane, PolygonError> {
    if vertices.len() < 3 {
        return Err(PolygonError::TooFewVertices);
    }
    if vertices.len() > MAX_POLYGON_VERTICES {
        return Err(PolygonError::TooManyVertices);
    }
    if let Some(index) = vertices.iter().position(|v| !v.is_finite()) {
        return Err(PolygonError::NonFinite { index });
    }
    let plane = Plane::from_polygon(vertices).ok_or(PolygonError::Degenerate)?;
    let centroid = vertices.iter().fold(Vec3::ZERO, |a, v| a + *v) / vertices.len() as f32;
    let extent = vertices
        .iter()
        .map(|v| (*v - centroid).length())
        .fold(0.0f32, f32::max);
    if !(extent > 0.0) || !extent.is_finite() {
        return Err(PolygonError::Degenerate);
    }
    // Both tolerances also allow for the rounding of the coordinates to f32
    // (half an ulp of their magnitude), which dominates for a small mirror
    // far from the origin.
    let magnitude = vertices
        .iter()
        .map(|v| v.abs().max_element())
        .fold(0.0f32, f32::max);
    let noise = 16.0 * f32::EPSILON * magnitude;
    let planarity = (PLANARITY_TOLERANCE * extent).max(noise);
    if let Some(index) = vertices
        .iter()
        .position(|v| !(plane.signed_distance(*v).abs() <= planarity))
    {
        return Err(PolygonError::NonPlanar { index });
    }
    // Distances from each edge's line, so that a short edge is held to the
    // same standard as a long one.
    let convexity = (CONVEXITY_TOLERANCE * extent).max(noise);
    let k = vertices.len();
    let outside = |edge: usize, index: usize| {
        let a = vertices[edge];
        let e = vertices[(edge + 1) % k] - a;
        let length = e.length();
        // A repeated vertex makes no edge to be on the inner side of.
        length > noise && e.cross(vertices[index] - a).dot(plane.normal) / length < -convexity
    };
    // Corners first, so that a dent is reported where it is: the corner at
    // vertex `edge + 1` turns the wrong way when the next vertex lies
    // outside the edge leading into it.
    for edge in 0..k {
        let index = (edge + 2) % k;
        if outside(edge, index) {
            return Err(PolygonError::NonConvex {
                vertex: (edge + 1) % k,
                edge,
                index,
            });
        }
    }
    // Then every vertex against every edge: a star winds around more than
    // once with every corner turning the right way.
    for edge in 0..k {
        if let Some(index) = (0..k).find(|&index| outside(edge, index)) {
            return Err(PolygonError::NonConvex {
                vertex: edge,
                edge,
                index,
            });
        }
    }
    Ok(plane)
}

/// A rectangle in the scene format's rectangle form (see the module docs):
/// its centre, its orthonormal frame and its half sizes. Mirrors, portals
/// and water surfaces share it.
///
/// ```text
/// n = normalize(normal), u = normalize(up - n dot(up, n)), r = cross(u, n)
/// a point  center + a r + b u,  |a| <= half_size.x, |b| <= half_size.y
/// ```
///
/// ```
/// use speculum::{Rectangle, glam::{Vec2, Vec3}};
/// let wall = Rectangle::new(Vec3::new(0.0, 1.0, -3.0), Vec3::new(0.0, 0.0, 2.0),
///                           Vec3::new(0.0, 3.0, 0.0), Vec2::new(2.0, 1.0)).unwrap();
/// assert_eq!((wall.normal, wall.up, wall.right), (Vec3::Z, Vec3::Y, Vec3::X));
/// // `up` is made orthogonal to the normal.
/// let tilted = Rectangle::new(Vec3::ZERO, Vec3::Z, Vec3::new(0.0, 1.0, 1.0), Vec2::ONE).unwrap();
/// assert!(tilted.up.abs_diff_eq(Vec3::Y, 1e-6));
/// assert!(Rectangle::new(Vec3::ZERO, Vec3::Y, Vec3::Y, Vec2::ONE).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rectangle {
    /// The centre.
    pub center: Vec3,
    /// `cross(up, normal)`, unit length.
    pub right: Vec3,
    /// The up direction made orthogonal to the normal, unit length.
    pub up: Vec3,
    /// The unit normal of the front side.
    pub normal: Vec3,
    /// Half the width (along `right`) and half the height (along `up`).
    pub half_size: Vec2,
}

impl Rectangle {
    /// The rectangle at `center` facing `normal`, its up side towards `up`.
    /// `normal` and `up` may have any non-zero length; only their
    /// directions count (they are scaled by their largest component before
    /// normalising, so tiny and huge vectors work). `None` when `normal` is
    /// zero, `up` is zero or parallel to it, a half size is not positive, or
    /// anything is not finite (the corners included).
    pub fn new(center: Vec3, normal: Vec3, up: Vec3, half_size: Vec2) -> Option<Rectangle> {
        if !(center.is_finite() && half_size.is_finite() && half_size.min_element() > 0.0) {
            return None;
        }
        let n = direction(normal)?;
        let up = direction(up)?;
        let u = (up - n * up.dot(n)).try_normalize()?;
        let r = u.cross(n);
        let rectangle = Rectangle {
            center,
            right: r,
            up: u,
            normal: n,
            half_size,
        };
        rectangle
            .corners()
            .iter()
            .all(|c| c.is_finite())
            .then_some(rectangle)
    }

    /// The corners, counter-clockwise seen from the front:
    /// `[c - r hx - u hy, c + r hx - u hy, c + r hx + u hy, c - r hx + u hy]`.
    pub fn corners(&self) -> [Vec3; 4] {
        let (hx, hy) = (self.right * self.half_size.x, self.up * self.half_size.y);
        let center = self.center;
        [
            center - hx - hy,
            center + hx - hy,
            center + hx + hy,
            center - hx + hy,
        ]
    }

    /// The rectangle's plane, its front side (where `normal` points) positive.
    pub fn plane(&self) -> Plane {
        Plane {
            normal: self.normal,
            d: -self.normal.dot(self.center),
        }
    }
}

/// The corners of a rectangle (the scene format's rectangle form, see the
/// module docs), counter-clockwise seen from the side `normal` points to:
/// [`Rectangle::new`] then [`Rectangle::corners`]. `None` when `normal` is
/// zero, `up` is zero or parallel to it, a half size is not positive, or
/// anything is not finite.
///
/// ```
/// use speculum::{rectangle_corners, glam::{Vec2, Vec3}};
/// // A floor facing +y with "up" towards -z: right = cross(-z, +y) = +x.
/// let c = rectangle_corners(Vec3::ZERO, Vec3::Y, Vec3::NEG_Z, Vec2::new(2.0, 1.0)).unwrap();
/// assert_eq!(c, [Vec3::new(-2.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 1.0),
///                Vec3::new(2.0, 0.0, -1.0), Vec3::new(-2.0, 0.0, -1.0)]);
/// assert!(rectangle_corners(Vec3::ZERO, Vec3::Y, Vec3::Y, Vec2::ONE).is_none());
/// ```
pub fn rectangle_corners(
    center: Vec3,
    normal: Vec3,
    up: Vec3,
    half_size: Vec2,
) -> Option<[Vec3; 4]> {
    Rectangle::new(center, normal, up, half_size).map(|r| r.corners())
}

/// `v / |v|`, computed as `w / |w|` with `w = v / max|v_i|` so that neither
/// tiny nor huge finite vectors under- or overflow; `None` for zero or
/// non-finite `v`.
fn direction(v: Vec3) -> Option<Vec3> {
    let scale = v.abs().max_element();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    (v / scale).try_normalize()
}

/// A convex polygon of `vertex_count` vertices as triangles, a fan from
/// vertex 0, keeping the vertex order (counter-clockwise seen from the
/// front stays counter-clockwise). Nothing for fewer than 3 vertices.
///
/// ```text
/// [0, 1, 2], [0, 2, 3], ..., [0, k-2, k-1]        k = vertex_count
/// ```
///
/// ```
/// let fan: Vec<[u32; 3]> = speculum::polygon_fan(5).collect();
/// assert_eq!(fan, [[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
/// assert_eq!(speculum::polygon_fan(2).count(), 0);
/// ```
pub fn polygon_fan(vertex_count: usize) -> impl Iterator<Item = [u32; 3]> {
    let last = u32::try_from(vertex_count).unwrap_or(u32::MAX);
    (1..last.saturating_sub(1)).map(|i| [0, i, i + 1])
}
