//! The planner agrees with ray tracing (DESIGN.md, "The interreflection
//! planner"): for a pixel away from region edges, the mirrors that the
//! reference tracer's ray reflects from form the mirror path of a pass whose
//! region contains the pixel (nothing is missed); and where the ray ends on
//! the background, no child of that pass contains the pixel (nothing is
//! drawn that no ray sees).
//!
//! The scenes are random (a seeded generator, so failures reproduce): two to
//! four rectangular mirrors of random size and orientation around the
//! origin, no objects, a camera looking at the origin from a random place;
//! then with objects, whose traced hits must lie in their pass's frustum;
//! then with magnifying and minifying mirrors (random `magnify`); then
//! with portal pairs among the mirrors, where the traced path of mirrors
//! and portals must be a pass's `path`.

use serde_json::json;
use speculum::Containment;
use speculum::glam::Vec2;
use speculum::plan::{Budgets, Plan, Surface};
use speculum_scene::{PlanOptions, RayStop, Scene, SurfaceId, Traced, Tracer};
use speculum_tests::{Rng, convex_contains, distance_to_boundary};

/// Pixels closer than this to a region's boundary are not checked: the
/// planner and the tracer compute the same edges in different precisions
/// (f32 projection and clipping against f64 ray casting), and a pixel centre
/// within rounding of an edge may fall either way.
const EDGE_MARGIN: f32 = 0.75;

/// What a random scene holds besides its mirrors.
#[derive(Clone, Copy)]
struct Extras {
    objects: bool,
    magnify: bool,
    /// Portal pairs (each pair the same size, leading to each other).
    portal_pairs: usize,
}

fn random_scene(rng: &mut Rng, extras: Extras) -> Option<Scene> {
    let Extras {
        objects,
        magnify,
        portal_pairs,
    } = extras;
    // Half the scenes are "rooms": the eye inside, mirrors around it facing
    // roughly inwards, so that they see each other and rays bounce often.
    let room = rng.unit() < 0.5;
    let k = 2 + (rng.unit() * 3.0) as usize;
    let mut mirrors = Vec::new();
    for _ in 0..k {
        let (center, normal) = if room {
            let c = rng.direction() * rng.range(2.0, 3.0);
            (c, (-c.normalize() + rng.direction() * 0.4).normalize())
        } else {
            (rng.in_cube(2.5), rng.direction())
        };
        let up = rng.direction();
        let mut mirror = json!({
            "center": center.to_array(), "normal": normal.to_array(), "up": up.to_array(),
            "half_size": if room {
                [rng.range(1.0, 2.5), rng.range(1.0, 2.5)]
            } else {
                [rng.range(0.4, 2.0), rng.range(0.4, 2.0)]
            },
            "reflectance": [rng.range(0.5, 1.0), rng.range(0.5, 1.0), rng.range(0.5, 1.0)],
        });
        if magnify {
            // Up to half the smaller half size either way: inside the bound
            // (the extent), large enough to move the images by many pixels.
            let h = &mirror["half_size"];
            let small = h[0].as_f64().unwrap().min(h[1].as_f64().unwrap()) as f32;
            mirror["magnify"] = json!(rng.range(-0.5, 0.5) * small);
        }
        mirrors.push(mirror);
    }
    let mut portals = Vec::new();
    for pair in 0..portal_pairs {
        let half = [rng.range(0.5, 1.5), rng.range(0.5, 1.5)];
        for end in 0..2 {
            let (center, normal) = if room {
                let c = rng.direction() * rng.range(2.0, 3.0);
                (c, (-c.normalize() + rng.direction() * 0.4).normalize())
            } else {
                (rng.in_cube(2.5), rng.direction())
            };
            portals.push(json!({
                "id": format!("{pair}{end}"), "center": center.to_array(),
                "normal": normal.to_array(), "up": rng.direction().to_array(),
                "half_size": half, "to": format!("{pair}{}", 1 - end),
                "transmittance": [rng.range(0.5, 1.0), rng.range(0.5, 1.0), rng.range(0.5, 1.0)],
            }));
        }
    }
    let mut object_list = Vec::new();
    if objects {
        for _ in 0..2 {
            let center = rng.in_cube(2.0);
            if !room || center.length() > 1.6 {
                object_list.push(json!({"kind": "sphere", "center": center.to_array(),
                                        "radius": rng.range(0.2, 0.5), "color": [0.5, 0.5, 0.5]}));
            }
        }
    }
    let eye = if room {
        rng.in_cube(0.8)
    } else {
        rng.direction() * rng.range(4.0, 7.0)
    };
    let target = rng.in_cube(0.5);
    let text = json!({
        "camera": {"eye": eye.to_array(), "target": target.to_array(), "up": [0, 1, 0],
                   "fov_y_deg": rng.range(40.0, 90.0), "near": 0.01, "far": 1000,
                   "width": 64, "height": 48},
        "background": [0.2, 0.3, 0.4],
        "max_bounces": 1 + (rng.unit() * 4.0) as u32,
        "objects": object_list,
        "mirrors": mirrors,
        "portals": portals,
    })
    .to_string();
    // Random up vectors can be parallel to a normal, or the eye can sit
    // inside a mirror's plane: such scenes are rejected and skipped.
    let scene = Scene::from_json_str(&text, "random.json").ok()?;
    // Keep the near plane out of the picture: a mirror closer than `near`
    // is invisible to the tracer but part of a conservative region.
    let eye = scene.camera.eye;
    let near_ok = scene.mirrors.iter().all(|m| {
        m.plane()
            .is_some_and(|plane| plane.signed_distance(eye).abs() > 0.1)
    }) && scene
        .portals
        .iter()
        .all(|p| p.plane().signed_distance(eye).abs() > 0.1);
    near_ok.then_some(scene)
}

