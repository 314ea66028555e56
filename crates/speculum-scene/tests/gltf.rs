//! glTF 2.0 mesh objects: node transforms worked by hand, `.gltf` / `.glb`
//! / data: URI giving the same mesh, the base colour, every validation
//! error (missing files, bad indices, other modes, truncated containers,
//! accessors past their buffers), the limits, byte flips that must never
//! panic, and the committed model against its generator script.
//!
//! The models here are built by hand: one triangle (0, 0, 0), (1, 0, 0),
//! (0, 1, 0), counter-clockwise seen from +z, as float VEC3 positions
//! (36 bytes; glTF requires their min and max) and u16 indices (6 bytes,
//! padded to 8) in one buffer.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use serde_json::{Value, json};
use speculum_scene::glam::Vec3;
use speculum_scene::limits::{Exceeded, FileKind, Found, Limit, Limits};
use speculum_scene::{MeshFile, RayStop, Scene, SceneErrorKind, Shape, Tracer};
use speculum_test_kit::{Need, repo, unavailable};

/// A glTF document and its one binary buffer.
#[derive(Clone)]
struct Model {
    doc: Value,
    bin: Vec<u8>,
}

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// One mesh "Tri" with one primitive, the triangle of the module docs,
/// placed by `nodes` (node 0 is the scene's root).
fn triangle_model(nodes: Value) -> Model {
    let mut bin = f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    bin.extend([0u16, 1, 2].iter().flat_map(|i| i.to_le_bytes()));
    bin.extend([0, 0]);
    let doc = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": nodes,
        "meshes": [{"name": "Tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6}
        ],
        "buffers": [{"byteLength": 44}]
    });
    Model { doc, bin }
}

fn plain_triangle() -> Model {
    triangle_model(json!([{"mesh": 0}]))
}

/// Standard base64 with padding (RFC 4648), for data: URIs.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for group in bytes.chunks(3) {
        let b = [
            group[0],
            *group.get(1).unwrap_or(&0),
            *group.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= group.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

impl Model {
    /// Writes `name.gltf` and, as its buffer `uri`, `name.bin` beside it.
    fn write_gltf(&self, dir: &Path, name: &str) -> PathBuf {
        let mut doc = self.doc.clone();
        doc["buffers"][0]["uri"] = json!(format!("{name}.bin"));
        std::fs::write(dir.join(format!("{name}.bin")), &self.bin).unwrap();
        self.write_doc(dir, name, &doc)
    }

    /// Writes `name.gltf` with the buffer in a data: URI.
    fn write_data_uri(&self, dir: &Path, name: &str) -> PathBuf {
        let mut doc = self.doc.clone();
        doc["buffers"][0]["uri"] = json!(format!(
            "data:application/octet-stream;base64,{}",
            base64(&self.bin)
        ));
        self.write_doc(dir, name, &doc)
    }

    fn write_doc(&self, dir: &Path, name: &str, doc: &Value) -> PathBuf {
        let path = dir.join(format!("{name}.gltf"));
        std::fs::write(&path, serde_json::to_vec_pretty(doc).unwrap()).unwrap();
        path
    }

    /// The `.glb` bytes: 12-byte header, JSON chunk, BIN chunk (glTF 2.0, 4.4).
    fn glb(&self) -> Vec<u8> {
        let mut json = serde_json::to_vec(&self.doc).unwrap();
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = b"glTF".to_vec();
        out.extend(2u32.to_le_bytes());
        out.extend((total as u32).to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(b"JSON");
        out.extend(json);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(b"BIN\0");
        out.extend(bin);
        out
    }

    fn write_glb(&self, dir: &Path, name: &str) -> PathBuf {
        let path = dir.join(format!("{name}.glb"));
        std::fs::write(&path, self.glb()).unwrap();
        path
    }
}

/// A scene in `dir` whose one object is `object` (a JSON object), seen by a
/// camera at (0, 0, 4) looking down -z (fov 90, 8 x 8), lit from +z.
fn scene_of(dir: &Path, object: &str) -> PathBuf {
    let text = format!(
        r#"{{"camera": {{"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                       "fov_y_deg": 90, "near": 0.1, "far": 50, "width": 8, "height": 8}},
            "background": [0, 0, 0], "max_bounces": 0, "shading": "lambert",
            "light": {{"direction_to_light": [0, 0, 1], "ambient": 0.5}},
            "objects": [{object}]}}"#
    );
    let path = dir.join("scene.json");
    std::fs::write(&path, text).unwrap();
    path
}

