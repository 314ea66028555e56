//! Portals: the rigid motion, its matrices, and the planner's portal
//! passes, checked against the scene format's ray rule written out here
//! independently (p' and d' of "What a pixel shows").

mod common;

use common::{close, close3, point};
use proptest::prelude::*;
use speculum::glam::{Mat3, Mat4, UVec2, Vec2, Vec3, Vec4};
use speculum::plan::{
    Budgets, Camera, Mirror, Occluder, Portal, PortalError, Surface, World, build_world,
    check_portals,
};
use speculum::{DepthRange, Rectangle, look_at, portal_eye, portal_transform, portal_view};

/// The frame of the scene format, computed here: n, u made orthogonal to
/// n, r = cross(u, n).
fn frame(normal: Vec3, up: Vec3) -> (Vec3, Vec3, Vec3) {
    let n = normal.normalize();
    let u = (up - n * up.dot(n)).normalize();
    (u.cross(n), u, n)
}

/// The continued ray of the scene format: a ray at `p` along `d` into
/// entry (c_a, frame a) leaves exit (c_b, frame b) at p' along d'.
fn continued(
    (ca, (ra, ua, na)): (Vec3, (Vec3, Vec3, Vec3)),
    (cb, (rb, ub, nb)): (Vec3, (Vec3, Vec3, Vec3)),
    p: Vec3,
    d: Vec3,
) -> (Vec3, Vec3) {
    let q = p - ca;
    let p2 = cb - q.dot(ra) * rb + q.dot(ua) * ub;
    let d2 = -d.dot(ra) * rb + d.dot(ua) * ub - d.dot(na) * nb;
    (p2, d2)
}

fn unit() -> impl Strategy<Value = Vec3> {
    (point(1.0), point(1.0))
        .prop_map(|(a, b)| if a.length() > 0.3 { a } else { a + b + Vec3::X })
        .prop_filter("non-zero", |v| v.length() > 0.2)
}

/// A rectangle of half size `half` somewhere in a 20-unit cube.
fn rectangle(half: Vec2) -> impl Strategy<Value = Rectangle> {
    (point(10.0), unit(), unit()).prop_filter_map("a frame", move |(c, n, u)| {
        let cos = n.normalize().dot(u.normalize()).abs();
        (cos < 0.95)
            .then(|| Rectangle::new(c, n, u, half))
            .flatten()
    })
}

