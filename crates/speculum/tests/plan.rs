//! The interreflection planner: pass counts, virtual eyes, regions, stencil
//! bits, pruning, budgets.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat4, UVec2, Vec2, Vec3};
use speculum::plan::{Budgets, Camera, Mirror, Pass, Plan, PlanError, build};
use speculum::{DepthRange, look_at, perspective};

fn camera(eye: Vec3, target: Vec3, fov: f32, aspect: f32, size: UVec2) -> Camera {
    let view = look_at(eye, target, Vec3::Y).unwrap();
    let proj = perspective(fov, aspect, 0.05, 5000.0, DepthRange::ZeroToOne).unwrap();
    Camera::new(view, proj, size, DepthRange::ZeroToOne).unwrap()
}

/// A rectangle centred at `c` facing `n` (its front, reflecting side),
/// vertices counter-clockwise seen from the front: right = up x n.
fn rect(c: Vec3, n: Vec3, up: Vec3, half_w: f32, half_h: f32, reflectance: f32) -> Mirror {
    let right = up.cross(n).normalize();
    let up = n.cross(right);
    let v = vec![
        c - right * half_w - up * half_h,
        c + right * half_w - up * half_h,
        c + right * half_w + up * half_h,
        c - right * half_w + up * half_h,
    ];
    Mirror::new(v, Vec3::splat(reflectance)).unwrap()
}

/// Prunes nothing that has a non-empty region.
fn everything() -> Budgets {
    Budgets {
        max_passes: 100_000,
        min_pixels: 0,
        min_weight: 0.0,
        stencil_bits: 16,
    }
}

/// A corridor: mirror 0 the wall x = 0 facing +x, mirror 1 the wall x = L
/// facing -x, both from z = +5 (behind the camera) to z = -2000 and y from
/// -1 to 3. The eye at (e, 1, 0) looks down the corridor (-z), so it sees
/// both walls at grazing angles, and in each the other, and so on: the
/// images converge on the vanishing point. (A pinhole camera with a view
/// narrower than 180 degrees cannot see two facing mirrors by looking at
/// either one: the other is behind it. Looking along them, it can.)
fn corridor(l: f32, e: f32) -> (Camera, Vec<Mirror>) {
    let z0 = 5.0;
    let z1 = -2000.0;
    let (zc, hz) = (0.5 * (z0 + z1), 0.5 * (z0 - z1));
    let left = rect(Vec3::new(0.0, 1.0, zc), Vec3::X, Vec3::Y, hz, 2.0, 0.9);
    let right = rect(Vec3::new(l, 1.0, zc), -Vec3::X, Vec3::Y, hz, 2.0, 0.9);
    let cam = camera(
        Vec3::new(e, 1.0, 0.0),
        Vec3::new(e, 1.0, -1.0),
        1.2,
        1.5,
        UVec2::new(320, 200),
    );
    (cam, vec![left, right])
}

/// Independent: the smallest b with 2^b >= d + 1, i.e. ceil(log2(d + 1)).
fn bits_for(depth: usize) -> u32 {
    let mut b = 0;
    while (1usize << b) < depth + 1 {
        b += 1;
    }
    b
}

/// Whether the convex pixel polygon contains `p`, within `tol` pixels.
fn poly_contains(poly: &[Vec2], p: Vec2, tol: f32) -> bool {
    let area: f32 = (0..poly.len())
        .map(|i| poly[i].perp_dot(poly[(i + 1) % poly.len()]))
        .sum();
    (0..poly.len()).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        area.signum() * (b - a).perp_dot(p - a) >= -tol * (b - a).length()
    })
}