/// A glTF mesh object at `model` (no colour, no transform).
fn gltf_object(model: &Path) -> String {
    format!(
        r#"{{"kind": "mesh", "path": {}}}"#,
        json!(model.to_str().unwrap())
    )
}

fn load(model: &Path) -> Result<Scene, speculum_scene::SceneError> {
    let dir = model.parent().unwrap();
    Scene::load(scene_of(dir, &gltf_object(model)))
}

fn mesh_of(scene: &Scene) -> &MeshFile {
    match &scene.objects[0].shape {
        Shape::Mesh(mesh) => mesh,
        other => panic!("not a mesh: {other:?}"),
    }
}

fn load_mesh(model: &Path) -> MeshFile {
    mesh_of(&load(model).unwrap_or_else(|e| panic!("{e}"))).clone()
}

/// The message of a load that must fail.
fn error(model: &Path) -> String {
    load(model).expect_err("the load must fail").to_string()
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn node_matrix_trs_and_the_object_transform_compose_as_worked_by_hand() {
    // Node 0: matrix, a translation by (0, 0, -3) (column-major: the last
    // column is the translation). Node 1, its child: translation (1, 2, 3),
    // rotation 90 degrees about +z (quaternion (0, 0, sin 45, cos 45)),
    // scale 2. The object's transform adds (0, 1, 0).
    //   scale 2:       (0,0,0) (2,0,0) (0,2,0)
    //   Rz(90):        (x, y) -> (-y, x): (0,0,0) (0,2,0) (-2,0,0)
    //   + (1, 2, 3):   (1,2,3) (1,4,3) (-1,2,3)
    //   + (0, 0, -3):  (1,2,0) (1,4,0) (-1,2,0)
    //   + (0, 1, 0):   (1,3,0) (1,5,0) (-1,3,0)
    // normal: (b - a) x (c - a) = (0,2,0) x (-2,0,0) = (0, 0, 4) -> +z.
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let model = triangle_model(json!([
        {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -3, 1], "children": [1]},
        {"mesh": 0, "translation": [1, 2, 3], "rotation": [0, 0, s, s], "scale": [2, 2, 2]}
    ]));
    let dir = tempfile::tempdir().unwrap();
    let path = model.write_gltf(dir.path(), "m");
    let object = r#"{"kind": "mesh", "path": "m.gltf", "transform": {"translation": [0, 1, 0]}}"#;
    let scene = Scene::load(scene_of(dir.path(), object)).unwrap();
    let mesh = mesh_of(&scene);
    assert_eq!(mesh.file, path);
    assert_eq!(mesh.triangles.len(), 1);
    let t = mesh.triangles[0];
    let want = [
        Vec3::new(1.0, 3.0, 0.0),
        Vec3::new(1.0, 5.0, 0.0),
        Vec3::new(-1.0, 3.0, 0.0),
    ];
    for (got, want) in t.vertices.iter().zip(want) {
        assert!(close(*got, want), "{got} != {want}");
    }
    assert!(close(t.normal, Vec3::Z), "{}", t.normal);
    assert!(close(mesh.bounds_min, Vec3::new(-1.0, 3.0, 0.0)));
    assert!(close(mesh.bounds_max, Vec3::new(1.0, 5.0, 0.0)));
}

