//! The planner: two facing mirrors at 64 bounces, 16 mirrors around a room
//! at 6 bounces, and the time per emitted pass at depths 4, 8 and 16; with
//! portals, the time per emitted pass of a tunnel of two facing portals at
//! 12 passages and of a room with 4 portal pairs and 4 mirrors at 4
//! surfaces, against the mirror room's at depth 4 in the same run; and
//! stereo planning (`plan_stereo`): for each scene, one eye's mono plan
//! and the pair's stereo plan (IPD 0.064), one after the other in the same
//! run, so their ratio is the pair's cost over one eye's.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use speculum::glam::Vec2;
use speculum::glam::{UVec2, Vec3};
use speculum::plan::{Budgets, Camera, Eye, Mirror, Occluder, Portal, World, build, build_world};
use speculum::{DepthRange, look_at, perspective};

fn rect(c: Vec3, n: Vec3, half_w: f32, half_h: f32, reflectance: f32) -> Mirror {
    let right = Vec3::Y.cross(n).normalize();
    let up = n.cross(right);
    let v = vec![
        c - right * half_w - up * half_h,
        c + right * half_w - up * half_h,
        c + right * half_w + up * half_h,
        c - right * half_w + up * half_h,
    ];
    Mirror::new(v, Vec3::splat(reflectance)).unwrap()
}

fn camera(eye: Vec3, target: Vec3) -> Camera {
    let view = look_at(eye, target, Vec3::Y).unwrap();
    let proj = perspective(1.2, 16.0 / 9.0, 0.05, 500.0, DepthRange::ZeroToOne).unwrap();
    Camera::new(view, proj, UVec2::new(1280, 720), DepthRange::ZeroToOne).unwrap()
}

/// 16 mirrors on the walls of an octagonal room of radius 5, two per wall.
fn octagon_room() -> Vec<Mirror> {
    let mut room = Vec::new();
    for i in 0..8 {
        let a = i as f32 * core::f32::consts::TAU / 8.0;
        let out = Vec3::new(a.cos(), 0.0, a.sin());
        let side = Vec3::Y.cross(out).normalize();
        for s in [-1.0, 1.0] {
            room.push(rect(
                out * 5.0 + side * s * 1.0 + Vec3::Y * 1.5,
                -out,
                0.9,
                1.2,
                0.8,
            ));
        }
    }
    room
}

fn planner(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);

    // Two facing mirrors, the eye sees one: a chain of 64 passes.
    let pair = [
        rect(Vec3::new(0.0, 1.0, -2.0), Vec3::Z, 2.0, 2.0, 0.99),
        rect(Vec3::new(0.0, 1.0, 2.0), -Vec3::Z, 2.0, 2.0, 0.99),
    ];
    let cam = camera(Vec3::new(0.3, 1.2, 0.5), Vec3::new(0.0, 1.0, -2.0));
    let b = Budgets {
        min_weight: 0.0,
        ..Budgets::default()
    };
    let p = build(&cam, &pair, 64, &b).unwrap();
    eprintln!("facing pair, 64 bounces: {} passes", p.passes().len());
    g.bench_function("facing_pair_64_bounces", |bn| {
        bn.iter(|| build(black_box(&cam), black_box(&pair), 64, &b))
    });

    // 16 mirrors on the walls of an octagonal room (two per wall), 6 bounces, default budgets.
    let room = octagon_room();
    let cam_room = camera(Vec3::new(0.5, 1.6, 0.3), Vec3::new(-3.0, 1.4, -4.0));
    let p = build(&cam_room, &room, 6, &Budgets::default()).unwrap();
    eprintln!(
        "room, 16 mirrors, 6 bounces: {} passes, max depth {}, pruned {:?}",
        p.passes().len(),
        p.max_depth(),
        p.pruned()
    );
    g.bench_function("room_16_mirrors_6_bounces", |bn| {
        bn.iter(|| {
            build(
                black_box(&cam_room),
                black_box(&room),
                6,
                &Budgets::default(),
            )
        })
    });
    g.finish();

    // Per emitted pass, at depth 4, 8, 16: the room with nothing pruned but
    // the pass budget, so each plan emits the same number of passes.
    let mut g = c.benchmark_group("plan_per_pass");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    for depth in [4usize, 8, 16] {
        let b = Budgets {
            max_passes: 256,
            min_pixels: 1,
            min_weight: 0.0,
            stencil_bits: 8,
        };
        let p = build(&cam_room, &room, depth, &b).unwrap();
        let n = p.passes().len() as u64;
        eprintln!(
            "room at depth {depth}: {n} passes, max depth {}",
            p.max_depth()
        );
        g.throughput(Throughput::Elements(n));
        g.bench_with_input(BenchmarkId::from_parameter(depth), &depth, |bn, &d| {
            bn.iter(|| build(black_box(&cam_room), black_box(&room), d, &b))
        });
    }
    g.finish();
}

