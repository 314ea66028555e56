//! Random buildings: rooms of boxes joined by doorways, mirrors on the
//! walls, objects on the floors, the camera anywhere (the scenes of the
//! occlusion tests).
//!
//! A grid of 2 x 2 to 3 x 3 rooms with walls of boxes, doorways with
//! lintels between most rooms, a floor and often a ceiling; one to three
//! wall mirrors per room on the inner faces, sometimes a floor mirror;
//! boxes and balls on the floors; the camera anywhere in a room, now and
//! then outside the building; lambert shading, 1 to 4 bounces.

use serde_json::{Value, json};

use crate::Rng;

/// Wall thickness, door height.
const WALL: f32 = 0.2;
const DOOR_HEIGHT: f32 = 2.1;

/// A wall along x (`along_x`) or z at `at` from `a` to `b`, with an optional
/// door `[d0, d1]`: its boxes, each `(min, max)`. Walls overlap at the
/// corners by half their thickness.
fn wall(
    along_x: bool,
    at: f32,
    a: f32,
    b: f32,
    door: Option<(f32, f32)>,
    height: f32,
) -> Vec<([f32; 3], [f32; 3])> {
    let h = WALL * 0.5;
    let piece = |u0: f32, u1: f32, y0: f32, y1: f32| {
        if along_x {
            ([u0, y0, at - h], [u1, y1, at + h])
        } else {
            ([at - h, y0, u0], [at + h, y1, u1])
        }
    };
    match door {
        None => vec![piece(a - h, b + h, 0.0, height)],
        Some((d0, d1)) => vec![
            piece(a - h, d0, 0.0, height),
            piece(d1, b + h, 0.0, height),
            piece(d0, d1, DOOR_HEIGHT, height),
        ],
    }
}