#[test]
fn a_mirroring_node_flips_the_winding_so_the_normal_stays_outward() {
    // scale (-1, 1, 1): (0,0,0) (-1,0,0) (0,1,0). As listed, (b - a) x (c - a)
    // = (-1,0,0) x (0,1,0) = (0, 0, -1); glTF says a negative determinant
    // turns the front to clockwise, so the front still faces +z: the loader
    // keeps (a, c, b), whose normal is +z. The object's scale 2 then gives
    // (0,0,0) (0,2,0) (-2,0,0).
    let model = triangle_model(json!([{"mesh": 0, "scale": [-1, 1, 1]}]));
    let dir = tempfile::tempdir().unwrap();
    model.write_gltf(dir.path(), "m");
    let object = r#"{"kind": "mesh", "path": "m.gltf", "transform": {"scale": 2}}"#;
    let scene = Scene::load(scene_of(dir.path(), object)).unwrap();
    let t = mesh_of(&scene).triangles[0];
    assert_eq!(
        t.vertices,
        [
            Vec3::ZERO,
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(-2.0, 0.0, 0.0)
        ]
    );
    assert_eq!(t.normal, Vec3::Z);
    // Seen from (0, 0, 4) with the light at +z: N.L = 1, so the full colour
    // (white, the default material), not the ambient 0.5 a -z normal gives.
    // Pixel (3, 3) looks along (-0.125, 0.125, -1) (fov 90, 8 px): it meets
    // z = 0 at (-0.5, 0.5), inside the triangle x <= 0, y >= 0, y - x <= 2.
    let hit = Tracer::new(&scene).trace_pixel(3, 3);
    assert_eq!(hit.stop, RayStop::Object(0));
    assert!(close(hit.color, Vec3::ONE), "{}", hit.color);
}

#[test]
fn gltf_glb_and_data_uri_give_the_same_mesh() {
    let model = triangle_model(json!([{"mesh": 0, "translation": [0.5, 0, 0]}]));
    let dir = tempfile::tempdir().unwrap();
    let a = load_mesh(&model.write_gltf(dir.path(), "a"));
    let b = load_mesh(&model.write_glb(dir.path(), "b"));
    let c = load_mesh(&model.write_data_uri(dir.path(), "c"));
    assert_eq!(a.triangles, b.triangles);
    assert_eq!(a.triangles, c.triangles);
    assert_eq!(
        a.triangles[0].vertices,
        [
            Vec3::new(0.5, 0.0, 0.0),
            Vec3::new(1.5, 0.0, 0.0),
            Vec3::new(0.5, 1.0, 0.0)
        ]
    );
}

#[test]
fn non_indexed_primitives_take_the_vertices_in_threes() {
    // Six vertices, no indices: two triangles (0, 1, 2) and (3, 4, 5).
    let mut model = plain_triangle();
    model.bin = f32_bytes(&[
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0, 1.0, 1.0,
    ]);
    model.doc["meshes"][0]["primitives"][0]
        .as_object_mut()
        .unwrap()
        .remove("indices");
    model.doc["accessors"][0]["count"] = json!(6);
    model.doc["accessors"][0]["max"] = json!([1, 1, 1]);
    model.doc["bufferViews"][0]["byteLength"] = json!(72);
    model.doc["buffers"][0]["byteLength"] = json!(72);
    let dir = tempfile::tempdir().unwrap();
    let mesh = load_mesh(&model.write_gltf(dir.path(), "m"));
    assert_eq!(mesh.triangles.len(), 2);
    assert_eq!(mesh.triangles[1].vertices[0], Vec3::new(0.0, 0.0, 1.0));
}

/// The committed model (scripts/make-gltf-model.py) in its two forms.
fn statue(ext: &str) -> PathBuf {
    repo(&format!("scenes/models/statue.{ext}"))
}

