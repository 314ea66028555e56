//! [`Scene`]: a validated scene with its geometry resolved, shared by every
//! backend so that none of them re-derives it.
//!
//! ```text
//! world space: right-handed; the camera looks from `eye` towards `target`.
//! camera basis (CameraBasis):
//!     forward = normalize(target - eye)
//!     right   = normalize(cross(forward, up))
//!     up      = cross(right, forward)           // cross(right, up) = -forward
//! mirrors: vertices in world space, counter-clockwise seen from the front
//!     (the side `normal` points to); `normal` is unit length.
//! mirror plane (Mirror::plane, SceneMirror::polygon_plane): the core's
//!     speculum::convex_polygon_plane of the vertices: Newell's normal, through the
//!     centroid, front side the one the vertices run counter-clockwise from; the
//!     planner's plan::Mirror::plane is the same plane, and `normal` is its normal.
//! sphere mirrors: the `sphere_mirror` entries of the file's `objects`, in file order;
//!     convex: the outside reflects; concave: the inside reflects.
//! water: the `water` entries of the file's `objects`, in file order; a rectangle
//!     (mirror corner rule) with index 1 on the side `normal` points to, `ior` on the other.
//! ```
//!
//! `objects` holds the opaque objects only (box, sphere, mesh): an object's
//! index is its position among those, which is its position in the file's
//! `objects` array when the file has no sphere mirror or water before it.

use std::path::{Path, PathBuf};

use crate::error::{SceneError, SceneErrorKind};
use crate::format::SceneDesc;
use crate::glam::Vec3;
use crate::limits::{FileError, FileKind, Limits};

/// A validated scene, ready to render.
///
/// Built by [`Scene::load`], [`Scene::from_json_str`] or
/// [`SceneDesc::resolve`]; every value in it satisfies the rules of the scene
/// format (finite numbers, positive sizes, convex planar mirrors, ...).
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Where the scene came from (file name or other source name), for messages.
    pub source: String,
    /// The camera.
    pub camera: SceneCamera,
    /// Linear RGB colour of a ray that hits nothing.
    pub background: Vec3,
    /// How many mirror reflections a ray may make.
    pub max_bounces: u32,
    /// How objects are shaded.
    pub shading: Shading,
    /// Opaque objects (box, sphere, mesh), in file order; the file's
    /// `sphere_mirror` and `water` entries are not among them.
    pub objects: Vec<Object>,
    /// Mirrors, in file order: a mirror's index is its position in the file's `mirrors` array.
    pub mirrors: Vec<SceneMirror>,
    /// Spherical mirrors (the file's `sphere_mirror` objects), in file order.
    pub sphere_mirrors: Vec<SphereMirror>,
    /// Refracting rectangles (the file's `water` objects), in file order.
    pub water: Vec<Water>,
    /// Portals, in file order: a portal's index is its position in the
    /// file's `portals` array.
    pub portals: Vec<Portal>,
}

/// A spherical mirror.
///
/// Convex (`concave == false`): the outside of the sphere reflects, a ray
/// hitting it from inside sees black. Concave: the inside reflects, a ray
/// hitting it from outside sees black.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereMirror {
    /// The centre.
    pub center: Vec3,
    /// The radius, positive.
    pub radius: f32,
    /// Linear RGB reflectance in `[0, 1]`.
    pub reflectance: Vec3,
    /// `true`: the inside reflects; `false`: the outside.
    pub concave: bool,
}

impl SphereMirror {
    /// The reflecting side as the core's solver takes it
    /// ([`speculum::sphere_reflection_point`]).
    ///
    /// ```
    /// # use speculum_scene::{SphereMirror, glam::Vec3};
    /// let ball = SphereMirror { center: Vec3::ZERO, radius: 1.0, reflectance: Vec3::ONE, concave: false };
    /// assert_eq!(ball.side(), speculum::SphereSide::Convex);
    /// ```
    pub fn side(&self) -> speculum::SphereSide {
        if self.concave {
            speculum::SphereSide::Concave
        } else {
            speculum::SphereSide::Convex
        }
    }
}

