//! The reference tracer's magnifying mirrors, by hand: the ray that leaves
//! a mirror with `magnify` t starts at `p + t n` (the real point of the
//! virtual point `R x + t n` the camera sees through `p`), skips what lies
//! in front of the mirror nearer than `t`, sees what lies up to `|t|`
//! behind a minifying one, and composes bounce after bounce.

use speculum_scene::glam::Vec3;
use speculum_scene::{RayStop, Scene, SurfaceId, Tracer};

fn scene(json: &str) -> Scene {
    Scene::from_json_str(json, "test.json").unwrap_or_else(|e| panic!("{e}"))
}

fn assert_close(actual: Vec3, expected: Vec3, tol: f32) {
    assert!(
        (actual - expected).abs().max_element() < tol,
        "got {actual}, expected {expected}"
    );
}

/// `magnify.rs`'s doc example, the floor y = 0 with t = 0.5: the point
/// X = (0, 2, 0) is imaged at (0, -2, 0) and lifted to X* = (0, -1.5, 0).
/// The camera at E = (0, 1, 3) looks straight at X*, so the centre pixel
/// (4, 4) of a 9 x 9 image looks along X* - E = (0, -2.5, -3).
///
/// ```text
/// floor hit    E + l (0, -2.5, -3), y = 0 at l = 0.4:   p = (0, 0, 1.8)
/// continues    from q = p + 0.5 (0, 1, 0) = (0, 0.5, 1.8) along (0, 2.5, -3) (reflected)
/// at y = 2     0.5 + 2.5 m = 2, m = 0.6:  (0, 2, 1.8 - 1.8) = (0, 2, 0) = X
/// ```
///
/// A red ball of radius 0.1 round X is hit 0.1 before X along the unit
/// direction (0, 2.5, -3) / sqrt(15.25): the pixel is red times the
/// reflectance 0.5. Without `magnify` the ray from p reaches y = 2 at
/// (0, 2, -0.6), 0.6 * 2.5 / sqrt(15.25) = 0.384 from the line through
/// X: it misses the ball and sees the blue background.
const FLOOR: &str = r#"{
  "camera": {"eye": [0, 1, 3], "target": [0, -1.5, 0], "up": [0, 1, 0],
             "fov_y_deg": 30, "near": 0.1, "far": 100, "width": 9, "height": 9},
  "background": [0, 0, 1], "max_bounces": 1,
  "objects": [{"kind": "sphere", "center": [0, 2, 0], "radius": 0.1, "color": [1, 0, 0]}],
  "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
               "half_size": [4, 4], "reflectance": [0.5, 0.5, 0.5], "magnify": 0.5}] }"#;

