//! The plugin's parts without a GPU: a mirror entity's world polygon, the
//! weights of a shiny mirror, the projections, a scene's portals and
//! occluders as `spawn_scene` makes them.

use std::f32::consts::FRAC_PI_2;

use bevy::camera::CameraProjection;
use bevy::prelude::*;
use speculum_bevy::{
    Mirror, MirrorMeshError, MirrorSurface, PassProjection, ScenePerspective, world_mirror,
};

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

/// A 4 x 2 Plane3d (facing +y) turned by -90 degrees about x and moved to
/// (1, 2, 3): by hand it faces +z, spans x in [-1, 3], y in [1, 3], z = 3.
#[test]
fn plane_mesh_in_world() {
    let mesh = Plane3d::default().mesh().size(4.0, 2.0).build();
    let world = GlobalTransform::from(
        Transform::from_xyz(1.0, 2.0, 3.0).with_rotation(Quat::from_rotation_x(FRAC_PI_2)),
    );
    let m = world_mirror(&mesh, &world, &Mirror::new(Vec3::splat(0.8))).unwrap();
    assert!(close(m.plane().normal, Vec3::Z), "{:?}", m.plane());
    assert!((m.plane().d + 3.0).abs() < 1e-5);
    assert_eq!(m.vertices().len(), 4);
    for corner in [
        Vec3::new(-1.0, 1.0, 3.0),
        Vec3::new(3.0, 1.0, 3.0),
        Vec3::new(3.0, 3.0, 3.0),
        Vec3::new(-1.0, 3.0, 3.0),
    ] {
        assert!(
            m.vertices().iter().any(|v| close(*v, corner)),
            "{corner} not in {:?}",
            m.vertices()
        );
    }
    assert_eq!(m.reflectance(), Vec3::splat(0.8));
}

/// A subdivided plane has points on its edges and inside: the outline is
/// still its four corners.
#[test]
fn subdivided_plane_is_its_corners() {
    let mesh = Plane3d::default()
        .mesh()
        .size(2.0, 2.0)
        .subdivisions(3)
        .build();
    let m = world_mirror(&mesh, &GlobalTransform::IDENTITY, &Mirror::default()).unwrap();
    assert_eq!(m.vertices().len(), 4);
    assert!(close(m.plane().normal, Vec3::Y));
}

/// A sphere is no mirror; the error says why.
#[test]
fn curved_mesh_is_refused() {
    let mesh = Sphere::new(1.0).mesh().ico(1).unwrap();
    let e = world_mirror(&mesh, &GlobalTransform::IDENTITY, &Mirror::default()).unwrap_err();
    assert!(
        matches!(&e, MirrorMeshError::Outline(why) if why.contains("plane")),
        "{e}"
    );
}

/// The scene format's shiny mirror: `mix * reflectance * reflected +
/// (1 - mix) * colour`.
#[test]
fn shiny_weights() {
    let m = Mirror {
        reflectance: Vec3::new(0.5, 0.8, 1.0),
        surface: Some(MirrorSurface {
            color: Vec3::new(0.2, 0.4, 0.6),
            mix: 0.75,
        }),
    };
    assert!(close(m.reflection_weight(), Vec3::new(0.375, 0.6, 0.75)));
    assert!(close(m.surface_term(), Vec3::new(0.05, 0.1, 0.15)));
    let plain = Mirror::new(Vec3::splat(0.9));
    assert_eq!(
        (plain.reflection_weight(), plain.surface_term()),
        (Vec3::splat(0.9), Vec3::ZERO)
    );
}

