//! Planning a frame: the main camera and the mirror entities as the core
//! sees them, the core's plan, and from it the [`PassPlan`]
//! ([`pass_plan`]), with no entity changed. [`plan_frame`] keeps the
//! core's plan in [`SpeculumFrame`] and the `PassPlan` in [`FramePasses`]
//! for the camera and mirror systems, and every problem in the frame's
//! `problems`. The portal entities' links are checked in
//! [`portal_links`](super::portal_links).

use bevy::camera::primitives::{Aabb, MeshAabb};
use bevy::camera::visibility::RenderLayers;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use speculum::plan::Surface;

use super::components::{PassCamera, PassMirror, SpeculumCamera};
use super::plan::{FramePasses, MainView, PassPlan, PlannedMirror, pass_plan};
use super::portal_links::{PortalItem, planned_portals};
use crate::frame::SpeculumFrame;
use crate::materials::MirrorMaterial;
use crate::mirror::{Mirror, world_mirror};
use crate::occluder::Occluder;
use crate::problem::{ProblemLog, SpeculumProblem};
use crate::settings::SpeculumSettings;

/// The core's plan and the plugin's.
struct Planned {
    plan: speculum::plan::Plan,
    passes: PassPlan,
}

type MainCameraItem = (
    &'static Camera,
    &'static GlobalTransform,
    &'static Projection,
    Option<&'static RenderLayers>,
    Option<&'static Msaa>,
    Has<SpeculumCamera>,
);

/// The app's 3D cameras, not the plugin's.
type MainCameraFilter = (With<Camera3d>, Without<PassCamera>, Without<PassMirror>);

/// A mirror entity's parts, as a query reads them.
type MirrorItem<'a> = (
    Entity,
    &'a Mirror,
    &'a Mesh3d,
    &'a GlobalTransform,
    Option<&'a MeshMaterial3d<MirrorMaterial>>,
);

/// An occluder entity's parts, as a query reads them.
type OccluderItem<'a> = (
    Entity,
    &'a Occluder,
    Option<&'a Aabb>,
    Option<&'a Mesh3d>,
    &'a GlobalTransform,
);

/// What planning reads.
#[derive(SystemParam)]
pub(crate) struct PlanInputs<'w, 's> {
    settings: Res<'w, SpeculumSettings>,
    cameras: Query<'w, 's, MainCameraItem, MainCameraFilter>,
    mirrors: Query<'w, 's, MirrorItem<'static>>,
    portals: Query<'w, 's, PortalItem<'static>>,
    occluders: Query<'w, 's, OccluderItem<'static>>,
    meshes: Res<'w, Assets<Mesh>>,
}

/// What planning writes.
#[derive(SystemParam)]
pub(crate) struct PlanOutputs<'w, 's> {
    frame: ResMut<'w, SpeculumFrame>,
    passes: ResMut<'w, FramePasses>,
    log: Local<'s, ProblemLog>,
}

/// Plans this frame: the core's plan into [`SpeculumFrame`], the
/// [`PassPlan`] into [`FramePasses`], and every problem into the frame's
/// `problems` (logged the first time).
pub(crate) fn plan_frame(inputs: PlanInputs, mut out: PlanOutputs) {
    let frame = &mut *out.frame;
    frame.begin();
    out.passes.0 = None;
    match plan(&inputs, &mut frame.problems) {
        Ok(Some(Planned { plan, passes })) => {
            frame.passes_drawn = passes.views.len();
            frame.portal_passes = plan
                .passes()
                .iter()
                .filter(|p| p.portal().is_some())
                .count();
            frame.pruned = plan.pruned();
            frame.plan = Some(plan);
            out.passes.0 = Some(passes);
        }
        Ok(None) => {}
        Err(problem) => frame.problems.push(problem),
    }
    out.log.report(&frame.problems);
}

