//! The reference tracer on sphere mirrors and water: known answers worked
//! out by hand in the comments, and cross-checks against the core crate's
//! solvers (`sphere_reflection_point`, `refraction_virtual_vertex`): the
//! tracer's ray from the eye towards the core's virtual vertex must, after
//! the tracer's own reflection or refraction, pass through the scene point.

use proptest::prelude::*;
use speculum::glam::Vec3;
use speculum::{SphereError, SphereSide, refraction_virtual_vertex, sphere_reflection_point};
use speculum_scene::{Bounce, RayStop, Scene, SurfaceId, TraceOptions, Tracer};

fn scene(objects: &str, mirrors: &str, max_bounces: u32) -> Scene {
    let json = format!(
        r#"{{
  "camera": {{"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 5, "height": 5}},
  "background": [1, 1, 1], "max_bounces": {max_bounces},
  "objects": [{objects}], "mirrors": [{mirrors}] }}"#
    );
    Scene::from_json_str(&json, "test.json").unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol
}

#[track_caller]
fn assert_close(actual: Vec3, expected: Vec3) {
    assert!(
        close(actual, expected, 1e-5),
        "got {actual}, expected {expected}"
    );
}

/// Camera at (0, 0, 5) looking down -z, 5 x 5 pixels: the centre pixel (2, 2)
/// looks exactly along -z. Unit convex mirror at the origin, reflectance 0.5;
/// a red box behind the camera, z in [7, 9]. The centre ray meets the ball at
/// (0, 0, 1) where the normal is +z: normal incidence, so it comes straight
/// back along +z (past the eye, which is no object) to the box's face z = 7.
#[test]
fn centre_ray_on_a_convex_ball_comes_straight_back() {
    let s = scene(
        r#"{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 1, "reflectance": [0.5, 0.5, 0.5]},
           {"kind": "box", "center": [0, 0, 8], "half_extents": [1, 1, 1], "color": [1, 0, 0]}"#,
        "",
        1,
    );
    let t = Tracer::new(&s).trace_pixel(2, 2);
    assert_eq!(t.stop, RayStop::Object(0));
    assert!(t.mirror_path.is_empty());
    assert_eq!(t.bounces.len(), 1);
    let Bounce {
        surface,
        point,
        origin,
        direction,
    } = t.bounces[0];
    assert_eq!(origin, point);
    assert_eq!(surface, SurfaceId::SphereMirror(0));
    assert_close(point, Vec3::Z);
    assert_close(direction, Vec3::Z);
    assert_close(t.color, Vec3::new(0.5, 0.0, 0.0));
    // The corner pixel misses the ball (its ray passes 5 tan(30 deg) sqrt(2) * 0.8 > 1
    // from the axis at z = 0) and sees the white background.
    assert_eq!(Tracer::new(&s).trace_pixel(0, 0).stop, RayStop::Background);
}

/// A ray along -x at height y = sqrt(2)/2 meets the unit ball at
/// P = (sqrt2/2, sqrt2/2, 0), normal n = P. dot(d, n) = -sqrt2/2, so
/// d - 2 dot(d, n) n = (-1, 0, 0) + sqrt2 (sqrt2/2, sqrt2/2, 0) = (0, 1, 0):
/// reflected straight up, into the green box y in [3, 4] above P.
#[test]
fn ray_at_45_degrees_reflects_straight_up() {
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let s = scene(
        r#"{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 1, "reflectance": [0.5, 0.25, 1]},
           {"kind": "box", "center": [0.7, 3.5, 0], "half_extents": [0.5, 0.5, 0.5], "color": [0, 1, 0]}"#,
        "",
        1,
    );
    let t = Tracer::new(&s).trace_ray(Vec3::new(5.0, h, 0.0), Vec3::NEG_X);
    assert_eq!(t.stop, RayStop::Object(0));
    assert_close(t.bounces[0].point, Vec3::new(h, h, 0.0));
    assert_close(t.bounces[0].direction, Vec3::Y);
    // reflectance * colour = (0.5, 0.25, 1) * (0, 1, 0).
    assert_close(t.color, Vec3::new(0.0, 0.25, 0.0));
}

