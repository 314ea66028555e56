//! Portals in diagrams, checked by numbers worked by hand and by the
//! passage rule written out here (not taken from the code under test):
//!
//! ```text
//! a ray hitting the front of A at p along d goes on from B = A.to at
//!   p' = c_B - ((p - c_A).r_A) r_B + ((p - c_A).u_A) u_B
//! along
//!   d' = -(d.r_A) r_B + (d.u_A) u_B - (d.n_A) n_B
//! so a point x off A's plane goes to X_AB(x) = p' - ((x - c_A).n_A) n_B
//! ```
//!
//! with each frame made here from the portal's corners (counter-clockwise
//! seen from the front, corner 0 bottom left): r along corner 0 -> 1, u
//! along 0 -> 3, n = r x u, c their mean.
//!
//! `tests/scenes/portal-room.json` (top view: ground (x, -z)): the eye at
//! (0, 1, 3) looks down -z; blue (2 x 2) on the back wall z = -3 centred at
//! x = -1.5, facing +z; orange (2 x 2) on the right wall x = 3 centred at
//! z = -1, facing -x; each is the other's exit; mirror A (2 x 2) on the back
//! wall centred at x = 1.5, facing +z. Frames: blue r = x, u = y, n = z;
//! orange r = cross(y, -x) = z, u = y, n = -x.

use std::path::PathBuf;

use speculum::plan::Surface;
use speculum::{Plane, reflect_point};
use speculum_preview::glam::{Vec2, Vec3};
use speculum_preview::{Diagram, DiagramError, DiagramOptions, Footprint, Mode, ViewAxis, Wedge};
use speculum_scene::{PlanOptions, Scene, SurfaceId, Tracer};

fn load(name: &str) -> Scene {
    Scene::load(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("tests/scenes")
            .join(name),
    )
    .unwrap()
}

fn build(scene: &Scene, mode: Mode, rays: u32) -> Diagram {
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let options = DiagramOptions {
        mode,
        rays,
        ..DiagramOptions::default()
    };
    Diagram::build(scene, &plan, &options).unwrap()
}

#[track_caller]
fn near2(a: Vec2, b: Vec2) {
    assert!((a - b).length() < 1e-4, "{a} vs {b}");
}

#[track_caller]
fn near3(a: Vec3, b: Vec3) {
    assert!((a - b).length() < 1e-4, "{a} vs {b}");
}

/// A portal's frame from its corners: (centre, right, up, normal).
fn frame(scene: &Scene, i: usize) -> (Vec3, Vec3, Vec3, Vec3) {
    let v = scene.portals[i].vertices;
    let c = (v[0] + v[1] + v[2] + v[3]) / 4.0;
    let r = (v[1] - v[0]).normalize();
    let u = (v[3] - v[0]).normalize();
    (c, r, u, r.cross(u))
}

/// `X_AB(x)` for the passage through portal `a` to its exit.
fn through(scene: &Scene, a: usize, x: Vec3) -> Vec3 {
    let (ca, ra, ua, na) = frame(scene, a);
    let (cb, rb, ub, nb) = frame(scene, scene.portals[a].to);
    let q = x - ca;
    cb - q.dot(ra) * rb + q.dot(ua) * ub - q.dot(na) * nb
}

/// `d'` for a direction `d` entering portal `a`.
fn turned(scene: &Scene, a: usize, d: Vec3) -> Vec3 {
    let (_, ra, ua, na) = frame(scene, a);
    let (_, rb, ub, nb) = frame(scene, scene.portals[a].to);
    -d.dot(ra) * rb + d.dot(ua) * ub - d.dot(na) * nb
}

fn mirror_plane(scene: &Scene, m: usize) -> Plane {
    let v = &scene.mirrors[m].vertices;
    Plane::from_points(v[0], v[1], v[2]).unwrap()
}

