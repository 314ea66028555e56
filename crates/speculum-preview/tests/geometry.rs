//! Geometric checks of what a diagram draws, independent of pixels: the
//! virtual eyes against reflection chains computed here from the mirror
//! planes (and numbers worked out by hand), the sample rays against the
//! mirrors and the reference tracer, and the rays against the plan's wedges.

use std::path::PathBuf;

use speculum::plan::Surface;
use speculum::{Plane, reflect_point};
use speculum_preview::glam::{Vec2, Vec3};
use speculum_preview::{
    Diagram, DiagramError, DiagramOptions, Footprint, Mode, ViewAxis, ViewRect, Wedge,
    render_diagram, write_png,
};
use speculum_scene::{PlanOptions, RayStop, Scene, SurfaceId, Tracer};

const SCENES: [&str; 4] = [
    "corridor.json",
    "floor-mirror.json",
    "mirror-room.json",
    "orientation.json",
];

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

/// The mirror's plane from three of its vertices (not from the scene's normal).
fn plane_of(scene: &Scene, m: usize) -> Plane {
    let v = &scene.mirrors[m].vertices;
    Plane::from_points(v[0], v[1], v[2]).unwrap()
}

fn close(a: Vec2, b: Vec2, tol: f32) -> bool {
    (a - b).length() <= tol
}

#[test]
fn virtual_eyes_are_the_reflection_chains_of_the_eye() {
    for name in SCENES {
        let scene = load(name);
        let d = build(&scene, Mode::Plan, 0);
        let plan = scene.plan(&PlanOptions::default()).unwrap();
        assert_eq!(
            d.passes.len(),
            plan.passes().len() - 1,
            "{name}: every reflection pass is drawn"
        );
        for p in &d.passes {
            let expected = p.mirror_path.iter().fold(scene.camera.eye, |e, &m| {
                reflect_point(&plane_of(&scene, m), e)
            });
            let scale = 1.0 + expected.length();
            assert!(
                close(p.ground, ViewAxis::Top.ground(expected), 1e-4 * scale),
                "{name} {:?}",
                p.mirror_path
            );
            let parent = plan.passes()[p.parent].mirror_path.clone();
            assert_eq!(
                parent[..],
                p.mirror_path[..p.depth() - 1],
                "{name}: parent is the path's prefix"
            );
        }
    }
}

/// The corridor's two mirrors are the planes z = -1.8 (facing +z, A) and
/// z = 1.8 (facing -z, B); the eye is at (0.6, 0.3, 1.6). Reflecting
/// z -> -3.6 - z in A and z -> 3.6 - z in B alternately:
/// A: -5.2, AB: 8.8, ABA: -12.4, ABAB: 16.0, ABABA: -19.6, ABABAB: 23.2,
/// and in the top view (x, -z).
#[test]
fn corridor_virtual_eyes_by_hand() {
    let scene = load("corridor.json");
    let d = build(&scene, Mode::Plan, 0);
    let expected = [
        (vec![0], 5.2),
        (vec![0, 1], -8.8),
        (vec![0, 1, 0], 12.4),
        (vec![0, 1, 0, 1], -16.0),
        (vec![0, 1, 0, 1, 0], 19.6),
        (vec![0, 1, 0, 1, 0, 1], -23.2),
    ];
    assert_eq!(d.passes.len(), expected.len());
    for (path, v) in expected {
        let p = d.passes.iter().find(|p| p.mirror_path == path).unwrap();
        assert!(
            close(p.ground, Vec2::new(0.6, v), 1e-4),
            "{path:?}: {:?}",
            p.ground
        );
    }
    let labels: Vec<&str> = d.passes.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(labels, ["E'", "E''", "E'''", "E⁴", "E⁵", "E⁶"]);
    assert_eq!(d.passes[1].path_label, "AB");
}

