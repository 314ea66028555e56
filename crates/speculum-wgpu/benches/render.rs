//! Frame times of the wgpu renderer, side by side in one run (see
//! docs/performance.md for the ratios):
//!
//! ```text
//! mirrors        mirror-room with its mirrors vs the same scene without them
//! technique      stencil vs texture vs background on floor-mirror (all three apply)
//! cull_scissor   per-pass culling and scissor on vs off (corridor, 6 bounces)
//! gpu_vs_tracer  the stencil renderer vs the CPU reference tracer, same scene and size
//! sphere_mirror  sphere-mirror (objects in front of a convex sphere mirror, drawn again
//!                refined through the virtual-vertex shader) at the default max_edge
//!                and at 1.0, vs the same scene without the sphere mirror
//! stencil_first  the default stencil order vs stencil-first vs clip-planes (mirror-room and
//!                three-mirrors; the images are asserted equal away from edges first)
//! ```
//!
//! Each iteration renders a whole frame and reads it back (the renderer
//! keeps its pipelines between frames). The backend comes from
//! `WGPU_BACKEND`; without an adapter only the tracer is measured.

use std::path::PathBuf;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use speculum_scene::trace::TraceOptions;
use speculum_scene::{Scene, Tracer};
use speculum_wgpu::{
    CurvedMethod, CurvedOptions, GpuContext, RenderOptions, Renderer, Technique,
    render_scene_curved, render_scene_with,
};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;

fn scene(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(format!("{name}.json"));
    let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width = WIDTH;
    scene.camera.height = HEIGHT;
    scene
}

