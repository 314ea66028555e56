//! [`Footprint`]: the outline an object or mirror leaves on the ground plane.
//!
//! ```text
//! box     the convex hull of its 8 projected corners (a rectangle for an axis view)
//! sphere  a circle of the sphere's radius around its projected centre
//! mesh    the convex hull of its projected triangle vertices
//! mirror  the convex hull of its projected vertices; a segment when seen edge-on
//! ```

use speculum_scene::glam::{Vec2, Vec3};
use speculum_scene::{Shape, Triangle};

use crate::ViewAxis;

/// The outline of a shape on the ground plane, in ground coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum Footprint {
    /// A convex polygon, counter-clockwise in ground coordinates (u right, v up).
    Polygon(Vec<Vec2>),
    /// A circle.
    Circle {
        /// The centre.
        center: Vec2,
        /// The radius, world units.
        radius: f32,
    },
}

impl Footprint {
    /// The footprint of `shape` on `axis`'s ground plane, every world point
    /// first mapped by `map` (the identity, or a reflection for
    /// [`Mode::Scene`](crate::Mode::Scene)). A sphere stays a sphere under
    /// any rigid map, so only its centre is mapped.
    pub fn of_shape(shape: &Shape, axis: ViewAxis, map: impl Fn(Vec3) -> Vec3) -> Footprint {
        match shape {
            Shape::Box {
                center,
                half_extents,
            } => {
                let corners = (0..8).map(|i| {
                    let s = Vec3::new(
                        if i & 1 == 0 { -1.0 } else { 1.0 },
                        if i & 2 == 0 { -1.0 } else { 1.0 },
                        if i & 4 == 0 { -1.0 } else { 1.0 },
                    );
                    axis.ground(map(*center + s * *half_extents))
                });
                Footprint::Polygon(hull_of(corners.collect()))
            }
            Shape::Sphere { center, radius } => Footprint::Circle {
                center: axis.ground(map(*center)),
                radius: *radius,
            },
            Shape::Mesh(mesh) => {
                let points = mesh
                    .triangles
                    .iter()
                    .flat_map(|t: &Triangle| t.vertices)
                    .map(|v| axis.ground(map(v)))
                    .collect();
                Footprint::Polygon(hull_of(points))
            }
        }
    }

    /// Points whose bounding rectangle is the footprint's.
    pub fn extent_points(&self) -> Vec<Vec2> {
        match self {
            Footprint::Polygon(p) => p.clone(),
            Footprint::Circle { center, radius } => vec![
                *center - Vec2::splat(*radius),
                *center + Vec2::splat(*radius),
            ],
        }
    }
}

/// The convex hull of `points` (the core's [`speculum::convex_hull`]), as
/// points, counter-clockwise, without collinear or non-finite points.
pub(crate) fn hull_of(points: Vec<Vec2>) -> Vec<Vec2> {
    speculum::convex_hull(&points, 0.0)
        .into_iter()
        .map(|i| points[i])
        .collect()
}

/// Twice the signed area of a polygon (positive when counter-clockwise).
pub(crate) fn twice_area(poly: &[Vec2]) -> f32 {
    let n = poly.len();
    (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum()
}

/// The two points of `points` farthest apart.
pub(crate) fn farthest_pair(points: &[Vec2]) -> Option<[Vec2; 2]> {
    let mut best: Option<(f32, [Vec2; 2])> = None;
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            let d = a.distance_squared(*b);
            if best.is_none_or(|(bd, _)| d > bd) {
                best = Some((d, [*a, *b]));
            }
        }
    }
    best.map(|(_, pair)| pair)
}
