//! The planner's inputs as a library user builds them: a camera that takes
//! its depth convention once, rectangle mirrors, and the entry point.

mod common;

use common::*;
use speculum::glam::{UVec2, Vec2, Vec3, Vec4};
use speculum::plan::{self, Budgets, Camera, Mirror, MirrorError};
use speculum::{DepthRange, look_at, perspective, perspective_infinite, perspective_near_far};

const DEPTHS: [DepthRange; 3] = [
    DepthRange::NegOneToOne,
    DepthRange::ZeroToOne,
    DepthRange::ReverseZ,
];

fn view() -> speculum::glam::Mat4 {
    look_at(Vec3::new(0.0, 2.0, 5.0), Vec3::new(0.0, 0.3, 0.0), Vec3::Y).unwrap()
}

#[test]
fn camera_perspective_is_the_projection_of_its_convention() {
    let vp = UVec2::new(640, 480);
    for depth in DEPTHS {
        let cam = Camera::perspective(view(), 1.0, 0.1, 100.0, vp, depth).unwrap();
        assert_eq!(
            cam.projection,
            perspective(1.0, 640.0 / 480.0, 0.1, 100.0, depth).unwrap()
        );
        assert_eq!(cam.depth_range, depth);
        assert_eq!(cam.viewport, vp);
        let endless = Camera::perspective(view(), 1.0, 0.1, f32::INFINITY, vp, depth).unwrap();
        assert_eq!(
            endless.projection,
            perspective_infinite(1.0, 640.0 / 480.0, 0.1, depth).unwrap()
        );
    }
    let d = DepthRange::ZeroToOne;
    for (fov, near, far, vp) in [
        (1.0, 0.1, 0.1, vp),
        (1.0, 0.0, 10.0, vp),
        (0.0, 0.1, 10.0, vp),
        (4.0, 0.1, 10.0, vp),
        (f32::NAN, 0.1, 10.0, vp),
        (1.0, 0.1, f32::NAN, vp),
        (1.0, 0.1, 10.0, UVec2::new(0, 480)),
        (1.0, 0.1, 10.0, UVec2::new(640, 0)),
    ] {
        assert!(
            Camera::perspective(view(), fov, near, far, vp, d).is_none(),
            "{fov} {near} {far} {vp}"
        );
    }
}

/// A reversed-Z projection (near -> 1) with a forward camera, or a forward
/// one (near -> -1 or 0) with a reversed-Z camera, reads as far <= near and
/// is refused, finite or infinite far.
#[test]
fn a_projection_of_the_other_depth_direction_is_refused() {
    let vp = UVec2::new(64, 48);
    for made in DEPTHS {
        let finite = perspective(1.0, 4.0 / 3.0, 0.2, 50.0, made).unwrap();
        let infinite = perspective_infinite(1.0, 4.0 / 3.0, 0.2, made).unwrap();
        for claimed in DEPTHS {
            let same_direction =
                (made == DepthRange::ReverseZ) == (claimed == DepthRange::ReverseZ);
            for proj in [finite, infinite] {
                assert_eq!(
                    Camera::new(view(), proj, vp, claimed).is_some(),
                    same_direction,
                    "made {made:?}, claimed {claimed:?}"
                );
            }
        }
    }
}

/// Why an OpenGL matrix given with `ZeroToOne` cannot be refused: with
/// n = 0.2 and F = 50, the OpenGL depth row is A = -(F + n) / (F - n) =
/// -50.2 / 49.8, B = -2 F n / (F - n) = -20 / 49.8. The 0..1 matrix with
/// near n' = 2 F n / (F + n) = 20 / 50.2 and the same far has
/// A' = F / (n' - F) = -50.2 / 49.8 and B' = F n' / (n' - F) = -20 / 49.8:
/// the same matrix. Read as 0..1 it is a valid camera whose near plane is
/// at 0.3984 instead of 0.2. So the convention must be given once:
/// `Camera::perspective`.
#[test]
fn an_opengl_matrix_is_also_a_zero_to_one_matrix() {
    let gl = perspective(1.0, 1.0, 0.2, 50.0, DepthRange::NegOneToOne).unwrap();
    assert!(close(gl.z_axis.z, -50.2 / 49.8, 1e-6));
    assert!(close(gl.w_axis.z, -20.0 / 49.8, 1e-6));
    let zero_to_one = perspective(1.0, 1.0, 20.0 / 50.2, 50.0, DepthRange::ZeroToOne).unwrap();
    assert!(close_mat(gl, zero_to_one, 1e-6));
    let (near, far) = perspective_near_far(gl, DepthRange::ZeroToOne).unwrap();
    assert!(close(near, 20.0 / 50.2, 1e-5) && close(far, 50.0, 1e-5));
    let (near, far) = perspective_near_far(gl, DepthRange::NegOneToOne).unwrap();
    assert!(close(near, 0.2, 1e-5) && close(far, 50.0, 1e-5));
}

