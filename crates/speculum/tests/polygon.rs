//! `convex_polygon_plane`: validation of mirror polygons.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::Vec3;
use speculum::{MAX_POLYGON_VERTICES, PolygonError, convex_polygon_plane};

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
        }
    }

    #[test]
    fn no_panic_any_bits(poly in proptest::collection::vec(any_vec3(), 0..20)) {
        if let Ok(p) = convex_polygon_plane(&poly) {
            prop_assert!(p.normal.is_finite() && p.d.is_finite());
        }
    }
}
