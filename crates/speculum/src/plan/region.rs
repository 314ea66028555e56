//! Convex pixel-space regions: intersection, area, and pixel-centre counts.
//!
//! ```text
//! polygons are convex, in pixel coordinates (top-left origin, y down), either winding
//! clip_convex(a, b)       Sutherland-Hodgman: a clipped by each edge of b
//! pixel centres           (x + 0.5, y + 0.5) for integer x, y, counted row by row
//! eroded(a, m)            the points at least m(i) inside the line of every edge i of a
//! grown(a, m)             a + [-m, m]^2 (Minkowski sum; contains a + disc of radius m)
//! subtract_convex(a, b)   a minus b as convex pieces: for each edge of b in turn, the part of
//!                         what is left of a outside that edge, then what is inside it goes on
//! ```

use alloc::vec;
use alloc::vec::Vec;

use crate::glam::Vec2;

use crate::convex_hull;
use crate::math::{ceil, floor};

/// Twice the signed area (positive for counter-clockwise in a y-up frame,
/// i.e. clockwise on screen).
fn signed_area2(poly: &[Vec2]) -> f32 {
    let mut a = 0.0;
    for (i, p) in poly.iter().enumerate() {
        let q = poly[(i + 1) % poly.len()];
        a += p.x * q.y - q.x * p.y;
    }
    a
}

/// The area of a polygon in square pixels.
///
/// ```
/// use speculum::plan::polygon_area;
/// use speculum::glam::Vec2;
/// let square = [Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0)];
/// assert_eq!(polygon_area(&square), 4.0);
/// ```
pub fn polygon_area(poly: &[Vec2]) -> f32 {
    if poly.len() < 3 {
        return 0.0;
    }
    0.5 * signed_area2(poly).abs()
}

/// The intersection of two convex polygons (either winding); empty when
/// they do not overlap (or either has fewer than 3 vertices).
///
/// ```
/// use speculum::plan::{clip_convex, polygon_area};
/// use speculum::glam::Vec2;
/// let a = [Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0)];
/// let b = [Vec2::new(1.0, 1.0), Vec2::new(3.0, 1.0), Vec2::new(3.0, 3.0), Vec2::new(1.0, 3.0)];
/// assert_eq!(polygon_area(&clip_convex(&a, &b)), 1.0);
/// ```
pub fn clip_convex(subject: &[Vec2], clip: &[Vec2]) -> Vec<Vec2> {
    if subject.len() < 3 || clip.len() < 3 {
        return Vec::new();
    }
    let orientation = if signed_area2(clip) >= 0.0 { 1.0 } else { -1.0 };
    let mut out: Vec<Vec2> = subject.to_vec();
    let mut next = Vec::with_capacity(subject.len() + clip.len());
    for (i, a) in clip.iter().enumerate() {
        let b = clip[(i + 1) % clip.len()];
        let e = b - *a;
        let side = |p: Vec2| orientation * e.perp_dot(p - *a);
        next.clear();
        for (j, &cur) in out.iter().enumerate() {
            let nxt = out[(j + 1) % out.len()];
            let (dc, dn) = (side(cur), side(nxt));
            if dc >= 0.0 {
                next.push(cur);
            }
            if (dc >= 0.0) != (dn >= 0.0) {
                let t = dc / (dc - dn);
                next.push(cur + (nxt - cur) * t);
            }
        }
        core::mem::swap(&mut out, &mut next);
        if out.len() < 3 {
            return Vec::new();
        }
    }
    if polygon_area(&out) > 0.0 {
        out
    } else {
        Vec::new()
    }
}

