//! `mesh_outline`: the convex polygon of a flat triangle mesh.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::Vec3;
use speculum::{OutlineError, mesh_outline};

/// The outline is `want` up to where it starts: same vertices, same cyclic order.
fn same_cycle(got: &[Vec3], want: &[Vec3]) -> bool {
    got.len() == want.len()
        && (0..want.len()).any(|s| (0..want.len()).all(|i| got[(s + i) % got.len()] == want[i]))
}

/// A fan mesh of `polygon` from an inner point, each edge split at its middle
/// (the midpoints are on the edges, not corners), with the vertex list
/// rotated by `rotate` so that its order is not the outline's.
fn fan_mesh(polygon: &[Vec3], rotate: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let k = polygon.len();
    let centre = polygon.iter().fold(Vec3::ZERO, |a, p| a + *p) / k as f32;
    // Corners 0..k, midpoints k..2k, centre 2k.
    let mut positions: Vec<Vec3> = polygon.to_vec();
    positions.extend((0..k).map(|i| (polygon[i] + polygon[(i + 1) % k]) / 2.0));
    positions.push(centre);
    let mut triangles = Vec::new();
    for i in 0..k {
        let (a, m, b) = (i as u32, (k + i) as u32, ((i + 1) % k) as u32);
        triangles.push([2 * k as u32, a, m]);
        triangles.push([2 * k as u32, m, b]);
    }
    let n = positions.len();
    let r = rotate % n;
    positions.rotate_left(r);
    let moved = |i: u32| ((i as usize + n - r) % n) as u32;
    let triangles = triangles
        .into_iter()
        .map(|t| [moved(t[0]), moved(t[1]), moved(t[2])])
        .collect();
    (positions, triangles)
}

proptest! {
    /// A convex polygon's fan (with points on its edges) has the polygon as
    /// its outline, in its order, counter-clockwise where the triangles are;
    /// the same mesh wound the other way has the reversed outline.
    #[test]
    fn fan_of_convex_polygon(
        poly in convex_polygon(12).prop_filter("fat", |p| fatness(p) > 1e-2),
        rotate in 0usize..100,
    ) {
        let (positions, triangles) = fan_mesh(&poly, rotate);
        let outline = mesh_outline(&positions, &triangles).unwrap();
        prop_assert!(same_cycle(&outline, &poly), "{outline:?} vs {poly:?}");
        let flipped: Vec<[u32; 3]> = triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let back = mesh_outline(&positions, &flipped).unwrap();
        let reversed: Vec<Vec3> = poly.iter().rev().copied().collect();
        prop_assert!(same_cycle(&back, &reversed));
    }

    /// Taking one triangle away leaves a dent or a notch: refused.
    #[test]
    fn a_missing_triangle_is_refused(
        poly in convex_polygon(10).prop_filter("fat", |p| fatness(p) > 1e-2),
        which in 0usize..20,
    ) {
        let (positions, mut triangles) = fan_mesh(&poly, 0);
        triangles.remove(which % triangles.len());
        prop_assert_eq!(mesh_outline(&positions, &triangles), Err(OutlineError::NotConvex));
    }
}

/// A 2 x 1 quad in z = 3, worked by hand: the triangles (0, 1, 2) and
/// (0, 2, 3) run counter-clockwise seen from +z.
#[test]
fn quad_by_hand() {
    let p = [
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::new(2.0, 0.0, 3.0),
        Vec3::new(2.0, 1.0, 3.0),
        Vec3::new(0.0, 1.0, 3.0),
    ];
    let outline = mesh_outline(&p, &[[0, 1, 2], [0, 2, 3]]).unwrap();
    assert!(same_cycle(&outline, &p), "{outline:?}");
    let plane = speculum::convex_polygon_plane(&outline).unwrap();
    assert_eq!((plane.normal, plane.d), (Vec3::Z, -3.0));
}

#[test]
fn errors() {
    let p = [
        Vec3::ZERO,
        Vec3::X,
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::Y,
        Vec3::new(0.5, 0.5, 0.5),
    ];
    let quad = [[0, 1, 2], [0, 2, 3]];
    assert_eq!(mesh_outline(&p, &[]), Err(OutlineError::NoTriangles));
    assert_eq!(
        mesh_outline(&p, &[[0, 1, 7]]),
        Err(OutlineError::IndexOutOfRange {
            triangle: 0,
            index: 7
        })
    );
    let mut nan = p;
    nan[2].x = f32::NAN;
    assert_eq!(
        mesh_outline(&nan, &quad),
        Err(OutlineError::NonFinite { index: 2 })
    );
    // The two triangles wound against each other cancel out.
    assert_eq!(
        mesh_outline(&p, &[[0, 1, 2], [0, 2, 1]]),
        Err(OutlineError::Degenerate)
    );
    // Vertex 4 is half a unit off the plane z = 0.
    assert_eq!(
        mesh_outline(&p, &[[0, 1, 2], [0, 2, 3], [0, 1, 4]]),
        Err(OutlineError::NonPlanar { index: 4 })
    );
    // Two triangles on top of each other cover the half-square twice.
    assert_eq!(
        mesh_outline(&p, &[[0, 1, 2], [0, 1, 2], [0, 2, 3]]),
        Err(OutlineError::NotConvex)
    );
    // A 20-gon has too many corners for a mirror.
    let ring: Vec<Vec3> = (0..20)
        .map(|i| {
            let a = i as f32 * core::f32::consts::TAU / 20.0;
            Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    let fan: Vec<[u32; 3]> = (1..19).map(|i| [0, i, i + 1]).collect();
    assert_eq!(
        mesh_outline(&ring, &fan),
        Err(OutlineError::TooManyCorners { corners: 20 })
    );
    assert_eq!(
        OutlineError::NonPlanar { index: 4 }.to_string(),
        "vertex 4 is not in the plane of the mesh"
    );
    assert_eq!(
        OutlineError::TooManyCorners { corners: 20 }.to_string(),
        "the outline has 20 corners, more than 16"
    );
}