/// This frame's plans; `Ok(None)` before the main camera has a size. The
/// mirrors left out go to `problems`.
fn plan(
    inputs: &PlanInputs,
    problems: &mut Vec<SpeculumProblem>,
) -> Result<Option<Planned>, SpeculumProblem> {
    let cameras: Vec<_> = inputs.cameras.iter().collect();
    let candidates: Vec<Candidate> = cameras
        .iter()
        .map(|c| Candidate {
            active: c.0.is_active,
            marked: c.5,
        })
        .collect();
    let (camera, transform, projection, layers, msaa, _) = cameras[main_camera(&candidates)?];
    let Some(viewport) = camera.physical_viewport_size() else {
        return Ok(None);
    };
    let core_camera = core_camera(viewport, transform, projection)?;
    let mut sorted: Vec<_> = inputs.mirrors.iter().collect();
    sorted.sort_by_key(|m| m.0);
    let mut mirrors = planned_mirrors(sorted, &inputs.meshes, problems);
    let mut sorted: Vec<_> = inputs.portals.iter().collect();
    sorted.sort_by_key(|p| p.0);
    let portals = planned_portals(sorted, &inputs.meshes, problems);
    let mut sorted: Vec<_> = inputs.occluders.iter().collect();
    sorted.sort_by_key(|o| o.0);
    let occluders = world_occluders(sorted, &inputs.meshes, problems);
    let settings = &inputs.settings;
    let world = speculum::plan::World {
        mirrors: &mirrors.core,
        portals: &portals.core,
        occluders: &occluders,
    };
    let plan = speculum::plan::build_world(
        &core_camera,
        &world,
        settings.max_bounces,
        &settings.budgets,
    )
    .map_err(SpeculumProblem::Planning)?;
    let main = MainView {
        layers: layers.cloned().unwrap_or_default(),
        msaa: msaa.copied().unwrap_or_default(),
        projection: match projection {
            Projection::Perspective(p) => p.clone(),
            _ => PerspectiveProjection::default(),
        },
    };
    mirrors.planned.extend(portals.planned);
    let passes = pass_plan(&plan, mirrors.planned, main, settings.first_layer);
    Ok(Some(Planned { plan, passes }))
}

/// A 3D camera the plugin may plan for.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    active: bool,
    /// It has a [`SpeculumCamera`].
    marked: bool,
}

/// The camera to plan for: the first active marked one, or else the only
/// active one.
fn main_camera(cameras: &[Candidate]) -> Result<usize, SpeculumProblem> {
    let active: Vec<usize> = (0..cameras.len()).filter(|&i| cameras[i].active).collect();
    if let Some(&marked) = active.iter().find(|&&i| cameras[i].marked) {
        return Ok(marked);
    }
    match active.as_slice() {
        [] => Err(SpeculumProblem::NoCamera),
        [one] => Ok(*one),
        many => Err(SpeculumProblem::UnmarkedCameras { active: many.len() }),
    }
}

/// The core's camera for a Bevy camera of `viewport` pixels at
/// `world_from_view`, in Bevy's depth convention (reversed Z).
fn core_camera(
    viewport: UVec2,
    world_from_view: &GlobalTransform,
    projection: &Projection,
) -> Result<speculum::plan::Camera, SpeculumProblem> {
    let view = Mat4::from(world_from_view.affine().inverse());
    speculum::plan::Camera::new(
        view,
        projection.get_clip_from_view(),
        viewport,
        speculum::DepthRange::ReverseZ,
    )
    .ok_or(SpeculumProblem::NotPerspective)
}

/// The mirrors of a frame, the core's and the plugin's, index for index.
struct MirrorsSeen {
    core: Vec<speculum::plan::Mirror>,
    planned: Vec<PlannedMirror>,
}

