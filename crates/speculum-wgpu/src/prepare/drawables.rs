//! From a validated [`speculum_scene::Scene`] to what the GPU draws: object
//! meshes with their colours and culling bounds, one record per mirror,
//! shading.
//!
//! ```text
//! box       Mesh::cuboid(center, half_extents), faces split when huge   bounds: its AABB
//! sphere    Mesh::uv_sphere, tessellated for its largest on-screen radius over the
//!           eyes it is seen from (SphereTessellation::for_sphere)        bounds: its sphere
//!           in a scene with mirrors or portals, also at LOD_RINGS rings (SphereLod), for
//!           the passes whose eyes are far enough for them
//! mesh      one flat-shaded triangle per scene triangle                  bounds: its AABB
//! mirror    Mesh::polygon(vertices, normal), colour = the weight of its reflection:
//!           reflectance, or mix * reflectance for a shiny mirror (whose surface is kept
//!           in MirrorDrawable::surface: (1 - mix) * S is drawn by the Surface shader)
//! portal    after the mirrors, drawn as they are: its entry rectangle, colour = its
//!           transmittance (a portal is never shiny); its exit in
//!           SceneDrawables::portal_exits
//! shading   the scene's (unlit | lambert)
//! ```
//!
//! Mirrors show spheres from their virtual eyes, which can be nearer than
//! the camera, so the tessellation uses the nearest eye of the plan; the
//! same holds for the split of huge boxes. [`Detail`] is what of the
//! meshes depends on the eyes: a renderer drawing frames from a moving
//! camera rebuilds the meshes only when it changes.

use speculum::Plane;
use speculum::glam::Vec3;
use speculum_scene::{Scene, Shading, Shape, Surface};

use crate::draw::gpu_scene::DrawObject;
use crate::draw::mesh::{
    Mesh, SphereTessellation, Vertex, nearest_distance_for_error, subdivide, subdivision_counts,
};
use crate::error::GpuError;
use crate::prepare::bounds::Bounds;

/// One planar surface as drawn: a scene mirror, or a portal's entry
/// rectangle (which draws as a mirror does, with its transmittance for the
/// reflectance and no shiny surface).
#[derive(Debug, Clone, PartialEq)]
pub struct MirrorDrawable {
    /// The polygon, coloured by the weight of its reflection
    /// (`reflectance`, times `mix` for a shiny mirror).
    pub object: DrawObject,
    /// Its shiny surface, if it has one.
    pub surface: Option<Surface>,
    /// The polygon's bounds.
    pub bounds: Bounds,
    /// Its plane, front side positive ([`speculum_scene::SceneMirror::plane`]).
    pub plane: Plane,
    /// Its vertices, counter-clockwise seen from the front.
    pub polygon: Vec<Vec3>,
    /// Its `roughness` (0 for a perfect mirror and for a portal).
    pub roughness: f32,
}

/// What of an object's mesh depends on the eyes it is seen from.
#[derive(Debug, Clone, PartialEq)]
pub enum Detail {
    /// Nothing: the mesh is the same from everywhere.
    Fixed,
    /// A sphere's tessellation.
    Sphere(SphereTessellation),
    /// A huge box's faces split into grids of these sizes (per triangle).
    Split(Vec<u32>),
}

/// The rings of the coarser tessellations a sphere object is also uploaded
/// with (segments twice as many), for the passes that see it from far
/// enough: most reflection passes see a sphere from a virtual eye farther
/// than the camera (and a portal tunnel's deep passes, from very far), and
/// on a software rasteriser every triangle drawn in a pass costs its
/// vertex shading and set-up whatever its size on screen.
pub const LOD_RINGS: [u32; 4] = [8, 16, 32, 64];

/// A sphere object at one of [`LOD_RINGS`].
#[derive(Debug, Clone, PartialEq)]
pub struct SphereLod {
    /// The scene object.
    pub object: usize,
    /// Its tessellation.
    pub tessellation: SphereTessellation,
    /// The sphere's radius.
    pub radius: f32,
    /// The tessellation's [`SphereTessellation::max_relative_inward_error`]:
    /// with the frame's focal length, the nearest eye distance at which it
    /// meets the silhouette tolerance
    /// ([`crate::low_level::nearest_distance_for_error`]).
    pub relative_error: f64,
    /// The mesh, in the object's colour.
    pub object_mesh: DrawObject,
}

