//! Known-answer tests of the reference tracer: every expected colour and
//! mirror path below is derived by hand in the comments.
//!
//! Common camera: fov_y = 90 degrees, so tan(fov/2) = 1, and a square image
//! of N x N pixels; pixel (px, py) looks along the unnormalised direction
//!
//! ```text
//! forward + right * sx + up * sy,   sx = 2 (px + 0.5) / N - 1,   sy = 1 - 2 (py + 0.5) / N
//! ```
//!
//! For N = 8: sx (and -sy) for px = 0..7 is -0.875, -0.625, -0.375, -0.125,
//! 0.125, 0.375, 0.625, 0.875.

use speculum_scene::glam::Vec3;
use speculum_scene::{RayStop, Scene, SurfaceId, TraceOptions, Tracer};

/// `text` with `from` replaced by `to`; `from` must occur.
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "test bug: {from:?} not in the scene");
    text.replace(from, to)
}

fn scene(json: &str) -> Scene {
    Scene::from_json_str(json, "test.json").unwrap_or_else(|e| panic!("{e}"))
}

fn assert_close(actual: Vec3, expected: Vec3) {
    assert!(
        (actual - expected).abs().max_element() < 1e-5,
        "got {actual}, expected {expected}"
    );
}

/// Camera at the origin looking down -z (right = +x, up = +y), 8 x 8, fov 90.
/// Box x in [-3, -1], y in [-1, 1], z in [-4, -2], colour (1, 0.5, 0.25).
/// Lambert with L = (3, 0, 4) / 5 = (0.6, 0, 0.8), ambient 0.2.
const BOX_LAMBERT: &str = r#"{
  "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0],
             "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 8, "height": 8},
  "background": [0, 0, 0],
  "max_bounces": 1,
  "shading": "lambert",
  "light": {"direction_to_light": [3, 0, 4], "ambient": 0.2},
  "objects": [{"kind": "box", "center": [-2, 0, -3], "half_extents": [1, 1, 1], "color": [1, 0.5, 0.25]}]
}"#;

#[test]
fn box_faces_and_lambert_shades_by_hand() {
    let s = scene(BOX_LAMBERT);
    let t = Tracer::new(&s);

    // Pixel (1, 3): direction (-0.625, 0.125, -1) reaches the front face z = -2
    // at x = -1.25, y = 0.25: inside x in [-3, -1], y in [-1, 1]. Normal +z,
    // N.L = 0.8, factor 0.2 + 0.8 * 0.8 = 0.84.
    let front = t.trace_pixel(1, 3);
    assert_eq!(front.stop, RayStop::Object(0));
    assert_close(front.color, Vec3::new(1.0, 0.5, 0.25) * 0.84);

    // Pixel (2, 3): direction (-0.375, 0.125, -1) misses the front face
    // (x = -0.75 at z = -2) and meets the right face x = -1 at t = 1/0.375,
    // z = -2.667, y = 0.333: inside. Normal +x, N.L = 0.6, factor 0.2 + 0.8 * 0.6 = 0.68.
    let side = t.trace_pixel(2, 3);
    assert_eq!(side.stop, RayStop::Object(0));
    assert_close(side.color, Vec3::new(1.0, 0.5, 0.25) * 0.68);

    // Pixel (3, 3): direction (-0.125, 0.125, -1) reaches x = -1 only at z = -8,
    // behind the box, and the front face at x = -0.25: background.
    let miss = t.trace_pixel(3, 3);
    assert_eq!(miss.stop, RayStop::Background);
    assert_eq!(miss.color, Vec3::ZERO);

    // Pixel (2, 0): direction (-0.375, 0.875, -1) is at y = 2.333 on the
    // plane x = -1: above the box.
    assert_eq!(t.trace_pixel(2, 0).stop, RayStop::Background);

    // The rendered image agrees, and the 8-bit values are
    // round(0.84 * 255) = 214, round(0.42 * 255) = 107, round(0.21 * 255) = 54 (53.55),
    // round(0.68 * 255) = 173 (173.4), round(0.34 * 255) = 87 (86.7), round(0.17 * 255) = 43 (43.35).
    let image = t.render(&TraceOptions::default());
    let rgb = image.to_rgb8();
    let at = |x: usize, y: usize| &rgb[3 * (y * 8 + x)..3 * (y * 8 + x) + 3];
    assert_eq!(at(1, 3), &[214, 107, 54]);
    assert_eq!(at(2, 3), &[173, 87, 43]);
    assert_eq!(at(3, 3), &[0, 0, 0]);
}

