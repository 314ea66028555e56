//! The `Mirror` component and the world polygon of a mirror entity's mesh.

use bevy::mesh::{Indices, Mesh, PrimitiveTopology, VertexAttributeValues};
use bevy::prelude::*;

/// Makes an entity's mesh a one-sided planar mirror.
///
/// The mesh must be flat and convex: a rectangle (`Plane3d`, `Rectangle`),
/// a regular or convex polygon, any triangulation of one
/// ([`speculum::mesh_outline`] finds its outline). It reflects on the side
/// from which its triangles run counter-clockwise (a `Plane3d` mesh's `+y`,
/// a `Rectangle`'s `+z`); from behind it is black.
///
/// The front shows `mix * reflectance * reflected + (1 - mix) * surface`
/// (the scene format's shiny mirror, with `surface` the colour shown, not
/// lit); with no surface, `reflectance * reflected`. Past the last bounce
/// the reflection is black. The plugin gives the entity its own
/// [`MirrorMaterial`](crate::MirrorMaterial), replacing a
/// `MeshMaterial3d<StandardMaterial>` it may have.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct Mirror {
    /// Linear RGB reflectance in `[0, 1]`: the weight of what the mirror
    /// reflects.
    pub reflectance: Vec3,
    /// An optional surface colour mixed with the reflection.
    pub surface: Option<MirrorSurface>,
}

impl Default for Mirror {
    /// A 90 % grey mirror.
    fn default() -> Mirror {
        Mirror {
            reflectance: Vec3::splat(0.9),
            surface: None,
        }
    }
}

impl Mirror {
    /// A plain mirror of reflectance `reflectance`.
    pub fn new(reflectance: Vec3) -> Mirror {
        Mirror {
            reflectance,
            surface: None,
        }
    }

    /// The weight of the reflected colour, `mix * reflectance` (`mix` is 1
    /// without a surface).
    pub fn reflection_weight(&self) -> Vec3 {
        let mix = self.surface.map_or(1.0, |s| s.mix);
        mix * self.reflectance
    }

    /// The colour the mirror adds of its own, `(1 - mix) * color`.
    pub fn surface_term(&self) -> Vec3 {
        self.surface.map_or(Vec3::ZERO, |s| (1.0 - s.mix) * s.color)
    }
}

/// A mirror's own colour, as the scene format's `surface`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MirrorSurface {
    /// Linear RGB in `[0, 1]`, shown as it is (not lit).
    pub color: Vec3,
    /// In `[0, 1]`: 1 is a plain mirror, 0 shows only `color`.
    pub mix: f32,
}

/// Why a mirror entity's mesh makes no mirror.
#[derive(Clone, Debug, PartialEq)]
pub enum MirrorMeshError {
    /// The mesh is not a triangle list.
    NotTriangles,
    /// The mesh has no `f32x3` positions.
    NoPositions,
    /// The mesh has no convex outline, or the outline makes no mirror.
    Outline(String),
}

impl core::fmt::Display for MirrorMeshError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            MirrorMeshError::NotTriangles => f.write_str("the mesh is not a triangle list"),
            MirrorMeshError::NoPositions => f.write_str("the mesh has no Float32x3 positions"),
            MirrorMeshError::Outline(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for MirrorMeshError {}

/// The mesh's convex outline in world space under `world_from_local`
/// (counter-clockwise seen from the front) and the core's mirror for it.
///
/// # Errors
///
/// [`MirrorMeshError`] when the mesh is not a flat convex triangle list or
/// its transformed outline makes no mirror (a zero scale, a reflectance
/// out of range).
pub fn world_mirror(
    mesh: &Mesh,
    world_from_local: &GlobalTransform,
    mirror: &Mirror,
) -> Result<speculum::plan::Mirror, MirrorMeshError> {
    let outline = world_outline(mesh, world_from_local)?;
    // The planner's weight of the reflection (for pruning dim passes) is
    // what the mirror multiplies the reflected colour by.
    speculum::plan::Mirror::new(outline, mirror.reflection_weight())
        .map_err(|e| MirrorMeshError::Outline(e.to_string()))
}

/// The convex outline of a flat mesh in world space under
/// `world_from_local`, counter-clockwise seen from the front
/// ([`speculum::mesh_outline`]).
pub(crate) fn world_outline(
    mesh: &Mesh,
    world_from_local: &GlobalTransform,
) -> Result<Vec<Vec3>, MirrorMeshError> {
    if mesh.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err(MirrorMeshError::NotTriangles);
    }
    let Some(VertexAttributeValues::Float32x3(local)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION)
    else {
        return Err(MirrorMeshError::NoPositions);
    };
    let positions: Vec<Vec3> = local
        .iter()
        .map(|p| world_from_local.transform_point(Vec3::from_array(*p)))
        .collect();
    let flat: Vec<u32> = match mesh.indices() {
        Some(Indices::U16(i)) => i.iter().map(|&k| u32::from(k)).collect(),
        Some(Indices::U32(i)) => i.clone(),
        None => (0..positions.len() as u32).collect(),
    };
    let triangles: Vec<[u32; 3]> = flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
    speculum::mesh_outline(&positions, &triangles)
        .map_err(|e| MirrorMeshError::Outline(e.to_string()))
}
