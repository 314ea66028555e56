//! The pass systems on a bare `World`, without rendering: the corridor's
//! frames planned, their cameras and mirror copies spawned, kept and
//! despawned, and the problems reported.

use std::f32::consts::PI;

use bevy::camera::Viewport;
use bevy::camera::visibility::RenderLayers;
use bevy::ecs::system::RunSystemOnce;
use bevy::prelude::*;

use super::cameras::sync_pass_cameras;
use super::components::{PassCamera, PassMirror};
use super::frame_plan::plan_frame;
use super::mirrors::sync_mirrors;
use super::plan::FramePasses;
use super::pool::PassPool;
use crate::frame::SpeculumFrame;
use crate::materials::MirrorMaterial;
use crate::mirror::Mirror;
use crate::portal::{Portal, PortalMeshError};
use crate::problem::SpeculumProblem;
use crate::settings::SpeculumSettings;

/// The corridor: Bevy's default camera (45 degrees) at the origin looking
/// down -z over 64 x 64 pixels, mirror A (2 x 2) at z = -2 facing it, B at
/// z = 2 facing -z, behind it. The camera sees A only, A sees B, B sees A:
/// one pass per bounce. Returns the world and the mirrors `[A, B]`.
fn corridor(bounces: usize) -> (World, [Entity; 2]) {
    let mut world = World::new();
    world.insert_resource(SpeculumSettings {
        max_bounces: bounces,
        ..default()
    });
    world.init_resource::<SpeculumFrame>();
    world.init_resource::<PassPool>();
    world.init_resource::<FramePasses>();
    world.init_resource::<Assets<Image>>();
    world.init_resource::<Assets<MirrorMaterial>>();
    let mut meshes = Assets::<Mesh>::default();
    let square = meshes.add(Rectangle::new(2.0, 2.0));
    world.insert_resource(meshes);
    world.spawn((
        Camera3d::default(),
        Camera {
            viewport: Some(Viewport {
                physical_size: UVec2::new(64, 64),
                ..default()
            }),
            ..default()
        },
        GlobalTransform::IDENTITY,
    ));
    // A Rectangle faces +z; B is turned half round.
    let a = Transform::from_xyz(0.0, 0.0, -2.0);
    let b = Transform::from_xyz(0.0, 0.0, 2.0).with_rotation(Quat::from_rotation_y(PI));
    let mirrors = [a, b].map(|t| {
        world
            .spawn((
                Mesh3d(square.clone()),
                t,
                GlobalTransform::from(t),
                Mirror::default(),
            ))
            .id()
    });
    (world, mirrors)
}

/// One frame of the plugin's systems, in their order, each with its
/// commands applied.
fn frame(world: &mut World) -> SpeculumFrame {
    world.run_system_once(plan_frame).unwrap();
    world.run_system_once(sync_pass_cameras).unwrap();
    world.run_system_once(sync_mirrors).unwrap();
    world.resource::<SpeculumFrame>().clone()
}

/// The pass cameras by pass.
fn pass_cameras(world: &mut World) -> Vec<(usize, Entity)> {
    let mut cameras: Vec<_> = world
        .query::<(Entity, &PassCamera)>()
        .iter(world)
        .map(|(e, c)| (c.pass, e))
        .collect();
    cameras.sort();
    cameras
}

fn bounces(world: &mut World, n: usize) {
    world.resource_mut::<SpeculumSettings>().max_bounces = n;
}