/// A pass's Bevy frustum: the mirror's plane as the near half-space, the
/// crop's sides, no far plane. A camera at the origin looking down -z
/// through a mirror z = -2 facing +z (kept side z < -2 after reflection:
/// the plane -z - 2 >= 0).
#[test]
fn pass_frustum() {
    let clip_from_view = Mat4::perspective_infinite_reverse_rh(1.0, 1.0, 0.1);
    let projection = PassProjection {
        clip_from_view,
        clip_plane: Vec4::new(0.0, 0.0, -1.0, -2.0),
        main: PerspectiveProjection::default(),
    };
    let frustum = projection.compute_frustum(&GlobalTransform::IDENTITY);
    let inside = |p: Vec3| {
        frustum
            .0
            .half_spaces
            .iter()
            .all(|h| h.normal_d().dot(p.extend(1.0)) >= 0.0)
    };
    assert!(inside(Vec3::new(0.0, 0.0, -3.0)));
    assert!(inside(Vec3::new(0.0, 0.0, -1.0e6)), "no far plane");
    assert!(!inside(Vec3::new(0.0, 0.0, -1.0)), "in front of the mirror");
    assert!(
        !inside(Vec3::new(10.0, 0.0, -3.0)),
        "outside the side planes"
    );
}

/// The scene camera is the core's finite reversed-Z perspective.
#[test]
fn scene_perspective_is_the_cores() {
    let mut p = ScenePerspective {
        fov_y: 1.0,
        aspect: 2.0,
        near: 0.1,
        far: 50.0,
    };
    p.update(300.0, 100.0);
    assert_eq!(p.aspect, 3.0);
    assert_eq!(
        p.get_clip_from_view(),
        speculum::perspective(1.0, 3.0, 0.1, 50.0, speculum::DepthRange::ReverseZ).unwrap()
    );
    assert_eq!(p.far(), 50.0);
}

/// `spawn_scene` on a bare world: each of the scene's portals is a
/// `Portal` entity leading to the entity of its `to`, with its
/// transmittance, whose mesh makes the scene's rectangle again (up side
/// included); each box and sphere is an `Occluder`, as many as
/// `Scene::plan_occluders` gives, with the same shapes.
#[test]
fn scene_portals_and_occluders_spawned() {
    use bevy::ecs::system::RunSystemOnce;
    use speculum_bevy::{Occluder, Portal, SceneObjectMaterial, spawn_scene, world_portal};

    for path in ["scenes/portals.json", "scenes/house.json"] {
        let scene = speculum_scene::Scene::load(speculum_test_kit::repo(path))
            .unwrap_or_else(|e| panic!("{e}"));
        let mut world = World::new();
        world.init_resource::<Assets<Mesh>>();
        world.init_resource::<Assets<SceneObjectMaterial>>();
        let s = scene.clone();
        let spawned = world
            .run_system_once(
                move |mut commands: Commands,
                      mut meshes: ResMut<Assets<Mesh>>,
                      mut materials: ResMut<Assets<SceneObjectMaterial>>| {
                    spawn_scene(&mut commands, &mut meshes, &mut materials, None, &s)
                },
            )
            .unwrap()
            .unwrap();
        assert_eq!(spawned.portals.len(), scene.portals.len());
        for (i, (&entity, portal)) in spawned.portals.iter().zip(&scene.portals).enumerate() {
            let p = world.get::<Portal>(entity).unwrap();
            assert_eq!(p.to, spawned.portals[portal.to], "{path}: portals[{i}]");
            assert_eq!(p.transmittance, portal.transmittance);
            let mesh = world
                .resource::<Assets<Mesh>>()
                .get(&world.get::<Mesh3d>(entity).unwrap().0)
                .unwrap();
            let at = GlobalTransform::from(*world.get::<Transform>(entity).unwrap());
            let r = world_portal(mesh, &at).unwrap();
            let want = &portal.rectangle;
            assert!(close(r.center, want.center), "{path}: portals[{i}]");
            assert!(close(r.normal, want.normal) && close(r.up, want.up));
            assert!((r.half_size - want.half_size).length() < 1e-5);
        }
        // In object order.
        let occluders: Vec<Occluder> = spawned
            .objects
            .iter()
            .filter_map(|&e| world.get::<Occluder>(e).copied())
            .collect();
        let all = world.query::<&Occluder>().iter(&world).count();
        assert_eq!(all, occluders.len(), "{path}: only objects are occluders");
        let want = scene.plan_occluders();
        assert_eq!(occluders.len(), want.len(), "{path}");
        for (got, want) in occluders.iter().zip(&want) {
            assert_eq!(*got, Occluder::World(*want), "{path}");
        }
    }
}