#[test]
fn the_committed_statue_loads_the_same_from_gltf_and_glb() {
    let a = Scene::load(scene_of(
        tempfile::tempdir().unwrap().path(),
        &gltf_object(&statue("gltf")),
    ))
    .unwrap();
    let b = Scene::load(scene_of(
        tempfile::tempdir().unwrap().path(),
        &gltf_object(&statue("glb")),
    ))
    .unwrap();
    let (ma, mb) = (mesh_of(&a), mesh_of(&b));
    assert_eq!(ma.triangles, mb.triangles);
    // By the script's docs: a cube (12), a column of 8 sides (8 x 4 = 32)
    // and an octahedron (8).
    assert_eq!(ma.triangles.len(), 12 + 32 + 8);
    // Bounds: the pedestal, a unit cube scaled (0.9, 0.4, 0.9) and lifted
    // 0.2, spans x, z in [-0.45, 0.45], y in [0, 0.4] (the column's radius
    // 0.28 stays inside it, whatever the rotation); the head's top is
    // 0.4 + 1.08 + 0.2 = 1.68 (a rotation about y keeps it on the axis).
    assert!(
        close(ma.bounds_min, Vec3::new(-0.45, 0.0, -0.45)),
        "{}",
        ma.bounds_min
    );
    assert!(
        close(ma.bounds_max, Vec3::new(0.45, 1.68, 0.45)),
        "{}",
        ma.bounds_max
    );
    // The colour of the first primitive (the pedestal's "Stone").
    assert_eq!(a.objects[0].color, Vec3::new(0.82, 0.78, 0.7));
    // Outward winding, checked by the enclosed volume: for closed surfaces
    // sum dot(a, b x c) / 6 is the volume, positive only if every part is
    // wound counter-clockwise seen from outside (a part turned inside out
    // subtracts its volume). By hand, from the script's dimensions:
    //   pedestal  0.9 * 0.4 * 0.9                                = 0.324
    //   column    octagonal frustum, circumradii 0.28 and 0.2, height 0.9;
    //             a regular octagon of circumradius r has area 2 sqrt(2) r^2:
    //             h / 3 (A0 + A1 + sqrt(A0 A1)) = 0.3 * 2 sqrt(2) * (0.0784 + 0.04 + 0.056)
    //                                                           = 0.147983
    //   head      octahedron of radius 0.2: 4/3 r^3              = 0.010667
    let volume: f64 = ma
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.vertices.map(|v| v.as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    let want = 0.324 + 0.3 * 2.0 * 2f64.sqrt() * (0.0784 + 0.04 + 0.056) + 4.0 / 3.0 * 0.008;
    assert!((volume - want).abs() < 1e-5, "{volume} != {want}");
}

#[test]
fn the_base_colour_is_the_first_primitives_unless_the_scene_gives_one() {
    // Two primitives on the same triangle data: materials 1 then 0.
    let mut model = plain_triangle();
    let primitive = model.doc["meshes"][0]["primitives"][0].clone();
    model.doc["meshes"][0]["primitives"] = json!([primitive, primitive]);
    model.doc["meshes"][0]["primitives"][0]["material"] = json!(1);
    model.doc["meshes"][0]["primitives"][1]["material"] = json!(0);
    model.doc["materials"] = json!([
        {"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.1, 0.1, 1]}},
        {"pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 0.75, 0.5]}}
    ]);
    let dir = tempfile::tempdir().unwrap();
    let path = model.write_gltf(dir.path(), "m");
    let scene = load(&path).unwrap();
    assert_eq!(scene.objects[0].color, Vec3::new(0.25, 0.5, 0.75));
    assert_eq!(mesh_of(&scene).triangles.len(), 2);
    let object = r#"{"kind": "mesh", "path": "m.gltf", "color": [0, 1, 0]}"#;
    let scene = Scene::load(scene_of(dir.path(), object)).unwrap();
    assert_eq!(scene.objects[0].color, Vec3::Y);
    // Without a material, the default material's factor: white.
    let dir = tempfile::tempdir().unwrap();
    let scene = load(&plain_triangle().write_gltf(dir.path(), "m")).unwrap();
    assert_eq!(scene.objects[0].color, Vec3::ONE);
    // A factor out of [0, 1] is an error that names the material.
    model.doc["materials"][1]["name"] = json!("Hot");
    model.doc["materials"][1]["pbrMetallicRoughness"]["baseColorFactor"] = json!([2, 0, 0, 1]);
    let err = error(&model.write_gltf(dir.path(), "m"));
    assert!(
        err.ends_with(
            "m.gltf: material 1 (\"Hot\"): the base colour factor's red, green and blue must be \
             in [0, 1], got [2, 0, 0]"
        ),
        "{err}"
    );
}

#[test]
fn an_obj_mesh_still_needs_a_colour() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("t.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let scene = scene_of(dir.path(), r#"{"kind": "mesh", "path": "t.obj"}"#);
    let err = Scene::load(&scene).unwrap_err().to_string();
    assert!(
        err.ends_with("objects[0]: a mesh needs the field `color`"),
        "{err}"
    );
}

#[test]
fn missing_files_name_the_file_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let err = error(&dir.path().join("gone.glb"));
    assert!(
        err.contains(": objects[0].path: cannot open mesh file "),
        "{err}"
    );
    assert!(err.contains("gone.glb"), "{err}");
    // A buffer file that is not there.
    let mut model = plain_triangle();
    model.doc["buffers"][0]["uri"] = json!("parts/gone.bin");
    let path = model.write_doc(dir.path(), "m", &model.doc.clone());
    let err = error(&path);
    let want = format!(
        "objects[0].path: {}: buffer 0: cannot open {}: ",
        path.display(),
        dir.path().join("parts/gone.bin").display()
    );
    assert!(err.contains(&want), "{err}\nwant {want}");
}

#[test]
fn a_bad_index_names_the_primitive() {
    let mut model = plain_triangle();
    model.bin[40..42].copy_from_slice(&7u16.to_le_bytes());
    let dir = tempfile::tempdir().unwrap();
    let err = error(&model.write_gltf(dir.path(), "m"));
    assert!(
        err.ends_with(
            "m.gltf: mesh 0 (\"Tri\") primitive 0: index 7 (element 2 of accessor 1) is out of \
             range: POSITION has 3 vertices"
        ),
        "{err}"
    );
}

#[test]
fn other_modes_than_triangles_are_refused_naming_mesh_and_primitive() {
    let mut model = plain_triangle();
    let mut lines = model.doc["meshes"][0]["primitives"][0].clone();
    lines["mode"] = json!(1);
    model.doc["meshes"][0]["primitives"]
        .as_array_mut()
        .unwrap()
        .push(lines);
    let dir = tempfile::tempdir().unwrap();
    let path = model.write_gltf(dir.path(), "m");
    let err = error(&path);
    assert_eq!(
        err,
        format!(
            "{}: objects[0].path: {}: mesh 0 (\"Tri\") primitive 1: mode LINES, only TRIANGLES \
             is supported",
            dir.path().join("scene.json").display(),
            path.display()
        )
    );
    for (mode, name) in [(0, "POINTS"), (5, "TRIANGLE_STRIP"), (6, "TRIANGLE_FAN")] {
        model.doc["meshes"][0]["primitives"][1]["mode"] = json!(mode);
        model.doc["meshes"][0]
            .as_object_mut()
            .unwrap()
            .remove("name");
        let err = error(&model.write_gltf(dir.path(), "m"));
        assert!(
            err.ends_with(&format!(
                "m.gltf: mesh 0 primitive 1: mode {name}, only TRIANGLES is supported"
            )),
            "{err}"
        );
    }
}

#[test]
fn a_truncated_glb_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = plain_triangle().glb();
    let path = dir.path().join("cut.glb");
    std::fs::write(&path, &bytes[..bytes.len() - 10]).unwrap();
    let err = error(&path);
    assert!(
        err.ends_with(&format!(
            "cut.glb: truncated: the .glb header gives a length of {} bytes, the file has {}",
            bytes.len(),
            bytes.len() - 10
        )),
        "{err}"
    );
    // Cut inside the 12-byte header.
    std::fs::write(&path, &bytes[..7]).unwrap();
    assert!(error(&path).contains("ends in its 12-byte header"));
    // A header that agrees with the cut length, and a BIN chunk cut short.
    let mut cut = bytes[..bytes.len() - 4].to_vec();
    let n = cut.len() as u32;
    cut[8..12].copy_from_slice(&n.to_le_bytes());
    std::fs::write(&path, &cut).unwrap();
    let err = error(&path);
    assert!(err.contains("truncated: the chunk at byte"), "{err}");
}

/// A change to the one-triangle model.
type Edit = fn(&mut Model);

/// The error of loading the one-triangle model after `edit`, written as
/// `m.gltf` + `m.bin`.
fn error_after(edit: Edit) -> String {
    let mut model = plain_triangle();
    edit(&mut model);
    let dir = tempfile::tempdir().unwrap();
    error(&model.write_gltf(dir.path(), "m"))
}

#[test]
fn accessors_and_views_past_their_buffers_are_refused() {
    let cases: [(Edit, &str); 4] = [
        // Three VEC3 of 12 bytes need 36 bytes; the view gives 24.
        (
            |m| m.doc["bufferViews"][0]["byteLength"] = json!(24),
            "m.gltf: mesh 0 (\"Tri\") primitive 0: POSITION (accessor 0): its 3 elements of 12 \
             bytes (stride 12, from byte 0) do not fit in buffer view 0 of 24 bytes",
        ),
        // The indices' view reaches past the buffer's 44 bytes.
        (
            |m| m.doc["bufferViews"][1]["byteOffset"] = json!(40),
            "the indices (accessor 1): buffer view 1 (bytes 40 to 46 of buffer 0) does not fit \
             in the buffer's 44 bytes",
        ),
        // The buffer file is shorter than its byteLength.
        (
            |m| m.bin.truncate(30),
            "m.bin has 30 bytes, fewer than the buffer's byteLength of 44",
        ),
        // A count that is not a multiple of 3.
        (
            |m| m.doc["accessors"][1]["count"] = json!(2),
            "primitive 0: has 2 indices, not a multiple of 3 (TRIANGLES takes them in threes)",
        ),
    ];
    for (edit, want) in cases {
        let err = error_after(edit);
        assert!(err.ends_with(want), "{err}\nwant the end {want}");
    }
    let err = error_after(|m| m.bin.truncate(30));
    assert!(err.contains("m.gltf: buffer 0: the file "), "{err}");
    // An accessor index that does not exist: the gltf crate's validation
    // (which for POSITION would index out of bounds and panic; the loader
    // checks first: found by byte_flips_in_a_glb_never_panic).
    let err = error_after(|m| {
        m.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(9);
    });
    assert!(
        err.contains("cannot parse mesh file") && err.contains("as glTF: meshes[0].primitives[0]"),
        "{err}"
    );
}

#[test]
fn uris_that_are_not_relative_files_or_data_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for uri in [
        "https://example.com/m.bin",
        "file:///tmp/m.bin",
        "/tmp/m.bin",
    ] {
        let mut model = plain_triangle();
        model.doc["buffers"][0]["uri"] = json!(uri);
        let err = error(&model.write_doc(dir.path(), "m", &model.doc.clone()));
        assert!(
            err.ends_with(&format!(
                "m.gltf: buffer 0: the uri {uri:?} is not a data: URI or a path relative to the \
                 model (only files beside the model are read; nothing is downloaded)"
            )),
            "{err}"
        );
    }
}

