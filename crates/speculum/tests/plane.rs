//! `Plane`: construction, signed distance, transformation.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::Plane;
use speculum::glam::{Mat4, Quat, Vec3};

/// Known answer: the plane x + y = sqrt(2), written (1, 1, 0) . x - sqrt(2) = 0.
/// Dividing by |(1, 1, 0)| = sqrt(2): normal (1/sqrt2, 1/sqrt2, 0), d = -1, so
/// the origin is at signed distance -1 and (1, 1, 0) at sqrt(2) - 1.
#[test]
fn known_answer_x_plus_y() {
    let p = Plane::new(Vec3::new(1.0, 1.0, 0.0), -core::f32::consts::SQRT_2).unwrap();
    let h = core::f32::consts::FRAC_1_SQRT_2;
    assert!(close3(p.normal, Vec3::new(h, h, 0.0), 1e-6));
    assert!(close(p.d, -1.0, 1e-6));
    assert!(close(p.signed_distance(Vec3::ZERO), -1.0, 1e-6));
    assert!(close(
        p.signed_distance(Vec3::new(1.0, 1.0, 0.0)),
        core::f32::consts::SQRT_2 - 1.0,
        1e-6
    ));
    // Closest point of the origin: one unit along the normal.
    assert!(close3(
        p.project_point(Vec3::ZERO),
        Vec3::new(h, h, 0.0),
        1e-6
    ));
}