#[test]
fn unlit_box_shows_its_colour_and_primary_ray_is_normalised() {
    let s = scene(&replaced(BOX_LAMBERT, "\"lambert\"", "\"unlit\""));
    let t = Tracer::new(&s);
    assert_eq!(t.trace_pixel(1, 3).color, Vec3::new(1.0, 0.5, 0.25));
    assert_eq!(t.trace_pixel(2, 3).color, Vec3::new(1.0, 0.5, 0.25));
    // Pixel (0, 7): (-0.875, -0.875, -1) / sqrt(0.875^2 * 2 + 1).
    let ray = t.primary_ray(0, 7);
    let len = (0.875f32 * 0.875 * 2.0 + 1.0).sqrt();
    assert_eq!(ray.origin, Vec3::ZERO);
    assert_close(ray.direction, Vec3::new(-0.875, -0.875, -1.0) / len);
}

/// Floor mirror y = 0 (normal +y), x in [-5, 5], z in [-10, 0]; camera at
/// (0, 1, 0) looking down -z, 8 x 8, fov 90. Box x in [-0.6, 0.6],
/// y in [0.5, 1.5], z in [-4.5, -3.5], colour (1, 1, 0.5).
///
/// A pixel ray (sx, sy, -1) with sy < 0 meets the floor at t = 1/|sy| and
/// continues as the ray from the mirrored eye (0, -1, 0) along (sx, |sy|, -1).
const FLOOR_MIRROR: &str = r#"{
  "camera": {"eye": [0, 1, 0], "target": [0, 1, -1], "up": [0, 1, 0],
             "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 8, "height": 8},
  "background": [0.1, 0.2, 0.3],
  "max_bounces": 1,
  "objects": [{"kind": "box", "center": [0, 1, -4], "half_extents": [0.6, 0.5, 0.5], "color": [1, 1, 0.5]}],
  "mirrors": [{"center": [0, 0, -5], "normal": [0, 1, 0], "up": [0, 0, -1],
               "half_size": [5, 5], "reflectance": [0.5, 0.6, 0.7]}]
}"#;

#[test]
fn floor_mirror_reflection_by_hand() {
    let s = scene(FLOOR_MIRROR);
    let t = Tracer::new(&s);
    let box_color = Vec3::new(1.0, 1.0, 0.5);
    let r = Vec3::new(0.5, 0.6, 0.7);

    // Pixel (3, 3): (-0.125, 0.125, -1) from (0, 1, 0) reaches z = -3.5 at
    // x = -0.4375, y = 1.4375: the box's front face, seen directly.
    let direct = t.trace_pixel(3, 3);
    assert_eq!(
        (direct.stop, direct.mirror_path.clone()),
        (RayStop::Object(0), vec![])
    );
    assert_eq!(direct.color, box_color);

    // Pixel (4, 6): (0.125, -0.625, -1) meets the floor at t = 1.6, (0.2, 0, -1.6),
    // inside the mirror. From the mirrored eye (0, -1, 0) along (0.125, 0.625, -1)
    // it reaches z = -3.5 at x = 0.4375, y = -1 + 3.5 * 0.625 = 1.1875: the front face.
    let reflected = t.trace_pixel(4, 6);
    assert_eq!(reflected.mirror_path, vec![0]);
    assert_eq!(reflected.stop, RayStop::Object(0));
    assert_close(reflected.color, r * box_color);

    // Pixel (3, 5): (-0.125, -0.375, -1): floor at t = 2.667. From (0, -1, 0)
    // along (-0.125, 0.375, -1): y = 0.3125 < 0.5 at z = -3.5 (below the front
    // face), then the bottom face y = 0.5 at t = 4: x = -0.5, z = -4: inside.
    let bottom = t.trace_pixel(3, 5);
    assert_eq!(
        (bottom.stop, bottom.mirror_path.clone()),
        (RayStop::Object(0), vec![0])
    );
    assert_close(bottom.color, r * box_color);

    // Pixel (3, 7): (-0.125, -0.875, -1): from (0, -1, 0), y = 2.06 at z = -3.5
    // (above the front face) and y = 1.5 at z = -2.857 (in front of the box):
    // the reflected ray sees the background.
    let sky = t.trace_pixel(3, 7);
    assert_eq!(
        (sky.stop, sky.mirror_path.clone()),
        (RayStop::Background, vec![0])
    );
    assert_close(sky.color, r * Vec3::new(0.1, 0.2, 0.3));

    // The polygon form with the rectangle's corners gives the same pixels. The
    // corners (formula of scene-format.md): n = +y, u = -z, r = cross(u, n) = +x;
    // center (0, 0, -5) -+ 5 r -+ 5 u.
    let poly = scene(&replaced(
        FLOOR_MIRROR,
        r#""center": [0, 0, -5], "normal": [0, 1, 0], "up": [0, 0, -1],
               "half_size": [5, 5]"#,
        r#""vertices": [[-5, 0, 0], [5, 0, 0], [5, 0, -10], [-5, 0, -10]]"#,
    ));
    assert_eq!(poly.mirrors[0].vertices, s.mirrors[0].vertices);
    assert_eq!(poly.mirrors[0].normal, Vec3::Y);
    let tp = Tracer::new(&poly);
    for (x, y) in [(3, 3), (4, 6), (3, 5), (3, 7)] {
        assert_eq!(tp.trace_pixel(x, y), t.trace_pixel(x, y));
    }
}

