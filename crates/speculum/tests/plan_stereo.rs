//! Stereo plans: each eye's share is that eye's mono plan, to the bit;
//! passes one eye alone sees; the pair's constructor and its errors.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat4, UVec2, Vec2, Vec3, Vec4};
use speculum::plan::{
    Budgets, Camera, Eye, EyeView, Mirror, Occluder, Pass, PlanError, Portal, StereoPlan, Surface,
    World, build, build_world, plan_with_occluders,
};
use speculum::{DepthRange, look_at, perspective};

fn bits2(v: &[Vec2]) -> Vec<[u32; 2]> {
    v.iter().map(|p| p.to_array().map(f32::to_bits)).collect()
}

fn bits_mat(m: Mat4) -> [u32; 16] {
    m.to_cols_array().map(f32::to_bits)
}

fn bits4(v: &[Vec4]) -> Vec<[u32; 4]> {
    v.iter().map(|p| p.to_array().map(f32::to_bits)).collect()
}

/// Whether the eye's share holds the mono pass's eye fields, bit for bit,
/// and the stereo pass's common fields are the mono pass's.
fn same_bits(share: &EyeView, common: &Pass, mono: &Pass) -> bool {
    share.eye.to_array().map(f32::to_bits) == mono.eye.to_array().map(f32::to_bits)
        && bits_mat(share.view) == bits_mat(mono.view)
        && bits_mat(share.projection) == bits_mat(mono.projection)
        && bits2(&share.region) == bits2(&mono.region)
        && share.pixels == mono.pixels
        && share.scissor == mono.scissor
        && bits4(share.frustum.planes()) == bits4(mono.frustum.planes())
        && common.path == mono.path
        && common.mirror_path == mono.mirror_path
        && common
            .clip_plane
            .map(|p| p.to_vec4().to_array().map(f32::to_bits))
            == mono
                .clip_plane
                .map(|p| p.to_vec4().to_array().map(f32::to_bits))
        && common.magnify.to_bits() == mono.magnify.to_bits()
        && common.flips_winding == mono.flips_winding
        && common.stencil_ref == mono.stencil_ref
        && common.weight.to_array().map(f32::to_bits) == mono.weight.to_array().map(f32::to_bits)
}

/// Every pass of each eye's mono plan is in the stereo plan, with that
/// eye's share equal to it to the bit; and the stereo plan's passes are
/// exactly the union of the two mono plans' (no budget prunes here).
fn check_against_mono(stereo: &StereoPlan, world: &World, bounces: usize, budgets: &Budgets) {
    let by_path: BTreeMap<Vec<Surface>, usize> = stereo
        .passes()
        .iter()
        .map(|p| (p.common.path.clone(), p.common.id))
        .collect();
    assert_eq!(by_path.len(), stereo.passes().len(), "paths are unique");
    let mut union = BTreeSet::new();
    for eye in Eye::BOTH {
        let mono = build_world(&stereo.cameras()[eye], world, bounces, budgets).unwrap();
        for pass in mono.passes() {
            union.insert(pass.path.clone());
            let id = by_path
                .get(&pass.path)
                .unwrap_or_else(|| panic!("{eye:?}: mono pass {:?} missing", pass.path));
            let s = &stereo.passes()[*id];
            let share = s
                .eye(eye)
                .unwrap_or_else(|| panic!("{eye:?}: no share of {:?}", pass.path));
            let as_pass = s.eye_pass(eye).unwrap();
            assert!(
                same_bits(share, &as_pass, pass),
                "{eye:?}: {:?} differs from its mono pass",
                pass.path
            );
        }
    }
    let stereo_paths: BTreeSet<_> = by_path.into_keys().collect();
    assert_eq!(
        stereo_paths, union,
        "the pair's passes are the eyes' together"
    );
    for eye in Eye::BOTH {
        let mono = build_world(&stereo.cameras()[eye], world, bounces, budgets).unwrap();
        check_eye_plan(stereo, eye, &mono);
    }
}

