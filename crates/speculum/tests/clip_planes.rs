//! The clip planes of a reflection pass against a brute-force ray test: a
//! point is kept exactly when the segment from the virtual eye to it
//! crosses the mirror, beyond the mirror plane, inside the parent's planes.

use proptest::prelude::*;
use speculum::glam::{Vec3, Vec4};
use speculum::{
    MAX_CLIP_DISTANCES, Plane, child_clip_planes, clip_polygon_to_planes, portal_clip_planes,
};

fn kept(planes: &[Vec4], x: Vec3) -> bool {
    planes.iter().all(|q| q.dot(x.extend(1.0)) >= 0.0)
}

/// Brute force, without the planes: where the segment `eye -> x` meets the
/// plane of `poly` (normal `n` through `poly[0]`), and whether that point is
/// inside the convex polygon (counter-clockwise about `n`) and `x` is
/// beyond the plane. Returns (crossing point, inside polygon, margin).
fn crossing(eye: Vec3, poly: &[Vec3], n: Vec3, x: Vec3) -> Option<(Vec3, bool, f32)> {
    let se = n.dot(eye - poly[0]);
    let sx = n.dot(x - poly[0]);
    if se * sx >= 0.0 {
        return None; // x on the eye's side: not beyond the mirror
    }
    let t = se / (se - sx);
    let p = eye + (x - eye) * t;
    let mut inside = true;
    let mut margin = f32::INFINITY;
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        let s = (b - a).cross(p - a).dot(n) / (b - a).length();
        margin = margin.min(s.abs());
        if s < 0.0 {
            inside = false;
        }
    }
    Some((p, inside, margin.min(sx.abs())))
}

/// A regular polygon of `k` vertices, radius `r`, in the plane z = 0,
/// counter-clockwise about +z, rotated by `phase`.
fn regular(k: usize, r: f32, phase: f32) -> Vec<Vec3> {
    (0..k)
        .map(|i| {
            let a = phase + i as f32 * core::f32::consts::TAU / k as f32;
            Vec3::new(r * a.cos(), r * a.sin(), 0.0)
        })
        .collect()
}

#[test]
fn a_square_seen_whole_has_five_planes_worked_by_hand() {
    // Square [-1, 1]^2 in z = 0 facing +z, eye at (0, 0, -1). The plane
    // through the eye and the edge x = 1 contains (0,0,-1), (1,-1,0),
    // (1,1,0): normal (-1, 0, 1)/sqrt(2) facing the centroid (0,0,0), i.e.
    // -x + z + 1 >= 0 (times 1/sqrt 2). At (2, 0, 1): -2 + 1 + 1 = 0: on it.
    let square = regular(4, 2f32.sqrt(), core::f32::consts::FRAC_PI_4);
    let mirror = Plane::from_point_normal(Vec3::ZERO, Vec3::Z).unwrap();
    let planes = portal_clip_planes(Vec3::new(0.0, 0.0, -1.0), &square, &mirror).unwrap();
    assert_eq!(planes.len(), 5);
    assert!(planes.len() <= MAX_CLIP_DISTANCES);
    let s = 1.0 / 2f32.sqrt();
    assert!(
        planes
            .iter()
            .any(|q| (*q - Vec4::new(-s, 0.0, s, s)).length() < 1e-5),
        "{planes:?}"
    );
    assert_eq!(planes[4], Vec4::new(0.0, 0.0, 1.0, 0.0));
    assert!(kept(&planes, Vec3::new(1.9, 0.0, 1.0)));
    assert!(!kept(&planes, Vec3::new(2.1, 0.0, 1.0)));
}