/// A scene ready to upload: objects and mirrors in the scene's order.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneDrawables {
    /// One per scene object.
    pub objects: Vec<DrawObject>,
    /// The culling volume of each object.
    pub object_bounds: Vec<Bounds>,
    /// What each object's mesh was built for.
    pub details: Vec<Detail>,
    /// One per scene mirror, then one per scene portal (its entry
    /// rectangle): the planar surfaces, indexed as
    /// [`crate::low_level::DrawableLayout::surface`] says.
    pub mirrors: Vec<MirrorDrawable>,
    /// The exit (`to`) of each scene portal, whose drawables are the last
    /// `portal_exits.len()` of [`mirrors`](Self::mirrors).
    pub portal_exits: Vec<usize>,
    /// The scene's shading.
    pub shading: Shading,
    /// The scene's background.
    pub background: [f32; 3],
    /// Sphere mirrors and water drawn by ray casting
    /// (`prepare::raycast`): their covering meshes, uploaded after
    /// `objects`, and their bounds; empty unless
    /// [`SceneDrawables::with_ray_cast_surfaces`] added them.
    pub ray_cast: Vec<DrawObject>,
    /// The culling volume of each of `ray_cast`.
    pub ray_cast_bounds: Vec<Bounds>,
    /// The coarser tessellations of the sphere objects, [`LOD_RINGS`]
    /// each, coarsest first, in object order (none without mirrors and
    /// portals: pass 0 always draws the finest).
    pub sphere_lods: Vec<SphereLod>,
}

/// The focal length in pixels of `scene`'s camera on an image `height`
/// pixels high (the vertical field of view is kept).
pub(crate) fn focal_px(scene: &Scene, height: u32) -> f32 {
    focal_px_of(scene.camera.fov_y_deg, height)
}

/// The focal length in pixels of a vertical field of view of `fov_y_deg`
/// on an image `height` pixels high: `(height / 2) / tan(fov_y / 2)`.
pub(crate) fn focal_px_of(fov_y_deg: f32, height: u32) -> f32 {
    0.5 * height as f32 / (0.5 * fov_y_deg.to_radians()).tan()
}

/// `eyes`, or the scene's camera when empty.
fn eyes_or_camera(scene: &Scene, eyes: &[Vec3]) -> Vec<Vec3> {
    if eyes.is_empty() {
        vec![scene.camera.eye]
    } else {
        eyes.to_vec()
    }
}

/// The nearest distance from any of `eyes` to the box `center +- half`.
fn nearest_to_box(eyes: &[Vec3], center: Vec3, half: Vec3) -> f32 {
    eyes.iter()
        .map(|e| ((*e - center).abs() - half).max(Vec3::ZERO).length())
        .fold(f32::INFINITY, f32::min)
}

/// The tessellation of a sphere seen from the nearest of `eyes`.
pub fn sphere_tessellation(
    center: Vec3,
    radius: f32,
    eyes: &[Vec3],
    focal_px: f32,
) -> SphereTessellation {
    let nearest = eyes
        .iter()
        .map(|e| e.distance(center))
        .fold(f32::INFINITY, f32::min);
    SphereTessellation::for_sphere(radius, nearest, focal_px)
}

/// Boxes whose faces are thousands of times longer than their distance
/// from the nearest eye (a ground plane modelled as a huge box) are split
/// into grids so that no triangle is more than `HUGE_FACE_RATIO` times that
/// distance (up to the subdivision cap): rasterisers interpolate depth in
/// f32, and across such a triangle the error hides nearby surfaces, such as
/// a mirror lying just above a ground box of half-extent 1e5. The longest
/// edge allowed, or `None` when the box is drawn whole.
fn huge_face_edge(center: Vec3, half: Vec3, eyes: &[Vec3]) -> Option<f32> {
    const HUGE_FACE_RATIO: f32 = 1000.0;
    let max_edge = HUGE_FACE_RATIO * nearest_to_box(eyes, center, half).max(1e-3);
    (2.0 * half.max_element() > max_edge).then_some(max_edge)
}

impl SceneDrawables {
    /// What the meshes of `scene`'s objects depend on when seen from
    /// `eyes` (the camera when empty) with a vertical field of view of
    /// `fov_y_deg` on an image `height` pixels high: equal details give
    /// equal meshes.
    pub fn details(scene: &Scene, eyes: &[Vec3], fov_y_deg: f32, height: u32) -> Vec<Detail> {
        let eyes = eyes_or_camera(scene, eyes);
        let focal = focal_px_of(fov_y_deg, height);
        scene
            .objects
            .iter()
            .map(|object| match &object.shape {
                Shape::Sphere { center, radius } => {
                    Detail::Sphere(sphere_tessellation(*center, *radius, &eyes, focal))
                }
                Shape::Box {
                    center,
                    half_extents,
                } => match huge_face_edge(*center, *half_extents, &eyes) {
                    Some(edge) => Detail::Split(subdivision_counts(
                        &Mesh::cuboid(*center, *half_extents),
                        edge,
                    )),
                    None => Detail::Fixed,
                },
                Shape::Mesh(_) => Detail::Fixed,
            })
            .collect()
    }

