//! `PortalFrustum`: the volume seen through a convex mirror polygon, against
//! a brute-force segment test; conservative sphere and box tests; batched
//! culling; frusta of view-projection matrices.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat4, Vec3};
use speculum::{
    Containment, DepthRange, Plane, PortalFrustum, look_at, perspective, reflect_point,
};

/// Brute force, independent of the frustum's planes: `p` is seen from `eye`
/// through the polygon iff it lies beyond the polygon's plane (the other
/// side from the eye) and the segment eye -> p crosses the polygon.
/// Returns (inside, margin): margin is the distance (relative to the
/// polygon's size) to the nearest boundary of that decision, small when the
/// answer is sensitive to rounding.
fn seen_through(eye: Vec3, poly: &[Vec3], p: Vec3) -> (bool, f32) {
    let n = (poly[1] - poly[0]).cross(poly[2] - poly[0]).normalize();
    let size = poly
        .iter()
        .map(|v| (*v - poly[0]).length())
        .fold(0.0, f32::max);
    let se = n.dot(eye - poly[0]);
    let sp = n.dot(p - poly[0]);
    let beyond = se * sp < 0.0;
    let mut margin = sp.abs() / size;
    if se == sp {
        return (false, 0.0);
    }
    // Where the line eye -> p meets the plane.
    let t = se / (se - sp);
    let x = eye + (p - eye) * t;
    // Inside the convex polygon: on the inner side of every edge (the
    // vertices run counter-clockwise about n).
    let mut edge_margin = f32::INFINITY;
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        let inward = n.cross(b - a).normalize();
        edge_margin = edge_margin.min(inward.dot(x - a));
    }
    // The crossing's position error grows with |p - eye| t over the size.
    let scale = 1.0 + (p - eye).length() / size;
    margin = margin.min(edge_margin.abs() / size / scale);
    (beyond && t > 0.0 && t < 1.0 && edge_margin > 0.0, margin)
}

/// A polygon and an eye clearly off its plane, on either side.
fn portal() -> impl Strategy<Value = (Vec<Vec3>, Vec3)> {
    (
        convex_polygon(16),
        -1.0f32..1.0,
        -1.0f32..1.0,
        0.05f32..20.0,
        prop::bool::ANY,
    )
        .prop_map(|(poly, u, v, h, flip)| {
            let n = (poly[1] - poly[0]).cross(poly[2] - poly[0]).normalize();
            let c = poly.iter().fold(Vec3::ZERO, |a, b| a + *b) / poly.len() as f32;
            let size = poly.iter().map(|p| (*p - c).length()).fold(0.0, f32::max);
            let (e1, e2) = basis(n);
            let eye =
                c + size * (2.0 * u * e1 + 2.0 * v * e2) + if flip { -h } else { h } * size * n;
            (poly, eye)
        })
}

