//! Occlusion pruning (`plan_with_occluders`): hand-made cases with the
//! expected values derived in the comments.
//!
//! The common setup: the eye at (0, 1, 4) looking down -z, a 90-degree
//! square view (tan(fov / 2) = 1) of 100 x 100 pixels. A point at view
//! depth `D = 4 - z` projects to
//!
//! ```text
//! px = 50 + 50 x / D,   py = 50 - 50 (y - 1) / D
//! ```
//!
//! The mirror M on z = -4 (D = 8), facing +z, x in [-1, 1], y in [0, 2],
//! covers px, py in [50 - 6.25, 50 + 6.25] = [43.75, 56.25]: the pixel
//! centres 44.5 .. 55.5, 12 x 12 = 144 of them.

use speculum::glam::{UVec2, Vec3};
use speculum::plan::{Budgets, Camera, Mirror, Occluder, Plan, build, plan_with_occluders};
use speculum::{DepthRange, look_at, perspective};

fn camera() -> Camera {
    let view = look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y).unwrap();
    let proj = perspective(
        core::f32::consts::FRAC_PI_2,
        1.0,
        0.1,
        100.0,
        DepthRange::ZeroToOne,
    )
    .unwrap();
    Camera::new(view, proj, UVec2::new(100, 100), DepthRange::ZeroToOne).unwrap()
}

/// The rectangle x in [x0, x1], y in [y0, y1] of the plane z, facing +z
/// (counter-clockwise seen from +z), or facing -z when `back`.
fn pane(x0: f32, x1: f32, y0: f32, y1: f32, z: f32, back: bool) -> Mirror {
    let mut v = vec![
        Vec3::new(x0, y0, z),
        Vec3::new(x1, y0, z),
        Vec3::new(x1, y1, z),
        Vec3::new(x0, y1, z),
    ];
    if back {
        v.reverse();
    }
    Mirror::new(v, Vec3::splat(0.9)).unwrap()
}

fn mirror() -> Mirror {
    pane(-1.0, 1.0, 0.0, 2.0, -4.0, false)
}

fn aabb(lo: [f32; 3], hi: [f32; 3]) -> Occluder {
    Occluder::aabb(Vec3::from_array(lo), Vec3::from_array(hi)).unwrap()
}

fn plan_behind(mirrors: &[Mirror], occluders: &[Occluder], bounces: usize) -> Plan {
    plan_with_occluders(&camera(), mirrors, occluders, bounces, &Budgets::default()).unwrap()
}

fn paths(p: &Plan) -> Vec<Vec<usize>> {
    p.passes().iter().map(|q| q.mirror_path.clone()).collect()
}

#[test]
fn the_mirror_alone_is_seen() {
    // Without occluders: the camera and the mirror's pass, 144 pixel centres.
    let p = plan_behind(&[mirror()], &[], 1);
    assert_eq!(paths(&p), vec![vec![], vec![0]]);
    assert_eq!(p.passes()[1].pixels, 144);
    assert_eq!(p.pruned().occluded, 0);
    // `plan` is the same plan.
    assert_eq!(
        build(&camera(), &[mirror()], 1, &Budgets::default()).unwrap(),
        p
    );
}

#[test]
fn a_wall_of_two_boxes_hides_the_mirror() {
    // The wall z in [-0.1, 0] (D in [4, 4.1]), y in [-2, 4], in two halves
    // x in [-3, 0] and [0, 3]. Its front face alone projects to
    // px in [50 - 37.5, 50 + 37.5], py in [50 - 37.5, 50 + 37.5]: all of the
    // mirror's [43.75, 56.25]^2. The halves meet at x = 0, px = 50, half a
    // pixel from the nearest centres.
    let halves = [
        aabb([-3.0, -2.0, -0.1], [0.0, 4.0, 0.0]),
        aabb([0.0, -2.0, -0.1], [3.0, 4.0, 0.0]),
    ];
    let p = plan_behind(&[mirror()], &halves, 1);
    assert_eq!(paths(&p), vec![vec![]]);
    assert_eq!(p.pruned().occluded, 1);
    assert_eq!(p.pruned().total(), 1);
    // The camera pass says which mirror it was (a renderer need not draw it).
    assert_eq!(p.passes()[0].occluded_mirrors, vec![0]);
}

#[test]
fn a_seam_through_pixel_centres_still_hides_the_mirror() {
    // A thin wall, z in [-0.001, 0], split at x = 0.04: px = 50 + 50 * 0.04 / 4
    // = 50.5 on the front face, through the centres of column 50, and
    // 50.49988 on the back face, so the halves' silhouettes overlap by only
    // 0.0001 pixels, less than the margin each keeps. But the halves touch
    // along the seam and bridge into the whole wall, which covers the column.
    let halves = [
        aabb([-3.0, -2.0, -0.001], [0.04, 4.0, 0.0]),
        aabb([0.04, -2.0, -0.001], [3.0, 4.0, 0.0]),
    ];
    let p = plan_behind(&[mirror()], &halves, 1);
    assert_eq!(p.pruned().occluded, 1);
}