#[test]
fn lighting_is_the_same_seen_directly_and_in_a_mirror() {
    // L = (0, 3, 4) / 5 = (0, 0.6, 0.8), ambient 0.25. Front face (+z): N.L = 0.8,
    // factor 0.25 + 0.75 * 0.8 = 0.85. Bottom face (-y): N.L = -0.6 -> 0, factor 0.25.
    let s = scene(&replaced(
        FLOOR_MIRROR,
        r#""max_bounces": 1,"#,
        r#""max_bounces": 1, "shading": "lambert", "light": {"direction_to_light": [0, 3, 4], "ambient": 0.25},"#,
    ));
    let t = Tracer::new(&s);
    let c = Vec3::new(1.0, 1.0, 0.5);
    let r = Vec3::new(0.5, 0.6, 0.7);
    assert_close(t.trace_pixel(3, 3).color, c * 0.85);
    assert_close(t.trace_pixel(4, 6).color, r * c * 0.85);
    assert_close(t.trace_pixel(3, 5).color, r * c * 0.25);
}

#[test]
fn zero_bounces_make_mirrors_black() {
    let s = scene(&replaced(
        FLOOR_MIRROR,
        r#""max_bounces": 1"#,
        r#""max_bounces": 0"#,
    ));
    let t = Tracer::new(&s);
    let hit = t.trace_pixel(4, 6);
    assert_eq!(hit.color, Vec3::ZERO);
    assert_eq!(hit.stop, RayStop::BounceLimit(SurfaceId::Mirror(0)));
    assert!(hit.mirror_path.is_empty());
    // Objects seen directly are unaffected.
    assert_eq!(t.trace_pixel(3, 3).color, Vec3::new(1.0, 1.0, 0.5));
}

#[test]
fn back_of_a_mirror_is_black() {
    // The same floor, reflecting downwards: the camera above sees its back.
    let s = scene(&replaced(
        FLOOR_MIRROR,
        r#""normal": [0, 1, 0]"#,
        r#""normal": [0, -1, 0]"#,
    ));
    let t = Tracer::new(&s);
    for (x, y) in [(4, 6), (3, 5), (3, 7)] {
        let hit = t.trace_pixel(x, y);
        assert_eq!(hit.color, Vec3::ZERO);
        assert_eq!(hit.stop, RayStop::Back(SurfaceId::Mirror(0)));
        assert!(hit.mirror_path.is_empty());
    }
}

