//! `speculum plan --stereo IPD`: the shared tree of a headset's two eyes,
//! checked against mono `speculum plan --json` runs (of the same scene, and
//! of scenes whose camera is moved to one eye) and against hand-worked
//! pixel counts.

mod common;

use common::*;

use serde_json::Value;

fn plan_json(args: &[&str]) -> Value {
    let mut all = vec!["plan", "--json"];
    all.extend_from_slice(args);
    serde_json::from_str(&stdout(&speculum(&all))).expect("one JSON object")
}

fn passes(v: &Value) -> &Vec<Value> {
    v["passes"].as_array().expect("passes")
}

/// The stereo pass whose path is `path`.
fn stereo_pass<'a>(stereo: &'a Value, path: &Value) -> Option<&'a Value> {
    passes(stereo).iter().find(|p| &p["path"] == path)
}

#[test]
fn stereo_zero_gives_both_eyes_the_mono_plan() {
    // With IPD 0 both eyes are the scene's camera (T(0, 0, 0) V = V), so
    // each eye's share of every pass is the mono pass, and the tree is the
    // mono tree.
    for scene in ["mirror-room.json", "corridor.json", "demo.json"] {
        let scene = scene_path(scene);
        let mono = plan_json(&[&scene]);
        let stereo = plan_json(&[&scene, "--stereo", "0"]);
        assert_eq!(passes(&mono).len(), passes(&stereo).len(), "{scene}");
        assert!(
            passes(&mono).len() > 1,
            "{scene}: the test needs reflections"
        );
        for m in passes(&mono) {
            let s = stereo_pass(&stereo, &m["path"])
                .unwrap_or_else(|| panic!("{scene}: no stereo pass {}", m["path"]));
            for key in ["mirror_path", "stencil_ref", "weight", "flips_winding"] {
                assert_eq!(s[key], m[key], "{scene} {} {key}", m["path"]);
            }
            for eye in 0..2 {
                let e = &s["eyes"][eye];
                for key in ["pixels", "scissor", "region", "eye", "view", "projection"] {
                    assert_eq!(e[key], m[key], "{scene} {} eye {eye} {key}", m["path"]);
                }
            }
        }
        assert_eq!(stereo["pruned"], mono["pruned"], "{scene}");
        assert_eq!(stereo["stencil_bits"], mono["stencil_bits"]);
        assert_eq!(stereo["viewport"], mono["viewport"]);
        // The ideal cost ratio: 1 + the reflected pixel centres over the
        // viewport's, the same for two identical eyes as for one.
        let reflected: u64 = passes(&mono)
            .iter()
            .skip(1)
            .map(|p| p["pixels"].as_u64().unwrap())
            .sum();
        let (w, h) = (
            mono["viewport"][0].as_f64().unwrap(),
            mono["viewport"][1].as_f64().unwrap(),
        );
        let ratio = stereo["ideal_cost_ratio"].as_f64().unwrap();
        assert!(
            (ratio - (1.0 + reflected as f64 / (w * h))).abs() < 1e-12,
            "{ratio}"
        );
    }
}

/// A 100 x 100 camera with a 90-degree view at (0, 1, 4) looking down -z,
/// and one mirror facing it on z = 0, x in [-4.4, -3.6], y in [0.3, 1.9].
///
/// With `--stereo 1` the left eye is at x = -0.5, the right at x = +0.5
/// (the camera's right vector is +x). A point at depth 4 (z = 0) maps to
/// pixel x = 50 + 50 dx / 4 and pixel y = 50 - 50 dy / 4 (top-left origin,
/// dy from y = 1):
/// - left eye: dx in [-3.9, -3.1] -> px in [1.25, 11.25], centres 1.5 ..
///   10.5: 10 columns; dy in [-0.7, 0.9] -> py in [38.75, 58.75], centres
///   39.5 .. 58.5: 20 rows. 200 pixel centres.
/// - right eye: dx in [-4.9, -4.1] -> px in [-11.25, -1.25]: left of the
///   viewport, outside its frustum (|dx| > 4 = depth), so no share.
const LEFT_ONLY: &str = r#"{
 "camera": {"eye": [0, 1, 4], "target": [0, 1, 0], "up": [0, 1, 0], "fov_y_deg": 90,
            "near": 0.1, "far": 100, "width": 100, "height": 100},
 "background": [0, 0, 0], "max_bounces": 1,
 "mirrors": [{"center": [-4.0, 1.1, 0], "normal": [0, 0, 1], "up": [0, 1, 0],
              "half_size": [0.4, 0.8], "reflectance": [0.9, 0.9, 0.9]}]
}"#;