/// From the centre of a sphere every ray meets it along the normal.
/// Convex: that is the inside, the back of the mirror: black.
/// Concave (radius 2): the ray along +z meets (0, 0, 2), comes straight back
/// along -z, and meets the blue box z in [-1.5, -0.5] at z = -0.5 (0.25 * blue).
/// Without the box it bounces between (0, 0, 2) and (0, 0, -2) until the
/// limit: 3 reflections, the 4th meeting is black.
#[test]
fn inside_a_sphere_mirror() {
    let convex = scene(
        r#"{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 2, "reflectance": [1, 1, 1]}"#,
        "",
        3,
    );
    let t = Tracer::new(&convex).trace_ray(Vec3::ZERO, Vec3::Z);
    assert_eq!(t.stop, RayStop::Back(SurfaceId::SphereMirror(0)));
    assert_eq!(t.color, Vec3::ZERO);

    let concave = |objects: &str| {
        scene(
            &format!(
                r#"{{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 2,
                     "reflectance": [0.25, 0.25, 0.25], "concave": true}}{objects}"#
            ),
            "",
            3,
        )
    };
    let with_box = concave(
        r#", {"kind": "box", "center": [0, 0, -1], "half_extents": [0.5, 0.5, 0.5], "color": [0, 0, 1]}"#,
    );
    let t = Tracer::new(&with_box).trace_ray(Vec3::ZERO, Vec3::Z);
    assert_eq!(t.stop, RayStop::Object(0));
    assert_eq!(t.bounces.len(), 1);
    assert_close(t.bounces[0].point, Vec3::new(0.0, 0.0, 2.0));
    assert_close(t.bounces[0].direction, Vec3::NEG_Z);
    assert_close(t.color, Vec3::new(0.0, 0.0, 0.25));

    let empty = concave("");
    let t = Tracer::new(&empty).trace_ray(Vec3::ZERO, Vec3::Z);
    assert_eq!(t.stop, RayStop::BounceLimit(SurfaceId::SphereMirror(0)));
    let points: Vec<Vec3> = t.bounces.iter().map(|b| b.point).collect();
    assert_eq!(points.len(), 3);
    for (p, z) in points.iter().zip([2.0, -2.0, 2.0]) {
        assert_close(*p, Vec3::new(0.0, 0.0, z));
    }
    assert_eq!(t.color, Vec3::ZERO);

    // From outside, a concave mirror shows its back: the camera at z = 5 sees black.
    let t = Tracer::new(&empty).trace_pixel(2, 2);
    assert_eq!(t.stop, RayStop::Back(SurfaceId::SphereMirror(0)));
    assert_eq!(t.color, Vec3::ZERO);
}

const WATER: &str = r#"{"kind": "water", "center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
    "half_size": [50, 50], "ior": IOR, "transmittance": [0.5, 1, 1]}"#;

fn water(ior: &str) -> String {
    WATER.replace("IOR", ior)
}

/// Camera at (0, 5, 0) looking straight down on water y = 0 (5 x 5, centre pixel
/// exactly along -y). At normal incidence Snell's law leaves the direction
/// unchanged: the ray goes on to the top of the white box below (y = -1.5),
/// so the box is seen at its place, times the transmittance (0.5, 1, 1).
#[test]
fn water_at_normal_incidence_passes_straight_through() {
    let json = format!(
        r#"{{
  "camera": {{"eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 5, "height": 5}},
  "background": [0, 0, 0], "max_bounces": 1,
  "objects": [{}, {{"kind": "box", "center": [0, -2, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 1, 1]}}] }}"#,
        water("1.333")
    );
    let s = Scene::from_json_str(&json, "test.json").unwrap();
    let t = Tracer::new(&s).trace_pixel(2, 2);
    assert_eq!(t.stop, RayStop::Object(0));
    assert_eq!(t.bounces.len(), 1);
    assert_eq!(t.bounces[0].surface, SurfaceId::Water(0));
    assert_close(t.bounces[0].point, Vec3::ZERO);
    assert_close(t.bounces[0].direction, Vec3::NEG_Y);
    assert_close(t.color, Vec3::new(0.5, 1.0, 1.0));
    // No bounce left: the water shows black.
    let s0 = Scene::from_json_str(
        &json.replace("\"max_bounces\": 1", "\"max_bounces\": 0"),
        "t",
    )
    .unwrap();
    let t = Tracer::new(&s0).trace_pixel(2, 2);
    assert_eq!(t.stop, RayStop::BounceLimit(SurfaceId::Water(0)));
    assert_eq!(t.color, Vec3::ZERO);
}

