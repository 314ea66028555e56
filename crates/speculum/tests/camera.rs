//! View matrices and perspective projections for the three depth conventions.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat3, Vec3, Vec4};
use speculum::{DepthRange, look_at, perspective, perspective_infinite};

fn depth() -> impl Strategy<Value = DepthRange> {
    prop_oneof![
        Just(DepthRange::NegOneToOne),
        Just(DepthRange::ZeroToOne),
        Just(DepthRange::ReverseZ)
    ]
}

/// Known answer: fov_y = 90 degrees (f = 1/tan 45 = 1), aspect 2, near 1, far 3.
///
/// ```text
/// GL:   A = (F + n)/(n - F) = 4/-2 = -2      B = 2 F n/(n - F) = 6/-2 = -3
/// 0..1: A = F/(n - F)       = 3/-2 = -1.5    B = F n/(n - F)   = -1.5
/// rev:  A = n/(F - n)       = 1/2  =  0.5    B = F n/(F - n)   =  1.5
/// check GL at z = -1: clip z = -2 * -1 - 3 = -1, w = 1 -> -1; at z = -3: 6 - 3 = 3, w = 3 -> 1.
/// ```
#[test]
fn known_answer_perspective() {
    let fov = core::f32::consts::FRAC_PI_2;
    for (depth, a, b) in [
        (DepthRange::NegOneToOne, -2.0, -3.0),
        (DepthRange::ZeroToOne, -1.5, -1.5),
        (DepthRange::ReverseZ, 0.5, 1.5),
    ] {
        let p = perspective(fov, 2.0, 1.0, 3.0, depth).unwrap();
        assert!(close(p.x_axis.x, 0.5, 1e-6) && close(p.y_axis.y, 1.0, 1e-6));
        assert!(
            close(p.z_axis.z, a, 1e-6) && close(p.w_axis.z, b, 1e-6),
            "{depth:?}"
        );
        assert_eq!(p.z_axis.w, -1.0);
        assert_eq!(p.w_axis.w, 0.0);
    }
    // Infinite: GL (-1, -2n), 0..1 (-1, -n), reversed (0, n), with n = 0.5.
    for (depth, a, b) in [
        (DepthRange::NegOneToOne, -1.0, -1.0),
        (DepthRange::ZeroToOne, -1.0, -0.5),
        (DepthRange::ReverseZ, 0.0, 0.5),
    ] {
        let p = perspective_infinite(fov, 1.0, 0.5, depth).unwrap();
        assert!(
            close(p.z_axis.z, a, 1e-6) && close(p.w_axis.z, b, 1e-6),
            "{depth:?}"
        );
    }
}

/// Known answer: an eye at (0, 0, 5) looking at the origin with up +y is
/// the translation by (0, 0, -5).
#[test]
fn known_answer_look_at() {
    let v = look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
    assert!(close_mat(
        v,
        speculum::glam::Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0)),
        1e-6
    ));
    // Looking down -x from the origin (a quarter turn left of -z about +y):
    // world -x is view -z, and the right, s = f x up = (-1, 0, 0) x (0, 1, 0) = (0, 0, -1).
    let v = look_at(Vec3::ZERO, -Vec3::X, Vec3::Y).unwrap();
    assert!(close3(v.transform_vector3(-Vec3::X), -Vec3::Z, 1e-6));
    assert!(close3(v.transform_vector3(-Vec3::Z), Vec3::X, 1e-6));
}