    /// Converts `scene`; spheres are tessellated for the nearest of `eyes`
    /// (the camera when empty) on an image `height` pixels high.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] naming the object or mirror whose geometry
    /// cannot be drawn (possible only for a hand-built, unvalidated scene).
    pub fn new(scene: &Scene, eyes: &[Vec3], height: u32) -> Result<SceneDrawables, GpuError> {
        let eyes = eyes_or_camera(scene, eyes);
        let focal = focal_px(scene, height);
        let named = |what: String| {
            move |e: GpuError| match e {
                GpuError::InvalidInput {
                    what: inner,
                    reason,
                } => GpuError::InvalidInput {
                    what: format!("{what}.{inner}"),
                    reason,
                },
                other => other,
            }
        };
        let mut objects = Vec::with_capacity(scene.objects.len());
        let mut object_bounds = Vec::with_capacity(scene.objects.len());
        for (i, object) in scene.objects.iter().enumerate() {
            let what = format!("objects[{i}]");
            let (mesh, bounds) = match &object.shape {
                Shape::Box {
                    center,
                    half_extents,
                } => {
                    let mesh = Mesh::cuboid_checked(*center, *half_extents).map_err(named(what))?;
                    (
                        match huge_face_edge(*center, *half_extents, &eyes) {
                            Some(edge) => subdivide(&mesh, edge),
                            None => mesh,
                        },
                        Bounds::Aabb {
                            min: *center - *half_extents,
                            max: *center + *half_extents,
                        },
                    )
                }
                Shape::Sphere { center, radius } => {
                    let t = sphere_tessellation(*center, *radius, &eyes, focal);
                    (
                        Mesh::uv_sphere(*center, *radius, t).map_err(named(what))?,
                        Bounds::Sphere {
                            center: *center,
                            radius: *radius,
                        },
                    )
                }
                Shape::Mesh(mesh) => {
                    let mut vertices = Vec::with_capacity(mesh.triangles.len() * 3);
                    for t in &mesh.triangles {
                        for v in t.vertices {
                            vertices.push(Vertex {
                                position: v.to_array(),
                                normal: t.normal.to_array(),
                            });
                        }
                    }
                    let n = u32::try_from(vertices.len()).map_err(|_| GpuError::InvalidInput {
                        what: what.clone(),
                        reason: "too many triangles".into(),
                    })?;
                    (
                        Mesh::new(vertices, (0..n).collect()).map_err(named(what))?,
                        Bounds::Aabb {
                            min: mesh.bounds_min,
                            max: mesh.bounds_max,
                        },
                    )
                }
            };
            objects.push(DrawObject {
                mesh,
                color: object.color.to_array(),
            });
            object_bounds.push(bounds);
        }
        let mut mirrors = Vec::with_capacity(scene.mirrors.len());
        for (i, mirror) in scene.mirrors.iter().enumerate() {
            let what = format!("mirrors[{i}]");
            let plane = mirror.plane().ok_or_else(|| GpuError::InvalidInput {
                what: what.clone(),
                reason: "degenerate polygon".into(),
            })?;
            let weight = mirror.surface.as_ref().map_or(1.0, |s| s.mix);
            mirrors.push(MirrorDrawable {
                object: DrawObject {
                    mesh: Mesh::polygon(&mirror.vertices, plane.normal).map_err(named(what))?,
                    color: (weight * mirror.reflectance).to_array(),
                },
                surface: mirror.surface.clone(),
                bounds: Bounds::of_points(&mirror.vertices),
                plane,
                polygon: mirror.vertices.clone(),
                roughness: mirror.roughness,
            });
        }
        for (i, portal) in scene.portals.iter().enumerate() {
            let what = format!("portals[{i}]");
            let normal = portal.rectangle.normal;
            let plane =
                Plane::from_point_normal(portal.rectangle.center, normal).ok_or_else(|| {
                    GpuError::InvalidInput {
                        what: what.clone(),
                        reason: "degenerate rectangle".into(),
                    }
                })?;
            mirrors.push(MirrorDrawable {
                object: DrawObject {
                    mesh: Mesh::polygon(&portal.vertices, normal).map_err(named(what))?,
                    color: portal.transmittance.to_array(),
                },
                surface: None,
                bounds: Bounds::of_points(&portal.vertices),
                plane,
                polygon: portal.vertices.to_vec(),
                roughness: 0.0,
            });
        }
        crate::draw::shading::validate(&scene.shading)?;
        let mut sphere_lods = Vec::new();
        if !(scene.mirrors.is_empty() && scene.portals.is_empty()) {
            for (k, object) in scene.objects.iter().enumerate() {
                let Shape::Sphere { center, radius } = &object.shape else {
                    continue;
                };
                for rings in LOD_RINGS {
                    let tessellation = SphereTessellation {
                        segments: 2 * rings,
                        rings,
                    };
                    sphere_lods.push(SphereLod {
                        object: k,
                        tessellation,
                        radius: *radius,
                        relative_error: tessellation.max_relative_inward_error(),
                        object_mesh: DrawObject {
                            mesh: Mesh::uv_sphere(*center, *radius, tessellation)
                                .map_err(named(format!("objects[{k}]")))?,
                            color: object.color.to_array(),
                        },
                    });
                }
            }
        }
        Ok(SceneDrawables {
            objects,
            object_bounds,
            details: Self::details(scene, &eyes, scene.camera.fov_y_deg, height),
            mirrors,
            portal_exits: scene.portals.iter().map(|p| p.to).collect(),
            shading: scene.shading,
            background: scene.background.to_array(),
            ray_cast: Vec::new(),
            ray_cast_bounds: Vec::new(),
            sphere_lods,
        })
    }