#[test]
fn scenes_and_nodes_that_place_nothing_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mut model = plain_triangle();
    let doc = model.doc.as_object_mut().unwrap();
    doc.remove("scene");
    doc.remove("scenes");
    let err = error(&model.write_gltf(dir.path(), "m"));
    assert!(err.ends_with("m.gltf: the model has no scenes, so no node places a mesh (glTF shows meshes through a scene's nodes)"), "{err}");
    // Without "scene", scene 0 is shown; a node that is its own child.
    let mut model = triangle_model(json!([{"mesh": 0, "children": [0]}]));
    model.doc.as_object_mut().unwrap().remove("scene");
    let err = error(&model.write_gltf(dir.path(), "m"));
    assert!(
        err.contains("node 0 is reached twice from scene 0"),
        "{err}"
    );
    // A scene of nodes without meshes.
    let model = triangle_model(json!([{"name": "empty"}]));
    let err = error(&model.write_gltf(dir.path(), "m"));
    assert!(
        err.ends_with("m.gltf: scene 0 has no mesh primitives"),
        "{err}"
    );
}

/// `(field path, file, what was exceeded)` of a limit refusal.
fn refusal(scene: &Path, limits: &Limits) -> (String, PathBuf, Exceeded) {
    let err = Scene::load_with_limits(scene, limits).unwrap_err();
    match err.kind {
        SceneErrorKind::Limit {
            path,
            file,
            exceeded,
        } => (path, file.unwrap(), exceeded),
        other => panic!("not a limit refusal: {other:?}"),
    }
}

