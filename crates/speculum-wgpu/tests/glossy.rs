//! Glossy mirrors on the GPU: the texture technique against the converged
//! tracer on the mirrors' pixels (the measure of `examples/glossy_error.rs`
//! and of the table in docs/techniques.md, "Glossy mirrors"), on Vulkan and
//! GL; every other technique draws them as the texture technique does.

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

/// `technique`'s options, or `None` (after saying so) where `ctx` cannot
/// draw it: clip-planes without clip distances, where it must refuse.
fn technique_options(
    ctx: &speculum_wgpu::GpuContext,
    scene: &speculum_scene::Scene,
    technique: Technique,
    test: &str,
) -> Option<RenderOptions> {
    let options = RenderOptions {
        technique,
        ..RenderOptions::default()
    };
    if technique == Technique::ClipPlanes && !require_or_skip(ctx, Capability::ClipDistances, test)
    {
        assert!(
            matches!(
                render_scene(ctx, scene, &options),
                Err(GpuError::MissingFeature { .. })
            ),
            "{test}: clip-planes without CLIP_DISTANCES must refuse"
        );
        return None;
    }
    Some(options)
}

#[test]
fn every_technique_draws_glossy_mirrors_within_the_bound() {
    // Outside the texture technique a glossy mirror's reflection is
    // rendered into a texture, as the texture technique renders it, and
    // the mirror drawn from it in its parent's pass: with both of the
    // gallery scene's mirrors glossy, every technique's image is the
    // texture technique's, and within the bound of the tracer. With 4
    // samples the reflections keep one (the filter reads their depth) and
    // the mirrors' edges are smoothed: the bound holds there too.
    let scene = gallery_scene();
    let reference = trace_glossy(&scene, PATHS);
    let mask = mirror_mask(&scene);
    for (backend, ctx) in backends("glossy mirrors in every technique") {
        let mut sample_counts = vec![1];
        if require_or_skip(&ctx, Capability::Msaa4, "glossy mirrors, msaa 4") {
            sample_counts.push(4);
        }
        for msaa in sample_counts {
            let texture_options = RenderOptions {
                technique: Technique::Texture,
                msaa,
                ..RenderOptions::default()
            };
            let texture =
                render_glossy_with(&ctx, &scene, GlossyFilter::Lobe, &texture_options).unwrap();
            for technique in Technique::ALL {
                let test = format!("glossy {backend} {} msaa {msaa}", technique.name());
                let Some(options) = technique_options(&ctx, &scene, technique, &test) else {
                    continue;
                };
                let options = RenderOptions { msaa, ..options };
                let image = render_glossy_with(&ctx, &scene, GlossyFilter::Lobe, &options)
                    .unwrap_or_else(|e| panic!("{test}: {e}"));
                let (mae, psnr) = mirror_error(&image, &reference, &mask);
                let differ = (0..image.height())
                    .flat_map(|y| (0..image.width()).map(move |x| (x, y)))
                    .filter(|&(x, y)| image.rgb_at(x, y) != texture.rgb_at(x, y))
                    .count();
                eprintln!(
                    "{test}: MAE {mae:.2} levels, PSNR {psnr:.1} dB; {differ} pixels differ \
                     from the texture technique's"
                );
                if !(psnr >= MIN_PSNR && mae <= MAX_MAE) {
                    let name = format!("glossy-{backend}-{}-msaa{msaa}", technique.name());
                    write_png(&format!("{name}-actual"), &image);
                    write_png(&format!("glossy-{backend}-expected"), &reference);
                }
                assert!(psnr >= MIN_PSNR, "{test}: PSNR {psnr:.1} dB < {MIN_PSNR}");
                assert!(mae <= MAX_MAE, "{test}: MAE {mae:.2} > {MAX_MAE}");
                assert_eq!(differ, 0, "{test}");
            }
        }
    }
}

