//! Glossy mirrors on the GPU: the texture technique against the converged
//! tracer on the mirrors' pixels (the measure of `examples/glossy_error.rs`
//! and of the table in docs/techniques.md, "Glossy mirrors"), on Vulkan and
//! GL; the other techniques refuse them by name.

mod common;

use common::glossy::{render_glossy, render_glossy_with, trace_glossy};
use common::reference::write_png;
use common::reference::{backends, load_scene};
use speculum_scene::compare::{masked_error as mirror_error, mirror_pixels as mirror_mask};
use speculum_wgpu::low_level::GlossyFilter;
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{ClipMethod, GpuError, RenderOptions, Technique, render_scene};

/// `scenes/glossy.json` at 160 x 120 as in the gallery: a floor of
/// roughness 0.2, a wall mirror of 0.05 that the floor also reflects.
fn gallery_scene() -> speculum_scene::Scene {
    load_scene("glossy", 160, 120)
}

/// The reference's paths per glossy pixel: against 4096 (seed 1) the
/// 1024-path image of this scene with both mirrors at roughness 0.2
/// differs on the mirror pixels by 0.07 levels on average (59.5 dB), by 1
/// level at most (docs/techniques.md, "Glossy mirrors"): far below the
/// margins below.
const PATHS: u32 = 1024;

/// The bound on the mirror pixels' PSNR. Measured on this scene
/// (lavapipe and llvmpipe, Mesa 22.3.6; 16 taps on the floor, 8 on the
/// wall): the lobe filter gives 41.4 dB on Vulkan and on GL; a
/// fixed-radius disc of the lobe's mean width gives 29.0 dB, a sharp
/// mirror (no filter) 31.5 dB. 38 dB leaves 3.4 dB for other drivers'
/// rounding and fails both of those by 6.5 dB or more.
const MIN_PSNR: f64 = 38.0;

/// The bound on the mirror pixels' mean absolute error in 8-bit levels
/// (measured 1.17 with the lobe; 4.59 with the fixed disc and 2.38 sharp).
const MAX_MAE: f64 = 1.8;

/// The PSNR bound of the nested test's two scenes: measured 39.6 and
/// 39.9 dB (Vulkan and GL alike), 3.6 dB of margin; the scenes drawn with
/// every mirror sharp (28.1 and 31.0 dB) fall below it (the test checks
/// that too).
const NESTED_MIN_PSNR: f64 = 36.0;

/// The PSNR bound of the shiny glossy mirror: measured 42.4 dB (Vulkan and
/// GL alike), 3.4 dB of margin; the same mirror drawn sharp (32.1 dB)
/// falls below it (the test checks that too).
const SHINY_MIN_PSNR: f64 = 39.0;

#[test]
fn a_glossy_floor_and_wall_match_the_tracer_on_their_pixels() {
    let scene = gallery_scene();
    let reference = trace_glossy(&scene, PATHS);
    let mask = mirror_mask(&scene);
    assert!(mask.iter().filter(|m| **m).count() > 8000);
    for (backend, ctx) in backends("glossy mirrors against the tracer") {
        let image = render_glossy(&ctx, &scene, GlossyFilter::Lobe).unwrap();
        let (mae, psnr) = mirror_error(&image, &reference, &mask);
        eprintln!("{backend}: lobe MAE {mae:.2} levels, PSNR {psnr:.1} dB");
        if !(psnr >= MIN_PSNR && mae <= MAX_MAE) {
            write_png(&format!("glossy-{backend}-actual"), &image);
            write_png(&format!("glossy-{backend}-expected"), &reference);
        }
        assert!(
            psnr >= MIN_PSNR,
            "{backend}: PSNR {psnr:.1} dB < {MIN_PSNR}"
        );
        assert!(mae <= MAX_MAE, "{backend}: MAE {mae:.2} > {MAX_MAE}");
    }
}

#[test]
fn the_bound_fails_a_fixed_blur_and_a_sharp_mirror() {
    // The bounds above are not met by the usual approach (a disc of the
    // lobe's mean width, 3/2 of it as radius) nor by no filter at all: the
    // test above can fail.
    let scene = gallery_scene();
    let reference = trace_glossy(&scene, PATHS);
    let mask = mirror_mask(&scene);
    let mut sharp = scene.clone();
    for m in &mut sharp.mirrors {
        m.roughness = 0.0;
    }
    for (backend, ctx) in backends("glossy mirrors: the bound discriminates") {
        let width = render_glossy(&ctx, &scene, GlossyFilter::Width).unwrap();
        let (mut sum, mut n) = (0.0, 0.0);
        for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
            let r = width.rgb_at(i as u32 % 160, i as u32 / 160)[0];
            sum += f64::from(r) / 255.0 * 64.0;
            n += 1.0;
        }
        let radius = 1.5 * sum / n;
        let fixed = render_glossy(&ctx, &scene, GlossyFilter::FixedRadius(radius as f32)).unwrap();
        let no_filter = render_glossy(&ctx, &sharp, GlossyFilter::Lobe).unwrap();
        for (what, image) in [("fixed", &fixed), ("sharp", &no_filter)] {
            let (mae, psnr) = mirror_error(image, &reference, &mask);
            eprintln!("{backend}: {what} MAE {mae:.2} levels, PSNR {psnr:.1} dB");
            assert!(psnr < MIN_PSNR, "{backend} {what}: {psnr:.1} dB");
            assert!(mae > MAX_MAE, "{backend} {what}: {mae:.2} levels");
        }
    }
}

