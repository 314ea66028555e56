//! Glossy mirrors (`roughness`): the field's validation, and the tracer's
//! estimate against a hand-worked integral, the directional albedo of the
//! GGX lobe, computed here by quadrature from the formulas of
//! `docs/scene-format.md` (not by the core's code or its sampler).

use core::f64::consts::PI;

use serde_json::{Value, json};
use speculum_scene::{Scene, TraceOptions, Tracer, glam::Vec3};

/// A floor mirror (y = 0, facing up) of `roughness`, reflectance `rho`,
/// under a background `c` and nothing else, seen from a camera of one
/// pixel whose ray meets the floor at `view_deg` from the normal.
fn floor_scene(roughness: f64, view_deg: f64, rho: [f32; 3], c: [f32; 3]) -> Value {
    let t = view_deg.to_radians();
    json!({
        "camera": {"eye": [0.0, 5.0 * t.cos(), 5.0 * t.sin()], "target": [0, 0, 0], "up": [0, 0, -1],
                   "fov_y_deg": 1, "near": 0.1, "far": 100, "width": 1, "height": 1},
        "background": c, "max_bounces": 1,
        "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
                     "half_size": [1000, 1000], "reflectance": rho, "roughness": roughness}]
    })
}

/// [`floor_scene`] seen at 50 degrees through a `width x height` image
/// (fov 70), for whole images.
fn floor_image(roughness: f64, rho: [f32; 3], c: [f32; 3], width: u32, height: u32) -> Value {
    let mut v = floor_scene(roughness, 50.0, rho, c);
    v["camera"]["width"] = json!(width);
    v["camera"]["height"] = json!(height);
    v["camera"]["fov_y_deg"] = json!(70);
    v
}

fn load(v: &Value) -> Scene {
    Scene::from_json_str(&v.to_string(), "scenes/x.json").unwrap_or_else(|e| panic!("{e}"))
}

fn error_of(v: &Value) -> String {
    Scene::from_json_str(&v.to_string(), "scenes/x.json")
        .unwrap_err()
        .to_string()
}

// The model, written out again from the docs' formulas.
fn d_ggx(alpha: f64, cos_h: f64) -> f64 {
    let a2 = alpha * alpha;
    let c2 = cos_h * cos_h;
    let tan2 = (1.0 - c2) / c2;
    a2 / (PI * c2 * c2 * (a2 + tan2) * (a2 + tan2))
}

fn g1(alpha: f64, cos_v: f64) -> f64 {
    if cos_v <= 0.0 {
        return 0.0;
    }
    let c2 = cos_v * cos_v;
    2.0 / (1.0 + (1.0 + alpha * alpha * (1.0 - c2) / c2).sqrt())
}

/// `(A, E[w^2])`: the directional albedo `A(v) = ∫ f(l, v) cos(theta_l) dω_l`
/// of the GGX lobe with Fresnel 1, and the second moment of the weight
/// `w = f cos / pdf = G1(l)` of visible-normal sampling (for the standard
/// error of an estimate).
///
/// Quadrature over the half vector h: `dω_l = 4 (v.h) dω_h`, so
/// `A = ∫ D(h) G1(l) G1(v) (v.h) / v.z dω_h` over the h with `v.h > 0` and
/// `l.z > 0`; with Walter's substitution `tan^2 theta_h = alpha^2 xi / (1 - xi)`
/// (then `D(h) cos(theta_h) dω_h = dxi dphi / (2 pi)`) it is the mean over the
/// unit square of `G1(l) G1(v) (v.h) / (v.z h.z)`, taken here by the midpoint
/// rule on an `n x n` grid. `E[w^2] = ∫ G1(l)^2 D_v(h) dω_h` the same way.
fn albedo(alpha: f64, view_deg: f64, n: usize) -> (f64, f64) {
    let t = view_deg.to_radians();
    let v = [t.sin(), 0.0, t.cos()];
    let (mut first, mut second) = (0.0, 0.0);
    for i in 0..n {
        let xi = (i as f64 + 0.5) / n as f64;
        let tan_h = alpha * (xi / (1.0 - xi)).sqrt();
        let cos_h = 1.0 / (1.0 + tan_h * tan_h).sqrt();
        let sin_h = tan_h * cos_h;
        for j in 0..n {
            let phi = 2.0 * PI * (j as f64 + 0.5) / n as f64;
            let h = [sin_h * phi.cos(), sin_h * phi.sin(), cos_h];
            let vh = v[0] * h[0] + v[1] * h[1] + v[2] * h[2];
            if vh <= 0.0 {
                continue;
            }
            let lz = 2.0 * vh * h[2] - v[2];
            let gl = g1(alpha, lz);
            let common = g1(alpha, v[2]) * vh / (v[2] * cos_h);
            first += gl * common;
            second += gl * gl * common;
        }
    }
    let cells = (n * n) as f64;
    (first / cells, second / cells)
}