/// A flat refracting rectangle (a water surface), two-sided.
///
/// Index 1 on the side `normal` points to, `ior` on the other; a ray
/// crossing it from either side continues as the refracted ray (Snell's
/// law), its result times `transmittance`; total internal reflection is
/// black.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Water {
    /// The centre of the rectangle.
    pub center: Vec3,
    /// Corners, in the mirror rectangle's order
    /// (`c - r*hx - u*hy, c + r*hx - u*hy, c + r*hx + u*hy, c - r*hx + u*hy`),
    /// counter-clockwise seen from the side `normal` points to.
    pub vertices: [Vec3; 4],
    /// Unit normal, pointing to the side with index 1.
    pub normal: Vec3,
    /// The index of refraction on the side opposite `normal`, finite and positive.
    pub ior: f32,
    /// Linear RGB factor in `[0, 1]` on what a refracted ray returns.
    pub transmittance: Vec3,
}

impl Water {
    /// The plane of the rectangle, its normal the unit `normal`. `None`
    /// only for a hand-built value with a zero or non-finite normal.
    pub fn plane(&self) -> Option<speculum::Plane> {
        speculum::Plane::from_point_normal(self.center, self.normal)
    }

    /// `(n1, n2)`: the index on the side of `eye` and the index on the
    /// other side, as [`speculum::refraction_virtual_vertex`] takes them.
    /// An eye on the plane counts as on the normal's side.
    ///
    /// ```
    /// # use speculum_scene::{Water, glam::Vec3};
    /// let water = Water { center: Vec3::ZERO, normal: Vec3::Y, ior: 1.333, transmittance: Vec3::ONE,
    ///     vertices: [Vec3::new(-1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, 1.0),
    ///                Vec3::new(1.0, 0.0, -1.0), Vec3::new(-1.0, 0.0, -1.0)] };
    /// assert_eq!(water.indices(Vec3::new(0.0, 2.0, 0.0)), (1.0, 1.333));
    /// assert_eq!(water.indices(Vec3::new(0.0, -2.0, 0.0)), (1.333, 1.0));
    /// ```
    pub fn indices(&self, eye: Vec3) -> (f32, f32) {
        if (eye - self.center).dot(self.normal) >= 0.0 {
            (1.0, self.ior)
        } else {
            (self.ior, 1.0)
        }
    }
}

/// A one-sided rectangular portal: a ray that hits its front at `p` along
/// `d` continues from portal [`to`](Self::to) (see `docs/scene-format.md`):
///
/// ```text
/// p' = c_B - ((p - c_A).r_A) r_B + ((p - c_A).u_A) u_B
/// d' = -(d.r_A) r_B + (d.u_A) u_B - (d.n_A) n_B          (leaving B's front)
/// ```
///
/// its colour `transmittance` times what that ray returns; the back of a
/// portal is black.
#[derive(Debug, Clone, PartialEq)]
pub struct Portal {
    /// The file's `id`.
    pub id: String,
    /// Centre, unit frame (`right = cross(up, normal)`) and half sizes.
    pub rectangle: speculum::Rectangle,
    /// Corners, in the mirror rectangle's order, counter-clockwise seen
    /// from the front ([`speculum::Rectangle::corners`]).
    pub vertices: [Vec3; 4],
    /// Linear RGB factor in `[0, 1]` on what the continued ray returns.
    pub transmittance: Vec3,
    /// The index in [`Scene::portals`] of the portal rays come out of (the
    /// file's `to`, resolved; never the portal itself, of the same size).
    pub to: usize,
}

impl Portal {
    /// The portal's plane, front side positive.
    pub fn plane(&self) -> speculum::Plane {
        self.rectangle.plane()
    }
}

/// The camera, as given in the file (validated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneCamera {
    /// Position of the eye.
    pub eye: Vec3,
    /// The point looked at; differs from `eye`.
    pub target: Vec3,
    /// The up hint as written (not orthogonalised); not parallel to `target - eye`.
    pub up: Vec3,
    /// Vertical field of view in degrees, in `(0, 180)`.
    pub fov_y_deg: f32,
    /// View depth of the near plane, `0 < near < far`.
    pub near: f32,
    /// View depth of the far plane.
    pub far: f32,
    /// Image width in pixels, `1..=MAX_IMAGE_SIZE`.
    pub width: u32,
    /// Image height in pixels, `1..=MAX_IMAGE_SIZE`.
    pub height: u32,
}