/// Nothing pruned but the pass budget (256 passes).
fn everything() -> Budgets {
    Budgets {
        max_passes: 256,
        min_pixels: 1,
        min_weight: 0.0,
        stencil_bits: 8,
    }
}

/// A portal on the rectangle at `c` facing `n`, `up` +y, leading to `to`.
fn portal(c: Vec3, n: Vec3, half: Vec2, to: usize) -> Portal {
    Portal::rectangle(c, n, Vec3::Y, half, Vec3::splat(0.97), to).unwrap()
}

/// The octagonal room's eight walls: on four, a portal pair's ends (each
/// pair on opposite walls); on the other four, a mirror.
fn portal_room() -> (Vec<Mirror>, Vec<Portal>) {
    let mut pairs = Vec::new();
    let mut mirrors = Vec::new();
    for i in 0..8 {
        let a = i as f32 * core::f32::consts::TAU / 8.0;
        let out = Vec3::new(a.cos(), 0.0, a.sin());
        let c = out * 5.0 + Vec3::Y * 1.5;
        if i % 2 == 0 {
            // Walls 0, 2, 4, 6: two portal ends each, side by side.
            let side = Vec3::Y.cross(out).normalize();
            for s in [-1.0f32, 1.0] {
                pairs.push((c + side * s * 1.0, -out));
            }
        } else {
            mirrors.push(rect(c, -out, 1.8, 1.2, 0.8));
        }
    }
    // 8 portal ends, 2 per wall: end e leads to end (e + 4) mod 8, on the
    // opposite wall (and back): 4 pairs.
    let ends: Vec<Portal> = (0..8)
        .map(|e| {
            let (c, n) = pairs[e];
            portal(c, n, Vec2::new(0.9, 1.2), (e + 4) % 8)
        })
        .collect();
    (mirrors, ends)
}

fn portals(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan_portals_per_pass");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    let everything = everything();
    // The baseline: the mirror room of `plan_per_pass` at depth 4.
    let room = octagon_room();
    let cam_room = camera(Vec3::new(0.5, 1.6, 0.3), Vec3::new(-3.0, 1.4, -4.0));
    let p = build(&cam_room, &room, 4, &everything).unwrap();
    g.throughput(Throughput::Elements(p.passes().len() as u64));
    g.bench_function("baseline_mirror_room_depth_4", |bn| {
        bn.iter(|| build(black_box(&cam_room), black_box(&room), 4, &everything))
    });

    // Two facing portals 6 apart, the eye between them looking at one: a
    // tunnel of 12 passages.
    let tunnel = [
        portal(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec2::splat(1.5), 1),
        portal(Vec3::new(0.0, 1.0, 3.0), Vec3::NEG_Z, Vec2::splat(1.5), 0),
    ];
    let cam = camera(Vec3::new(0.3, 1.2, 1.0), Vec3::new(0.0, 1.0, -3.0));
    let world = World {
        portals: &tunnel,
        ..World::default()
    };
    let p = build_world(&cam, &world, 12, &everything).unwrap();
    eprintln!("portal tunnel, 12 passages: {} passes", p.passes().len());
    g.throughput(Throughput::Elements(p.passes().len() as u64));
    g.bench_function("tunnel_12_passages", |bn| {
        bn.iter(|| build_world(black_box(&cam), black_box(&world), 12, &everything))
    });

    let (mirrors, ends) = portal_room();
    let world = World {
        mirrors: &mirrors,
        portals: &ends,
        ..World::default()
    };
    let p = build_world(&cam_room, &world, 4, &everything).unwrap();
    eprintln!(
        "room, 4 portal pairs and 4 mirrors, 4 surfaces: {} passes, max depth {}, pruned {:?}",
        p.passes().len(),
        p.max_depth(),
        p.pruned()
    );
    g.throughput(Throughput::Elements(p.passes().len() as u64));
    g.bench_function("room_4_pairs_4_mirrors_depth_4", |bn| {
        bn.iter(|| build_world(black_box(&cam_room), black_box(&world), 4, &everything))
    });
    g.finish();
}