fn pair() -> impl Strategy<Value = (Rectangle, Rectangle)> {
    (0.2f32..3.0, 0.2f32..3.0)
        .prop_flat_map(|(w, h)| (rectangle(Vec2::new(w, h)), rectangle(Vec2::new(w, h))))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// X is a rotation plus a translation: R^T R = I, det R = +1.
    #[test]
    fn the_motion_is_rigid_and_proper((a, b) in pair()) {
        let x = portal_transform(&a, &b);
        let r = Mat3::from_mat4(x);
        let rtr = r.transpose() * r;
        for (col, id) in [rtr.x_axis, rtr.y_axis, rtr.z_axis].into_iter().zip([Vec3::X, Vec3::Y, Vec3::Z]) {
            prop_assert!(close3(col, id, 1e-5), "R^T R = {rtr}");
        }
        prop_assert!(close(r.determinant(), 1.0, 1e-5));
        prop_assert_eq!(x.row(3), Vec4::W);
    }

    /// Corner to corner with the half turn: 0 <-> 1, 2 <-> 3.
    #[test]
    fn entry_corners_go_to_exit_corners((a, b) in pair()) {
        let x = portal_transform(&a, &b);
        let (ca, cb) = (a.corners(), b.corners());
        for (i, j) in [(0, 1), (1, 0), (2, 3), (3, 2)] {
            let moved = x.transform_point3(ca[i]);
            prop_assert!(close3(moved, cb[j], 1e-4), "corner {i}: {moved} vs {}", cb[j]);
        }
    }

    /// The entry's front half-space goes to the exit's back: a viewer in
    /// front of the entry has its virtual eye behind the exit, as far.
    #[test]
    fn the_front_of_the_entry_goes_behind_the_exit((a, b) in pair(), e in point(20.0)) {
        let front = a.plane().signed_distance(e);
        let moved = portal_eye(e, &a, &b);
        prop_assert!(close(b.plane().signed_distance(moved), -front, 1e-4),
                     "{front} -> {}", b.plane().signed_distance(moved));
    }

    /// X_BA X_AB = I, and the view's inverse motion is X_BA.
    #[test]
    fn there_and_back_is_the_identity((a, b) in pair(), v in point(20.0)) {
        let there = portal_transform(&a, &b);
        let back = portal_transform(&b, &a);
        prop_assert!(close3(back.transform_point3(there.transform_point3(v)), v, 1e-4));
        prop_assert!(common::close_mat(portal_view(Mat4::IDENTITY, &a, &b), back, 1e-6));
    }

    /// The motion does what the scene format says a portal does to a ray.
    #[test]
    fn the_motion_is_the_ray_rule((a, b) in pair(), s in -1.0f32..1.0, t in -1.0f32..1.0,
                                  d in unit()) {
        let p = a.center + a.right * (s * a.half_size.x) + a.up * (t * a.half_size.y);
        let d = d.normalize();
        let (p2, d2) = continued((a.center, frame(a.normal, a.up)), (b.center, frame(b.normal, b.up)), p, d);
        let x = portal_transform(&a, &b);
        prop_assert!(close3(x.transform_point3(p), p2, 1e-4));
        prop_assert!(close3(x.transform_vector3(d), d2, 1e-5));
        prop_assert!(close(d2.dot(b.normal), -d.dot(a.normal), 1e-5));
    }
}

fn camera(eye: Vec3, target: Vec3, size: UVec2) -> Camera {
    let view = look_at(eye, target, Vec3::Y).unwrap();
    Camera::perspective(view, 1.1, 0.1, 100.0, size, DepthRange::ZeroToOne).unwrap()
}

fn portal(c: Vec3, n: Vec3, half: Vec2, t: Vec3, to: usize) -> Portal {
    Portal::rectangle(c, n, Vec3::Y, half, t, to).unwrap()
}

/// The room of the scene format's example: blue on the wall z = -3 facing
/// +z, orange on the wall x = 3 facing -x.
fn blue_orange() -> Vec<Portal> {
    vec![
        portal(
            Vec3::new(0.0, 1.2, -2.99),
            Vec3::Z,
            Vec2::new(1.0, 0.9),
            Vec3::new(0.9, 0.95, 1.0),
            1,
        ),
        portal(
            Vec3::new(2.99, 1.1, 0.3),
            Vec3::NEG_X,
            Vec2::new(1.0, 0.9),
            Vec3::ONE,
            0,
        ),
    ]
}