/// As `tests/frames.rs` on the GPU: three bounces, three cameras; a still
/// frame keeps them; one bounce despawns the two deeper ones and keeps the
/// first; three again spawns two. Each pass has a texture, and the black
/// image is one more.
#[test]
fn cameras_follow_the_number_of_passes() {
    let (mut world, _) = corridor(3);
    let f = frame(&mut world);
    assert_eq!(f.passes_drawn, 3);
    assert_eq!((f.cameras_spawned, f.cameras_despawned), (3, 0));
    let first = pass_cameras(&mut world);
    assert_eq!(first.iter().map(|c| c.0).collect::<Vec<_>>(), [1, 2, 3]);
    assert_eq!(world.resource::<Assets<Image>>().len(), 3 + 1);

    let f = frame(&mut world);
    assert_eq!((f.cameras_spawned, f.cameras_despawned), (3, 0));
    assert_eq!(pass_cameras(&mut world), first, "the same entities");

    bounces(&mut world, 1);
    let f = frame(&mut world);
    assert_eq!(
        (f.passes_drawn, f.cameras_spawned, f.cameras_despawned),
        (1, 3, 2)
    );
    assert_eq!(pass_cameras(&mut world), first[..1]);
    assert_eq!(world.resource::<Assets<Image>>().len(), 1 + 1);

    bounces(&mut world, 3);
    let f = frame(&mut world);
    assert_eq!(
        (f.passes_drawn, f.cameras_spawned, f.cameras_despawned),
        (3, 5, 2)
    );
    assert_eq!(pass_cameras(&mut world).len(), 3);
    assert_eq!(f.frames, 4);
}

/// The size of pass `pass`'s texture and its handle.
fn pass_texture(world: &World, pass: usize) -> (UVec2, AssetId<Image>) {
    let id = world.resource::<PassPool>().slots[pass - 1].image.id();
    let image = world
        .resource::<Assets<Image>>()
        .get(id)
        .expect("the pass's texture");
    (image.size(), id)
}

/// Each pass texture is its scissor rectangle rounded up. By hand: at 45
/// degrees (tan 22.5 = 0.414) A's half width 1 at distance 2 is 1.21 of
/// the half view, so the pass covers all 64 x 64 pixels; moved to 8 away it
/// is 0.30 of it, about 19.3 pixels across (20 with the scissor's
/// rounding out), a 32 x 32 texture, made again under the same handle; at
/// 8.2 away (18.9 pixels) it stays.
#[test]
fn textures_follow_the_scissor() {
    let (mut world, [a, _]) = corridor(1);
    let f = frame(&mut world);
    let (size, first) = pass_texture(&world, 1);
    assert_eq!((size, f.textures_resized), (UVec2::new(64, 64), 0));
    for (z, resized) in [(-8.0, 1), (-8.2, 1)] {
        let t = Transform::from_xyz(0.0, 0.0, z);
        world.entity_mut(a).insert((t, GlobalTransform::from(t)));
        let f = frame(&mut world);
        let scissor = f.plan.as_ref().unwrap().passes()[1].scissor;
        assert!(
            (19..=21).contains(&scissor.width) && (19..=21).contains(&scissor.height),
            "{scissor:?}"
        );
        assert_eq!(
            pass_texture(&world, 1),
            (UVec2::new(32, 32), first),
            "at {z}"
        );
        assert_eq!(f.textures_resized, resized, "at {z}");
        assert_eq!(f.cameras_spawned, 1);
    }
}

/// At two bounces (passes 0, [A], [A, B]): A shows pass 1's texture to the
/// main camera, B (no pass: behind the eye) is black; each reflection pass
/// has a copy of both mirrors on its own layer (16, 17), its own mirror
/// hidden.
#[test]
fn mirrors_get_materials_and_copies() {
    let (mut world, [a, b]) = corridor(2);
    frame(&mut world);
    let (slot_image, black) = {
        let pool = world.resource::<PassPool>();
        (pool.slots[0].image.clone(), pool.black.clone().unwrap())
    };
    let material = |world: &World, e: Entity| {
        let handle = &world.get::<MeshMaterial3d<MirrorMaterial>>(e).unwrap().0;
        world
            .resource::<Assets<MirrorMaterial>>()
            .get(handle)
            .unwrap()
            .clone()
    };
    let in_a = material(&world, a);
    assert_eq!((in_a.reflection, in_a.params.weight.w), (slot_image, 1.0));
    let in_b = material(&world, b);
    assert_eq!((in_b.reflection, in_b.params.weight.w), (black, 0.0));

    let mut copies: Vec<_> = world
        .query::<(&PassMirror, &RenderLayers, &Visibility)>()
        .iter(&world)
        .map(|(c, l, v)| (l.clone(), c.mirror, *v))
        .collect();
    // By pass, then A before B.
    copies.sort_by_key(|(l, m, _)| (l.iter().next(), *m == b));
    let (hidden, shown) = (Visibility::Hidden, Visibility::Inherited);
    let (pass1, pass2) = (RenderLayers::layer(16), RenderLayers::layer(17));
    assert_eq!(
        copies,
        [
            (pass1.clone(), a, hidden),
            (pass1, b, shown),
            (pass2.clone(), a, shown),
            (pass2, b, hidden),
        ]
    );
}