/// Inside-or-on test written independently of the crate: the point's
/// barycentric coordinates in some triangle of the polygon's fan.
fn in_convex_polygon(vertices: &[Vec3], p: Vec3, tol: f32) -> bool {
    (1..vertices.len() - 1).any(|i| {
        let (a, b, c) = (vertices[0], vertices[i], vertices[i + 1]);
        let (v0, v1, v2) = (b - a, c - a, p - a);
        let (d00, d01, d11, d20, d21) =
            (v0.dot(v0), v0.dot(v1), v1.dot(v1), v2.dot(v0), v2.dot(v1));
        let den = d00 * d11 - d01 * d01;
        let v = (d11 * d20 - d01 * d21) / den;
        let w = (d00 * d21 - d01 * d20) / den;
        v >= -tol && w >= -tol && v + w <= 1.0 + tol
    })
}

#[test]
fn bounce_points_lie_on_their_mirrors_and_obey_the_law_of_reflection() {
    for name in SCENES {
        let scene = load(name);
        let d = build(&scene, Mode::Plan, 31);
        assert_eq!(d.rays.len(), 31);
        for ray in &d.rays {
            assert_eq!(
                ray.points.len(),
                ray.mirror_path.len() + 2,
                "{name}: eye, hits, end"
            );
            for (k, &m) in ray.mirror_path.iter().enumerate() {
                let p = ray.points[k + 1];
                let plane = plane_of(&scene, m);
                assert!(
                    plane.signed_distance(p).abs() < 1e-4,
                    "{name}: bounce {k} off its plane"
                );
                assert!(
                    in_convex_polygon(&scene.mirrors[m].vertices, p, 1e-4),
                    "{name}: bounce {k} outside"
                );
                // Equal angles: the normal components swap sign, the tangential ones stay.
                let din = (p - ray.points[k]).normalize();
                let dout = (ray.points[k + 2] - p).normalize();
                let n = plane.normal;
                assert!(
                    (din.dot(n) + dout.dot(n)).abs() < 1e-4 && din.dot(n) < 0.0,
                    "{name}: angle"
                );
                assert!(
                    ((din - n * din.dot(n)) - (dout - n * dout.dot(n))).length() < 1e-4,
                    "{name}: tangent"
                );
            }
        }
    }
}

/// The sample rays reflect from the same mirrors, and end the same way, as
/// the reference tracer's rays through the same image points (the tracer
/// works in f64 and derives the reflection itself).
#[test]
fn sample_rays_agree_with_the_reference_tracer() {
    for name in SCENES {
        let scene = load(name);
        let tracer = Tracer::new(&scene);
        let d = build(&scene, Mode::Plan, 31);
        for ray in &d.rays {
            let t = tracer.trace_primary_at(f64::from(ray.pixel.x), f64::from(ray.pixel.y));
            assert_eq!(ray.mirror_path, t.mirror_path, "{name} at {:?}", ray.pixel);
            assert_eq!(
                ray.stop, t.stop,
                "{name} at {:?}: {:?} vs {:?}",
                ray.pixel, ray.stop, t.stop
            );
        }
    }
}

fn wedge_contains_segment(w: &Wedge, a: Vec2, b: Vec2, tol: f32) -> bool {
    [0.0, 0.25, 0.5, 0.75, 1.0]
        .iter()
        .all(|&s| w.contains(a.lerp(b, s), tol))
}

/// Each ray segment after the bounce off the last mirror of a pass's path
/// lies inside that pass's wedge, and the primary segment inside the
/// eye's wedge.
#[test]
fn rays_pass_through_the_wedges_the_plan_predicts() {
    let mut checked = 0;
    for name in SCENES {
        let scene = load(name);
        let d = build(&scene, Mode::Plan, 31);
        let g = |p: Vec3| ViewAxis::Top.ground(p);
        for ray in &d.rays {
            let w = d.eye.wedge.expect("these cameras look roughly level");
            assert!(
                wedge_contains_segment(&w, g(ray.points[0]), g(ray.points[1]), 1e-3),
                "{name}: primary"
            );
            for k in 0..ray.mirror_path.len() {
                let prefix = &ray.mirror_path[..=k];
                let pass = d
                    .passes
                    .iter()
                    .find(|p| p.mirror_path == prefix)
                    .unwrap_or_else(|| {
                        panic!("{name}: the plan has no pass {prefix:?} that a ray takes")
                    });
                let (a, b) = (g(ray.points[k + 1]), g(ray.points[k + 2]));
                match pass.wedge {
                    Some(w) => {
                        let tol = 1e-3 * (1.0 + (b - w.apex).length());
                        assert!(
                            wedge_contains_segment(&w, a, b, tol),
                            "{name}: {prefix:?} leaves its wedge"
                        );
                        checked += 1;
                    }
                    // The floor mirror seen from above: the eye's projection is over it.
                    None => assert!(
                        pass.mirror_path
                            .iter()
                            .all(|&m| scene.mirrors[m].normal.y.abs() > 0.5)
                    ),
                }
            }
        }
    }
    assert!(checked > 20, "only {checked} segments checked");
}