#[test]
fn the_albedo_quadrature_is_right_where_it_is_known() {
    // A narrow lobe seen head-on reflects everything:
    // G1(l) G1(v) (v.h) / (v.z h.z) -> 1 as alpha -> 0.
    let (a, _) = albedo(1e-4, 0.0, 400);
    assert!((a - 1.0).abs() < 1e-6, "{a}");
    // The substitution rests on ∫ D cos dω = 1: check the test's D by the
    // midpoint rule in theta.
    let alpha = 0.25;
    let n = 200_000;
    let step = (PI / 2.0) / n as f64;
    let integral: f64 = (0..n)
        .map(|i| {
            let th = (i as f64 + 0.5) * step;
            d_ggx(alpha, th.cos()) * th.cos() * th.sin() * step
        })
        .sum::<f64>()
        * 2.0
        * PI;
    assert!((integral - 1.0).abs() < 1e-4, "{integral}");
}

#[test]
fn a_rough_mirror_under_a_uniform_sky_reflects_its_albedo() {
    // Every reflected ray escapes to the background c (or goes below the floor
    // and is black), so the pixel converges to rho * c * A(v). The tracer's
    // estimate from N paths has standard error sigma / sqrt(N) with
    // sigma^2 = E[w^2] - A^2 (plain Monte Carlo; its stratified points do at
    // least as well on this smooth integrand); we allow 4 standard errors,
    // plus 1e-4 for the quadrature (1500 x 1500 midpoints) and f32 rounding.
    // Each case's A is far enough from 1 (the sharp mirror's value) that a
    // tracer ignoring roughness fails it, except head-on narrow lobes, which
    // check that nothing is lost.
    let rho = [0.9f32, 0.7, 0.5];
    let c = [0.8f32, 0.5, 0.25];
    let n_paths = 16_384u32;
    let mut losses = Vec::new();
    for (roughness, view_deg) in [
        (0.2, 0.0),
        (0.2, 80.0),
        (0.5, 30.0),
        (0.5, 70.0),
        (0.8, 0.0),
        (0.8, 60.0),
        (1.0, 45.0),
        (1.0, 85.0),
    ] {
        let alpha = roughness * roughness;
        let (a, second) = albedo(alpha, view_deg, 1500);
        let sigma = (second - a * a).max(0.0).sqrt();
        let tolerance = 4.0 * sigma / f64::from(n_paths).sqrt() + 1e-4;
        let scene = load(&floor_scene(roughness, view_deg, rho, c));
        let image = Tracer::new(&scene).render(&TraceOptions {
            rough_samples: n_paths,
            ..TraceOptions::default()
        });
        let got = image.get(0, 0).unwrap();
        for k in 0..3 {
            let expected = f64::from(rho[k]) * f64::from(c[k]) * a;
            let scale = f64::from(rho[k]) * f64::from(c[k]);
            let err = (f64::from(got[k]) - expected).abs();
            assert!(
                err <= tolerance * scale,
                "roughness {roughness}, view {view_deg} degrees, channel {k}: traced {}, \
                 expected {expected} (albedo {a}, sigma {sigma}), error {err} > {}",
                got[k],
                tolerance * scale
            );
        }
        losses.push((roughness, view_deg, 1.0 - a, tolerance));
    }
    // The cases that test the loss: at least four lose more than ten times
    // their tolerance (a roughness-blind tracer, A = 1, fails them).
    let telling = losses.iter().filter(|(_, _, l, t)| *l > 10.0 * t).count();
    assert!(telling >= 4, "{losses:?}");
}