/// A random building scene as JSON, `width` x `width * 3 / 4` pixels.
pub fn random_building(rng: &mut Rng, width: u32) -> Value {
    let nx = 2 + (rng.unit() * 2.0) as usize;
    let nz = 2 + (rng.unit() * 2.0) as usize;
    let height = rng.range(2.5, 3.0);
    let mut xs = vec![0.0f32];
    for _ in 0..nx {
        xs.push(xs.last().unwrap() + rng.range(3.0, 5.0));
    }
    let mut zs = vec![0.0f32];
    for _ in 0..nz {
        zs.push(zs.last().unwrap() + rng.range(3.0, 5.0));
    }
    let mut boxes: Vec<([f32; 3], [f32; 3])> = Vec::new();
    // Doors of each wall segment: x_doors[j][i] on the line z = zs[j],
    // from xs[i] to xs[i + 1]; z_doors[i][j] on x = xs[i], zs[j] to zs[j + 1].
    let door = |rng: &mut Rng, interior: bool, a: f32, b: f32| {
        (interior && rng.unit() < 0.8).then(|| {
            let w = rng.range(0.8, 1.2);
            let d0 = rng.range(a + 0.3, b - 0.3 - w);
            (d0, d0 + w)
        })
    };
    let mut x_doors = vec![vec![None; nx]; nz + 1];
    for (j, row) in x_doors.iter_mut().enumerate() {
        for (i, d) in row.iter_mut().enumerate() {
            *d = door(rng, j > 0 && j < nz, xs[i], xs[i + 1]);
            boxes.extend(wall(true, zs[j], xs[i], xs[i + 1], *d, height));
        }
    }
    let mut z_doors = vec![vec![None; nz]; nx + 1];
    for (i, col) in z_doors.iter_mut().enumerate() {
        for (j, d) in col.iter_mut().enumerate() {
            *d = door(rng, i > 0 && i < nx, zs[j], zs[j + 1]);
            boxes.extend(wall(false, xs[i], zs[j], zs[j + 1], *d, height));
        }
    }
    let (x1, z1) = (*xs.last().unwrap(), *zs.last().unwrap());
    boxes.push(([-WALL, -0.1, -WALL], [x1 + WALL, 0.0, z1 + WALL]));
    if rng.unit() < 0.6 {
        boxes.push(([-WALL, height, -WALL], [x1 + WALL, height + 0.1, z1 + WALL]));
    }
    let mut objects: Vec<Value> = boxes
        .iter()
        .map(|(lo, hi)| {
            let c: Vec<f32> = (0..3).map(|k| 0.5 * (lo[k] + hi[k])).collect();
            let e: Vec<f32> = (0..3).map(|k| 0.5 * (hi[k] - lo[k])).collect();
            json!({"kind": "box", "center": c, "half_extents": e, "color": [0.7, 0.7, 0.65]})
        })
        .collect();
    let mut mirrors = Vec::new();
    let inner = WALL * 0.5 + 0.01;
    for i in 0..nx {
        for j in 0..nz {
            let (rx0, rx1, rz0, rz1) = (xs[i], xs[i + 1], zs[j], zs[j + 1]);
            let mut used: Vec<(usize, f32, f32)> = Vec::new();
            for _ in 0..2 + (rng.unit() * 3.0) as usize {
                // Side 0: z = rz0 facing +z; 1: z = rz1 facing -z; 2: x = rx0
                // facing +x; 3: x = rx1 facing -x.
                let side = (rng.unit() * 4.0) as usize;
                let (a, b, d) = match side {
                    0 => (rx0, rx1, x_doors[j][i]),
                    1 => (rx0, rx1, x_doors[j + 1][i]),
                    2 => (rz0, rz1, z_doors[i][j]),
                    _ => (rz0, rz1, z_doors[i + 1][j]),
                };
                let hw = rng.range(0.3, 1.0);
                let hh = rng.range(0.3, 0.9);
                let u = rng.range(a + WALL + hw, b - WALL - hw);
                let clear_of = |lo: f32, hi: f32| u + hw + 0.05 < lo || u - hw - 0.05 > hi;
                if d.is_some_and(|(d0, d1)| !clear_of(d0, d1))
                    || used
                        .iter()
                        .any(|&(s, lo, hi)| s == side && !clear_of(lo, hi))
                {
                    continue;
                }
                used.push((side, u - hw, u + hw));
                let y = rng.range(0.3 + hh, height - 0.2 - hh);
                let (center, normal) = match side {
                    0 => ([u, y, rz0 + inner], [0.0, 0.0, 1.0]),
                    1 => ([u, y, rz1 - inner], [0.0, 0.0, -1.0]),
                    2 => ([rx0 + inner, y, u], [1.0, 0.0, 0.0]),
                    _ => ([rx1 - inner, y, u], [-1.0, 0.0, 0.0]),
                };
                mirrors.push(json!({
                    "center": center, "normal": normal, "up": [0, 1, 0],
                    "half_size": [hw, hh],
                    "reflectance": [rng.range(0.6, 0.95), rng.range(0.6, 0.95), rng.range(0.6, 0.95)],
                }));
            }
            if rng.unit() < 0.2 {
                let c = [
                    rng.range(rx0 + 1.2, rx1 - 1.2),
                    0.01,
                    rng.range(rz0 + 1.2, rz1 - 1.2),
                ];
                mirrors.push(json!({"center": c, "normal": [0, 1, 0], "up": [0, 0, -1],
                                    "half_size": [rng.range(0.4, 1.0), rng.range(0.4, 1.0)],
                                    "reflectance": [0.8, 0.8, 0.8]}));
            }
            for _ in 0..(rng.unit() * 3.0) as usize {
                let (x, z) = (
                    rng.range(rx0 + 0.8, rx1 - 0.8),
                    rng.range(rz0 + 0.8, rz1 - 0.8),
                );
                let color = [
                    rng.range(0.2, 1.0),
                    rng.range(0.2, 1.0),
                    rng.range(0.2, 1.0),
                ];
                if rng.unit() < 0.5 {
                    let e = [
                        rng.range(0.15, 0.5),
                        rng.range(0.15, 0.6),
                        rng.range(0.15, 0.5),
                    ];
                    objects.push(json!({"kind": "box", "center": [x, e[1], z],
                                        "half_extents": e, "color": color}));
                } else {
                    let r = rng.range(0.15, 0.5);
                    objects.push(json!({"kind": "sphere", "center": [x, r, z], "radius": r,
                                        "color": color}));
                }
            }
        }
    }
    // The camera: in a random room, or now and then outside looking in.
    let (i, j) = (
        (rng.unit() * nx as f32) as usize,
        (rng.unit() * nz as f32) as usize,
    );
    let eye = if rng.unit() < 0.1 {
        [
            x1 * 0.5 + rng.range(-2.0, 2.0),
            rng.range(1.0, 2.0),
            z1 + rng.range(1.0, 4.0),
        ]
    } else {
        [
            rng.range(xs[i] + 0.4, xs[i + 1] - 0.4),
            rng.range(0.8, 2.0),
            rng.range(zs[j] + 0.4, zs[j + 1] - 0.4),
        ]
    };
    // Half the time towards another room's middle (through walls or a
    // doorway), else any way.
    let target = if rng.unit() < 0.5 {
        let (ti, tj) = (
            (rng.unit() * nx as f32) as usize,
            (rng.unit() * nz as f32) as usize,
        );
        [
            0.5 * (xs[ti] + xs[ti + 1]) + rng.range(-1.0, 1.0),
            rng.range(0.5, 2.0),
            0.5 * (zs[tj] + zs[tj + 1]) + rng.range(-1.0, 1.0),
        ]
    } else {
        let yaw = rng.range(0.0, std::f32::consts::TAU);
        let pitch = rng.range(-0.4, 0.2);
        [
            eye[0] + yaw.cos() * pitch.cos(),
            eye[1] + pitch.sin(),
            eye[2] + yaw.sin() * pitch.cos(),
        ]
    };
    json!({
        "camera": {"eye": eye, "target": target, "up": [0, 1, 0],
                   "fov_y_deg": rng.range(50.0, 90.0), "near": 0.05, "far": 200,
                   "width": width, "height": width * 3 / 4},
        "background": [0.3, 0.4, 0.6],
        "max_bounces": 1 + (rng.unit() * 4.0) as u32,
        "shading": "lambert",
        "light": {"direction_to_light": [0.3, 1.0, 0.5], "ambient": 0.3},
        "objects": objects,
        "mirrors": mirrors,
    })
}
