//! The `Portal` component and the world rectangle of a portal entity's
//! mesh.
//!
//! ```text
//! outline  v0 v1 v2 v3, counter-clockwise seen from the front (speculum::mesh_outline)
//! sides    e_k = v_{k+1} - v_k: a rectangle when e0 = -e2, e1 = -e3 and e0 . e1 = 0
//!          (each to 1e-4 of the longest side)
//! normal   speculum::convex_polygon_plane(outline)
//! up       the side direction (+-e0, +-e1) nearest the entity's +y in world space,
//!          or, where +y is the normal (a Plane3d), nearest its -z
//! rectangle speculum::Rectangle::new(mean of v_k, normal, up, (|right side|, |up side|) / 2)
//! ```

use bevy::mesh::Mesh;
use bevy::prelude::*;

use crate::mirror::{MirrorMeshError, world_outline};

/// How far, as a fraction of its longest side, a portal's outline may be
/// from a rectangle, and a portal's size from its exit's.
pub(crate) const RECTANGLE_TOLERANCE: f32 = 1e-4;

/// Makes an entity's mesh a one-sided rectangular portal: what its front
/// shows is what the front of the portal entity [`to`](Self::to) looks
/// out on, times [`transmittance`](Self::transmittance), as the scene
/// format's portals (`docs/scene-format.md`, "Portals").
///
/// The mesh must be a flat rectangle (a `Rectangle`, a `Plane3d`, any
/// triangulation of one), of the same size as its exit's. Its front is the
/// side from which its triangles run counter-clockwise (a `Rectangle`'s
/// `+z`, a `Plane3d`'s `+y`); from behind it is black. Its up side, about
/// which a passage turns half a turn, is the one nearest the entity's
/// `+y` (for a `Plane3d`, whose `+y` is its normal, the one nearest its
/// `-z`). A passage counts as a bounce
/// ([`SpeculumSettings::max_bounces`](crate::SpeculumSettings::max_bounces));
/// past the last one, or where the planner pruned it, the portal is black.
/// The plugin gives the entity a [`MirrorMaterial`](crate::MirrorMaterial)
/// of its own, replacing a `MeshMaterial3d<StandardMaterial>` it may have.
///
/// ```
/// use bevy::prelude::*;
/// use speculum_bevy::Portal;
///
/// let mut world = World::new();
/// // Two doors, 1 x 2, a pair: each leads to the other.
/// let blue = world.spawn(Transform::from_xyz(0.0, 1.0, -3.0)).id();
/// let orange = world
///     .spawn(Transform::from_xyz(3.0, 1.0, 0.0).with_rotation(Quat::from_rotation_y(-1.5707964)))
///     .id();
/// world.entity_mut(blue).insert(Portal::new(orange));
/// world.entity_mut(orange).insert(Portal::new(blue));
/// assert_eq!(world.get::<Portal>(blue).unwrap().transmittance, Vec3::ONE);
/// ```
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Portal {
    /// The portal entity rays come out of: another [`Portal`], of the same
    /// size.
    pub to: Entity,
    /// Linear RGB in `[0, 1]`: the weight of what the portal shows.
    pub transmittance: Vec3,
}

impl Portal {
    /// A clear portal leading to `to`.
    pub fn new(to: Entity) -> Portal {
        Portal {
            to,
            transmittance: Vec3::ONE,
        }
    }
}

/// Why a portal entity makes no portal.
#[derive(Clone, Debug, PartialEq)]
pub enum PortalMeshError {
    /// The mesh makes no flat convex outline ([`MirrorMeshError`]).
    Mesh(MirrorMeshError),
    /// The outline is not a rectangle.
    NotRectangle {
        /// How many corners the outline has.
        corners: usize,
    },
    /// A transmittance channel is outside `[0, 1]` or not a number.
    Transmittance,
    /// The `to` entity is not a portal the plugin plans (no [`Portal`],
    /// its mesh not loaded, or itself left out).
    ExitNotPortal {
        /// The `to` entity.
        exit: Entity,
    },
    /// The `to` entity is the portal itself.
    ExitIsEntry,
    /// The portal and its exit differ in size (a portal does not scale).
    SizesDiffer {
        /// The `to` entity.
        exit: Entity,
        /// This portal's half width and half height.
        half_size: Vec2,
        /// The exit's.
        exit_half_size: Vec2,
    },
}

