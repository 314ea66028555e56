//! Frame time of the plugin against the same Bevy scene without mirrors,
//! and what each reflection pass adds to it.
//!
//! ```text
//! XDG_RUNTIME_DIR=$(mktemp -d) LIBGL_ALWAYS_SOFTWARE=1 WGPU_BACKEND=vulkan \
//!     cargo bench -p speculum-bevy --bench frame
//! ```
//!
//! `scenes/mirror-room.json` (its 3 bounces) and `scenes/house.json` (29
//! mirrors, its boxes as occluders) at 320x240 and 1280x720, rendered by a
//! headless Bevy app ([`speculum_bevy::HeadlessApp`]): one frame is one
//! `App::update` (plan, pass cameras, Bevy's extraction, preparation and
//! rendering) and a wait for the GPU to finish it. The baseline is the same
//! scene with its mirrors taken out (nothing else changes: objects, camera,
//! size).
//!
//! For each scene and size:
//! - criterion times the frame with and without mirrors (`bevy frame`);
//! - printed: the frame's ratio to the baseline as the median of [`PAIRS`]
//!   pairs of frames drawn alternately (so that the machine's load drifts
//!   out of it), the plan's ideal ratio
//!   ([`speculum::plan::Plan::ideal_cost_ratio`]) and the ratio over it;
//! - printed, the breakdown per pass: the same app with the pass budget
//!   cut to the first `k` reflection passes, `k = 1, 2, ...`, each
//!   measured against the baseline in alternating pairs; what pass `k`
//!   adds (in baseline frames) beside its share of the image's pixels,
//!   which is what it adds to the ideal.
//!
//! `SPECULUM_BENCH_TIMES_ONLY=1` leaves the printed measurements out (for a
//! profiler with criterion's `--profile-time`).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use speculum_bevy::{HeadlessApp, HeadlessOptions, SpeculumFrame, SpeculumSettings};

/// Frame pairs of each alternating measurement.
const PAIRS: usize = 81;

/// The scenes measured, by file name in `scenes/`.
const SCENES: [&str; 2] = ["mirror-room", "house"];

/// The image sizes measured.
const SIZES: [(u32, u32); 2] = [(320, 240), (1280, 720)];

fn scene(name: &str, width: u32, height: u32) -> speculum_scene::Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(format!("{name}.json"));
    let mut scene = speculum_scene::Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width = width;
    scene.camera.height = height;
    scene
}

/// An app whose image is steady (pipelines made, pass cameras spawned),
/// planning at most `max_passes` passes (the camera's own included) when
/// given.
fn ready(scene: &speculum_scene::Scene, max_passes: Option<usize>) -> HeadlessApp {
    let mut settings = SpeculumSettings::default();
    if let Some(max_passes) = max_passes {
        settings.budgets.max_passes = max_passes;
    }
    let options = HeadlessOptions {
        settings: Some(settings),
        ..HeadlessOptions::default()
    };
    let mut app = HeadlessApp::new(scene, &options).expect("supported scene");
    app.steady_image().expect("a steady image");
    app
}

/// One frame, drawn and waited for.
fn frame_once(app: &mut HeadlessApp) -> f64 {
    let t = Instant::now();
    app.update();
    app.wait_for_gpu();
    t.elapsed().as_secs_f64()
}

/// `a`'s frame time over `b`'s: the median of [`PAIRS`] pairs, every other
/// pair in the other order.
fn alternating_ratio(a: &mut HeadlessApp, b: &mut HeadlessApp) -> f64 {
    let mut ratios: Vec<f64> = (0..PAIRS)
        .map(|i| {
            if i % 2 == 0 {
                let ta = frame_once(a);
                ta / frame_once(b)
            } else {
                let tb = frame_once(b);
                frame_once(a) / tb
            }
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    ratios[ratios.len() / 2]
}

fn frame(c: &mut Criterion) {
    let mut g = c.benchmark_group("bevy frame");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    for name in SCENES {
        for (width, height) in SIZES {
            let with_scene = scene(name, width, height);
            let mut bare_scene = with_scene.clone();
            bare_scene.mirrors.clear();
            let mut with = ready(&with_scene, None);
            let mut bare = ready(&bare_scene, None);
            let speculum = with.world_mut().resource::<SpeculumFrame>().clone();
            if std::env::var_os("SPECULUM_BENCH_TIMES_ONLY").is_none() {
                let ideal = speculum.ideal_ratio();
                let measured = alternating_ratio(&mut with, &mut bare);
                eprintln!(
                    "{name} {width}x{height}: {} reflection passes, ideal ratio {ideal:.3}, \
                     measured (median of {PAIRS} alternating pairs) {measured:.3}, {:.2} x the ideal",
                    speculum.passes_drawn,
                    measured / ideal
                );
                breakdown(name, &with_scene, &speculum, &mut bare);
            }
            g.bench_function(format!("{name} {width}x{height}"), |b| {
                b.iter(|| frame_once(&mut with))
            });
            g.bench_function(format!("{name} {width}x{height} without mirrors"), |b| {
                b.iter(|| frame_once(&mut bare))
            });
        }
    }
    g.finish();
}

/// What each reflection pass of `full`'s plan adds to the frame (see the
/// module docs), printed.
fn breakdown(
    name: &str,
    scene: &speculum_scene::Scene,
    full: &SpeculumFrame,
    bare: &mut HeadlessApp,
) {
    let Some(plan) = full.plan.as_ref() else {
        return;
    };
    let camera = plan.camera().viewport;
    let image = f64::from(camera.x) * f64::from(camera.y);
    eprintln!("  budget  pass added (depth, scissor)  pixel share  frame/bare  added  added/share");
    let mut before = 1.0;
    let mut kept: Vec<Vec<speculum::plan::Surface>> = Vec::new();
    for k in 1..plan.passes().len() {
        let mut app = ready(scene, Some(k + 1));
        let drawn = app.world_mut().resource::<SpeculumFrame>().clone();
        let Some(cut) = drawn.plan.as_ref() else {
            return;
        };
        // The passes this budget keeps that the one before did not (one,
        // where the planner's choice grows pass by pass).
        let added_passes: Vec<&speculum::plan::Pass> = cut.passes()[1..]
            .iter()
            .filter(|p| !kept.contains(&p.path))
            .collect();
        let ratio = alternating_ratio(&mut app, bare);
        let share = added_passes.iter().map(|p| p.pixels).sum::<u64>() as f64 / image;
        let added = ratio - before;
        let what: Vec<String> = added_passes
            .iter()
            .map(|p| {
                format!(
                    "{} deep {}x{}",
                    p.depth(),
                    p.scissor.width,
                    p.scissor.height
                )
            })
            .collect();
        eprintln!(
            "  {name} k={k:>2}  {:<24}  {share:>11.3}  {ratio:>10.3}  {added:>5.3}  {:>11.2}",
            what.join(", "),
            added / share.max(1e-9),
        );
        kept = cut.passes()[1..].iter().map(|p| p.path.clone()).collect();
        before = ratio;
    }
}

criterion_group!(benches, frame);
criterion_main!(benches);