/// Structural checks every plan must pass.
fn check_tree(p: &Plan, reflectances: &[f32]) {
    let passes = p.passes();
    assert!(passes[0].mirror_path.is_empty() && passes[0].parent.is_none());
    for pass in passes {
        assert_eq!(
            pass.id,
            passes.iter().position(|q| std::ptr::eq(q, pass)).unwrap()
        );
        assert_eq!(pass.stencil_ref as usize, pass.depth());
        assert_eq!(pass.flips_winding, pass.depth() % 2 == 1);
        let w: f32 = pass.mirror_path.iter().map(|&m| reflectances[m]).product();
        assert!(
            close(pass.weight.x, w, 1e-5)
                && close(pass.weight.y, w, 1e-5)
                && close(pass.weight.z, w, 1e-5)
        );
        for &c in &pass.children {
            let child = &passes[c];
            assert_eq!(child.parent, Some(pass.id));
            assert!(c > pass.id, "depth-first: parents first");
            assert_eq!(child.mirror_path[..pass.depth()], pass.mirror_path[..]);
            assert_ne!(
                child.mirror(),
                pass.mirror(),
                "a mirror is never its own child"
            );
            // The child's region lies inside its parent's.
            for v in &child.region {
                assert!(
                    poly_contains(&pass.region, *v, 1e-2),
                    "{v:?} outside the parent's region"
                );
            }
            // The scissor contains the region.
            for v in &child.region {
                let s = child.scissor;
                assert!(v.x >= s.x as f32 - 1e-3 && v.x <= (s.x + s.width) as f32 + 1e-3);
                assert!(v.y >= s.y as f32 - 1e-3 && v.y <= (s.y + s.height) as f32 + 1e-3);
            }
        }
    }
    assert_eq!(p.stencil_bits(), bits_for(p.max_depth()));
}

/// Two facing mirrors the eye sees both of (the corridor): k = 2, so
/// sum_{m=1..n} 2 * 1^(m-1) = 2n reflection passes, plus the camera's own.
#[test]
fn corridor_pass_count_and_virtual_eyes() {
    let (l, e) = (2.0, 0.6);
    let (cam, mirrors) = corridor(l, e);
    for n in [1usize, 2, 3, 5, 8] {
        let p = build(&cam, &mirrors, n, &everything()).unwrap();
        assert_eq!(p.passes().len(), 1 + 2 * n, "n = {n}");
        assert_eq!(p.max_depth(), n);
        check_tree(&p, &[0.9, 0.9]);
        // Virtual eyes at x = 2 j L + (-1)^m e. Reflections: R_0 x = -x,
        // R_1 x = 2L - x. Starting with mirror 0: -e, 2L + e, -2L - e,
        // 4L + e, ..., j = (-1)^m floor(m/2). Starting with mirror 1:
        // 2L - e, -2L + e, 4L - e, ..., j = (-1)^(m+1) ceil(m/2).
        for pass in &p.passes()[1..] {
            let m = pass.depth() as i32;
            let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
            let j = if pass.mirror_path[0] == 0 {
                sign as i32 * (m / 2)
            } else {
                -(sign as i32) * ((m + 1) / 2)
            };
            let expected_x = 2.0 * j as f32 * l + sign * e;
            assert!(
                close(pass.eye.x, expected_x, 1e-4),
                "{:?}: {} vs {}",
                pass.mirror_path,
                pass.eye.x,
                expected_x
            );
            assert!(close(pass.eye.y, 1.0, 1e-5) && close(pass.eye.z, 0.0, 1e-4));
            // Paths alternate.
            assert!(pass.mirror_path.windows(2).all(|w| w[0] != w[1]));
        }
    }
}

