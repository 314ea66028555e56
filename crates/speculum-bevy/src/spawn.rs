//! A speculum scene file spawned into a Bevy world.

use bevy::asset::RenderAssetUsages;
use bevy::camera::Hdr;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use speculum_scene::scene::Shape;
use speculum_scene::surface::SurfaceBase;

use crate::materials::SceneObjectMaterial;
use crate::mirror::{Mirror, MirrorSurface};
use crate::occluder::Occluder;
use crate::passes::SpeculumCamera;
use crate::portal::Portal;
use crate::projection::ScenePerspective;
use crate::settings::SpeculumSettings;

/// Subdivisions of a sphere's icosphere: 20 480 triangles, whose silhouette
/// is within 1.5e-4 of the radius of the sphere's.
pub const SPHERE_SUBDIVISIONS: u32 = 5;

/// What [`spawn_scene`] made.
#[derive(Clone, Debug, PartialEq)]
pub struct SpawnedScene {
    /// The scene's camera ([`SpeculumCamera`]); give it a render target
    /// (the primary window by default, or an image).
    pub camera: Entity,
    /// One entity per object, in the scene's order.
    pub objects: Vec<Entity>,
    /// One entity per planar mirror, in the scene's order.
    pub mirrors: Vec<Entity>,
    /// One entity per portal, in the scene's order.
    pub portals: Vec<Entity>,
}

/// A part of a scene this crate does not draw, named by its path in the
/// scene file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnsupportedScene {
    /// Where, e.g. `mirrors[2].surface.texture`.
    pub path: String,
    /// What is missing.
    pub why: &'static str,
}

impl core::fmt::Display for UnsupportedScene {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}: {} (speculum-bevy)", self.path, self.why)
    }
}

impl std::error::Error for UnsupportedScene {}

/// Checks that speculum-bevy draws everything in `scene`: planar mirrors
/// without magnification, roughness or surface textures, and portals; no
/// sphere mirrors or water.
///
/// # Errors
///
/// The first part it does not draw.
pub fn check_supported(scene: &speculum_scene::Scene) -> Result<(), UnsupportedScene> {
    if !scene.sphere_mirrors.is_empty() {
        return Err(UnsupportedScene {
            path: "sphere mirrors".into(),
            why: "curved mirrors are not drawn here, only planar ones",
        });
    }
    if !scene.water.is_empty() {
        return Err(UnsupportedScene {
            path: "water".into(),
            why: "refraction is not drawn here",
        });
    }
    for (i, mirror) in scene.mirrors.iter().enumerate() {
        if mirror.magnify != 0.0 {
            return Err(UnsupportedScene {
                path: format!("mirrors[{i}].magnify"),
                why: "magnifying mirrors are not drawn here",
            });
        }
        if mirror.roughness > 0.0 {
            return Err(UnsupportedScene {
                path: format!("mirrors[{i}].roughness"),
                why: "glossy (rough) mirrors are not drawn here; `speculum trace` renders them",
            });
        }
        if let Some(surface) = &mirror.surface
            && matches!(surface.base, SurfaceBase::Texture(_))
        {
            return Err(UnsupportedScene {
                path: format!("mirrors[{i}].surface.texture"),
                why: "textured mirror surfaces are not drawn here (a surface colour is)",
            });
        }
    }
    Ok(())
}

/// A Bevy mesh of world-space triangles, each with its own normal.
fn triangle_mesh(triangles: impl Iterator<Item = ([Vec3; 3], Vec3)>) -> Mesh {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for (vertices, normal) in triangles {
        for v in vertices {
            positions.push(v.to_array());
            normals.push(normal.to_array());
        }
    }
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
}

/// A mirror polygon's mesh around its centroid: a fan, counter-clockwise
/// seen from the front like the polygon.
fn mirror_mesh(vertices: &[Vec3], centroid: Vec3, normal: Vec3) -> Mesh {
    let positions: Vec<[f32; 3]> = vertices
        .iter()
        .map(|v| (*v - centroid).to_array())
        .collect();
    let normals = vec![normal.to_array(); vertices.len()];
    let indices: Vec<u32> = speculum::polygon_fan(vertices.len()).flatten().collect();
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_indices(Indices::U32(indices))
}

/// The scene's portals as [`Portal`] entities: a `Rectangle` mesh of the
/// portal's size placed in its frame (`+x` right, `+y` up, `+z` the
/// normal), so that the plugin finds the scene's rectangle again, up side
/// included.
fn spawn_portals(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    scene: &speculum_scene::Scene,
) -> Vec<Entity> {
    let portals: Vec<Entity> = scene
        .portals
        .iter()
        .map(|_| commands.spawn_empty().id())
        .collect();
    for (portal, &entity) in scene.portals.iter().zip(&portals) {
        let r = &portal.rectangle;
        let size = 2.0 * r.half_size;
        commands.entity(entity).insert((
            Mesh3d(meshes.add(Rectangle::new(size.x, size.y))),
            Transform::from_translation(r.center)
                .with_rotation(Quat::from_mat3(&Mat3::from_cols(r.right, r.up, r.normal))),
            Portal {
                // A validated scene's `to` is another portal; a hand-built
                // one's out of range leads nowhere (a problem, no panic).
                to: portals.get(portal.to).copied().unwrap_or(entity),
                transmittance: portal.transmittance,
            },
            Name::new(format!("speculum portal {}", portal.id)),
        ));
    }
    portals
}