/// Mirrors A (index 0) at z = -1 facing +z and B (index 1) at z = +1 facing -z,
/// both x in [-5, 15], y in [-5, 5]. The camera at the origin looks at
/// (0.25, 0, -1); with a 5 x 5 image the centre pixel (2, 2) looks exactly
/// along d = (0.25, 0, -1). It meets A at x = 0.25, B at x = 0.75, A at
/// x = 1.25, then crosses x = 1.5 at z = 0: the face x = 1.5 of the box
/// x in [1.5, 2.5], z in [-0.9, 0.9]. Before that the ray stays at x < 1.5.
const FACING_MIRRORS: &str = r#"{
  "camera": {"eye": [0, 0, 0], "target": [0.25, 0, -1], "up": [0, 1, 0],
             "fov_y_deg": 40, "near": 0.1, "far": 100, "width": 5, "height": 5},
  "background": [0, 0, 0],
  "max_bounces": 3,
  "objects": [{"kind": "box", "center": [2, 0, 0], "half_extents": [0.5, 5, 0.9], "color": [1, 1, 1]}],
  "mirrors": [
    {"center": [5, 0, -1], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [10, 5], "reflectance": [0.5, 0.9, 1]},
    {"center": [5, 0, 1], "normal": [0, 0, -1], "up": [0, 1, 0], "half_size": [10, 5], "reflectance": [0.8, 0.5, 0.25]}
  ]
}"#;

#[test]
fn facing_mirrors_multiply_reflectances() {
    let s = scene(FACING_MIRRORS);
    let t = Tracer::new(&s);
    let hit = t.trace_pixel(2, 2);
    assert_eq!(hit.mirror_path, vec![0, 1, 0]);
    assert_eq!(hit.stop, RayStop::Object(0));
    // rA^2 rB = (0.25 * 0.8, 0.81 * 0.5, 1 * 0.25) = (0.2, 0.405, 0.25).
    assert_close(hit.color, Vec3::new(0.2, 0.405, 0.25));

    // With two bounces allowed the third reflection (from A again) is refused.
    let s2 = scene(&replaced(
        FACING_MIRRORS,
        r#""max_bounces": 3"#,
        r#""max_bounces": 2"#,
    ));
    let hit2 = Tracer::new(&s2).trace_pixel(2, 2);
    assert_eq!(hit2.mirror_path, vec![0, 1]);
    assert_eq!(hit2.stop, RayStop::BounceLimit(SurfaceId::Mirror(0)));
    assert_eq!(hit2.color, Vec3::ZERO);

    // The same ray through the single-ray API, from the eye along d.
    let free = speculum_scene::trace::trace_ray(&s, Vec3::ZERO, Vec3::new(0.25, 0.0, -1.0));
    assert_eq!(free.mirror_path, vec![0, 1, 0]);
    assert_close(free.color, hit.color);
}

/// Camera at the origin looking down -z, 8 x 8, fov 90. Thin box A at
/// z in [-5.1, -5] (view depths 5 to 5.1), box B at z in [-8.1, -8].
/// Pixel (0, 3) looks along (-0.875, 0.125, -1): it reaches A's face at view
/// depth 5 but ray length 5 * |(-0.875, 0.125, -1)| = 6.67.
const DEPTH: &str = r#"{
  "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0],
             "fov_y_deg": 90, "near": NEAR, "far": FAR, "width": 8, "height": 8},
  "background": [0, 0, 1],
  "max_bounces": 1,
  "objects": [
    {"kind": "box", "center": [0, 0, -5.05], "half_extents": [20, 20, 0.05], "color": [1, 0, 0]},
    {"kind": "box", "center": [0, 0, -8.05], "half_extents": [40, 40, 0.05], "color": [0, 1, 0]}
  ]
}"#;

fn depth_scene(near: &str, far: &str) -> Scene {
    scene(&replaced(&replaced(DEPTH, "NEAR", near), "FAR", far))
}