/// Without a camera nothing is planned and that is the frame's problem;
/// once planned, losing the camera despawns every pass camera and turns
/// the mirrors black. A mirror whose mesh is a sphere is left out with a
/// problem of its own, and the rest is planned.
#[test]
fn problems_and_no_plan() {
    let (mut world, [a, _]) = corridor(2);
    frame(&mut world);
    let camera = world
        .query_filtered::<Entity, (With<Camera3d>, Without<PassCamera>)>()
        .single(&world)
        .unwrap();
    world.get_mut::<Camera>(camera).unwrap().is_active = false;
    let f = frame(&mut world);
    assert!(f.plan.is_none());
    assert_eq!(f.problems, [SpeculumProblem::NoCamera]);
    assert_eq!(f.planning_problem(), Some(&SpeculumProblem::NoCamera));
    assert_eq!((f.cameras_spawned, f.cameras_despawned), (2, 2));
    assert!(pass_cameras(&mut world).is_empty());
    let handle = world
        .get::<MeshMaterial3d<MirrorMaterial>>(a)
        .unwrap()
        .0
        .clone();
    let in_a = world
        .resource::<Assets<MirrorMaterial>>()
        .get(&handle)
        .unwrap()
        .clone();
    assert_eq!(in_a.params.weight.w, 0.0);
    assert_eq!(
        Some(in_a.reflection),
        world.resource::<PassPool>().black.clone()
    );

    world.get_mut::<Camera>(camera).unwrap().is_active = true;
    let sphere = world
        .resource_mut::<Assets<Mesh>>()
        .add(Sphere::new(0.5).mesh().ico(1).unwrap());
    let ball = world
        .spawn((
            Mesh3d(sphere),
            Transform::IDENTITY,
            GlobalTransform::IDENTITY,
            Mirror::default(),
        ))
        .id();
    let f = frame(&mut world);
    assert_eq!(f.passes_drawn, 2);
    assert_eq!(f.planning_problem(), None);
    assert!(
        matches!(f.problems.as_slice(), [SpeculumProblem::MirrorLeftOut { entity, .. }] if *entity == ball),
        "{:?}",
        f.problems
    );
}

/// The corridor's two squares as portals instead, A leading to B and B to
/// A, A's transmittance a quarter off: through A the camera comes out of
/// B's front going -z, so pass 1's eye is as far behind B (z = 2 + 2) as
/// the camera is in front of A, and it sees A again (a tunnel): at three
/// bounces the passes are 0, [A], [A, A], [A, A, A], eyes at z = 4,
/// 4 + (4 + 2) = 10, 10 + 12 = 22 (each 2 behind B plus the eye's distance
/// to A). A shows pass 1 to the main camera with its transmittance; each
/// pass hides its copy of B (the exit it looks out of) and shows A's.
#[test]
fn portals_make_passes_and_copies() {
    let (mut world, [a, b]) = corridor(3);
    for e in [a, b] {
        world.entity_mut(e).remove::<Mirror>();
    }
    let transmittance = Vec3::new(0.75, 0.75, 1.0);
    world.entity_mut(a).insert(Portal {
        to: b,
        transmittance,
    });
    world.entity_mut(b).insert(Portal::new(a));
    let f = frame(&mut world);
    assert!(f.problems.is_empty(), "{:?}", f.problems);
    assert_eq!((f.passes_drawn, f.portal_passes), (3, 3));
    let eyes: Vec<Vec3> = pass_cameras(&mut world)
        .iter()
        .map(|&(_, e)| world.get::<Transform>(e).unwrap().translation)
        .collect();
    for (eye, z) in eyes.iter().zip([4.0, 8.0, 12.0]) {
        assert!((*eye - Vec3::new(0.0, 0.0, z)).length() < 1e-4, "{eye}");
    }
    let handle = &world.get::<MeshMaterial3d<MirrorMaterial>>(a).unwrap().0;
    let in_a = world
        .resource::<Assets<MirrorMaterial>>()
        .get(handle)
        .unwrap()
        .clone();
    let slot_image = world.resource::<PassPool>().slots[0].image.clone();
    assert_eq!(in_a.reflection, slot_image);
    assert_eq!(in_a.params.weight, transmittance.extend(1.0));
    let mut copies: Vec<_> = world
        .query::<(&PassMirror, &RenderLayers, &Visibility)>()
        .iter(&world)
        .map(|(c, l, v)| (l.iter().next().unwrap(), c.mirror == b, *v))
        .collect();
    copies.sort_by_key(|(l, is_b, _)| (*l, *is_b));
    let (hidden, shown) = (Visibility::Hidden, Visibility::Inherited);
    assert_eq!(
        copies,
        [
            (16, false, shown),
            (16, true, hidden),
            (17, false, shown),
            (17, true, hidden),
            (18, false, shown),
            (18, true, hidden),
        ]
    );
}