/// Into water of index 4/3 at sin theta1 = 0.8 (the 3-4-5 triangle):
/// sin theta2 = 0.8 / (4/3) = 0.6, so the direction (0.8, -0.6, 0) becomes
/// (0.6, -0.8, 0). From (0, 3, 0) the ray meets y = 0 at t = 5, x = 4; then
/// at depth 3.75 it is at x = 4 + 3.75 * 0.6 / 0.8 = 6.8125, on the top face
/// of the box x in [6.75, 7.25], y in [-4.25, -3.75].
/// Back out of the water: the reversed ray (-0.6, 0.8, 0) from below leaves
/// along (-0.8, 0.6, 0) (light paths are reversible).
#[test]
fn refraction_follows_snells_law_both_ways() {
    let s = scene(
        &format!(
            r#"{}, {{"kind": "box", "center": [7, -4, 0], "half_extents": [0.25, 0.25, 0.25], "color": [1, 0, 1]}}"#,
            water("1.3333334")
        ),
        "",
        2,
    );
    let tracer = Tracer::new(&s);
    let down = tracer.trace_ray(Vec3::new(0.0, 3.0, 0.0), Vec3::new(0.8, -0.6, 0.0));
    assert_eq!(down.stop, RayStop::Object(0));
    assert_close(down.bounces[0].point, Vec3::new(4.0, 0.0, 0.0));
    assert_close(down.bounces[0].direction, Vec3::new(0.6, -0.8, 0.0));
    assert_close(down.color, Vec3::new(0.5, 0.0, 1.0));
    let up = tracer.trace_ray(
        Vec3::new(7.0, -4.0, 0.0) + Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(-0.6, 0.8, 0.0),
    );
    assert_eq!(up.stop, RayStop::Background);
    assert_close(up.bounces[0].point, Vec3::new(4.0, 0.0, 1.0));
    assert_close(up.bounces[0].direction, Vec3::new(-0.8, 0.6, 0.0));
    assert_close(up.color, Vec3::new(0.5, 1.0, 1.0));
}

/// From under water (index 1.333 below, 1 above) the critical angle is
/// asin(1 / 1.333) = 48.61 degrees (sin = 0.750188). At sin theta = 0.74 the
/// ray refracts to sin theta' = 1.333 * 0.74 = 0.98642, cos theta' =
/// sqrt(1 - 0.98642^2) = 0.16425: direction (0.98642, 0.16425, 0), close to
/// grazing. At sin theta = 0.76, 1.333 * 0.76 = 1.01308 > 1: total internal
/// reflection, black although the background is white.
#[test]
fn critical_angle_from_below() {
    let s = scene(&water("1.333"), "", 4);
    let tracer = Tracer::new(&s);
    let dir = |sin: f32| Vec3::new(sin, (1.0 - sin * sin).sqrt(), 0.0);
    let below = Vec3::new(0.0, -1.0, 0.0);
    let t = tracer.trace_ray(below, dir(0.74));
    assert_eq!(t.stop, RayStop::Background);
    let sin_t = 1.333f32 * 0.74;
    assert!(close(
        t.bounces[0].direction,
        Vec3::new(sin_t, (1.0 - sin_t * sin_t).sqrt(), 0.0),
        2e-5
    ));
    assert!(
        (sin_t - 0.98642).abs() < 1e-5 && ((1.0 - sin_t * sin_t).sqrt() - 0.16425).abs() < 1e-4
    );
    assert_close(t.color, Vec3::new(0.5, 1.0, 1.0));
    let t = tracer.trace_ray(below, dir(0.76));
    assert_eq!(t.stop, RayStop::TotalInternalReflection(0));
    assert!(t.bounces.is_empty());
    assert_eq!(t.color, Vec3::ZERO);
    // Just inside and just outside the critical angle as the tracer's f64 sees it.
    let sc = 1.0f64 / f64::from(1.333f32);
    for (sin, tir) in [(sc - 1e-6, false), (sc + 1e-6, true)] {
        let d = Vec3::new(sin as f32, (1.0 - sin * sin).sqrt() as f32, 0.0);
        let stop = tracer.trace_ray(below, d).stop;
        assert_eq!(
            stop == RayStop::TotalInternalReflection(0),
            tir,
            "sin {sin}: {stop:?}"
        );
    }
}