/// The candidates the diagram reconstructs from the tree are the ones the
/// planner counted.
#[test]
fn pruned_candidates_match_the_plan_counts() {
    for name in SCENES {
        let scene = load(name);
        let d = build(&scene, Mode::Plan, 0);
        assert_eq!(
            d.pruned_facing.len() + d.pruned_back_facing,
            d.pruned.total(),
            "{name}"
        );
        assert_eq!(d.pruned_back_facing, d.pruned.back_facing, "{name}");
    }
    // corridor: the eye (z = 1.6) is in front of both A (z = -1.8, facing
    // +z) and B (z = 1.8, facing -z), but it looks down -z, so B is behind
    // it: the one facing candidate pruned is B below pass 0 (outside the
    // view), with its virtual eye at z = 3.6 - 1.6 = 2.0.
    let scene = load("corridor.json");
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let d = build(&scene, Mode::Plan, 0);
    assert_eq!(d.pruned_facing.len(), 1);
    let q = &d.pruned_facing[0];
    assert_eq!((q.parent, q.surface), (0, Surface::Mirror(1)));
    assert!((q.eye - Vec3::new(0.6, 0.3, 2.0)).length() < 1e-5);
    assert_eq!(
        q.eye,
        reflect_point(&plane_of(&scene, 1), plan.passes()[0].eye)
    );
}

#[test]
fn level_eye_wedge_half_angle_by_hand() {
    let d = build(&load("orientation.json"), Mode::Plan, 0);
    let w = d.eye.wedge.unwrap();
    assert!(
        (w.half_angle() - 0.656_053).abs() < 1e-5,
        "{}",
        w.half_angle()
    );
    assert_eq!(d.eye.ground, Vec2::new(0.0, -5.0));
    assert!(close(d.eye.forward, Vec2::Y, 1e-6));
    // Symmetric about the view direction (up the page).
    assert!((w.left.x + w.right.x).abs() < 1e-4 && (w.left.y - w.right.y).abs() < 1e-4);
}

/// In the viewpoint mode the eye, the foot on the mirror and the virtual eye
/// are collinear, with the foot halfway: the virtual eye is the eye's mirror
/// image (Figure 54).
#[test]
fn viewpoint_mode_mirrors_the_eye_through_first_level_mirrors() {
    for name in SCENES {
        let scene = load(name);
        let d = build(&scene, Mode::Viewpoint, 0);
        for p in &d.passes {
            assert_eq!(p.depth(), 1, "{name}: only first-level mirrors");
            let plane = plane_of(&scene, p.mirror_path[0]);
            let foot = p.foot.expect("a mirror pass has a foot");
            assert!(plane.signed_distance(foot).abs() < 1e-4);
            assert!(
                ((p.parent_eye + p.eye) * 0.5 - foot).length() < 1e-4,
                "{name}"
            );
        }
    }
}

