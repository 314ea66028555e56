//! `Mirror::plane`: the one mirror plane of the workspace. It is the
//! planner's plane of the same polygon, its normal is the mirror's stored
//! `normal`, and it agrees with planes computed here independently (from the
//! file's normal, from three vertices).

use std::path::PathBuf;

use speculum::Plane;
use speculum_scene::glam::Vec3;
use speculum_scene::{Mirror, Scene};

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
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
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
        Mirror::polygon_plane(&[Vec3::ZERO, Vec3::X]),
        Err(speculum::PolygonError::TooFewVertices)
    );
}