#[test]
fn near_and_far_clip_by_view_depth_not_ray_length() {
    let red = Vec3::new(1.0, 0.0, 0.0);
    let green = Vec3::new(0.0, 1.0, 0.0);
    let blue = Vec3::new(0.0, 0.0, 1.0);
    // far = 5.05: A's face at depth 5 is kept although the ray length is 6.67.
    assert_eq!(
        Tracer::new(&depth_scene("0.1", "5.05"))
            .trace_pixel(0, 3)
            .color,
        red
    );
    // far = 4.99: everything is beyond far: background.
    assert_eq!(
        Tracer::new(&depth_scene("0.1", "4.99"))
            .trace_pixel(0, 3)
            .color,
        blue
    );
    // near = 5.2: A (depths 5 to 5.1) is entirely in front of near: B shows.
    assert_eq!(
        Tracer::new(&depth_scene("5.2", "100"))
            .trace_pixel(0, 3)
            .color,
        green
    );
    // near = 6.6 is still below B's depth 8 although the ray length to B is 10.7.
    assert_eq!(
        Tracer::new(&depth_scene("6.6", "100"))
            .trace_pixel(0, 3)
            .color,
        green
    );
}

#[test]
fn secondary_rays_are_not_clipped() {
    // far = 2: the floor hit of pixel (4, 6) is at view depth 1.6 (kept), the
    // box it reflects is 3.5 away and still seen; the direct view of the box at
    // depth 3.5 is clipped.
    let s = scene(&replaced(FLOOR_MIRROR, r#""far": 100"#, r#""far": 2"#));
    let t = Tracer::new(&s);
    assert_eq!(t.trace_pixel(4, 6).stop, RayStop::Object(0));
    assert_eq!(t.trace_pixel(3, 3).stop, RayStop::Background);
}

#[test]
fn supersampling_averages_in_linear_space() {
    // 1 x 1 image, fov 90: the pixel spans sx, sy in [-1, 1]. With samples = 2
    // the sub-rays have sx, sy = -0.5 or 0.5. The box face at z = -2 covers
    // x >= 0 only, so two of the four sub-rays see red (1, 0, 0), two blue.
    let s = scene(
        r#"{
      "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0],
                 "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 1, "height": 1},
      "background": [0, 0, 1], "max_bounces": 1,
      "objects": [{"kind": "box", "center": [5, 0, -3], "half_extents": [5, 10, 1], "color": [1, 0, 0]}] }"#,
    );
    let t = Tracer::new(&s);
    let aa = t.render(&TraceOptions {
        samples: 2,
        parallel: false,
        ..TraceOptions::default()
    });
    assert_close(aa.get(0, 0).unwrap(), Vec3::new(0.5, 0.0, 0.5));
    // samples = 4: sx = -0.75, -0.25, 0.25, 0.75: again half and half.
    let aa4 = t.render(&TraceOptions {
        samples: 4,
        parallel: true,
        ..TraceOptions::default()
    });
    assert_close(aa4.get(0, 0).unwrap(), Vec3::new(0.5, 0.0, 0.5));
}

#[test]
fn parallel_and_sequential_renders_agree_and_report_progress() {
    use std::sync::atomic::{AtomicU32, Ordering};
    let s = scene(FLOOR_MIRROR);
    let t = Tracer::new(&s);
    let calls = AtomicU32::new(0);
    let max_done = AtomicU32::new(0);
    let par = t.render_with_progress(&TraceOptions::default(), &|done, total| {
        assert_eq!(total, 8);
        calls.fetch_add(1, Ordering::Relaxed);
        max_done.fetch_max(done, Ordering::Relaxed);
    });
    let seq = t.render(&TraceOptions {
        samples: 1,
        parallel: false,
        ..TraceOptions::default()
    });
    assert_eq!(par, seq);
    assert_eq!(calls.load(Ordering::Relaxed), 8);
    assert_eq!(max_done.load(Ordering::Relaxed), 8);
    // Every pixel of the render is its centre ray.
    for y in 0..8 {
        for x in 0..8 {
            assert_eq!(par.get(x, y), Some(t.trace_pixel(x, y).color));
        }
    }
}

#[test]
fn sphere_pixel_by_hand() {
    // Camera at the origin looking down -z, 8 x 8, fov 90. Sphere at c = (0, 0, -4),
    // radius 1. Pixel (3, 3) looks along d = (-0.125, 0.125, -1) / 1.0155048
    // (|(-0.125, 0.125, -1)| = sqrt(1.03125)). With o - c = (0, 0, 4):
    // b = d.(o - c) = -4 / 1.0155048 = -3.9389277, disc = b^2 - (16 - 1) = 16/1.03125 - 15 = 0.5151515,
    // t = -b - sqrt(disc) = 3.2211871, hit p = t d = (-0.3965007, 0.3965007, -3.1720058),
    // outward normal p - c = (-0.3965007, 0.3965007, 0.8279942).
    // Lambert with L = +z and ambient 0: colour = 0.8279942 * (1, 1, 1).
    let s = scene(
        r#"{
      "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0],
                 "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 8, "height": 8},
      "background": [0, 0, 0], "max_bounces": 1, "shading": "lambert",
      "light": {"direction_to_light": [0, 0, 2], "ambient": 0},
      "objects": [{"kind": "sphere", "center": [0, 0, -4], "radius": 1, "color": [1, 1, 1]}] }"#,
    );
    let hit = Tracer::new(&s).trace_pixel(3, 3);
    assert_eq!(hit.stop, RayStop::Object(0));
    assert!(
        (hit.color - Vec3::splat(0.8279942)).abs().max_element() < 1e-5,
        "{}",
        hit.color
    );
}

