//! Occluders in Bevy: the scene's boxes and spheres, spawned as
//! `Occluder`s, prune the passes they hide as the core's planner does for
//! `speculum plan`, and the image still agrees with the reference tracer
//! (`speculum_test_kit::check_against`).
//!
//! Without a Vulkan adapter the tests say so and pass, unless
//! `SPECULUM_REQUIRE_GPU=1` (as in CI), where that is a failure.

mod common;

use common::{ONE_AT_A_TIME, render_on_vulkan, vulkan};

use speculum::DepthRange;
use speculum_scene::compare::Reference;
use speculum_scene::{PlanOptions, Scene};
use speculum_test_kit::{check_against, repo};

/// The house (rooms, walls and mirrors that see each other through
/// doorways) at a quarter of its size: Bevy plans no more passes than the
/// core's plan of the scene with its occluders, prunes passes as
/// occluded (as many as the core), fewer than without occluders, and draws
/// the tracer's image.
#[test]
fn house_passes_hidden_by_walls() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if !vulkan() {
        return;
    }
    let mut scene = Scene::load(repo("scenes/house.json")).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width /= 4;
    scene.camera.height /= 4;
    // The core's plans in Bevy's depth convention, the scene's far plane.
    let planned = |occlusion| {
        scene
            .plan(&PlanOptions {
                depth_range: DepthRange::ReverseZ,
                occlusion,
                ..PlanOptions::default()
            })
            .unwrap()
    };
    let (walled, open) = (planned(true), planned(false));
    // The scene tests something: its walls hide passes.
    assert!(walled.pruned().occluded > 0, "{:?}", walled.pruned());
    assert!(walled.passes().len() < open.passes().len());

    let report = render_on_vulkan("house", &scene);
    let frame = &report.frame;
    let plan = frame.plan.as_ref().expect("a plan");
    eprintln!(
        "house: Bevy {} passes ({} occluded), core {} with occluders ({} occluded), {} without",
        plan.passes().len(),
        frame.pruned.occluded,
        walled.passes().len(),
        walled.pruned().occluded,
        open.passes().len()
    );
    assert!(frame.problems.is_empty(), "{:?}", frame.problems);
    assert!(plan.passes().len() <= walled.passes().len());
    assert!(plan.passes().len() < open.passes().len());
    assert_eq!(frame.pruned, plan.pruned());
    assert!(frame.pruned.occluded > 0, "{:?}", frame.pruned);
    assert_eq!(frame.passes_drawn, plan.passes().len() - 1);
    check_against("bevy-house", &Reference::trace(&scene), &report.image);
}
