//! Plan time and passes of `scenes/house.json` (8 rooms and a corridor,
//! 29 mirrors, 50 boxes and balls, 4 bounces, default budgets) with the
//! scene's boxes and spheres as occluders and without, in the same run.
//! The plan with occluders does more per candidate (the occlusion test) and
//! emits fewer passes; the ratio of the two times is what the test costs
//! or saves on the CPU (every pass it prunes is a pass the GPU never draws).
//! The same for a view from the corridor at 1280x720 (a frame of the
//! render bench's walk through the house).
//!
//! ```text
//! cargo bench -p speculum-scene --bench plan
//! ```

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use speculum_scene::{PlanOptions, Scene};

fn bench_plan(c: &mut Criterion) {
    let path = speculum_test_kit::repo("scenes/house.json");
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let with = PlanOptions::default();
    let without = PlanOptions {
        occlusion: false,
        ..PlanOptions::default()
    };
    for (name, options) in [("with occluders", &with), ("without occluders", &without)] {
        let plan = scene.plan(options).expect("house.json plans");
        eprintln!(
            "house.json {name}: {} passes, deepest {}, pruned {:?}",
            plan.passes().len(),
            plan.max_depth(),
            plan.pruned()
        );
    }
    let mut group = c.benchmark_group("plan/house");
    group
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    group.bench_function("without-occluders", |b| {
        b.iter(|| black_box(scene.plan(black_box(&without))))
    });
    group.bench_function("with-occluders", |b| {
        b.iter(|| black_box(scene.plan(black_box(&with))))
    });
    // A frame of the render bench's walk: in the corridor at 1280x720,
    // looking east along it, where many mirrors face the eye.
    let mut corridor = scene.clone();
    corridor.camera.eye = speculum_scene::glam::Vec3::new(12.0, 1.6, 6.0);
    corridor.camera.target = speculum_scene::glam::Vec3::new(17.0, 1.3, 6.0);
    (corridor.camera.width, corridor.camera.height) = (1280, 720);
    for (name, options) in [
        ("corridor 1280x720 with occluders", &with),
        ("corridor 1280x720 without occluders", &without),
    ] {
        let plan = corridor.plan(options).expect("the corridor view plans");
        eprintln!(
            "house.json, {name}: {} passes, pruned {:?}",
            plan.passes().len(),
            plan.pruned()
        );
        group.bench_function(name, |b| {
            b.iter(|| black_box(corridor.plan(black_box(options))))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_plan);
criterion_main!(benches);
