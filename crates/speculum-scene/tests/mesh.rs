//! Mesh objects: OBJ loading, the transform, errors, and tracing.

use std::path::Path;

use speculum_scene::glam::Vec3;
use speculum_scene::{RayStop, Scene, Shape, Tracer};

/// A unit square in the z = 0 plane, counter-clockwise seen from +z, as one quad.
const SQUARE_OBJ: &str =
    "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n";

fn scene_with_mesh(dir: &Path, mesh: &str) -> String {
    let text = format!(
        r#"{{
  "camera": {{"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 8, "height": 8}},
  "background": [0, 0, 0], "max_bounces": 1,
  "shading": "lambert", "light": {{"direction_to_light": [0, 0, 1], "ambient": 0.5}},
  "objects": [{mesh}]
}}"#
    );
    let path = dir.join("scene.json");
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn transformed_mesh_triangles_by_hand() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("square.obj"), SQUARE_OBJ).unwrap();
    // scale 2, then 90 degrees about z (x -> y, y -> -x), then + (1, 0, 0):
    // (0,0,0) -> (1,0,0); (1,0,0) -> (2,0,0) -> (0,2,0) -> (1,2,0);
    // (1,1,0) -> (2,2,0) -> (-2,2,0) -> (-1,2,0); (0,1,0) -> (0,2,0) -> (-2,0,0) -> (-1,0,0).
    let path = scene_with_mesh(
        dir.path(),
        r#"{"kind": "mesh", "path": "square.obj", "color": [1, 1, 1],
            "transform": {"translation": [1, 0, 0], "rotation_deg": [0, 0, 90], "scale": 2}}"#,
    );
    let scene = Scene::load(&path).unwrap();
    let Shape::Mesh(mesh) = &scene.objects[0].shape else {
        panic!("not a mesh")
    };
    // The quad is split into a fan of two triangles.
    assert_eq!(mesh.triangles.len(), 2);
    let corners: Vec<Vec3> = mesh.triangles.iter().flat_map(|t| t.vertices).collect();
    for expected in [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 2.0, 0.0),
        Vec3::new(-1.0, 2.0, 0.0),
        Vec3::new(-1.0, 0.0, 0.0),
    ] {
        assert!(
            corners.iter().any(|c| (*c - expected).length() < 1e-5),
            "{expected} not among {corners:?}"
        );
    }
    for t in &mesh.triangles {
        // Rotation about z keeps the +z normal; positive scale keeps the winding.
        assert!((t.normal - Vec3::Z).length() < 1e-6);
    }
    assert!((mesh.bounds_min - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-5);
    assert!((mesh.bounds_max - Vec3::new(1.0, 2.0, 0.0)).length() < 1e-5);

    // Camera at (0, 0, 5) looking down -z, fov 90, 8 x 8: pixel (4, 2) looks along
    // (0.125, 0.375, -1), meeting z = 0 at (0.625, 1.875): inside x in [-1, 1],
    // y in [0, 2]. N = +z, L = +z: factor 0.5 + 0.5 * 1 = 1.
    let tracer = Tracer::new(&scene);
    let hit = tracer.trace_pixel(4, 2);
    assert_eq!(hit.stop, RayStop::Object(0));
    assert!((hit.color - Vec3::ONE).length() < 1e-6, "{}", hit.color);
    // Pixel (4, 5) looks along (0.125, -0.375, -1): y = -1.875 at z = 0, below the square.
    assert_eq!(tracer.trace_pixel(4, 5).stop, RayStop::Background);
}

#[test]
fn mesh_seen_from_behind_keeps_its_outward_normal() {
    // Rotated 180 degrees about y the square faces -z, away from the camera:
    // (x, y) -> (-x, y). It is still hit (triangles are two-sided), with
    // N = -z, so N.L = -1 and only the ambient 0.5 remains.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("square.obj"), SQUARE_OBJ).unwrap();
    let path = scene_with_mesh(
        dir.path(),
        r#"{"kind": "mesh", "path": "square.obj", "color": [1, 1, 1],
            "transform": {"rotation_deg": [0, 180, 0], "scale": [2, 2, 1]}}"#,
    );
    let scene = Scene::load(&path).unwrap();
    // Pixel (3, 2) looks along (-0.125, 0.375, -1): (-0.625, 1.875) at z = 0,
    // inside x in [-2, 0], y in [0, 2].
    let hit = Tracer::new(&scene).trace_pixel(3, 2);
    assert_eq!(hit.stop, RayStop::Object(0));
    assert!(
        (hit.color - Vec3::splat(0.5)).length() < 1e-6,
        "{}",
        hit.color
    );
}

#[test]
fn mesh_errors_name_the_path_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene_with_mesh(
        dir.path(),
        r#"{"kind": "mesh", "path": "missing.obj", "color": [1, 1, 1]}"#,
    );
    let err = Scene::load(&path).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{path}: objects[0].path: cannot open mesh file ")),
        "{err}"
    );
    assert!(err.contains("missing.obj"), "{err}");

    std::fs::write(dir.path().join("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let path = scene_with_mesh(
        dir.path(),
        r#"{"kind": "mesh", "path": "bad.obj", "color": [1, 1, 1]}"#,
    );
    let err = Scene::load(&path).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{path}: objects[0].path: cannot parse mesh file ")),
        "{err}"
    );

    std::fs::write(
        dir.path().join("flat.obj"),
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
    )
    .unwrap();
    let path = scene_with_mesh(
        dir.path(),
        r#"{"kind": "mesh", "path": "flat.obj", "color": [1, 1, 1]}"#,
    );
    let err = Scene::load(&path).unwrap_err().to_string();
    assert!(err.contains("no triangles of non-zero area"), "{err}");

    std::fs::write(dir.path().join("square.obj"), SQUARE_OBJ).unwrap();
    let path = scene_with_mesh(
        dir.path(),
        r#"{"kind": "mesh", "path": "square.obj", "color": [1, 1, 1], "transform": {"scale": 0}}"#,
    );
    let err = Scene::load(&path).unwrap_err().to_string();
    assert_eq!(
        err,
        format!("{path}: objects[0].transform.scale: must be positive, got 0")
    );
    let path = scene_with_mesh(
        dir.path(),
        r#"{"kind": "mesh", "path": "square.obj", "color": [1, 1, 1], "transform": {"skew": 1}}"#,
    );
    let err = Scene::load(&path).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{path}: objects[0].transform.skew: unknown field")),
        "{err}"
    );
    let path = scene_with_mesh(dir.path(), r#"{"kind": "mesh", "color": [1, 1, 1]}"#);
    let err = Scene::load(&path).unwrap_err().to_string();
    assert_eq!(
        err,
        format!("{path}: objects[0]: a mesh needs the field `path`")
    );
}