#[test]
fn a_rough_mirror_seen_in_a_sharp_one_and_bounces() {
    // A sharp wall mirror (reflectance 0.5) in front of the camera sends its
    // ray down onto a rough floor at 60 degrees from its normal; the floor sees
    // only the sky. Pixel = 0.5 * rho * c * A(60 degrees). With max_bounces 1
    // the floor is past the limit: black.
    let roughness = 0.6f64;
    let rho = [0.9f32, 0.9, 0.9];
    let c = [1.0f32, 0.5, 0.25];
    // Wall z = -1 facing +z; the camera ray from (0, 3, 0) along
    // d = (0, -cos 60, -sin 60) meets it at t = 1 / sin 60 = 1.1547, y = 3 - cot 60
    // = 2.42265, reflects to (0, -cos 60, sin 60) and meets the floor at 60 degrees
    // from its normal (cos = 0.5). The wall is small (0.6 x 0.2) so that the
    // floor's lobe, turned away from it, sees only the sky.
    let t = 60f64.to_radians();
    let eye = [0.0, 3.0, 0.0];
    let target = [0.0, 3.0 - t.cos(), -t.sin()];
    let mut v = json!({
        "camera": {"eye": eye, "target": target, "up": [0, 1, 0],
                   "fov_y_deg": 1, "near": 0.1, "far": 100, "width": 1, "height": 1},
        "background": c, "max_bounces": 2,
        "mirrors": [
            {"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
             "half_size": [1000, 1000], "reflectance": rho, "roughness": roughness},
            {"center": [0, 2.42265, -1], "normal": [0, 0, 1], "up": [0, 1, 0],
             "half_size": [0.3, 0.1], "reflectance": [0.5, 0.5, 0.5]}
        ]
    });
    let (a, second) = albedo(roughness * roughness, 60.0, 1500);
    let n_paths = 16_384u32;
    let tolerance = 4.0 * (second - a * a).sqrt() / f64::from(n_paths).sqrt() + 1e-4;
    let options = TraceOptions {
        rough_samples: n_paths,
        ..TraceOptions::default()
    };
    let got = Tracer::new(&load(&v)).render(&options).get(0, 0).unwrap();
    for k in 0..3 {
        let expected = 0.5 * f64::from(rho[k]) * f64::from(c[k]) * a;
        assert!(
            (f64::from(got[k]) - expected).abs() <= tolerance,
            "channel {k}: {} vs {expected}",
            got[k]
        );
    }
    // The single-ray query follows the lobe's axis: wall, then floor, then sky.
    let path = Tracer::new(&load(&v)).trace_pixel(0, 0);
    assert_eq!(path.mirror_path, vec![1, 0]);
    v["max_bounces"] = json!(1);
    let black = Tracer::new(&load(&v)).render(&options).get(0, 0).unwrap();
    assert_eq!(black, Vec3::ZERO);
}

#[test]
fn rough_in_rough_stays_within_its_bounds() {
    // A rough wall mirror seen by the camera, a rough floor below it, a white
    // sky: every path returns at most rho_wall * 1 = 0.5 (weights G1 <= 1) and
    // at least 0; and the floor's roughness shows: the pixel differs from the
    // one with a sharp wall.
    let make = |r2: f64| {
        json!({
            "camera": {"eye": [0, 1, 3], "target": [0, 0.2, 0], "up": [0, 1, 0],
                       "fov_y_deg": 1, "near": 0.1, "far": 100, "width": 1, "height": 1},
            "background": [1, 1, 1], "max_bounces": 4,
            "mirrors": [
                {"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
                 "half_size": [50, 50], "reflectance": [0.5, 0.5, 0.5], "roughness": 0.3},
                {"center": [0, 1, -0.5], "normal": [0, 0, 1], "up": [0, 1, 0],
                 "half_size": [50, 1], "reflectance": [0.5, 0.5, 0.5], "roughness": r2}
            ]
        })
    };
    let options = TraceOptions {
        rough_samples: 4096,
        ..TraceOptions::default()
    };
    let rough = Tracer::new(&load(&make(0.5)))
        .render(&options)
        .get(0, 0)
        .unwrap();
    let sharp = Tracer::new(&load(&make(0.0)))
        .render(&options)
        .get(0, 0)
        .unwrap();
    assert!(rough.x > 0.0 && rough.x < 0.5, "{rough}");
    assert!(sharp.x > 0.0 && sharp.x < 0.5, "{sharp}");
    assert!((rough.x - sharp.x).abs() > 1e-3, "{rough} vs {sharp}");
}

