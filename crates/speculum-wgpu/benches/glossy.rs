//! Frame times of glossy mirrors against the same frame with a sharp one,
//! side by side in one run (docs/performance.md, "Glossy mirrors"):
//!
//! ```text
//! glossy   prepared texture-technique frames (Renderer::draw, submit, wait; no readback) of
//!          scenes/floor-mirror.json at 1280x720 with its mirror sharp and at roughness 0.05,
//!          0.2, 0.3 and 0.5 (8 and 16 point taps, then 8 prefiltered ones per mirror pixel:
//!          speculum::glossy_taps); then each glossy frame against the sharp one, frame
//!          against frame (the median of 31 alternating pairs, printed)
//! ```
//!
//! `cargo bench -p speculum-wgpu --bench glossy`. The backend comes from
//! `WGPU_BACKEND`; without an adapter nothing is measured.

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use speculum_scene::Scene;
use speculum_wgpu::{
    FrameCamera, FrameTarget, GpuContext, PreparedScene, RenderOptions, Renderer, Technique,
};

fn bench(c: &mut Criterion) {
    let mut renderer = match GpuContext::from_env().and_then(|ctx| Renderer::new(&ctx)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("SKIPPED glossy benches: {e}");
            return;
        }
    };
    eprintln!("adapter: {}", renderer.context().describe());
    let ctx = renderer.context().clone();
    let (width, height) = (1280, 720);
    let texture = ctx.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("glossy bench frame"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let options = RenderOptions {
        technique: Technique::Texture,
        ..RenderOptions::default()
    };
    let path = speculum_test_kit::scene_fixture(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")),
        "floor-mirror",
    );
    let floor = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut g = c.benchmark_group("glossy");
    let mut frames = Vec::new();
    for roughness in [0.0, 0.05, 0.2, 0.3, 0.5] {
        let mut scene = floor.clone();
        scene.camera.width = width;
        scene.camera.height = height;
        scene.mirrors[0].roughness = roughness;
        let camera = FrameCamera::of_scene(&scene.camera).expect("camera");
        let mut prepared = renderer.prepare(&scene).expect("scene prepares");
        let label = format!("floor-mirror 1280x720 texture, roughness {roughness}");
        g.bench_function(label, |b| {
            b.iter(|| frame(&mut renderer, &mut prepared, &view, &camera, &options))
        });
        frames.push((roughness, prepared, camera));
    }
    g.finish();
    let Some(((_, sharp, camera), rough)) = frames.split_first_mut() else {
        return;
    };
    for (roughness, prepared, _) in rough {
        let ratio = speculum_test_kit::bench::alternating(
            &mut renderer,
            PAIRS,
            |r| frame(r, prepared, &view, camera, &options),
            |r| frame(r, sharp, &view, camera, &options),
        );
        eprintln!(
            "glossy/roughness {roughness} against sharp: {ratio:.2} x (median of {PAIRS} alternating pairs)"
        );
    }
}

/// Frame pairs of the alternating measurement.
const PAIRS: usize = 31;

/// One prepared frame (draw, submit, wait): its seconds.
fn frame(
    renderer: &mut Renderer,
    prepared: &mut PreparedScene,
    view: &wgpu::TextureView,
    camera: &FrameCamera,
    options: &RenderOptions,
) -> f64 {
    let t = std::time::Instant::now();
    let ctx = renderer.context().clone();
    let mut encoder = ctx
        .device()
        .create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    renderer
        .draw(
            &mut encoder,
            prepared,
            &FrameTarget::new(view),
            camera,
            options,
        )
        .expect("frame draws");
    ctx.queue().submit([encoder.finish()]);
    ctx.wait_idle().expect("device finishes");
    t.elapsed().as_secs_f64()
}

fn short() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = short();
    targets = bench
}
criterion_main!(benches);
