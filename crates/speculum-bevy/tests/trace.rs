//! Bevy against speculum's reference tracer: scene files spawned into a
//! headless Bevy app (Vulkan; no MSAA; the scene's camera and size) agree
//! with `speculum trace` of the same scene on at least 99 % of the non-edge
//! pixels within 3/255, at 1, 2 and 3 bounces, with mirrors that see each
//! other. Edges come from the tracer alone (`speculum_scene::compare`).
//!
//! Without a Vulkan adapter the tests say so and pass, unless
//! `SPECULUM_REQUIRE_GPU=1` (as in CI), where that is a failure.

mod common;

use std::path::PathBuf;

use common::{ONE_AT_A_TIME, vulkan};

use bevy::render::settings::Backends;
use speculum_bevy::{HeadlessImage, HeadlessOptions, render_scene};
use speculum_scene::compare::{Reference, TOLERANCE};
use speculum_scene::{Scene, Shading};

/// What the issue asks: 99 % of the non-edge pixels within 3/255.
const REQUIRED: f64 = 0.99;

fn scene(path: &str) -> Scene {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path);
    Scene::load(&file).unwrap_or_else(|e| panic!("{e}"))
}

fn rgb(image: &HeadlessImage, x: u32, y: u32) -> [u8; 3] {
    let i = 3 * (y * image.width + x) as usize;
    [image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]]
}

fn write_png(name: &str, width: u32, height: u32, rgb: &[u8]) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/test-output");
    if std::fs::create_dir_all(&dir).is_ok() {
        let path = dir.join(format!("{name}.png"));
        if speculum_scene::write_rgb8_png(&path, width, height, rgb).is_ok() {
            eprintln!("wrote {}", path.display());
        }
    }
}

/// Renders `scene` with Bevy at `bounces` and compares it with the tracer;
/// the plan must reach `min(bounces, deepest)` reflections (how deep the
/// scene's mirrors see each other). Returns the fraction of non-edge pixels
/// within 3/255.
fn compare(name: &str, mut scene: Scene, bounces: u32, deepest: usize) -> f64 {
    scene.max_bounces = bounces;
    let reference = Reference::trace(&scene);
    let report = render_scene(
        &scene,
        &HeadlessOptions {
            backends: Some(Backends::VULKAN),
            ..HeadlessOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    let image = &report.image;
    assert_eq!(
        (image.width, image.height),
        (reference.width, reference.height)
    );
    let plan = report.frame.plan.as_ref().expect("a plan");
    // The mirrors were drawn as deep as asked.
    assert_eq!(
        plan.max_depth(),
        deepest.min(bounces as usize),
        "{name} at {bounces} bounces: plan depth"
    );
    assert_eq!(report.frame.passes_drawn, plan.passes().len() - 1);
    let a = reference.agreement(|x, y| rgb(image, x, y), TOLERANCE);
    eprintln!(
        "{name} at {bounces} bounces: {:.3} % of {} non-edge pixels within {TOLERANCE}/255 \
         (worst {}), {} passes, {} objects culled from passes, steady after {} frames",
        100.0 * a.fraction,
        a.compared,
        a.worst,
        plan.passes().len(),
        report.frame.culled,
        report.frames
    );
    if a.fraction < REQUIRED {
        let tag = format!("bevy-{name}-{bounces}");
        write_png(
            &format!("{tag}-actual"),
            image.width,
            image.height,
            &image.rgb,
        );
        let expected: Vec<u8> = reference.rgb.iter().flatten().copied().collect();
        write_png(
            &format!("{tag}-expected"),
            image.width,
            image.height,
            &expected,
        );
        panic!(
            "{name} at {bounces} bounces: only {:.3} % of the non-edge pixels within {TOLERANCE}/255 (need {} %)",
            100.0 * a.fraction,
            100.0 * REQUIRED
        );
    }
    a.fraction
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
