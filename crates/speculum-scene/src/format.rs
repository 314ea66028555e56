//! The serde types of the JSON scene format, version 1, exactly as written in
//! a file (see `shared/scene-format.md`).
//!
//! These types only describe the *syntax*: every number is still as written
//! and nothing is checked beyond JSON types. [`SceneDesc::resolve`] validates
//! a description and turns it into a [`Scene`](crate::Scene), the resolved
//! geometry every backend shares.
//!
//! Every struct has `#[serde(deny_unknown_fields)]`. Objects and mirrors are
//! flat structs with optional fields rather than serde enums, so that a wrong
//! or missing field inside them is reported with its full path
//! (`objects[2].radius`, `mirrors[1].half_size`): serde's tagged and untagged
//! enums buffer their content and lose the path.
//!
//! # Extension: meshes
//!
//! Besides `box` and `sphere`, an object may be a triangle mesh loaded from a
//! Wavefront OBJ file or a glTF 2.0 model (`.gltf` with its buffers, or
//! `.glb`; chosen by the file's extension):
//!
//! ```json
//! { "kind": "mesh", "path": "model.obj", "color": [0.8, 0.8, 0.8],
//!   "transform": { "translation": [0, 1, 0], "rotation_deg": [0, 90, 0], "scale": 0.5 } }
//! ```
//!
//! - `path` is resolved relative to the folder of the scene file (absolute
//!   paths are used as they are).
//! - `transform` is optional, and so is each of its fields:
//!   `translation` (default `[0, 0, 0]`), `rotation_deg` (default
//!   `[0, 0, 0]`), `scale` (a positive number or a positive `[sx, sy, sz]`,
//!   default `1`). A model-space point `p` goes to the world as
//!
//!   ```text
//!   world = translation + Rz(rz) * Ry(ry) * Rx(rx) * (scale * p)
//!   ```
//!
//!   i.e. scale first, then rotate about the world x axis, then y, then z
//!   (right-handed, counter-clockwise looking down the axis), then translate.
//! - Faces are triangulated (fans); the front of a face is the side from
//!   which its vertices run counter-clockwise, and its outward normal is the
//!   flat face normal `normalize((b - a) x (c - a))`. Normals, texture
//!   coordinates and materials in the file are ignored; triangles of zero
//!   area are dropped.
//! - glTF: every TRIANGLES primitive of the meshes that the default scene's
//!   nodes reach (scene 0 without a default), placed by the node transforms
//!   before `transform`; a node whose matrix mirrors (negative determinant)
//!   has its winding flipped, so normals stay outward. `color` may be left
//!   out: the base colour factor of the first primitive is used.
//!
//! # Extension: sphere mirrors and water
//!
//! Two more kinds in `objects` are not opaque objects but reflect or
//! refract (see `docs/scene-format.md` for their meaning); they have no
//! `color`:
//!
//! ```json
//! { "kind": "sphere_mirror", "center": [0, 1, 0], "radius": 1, "reflectance": [0.9, 0.9, 0.9],
//!   "concave": false }
//! { "kind": "water", "center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
//!   "half_size": [3, 3], "ior": 1.333, "transmittance": [0.8, 0.9, 1] }
//! ```
//!
//! `concave` is optional (default `false`); every other field is required.
//!
//! # Extension: magnifying mirrors
//!
//! A planar mirror may carry `"magnify": t` (a length, default 0): the
//! lecture's trick of moving the reflected scene by `t` along the normal,
//! towards the viewer for `t > 0`. A reflected ray starts at `p + t n`
//! instead of the hit `p` (`docs/scene-format.md`, `docs/math.md` section
//! 9); `|t|` is at most the mirror's extent.
//!
//! # Extension: glossy mirrors
//!
//! A planar mirror may carry `"roughness": r` in `[0, 1]` (default 0, a
//! perfect mirror): its reflection is the GGX microfacet lobe of
//! `alpha = r^2` (Fresnel 1, Smith `G1(l) G1(v)`), times `reflectance`
//! (`docs/scene-format.md`, "Glossy mirrors"; the math is the core's
//! `speculum::Ggx`). Sphere mirrors, water and portals have no roughness.

use serde::{Deserialize, Serialize};