/// Blue projects edge-on to the segment v = 3, u in [-2.5, -0.5], its
/// front (+z) down the page (ground (0, -1)); orange to u = 3, v in
/// [0, 2] (z in [-2, 0]), its front (-x) to the left; each links to the
/// other's centre.
#[test]
fn portal_marks_by_hand() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Plan, 0);
    assert_eq!(d.portals.len(), 2);
    let (blue, orange) = (&d.portals[0], &d.portals[1]);
    assert_eq!((blue.label.as_str(), blue.to), ("[blue]", 1));
    assert_eq!((orange.label.as_str(), orange.to), ("[orange]", 0));
    let mut seg = blue.segment.expect("blue is seen edge-on");
    seg.sort_by(|a, b| a.x.total_cmp(&b.x));
    near2(seg[0], Vec2::new(-2.5, 3.0));
    near2(seg[1], Vec2::new(-0.5, 3.0));
    near2(blue.center, Vec2::new(-1.5, 3.0));
    near2(blue.exit_center, Vec2::new(3.0, 1.0));
    near2(blue.normal, Vec2::new(0.0, -1.0));
    let mut seg = orange.segment.expect("orange is seen edge-on");
    seg.sort_by(|a, b| a.y.total_cmp(&b.y));
    near2(seg[0], Vec2::new(3.0, 0.0));
    near2(seg[1], Vec2::new(3.0, 2.0));
    near2(orange.center, Vec2::new(3.0, 1.0));
    near2(orange.exit_center, Vec2::new(-1.5, 3.0));
    near2(orange.normal, Vec2::new(-1.0, 0.0));
    assert_eq!(orange.transmittance, Vec3::ONE);
    assert_eq!(blue.transmittance, Vec3::new(0.9, 0.95, 1.0));
    // The mirror is still a mirror, named A.
    assert_eq!(d.mirrors.len(), 1);
    assert_eq!(d.mirrors[0].label, "A");
}

/// The virtual eyes, by hand. With e = (0, 1, 3):
///
/// ```text
/// [blue]            q = e - c_blue = (1.5, 0, 6): c_orange - 1.5 z + 6 x = (9, 1, -2.5)
/// [orange]          q = e - c_orange = (-3, 0, 4), q.r = 4, q.n = 3:
///                   c_blue - 4 x - 3 z = (-5.5, 1, -6)
/// A                 reflected in z = -3: (0, 1, -9)
/// A[orange]         q = (0, 1, -9) - c_orange = (-3, 0, -8), q.r = -8, q.n = 3:
///                   c_blue + 8 x - 3 z = (6.5, 1, -6)
/// [orange][orange]  q = (-5.5, 1, -6) - c_orange = (-8.5, 0, -5), q.r = -5, q.n = 8.5:
///                   c_blue + 5 x - 8.5 z = (3.5, 1, -11.5)
/// ```
#[test]
fn virtual_eyes_through_portals_by_hand() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Plan, 0);
    let (m, p) = (Surface::Mirror, Surface::Portal);
    let expected = [
        (vec![p(0)], Vec3::new(9.0, 1.0, -2.5), "E'", "[blue]"),
        (vec![p(1)], Vec3::new(-5.5, 1.0, -6.0), "E'", "[orange]"),
        (vec![m(0)], Vec3::new(0.0, 1.0, -9.0), "E'", "A"),
        (
            vec![m(0), p(1)],
            Vec3::new(6.5, 1.0, -6.0),
            "E''",
            "A[orange]",
        ),
        (
            vec![p(1), p(1)],
            Vec3::new(3.5, 1.0, -11.5),
            "E''",
            "[orange][orange]",
        ),
    ];
    assert_eq!(d.passes.len(), expected.len(), "every pass is drawn");
    for (path, eye, label, path_label) in expected {
        let pass = d
            .passes
            .iter()
            .find(|q| q.path == path)
            .unwrap_or_else(|| panic!("no pass {path:?}"));
        near3(pass.eye, eye);
        near2(pass.ground, Vec2::new(eye.x, -eye.z));
        assert_eq!(
            (pass.label.as_str(), pass.path_label.as_str()),
            (label, path_label)
        );
        let last_is_portal = matches!(path.last(), Some(Surface::Portal(_)));
        assert_eq!(pass.through_portal(), last_is_portal);
        assert_eq!(pass.foot.is_none(), last_is_portal);
        assert_eq!(pass.exit_center.is_some(), last_is_portal);
        let mirrors: Vec<usize> = path.iter().filter_map(|s| s.mirror()).collect();
        assert_eq!(pass.mirror_path, mirrors);
    }
}

/// Every pass's eye is the chain of its path applied to the eye: the
/// reflection in each mirror's plane, X_AB for each portal (the formula
/// above, from the corners).
#[test]
fn virtual_eyes_are_the_chains_of_reflections_and_passages() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Plan, 0);
    for pass in &d.passes {
        let expected = pass.path.iter().fold(scene.camera.eye, |e, s| match *s {
            Surface::Mirror(m) => reflect_point(&mirror_plane(&scene, m), e),
            Surface::Portal(a) => through(&scene, a, e),
        });
        near3(pass.eye, expected);
    }
}

