//! The portal entities as the core plans them: each mesh's world
//! rectangle ([`world_portal`]), then the links checked (each leads to
//! another planned portal of the same size), entity by entity, so that a
//! bad portal is a problem naming it and the core never refuses the frame
//! (its [`check_portals`](speculum::plan::check_portals) passes).
//!
//! ```text
//! left out, with a problem   mesh no rectangle, transmittance out of [0, 1], `to` itself,
//!                            `to` no planned portal, size off its exit's by more than
//!                            RECTANGLE_TOLERANCE (both sides of a pair)
//! left out, silently         mesh not loaded yet, or `to`'s not
//! until nothing more is left out; then each group of linked portals takes its first's size
//! ```

use bevy::prelude::*;
use speculum::plan::Surface;

use super::plan::PlannedMirror;
use crate::materials::MirrorMaterial;
use crate::portal::{Portal, PortalMeshError, RECTANGLE_TOLERANCE, world_portal};
use crate::problem::SpeculumProblem;

/// A portal entity's parts, as a query reads them.
pub(crate) type PortalItem<'a> = (
    Entity,
    &'a Portal,
    &'a Mesh3d,
    &'a GlobalTransform,
    Option<&'a MeshMaterial3d<MirrorMaterial>>,
);

/// The portals of a frame, the core's and the plugin's, index for index.
pub(crate) struct PortalsSeen {
    pub core: Vec<speculum::plan::Portal>,
    pub planned: Vec<PlannedMirror>,
}

/// A portal entity whose mesh makes a portal, before the links are
/// checked.
struct PortalCandidate<'a> {
    item: PortalItem<'a>,
    rectangle: speculum::Rectangle,
}

/// The portal entities whose meshes make portals leading to another such
/// portal of the same size, in the order given: those whose mesh (or
/// whose exit's) is not loaded yet are left out silently, the others that
/// make no portal with a problem each (and then the portals that lead to
/// them). Sizes within [`RECTANGLE_TOLERANCE`] of the exit's are taken as
/// the same (a transform's rounding), the group's first portal's.
pub(crate) fn planned_portals<'a>(
    items: impl IntoIterator<Item = PortalItem<'a>>,
    meshes: &Assets<Mesh>,
    problems: &mut Vec<SpeculumProblem>,
) -> PortalsSeen {
    let mut loading = Vec::new();
    let mut candidates = Vec::new();
    for item in items {
        let (entity, portal, mesh, world, _) = item;
        let Some(data) = meshes.get(&mesh.0) else {
            loading.push(entity);
            continue;
        };
        let checked = world_portal(data, world).and_then(|rectangle| {
            speculum::plan::Portal::new(rectangle, portal.transmittance, 0)
                .map(|_| rectangle)
                .map_err(|_| PortalMeshError::Transmittance)
        });
        match checked {
            Ok(rectangle) => candidates.push(PortalCandidate { item, rectangle }),
            Err(error) => problems.push(SpeculumProblem::PortalLeftOut { entity, error }),
        }
    }
    // Leaving one out can break the link of another: until none breaks.
    loop {
        let index_of = |e: Entity, c: &[PortalCandidate]| c.iter().position(|p| p.item.0 == e);
        let broken = (0..candidates.len()).find_map(|i| {
            let (entity, portal, ..) = candidates[i].item;
            let exit = portal.to;
            if exit == entity {
                return Some((i, Some(PortalMeshError::ExitIsEntry)));
            }
            let Some(j) = index_of(exit, &candidates) else {
                let silent = loading.contains(&exit);
                return Some((
                    i,
                    (!silent).then_some(PortalMeshError::ExitNotPortal { exit }),
                ));
            };
            let (a, b) = (
                candidates[i].rectangle.half_size,
                candidates[j].rectangle.half_size,
            );
            let tolerance = RECTANGLE_TOLERANCE * a.max_element().max(b.max_element());
            ((a - b).abs().max_element() > tolerance).then_some((
                i,
                Some(PortalMeshError::SizesDiffer {
                    exit,
                    half_size: a,
                    exit_half_size: b,
                }),
            ))
        });
        let Some((i, error)) = broken else {
            break;
        };
        // A pair of different sizes: both sides are the problem.
        let back = match error {
            Some(PortalMeshError::SizesDiffer {
                exit,
                half_size,
                exit_half_size,
            }) => index_of(exit, &candidates)
                .filter(|&j| candidates[j].item.1.to == candidates[i].item.0)
                .map(|j| {
                    let error = PortalMeshError::SizesDiffer {
                        exit: candidates[i].item.0,
                        half_size: exit_half_size,
                        exit_half_size: half_size,
                    };
                    (j, Some(error))
                }),
            _ => None,
        };
        let mut gone: Vec<_> = [(i, error)].into_iter().chain(back).collect();
        gone.sort_by_key(|g| std::cmp::Reverse(g.0));
        for (k, error) in gone {
            let entity = candidates.remove(k).item.0;
            match error {
                Some(error) => problems.push(SpeculumProblem::PortalLeftOut { entity, error }),
                None => loading.push(entity),
            }
        }
    }
    let exits: Vec<usize> = candidates
        .iter()
        .map(|c| {
            candidates
                .iter()
                .position(|p| p.item.0 == c.item.1.to)
                .unwrap_or_default()
        })
        .collect();
    same_sizes(&mut candidates, &exits);
    let mut seen = PortalsSeen {
        core: Vec::new(),
        planned: Vec::new(),
    };
    for (k, (c, &to)) in candidates.iter().zip(&exits).enumerate() {
        let (entity, portal, mesh, world, material) = c.item;
        let Ok(core) = speculum::plan::Portal::new(c.rectangle, portal.transmittance, to) else {
            continue;
        };
        seen.planned.push(PlannedMirror {
            entity,
            surface: Surface::Portal(k),
            exit: Some(Surface::Portal(to)),
            polygon: core.vertices().to_vec(),
            mesh: mesh.0.clone(),
            transform: *world,
            weight: portal.transmittance,
            surface_term: Vec3::ZERO,
            material: material.map(|m| m.0.clone()),
        });
        seen.core.push(core);
    }
    seen
}