/// A pixel's ray through the planned pass is the ray the scene format
/// continues: unprojecting the pixel with the pass's matrices gives a ray
/// from the pass's virtual eye that crosses the exit where the camera's
/// ray, continued by the rule, leaves it, in the same direction.
#[test]
fn a_pixel_through_a_portal_pass_is_the_continued_ray() {
    let size = UVec2::new(96, 72);
    let cam = camera(Vec3::new(0.3, 1.4, 2.0), Vec3::new(0.2, 1.1, -3.0), size);
    let portals = blue_orange();
    let world = World {
        portals: &portals,
        ..World::default()
    };
    let plan = build_world(&cam, &world, 1, &Budgets::default()).unwrap();
    let pass = &plan.passes()[1];
    assert_eq!(pass.path, vec![Surface::Portal(0)]);
    let a = (portals[0].rectangle_frame().center, frame(Vec3::Z, Vec3::Y));
    let b = (
        portals[1].rectangle_frame().center,
        frame(Vec3::NEG_X, Vec3::Y),
    );
    let unproject = |m: Mat4, px: f32, py: f32, z: f32| {
        let ndc = Vec3::new(
            2.0 * px / size.x as f32 - 1.0,
            1.0 - 2.0 * py / size.y as f32,
            z,
        );
        m.inverse().project_point3(ndc)
    };
    let camera_vp = cam.projection * cam.view;
    let pass_vp = pass.projection * pass.view;
    let mut checked = 0;
    for py in (0..size.y).step_by(3) {
        for px in (0..size.x).step_by(3) {
            let (x, y) = (px as f32 + 0.5, py as f32 + 0.5);
            if plan.deepest_pass_at(Vec2::new(x, y)).id != 1 {
                continue;
            }
            // The camera's ray, hitting the entry's plane z = -2.99 at p.
            let e = cam.eye();
            let d = (unproject(camera_vp, x, y, 0.5) - e).normalize();
            let p = e + d * ((-2.99 - e.z) / d.z);
            let (p2, d2) = continued(a, b, p, d);
            // The pass's ray through the same pixel.
            let near = unproject(pass_vp, x, y, 0.2);
            let far = unproject(pass_vp, x, y, 0.9);
            let dir = (far - near).normalize();
            assert!(close3(dir, d2, 1e-3), "pixel ({px}, {py}): {dir} vs {d2}");
            // It crosses the exit plane x = 2.99 at p'.
            let start = pass.eye + dir * ((2.99 - pass.eye.x) / dir.x);
            assert!(
                close3(start, p2, 1e-3),
                "pixel ({px}, {py}): {start} vs {p2}"
            );
            // And its near plane is the exit: depth 0 there (ZeroToOne).
            let clip = pass_vp * p2.extend(1.0);
            assert!(
                (clip.z / clip.w).abs() < 1e-3,
                "pixel ({px}, {py}): depth {}",
                clip.z / clip.w
            );
            checked += 1;
        }
    }
    assert!(
        checked > 50,
        "only {checked} pixels of the pass were checked"
    );
}

#[test]
fn a_portal_pass_keeps_the_winding_and_multiplies_the_transmittance() {
    let cam = camera(
        Vec3::new(0.0, 1.2, 2.0),
        Vec3::new(0.0, 1.2, -3.0),
        UVec2::new(64, 48),
    );
    let portals = blue_orange();
    // A mirror on the wall z = 3 behind the camera, facing -z, so that what
    // orange shows (it looks out along -x) is not it; and one on the wall
    // x = -3 facing +x, seen through the pair.
    let mirrors = vec![
        Mirror::rectangle(
            Vec3::new(-2.99, 1.0, 0.0),
            Vec3::X,
            Vec3::Y,
            Vec2::new(2.0, 1.0),
            Vec3::splat(0.5),
        )
        .unwrap(),
    ];
    let world = World {
        mirrors: &mirrors,
        portals: &portals,
        ..World::default()
    };
    let plan = build_world(&cam, &world, 3, &Budgets::default()).unwrap();
    let paths: Vec<Vec<Surface>> = plan.passes().iter().map(|p| p.path.clone()).collect();
    // Through blue the virtual eye looks out of orange along -x, at the mirror.
    let through = plan
        .passes()
        .iter()
        .find(|p| p.path == [Surface::Portal(0)])
        .expect("a pass through blue");
    assert!(!through.flips_winding);
    assert_eq!(through.weight, Vec3::new(0.9, 0.95, 1.0));
    assert_eq!(through.mirror_path, Vec::<usize>::new());
    assert_eq!(through.portal(), Some(0));
    assert_eq!(through.mirror(), None);
    assert_eq!(through.mirror_plane(), None);
    assert_eq!(through.clip_plane, Some(portals[1].plane()));
    let mirrored = plan
        .passes()
        .iter()
        .find(|p| p.path == [Surface::Portal(0), Surface::Mirror(0)])
        .unwrap_or_else(|| panic!("the mirror through blue; paths {paths:?}"));
    assert!(mirrored.flips_winding);
    assert_eq!(mirrored.mirror_path, vec![0]);
    assert_eq!(mirrored.weight, Vec3::new(0.9, 0.95, 1.0) * 0.5);
    assert_eq!(mirrored.stencil_ref, 2);
    // The exit is never a child of its own passage.
    for pass in plan.passes() {
        if pass.portal() == Some(0) {
            for &c in &pass.children {
                assert_ne!(plan.passes()[c].surface(), Some(Surface::Portal(1)));
            }
        }
    }
}