/// Bad portals are problems naming the entity, and the rest is planned: a
/// portal leading to a mirror, one leading to itself, a hexagon, one
/// leading to the hexagon, and a pair of different sizes (both sides); the
/// corridor's mirrors still make their passes.
#[test]
fn bad_portals_are_named() {
    let (mut world, _) = corridor(1);
    let (mirror, square, hexagon, big) = {
        let mirror = world
            .query_filtered::<Entity, With<Mirror>>()
            .iter(&world)
            .next()
            .unwrap();
        let mut meshes = world.resource_mut::<Assets<Mesh>>();
        (
            mirror,
            meshes.add(Rectangle::new(1.0, 1.0)),
            meshes.add(RegularPolygon::new(1.0, 6)),
            meshes.add(Rectangle::new(2.0, 1.0)),
        )
    };
    let spawn = |world: &mut World, mesh: &Handle<Mesh>, x: f32| {
        let t = Transform::from_xyz(x, 5.0, -10.0);
        world
            .spawn((Mesh3d(mesh.clone()), t, GlobalTransform::from(t)))
            .id()
    };
    let to_mirror = spawn(&mut world, &square, 0.0);
    let to_itself = spawn(&mut world, &square, 2.0);
    let six = spawn(&mut world, &hexagon, 4.0);
    let to_six = spawn(&mut world, &square, 6.0);
    let small = spawn(&mut world, &square, 8.0);
    let large = spawn(&mut world, &big, 10.0);
    for (e, to) in [
        (to_mirror, mirror),
        (to_itself, to_itself),
        (six, to_mirror),
        (to_six, six),
        (small, large),
        (large, small),
    ] {
        world.entity_mut(e).insert(Portal::new(to));
    }
    let f = frame(&mut world);
    assert_eq!(f.passes_drawn, 1, "the mirrors are planned");
    let problem = |entity| {
        f.problems
            .iter()
            .find_map(|p| match p {
                SpeculumProblem::PortalLeftOut { entity: e, error } if *e == entity => {
                    Some(error.clone())
                }
                _ => None,
            })
            .unwrap_or_else(|| panic!("no problem for {entity}: {:?}", f.problems))
    };
    assert_eq!(
        problem(to_mirror),
        PortalMeshError::ExitNotPortal { exit: mirror }
    );
    assert_eq!(problem(to_itself), PortalMeshError::ExitIsEntry);
    assert_eq!(problem(six), PortalMeshError::NotRectangle { corners: 6 });
    assert_eq!(
        problem(to_six),
        PortalMeshError::ExitNotPortal { exit: six }
    );
    assert!(matches!(
        problem(small),
        PortalMeshError::SizesDiffer { exit, .. } if exit == large
    ));
    assert!(matches!(
        problem(large),
        PortalMeshError::SizesDiffer { exit, .. } if exit == small
    ));
    assert_eq!(f.problems.len(), 6, "{:?}", f.problems);
    let message = SpeculumProblem::PortalLeftOut {
        entity: to_itself,
        error: PortalMeshError::ExitIsEntry,
    }
    .to_string();
    assert_eq!(
        message,
        format!("portal entity {to_itself} is left out: its `to` is the portal itself")
    );
}
