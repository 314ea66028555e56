//! Mirrored cameras: `V R`, the virtual eye, winding parity, the proper
//! (det +1) camera, and the magnification offset.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat3, Mat4, Vec3, Vec4};
use speculum::{
    Plane, flips_winding, look_at, magnified_reflected_view, reflect_point, reflect_vector,
    reflected_eye, reflected_view, reflected_view_proper, reflection_chain,
};

fn camera() -> impl Strategy<Value = (Vec3, Mat4)> {
    (point(30.0), point(30.0), unit()).prop_filter_map("degenerate camera", |(eye, target, up)| {
        look_at(eye, target, up).map(|v| (eye, v))
    })
}

fn plane() -> impl Strategy<Value = Plane> {
    (unit(), coord(30.0)).prop_map(|(n, d)| Plane::new(n, d).unwrap())
}

/// Twice the signed screen area of a triangle after `view` (x right, y up):
/// positive when it runs counter-clockwise on screen.
fn screen_area2(view: Mat4, t: [Vec3; 3]) -> f32 {
    let p: Vec<Vec3> = t.iter().map(|v| view.transform_point3(*v)).collect();
    // Perspective-project onto z = -1 (all points are in front: z < 0).
    let s: Vec<(f32, f32)> = p.iter().map(|v| (v.x / -v.z, v.y / -v.z)).collect();
    (s[1].0 - s[0].0) * (s[2].1 - s[0].1) - (s[2].0 - s[0].0) * (s[1].1 - s[0].1)
}

/// Known answer: camera at (0, 1, 4) looking at the origin over the floor
/// y = 0. Its mirror image is at (0, -1, 4); the mirrored camera's eye
/// (where `V R` maps to the view-space origin) is that point.
#[test]
fn known_answer_floor() {
    let view = look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::ZERO, Vec3::Y).unwrap();
    let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let m = reflected_view(view, &floor);
    assert!(close3(
        m.inverse().transform_point3(Vec3::ZERO),
        Vec3::new(0.0, -1.0, 4.0),
        1e-5
    ));
    assert_eq!(
        reflected_eye(Vec3::new(0.0, 1.0, 4.0), &floor),
        Vec3::new(0.0, -1.0, 4.0)
    );
    assert!(!flips_winding(0) && flips_winding(1) && !flips_winding(2) && flips_winding(7));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The mirrored camera sees a point where the main camera sees its mirror image.
    #[test]
    fn sees_the_image((_, view) in camera(), p in plane(), x in point(30.0)) {
        let m = reflected_view(view, &p);
        let lhs = m.transform_point3(x);
        let rhs = view.transform_point3(reflect_point(&p, x));
        prop_assert!((lhs - rhs).length() <= 2e-4 * (1.0 + x.length() + p.d.abs() + lhs.length()));
        prop_assert!(close(m.determinant(), -view.determinant(), 1e-3));
    }

    #[test]
    fn eye_is_the_mirror_image((eye, view) in camera(), p in plane()) {
        let m = reflected_view(view, &p);
        let e = reflected_eye(eye, &p);
        let from_matrix = m.inverse().transform_point3(Vec3::ZERO);
        let tol = 5e-4 * (1.0 + eye.length() + p.d.abs());
        prop_assert!((e - from_matrix).length() <= tol);
        // Symmetric about the plane: opposite signed distances, joined along n.
        prop_assert!((p.signed_distance(e) + p.signed_distance(eye)).abs() <= tol);
        prop_assert!((e - eye).cross(p.normal).length() <= tol);
    }

    /// The proper camera is exactly the lookAt camera at the mirrored eye,
    /// target and up (derivation: (R a) x (R b) = det(R) R (a x b) = -R (a x b),
    /// so lookAt's side vector is -R s, which S = diag(-1, 1, 1) restores).
    #[test]
    fn proper_camera_is_mirrored_look_at(eye in point(30.0), target in point(30.0), up in unit(), p in plane()) {
        // Well-conditioned cameras only: lookAt's side vector is ill-defined
        // as up nears the view direction, for the two cameras alike.
        let f = target - eye;
        prop_assume!(f.length() > 1e-2 && f.normalize().cross(up).length() > 0.1);
        let Some(view) = look_at(eye, target, up) else { return Ok(()) };
        let Some(expected) = look_at(reflect_point(&p, eye), reflect_point(&p, target), reflect_vector(&p, up)) else {
            return Ok(());
        };
        let proper = reflected_view_proper(view, &p);
        prop_assert!(close(proper.determinant(), 1.0, 1e-3));
        prop_assert!(close_mat(proper, expected, 2e-3), "{:?} vs {:?}", proper, expected);
        let flip = Mat4::from_diagonal(Vec4::new(-1.0, 1.0, 1.0, 1.0));
        prop_assert!(close_mat(flip * proper, reflected_view(view, &p), 1e-4));
    }

    /// A triangle facing the eye runs counter-clockwise on screen; seen
    /// through m mirrors with `V R_1 .. R_m`, a triangle facing the virtual
    /// eye runs clockwise exactly when m is odd (`flips_winding`).
    #[test]
    fn winding_parity(planes in proptest::collection::vec(plane(), 0..5),
                      dir in unit(), a in -1.0f32..1.0, b in -1.0f32..1.0) {
        let view = look_at(Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.0, 0.0, -1.0), Vec3::Y).unwrap();
        // Path matrix V R_1 ... R_m: the reflections applied to points in
        // reverse order, i.e. reflection_chain of the reversed list.
        let rev: Vec<Plane> = planes.iter().rev().copied().collect();
        let chain = reflection_chain(&rev);
        let m = view * chain;
        let virtual_eye = chain.inverse().transform_point3(Vec3::ZERO);
        // A small triangle 5 units in front of the pass's camera, built in
        // the pass's view space then mapped to world space.
        let c_view = Vec3::new(0.3 * a, 0.3 * b, -5.0);
        let (e1, e2) = basis(dir);
        let tri_view = [c_view, c_view + 0.2 * e1, c_view + 0.2 * e2];
        let inv = m.inverse();
        let tri = tri_view.map(|v| inv.transform_point3(v));
        let normal = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
        prop_assume!(normal.length() > 1e-4);
        let facing = normal.dot(virtual_eye - tri[0]) > 0.0;
        let area = screen_area2(m, tri);
        prop_assume!(area.abs() > 1e-6 && normal.normalize().dot((virtual_eye - tri[0]).normalize()).abs() > 1e-2);
        let ccw = area > 0.0;
        prop_assert_eq!(ccw, facing != flips_winding(planes.len()));
        let parity = if flips_winding(planes.len()) { -1.0 } else { 1.0 };
        prop_assert!(close(Mat3::from_mat4(m).determinant(), parity, 1e-3));
    }

    /// `V T(t n) R`: the point x is seen where the main camera sees R x + t n.
    #[test]
    fn magnification_offset((_, view) in camera(), p in plane(), t in -5.0f32..5.0, x in point(30.0)) {
        let m = magnified_reflected_view(view, &p, t);
        let expected = view.transform_point3(reflect_point(&p, x) + t * p.normal);
        prop_assert!((m.transform_point3(x) - expected).length() <= 3e-4 * (1.0 + x.length() + p.d.abs() + expected.length()));
    }
}