#[test]
fn a_gap_of_one_pixel_shows_the_mirror() {
    // The halves end at x = 0 and start at x = 0.08: on the front face
    // (D = 4) the gap is px in [50, 51], on the back face (D = 4.1)
    // [50, 50.98]. The ray through the centres of column 50 (px = 50.5)
    // has x = 0.5 * D / 50, 0.04 at D = 4 and 0.041 at D = 4.1: inside the
    // gap through the whole wall, so rows 44 .. 55 of it see the mirror.
    let halves = [
        aabb([-3.0, -2.0, -0.1], [0.0, 4.0, 0.0]),
        aabb([0.08, -2.0, -0.1], [3.0, 4.0, 0.0]),
    ];
    let p = plan_behind(&[mirror()], &halves, 1);
    assert_eq!(paths(&p), vec![vec![], vec![0]]);
    assert_eq!(p.pruned().occluded, 0);
    assert!(
        p.passes()
            .iter()
            .all(|pass| pass.occluded_mirrors.is_empty())
    );
}

#[test]
fn a_slit_between_pixel_centres_hides_the_mirror() {
    // A gap x in [0.01, 0.03]: px in [50.125, 50.375] on the front face,
    // between the centres 49.5 and 50.5, so no pixel centre sees through it
    // and the pass would colour no pixel (the renderer samples centres).
    let halves = [
        aabb([-3.0, -2.0, -0.1], [0.01, 4.0, 0.0]),
        aabb([0.03, -2.0, -0.1], [3.0, 4.0, 0.0]),
    ];
    let p = plan_behind(&[mirror()], &halves, 1);
    assert_eq!(p.pruned().occluded, 1);
}

#[test]
fn one_box_hides_the_mirror_exactly_when_it_covers_every_pixel_centre() {
    // A box x, y - 1 in [-h, h], z in [-0.1, 0]: its front face (D = 4) is
    // the largest part of its silhouette, px, py in [50 - 12.5 h, 50 + 12.5 h].
    // h = 0.45: [44.375, 55.625], every centre 44.5 .. 55.5 of the mirror
    // (though not its whole rectangle [43.75, 56.25]): hidden.
    let cover = |h: f32| aabb([-h, 1.0 - h, -0.1], [h, 1.0 + h, 0.0]);
    assert_eq!(
        plan_behind(&[mirror()], &[cover(0.45)], 1)
            .pruned()
            .occluded,
        1
    );
    // h = 0.4: [45, 55], which misses the centres at 44.5 and 55.5: seen.
    let p = plan_behind(&[mirror()], &[cover(0.4)], 1);
    assert_eq!((p.passes().len(), p.pruned().occluded), (2, 0));
}

#[test]
fn a_sphere_hides_the_mirror_when_its_outline_covers_the_window() {
    // A ball at (0, 1, 0), D = 4: its outline is a circle of angular radius
    // asin(r / 4), tan = r / sqrt(16 - r^2), so of radius 50 r / sqrt(16 - r^2)
    // pixels around (50, 50). The farthest pixel centres of the mirror,
    // (44.5, 44.5) and the like, are 5.5 sqrt(2) = 7.78 pixels away.
    // r = 1: 12.9 pixels (12.66 for the inscribed 16-gon): hidden.
    let ball = |r: f32| Occluder::sphere(Vec3::new(0.0, 1.0, 0.0), r).unwrap();
    assert_eq!(
        plan_behind(&[mirror()], &[ball(1.0)], 1).pruned().occluded,
        1
    );
    // r = 0.5: 6.30 pixels < 7.78: the corners show.
    assert_eq!(
        plan_behind(&[mirror()], &[ball(0.5)], 1).pruned().occluded,
        0
    );
}

#[test]
fn occluders_outside_the_eye_mirror_span_hide_nothing() {
    let big = |z0: f32, z1: f32| aabb([-10.0, -10.0, z0], [10.0, 10.0, z1]);
    // Behind the mirror (z in [-6, -5]), behind the camera (z in [5, 6]).
    assert_eq!(
        plan_behind(&[mirror()], &[big(-6.0, -5.0)], 1)
            .pruned()
            .occluded,
        0
    );
    assert_eq!(
        plan_behind(&[mirror()], &[big(5.0, 6.0)], 1)
            .pruned()
            .occluded,
        0
    );
    // Across the near plane (z = 3.9), which primary rays start from: the
    // near face of the view volume is inside it, so it is not used (a ray
    // would start inside the box and might only leave it at its far side).
    assert_eq!(
        plan_behind(&[mirror()], &[big(3.85, 3.95)], 1)
            .pruned()
            .occluded,
        0
    );
    // A box around the mirror itself (z in [-4.5, -3.5]): not all before the
    // mirror's plane, and cut to the part that is (z in [-4, -3.5]) it
    // still covers the window, so the mirror is hidden.
    assert_eq!(
        plan_behind(&[mirror()], &[big(-4.5, -3.5)], 1)
            .pruned()
            .occluded,
        1
    );
}