/// Two facing portals: each passage sees the other portal again, one
/// pass per depth, up to the bounce limit; the virtual eyes step back by
/// the distance between them.
#[test]
fn facing_portals_make_a_tunnel_to_the_bounce_limit() {
    let cam = camera(
        Vec3::new(0.0, 1.0, 2.0),
        Vec3::new(0.0, 1.0, -3.0),
        UVec2::new(64, 64),
    );
    // Entry at z = -3 facing +z, exit at z = 3 facing -z: through the
    // entry one comes out of z = 3 looking towards -z, at the entry again.
    let portals = vec![
        portal(
            Vec3::new(0.0, 1.0, -3.0),
            Vec3::Z,
            Vec2::splat(1.0),
            Vec3::ONE,
            1,
        ),
        portal(
            Vec3::new(0.0, 1.0, 3.0),
            Vec3::NEG_Z,
            Vec2::splat(1.0),
            Vec3::ONE,
            0,
        ),
    ];
    let world = World {
        portals: &portals,
        ..World::default()
    };
    let plan = build_world(&cam, &world, 6, &Budgets::default()).unwrap();
    let paths: Vec<Vec<Surface>> = plan.passes().iter().map(|p| p.path.clone()).collect();
    let expected: Vec<Vec<Surface>> = (0..=6).map(|k| vec![Surface::Portal(0); k]).collect();
    assert_eq!(paths, expected);
    for (k, pass) in plan.passes().iter().enumerate() {
        // X maps z to z + 6 here (a half turn about y at each end): e goes
        // to (0, 1, 2 + 6k), with x mirrored twice per step.
        let want = Vec3::new(0.0, 1.0, 2.0 + 6.0 * k as f32);
        assert!(
            close3(pass.eye, want, 1e-4),
            "depth {k}: {} vs {want}",
            pass.eye
        );
        assert!(!pass.flips_winding);
    }
    assert_eq!(plan.stencil_bits(), 3);
    // Each level's window lies inside its parent's.
    for pass in &plan.passes()[1..] {
        let parent = &plan.passes()[pass.parent.unwrap()];
        assert!(pass.pixels <= parent.pixels);
    }
}

#[test]
fn pruning_reasons_apply_to_portals() {
    let cam = camera(
        Vec3::new(0.0, 1.0, 2.0),
        Vec3::new(0.0, 1.0, -3.0),
        UVec2::new(64, 64),
    );
    let pair = |t: Vec3| {
        vec![
            portal(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec2::splat(1.0), t, 1),
            portal(
                Vec3::new(0.0, 1.0, 3.0),
                Vec3::NEG_Z,
                Vec2::splat(1.0),
                Vec3::ONE,
                0,
            ),
        ]
    };
    // Too dim: a transmittance of 0.001 is below half a level.
    let dark = pair(Vec3::splat(0.001));
    let plan = build_world(
        &cam,
        &World {
            portals: &dark,
            ..World::default()
        },
        4,
        &Budgets::default(),
    )
    .unwrap();
    assert_eq!(plan.passes().len(), 1);
    assert_eq!(plan.pruned().too_dim, 1);
    // Outside the parent: the exit portal faces the camera from behind it.
    assert_eq!(plan.pruned().outside_parent, 1);
    // Budget: three passes at most.
    let clear = pair(Vec3::ONE);
    let budgets = Budgets {
        max_passes: 3,
        ..Budgets::default()
    };
    let plan = build_world(
        &cam,
        &World {
            portals: &clear,
            ..World::default()
        },
        6,
        &budgets,
    )
    .unwrap();
    assert_eq!(plan.passes().len(), 3);
    assert_eq!(plan.pruned().budget, 1);
    // Occluded: a wall between the camera and the entry hides the passage.
    let cam = camera(
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(0.0, 1.0, -3.0),
        UVec2::new(64, 64),
    );
    let wall = [Occluder::aabb(Vec3::new(-5.0, -5.0, -1.0), Vec3::new(5.0, 5.0, -0.5)).unwrap()];
    let world = World {
        portals: &clear,
        occluders: &wall,
        ..World::default()
    };
    let plan = build_world(&cam, &world, 6, &Budgets::default()).unwrap();
    assert_eq!(plan.passes().len(), 1);
    assert_eq!(plan.pruned().occluded, 1);
    assert_eq!(plan.passes()[0].occluded_portals, vec![0]);
}