#[test]
fn images_do_not_depend_on_threads_and_follow_the_seed() {
    let mut v = floor_image(0.4, [1.0, 1.0, 1.0], [0.2, 0.6, 0.9], 24, 16);
    // A box beside the floor, so that the lobe sees an edge.
    v["objects"] = json!([{"kind": "box", "center": [0.5, 0.5, -1], "half_extents": [0.5, 0.5, 0.5],
                           "color": [1, 0, 0]}]);
    let scene = load(&v);
    let tracer = Tracer::new(&scene);
    let options = TraceOptions {
        rough_samples: 64,
        samples: 2,
        ..TraceOptions::default()
    };
    let parallel = tracer.render(&options);
    let sequential = tracer.render(&TraceOptions {
        parallel: false,
        ..options
    });
    assert_eq!(parallel, sequential);
    assert_eq!(parallel, tracer.render(&options), "same seed, same image");
    let other = tracer.render(&TraceOptions { seed: 1, ..options });
    assert_ne!(parallel, other, "another seed draws other paths");
}

#[test]
fn roughness_zero_is_the_perfect_mirror_to_the_bit() {
    let mut v = floor_image(0.0, [0.9, 0.8, 0.7], [0.2, 0.6, 0.9], 16, 12);
    v["objects"] = json!([{"kind": "sphere", "center": [0, 0.5, -1], "radius": 0.5,
                           "color": [1, 0.5, 0]}]);
    let explicit = Tracer::new(&load(&v)).render(&TraceOptions::default());
    v["mirrors"][0].as_object_mut().unwrap().remove("roughness");
    let absent = Tracer::new(&load(&v)).render(&TraceOptions::default());
    assert_eq!(explicit.to_rgb8(), absent.to_rgb8());
    assert_eq!(explicit, absent);
    assert_eq!(load(&v).mirrors[0].roughness, 0.0);
    assert!(load(&v).mirrors[0].lobe().is_none());
}

#[test]
fn roughness_is_validated_by_its_path() {
    let base = floor_scene(0.3, 30.0, [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]);
    assert_eq!(load(&base).mirrors[0].roughness, 0.3);
    for ok in [0.0, 1.0, 0.5] {
        let mut v = base.clone();
        v["mirrors"][0]["roughness"] = json!(ok);
        assert_eq!(load(&v).mirrors[0].roughness, ok as f32);
    }
    for (bad, message) in [
        (json!(-0.1), "must be in [0, 1], got -0.1"),
        (json!(1.5), "must be in [0, 1], got 1.5"),
        (json!("0.2"), "expected a number, got the string \"0.2\""),
        (json!([0.2]), "expected a number, got an array"),
    ] {
        let mut v = base.clone();
        v["mirrors"][0]["roughness"] = bad.clone();
        let msg = error_of(&v);
        assert!(
            msg.starts_with(&format!("scenes/x.json: mirrors[0].roughness: {message}")),
            "{bad}: {msg}"
        );
    }
    // Not finite: 1e39 overflows f32 (JSON has no NaN).
    let text = base
        .to_string()
        .replace("\"roughness\":0.3", "\"roughness\":1e39");
    assert_eq!(
        Scene::from_json_str(&text, "scenes/x.json")
            .unwrap_err()
            .to_string(),
        "scenes/x.json: mirrors[0].roughness: must be a finite number, got inf"
    );
    // Sphere mirrors, water and portals have no roughness.
    let mut v = base.clone();
    v["objects"] = json!([{"kind": "sphere_mirror", "center": [0, 1, 0], "radius": 0.5,
                           "reflectance": [1, 1, 1], "roughness": 0.2}]);
    let msg = error_of(&v);
    assert!(
        msg.starts_with(
            "scenes/x.json: objects[0].roughness: unknown field `roughness` (`roughness` is a \
             field of planar mirrors, in `mirrors`: sphere mirrors and water are perfectly \
             smooth); a sphere mirror has kind, center"
        ),
        "{msg}"
    );
    let mut v = base;
    v["portals"] = json!([
        {"id": "a", "center": [0, 1, -2], "normal": [0, 0, 1], "up": [0, 1, 0],
         "half_size": [1, 1], "to": "b", "roughness": 0.1},
        {"id": "b", "center": [3, 1, 0], "normal": [-1, 0, 0], "up": [0, 1, 0],
         "half_size": [1, 1], "to": "a"}
    ]);
    let msg = error_of(&v);
    assert!(
        msg.starts_with("scenes/x.json: portals[0].roughness: unknown field `roughness`"),
        "{msg}"
    );
}