fn lenient_plan(scene: &Scene) -> Plan {
    let options = PlanOptions {
        budgets: Budgets {
            max_passes: 100_000,
            min_pixels: 1,
            min_weight: 0.0,
            stencil_bits: 16,
        },
        ..PlanOptions::default()
    };
    scene.plan(&options).expect("plan")
}

struct Tally {
    scenes: usize,
    checked: usize,
    reflected: usize,
    deep: usize,
    /// Pixels whose path goes through a portal.
    passages: usize,
}

/// The traced ray's path as the planner names it: its mirrors and portals
/// in order.
fn traced_path(traced: &Traced) -> Vec<Surface> {
    traced
        .bounces
        .iter()
        .filter_map(|b| match b.surface {
            SurfaceId::Mirror(i) => Some(Surface::Mirror(i)),
            SurfaceId::Portal(i) => Some(Surface::Portal(i)),
            SurfaceId::SphereMirror(_) | SurfaceId::Water(_) => None,
        })
        .collect()
}

fn check_scene(scene: &Scene, tally: &mut Tally, seed: u64) {
    let plan = lenient_plan(scene);
    let tracer = Tracer::new(scene);
    tally.scenes += 1;
    // Child regions lie inside their parent's (to rounding).
    for pass in plan.passes().iter().skip(1) {
        let parent = &plan.passes()[pass.parent.expect("a parent")];
        for v in &pass.region {
            assert!(
                convex_contains(&parent.region, *v)
                    || distance_to_boundary(&parent.region, *v) < 1e-2,
                "seed {seed}: pass {} ({:?}) has vertex {v} outside its parent's region",
                pass.id,
                pass.path
            );
        }
    }
    for py in 0..scene.camera.height {
        for px in 0..scene.camera.width {
            let p = Vec2::new(px as f32 + 0.5, py as f32 + 0.5);
            let near_edge = plan
                .passes()
                .iter()
                .skip(1)
                .any(|pass| distance_to_boundary(&pass.region, p) < EDGE_MARGIN);
            if near_edge {
                continue;
            }
            let traced = tracer.trace_pixel(px, py);
            let path = traced_path(&traced);
            tally.checked += 1;
            if !path.is_empty() {
                tally.reflected += 1;
            }
            if path.len() >= 2 {
                tally.deep += 1;
            }
            if path.iter().any(|s| s.portal().is_some()) {
                tally.passages += 1;
            }
            let pass = plan.passes().iter().find(|pass| pass.path == path);
            let Some(pass) = pass else {
                panic!(
                    "seed {seed}: pixel ({px}, {py}) goes along {path:?} but the plan has no such pass"
                );
            };
            assert!(
                convex_contains(&pass.region, p),
                "seed {seed}: pixel ({px}, {py}) goes along {path:?} but lies outside pass {}'s region",
                pass.id
            );
            // The pass's frustum holds what the ray ends on (portal culling
            // is conservative), to within rounding of its planes.
            if let (RayStop::Object(_), Some(hit)) = (traced.stop, traced.last_hit) {
                assert!(
                    pass.frustum.test_sphere(hit, 1e-3 * (1.0 + hit.length()))
                        != Containment::Outside,
                    "seed {seed}: pixel ({px}, {py}) ends on {hit} along {path:?}, outside pass {}'s \
                     frustum",
                    pass.id
                );
            }
            if traced.stop == RayStop::Background {
                for &c in &pass.children {
                    assert!(
                        !convex_contains(&plan.passes()[c].region, p),
                        "seed {seed}: pixel ({px}, {py}) sees the background after {path:?}, \
                         but pass {} ({:?}) claims it",
                        c,
                        plan.passes()[c].path
                    );
                }
            }
        }
    }
}