/// Spawns `scene`: its camera (a [`SpeculumCamera`] with the scene's pose,
/// field of view, near and far planes as a [`ScenePerspective`], HDR, no
/// tonemapping or dithering, so that colours are the scene's linear
/// values), its objects (boxes, icospheres of [`SPHERE_SUBDIVISIONS`],
/// meshes) with [`SceneObjectMaterial`]s under the scene's shading (each
/// box and sphere an [`Occluder`] of its own shape, as
/// [`Scene::plan_occluders`](speculum_scene::Scene::plan_occluders) makes
/// them for `speculum plan`), its
/// mirrors as [`Mirror`] entities (a surface colour shaded as the scene
/// format shades it), its portals as [`Portal`] entities, the background as the [`ClearColor`] and its
/// `max_bounces` in the [`SpeculumSettings`] (other settings kept).
///
/// # Errors
///
/// [`check_supported`]'s, before anything is spawned; a camera the core
/// cannot look through (`eye` at `target`) is refused by the scene file's
/// own checks.
pub fn spawn_scene(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<SceneObjectMaterial>,
    settings: Option<&SpeculumSettings>,
    scene: &speculum_scene::Scene,
) -> Result<SpawnedScene, UnsupportedScene> {
    check_supported(scene)?;
    let cam = &scene.camera;
    let view = speculum::look_at(cam.eye, cam.target, cam.up).ok_or(UnsupportedScene {
        path: "camera".into(),
        why: "the camera has no view (eye at target, or up along the view)",
    })?;
    commands.insert_resource(ClearColor(Color::LinearRgba(LinearRgba::rgb(
        scene.background.x,
        scene.background.y,
        scene.background.z,
    ))));
    commands.insert_resource(SpeculumSettings {
        max_bounces: scene.max_bounces as usize,
        ..settings.cloned().unwrap_or_default()
    });
    let camera = commands
        .spawn((
            Camera3d::default(),
            Projection::custom(ScenePerspective {
                fov_y: cam.fov_y_deg.to_radians(),
                aspect: cam.width as f32 / cam.height as f32,
                near: cam.near,
                far: cam.far,
            }),
            Transform::from_matrix(view.inverse()),
            Hdr,
            Tonemapping::None,
            DebandDither::Disabled,
            SpeculumCamera,
            Name::new("speculum scene camera"),
        ))
        .id();

    let mut objects = Vec::with_capacity(scene.objects.len());
    for object in &scene.objects {
        let material = materials.add(SceneObjectMaterial::new(object.color, &scene.shading));
        let (mesh, transform) = match &object.shape {
            Shape::Box {
                center,
                half_extents,
            } => (
                Mesh::from(Cuboid::new(
                    2.0 * half_extents.x,
                    2.0 * half_extents.y,
                    2.0 * half_extents.z,
                )),
                Transform::from_translation(*center),
            ),
            Shape::Sphere { center, radius } => (
                Sphere::new(*radius)
                    .mesh()
                    .ico(SPHERE_SUBDIVISIONS)
                    .map_err(|_| UnsupportedScene {
                        path: "objects".into(),
                        why: "a sphere could not be tessellated",
                    })?,
                Transform::from_translation(*center),
            ),
            Shape::Mesh(mesh) => (
                triangle_mesh(mesh.triangles.iter().map(|t| (t.vertices, t.normal))),
                Transform::IDENTITY,
            ),
        };
        let mut entity = commands.spawn((
            Mesh3d(meshes.add(mesh)),
            MeshMaterial3d(material),
            transform,
        ));
        // The occluders of `speculum plan` (Scene::plan_occluders): each
        // box and sphere, as the scene gives it (a sphere's ball, not its
        // mesh's box).
        if let Some(occluder) = object.shape.plan_occluder() {
            entity.insert(Occluder::World(occluder));
        }
        objects.push(entity.id());
    }

    let mut mirrors = Vec::with_capacity(scene.mirrors.len());
    for mirror in &scene.mirrors {
        let centroid = mirror.centroid();
        let surface = mirror.surface.as_ref().and_then(|s| match s.base {
            SurfaceBase::Color(color) => Some(MirrorSurface {
                color: scene.shading.shade(color, mirror.normal),
                mix: s.mix,
            }),
            SurfaceBase::Texture(_) => None,
        });
        mirrors.push(
            commands
                .spawn((
                    Mesh3d(meshes.add(mirror_mesh(&mirror.vertices, centroid, mirror.normal))),
                    Transform::from_translation(centroid),
                    Mirror {
                        reflectance: mirror.reflectance,
                        surface,
                    },
                ))
                .id(),
        );
    }
    let portals = spawn_portals(commands, meshes, scene);
    Ok(SpawnedScene {
        camera,
        objects,
        mirrors,
        portals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `scenes/glossy.json` has a rough floor (its first mirror, 0.2): it is
    /// named; with every roughness set to 0 the scene is drawn.
    #[test]
    fn glossy_mirrors_are_refused_by_name() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/glossy.json");
        let mut scene = speculum_scene::Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let first = scene
            .mirrors
            .iter()
            .position(|m| m.roughness > 0.0)
            .expect("a rough mirror in glossy.json");
        let err = check_supported(&scene).unwrap_err();
        assert_eq!(err.path, format!("mirrors[{first}].roughness"));
        assert!(err.to_string().contains("glossy"), "{err}");
        for mirror in &mut scene.mirrors {
            mirror.roughness = 0.0;
        }
        assert_eq!(check_supported(&scene), Ok(()));
    }
}