/// Two facing mirrors, the eye between them looking at one: the other is
/// behind the camera, so the paths are [0], [0, 1], [0, 1, 0], ...: n passes.
/// Pruned: the camera's own candidate 1 (off screen, `outside_parent`).
#[test]
fn facing_pair_seen_once_gives_n_passes() {
    let cam = camera(
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, -1.0),
        1.2,
        1.0,
        UVec2::new(64, 64),
    );
    let front = rect(Vec3::new(0.0, 1.0, -2.0), Vec3::Z, Vec3::Y, 2.0, 2.0, 0.5);
    let back = rect(Vec3::new(0.0, 1.0, 2.0), -Vec3::Z, Vec3::Y, 2.0, 2.0, 0.5);
    let mirrors = [front, back];
    for n in 1..=12 {
        let p = build(&cam, &mirrors, n, &everything()).unwrap();
        assert_eq!(p.passes().len(), n + 1, "n = {n}");
        let path: Vec<usize> = (0..n).map(|i| i % 2).collect();
        assert_eq!(p.passes()[n].mirror_path, path);
        assert_eq!(p.pruned().outside_parent, 1);
        assert_eq!(p.pruned().total(), 1);
        check_tree(&p, &[0.5, 0.5]);
        // Virtual eyes between mirrors at z = -2 and z = 2 (L = 4 from z = -2,
        // eye at e = 2 from it): z + 2 = 2 j L + (-1)^m e, the corridor formula.
        let last = &p.passes()[n];
        let z = last.eye.z + 2.0;
        let m = n as i32;
        let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
        let j = sign as i32 * (m / 2);
        assert!(
            close(z, 2.0 * j as f32 * 4.0 + sign * 2.0, 1e-4),
            "n = {n}: {z}"
        );
    }
    // Pruning reasons. Dim: weight 0.5^m, min_weight 0.2: depths 1 and 2
    // kept (0.5, 0.25), the depth-3 candidate too dim.
    let budgets = Budgets {
        min_weight: 0.2,
        ..everything()
    };
    let p = build(&cam, &mirrors, 10, &budgets).unwrap();
    assert_eq!(p.passes().len(), 3);
    assert_eq!(p.pruned().too_dim, 1);
    // Too small: no region covers 64 * 64 + 1 pixel centres.
    let budgets = Budgets {
        min_pixels: 64 * 64 + 1,
        ..everything()
    };
    let p = build(&cam, &mirrors, 10, &budgets).unwrap();
    assert_eq!(p.passes().len(), 1);
    assert_eq!((p.pruned().too_small, p.pruned().outside_parent), (1, 1));
    // Budget: 3 passes (camera included); the next candidate is cut.
    let budgets = Budgets {
        max_passes: 3,
        ..everything()
    };
    let p = build(&cam, &mirrors, 10, &budgets).unwrap();
    assert_eq!(p.passes().len(), 3);
    assert_eq!(p.pruned().budget, 1);
    // Back-facing: the same pair with the front mirror turned round.
    let turned = rect(Vec3::new(0.0, 1.0, -2.0), -Vec3::Z, Vec3::Y, 2.0, 2.0, 0.5);
    let p = build(&cam, &[turned, mirrors[1].clone()], 10, &everything()).unwrap();
    assert_eq!(p.passes().len(), 1);
    assert_eq!((p.pruned().back_facing, p.pruned().outside_parent), (1, 1));
}

/// Depth n needs ceil(log2(n + 1)) bits: n = 3 fits 2 bits, n = 4 needs 3.
#[test]
fn stencil_bits_budget() {
    let (cam, mirrors) = corridor(2.0, 0.6);
    let b = Budgets {
        stencil_bits: 2,
        ..everything()
    };
    assert_eq!(build(&cam, &mirrors, 3, &b).unwrap().stencil_bits(), 2);
    assert_eq!(
        build(&cam, &mirrors, 4, &b),
        Err(PlanError::StencilBits {
            needed: 3,
            available: 2
        })
    );
    for n in 0..20 {
        let p = build(&cam, &mirrors, n, &everything()).unwrap();
        assert_eq!(p.stencil_bits(), bits_for(n), "n = {n}");
    }
    assert_eq!(
        build(
            &cam,
            &mirrors,
            3,
            &Budgets {
                max_passes: 0,
                ..everything()
            }
        ),
        Err(PlanError::InvalidBudget)
    );
}

/// Three mirrors: the walls of a tube with an equilateral cross-section,
/// the eye on its axis looking down it. Seen from the axis, the unfolded
/// images of the walls tile the plane around the vanishing point, and
/// (ignoring occlusion, as the planner does: the stencil and depth test
/// resolve it) every word of walls without an immediate repeat has a
/// non-empty region for small depths: 3 * 2^(m-1) passes at depth m.
///
/// Why no deeper: with flat mirrors an unfolded path is a straight ray
/// crossing images of the walls; a word like [a, b, a, b, a, ...] needs the
/// ray to keep crossing images of a and b alternately, which a straight ray
/// in the triangle tiling does only for a bounded number of crossings
/// unless it runs parallel to the third family of lines. The number of
/// realisable words grows polynomially in the depth (polygonal billiards
/// have zero entropy), so sum k (k-1)^(m-1) cannot hold for k >= 3 at all
/// depths. This test finds how far it holds here, n = 3, and checks it
/// (at n = 4 the planner finds 18 depth-4 passes, not 24: the six words
/// [a, b, a, b] are back-facing, correctly).
#[test]
fn triangular_tube_all_words() {
    let r = 1.0; // inradius: walls at distance 1 from the axis
    let mut mirrors = Vec::new();
    for i in 0..3 {
        let a = i as f32 * core::f32::consts::TAU / 3.0;
        let out = Vec3::new(a.cos(), a.sin(), 0.0);
        let half = r * 3f32.sqrt(); // half the side of the triangle
        mirrors.push(rect(
            out * r + Vec3::new(0.0, 0.0, -1000.0),
            -out,
            Vec3::Z,
            half,
            1005.0,
            0.9,
        ));
    }
    let cam = camera(Vec3::ZERO, -Vec3::Z, 1.6, 1.0, UVec2::new(256, 256));
    let refl = [0.9; 3];
    let mut expected = 1;
    for n in 1..=3 {
        expected += 3 * (1 << (n - 1));
        let p = build(&cam, &mirrors, n, &everything()).unwrap();
        assert_eq!(p.passes().len(), expected, "n = {n}");
        check_tree(&p, &refl);
    }
}

