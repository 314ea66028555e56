//! What a scene author meets: unknown fields named against the object's own
//! kind with the nearest valid name, type errors in the format's words, and
//! warnings for a valid scene that cannot mean what it says.

use serde_json::{Value, json};
use speculum_scene::{Scene, SceneErrorKind};

fn base() -> Value {
    json!({
        "camera": {"eye": [0, 1, 5], "target": [0, 1, 0], "up": [0, 1, 0],
                   "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 16, "height": 12},
        "background": [0, 0, 0],
        "max_bounces": 2,
        "objects": [
            {"kind": "box", "center": [0, 0.5, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 0, 0]}
        ],
        "mirrors": [
            {"vertices": [[-2, 0, -3], [2, 0, -3], [2, 2, -3], [-2, 2, -3]], "reflectance": [0.9, 0.9, 0.9]}
        ]
    })
}

fn set(mut v: Value, pointer: &str, new: Value) -> Value {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    match v.pointer_mut(parent) {
        Some(Value::Object(map)) => {
            map.insert(key.to_owned(), new);
        }
        _ => *v.pointer_mut(pointer).expect("test bug: pointer") = new,
    }
    v
}

fn load(v: &Value) -> Result<Scene, speculum_scene::SceneError> {
    Scene::from_json_str(&v.to_string(), "x.json")
}

/// The error's path and message (without the file and position).
fn error(v: &Value) -> (String, String) {
    let err = load(v).expect_err("the scene is refused");
    let path = err.path().unwrap_or_default().to_owned();
    let message = match err.kind {
        SceneErrorKind::Structure { message, .. }
        | SceneErrorKind::Syntax { message, .. }
        | SceneErrorKind::Invalid { message, .. } => message,
        other => panic!("unexpected error kind {other:?}"),
    };
    (path, message)
}

#[test]
fn unknown_fields_list_the_kind_and_suggest_the_near_miss() {
    let mut v = base();
    let object = v
        .pointer_mut("/objects/0")
        .unwrap()
        .as_object_mut()
        .unwrap();
    let half = object.remove("half_extents").unwrap();
    object.insert("half_extent".into(), half);
    let (path, message) = error(&v);
    assert_eq!(path, "objects[0].half_extent");
    assert_eq!(
        message,
        "unknown field `half_extent` (did you mean `half_extents`?); a box has kind, color, \
         center, half_extents"
    );
    // Another kind, the same typo of a field of neither kind: that kind's fields.
    let sphere = json!({"kind": "sphere", "center": [0, 0, 0], "radius": 1, "colour": [1, 1, 1]});
    let (path, message) = error(&set(base(), "/objects/0", sphere));
    assert_eq!(path, "objects[0].colour");
    assert_eq!(
        message,
        "unknown field `colour` (did you mean `color`?); a sphere has kind, color, center, radius"
    );
    // Other objects of the format: their own fields, and the near miss.
    let (path, message) = error(&set(base(), "/camera/fov", json!(60)));
    assert_eq!(path, "camera.fov");
    assert!(
        message
            .starts_with("unknown field `fov` (did you mean `fov_y_deg`?); the camera has eye, "),
        "{message}"
    );
    let (_, message) = error(&set(base(), "/mirrors/0/reflectanse", json!([1, 1, 1])));
    assert!(
        message
            .starts_with("unknown field `reflectanse` (did you mean `reflectance`?); a mirror has"),
        "{message}"
    );
    // Nothing near: no guess, just the fields.
    let (_, message) = error(&set(base(), "/objects/0/shininess", json!(1)));
    assert_eq!(
        message,
        "unknown field `shininess`; a box has kind, color, center, half_extents"
    );
    // A field of another kind (checked after parsing) gets the guess too.
    let (path, message) = error(&set(base(), "/objects/0/centre", json!([0, 0, 0])));
    assert_eq!(path, "objects[0].centre");
    assert!(message.contains("(did you mean `center`?)"), "{message}");
    let (path, message) = error(&set(base(), "/objects/0/radius", json!(1)));
    assert_eq!(path, "objects[0].radius");
    assert_eq!(
        message,
        "is not a field of a box (a box has kind, color, center, half_extents)"
    );
}

#[test]
fn type_errors_use_the_format_words() {
    let cases = [
        (
            "/objects/0/half_extents",
            json!([1, 1]),
            "objects[0].half_extents",
            "expected an array of 3 numbers, got an array of 2",
        ),
        (
            "/objects/0/half_extents",
            json!("big"),
            "objects[0].half_extents",
            "expected an array of 3 numbers, got the string \"big\"",
        ),
        (
            "/objects/0/color",
            json!([1, 0, 0, 1]),
            "objects[0].color",
            "expected an array of 3 numbers, got a longer array",
        ),
        (
            "/camera/eye",
            json!([0, "a", 0]),
            "camera.eye[1]",
            "expected a number, got the string \"a\"",
        ),
        (
            "/camera/fov_y_deg",
            json!([60]),
            "camera.fov_y_deg",
            "expected a number, got an array",
        ),
        (
            "/camera/width",
            json!(-8),
            "camera.width",
            "expected a whole number, got the number -8",
        ),
        (
            "/max_bounces",
            json!(1.5),
            "max_bounces",
            "expected a whole number, got the number 1.5",
        ),
        (
            "/mirrors",
            json!({"vertices": 3}),
            "mirrors",
            "expected an array of mirrors, got an object",
        ),
        (
            "/mirrors/0/vertices",
            json!(3),
            "mirrors[0].vertices",
            "expected an array of 3 to 16 vertices, each an array of 3 numbers, got the number 3",
        ),
        (
            "/mirrors/0/vertices/1",
            json!([2, 0]),
            "mirrors[0].vertices[1]",
            "expected an array of 3 numbers (a vertex), got an array of 2",
        ),
        (
            "/mirrors/0/vertices/1/2",
            json!("a"),
            "mirrors[0].vertices[1][2]",
            "expected a number, got the string \"a\"",
        ),
        (
            "/objects/0/kind",
            json!(3),
            "objects[0].kind",
            "expected \"box\", \"sphere\", \"mesh\", \"sphere_mirror\" or \"water\"",
        ),
        (
            "/mirrors/0/reflectance",
            json!(true),
            "mirrors[0].reflectance",
            "expected an array of 3 numbers, got true",
        ),
        (
            "/objects/0/kind",
            json!("cube"),
            "objects[0].kind",
            "unknown kind \"cube\"; it is one of \"box\", \"sphere\", \"mesh\", \"sphere_mirror\", \"water\"",
        ),
        (
            "/objects/0/kind",
            json!("spheremirror"),
            "objects[0].kind",
            "unknown kind \"spheremirror\" (did you mean \"sphere_mirror\"?); it is one of \"box\", \
          \"sphere\", \"mesh\", \"sphere_mirror\", \"water\"",
        ),
        (
            "/shading",
            json!("phong"),
            "shading",
            "unknown value \"phong\"; it is one of \"unlit\", \"lambert\"",
        ),
    ];
    for (pointer, value, want_path, want) in cases {
        let (path, message) = error(&set(base(), pointer, value));
        assert_eq!(
            (path.as_str(), message.as_str()),
            (want_path, want),
            "{pointer}"
        );
    }
    // A sphere mirror's `concave` and a mesh's scale.
    let ball = json!({"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 1,
                      "reflectance": [1, 1, 1], "concave": 1});
    assert_eq!(
        error(&set(base(), "/objects/0", ball)),
        (
            "objects[0].concave".into(),
            "expected true or false, got the number 1".into()
        )
    );
    let mesh = json!({"kind": "mesh", "path": "x.obj", "color": [1, 1, 1],
                      "transform": {"scale": "x"}});
    assert_eq!(
        error(&set(base(), "/objects/0", mesh)),
        (
            "objects[0].transform.scale".into(),
            "expected a positive number or an array of 3 positive numbers".into()
        )
    );
    // serde's Rust names never reach the user.
    for pointer in [
        "/camera/near",
        "/camera/height",
        "/objects/0/center",
        "/mirrors/0/vertices",
    ] {
        let (_, message) = error(&set(base(), pointer, json!({"a": 1})));
        for rust in ["f32", "u32", "sequence", "struct", "map"] {
            assert!(!message.contains(rust), "{pointer}: {message}");
        }
    }
}

/// The wall mirror z = -3 of `base()` listed clockwise seen from the camera
/// (on +z) faces -z: the wall. The camera (z = 5) and the box (z in
/// [-0.5, 0.5]) lie on its back, so only its black back can show.
#[test]
fn a_clockwise_mirror_facing_nothing_warns() {
    let clockwise = json!([[-2, 0, -3], [-2, 2, -3], [2, 2, -3], [2, 0, -3]]);
    let scene = load(&set(base(), "/mirrors/0/vertices", clockwise)).expect("still valid");
    let warnings = scene.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0].path, "mirrors[0]");
    let text = warnings[0].to_string();
    assert!(text.starts_with("x.json: mirrors[0]: "), "{text}");
    assert!(text.contains("reverse order"), "{text}");
    // The same mirror listed counter-clockwise faces the camera: no warning.
    assert!(load(&base()).unwrap().warnings().is_empty());
    // A rectangle whose normal points into the wall: the same warning.
    let into_wall = json!({"center": [0, 1, -3], "normal": [0, 0, -1], "up": [0, 1, 0],
                           "half_size": [2, 1], "reflectance": [1, 1, 1]});
    let scene = load(&set(base(), "/mirrors/0", into_wall)).unwrap();
    assert_eq!(scene.warnings().len(), 1);
}

