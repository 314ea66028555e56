//! The magnification trick (`magnify.rs`) and the planner's magnified
//! passes: the point map is the reflection in the half-offset plane, the
//! view sees from the magnified eye, the clip plane keeps what lands behind
//! the mirror, the portal goes through the moved polygon (and the plain
//! polygon would miss points the pass shows), and offset 0 is the plain
//! reflection to the bit.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat4, UVec2, Vec2, Vec3, Vec4};
use speculum::plan::{Budgets, Camera, Mirror, Pass, Plan, build};
use speculum::{
    DepthRange, Plane, PortalFrustum, look_at, magnification_plane, magnified_reflected_eye,
    magnified_reflected_view, magnified_window_point, max_magnify, offset_plane, plan_clip_planes,
    portal_clip_planes, reflect_point, reflected_view,
};

fn camera_strategy() -> impl Strategy<Value = (Vec3, Mat4)> {
    (point(30.0), point(30.0), unit()).prop_filter_map("degenerate camera", |(eye, target, up)| {
        look_at(eye, target, up).map(|v| (eye, v))
    })
}

fn plane() -> impl Strategy<Value = Plane> {
    (unit(), coord(30.0)).prop_map(|(n, d)| Plane::new(n, d).unwrap())
}

/// Known answer, the module's doc example worked by hand: the floor y = 0
/// and t = 0.5. The eye (0, 2, 3) has its image (0, -2, 3), lifted to
/// (0, -1.5, 3); the point (0, 1, 0) is imaged at (0, -1, 0) + 0.5 y =
/// (0, -0.5, 0); the clip plane is y = 0.5 (kept y >= 0.5, d = -0.5); the
/// map is the reflection in y = 0.25.
#[test]
fn known_answer_floor() {
    let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let eye = Vec3::new(0.0, 2.0, 3.0);
    assert_eq!(
        magnified_reflected_eye(eye, &floor, 0.5),
        Vec3::new(0.0, -1.5, 3.0)
    );
    let v = magnified_reflected_view(Mat4::IDENTITY, &floor, 0.5);
    assert_eq!(
        v.transform_point3(Vec3::new(0.0, 1.0, 0.0)),
        Vec3::new(0.0, -0.5, 0.0)
    );
    assert_eq!(offset_plane(&floor, 0.5).d, -0.5);
    assert_eq!(magnification_plane(&floor, 0.5).d, -0.25);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// `M x = R x + t n` is the reflection in `offset_plane(mirror, t / 2)`
    /// and an involution.
    #[test]
    fn the_map_is_the_reflection_in_the_half_offset_plane(p in plane(), t in -5.0f32..5.0, x in point(30.0)) {
        let m = magnified_reflected_view(Mat4::IDENTITY, &p, t);
        let direct = reflect_point(&p, x) + t * p.normal;
        let tol = 1e-4 * (1.0 + x.length() + p.d.abs() + t.abs());
        prop_assert!((m.transform_point3(x) - direct).length() <= tol);
        prop_assert!((reflect_point(&magnification_plane(&p, t), x) - direct).length() <= tol);
        prop_assert!((m.transform_point3(m.transform_point3(x)) - x).length() <= 2.0 * tol);
    }

    /// The magnified view's origin is the magnified eye.
    #[test]
    fn the_view_sees_from_the_magnified_eye((eye, view) in camera_strategy(), p in plane(), t in -5.0f32..5.0) {
        let v = magnified_reflected_view(view, &p, t);
        let e = magnified_reflected_eye(eye, &p, t);
        let tol = 2e-4 * (1.0 + eye.length() + p.d.abs() + t.abs());
        prop_assert!(v.transform_point3(e).length() <= tol);
    }

    /// What the clip plane keeps (`s(x) >= t`) is what lands behind the
    /// mirror (`s(M x) <= 0`).
    #[test]
    fn the_clip_plane_keeps_what_lands_behind_the_mirror(p in plane(), t in -5.0f32..5.0, x in point(30.0)) {
        let image = magnified_reflected_eye(x, &p, t);
        let kept = offset_plane(&p, t).signed_distance(x);
        // s(M x) = t - s(x) = -kept, up to rounding.
        let tol = 1e-4 * (1.0 + x.length() + p.d.abs() + t.abs());
        prop_assert!((p.signed_distance(image) + kept).abs() <= tol);
    }

    /// Offset 0 is the plain reflection, bit for bit.
    #[test]
    fn offset_zero_is_the_plain_reflection((eye, view) in camera_strategy(), p in plane(), w in point(30.0)) {
        prop_assert_eq!(magnified_reflected_view(view, &p, 0.0), reflected_view(view, &p));
        prop_assert_eq!(magnified_reflected_eye(eye, &p, 0.0), reflect_point(&p, eye));
        prop_assert_eq!(magnification_plane(&p, 0.0), p);
        prop_assert_eq!(magnified_window_point(w, &p, 0.0), w);
    }
}