#[test]
fn degenerate_input_gives_none() {
    assert!(Plane::new(Vec3::ZERO, 1.0).is_none());
    assert!(Plane::new(Vec3::new(f32::NAN, 0.0, 1.0), 0.0).is_none());
    assert!(Plane::new(Vec3::Z, f32::INFINITY).is_none());
    assert!(Plane::from_points(Vec3::ZERO, Vec3::X, 2.0 * Vec3::X).is_none());
    assert!(Plane::from_points(Vec3::ZERO, Vec3::ZERO, Vec3::Y).is_none());
    assert!(Plane::from_polygon(&[Vec3::ZERO, Vec3::X]).is_none());
    assert!(Plane::from_polygon(&[Vec3::ZERO, Vec3::X, 2.0 * Vec3::X, 3.0 * Vec3::X]).is_none());
    let singular = Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0));
    assert!(
        Plane::from_point_normal(Vec3::ZERO, Vec3::Y)
            .unwrap()
            .transform(singular)
            .is_none()
    );
    // Tiny and huge normals are rescaled, not rejected.
    let tiny = Plane::new(Vec3::new(0.0, 1e-30, 0.0), 1e-30).unwrap();
    assert!(close3(tiny.normal, Vec3::Y, 1e-6) && close(tiny.d, 1.0, 1e-6));
    let huge = Plane::new(Vec3::new(3e38, 3e38, 0.0), 0.0).unwrap();
    assert!(close(huge.normal.length(), 1.0, 1e-6));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn from_point_normal_contains_point(p in point(100.0), n in unit(), scale in 1e-3f32..1e3) {
        let plane = Plane::from_point_normal(p, n * scale).unwrap();
        prop_assert!(close(plane.normal.length(), 1.0, 1e-5));
        prop_assert!(close3(plane.normal, n, 1e-5));
        prop_assert!(plane.signed_distance(p).abs() <= 1e-4 * (1.0 + p.length()));
        // Moving t along n changes the signed distance by t.
        prop_assert!(close(plane.signed_distance(p + 2.5 * n), 2.5, 1e-3));
    }

    #[test]
    fn from_points_orientation(a in point(50.0), b in point(50.0), c in point(50.0)) {
        let cross = (b - a).cross(c - a);
        let scale = (b - a).length().max((c - a).length());
        prop_assume!(cross.length() > 1e-3 * scale * scale && scale > 1e-3);
        let plane = Plane::from_points(a, b, c).unwrap();
        for v in [a, b, c] {
            prop_assert!(plane.signed_distance(v).abs() <= 1e-3 * (1.0 + v.length()));
        }
        // Counter-clockwise seen from the front: the normal is along (b - a) x (c - a).
        prop_assert!(plane.normal.dot(cross) > 0.0);
    }

    #[test]
    fn collinear_points_give_none(a in point(50.0), d in unit(), s in -10.0f32..10.0, t in -10.0f32..10.0) {
        prop_assert!(Plane::from_points(a, a + s * d, a + t * d).is_none());
    }

    #[test]
    fn from_polygon_matches_construction(poly in convex_polygon(16)) {
        // convex_polygon puts the vertices counter-clockwise around its
        // normal; recover that normal independently (f64, largest cross product).
        let (expected, tol) = reference_normal(&poly);
        let plane = Plane::from_polygon(&poly).unwrap();
        prop_assert!(close3(plane.normal, expected, tol), "{:?} vs {:?}", plane.normal, expected);
        for v in &poly {
            prop_assert!(plane.signed_distance(*v).abs() <= 1e-3 * (1.0 + v.length()));
        }
    }

    #[test]
    fn transform_preserves_signed_distance_up_to_scale(
        n in unit(), p in point(20.0),
        axis in unit(), angle in -3.0f32..3.0,
        scale in (0.2f32..5.0, 0.2f32..5.0, 0.2f32..5.0),
        t in point(20.0),
        xs in proptest::collection::vec(point(20.0), 4),
    ) {
        let plane = Plane::from_point_normal(p, n).unwrap();
        let m = Mat4::from_translation(t)
            * Mat4::from_quat(Quat::from_axis_angle(axis, angle))
            * Mat4::from_scale(Vec3::new(scale.0, scale.1, scale.2));
        let moved = plane.transform(m).unwrap();
        // s'(M x) = k s(x) for one k > 0 (the renormalisation), for every x.
        // Independently of the inverse-transpose: the image of three points of
        // the plane spans the image plane.
        let (e1, e2) = basis(n);
        let on = [p, p + e1, p + e2];
        for v in on {
            prop_assert!(moved.signed_distance(m.transform_point3(v)).abs() <= 2e-3 * (1.0 + t.length() + p.length()) * 5.0);
        }
        let expect = Plane::from_points(m.transform_point3(on[0]), m.transform_point3(on[1]), m.transform_point3(on[2])).unwrap();
        // Same orientation: m may flip space (it does not here: det > 0).
        prop_assert!(close3(moved.normal, expect.normal, 2e-3));
        let mut k = None;
        for x in xs {
            let s = plane.signed_distance(x);
            prop_assume!(s.abs() > 0.1);
            let ratio = moved.signed_distance(m.transform_point3(x)) / s;
            prop_assert!(ratio > 0.0);
            match k {
                None => k = Some(ratio),
                Some(k0) => prop_assert!(close(ratio, k0, 5e-3), "ratio {} vs {}", ratio, k0),
            }
        }
    }

    #[test]
    fn vec4_round_trip_and_flip(n in unit(), d in -100.0f32..100.0, x in point(50.0)) {
        let plane = Plane::new(n, d).unwrap();
        let back = Plane::from_vec4(plane.to_vec4()).unwrap();
        prop_assert!(close3(back.normal, plane.normal, 1e-6) && close(back.d, plane.d, 1e-6));
        prop_assert!(close(plane.flipped().signed_distance(x), -plane.signed_distance(x), 1e-5));
        prop_assert!(close(plane.to_vec4().dot(x.extend(1.0)), plane.signed_distance(x), 1e-5));
        prop_assert!(plane.signed_distance(plane.project_point(x)).abs() <= 1e-4 * (1.0 + x.length() + d.abs()));
    }

    /// No panic on any bit pattern, and every `Some` is a valid plane.
    #[test]
    fn no_panic_any_bits(n in any_vec3(), d in any_f32(), a in any_vec3(), b in any_vec3(), c in any_vec3(),
                         poly in proptest::collection::vec(any_vec3(), 0..20), m in any_mat4(), v in any_vec4()) {
        let valid = |p: Option<Plane>| match p {
            None => true,
            Some(p) => p.normal.is_finite() && p.d.is_finite() && (p.normal.length() - 1.0).abs() < 1e-4,
        };
        prop_assert!(valid(Plane::new(n, d)));
        prop_assert!(valid(Plane::from_point_normal(a, n)));
        prop_assert!(valid(Plane::from_points(a, b, c)));
        prop_assert!(valid(Plane::from_polygon(&poly)));
        prop_assert!(valid(Plane::from_vec4(v)));
        if let Some(p) = Plane::new(n, d) {
            prop_assert!(valid(p.transform(m)));
        }
        let sane = Plane::from_point_normal(Vec3::ONE, Vec3::Y).unwrap();
        prop_assert!(valid(sane.transform(m)));
    }
}

