//! Per-vertex virtual vertices for curved mirrors and refraction: the
//! spherical-mirror solver (convex and concave) and the exact refraction
//! solver over a tessellated object, against a `Mat4` point transform and
//! the planar `reflect_point` per vertex (the baselines, in the same run).
//!
//! Each solver twice: the one-off function per vertex
//! (`sphere_reflection_point`, `refraction_virtual_vertex`: the per-eye
//! setup redone for every vertex), and the prepared view a renderer uses
//! for one eye (`SphereMirrorView`, `RefractionView`: made once per
//! iteration, then one call per vertex).
//!
//! The sphere, the eye and the indices go through `black_box`, as a
//! renderer reads them from the scene: folded in as constants they change
//! the generated code (in one run here the prepared refraction from the air
//! took 1.3 x as long with literal indices).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use speculum::glam::{Mat4, Vec3};
use speculum::{
    Plane, RefractionView, SphereMirrorView, SphereSide, paraxial_refraction_matrix, reflect_point,
    refraction_virtual_vertex, sphere_reflection_point,
};

/// Vertices of a 64 x 64 grid.
const SIDE: usize = 64;

/// A `SIDE` x `SIDE` grid of points `origin + i du + j dv`.
fn grid(origin: Vec3, du: Vec3, dv: Vec3) -> Vec<Vec3> {
    let mut v = Vec::with_capacity(SIDE * SIDE);
    for i in 0..SIDE {
        for j in 0..SIDE {
            v.push(origin + i as f32 * du + j as f32 * dv);
        }
    }
    v
}

fn curved(c: &mut Criterion) {
    let mut g = c.benchmark_group("curved");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20)
        .throughput(Throughput::Elements((SIDE * SIDE) as u64));

    // A wall of vertices beside and behind a unit ball, eye in front.
    let eye = Vec3::new(0.3, 1.0, 6.0);
    let wall = grid(
        Vec3::new(-4.0, -3.0, -2.0),
        Vec3::new(8.0 / SIDE as f32, 0.0, 0.05),
        Vec3::new(0.0, 6.0 / SIDE as f32, 0.0),
    );
    let mut out = vec![Vec3::ZERO; wall.len()];

    let m = Mat4::from_rotation_y(0.3) * Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0));
    g.bench_function("baseline_mat4_transform_point3", |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&wall) {
                *o = black_box(m).transform_point3(*v);
            }
            black_box(&out);
        })
    });
    let mirror = Plane::from_point_normal(Vec3::new(0.0, -1.0, 0.0), Vec3::Y).unwrap();
    g.bench_function("baseline_planar_reflect_point", |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&wall) {
                *o = reflect_point(black_box(&mirror), *v);
            }
            black_box(&out);
        })
    });

    let visible = wall
        .iter()
        .filter(|x| sphere_reflection_point(Vec3::ZERO, 1.0, eye, **x, SphereSide::Convex).is_ok())
        .count();
    println!("convex: {visible} of {} vertices reflected", wall.len());
    g.bench_function("sphere_convex", |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&wall) {
                if let Ok(r) = sphere_reflection_point(
                    black_box(Vec3::ZERO),
                    black_box(1.0),
                    black_box(eye),
                    *v,
                    SphereSide::Convex,
                ) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });

    g.bench_function("sphere_convex_view", |b| {
        b.iter(|| {
            let view = SphereMirrorView::new(
                black_box(Vec3::ZERO),
                black_box(1.0),
                black_box(eye),
                SphereSide::Convex,
            )
            .unwrap();
            for (o, v) in out.iter_mut().zip(&wall) {
                if let Ok(r) = view.reflect(*v) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });

    // Inside a sphere of radius 10: the same wall, shifted inside, eye near
    // the wall's front.
    let inside: Vec<Vec3> = wall
        .iter()
        .map(|v| *v + Vec3::new(0.0, 0.0, -1.0))
        .collect();
    let inner_eye = Vec3::new(0.3, 1.0, 4.0);
    g.bench_function("sphere_concave", |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&inside) {
                if let Ok(r) = sphere_reflection_point(
                    black_box(Vec3::ZERO),
                    black_box(10.0),
                    black_box(inner_eye),
                    *v,
                    SphereSide::Concave,
                ) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });

    g.bench_function("sphere_concave_view", |b| {
        b.iter(|| {
            let view = SphereMirrorView::new(
                black_box(Vec3::ZERO),
                black_box(10.0),
                black_box(inner_eye),
                SphereSide::Concave,
            )
            .unwrap();
            for (o, v) in out.iter_mut().zip(&inside) {
                if let Ok(r) = view.reflect(*v) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });

    // A pond: the water surface y = 0, a grid of vertices 0.1 to 3 deep
    // under it, eye 1.7 above (looking down) or 2 below (looking up at a
    // grid above the water).
    let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let bed = grid(
        Vec3::new(-8.0, -0.1, -8.0),
        Vec3::new(16.0 / SIDE as f32, -2.9 / SIDE as f32, 0.0),
        Vec3::new(0.0, 0.0, 16.0 / SIDE as f32),
    );
    let above_eye = Vec3::new(0.0, 1.7, 5.0);
    g.bench_function("refraction_exact_eye_in_air", |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&bed) {
                if let Ok(r) = refraction_virtual_vertex(
                    black_box(&water),
                    black_box(1.0),
                    black_box(1.333),
                    black_box(above_eye),
                    *v,
                ) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });
    g.bench_function("refraction_exact_eye_in_air_view", |b| {
        b.iter(|| {
            let view = RefractionView::new(
                black_box(&water),
                black_box(1.0),
                black_box(1.333),
                black_box(above_eye),
            )
            .unwrap();
            for (o, v) in out.iter_mut().zip(&bed) {
                if let Ok(r) = view.refract(*v) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });
    let sky: Vec<Vec3> = bed.iter().map(|v| Vec3::new(v.x, -v.y, v.z)).collect();
    let below_eye = Vec3::new(0.0, -2.0, 5.0);
    g.bench_function("refraction_exact_eye_in_water", |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&sky) {
                if let Ok(r) = refraction_virtual_vertex(
                    black_box(&water),
                    black_box(1.333),
                    black_box(1.0),
                    black_box(below_eye),
                    *v,
                ) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });
    g.bench_function("refraction_exact_eye_in_water_view", |b| {
        b.iter(|| {
            let view = RefractionView::new(
                black_box(&water),
                black_box(1.333),
                black_box(1.0),
                black_box(below_eye),
            )
            .unwrap();
            for (o, v) in out.iter_mut().zip(&sky) {
                if let Ok(r) = view.refract(*v) {
                    *o = r.virtual_vertex;
                }
            }
            black_box(&out);
        })
    });
    let parax = paraxial_refraction_matrix(&water, 1.0, 1.333).unwrap();
    g.bench_function("refraction_paraxial_matrix", |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&bed) {
                *o = black_box(parax).transform_point3(*v);
            }
            black_box(&out);
        })
    });
    g.finish();
}

criterion_group!(benches, curved);
criterion_main!(benches);