/// A camera from `eye` towards `target` (up +y) with a 0.1 .. 100 depth range.
fn camera(eye: Vec3, target: Vec3, fov_y: f32, size: UVec2) -> Camera {
    let view = look_at(eye, target, Vec3::Y).unwrap();
    Camera::perspective(view, fov_y, 0.1, 100.0, size, DepthRange::ZeroToOne).unwrap()
}

/// A rectangle mirror of reflectance 0.9 (up +y) with offset `t`.
fn mirror(center: Vec3, normal: Vec3, half_size: Vec2, t: f32) -> Mirror {
    Mirror::rectangle(center, normal, Vec3::Y, half_size, Vec3::splat(0.9))
        .unwrap()
        .with_magnify(t)
        .unwrap()
}

/// The eye at (0, 1.5, 4) looking at (0, 1, -3) over a 4 x 3 wall mirror
/// at z = -3 facing it.
fn scene(t: f32) -> (Camera, Mirror) {
    (
        camera(
            Vec3::new(0.0, 1.5, 4.0),
            Vec3::new(0.0, 1.0, -3.0),
            1.0,
            UVec2::new(160, 120),
        ),
        mirror(Vec3::new(0.0, 1.5, -3.0), Vec3::Z, Vec2::new(2.0, 1.5), t),
    )
}

/// [`scene`] and its one-bounce plan.
fn planned(t: f32) -> (Camera, Mirror, Plan) {
    let (camera, mirror) = scene(t);
    let p = build(
        &camera,
        std::slice::from_ref(&mirror),
        1,
        &Budgets::default(),
    )
    .unwrap();
    (camera, mirror, p)
}

/// Whether the pixel-space point `q` is inside the convex `region` (either winding).
fn inside(region: &[Vec2], q: Vec2) -> bool {
    let n = region.len();
    let sides: Vec<f32> = (0..n)
        .map(|i| (region[(i + 1) % n] - region[i]).perp_dot(q - region[i]))
        .collect();
    sides.iter().all(|&s| s >= 0.0) || sides.iter().all(|&s| s <= 0.0)
}

/// Whether pass `pass` shows the world point `x`: kept by its clip plane,
/// and its image under the pass's camera lands in front of the camera,
/// inside the pass's pixel region.
fn shows(camera: &Camera, pass: &Pass, x: Vec3) -> bool {
    if pass.clip_plane.unwrap().signed_distance(x) < 0.0 {
        return false;
    }
    let clip = camera.projection * pass.view * x.extend(1.0);
    if clip.w <= 0.0 {
        return false;
    }
    let size = camera.viewport.as_vec2();
    let q = Vec2::new(
        (clip.x / clip.w + 1.0) * 0.5 * size.x,
        (1.0 - clip.y / clip.w) * 0.5 * size.y,
    );
    inside(&pass.region, q)
}