/// mirror-room, scene mode: the red box (centre (-0.6, 0.4, -0.4), half
/// extents 0.4) mirrored in A (the plane z = -2.99) has its centre at
/// z = 2 (-2.99) - (-0.4) = -5.58, so its top-view footprint is
/// u in [-1.0, -0.2], v = -z in [5.18, 5.98]. The unfolded rays are
/// straight: eye, first hit and the mirrored next point are collinear.
#[test]
fn scene_mode_mirrors_the_scene_by_hand() {
    let scene = load("mirror-room.json");
    let d = build(&scene, Mode::Scene, 31);
    let in_a = d
        .mirrored
        .iter()
        .find(|m| m.surface == Surface::Mirror(0))
        .unwrap();
    let Footprint::Polygon(poly) = &in_a.objects[6].footprint else {
        panic!("a box")
    };
    let lo = poly.iter().fold(Vec2::INFINITY, |a, p| a.min(*p));
    let hi = poly.iter().fold(Vec2::NEG_INFINITY, |a, p| a.max(*p));
    assert!(
        close(lo, Vec2::new(-1.0, 5.18), 1e-4) && close(hi, Vec2::new(-0.2, 5.98), 1e-4),
        "{lo} {hi}"
    );
    let Footprint::Circle { center, radius } = in_a.objects[7].footprint else {
        panic!("a sphere")
    };
    // The blue sphere (0.7, 0.5, 0.3) mirrors to z = -5.98 - 0.3 = -6.28.
    assert!(close(center, Vec2::new(0.7, 5.98 + 0.3), 1e-4) && radius == 0.5);
    let mut straight = 0;
    for (ray, unfolded) in d.rays.iter().zip(&d.unfolded) {
        if unfolded.len() >= 2 {
            let (e, h, n) = (ray.points[0], unfolded[0], unfolded[1]);
            assert!(((h - e).normalize().cross((n - h).normalize())).length() < 1e-4);
            straight += 1;
        }
    }
    assert!(straight > 0);
}

#[test]
fn footprints_of_boxes_and_mirrors_by_hand() {
    // floor-mirror: box centre (-0.8, 0.5, 0), half extents 0.4: top view
    // u in [-1.2, -0.4], v in [-0.4, 0.4]. Floor mirror half size (2.5, 2.0)
    // with up -z: x in [-2.5, 2.5], z in [-2, 2], seen face-on from above.
    let d = build(&load("floor-mirror.json"), Mode::Plan, 0);
    let Footprint::Polygon(b) = &d.objects[0].footprint else {
        panic!()
    };
    let mut pts = b.clone();
    pts.sort_by(|a, c| a.x.total_cmp(&c.x).then(a.y.total_cmp(&c.y)));
    assert_eq!(
        pts,
        [
            Vec2::new(-1.2, -0.4),
            Vec2::new(-1.2, 0.4),
            Vec2::new(-0.4, -0.4),
            Vec2::new(-0.4, 0.4)
        ]
    );
    let m = &d.mirrors[0];
    assert!(m.segment.is_none() && m.facing_viewer > 0.99 && m.outline.len() == 4);
    // corridor: mirror A (z = -1.8, half width 1.6) is seen edge-on: a segment
    // from x = -1.6 to 1.6 at v = 1.8, its normal +z pointing down the page.
    let d = build(&load("corridor.json"), Mode::Plan, 0);
    let [p, q] = d.mirrors[0].segment.unwrap();
    let (p, q) = if p.x < q.x { (p, q) } else { (q, p) };
    assert!(close(p, Vec2::new(-1.6, 1.8), 1e-5) && close(q, Vec2::new(1.6, 1.8), 1e-5));
    assert!(close(d.mirrors[0].normal, Vec2::new(0.0, -1.0), 1e-6));
    assert_eq!(
        (d.mirrors[0].label.as_str(), d.mirrors[1].label.as_str()),
        ("A", "B")
    );
}

#[test]
fn explicit_view_is_used_as_given() {
    let scene = load("mirror-room.json");
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let view = ViewRect::new(Vec2::new(-3.0, -3.0), Vec2::new(3.0, 3.0)).unwrap();
    let options = DiagramOptions {
        view: Some(view),
        size: (600, 400),
        ..DiagramOptions::default()
    };
    let d = Diagram::build(&scene, &plan, &options).unwrap();
    assert_eq!(d.view, view);
    // Height-limited: 400 - 2 * 16 margin = 368 pixels for 6 units.
    assert!((d.page.scale - 368.0 / 6.0).abs() < 1e-4);
    let c = d.page.to_page(Vec2::ZERO);
    assert!(close(d.page.to_ground(c), Vec2::ZERO, 1e-5));
    // -z is up the page: the ground point (0, 1) is above (0, 0).
    assert!(d.page.to_page(Vec2::new(0.0, 1.0)).y < c.y);
}

