//! Helpers shared by the integration tests: approximate comparison and
//! proptest strategies (near-degenerate values included).

#![allow(dead_code)]

use proptest::prelude::*;
use speculum::glam::{Mat4, Vec3, Vec4};

/// `|a - b| <= tol * (1 + max(|a|, |b|))`: absolute near zero, relative for large values.
pub fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// [`close`] per component.
pub fn close3(a: Vec3, b: Vec3, tol: f32) -> bool {
    (0..3).all(|i| close(a[i], b[i], tol))
}

/// [`close`] per component.
pub fn close4(a: Vec4, b: Vec4, tol: f32) -> bool {
    (0..4).all(|i| close(a[i], b[i], tol))
}

/// [`close`] per entry.
pub fn close_mat(a: Mat4, b: Mat4, tol: f32) -> bool {
    let (a, b) = (a.to_cols_array(), b.to_cols_array());
    a.iter().zip(&b).all(|(x, y)| close(*x, *y, tol))
}

/// Row `i` of `m` (glam stores columns).
pub fn row(m: Mat4, i: usize) -> Vec4 {
    m.row(i)
}

/// Any `f32` bit pattern: NaNs, infinities, subnormals, signed zeros.
pub fn any_f32() -> impl Strategy<Value = f32> {
    any::<u32>().prop_map(f32::from_bits)
}

/// Any `Vec3` from arbitrary bit patterns.
pub fn any_vec3() -> impl Strategy<Value = Vec3> {
    (any_f32(), any_f32(), any_f32()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Any `Vec4` from arbitrary bit patterns.
pub fn any_vec4() -> impl Strategy<Value = Vec4> {
    (any_f32(), any_f32(), any_f32(), any_f32()).prop_map(|(x, y, z, w)| Vec4::new(x, y, z, w))
}

/// Any `Mat4` from arbitrary bit patterns, or (half the time) a mostly sane
/// matrix with one arbitrary entry, so that deeper code paths are reached.
pub fn any_mat4() -> impl Strategy<Value = Mat4> {
    prop_oneof![
        proptest::collection::vec(any_f32(), 16).prop_map(|v| Mat4::from_cols_slice(&v)),
        (0usize..16, any_f32(), -10.0f32..10.0).prop_map(|(i, x, s)| {
            let mut a = Mat4::from_cols(
                Vec4::new(1.0, 0.2, 0.0, 0.0),
                Vec4::new(0.0, 1.0, 0.3, 0.0),
                Vec4::new(0.1, 0.0, -1.0, -1.0),
                Vec4::new(s, 0.0, -0.2, 0.0),
            )
            .to_cols_array();
            a[i] = x;
            Mat4::from_cols_array(&a)
        }),
    ]
}

/// A scalar in `[-r, r]`, with exact zeros and tiny values over-represented.
pub fn coord(r: f32) -> impl Strategy<Value = f32> {
    prop_oneof![
        6 => -r..r,
        1 => Just(0.0f32),
        1 => -1e-6f32..1e-6,
    ]
}

/// A point in the cube `[-r, r]^3`.
pub fn point(r: f32) -> impl Strategy<Value = Vec3> {
    (coord(r), coord(r), coord(r)).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A unit vector, including axis-aligned and nearly axis-aligned ones.
pub fn unit() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        3 => (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
            .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-4)
            .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize()),
        1 => (0usize..3, prop::bool::ANY, -1e-4f32..1e-4, -1e-4f32..1e-4).prop_map(|(axis, neg, a, b)| {
            let mut v = [a, b, a - b];
            v[axis] = if neg { -1.0 } else { 1.0 };
            Vec3::from_array(v).normalize()
        }),
    ]
}

/// Two unit vectors orthogonal to each other and to `n`, `e1 x e2 = n`.
pub fn basis(n: Vec3) -> (Vec3, Vec3) {
    let helper = if n.x.abs() < 0.6 { Vec3::X } else { Vec3::Y };
    let e1 = n.cross(helper).normalize();
    let e2 = n.cross(e1);
    (e1, e2)
}

/// A convex polygon: `k` points at increasing angles on a circle of radius
/// `radius` around `center` in the plane with normal `n`, counter-clockwise
/// seen from the front (where `n` points).
pub fn circle_polygon(center: Vec3, n: Vec3, radius: f32, angles: &[f32]) -> Vec<Vec3> {
    let (e1, e2) = basis(n);
    angles
        .iter()
        .map(|a| center + radius * (a.cos() * e1 + a.sin() * e2))
        .collect()
}

/// `k` sorted angles in `[0, 2 pi)` at least `min_gap` apart (on the circle),
/// from raw values in `[0, 1)`.
pub fn spread_angles(raw: &[f32], min_gap: f32) -> Option<Vec<f32>> {
    let mut a: Vec<f32> = raw.iter().map(|r| r * core::f32::consts::TAU).collect();
    a.sort_by(f32::total_cmp);
    let k = a.len();
    for i in 0..k {
        let next = if i + 1 < k {
            a[i + 1]
        } else {
            a[0] + core::f32::consts::TAU
        };
        if next - a[i] < min_gap {
            return None;
        }
    }
    Some(a)
}

/// A random convex polygon: 3..=max vertices on a circle, centre, normal and
/// radius random.
pub fn convex_polygon(max: usize) -> impl Strategy<Value = Vec<Vec3>> {
    (
        point(20.0),
        unit(),
        0.05f32..10.0,
        proptest::collection::vec(0.0f32..1.0, 3..=max),
    )
        .prop_filter_map("angles too close", |(c, n, r, raw)| {
            let a = spread_angles(&raw, 0.05)?;
            Some(circle_polygon(c, n, r, &a))
        })
}

/// A polygon's normal computed independently of Newell's method, in f64:
/// the normalised largest cross product `(v_i - v_0) x (v_j - v_0)`, and the
/// tolerance its f32 coordinates allow (they are off by half an ulp of their
/// magnitude, which tilts the normal by about eps * magnitude / size).
pub fn reference_normal(poly: &[Vec3]) -> (Vec3, f32) {
    let d: Vec<_> = poly.iter().map(|v| v.as_dvec3()).collect();
    let mut best = speculum::glam::DVec3::ZERO;
    for i in 1..d.len() {
        for j in i + 1..d.len() {
            let c = (d[i] - d[0]).cross(d[j] - d[0]);
            if c.length() > best.length() {
                best = c;
            }
        }
    }
    let size = poly
        .iter()
        .map(|v| (*v - poly[0]).length())
        .fold(0.0, f32::max);
    let magnitude = poly
        .iter()
        .map(|v| v.abs().max_element())
        .fold(0.0, f32::max);
    (
        best.normalize().as_vec3(),
        1e-3 + 100.0 * f32::EPSILON * magnitude / size,
    )
}

/// Twice the area of a planar polygon (f64 Newell sum), relative to its
/// size squared: small for slivers.
pub fn fatness(poly: &[Vec3]) -> f32 {
    let d: Vec<_> = poly.iter().map(|v| v.as_dvec3()).collect();
    let mut n = speculum::glam::DVec3::ZERO;
    for i in 0..d.len() {
        n += (d[i] - d[0]).cross(d[(i + 1) % d.len()] - d[0]);
    }
    let size = poly
        .iter()
        .map(|v| (*v - poly[0]).length())
        .fold(0.0, f32::max) as f64;
    (n.length() / (size * size)) as f32
}
