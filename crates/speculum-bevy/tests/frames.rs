//! The plugin across frames: pass cameras kept while the number of passes
//! stays, despawned and spawned when it changes; the plan follows the
//! camera the same frame.

mod common;

use bevy::prelude::*;
use common::{ONE_AT_A_TIME, on_vulkan, vulkan};
use speculum_bevy::{HeadlessApp, PassCamera, SpeculumCamera, SpeculumFrame, SpeculumSettings};

fn frame(app: &mut HeadlessApp) -> SpeculumFrame {
    app.world_mut().resource::<SpeculumFrame>().clone()
}

fn pass_cameras(app: &mut HeadlessApp) -> usize {
    app.world_mut()
        .query_filtered::<(), With<PassCamera>>()
        .iter(app.world_mut())
        .count()
}

#[test]
fn pass_cameras_are_kept_between_frames() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if !vulkan() {
        return;
    }
    let path = speculum_test_kit::repo("scenes/corridor.json");
    let mut scene = speculum_scene::Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.max_bounces = 3;
    let mut app = HeadlessApp::new(&scene, &on_vulkan()).unwrap();
    app.steady_image().unwrap();
    let first = frame(&mut app);
    assert_eq!(first.passes_drawn, 3, "two facing mirrors, three bounces");
    assert_eq!((first.cameras_spawned, first.cameras_despawned), (3, 0));
    assert_eq!(pass_cameras(&mut app), 3);

    // The camera moves 1 cm a frame: the same number of passes, the same
    // cameras, and each frame's plan is of that frame's camera.
    for step in 1..=10 {
        let eye = {
            let world = app.world_mut();
            let mut q = world.query_filtered::<&mut Transform, With<SpeculumCamera>>();
            let mut t = q.single_mut(world).unwrap();
            t.translation.x += 0.01;
            t.translation
        };
        app.update();
        let f = frame(&mut app);
        let plan = f.plan.as_ref().unwrap();
        assert!(
            (plan.camera().eye() - eye).length() < 1e-4,
            "step {step}: planned for {:?}, the camera is at {eye:?}",
            plan.camera().eye()
        );
        assert_eq!(
            (f.passes_drawn, f.cameras_spawned, f.cameras_despawned),
            (3, 3, 0)
        );
    }

    // One bounce: two cameras go, none comes.
    app.world_mut()
        .resource_mut::<SpeculumSettings>()
        .max_bounces = 1;
    app.update();
    let f = frame(&mut app);
    assert_eq!(
        (f.passes_drawn, f.cameras_spawned, f.cameras_despawned),
        (1, 3, 2)
    );
    // Despawns are commands: applied by the end of the frame.
    assert_eq!(pass_cameras(&mut app), 1);

    // Back to three: two new ones.
    app.world_mut()
        .resource_mut::<SpeculumSettings>()
        .max_bounces = 3;
    app.update();
    let f = frame(&mut app);
    assert_eq!(
        (f.passes_drawn, f.cameras_spawned, f.cameras_despawned),
        (3, 5, 2)
    );
    assert_eq!(pass_cameras(&mut app), 3);
}
