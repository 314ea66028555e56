//! Bevy against speculum's reference tracer: scene files spawned into a
//! headless Bevy app (Vulkan; no MSAA; the scene's camera and size) agree
//! with the reference tracer by the workspace's one comparison
//! (`speculum_test_kit::check_against`: edges from the tracer alone, 3/255
//! on 99.5 % of the other pixels, which must be a quarter of the image at
//! least), at 1, 2 and 3 bounces, with mirrors that see each other.
//!
//! Without a Vulkan adapter the tests say so and pass, unless
//! `SPECULUM_REQUIRE_GPU=1` (as in CI), where that is a failure.

mod common;

use common::{ONE_AT_A_TIME, render_on_vulkan, vulkan};

use speculum_scene::compare::Reference;
use speculum_scene::{Scene, Shading};
use speculum_test_kit::{check_against, repo};

fn scene(path: &str) -> Scene {
    Scene::load(repo(path)).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders `scene` with Bevy at `bounces` and compares it with the tracer;
/// the plan must reach `min(bounces, deepest)` reflections (how deep the
/// scene's mirrors see each other). Returns the fraction of non-edge pixels
/// within the tolerance.
fn compare(name: &str, mut scene: Scene, bounces: u32, deepest: usize) -> f64 {
    scene.max_bounces = bounces;
    let reference = Reference::trace(&scene);
    let report = render_on_vulkan(name, &scene);
    let plan = report.frame.plan.as_ref().expect("a plan");
    // The mirrors were drawn as deep as asked.
    assert_eq!(
        plan.max_depth(),
        deepest.min(bounces as usize),
        "{name} at {bounces} bounces: plan depth"
    );
    assert_eq!(report.frame.passes_drawn, plan.passes().len() - 1);
    eprintln!(
        "{name} at {bounces} bounces: {} passes, {} objects culled from passes, steady after {} \
         frames",
        plan.passes().len(),
        report.frame.culled,
        report.frames
    );
    let tag = format!("bevy-{name}-{bounces}");
    check_against(&tag, &reference, &report.image).fraction
}

/// At 1, 2 and 3 bounces; the scene's mirrors see each other `deepest`
/// reflections deep in its camera's view.
fn at_three_depths(name: &str, path: &str, shading: Option<Shading>, deepest: usize) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if !vulkan() {
        return;
    }
    let mut s = scene(path);
    if let Some(shading) = shading {
        s.shading = shading;
    }
    for bounces in 1..=3 {
        compare(name, s.clone(), bounces, deepest);
    }
}

/// Two facing mirrors (the demo corridor): each sees the other.
#[test]
fn corridor() {
    at_three_depths("corridor", "scenes/corridor.json", None, 3);
}

/// Two coloured facing mirrors: the reflectances multiply per bounce.
#[test]
fn coloured_two_bounces() {
    at_three_depths(
        "coloured-two-bounces",
        "crates/speculum-wgpu/tests/scenes/coloured-two-bounces.json",
        None,
        2,
    );
}

/// Three mirrors that see each other, with the scene's Lambert shading
/// (the plugin's scene material is the scene format's Lambert) and unlit.
#[test]
fn three_mirrors() {
    at_three_depths(
        "three-mirrors",
        "crates/speculum-wgpu/tests/scenes/three-mirrors.json",
        None,
        3,
    );
    at_three_depths(
        "three-mirrors-unlit",
        "crates/speculum-wgpu/tests/scenes/three-mirrors.json",
        Some(Shading::Unlit),
        3,
    );
}

/// A far plane closer than some objects: Bevy's own projection has none;
/// the scene's camera is the core's finite reversed-Z perspective.
#[test]
fn short_far_plane() {
    at_three_depths(
        "short-far",
        "crates/speculum-wgpu/tests/scenes/short-far.json",
        None,
        3,
    );
}

/// Mirrors with a surface colour mixed in, and a mirror seen from behind.
#[test]
fn surfaces_and_backs() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if !vulkan() {
        return;
    }
    for (name, path, deepest) in [
        (
            "shiny-colour",
            "crates/speculum-wgpu/tests/scenes/shiny-colour.json",
            1,
        ),
        (
            "behind-mirror",
            "crates/speculum-wgpu/tests/scenes/behind-mirror.json",
            1,
        ),
    ] {
        let s = scene(path);
        let bounces = s.max_bounces;
        compare(name, s, bounces, deepest);
    }
}