    /// The drawable to draw object `k` with from `eye` on an image of focal
    /// length `focal_px` pixels: the coarsest of its
    /// [`sphere_lods`](Self::sphere_lods) that is coarser than its own mesh
    /// and meets the silhouette tolerance from there (`Some(j)`: LOD `j`),
    /// else `None` (its own mesh). The focal length is the frame's, not the
    /// one the meshes were built for: a zoom that keeps the meshes changes
    /// which level is fine enough.
    pub fn lod_for(&self, k: usize, eye: Vec3, focal_px: f32) -> Option<usize> {
        let (Some(Detail::Sphere(finest)), Bounds::Sphere { center, .. }) =
            (self.details.get(k), self.object_bounds.get(k)?)
        else {
            return None;
        };
        let first = self.sphere_lods.partition_point(|l| l.object < k);
        let distance = eye.distance(*center);
        self.sphere_lods[first..]
            .iter()
            .take_while(|l| l.object == k)
            .position(|l| {
                l.tessellation.rings < finest.rings
                    && distance >= nearest_distance_for_error(l.relative_error, l.radius, focal_px)
            })
            .map(|j| first + j)
    }

    /// The same drawables with `scene`'s sphere mirrors and water surfaces
    /// added as ray-cast surfaces (`prepare::raycast::surfaces`).
    ///
    /// # Errors
    ///
    /// Those of `prepare::raycast::surfaces`.
    pub fn with_ray_cast_surfaces(mut self, scene: &Scene) -> Result<SceneDrawables, GpuError> {
        let (meshes, bounds) = crate::prepare::raycast::surfaces(scene)?
            .into_iter()
            .unzip();
        self.ray_cast = meshes;
        self.ray_cast_bounds = bounds;
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::mesh::SPHERE_TOLERANCE_PX;

    fn scene() -> Scene {
        Scene::from_json_str(
            r#"{
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 100, "height": 100},
  "background": [0.1, 0.2, 0.3], "max_bounces": 1,
  "objects": [{"kind": "box", "center": [1, 2, 3], "half_extents": [0.5, 1, 2], "color": [1, 0, 0]},
              {"kind": "sphere", "center": [0, 0, 0], "radius": 1, "color": [0, 1, 0]}],
  "mirrors": [{"center": [0, 0, -2], "normal": [0, 0, 1], "up": [0, 1, 0],
               "half_size": [1, 1], "reflectance": [0.5, 0.6, 0.7]}] }"#,
            "adapter-test.json",
        )
        .unwrap()
    }

    #[test]
    fn a_sphere_is_drawn_at_the_coarsest_level_that_meets_the_tolerance_from_each_eye() {
        // 2000 px high, 90 degrees: focal 1000 px. Tessellated for an eye
        // 1.5 from the unit sphere, it has far more than 64 rings; from each
        // eye distance the level chosen must be one for_sphere accepts there
        // (as many rings as it asks or more), and no coarser level of the
        // ladder may be.
        let near_eye = Vec3::new(0.0, 0.0, 1.5);
        let d = SceneDrawables::new(&scene(), &[near_eye], 2000).unwrap();
        let Detail::Sphere(finest) = d.details[1] else {
            panic!("object 1 is the sphere");
        };
        assert!(finest.rings > 64, "{finest:?}");
        assert_eq!(d.sphere_lods.len(), LOD_RINGS.len());
        assert_eq!(d.lod_for(0, near_eye, 1000.0), None, "a box has no levels");
        let mut seen = Vec::new();
        for i in 0..200 {
            let distance = 1.5 * 1.04f32.powi(i);
            let required = SphereTessellation::for_sphere(1.0, distance, 1000.0).rings;
            let eye = Vec3::new(0.0, distance, 0.0);
            let fits = |rings: u32| rings >= required && rings < finest.rings;
            match d.lod_for(1, eye, 1000.0) {
                Some(j) => {
                    let rings = d.sphere_lods[j].tessellation.rings;
                    assert!(fits(rings), "{rings} rings at {distance}, {required} asked");
                    assert!(
                        LOD_RINGS.iter().all(|&r| r >= rings || !fits(r)),
                        "a coarser level fits at {distance}"
                    );
                    seen.push(rings);
                }
                None => assert!(
                    !LOD_RINGS.iter().any(|&r| fits(r)),
                    "a level fits at {distance} ({required} rings asked) but none was chosen"
                ),
            }
        }
        seen.dedup();
        assert_eq!(
            seen,
            vec![64, 32, 16, 8],
            "every level is used on the way out"
        );
        // The same meshes zoomed in 4 x (focal 4000 px): where 8 rings just
        // did at 1000 px, the zoom asks for more, and the level chosen
        // follows the frame's focal length, not the one the meshes were
        // built for.
        let coarsest = SphereTessellation {
            segments: 16,
            rings: 8,
        };
        let eye = Vec3::new(0.0, coarsest.nearest_distance(1.0, 1000.0), 0.0);
        let at = |focal: f32| {
            d.lod_for(1, eye, focal)
                .map(|j| d.sphere_lods[j].tessellation.rings)
        };
        assert_eq!(at(1000.0), Some(8));
        let asked = SphereTessellation::for_sphere(1.0, eye.length(), 4000.0).rings;
        assert!(asked > 8, "{asked}");
        let zoomed = at(4000.0);
        assert!(
            zoomed.is_some_and(|r| r >= asked && r > 8),
            "{zoomed:?}, {asked} asked"
        );
        // Without mirrors or portals nothing but pass 0 draws: no levels.
        let mut bare = scene();
        bare.mirrors.clear();
        assert!(
            SceneDrawables::new(&bare, &[], 2000)
                .unwrap()
                .sphere_lods
                .is_empty()
        );
    }

    #[test]
    fn objects_and_mirrors_keep_their_order_colours_and_bounds() {
        let d = SceneDrawables::new(&scene(), &[], 100).unwrap();
        assert_eq!(d.objects.len(), 2);
        assert_eq!(d.objects[0].color, [1.0, 0.0, 0.0]);
        assert_eq!(
            d.object_bounds[0],
            Bounds::Aabb {
                min: Vec3::new(0.5, 1.0, 1.0),
                max: Vec3::new(1.5, 3.0, 5.0)
            }
        );
        assert_eq!(d.mirrors[0].object.color, [0.5, 0.6, 0.7]);
        // The mirror faces +z: its plane is z = -2, i.e. (0, 0, 1) . x + 2 = 0.
        let p = d.mirrors[0].plane;
        assert!((p.normal - Vec3::Z).length() < 1e-6 && (p.d - 2.0).abs() < 1e-6);
        assert_eq!(d.background, [0.1, 0.2, 0.3]);
    }

    #[test]
    fn sphere_tessellation_meets_the_tolerance_for_the_nearest_eye() {
        // Camera at distance 5 from the unit sphere, 90 degree fov, 100 px:
        // focal = 50 px, radius_px = 50 / sqrt(24) = 10.2 px. An eye at
        // distance 2 gives 50 / sqrt(3) = 28.9 px and needs more rings.
        let far = SceneDrawables::new(&scene(), &[], 100).unwrap();
        let near = SceneDrawables::new(&scene(), &[Vec3::new(0.0, 0.0, 2.0)], 100).unwrap();
        let count = |d: &SceneDrawables| d.objects[1].mesh.triangle_count();
        assert!(count(&near) > count(&far));
        let rings_for = |px: f32| SphereTessellation::for_screen_radius(px, SPHERE_TOLERANCE_PX);
        let t = rings_for(50.0 / 3f32.sqrt());
        assert_eq!(
            count(&near),
            (2 * t.segments * t.rings - 2 * t.segments) as usize
        );
    }
}
