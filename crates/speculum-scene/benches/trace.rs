//! Rays per second of the reference tracer on `scenes/mirror-room.json`
//! (320 x 240, 8 boxes and spheres, 2 mirrors, 3 bounces): all cores (rayon)
//! against one thread, in the same run. The ratio of the two throughputs is
//! the parallel speed-up.
//!
//! ```text
//! cargo bench -p speculum-scene --bench trace
//! ```

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use speculum_scene::{Scene, TraceOptions, Tracer};

fn bench_trace(c: &mut Criterion) {
    let path = speculum_test_kit::repo("scenes/mirror-room.json");
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let tracer = Tracer::new(&scene);
    let rays = u64::from(scene.camera.width) * u64::from(scene.camera.height);

    let mut group = c.benchmark_group("trace/mirror-room");
    group.sample_size(10);
    group.throughput(Throughput::Elements(rays));
    group.bench_function("single-thread", |b| {
        let options = TraceOptions {
            samples: 1,
            parallel: false,
            ..TraceOptions::default()
        };
        b.iter(|| black_box(tracer.render(black_box(&options))));
    });
    group.bench_function(
        format!("rayon-{}-threads", rayon::current_num_threads()),
        |b| {
            let options = TraceOptions {
                samples: 1,
                parallel: true,
                ..TraceOptions::default()
            };
            b.iter(|| black_box(tracer.render(black_box(&options))));
        },
    );
    group.finish();
}

criterion_group!(benches, bench_trace);
criterion_main!(benches);
