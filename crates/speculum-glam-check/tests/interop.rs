//! The core called with glam 0.32.1's `Vec3`, returning glam 0.32.1's `Mat4`.

use speculum_glam_check::f;

#[test]
fn reflection_matrix_takes_and_returns_the_users_glam() {
    let m: glam::Mat4 = f(speculum::reflection_matrix(
        &speculum::Plane::from_point_normal(glam::Vec3::Y, glam::Vec3::Y).unwrap(),
    ));
    // The plane y = 1 by hand: y -> 2 - y, so diag(1, -1, 1, 1) with the
    // translation (0, 2, 0).
    let by_hand = glam::Mat4::from_cols(
        glam::Vec4::new(1.0, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, -1.0, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, 1.0, 0.0),
        glam::Vec4::new(0.0, 2.0, 0.0, 1.0),
    );
    assert_eq!(m, by_hand);
    assert_eq!(
        m.transform_point3(glam::Vec3::new(3.0, 5.0, -4.0)),
        glam::Vec3::new(3.0, -3.0, -4.0)
    );
}
