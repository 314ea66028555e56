//! Shared helpers for the cross-crate tests: a small deterministic random
//! number generator and random scene construction.

pub mod building;

use speculum::glam::{Vec2, Vec3};

/// xorshift64*: deterministic, seedable, good enough to place mirrors.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a non-zero seed (zero is replaced).
    pub fn new(seed: u64) -> Rng {
        Rng(seed.max(1))
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }

    /// A point uniform in the cube `[-s, s]^3`.
    pub fn in_cube(&mut self, s: f32) -> Vec3 {
        Vec3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }

    /// A unit vector, uniform on the sphere.
    pub fn direction(&mut self) -> Vec3 {
        loop {
            let v = self.in_cube(1.0);
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

/// The distance from `p` to the boundary of the polygon `poly`.
pub fn distance_to_boundary(poly: &[Vec2], p: Vec2) -> f32 {
    let mut best = f32::INFINITY;
    for (i, a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let e = b - *a;
        let t = if e.length_squared() > 0.0 {
            ((p - *a).dot(e) / e.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        best = best.min((*a + e * t - p).length());
    }
    best
}

/// Whether the convex polygon `poly` (either winding) contains `p`.
pub fn convex_contains(poly: &[Vec2], p: Vec2) -> bool {
    let mut sign = 0.0f32;
    for (i, a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let c = (b - *a).perp_dot(p - *a);
        if c != 0.0 {
            if sign == 0.0 {
                sign = c.signum();
            } else if c.signum() != sign {
                return false;
            }
        }
    }
    poly.len() >= 3
}