#[test]
fn a_mirror_only_the_left_eye_sees() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(dir.path(), "left-only.json", LEFT_ONLY);
    let scene = scene.to_str().unwrap();
    let v = plan_json(&[scene, "--stereo", "1"]);
    let ps = passes(&v);
    assert_eq!(ps.len(), 2, "{v}");
    assert_eq!(ps[1]["mirror_path"], serde_json::json!([0]));
    let left = &ps[1]["eyes"][0];
    assert!(ps[1]["eyes"][1].is_null(), "{}", ps[1]);
    assert_eq!(left["pixels"], 200);
    // The scissor holds the region [1.25, 11.25] x [38.75, 58.75].
    let g = |k: &str| left["scissor"][k].as_u64().unwrap();
    assert!(
        g("x") <= 1 && g("x") + g("width") >= 12,
        "{}",
        left["scissor"]
    );
    assert!(
        g("y") <= 38 && g("y") + g("height") >= 59,
        "{}",
        left["scissor"]
    );
    // Pass 0 is both cameras, the whole viewport each.
    for share in ps[0]["eyes"].as_array().unwrap() {
        assert_eq!(share["pixels"], 100 * 100);
    }
    // The tree shows the right eye's missing share as `-`.
    let text = stdout(&speculum(&["plan", scene, "--stereo", "1"]));
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("#1 A"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(line.contains("left ") && line.contains(" 200 px"), "{line}");
    assert!(line.contains("right -"), "{line}");
    assert!(text.contains("ideal cost ratio"), "{text}");
    // 1 + 200 / (2 x 100 x 100)
    let ratio = v["ideal_cost_ratio"].as_f64().unwrap();
    assert!((ratio - 1.01).abs() < 1e-12, "{ratio}");
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[test]
fn each_eye_of_mirror_room_is_the_mono_plan_of_that_eye() {
    let text = std::fs::read_to_string(scene_path("mirror-room.json")).unwrap();
    let room: Value = serde_json::from_str(&text).unwrap();
    let cam = &room["camera"];
    let v3 = |k: &str| {
        let v = f64s(&cam[k]);
        [v[0], v[1], v[2]]
    };
    let (eye, target, up) = (v3("eye"), v3("target"), v3("up"));
    // r, the camera's right vector: look_at's view +x axis in world space,
    // normalize(cross(target - eye, up)).
    let f = sub(target, eye);
    let c = [
        f[1] * up[2] - f[2] * up[1],
        f[2] * up[0] - f[0] * up[2],
        f[0] * up[1] - f[1] * up[0],
    ];
    let len = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let r = [c[0] / len, c[1] / len, c[2] / len];
    let stereo = plan_json(&[&scene_path("mirror-room.json"), "--stereo", "0.064"]);
    let dir = tempfile::tempdir().unwrap();
    for (index, side) in [(0usize, -1.0f64), (1, 1.0)] {
        let shift =
            |p: [f64; 3]| -> Vec<f64> { (0..3).map(|i| p[i] + side * 0.032 * r[i]).collect() };
        let mut moved = room.clone();
        moved["camera"]["eye"] = serde_json::json!(shift(eye));
        moved["camera"]["target"] = serde_json::json!(shift(target));
        let scene = write(dir.path(), &format!("eye{index}.json"), &moved.to_string());
        let mono = plan_json(&[scene.to_str().unwrap()]);
        assert!(passes(&mono).len() > 3, "the test needs reflections");
        for m in passes(&mono) {
            let s = stereo_pass(&stereo, &m["path"])
                .unwrap_or_else(|| panic!("eye {index}: no stereo pass {}", m["path"]));
            let e = &s["eyes"][index];
            assert!(!e.is_null(), "eye {index}: no share of {}", m["path"]);
            // The core moves the eye by a view-space translation,
            // T(-+ipd/2, 0, 0) V, while this scene moves eye and target in
            // world space and look_at builds its view again: the same
            // camera, with other float rounding (a few ulps of f32), so
            // the matrices agree to 1e-5 relative, not to the bit.
            for key in ["view", "projection", "eye"] {
                let (a, b) = (f64s(&e[key]), f64s(&m[key]));
                for (x, y) in a.iter().zip(&b) {
                    let tol = 1e-5 * x.abs().max(y.abs()).max(1.0);
                    assert!(
                        (x - y).abs() <= tol,
                        "eye {index} {} {key}: {a:?} vs {b:?}",
                        m["path"]
                    );
                }
            }
            assert_eq!(e["scissor"], m["scissor"], "eye {index} {}", m["path"]);
            assert_eq!(s["stencil_ref"], m["stencil_ref"]);
            assert_eq!(s["weight"], m["weight"]);
        }
    }
}

#[test]
fn bad_ipd_values_are_refused() {
    for bad in ["-1", "nan", "abc", "inf", ""] {
        let out = speculum(&["plan", "--stereo", bad]);
        assert!(!out.status.success(), "--stereo {bad:?} was accepted");
        let err = stderr(&out);
        assert!(err.contains("--stereo"), "{bad:?}: {err}");
        assert!(err.contains(&format!("'{bad}'")), "{bad:?}: {err}");
        assert!(out.stdout.is_empty(), "{bad:?}: printed a plan");
    }
}

#[test]
fn stereo_tree_names_both_eyes() {
    let text = stdout(&speculum(&[
        "plan",
        &scene_path("mirror-room.json"),
        "--stereo",
        "0.064",
    ]));
    let first = text.lines().next().unwrap();
    assert!(first.contains("two eyes 0.064 m apart"), "{first}");
    assert!(text.lines().any(|l| l.starts_with("pruned:")), "{text}");
    for line in text.lines().filter(|l| l.trim_start().starts_with('#')) {
        assert!(
            line.contains(" left ") && line.contains(" right "),
            "{line}"
        );
    }
}
