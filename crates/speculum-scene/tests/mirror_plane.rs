//! `SceneMirror::plane`: the one mirror plane of the workspace. It is the
//! planner's plane of the same polygon, its normal is the mirror's stored
//! `normal`, and it agrees with planes computed here independently (from the
//! file's normal, from three vertices).
//! The rectangle form and the polygon errors are the core's too: a file's
//! rectangle is `plan::Mirror::rectangle`, and a dented polygon is blamed
//! on the same vertex by the validator and the planner.

use proptest::prelude::*;
use serde_json::json;
use speculum::{Plane, plan};
use speculum_scene::glam::{Vec2, Vec3};
use speculum_scene::{Scene, SceneMirror};
use speculum_test_kit::repo;

fn scene(mirrors: &str) -> Scene {
    let json = format!(
        r#"{{
  "camera": {{"eye": [0, 1, 6], "target": [0, 1, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 8, "height": 6}},
  "background": [0, 0, 0], "max_bounces": 2, "mirrors": [{mirrors}] }}"#
    );
    Scene::from_json_str(&json, "test.json").unwrap_or_else(|e| panic!("{e}"))
}

/// A tilted rectangle: centre (1, 2, -3), normal (1, 2, 2) / 3, up +y. Its
/// plane is x + 2y + 2z = 1 + 4 - 6 = -1, i.e. normal (1/3, 2/3, 2/3) and
/// d = 1/3. A triangle of vertices (0, 0, 0), (0, 0, -1), (1, 0, 0) runs
/// counter-clockwise seen from below: (0, 0, -1) x (1, 0, 0) = (0, -1, 0),
/// the plane y = 0 facing down, d = 0.
#[test]
fn planes_by_hand() {
    let s = scene(
        r#"{"center": [1, 2, -3], "normal": [1, 2, 2], "up": [0, 1, 0],
            "half_size": [1.5, 0.7], "reflectance": [1, 1, 1]},
           {"vertices": [[0, 0, 0], [0, 0, -1], [1, 0, 0]], "reflectance": [1, 1, 1]}"#,
    );
    let tilted = s.mirrors[0].plane().unwrap();
    assert!((tilted.normal - Vec3::new(1.0, 2.0, 2.0) / 3.0).length() < 1e-6);
    assert!((tilted.d - 1.0 / 3.0).abs() < 1e-6);
    let tri = s.mirrors[1].plane().unwrap();
    assert_eq!((tri.normal, tri.d), (Vec3::NEG_Y, 0.0));
    // The stored normal is the plane's, exactly.
    assert_eq!(s.mirrors[0].normal, tilted.normal);
    assert_eq!(s.mirrors[1].normal, tri.normal);
}

/// Every example scene: each mirror's plane is the planner's, holds every
/// vertex, agrees with the plane through three of its vertices, and has
/// the stored normal.
#[test]
fn example_scenes_share_one_plane_per_mirror() {
    let dir = repo("scenes");
    let mut mirrors = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let planned = scene.plan_mirrors();
        assert_eq!(planned.len(), scene.mirrors.len());
        for (m, p) in scene.mirrors.iter().zip(&planned) {
            let plane = m.plane().unwrap();
            assert_eq!(&plane, p.plane(), "{}", path.display());
            assert_eq!(plane.normal, m.normal, "{}", path.display());
            let scale = m
                .vertices
                .iter()
                .fold(1.0f32, |s, v| s.max(v.abs().max_element()));
            for v in &m.vertices {
                assert!(plane.signed_distance(*v).abs() <= 1e-5 * scale);
            }
            let v = &m.vertices;
            let three = Plane::from_points(v[0], v[1], v[2]).unwrap();
            assert!((three.normal - plane.normal).length() < 1e-5);
            assert!((three.d - plane.d).abs() <= 1e-5 * scale);
            mirrors += 1;
        }
    }
    assert!(mirrors >= 5, "only {mirrors} mirrors checked");
}