/// Checks `count` random scenes from seed `first` on (skipping the seeds
/// whose scene is rejected); prints and returns the tally.
fn check_random(first: u64, count: usize, extras: Extras) -> Tally {
    let mut tally = Tally {
        scenes: 0,
        checked: 0,
        reflected: 0,
        deep: 0,
        passages: 0,
    };
    let mut seed = first;
    while tally.scenes < count {
        let mut rng = Rng::new(seed);
        if let Some(scene) = random_scene(&mut rng, extras) {
            check_scene(&scene, &mut tally, seed);
        }
        seed += 1;
    }
    eprintln!(
        "{} scenes, {} pixels checked, {} reflected or passed, {} two or more deep, {} through \
         a portal",
        tally.scenes, tally.checked, tally.reflected, tally.deep, tally.passages
    );
    tally
}

impl Tally {
    /// Asserts that the check had something to check: more than
    /// `reflected` pixels seen in a mirror and more than `deep` seen
    /// through two or more.
    #[track_caller]
    fn at_least(&self, reflected: usize, deep: usize) {
        assert!(
            self.reflected > reflected,
            "only {} reflected pixels",
            self.reflected
        );
        assert!(
            self.deep > deep,
            "only {} pixels two or more bounces deep",
            self.deep
        );
    }
}

#[test]
fn plan_misses_nothing_and_draws_nothing_extra() {
    let tally = check_random(1, 400, MIRRORS);
    // The check must have had something to check: many reflected pixels,
    // and a good number seen through two or more mirrors.
    assert!(
        tally.checked > 400 * 64 * 48 / 2,
        "checked only {} pixels",
        tally.checked
    );
    tally.at_least(20_000, 1_000);
}

#[test]
fn plan_misses_nothing_with_objects() {
    let extras = Extras {
        objects: true,
        ..MIRRORS
    };
    check_random(10_001, 60, extras).at_least(5_000, 0);
}

/// Magnifying and minifying mirrors (each with its own random `magnify`):
/// the tracer's rays, continued from `p + t n`, still follow the passes'
/// mirror paths and regions, and their hits lie in the passes' frusta (the
/// portals through the moved polygons).
#[test]
fn plan_misses_nothing_with_magnifying_mirrors() {
    let extras = Extras {
        objects: true,
        magnify: true,
        ..MIRRORS
    };
    check_random(20_001, 150, extras).at_least(10_000, 500);
}

/// Portal pairs among the mirrors, with objects: the tracer's path of
/// reflections and passages is the `path` of a pass whose region holds the
/// pixel, its hits lie in that pass's frustum (through the exit), and
/// where it ends on the background no child claims the pixel.
#[test]
fn plan_misses_nothing_with_portals() {
    let extras = Extras {
        objects: true,
        magnify: false,
        portal_pairs: 1,
    };
    let one = check_random(30_001, 100, extras);
    one.at_least(5_000, 500);
    let two = check_random(
        40_001,
        60,
        Extras {
            portal_pairs: 2,
            ..extras
        },
    );
    assert!(
        one.passages + two.passages > 3_000,
        "only {} pixels went through a portal",
        one.passages + two.passages
    );
}

const MIRRORS: Extras = Extras {
    objects: false,
    magnify: false,
    portal_pairs: 0,
};