/// 1000 mirrors and 1000 bounces with the default budgets: the plan stays
/// within the pass budget (and so within 8 stencil bits). A ring of 1000
/// narrow mirrors around the eye gives more depth-1 candidates than the 255
/// reflection passes the budget allows, so it stops at depth 1 and says so
/// in `pruned().budget`.
#[test]
fn thousand_mirrors_thousand_bounces() {
    let mut mirrors = Vec::new();
    for i in 0..1000 {
        let a = i as f32 * core::f32::consts::TAU / 1000.0;
        let out = Vec3::new(a.cos(), 0.0, a.sin());
        mirrors.push(rect(out * 10.0 + Vec3::Y, -out, Vec3::Y, 0.03, 1.0, 0.95));
    }
    let cam = camera(
        Vec3::new(0.3, 1.0, 0.2),
        Vec3::new(0.0, 1.0, -5.0),
        1.3,
        1.5,
        UVec2::new(320, 200),
    );
    let b = Budgets::default();
    let p = build(&cam, &mirrors, 1000, &b).unwrap();
    assert!(p.passes().len() <= b.max_passes);
    assert!(p.passes().len() > 100, "{}", p.passes().len());
    assert!(p.stencil_bits() <= 8);
    assert!(p.pruned().budget > 0, "{:?}", p.pruned());
    assert_eq!(p.max_depth(), 1);
    check_tree(&p, &[0.95; 1000]);
    // Depth, not breadth: the corridor at 1000 bounces with perfect mirrors
    // fills the budget with two chains, 255 reflection passes, so its depth
    // is between 128 (the chains level) and 255.
    let (cam, mut mirrors) = corridor(2.0, 0.6);
    for m in &mut mirrors {
        *m = Mirror::new(m.vertices().to_vec(), Vec3::ONE).unwrap();
    }
    let p = build(&cam, &mirrors, 1000, &b).unwrap();
    assert_eq!(p.passes().len(), b.max_passes);
    assert!((128..=255).contains(&p.max_depth()), "{}", p.max_depth());
    assert_eq!(p.stencil_bits(), 8);
    assert!(p.pruned().budget > 0);
    check_tree(&p, &[1.0, 1.0]);
}