#[test]
fn bad_options_and_mismatched_plans_are_errors() {
    let scene = load("corridor.json");
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let bad = DiagramOptions {
        size: (0, 600),
        ..DiagramOptions::default()
    };
    assert_eq!(
        render_diagram(&scene, &plan, &bad).unwrap_err(),
        DiagramError::Size {
            width: 0,
            height: 600
        }
    );
    let bad = DiagramOptions {
        rays: 1_000_000,
        ..DiagramOptions::default()
    };
    assert!(matches!(
        Diagram::build(&scene, &plan, &bad),
        Err(DiagramError::TooManyRays { .. })
    ));
    let bad = DiagramOptions {
        view: Some(ViewRect {
            min: Vec2::ONE,
            max: Vec2::ONE,
        }),
        ..DiagramOptions::default()
    };
    assert!(matches!(
        Diagram::build(&scene, &plan, &bad),
        Err(DiagramError::View { .. })
    ));
    // A plan of the corridor (2 mirrors) drawn over a scene without mirrors.
    let empty = load("orientation.json");
    let err = Diagram::build(&empty, &plan, &DiagramOptions::default()).unwrap_err();
    assert_eq!(
        err,
        DiagramError::PlanMismatch {
            pass: 1,
            surface: Surface::Mirror(0),
            available: 0
        }
    );
    assert!(err.to_string().contains("another scene"));
    assert!(
        "tree"
            .parse::<Mode>()
            .unwrap_err()
            .to_string()
            .contains("plan, viewpoint or scene")
    );
}

#[test]
fn write_png_leaves_no_partial_file() {
    let scene = load("floor-mirror.json");
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let pixmap = render_diagram(&scene, &plan, &DiagramOptions::default()).unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("speculum-preview-write");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("d.png");
    write_png(&pixmap, &out).unwrap();
    let back = speculum_preview::Pixmap::decode_png(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(back.data(), pixmap.data());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "no temporary file left"
    );
    let missing = dir.join("no-such-folder").join("d.png");
    let err = write_png(&pixmap, &missing).unwrap_err();
    assert!(matches!(err, DiagramError::Io { .. }) && err.to_string().contains("no-such-folder"));
    assert!(!missing.exists());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

/// A thousand mirrors: a ring of small panels around the eye, all facing
/// it. Only that it finishes is checked (no timing in tests).
#[test]
fn a_thousand_mirrors() {
    let mut mirrors = Vec::new();
    for i in 0..1000 {
        let a = i as f32 / 1000.0 * std::f32::consts::TAU;
        let (s, c) = a.sin_cos();
        let r = 10.0 + (i % 7) as f32 * 0.5;
        mirrors.push(format!(
            r#"{{"center": [{}, {}, {}], "normal": [{}, 0, {}], "up": [0, 1, 0], "half_size": [0.03, 0.5], "reflectance": [0.9, 0.9, 0.9]}}"#,
            r * c,
            (i % 3) as f32 * 0.2,
            r * s,
            -c,
            -s
        ));
    }
    let json = format!(
        r#"{{"camera": {{"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0], "fov_y_deg": 60,
             "near": 0.1, "far": 100, "width": 160, "height": 120}},
            "background": [0, 0, 0], "max_bounces": 2, "mirrors": [{}]}}"#,
        mirrors.join(",")
    );
    let scene = Scene::from_json_str(&json, "ring.json").unwrap();
    assert_eq!(scene.mirrors.len(), 1000);
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    for mode in [Mode::Plan, Mode::Viewpoint, Mode::Scene] {
        let options = DiagramOptions {
            mode,
            rays: 32,
            ..DiagramOptions::default()
        };
        let pixmap = render_diagram(&scene, &plan, &options).unwrap();
        assert_eq!(pixmap.width(), 800);
    }
    let d = Diagram::build(&scene, &plan, &DiagramOptions::default()).unwrap();
    assert_eq!(d.mirrors.len(), 1000);
    assert_eq!(d.mirrors[999].label, "ALL");
}