/// A pass without its occluded lists, which a pair fills with what both
/// eyes cannot see.
fn unoccluded(pass: &Pass) -> Pass {
    Pass {
        occluded_mirrors: Vec::new(),
        occluded_portals: Vec::new(),
        ..pass.clone()
    }
}

/// The eye plan holds the passes where the eye has a share, numbered
/// depth-first with consistent parents and children; where it keeps the
/// same passes as `mono`, each equals the mono pass to the bit (its
/// occluded lists a part of the mono pass's). Returns whether it did.
fn check_eye_plan(stereo: &StereoPlan, eye: Eye, mono: &speculum::plan::Plan) -> bool {
    let drawn = stereo.eye_plan(eye);
    assert_eq!(drawn.camera(), &stereo.cameras()[eye]);
    assert_eq!(drawn.pruned(), stereo.pruned());
    let drawn_paths: Vec<_> = drawn.passes().iter().map(|p| p.path.clone()).collect();
    let shared: Vec<_> = stereo
        .passes()
        .iter()
        .filter(|p| p.eye(eye).is_some())
        .map(|p| p.common.path.clone())
        .collect();
    assert_eq!(
        drawn_paths, shared,
        "{eye:?}: the passes with a share, in order"
    );
    for (i, pass) in drawn.passes().iter().enumerate() {
        assert_eq!(pass.id, i);
        for &c in &pass.children {
            assert_eq!(drawn.passes()[c].parent, Some(i));
        }
        if let Some(parent) = pass.parent {
            assert!(drawn.passes()[parent].children.contains(&i));
        }
    }
    let mono_paths: Vec<_> = mono.passes().iter().map(|p| p.path.clone()).collect();
    if mono_paths != drawn_paths {
        return false;
    }
    for (d, m) in drawn.passes().iter().zip(mono.passes()) {
        assert_eq!(unoccluded(d), unoccluded(m), "{eye:?}: {:?}", d.path);
        assert!(
            d.occluded_mirrors
                .iter()
                .all(|i| m.occluded_mirrors.contains(i))
        );
        assert!(
            d.occluded_portals
                .iter()
                .all(|i| m.occluded_portals.contains(i))
        );
    }
    true
}

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
        .prop_filter_map("not zero", |(x, y, z)| Vec3::new(x, y, z).try_normalize())
}

fn up_for(n: Vec3) -> Vec3 {
    if n.y.abs() > 0.9 { Vec3::X } else { Vec3::Y }
}

/// A rectangular mirror on the walls of a room around the origin, facing
/// roughly inwards, sometimes magnifying.
fn any_mirror() -> impl Strategy<Value = Mirror> {
    (
        unit(),
        3.0f32..5.0,
        point(0.5),
        0.3f32..2.5,
        0.3f32..2.5,
        0.3f32..1.0,
        prop_oneof![Just(0.0f32), -0.1f32..0.1],
    )
        .prop_map(|(dir, r, tilt, w, h, refl, t)| {
            let n = (tilt - dir).try_normalize().unwrap_or(-dir);
            let m = Mirror::rectangle(dir * r, n, up_for(n), Vec2::new(w, h), Vec3::splat(refl))
                .unwrap();
            m.clone().with_magnify(t).unwrap_or(m)
        })
}

/// A pair of portals of one size, each leading to the other.
fn any_pair() -> impl Strategy<Value = Vec<Portal>> {
    (
        unit(),
        unit(),
        point(0.5),
        point(0.5),
        0.3f32..1.5,
        0.3f32..1.5,
    )
        .prop_map(|(da, db, ta, tb, w, h)| {
            let (a, b) = (da * 4.0, db * 4.0);
            let na = (ta - da).try_normalize().unwrap_or(-da);
            let nb = (tb - db).try_normalize().unwrap_or(-db);
            let half = Vec2::new(w, h);
            let t = Vec3::splat(0.95);
            vec![
                Portal::rectangle(a, na, up_for(na), half, t, 1).unwrap(),
                Portal::rectangle(b, nb, up_for(nb), half, t, 0).unwrap(),
            ]
        })
}