/// The wedge of a pass through a portal goes through the exit: [blue]'s
/// from (9, 2.5) through orange's ends (3, 0) and (3, 2); its parent line
/// runs from E to blue's centre, jumps to orange's centre, and goes on to
/// the virtual eye along the turned direction of E -> c_blue.
#[test]
fn portal_wedges_go_through_the_exit() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Plan, 0);
    let blue = d
        .passes
        .iter()
        .find(|q| q.path == [Surface::Portal(0)])
        .unwrap();
    let w = blue.wedge.expect("a wedge");
    near2(w.apex, Vec2::new(9.0, 2.5));
    let mut ends = [w.left, w.right];
    ends.sort_by(|a, b| a.y.total_cmp(&b.y));
    near2(ends[0], Vec2::new(3.0, 0.0));
    near2(ends[1], Vec2::new(3.0, 2.0));
    for pass in d.passes.iter().filter(|q| q.through_portal()) {
        let Some(Surface::Portal(a)) = pass.surface() else {
            unreachable!()
        };
        let (ca, ..) = frame(&scene, a);
        let (cb, ..) = frame(&scene, scene.portals[a].to);
        near3(pass.surface_center, ca);
        near3(pass.exit_center.unwrap(), cb);
        let on = turned(&scene, a, ca - pass.parent_eye).normalize();
        near3((cb - pass.eye).normalize(), on);
    }
}

/// The sample rays follow the tracer through the portals: a hit on the
/// entry (on its plane, inside it), the next segment starting at X_AB of
/// the hit and running along d'; the same surfaces as the tracer's.
#[test]
fn sample_rays_jump_from_entry_to_exit() {
    let scene = load("portal-room.json");
    let tracer = Tracer::new(&scene);
    let d = build(&scene, Mode::Plan, 31);
    let mut jumps = 0;
    for ray in &d.rays {
        let t = tracer.trace_primary_at(f64::from(ray.pixel.x), f64::from(ray.pixel.y));
        let traced: Vec<SurfaceId> = t.bounces.iter().map(|b| b.surface).collect();
        assert_eq!(ray.surfaces[..], traced[..ray.surfaces.len()]);
        for (k, s) in ray.surfaces.iter().enumerate() {
            let SurfaceId::Portal(a) = *s else { continue };
            let hit = ray.points[k + 1];
            let (ca, ra, ua, na) = frame(&scene, a);
            let q = hit - ca;
            assert!(q.dot(na).abs() < 1e-4, "on the entry's plane");
            assert!(q.dot(ra).abs() <= 1.0 + 1e-4 && q.dot(ua).abs() <= 1.0 + 1e-4);
            let from = ray.origins[k];
            near3(from, through(&scene, a, hit));
            // The segment into the hit starts where the ray left the
            // previous surface (on an exit after a portal).
            let start = if k == 0 {
                ray.points[0]
            } else {
                ray.origins[k - 1]
            };
            let din = (hit - start).normalize();
            let dout = (ray.points[k + 2] - from).normalize();
            near3(dout, turned(&scene, a, din));
            jumps += 1;
        }
    }
    assert!(jumps >= 5, "only {jumps} rays go through a portal");
}

fn wedge_contains_segment(w: &Wedge, a: Vec2, b: Vec2, tol: f32) -> bool {
    [0.0, 0.25, 0.5, 0.75, 1.0]
        .iter()
        .all(|&s| w.contains(a.lerp(b, s), tol))
}

/// Each ray segment after a surface lies in the wedge of the pass the plan
/// has for the path so far, through portals too (the segment starting on
/// the exit).
#[test]
fn rays_pass_through_the_wedges_of_portal_passes() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Plan, 31);
    let g = |p: Vec3| ViewAxis::Top.ground(p);
    let mut checked = 0;
    for ray in &d.rays {
        let path = ray.path();
        assert_eq!(path.len(), ray.surfaces.len(), "mirrors and portals only");
        for k in 0..path.len() {
            let pass = d
                .passes
                .iter()
                .find(|q| q.path == path[..=k])
                .unwrap_or_else(|| panic!("no pass {:?} that a ray takes", &path[..=k]));
            let (a, b) = (g(ray.origins[k]), g(ray.points[k + 2]));
            let w = pass.wedge.expect("these passes have wedges");
            let tol = 1e-3 * (1.0 + (b - w.apex).length());
            assert!(wedge_contains_segment(&w, a, b, tol), "{:?}", pass.path);
            if pass.through_portal() {
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 5,
        "only {checked} segments after portals checked"
    );
}

/// The candidates the diagram reconstructs are the planner's, portals
/// included; [blue]'s eye (9, 1, -2.5) is in front of A (z = -3): its
/// candidate reflection (9, 1, -3.5) was pruned (outside [blue]'s view).
#[test]
fn pruned_portal_candidates_match_the_plan() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Plan, 0);
    assert_eq!(
        d.pruned_facing.len() + d.pruned_back_facing,
        d.pruned.total()
    );
    assert_eq!(d.pruned_back_facing, d.pruned.back_facing);
    let blue = d
        .passes
        .iter()
        .find(|q| q.path == [Surface::Portal(0)])
        .unwrap();
    let q = d
        .pruned_facing
        .iter()
        .find(|q| q.parent == blue.pass && q.surface == Surface::Mirror(0))
        .expect("A below [blue]");
    near3(q.eye, Vec3::new(9.0, 1.0, -3.5));
    // Below a pass through a portal its exit is never a candidate.
    for q in &d.pruned_facing {
        let parent = d.passes.iter().find(|p| p.pass == q.parent);
        if let Some(Surface::Portal(a)) = parent.and_then(|p| p.surface()) {
            assert_ne!(q.surface, Surface::Portal(scene.portals[a].to));
        }
    }
}