fn any_mirror() -> impl Strategy<Value = Option<Mirror>> {
    prop_oneof![
        (point(20.0), unit(), 0.01f32..5.0, 0.01f32..5.0, 0.0f32..1.0).prop_map(
            |(c, n, w, h, r)| Some(rect(
                c,
                n,
                if n.y.abs() > 0.9 { Vec3::X } else { Vec3::Y },
                w,
                h,
                r
            ))
        ),
        proptest::collection::vec(any_vec3(), 0..6).prop_map(|v| Mirror::new(v, Vec3::ONE).ok()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Random scenes: plans are trees with nested regions, never panic, and
    /// all their matrices are finite.
    #[test]
    fn random_scenes(eye in point(10.0), target in point(10.0), mirrors in proptest::collection::vec(any_mirror(), 0..8),
                     n in 0usize..6, min_pixels in 0u64..3, max_passes in 1usize..200, fov in 0.3f32..2.5) {
        let Some(view) = look_at(eye, target, Vec3::Y) else { return Ok(()) };
        let proj = perspective(fov, 1.3, 0.05, 500.0, DepthRange::ReverseZ).unwrap();
        let cam = Camera::new(view, proj, UVec2::new(96, 64), DepthRange::ReverseZ).unwrap();
        let mirrors: Vec<Mirror> = mirrors.into_iter().flatten().collect();
        let refl: Vec<f32> = mirrors.iter().map(|m| m.reflectance().x).collect();
        let b = Budgets { max_passes, min_pixels, min_weight: 0.0, stencil_bits: 8 };
        let p = build(&cam, &mirrors, n, &b).unwrap();
        prop_assert!(p.passes().len() <= max_passes.max(1));
        for pass in p.passes() {
            prop_assert!(pass.view.is_finite() && pass.projection.is_finite() && pass.eye.is_finite());
            prop_assert!(pass.depth() <= n);
            if pass.depth() > 0 {
                prop_assert!(pass.pixels >= min_pixels);
            }
        }
        check_tree(&p, &refl);
    }

    #[test]
    fn no_panic_any_bits(view in any_mat4(), proj in any_mat4(), size in (any::<u32>(), any::<u32>()),
                         mirrors in proptest::collection::vec(proptest::collection::vec(any_vec3(), 3..5), 0..4),
                         n in 0usize..5, w in any_f32(), max_passes in 0usize..50) {
        // Arbitrary bits rarely make a perspective projection, which Camera
        // requires; fall back to a real one so the planner still runs on the
        // arbitrary view and mirrors.
        let viewport = UVec2::new(size.0 % 4096, size.1 % 4096);
        let fallback = perspective(1.0, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
        let Some(cam) = Camera::new(view, proj, viewport, DepthRange::ZeroToOne)
            .or_else(|| Camera::new(view, fallback, viewport, DepthRange::ZeroToOne)) else { return Ok(()) };
        let mirrors: Vec<Mirror> = mirrors.into_iter().filter_map(|v| Mirror::new(v, Vec3::ONE).ok()).collect();
        let b = Budgets { max_passes, min_pixels: 0, min_weight: w, stencil_bits: 8 };
        if let Ok(p) = build(&cam, &mirrors, n, &b) {
            for pass in p.passes() {
                prop_assert!(pass.view.is_finite() && pass.projection.is_finite());
            }
            let _: &Pass = p.deepest_pass_at(Vec2::new(1.0, 1.0));
        }
    }
}

/// Reflection passes do not stop at the camera's far plane: only primary
/// rays do (scene-format.md). Camera at (0, 1, 0) looking down -z with
/// far = 3; mirror A at z = -2 facing +z. Pass [A] has its virtual eye at
/// z = -4 and shows world points in front of A, such as (0, 1, 1): 5 units
/// from the virtual eye, beyond `far`, yet inside the pass's depth range.
/// Also a mirror that faces the eye from behind the camera is off screen
/// (`outside_parent`), and a camera without a perspective projection is
/// refused.
#[test]
fn reflection_passes_see_beyond_the_far_plane() {
    for depth in [
        DepthRange::NegOneToOne,
        DepthRange::ZeroToOne,
        DepthRange::ReverseZ,
    ] {
        let view = look_at(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, -1.0), Vec3::Y).unwrap();
        let proj = perspective(1.2, 1.0, 0.05, 3.0, depth).unwrap();
        let cam = Camera::new(view, proj, UVec2::new(64, 64), depth).unwrap();
        let a = rect(Vec3::new(0.0, 1.0, -2.0), Vec3::Z, Vec3::Y, 2.0, 2.0, 0.9);
        let p = build(&cam, &[a], 1, &Budgets::default()).unwrap();
        let pass = &p.passes()[1];
        assert!(close(pass.eye.z, -4.0, 1e-5));
        let c = pass.projection * pass.view * Vec3::new(0.0, 1.0, 1.0).extend(1.0);
        let z = c.z / c.w;
        let (lo, hi) = match depth {
            DepthRange::NegOneToOne => (-1.0, 1.0),
            _ => (0.0, 1.0),
        };
        assert!(
            c.w > 0.0 && z > lo && z < hi,
            "{depth:?}: depth {z} outside [{lo}, {hi}]"
        );
        // The same point seen directly is beyond the camera's far plane.
        let direct = proj * view * Vec3::new(0.0, 1.0, -3.5).extend(1.0);
        let far_side = match depth {
            DepthRange::ReverseZ => direct.z / direct.w < 0.0,
            _ => direct.z / direct.w > 1.0,
        };
        assert!(far_side, "{depth:?}");
    }
    let view = look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y).unwrap();
    assert!(
        Camera::new(
            view,
            Mat4::IDENTITY,
            UVec2::new(8, 8),
            DepthRange::ZeroToOne
        )
        .is_none()
    );
}

/// Reflectances outside [0, 1] (or NaN) are refused: the planner's claim
/// that value never grows down a path rests on them.
#[test]
fn mirror_reflectance_is_checked() {
    use speculum::plan::MirrorError;
    let v = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
    assert!(Mirror::new(v.clone(), Vec3::new(1.0, 0.0, 0.5)).is_ok());
    for bad in [
        Vec3::new(1.5, 0.5, 0.5),
        Vec3::new(-0.1, 0.5, 0.5),
        Vec3::new(f32::NAN, 0.5, 0.5),
    ] {
        assert_eq!(Mirror::new(v.clone(), bad), Err(MirrorError::Reflectance));
    }
    assert!(matches!(
        Mirror::new(v[..2].to_vec(), Vec3::ONE),
        Err(MirrorError::Polygon(_))
    ));
}

/// Two wall panes side by side and one in front: worked by hand. The eye
/// at (0, 1, 4) looks down -z with a 1.2 rad view, square, 64 pixels: at
/// distance 6 (the wall z = -2) the view is 2 * 6 * tan(0.6) = 8.21 units
/// wide, 7.8 pixels per unit, centre column 32. Pane 0, x in [-2, -1]:
/// columns 16.4..24.2; pane 1, x in [1, 2]: 39.8..47.6 (apart). Pane 2 at
/// z = -1.9 (distance 5.9, 7.93 px per unit), x in [-0.5, 0.5]: columns
/// 28.0..36.0, apart from both; widened to x in [-1.5, 1.5]: 20.1..43.9,
/// overlapping both, pane 0 first.
#[test]
fn overlapping_children_by_hand() {
    let cam = camera(
        Vec3::new(0.0, 1.0, 4.0),
        Vec3::new(0.0, 1.0, 0.0),
        1.2,
        1.0,
        UVec2::new(64, 64),
    );
    let pane = |x: f32, half_w: f32, z: f32| {
        rect(Vec3::new(x, 1.0, z), Vec3::Z, Vec3::Y, half_w, 0.5, 0.9)
    };
    let apart = [
        pane(-1.5, 0.5, -2.0),
        pane(1.5, 0.5, -2.0),
        pane(0.0, 0.5, -1.9),
    ];
    let p = build(&cam, &apart, 1, &everything()).unwrap();
    assert_eq!(p.passes()[0].children.len(), 3);
    assert_eq!(p.overlapping_children(0), None);
    let wide = [
        pane(-1.5, 0.5, -2.0),
        pane(1.5, 0.5, -2.0),
        pane(0.0, 1.5, -1.9),
    ];
    let p = build(&cam, &wide, 1, &everything()).unwrap();
    let (a, b) = p.overlapping_children(0).unwrap();
    let mirrors = (p.passes()[a].mirror(), p.passes()[b].mirror());
    assert_eq!(mirrors, (Some(0), Some(2)));
    // A pass without children, and a pass that does not exist.
    assert_eq!(p.overlapping_children(a), None);
    assert_eq!(p.overlapping_children(p.passes().len()), None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Against the rectangles' edges: a pair of children overlaps when
    /// neither lies wholly left, right, above or below the other (the
    /// background technique's test), and the first such pair is returned.
    #[test]
    fn overlapping_children_agrees_with_edge_test(eye in point(10.0), target in point(10.0),
                                                  mirrors in proptest::collection::vec(any_mirror(), 0..8),
                                                  n in 1usize..3) {
        let Some(view) = look_at(eye, target, Vec3::Y) else { return Ok(()) };
        let proj = perspective(1.2, 1.3, 0.05, 500.0, DepthRange::ZeroToOne).unwrap();
        let cam = Camera::new(view, proj, UVec2::new(96, 64), DepthRange::ZeroToOne).unwrap();
        let mirrors: Vec<Mirror> = mirrors.into_iter().flatten().collect();
        let p = build(&cam, &mirrors, n, &everything()).unwrap();
        for parent in 0..p.passes().len() {
            let children = &p.passes()[parent].children;
            let mut expected = None;
            'pairs: for (i, &a) in children.iter().enumerate() {
                for &b in &children[i + 1..] {
                    let (ra, rb) = (p.passes()[a].scissor, p.passes()[b].scissor);
                    let end = |start: u32, len: u32| u64::from(start) + u64::from(len);
                    let apart = end(ra.x, ra.width) <= u64::from(rb.x)
                        || end(rb.x, rb.width) <= u64::from(ra.x)
                        || end(ra.y, ra.height) <= u64::from(rb.y)
                        || end(rb.y, rb.height) <= u64::from(ra.y);
                    if !apart {
                        expected = Some((a, b));
                        break 'pairs;
                    }
                }
            }
            prop_assert_eq!(p.overlapping_children(parent), expected);
        }
    }
}