fn any_box() -> impl Strategy<Value = Occluder> {
    (point(2.5), (0.1f32..1.5, 0.1f32..1.5, 0.1f32..1.5))
        .prop_map(|(c, (x, y, z))| Occluder::aabb(c, c + Vec3::new(x, y, z)).unwrap())
}

fn point(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Two cameras: the usual pair from one camera and an IPD, or (a third of
/// the time) two unrelated cameras of one size, as a headset API may give.
fn any_cameras() -> impl Strategy<Value = Option<[Camera; 2]>> {
    (
        point(1.0),
        unit(),
        point(1.0),
        0.4f32..1.8,
        0.0f32..1.0,
        0u8..3,
        prop_oneof![
            Just(DepthRange::ZeroToOne),
            Just(DepthRange::ReverseZ),
            Just(DepthRange::NegOneToOne)
        ],
    )
        .prop_map(|(eye, look, other, fov, ipd, kind, depth)| {
            let target = look * 4.0;
            let size = UVec2::new(64, 48);
            let cam = |eye: Vec3, target: Vec3| {
                Camera::perspective(
                    look_at(eye, target, Vec3::Y)?,
                    fov,
                    0.05,
                    200.0,
                    size,
                    depth,
                )
            };
            let head = cam(eye, target)?;
            if kind == 0 {
                Some([head, cam(other, target)?])
            } else {
                head.stereo_pair(ipd)
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Random worlds of mirrors, a portal pair and boxes: each eye's share
    /// of the stereo plan is that eye's mono plan wherever the mono plan
    /// has the pass, to the bit, and the pair plans exactly the passes
    /// either eye's mono plan has.
    #[test]
    fn each_eye_is_its_mono_plan(
        cameras in any_cameras(),
        mirrors in proptest::collection::vec(any_mirror(), 1..9),
        pair in proptest::option::of(any_pair()),
        boxes in proptest::collection::vec(any_box(), 0..3),
        bounces in 1usize..5,
        min_pixels in prop_oneof![Just(0u64), Just(1), 2u64..400],
        dim in any::<bool>(),
    ) {
        let Some(cameras) = cameras else { return Ok(()) };
        let portals = pair.unwrap_or_default();
        let world = World { mirrors: &mirrors, portals: &portals, occluders: &boxes };
        let budgets = Budgets {
            max_passes: 1_000_000,
            min_pixels,
            min_weight: if dim { 0.3 } else { 0.0 },
            stencil_bits: 8,
        };
        let stereo = build_world(&cameras, &world, bounces, &budgets).unwrap();
        check_against_mono(&stereo, &world, bounces, &budgets);
        for pass in stereo.passes() {
            // Kept because some eye sees it with min_pixels pixel centres.
            prop_assert!(pass.eyes.iter().flatten().any(|e| e.pixels >= min_pixels));
            prop_assert_eq!(pass.common.stencil_ref as usize, pass.common.depth());
            for &c in &pass.common.children {
                let child = &stereo.passes()[c];
                prop_assert_eq!(child.common.parent, Some(pass.common.id));
                for eye in Eye::BOTH {
                    // An eye that sees nothing of a pass sees nothing of its children.
                    prop_assert!(pass.eye(eye).is_some() || child.eye(eye).is_none());
                }
            }
        }
    }
}

/// Two identical eyes (IPD 0) make the mono plan twice: every pass with
/// both shares equal to the mono pass, the same pruning counts and
/// stencil bits.
#[test]
fn a_pair_of_one_camera_is_the_mono_plan() {
    let view = look_at(Vec3::new(0.6, 2.0, 5.6), Vec3::new(0.0, 0.5, 0.0), Vec3::Y).unwrap();
    let cam = Camera::perspective(
        view,
        1.0,
        0.1,
        100.0,
        UVec2::new(160, 100),
        DepthRange::ZeroToOne,
    )
    .unwrap();
    let floor = Mirror::rectangle(
        Vec3::ZERO,
        Vec3::Y,
        Vec3::NEG_Z,
        Vec2::splat(3.0),
        Vec3::splat(0.55),
    )
    .unwrap();
    let left = Mirror::rectangle(
        Vec3::new(-3.0, 1.5, 0.0),
        Vec3::X,
        Vec3::Y,
        Vec2::new(2.0, 1.5),
        Vec3::splat(0.9),
    )
    .unwrap();
    let right = Mirror::rectangle(
        Vec3::new(3.0, 1.5, 0.0),
        Vec3::NEG_X,
        Vec3::Y,
        Vec2::new(2.0, 1.5),
        Vec3::splat(0.9),
    )
    .unwrap();
    let mirrors = [floor, left, right];
    let mono = build(&cam, &mirrors, 3, &Budgets::default()).unwrap();
    let pair = cam.stereo_pair(0.0).unwrap();
    let stereo = build(&pair, &mirrors, 3, &Budgets::default()).unwrap();
    assert!(mono.passes().len() > 4);
    assert_eq!(stereo.passes().len(), mono.passes().len());
    assert_eq!(stereo.pruned(), mono.pruned());
    assert_eq!(stereo.stencil_bits(), mono.stencil_bits());
    for (s, m) in stereo.passes().iter().zip(mono.passes()) {
        for eye in Eye::BOTH {
            assert_eq!(s.eye_pass(eye).as_ref(), Some(m));
        }
    }
    assert_eq!(stereo.ideal_cost_ratio(), mono.ideal_cost_ratio());
    for eye in Eye::BOTH {
        // Each eye draws the mono plan, whole: passes, pruning, camera.
        assert_eq!(stereo.eye_plan(eye), mono);
    }
}

/// The hand-worked scene below: eyes at x = -0.5 (left) and x = +0.5
/// (right), z = 0, looking down -z with a 90 degree square view and 100 x
/// 100 pixels, so at depth 1 an eye at x = e sees x in [e - 1, e + 1], and
/// a point (x, y, -1) lands on pixel ((x - e + 1) * 50, (1 - y) * 50).
fn wide_eyes() -> [Camera; 2] {
    let view = look_at(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y).unwrap();
    let proj = perspective(
        core::f32::consts::FRAC_PI_2,
        1.0,
        0.05,
        100.0,
        DepthRange::ZeroToOne,
    )
    .unwrap();
    let head = Camera::new(view, proj, UVec2::new(100, 100), DepthRange::ZeroToOne).unwrap();
    head.stereo_pair(1.0).unwrap()
}

/// The rectangle x in [x0, x1], y in [-0.24, 0.24] at z = -1, facing +z.
fn pane(x0: f32, x1: f32) -> Mirror {
    Mirror::new(
        vec![
            Vec3::new(x0, -0.24, -1.0),
            Vec3::new(x1, -0.24, -1.0),
            Vec3::new(x1, 0.24, -1.0),
            Vec3::new(x0, 0.24, -1.0),
        ],
        Vec3::splat(0.9),
    )
    .unwrap()
}

/// A mirror only the left eye sees: x in [-1.4, -1.1] is outside the
/// right eye's [-0.5, 1.5] at depth 1. In the left eye it covers pixels
/// x in [(-1.4 + 0.5 + 1) 50, (-1.1 + 0.5 + 1) 50] = [5, 20] (15 columns
/// of centres) and y in [(1 - 0.24) 50, (1 + 0.24) 50] = [38, 62] (24
/// rows): 360 pixel centres. The right eye's mono plan prunes it as
/// outside the parent; the pair keeps it, with no right share.
#[test]
fn a_mirror_only_the_left_eye_sees() {
    let eyes = wide_eyes();
    let mirrors = [pane(-1.4, -1.1)];
    let b = Budgets::default();
    let stereo = build(&eyes, &mirrors, 1, &b).unwrap();
    let right = build(&eyes[Eye::Right], &mirrors, 1, &b).unwrap();
    let left = build(&eyes[Eye::Left], &mirrors, 1, &b).unwrap();
    assert_eq!(right.passes().len(), 1);
    assert_eq!(right.pruned().outside_parent, 1);
    assert_eq!(stereo.passes().len(), 2);
    assert_eq!(stereo.pruned().total(), 0);
    let pass = &stereo.passes()[1];
    assert_eq!(pass.common.path, vec![Surface::Mirror(0)]);
    assert!(pass.eye(Eye::Right).is_none());
    let share = pass.eye(Eye::Left).unwrap();
    assert_eq!(share.pixels, 360);
    assert_eq!(pass.eye_pass(Eye::Left).as_ref(), Some(&left.passes()[1]));
    // Each eye draws what its mono plan has: the left eye the camera and
    // the mirror, the right eye the camera alone.
    assert!(check_eye_plan(&stereo, Eye::Left, &left));
    assert!(check_eye_plan(&stereo, Eye::Right, &right));
    assert_eq!(stereo.eye_plan(Eye::Right).passes().len(), 1);
    // The left virtual eye: (-0.5, 0, 0) reflected in z = -1 is (-0.5, 0, -2).
    assert!(close3(share.eye, Vec3::new(-0.5, 0.0, -2.0), 1e-6));
}

/// A mirror the right eye sees too small: x in [-1.1, -0.46]. The right
/// eye sees x in [-0.5, -0.46], pixels x in [0, 2]: 2 columns (centres
/// 0.5 and 1.5) of 24 rows, 48 centres, under min_pixels = 100; the left
/// eye sees all of it, pixels x in [20, 52], 32 columns, 768 centres. The pair keeps the
/// pass with the right eye's small share; the right eye's mono plan
/// prunes it as too small.
#[test]
fn a_pass_too_small_in_one_eye_is_kept_for_the_other() {
    let eyes = wide_eyes();
    let mirrors = [pane(-1.1, -0.46)];
    let b = Budgets {
        min_pixels: 100,
        ..Budgets::default()
    };
    let stereo = build(&eyes, &mirrors, 1, &b).unwrap();
    let right = build(&eyes[Eye::Right], &mirrors, 1, &b).unwrap();
    assert_eq!((right.passes().len(), right.pruned().too_small), (1, 1));
    assert_eq!(stereo.passes().len(), 2);
    let pass = &stereo.passes()[1];
    assert_eq!(pass.eye(Eye::Right).map(|e| e.pixels), Some(48));
    assert_eq!(pass.eye(Eye::Left).map(|e| e.pixels), Some(768));
    assert_eq!(pass.pixels(), 48 + 768);
    // The right eye draws the pass its mono plan prunes, with its 48 centres.
    assert!(!check_eye_plan(&stereo, Eye::Right, &right));
    let drawn = stereo.eye_plan(Eye::Right);
    assert_eq!(drawn.passes().len(), 2);
    assert_eq!(drawn.passes()[1].pixels, 48);
    assert_eq!(drawn.passes()[0].children, vec![1]);
    // With both eyes under the budget, the pair prunes it as too small.
    let b = Budgets {
        min_pixels: 1000,
        ..Budgets::default()
    };
    let stereo = build(&eyes, &mirrors, 1, &b).unwrap();
    assert_eq!(stereo.passes().len(), 1);
    assert_eq!(stereo.pruned().too_small, 1);
    assert_eq!(stereo.pruned().total(), 1);
}

/// The side mirror of the one-eye tests: in the plane x = 0 facing -x, 1
/// by 0.5 (half sizes) around (0, 0, -2).
fn side_mirror() -> Mirror {
    Mirror::rectangle(
        Vec3::new(0.0, 0.0, -2.0),
        Vec3::NEG_X,
        Vec3::Y,
        Vec2::new(1.0, 0.5),
        Vec3::splat(0.9),
    )
    .unwrap()
}

/// A mirror in the plane x = 0 facing -x (the left eye's side), at depth
/// 1 to 3: it faces the left eye (signed distance 0.5) and turns its back
/// on the right one (-0.5). The left virtual eye is (0.5, 0, 0).
#[test]
fn a_mirror_facing_one_eye() {
    let eyes = wide_eyes();
    let side = side_mirror();
    let mirrors = [side];
    let b = Budgets::default();
    let right = build(&eyes[Eye::Right], &mirrors, 1, &b).unwrap();
    assert_eq!((right.passes().len(), right.pruned().back_facing), (1, 1));
    let stereo = build(&eyes, &mirrors, 1, &b).unwrap();
    assert_eq!(stereo.passes().len(), 2);
    let pass = &stereo.passes()[1];
    assert!(pass.eye(Eye::Right).is_none());
    assert!(close3(
        pass.eye(Eye::Left).unwrap().eye,
        Vec3::new(0.5, 0.0, 0.0),
        1e-6
    ));
    assert!(pass.common.flips_winding);
}

/// A mirror at z = -3 (x, y in [-0.5, 0.5]) behind occluders at z in
/// [-1.1, -1]. Seen from the left eye (-0.5, 0, 0), the mirror's corners
/// cross z = -1.1 at x = -0.5 + (x + 0.5) 1.1 / 3 in [-0.5, -0.13] and
/// |y| <= 0.18; from the right eye, x in [0.13, 0.5]. The box x in
/// [-0.8, 0] hides it from the left eye only: the pair keeps the pass for
/// the right eye (no left share). With the box x in [0, 0.8] beside it,
/// the wall hides it from both eyes: pruned once, as occluded.
#[test]
fn occluders_judge_each_eye() {
    let eyes = wide_eyes();
    let mirror = Mirror::rectangle(
        Vec3::new(0.0, 0.0, -3.0),
        Vec3::Z,
        Vec3::Y,
        Vec2::splat(0.5),
        Vec3::splat(0.9),
    )
    .unwrap();
    let mirrors = [mirror];
    let b = Budgets::default();
    let left_box = Occluder::aabb(Vec3::new(-0.8, -0.5, -1.1), Vec3::new(0.0, 0.5, -1.0)).unwrap();
    let right_box = Occluder::aabb(Vec3::new(0.0, -0.5, -1.1), Vec3::new(0.8, 0.5, -1.0)).unwrap();

    let one = [left_box];
    let mono_left = plan_with_occluders(&eyes[Eye::Left], &mirrors, &one, 1, &b).unwrap();
    let mono_right = plan_with_occluders(&eyes[Eye::Right], &mirrors, &one, 1, &b).unwrap();
    assert_eq!(
        (mono_left.passes().len(), mono_left.pruned().occluded),
        (1, 1)
    );
    assert_eq!(mono_right.passes().len(), 2);
    let stereo = plan_with_occluders(&eyes, &mirrors, &one, 1, &b).unwrap();
    assert_eq!(stereo.passes().len(), 2);
    assert_eq!(stereo.pruned().occluded, 0);
    assert!(stereo.passes()[1].eye(Eye::Left).is_none());
    assert_eq!(
        stereo.passes()[1].eye_pass(Eye::Right).as_ref(),
        Some(&mono_right.passes()[1])
    );
    assert!(stereo.passes()[0].common.occluded_mirrors.is_empty());

    let wall = [left_box, right_box];
    let stereo = plan_with_occluders(&eyes, &mirrors, &wall, 1, &b).unwrap();
    assert_eq!(stereo.passes().len(), 1);
    assert_eq!(stereo.pruned().occluded, 1);
    assert_eq!(stereo.passes()[0].common.occluded_mirrors, vec![0]);
}

/// The mirror of `a_mirror_facing_one_eye` (plane x = 0, facing the left
/// eye, z in [-3, -1]) behind the slab x in [-0.3, -0.2] (y in [-1, 1], z
/// in [-2.5, -0.3]): every ray from the left eye (-0.5, 0, 0) to the
/// mirror crosses x in [-0.3, -0.2] at t in [0.4, 0.6], where z is in
/// [-1.8, -0.4] and |y| <= 0.3, inside the slab. The left eye's mono plan
/// prunes it as occluded, the right's as back-facing. The pair prunes it
/// once, as back-facing: occluded only when hidden in every eye, so it is
/// not listed in `occluded_mirrors` (the right eye may see its back).
#[test]
fn hidden_in_one_eye_and_facing_away_from_the_other() {
    let eyes = wide_eyes();
    let side = side_mirror();
    let mirrors = [side];
    let slab = [Occluder::aabb(Vec3::new(-0.3, -1.0, -2.5), Vec3::new(-0.2, 1.0, -0.3)).unwrap()];
    let b = Budgets::default();
    let left = plan_with_occluders(&eyes[Eye::Left], &mirrors, &slab, 1, &b).unwrap();
    assert_eq!((left.passes().len(), left.pruned().occluded), (1, 1));
    assert_eq!(left.passes()[0].occluded_mirrors, vec![0]);
    let right = plan_with_occluders(&eyes[Eye::Right], &mirrors, &slab, 1, &b).unwrap();
    assert_eq!((right.passes().len(), right.pruned().back_facing), (1, 1));
    let stereo = plan_with_occluders(&eyes, &mirrors, &slab, 1, &b).unwrap();
    assert_eq!(stereo.passes().len(), 1);
    assert_eq!(stereo.pruned().back_facing, 1);
    assert_eq!(stereo.pruned().total(), 1);
    assert!(stereo.passes()[0].common.occluded_mirrors.is_empty());
}

/// The usual pair: eyes IPD apart along the camera's right vector, the
/// view axes parallel (the same rotation), the same projection.
#[test]
fn the_headset_pair_moves_the_eyes_along_the_right_vector() {
    // Looking from (1, 2, 3) towards (1, 2, -1) then turned: look at a point
    // off to the side, so the right vector is not an axis.
    let eye = Vec3::new(1.0, 2.0, 3.0);
    let target = Vec3::new(4.0, 1.0, -1.0);
    let view = look_at(eye, target, Vec3::Y).unwrap();
    let head = Camera::perspective(
        view,
        1.1,
        0.1,
        50.0,
        UVec2::new(90, 60),
        DepthRange::ReverseZ,
    )
    .unwrap();
    // Independent: the right vector is forward x up, normalized.
    let forward = (target - eye).normalize();
    let r = forward.cross(Vec3::Y).normalize();
    let [left, right] = head.stereo_pair(0.07).unwrap();
    assert!(close3(left.eye(), eye - r * 0.035, 1e-5));
    assert!(close3(right.eye(), eye + r * 0.035, 1e-5));
    // Parallel axes: the same view rotation, and it is look_at's from the
    // moved eye towards the moved target.
    for (cam, s) in [(left, -0.035f32), (right, 0.035)] {
        let expected = look_at(eye + r * s, target + r * s, Vec3::Y).unwrap();
        assert!(close_mat(cam.view, expected, 1e-5));
        assert_eq!(cam.projection, head.projection);
        assert_eq!(
            (cam.viewport, cam.depth_range),
            (head.viewport, head.depth_range)
        );
    }
    assert!(head.stereo_pair(f32::NAN).is_none());
    assert!(head.stereo_pair(-0.01).is_none());
}

/// Cameras of different sizes or depth conventions are refused, naming both.
#[test]
fn mismatched_eyes_are_refused() {
    let view = look_at(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y).unwrap();
    let make = |size: UVec2, depth: DepthRange| {
        Camera::perspective(view, 1.0, 0.1, 10.0, size, depth).unwrap()
    };
    let a = make(UVec2::new(64, 48), DepthRange::ZeroToOne);
    let b = make(UVec2::new(64, 50), DepthRange::ZeroToOne);
    let c = make(UVec2::new(64, 48), DepthRange::ReverseZ);
    let err = build(&[a, b], &[], 1, &Budgets::default()).unwrap_err();
    assert_eq!(
        err,
        PlanError::ViewportsDiffer {
            left: UVec2::new(64, 48),
            right: UVec2::new(64, 50)
        }
    );
    assert!(err.to_string().contains("64x48 (left) and 64x50 (right)"));
    assert_eq!(
        build(&[a, c], &[], 1, &Budgets::default()).unwrap_err(),
        PlanError::DepthRangesDiffer {
            left: DepthRange::ZeroToOne,
            right: DepthRange::ReverseZ
        }
    );
    // The mono checks apply as well.
    let zero = Budgets {
        max_passes: 0,
        ..Budgets::default()
    };
    assert_eq!(
        build(&[a, a], &[], 1, &zero).unwrap_err(),
        PlanError::InvalidBudget
    );
}
