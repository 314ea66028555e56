//! Portals: the scene format's `portals`, validated by field path, and the
//! reference tracer's passage rule, with pixels worked by hand.

use serde_json::{Value, json};
use speculum_scene::glam::Vec3;
use speculum_scene::{RayStop, Scene, SurfaceId, Tracer};

/// A 3 x 3 image at 90 degrees (tan 45 = 1): pixel (1, 1) looks straight
/// down -z from (0, 1, 2); pixel (2, 1) along (2/3, 0, -1). Blue is on the
/// wall z = -3 facing +z, orange on the wall x = 6 facing -x, both 8 x 3.
/// A red box around the origin's left (x in [-2.5, -1.5]) and a green wall
/// further back (x in [-3, -2.5], z in [-10, -5]).
fn room() -> Value {
    json!({
        "camera": {"eye": [0, 1, 2], "target": [0, 1, -3], "up": [0, 1, 0],
                   "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 3, "height": 3},
        "background": [0, 0, 0.5],
        "max_bounces": 4,
        "objects": [
            {"kind": "box", "center": [-2, 1, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 0, 0]},
            {"kind": "box", "center": [-2.75, 1, -7.5], "half_extents": [0.25, 1, 2.5], "color": [0, 1, 0]}
        ],
        "portals": [
            {"id": "blue", "center": [0, 1, -3], "normal": [0, 0, 1], "up": [0, 1, 0],
             "half_size": [4, 1.5], "to": "orange", "transmittance": [0.9, 0.95, 1]},
            {"id": "orange", "center": [6, 1, 0], "normal": [-1, 0, 0], "up": [0, 1, 0],
             "half_size": [4, 1.5], "to": "blue"}
        ]
    })
}

fn load(v: &Value) -> Scene {
    Scene::from_json_str(&v.to_string(), "scenes/x.json").unwrap()
}

#[track_caller]
fn close(a: Vec3, b: Vec3) {
    assert!((a - b).abs().max_element() < 1e-5, "{a} vs {b}");
}

/// Pixel (1, 1): its ray hits blue at p = (0, 1, -3), the centre; q = 0,
/// so it leaves orange at c_B = (6, 1, 0), along d' = -(d.n_A) n_B =
/// -(-1)(-1, 0, 0) = (-1, 0, 0), and meets the red box's face x = -1.5.
/// Its colour: blue's transmittance times red, (0.9, 0, 0).
#[test]
fn the_centre_pixel_goes_through_the_pair_to_the_red_box() {
    let scene = load(&room());
    let tracer = Tracer::new(&scene);
    let t = tracer.trace_pixel(1, 1);
    close(t.color, Vec3::new(0.9, 0.0, 0.0));
    assert_eq!(t.stop, RayStop::Object(0));
    assert_eq!(t.bounces.len(), 1);
    assert_eq!(t.bounces[0].surface, SurfaceId::Portal(0));
    close(t.bounces[0].point, Vec3::new(0.0, 1.0, -3.0));
    close(t.bounces[0].origin, Vec3::new(6.0, 1.0, 0.0));
    close(t.bounces[0].direction, Vec3::new(-1.0, 0.0, 0.0));
    close(t.last_hit.unwrap(), Vec3::new(-1.5, 1.0, 0.0));
    assert!(t.mirror_path.is_empty());
}

/// Pixel (2, 1): d = (2/3, 0, -1) (before normalising) hits blue after
/// 5 units of z at p = (10/3, 1, -3); r_A = cross(y, z) = x, r_B =
/// cross(y, -x) = z, so p' = c_B - (10/3) z = (6, 1, -10/3) and d' =
/// -(2/3) z + n_B = (-1, 0, -2/3): at x = -2.5, after 8.5 units of x,
/// z = -10/3 - 17/3 = -9, on the green wall's face.
#[test]
fn an_off_centre_pixel_turns_half_a_turn_to_the_green_wall() {
    let scene = load(&room());
    let tracer = Tracer::new(&scene);
    let t = tracer.trace_pixel(2, 1);
    close(t.color, Vec3::new(0.0, 0.95, 0.0));
    assert_eq!(t.stop, RayStop::Object(1));
    close(t.bounces[0].point, Vec3::new(10.0 / 3.0, 1.0, -3.0));
    close(t.bounces[0].origin, Vec3::new(6.0, 1.0, -10.0 / 3.0));
    close(
        t.bounces[0].direction,
        Vec3::new(-1.0, 0.0, -2.0 / 3.0).normalize(),
    );
    close(t.last_hit.unwrap(), Vec3::new(-2.5, 1.0, -9.0));
}

/// The back of a portal is black; a passage counts toward max_bounces.
#[test]
fn the_back_is_black_and_a_passage_is_a_bounce() {
    let scene = load(&room());
    let tracer = Tracer::new(&scene);
    // From behind orange (x = 7) towards -x: its back.
    let t = tracer.trace_ray(Vec3::new(7.0, 1.0, 0.0), Vec3::NEG_X);
    assert_eq!(t.color, Vec3::ZERO);
    assert_eq!(t.stop, RayStop::Back(SurfaceId::Portal(1)));
    let mut v = room();
    v["max_bounces"] = json!(0);
    let scene = load(&v);
    let t = Tracer::new(&scene).trace_pixel(1, 1);
    assert_eq!(t.color, Vec3::ZERO);
    assert_eq!(t.stop, RayStop::BounceLimit(SurfaceId::Portal(0)));
}

/// A one-way chain a -> b -> c -> a takes a ray through each portal it
/// meets, in turn, each exit leading on by its own `to`.
#[test]
fn a_one_way_chain_is_followed_in_order() {
    // Three portals 2 x 2 on the plane z = 0 side by side, all facing +z,
    // a -> b -> c -> a; the camera looks at a from z = 5. The passage comes
    // out of b travelling +z, away from everything: one bounce, then the
    // background.
    let v = json!({
        "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
                   "fov_y_deg": 20, "near": 0.1, "far": 100, "width": 1, "height": 1},
        "background": [0.2, 0.4, 0.6],
        "max_bounces": 8,
        "portals": [
            {"id": "a", "center": [0, 0, 0], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [1, 1], "to": "b"},
            {"id": "b", "center": [10, 0, 0], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [1, 1], "to": "c"},
            {"id": "c", "center": [20, 0, 0], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [1, 1], "to": "a"}
        ]
    });
    let scene = load(&v);
    let t = Tracer::new(&scene).trace_pixel(0, 0);
    assert_eq!(t.bounces.len(), 1);
    assert_eq!(t.bounces[0].surface, SurfaceId::Portal(0));
    close(t.bounces[0].origin, Vec3::new(10.0, 0.0, 0.0));
    // Into a along -z, out of b along +z: n_A = n_B = z, d' = -(d.n_A) n_B = +z.
    close(t.bounces[0].direction, Vec3::Z);
    assert_eq!(t.stop, RayStop::Background);
    assert_eq!(
        scene.portals.iter().map(|p| p.to).collect::<Vec<_>>(),
        [1, 2, 0]
    );
    // b turned to face -z, and c moved in front of it at (10, 0, -5)
    // facing +z: the ray leaves b along d' = -(d.n_a) n_b = -z, enters c,
    // and comes out of a (q = 0: at its centre) along -(d.n_c) n_a = +z,
    // ignoring a, which it leaves: into the background.
    let mut v = v;
    v["portals"][1]["normal"] = json!([0, 0, -1]);
    v["portals"][2]["center"] = json!([10, 0, -5]);
    let scene = load(&v);
    let t = Tracer::new(&scene).trace_pixel(0, 0);
    let surfaces: Vec<SurfaceId> = t.bounces.iter().map(|b| b.surface).collect();
    assert_eq!(surfaces, [SurfaceId::Portal(0), SurfaceId::Portal(2)]);
    close(t.bounces[0].direction, Vec3::NEG_Z);
    close(t.bounces[1].origin, Vec3::new(0.0, 0.0, 0.0));
    close(t.bounces[1].direction, Vec3::Z);
    assert_eq!(t.stop, RayStop::Background);
}