/// That `scene` is refused within `limits` at `objects[0].path`, naming
/// `file`, with `limit`, its value `allowed` and `found`.
fn assert_refused(
    scene: &Path,
    limits: &Limits,
    file: &Path,
    limit: Limit,
    allowed: u64,
    found: u64,
) {
    let (field, refused, exceeded) = refusal(scene, limits);
    assert_eq!(
        (field.as_str(), refused.as_path()),
        ("objects[0].path", file)
    );
    let found = Found::Exactly(found);
    assert_eq!(
        exceeded,
        Exceeded {
            limit,
            allowed,
            found
        }
    );
}

#[test]
fn triangles_are_counted_against_the_limits_before_a_buffer_is_read() {
    // Two primitives of one triangle: 2 triangles; the buffer file is not
    // there, so the refusal must come before it is opened.
    let mut model = plain_triangle();
    let primitive = model.doc["meshes"][0]["primitives"][0].clone();
    model.doc["meshes"][0]["primitives"] = json!([primitive, primitive]);
    model.doc["buffers"][0]["uri"] = json!("gone.bin");
    let dir = tempfile::tempdir().unwrap();
    let path = model.write_doc(dir.path(), "m", &model.doc.clone());
    let scene = scene_of(dir.path(), &gltf_object(&path));
    let limits = Limits {
        mesh_triangles: 1,
        ..Limits::DEFAULT
    };
    assert_refused(&scene, &limits, &path, Limit::MeshTriangles, 1, 2);
    // The same node placed twice (two nodes with the mesh) counts twice.
    let model = triangle_model(json!([{"children": [1, 2]}, {"mesh": 0}, {"mesh": 0}]));
    let path = model.write_gltf(dir.path(), "m");
    let scene = scene_of(dir.path(), &gltf_object(&path));
    let (_, _, exceeded) = refusal(&scene, &limits);
    assert_eq!(exceeded.found, Found::Exactly(2));
    // At the limit it loads.
    let limits = Limits {
        mesh_triangles: 2,
        ..Limits::DEFAULT
    };
    assert!(Scene::load_with_limits(&scene, &limits).is_ok());
}