/// Points in a box round the scene, from a fixed linear congruential sequence.
fn sample_points(count: usize) -> Vec<Vec3> {
    let mut state = 0x2545_f491_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    };
    (0..count)
        .map(|_| Vec3::new(8.0 * next(), 1.5 + 4.0 * next(), 1.5 + 5.5 * next()))
        .collect()
}

/// The pass of a magnifying (and a minifying) mirror: its eye is `R e + t
/// n`, its clip plane `s(x) >= t`, and its frustum (the portal through the
/// moved polygon `P + t n`) contains every sampled point the pass shows.
/// For a minifying mirror a portal through the plain polygon `P` from the
/// same eye misses some: it is narrower, and it cuts at the mirror instead
/// of `|t|` behind it. (For a magnifying one it is wider and would only
/// cull less.)
#[test]
fn the_portal_goes_through_the_moved_polygon() {
    for t in [0.6f32, -0.6] {
        let (camera, mirror, p) = planned(t);
        assert_eq!(p.passes().len(), 2, "t = {t}");
        let pass = &p.passes()[1];
        // Eye (0, 1.5, 4), mirror z = -3: image z = -10, moved by t along +z.
        assert!(close3(pass.eye, Vec3::new(0.0, 1.5, -10.0 + t), 1e-6));
        let clip = pass.clip_plane.unwrap();
        assert_eq!(clip.normal, Vec3::Z);
        assert!(close(clip.d, 3.0 - t, 1e-6));
        assert_eq!(pass.magnify, t);
        assert_eq!(pass.mirror_plane(), Some(*mirror.plane()));

        let plain = PortalFrustum::new(pass.eye, mirror.vertices()).unwrap();
        let (mut shown, mut missed_by_plain) = (0, 0);
        for x in sample_points(200_000) {
            if !shows(&camera, pass, x) {
                continue;
            }
            shown += 1;
            assert!(
                pass.frustum.contains_point(x),
                "t = {t}: {x} is shown but outside the pass's frustum"
            );
            if !plain.contains_point(x) {
                missed_by_plain += 1;
            }
        }
        eprintln!("t = {t}: {shown} points shown, {missed_by_plain} outside the plain portal");
        assert!(shown > 1000, "t = {t}: too few points shown ({shown})");
        if t < 0.0 {
            assert!(
                missed_by_plain > 0,
                "t = {t}: the plain polygon's portal should miss some shown points"
            );
        } else {
            assert_eq!(missed_by_plain, 0, "t = {t}");
        }
    }
}

/// A magnified pass's view is `V T(t n) R` and its oblique near plane
/// is the clip plane moved by t: a point just beyond it is kept (depth in
/// [0, 1]), one just before it is cut (depth < 0).
#[test]
fn the_oblique_near_plane_is_the_offset_plane() {
    let (camera, mirror) = scene(0.6);
    let p = build(&camera, &[mirror], 1, &Budgets::default()).unwrap();
    let pass = &p.passes()[1];
    let depth = |x: Vec3| {
        let c: Vec4 = pass.projection * pass.view * x.extend(1.0);
        c.z / c.w
    };
    // The clip plane is z = -3 + 0.6 = -2.4 (kept z >= -2.4).
    let beyond = depth(Vec3::new(0.0, 1.5, -2.3));
    let before = depth(Vec3::new(0.0, 1.5, -2.5));
    assert!((0.0..=1.0).contains(&beyond), "{beyond}");
    assert!(before < 0.0, "{before}");
}

/// The bound: at most the polygon's extent (2.5 for the 4 x 3 wall mirror).
#[test]
fn the_offset_is_bounded_by_the_extent() {
    let (_, mirror) = scene(0.0);
    assert_eq!(max_magnify(mirror.vertices()), 2.5);
    assert!(mirror.clone().with_magnify(2.5).is_ok());
    assert!(mirror.clone().with_magnify(-2.5).is_ok());
    assert!(mirror.clone().with_magnify(2.51).is_err());
    assert!(mirror.clone().with_magnify(f32::INFINITY).is_err());
    assert!(mirror.with_magnify(f32::NAN).is_err());
}

