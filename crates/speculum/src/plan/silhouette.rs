//! The silhouette of a convex solid in a pass's pixels, shrunk to what it
//! surely hides.
//!
//! ```text
//! c = M (x, 1)      M = projection * view of the pass (clip space)
//! pixel             ((c.x / c.w + 1) / 2 * width, (1 - c.y / c.w) / 2 * height)   top-left origin
//! silhouette(S)     convex hull of the pixels of S's vertices v, each edge moved inwards
//!                   by the larger error bound e(v, w) of its two ends
//! ```
//!
//! The projection of a convex set in front of the eye (`w > 0` at every
//! point) is the convex hull of its vertices' projections, and every ray
//! from the eye through a point inside it meets the solid. Moving each edge
//! in by a bound on the rounding of its ends keeps that true for the exact
//! rays although the projection is computed in `f32`.

use alloc::vec::Vec;

use crate::glam::{Mat4, Vec2, Vec3};

use super::region::eroded;
use super::solid::Solid;
use crate::convex_hull;

/// The pixels whose rays surely meet `solid`, given `error(v, w)`, a bound
/// in pixels on the rounding of vertex `v` at clip-space `w`: empty when a
/// vertex is at or behind the eye plane (`w <= 0`), when the solid is
/// degenerate on screen, or when the shrinking leaves nothing.
pub(crate) fn silhouette(
    solid: &Solid,
    view_proj: Mat4,
    size: Vec2,
    error: impl Fn(Vec3, f32) -> f32,
) -> Vec<Vec2> {
    let mut pixels = Vec::with_capacity(solid.points().len());
    let mut errors = Vec::with_capacity(solid.points().len());
    for p in solid.points() {
        let c = view_proj * p.extend(1.0);
        if !(c.w > 0.0) {
            return Vec::new();
        }
        let ndc = Vec2::new(c.x / c.w, c.y / c.w);
        pixels.push(Vec2::new(
            (ndc.x + 1.0) * 0.5 * size.x,
            (1.0 - ndc.y) * 0.5 * size.y,
        ));
        errors.push(error(*p, c.w));
    }
    if !pixels.iter().all(|p| p.is_finite()) {
        return Vec::new();
    }
    let hull = convex_hull(&pixels, 0.0);
    if hull.len() < 3 {
        return Vec::new();
    }
    let outline: Vec<Vec2> = hull.iter().map(|&i| pixels[i]).collect();
    let k = hull.len();
    eroded(&outline, |i| errors[hull[i]].max(errors[hull[(i + 1) % k]]))
}