/// A whole scene file, format version 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneDesc {
    /// The camera.
    pub camera: CameraDesc,
    /// Linear RGB colour of a ray that hits nothing.
    pub background: [f32; 3],
    /// How many mirror reflections a ray may make (0: mirrors show black).
    pub max_bounces: u32,
    /// How objects are shaded; `"unlit"` when left out.
    #[serde(default)]
    pub shading: ShadingDesc,
    /// The directional light; required with `"lambert"` shading only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub light: Option<LightDesc>,
    /// Opaque objects; empty when left out.
    #[serde(default)]
    pub objects: Vec<ObjectDesc>,
    /// One-sided planar mirrors; empty when left out.
    #[serde(default)]
    pub mirrors: Vec<MirrorDesc>,
    /// One-sided rectangular portals, each leading to another; empty when
    /// left out.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub portals: Vec<PortalDesc>,
}

/// The camera of a scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDesc {
    /// Position of the eye.
    pub eye: [f32; 3],
    /// The point the camera looks at.
    pub target: [f32; 3],
    /// Up hint: need not be orthogonal to the view direction, must not be parallel to it.
    pub up: [f32; 3],
    /// Vertical field of view in degrees, `0 < fov_y_deg < 180`.
    pub fov_y_deg: f32,
    /// View-space depth of the near clip plane, `0 < near < far`.
    pub near: f32,
    /// View-space depth of the far clip plane.
    pub far: f32,
    /// Image width in pixels, at least 1.
    pub width: u32,
    /// Image height in pixels, at least 1.
    pub height: u32,
}

/// `"unlit"` or `"lambert"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShadingDesc {
    /// An object shows its colour.
    #[default]
    Unlit,
    /// `color * (ambient + (1 - ambient) * max(0, dot(N, L)))`.
    Lambert,
}

/// The directional light of a scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDesc {
    /// Direction from a surface towards the light (any non-zero length).
    pub direction_to_light: [f32; 3],
    /// Ambient term in `[0, 1]`.
    pub ambient: f32,
}

/// The kind of an object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectKind {
    /// Axis-aligned box: `center`, `half_extents`.
    Box,
    /// Sphere: `center`, `radius`.
    Sphere,
    /// Triangle mesh from an OBJ or glTF file: `path`, optional `transform`
    /// (and `color`, required for OBJ).
    Mesh,
    /// Spherical mirror (`"sphere_mirror"`): `center`, `radius`,
    /// `reflectance`, optional `concave`. Not an opaque object: resolved
    /// into [`Scene::sphere_mirrors`](crate::Scene::sphere_mirrors).
    SphereMirror,
    /// Flat refracting rectangle (`"water"`): `center`, `normal`, `up`,
    /// `half_size`, `ior`, `transmittance`. Resolved into
    /// [`Scene::water`](crate::Scene::water).
    Water,
}

impl ObjectKind {
    /// The kind as the messages name it: `box`, `sphere`, `mesh`, `sphere
    /// mirror`, `water surface`.
    pub fn name(self) -> &'static str {
        match self {
            ObjectKind::Box => "box",
            ObjectKind::Sphere => "sphere",
            ObjectKind::Mesh => "mesh",
            ObjectKind::SphereMirror => "sphere mirror",
            ObjectKind::Water => "water surface",
        }
    }

    /// The fields an object of this kind may have, `kind` first.
    ///
    /// ```
    /// use speculum_scene::ObjectKind;
    /// assert_eq!(ObjectKind::Box.fields(), ["kind", "color", "center", "half_extents"]);
    /// ```
    pub fn fields(self) -> &'static [&'static str] {
        match self {
            ObjectKind::Box => &["kind", "color", "center", "half_extents"],
            ObjectKind::Sphere => &["kind", "color", "center", "radius"],
            ObjectKind::Mesh => &["kind", "color", "path", "transform"],
            ObjectKind::SphereMirror => &["kind", "center", "radius", "reflectance", "concave"],
            ObjectKind::Water => &[
                "kind",
                "center",
                "normal",
                "up",
                "half_size",
                "ior",
                "transmittance",
            ],
        }
    }
}

/// An opaque object as written: which fields are required depends on
/// [`kind`](Self::kind); a field that does not belong to the kind is an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectDesc {
    /// `"box"`, `"sphere"`, `"mesh"`, `"sphere_mirror"` or `"water"`.
    pub kind: ObjectKind,
    /// Box, sphere and OBJ mesh (required), glTF mesh (optional: the
    /// model's base colour when left out): linear RGB colour in `[0, 1]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<[f32; 3]>,
    /// Box, sphere, sphere mirror and water: the centre.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f32; 3]>,
    /// Box: half the size along x, y and z, each positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_extents: Option<[f32; 3]>,
    /// Sphere and sphere mirror: the radius, positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f32>,
    /// Mesh: the OBJ, `.gltf` or `.glb` file, relative to the scene file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Mesh: model-to-world transform; identity when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transform: Option<TransformDesc>,
    /// Sphere mirror: linear RGB reflectance in `[0, 1]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reflectance: Option<[f32; 3]>,
    /// Sphere mirror: `true` when it reflects from inside (the inside of
    /// the sphere is the mirror); `false` (a silvered ball) when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concave: Option<bool>,
    /// Water: the normal of the side with index 1 (any non-zero length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f32; 3]>,
    /// Water: the rectangle's up direction, made orthogonal to the normal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub up: Option<[f32; 3]>,
    /// Water: half the width and half the height of the rectangle, positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_size: Option<[f32; 2]>,
    /// Water: the index of refraction on the side opposite the normal,
    /// finite and positive (the side the normal points to has index 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ior: Option<f32>,
    /// Water: linear RGB factor in `[0, 1]` applied to what a refracted ray returns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transmittance: Option<[f32; 3]>,
}