/// Water (transmittance (0.5, 1, 1)) at y = 0 over a floor mirror at y = -1
/// (reflectance 0.8), a box (colour (1, 0.5, 1)) above at y in [2.5, 3.5].
/// Straight down from (0, 1, 0): through the water (normal incidence), off the
/// mirror, back up through the water, into the box: three bounces, colour
/// 0.5 * 0.8 * 0.5 * 1 = 0.2 in red, 1 * 0.8 * 1 * 0.5 = 0.4 in green, 0.8 in blue.
/// With max_bounces 2 the second crossing is one too many: black.
#[test]
fn transmittance_and_reflectance_multiply() {
    let objects = format!(
        r#"{}, {{"kind": "box", "center": [0, 3, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 0.5, 1]}}"#,
        water("1.333")
    );
    let floor = r#"{"center": [0, -1, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
                    "half_size": [10, 10], "reflectance": [0.8, 0.8, 0.8]}"#;
    let s = scene(&objects, floor, 3);
    let t = Tracer::new(&s).trace_ray(Vec3::Y, Vec3::NEG_Y);
    assert_eq!(t.stop, RayStop::Object(0));
    assert_eq!(t.mirror_path, vec![0]);
    let path: Vec<SurfaceId> = t.bounces.iter().map(|b| b.surface).collect();
    assert_eq!(
        path,
        [
            SurfaceId::Water(0),
            SurfaceId::Mirror(0),
            SurfaceId::Water(0)
        ]
    );
    assert_close(t.color, Vec3::new(0.2, 0.4, 0.8));
    let s2 = scene(&objects, floor, 2);
    let t = Tracer::new(&s2).trace_ray(Vec3::Y, Vec3::NEG_Y);
    assert_eq!(t.stop, RayStop::BounceLimit(SurfaceId::Water(0)));
    assert_eq!(t.color, Vec3::ZERO);
    let s1 = scene(&objects, floor, 1);
    let t = Tracer::new(&s1).trace_ray(Vec3::Y, Vec3::NEG_Y);
    assert_eq!(t.stop, RayStop::BounceLimit(SurfaceId::Mirror(0)));
}

/// A render of the sphere-mirror scene gives the same colours as tracing
/// the pixels one by one (the render path and the path-recording path agree).
#[test]
fn render_matches_trace_pixel() {
    let s = scene(
        r#"{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 1.5, "reflectance": [0.9, 0.9, 0.9]},
           {"kind": "water", "center": [0, -1, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
            "half_size": [3, 3], "ior": 1.5, "transmittance": [0.7, 0.8, 0.9]},
           {"kind": "box", "center": [0, -2, 0], "half_extents": [2, 0.5, 2], "color": [1, 0, 0]}"#,
        "",
        4,
    );
    let tracer = Tracer::new(&s);
    let image = tracer.render(&TraceOptions {
        samples: 1,
        parallel: false,
        ..TraceOptions::default()
    });
    for y in 0..5 {
        for x in 0..5 {
            assert_eq!(image.get(x, y), Some(tracer.trace_pixel(x, y).color));
        }
    }
}

/// Distance from `x` to the ray (half-line) from `origin` along unit `dir`.
fn distance_to_ray(x: Vec3, origin: Vec3, dir: Vec3) -> f32 {
    let t = (x - origin).dot(dir).max(0.0);
    (origin + dir * t - x).length()
}

fn sphere_scene(center: Vec3, radius: f32, concave: bool) -> Scene {
    scene(
        &format!(
            r#"{{"kind": "sphere_mirror", "center": [{}, {}, {}], "radius": {radius},
                 "reflectance": [1, 1, 1], "concave": {concave}}}"#,
            center.x, center.y, center.z
        ),
        "",
        1,
    )
}