#[test]
fn the_doc_example_pixel_by_hand() {
    let s = scene(FLOOR);
    let t = Tracer::new(&s).trace_pixel(4, 4);
    assert_eq!(t.stop, RayStop::Object(0));
    assert_eq!(t.mirror_path, vec![0]);
    assert_close(t.bounces[0].point, Vec3::new(0.0, 0.0, 1.8), 1e-5);
    assert_close(t.bounces[0].origin, Vec3::new(0.0, 0.5, 1.8), 1e-5);
    let up = Vec3::new(0.0, 2.5, -3.0) / 15.25f32.sqrt();
    assert_close(t.bounces[0].direction, up, 1e-6);
    assert_close(
        t.last_hit.unwrap(),
        Vec3::new(0.0, 2.0, 0.0) - 0.1 * up,
        1e-5,
    );
    assert_close(t.color, Vec3::new(0.5, 0.0, 0.0), 1e-6);

    // The same mirror without the trick misses the ball.
    let plain = scene(&FLOOR.replace(r#", "magnify": 0.5"#, ""));
    let t = Tracer::new(&plain).trace_pixel(4, 4);
    assert_eq!(t.stop, RayStop::Background);
    assert_eq!(t.bounces[0].origin, t.bounces[0].point);
    assert_close(t.color, Vec3::new(0.0, 0.0, 0.5), 1e-6);
}

/// What lies between the mirror and the shifted scene. The plain mirror's
/// ray from p = (0, 0, 1.8) along (0, 2.5, -3) crosses y in [0.1, 0.3] at
/// z in [1.44, 1.68]: a green slab x in [-1, 1], y in [0.1, 0.3], z in
/// [1.3, 1.7] stops it (the camera's own ray passes it at z >= 1.92). With
/// t = 0.5 the ray starts at y = 0.5, above the slab (s = y < t): skipped,
/// the ball shows. With t = -0.5 the ray starts at (0, -0.5, 1.8), under
/// the floor; it crosses y in [-0.4, -0.3] at z in [1.56, 1.68], where a
/// blue slab x in [-1, 1], z in [1.5, 1.7] hidden under the mirror is hit
/// from below (its face y = -0.4).
#[test]
fn objects_nearer_than_the_offset_are_skipped_and_minifying_mirrors_see_behind() {
    let slab = r#"{"kind": "box", "center": [0, 0.2, 1.5], "half_extents": [1, 0.1, 0.2], "color": [0, 1, 0]}"#;
    let with_slab = FLOOR.replace(r#""objects": ["#, &format!(r#""objects": [{slab}, "#));
    let plain = scene(&with_slab.replace(r#", "magnify": 0.5"#, ""));
    let t = Tracer::new(&plain).trace_pixel(4, 4);
    assert_eq!(
        t.stop,
        RayStop::Object(0),
        "the slab blocks the plain mirror"
    );
    let magnified = scene(&with_slab);
    let t = Tracer::new(&magnified).trace_pixel(4, 4);
    assert_eq!(
        t.stop,
        RayStop::Object(1),
        "the slab is skipped, the ball shows"
    );

    let under = r#"{"kind": "box", "center": [0, -0.35, 1.6], "half_extents": [1, 0.05, 0.1], "color": [0, 0, 0.6]}"#;
    let minified = scene(
        &FLOOR
            .replace(r#""magnify": 0.5"#, r#""magnify": -0.5"#)
            .replace(r#""objects": ["#, &format!(r#""objects": [{under}, "#)),
    );
    let t = Tracer::new(&minified).trace_pixel(4, 4);
    assert_close(t.bounces[0].origin, Vec3::new(0.0, -0.5, 1.8), 1e-5);
    assert_eq!(t.stop, RayStop::Object(0));
    let hit = t.last_hit.unwrap();
    // y = -0.4 at m = 0.1 / 2.5 along (0, 2.5, -3): z = 1.8 - 0.12 = 1.68.
    assert_close(hit, Vec3::new(0.0, -0.4, 1.68), 1e-5);
    assert_close(t.color, Vec3::new(0.0, 0.0, 0.3), 1e-6);
}

/// Two facing magnifying mirrors along z, each bounce with its own t,
/// applied to the ray it continues. A ray from (0, 0, 0) along -z:
///
/// ```text
/// mirror 0   z = -2 facing +z, t0 = 0.3:   hit (0, 0, -2), continues from (0, 0, -1.7) along +z
/// mirror 1   z = 2 facing -z, t1 = -0.2:   hit (0, 0, 2), continues from (0, 0, 2.2) along -z
/// mirror 0   again:                        hit (0, 0, -2), from (0, 0, -1.7), then past
///            max_bounces = 3 at mirror 1: black
/// ```
#[test]
fn bounces_compose_each_with_its_own_offset() {
    let s = scene(
        r#"{
      "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0], "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 3, "height": 3},
      "background": [1, 1, 1], "max_bounces": 3,
      "mirrors": [
        {"center": [0, 0, -2], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [2, 2],
         "reflectance": [0.5, 0.5, 0.5], "magnify": 0.3},
        {"center": [0, 0, 2], "normal": [0, 0, -1], "up": [0, 1, 0], "half_size": [2, 2],
         "reflectance": [0.5, 0.5, 0.5], "magnify": -0.2}] }"#,
    );
    let t = Tracer::new(&s).trace_ray(Vec3::ZERO, Vec3::NEG_Z);
    assert_eq!(t.mirror_path, vec![0, 1, 0]);
    assert_eq!(t.stop, RayStop::BounceLimit(SurfaceId::Mirror(1)));
    let origins: Vec<f32> = t.bounces.iter().map(|b| b.origin.z).collect();
    let points: Vec<f32> = t.bounces.iter().map(|b| b.point.z).collect();
    assert_eq!(points, vec![-2.0, 2.0, -2.0]);
    for (got, want) in origins.iter().zip([-1.7f32, 2.2, -1.7]) {
        assert!((got - want).abs() < 1e-6, "{origins:?}");
    }
}