/// Gives the portals linked by `exits` (portal `i` leads to `exits[i]`)
/// the half size of the first of their group, so that the core finds a
/// portal and its exit of the same size.
fn same_sizes(candidates: &mut [PortalCandidate], exits: &[usize]) {
    let mut group: Vec<usize> = (0..exits.len()).collect();
    let mut changed = true;
    while changed {
        changed = false;
        for (i, &j) in exits.iter().enumerate() {
            let first = group[i].min(group[j]);
            if group[i] != first || group[j] != first {
                (group[i], group[j]) = (first, first);
                changed = true;
            }
        }
    }
    for i in 0..candidates.len() {
        candidates[i].rectangle.half_size = candidates[group[i]].rectangle.half_size;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pair of portals whose sizes differ by a transform's rounding (1
    /// and 1 + 1e-6) is planned, both of the first's size; one leading to
    /// a portal whose mesh is not loaded yet is left out silently.
    #[test]
    fn portal_sizes_within_rounding() {
        let mut meshes = Assets::<Mesh>::default();
        let one = Mesh3d(meshes.add(Rectangle::new(2.0, 2.0)));
        let nearly = Mesh3d(meshes.add(Rectangle::new(2.0 + 2e-6, 2.0)));
        let unloaded = Mesh3d(Handle::default());
        let e = |i| Entity::from_raw_u32(i).unwrap();
        let (a, b) = (
            GlobalTransform::from_xyz(0.0, 0.0, -2.0),
            GlobalTransform::from_xyz(3.0, 0.0, 0.0),
        );
        let (to_b, to_a, to_d) = (Portal::new(e(2)), Portal::new(e(1)), Portal::new(e(4)));
        let mut problems = Vec::new();
        let seen = planned_portals(
            [
                (e(1), &to_b, &one, &a, None),
                (e(2), &to_a, &nearly, &b, None),
                (e(3), &to_d, &one, &b, None),
                (e(4), &to_b, &unloaded, &b, None),
            ],
            &meshes,
            &mut problems,
        );
        assert!(problems.is_empty(), "{problems:?}");
        assert_eq!(seen.core.len(), 2);
        assert_eq!(
            seen.core[0].rectangle_frame().half_size,
            seen.core[1].rectangle_frame().half_size
        );
        assert_eq!((seen.core[0].to(), seen.core[1].to()), (1, 0));
        assert_eq!(seen.planned[1].exit, Some(Surface::Portal(0)));
        assert!(speculum::plan::check_portals(&seen.core).is_ok());
    }
}