/// Mono against stereo, scene by scene: `plan_stereo/<scene>/mono` plans
/// the left eye alone, `plan_stereo/<scene>/stereo` both eyes of the same
/// head (IPD 0.064).
fn stereo(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan_stereo");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    let everything = everything();
    let pair = vec![
        rect(Vec3::new(0.0, 1.0, -2.0), Vec3::Z, 2.0, 2.0, 0.99),
        rect(Vec3::new(0.0, 1.0, 2.0), -Vec3::Z, 2.0, 2.0, 0.99),
    ];
    let room = octagon_room();
    let (portal_mirrors, ends) = portal_room();
    // Four pillars in the octagonal room, between the eye and some mirrors.
    let pillars: Vec<Occluder> = (0..4)
        .map(|i| {
            let a = (i as f32 + 0.5) * core::f32::consts::TAU / 4.0;
            let c = Vec3::new(a.cos(), 0.0, a.sin()) * 2.5;
            Occluder::aabb(c - Vec3::new(0.3, 0.0, 0.3), c + Vec3::new(0.3, 3.0, 0.3)).unwrap()
        })
        .collect();
    let pair_cam = camera(Vec3::new(0.3, 1.2, 0.5), Vec3::new(0.0, 1.0, -2.0));
    let room_cam = camera(Vec3::new(0.5, 1.6, 0.3), Vec3::new(-3.0, 1.4, -4.0));
    let no_dim = Budgets {
        min_weight: 0.0,
        ..Budgets::default()
    };
    let scenes: [(&str, Camera, World, usize, Budgets); 5] = [
        (
            "facing_pair_64_bounces",
            pair_cam,
            World {
                mirrors: &pair,
                ..World::default()
            },
            64,
            no_dim,
        ),
        (
            "room_16_mirrors_6_bounces",
            room_cam,
            World {
                mirrors: &room,
                ..World::default()
            },
            6,
            Budgets::default(),
        ),
        (
            "room_16_mirrors_depth_4_256_passes",
            room_cam,
            World {
                mirrors: &room,
                ..World::default()
            },
            4,
            everything,
        ),
        (
            "room_4_pairs_4_mirrors_depth_4",
            room_cam,
            World {
                mirrors: &portal_mirrors,
                portals: &ends,
                ..World::default()
            },
            4,
            everything,
        ),
        (
            "room_16_mirrors_4_pillars_6_bounces",
            room_cam,
            World {
                mirrors: &room,
                occluders: &pillars,
                ..World::default()
            },
            6,
            Budgets::default(),
        ),
    ];
    for (name, head, world, bounces, budgets) in scenes {
        let eyes = head.stereo_pair(0.064).unwrap();
        let mono = build_world(&eyes[Eye::Left], &world, bounces, &budgets).unwrap();
        let pair = build_world(&eyes, &world, bounces, &budgets).unwrap();
        eprintln!(
            "{name}: left eye {} passes, pair {} passes",
            mono.passes().len(),
            pair.passes().len()
        );
        g.bench_function(BenchmarkId::new(name, "mono"), |bn| {
            bn.iter(|| {
                build_world(
                    black_box(&eyes[Eye::Left]),
                    black_box(&world),
                    bounces,
                    &budgets,
                )
            })
        });
        g.bench_function(BenchmarkId::new(name, "stereo"), |bn| {
            bn.iter(|| build_world(black_box(&eyes), black_box(&world), bounces, &budgets))
        });
    }
    g.finish();
}

criterion_group!(benches, planner, portals, stereo);
criterion_main!(benches);