/// A hand-built mirror whose vertices are no polygon has no plane; the
/// polygon rules are the core's.
#[test]
fn degenerate_mirrors_have_no_plane() {
    let mut m =
        scene(r#"{"vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0]], "reflectance": [1, 1, 1]}"#)
            .mirrors
            .remove(0);
    assert!(m.plane().is_some());
    m.vertices.truncate(2);
    assert_eq!(m.plane(), None);
    m.vertices = vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
    assert_eq!(m.plane(), None);
    m.vertices = vec![Vec3::ZERO, Vec3::X, Vec3::new(f32::NAN, 1.0, 0.0)];
    assert_eq!(m.plane(), None);
    assert_eq!(
        SceneMirror::polygon_plane(&[Vec3::ZERO, Vec3::X]),
        Err(speculum::PolygonError::TooFewVertices)
    );
}

/// A scene with `mirror` as its only mirror, or the error's path.
fn with_mirror(mirror: serde_json::Value) -> Result<Scene, String> {
    let scene = serde_json::json!({
        "camera": {"eye": [0, 1, 5], "target": [0, 1, 0], "up": [0, 1, 0],
                   "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 16, "height": 12},
        "background": [0, 0, 0], "max_bounces": 2, "mirrors": [mirror]
    });
    Scene::from_json_str(&scene.to_string(), "x.json")
        .map_err(|e| e.path().unwrap_or_default().to_owned())
}

/// A regular k-gon mirror (the core's test of the blame) with vertex j pulled inside the chord of its
/// neighbours: the validator's field path and the planner's message (the
/// core's one `PolygonError::vertex`) name vertex j.
#[test]
fn the_core_and_the_validator_blame_the_same_dented_vertex() {
    for k in [5usize, 6, 8, 12] {
        for j in 0..k {
            let chord = (std::f64::consts::TAU / k as f64).cos();
            let vertices: Vec<[f64; 3]> = (0..k)
                .map(|i| {
                    let a = i as f64 * std::f64::consts::TAU / k as f64;
                    let r = if i == j { 0.5 * chord } else { 1.0 };
                    [r * a.cos(), 1.0 + r * a.sin(), -3.0]
                })
                .collect();
            let path = with_mirror(json!({"vertices": vertices, "reflectance": [1, 1, 1]}))
                .expect_err("a dented polygon is refused");
            assert_eq!(path, format!("mirrors[0].vertices[{j}]"));
            let points: Vec<Vec3> = vertices
                .iter()
                .map(|v| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
                .collect();
            let core = plan::Mirror::new(points, Vec3::ONE).unwrap_err();
            assert!(
                core.to_string()
                    .contains(&format!("the corner at vertex {j} ")),
                "{core}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// A rectangle mirror read from a file is the planner's
    /// `Mirror::rectangle` of the same numbers: the same corners in the
    /// same order, the same plane. The numbers are multiples of 1/16, exact
    /// in JSON and in f32.
    #[test]
    fn the_scene_rectangle_is_the_planner_rectangle(
        c in prop::array::uniform3(-64i32..64),
        n in prop::array::uniform3(-4i32..5),
        up in prop::array::uniform3(-4i32..5),
        h in prop::array::uniform2(1i32..48),
        r in prop::array::uniform3(0i32..17),
    ) {
        let f = |v: i32| v as f32 / 16.0;
        let (cv, nv, uv) = (c.map(f), n.map(|v| v as f32), up.map(|v| v as f32));
        let (hv, rv) = (h.map(f), r.map(f));
        let (nn, uu) = (Vec3::from_array(nv), Vec3::from_array(uv));
        // The scene format refuses a zero normal and an up parallel to it.
        prop_assume!(nn != Vec3::ZERO && nn.cross(uu) != Vec3::ZERO);
        let mirror = json!({"center": cv, "normal": nv, "up": uv, "half_size": hv, "reflectance": rv});
        let scene = with_mirror(mirror).unwrap();
        let expected = plan::Mirror::rectangle(
            Vec3::from_array(cv), nn, uu, Vec2::from_array(hv), Vec3::from_array(rv),
        ).unwrap();
        prop_assert_eq!(&scene.mirrors[0].vertices[..], expected.vertices());
        prop_assert_eq!(scene.mirrors[0].normal, expected.plane().normal);
        prop_assert_eq!(&scene.plan_mirrors()[0], &expected);
    }
}
