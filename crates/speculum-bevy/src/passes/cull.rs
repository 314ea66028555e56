//! Portal culling, after Bevy's visibility check: each pass camera keeps
//! the meshes whose world box meets its pass's portal frustum, and none of
//! the mirror and portal entities (their copies stand in for them).

use std::any::TypeId;

use bevy::camera::primitives::Aabb;
use bevy::camera::visibility::VisibleEntities;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use speculum::{Containment, PortalFrustum};

use super::components::PassCamera;
use crate::frame::SpeculumFrame;
use crate::mirror::Mirror;
use crate::portal::Portal;

/// A mesh a pass may draw: its local box, its place, and whether it is a
/// mirror or portal entity.
type ObjectItem = (
    Option<&'static Aabb>,
    &'static GlobalTransform,
    Has<Mirror>,
    Has<Portal>,
);

/// What culling reads and changes.
#[derive(SystemParam)]
pub(crate) struct PassCulling<'w, 's> {
    frame: ResMut<'w, SpeculumFrame>,
    cameras: Query<'w, 's, (&'static PassCamera, &'static mut VisibleEntities)>,
    objects: Query<'w, 's, ObjectItem>,
}

/// Leaves out of each pass camera's visible meshes those outside its
/// portal frustum, and the mirror and portal entities; counts the first in
/// [`SpeculumFrame::culled`].
pub(crate) fn cull_passes(p: PassCulling) {
    let PassCulling {
        mut frame,
        mut cameras,
        objects,
    } = p;
    let mut culled = 0;
    for (pass, mut visible) in &mut cameras {
        let list = visible.get_mut(TypeId::of::<Mesh3d>());
        list.retain(|&entity| {
            let seen = objects
                .get(entity)
                .map_or(Seen::Kept, |(aabb, world, mirror, portal)| {
                    seen_in_pass(&pass.frustum, aabb, world, mirror || portal)
                });
            culled += usize::from(seen == Seen::Outside);
            seen == Seen::Kept
        });
    }
    frame.culled = culled;
}

/// What a pass does with a mesh Bevy found visible.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Seen {
    /// Drawn: its box meets the frustum, or it has no box to test.
    Kept,
    /// Not drawn: a mirror or portal entity (its copy is).
    Mirror,
    /// Not drawn: its box is outside the frustum.
    Outside,
}

/// Whether a pass with portal frustum `frustum` draws a mesh with local
/// box `aabb` at `world`.
pub(crate) fn seen_in_pass(
    frustum: &PortalFrustum,
    aabb: Option<&Aabb>,
    world: &GlobalTransform,
    is_mirror: bool,
) -> Seen {
    if is_mirror {
        return Seen::Mirror;
    }
    let Some(aabb) = aabb else {
        return Seen::Kept;
    };
    let (min, max) = world_box(aabb, world);
    if frustum.test_aabb(min, max) == Containment::Outside {
        Seen::Outside
    } else {
        Seen::Kept
    }
}

/// The world-space box around a local box under a transform
/// ([`speculum::transformed_aabb`]).
fn world_box(aabb: &Aabb, world: &GlobalTransform) -> (Vec3, Vec3) {
    let (c, h) = (Vec3::from(aabb.center), Vec3::from(aabb.half_extents));
    speculum::transformed_aabb(world.to_matrix(), c - h, c + h)
}

#[cfg(test)]
mod tests {
    use std::f32::consts::FRAC_PI_4;

    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    /// From the eye at the origin through a 2 x 2 window at z = -2: the
    /// frustum is |x|, |y| <= -z / 2 beyond z = -2.
    fn window() -> PortalFrustum {
        let square = [
            Vec3::new(-1.0, -1.0, -2.0),
            Vec3::new(1.0, -1.0, -2.0),
            Vec3::new(1.0, 1.0, -2.0),
            Vec3::new(-1.0, 1.0, -2.0),
        ];
        PortalFrustum::new(Vec3::ZERO, &square).unwrap()
    }

    fn unit_box() -> Aabb {
        Aabb::from_min_max(Vec3::splat(-0.5), Vec3::splat(0.5))
    }

    /// A unit box straight through the window is drawn; moved 5 to the
    /// side (x in [4.5, 5.5] at z = -4, where the frustum ends at x = 2)
    /// or in front of the window (z in [-1.5, -0.5]) it is culled; a mesh
    /// with no box is drawn, a mirror never.
    #[test]
    fn culling_predicate() {
        let f = window();
        let at = |x, z| GlobalTransform::from_xyz(x, 0.0, z);
        let b = unit_box();
        assert_eq!(
            seen_in_pass(&f, Some(&b), &at(0.0, -4.0), false),
            Seen::Kept
        );
        assert_eq!(
            seen_in_pass(&f, Some(&b), &at(5.0, -4.0), false),
            Seen::Outside
        );
        assert_eq!(
            seen_in_pass(&f, Some(&b), &at(0.0, -1.0), false),
            Seen::Outside
        );
        assert_eq!(seen_in_pass(&f, None, &at(5.0, -4.0), false), Seen::Kept);
        assert_eq!(
            seen_in_pass(&f, Some(&b), &at(0.0, -4.0), true),
            Seen::Mirror
        );
        // Half in, half out: drawn.
        assert_eq!(
            seen_in_pass(&f, Some(&b), &at(2.0, -4.0), false),
            Seen::Kept
        );
    }

    /// A unit box turned 45 degrees about y, scaled 2 and moved to
    /// (1, 2, 3): its corners (+-0.5, +-0.5) turn to x, z in
    /// [-sqrt(2) / 2, sqrt(2) / 2], scaled to +-sqrt(2); y to +-1.
    #[test]
    fn world_box_of_a_turned_box() {
        let world = GlobalTransform::from(
            Transform::from_xyz(1.0, 2.0, 3.0)
                .with_rotation(Quat::from_rotation_y(FRAC_PI_4))
                .with_scale(Vec3::splat(2.0)),
        );
        let (min, max) = world_box(&unit_box(), &world);
        let r = std::f32::consts::SQRT_2;
        assert!(close(min, Vec3::new(1.0 - r, 1.0, 3.0 - r)), "{min}");
        assert!(close(max, Vec3::new(1.0 + r, 3.0, 3.0 + r)), "{max}");
    }
}
