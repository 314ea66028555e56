//! From a validated [`speculum_scene::Scene`] to what the GPU draws: object
//! meshes with their colours and culling bounds, mirror polygons, shading.
//!
//! ```text
//! box       Mesh::cuboid(center, half_extents)             bounds: its AABB
//! sphere    Mesh::uv_sphere, tessellated for its largest on-screen radius over the
//!           eyes it is seen from (silhouette within 0.25 px)  bounds: its sphere
//! mesh      one flat-shaded triangle per scene triangle    bounds: its AABB
//! mirror    Mesh::polygon(vertices, normal), colour = the weight of its reflection:
//!           reflectance, or mix * reflectance for a shiny mirror (whose surface is kept
//!           in mirror_surfaces: (1 - mix) * S is drawn by the Surface shader)
//! shading   unlit | lambert (direction_to_light, ambient): the scene's light
//! ```
//!
//! A sphere of radius `r` at distance `D` from an eye has the angular radius
//! `asin(r / D)`; on an image `h` pixels high with vertical field of view
//! `fov`, its silhouette's radius is about `(h / 2) / tan(fov / 2) * r / sqrt(D^2 - r^2)`
//! pixels (the tangent of the angular radius times the focal length in
//! pixels). Mirrors show spheres from their virtual eyes, which can be nearer
//! than the camera, so the tessellation uses the nearest eye of the plan.

use speculum::glam::Vec3;
use speculum::{Containment, Plane, PortalFrustum};
use speculum_scene::{Scene, Shape};

use crate::error::GpuError;
use crate::geometry::{Mesh, SphereTessellation, Vertex};
use crate::gpu_scene::DrawObject;
use crate::shading::Shading;

/// The most rings a scene sphere is tessellated with (512 segments x 256
/// rings, about 130 000 vertices). Its relative error is about
/// `pi^2 / (4 * 256^2) = 3.8e-5` (see [`SphereTessellation`]), so the
/// silhouette stays within 0.25 px up to a radius of about 6 600 px.
pub const MAX_SPHERE_RINGS: u32 = 256;

/// The silhouette tolerance of scene spheres, in pixels.
pub const SPHERE_TOLERANCE_PX: f32 = 0.25;

/// A conservative volume around an object, for culling to a pass's frustum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bounds {
    /// A sphere.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
    /// An axis-aligned box.
    Aabb {
        /// Smallest corner.
        min: Vec3,
        /// Largest corner.
        max: Vec3,
    },
}

impl Bounds {
    /// Where the volume lies relative to `frustum`.
    ///
    /// ```
    /// use speculum::{Containment, PortalFrustum, glam::Vec3};
    /// use speculum_wgpu::Bounds;
    /// let window = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
    ///               Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
    /// let f = PortalFrustum::new(Vec3::new(0.0, 0.0, 1.0), &window).unwrap();
    /// let beside = Bounds::Aabb { min: Vec3::new(8.0, 0.0, -3.0), max: Vec3::new(9.0, 1.0, -2.0) };
    /// assert_eq!(beside.test(&f), Containment::Outside);
    /// let ahead = Bounds::Sphere { center: Vec3::new(0.0, 0.0, -3.0), radius: 0.5 };
    /// assert_ne!(ahead.test(&f), Containment::Outside);
    /// ```
    pub fn test(&self, frustum: &PortalFrustum) -> Containment {
        match *self {
            Bounds::Sphere { center, radius } => frustum.test_sphere(center, radius),
            Bounds::Aabb { min, max } => frustum.test_aabb(min, max),
        }
    }

    pub(crate) fn of_points(points: &[Vec3]) -> Bounds {
        let min = points.iter().copied().fold(Vec3::INFINITY, Vec3::min);
        let max = points.iter().copied().fold(Vec3::NEG_INFINITY, Vec3::max);
        Bounds::Aabb { min, max }
    }
}

/// A scene ready to upload: objects and mirrors in the scene's order.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneDrawables {
    /// One per scene object.
    pub objects: Vec<DrawObject>,
    /// The culling volume of each object.
    pub object_bounds: Vec<Bounds>,
    /// One per scene mirror, coloured by the weight of its reflection
    /// (`reflectance`, times `mix` for a shiny mirror).
    pub mirrors: Vec<DrawObject>,
    /// One per scene mirror: its shiny surface, if it has one.
    pub mirror_surfaces: Vec<Option<speculum_scene::Surface>>,
    /// The bounds of each mirror polygon.
    pub mirror_bounds: Vec<Bounds>,
    /// The plane of each mirror (front side positive).
    pub mirror_planes: Vec<Plane>,
    /// The scene's shading.
    pub shading: Shading,
    /// The scene's background.
    pub background: [f32; 3],
    /// Sphere mirrors and water drawn by ray casting (module `raycast`):
    /// their covering meshes, uploaded after `objects`, and their bounds;
    /// empty unless [`SceneDrawables::with_ray_cast_surfaces`] added them.
    pub ray_cast: Vec<DrawObject>,
    /// The culling volume of each of `ray_cast`.
    pub ray_cast_bounds: Vec<Bounds>,
}