/// With the convention given once, every pass's oblique projection puts
/// its mirror's plane at that convention's near depth: a point of the
/// floor mirror y = 0 seen in pass [0] lands at NDC depth -1 (OpenGL), 0
/// (0..1) or 1 (reversed), within rounding.
#[test]
fn oblique_projections_follow_the_camera_convention() {
    let floor = Mirror::rectangle(
        Vec3::ZERO,
        Vec3::Y,
        Vec3::NEG_Z,
        Vec2::splat(3.0),
        Vec3::splat(0.8),
    )
    .unwrap();
    for depth in DEPTHS {
        let cam = Camera::perspective(view(), 1.0, 0.1, 100.0, UVec2::new(64, 48), depth).unwrap();
        let p = plan::build(&cam, std::slice::from_ref(&floor), 1, &Budgets::default()).unwrap();
        let pass = &p.passes()[1];
        assert_eq!(pass.mirror_path, vec![0]);
        for point in [Vec3::new(0.5, 0.0, -1.0), Vec3::new(-2.0, 0.0, 2.5)] {
            let clip: Vec4 = pass.projection * pass.view * point.extend(1.0);
            assert!(
                (clip.z / clip.w - depth.near_ndc()).abs() < 1e-4,
                "{depth:?}: {}",
                clip.z / clip.w
            );
        }
    }
}

/// `plan::build` between two facing walls: the passes, by hand.
#[test]
fn build_plans_two_facing_walls() {
    let cam = Camera::perspective(
        view(),
        1.0,
        0.1,
        100.0,
        UVec2::new(64, 48),
        DepthRange::ZeroToOne,
    )
    .unwrap();
    let walls = [
        Mirror::rectangle(
            Vec3::new(0.0, 1.0, -2.0),
            Vec3::Z,
            Vec3::Y,
            Vec2::splat(2.0),
            Vec3::splat(0.9),
        )
        .unwrap(),
        Mirror::rectangle(
            Vec3::new(0.0, 1.0, 6.0),
            Vec3::NEG_Z,
            Vec3::Y,
            Vec2::splat(2.0),
            Vec3::splat(0.9),
        )
        .unwrap(),
    ];
    let b = Budgets::default();
    // The camera at z = 5 between two facing walls sees the far one first:
    // paths [0], [0, 1], [0, 1, 0], [0, 1, 0, 1].
    let p = plan::build(&cam, &walls, 4, &b).unwrap();
    let paths: Vec<_> = p.passes().iter().map(|p| p.mirror_path.clone()).collect();
    assert_eq!(
        paths,
        vec![vec![], vec![0], vec![0, 1], vec![0, 1, 0], vec![0, 1, 0, 1]]
    );
}

#[test]
fn rectangle_mirrors_are_checked() {
    let ok = Mirror::rectangle(
        Vec3::ZERO,
        Vec3::Y,
        Vec3::NEG_Z,
        Vec2::new(2.0, 1.0),
        Vec3::ONE,
    )
    .unwrap();
    // right = cross(up, n) = cross(-z, +y) = +x; up made orthogonal = -z.
    assert_eq!(
        ok.vertices(),
        &[
            Vec3::new(-2.0, 0.0, 1.0),
            Vec3::new(2.0, 0.0, 1.0),
            Vec3::new(2.0, 0.0, -1.0),
            Vec3::new(-2.0, 0.0, -1.0),
        ]
    );
    assert_eq!(ok.plane().normal, Vec3::Y);
    for (n, up, h) in [
        (Vec3::ZERO, Vec3::NEG_Z, Vec2::ONE),
        (Vec3::Y, Vec3::Y * 2.0, Vec2::ONE),
        (Vec3::Y, Vec3::NEG_Z, Vec2::new(1.0, 0.0)),
        (Vec3::Y, Vec3::NEG_Z, Vec2::new(f32::INFINITY, 1.0)),
    ] {
        assert_eq!(
            Mirror::rectangle(Vec3::ZERO, n, up, h, Vec3::ONE),
            Err(MirrorError::Rectangle)
        );
    }
    assert_eq!(
        Mirror::rectangle(
            Vec3::ZERO,
            Vec3::Y,
            Vec3::NEG_Z,
            Vec2::ONE,
            Vec3::splat(2.0)
        ),
        Err(MirrorError::Reflectance)
    );
}
