//! Portals in Bevy against speculum's reference tracer: scene files with
//! portals (pairs, chains, a tunnel, portals seen in mirrors and mirrors
//! through portals, a portal's back, the bounce limit) spawned into a
//! headless Bevy app agree with the tracer by the workspace's one
//! comparison (`speculum_test_kit::check_against`), and the plugin draws
//! passes through portals.
//!
//! Without a Vulkan adapter the tests say so and pass, unless
//! `SPECULUM_REQUIRE_GPU=1` (as in CI), where that is a failure.

mod common;

use common::{ONE_AT_A_TIME, render_on_vulkan, vulkan};

use speculum::DepthRange;
use speculum_bevy::check_supported;
use speculum_scene::compare::Reference;
use speculum_scene::{PlanOptions, Scene};
use speculum_test_kit::{check_against, repo};

/// Renders the scene at `path` with Bevy (at `1 / shrink` of its size)
/// and compares it with the tracer; the plugin's plan must go through
/// portals where the core's plan of the scene does.
fn compare(path: &str, shrink: u32) {
    let mut scene = Scene::load(repo(path)).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width /= shrink;
    scene.camera.height /= shrink;
    let name = path.rsplit('/').next().unwrap().trim_end_matches(".json");
    check_supported(&scene).unwrap_or_else(|e| panic!("{name}: {e}"));
    let core = scene
        .plan(&PlanOptions {
            depth_range: DepthRange::ReverseZ,
            ..PlanOptions::default()
        })
        .unwrap();
    let core_portal_passes = core
        .passes()
        .iter()
        .filter(|p| p.portal().is_some())
        .count();
    let report = render_on_vulkan(name, &scene);
    let frame = &report.frame;
    let plan = frame.plan.as_ref().expect("a plan");
    eprintln!(
        "{name}: Bevy {} passes ({} through portals), core {} ({core_portal_passes})",
        plan.passes().len(),
        frame.portal_passes,
        core.passes().len(),
    );
    assert!(frame.problems.is_empty(), "{name}: {:?}", frame.problems);
    assert_eq!(
        frame.portal_passes,
        plan.passes()
            .iter()
            .filter(|p| p.portal().is_some())
            .count()
    );
    assert_eq!(frame.passes_drawn, plan.passes().len() - 1);
    if core_portal_passes > 0 {
        assert!(frame.portal_passes > 0, "{name}: no portal pass drawn");
    }
    assert_eq!(plan.max_depth(), core.max_depth(), "{name}: plan depth");
    check_against(
        &format!("bevy-{name}"),
        &Reference::trace(&scene),
        &report.image,
    );
}

/// The demo's portals and tunnel.
#[test]
fn demo_portals() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if !vulkan() {
        return;
    }
    compare("scenes/portals.json", 2);
    compare("scenes/portal-tunnel.json", 2);
}

/// The wgpu renderer's portal scenes.
#[test]
fn wgpu_portal_scenes() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if !vulkan() {
        return;
    }
    for name in [
        "portal-back",
        "portal-before-mirror",
        "portal-bounce-limit",
        "portal-chain",
        "portal-in-mirror",
        "portal-mirror-through",
        "portal-tunnel",
    ] {
        compare(&format!("crates/speculum-wgpu/tests/scenes/{name}.json"), 1);
    }
}
