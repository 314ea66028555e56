//! Every kind of bad input is rejected with a message that names the file
//! and the field's path.

use serde_json::{Value, json};
use speculum_scene::{Scene, SceneErrorKind};

/// A valid scene with one mirror of each form, as a JSON value to mutate.
fn valid() -> Value {
    json!({
        "camera": {"eye": [0, 2, 5], "target": [0, 0.3, 0], "up": [0, 1, 0],
                   "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 32, "height": 24},
        "background": [0.05, 0.05, 0.1],
        "max_bounces": 3,
        "shading": "lambert",
        "light": {"direction_to_light": [0.3, 1, 0.5], "ambient": 0.25},
        "objects": [
            {"kind": "box", "center": [0, 0.5, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 0, 0]},
            {"kind": "sphere", "center": [1.5, 0.6, 0], "radius": 0.6, "color": [0, 0.8, 0.2]}
        ],
        "mirrors": [
            {"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
             "half_size": [3, 3], "reflectance": [0.8, 0.8, 0.8]},
            {"vertices": [[-2, 0, -3], [2, 0, -3], [2, 2.5, -3], [-2, 2.5, -3]],
             "reflectance": [0.9, 0.9, 0.9]}
        ]
    })
}

/// Sets the value at a JSON pointer, adding the key if it is new (the parent must exist).
fn with(mut v: Value, pointer: &str, new: Value) -> Value {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    match v.pointer_mut(parent) {
        Some(Value::Object(map)) => {
            map.insert(key.to_owned(), new);
        }
        _ => {
            *v.pointer_mut(pointer)
                .unwrap_or_else(|| panic!("test bug: no {pointer}")) = new
        }
    }
    v
}

fn without(mut v: Value, pointer: &str) -> Value {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    v.pointer_mut(parent)
        .unwrap()
        .as_object_mut()
        .unwrap()
        .remove(key)
        .expect("test bug: key");
    v
}

fn error_of(v: &Value) -> String {
    match Scene::from_json_str(&v.to_string(), "scenes/x.json") {
        Ok(_) => panic!("accepted: {v}"),
        Err(e) => e.to_string(),
    }
}

#[track_caller]
fn rejects(v: Value, expected: &str) {
    let msg = error_of(&v);
    assert_eq!(msg, expected);
}

#[track_caller]
fn rejects_at(v: Value, path: &str) {
    let msg = error_of(&v);
    let prefix = format!("scenes/x.json: {path}: ");
    assert!(
        msg.starts_with(&prefix),
        "expected {prefix:?}..., got {msg:?}"
    );
}

#[test]
fn the_valid_scene_loads() {
    let s = Scene::from_json_str(&valid().to_string(), "scenes/x.json").unwrap();
    assert_eq!(s.mirrors.len(), 2);
    assert_eq!(s.objects.len(), 2);
}

#[test]
fn example_message_from_the_brief() {
    rejects(
        with(
            valid(),
            "/mirrors/1",
            json!({"center": [0, 0, 0], "normal": [0, 0, 1], "up": [0, 1, 0],
            "half_size": [0, 2], "reflectance": [1, 1, 1]}),
        ),
        "scenes/x.json: mirrors[1].half_size: must be positive, got [0, 2]",
    );
}

#[test]
fn json_syntax_errors_give_line_and_column() {
    let err =
        Scene::from_json_str("{\n  \"camera\": {\n    \"eye\": [0, 0 0]", "bad.json").unwrap_err();
    // Line 3 is `    "eye": [0, 0 0]`; the unexpected `0` is column 18, in camera.eye.
    assert_eq!(
        err.to_string(),
        "bad.json: camera.eye: line 3, column 18: expected `,` or `]`"
    );
    assert!(matches!(
        err.kind,
        SceneErrorKind::Syntax {
            line: 3,
            column: 18,
            ..
        }
    ));

    let eof = Scene::from_json_str("{\"camera\": ", "bad.json").unwrap_err();
    assert!(
        matches!(eof.kind, SceneErrorKind::Syntax { line: 1, .. }),
        "{eof}"
    );

    let trailing = Scene::from_json_str(&format!("{} x", valid()), "bad.json").unwrap_err();
    assert!(
        matches!(trailing.kind, SceneErrorKind::Syntax { .. }),
        "{trailing}"
    );
}

#[test]
fn missing_and_unknown_fields() {
    let msg = error_of(&without(valid(), "/camera/fov_y_deg"));
    assert!(
        msg.starts_with("scenes/x.json: camera: missing field `fov_y_deg` (line 1, column "),
        "{msg}"
    );

    let msg = error_of(&without(valid(), "/background"));
    assert!(
        msg.starts_with("scenes/x.json: missing field `background`"),
        "{msg}"
    );

    let msg = error_of(&with(valid(), "/camera/fov", json!(60)));
    assert!(
        msg.starts_with("scenes/x.json: camera.fov: unknown field `fov`"),
        "{msg}"
    );

    let msg = error_of(&with(valid(), "/mirrors/1/color", json!([1, 1, 1])));
    assert!(
        msg.starts_with("scenes/x.json: mirrors[1].color: unknown field `color`"),
        "{msg}"
    );

    rejects_at(with(valid(), "/extra", json!(1)), "extra");
    rejects_at(with(valid(), "/light/colour", json!(1)), "light.colour");

    // A field of another kind.
    rejects(
        with(valid(), "/objects/1/half_extents", json!([1, 1, 1])),
        "scenes/x.json: objects[1].half_extents: is not a field of a sphere (a sphere has kind, color, center, radius)",
    );
    rejects(
        without(valid(), "/objects/1/radius"),
        "scenes/x.json: objects[1]: a sphere needs the field `radius`",
    );
    rejects_at(
        with(valid(), "/objects/0/kind", json!("cone")),
        "objects[0].kind",
    );
    rejects(
        without(valid(), "/mirrors/0/up"),
        "scenes/x.json: mirrors[0]: a rectangle mirror needs the field `up` (or give `vertices` for a polygon mirror)",
    );
    rejects_at(
        with(valid(), "/mirrors/1/normal", json!([0, 0, 1])),
        "mirrors[1].normal",
    );
}

#[test]
fn wrong_types() {
    rejects_at(with(valid(), "/camera/width", json!(-3)), "camera.width");
    rejects_at(with(valid(), "/camera/width", json!(32.5)), "camera.width");
    rejects_at(with(valid(), "/camera/eye", json!([0, 1])), "camera.eye");
    rejects_at(
        with(valid(), "/objects/0/center/1", json!("up")),
        "objects[0].center[1]",
    );
    rejects_at(with(valid(), "/shading", json!("phong")), "shading");
    rejects_at(with(valid(), "/max_bounces", json!(-1)), "max_bounces");
}

#[test]
fn non_finite_numbers() {
    // 1e39 overflows f32 to infinity; 1e999 overflows f64 (serde_json refuses it).
    let text = valid()
        .to_string()
        .replace("\"radius\":0.6", "\"radius\":1e39");
    let err = Scene::from_json_str(&text, "scenes/x.json").unwrap_err();
    assert_eq!(
        err.to_string(),
        "scenes/x.json: objects[1].radius: must be a finite number, got inf"
    );

    let text = valid()
        .to_string()
        .replace("\"eye\":[0,2,5]", "\"eye\":[0,-1e39,5]");
    let err = Scene::from_json_str(&text, "scenes/x.json").unwrap_err();
    assert_eq!(
        err.to_string(),
        "scenes/x.json: camera.eye: must be finite numbers, got [0, -inf, 5]"
    );

    let text = valid()
        .to_string()
        .replace("\"half_size\":[3,3]", "\"half_size\":[3,1e999]");
    let err = Scene::from_json_str(&text, "scenes/x.json").unwrap_err();
    assert_eq!(err.path(), Some("mirrors[0].half_size[1]"), "{err}");
    assert!(
        err.to_string()
            .starts_with("scenes/x.json: mirrors[0].half_size[1]: line 1, column "),
        "{err}"
    );
    assert!(err.to_string().ends_with(": number out of range"), "{err}");

    let text = valid().to_string().replace("[-2,0,-3]", "[-2,0,-3e39]");
    let err = Scene::from_json_str(&text, "scenes/x.json").unwrap_err();
    assert_eq!(
        err.to_string(),
        "scenes/x.json: mirrors[1].vertices[0]: must be finite numbers, got [-2, 0, -inf]"
    );
}

#[test]
fn camera_rules() {
    rejects(
        with(valid(), "/camera/up", json!([0, 0, 0])),
        "scenes/x.json: camera.up: must not be zero, got [0, 0, 0]",
    );
    rejects_at(
        with(valid(), "/camera/target", json!([0, 2, 5])),
        "camera.target",
    );
    // eye (0, 0, 5), target (0, 0, 0): the view direction is -z.
    let v = with(
        with(valid(), "/camera/eye", json!([0, 0, 5])),
        "/camera/target",
        json!([0, 0, 0]),
    );
    rejects_at(with(v.clone(), "/camera/up", json!([0, 0, 3])), "camera.up");
    rejects_at(with(v, "/camera/up", json!([0, 0, -1])), "camera.up");
    for fov in [0.0, 180.0, -10.0, 200.0] {
        rejects_at(
            with(valid(), "/camera/fov_y_deg", json!(fov)),
            "camera.fov_y_deg",
        );
    }
    rejects(
        with(valid(), "/camera/near", json!(0)),
        "scenes/x.json: camera.near: must be positive, got 0",
    );
    rejects_at(with(valid(), "/camera/near", json!(-1)), "camera.near");
    rejects(
        with(valid(), "/camera/far", json!(0.1)),
        "scenes/x.json: camera.far: must be greater than camera.near = 0.1, got 0.1",
    );
    rejects_at(with(valid(), "/camera/far", json!(0.05)), "camera.far");
    rejects(
        with(valid(), "/camera/width", json!(0)),
        "scenes/x.json: camera.width: must be between 1 and 8192 pixels, got 0",
    );
    rejects_at(with(valid(), "/camera/height", json!(0)), "camera.height");
    rejects_at(
        with(valid(), "/camera/height", json!(100000)),
        "camera.height",
    );
}

#[test]
fn colour_light_and_bounce_rules() {
    rejects(
        with(valid(), "/background", json!([0, 1.5, 0])),
        "scenes/x.json: background: colour components must be in [0, 1], got [0, 1.5, 0]",
    );
    rejects_at(
        with(valid(), "/objects/0/color", json!([-0.1, 0, 0])),
        "objects[0].color",
    );
    rejects_at(
        with(valid(), "/mirrors/1/reflectance", json!([1, 1, 1.01])),
        "mirrors[1].reflectance",
    );
    rejects(
        with(valid(), "/light/ambient", json!(1.5)),
        "scenes/x.json: light.ambient: must be in [0, 1], got 1.5",
    );
    rejects_at(
        with(valid(), "/light/ambient", json!(-0.5)),
        "light.ambient",
    );
    rejects_at(
        with(valid(), "/light/direction_to_light", json!([0, 0, 0])),
        "light.direction_to_light",
    );
    rejects(
        without(valid(), "/light"),
        "scenes/x.json: light: is required with \"lambert\" shading",
    );
    // Unlit needs no light.
    let unlit = without(with(valid(), "/shading", json!("unlit")), "/light");
    assert!(Scene::from_json_str(&unlit.to_string(), "x.json").is_ok());
    rejects_at(with(valid(), "/max_bounces", json!(100000)), "max_bounces");
}

#[test]
fn object_size_rules() {
    rejects(
        with(valid(), "/objects/0/half_extents", json!([0.5, 0, 0.5])),
        "scenes/x.json: objects[0].half_extents: must be positive, got [0.5, 0, 0.5]",
    );
    rejects_at(
        with(valid(), "/objects/0/half_extents", json!([0.5, -1, 0.5])),
        "objects[0].half_extents",
    );
    rejects(
        with(valid(), "/objects/1/radius", json!(0)),
        "scenes/x.json: objects[1].radius: must be positive, got 0",
    );
    rejects_at(
        with(valid(), "/objects/1/radius", json!(-2)),
        "objects[1].radius",
    );
}

#[test]
fn rectangle_mirror_rules() {
    rejects(
        with(valid(), "/mirrors/0/normal", json!([0, 0, 0])),
        "scenes/x.json: mirrors[0].normal: must not be zero, got [0, 0, 0]",
    );
    rejects(
        with(valid(), "/mirrors/0/up", json!([0, -2, 0])),
        "scenes/x.json: mirrors[0].up: must not be parallel to the normal, got up [0, -2, 0] and normal [0, 1, 0]",
    );
    rejects_at(
        with(valid(), "/mirrors/0/up", json!([0, 0, 0])),
        "mirrors[0].up",
    );
    rejects_at(
        with(valid(), "/mirrors/0/half_size", json!([-1, 1])),
        "mirrors[0].half_size",
    );
    rejects(
        with(valid(), "/mirrors/1/center", json!([0, 0, 0])),
        "scenes/x.json: mirrors[1].center: a mirror is either a rectangle (center, normal, up, half_size) or a polygon (vertices), not both",
    );
}

#[test]
fn polygon_mirror_rules() {
    // Vertex 2 pushed inside the rectangle: the corner there turns clockwise.
    rejects_at(
        with(valid(), "/mirrors/1/vertices/2", json!([0, 0.5, -3])),
        "mirrors[1].vertices[2]",
    );
    // Vertex 2 lifted 0.5 off the plane z = -3 (the polygon's size is ~2.4).
    let msg = error_of(&with(
        valid(),
        "/mirrors/1/vertices/2",
        json!([2, 2.5, -2.5]),
    ));
    assert!(msg.contains("not planar"), "{msg}");
    // The plane of the polygon is fitted (Newell), so the blame may fall on any
    // vertex; the path always names one.
    assert!(
        msg.starts_with("scenes/x.json: mirrors[1].vertices["),
        "{msg}"
    );
    // Two vertices swapped: a bow tie, the winding is not consistent.
    let bow_tie = json!([[-2, 0, -3], [2, 0, -3], [-2, 2.5, -3], [2, 2.5, -3]]);
    let msg = error_of(&with(valid(), "/mirrors/1/vertices", bow_tie));
    assert!(
        msg.starts_with("scenes/x.json: mirrors[1].vertices"),
        "{msg}"
    );
    // Too few vertices, and all vertices on a line.
    rejects(
        with(
            valid(),
            "/mirrors/1/vertices",
            json!([[0, 0, 0], [1, 0, 0]]),
        ),
        "scenes/x.json: mirrors[1].vertices: a polygon needs at least 3 vertices, got 2",
    );
    rejects_at(
        with(
            valid(),
            "/mirrors/1/vertices",
            json!([[0, 0, 0], [1, 0, 0], [2, 0, 0]]),
        ),
        "mirrors[1].vertices",
    );
    // A vertex on the straight line between its neighbours changes nothing:
    // accepted (the core's check, docs/scene-format.md "Limits and tolerances").
    let s = Scene::from_json_str(
        &with(
            valid(),
            "/mirrors/1/vertices",
            json!([
                [-2, 0, -3],
                [0, 0, -3],
                [2, 0, -3],
                [2, 2.5, -3],
                [-2, 2.5, -3]
            ]),
        )
        .to_string(),
        "x.json",
    )
    .unwrap();
    assert_eq!(s.mirrors[1].normal, speculum_scene::glam::Vec3::Z);
    // A dent: vertex 2 pushed inside the edge from vertex 1 to vertex 3.
    rejects_at(
        with(
            valid(),
            "/mirrors/1/vertices",
            json!([
                [-2, 0, -3],
                [2, 0, -3],
                [1, 1.2, -3],
                [2, 2.5, -3],
                [-2, 2.5, -3]
            ]),
        ),
        "mirrors[1].vertices[2]",
    );
    // More vertices than the planner takes (a 17-gon, otherwise fine).
    let many: Vec<Value> = (0..17)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 17.0;
            json!([a.cos(), a.sin(), -3.0])
        })
        .collect();
    let msg = error_of(&with(valid(), "/mirrors/1/vertices", Value::from(many)));
    assert!(
        msg.starts_with("scenes/x.json: mirrors[1].vertices: "),
        "{msg}"
    );
    assert!(msg.contains("16"), "{msg}");
    // Clockwise seen from +z is fine: the mirror then faces -z.
    let cw = json!([[-2, 2.5, -3], [2, 2.5, -3], [2, 0, -3], [-2, 0, -3]]);
    let s = Scene::from_json_str(
        &with(valid(), "/mirrors/1/vertices", cw).to_string(),
        "x.json",
    )
    .unwrap();
    assert_eq!(s.mirrors[1].normal, speculum_scene::glam::Vec3::NEG_Z);
}