#[test]
fn the_techniques_that_do_not_draw_glossy_mirrors_refuse_them_by_name() {
    let scene = gallery_scene();
    for (backend, ctx) in backends("glossy mirrors: refusals") {
        for technique in Technique::ALL {
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let result = render_scene(&ctx, &scene, &options);
            if technique == Technique::Texture {
                assert!(result.is_ok(), "{backend}: {:?}", result.err());
                continue;
            }
            match result {
                Err(GpuError::TechniqueNotApplicable {
                    technique: t,
                    reason,
                }) => {
                    assert_eq!(t, technique.name());
                    assert!(reason.contains("mirrors[0] is glossy"), "{reason}");
                    assert!(reason.contains("--technique texture"), "{reason}");
                }
                other => panic!("{backend} {}: {:?}", technique.name(), other.err()),
            }
        }
        let msaa = RenderOptions {
            technique: Technique::Texture,
            msaa: 4,
            ..RenderOptions::default()
        };
        assert!(matches!(
            render_scene(&ctx, &scene, &msaa),
            Err(GpuError::TechniqueNotApplicable { .. })
        ));
    }
}

#[test]
fn a_glossy_mirror_seen_in_a_sharp_one_and_a_sharp_one_in_a_glossy_one() {
    // glossy.json's floor and wall see each other: the floor rough and the
    // wall sharp (the wall shows the rough floor one pass deeper, drawn
    // from that pass's virtual eye), then the other way round.
    for (floor, wall) in [(0.3, 0.0), (0.0, 0.3)] {
        let mut scene = gallery_scene();
        scene.mirrors[0].roughness = floor;
        scene.mirrors[1].roughness = wall;
        let mut sharp = scene.clone();
        sharp.mirrors[0].roughness = 0.0;
        sharp.mirrors[1].roughness = 0.0;
        let reference = trace_glossy(&scene, PATHS);
        let mask = mirror_mask(&scene);
        for (backend, ctx) in backends("glossy mirrors in sharp ones") {
            let image = render_glossy(&ctx, &scene, GlossyFilter::Lobe).unwrap();
            let (mae, psnr) = mirror_error(&image, &reference, &mask);
            eprintln!("{backend} floor {floor} wall {wall}: MAE {mae:.2}, PSNR {psnr:.1} dB");
            assert!(
                psnr >= NESTED_MIN_PSNR,
                "{backend} floor {floor} wall {wall}: {psnr:.1} dB"
            );
            let unfiltered = render_glossy(&ctx, &sharp, GlossyFilter::Lobe).unwrap();
            let (_, sharp_psnr) = mirror_error(&unfiltered, &reference, &mask);
            eprintln!("{backend} floor {floor} wall {wall} drawn sharp: PSNR {sharp_psnr:.1} dB");
            assert!(sharp_psnr < NESTED_MIN_PSNR, "{sharp_psnr:.1} dB");
        }
    }
}

#[test]
fn the_drawing_options_and_a_shiny_surface_keep_the_glossy_error() {
    // Clip distances (the camera's projection with an infinite far plane
    // unprojects the depth), no scissor (full-size textures) and no
    // culling draw the gallery scene within the same bound as the default;
    // a shiny glossy mirror (shiny-colour, roughness 0.2: mix * reflectance
    // times the filtered reflection, plus (1 - mix) S) too.
    let scene = gallery_scene();
    let reference = trace_glossy(&scene, PATHS);
    let mask = mirror_mask(&scene);
    let mut shiny = load_scene("shiny-colour", 160, 120);
    shiny.mirrors[0].roughness = 0.2;
    let shiny_reference = trace_glossy(&shiny, PATHS);
    let shiny_mask = mirror_mask(&shiny);
    let texture = RenderOptions {
        technique: Technique::Texture,
        ..RenderOptions::default()
    };
    for (backend, ctx) in backends("glossy mirrors with drawing options") {
        let mut cases = vec![
            (
                "no scissor",
                RenderOptions {
                    scissor: false,
                    ..texture
                },
            ),
            (
                "no culling",
                RenderOptions {
                    cull: false,
                    ..texture
                },
            ),
        ];
        if require_or_skip(
            &ctx,
            Capability::ClipDistances,
            "glossy mirrors, clip distances",
        ) {
            let clip = ClipMethod::ClipDistances;
            cases.push(("clip distances", RenderOptions { clip, ..texture }));
        }
        for (what, options) in cases {
            let image = render_glossy_with(&ctx, &scene, GlossyFilter::Lobe, &options).unwrap();
            let (mae, psnr) = mirror_error(&image, &reference, &mask);
            eprintln!("{backend} {what}: MAE {mae:.2}, PSNR {psnr:.1} dB");
            assert!(psnr >= MIN_PSNR && mae <= MAX_MAE, "{backend} {what}");
        }
        let image = render_glossy(&ctx, &shiny, GlossyFilter::Lobe).unwrap();
        let (mae, psnr) = mirror_error(&image, &shiny_reference, &shiny_mask);
        eprintln!("{backend} shiny: MAE {mae:.2}, PSNR {psnr:.1} dB");
        assert!(psnr >= SHINY_MIN_PSNR, "{backend} shiny: {psnr:.1} dB");
        let mut sharp = shiny.clone();
        sharp.mirrors[0].roughness = 0.0;
        let image = render_glossy(&ctx, &sharp, GlossyFilter::Lobe).unwrap();
        let (_, sharp_psnr) = mirror_error(&image, &shiny_reference, &shiny_mask);
        eprintln!("{backend} shiny drawn sharp: PSNR {sharp_psnr:.1} dB");
        assert!(sharp_psnr < SHINY_MIN_PSNR, "{backend}: {sharp_psnr:.1} dB");
    }
}