/// The orthonormal camera frame (see the [module docs](self) for the formulas).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraBasis {
    /// Screen right (+x in view space).
    pub right: Vec3,
    /// Screen up (+y in view space).
    pub up: Vec3,
    /// The view direction (-z in view space).
    pub forward: Vec3,
}

impl SceneCamera {
    /// The vertical field of view in radians.
    pub fn fov_y(&self) -> f32 {
        self.fov_y_deg.to_radians()
    }

    /// `width / height`.
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// The orthonormal frame: `forward = normalize(target - eye)`,
    /// `right = normalize(cross(forward, up))`, `up = cross(right, forward)`.
    ///
    /// ```
    /// # use speculum_scene::{Scene, glam::Vec3};
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 3},
    ///   "background": [0, 0, 0], "max_bounces": 1 }"#, "doc.json").unwrap();
    /// let b = scene.camera.basis();
    /// assert_eq!(b.forward, Vec3::new(0.0, 0.0, -1.0));
    /// assert_eq!(b.right, Vec3::X);
    /// assert_eq!(b.up, Vec3::Y);
    /// ```
    pub fn basis(&self) -> CameraBasis {
        let forward = (self.target - self.eye).normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        CameraBasis { right, up, forward }
    }

    /// The headset pair `[left, right]` for an interpupillary distance
    /// `ipd`: the left camera's eye and target moved by `-r ipd/2`, the
    /// right's by `+r ipd/2`, `r` the [`basis`](Self::basis)'s right vector;
    /// everything else kept. `None` for an `ipd` that is negative or not
    /// finite.
    ///
    /// ```
    /// # use speculum_scene::{Scene, glam::Vec3};
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 3},
    ///   "background": [0, 0, 0], "max_bounces": 1 }"#, "doc.json").unwrap();
    /// let [left, right] = scene.camera.stereo_pair(0.5).unwrap();
    /// assert_eq!((left.eye, left.target), (Vec3::new(-0.25, 0.0, 5.0), Vec3::new(-0.25, 0.0, 0.0)));
    /// assert_eq!(right.eye, Vec3::new(0.25, 0.0, 5.0));
    /// assert!(scene.camera.stereo_pair(f32::NAN).is_none());
    /// ```
    pub fn stereo_pair(&self, ipd: f32) -> Option<[SceneCamera; 2]> {
        if !(ipd.is_finite() && ipd >= 0.0) {
            return None;
        }
        let r = self.basis().right;
        let moved = |shift: Vec3| SceneCamera {
            eye: self.eye + shift,
            target: self.target + shift,
            ..*self
        };
        Some([moved(r * (-0.5 * ipd)), moved(r * (0.5 * ipd))])
    }
}

/// How objects are shaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shading {
    /// An object shows its colour.
    Unlit,
    /// `color * (ambient + (1 - ambient) * max(0, dot(N, L)))`.
    Lambert(Light),
}

/// A directional light without shadows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// Unit vector from a surface towards the light: `L` in the Lambert formula.
    pub direction_to_light: Vec3,
    /// Ambient term in `[0, 1]`.
    pub ambient: f32,
}

impl Shading {
    /// The shaded colour of a surface of colour `color` with outward unit normal `normal`.
    ///
    /// ```text
    /// unlit:   color
    /// lambert: color * (ambient + (1 - ambient) * max(0, dot(normal, L)))
    /// ```
    pub fn shade(&self, color: Vec3, normal: Vec3) -> Vec3 {
        match self {
            Shading::Unlit => color,
            Shading::Lambert(light) => {
                let diffuse = normal.dot(light.direction_to_light).max(0.0);
                color * (light.ambient + (1.0 - light.ambient) * diffuse)
            }
        }
    }
}

/// An opaque object.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// Linear RGB colour in `[0, 1]`.
    pub color: Vec3,
    /// Its geometry.
    pub shape: Shape,
}