#[test]
fn a_parent_window_cuts_the_child_window() {
    // Parent: the half-space x <= 0.5. Child mirror: the square [-1, 1]^2 in
    // z = 0. The window is [-1, 0.5] x [-1, 1]: still 4 edges, so 5 planes;
    // a point seen through x = 0.8 of the mirror is dropped.
    let square = regular(4, 2f32.sqrt(), core::f32::consts::FRAC_PI_4);
    let mirror = Plane::from_point_normal(Vec3::ZERO, Vec3::Z).unwrap();
    let parent = [Vec4::new(-1.0, 0.0, 0.0, 0.5)];
    let eye = Vec3::new(0.0, 0.0, -1.0);
    let planes = child_clip_planes(&parent, eye, &square, &mirror).unwrap();
    assert_eq!(planes.len(), 5);
    // Through (0.8, 0, 0) from the eye: (1.6, 0, 1) is beyond the mirror.
    assert!(!kept(&planes, Vec3::new(1.6, 0.0, 1.0)));
    // Through (0.2, 0, 0): (0.4, 0, 1).
    assert!(kept(&planes, Vec3::new(0.4, 0.0, 1.0)));
    // A parent that sees nothing of the mirror: no window.
    let away = [Vec4::new(-1.0, 0.0, 0.0, -5.0)];
    assert!(child_clip_planes(&away, eye, &square, &mirror).is_none());
    assert!(clip_polygon_to_planes(&square, &away).is_empty());
}

proptest! {
    #[test]
    fn portal_planes_keep_exactly_what_is_seen_through_the_mirror(
        k in 3usize..8,
        r in 0.3f32..3.0,
        phase in 0.0f32..6.3,
        eye in (-3.0f32..3.0, -3.0f32..3.0, -6.0f32..-0.2),
        x in (-8.0f32..8.0, -8.0f32..8.0, -8.0f32..8.0),
    ) {
        let poly = regular(k, r, phase);
        let mirror = Plane::from_point_normal(Vec3::ZERO, Vec3::Z).unwrap();
        let eye = Vec3::new(eye.0, eye.1, eye.2);
        let x = Vec3::new(x.0, x.1, x.2);
        let planes = portal_clip_planes(eye, &poly, &mirror).unwrap();
        prop_assert_eq!(planes.len(), k + 1);
        let got = kept(&planes, x);
        match crossing(eye, &poly, Vec3::Z, x) {
            None => prop_assert!(!got || x.z.abs() < 1e-4),
            Some((_, inside, margin)) => {
                if margin > 1e-3 {
                    prop_assert_eq!(got, inside);
                }
            }
        }
    }

    #[test]
    fn child_planes_keep_what_is_seen_through_the_mirror_inside_the_parent(
        k in 3usize..7,
        r in 0.5f32..3.0,
        phase in 0.0f32..6.3,
        eye in (-3.0f32..3.0, -3.0f32..3.0, -6.0f32..-0.2),
        cut in (-1.0f32..1.0, -1.0f32..1.0, -0.5f32..0.5),
        x in (-8.0f32..8.0, -8.0f32..8.0, 0.01f32..8.0),
    ) {
        let poly = regular(k, r, phase);
        let mirror = Plane::from_point_normal(Vec3::ZERO, Vec3::Z).unwrap();
        let eye = Vec3::new(eye.0, eye.1, eye.2);
        let x = Vec3::new(x.0, x.1, x.2);
        // A parent set of one arbitrary plane through the mirror's area.
        let Some(n) = Vec3::new(cut.0, cut.1, 0.2).try_normalize() else { return Ok(()) };
        let parent = [n.extend(cut.2)];
        let planes = child_clip_planes(&parent, eye, &poly, &mirror);
        let Some((p, inside, margin)) = crossing(eye, &poly, Vec3::Z, x) else {
            return Ok(());
        };
        let in_parent = parent[0].dot(p.extend(1.0));
        if margin < 1e-3 || in_parent.abs() < 1e-3 {
            return Ok(());
        }
        let want = inside && in_parent > 0.0;
        match planes {
            Some(planes) => {
                prop_assert!(planes.len() <= k + 2);
                prop_assert_eq!(kept(&planes, x), want);
            }
            None => prop_assert!(!want),
        }
    }
}