#[test]
fn missing_file_names_the_file() {
    let err = Scene::load("/nonexistent/dir/scene.json").unwrap_err();
    assert!(matches!(err.kind, SceneErrorKind::Io { .. }));
    assert!(
        err.to_string()
            .starts_with("/nonexistent/dir/scene.json: cannot read the scene: "),
        "{err}"
    );
}

/// Huge but finite vectors are not "zero": normalised in f64 (a squared
/// length near 9e76 overflows f32). An eye and target whose difference
/// overflows f32 are refused with a reason, since no f32 view exists.
#[test]
fn huge_vectors_are_not_reported_as_zero() {
    let s = Scene::from_json_str(
        &with(valid(), "/mirrors/0/normal", json!([0.0, 3e38, 0.0])).to_string(),
        "x.json",
    )
    .unwrap();
    assert_eq!(s.mirrors[0].normal, speculum_scene::glam::Vec3::Y);
    let far_target = with(valid(), "/camera/target", json!([0.0, 0.0, -3e38]));
    let msg = error_of(&with(far_target, "/camera/eye", json!([0.0, 0.0, 3e38])));
    assert!(
        msg.contains("camera.target") && msg.contains("too large"),
        "{msg}"
    );
}

/// `magnify`: a number, finite, at most the mirror's extent in size (the
/// 6 x 6 floor: 3 sqrt 2 = 4.2426...; the 4 x 2.5 wall: sqrt(4 + 1.5625) =
/// 2.3585...), on planar mirrors only.
#[test]
fn magnify_rules() {
    let ok = with(valid(), "/mirrors/0/magnify", json!(0.5));
    let s = Scene::from_json_str(&ok.to_string(), "scenes/x.json").unwrap();
    assert_eq!((s.mirrors[0].magnify, s.mirrors[1].magnify), (0.5, 0.0));
    let ok = with(valid(), "/mirrors/1/magnify", json!(-2.35));
    assert!(Scene::from_json_str(&ok.to_string(), "scenes/x.json").is_ok());

    rejects(
        with(valid(), "/mirrors/1/magnify", json!(2.4)),
        "scenes/x.json: mirrors[1].magnify: must be at most the mirror's extent (the largest \
         distance of a vertex from its centroid, 2.3584952) in size, got 2.4",
    );
    rejects_at(
        with(valid(), "/mirrors/0/magnify", json!(-4.3)),
        "mirrors[0].magnify",
    );
    let text = with(valid(), "/mirrors/0/magnify", json!(7))
        .to_string()
        .replace("\"magnify\":7", "\"magnify\":1e39");
    assert_eq!(
        Scene::from_json_str(&text, "scenes/x.json")
            .unwrap_err()
            .to_string(),
        "scenes/x.json: mirrors[0].magnify: must be a finite number, got inf"
    );
    let msg = error_of(&with(valid(), "/mirrors/0/magnify", json!("big")));
    assert!(
        msg.starts_with("scenes/x.json: mirrors[0].magnify: expected a number, got the string"),
        "{msg}"
    );
    // A sphere mirror cannot be magnified: the field belongs to `mirrors`.
    let mut v = valid();
    v["objects"][1] = json!({"kind": "sphere_mirror", "center": [1.5, 0.6, 0], "radius": 0.6,
                             "reflectance": [0.9, 0.9, 0.9], "magnify": 0.1});
    let msg = error_of(&v);
    assert!(
        msg.starts_with(
            "scenes/x.json: objects[1].magnify: unknown field `magnify` (`magnify` is a field \
             of planar mirrors, in `mirrors`); a sphere mirror has kind, center"
        ),
        "{msg}"
    );
}