/// The geometry of an object, in world space.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// An axis-aligned box.
    Box {
        /// The centre.
        center: Vec3,
        /// Half the size along each axis, each positive.
        half_extents: Vec3,
    },
    /// A sphere.
    Sphere {
        /// The centre.
        center: Vec3,
        /// The radius, positive.
        radius: f32,
    },
    /// A triangle mesh.
    Mesh(MeshFile),
}

impl Shape {
    /// The world-space axis-aligned bounds `(min, max)`.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match self {
            Shape::Box {
                center,
                half_extents,
            } => (*center - *half_extents, *center + *half_extents),
            Shape::Sphere { center, radius } => (
                *center - Vec3::splat(*radius),
                *center + Vec3::splat(*radius),
            ),
            Shape::Mesh(mesh) => (mesh.bounds_min, mesh.bounds_max),
        }
    }
}

/// A triangle mesh loaded from a file, in world space.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFile {
    /// The file it was loaded from (resolved path).
    pub file: PathBuf,
    /// The triangles, at least one; none has zero area.
    pub triangles: Vec<Triangle>,
    /// Componentwise minimum of all vertices.
    pub bounds_min: Vec3,
    /// Componentwise maximum of all vertices.
    pub bounds_max: Vec3,
}

/// One world-space triangle of a mesh, with its flat outward normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// Vertices, counter-clockwise seen from the front (outside).
    pub vertices: [Vec3; 3],
    /// `normalize((b - a) x (c - a))`: the outward unit normal.
    pub normal: Vec3,
}

// What the limits charge a loaded triangle is its size.
const _: () = assert!(core::mem::size_of::<Triangle>() as u64 == Limits::TRIANGLE_BYTES);

/// A one-sided planar mirror with its geometry resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneMirror {
    /// World-space vertices of a convex planar polygon (3 to 16),
    /// counter-clockwise seen from the front (the side `normal` points to).
    /// A rectangle's corners come in the order
    /// `center - r*hx - u*hy, center + r*hx - u*hy, center + r*hx + u*hy, center - r*hx + u*hy`.
    pub vertices: Vec<Vec3>,
    /// Unit normal of the reflecting side: the normal of
    /// [`plane`](Self::plane), stored (a rectangle's is its corners'
    /// plane's, which agrees with the file's `normal` to rounding).
    pub normal: Vec3,
    /// Linear RGB reflectance in `[0, 1]`.
    pub reflectance: Vec3,
    /// The surface of a shiny mirror; `None` for a perfect mirror.
    pub surface: Option<crate::surface::Surface>,
    /// The magnification offset `t` along `normal` (the file's `magnify`, 0
    /// for a plain mirror): a reflected ray continues from the hit point
    /// moved by `t * normal` (see `docs/scene-format.md`).
    pub magnify: f32,
    /// The GGX roughness in `[0, 1]` (the file's `roughness`, 0 for a
    /// perfect mirror): a glossy mirror reflects the lobe of
    /// `alpha = roughness^2` (see [`SceneMirror::lobe`] and
    /// `docs/scene-format.md`).
    pub roughness: f32,
}