#[test]
fn portal_lists_are_checked() {
    let p = |to: usize, half: f32| portal(Vec3::ZERO, Vec3::Z, Vec2::splat(half), Vec3::ONE, to);
    assert_eq!(check_portals(&[p(1, 1.0), p(0, 1.0)]), Ok(()));
    assert_eq!(
        check_portals(&[p(2, 1.0), p(0, 1.0)]),
        Err(PortalError::NoExit { portal: 0, to: 2 })
    );
    assert_eq!(
        check_portals(&[p(0, 1.0)]),
        Err(PortalError::ExitIsEntry { portal: 0 })
    );
    assert_eq!(
        check_portals(&[p(1, 1.0), p(0, 2.0)]),
        Err(PortalError::SizesDiffer { portal: 0, exit: 1 })
    );
    // A one-way chain a -> b -> c -> a is fine.
    assert_eq!(check_portals(&[p(1, 1.0), p(2, 1.0), p(0, 1.0)]), Ok(()));
    let cam = camera(Vec3::new(0.0, 1.0, 2.0), Vec3::ZERO, UVec2::new(8, 8));
    let bad = [p(0, 1.0)];
    let err = build_world(
        &cam,
        &World {
            portals: &bad,
            ..World::default()
        },
        1,
        &Budgets::default(),
    );
    assert_eq!(err.unwrap_err().to_string(), "portal 0 leads to itself");
    assert_eq!(
        Portal::rectangle(Vec3::ZERO, Vec3::Z, Vec3::Z, Vec2::ONE, Vec3::ONE, 1),
        Err(PortalError::Rectangle)
    );
}

/// A plan without portals is the mirror planner's, to the bit.
#[test]
fn without_portals_the_plan_is_the_mirror_plan() {
    let cam = camera(
        Vec3::new(0.5, 1.5, 1.0),
        Vec3::new(0.0, 1.0, -2.0),
        UVec2::new(80, 60),
    );
    let mirrors = vec![
        Mirror::rectangle(
            Vec3::new(0.0, 1.0, -2.0),
            Vec3::Z,
            Vec3::Y,
            Vec2::splat(1.5),
            Vec3::splat(0.9),
        )
        .unwrap(),
        Mirror::rectangle(
            Vec3::new(0.0, 1.0, 2.0),
            Vec3::NEG_Z,
            Vec3::Y,
            Vec2::splat(1.5),
            Vec3::splat(0.8),
        )
        .unwrap(),
    ];
    let a = speculum::plan::build(&cam, &mirrors, 5, &Budgets::default()).unwrap();
    let b = build_world(
        &cam,
        &World {
            mirrors: &mirrors,
            ..World::default()
        },
        5,
        &Budgets::default(),
    )
    .unwrap();
    assert_eq!(a, b);
    for pass in a.passes() {
        let as_surfaces: Vec<Surface> = pass
            .mirror_path
            .iter()
            .map(|&m| Surface::Mirror(m))
            .collect();
        assert_eq!(pass.path, as_surfaces);
    }
}