/// A mesh's model-to-world transform (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformDesc {
    /// Translation, applied last; `[0, 0, 0]` when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub translation: Option<[f32; 3]>,
    /// Rotations in degrees about x, then y, then z; `[0, 0, 0]` when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_deg: Option<[f32; 3]>,
    /// Scale, applied first: one number or `[sx, sy, sz]`, positive; 1 when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<ScaleDesc>,
}

/// A uniform or per-axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ScaleDesc {
    /// The same factor on every axis.
    Uniform(f32),
    /// One factor per axis.
    PerAxis([f32; 3]),
}

/// A mirror as written: either the rectangle form (`center`, `normal`, `up`,
/// `half_size`) or the polygon form (`vertices`), never both.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MirrorDesc {
    /// Rectangle: the centre.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f32; 3]>,
    /// Rectangle: the normal of the reflecting side (any non-zero length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f32; 3]>,
    /// Rectangle: the up direction, made orthogonal to the normal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub up: Option<[f32; 3]>,
    /// Rectangle: half the width (along `right`) and half the height (along `up`), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_size: Option<[f32; 2]>,
    /// Polygon: 3 to 16 vertices of a planar, convex polygon,
    /// counter-clockwise seen from the reflecting side.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<[f32; 3]>>,
    /// Linear RGB reflectance in `[0, 1]`.
    pub reflectance: [f32; 3],
    /// A shiny mirror's own surface (colour or texture, and the mix between
    /// it and the reflection); a perfect mirror when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface: Option<SurfaceDesc>,
    /// The lecture's magnification trick: the reflected scene moved by this
    /// length along the normal, towards the viewer when positive (a
    /// slightly concave look), away when negative (convex); finite, at most
    /// the mirror's extent in size; 0 when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnify: Option<f32>,
    /// A glossy mirror: the GGX microfacet roughness in `[0, 1]`
    /// (`alpha = roughness^2`); 0 (a perfect mirror) when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness: Option<f32>,
}

/// A portal as written: a rectangle (the mirror's rectangle form), a
/// name, and the name of the portal a ray that enters it comes out of.
///
/// ```json
/// { "id": "blue", "center": [0, 1.2, -2.99], "normal": [0, 0, 1], "up": [0, 1, 0],
///   "half_size": [1.0, 0.9], "to": "orange", "transmittance": [0.9, 0.95, 1.0] }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PortalDesc {
    /// The portal's name: non-empty, unique among portals.
    pub id: String,
    /// The centre.
    pub center: [f32; 3],
    /// The normal of the side rays enter and leave by (any non-zero length).
    pub normal: [f32; 3],
    /// The up direction, made orthogonal to the normal.
    pub up: [f32; 3],
    /// Half the width (along `right = cross(up, normal)`) and half the
    /// height, positive; the same as the exit's.
    pub half_size: [f32; 2],
    /// The `id` of the portal a ray entering this one comes out of (another
    /// portal).
    pub to: String,
    /// Linear RGB factor in `[0, 1]` on what the continued ray returns;
    /// `[1, 1, 1]` when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transmittance: Option<[f32; 3]>,
    /// Not allowed: a portal is a rectangle. Read only to refuse it by name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<serde_json::Value>,
}

/// The surface of a shiny mirror as written: exactly one of `color` and
/// `texture`, and `mix`.
///
/// ```text
/// pixel (front) = mix * reflectance * reflected + (1 - mix) * shade(surface colour, mirror normal)
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceDesc {
    /// A uniform linear RGB base colour in `[0, 1]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<[f32; 3]>,
    /// An 8-bit RGB or RGBA PNG, relative to the scene file's folder; its
    /// values are linear colours (no gamma).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub texture: Option<String>,
    /// The weight of the reflection, in `[0, 1]` (1: a plain mirror, 0: an
    /// opaque surface).
    pub mix: f32,
}
