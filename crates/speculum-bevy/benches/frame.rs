//! Frame time of the plugin against the same Bevy scene without mirrors.
//!
//! ```text
//! cargo bench -p speculum-bevy --bench frame
//! ```
//!
//! `scenes/mirror-room.json` (its 3 bounces) at 320x240 and 1280x720,
//! rendered by a headless Bevy app ([`speculum_bevy::HeadlessApp`]): one
//! iteration is one `App::update` (plan, pass cameras, Bevy's extraction,
//! preparation and rendering) and a wait for the GPU to finish it. The
//! baseline is the same scene with its mirrors taken out (nothing else
//! changes: objects, camera, size). Printed beside each pair: the plan's
//! passes and ideal cost ratio ([`speculum::plan::Plan::ideal_cost_ratio`]).

use std::path::PathBuf;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use speculum_bevy::{HeadlessApp, HeadlessOptions, SpeculumFrame};

fn scene(width: u32, height: u32) -> speculum_scene::Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/mirror-room.json");
    let mut scene = speculum_scene::Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width = width;
    scene.camera.height = height;
    scene
}

/// An app whose image is steady (pipelines made, pass cameras spawned).
fn ready(scene: &speculum_scene::Scene) -> HeadlessApp {
    let mut app = HeadlessApp::new(scene, &HeadlessOptions::default()).expect("supported scene");
    app.steady_image().expect("a steady image");
    app
}

fn frame(c: &mut Criterion) {
    let mut g = c.benchmark_group("bevy frame");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    for (width, height) in [(320, 240), (1280, 720)] {
        let room = scene(width, height);
        let mut bare_scene = room.clone();
        bare_scene.mirrors.clear();
        let mut with = ready(&room);
        let mut bare = ready(&bare_scene);
        let speculum = with.world_mut().resource::<SpeculumFrame>().clone();
        eprintln!(
            "mirror-room {width}x{height}: {} reflection passes, ideal ratio {:.3}",
            speculum.passes_drawn,
            speculum.ideal_ratio()
        );
        g.bench_function(format!("mirror-room {width}x{height}"), |b| {
            b.iter(|| {
                with.update();
                with.wait_for_gpu();
            })
        });
        g.bench_function(
            format!("mirror-room {width}x{height} without mirrors"),
            |b| {
                b.iter(|| {
                    bare.update();
                    bare.wait_for_gpu();
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
