//! Reflection matrix, oblique projection and scissor construction, against
//! one `Mat4` multiply (the baseline, in the same run).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use speculum::glam::{Mat4, UVec2, Vec3, Vec4};
use speculum::{
    DepthRange, Plane, look_at, oblique_near_plane, perspective, reflection_matrix, scissor_rect,
};

fn construction(c: &mut Criterion) {
    let mut g = c.benchmark_group("construction");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    let a = look_at(Vec3::new(1.0, 2.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
    let b = perspective(1.0, 1.5, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
    g.bench_function("baseline_mat4_mul", |bn| {
        bn.iter(|| black_box(black_box(a) * black_box(b)))
    });
    let plane =
        Plane::from_point_normal(Vec3::new(0.0, 0.0, -3.0), Vec3::new(0.1, 0.2, 1.0)).unwrap();
    g.bench_function("reflection_matrix", |bn| {
        bn.iter(|| reflection_matrix(black_box(&plane)))
    });
    let clip = Vec4::new(0.1, 0.2, -0.97, -3.0);
    for depth in [
        DepthRange::NegOneToOne,
        DepthRange::ZeroToOne,
        DepthRange::ReverseZ,
    ] {
        let p = perspective(1.0, 1.5, 0.1, 100.0, depth).unwrap();
        g.bench_function(format!("oblique_near_plane_{depth:?}"), |bn| {
            bn.iter(|| oblique_near_plane(black_box(p), black_box(clip), depth))
        });
    }
    let quad = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let vp: Mat4 = b * a;
    g.bench_function("scissor_rect_quad", |bn| {
        bn.iter(|| scissor_rect(black_box(&quad), black_box(vp), UVec2::new(1920, 1080)))
    });
    // The same quad crossing the eye plane (clipping produces new vertices).
    let floor = [
        Vec3::new(-50.0, 0.0, 50.0),
        Vec3::new(50.0, 0.0, 50.0),
        Vec3::new(50.0, 0.0, -50.0),
        Vec3::new(-50.0, 0.0, -50.0),
    ];
    g.bench_function("scissor_rect_floor_under_camera", |bn| {
        bn.iter(|| scissor_rect(black_box(&floor), black_box(vp), UVec2::new(1920, 1080)))
    });
    g.finish();
}

criterion_group!(benches, construction);
criterion_main!(benches);