#[test]
fn invalid_parameters_give_none() {
    let d = DepthRange::ZeroToOne;
    assert!(perspective(0.0, 1.0, 0.1, 10.0, d).is_none());
    assert!(perspective(core::f32::consts::PI, 1.0, 0.1, 10.0, d).is_none());
    assert!(perspective(1.0, 0.0, 0.1, 10.0, d).is_none());
    assert!(perspective(1.0, 1.0, 0.0, 10.0, d).is_none());
    assert!(perspective(1.0, 1.0, 1.0, 1.0, d).is_none());
    assert!(perspective(1.0, 1.0, 1.0, f32::INFINITY, d).is_none());
    assert!(perspective_infinite(1.0, 1.0, -1.0, d).is_none());
    assert!(look_at(Vec3::ONE, Vec3::ONE, Vec3::Y).is_none());
    assert!(look_at(Vec3::ZERO, Vec3::Y, Vec3::Y).is_none());
    assert!(look_at(Vec3::ZERO, Vec3::X, Vec3::ZERO).is_none());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn look_at_frames_the_target(eye in point(50.0), target in point(50.0), up in unit()) {
        let f = target - eye;
        prop_assume!(f.length() > 1e-2 && f.normalize().cross(up).length() > 1e-2);
        let v = look_at(eye, target, up).unwrap();
        let tol = 1e-4 * (1.0 + eye.length() + target.length());
        prop_assert!(v.transform_point3(eye).length() <= tol);
        prop_assert!(close3(v.transform_point3(target), Vec3::new(0.0, 0.0, -f.length()), 1e-4));
        // Rigid, proper, and up lands in the upper half of the view.
        let l = Mat3::from_mat4(v);
        prop_assert!((l * l.transpose()).abs_diff_eq(Mat3::IDENTITY, 1e-5));
        prop_assert!(close(l.determinant(), 1.0, 1e-5));
        prop_assert!(v.transform_vector3(up).y > 0.0);
        prop_assert!(v.transform_vector3(up).x.abs() <= 1e-4);
    }

    #[test]
    fn perspective_maps_near_far_and_edges(fov in 0.05f32..3.0, aspect in 0.2f32..5.0, near in 1e-3f32..10.0,
                                           ratio in 1.5f32..1e4, depth in depth(), x in -1.0f32..1.0, y in -1.0f32..1.0) {
        let far = near * ratio;
        let p = perspective(fov, aspect, near, far, depth).unwrap();
        let t = (0.5 * fov).tan();
        // The view-space point at distance z on the ray to NDC (x, y).
        let at = |z: f32| Vec3::new(x * t * aspect * z, y * t * z, -z);
        let n = p.project_point3(at(near));
        let f = p.project_point3(at(far));
        prop_assert!(close(n.z, depth.near_ndc(), 1e-4), "near {}", n.z);
        prop_assert!(close(f.z, depth.far_ndc(), 2e-3), "far {}", f.z);
        prop_assert!(close(n.x, x, 1e-4) && close(n.y, y, 1e-4));
        prop_assert!(close(f.x, x, 1e-4) && close(f.y, y, 1e-4));
        // w = -z_view.
        let c = p * Vec4::new(0.2, 0.1, -near * 2.0, 1.0);
        prop_assert!(close(c.w, near * 2.0, 1e-6));
        // Depth is monotonic between near and far.
        let mid = p.project_point3(at((near * far).sqrt())).z;
        let (lo, hi) = if depth.near_ndc() < depth.far_ndc() { (n.z, f.z) } else { (f.z, n.z) };
        prop_assert!(mid >= lo - 1e-4 && mid <= hi + 1e-4);
    }

    #[test]
    fn infinite_is_the_limit(fov in 0.05f32..3.0, aspect in 0.2f32..5.0, near in 1e-2f32..10.0, depth in depth()) {
        let p = perspective_infinite(fov, aspect, near, depth).unwrap();
        let n = p.project_point3(Vec3::new(0.0, 0.0, -near));
        prop_assert!(close(n.z, depth.near_ndc(), 1e-4));
        let far = p.project_point3(Vec3::new(0.0, 0.0, -near * 1e6));
        prop_assert!(close(far.z, depth.far_ndc(), 1e-4), "{}", far.z);
        // Clip-space direction to infinity: depth = w exactly (far) for GL and
        // 0..1; 0 for reversed.
        let c = p * Vec4::new(0.0, 0.0, -1.0, 0.0);
        prop_assert!(close(c.z, depth.far_ndc() * c.w, 1e-6));
        let finite = perspective(fov, aspect, near, near * 1e5, depth).unwrap();
        prop_assert!(close_mat(p, finite, 1e-3));
    }

    #[test]
    fn no_panic_any_bits(a in any_f32(), b in any_f32(), c in any_f32(), d in any_f32(), depth in depth(),
                         e in any_vec3(), t in any_vec3(), u in any_vec3()) {
        if let Some(m) = perspective(a, b, c, d, depth) {
            prop_assert!(m.is_finite());
        }
        if let Some(m) = perspective_infinite(a, b, c, depth) {
            prop_assert!(m.is_finite());
        }
        if let Some(m) = look_at(e, t, u) {
            prop_assert!(m.is_finite());
        }
    }
}
