//! Reflection matrices: the algebra of `R`, composition, reflected planes.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat3, Mat4, Vec3, Vec4};
use speculum::{
    Plane, reflect_plane, reflect_point, reflect_vector, reflection_affine, reflection_chain,
    reflection_matrix,
};

fn plane() -> impl Strategy<Value = Plane> {
    (unit(), coord(100.0)).prop_map(|(n, d)| Plane::new(n, d).unwrap())
}

/// Known answer: the plane x + y = sqrt(2), n = (1, 1, 0)/sqrt(2), d = -1.
///
/// ```text
/// I - 2 n n^T = I - [[1, 1, 0], [1, 1, 0], [0, 0, 0]] = [[0, -1, 0], [-1, 0, 0], [0, 0, 1]]
/// -2 d n      = 2 n = (sqrt2, sqrt2, 0)
/// R (x, y, z) = (sqrt2 - y, sqrt2 - x, z)
/// ```
///
/// The origin (distance 1 below the plane) goes to (sqrt2, sqrt2, 0), one
/// unit above it; (sqrt2, 0, 0) has x + y = sqrt2, is on the plane and stays.
#[test]
fn known_answer_x_plus_y() {
    let s = core::f32::consts::SQRT_2;
    let p = Plane::new(Vec3::new(1.0, 1.0, 0.0), -s).unwrap();
    let r = reflection_matrix(&p);
    let expected = Mat4::from_cols(
        Vec4::new(0.0, -1.0, 0.0, 0.0),
        Vec4::new(-1.0, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(s, s, 0.0, 1.0),
    );
    assert!(close_mat(r, expected, 1e-6), "{r:?}");
    assert!(close3(
        r.transform_point3(Vec3::ZERO),
        Vec3::new(s, s, 0.0),
        1e-6
    ));
    assert!(close3(
        r.transform_point3(Vec3::new(s, 0.0, 0.0)),
        Vec3::new(s, 0.0, 0.0),
        1e-6
    ));
    assert!(close3(
        r.transform_point3(Vec3::new(1.0, 2.0, 3.0)),
        Vec3::new(s - 2.0, s - 1.0, 3.0),
        1e-6
    ));
}

/// Known answer for composition: mirrors x = 0 (normal +x) then y = 0
/// (normal +y), at 90 degrees: the rotation by 180 degrees about z,
/// (x, y, z) -> (-x, -y, z).
#[test]
fn known_answer_perpendicular_pair() {
    let a = Plane::from_point_normal(Vec3::ZERO, Vec3::X).unwrap();
    let b = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let m = reflection_chain(&[a, b]);
    assert!(close3(
        m.transform_point3(Vec3::new(1.0, 2.0, 3.0)),
        Vec3::new(-1.0, -2.0, 3.0),
        1e-6
    ));
    assert!(close(m.determinant(), 1.0, 1e-6));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn involution_and_determinant(p in plane()) {
        let r = reflection_matrix(&p);
        let tol = 1e-5 * (1.0 + p.d.abs());
        prop_assert!((r * r).abs_diff_eq(Mat4::IDENTITY, tol), "{:?}", r * r);
        prop_assert!(close(r.determinant(), -1.0, 1e-4));
        // Linear part symmetric and orthogonal.
        let l = Mat3::from_mat4(r);
        prop_assert!(l.abs_diff_eq(l.transpose(), 1e-6));
        prop_assert!((l * l.transpose()).abs_diff_eq(Mat3::IDENTITY, 1e-5));
        // Eigenvalue -1 along n, +1 across it.
        let (e1, e2) = basis(p.normal);
        prop_assert!(close3(l * p.normal, -p.normal, 1e-5));
        prop_assert!(close3(l * e1, e1, 1e-5) && close3(l * e2, e2, 1e-5));
    }

    #[test]
    fn fixes_the_plane_and_preserves_distances(p in plane(), x in point(100.0), y in point(100.0), u in -50.0f32..50.0, v in -50.0f32..50.0) {
        let r = reflection_matrix(&p);
        let tol = 2e-4 * (1.0 + p.d.abs() + x.length() + y.length());
        // A point on the plane stays put.
        let (e1, e2) = basis(p.normal);
        let on = p.project_point(Vec3::ZERO) + u * e1 + v * e2;
        prop_assert!((r.transform_point3(on) - on).length() <= tol);
        // Distances between points are preserved.
        let (rx, ry) = (r.transform_point3(x), r.transform_point3(y));
        prop_assert!(((rx - ry).length() - (x - y).length()).abs() <= tol);
        // The signed distance flips; the image is symmetric about the plane:
        // the midpoint is on the plane and the displacement is along n.
        prop_assert!((p.signed_distance(rx) + p.signed_distance(x)).abs() <= tol);
        let mid = 0.5 * (x + rx);
        prop_assert!(p.signed_distance(mid).abs() <= tol);
        prop_assert!((rx - x).cross(p.normal).length() <= tol);
    }

    #[test]
    fn forms_agree(p in plane(), x in point(100.0), v in point(10.0)) {
        let r = reflection_matrix(&p);
        let a = reflection_affine(&p);
        let tol = 1e-4 * (1.0 + p.d.abs() + x.length());
        prop_assert!(close_mat(Mat4::from(a), r, 1e-5));
        prop_assert!((r.transform_point3(x) - reflect_point(&p, x)).length() <= tol);
        prop_assert!((a.transform_point3(x) - reflect_point(&p, x)).length() <= tol);
        prop_assert!((r.transform_vector3(v) - reflect_vector(&p, v)).length() <= 1e-4 * (1.0 + v.length()));
        // A direction is the difference of two points.
        prop_assert!((reflect_point(&p, x + v) - reflect_point(&p, x) - reflect_vector(&p, v)).length() <= tol);
    }

    /// Parallel mirrors a then b: a translation by twice the vector from a
    /// to b along the normal, whichever way each one faces.
    #[test]
    fn parallel_pair_is_translation(n in unit(), da in -50.0f32..50.0, db in -50.0f32..50.0,
                                    fa in prop::bool::ANY, fb in prop::bool::ANY, x in point(50.0)) {
        let pa = n * da;
        let pb = n * db;
        let a = Plane::from_point_normal(pa, if fa { n } else { -n }).unwrap();
        let b = Plane::from_point_normal(pb, if fb { n } else { -n }).unwrap();
        let m = reflection_chain(&[a, b]);
        let t = 2.0 * (db - da) * n;
        let tol = 1e-4 * (1.0 + da.abs() + db.abs() + x.length());
        prop_assert!((m.transform_point3(x) - (x + t)).length() <= tol * 4.0);
        prop_assert!(close(m.determinant(), 1.0, 1e-4));
    }

    /// Mirrors through a common line (point c, direction u) at normal angles
    /// phi_a, phi_b around u: first a then b is the rotation by
    /// 2 (phi_b - phi_a) about the line.
    #[test]
    fn pair_at_angle_is_rotation(u in unit(), c in point(20.0), phi_a in -3.2f32..3.2, phi_b in -3.2f32..3.2, x in point(20.0)) {
        let (e1, e2) = basis(u);
        let na = phi_a.cos() * e1 + phi_a.sin() * e2;
        let nb = phi_b.cos() * e1 + phi_b.sin() * e2;
        let a = Plane::from_point_normal(c, na).unwrap();
        let b = Plane::from_point_normal(c, nb).unwrap();
        let m = reflection_chain(&[a, b]);
        let rot = Mat4::from_translation(c) * Mat4::from_axis_angle(u, 2.0 * (phi_b - phi_a)) * Mat4::from_translation(-c);
        let tol = 2e-4 * (1.0 + c.length() + x.length());
        prop_assert!((m.transform_point3(x) - rot.transform_point3(x)).length() <= tol);
    }

    #[test]
    fn chain_parity(planes in proptest::collection::vec(plane(), 0..7)) {
        let m = reflection_chain(&planes);
        let expected = if planes.len() % 2 == 0 { 1.0 } else { -1.0 };
        prop_assert!(close(Mat3::from_mat4(m).determinant(), expected, 1e-3));
        // The chain applies planes[0] first.
        let x = Vec3::new(0.3, -1.2, 2.0);
        let y = planes.iter().fold(x, |acc, p| reflect_point(p, acc));
        prop_assert!((m.transform_point3(x) - y).length() <= 1e-3 * (1.0 + y.length()));
    }

    /// The reflected plane holds the reflected points, with the mirrored
    /// front side: a point on `other`'s front maps to the result's front.
    #[test]
    fn reflect_plane_matches_points(m in plane(), o in plane(), u in -30.0f32..30.0, v in -30.0f32..30.0, h in 0.5f32..20.0) {
        let q = reflect_plane(&m, &o);
        prop_assert!(close(q.normal.length(), 1.0, 1e-5));
        let (e1, e2) = basis(o.normal);
        let on = o.project_point(Vec3::ZERO) + u * e1 + v * e2;
        let tol = 3e-4 * (1.0 + m.d.abs() + o.d.abs() + u.abs() + v.abs());
        prop_assert!(q.signed_distance(reflect_point(&m, on)).abs() <= tol);
        let front = on + h * o.normal;
        prop_assert!(close(q.signed_distance(reflect_point(&m, front)), h, 1e-3 * (1.0 + tol)));
        // Plane::transform by R gives the same plane.
        let t = o.transform(reflection_matrix(&m)).unwrap();
        prop_assert!(close3(t.normal, q.normal, 1e-4) && close(t.d, q.d, 1e-3));
    }
}