/// `contains_points`, worked by hand. The wall x + y = sqrt(2) (the plane
/// above: unit normal (1, 1, 0)/sqrt2, d = -1). Points on it: (1/sqrt2 +
/// t, 1/sqrt2 - t, z). Coordinates up to about 10.7, so the tolerance is
/// 1e-5 * 10.7 = 1.07e-4: moving a point 5e-5 along the normal keeps it,
/// 5e-4 does not.
#[test]
fn contains_points_by_hand() {
    let p = Plane::new(Vec3::new(1.0, 1.0, 0.0), -core::f32::consts::SQRT_2).unwrap();
    let h = core::f32::consts::FRAC_1_SQRT_2;
    let on = |t: f32, z: f32| Vec3::new(h + t, h - t, z);
    let pane = [on(-3.0, 0.0), on(10.0, 0.0), on(10.0, 2.0), on(-3.0, 2.0)];
    assert!(p.contains_points(&pane));
    let shift = |s: f32| pane.map(|v| v + p.normal * s);
    assert!(p.contains_points(&shift(5e-5)));
    assert!(!p.contains_points(&shift(5e-4)));
    assert!(!p.contains_points(&shift(-5e-4)));
    // One vertex off is enough.
    let mut one_off = pane;
    one_off[2] += p.normal * 5e-4;
    assert!(!p.contains_points(&one_off));
    // Near the origin the tolerance is absolute, 1e-5: a point 2e-5 off is out.
    let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let small = [
        Vec3::new(0.1, 0.0, 0.1),
        Vec3::new(0.2, 0.0, 0.1),
        Vec3::new(0.2, 2e-5, 0.2),
    ];
    assert!(!floor.contains_points(&small));
    assert!(floor.contains_points(&small[..2]));
    // Degenerate input: no points, or non-finite ones.
    assert!(!floor.contains_points(&[]));
    assert!(!floor.contains_points(&[Vec3::new(f32::NAN, 0.0, 0.0)]));
    assert!(!floor.contains_points(&[Vec3::new(f32::INFINITY, 0.0, 0.0)]));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Against the distances computed in f64 from the plane's defining
    /// point and normal: every point within the tolerance (with a margin
    /// of f32 rounding either way) is accepted, every one clearly outside
    /// is refused.
    #[test]
    fn contains_points_agrees_with_f64_distances(
        point in proptest::array::uniform3(-50.0f32..50.0),
        normal in proptest::array::uniform3(-1.0f32..1.0),
        offsets in proptest::collection::vec((-60.0f32..60.0, -60.0f32..60.0, -3e-3f32..3e-3), 1..8),
    ) {
        let (point, normal) = (Vec3::from(point), Vec3::from(normal));
        prop_assume!(normal.length() > 0.1);
        let Some(plane) = Plane::from_point_normal(point, normal) else { return Ok(()) };
        // Two directions in the plane.
        let u = plane.normal.any_orthonormal_vector();
        let v = plane.normal.cross(u);
        let pts: Vec<Vec3> = offsets
            .iter()
            .map(|&(a, b, s)| point + u * a + v * b + plane.normal * s)
            .collect();
        let n64 = normal.as_dvec3().normalize();
        let p64 = point.as_dvec3();
        let scale = pts.iter().fold(1.0f64, |s, q| s.max(f64::from(q.abs().max_element())));
        let limit = 1e-5 * scale;
        let dist = |q: &Vec3| (q.as_dvec3() - p64).dot(n64).abs();
        // f32 rounding of the plane and the points: a few ulps of the scale.
        let slack = 1e-6 * scale;
        let all_in = pts.iter().all(|q| dist(q) <= limit - slack);
        let some_out = pts.iter().any(|q| dist(q) > limit + slack);
        if all_in {
            prop_assert!(plane.contains_points(&pts));
        }
        if some_out {
            prop_assert!(!plane.contains_points(&pts));
        }
    }
}
