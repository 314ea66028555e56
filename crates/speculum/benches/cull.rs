//! `cull_spheres` over 100 000 spheres against a 6-plane portal frustum,
//! against a straightforward scalar loop: per sphere, per plane, early exit.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use speculum::glam::{Vec3, Vec4};
use speculum::{Plane, PortalFrustum};

const N: usize = 100_000;

/// The baseline: an array of spheres, each tested plane by plane, stopping
/// at the first plane that rejects it.
fn scalar_cull(planes: &[Vec4], spheres: &[(Vec3, f32)], visible: &mut [bool]) -> usize {
    let mut count = 0;
    for (v, (c, r)) in visible.iter_mut().zip(spheres) {
        let mut keep = true;
        for q in planes {
            if q.truncate().dot(*c) + q.w < -*r {
                keep = false;
                break;
            }
        }
        *v = keep;
        count += keep as usize;
    }
    count
}

fn cull(c: &mut Criterion) {
    // A square window 4 units ahead of the eye, and a far plane: 6 planes.
    let window = [
        Vec3::new(-1.0, -1.0, -4.0),
        Vec3::new(1.0, -1.0, -4.0),
        Vec3::new(1.0, 1.0, -4.0),
        Vec3::new(-1.0, 1.0, -4.0),
    ];
    let far = Plane::from_point_normal(Vec3::new(0.0, 0.0, -60.0), Vec3::Z).unwrap();
    let f = PortalFrustum::new(Vec3::ZERO, &window)
        .unwrap()
        .with_far(&far);
    assert_eq!(f.planes().len(), 6);
    // Spheres spread over a box around the frustum (a deterministic LCG).
    let mut state = 0x2545_f491_u32;
    let mut rnd = || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (state >> 8) as f32 / (1u32 << 24) as f32
    };
    let spheres: Vec<(Vec3, f32)> = (0..N)
        .map(|_| {
            (
                Vec3::new(rnd() * 40.0 - 20.0, rnd() * 40.0 - 20.0, -rnd() * 70.0),
                rnd() * 0.5,
            )
        })
        .collect();
    let (x, y, z, r): (Vec<f32>, Vec<f32>, Vec<f32>, Vec<f32>) = (
        spheres.iter().map(|s| s.0.x).collect(),
        spheres.iter().map(|s| s.0.y).collect(),
        spheres.iter().map(|s| s.0.z).collect(),
        spheres.iter().map(|s| s.1).collect(),
    );
    let mut visible = vec![false; N];
    let mut baseline = vec![false; N];
    let n_fast = f.cull_spheres(&x, &y, &z, &r, &mut visible);
    let n_base = scalar_cull(f.planes(), &spheres, &mut baseline);
    assert_eq!(n_fast, n_base);
    assert_eq!(visible, baseline);

    let mut g = c.benchmark_group("cull_100k_spheres_6_planes");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("baseline_scalar_early_exit", |b| {
        b.iter(|| {
            scalar_cull(
                black_box(f.planes()),
                black_box(&spheres),
                black_box(&mut baseline),
            )
        })
    });
    g.bench_function("cull_spheres", |b| {
        b.iter(|| {
            f.cull_spheres(
                black_box(&x),
                black_box(&y),
                black_box(&z),
                black_box(&r),
                black_box(&mut visible),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, cull);
criterion_main!(benches);