impl SceneMirror {
    /// The mirror's GGX lobe (the core's [`speculum::Ggx`] of `alpha =
    /// roughness^2`), `None` for a perfect mirror (roughness 0).
    ///
    /// ```
    /// # use speculum_scene::Scene;
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 3},
    ///   "background": [0, 0, 0], "max_bounces": 1,
    ///   "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
    ///                "half_size": [2, 2], "reflectance": [1, 1, 1], "roughness": 0.5}] }"#,
    ///   "doc.json").unwrap();
    /// assert_eq!(scene.mirrors[0].lobe().map(|g| g.alpha()), Some(0.25));
    /// ```
    pub fn lobe(&self) -> Option<speculum::Ggx> {
        speculum::Ggx::from_roughness(f64::from(self.roughness))
    }

    /// The average of the vertices (a point inside a convex polygon).
    pub fn centroid(&self) -> Vec3 {
        let sum: Vec3 = self.vertices.iter().copied().sum();
        sum / self.vertices.len().max(1) as f32
    }

    /// The mirror's plane, front side reflecting: [`SceneMirror::polygon_plane`]
    /// of its vertices, the one definition that validation, the planner
    /// (its `plan::Mirror::plane`), the renderers and the diagrams share.
    /// `None` only for a hand-built mirror whose vertices are not a convex
    /// planar polygon (a validated scene's always are).
    ///
    /// ```
    /// # use speculum_scene::{Scene, glam::Vec3};
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 1, 5], "target": [0, 1, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 3},
    ///   "background": [0, 0, 0], "max_bounces": 1,
    ///   "mirrors": [{"center": [0, 1, -3], "normal": [0, 0, 2], "up": [0, 1, 0],
    ///                "half_size": [2, 1], "reflectance": [1, 1, 1]}] }"#, "doc.json").unwrap();
    /// // The wall z = -3 facing +z: (0, 0, 1) . x + 3 = 0; the eye is 8 in front.
    /// let plane = scene.mirrors[0].plane().unwrap();
    /// assert_eq!((plane.normal, plane.d), (Vec3::Z, 3.0));
    /// assert_eq!(plane.signed_distance(scene.camera.eye), 8.0);
    /// ```
    pub fn plane(&self) -> Option<speculum::Plane> {
        SceneMirror::polygon_plane(&self.vertices).ok()
    }

    /// The plane of a mirror polygon, checked as validation checks it: the
    /// core's [`speculum::convex_polygon_plane`] (Newell's normal through
    /// the centroid, front side the one from which the vertices run
    /// counter-clockwise; planarity and convexity within
    /// [`speculum::PLANARITY_TOLERANCE`] and
    /// [`speculum::CONVEXITY_TOLERANCE`]).
    ///
    /// ```text
    /// c = sum_i v_i / k,   n = normalize(sum_i (v_i - c) x (v_{i+1} - c)),   d = -dot(n, c)
    /// ```
    ///
    /// # Errors
    ///
    /// The core's [`speculum::PolygonError`] when the vertices are not a
    /// convex planar polygon of 3 to [`speculum::MAX_POLYGON_VERTICES`]
    /// finite vertices.
    ///
    /// ```
    /// # use speculum_scene::{SceneMirror, glam::Vec3};
    /// // A floor triangle, counter-clockwise seen from above: y = 1 facing up.
    /// let tri = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 1.0), Vec3::new(1.0, 1.0, -1.0)];
    /// let plane = SceneMirror::polygon_plane(&tri).unwrap();
    /// assert_eq!((plane.normal, plane.d), (Vec3::Y, -1.0));
    /// assert!(SceneMirror::polygon_plane(&tri[..2]).is_err());
    /// ```
    pub fn polygon_plane(vertices: &[Vec3]) -> Result<speculum::Plane, speculum::PolygonError> {
        speculum::convex_polygon_plane(vertices)
    }

    /// The corners of the rectangle form, per the scene format: the core's
    /// [`speculum::rectangle_corners`], the corners of
    /// `speculum::plan::Mirror::rectangle`:
    ///
    /// ```text
    /// n = normalize(normal)
    /// u = normalize(up - n * dot(up, n))
    /// r = cross(u, n)                       // cross(r, u) = n
    /// corners = [c - r*hx - u*hy, c + r*hx - u*hy, c + r*hx + u*hy, c - r*hx + u*hy]
    /// ```
    ///
    /// counter-clockwise seen from the side `n` points to. `None` if `normal`
    /// is zero, `up` is zero or parallel to it, a half size is not positive
    /// (or anything is non-finite).
    ///
    /// ```
    /// # use speculum_scene::{SceneMirror, glam::{Vec2, Vec3}};
    /// // A floor mirror facing +y, "up" towards -z: right = cross(-z, +y) = +x.
    /// let c = SceneMirror::rectangle_corners(Vec3::ZERO, Vec3::Y, Vec3::NEG_Z, Vec2::new(2.0, 1.0)).unwrap();
    /// assert_eq!(c[0], Vec3::new(-2.0, 0.0, 1.0));
    /// assert_eq!(c[2], Vec3::new(2.0, 0.0, -1.0));
    /// ```
    pub fn rectangle_corners(
        center: Vec3,
        normal: Vec3,
        up: Vec3,
        half_size: crate::glam::Vec2,
    ) -> Option<[Vec3; 4]> {
        speculum::rectangle_corners(center, normal, up, half_size)
    }
}

