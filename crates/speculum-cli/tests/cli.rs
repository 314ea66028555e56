//! The `speculum` binary end to end: what a user types, what they get.

mod common;

use common::*;

use std::path::Path;
use std::process::Output;

use speculum_scene::Scene;
use speculum_test_kit::{Reference, Rgba8Image, check_against, repo};

/// `speculum CMD SCENE`, with `-o PNG` for the commands that write an image
/// (all but `plan`).
fn run_on(cmd: &str, scene: &Path, png: &Path) -> Output {
    let mut args = vec![cmd, scene.to_str().unwrap()];
    if cmd != "plan" {
        args.extend(["-o", png.to_str().unwrap()]);
    }
    speculum(&args)
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    assert_eq!(
        info.color_type,
        png::ColorType::Rgb,
        "8-bit RGB as scene-format.md says"
    );
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    (info.width, info.height)
}

const FLOOR: &str = r#"{
 "camera": {"eye":[0.0,1.6,4.5], "target":[0.0,0.4,0.0], "up":[0,1,0], "fov_y_deg":55, "near":0.1, "far":100, "width":32, "height":24},
 "background": [0.1,0.12,0.2],
 "max_bounces": 1,
 "objects": [ {"kind":"box","center":[-0.8,0.5,0.0],"half_extents":[0.4,0.5,0.4],"color":[0.9,0.3,0.2]} ],
 "mirrors": [ {"center":[0,0,0],"normal":[0,1,0],"up":[0,0,-1],"half_size":[2.5,2.0],"reflectance":[0.7,0.7,0.75]} ]
}"#;