/// The part of the polygon where `dot(normal, p) >= offset` (one
/// Sutherland-Hodgman step; a convex polygon stays convex).
pub(crate) fn clip_half_plane(poly: &[Vec2], normal: Vec2, offset: f32) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (i, &cur) in poly.iter().enumerate() {
        let next = poly[(i + 1) % poly.len()];
        let (dc, dn) = (normal.dot(cur) - offset, normal.dot(next) - offset);
        if dc >= 0.0 {
            out.push(cur);
        }
        if (dc >= 0.0) != (dn >= 0.0) {
            out.push(cur + (next - cur) * (dc / (dc - dn)));
        }
    }
    out
}

/// For each edge `i` of the convex polygon (from vertex `i` to `i + 1`), the
/// inward normal (unit length) and the offset of the edge's line along it:
/// inside is `dot(n, p) >= offset`. Zero-length edges are skipped.
fn inward_edges(poly: &[Vec2]) -> impl Iterator<Item = (usize, Vec2, f32)> + '_ {
    let orientation = if signed_area2(poly) >= 0.0 { 1.0 } else { -1.0 };
    (0..poly.len()).filter_map(move |i| {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let e = b - a;
        let n = Vec2::new(-e.y, e.x) * orientation;
        let len = n.length();
        (len > 0.0).then(|| {
            let n = n / len;
            (i, n, n.dot(a))
        })
    })
}

/// The convex polygon shrunk edge by edge: the points at least
/// `margin(i)` inside the line of each edge `i` (from vertex `i` to
/// `i + 1`). With one margin for all edges, exactly the points whose disc
/// of that radius lies inside. Empty when nothing is left.
pub(crate) fn eroded(poly: &[Vec2], margin: impl Fn(usize) -> f32) -> Vec<Vec2> {
    if poly.len() < 3 {
        return Vec::new();
    }
    let mut out = poly.to_vec();
    for (i, n, offset) in inward_edges(poly) {
        out = clip_half_plane(&out, n, offset + margin(i));
        if out.len() < 3 {
            return Vec::new();
        }
    }
    if polygon_area(&out) > 0.0 {
        out
    } else {
        Vec::new()
    }
}

/// The Minkowski sum of the convex polygon and the square `[-margin,
/// margin]^2`: it contains every point within `margin` of the polygon.
pub(crate) fn grown(poly: &[Vec2], margin: f32) -> Vec<Vec2> {
    let mut corners = Vec::with_capacity(4 * poly.len());
    for v in poly {
        for d in [
            Vec2::new(-margin, -margin),
            Vec2::new(margin, -margin),
            Vec2::new(margin, margin),
            Vec2::new(-margin, margin),
        ] {
            corners.push(*v + d);
        }
    }
    convex_hull(&corners, 0.0)
        .into_iter()
        .map(|i| corners[i])
        .collect()
}

