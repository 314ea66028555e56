//! `convex_polygon_plane`: validation of mirror polygons.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Vec2, Vec3};
use speculum::{MAX_POLYGON_VERTICES, PolygonError, convex_polygon_plane, rectangle_corners};

#[test]
fn known_errors() {
    let sq = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
    assert_eq!(convex_polygon_plane(&sq).unwrap().normal, Vec3::Z);
    assert_eq!(
        convex_polygon_plane(&sq[..2]),
        Err(PolygonError::TooFewVertices)
    );
    assert_eq!(
        convex_polygon_plane(&[Vec3::ZERO; 17]),
        Err(PolygonError::TooManyVertices)
    );
    let mut nan = sq;
    nan[2].y = f32::NAN;
    assert_eq!(
        convex_polygon_plane(&nan),
        Err(PolygonError::NonFinite { index: 2 })
    );
    assert_eq!(
        convex_polygon_plane(&[Vec3::ZERO, Vec3::X, 2.0 * Vec3::X]),
        Err(PolygonError::Degenerate)
    );
    // Vertex 2 lifted 0.1 off the plane of a unit square: non-planar.
    let mut bent = sq;
    bent[2].z = 0.1;
    assert!(matches!(
        convex_polygon_plane(&bent),
        Err(PolygonError::NonPlanar { .. })
    ));
    // A bow tie (self-intersecting) and a star are not convex.
    let bow = [Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0), Vec3::X, Vec3::Y];
    assert!(matches!(
        convex_polygon_plane(&bow),
        Err(PolygonError::NonConvex { .. }) | Err(PolygonError::Degenerate)
    ));
    let star: Vec<Vec3> = (0..5)
        .map(|i| {
            let a = i as f32 * 2.0 * core::f32::consts::TAU / 5.0;
            Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    assert!(matches!(
        convex_polygon_plane(&star),
        Err(PolygonError::NonConvex { .. })
    ));
    // Collinear extra vertex on an edge: accepted.
    let with_mid = [
        Vec3::ZERO,
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::X,
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::Y,
    ];
    assert!(convex_polygon_plane(&with_mid).is_ok());
    assert_eq!(MAX_POLYGON_VERTICES, 16);
}

/// A regular k-gon (circumradius 1, counter-clockwise seen from +z) with
/// vertex j pulled to radius cos(2 pi / k) / 2: inside the chord of its
/// neighbours (which lies at distance cos(2 pi / k) from the centre), so the
/// corner at j, and only it, turns the wrong way. The error names j, in
/// `vertex()` and in its message.
#[test]
fn a_dent_is_blamed_on_its_own_vertex() {
    for k in 5..=MAX_POLYGON_VERTICES {
        for j in 0..k {
            let chord = (core::f32::consts::TAU / k as f32).cos();
            let poly: Vec<Vec3> = (0..k)
                .map(|i| {
                    let a = i as f32 * core::f32::consts::TAU / k as f32;
                    let r = if i == j { 0.5 * chord } else { 1.0 };
                    Vec3::new(r * a.cos(), r * a.sin(), 2.0)
                })
                .collect();
            let err = convex_polygon_plane(&poly).unwrap_err();
            assert_eq!(err.vertex(), Some(j), "k = {k}: {err:?}");
            assert!(
                matches!(err, PolygonError::NonConvex { vertex, .. } if vertex == j),
                "{err:?}"
            );
            let text = err.to_string();
            assert!(
                text.contains(&format!("the corner at vertex {j} turns the wrong way")),
                "{text}"
            );
        }
    }
    // Errors without a vertex say so; the others name theirs.
    assert_eq!(PolygonError::Degenerate.vertex(), None);
    assert_eq!(PolygonError::TooFewVertices.vertex(), None);
    assert_eq!(PolygonError::NonPlanar { index: 4 }.vertex(), Some(4));
    assert_eq!(PolygonError::NonFinite { index: 1 }.vertex(), Some(1));
}

/// Worked by hand: normal (0, 0, 2) -> n = +z; up (0, 1, 1) made orthogonal
/// to n -> u = +y; r = cross(u, n) = +x. Centre (1, 2, 3), half size
/// (0.5, 0.25): corners (1 -+ 0.5, 2 -+ 0.25, 3), counter-clockwise from +z.
#[test]
fn rectangle_corners_by_hand() {
    let c = rectangle_corners(
        Vec3::new(1.0, 2.0, 3.0),
        Vec3::new(0.0, 0.0, 2.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec2::new(0.5, 0.25),
    )
    .unwrap();
    assert_eq!(
        c,
        [
            Vec3::new(0.5, 1.75, 3.0),
            Vec3::new(1.5, 1.75, 3.0),
            Vec3::new(1.5, 2.25, 3.0),
            Vec3::new(0.5, 2.25, 3.0),
        ]
    );
    assert_eq!(convex_polygon_plane(&c).unwrap().normal, Vec3::Z);
    // Only the directions of normal and up count, however small or large.
    for s in [1e-30, 1e-20, 1e20, 1e30] {
        let scaled = rectangle_corners(
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(0.0, 0.0, 2.0) * s,
            Vec3::new(0.0, 1.0, 1.0) * s,
            Vec2::new(0.5, 0.25),
        );
        assert_eq!(scaled, Some(c), "scale {s}");
    }
}

#[test]
fn degenerate_rectangles_have_no_corners() {
    let (c, n, up, h) = (Vec3::ZERO, Vec3::Y, Vec3::NEG_Z, Vec2::ONE);
    assert!(rectangle_corners(c, n, up, h).is_some());
    for (c, n, up, h) in [
        (c, Vec3::ZERO, up, h),
        (c, n, Vec3::ZERO, h),
        (c, n, Vec3::new(0.0, -3.0, 0.0), h),
        (c, n, up, Vec2::new(0.0, 1.0)),
        (c, n, up, Vec2::new(1.0, -1.0)),
        (c, n, up, Vec2::new(f32::NAN, 1.0)),
        (Vec3::new(f32::INFINITY, 0.0, 0.0), n, up, h),
        (c, Vec3::new(f32::NAN, 1.0, 0.0), up, h),
        (c, n, Vec3::new(0.0, 0.0, f32::INFINITY), h),
        (Vec3::splat(3e38), n, up, Vec2::splat(3e38)),
    ] {
        assert_eq!(rectangle_corners(c, n, up, h), None, "{c} {n} {up} {h}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The corners lie at distance |half_size| from the centre, form a
    /// convex polygon whose front faces `normal`, and its sides are
    /// 2 half_size long. (Sizes are kept within a few orders of magnitude
    /// of the centre's coordinates, where f32 rounding stays below 1e-4.)
    #[test]
    fn rectangle_corners_face_the_normal(
        c in prop::array::uniform3(-10.0f32..10.0),
        n in prop::array::uniform3(-1.0f32..1.0),
        up in prop::array::uniform3(-1.0f32..1.0),
        h in prop::array::uniform2(0.1f32..10.0),
    ) {
        let (c, n, up, h) = (Vec3::from_array(c), Vec3::from_array(n), Vec3::from_array(up),
                             Vec2::from_array(h));
        prop_assume!(n.length() > 0.1 && up.length() > 0.1);
        prop_assume!(n.normalize().cross(up.normalize()).length() > 0.05);
        let corners = rectangle_corners(c, n, up, h).unwrap();
        let plane = convex_polygon_plane(&corners).unwrap();
        prop_assert!(close3(plane.normal, n.normalize(), 1e-4), "{} vs {}", plane.normal, n);
        for p in corners {
            prop_assert!(close((p - c).length(), h.length(), 1e-4));
        }
        prop_assert!(close((corners[1] - corners[0]).length(), 2.0 * h.x, 1e-4));
        prop_assert!(close((corners[3] - corners[0]).length(), 2.0 * h.y, 1e-4));
        // The up side: corners 2 and 3 lie towards `up` from 0 and 1.
        prop_assert!((corners[3] - corners[0]).dot(up) > 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn convex_polygons_accepted_reversed_flip(poly in convex_polygon(16)) {
        let p = convex_polygon_plane(&poly).unwrap();
        let (expected, tol) = reference_normal(&poly);
        prop_assert!(close3(p.normal, expected, tol));
        let rev: Vec<Vec3> = poly.iter().rev().copied().collect();
        let q = convex_polygon_plane(&rev).unwrap();
        prop_assert!(close3(q.normal, -expected, tol));
    }

    /// Pushing one vertex past the chord of its neighbours (into the
    /// polygon) makes a dent: not convex.
    #[test]
    fn dents_rejected(poly in convex_polygon(16), i in 0usize..16) {
        prop_assume!(poly.len() >= 4);
        let i = i % poly.len();
        let c = poly.iter().fold(Vec3::ZERO, |a, v| a + *v) / poly.len() as f32;
        let size = poly.iter().map(|v| (*v - c).length()).fold(0.0, f32::max);
        let (a, b) = (poly[(i + poly.len() - 1) % poly.len()], poly[(i + 1) % poly.len()]);
        let mid = 0.5 * (a + b);
        // The vertex sits outside the chord (convexity); mirror it 30% inwards.
        prop_assume!((poly[i] - mid).length() > 0.05 * size && (b - a).length() > 0.05 * size);
        // Not so small for its coordinates that rounding decides (Degenerate).
        let magnitude = poly.iter().map(|v| v.abs().max_element()).fold(0.0, f32::max);
        prop_assume!(size > 1e-3 * magnitude && fatness(&poly) > 0.05);
        let mut dented = poly.clone();
        dented[i] = mid + (mid - poly[i]) * 0.3;
        let result = convex_polygon_plane(&dented);
        prop_assert!(result.is_err());
        // The dent may cross the opposite edge of a thin polygon: a bow tie
        // whose areas cancel, rejected as degenerate or (its Newell normal
        // then being noise) non-planar. Otherwise: non-convex.
        if fatness(&dented) > 0.05 {
            prop_assert!(matches!(result, Err(PolygonError::NonConvex { .. })), "{:?}", result);
            // Where the moved vertex stays inside the original polygon, only
            // the dented corner turns the wrong way: it is the one blamed.
            // (Further in, it pokes out across the far side of a thin one.)
            let n = convex_polygon_plane(&poly).unwrap().normal;
            let k = poly.len();
            let inside = (0..k).all(|e| {
                let (a, b) = (poly[e], poly[(e + 1) % k]);
                (b - a).cross(dented[i] - a).dot(n) / (b - a).length() > 0.01 * size
            });
            let err = result.unwrap_err();
            if inside {
                prop_assert_eq!(err.vertex(), Some(i), "{}", err);
            }
        }
    }

    #[test]
    fn no_panic_any_bits(poly in proptest::collection::vec(any_vec3(), 0..20)) {
        if let Ok(p) = convex_polygon_plane(&poly) {
            prop_assert!(p.normal.is_finite() && p.d.is_finite());
        }
    }
}
