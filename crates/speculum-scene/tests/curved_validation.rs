//! Validation of the `sphere_mirror` and `water` object kinds: every bad
//! field is rejected with its path, and good ones resolve into
//! `Scene::sphere_mirrors` and `Scene::water` in file order.

use serde_json::{Value, json};
use speculum_scene::glam::Vec3;
use speculum_scene::{Scene, SceneErrorKind};

/// A box, a sphere mirror, a water surface and a sphere, in that order.
fn valid() -> Value {
    json!({
        "camera": {"eye": [0, 2, 5], "target": [0, 0.3, 0], "up": [0, 1, 0],
                   "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 32, "height": 24},
        "background": [0.05, 0.05, 0.1],
        "max_bounces": 3,
        "objects": [
            {"kind": "box", "center": [0, 0.5, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 0, 0]},
            {"kind": "sphere_mirror", "center": [2, 1, 0], "radius": 1, "reflectance": [0.9, 0.8, 0.7]},
            {"kind": "water", "center": [0, 0, 0], "normal": [0, 2, 0], "up": [0, 0, -1],
             "half_size": [3, 2], "ior": 1.333, "transmittance": [0.8, 0.9, 1]},
            {"kind": "sphere", "center": [1.5, 0.6, 0], "radius": 0.6, "color": [0, 0.8, 0.2]}
        ]
    })
}

fn set(mut v: Value, pointer: &str, new: Value) -> Value {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    v.pointer_mut(parent)
        .and_then(Value::as_object_mut)
        .unwrap_or_else(|| panic!("test bug: no {parent}"))
        .insert(key.to_owned(), new);
    v
}

fn remove(mut v: Value, pointer: &str) -> Value {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    let removed = v
        .pointer_mut(parent)
        .and_then(Value::as_object_mut)
        .and_then(|m| m.remove(key));
    assert!(removed.is_some(), "test bug: no {pointer}");
    v
}

fn load(v: &Value) -> Result<Scene, speculum_scene::SceneError> {
    Scene::from_json_str(&v.to_string(), "scenes/x.json")
}

fn message(v: &Value) -> String {
    load(v).expect_err("must be rejected").to_string()
}

#[test]
fn valid_kinds_resolve_in_file_order() {
    let scene = load(&valid()).unwrap_or_else(|e| panic!("{e}"));
    // The box and the sphere stay objects, in order; the others go to their own lists.
    assert_eq!(scene.objects.len(), 2);
    assert_eq!(scene.objects[1].color, Vec3::new(0.0, 0.8, 0.2));
    assert_eq!(scene.sphere_mirrors.len(), 1);
    let s = scene.sphere_mirrors[0];
    assert_eq!(
        (s.center, s.radius, s.reflectance, s.concave),
        (
            Vec3::new(2.0, 1.0, 0.0),
            1.0,
            Vec3::new(0.9, 0.8, 0.7),
            false
        )
    );
    assert_eq!(s.side(), speculum::SphereSide::Convex);
    assert_eq!(scene.water.len(), 1);
    let w = scene.water[0];
    // normal [0, 2, 0] is normalised; up = -z, right = cross(up, n) = cross(-z, y) = +x,
    // so the corners are c -+ 3 x -+ 2 (-z), the mirror order.
    assert_eq!(w.normal, Vec3::Y);
    assert_eq!(
        w.vertices,
        [
            Vec3::new(-3.0, 0.0, 2.0),
            Vec3::new(3.0, 0.0, 2.0),
            Vec3::new(3.0, 0.0, -2.0),
            Vec3::new(-3.0, 0.0, -2.0)
        ]
    );
    assert_eq!(w.ior, 1.333);
    assert_eq!(w.transmittance, Vec3::new(0.8, 0.9, 1.0));
    let plane = w.plane().unwrap();
    assert_eq!((plane.normal, plane.d), (Vec3::Y, 0.0));
    // `concave: true` gives the inside.
    let concave = load(&set(valid(), "/objects/1/concave", json!(true))).unwrap();
    assert!(concave.sphere_mirrors[0].concave);
    assert_eq!(
        concave.sphere_mirrors[0].side(),
        speculum::SphereSide::Concave
    );
}

#[test]
fn bad_fields_name_their_path() {
    let cases: Vec<(Value, &str)> = vec![
        (
            set(valid(), "/objects/1/radius", json!(0)),
            "scenes/x.json: objects[1].radius: must be positive, got 0",
        ),
        (
            set(valid(), "/objects/1/radius", json!(-2)),
            "scenes/x.json: objects[1].radius: must be positive, got -2",
        ),
        (
            set(valid(), "/objects/1/reflectance", json!([1.1, 0, 0])),
            "scenes/x.json: objects[1].reflectance: colour components must be in [0, 1], got [1.1, 0, 0]",
        ),
        (
            remove(valid(), "/objects/1/reflectance"),
            "scenes/x.json: objects[1]: a sphere mirror needs the field `reflectance`",
        ),
        (
            remove(valid(), "/objects/1/radius"),
            "scenes/x.json: objects[1]: a sphere mirror needs the field `radius`",
        ),
        (
            set(valid(), "/objects/1/color", json!([1, 1, 1])),
            "scenes/x.json: objects[1].color: is not a field of a sphere mirror (a sphere mirror has kind, center, radius, reflectance, concave)",
        ),
        (
            set(valid(), "/objects/1/ior", json!(1.5)),
            "scenes/x.json: objects[1].ior: is not a field of a sphere mirror (a sphere mirror has kind, center, radius, reflectance, concave)",
        ),
        (
            set(valid(), "/objects/2/ior", json!(0)),
            "scenes/x.json: objects[2].ior: must be positive, got 0",
        ),
        (
            set(valid(), "/objects/2/ior", json!(-1.333)),
            "scenes/x.json: objects[2].ior: must be positive, got -1.333",
        ),
        (
            // 1e39 overflows f32 to infinity.
            set(valid(), "/objects/2/ior", json!(1e39)),
            "scenes/x.json: objects[2].ior: must be a finite number, got inf",
        ),
        (
            set(valid(), "/objects/2/transmittance", json!([0.5, -0.1, 0])),
            "scenes/x.json: objects[2].transmittance: colour components must be in [0, 1], got [0.5, -0.1, 0]",
        ),
        (
            remove(valid(), "/objects/2/transmittance"),
            "scenes/x.json: objects[2]: a water surface needs the field `transmittance`",
        ),
        (
            remove(valid(), "/objects/2/ior"),
            "scenes/x.json: objects[2]: a water surface needs the field `ior`",
        ),
        (
            set(valid(), "/objects/2/normal", json!([0, 0, 0])),
            "scenes/x.json: objects[2].normal: must not be zero, got [0, 0, 0]",
        ),
        (
            set(valid(), "/objects/2/up", json!([0, -3, 0])),
            "scenes/x.json: objects[2].up: must not be parallel to the normal, got up [0, -3, 0] and normal [0, 2, 0]",
        ),
        (
            set(valid(), "/objects/2/half_size", json!([0, 2])),
            "scenes/x.json: objects[2].half_size: must be positive, got [0, 2]",
        ),
        (
            set(valid(), "/objects/2/radius", json!(1)),
            "scenes/x.json: objects[2].radius: is not a field of a water surface (a water surface has kind, center, normal, up, half_size, ior, transmittance)",
        ),
        (
            set(valid(), "/objects/2/concave", json!(false)),
            "scenes/x.json: objects[2].concave: is not a field of a water surface (a water surface has kind, center, normal, up, half_size, ior, transmittance)",
        ),
        (
            set(valid(), "/objects/0/ior", json!(1.5)),
            "scenes/x.json: objects[0].ior: is not a field of a box (a box has kind, color, center, half_extents)",
        ),
        (
            set(valid(), "/objects/3/reflectance", json!([1, 1, 1])),
            "scenes/x.json: objects[3].reflectance: is not a field of a sphere (a sphere has kind, color, center, radius)",
        ),
        (
            remove(valid(), "/objects/0/color"),
            "scenes/x.json: objects[0]: a box needs the field `color`",
        ),
    ];
    for (scene, expected) in cases {
        assert_eq!(message(&scene), expected);
    }
}

#[test]
fn unknown_fields_and_kinds_are_structure_errors() {
    let err = load(&set(valid(), "/objects/2/depth", json!(1))).unwrap_err();
    match &err.kind {
        SceneErrorKind::Structure { path, message, .. } => {
            assert_eq!(path, "objects[2].depth");
            assert!(message.starts_with("unknown field `depth`"), "{message}");
        }
        other => panic!("expected a structure error, got {other:?}"),
    }
    let err = load(&set(valid(), "/objects/1/concave", json!("yes"))).unwrap_err();
    assert_eq!(err.path(), Some("objects[1].concave"));
    let err = load(&set(valid(), "/objects/1/kind", json!("spheremirror"))).unwrap_err();
    assert_eq!(err.path(), Some("objects[1].kind"));
}