/// Two facing magnifying mirrors: each bounce applies its own mirror's
/// map in the previous pass's space, so the eye of [0, 1] is
/// `M_1(M_0(e))` and its view `V M_0 M_1`.
#[test]
fn bounces_compose_along_the_path() {
    let (eye, target) = (Vec3::new(0.5, 1.0, 0.0), Vec3::new(0.0, 1.0, -1.0));
    let camera = camera(eye, target, 1.2, UVec2::new(64, 64));
    let front = mirror(Vec3::new(0.0, 1.0, -2.0), Vec3::Z, Vec2::splat(2.0), 0.3);
    let back = mirror(
        Vec3::new(0.0, 1.0, 2.0),
        Vec3::NEG_Z,
        Vec2::splat(2.0),
        -0.2,
    );
    let p = build(&camera, &[front, back], 3, &Budgets::default()).unwrap();
    let paths: Vec<_> = p.passes().iter().map(|q| q.mirror_path.clone()).collect();
    assert_eq!(paths, vec![vec![], vec![0], vec![0, 1], vec![0, 1, 0]]);
    // By hand, along z (x and y stay): e = 0.5 ... z = 0.
    // front z = -2 facing +z, t = 0.3: z -> -4 - z + 0.3 = -3.7 - z:  0 -> -3.7
    // back z = 2 facing -z, t = -0.2: z -> 4 - z + 0.2 = 4.2 - z:  -3.7 -> 7.9
    // front again: 7.9 -> -11.6
    let eyes: Vec<f32> = p.passes().iter().map(|q| q.eye.z).collect();
    for (got, want) in eyes.iter().zip([0.0, -3.7, 7.9, -11.6]) {
        assert!(close(*got, want, 1e-5), "{eyes:?}");
    }
    // The deepest view maps the eye of its pass to the origin.
    for q in p.passes() {
        assert!(q.view.transform_point3(q.eye).length() < 1e-4);
    }
}

/// The clip-plane technique's planes of a magnified pass
/// (`plan_clip_planes`: the cone from the eye through the moved window,
/// closed by the offset plane) keep exactly what the pass shows: every
/// sampled point shown is kept, every point kept clear of the planes is
/// shown. The cone through the unmoved polygon would fail both ways.
#[test]
fn the_clip_planes_keep_what_the_pass_shows() {
    for t in [0.6f32, -0.6] {
        let (camera, mirror, p) = planned(t);
        let sets = plan_clip_planes(&p, &[mirror.vertices()]);
        let planes = sets[1].as_ref().expect("a clip-plane set");
        assert_eq!(planes.len(), 5, "four edges and the offset plane");
        let pass = &p.passes()[1];
        let plain =
            portal_clip_planes(pass.eye, mirror.vertices(), &pass.clip_plane.unwrap()).unwrap();
        let (mut kept, mut shown, mut plain_wrong) = (0, 0, 0);
        for x in sample_points(100_000) {
            let sides: Vec<f32> = planes.iter().map(|q| q.dot(x.extend(1.0))).collect();
            let is_shown = shows(&camera, pass, x);
            let plain_kept = plain.iter().all(|q| q.dot(x.extend(1.0)) >= 0.0);
            plain_wrong += usize::from(plain_kept != is_shown);
            if is_shown {
                shown += 1;
                assert!(sides.iter().all(|&s| s >= -1e-4), "t = {t}: {x} shown, cut");
            }
            if sides.iter().all(|&s| s > 1e-3) {
                kept += 1;
                assert!(is_shown, "t = {t}: {x} kept, not shown");
            }
        }
        assert!(
            shown > 1000 && kept > 1000,
            "t = {t}: {shown} shown, {kept} kept"
        );
        assert!(
            plain_wrong > 100,
            "t = {t}: the unmoved cone is wrong at only {plain_wrong} points"
        );
        eprintln!("t = {t}: the unmoved cone is wrong at {plain_wrong} of 100000 points");
    }
}