impl SceneDrawables {
    /// Converts `scene`; spheres are tessellated for the nearest of `eyes`
    /// (the camera when empty) on an image `height` pixels high.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] naming the object or mirror whose geometry
    /// cannot be drawn (possible only for a hand-built, unvalidated scene).
    pub fn new(scene: &Scene, eyes: &[Vec3], height: u32) -> Result<SceneDrawables, GpuError> {
        let camera = &scene.camera;
        let focal_px = 0.5 * height as f32 / (0.5 * camera.fov_y()).tan();
        let eyes: Vec<Vec3> = if eyes.is_empty() {
            vec![camera.eye]
        } else {
            eyes.to_vec()
        };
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
                } => (
                    huge_faces_split(
                        Mesh::cuboid_checked(*center, *half_extents).map_err(named(what))?,
                        *center,
                        *half_extents,
                        &eyes,
                    ),
                    Bounds::Aabb {
                        min: *center - *half_extents,
                        max: *center + *half_extents,
                    },
                ),
                Shape::Sphere { center, radius } => {
                    let nearest = eyes
                        .iter()
                        .map(|e| e.distance(*center))
                        .fold(f32::INFINITY, f32::min)
                        .max(1.05 * radius);
                    let radius_px =
                        focal_px * radius / (nearest * nearest - radius * radius).sqrt();
                    let mut t =
                        SphereTessellation::for_screen_radius(radius_px, SPHERE_TOLERANCE_PX);
                    if t.rings > MAX_SPHERE_RINGS {
                        t = SphereTessellation {
                            segments: 2 * MAX_SPHERE_RINGS,
                            rings: MAX_SPHERE_RINGS,
                        };
                    }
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
        let mut mirror_bounds = Vec::with_capacity(scene.mirrors.len());
        let mut mirror_planes = Vec::with_capacity(scene.mirrors.len());
        for (i, mirror) in scene.mirrors.iter().enumerate() {
            let what = format!("mirrors[{i}]");
            let plane =
                Plane::from_polygon(&mirror.vertices).ok_or_else(|| GpuError::InvalidInput {
                    what: what.clone(),
                    reason: "degenerate polygon".into(),
                })?;
            let weight = mirror.surface.as_ref().map_or(1.0, |s| s.mix);
            mirrors.push(DrawObject {
                mesh: Mesh::polygon(&mirror.vertices, plane.normal).map_err(named(what))?,
                color: (weight * mirror.reflectance).to_array(),
            });
            mirror_bounds.push(Bounds::of_points(&mirror.vertices));
            mirror_planes.push(plane);
        }
        let shading = match scene.shading {
            speculum_scene::Shading::Unlit => Shading::Unlit,
            speculum_scene::Shading::Lambert(light) => Shading::Lambert {
                direction_to_light: light.direction_to_light,
                ambient: light.ambient,
            },
        };
        shading.validate()?;
        Ok(SceneDrawables {
            objects,
            object_bounds,
            mirrors,
            mirror_surfaces: scene.mirrors.iter().map(|m| m.surface.clone()).collect(),
            mirror_bounds,
            mirror_planes,
            shading,
            background: scene.background.to_array(),
            ray_cast: Vec::new(),
            ray_cast_bounds: Vec::new(),
        })
    }

    /// The same drawables with `scene`'s sphere mirrors and water surfaces
    /// added as ray-cast surfaces ([`crate::raycast::surfaces`]).
    ///
    /// # Errors
    ///
    /// Those of [`crate::raycast::surfaces`].
    pub fn with_ray_cast_surfaces(mut self, scene: &Scene) -> Result<SceneDrawables, GpuError> {
        let (meshes, bounds) = crate::raycast::surfaces(scene)?.into_iter().unzip();
        self.ray_cast = meshes;
        self.ray_cast_bounds = bounds;
        Ok(self)
    }
}

/// A box whose faces are thousands of times longer than their distance from
/// the nearest eye (a ground plane modelled as a huge box) split into a
/// grid, so that no triangle is more than `HUGE_FACE_RATIO` times that
/// distance (up to the subdivision cap): rasterisers interpolate depth in
/// f32, and across such a triangle the error hides nearby surfaces, such as
/// a mirror lying just above a ground box of half-extent 1e5.
fn huge_faces_split(mesh: Mesh, center: Vec3, half: Vec3, eyes: &[Vec3]) -> Mesh {
    const HUGE_FACE_RATIO: f32 = 1000.0;
    let nearest = eyes
        .iter()
        .map(|e| ((*e - center).abs() - half).max(Vec3::ZERO).length())
        .fold(f32::INFINITY, f32::min)
        .max(1e-3);
    let max_edge = HUGE_FACE_RATIO * nearest;
    if 2.0 * half.max_element() > max_edge {
        crate::curved::subdivide(&mesh, max_edge)
    } else {
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert_eq!(d.mirrors[0].color, [0.5, 0.6, 0.7]);
        // The mirror faces +z: its plane is z = -2, i.e. (0, 0, 1) . x + 2 = 0.
        let p = d.mirror_planes[0];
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