#[test]
fn known_answer_unit_window() {
    // Window [-1, 1]^2 in z = 0, eye at (0, 0, 2): the frustum is the pyramid
    // |x|, |y| <= (2 - z)/2 beyond z = 0 (similar triangles: at z = -2 the
    // half-width is 2). Five planes: four sides and the near plane.
    let w = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let f = PortalFrustum::new(Vec3::new(0.0, 0.0, 2.0), &w).unwrap();
    assert_eq!(f.planes().len(), 5);
    assert!(f.contains_point(Vec3::new(1.9, 0.0, -2.0)));
    assert!(!f.contains_point(Vec3::new(2.1, 0.0, -2.0)));
    assert!(!f.contains_point(Vec3::new(0.0, 0.0, 0.1)));
    // Sphere at (0, 0, -2) radius 0.5: inside (distance to a side plane is
    // 2 * 2/sqrt(5) = 1.79 > 0.5, to the near plane 2 > 0.5).
    assert_eq!(
        f.test_sphere(Vec3::new(0.0, 0.0, -2.0), 0.5),
        Containment::Inside
    );
    assert_eq!(
        f.test_sphere(Vec3::new(0.0, 0.0, 0.2), 0.5),
        Containment::Intersecting
    );
    assert_eq!(
        f.test_sphere(Vec3::new(0.0, 0.0, 3.0), 0.5),
        Containment::Outside
    );
    assert_eq!(
        f.test_aabb(Vec3::new(-0.5, -0.5, -3.0), Vec3::new(0.5, 0.5, -2.0)),
        Containment::Inside
    );
    assert_eq!(
        f.test_aabb(Vec3::new(5.0, 5.0, -3.0), Vec3::new(6.0, 6.0, -2.0)),
        Containment::Outside
    );
    // The eye in the polygon's plane has no frustum.
    assert!(PortalFrustum::new(Vec3::new(3.0, 0.0, 0.0), &w).is_none());
    assert!(PortalFrustum::new(Vec3::ONE, &w[..2]).is_none());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn point_test_matches_brute_force((poly, eye) in portal(), pts in proptest::collection::vec(point(60.0), 16)) {
        let f = PortalFrustum::new(eye, &poly).unwrap();
        for p in pts {
            let (expected, margin) = seen_through(eye, &poly, p);
            if margin < 1e-3 { continue; }
            prop_assert_eq!(f.contains_point(p), expected, "p = {:?}", p);
        }
    }

    /// Points built to be inside (through the polygon, beyond it) are inside.
    #[test]
    fn points_through_the_polygon_are_inside((poly, eye) in portal(), w in proptest::collection::vec(0.01f32..1.0, 16), t in 1.001f32..50.0) {
        let f = PortalFrustum::new(eye, &poly).unwrap();
        // A convex combination of the vertices, strictly inside.
        let sum: f32 = w.iter().take(poly.len()).sum();
        let x = poly.iter().zip(&w).fold(Vec3::ZERO, |a, (v, wi)| a + *v * (*wi / sum));
        let p = eye + (x - eye) * t;
        let (expected, margin) = seen_through(eye, &poly, p);
        prop_assume!(margin > 1e-4);
        prop_assert!(expected);
        prop_assert!(f.contains_point(p));
    }

    /// Outside only when truly outside; Inside only when truly inside
    /// (sampled: the centre, the 6 axis extremes, and random points of the ball).
    #[test]
    fn sphere_and_box_are_conservative((poly, eye) in portal(), c in point(40.0), r in 0.0f32..10.0,
                                       offs in proptest::collection::vec(point(1.0), 24)) {
        let f = PortalFrustum::new(eye, &poly).unwrap();
        let mut samples = vec![c];
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            samples.push(c + axis * r);
            samples.push(c - axis * r);
        }
        for o in &offs {
            let o = if o.length() > 1.0 { o.normalize() } else { *o };
            samples.push(c + o * r);
        }
        let verdicts: Vec<(bool, f32)> = samples.iter().map(|p| seen_through(eye, &poly, *p)).collect();
        match f.test_sphere(c, r) {
            Containment::Outside => {
                for ((inside, margin), p) in verdicts.iter().zip(&samples) {
                    prop_assert!(!inside || *margin < 1e-3, "sphere reported outside, {:?} inside", p);
                }
            }
            Containment::Inside => {
                for ((inside, margin), p) in verdicts.iter().zip(&samples) {
                    prop_assert!(*inside || *margin < 1e-3, "sphere reported inside, {:?} outside", p);
                }
            }
            Containment::Intersecting => {}
        }
        // The box of the same half-size, sampled at its corners and random points.
        let (lo, hi) = (c - Vec3::splat(r), c + Vec3::splat(r));
        let mut box_samples: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z }))
            .collect();
        box_samples.extend(offs.iter().map(|o| c + o.clamp(Vec3::splat(-1.0), Vec3::ONE) * r));
        let box_verdicts: Vec<(bool, f32)> = box_samples.iter().map(|p| seen_through(eye, &poly, *p)).collect();
        match f.test_aabb(lo, hi) {
            Containment::Outside => {
                for (inside, margin) in &box_verdicts {
                    prop_assert!(!inside || *margin < 1e-3);
                }
            }
            Containment::Inside => {
                for (inside, margin) in &box_verdicts {
                    prop_assert!(*inside || *margin < 1e-3);
                }
            }
            Containment::Intersecting => {}
        }
        // A sphere inside its box: the box's verdict bounds the sphere's.
        if f.test_aabb(lo, hi) == Containment::Inside {
            prop_assert_ne!(f.test_sphere(c, r), Containment::Outside);
        }
    }

    /// The batched cull equals `test_sphere != Outside`, element by element,
    /// for lengths that are not multiples of the batch size, and counts them.
    #[test]
    fn cull_spheres_matches_test_sphere((poly, eye) in portal(),
                                        spheres in proptest::collection::vec((point(40.0), 0.0f32..5.0), 0..100)) {
        let f = PortalFrustum::new(eye, &poly).unwrap();
        let x: Vec<f32> = spheres.iter().map(|s| s.0.x).collect();
        let y: Vec<f32> = spheres.iter().map(|s| s.0.y).collect();
        let z: Vec<f32> = spheres.iter().map(|s| s.0.z).collect();
        let r: Vec<f32> = spheres.iter().map(|s| s.1).collect();
        let mut visible = vec![false; spheres.len() + 3];
        let count = f.cull_spheres(&x, &y, &z, &r, &mut visible);
        let mut expected_count = 0;
        for (i, (c, radius)) in spheres.iter().enumerate() {
            let expected = f.test_sphere(*c, *radius) != Containment::Outside;
            prop_assert_eq!(visible[i], expected, "sphere {}", i);
            expected_count += expected as usize;
        }
        prop_assert_eq!(count, expected_count);
        // Past the shortest slice nothing is written.
        prop_assert!(visible[spheres.len()..].iter().all(|v| !v));
    }

    /// The frustum of a camera holds exactly the points whose NDC lie in range.
    #[test]
    fn view_projection_frustum_matches_ndc(eye in point(20.0), target in point(20.0), depth in prop_oneof![
        Just(DepthRange::NegOneToOne), Just(DepthRange::ZeroToOne), Just(DepthRange::ReverseZ)],
        pts in proptest::collection::vec(point(60.0), 16)) {
        let Some(view) = look_at(eye, target, Vec3::new(0.1, 1.0, 0.05)) else { return Ok(()) };
        let proj = perspective(1.1, 1.4, 0.1, 50.0, depth).unwrap();
        let m = proj * view;
        let f = PortalFrustum::from_view_projection(m, depth, true).unwrap();
        let (lo, hi) = match depth { DepthRange::NegOneToOne => (-1.0, 1.0), _ => (0.0, 1.0) };
        for p in pts {
            let c = m * p.extend(1.0);
            if c.w <= 1e-3 {
                prop_assert!(!f.contains_point(p) || c.w > -1e-3);
                continue;
            }
            let ndc = c.truncate() / c.w;
            let margin = (1.0 - ndc.x.abs()).min(1.0 - ndc.y.abs()).min(ndc.z - lo).min(hi - ndc.z);
            if margin.abs() < 1e-3 { continue; }
            prop_assert_eq!(f.contains_point(p), margin > 0.0, "ndc {:?}", ndc);
        }
    }

    /// Reflecting a frustum reflects its contents; intersecting two is `and`.
    #[test]
    fn reflected_and_intersect((poly, eye) in portal(), n in unit(), d in -20.0f32..20.0, pts in proptest::collection::vec(point(50.0), 16)) {
        let f = PortalFrustum::new(eye, &poly).unwrap();
        let mirror = Plane::new(n, d).unwrap();
        let g = f.reflected(&mirror);
        let view = look_at(Vec3::new(1.0, 2.0, 30.0), Vec3::ZERO, Vec3::Y).unwrap();
        let cam = PortalFrustum::from_view_projection(
            perspective(1.0, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap() * view, DepthRange::ZeroToOne, true).unwrap();
        let both = f.intersect(&cam);
        for p in pts {
            let margin = f.planes().iter().chain(cam.planes()).map(|q| q.dot(p.extend(1.0)).abs()).fold(f32::INFINITY, f32::min);
            if margin < 1e-3 * (1.0 + p.length()) { continue; }
            prop_assert_eq!(g.contains_point(reflect_point(&mirror, p)), f.contains_point(p));
            prop_assert_eq!(both.contains_point(p), f.contains_point(p) && cam.contains_point(p));
        }
    }

    #[test]
    fn no_panic_any_bits(eye in any_vec3(), poly in proptest::collection::vec(any_vec3(), 0..30), c in any_vec3(), r in any_f32(),
                         lo in any_vec3(), hi in any_vec3(), m in any_mat4(), extra in any_vec4()) {
        let sane = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
        let frusta = [
            PortalFrustum::new(eye, &poly),
            PortalFrustum::new(eye, &sane),
            PortalFrustum::new(Vec3::new(0.0, 0.0, 2.0), &sane),
            PortalFrustum::from_view_projection(m, DepthRange::ZeroToOne, true),
        ];
        for mut f in frusta.into_iter().flatten() {
            for q in f.planes() {
                prop_assert!(q.is_finite());
                prop_assert!((q.truncate().length() - 1.0).abs() < 1e-3);
            }
            let _ = f.push(extra);
            prop_assert!(f.planes().iter().all(|q| q.is_finite()));
            let _ = f.contains_point(c);
            let s = f.test_sphere(c, r);
            let _ = f.test_aabb(lo, hi);
            let mut vis = [false; 1];
            f.cull_spheres(&[c.x], &[c.y], &[c.z], &[r], &mut vis);
            prop_assert_eq!(vis[0], s != Containment::Outside);
            let _ = f.intersect(&f).reflected(&Plane { normal: c, d: r });
        }
    }
}

/// Sanity of the test itself: a frustum through a transformed window equals
/// the transformed frustum (a rigid motion changes nothing).
#[test]
fn rigid_motion_invariance() {
    let w = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let m = Mat4::from_rotation_translation(
        speculum::glam::Quat::from_rotation_y(0.7),
        Vec3::new(3.0, -2.0, 1.0),
    );
    let wm: Vec<Vec3> = w.iter().map(|v| m.transform_point3(*v)).collect();
    let eye = Vec3::new(0.2, 0.1, 2.0);
    let f = PortalFrustum::new(eye, &w).unwrap();
    let g = PortalFrustum::new(m.transform_point3(eye), &wm).unwrap();
    for p in [
        Vec3::new(0.0, 0.0, -3.0),
        Vec3::new(3.0, 0.0, -3.0),
        Vec3::new(0.5, 0.5, -0.5),
        Vec3::new(0.0, 0.0, 1.0),
    ] {
        assert_eq!(f.contains_point(p), g.contains_point(m.transform_point3(p)));
    }
}
