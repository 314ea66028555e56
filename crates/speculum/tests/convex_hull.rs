//! The one convex hull (`speculum::convex_hull`) against a brute-force
//! definition of its edges, on points of a small integer grid (exact in
//! f32, so every cross product is exact and collinear means collinear).

use proptest::prelude::*;
use speculum::convex_hull;
use speculum::glam::Vec2;

/// `(b - a) x (q - a)`.
fn cross(a: Vec2, b: Vec2, q: Vec2) -> f32 {
    (b - a).perp_dot(q - a)
}

/// Whether `q` lies on the closed segment `[a, b]` (given collinear).
fn on_segment(a: Vec2, b: Vec2, q: Vec2) -> bool {
    (q - a).dot(q - b) <= 0.0
}

/// The hull's directed edges by definition: `a -> b` (distinct points) is a
/// counter-clockwise hull edge when every point is strictly left of it or on
/// the closed segment; collinear points inside an edge are not corners, so
/// the edges between them and the edge's ends fail the test (the far end
/// lies on the line but off the shorter segment).
fn brute_force_edges(points: &[Vec2]) -> Vec<(Vec2, Vec2)> {
    let mut edges = Vec::new();
    for &a in points {
        for &b in points {
            if a == b || edges.contains(&(a, b)) {
                continue;
            }
            let hull_edge = points.iter().all(|&q| {
                let c = cross(a, b, q);
                c > 0.0 || (c == 0.0 && on_segment(a, b, q))
            });
            if hull_edge {
                edges.push((a, b));
            }
        }
    }
    edges
}

fn grid_points() -> impl Strategy<Value = Vec<Vec2>> {
    prop::collection::vec((-6i32..=6, -6i32..=6), 0..24).prop_map(|v| {
        v.into_iter()
            .map(|(x, y)| Vec2::new(x as f32, y as f32))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn the_hull_has_exactly_the_edges_of_the_definition(points in grid_points()) {
        let hull = convex_hull(&points, 0.0);
        let mut distinct = points.clone();
        distinct.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        distinct.dedup();
        let mut expected = brute_force_edges(&distinct);
        if hull.len() < 3 {
            // Fewer than 3 distinct points, or all on one line: no polygon,
            // and no two directed edges that close a counter-clockwise loop.
            let all_collinear = distinct.len() < 3
                || distinct.iter().all(|&q| cross(distinct[0], distinct[1], q) == 0.0);
            prop_assert!(all_collinear, "{points:?} -> {hull:?}");
            return Ok(());
        }
        let mut got: Vec<(Vec2, Vec2)> = (0..hull.len())
            .map(|i| (points[hull[i]], points[hull[(i + 1) % hull.len()]]))
            .collect();
        let key = |e: &(Vec2, Vec2)| (e.0.x as i32, e.0.y as i32, e.1.x as i32, e.1.y as i32);
        got.sort_by_key(key);
        expected.sort_by_key(key);
        prop_assert_eq!(got, expected);
    }

    #[test]
    fn non_finite_points_are_ignored(points in grid_points()) {
        let mut with_nan = points.clone();
        with_nan.push(Vec2::new(f32::NAN, 0.0));
        with_nan.push(Vec2::new(f32::INFINITY, 1.0));
        prop_assert_eq!(convex_hull(&with_nan, 0.0), convex_hull(&points, 0.0));
    }
}

#[test]
fn a_tolerance_drops_a_slight_bulge() {
    // A unit square with a fifth point 1e-3 above the middle of its top
    // edge. The upper chain runs (1, 1) -> (0.5, 1.001) -> (0, 1):
    // turn = (-0.5, 0.001) x (-1, 0) = 0.001, kept with tolerance 0 and
    // dropped with 0.01 (every other turn is 0.5 or more).
    let points = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.5, 1.001),
        Vec2::new(0.0, 1.0),
    ];
    assert_eq!(convex_hull(&points, 0.0), [0, 1, 2, 3, 4]);
    assert_eq!(convex_hull(&points, 0.01), [0, 1, 2, 4]);
}