/// floor-mirror seen from the side (looking down -x, -z right, y up): the
/// eye (0, 1.6, 4.5) is at ground (-4.5, 1.6) and its image in the floor
/// y = 0 at (-4.5, -1.6), which the top view cannot tell apart from the eye.
#[test]
fn side_view_separates_the_floor_mirror_image() {
    let scene = load("floor-mirror.json");
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let options = DiagramOptions {
        axis: ViewAxis::Side,
        mode: Mode::Viewpoint,
        ..DiagramOptions::default()
    };
    let d = Diagram::build(&scene, &plan, &options).unwrap();
    assert!(close(d.eye.ground, Vec2::new(-4.5, 1.6), 1e-5));
    assert!(close(d.passes[0].ground, Vec2::new(-4.5, -1.6), 1e-5));
    // The floor is seen edge-on from the side: a segment along z in [-2, 2].
    let [a, b] = d.mirrors[0].segment.unwrap();
    assert!((a.x - b.x).abs() > 3.99 && a.y.abs() < 1e-6 && b.y.abs() < 1e-6);
    assert!(render_diagram(&scene, &plan, &options).is_ok());
}

/// A sphere mirror (centre (-1.2, 0.5, 0), radius 0.7) and a vertical water
/// pane (z = 0, x in [0.4, 2], index 1.333 behind it) with a box behind the
/// pane, seen from (0, 1, 6): the middle row's rays meet both.
fn curved_scene() -> Scene {
    Scene::from_json_str(
        r#"{
  "camera": {"eye": [0, 1, 6], "target": [0, 0.5, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 64, "height": 48},
  "background": [0, 0, 0], "max_bounces": 4,
  "objects": [
    {"kind": "sphere_mirror", "center": [-1.2, 0.5, 0], "radius": 0.7, "reflectance": [0.9, 0.9, 0.9]},
    {"kind": "water", "center": [1.2, 0.5, 0], "normal": [0, 0, 1], "up": [0, 1, 0],
     "half_size": [0.8, 1], "ior": 1.333, "transmittance": [1, 1, 1]},
    {"kind": "box", "center": [1.2, 0.5, -2], "half_extents": [2, 1, 0.2], "color": [1, 0, 0]}
  ] }"#,
        "curved.json",
    )
    .unwrap()
}

/// Sample rays follow the tracer through sphere mirrors and water as through
/// planar mirrors: the polyline is the tracer's path (its bounce points and
/// its last hit), each sphere bounce lies on the sphere and obeys the law
/// of reflection about (p - c) / r, and each water crossing lies in the pane
/// and obeys Snell's law, n1 sin(i) = n2 sin(t), checked here from the
/// drawn segments.
#[test]
fn sample_rays_follow_sphere_mirrors_and_water() {
    let scene = curved_scene();
    let tracer = Tracer::new(&scene);
    let d = build(&scene, Mode::Plan, 61);
    let (center, radius) = (Vec3::new(-1.2, 0.5, 0.0), 0.7);
    let (mut spheres, mut waters) = (0, 0);
    for ray in &d.rays {
        let t = tracer.trace_primary_at(f64::from(ray.pixel.x), f64::from(ray.pixel.y));
        assert_eq!(ray.stop, t.stop, "at {:?}", ray.pixel);
        let traced: Vec<SurfaceId> = t.bounces.iter().map(|b| b.surface).collect();
        assert_eq!(ray.surfaces, traced);
        assert_eq!(ray.points.len(), ray.surfaces.len() + 2);
        // The diagram keeps the pixel in f32, so the ray traced again here
        // starts a rounding away.
        for (k, b) in t.bounces.iter().enumerate() {
            assert!((ray.points[k + 1] - b.point).length() < 1e-4);
        }
        if let Some(end) = t.last_hit {
            assert!((*ray.points.last().unwrap() - end).length() < 1e-4);
        }
        for (k, surface) in ray.surfaces.iter().enumerate() {
            let p = ray.points[k + 1];
            let din = (p - ray.points[k]).normalize();
            let dout = (ray.points[k + 2] - p).normalize();
            match surface {
                SurfaceId::SphereMirror(0) => {
                    assert!(((p - center).length() - radius).abs() < 1e-4);
                    let n = (p - center) / radius;
                    assert!((din.dot(n) + dout.dot(n)).abs() < 1e-4 && din.dot(n) < 0.0);
                    assert!(((din - n * din.dot(n)) - (dout - n * dout.dot(n))).length() < 1e-4);
                    spheres += 1;
                }
                SurfaceId::Water(0) => {
                    assert!(p.z.abs() < 1e-5 && (0.4..=2.0).contains(&p.x));
                    // From the +z side (index 1) into the water, or back out.
                    let (n1, n2) = if din.z < 0.0 {
                        (1.0, 1.333)
                    } else {
                        (1.333, 1.0)
                    };
                    let sin = |v: Vec3| v.cross(Vec3::Z).length();
                    assert!((n1 * sin(din) - n2 * sin(dout)).abs() < 1e-4);
                    // Refraction keeps the side-to-side direction: no turning back.
                    assert_eq!(din.z.signum(), dout.z.signum());
                    waters += 1;
                }
                other => panic!("unexpected surface {other:?}"),
            }
        }
    }
    assert!(
        spheres >= 3 && waters >= 3,
        "{spheres} sphere, {waters} water bounces"
    );

    // Limited to no bounce, each ray ends at its first surface, which is
    // then the bounce limit.
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let options = DiagramOptions {
        rays: 61,
        depth: Some(0),
        ..DiagramOptions::default()
    };
    let shallow = Diagram::build(&scene, &plan, &options).unwrap();
    let mut cut = 0;
    for (ray, full) in shallow.rays.iter().zip(&d.rays) {
        assert!(ray.surfaces.is_empty());
        if let Some(&first) = full.surfaces.first() {
            assert_eq!(ray.stop, RayStop::BounceLimit(first));
            assert_eq!(ray.points, full.points[..2]);
            cut += 1;
        } else {
            assert_eq!(ray.points, full.points);
        }
    }
    assert!(cut >= 6);
}