/// Every pass of a room with a portal pair and two mirrors, to three
/// surfaces: at sampled pixels of its region, the camera's ray followed
/// through the pass's path by the scene format's rules (reflection
/// `d - 2 (d.n) n`, passage p', d') leaves the last surface where, and in
/// the direction that, the pass's own matrices say.
#[test]
fn every_mixed_pass_continues_the_camera_ray_along_its_path() {
    let size = UVec2::new(80, 60);
    let cam = camera(Vec3::new(0.4, 1.3, 1.5), Vec3::new(0.6, 1.1, -3.0), size);
    let portals = blue_orange();
    let mirrors = vec![
        Mirror::rectangle(
            Vec3::new(-2.99, 1.0, 0.0),
            Vec3::X,
            Vec3::Y,
            Vec2::new(2.5, 1.2),
            Vec3::splat(0.8),
        )
        .unwrap(),
        Mirror::rectangle(
            Vec3::new(0.0, 1.0, 2.99),
            Vec3::NEG_Z,
            Vec3::Y,
            Vec2::new(2.5, 1.2),
            Vec3::splat(0.7),
        )
        .unwrap(),
    ];
    let world = World {
        mirrors: &mirrors,
        portals: &portals,
        ..World::default()
    };
    let plan = build_world(&cam, &world, 3, &Budgets::default()).unwrap();
    let frames: Vec<(Vec3, (Vec3, Vec3, Vec3))> = portals
        .iter()
        .map(|p| {
            let r = p.rectangle_frame();
            (r.center, frame(r.normal, r.up))
        })
        .collect();
    let unproject = |m: Mat4, px: f32, py: f32, z: f32| {
        let ndc = Vec3::new(
            2.0 * px / size.x as f32 - 1.0,
            1.0 - 2.0 * py / size.y as f32,
            z,
        );
        m.inverse().project_point3(ndc)
    };
    let mut kinds = [0usize; 2];
    for pass in &plan.passes()[1..] {
        let vp = pass.projection * pass.view;
        let mut checked = 0;
        for py in (0..size.y).step_by(2) {
            for px in (0..size.x).step_by(2) {
                let (x, y) = (px as f32 + 0.5, py as f32 + 0.5);
                if plan.deepest_pass_at(Vec2::new(x, y)).id != pass.id {
                    continue;
                }
                let mut o = cam.eye();
                let mut d = (unproject(cam.projection * cam.view, x, y, 0.5) - o).normalize();
                for step in &pass.path {
                    let plane = match *step {
                        Surface::Mirror(m) => *mirrors[m].plane(),
                        Surface::Portal(p) => portals[p].plane(),
                    };
                    let t = -plane.signed_distance(o) / plane.normal.dot(d);
                    let p = o + d * t;
                    (o, d) = match *step {
                        Surface::Mirror(_) => (p, d - 2.0 * d.dot(plane.normal) * plane.normal),
                        Surface::Portal(i) => continued(frames[i], frames[portals[i].to()], p, d),
                    };
                }
                // Depth 0 is the pass's oblique near plane, its clip plane:
                // where its rays start, seen from its virtual eye.
                let start = unproject(vp, x, y, 0.0);
                let clip = pass.clip_plane.unwrap();
                assert!(
                    clip.signed_distance(start).abs() < 1e-3,
                    "pass {:?}: depth 0 off the clip plane",
                    pass.path
                );
                let dir = (start - pass.eye).normalize();
                assert!(
                    close3(dir, d, 2e-3),
                    "pass {:?} pixel ({px}, {py}): {dir} vs {d}",
                    pass.path
                );
                assert!(
                    close3(start, o, 2e-3),
                    "pass {:?} pixel ({px}, {py}): {start} vs {o}",
                    pass.path
                );
                checked += 1;
            }
        }
        if checked > 0 {
            kinds[usize::from(pass.portal().is_some())] += 1;
        }
    }
    assert!(
        kinds[0] >= 2 && kinds[1] >= 2,
        "passes checked (mirror-last, portal-last): {kinds:?}"
    );
    assert!(
        plan.passes().iter().any(|p| p.path.len() >= 2
            && p.path.iter().any(|s| s.mirror().is_some())
            && p.path.iter().any(|s| s.portal().is_some())),
        "no mixed path: {:?}",
        plan.passes().iter().map(|p| &p.path).collect::<Vec<_>>()
    );
}