#[test]
fn huge_buffers_are_refused_by_size_before_they_are_read() {
    let dir = tempfile::tempdir().unwrap();
    // A buffer file of 1 GiB (sparse: no disk is used), declaring 44 bytes:
    // refused by its size, the file named, before a byte of it is read.
    let model = plain_triangle();
    let path = model.write_gltf(dir.path(), "m");
    let bin = dir.path().join("m.bin");
    std::fs::File::options()
        .write(true)
        .open(&bin)
        .unwrap()
        .set_len(1 << 30)
        .unwrap();
    let scene = scene_of(dir.path(), &gltf_object(&path));
    let limits = Limits {
        mesh_file_bytes: 1 << 20,
        ..Limits::DEFAULT
    };
    let mesh_file = Limit::FileBytes(FileKind::Mesh);
    assert_refused(&scene, &limits, &bin, mesh_file, 1 << 20, 1 << 30);
    // A byteLength of 4 GiB: refused before the (missing) file is opened.
    let mut model = plain_triangle();
    model.doc["buffers"][0]["byteLength"] = json!(1u64 << 32);
    model.doc["buffers"][0]["uri"] = json!("gone.bin");
    let path = model.write_doc(dir.path(), "big", &model.doc.clone());
    let scene = scene_of(dir.path(), &gltf_object(&path));
    let (_, file, exceeded) = refusal(&scene, &Limits::DEFAULT);
    assert_eq!(file, path);
    let model_bytes = std::fs::metadata(&path).unwrap().len();
    assert_eq!(
        exceeded,
        Exceeded {
            limit: Limit::ModelBytes,
            allowed: Limits::DEFAULT.mesh_file_bytes,
            found: Found::Exactly(model_bytes + (1 << 32)),
        }
    );
    let err = Scene::load(&scene).unwrap_err().to_string();
    assert!(
        err.ends_with(&format!(
            "big.gltf: the model and its buffer files are {} bytes together, more than the \
             limit of 536870912 bytes for a mesh file",
            model_bytes + (1 << 32)
        )),
        "{err}"
    );
}