/// `magnify.json`: two mirrors in the plane z = -2.5 facing +z, A (x in
/// [-1.9, -0.1]) with t = +0.7 and B (x in [0.1, 1.9]) with t = -0.7, the
/// eye at (0, 1.3, 2.4). The plain image of the eye is at z = -5 - 2.4 =
/// -7.4; A's shifted eye is 0.7 nearer, z = -6.7, B's 0.7 farther, z = -8.1
/// (top view: (x, -z)). Each wedge goes from its eye through the mirror
/// moved by t along +z: A's through z = -1.8, B's through z = -3.2.
#[test]
fn magnifying_mirrors_shift_their_virtual_eyes_by_hand() {
    let scene = load("magnify.json");
    let d = build(&scene, Mode::Plan, 9);
    assert_eq!(d.passes.len(), 2);
    for (p, eye_v, window_v, x0, x1, label) in [
        (&d.passes[0], 6.7, 1.8, -1.9, -0.1, "A (t +0.7)"),
        (&d.passes[1], 8.1, 3.2, 0.1, 1.9, "B (t -0.7)"),
    ] {
        assert!(
            close(p.ground, Vec2::new(0.0, eye_v), 1e-5),
            "{:?}",
            p.ground
        );
        assert_eq!(p.path_label, label);
        let w = p.wedge.as_ref().expect("a wedge");
        let mut ends = [w.left, w.right];
        ends.sort_by(|a, b| a.x.total_cmp(&b.x));
        assert!(close(ends[0], Vec2::new(x0, window_v), 1e-5), "{ends:?}");
        assert!(close(ends[1], Vec2::new(x1, window_v), 1e-5), "{ends:?}");
    }
    // A sample ray that bounces off A goes on from its hit moved by 0.7
    // along +z, one off B from its hit moved by 0.7 along -z.
    let mut seen = [false; 2];
    for ray in &d.rays {
        if let (Some(&SurfaceId::Mirror(m)), Some(origin)) =
            (ray.surfaces.first(), ray.origins.first())
        {
            let t = [0.7, -0.7][m];
            let hit = ray.points[1];
            assert!((*origin - (hit + Vec3::Z * t)).length() < 1e-5);
            seen[m] = true;
        }
    }
    assert_eq!(seen, [true, true], "sample rays reach both mirrors");
}