/// Appends to `out` the convex pieces of `subject` that lie outside the
/// convex `hole` and pass `keep` (pieces share boundaries, which belong to
/// both). Together with `subject` inside `hole` they make up `subject`.
pub(crate) fn subtract_convex(
    subject: &[Vec2],
    hole: &[Vec2],
    out: &mut Vec<Vec<Vec2>>,
    keep: impl Fn(&[Vec2]) -> bool,
) {
    let bounds = |p: &[Vec2]| {
        p.iter().fold(
            (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        )
    };
    let ((slo, shi), (hlo, hhi)) = (bounds(subject), bounds(hole));
    if hole.len() < 3 || slo.x > hhi.x || slo.y > hhi.y || hlo.x > shi.x || hlo.y > shi.y {
        if keep(subject) {
            out.push(subject.to_vec());
        }
        return;
    }
    let mut rest = subject.to_vec();
    for (_, n, offset) in inward_edges(hole) {
        let outside = clip_half_plane(&rest, -n, -offset);
        if outside.len() >= 3 && keep(&outside) {
            out.push(outside);
        }
        rest = clip_half_plane(&rest, n, offset);
        if rest.len() < 3 {
            return;
        }
    }
}

/// Whether the convex polygon contains `p` (boundary included).
pub(crate) fn contains(poly: &[Vec2], p: Vec2) -> bool {
    if poly.len() < 3 {
        return false;
    }
    let orientation = if signed_area2(poly) >= 0.0 { 1.0 } else { -1.0 };
    poly.iter().enumerate().all(|(i, a)| {
        let b = poly[(i + 1) % poly.len()];
        orientation * (b - *a).perp_dot(p - *a) >= 0.0
    })
}

/// The number of pixel centres `(x + 0.5, y + 0.5)` inside the convex
/// polygon (boundary included), stopping early once `limit` is reached.
///
/// ```
/// use speculum::plan::pixel_centers_covered;
/// use speculum::glam::Vec2;
/// // A 2 x 3 rectangle on the pixel grid covers 6 centres; a sliver between
/// // two centre rows covers none.
/// let rect = [Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(2.0, 3.0), Vec2::new(0.0, 3.0)];
/// assert_eq!(pixel_centers_covered(&rect, u64::MAX), 6);
/// let sliver = [Vec2::new(0.0, 0.6), Vec2::new(9.0, 0.6), Vec2::new(9.0, 1.4), Vec2::new(0.0, 1.4)];
/// assert_eq!(pixel_centers_covered(&sliver, u64::MAX), 0);
/// ```
pub fn pixel_centers_covered(poly: &[Vec2], limit: u64) -> u64 {
    if poly.len() < 3 || poly.iter().any(|p| !p.is_finite()) {
        return 0;
    }
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for p in poly {
        lo = lo.min(p.y);
        hi = hi.max(p.y);
    }
    // Rows whose centre y = row + 0.5 lies in [lo, hi].
    let first = ceil(lo - 0.5).max(-1.0e7);
    let last = floor(hi - 0.5).min(1.0e7);
    if !(last >= first) {
        return 0;
    }
    let rows = (last - first) as usize + 1;
    if rows > MAX_SPAN_ROWS {
        return count_row_by_row(poly, first, last, limit);
    }
    // Edge by edge: each edge meets the rows of its own height only, so a
    // convex polygon costs about two edge evaluations a row instead of one
    // per edge. The rows tried are one wider each side than the edge's
    // (the rounding of `y - 0.5`); the test of `crossing` decides, as row
    // by row, and the minimum and maximum do not depend on the order.
    let mut spans = vec![(f32::INFINITY, f32::NEG_INFINITY); rows];
    for (i, a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let (elo, ehi) = (a.y.min(b.y), a.y.max(b.y));
        let mut row = (ceil_exact(elo - 0.5) - 1.0).max(first);
        let end = (floor_exact(ehi - 0.5) + 1.0).min(last);
        while row <= end {
            if let Some((x0, x1)) = crossing(*a, b, row + 0.5) {
                let span = &mut spans[(row - first) as usize];
                span.0 = span.0.min(x0);
                span.1 = span.1.max(x1);
            }
            row += 1.0;
        }
    }
    let mut count = 0u64;
    for &(x0, x1) in &spans {
        if add_row(&mut count, x0, x1, limit) {
            return count;
        }
    }
    count
}

/// Adds the centres of the row `[x0, x1]` to `count`; whether the count
/// has reached `limit` (checked only when the row holds a centre).
fn add_row(count: &mut u64, x0: f32, x1: f32, limit: u64) -> bool {
    let n = centers_between(x0, x1);
    if n == 0 {
        return false;
    }
    *count = count.saturating_add(n);
    *count >= limit
}

/// Above this many rows (polygons far beyond any viewport), the count
/// goes row by row and keeps no spans.
const MAX_SPAN_ROWS: usize = 1 << 14;

/// Where the edge from `a` to `b` meets the row at height `y`, as an
/// interval (both ends, for a horizontal edge in that row); `None` when it
/// does not reach it.
fn crossing(a: Vec2, b: Vec2, y: f32) -> Option<(f32, f32)> {
    let (ya, yb) = (a.y, b.y);
    if !((ya <= y && y <= yb) || (yb <= y && y <= ya)) {
        return None;
    }
    Some(if ya == yb {
        (a.x.min(b.x), a.x.max(b.x))
    } else {
        let x = a.x + (b.x - a.x) * (y - ya) / (yb - ya);
        (x, x)
    })
}

/// The pixel centres `c + 0.5` of one row with `x0 <= c + 0.5 <= x1`.
fn centers_between(x0: f32, x1: f32) -> u64 {
    if !(x1 >= x0) {
        return 0;
    }
    let c0 = ceil_exact(x0 - 0.5);
    let c1 = floor_exact(x1 - 0.5);
    if c1 >= c0 {
        // Saturating: a polygon far beyond any viewport can span more
        // centres than a u64 counts.
        ((c1 - c0) as u64).saturating_add(1)
    } else {
        0
    }
}

/// [`pixel_centers_covered`] one row at a time over every edge, for the
/// rows `first..=last`: the definition the span count above follows.
fn count_row_by_row(poly: &[Vec2], first: f32, last: f32, limit: u64) -> u64 {
    let mut count = 0u64;
    let mut row = first;
    while row <= last {
        let y = row + 0.5;
        let (mut x0, mut x1) = (f32::INFINITY, f32::NEG_INFINITY);
        for (i, a) in poly.iter().enumerate() {
            if let Some((lo, hi)) = crossing(*a, poly[(i + 1) % poly.len()], y) {
                x0 = x0.min(lo);
                x1 = x1.max(hi);
            }
        }
        if add_row(&mut count, x0, x1, limit) {
            return count;
        }
        row += 1.0;
    }
    count
}

/// `floor(v)` for every finite `v` without a library call (which `floor`
/// is without SSE4.1): values of 2^23 and more are integers already. The
/// sign of a zero result may differ, which no count sees.
fn floor_exact(v: f32) -> f32 {
    if !(v.abs() < 8_388_608.0) {
        return v;
    }
    let t = v as i32 as f32;
    if t > v { t - 1.0 } else { t }
}

/// `ceil(v)` as [`floor_exact`] makes `floor(v)`.
fn ceil_exact(v: f32) -> f32 {
    if !(v.abs() < 8_388_608.0) {
        return v;
    }
    let t = v as i32 as f32;
    if t < v { t + 1.0 } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The span count is the row-by-row count, exactly: random convex
        /// polygons (hulls of random points, some on the pixel grid).
        #[test]
        fn spans_count_what_rows_count(
            points in proptest::collection::vec((-40.0f32..140.0, -40.0f32..140.0), 3..12),
            grid in any::<bool>(),
            limit in prop_oneof![Just(u64::MAX), 0u64..500],
        ) {
            let points: Vec<Vec2> = points
                .into_iter()
                .map(|(x, y)| {
                    let p = Vec2::new(x, y);
                    if grid { (p * 2.0).round() * 0.5 } else { p }
                })
                .collect();
            let hull: Vec<Vec2> = convex_hull(&points, 0.0).into_iter().map(|i| points[i]).collect();
            let (lo, hi) = hull.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), p| (l.min(p.y), h.max(p.y)));
            let (first, last) = (ceil(lo - 0.5), floor(hi - 0.5));
            let expected = if hull.len() < 3 || !(last >= first) {
                0
            } else {
                count_row_by_row(&hull, first, last, limit)
            };
            prop_assert_eq!(pixel_centers_covered(&hull, limit), expected);
        }

        #[test]
        fn exact_floor_and_ceil(v in prop_oneof![-1.0e9f32..1.0e9, -4.0f32..4.0, (-20i32..20).prop_map(|i| i as f32 * 0.5)]) {
            prop_assert_eq!(floor_exact(v), v.floor());
            prop_assert_eq!(ceil_exact(v), v.ceil());
        }
    }
}