#[test]
fn a_json_of_many_objects_is_refused_before_it_is_parsed() {
    // 1000 nodes `{}` (a node without a mesh is valid): each `{` of the JSON
    // costs Limits::GLTF_OBJECT_BYTES (512) of the decoded bytes while it is
    // parsed. Counted here from the text written, independently.
    let mut nodes = vec![json!({"mesh": 0})];
    nodes.extend(std::iter::repeat_n(json!({}), 999));
    let model = triangle_model(Value::Array(nodes));
    let dir = tempfile::tempdir().unwrap();
    let path = model.write_gltf(dir.path(), "m");
    let braces = std::fs::read_to_string(&path).unwrap().matches('{').count() as u64;
    assert!(braces > 1000, "{braces}");
    let scene = scene_of(dir.path(), &gltf_object(&path));
    let limits = Limits {
        decoded_bytes: 512 * 1000,
        ..Limits::DEFAULT
    };
    let decoded = Limit::DecodedBytes;
    assert_refused(&scene, &limits, &path, decoded, 512 * 1000, 512 * braces);
    // With room for them (and the one triangle's 48 bytes) it loads.
    let limits = Limits {
        decoded_bytes: 512 * braces + 48,
        ..Limits::DEFAULT
    };
    assert!(Scene::load_with_limits(&scene, &limits).is_ok());
}

#[cfg(unix)]
#[test]
fn dev_zero_is_refused_as_a_glb_and_as_a_buffer() {
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("zero.glb");
    std::os::unix::fs::symlink("/dev/zero", &glb).unwrap();
    let err = error(&glb);
    assert!(
        err.ends_with(
            "zero.glb: it is a character device, not a regular file (only regular files are read)"
        ),
        "{err}"
    );
    // As a buffer, by a relative path up to the root.
    let up = "../".repeat(dir.path().components().count() - 1);
    let mut model = plain_triangle();
    model.doc["buffers"][0]["uri"] = json!(format!("{up}dev/zero"));
    let err = error(&model.write_doc(dir.path(), "m", &model.doc.clone()));
    assert!(
        err.ends_with(
            "dev/zero: it is a character device, not a regular file (only regular files are read)"
        ),
        "{err}"
    );
}

#[test]
fn every_cut_of_a_glb_is_an_error_not_a_panic() {
    let bytes = triangle_model(json!([{"mesh": 0}])).glb();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.glb");
    let scene = scene_of(dir.path(), &gltf_object(&path));
    for len in 0..bytes.len() {
        std::fs::write(&path, &bytes[..len]).unwrap();
        assert!(Scene::load(&scene).is_err(), "cut at {len}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// Random byte flips anywhere in a .glb (header, JSON, binary) load or
    /// give an error; none panics.
    #[test]
    fn byte_flips_in_a_glb_never_panic(
        flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6)
    ) {
        let mut bytes = triangle_model(json!([{"mesh": 0, "scale": [1, 2, 1]}])).glb();
        for (at, byte) in flips {
            let i = at.index(bytes.len());
            bytes[i] = byte;
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.glb");
        std::fs::write(&path, &bytes).unwrap();
        if let Ok(scene) = load(&path) {
            prop_assert!(mesh_of(&scene).triangles.iter().all(|t| t.normal.is_finite()));
        }
    }
}

#[test]
fn the_committed_model_is_what_the_script_writes() {
    let out = tempfile::tempdir().unwrap();
    let run = std::process::Command::new("python3")
        .arg(repo("scripts/make-gltf-model.py"))
        .arg("--out")
        .arg(out.path())
        .output();
    // CI installs python3 and requires it (.ci/run).
    let run = match run {
        Ok(run) => run,
        Err(e) => {
            let test = "the_committed_model_is_what_the_script_writes";
            return unavailable(Need::Python, test, format!("python3 does not run ({e})"));
        }
    };
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for name in ["statue.gltf", "statue.bin", "statue.glb"] {
        let fresh = std::fs::read(out.path().join(name)).unwrap();
        let committed = std::fs::read(repo("scenes/models").join(name)).unwrap();
        assert!(
            fresh == committed,
            "scenes/models/{name} differs from what scripts/make-gltf-model.py writes: run it \
             and commit the result"
        );
    }
}

#[test]
fn a_model_that_requires_an_extension_is_refused() {
    // Draco-compressed (or quantized, ...) data cannot be read without the
    // extension: the gltf crate, built with no extensions, refuses them all.
    let mut model = plain_triangle();
    model.doc["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
    model.doc["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    let dir = tempfile::tempdir().unwrap();
    let err = error(&model.write_gltf(dir.path(), "m"));
    assert!(
        err.contains("as glTF: extensionsRequired[0]")
            && err.contains("KHR_draco_mesh_compression"),
        "{err}"
    );
}