impl Scene {
    /// Parses and validates a scene from JSON text.
    ///
    /// `source` names the text in error messages; mesh paths are resolved
    /// relative to its parent folder (the current folder if it has none).
    ///
    /// ```
    /// # use speculum_scene::Scene;
    /// let err = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 3},
    ///   "background": [0, 0, 0], "max_bounces": 1,
    ///   "mirrors": [{"center": [0, 0, 0], "normal": [0, 0, 1], "up": [0, 1, 0],
    ///                "half_size": [0, 2], "reflectance": [1, 1, 1]}] }"#, "scenes/x.json").unwrap_err();
    /// assert_eq!(err.to_string(), "scenes/x.json: mirrors[0].half_size: must be positive, got [0, 2]");
    /// ```
    pub fn from_json_str(text: &str, source: &str) -> Result<Scene, SceneError> {
        let base = Path::new(source).parent().unwrap_or(Path::new(""));
        Scene::from_json_str_in(text, source, base)
    }

    /// Like [`from_json_str`](Self::from_json_str) but with mesh paths resolved
    /// relative to `base_dir`.
    pub fn from_json_str_in(
        text: &str,
        source: &str,
        base_dir: &Path,
    ) -> Result<Scene, SceneError> {
        SceneDesc::from_json_str(text, source)?.resolve(source, base_dir)
    }

    /// Reads, parses and validates a scene file. Mesh paths are relative to
    /// the file's folder. The scene file and every file it names are read
    /// within [`Limits::DEFAULT`].
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        Scene::load_with_limits(path, &Limits::DEFAULT)
    }

    /// [`load`](Self::load) within `limits`: the scene file must be a regular
    /// file of at most [`Limits::scene_file_bytes`], and the meshes and
    /// textures it names are held to the rest of `limits`.
    ///
    /// ```
    /// # use speculum_scene::{Scene, SceneErrorKind, limits::{Limit, Limits}};
    /// let dir = tempfile::tempdir().unwrap();
    /// let path = dir.path().join("s.json");
    /// std::fs::write(&path, "{}").unwrap();
    /// let tiny = Limits { scene_file_bytes: 1, ..Limits::DEFAULT };
    /// let err = Scene::load_with_limits(&path, &tiny).unwrap_err();
    /// assert!(matches!(err.kind,
    ///     SceneErrorKind::Limit { exceeded, .. } if exceeded.limit == Limit::FileBytes(speculum_scene::limits::FileKind::Scene)));
    /// ```
    pub fn load_with_limits(path: impl AsRef<Path>, limits: &Limits) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let source = path.display().to_string();
        let error = |kind| SceneError {
            source: source.clone(),
            kind,
        };
        let bytes = limits.read(path, FileKind::Scene).map_err(|e| match e {
            FileError::Io { message } => error(SceneErrorKind::Io { message }),
            FileError::NotRegular { .. } => error(SceneErrorKind::Invalid {
                path: String::new(),
                message: e.to_string(),
            }),
            FileError::Exceeded(exceeded) => error(SceneErrorKind::Limit {
                path: String::new(),
                file: None,
                exceeded,
            }),
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            error(SceneErrorKind::Io {
                message: format!("the file is not UTF-8 text: {e}"),
            })
        })?;
        let base = path.parent().unwrap_or(Path::new(""));
        SceneDesc::from_json_str(&text, &source)?.resolve_with_limits(&source, base, limits)
    }
}

impl SceneDesc {
    /// Parses JSON text into a description, without validating values.
    ///
    /// Errors carry the field path and, for syntax errors, line and column.
    pub fn from_json_str(text: &str, source: &str) -> Result<SceneDesc, SceneError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let desc: SceneDesc = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            SceneError::from_json(source, e.path().to_string(), e.into_inner(), text)
        })?;
        de.end()
            .map_err(|e| SceneError::from_json(source, String::new(), e, text))?;
        Ok(desc)
    }
}