fn error_of(v: &Value) -> String {
    match Scene::from_json_str(&v.to_string(), "scenes/x.json") {
        Ok(_) => panic!("accepted: {v}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_portals_are_named_by_field() {
    let mut v = room();
    v["portals"][1]["to"] = json!("orang");
    let mut w = room();
    w["portals"][0]["to"] = json!("orang");
    assert_eq!(
        error_of(&w),
        "scenes/x.json: portals[0].to: names no portal: \"orang\" (did you mean \"orange\"?); \
         the portals are \"blue\", \"orange\""
    );
    v["portals"][1]["to"] = json!("orange");
    assert_eq!(
        error_of(&v),
        "scenes/x.json: portals[1].to: is the portal's own id \"orange\"; a portal leads to another"
    );
    let mut v = room();
    v["portals"][1]["id"] = json!("blue");
    assert_eq!(
        error_of(&v),
        "scenes/x.json: portals[1].id: \"blue\" is already the id of portals[0]"
    );
    let mut v = room();
    v["portals"][0]["id"] = json!("");
    assert_eq!(
        error_of(&v),
        "scenes/x.json: portals[0].id: must not be empty"
    );
    let mut v = room();
    v["portals"][1]["half_size"] = json!([4, 1.4]);
    assert_eq!(
        error_of(&v),
        "scenes/x.json: portals[0].half_size: must equal the half_size of its exit portals[1] \
         (\"orange\", [4, 1.4]): a portal does not scale, got [4, 1.5]"
    );
    let mut v = room();
    v["portals"][0]["vertices"] = json!([[0, 0, 0], [1, 0, 0], [1, 1, 0]]);
    assert_eq!(
        error_of(&v),
        "scenes/x.json: portals[0].vertices: a portal is a rectangle (center, normal, up, \
         half_size); `vertices` are for mirrors only"
    );
    let mut v = room();
    v["portals"][1]["up"] = json!([-2, 0, 0]);
    assert!(
        error_of(&v)
            .starts_with("scenes/x.json: portals[1].up: must not be parallel to the normal"),
        "{}",
        error_of(&v)
    );
    let mut v = room();
    v["portals"][0]["transmittance"] = json!([0.5, 1.5, 1]);
    assert!(
        error_of(&v).starts_with("scenes/x.json: portals[0].transmittance"),
        "{}",
        error_of(&v)
    );
    let mut v = room();
    v["portals"][0]["half_size"] = json!([4, 0]);
    v["portals"][1]["half_size"] = json!([4, 0]);
    assert_eq!(
        error_of(&v),
        "scenes/x.json: portals[0].half_size: must be positive, got [4, 0]"
    );
    let mut v = room();
    v["portals"][0].as_object_mut().unwrap().remove("to");
    assert!(error_of(&v).contains("portals[0]"), "{}", error_of(&v));
}

/// The scene's portals are the planner's: the plan has a pass through blue.
#[test]
fn the_plan_has_a_pass_through_the_portal() {
    let scene = load(&room());
    let plan = scene.plan(&speculum_scene::PlanOptions::default()).unwrap();
    let paths: Vec<String> = plan
        .passes()
        .iter()
        .map(|p| {
            p.path
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    assert!(paths.contains(&"p0".to_owned()), "{paths:?}");
}
