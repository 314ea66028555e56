//! The convex hull of points in a plane: the one hull every part of the
//! workspace uses (mirror outlines of meshes, the planner's screen regions
//! and silhouettes, the diagrams' footprints).
//!
//! ```text
//! order     by x, then y (f32::total_cmp); exact repeats dropped, the first kept
//! chains    Andrew's monotone chain: lower then upper, each point popped while
//!           turn(a, b, p) = (b - a) x (p - a) <= tolerance
//! result    indices into the points, counter-clockwise in a y-up frame, no repeat;
//!           fewer than 3 when the finite points are fewer than 3 or all on a line
//! ```
//!
//! `tolerance` is a cross product (a length squared): `0.0` drops exactly
//! the collinear points, a positive value also drops points that bulge out
//! by less than `tolerance / |p - a|` from the line of their neighbours.

use alloc::vec::Vec;

use crate::glam::Vec2;

/// The convex hull of `points`, as indices into them, counter-clockwise in
/// a y-up frame (see the module docs for the order and `tolerance`).
/// Non-finite points are ignored.
///
/// ```
/// use speculum::{convex_hull, glam::Vec2};
/// // A square with a point inside, one on an edge and a repeated corner.
/// let points = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(1.0, 1.0),
///               Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0), Vec2::new(1.0, 0.0),
///               Vec2::new(2.0, 2.0)];
/// assert_eq!(convex_hull(&points, 0.0), [0, 1, 3, 4]);
/// // Collinear points have no hull of three.
/// assert_eq!(convex_hull(&[Vec2::ZERO, Vec2::ONE, Vec2::splat(2.0)], 0.0).len(), 2);
/// ```
pub fn convex_hull(points: &[Vec2], tolerance: f32) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        let (a, b) = (points[a], points[b]);
        a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y))
    });
    order.dedup_by(|a, b| points[*a] == points[*b]);
    if order.len() < 3 {
        return order;
    }
    let turn =
        |o: usize, a: usize, b: usize| (points[a] - points[o]).perp_dot(points[b] - points[o]);
    let mut hull: Vec<usize> = Vec::with_capacity(order.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let step = |v: usize, hull: &mut Vec<usize>| {
            while hull.len() >= start + 2
                && turn(hull[hull.len() - 2], hull[hull.len() - 1], v) <= tolerance
            {
                hull.pop();
            }
            hull.push(v);
        };
        if pass == 0 {
            order.iter().for_each(|&v| step(v, &mut hull));
        } else {
            order.iter().rev().for_each(|&v| step(v, &mut hull));
        }
        // The last point of each chain is the first of the other.
        hull.pop();
    }
    hull
}