#[test]
fn an_occluder_seen_in_a_reflection_occludes_there() {
    // Mirror A: the big wall z = -4 facing +z (x in [-4, 4], y in [-3, 5]);
    // mirror B: z = 6 facing -z, x in [-1, 1], y in [0, 2], behind the
    // camera (z = 4), so the camera sees A and, in A, B: from the virtual
    // eye (0, 1, -12) B is 18 away, x and y - 1 within +-1 (angle 0.056).
    let a = pane(-4.0, 4.0, -3.0, 5.0, -4.0, false);
    let b = pane(-1.0, 1.0, 0.0, 2.0, 6.0, true);
    let open = plan_behind(&[a.clone(), b.clone()], &[], 2);
    assert_eq!(paths(&open), vec![vec![], vec![0], vec![0, 1]]);
    // A wall behind the camera, z in [5, 5.1], x in [-3, 3], y in [-2, 4]:
    // the camera cannot see it, but from the virtual eye it is 17 away and
    // spans +-3 (angle 0.176): it hides B in the pass [A].
    let wall = aabb([-3.0, -2.0, 5.0], [3.0, 4.0, 5.1]);
    let walled = plan_behind(&[a, b], &[wall], 2);
    assert_eq!(paths(&walled), vec![vec![], vec![0]]);
    assert_eq!(walled.pruned().occluded, 1);
    // B is hidden in the pass [A], not in the camera's (which it faces away from).
    assert!(walled.passes()[0].occluded_mirrors.is_empty());
    assert_eq!(walled.passes()[1].occluded_mirrors, vec![1]);
}

#[test]
fn the_children_of_a_hidden_pass_are_not_planned() {
    // Behind a wall z in [-0.1, 0] covering the view, the mirror M and a
    // floor mirror F (y = 0, x in [-1, 1], z in [-4, -1], facing +y) that
    // see each other. Without the wall the plan goes two bounces deep; with
    // it, both of the camera's candidates are hidden (2 occluded) and none
    // of the paths below them is ever a candidate.
    let floor = Mirror::new(
        vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -4.0),
            Vec3::new(-1.0, 0.0, -4.0),
        ],
        Vec3::splat(0.9),
    )
    .unwrap();
    let mirrors = [mirror(), floor];
    let open = plan_behind(&mirrors, &[], 2);
    assert!(open.passes().iter().any(|p| p.depth() == 2));
    let wall = aabb([-10.0, -10.0, -0.1], [10.0, 10.0, 0.0]);
    let walled = plan_behind(&mirrors, &[wall], 2);
    assert_eq!(paths(&walled), vec![vec![]]);
    assert_eq!(walled.pruned().occluded, 2);
    assert_eq!(walled.pruned().total(), 2);
}

#[test]
fn degenerate_occluders_are_refused() {
    assert!(Occluder::aabb(Vec3::ONE, Vec3::ZERO).is_none());
    assert!(Occluder::aabb(Vec3::ZERO, Vec3::new(1.0, f32::NAN, 1.0)).is_none());
    assert!(Occluder::aabb(Vec3::ZERO, Vec3::new(f32::INFINITY, 1.0, 1.0)).is_none());
    assert!(Occluder::sphere(Vec3::ZERO, -1.0).is_none());
    assert!(Occluder::sphere(Vec3::ZERO, f32::NAN).is_none());
    assert!(Occluder::sphere(Vec3::splat(f32::INFINITY), 1.0).is_none());
}

#[test]
fn an_eye_inside_an_occluder_prunes_nothing() {
    // The eye inside a box, or inside a ball: no usable occluder, the
    // mirror stays (a tracer ray would start inside and meet the far side).
    let around = aabb([-1.0, 0.0, 3.0], [1.0, 2.0, 5.0]);
    assert_eq!(plan_behind(&[mirror()], &[around], 1).pruned().occluded, 0);
    let ball = Occluder::sphere(Vec3::new(0.0, 1.0, 4.0), 0.5).unwrap();
    assert_eq!(plan_behind(&[mirror()], &[ball], 1).pruned().occluded, 0);
}