impl core::fmt::Display for PortalMeshError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            PortalMeshError::Mesh(e) => e.fmt(f),
            PortalMeshError::NotRectangle { corners } => write!(
                f,
                "the mesh is not a rectangle (its outline has {corners} corners, or its sides \
                 are not square)"
            ),
            PortalMeshError::Transmittance => {
                f.write_str("the transmittance must lie in [0, 1] on every channel")
            }
            PortalMeshError::ExitNotPortal { exit } => {
                write!(f, "its `to`, entity {exit}, is not a portal drawn here")
            }
            PortalMeshError::ExitIsEntry => f.write_str("its `to` is the portal itself"),
            PortalMeshError::SizesDiffer {
                exit,
                half_size,
                exit_half_size,
            } => write!(
                f,
                "its half size {half_size} differs from that of its exit, entity {exit} \
                 ({exit_half_size}): a portal does not scale"
            ),
        }
    }
}

impl std::error::Error for PortalMeshError {}

/// The world rectangle of a portal entity's mesh under `world_from_local`
/// (see the module docs).
///
/// ```
/// use bevy::prelude::*;
/// use speculum_bevy::{PortalMeshError, world_portal};
///
/// // A 2 x 4 Rectangle (facing +z) turned to face +x at (0, 1, 0).
/// let mesh = Rectangle::new(2.0, 4.0).mesh().build();
/// let at = GlobalTransform::from(
///     Transform::from_xyz(0.0, 1.0, 0.0).with_rotation(Quat::from_rotation_y(std::f32::consts::FRAC_PI_2)),
/// );
/// let r = world_portal(&mesh, &at).unwrap();
/// assert!(r.normal.abs_diff_eq(Vec3::X, 1e-6) && r.up.abs_diff_eq(Vec3::Y, 1e-6));
/// assert!(r.center.abs_diff_eq(Vec3::Y, 1e-6));
/// assert!(r.half_size.abs_diff_eq(Vec2::new(1.0, 2.0), 1e-6));
/// // A hexagon is no portal.
/// let hexagon = RegularPolygon::new(1.0, 6).mesh().build();
/// assert_eq!(world_portal(&hexagon, &at), Err(PortalMeshError::NotRectangle { corners: 6 }));
/// ```
///
/// # Errors
///
/// [`PortalMeshError::Mesh`] when the mesh is not a flat convex triangle
/// list, [`PortalMeshError::NotRectangle`] when its outline is no
/// rectangle.
pub fn world_portal(
    mesh: &Mesh,
    world_from_local: &GlobalTransform,
) -> Result<speculum::Rectangle, PortalMeshError> {
    let outline = world_outline(mesh, world_from_local).map_err(PortalMeshError::Mesh)?;
    let not_rectangle = PortalMeshError::NotRectangle {
        corners: outline.len(),
    };
    let [v0, v1, v2, v3] = outline[..] else {
        return Err(not_rectangle);
    };
    let (e0, e1, e2, e3) = (v1 - v0, v2 - v1, v3 - v2, v0 - v3);
    let longest = e0.length().max(e1.length());
    let tolerance = RECTANGLE_TOLERANCE * longest;
    let square = e0.dot(e1).abs() <= tolerance * longest;
    if !((e0 + e2).length() <= tolerance && (e1 + e3).length() <= tolerance && square) {
        return Err(not_rectangle);
    }
    let plane = speculum::convex_polygon_plane(&outline).map_err(|_| not_rectangle.clone())?;
    let up = up_side(world_from_local, plane.normal, [e0, e1]);
    let along_up = |e: Vec3| e.normalize_or_zero().dot(up).abs() > 0.5;
    let (up_length, right_length) = if along_up(e0) {
        (e0.length(), e1.length())
    } else {
        (e1.length(), e0.length())
    };
    let center = (v0 + v1 + v2 + v3) / 4.0;
    speculum::Rectangle::new(
        center,
        plane.normal,
        up,
        Vec2::new(right_length, up_length) / 2.0,
    )
    .ok_or(not_rectangle)
}