fn bench(c: &mut Criterion) {
    let renderer = match GpuContext::from_env().and_then(|ctx| Renderer::new(&ctx)) {
        Ok(r) => Some(r),
        Err(e) => {
            eprintln!("SKIPPED GPU benches: {e}");
            None
        }
    };
    let floor = scene("floor-mirror");
    if let Some(mut renderer) = renderer {
        eprintln!("adapter: {}", renderer.context().describe());
        let frame = |renderer: &mut Renderer, scene: &Scene, options: &RenderOptions| {
            render_scene_with(renderer, scene, options).expect("frame renders")
        };
        let room = scene("mirror-room");
        let mut bare = room.clone();
        bare.mirrors.clear();
        let mut g = c.benchmark_group("mirrors");
        for (label, s) in [
            ("mirror-room", &room),
            ("mirror-room without mirrors", &bare),
        ] {
            g.bench_function(label, |b| {
                b.iter(|| frame(&mut renderer, s, &RenderOptions::default()))
            });
        }
        g.finish();

        let ball = scene("sphere-mirror");
        let mut no_ball = ball.clone();
        no_ball.sphere_mirrors.clear();
        let mut g = c.benchmark_group("sphere_mirror");
        let ray_cast = CurvedOptions {
            method: CurvedMethod::RayCast,
            ..CurvedOptions::default()
        };
        for (label, s, curved) in [
            (
                "with sphere mirror, virtual vertices, default max_edge",
                &ball,
                CurvedOptions::default(),
            ),
            (
                "with sphere mirror, virtual vertices, max_edge 1.0",
                &ball,
                CurvedOptions::with_max_edge(1.0),
            ),
            ("with sphere mirror, ray cast", &ball, ray_cast),
            ("without sphere mirror", &no_ball, CurvedOptions::default()),
        ] {
            g.bench_function(label, |b| {
                b.iter(|| {
                    render_scene_curved(&mut renderer, s, &RenderOptions::default(), &curved)
                        .expect("frame renders")
                })
            });
        }
        g.finish();

        // Sphere mirrors among planar mirrors (ray cast in every pass):
        // the hall against itself without its sphere mirror.
        let hall = scene("sphere-between-mirrors");
        let mut no_sphere = hall.clone();
        no_sphere.sphere_mirrors.clear();
        let mut g = c.benchmark_group("sphere_hall");
        for (label, s) in [
            ("with sphere mirror, ray cast", &hall),
            ("without sphere mirror", &no_sphere),
        ] {
            g.bench_function(label, |b| {
                b.iter(|| frame(&mut renderer, s, &RenderOptions::default()))
            });
        }
        g.finish();

        // Meshes seen in curved surfaces: two 1920-triangle tori in a
        // concave dome, ray cast with and without the meshes' hierarchies,
        // and the same scene without its curved surfaces.
        let tori = scene("tori");
        let mut flat_tori = tori.clone();
        flat_tori.sphere_mirrors.clear();
        let mut g = c.benchmark_group("ray_cast_meshes");
        for (label, s, hierarchy) in [
            ("tori, mesh hierarchy", &tori, true),
            ("tori, every triangle", &tori, false),
            ("tori without curved surfaces", &flat_tori, true),
        ] {
            let curved = CurvedOptions {
                mesh_hierarchy: hierarchy,
                ..CurvedOptions::default()
            };
            g.bench_function(label, |b| {
                b.iter(|| {
                    render_scene_curved(&mut renderer, s, &RenderOptions::default(), &curved)
                        .expect("frame renders")
                })
            });
        }
        g.finish();

        let mut g = c.benchmark_group("technique");
        for technique in [
            Technique::Stencil,
            Technique::Texture,
            Technique::Background,
        ] {
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            g.bench_function(technique.name(), |b| {
                b.iter(|| frame(&mut renderer, &floor, &options))
            });
        }
        g.finish();

        let corridor = scene("corridor");
        let mut g = c.benchmark_group("cull_scissor");
        for (label, on) in [("on", true), ("off", false)] {
            let options = RenderOptions {
                cull: on,
                scissor: on,
                ..RenderOptions::default()
            };
            g.bench_function(label, |b| {
                b.iter(|| frame(&mut renderer, &corridor, &options))
            });
        }
        g.finish();

        let mut g = c.benchmark_group("stencil_first");
        for name in ["mirror-room", "three-mirrors"] {
            let s = scene(name);
            let default = frame(&mut renderer, &s, &RenderOptions::default());
            for technique in [Technique::StencilFirst, Technique::ClipPlanes] {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                let Ok(other) = render_scene_with(&mut renderer, &s, &options) else {
                    eprintln!("{name}: {} does not apply here", technique.name());
                    continue;
                };
                // Same image: at most 1% of pixels (edges) differ by more than 3 levels.
                let (a, b) = (default.image.to_rgb(), other.image.to_rgb());
                let differ = a
                    .chunks_exact(3)
                    .zip(b.chunks_exact(3))
                    .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > 3))
                    .count();
                assert!(
                    differ * 100 <= a.len() / 3,
                    "{name}: {} differs from stencil in {differ} pixels",
                    technique.name()
                );
            }
            for technique in [
                Technique::Stencil,
                Technique::StencilFirst,
                Technique::ClipPlanes,
            ] {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                if render_scene_with(&mut renderer, &s, &options).is_err() {
                    continue;
                }
                g.bench_function(format!("{name} {}", technique.name()), |b| {
                    b.iter(|| frame(&mut renderer, &s, &options))
                });
            }
        }
        g.finish();

        let mut g = c.benchmark_group("gpu_vs_tracer");
        g.bench_function("gpu stencil", |b| {
            b.iter(|| frame(&mut renderer, &floor, &RenderOptions::default()))
        });
        let tracer = Tracer::new(&floor);
        g.bench_function("cpu tracer", |b| {
            b.iter(|| tracer.render(&TraceOptions::default()))
        });
        g.finish();
    } else {
        let tracer = Tracer::new(&floor);
        let mut g = c.benchmark_group("gpu_vs_tracer");
        g.bench_function("cpu tracer", |b| {
            b.iter(|| tracer.render(&TraceOptions::default()))
        });
        g.finish();
    }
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
