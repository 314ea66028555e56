//! Occlusion pruning on the GPU changes no pixel (`RenderOptions::occlusion`):
//! `house.json` and random buildings rendered with and without it, by every
//! planar technique on every backend here, are equal byte for byte, and the
//! pruning does leave passes out (else the comparison proves nothing).
//!
//! Both backends are tried (Vulkan through lavapipe, GL through llvmpipe,
//! here); a missing one fails under `SPECULUM_REQUIRE_GPU=1`, as in CI.

use speculum_scene::Scene;
use speculum_tests::Rng;
use speculum_tests::building::random_building;
use speculum_wgpu::testing::backends_or_skip as backends;
use speculum_wgpu::{GpuContext, RenderOptions, Renderer, Technique, render_scene_with};

const PLANAR: [Technique; 5] = [
    Technique::Stencil,
    Technique::Texture,
    Technique::Background,
    Technique::ClipPlanes,
    Technique::StencilFirst,
];

/// Renders `scene` with and without occlusion pruning by every planar
/// technique the adapter has; panics on the first pixel that differs.
/// Returns the passes drawn without and with pruning (stencil technique).
fn compare(backend: &str, ctx: &GpuContext, name: &str, scene: &Scene) -> (usize, usize) {
    let mut renderer = Renderer::new(ctx).unwrap();
    let mut counts = (0, 0);
    for technique in PLANAR {
        if technique == Technique::ClipPlanes && !ctx.capabilities().clip_distances {
            eprintln!("{name}: {backend} has no clip distances, clip-planes not compared");
            continue;
        }
        let options = |occlusion| RenderOptions {
            technique,
            occlusion,
            // Background fill draws one level of reflection.
            max_bounces: (technique == Technique::Background).then_some(1),
            ..RenderOptions::default()
        };
        let all = match render_scene_with(&mut renderer, scene, &options(false)) {
            Ok(all) => all,
            // Background fill and clip planes refuse some scenes (mirrors
            // that overlap on screen, deeper reflections): nothing to compare.
            Err(e) if matches!(technique, Technique::Background | Technique::ClipPlanes) => {
                eprintln!(
                    "{name} on {backend}, {}: not compared: {e}",
                    technique.name()
                );
                continue;
            }
            Err(e) => panic!("{name} on {backend}, {}: {e}", technique.name()),
        };
        let pruned = render_scene_with(&mut renderer, scene, &options(true)).unwrap();
        if let Some(i) = all
            .image
            .rgba()
            .iter()
            .zip(pruned.image.rgba())
            .position(|(a, b)| a != b)
        {
            let px = i / 4;
            let w = all.image.width() as usize;
            panic!(
                "{name} on {backend}, {}: pixel ({}, {}) differs with occlusion pruning \
                 ({} passes without, {} with)",
                technique.name(),
                px % w,
                px / w,
                all.passes,
                pruned.passes
            );
        }
        if technique == Technique::Stencil {
            counts = (all.passes, pruned.passes);
        }
    }
    counts
}

#[test]
fn the_house_looks_the_same_with_occlusion_pruning() {
    let path = speculum_test_kit::repo("scenes/house.json");
    let mut scene = Scene::load(&path).unwrap();
    (scene.camera.width, scene.camera.height) = (320, 200);
    for (backend, ctx) in backends("the_house_looks_the_same_with_occlusion_pruning") {
        let (without, with) = compare(backend, &ctx, "house.json", &scene);
        eprintln!("house.json on {backend}: {without} passes drawn without pruning, {with} with");
        assert!(
            with < without,
            "house.json: occlusion pruned nothing ({without} passes)"
        );
    }
}

#[test]
fn random_buildings_look_the_same_with_occlusion_pruning() {
    let count: u64 = std::env::var("SPECULUM_GPU_BUILDINGS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(24);
    for (backend, ctx) in backends("random_buildings_look_the_same_with_occlusion_pruning") {
        let (mut without, mut with) = (0, 0);
        for seed in 1..=count {
            let json = random_building(&mut Rng::new(seed), 160).to_string();
            let scene = Scene::from_json_str(&json, &format!("building-{seed}.json")).unwrap();
            let (a, b) = compare(backend, &ctx, &format!("building {seed}"), &scene);
            without += a;
            with += b;
        }
        eprintln!(
            "{count} random buildings on {backend}: {without} passes drawn without pruning, \
             {with} with"
        );
        assert!(with < without, "random buildings: occlusion pruned nothing");
    }
}

/// With multisampling the renderer gives the planner no occluders (it
/// decides at pixel centres; samples elsewhere may see past an edge):
/// the house plans as many passes with `occlusion` on as off.
#[test]
fn multisampled_frames_do_not_prune_by_occlusion() {
    let path = speculum_test_kit::repo("scenes/house.json");
    let mut scene = Scene::load(&path).unwrap();
    (scene.camera.width, scene.camera.height) = (160, 100);
    for (backend, ctx) in backends("multisampled_frames_do_not_prune_by_occlusion") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut passes = |msaa, occlusion| {
            let options = RenderOptions {
                msaa,
                occlusion,
                ..RenderOptions::default()
            };
            render_scene_with(&mut renderer, &scene, &options)
                .unwrap()
                .passes
        };
        let single = passes(1, true);
        let open = passes(4, false);
        let multi = passes(4, true);
        assert!(single < open, "{backend}: nothing pruned at msaa 1");
        assert_eq!(multi, open, "{backend}: pruned by occlusion at msaa 4");
    }
}