/// Facing away from the camera is not enough: a mirror that faces another
/// mirror (through which the camera may see it) can show something, and is
/// left alone. An object in front of it is not enough to silence it:
/// nothing continues from an object, so the mirror's front stays unseen
/// (as with the wall or floor slab every mirror of the example scenes is
/// fixed to).
#[test]
fn a_mirror_facing_something_does_not_warn() {
    let clockwise = json!([[-2, 0, -3], [-2, 2, -3], [2, 2, -3], [2, 0, -3]]);
    let facing_wall = set(base(), "/mirrors/0/vertices", clockwise);
    // A ball and a wall slab behind the wall mirror (z < -3) are in front
    // of it: it still warns.
    let ball = json!({"kind": "sphere", "center": [0, 1, -4], "radius": 0.5, "color": [0, 1, 0]});
    let slab = json!({"kind": "box", "center": [0, 1, -3.1], "half_extents": [3, 2, 0.1],
                      "color": [0.5, 0.5, 0.5]});
    let mut v = facing_wall.clone();
    v["objects"].as_array_mut().unwrap().extend([ball, slab]);
    assert_eq!(load(&v).unwrap().warnings().len(), 1);
    // A second mirror beyond it, facing back (+z): the first can be seen in it.
    let beyond = json!({"center": [0, 1, -6], "normal": [0, 0, 1], "up": [0, 1, 0],
                        "half_size": [2, 1], "reflectance": [1, 1, 1]});
    let mut v = facing_wall;
    v["mirrors"].as_array_mut().unwrap().push(beyond);
    assert!(load(&v).unwrap().warnings().is_empty());
}

/// Every example scene is meant as written: no warnings.
#[test]
fn example_scenes_have_no_warnings() {
    let dir = speculum_test_kit::repo("scenes");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(scene.warnings().is_empty(), "{:?}", scene.warnings());
            count += 1;
        }
    }
    assert!(count >= 5, "{count} scenes");
}
