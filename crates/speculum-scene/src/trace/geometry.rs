//! The tracer's own geometry, in `f64`: the scene's surfaces as it
//! intersects them, the ray tests against each, and the two laws of optics
//! it follows. Independent of the core crate's math, so that it can check it.
//!
//! ```text
//! hit_box       slab test, the nearer of entry and exit in [t_min, t_max], outward normal
//! hit_sphere    |o + t d - c| = r, the nearer root in range, outward normal
//! hit_mesh      the AABB first, then each triangle (Moller-Trumbore, two-sided)
//! hit_polygon   the plane, then inside every edge (edges inclusive), either side
//! reflect       d - 2 dot(d, n) n
//! refract       Snell's law in vector form; None on total internal reflection
//! ```

use crate::glam::DVec3;

#[derive(Debug, Clone)]
pub(super) enum Prim {
    Box {
        min: DVec3,
        max: DVec3,
    },
    Sphere {
        center: DVec3,
        radius: f64,
    },
    Mesh {
        min: DVec3,
        max: DVec3,
        triangles: Vec<Tri>,
    },
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Tri {
    pub(super) a: DVec3,
    pub(super) e1: DVec3,
    pub(super) e2: DVec3,
    pub(super) normal: DVec3,
}

#[derive(Debug, Clone)]
pub(super) struct PMirror {
    pub(super) vertices: Vec<DVec3>,
    pub(super) normal: DVec3,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct PSphere {
    pub(super) center: DVec3,
    pub(super) radius: f64,
    pub(super) concave: bool,
}

/// A portal in f64: its rectangle, its frame and the index of its exit.
#[derive(Debug, Clone)]
pub(super) struct PPortal {
    pub(super) polygon: PMirror,
    pub(super) center: DVec3,
    pub(super) right: DVec3,
    pub(super) up: DVec3,
    pub(super) to: usize,
}

#[derive(Debug, Clone)]
pub(super) struct PWater {
    pub(super) polygon: PMirror,
    pub(super) ior: f64,
}

/// The mirror image of direction `d` in a plane of unit normal `n` (either sign).
pub(super) fn reflect(d: DVec3, n: DVec3) -> DVec3 {
    (d - 2.0 * d.dot(n) * n).normalize()
}

/// Snell's law in vector form, for a unit direction `d` meeting a surface
/// whose unit normal `f` faces it (`dot(d, f) < 0`), with `eta = n1 / n2`:
///
/// ```text
/// cos_i = -dot(d, f), k = 1 - eta^2 (1 - cos_i^2) = cos_t^2
/// t = eta d + (eta cos_i - sqrt(k)) f
/// ```
///
/// (the tangential part `eta (d + cos_i f)` has length `eta sin_i = sin_t`,
/// the normal part is `-cos_t f`). `None` when `k < 0`: total internal reflection.
pub(super) fn refract(d: DVec3, f: DVec3, eta: f64) -> Option<DVec3> {
    let cos_i = -d.dot(f);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        return None;
    }
    Some((eta * d + (eta * cos_i - k.sqrt()) * f).normalize())
}

/// Slab test; the smallest of the entry and exit distances in `[t_min, t_max]`,
/// with the outward normal of the face hit.
pub(super) fn hit_box(
    o: DVec3,
    d: DVec3,
    min: DVec3,
    max: DVec3,
    t_min: f64,
    t_max: f64,
) -> Option<(f64, DVec3)> {
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut axis0, mut axis1) = (0, 0);
    for a in 0..3 {
        if d[a] == 0.0 {
            if o[a] < min[a] || o[a] > max[a] {
                return None;
            }
            continue;
        }
        let (mut ta, mut tb) = ((min[a] - o[a]) / d[a], (max[a] - o[a]) / d[a]);
        if ta > tb {
            core::mem::swap(&mut ta, &mut tb);
        }
        if ta > t0 {
            t0 = ta;
            axis0 = a;
        }
        if tb < t1 {
            t1 = tb;
            axis1 = a;
        }
    }
    if t0 > t1 {
        return None;
    }
    let face = |axis: usize, sign: f64| {
        let mut n = DVec3::ZERO;
        n[axis] = sign;
        n
    };
    if (t_min..=t_max).contains(&t0) {
        // Entering: the face looks against the ray.
        Some((t0, face(axis0, -d[axis0].signum())))
    } else if (t_min..=t_max).contains(&t1) {
        // Leaving: the face looks along the ray.
        Some((t1, face(axis1, d[axis1].signum())))
    } else {
        None
    }
}

/// `|o + t d - c| = r` for unit `d`: `t = -b -+ sqrt(b^2 - (|o - c|^2 - r^2))`, `b = d.(o - c)`.
pub(super) fn hit_sphere(
    o: DVec3,
    d: DVec3,
    c: DVec3,
    r: f64,
    t_min: f64,
    t_max: f64,
) -> Option<(f64, DVec3)> {
    let oc = o - c;
    let b = d.dot(oc);
    let disc = b * b - (oc.length_squared() - r * r);
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let t = [-b - s, -b + s]
        .into_iter()
        .find(|t| (t_min..=t_max).contains(t))?;
    Some((t, (o + d * t - c) / r))
}

/// Moller-Trumbore, two-sided, after a bounding-box test.
pub(super) fn hit_mesh(
    o: DVec3,
    d: DVec3,
    min: DVec3,
    max: DVec3,
    triangles: &[Tri],
    t_min: f64,
    t_max: f64,
) -> Option<(f64, DVec3)> {
    hit_box(o, d, min, max, f64::NEG_INFINITY, f64::INFINITY)?;
    let mut best: Option<(f64, DVec3)> = None;
    let mut limit = t_max;
    for tri in triangles {
        let p = d.cross(tri.e2);
        let det = tri.e1.dot(p);
        if det == 0.0 {
            continue;
        }
        let inv = 1.0 / det;
        let s = o - tri.a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            continue;
        }
        let q = s.cross(tri.e1);
        let v = d.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            continue;
        }
        let t = tri.e2.dot(q) * inv;
        if (t_min..=limit).contains(&t) {
            limit = t;
            best = Some((t, tri.normal));
        }
    }
    best
}

/// Ray against a convex polygon (edges inclusive); either side.
pub(super) fn hit_polygon(o: DVec3, d: DVec3, m: &PMirror, t_min: f64, t_max: f64) -> Option<f64> {
    let n = m.normal;
    let denom = d.dot(n);
    if denom == 0.0 {
        return None;
    }
    let first = *m.vertices.first()?;
    let t = (first - o).dot(n) / denom;
    if !(t_min..=t_max).contains(&t) {
        return None;
    }
    let p = o + d * t;
    let k = m.vertices.len();
    for i in 0..k {
        let a = m.vertices[i];
        let b = m.vertices[(i + 1) % k];
        if (b - a).cross(p - a).dot(n) < 0.0 {
            return None;
        }
    }
    Some(t)
}
