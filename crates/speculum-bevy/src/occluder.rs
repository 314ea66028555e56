//! The `Occluder` component: an opaque volume behind which the planner may
//! find a pass hidden, and the core's occluder for an entity.
//!
//! ```text
//! Occluder::MeshBounds     speculum::transformed_aabb(world_from_local, local box of the mesh)
//! Occluder::World(shape)   shape, in world space, whatever the entity's transform
//! ```

use bevy::camera::primitives::Aabb;
use bevy::prelude::*;

/// Makes an entity an occluder of the plan: a reflection or portal pass
/// whose whole window is hidden behind occluders, seen from its parent's
/// eye, is not drawn (counted in
/// [`Pruned::occluded`](speculum::plan::Pruned::occluded)). It changes
/// nothing the camera sees, only what is drawn to show it.
///
/// The occluder must be opaque everywhere inside it: the planner takes
/// every point of it for one that stops light.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub enum Occluder {
    /// The world box around the entity's mesh: its local bounds under its
    /// `GlobalTransform` ([`speculum::transformed_aabb`]). Right only for a
    /// mesh that fills that box: an axis-aligned [`Cuboid`] turned by
    /// quarter turns at most. A turned box or a sphere needs
    /// [`Occluder::World`] with a shape inside it.
    #[default]
    MeshBounds,
    /// A box or ball given in world space (the entity's transform does not
    /// move it).
    World(speculum::plan::Occluder),
}

/// Why an occluder entity makes no occluder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OccluderError {
    /// [`Occluder::MeshBounds`] on an entity whose mesh has no positions.
    NoBounds,
    /// The world box is flat on an axis or not finite (a plane's mesh, a
    /// zero scale): it hides nothing.
    NoVolume,
}

impl core::fmt::Display for OccluderError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            OccluderError::NoBounds => {
                f.write_str("Occluder::MeshBounds on a mesh without positions")
            }
            OccluderError::NoVolume => {
                f.write_str("the occluder's world box is flat or not finite")
            }
        }
    }
}

impl std::error::Error for OccluderError {}

impl Occluder {
    /// The core's occluder for an entity with this component, a mesh of
    /// local bounds `local` (`None`: the mesh has none) and world
    /// transform `world`.
    ///
    /// ```
    /// use bevy::camera::primitives::Aabb;
    /// use bevy::prelude::*;
    /// use speculum_bevy::{Occluder, OccluderError};
    /// // A unit cube doubled and moved to (1, 2, 3): the box [0, 2] x [1, 3] x [2, 4].
    /// let world = GlobalTransform::from(Transform::from_xyz(1.0, 2.0, 3.0).with_scale(Vec3::splat(2.0)));
    /// let cube = Aabb::from_min_max(Vec3::splat(-0.5), Vec3::splat(0.5));
    /// let occluder = Occluder::MeshBounds.world_occluder(Some(&cube), &world).unwrap();
    /// assert_eq!(occluder.bounds(), (Vec3::new(0.0, 1.0, 2.0), Vec3::new(2.0, 3.0, 4.0)));
    /// // A plane's box is flat.
    /// let plane = Aabb::from_min_max(Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0));
    /// assert_eq!(Occluder::MeshBounds.world_occluder(Some(&plane), &world),
    ///            Err(OccluderError::NoVolume));
    /// ```
    ///
    /// # Errors
    ///
    /// [`OccluderError`] for [`Occluder::MeshBounds`] without bounds, or
    /// with a world box that has no volume.
    pub fn world_occluder(
        &self,
        local: Option<&Aabb>,
        world: &GlobalTransform,
    ) -> Result<speculum::plan::Occluder, OccluderError> {
        match self {
            Occluder::World(shape) => Ok(*shape),
            Occluder::MeshBounds => {
                let aabb = local.ok_or(OccluderError::NoBounds)?;
                let (c, h) = (Vec3::from(aabb.center), Vec3::from(aabb.half_extents));
                let (min, max) = speculum::transformed_aabb(world.to_matrix(), c - h, c + h);
                speculum::plan::Occluder::aabb(min, max).ok_or(OccluderError::NoVolume)
            }
        }
    }
}