#[test]
fn a_glossy_mirror_seen_in_a_sharp_one_and_a_sharp_one_in_a_glossy_one() {
    // glossy.json's floor and wall see each other: the floor rough and the
    // wall sharp (the wall shows the rough floor one pass deeper, drawn
    // from that pass's virtual eye), then the other way round; in every
    // technique (background-fill draws one level, and refuses the glossy
    // mirror seen in the sharp one, the second level; it may go deeper
    // only inside a first-level glossy mirror's reflection).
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
            for technique in Technique::ALL {
                let test = format!("{backend} {} floor {floor} wall {wall}", technique.name());
                let Some(options) = technique_options(&ctx, &scene, technique, &test) else {
                    continue;
                };
                let result = render_glossy_with(&ctx, &scene, GlossyFilter::Lobe, &options);
                if technique == Technique::Background {
                    match result {
                        Err(GpuError::TechniqueNotApplicable { reason, .. }) => {
                            assert!(reason.contains("2 reflections deep"), "{test}: {reason}");
                            continue;
                        }
                        other => panic!("{test}: must refuse: {:?}", other.err()),
                    }
                }
                let image = result.unwrap_or_else(|e| panic!("{test}: {e}"));
                let (mae, psnr) = mirror_error(&image, &reference, &mask);
                eprintln!("{test}: MAE {mae:.2}, PSNR {psnr:.1} dB");
                assert!(psnr >= NESTED_MIN_PSNR, "{test}: {psnr:.1} dB");
            }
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
    let mut wall_sharp = scene.clone();
    wall_sharp.mirrors[1].roughness = 0.0;
    let wall_sharp_reference = trace_glossy(&wall_sharp, PATHS);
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
        // The stencil technique with occlusion queries, over three frames
        // (the second and third use the queries' results), the wall made
        // sharp: the wall's passes are marked and counted, the glossy
        // floor's are not, and each frame is the first's.
        let queries = RenderOptions {
            technique: Technique::Stencil,
            occlusion_queries: true,
            ..RenderOptions::default()
        };
        let mut renderer = speculum_wgpu::Renderer::new(&ctx).unwrap();
        let mut prepared = renderer.prepare(&wall_sharp).unwrap();
        let camera = &wall_sharp.camera;
        let frames: Vec<_> = (0..3)
            .map(|_| {
                speculum_wgpu::render_prepared(&mut renderer, &mut prepared, camera, &queries)
                    .unwrap()
                    .image
            })
            .collect();
        let (mae, psnr) = mirror_error(&frames[2], &wall_sharp_reference, &mask);
        eprintln!("{backend} stencil with occlusion queries: MAE {mae:.2}, PSNR {psnr:.1} dB");
        assert!(
            psnr >= NESTED_MIN_PSNR,
            "{backend} occlusion queries: {psnr:.1} dB"
        );
        assert!(
            frames[1] == frames[0] && frames[2] == frames[0],
            "{backend}"
        );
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

/// The PSNR bound of the portal scenes' glossy mirrors, over the pixels
/// where the roughness shows (a glossy mirror seen through a portal is not
/// a primary ray's first mirror). Measured (every technique, Vulkan and GL
/// alike): 31.0 dB through the portal (474 pixels; much of the error where
/// the mirror is cut by the image's left edge, whose reflection exists only
/// on screen, so the lobe's taps beyond the edge read the edge's texels),
/// 38.0 dB in the mirror (2488 pixels); both drawn sharp 25.4 dB.
const PORTAL_MIN_PSNR: f64 = 29.0;

#[test]
fn glossy_mirrors_and_portals_in_every_technique() {
    // A glossy mirror seen through a portal (portal-mirror-through) and a
    // portal seen in a glossy mirror (portal-in-mirror), roughness 0.2,
    // against the tracer over the whole image; the same mirrors drawn
    // sharp fall below the bound.
    for name in ["portal-mirror-through", "portal-in-mirror"] {
        let mut scene = load_scene(name, 160, 120);
        for m in &mut scene.mirrors {
            m.roughness = 0.2;
        }
        let mut sharp = scene.clone();
        for m in &mut sharp.mirrors {
            m.roughness = 0.0;
        }
        let reference = trace_glossy(&scene, PATHS);
        // Where the roughness shows: the traced glossy and sharp images
        // more than 2 levels apart.
        let traced_sharp = trace_glossy(&sharp, 1);
        let all: Vec<bool> = (0..120)
            .flat_map(|y| (0..160).map(move |x| (x, y)))
            .map(|(x, y)| {
                let (a, b) = (reference.rgb_at(x, y), traced_sharp.rgb_at(x, y));
                (0..3).any(|k| a[k].abs_diff(b[k]) > 2)
            })
            .collect();
        let shown = all.iter().filter(|&&m| m).count();
        eprintln!("{name}: the roughness shows at {shown} pixels");
        assert!(shown > 300, "{name}: {shown} pixels");
        for (backend, ctx) in backends("glossy mirrors and portals") {
            for technique in Technique::ALL {
                let test = format!("{name} {backend} {}", technique.name());
                let Some(options) = technique_options(&ctx, &scene, technique, &test) else {
                    continue;
                };
                let image = match render_glossy_with(&ctx, &scene, GlossyFilter::Lobe, &options) {
                    Err(GpuError::TechniqueNotApplicable { reason, .. })
                        if technique == Technique::Background =>
                    {
                        eprintln!("{test}: refused: {reason}");
                        assert!(reason.contains("deep"), "{test}: {reason}");
                        continue;
                    }
                    other => other.unwrap_or_else(|e| panic!("{test}: {e}")),
                };
                let (mae, psnr) = mirror_error(&image, &reference, &all);
                eprintln!("{test}: MAE {mae:.2}, PSNR {psnr:.1} dB");
                if psnr < PORTAL_MIN_PSNR {
                    write_png(
                        &format!("{name}-glossy-{backend}-{}", technique.name()),
                        &image,
                    );
                    write_png(&format!("{name}-glossy-expected"), &reference);
                }
                assert!(psnr >= PORTAL_MIN_PSNR, "{test}: {psnr:.1} dB");
            }
            let image = render_glossy(&ctx, &sharp, GlossyFilter::Lobe).unwrap();
            let (_, sharp_psnr) = mirror_error(&image, &reference, &all);
            eprintln!("{name} {backend} drawn sharp: PSNR {sharp_psnr:.1} dB");
            assert!(sharp_psnr < PORTAL_MIN_PSNR, "{name}: {sharp_psnr:.1} dB");
        }
    }
}