#[test]
fn plan_json_has_the_design_contract() {
    let out = speculum(&["plan", &scene_path("corridor.json"), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["depth_range"], "zero-to-one");
    assert_eq!(v["viewport"], serde_json::json!([320, 240]));
    let passes = v["passes"].as_array().unwrap();
    let p0 = &passes[0];
    assert_eq!(p0["id"], 0);
    assert!(p0["parent"].is_null());
    assert_eq!(p0["mirror_path"], serde_json::json!([]));
    assert_eq!(p0["eye"].as_array().unwrap().len(), 3);
    assert_eq!(p0["view"].as_array().unwrap().len(), 16);
    assert_eq!(p0["projection"].as_array().unwrap().len(), 16);
    assert_eq!(p0["flips_winding"], false);
    assert_eq!(
        p0["scissor"],
        serde_json::json!({"x": 0, "y": 0, "width": 320, "height": 240})
    );
    assert_eq!(p0["stencil_ref"], 0);
    assert_eq!(p0["weight"], serde_json::json!([1.0, 1.0, 1.0]));
    // Column-major: the perspective matrix's w row (0, 0, -1, 0) sits at
    // indices 3, 7, 11, 15 (the last entry of each column).
    let proj: Vec<f64> = p0["projection"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(
        (proj[3], proj[7], proj[11], proj[15]),
        (0.0, 0.0, -1.0, 0.0)
    );
    // The view's translation column (indices 12..15) holds -R eye: for the
    // corridor's eye (0.6, 0.3, 1.6) its length is |eye|.
    let view: Vec<f64> = p0["view"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let t = (view[12].powi(2) + view[13].powi(2) + view[14].powi(2)).sqrt();
    assert!((t - (0.36f64 + 0.09 + 2.56).sqrt()).abs() < 1e-4, "{t}");
    assert_eq!(view[15], 1.0);
    // The corridor's camera sees the far mirror (index 0) and, 6 bounces
    // deep, alternates between the two facing mirrors: paths [0], [0,1], ...
    // Its eye at z = 1.6 between mirrors at z = -1.8 and z = 1.8 (L = 3.6):
    // virtual eyes at -5.2, 8.8, -12.4, 16.0, -19.6, 23.2 (2jL +- e, worked
    // in tests of the planner).
    let depths: Vec<usize> = passes
        .iter()
        .map(|p| p["mirror_path"].as_array().unwrap().len())
        .collect();
    assert_eq!(depths, vec![0, 1, 2, 3, 4, 5, 6]);
    for (i, p) in passes.iter().enumerate().skip(1) {
        assert_eq!(p["parent"], i - 1);
        assert_eq!(p["stencil_ref"], i);
        assert_eq!(p["flips_winding"], i % 2 == 1);
    }
    // Each reflection's scissor lies inside its parent's, top-left origin.
    for w in passes.windows(2) {
        let (a, b) = (&w[0]["scissor"], &w[1]["scissor"]);
        let g = |v: &serde_json::Value, k: &str| v[k].as_u64().unwrap();
        assert!(g(b, "x") >= g(a, "x") && g(b, "y") >= g(a, "y"));
        assert!(g(b, "x") + g(b, "width") <= g(a, "x") + g(a, "width"));
        assert!(g(b, "y") + g(b, "height") <= g(a, "y") + g(a, "height"));
        assert!(g(b, "width") < g(a, "width"));
    }
    let expected_z = [-5.2, 8.8, -12.4, 16.0, -19.6, 23.2];
    for (p, z) in passes.iter().skip(1).zip(expected_z) {
        assert!(
            (p["eye"][2].as_f64().unwrap() - z).abs() < 1e-4,
            "{} vs {z}",
            p["eye"][2]
        );
    }
    assert_eq!(v["stencil_bits"], 3); // ceil(log2(6 + 1))
    for key in [
        "back_facing",
        "outside_parent",
        "too_small",
        "too_dim",
        "budget",
    ] {
        assert!(v["pruned"][key].is_u64(), "pruned.{key}");
    }
}

#[test]
fn plan_depth_ranges_and_tree() {
    for range in ["zero-to-one", "negative-one-to-one", "reverse-z"] {
        let out = speculum(&[
            "plan",
            &scene_path("demo.json"),
            "--json",
            "--depth-range",
            range,
            "--infinite-far",
        ]);
        assert!(out.status.success(), "{range}: {}", stderr(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["depth_range"], range);
    }
    let out = speculum(&["plan"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("#0 camera"), "{text}");
    assert!(text.contains("pruned:"), "{text}");
}

#[test]
fn plan_budgets_are_reported() {
    let out = speculum(&[
        "plan",
        &scene_path("corridor.json"),
        "--json",
        "--max-passes",
        "3",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["passes"].as_array().unwrap().len(), 3);
    assert!(v["pruned"]["budget"].as_u64().unwrap() >= 1);
    let out = speculum(&["plan", "--max-passes", "0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("--max-passes"), "{}", stderr(&out));
}

#[test]
fn trace_writes_an_rgb_png() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(dir.path(), "floor.json", FLOOR);
    let png = dir.path().join("out.png");
    let out = speculum(&[
        "trace",
        scene.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--samples",
        "2",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(png_size(&png), (32, 24));
    // The same overrides as `render`, checked the same way.
    let out = speculum(&[
        "trace",
        scene.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--width",
        "40",
        "--height",
        "20",
        "--max-bounces",
        "0",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(png_size(&png), (40, 20));
    // max_bounces 0: the floor mirror is black. The view axis (from the eye
    // (0, 1.6, 4.5) to the target (0, 0.4, 0)) meets y = 0 at z = -1.5,
    // inside the mirror's z range [-2, 2] and clear of the box at x < -0.4.
    let image = Rgba8Image::read_png(&png).unwrap();
    assert_eq!(image.rgb_at(20, 10), [0, 0, 0]);
    let bad = dir.path().join("bad.png");
    let out = speculum(&["trace", "-o", bad.to_str().unwrap(), "--width", "0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("--width"), "{}", stderr(&out));
    assert!(!bad.exists());
}

#[test]
fn diagram_writes_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("d.png");
    let out = speculum(&[
        "diagram",
        "-o",
        png.to_str().unwrap(),
        "--size",
        "300",
        "200",
        "--rays",
        "4",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    // A diagram is tiny-skia's RGBA PNG.
    let diagram = Rgba8Image::read_png(&png).unwrap();
    assert_eq!((diagram.width(), diagram.height()), (300, 200));
}

#[test]
fn usage_errors_exit_with_one_and_help_with_zero() {
    for args in [
        &["render", "-o", "x.png", "--technique", "mirrors"][..],
        &["trace", "-o", "x.png", "--samples", "0"],
        &["diagram", "-o", "x.png", "--size", "5"],
        &["frobnicate"],
    ] {
        let out = speculum(args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).is_empty());
    }
    let out = speculum(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
    let help = String::from_utf8_lossy(&out.stdout);
    for cmd in ["render", "trace", "plan", "diagram"] {
        assert!(help.contains(cmd), "{help}");
    }
}

#[test]
fn output_folders_are_checked_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap().to_string();
    for cmd in ["trace", "render", "diagram"] {
        let jpg = format!("{d}/out.jpg");
        let out = speculum(&[cmd, "-o", &jpg]);
        assert_eq!(out.status.code(), Some(1), "{cmd}");
        assert!(stderr(&out).contains("*.png"), "{cmd}: {}", stderr(&out));
        let out = speculum(&[cmd, "-o", &d]);
        assert_eq!(out.status.code(), Some(1), "{cmd}");
        assert!(
            stderr(&out).contains("is a folder"),
            "{cmd}: {}",
            stderr(&out)
        );
        let missing = format!("{d}/no/such/folder/out.png");
        let out = speculum(&[cmd, "-o", &missing]);
        assert_eq!(out.status.code(), Some(1), "{cmd}");
        assert!(
            stderr(&out).contains("does not exist"),
            "{cmd}: {}",
            stderr(&out)
        );
    }
}

/// `speculum render` end to end, on whatever adapter this machine has (CI:
/// Mesa's lavapipe); skipped loudly without one unless SPECULUM_REQUIRE_GPU=1.
#[test]
fn render_writes_the_demo_and_refuses_bad_options() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("demo.png");
    let out = speculum(&[
        "render",
        "-o",
        png.to_str().unwrap(),
        "--width",
        "160",
        "--height",
        "100",
    ]);
    if skipped_without_gpu("render_writes_the_demo_and_refuses_bad_options", &out) {
        return;
    }
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(png_size(&png), (160, 100));
    for (args, needle) in [
        (&["--msaa", "3"][..], "--msaa"),
        (&["--technique", "background"], "background"),
        (&["--width", "0"], "--width"),
        (&["--height", "9000"], "--height"),
        (&["--max-bounces", "99999"], "--max-bounces"),
    ] {
        let bad = dir.path().join("bad.png");
        let mut all = vec!["render", "-o", bad.to_str().unwrap()];
        all.extend_from_slice(args);
        let out = speculum(&all);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
        assert!(!bad.exists(), "{args:?}: no output file");
    }
}

#[test]
fn bad_scenes_fail_cleanly_with_the_path_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "syntax.json",
            "{\n \"camera\": {\n  \"eye\": [0, 0 5]\n }\n}",
            "line 3",
        ),
        (
            "unknown.json",
            &FLOOR.replace("\"background\"", "\"backgrund\""),
            "backgrund",
        ),
        (
            "half.json",
            &FLOOR.replace("[2.5,2.0]", "[0,2.0]"),
            "mirrors[0].half_size",
        ),
        (
            "near.json",
            &FLOOR.replace("\"near\":0.1", "\"near\":200"),
            "camera",
        ),
    ];
    for (name, text, needle) in cases {
        let scene = write(dir.path(), name, text);
        for cmd in ["trace", "plan", "diagram"] {
            let png = dir.path().join(format!("{name}-{cmd}.png"));
            let out = run_on(cmd, &scene, &png);
            assert_eq!(out.status.code(), Some(1), "{cmd} {name}");
            let err = stderr(&out);
            assert!(
                err.contains(name),
                "{cmd} {name}: the message names the file: {err}"
            );
            assert!(
                err.contains(needle),
                "{cmd} {name}: the message names {needle}: {err}"
            );
            assert!(!png.exists(), "{cmd} {name}: no output file");
        }
    }
    let out = speculum(&["trace", "/nonexistent/scene.json", "-o", "/tmp/never.png"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("/nonexistent/scene.json"));
}

#[test]
fn unwritable_output_fails_cleanly() {
    let out = speculum(&["trace", "-o", "/nonexistent-dir/out.png"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("/nonexistent-dir/out.png"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn huge_mirror_counts_and_bounces_finish_within_the_budget() {
    // 1000 small mirrors on a ring facing the centre, 1000 bounces: the plan
    // must stop at the pass budget and say what it pruned.
    let mut mirrors = Vec::new();
    for i in 0..1000 {
        let a = i as f32 * std::f32::consts::TAU / 1000.0;
        let (s, c) = a.sin_cos();
        mirrors.push(format!(
            r#"{{"center":[{},1,{}],"normal":[{},0,{}],"up":[0,1,0],"half_size":[0.01,0.5],"reflectance":[0.99,0.99,0.99]}}"#,
            5.0 * c, 5.0 * s, -c, -s
        ));
    }
    let text = format!(
        r#"{{"camera":{{"eye":[0,1,0],"target":[1,1,0],"up":[0,1,0],"fov_y_deg":90,"near":0.05,"far":100,"width":200,"height":100}},
        "background":[0,0,0],"max_bounces":1000,"mirrors":[{}]}}"#,
        mirrors.join(",")
    );
    let dir = tempfile::tempdir().unwrap();
    let scene = write(dir.path(), "ring.json", &text);
    let out = speculum(&["plan", scene.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let passes = v["passes"].as_array().unwrap().len();
    assert!(passes <= 256, "{passes} passes");
    let pruned: u64 = [
        "back_facing",
        "outside_parent",
        "too_small",
        "too_dim",
        "budget",
    ]
    .iter()
    .map(|k| v["pruned"][k].as_u64().unwrap())
    .sum();
    assert!(pruned > 0);
}

/// `speculum render` of the example scene `name` against the reference
/// tracer, by the workspace's one comparison (speculum_test_kit): `false`
/// where the test is skipped without a GPU adapter.
fn render_matches_trace(test: &str, name: &str) -> bool {
    let dir = tempfile::tempdir().unwrap();
    let gpu = dir.path().join("gpu.png");
    let out = speculum(&["render", &scene_path(name), "-o", gpu.to_str().unwrap()]);
    if skipped_without_gpu(test, &out) {
        return false;
    }
    assert!(out.status.success(), "{name}: {}", stderr(&out));
    let scene = Scene::load(repo("scenes").join(name)).unwrap_or_else(|e| panic!("{e}"));
    let image = Rgba8Image::read_png(&gpu).unwrap_or_else(|e| panic!("{e}"));
    check_against(&format!("cli-{name}"), &Reference::trace(&scene), &image);
    true
}

#[test]
fn curved_scenes_render_the_picture_trace_draws() {
    // As a user checks it: `render` of a scene with a sphere
    // mirror or water gives the tracer's picture (virtual vertices:
    // sphere-mirror, water; ray casting: the concave mirror and the sphere
    // among planar mirrors).
    let test = "curved_scenes_render_the_picture_trace_draws";
    for name in [
        "sphere-mirror.json",
        "water.json",
        "concave-mirror.json",
        "sphere-hall.json",
    ] {
        if !render_matches_trace(test, name) {
            return;
        }
    }
    let dir = tempfile::tempdir().unwrap();
    // Virtual vertices asked for where they cannot draw: a clear refusal,
    // no output; a bad --max-edge likewise.
    let bad = dir.path().join("bad.png");
    for (args, needle) in [
        (&["--curved", "virtual-vertex"][..], "concave"),
        (&["--max-edge", "0"], "--max-edge"),
    ] {
        let mut all = vec!["render", "-o", bad.to_str().unwrap()];
        let scene = scene_path("concave-mirror.json");
        all.push(&scene);
        all.extend_from_slice(args);
        let out = speculum(&all);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
        assert!(!bad.exists(), "{args:?}: no output file");
    }
}

#[test]
fn a_gltf_model_renders_the_picture_trace_draws() {
    // The glTF example: a .gltf and a .glb statue between two facing
    // mirrors, six bounces. A model placed, wound or coloured differently by
    // the two (a missing node transform, a flipped normal under lambert)
    // changes far more than the half percent the comparison allows.
    render_matches_trace(
        "a_gltf_model_renders_the_picture_trace_draws",
        "statue-between-mirrors.json",
    );
}

#[test]
fn a_bad_gltf_model_fails_every_command_naming_the_primitive() {
    // One triangle, (0,0,0) (1,0,0) (0,1,0) as float VEC3 and u16 indices
    // 0 1 2 (44 bytes, base64 from Python's base64 module), drawn twice:
    // primitive 0 as TRIANGLES, primitive 1 as LINES (mode 1).
    let dir = tempfile::tempdir().unwrap();
    let data = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
    let model = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
  "meshes": [{{"name": "Tri", "primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}},
                                            {{"attributes": {{"POSITION": 0}}, "indices": 1, "mode": 1}}]}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
                {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}],
  "bufferViews": [{{"buffer": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}],
  "buffers": [{{"byteLength": 44, "uri": "data:application/octet-stream;base64,{data}"}}]}}"#
    );
    write(dir.path(), "lines.gltf", &model);
    let scene = write(
        dir.path(),
        "model.json",
        &FLOOR.replace(
            "\"objects\": [ ",
            "\"objects\": [ {\"kind\":\"mesh\",\"path\":\"lines.gltf\"}, ",
        ),
    );
    assert!(
        std::fs::read_to_string(&scene)
            .unwrap()
            .contains("lines.gltf")
    );
    for cmd in ["render", "trace", "plan", "diagram"] {
        let png = dir.path().join(format!("{cmd}.png"));
        let out = run_on(cmd, &scene, &png);
        assert_eq!(out.status.code(), Some(1), "{cmd}");
        let err = stderr(&out);
        assert!(
            err.contains("model.json: objects[0].path: ")
                && err.contains(
                    "lines.gltf: mesh 0 (\"Tri\") primitive 1: mode LINES, only TRIANGLES is \
                     supported"
                ),
            "{cmd}: {err}"
        );
        assert!(!png.exists(), "{cmd}: no output file");
    }
}

/// With portals: every pass has a `"path"` of `"m<i>"` / `"p<i>"`, and
/// `"mirror_path"` only where the path is all mirrors. The tunnel's path of
/// k passages through portal 0 is `["p0", ..., "p0"]`, and the tree names
/// the steps by the portals' ids.
#[test]
fn plan_json_names_portal_steps() {
    let out = speculum(&["plan", &scene_path("portal-tunnel.json"), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let passes = v["passes"].as_array().unwrap();
    assert_eq!(passes.len(), 7);
    for (k, p) in passes.iter().enumerate() {
        assert_eq!(p["path"], serde_json::json!(vec!["p0"; k]), "pass {k}");
        assert_eq!(p["flips_winding"], false);
        if k == 0 {
            assert_eq!(p["mirror_path"], serde_json::json!([]));
        } else {
            assert!(p.get("mirror_path").is_none(), "pass {k}: {p}");
        }
    }
    // A mirror-only plan keeps mirror_path, and its path says the same.
    let out = speculum(&["plan", &scene_path("corridor.json"), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for p in v["passes"].as_array().unwrap() {
        let mirrors: Vec<String> = p["mirror_path"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| format!("m{}", m.as_u64().unwrap()))
            .collect();
        assert_eq!(p["path"], serde_json::json!(mirrors));
    }
    let out = speculum(&["plan", &scene_path("portal-tunnel.json")]);
    let tree = String::from_utf8(out.stdout).unwrap();
    assert!(
        tree.contains("portals: [near] = portals[0] (out of [far])"),
        "{tree}"
    );
    assert!(tree.contains("#2 [near] > [near]  eye"), "{tree}");
}