/// The mirror entities whose meshes make mirrors, in the order given; those
/// whose mesh is not loaded yet are left out silently, those whose mesh
/// makes no mirror with a problem each.
fn planned_mirrors<'a>(
    items: impl IntoIterator<Item = MirrorItem<'a>>,
    meshes: &Assets<Mesh>,
    problems: &mut Vec<SpeculumProblem>,
) -> MirrorsSeen {
    let mut seen = MirrorsSeen {
        core: Vec::new(),
        planned: Vec::new(),
    };
    for (entity, mirror, mesh, world, material) in items {
        let Some(data) = meshes.get(&mesh.0) else {
            continue;
        };
        match world_mirror(data, world, mirror) {
            Ok(m) => {
                seen.planned.push(PlannedMirror {
                    entity,
                    surface: Surface::Mirror(seen.core.len()),
                    exit: None,
                    polygon: m.vertices().to_vec(),
                    mesh: mesh.0.clone(),
                    transform: *world,
                    weight: mirror.reflection_weight(),
                    surface_term: mirror.surface_term(),
                    material: material.map(|m| m.0.clone()),
                });
                seen.core.push(m);
            }
            Err(error) => problems.push(SpeculumProblem::MirrorLeftOut { entity, error }),
        }
    }
    seen
}

/// The core's occluders of the occluder entities, in the order given.
/// A mesh's bounds are Bevy's [`Aabb`] when it has been computed, else the
/// mesh's own; an entity whose mesh is not loaded yet is left out
/// silently, one that makes no occluder with a problem.
fn world_occluders<'a>(
    items: impl IntoIterator<Item = OccluderItem<'a>>,
    meshes: &Assets<Mesh>,
    problems: &mut Vec<SpeculumProblem>,
) -> Vec<speculum::plan::Occluder> {
    let mut occluders = Vec::new();
    for (entity, occluder, aabb, mesh, world) in items {
        let computed;
        let local = match (occluder, aabb, mesh) {
            (Occluder::MeshBounds, None, Some(mesh)) => {
                let Some(data) = meshes.get(&mesh.0) else {
                    continue;
                };
                computed = data.compute_aabb();
                computed.as_ref()
            }
            _ => aabb,
        };
        match occluder.world_occluder(local, world) {
            Ok(o) => occluders.push(o),
            Err(error) => problems.push(SpeculumProblem::OccluderLeftOut { entity, error }),
        }
    }
    occluders
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mirror::MirrorMeshError;
    use crate::occluder::OccluderError;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    fn candidates(flags: &[(bool, bool)]) -> Vec<Candidate> {
        flags
            .iter()
            .map(|&(active, marked)| Candidate { active, marked })
            .collect()
    }

    /// The marked active camera wins; an inactive marked one does not
    /// count; one active camera needs no mark; none or several unmarked
    /// are problems.
    #[test]
    fn main_camera_choice() {
        let pick = |flags: &[(bool, bool)]| main_camera(&candidates(flags));
        assert_eq!(pick(&[(true, false), (true, true)]), Ok(1));
        assert_eq!(pick(&[(false, true), (true, false)]), Ok(1));
        assert_eq!(
            pick(&[(false, false), (false, false), (true, false)]),
            Ok(2)
        );
        assert_eq!(pick(&[]), Err(SpeculumProblem::NoCamera));
        assert_eq!(pick(&[(false, true)]), Err(SpeculumProblem::NoCamera));
        assert_eq!(
            pick(&[(true, false), (false, false), (true, false)]),
            Err(SpeculumProblem::UnmarkedCameras { active: 2 })
        );
    }

    /// Bevy's perspective is the core's reversed-Z camera at the camera's
    /// place; an orthographic projection is refused.
    #[test]
    fn core_camera_from_bevy() {
        let at = GlobalTransform::from(Transform::from_xyz(1.0, 2.0, 3.0));
        let size = UVec2::new(64, 48);
        let camera = core_camera(size, &at, &Projection::default()).unwrap();
        assert!(
            close(camera.eye(), Vec3::new(1.0, 2.0, 3.0)),
            "{}",
            camera.eye()
        );
        assert_eq!(camera.viewport, size);
        let ortho = Projection::Orthographic(OrthographicProjection::default_3d());
        assert_eq!(
            core_camera(size, &at, &ortho).unwrap_err(),
            SpeculumProblem::NotPerspective
        );
    }

    /// Planning the mirror entities: one whose mesh is not loaded is left
    /// out silently, a sphere with a problem, a plane is the core's mirror.
    #[test]
    fn mirror_entities_as_the_core_sees_them() {
        let mut meshes = Assets::<Mesh>::default();
        let plane = Mesh3d(meshes.add(Rectangle::new(2.0, 2.0)));
        let sphere = Mesh3d(meshes.add(Sphere::new(1.0).mesh().ico(1).unwrap()));
        let unloaded = Mesh3d(Handle::default());
        let e = |i| Entity::from_raw_u32(i).unwrap();
        let (mirror, world) = (Mirror::default(), GlobalTransform::from_xyz(0.0, 0.0, -2.0));
        let mut problems = Vec::new();
        let seen = planned_mirrors(
            [
                (e(1), &mirror, &unloaded, &world, None),
                (e(2), &mirror, &sphere, &world, None),
                (e(3), &mirror, &plane, &world, None),
            ],
            &meshes,
            &mut problems,
        );
        assert_eq!(seen.core.len(), 1);
        assert_eq!(seen.planned.len(), 1);
        assert_eq!(seen.planned[0].entity, e(3));
        // A Rectangle faces +z; moved to z = -2: the plane z + 2 = 0.
        assert!(close(seen.core[0].plane().normal, Vec3::Z));
        assert!((seen.core[0].plane().d - 2.0).abs() < 1e-5);
        assert!(matches!(
            problems.as_slice(),
            [SpeculumProblem::MirrorLeftOut { entity, error: MirrorMeshError::Outline(_) }]
                if *entity == e(2)
        ));
    }

    /// The occluder entities as the core sees them: a 2 x 2 x 2 cube moved
    /// to (0, 1, -3) is the box [-1, 1] x [0, 2] x [-4, -2] from its mesh
    /// (no `Aabb` yet) or its `Aabb`; a given ball is itself wherever the
    /// entity is; an unloaded mesh is left out silently, a plane (flat)
    /// and an entity with no mesh with a problem each.
    #[test]
    fn occluder_entities_as_the_core_sees_them() {
        let mut meshes = Assets::<Mesh>::default();
        let cube = Mesh3d(meshes.add(Cuboid::new(2.0, 2.0, 2.0)));
        let plane = Mesh3d(meshes.add(Plane3d::default().mesh().size(2.0, 2.0)));
        let unloaded = Mesh3d(Handle::default());
        let e = |i| Entity::from_raw_u32(i).unwrap();
        let world = GlobalTransform::from_xyz(0.0, 1.0, -3.0);
        let cube_box = Aabb::from_min_max(Vec3::splat(-1.0), Vec3::splat(1.0));
        let ball = speculum::plan::Occluder::sphere(Vec3::new(5.0, 0.0, 0.0), 0.5).unwrap();
        let (bounds, given) = (Occluder::MeshBounds, Occluder::World(ball));
        let mut problems = Vec::new();
        let seen = world_occluders(
            [
                (e(1), &bounds, None, Some(&cube), &world),
                (e(2), &bounds, Some(&cube_box), None, &world),
                (e(3), &given, None, None, &world),
                (e(4), &bounds, None, Some(&unloaded), &world),
                (e(5), &bounds, None, Some(&plane), &world),
                (e(6), &bounds, None, None, &world),
            ],
            &meshes,
            &mut problems,
        );
        let expected = (Vec3::new(-1.0, 0.0, -4.0), Vec3::new(1.0, 2.0, -2.0));
        assert_eq!(seen.len(), 3);
        assert_eq!(seen[0].bounds(), expected);
        assert_eq!(seen[1].bounds(), expected);
        assert_eq!(seen[2], ball);
        assert_eq!(
            problems,
            [
                SpeculumProblem::OccluderLeftOut {
                    entity: e(5),
                    error: OccluderError::NoVolume
                },
                SpeculumProblem::OccluderLeftOut {
                    entity: e(6),
                    error: OccluderError::NoBounds
                },
            ]
        );
    }
}