/// Relative tolerance of the cross-checks: the core solves in f64 and rounds
/// P and V to f32 (relative error 6e-8 each), the direction E -> V then
/// carries about 1e-7 of angular error, which the reflection doubles and the
/// distance |X - P| turns into an offset, amplified near grazing. Observed:
/// up to about 2e-6 of the path length (a run with 2e-6 fails on convex
/// cases, and 1e-9 fails everywhere, so the check is not vacuous); 2e-5
/// leaves a margin of 10.
const REL_TOL: f32 = 2e-5;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Convex: E and X outside the ball, X in front of it (as the core sees it).
    #[test]
    fn tracer_through_convex_virtual_vertex_reaches_x(
        c in prop::array::uniform3(-2.0f32..2.0),
        r in 0.3f32..2.0,
        e_dir in prop::array::uniform3(-1.0f32..1.0),
        x_dir in prop::array::uniform3(-1.0f32..1.0),
        e_dist in 1.1f32..6.0,
        x_dist in 1.05f32..6.0,
    ) {
        let c = Vec3::from_array(c);
        let (Some(ed), Some(xd)) = (Vec3::from_array(e_dir).try_normalize(), Vec3::from_array(x_dir).try_normalize()) else {
            return Ok(());
        };
        let eye = c + ed * r * e_dist;
        let x = c + xd * r * x_dist;
        let reflection = match sphere_reflection_point(c, r, eye, x, SphereSide::Convex) {
            Ok(v) => v,
            Err(SphereError::NotVisible) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        // Grazing reflections (the point near the silhouette) amplify every
        // rounding; keep incidence cosines above 0.02.
        let cos_i = (eye - reflection.point).normalize().dot(reflection.normal);
        prop_assume!(cos_i > 0.02);
        let s = sphere_scene(c, r, false);
        let t = Tracer::new(&s).trace_ray(eye, reflection.virtual_vertex - eye);
        prop_assert_eq!(t.bounces.first().map(|b| b.surface), Some(SurfaceId::SphereMirror(0)));
        let b = t.bounces[0];
        let length = (reflection.point - eye).length() + (x - reflection.point).length();
        prop_assert!((b.point - reflection.point).length() <= REL_TOL * length,
            "tracer meets the ball at {}, the core's P is {}", b.point, reflection.point);
        let miss = distance_to_ray(x, b.point, b.direction);
        prop_assert!(miss <= REL_TOL * length, "reflected ray misses X by {miss} (path {length})");
    }

    /// Concave: E and X inside; the core's shortest-path reflection.
    #[test]
    fn tracer_through_concave_virtual_vertex_reaches_x(
        c in prop::array::uniform3(-2.0f32..2.0),
        r in 0.5f32..3.0,
        e in prop::array::uniform3(-0.9f32..0.9),
        x in prop::array::uniform3(-0.9f32..0.9),
    ) {
        let c = Vec3::from_array(c);
        let eye = c + Vec3::from_array(e) * r;
        let x = c + Vec3::from_array(x) * r;
        prop_assume!((eye - c).length() < 0.95 * r && (x - c).length() < 0.95 * r);
        prop_assume!((eye - x).length() > 1e-3 * r);
        let reflection = sphere_reflection_point(c, r, eye, x, SphereSide::Concave)
            .map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let s = sphere_scene(c, r, true);
        let t = Tracer::new(&s).trace_ray(eye, reflection.virtual_vertex - eye);
        prop_assert_eq!(t.bounces.first().map(|b| b.surface), Some(SurfaceId::SphereMirror(0)));
        let b = t.bounces[0];
        let length = (reflection.point - eye).length() + (x - reflection.point).length();
        prop_assert!((b.point - reflection.point).length() <= REL_TOL * length);
        let miss = distance_to_ray(x, b.point, b.direction);
        prop_assert!(miss <= REL_TOL * length, "reflected ray misses X by {miss} (path {length})");
    }

    /// Water y = h (normal +y, index 1 above, ior below), the eye on either
    /// side, X on the other.
    #[test]
    fn tracer_through_refraction_virtual_vertex_reaches_x(
        h in -1.0f32..1.0,
        ior in 1.05f32..2.0,
        eye_above in any::<bool>(),
        e in prop::array::uniform3(-3.0f32..3.0),
        x in prop::array::uniform3(-3.0f32..3.0),
        e_height in 0.2f32..4.0,
        x_depth in 0.05f32..4.0,
    ) {
        let side = if eye_above { 1.0 } else { -1.0 };
        let eye = Vec3::new(e[0], h + side * e_height, e[2]);
        let x = Vec3::new(x[0], h - side * x_depth, x[2]);
        let s = scene(
            &format!(
                r#"{{"kind": "water", "center": [0, {h}, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
                     "half_size": [1000, 1000], "ior": {ior}, "transmittance": [1, 1, 1]}}"#
            ),
            "",
            1,
        );
        let w = s.water[0];
        let (n1, n2) = w.indices(eye);
        prop_assert_eq!((n1, n2), if eye_above { (1.0, ior) } else { (ior, 1.0) });
        let refraction = match refraction_virtual_vertex(&w.plane().unwrap(), n1, n2, eye, x) {
            Ok(v) => v,
            // Grazing from the denser side: V beyond f32 (documented).
            Err(speculum::RefractionError::OutOfRange) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        // Keep away from grazing (on the rarer side, cos > 0.05).
        let to_s = (refraction.point - eye).normalize();
        let to_x = (x - refraction.point).normalize();
        prop_assume!(to_s.y.abs() > 0.05 && to_x.y.abs() > 0.05);
        let t = Tracer::new(&s).trace_ray(eye, refraction.virtual_vertex - eye);
        prop_assert_eq!(t.bounces.first().map(|b| b.surface), Some(SurfaceId::Water(0)));
        let b = t.bounces[0];
        let length = (refraction.point - eye).length() + (x - refraction.point).length();
        prop_assert!((b.point - refraction.point).length() <= REL_TOL * length,
            "tracer crosses at {}, the core's S is {}", b.point, refraction.point);
        let miss = distance_to_ray(x, b.point, b.direction);
        prop_assert!(miss <= REL_TOL * length, "refracted ray misses X by {miss} (path {length})");
    }
}