/// `Traced::last_hit`: where the last segment ended, worked by hand.
#[test]
fn last_hit_is_where_the_path_ends() {
    let hit_at = |t: &speculum_scene::Traced, expected: Vec3| {
        let p = t.last_hit.unwrap_or_else(|| panic!("no last hit: {t:?}"));
        assert_close(p, expected);
    };
    // BOX_LAMBERT pixel (1, 3): (-0.625, 0.125, -1) reaches the front face
    // z = -2 at t = 2: (-1.25, 0.25, -2). Pixel (2, 3): the right face
    // x = -1 at t = 1 / 0.375: (-1, 0.3333, -2.6667). Pixel (3, 3) escapes.
    let s = scene(BOX_LAMBERT);
    let t = Tracer::new(&s);
    hit_at(&t.trace_pixel(1, 3), Vec3::new(-1.25, 0.25, -2.0));
    hit_at(&t.trace_pixel(2, 3), Vec3::new(-1.0, 1.0 / 3.0, -8.0 / 3.0));
    assert_eq!(t.trace_pixel(3, 3).last_hit, None);

    // FACING_MIRRORS pixel (2, 2): A at (0.25, 0, -1), B at (0.75, 0, 1), A
    // at (1.25, 0, -1), then along (0.25, 0, 1) the face x = 1.5 at t = 1:
    // (1.5, 0, 0). With two bounces the third meeting with A is the end.
    let s = scene(FACING_MIRRORS);
    let full = Tracer::new(&s).trace_pixel(2, 2);
    let points: Vec<Vec3> = full.bounces.iter().map(|b| b.point).collect();
    for (p, q) in points.iter().zip([
        Vec3::new(0.25, 0.0, -1.0),
        Vec3::new(0.75, 0.0, 1.0),
        Vec3::new(1.25, 0.0, -1.0),
    ]) {
        assert_close(*p, q);
    }
    hit_at(&full, Vec3::new(1.5, 0.0, 0.0));
    let s2 = scene(&replaced(
        FACING_MIRRORS,
        r#""max_bounces": 3"#,
        r#""max_bounces": 2"#,
    ));
    hit_at(
        &Tracer::new(&s2).trace_pixel(2, 2),
        Vec3::new(1.25, 0.0, -1.0),
    );

    // FLOOR_MIRROR pixel (3, 7): (-0.125, -0.875, -1) meets the floor at
    // t = 1 / 0.875, (-0.142857, 0, -1.142857), and the reflection escapes:
    // no last hit, one bounce. Reflecting downwards, the floor's back is the
    // end at that point.
    let floor = scene(FLOOR_MIRROR);
    let sky = Tracer::new(&floor).trace_pixel(3, 7);
    assert_eq!((sky.last_hit, sky.bounces.len()), (None, 1));
    assert_close(sky.bounces[0].point, Vec3::new(-1.0 / 7.0, 0.0, -8.0 / 7.0));
    let back = scene(&replaced(
        FLOOR_MIRROR,
        r#""normal": [0, 1, 0]"#,
        r#""normal": [0, -1, 0]"#,
    ));
    hit_at(
        &Tracer::new(&back).trace_pixel(3, 7),
        Vec3::new(-1.0 / 7.0, 0.0, -8.0 / 7.0),
    );
}