/// Scene mode through blue: the world moved by X_BA (orange to blue). By
/// hand:
///
/// ```text
/// c_orange + a z + b y + c (-x)  ->  c_blue - a x + b y - c z
/// red box, centre (-1.8, 0.4, 1), half 0.4: a = 2, c = 4.8 -> (-3.5, 0.4, -7.8),
///          ground u in [-3.9, -3.1], v in [7.4, 8.2]
/// blue:    a = -2, c = 4.5 -> (0.5, 1, -7.5), along z: u = 0.5, v in [6.5, 8.5]
/// orange lands on blue: left out
/// ```
#[test]
fn scene_mode_moves_the_scene_through_a_portal_by_hand() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Scene, 31);
    let surfaces: Vec<Surface> = d.mirrored.iter().map(|m| m.surface).collect();
    assert_eq!(
        surfaces,
        [Surface::Mirror(0), Surface::Portal(0), Surface::Portal(1)]
    );
    let blue = &d.mirrored[1];
    let Footprint::Polygon(poly) = &blue.objects[1].footprint else {
        panic!("a box")
    };
    let (lo, hi) = poly.iter().fold(
        (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
        |(l, h), p| (l.min(*p), h.max(*p)),
    );
    near2(lo, Vec2::new(-3.9, 7.4));
    near2(hi, Vec2::new(-3.1, 8.2));
    assert_eq!(blue.portals.len(), 1, "the exit is left out");
    let (lo, hi) = blue.portals[0].iter().fold(
        (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
        |(l, h), p| (l.min(*p), h.max(*p)),
    );
    near2(lo, Vec2::new(0.5, 6.5));
    near2(hi, Vec2::new(0.5, 8.5));
    assert_eq!(blue.mirrors.len(), 1, "A is kept, moved");
    // The unfolded rays through blue run straight on from the hit.
    let mut straight = 0;
    for (ray, unfolded) in d.rays.iter().zip(&d.unfolded) {
        if ray.surfaces.first() != Some(&SurfaceId::Portal(0)) {
            continue;
        }
        let (e, hit, next) = (ray.points[0], unfolded[0], unfolded[1]);
        near3(hit, ray.points[1]);
        near3((next - hit).normalize(), (hit - e).normalize());
        straight += 1;
    }
    assert!(straight >= 3, "only {straight} rays through blue");
}

/// Viewpoint mode: the first-level passes only, portals among them, with
/// no foot (a portal pass is no reflection).
#[test]
fn viewpoint_mode_keeps_first_level_portal_passes() {
    let scene = load("portal-room.json");
    let d = build(&scene, Mode::Viewpoint, 9);
    let paths: Vec<&[Surface]> = d.passes.iter().map(|p| &p.path[..]).collect();
    assert_eq!(
        paths,
        [
            &[Surface::Mirror(0)][..],
            &[Surface::Portal(0)][..],
            &[Surface::Portal(1)][..]
        ]
    );
    for p in &d.passes {
        assert_eq!(p.foot.is_some(), !p.through_portal());
    }
}

/// A plan naming a portal the scene lacks: the portal room's plan over
/// the mirror room (two mirrors, no portal) fails at its first portal
/// step, pass 2 (A[orange]).
#[test]
fn a_plan_naming_a_missing_portal_is_refused() {
    let plan = load("portal-room.json")
        .plan(&PlanOptions::default())
        .unwrap();
    let other = load("mirror-room.json");
    let err = Diagram::build(&other, &plan, &DiagramOptions::default()).unwrap_err();
    assert_eq!(
        err,
        DiagramError::PlanMismatch {
            pass: 2,
            surface: Surface::Portal(1),
            available: 0
        }
    );
    let message = err.to_string();
    assert!(
        message.contains("portal 1") && message.contains("0 portals"),
        "{message}"
    );
}