/// `Traced::last_hit` on curved surfaces, worked by hand: the point of
/// the sphere's back, the point where total internal reflection stops the
/// ray, the surface met at the bounce limit, the object after a refraction.
#[test]
fn last_hit_on_sphere_mirrors_and_water() {
    let at = |t: &speculum_scene::Traced| t.last_hit.unwrap_or_else(|| panic!("{t:?}"));
    // From the centre of a convex ball of radius 2 along +z: its inside, the
    // back, at (0, 0, 2).
    let convex = scene(
        r#"{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 2, "reflectance": [1, 1, 1]}"#,
        "",
        3,
    );
    assert_close(
        at(&Tracer::new(&convex).trace_ray(Vec3::ZERO, Vec3::Z)),
        Vec3::new(0.0, 0.0, 2.0),
    );
    // A concave ball of radius 2 bounces the ray between z = 2 and z = -2:
    // bounces at 2, -2, 2, and the fourth meeting (the limit) at z = -2.
    let concave = scene(
        r#"{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 2,
            "reflectance": [0.25, 0.25, 0.25], "concave": true}"#,
        "",
        3,
    );
    let t = Tracer::new(&concave).trace_ray(Vec3::ZERO, Vec3::Z);
    assert_eq!(t.stop, RayStop::BounceLimit(SurfaceId::SphereMirror(0)));
    assert_close(at(&t), Vec3::new(0.0, 0.0, -2.0));
    // Seen from the camera at z = 5, the concave ball's back is at z = 2.
    assert_close(
        at(&Tracer::new(&concave).trace_pixel(2, 2)),
        Vec3::new(0.0, 0.0, 2.0),
    );
    // Water y = 0: from (0, -1, 0) at sin 0.76 (beyond the critical angle)
    // the ray meets the surface at t = 1 / cos, x = tan = 0.76 / 0.64992 =
    // 1.16937, and stops there. At sin 0.74 it refracts and escapes: no hit.
    let s = scene(&water("1.333"), "", 4);
    let tracer = Tracer::new(&s);
    let dir = |sin: f32| Vec3::new(sin, (1.0 - sin * sin).sqrt(), 0.0);
    let tir = tracer.trace_ray(Vec3::NEG_Y, dir(0.76));
    assert_eq!(tir.stop, RayStop::TotalInternalReflection(0));
    let tan = 0.76 / (1.0f32 - 0.76 * 0.76).sqrt();
    assert!((tan - 1.16937).abs() < 1e-5);
    assert_close(at(&tir), Vec3::new(tan, 0.0, 0.0));
    assert_eq!(tracer.trace_ray(Vec3::NEG_Y, dir(0.74)).last_hit, None);
}