/// The side direction of `sides` (either sign) nearest the entity's `+y`,
/// or its `-z` where `+y` is along `normal`.
fn up_side(world_from_local: &GlobalTransform, normal: Vec3, sides: [Vec3; 2]) -> Vec3 {
    let y = world_from_local.up().as_vec3();
    let hint = if y.cross(normal).length() > 1e-3 {
        y
    } else {
        world_from_local.forward().as_vec3()
    };
    let candidates = sides.iter().flat_map(|e| {
        let d = e.normalize_or_zero();
        [d, -d]
    });
    candidates
        .max_by(|a, b| a.dot(hint).total_cmp(&b.dot(hint)))
        .unwrap_or(Vec3::Y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::asset::RenderAssetUsages;
    use bevy::mesh::{Indices, PrimitiveTopology};

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    /// A quad of the four `corners`, two triangles counter-clockwise seen
    /// from +z.
    fn quad(corners: [Vec3; 4]) -> Mesh {
        Mesh::new(
            PrimitiveTopology::TriangleList,
            RenderAssetUsages::default(),
        )
        .with_inserted_attribute(
            Mesh::ATTRIBUTE_POSITION,
            corners.map(|c| c.to_array()).to_vec(),
        )
        .with_inserted_indices(Indices::U32(vec![0, 1, 2, 0, 2, 3]))
    }

    /// A Plane3d (facing +y) 4 wide along x and 2 deep along z: its +y is
    /// its normal, so its up side is the one towards -z, the right side
    /// cross(-z, +y) = +x: half sizes (2, 1).
    #[test]
    fn plane_up_is_minus_z() {
        let mesh = Plane3d::default().mesh().size(4.0, 2.0).build();
        let r = world_portal(&mesh, &GlobalTransform::IDENTITY).unwrap();
        assert!(close(r.normal, Vec3::Y), "{}", r.normal);
        assert!(close(r.up, Vec3::NEG_Z), "{}", r.up);
        assert!(close(r.right, Vec3::X), "{}", r.right);
        assert!((r.half_size - Vec2::new(2.0, 1.0)).length() < 1e-5);
    }

    /// A rectangle turned in its plane by 30 degrees keeps the side
    /// nearest +y as up; a parallelogram (a sheared square) and a
    /// trapezoid are no rectangles.
    #[test]
    fn rectangles_and_not() {
        let turn = Quat::from_rotation_z(30f32.to_radians());
        let mesh = Rectangle::new(2.0, 1.0).mesh().build();
        let r = world_portal(&mesh, &GlobalTransform::from_rotation(turn)).unwrap();
        assert!(close(r.up, turn * Vec3::Y), "{}", r.up);
        assert!((r.half_size - Vec2::new(1.0, 0.5)).length() < 1e-5);
        let sheared = quad([
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.5, 1.0, 0.0),
            Vec3::new(0.5, 1.0, 0.0),
        ]);
        let trapezoid = quad([
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.5, 1.0, 0.0),
            Vec3::new(0.5, 1.0, 0.0),
        ]);
        for mesh in [sheared, trapezoid] {
            assert_eq!(
                world_portal(&mesh, &GlobalTransform::IDENTITY),
                Err(PortalMeshError::NotRectangle { corners: 4 })
            );
        }
    }
}
