//! Scissor rectangles and screen polygons, clipped in homogeneous space.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat4, UVec2, Vec2, Vec3};
use speculum::{
    DepthRange, ScissorRect, look_at, perspective, rect_of_points, scissor_rect, screen_polygon,
};

fn camera() -> impl Strategy<Value = Mat4> {
    (point(10.0), point(10.0), 0.3f32..2.5, 0.5f32..2.0).prop_filter_map(
        "degenerate camera",
        |(eye, target, fov, aspect)| {
            let view = look_at(eye, target, Vec3::new(0.02, 1.0, -0.03))?;
            Some(perspective(fov, aspect, 0.05, 100.0, DepthRange::ZeroToOne)? * view)
        },
    )
}

/// The pixel of a world point, if it is visible (in front, inside NDC x, y).
fn visible_pixel(vp: Mat4, p: Vec3, size: Vec2) -> Option<Vec2> {
    let c = vp * p.extend(1.0);
    if c.w <= 1e-3 || c.w.is_nan() {
        return None;
    }
    let (x, y) = (c.x / c.w, c.y / c.w);
    if x.abs() > 1.0 || y.abs() > 1.0 {
        return None;
    }
    Some(Vec2::new(
        (x + 1.0) * 0.5 * size.x,
        (1.0 - y) * 0.5 * size.y,
    ))
}

/// Points of a convex polygon: its vertices, points along its edges and
/// fan interpolations (barycentric weights from `w`).
fn samples(poly: &[Vec3], w: &[(f32, f32)]) -> Vec<Vec3> {
    let mut out = poly.to_vec();
    for (i, (a, b)) in w.iter().enumerate() {
        let k = i % (poly.len() - 2) + 1;
        let (p0, p1, p2) = (poly[0], poly[k], poly[k + 1]);
        let (a, b) = if a + b > 1.0 {
            (1.0 - a, 1.0 - b)
        } else {
            (*a, *b)
        };
        out.push(p0 + (p1 - p0) * a + (p2 - p0) * b);
        let e = poly[i % poly.len()];
        out.push(e + (poly[(i + 1) % poly.len()] - e) * a);
    }
    out
}

fn rect_contains(r: ScissorRect, p: Vec2, tol: f32) -> bool {
    p.x >= r.x as f32 - tol
        && p.x <= (r.x + r.width) as f32 + tol
        && p.y >= r.y as f32 - tol
        && p.y <= (r.y + r.height) as f32 + tol
}

/// Whether the convex pixel polygon contains `p` (tolerance in pixels).
fn poly_contains(poly: &[Vec2], p: Vec2, tol: f32) -> bool {
    // Twice the signed area, about the first vertex: summing a.perp_dot(b)
    // over absolute pixel coordinates cancels badly for slivers, and the
    // orientation of a sliver is then a coin toss. A sliver (area within
    // rounding) is accepted in either orientation.
    let o = poly[0];
    let mut area = 0.0;
    for i in 1..poly.len().saturating_sub(1) {
        area += (poly[i] - o).perp_dot(poly[i + 1] - o);
    }
    let inside = |s: f32| {
        (0..poly.len()).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let e = b - a;
            s * e.perp_dot(p - a) >= -tol * e.length()
        })
    };
    if area.abs() < 1e-3 {
        inside(1.0) || inside(-1.0)
    } else {
        inside(area.signum())
    }
}

/// The floor under a camera, worked by hand.
///
/// ```text
/// camera at (0, 1, 0) looking down -z (horizontally), fov_y 90 (f = 1),
/// aspect 1, viewport 100 x 100; floor y = 0 from x = -1000..1000,
/// z = -1000..+1000, so it runs under and behind the camera (w < 0 there).
///
/// a floor point (x, 0, z) with z < 0: NDC y = -1 / -z = 1/z, NDC x = x / -z.
/// far edge z = -1000: NDC y = -0.001, pixel row (1 + 0.001)/2 * 100 = 50.05 -> row 50.
/// rows below: NDC y -> -1 at z = -1 (the bottom edge of the view, at any x
/// with |x| <= 1 the point is on screen), so the rectangle runs to row 100.
/// sideways: at z = -1000, x = +-1000 is NDC x = +-1: the full width.
/// expected: x 0, width 100, y 50, height 50.
///
/// dividing the vertices by their w without clipping instead puts the near
/// corners (z = +1000, w = -1000) at NDC y = -1/-1000... = +0.001, above the
/// horizon, and NDC x flipped: a wrong, flipped rectangle.
/// ```
#[test]
fn floor_under_the_camera() {
    let view = look_at(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, -1.0), Vec3::Y).unwrap();
    let proj = perspective(
        core::f32::consts::FRAC_PI_2,
        1.0,
        0.1,
        5000.0,
        DepthRange::ZeroToOne,
    )
    .unwrap();
    let floor = [
        Vec3::new(-1000.0, 0.0, 1000.0),
        Vec3::new(1000.0, 0.0, 1000.0),
        Vec3::new(1000.0, 0.0, -1000.0),
        Vec3::new(-1000.0, 0.0, -1000.0),
    ];
    let r = scissor_rect(&floor, proj * view, UVec2::new(100, 100)).unwrap();
    assert_eq!(
        r,
        ScissorRect {
            x: 0,
            y: 50,
            width: 100,
            height: 50
        }
    );
    // Only the part in front, under the horizon: the ceiling version is the top half.
    let ceiling: Vec<Vec3> = floor
        .iter()
        .rev()
        .map(|v| Vec3::new(v.x, 2.0, v.z))
        .collect();
    let r = scissor_rect(&ceiling, proj * view, UVec2::new(100, 100)).unwrap();
    assert_eq!(
        r,
        ScissorRect {
            x: 0,
            y: 0,
            width: 100,
            height: 50
        }
    );
    // Entirely behind the camera: nothing.
    let behind = [
        Vec3::new(-1.0, 0.0, 5.0),
        Vec3::new(1.0, 0.0, 5.0),
        Vec3::new(1.0, 2.0, 5.0),
        Vec3::new(-1.0, 2.0, 5.0),
    ];
    assert!(scissor_rect(&behind, proj * view, UVec2::new(100, 100)).is_none());
}

/// Known answer: a 90-degree view is 2 d wide at distance d, so a 2 x 2
/// square 1 unit ahead fills it: the vertex (-1, -1) is NDC (-1, -1), pixel
/// (0, 100) (y down).
#[test]
fn square_fills_the_view() {
    let view = look_at(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO, Vec3::Y).unwrap();
    let proj = perspective(
        core::f32::consts::FRAC_PI_2,
        1.0,
        0.1,
        10.0,
        DepthRange::ZeroToOne,
    )
    .unwrap();
    let quad = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let poly = screen_polygon(&quad, proj * view, UVec2::new(100, 100)).unwrap();
    for corner in [
        Vec2::new(0.0, 100.0),
        Vec2::new(100.0, 100.0),
        Vec2::new(100.0, 0.0),
        Vec2::ZERO,
    ] {
        assert!(
            poly.points().iter().any(|p| p.abs_diff_eq(corner, 1e-3)),
            "{:?}",
            poly.points()
        );
    }
    assert_eq!(
        scissor_rect(&quad, proj * view, UVec2::new(100, 100)),
        Some(ScissorRect::full(UVec2::new(100, 100)))
    );
    // rect_of_points: floor of the minimum, ceiling of the maximum, clamped.
    let r = rect_of_points(
        &[Vec2::new(-5.0, 2.5), Vec2::new(3.2, 120.0)],
        UVec2::new(100, 100),
    )
    .unwrap();
    assert_eq!(
        r,
        ScissorRect {
            x: 0,
            y: 2,
            width: 4,
            height: 98
        }
    );
    assert!(
        rect_of_points(
            &[Vec2::new(-5.0, -5.0), Vec2::new(-1.0, -1.0)],
            UVec2::new(10, 10)
        )
        .is_none()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Every visible point of the polygon projects into its screen polygon
    /// and its rectangle.
    #[test]
    fn rect_contains_every_visible_point(vp in camera(), poly in convex_polygon(16),
                                         w in proptest::collection::vec((0.0f32..1.0, 0.0f32..1.0), 64),
                                         size in (1u32..400, 1u32..400)) {
        let viewport = UVec2::new(size.0, size.1);
        let s = viewport.as_vec2();
        let rect = scissor_rect(&poly, vp, viewport);
        let screen = screen_polygon(&poly, vp, viewport);
        for p in samples(&poly, &w) {
            let Some(px) = visible_pixel(vp, p, s) else { continue };
            let tol = 1e-2 * (1.0 + s.max_element() / 100.0);
            let r = rect.ok_or_else(|| TestCaseError::fail(format!("None, but {p:?} shows at {px:?}")))?;
            prop_assert!(rect_contains(r, px, tol), "{:?} not in {:?}", px, r);
            let sp = screen.ok_or_else(|| TestCaseError::fail("no screen polygon"))?;
            prop_assert!(poly_contains(sp.points(), px, tol), "{:?} not in {:?}", px, sp.points());
        }
        if let Some(r) = rect {
            prop_assert!(r.width >= 1 && r.height >= 1);
            prop_assert!(r.x + r.width <= viewport.x && r.y + r.height <= viewport.y);
        }
    }

    /// The screen polygon's vertices all lie on screen (the clip did its job).
    #[test]
    fn screen_polygon_stays_on_screen(vp in camera(), poly in convex_polygon(16), size in (1u32..400, 1u32..400)) {
        let viewport = UVec2::new(size.0, size.1);
        if let Some(sp) = screen_polygon(&poly, vp, viewport) {
            for p in sp.points() {
                prop_assert!(p.x >= -1e-2 && p.y >= -1e-2 && p.x <= size.0 as f32 + 1e-2 && p.y <= size.1 as f32 + 1e-2, "{:?}", p);
            }
        }
    }

    #[test]
    fn no_panic_any_bits(poly in proptest::collection::vec(any_vec3(), 0..20), m in any_mat4(), size in (any::<u32>(), any::<u32>()),
                         pts in proptest::collection::vec((any_f32(), any_f32()), 0..8)) {
        let viewport = UVec2::new(size.0, size.1);
        if let Some(r) = scissor_rect(&poly, m, viewport) {
            prop_assert!(r.x as u64 + r.width as u64 <= viewport.x as u64 && r.y as u64 + r.height as u64 <= viewport.y as u64);
        }
        if let Some(sp) = screen_polygon(&poly, m, viewport) {
            prop_assert!(sp.points().iter().all(|p| p.is_finite()));
        }
        let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
        let _ = rect_of_points(&pts, viewport);
    }
}

/// `crop_to_rect`: viewport 200 x 100, rectangle x 40..120, y 10..60. Its
/// corners in viewport NDC: x = 2 px / 200 - 1 -> -0.6 and 0.2; y = 1 - 2 py
/// / 100 -> 0.8 and -0.2. They must land on the target's NDC corners, and
/// the rectangle's centre (80, 35) -> NDC (-0.2, 0.3) on the target's centre.
#[test]
fn crop_maps_the_rectangle_corners_to_the_target_corners() {
    let m = speculum::crop_to_rect(
        UVec2::new(200, 100),
        ScissorRect {
            x: 40,
            y: 10,
            width: 80,
            height: 50,
        },
    );
    for (ndc, want) in [
        ((-0.6, 0.8), (-1.0, 1.0)),
        ((0.2, -0.2), (1.0, -1.0)),
        ((-0.2, 0.3), (0.0, 0.0)),
    ] {
        // With w = 2 to check that the map is homogeneous.
        let c = m * speculum::glam::Vec4::new(2.0 * ndc.0, 2.0 * ndc.1, 0.7, 2.0);
        assert!((c.x / c.w - want.0).abs() < 1e-6, "{ndc:?}: {c}");
        assert!((c.y / c.w - want.1).abs() < 1e-6, "{ndc:?}: {c}");
        assert_eq!((c.z, c.w), (0.7, 2.0));
    }
}

/// The pixels a rectangle covers, listed one by one: the definition of
/// `intersection`, `overlaps` and `clamped` the tests check against.
fn pixels(r: ScissorRect) -> std::collections::BTreeSet<(u32, u32)> {
    (r.x..r.x + r.width)
        .flat_map(|x| (r.y..r.y + r.height).map(move |y| (x, y)))
        .collect()
}

fn rect(x: u32, y: u32, width: u32, height: u32) -> ScissorRect {
    ScissorRect {
        x,
        y,
        width,
        height,
    }
}

/// Known answers, worked by hand.
#[test]
fn intersection_by_hand() {
    // Columns 10..30 and 25..45 share 25..30 (5 wide); rows 5..15 and 0..8
    // share 5..8 (3 high).
    assert_eq!(
        rect(10, 5, 20, 10).intersection(&rect(25, 0, 20, 8)),
        Some(rect(25, 5, 5, 3))
    );
    // One inside the other: the inner one.
    assert_eq!(
        rect(0, 0, 100, 100).intersection(&rect(40, 50, 3, 7)),
        Some(rect(40, 50, 3, 7))
    );
    // Touching along the edge x = 30 (columns 10..30 and 30..40): nothing.
    assert_eq!(rect(10, 5, 20, 10).intersection(&rect(30, 5, 10, 10)), None);
    // Apart in y only: rows 0..4 and 4..9.
    assert_eq!(rect(0, 0, 10, 4).intersection(&rect(0, 4, 10, 5)), None);
    // An empty rectangle shares nothing, even inside another.
    assert_eq!(rect(0, 0, 10, 10).intersection(&rect(5, 5, 0, 3)), None);
    // Ends past u32::MAX do not wrap: columns 4294967290..(2^32 + 4) and
    // 4294967280..4294967295 share 4294967290..4294967295 (5 wide).
    assert_eq!(
        rect(u32::MAX - 5, 0, 10, 1).intersection(&rect(u32::MAX - 15, 0, 15, 1)),
        Some(rect(u32::MAX - 5, 0, 5, 1))
    );
}

#[test]
fn overlaps_by_hand() {
    let a = rect(10, 10, 10, 10); // columns and rows 10..20
    assert!(a.overlaps(&rect(19, 19, 5, 5))); // shares pixel (19, 19)
    assert!(!a.overlaps(&rect(20, 10, 5, 5))); // starts at column 20
    assert!(!a.overlaps(&rect(0, 0, 10, 30))); // ends at column 10
    assert!(!a.overlaps(&rect(10, 20, 10, 10))); // starts at row 20
    assert!(a.overlaps(&a));
    assert!(!a.overlaps(&rect(12, 12, 3, 0))); // empty
    assert!(!ScissorRect::default().overlaps(&ScissorRect::default()));
}

#[test]
fn clamped_by_hand() {
    let viewport = UVec2::new(320, 240);
    // Columns 300..340 keep 300..320 (20 wide); rows 230..250 keep 230..240.
    assert_eq!(
        rect(300, 230, 40, 20).clamped(viewport),
        Some(rect(300, 230, 20, 10))
    );
    // Inside: unchanged.
    assert_eq!(rect(1, 2, 3, 4).clamped(viewport), Some(rect(1, 2, 3, 4)));
    // Starting at the right edge, or below the bottom: nothing left.
    assert_eq!(rect(320, 0, 5, 5).clamped(viewport), None);
    assert_eq!(rect(0, 240, 5, 5).clamped(viewport), None);
    // A side that would overflow u32: columns 10..(10 + u32::MAX) keep 10..320.
    assert_eq!(
        rect(10, 0, u32::MAX, 240).clamped(viewport),
        Some(rect(10, 0, 310, 240))
    );
    // An empty viewport keeps nothing; an empty rectangle neither.
    assert_eq!(rect(0, 0, 5, 5).clamped(UVec2::new(0, 240)), None);
    assert_eq!(rect(3, 3, 0, 5).clamped(viewport), None);
    // The whole viewport is its own clamp.
    assert_eq!(
        ScissorRect::full(viewport).clamped(viewport),
        Some(ScissorRect::full(viewport))
    );
}

/// OpenGL counts scissor rows from the bottom: the top-left rows y..y + h
/// of an H-row viewport are the bottom-up rows H - (y + h) .. H - y.
#[test]
fn y_from_bottom_by_hand() {
    // Rows 10..30 of 100 are rows 70..90 from the bottom.
    assert_eq!(rect(5, 10, 40, 20).y_from_bottom(100), Some(70));
    // The top row of a 240-row viewport is row 239 from the bottom; the
    // whole viewport starts at 0 either way.
    assert_eq!(rect(0, 0, 8, 1).y_from_bottom(240), Some(239));
    assert_eq!(
        ScissorRect::full(UVec2::new(320, 240)).y_from_bottom(240),
        Some(0)
    );
    // Reaching below the viewport, or overflowing u32: no answer.
    assert_eq!(rect(0, 230, 8, 20).y_from_bottom(240), None);
    assert_eq!(rect(0, u32::MAX, 8, 2).y_from_bottom(240), None);
    // In the pixel sets: row r from the top is row H - 1 - r from the bottom.
    let (h, r) = (48, rect(3, 7, 5, 9));
    let bottom = r.y_from_bottom(h).unwrap();
    let top_rows: Vec<u32> = pixels(r).iter().map(|p| h - 1 - p.1).collect();
    assert_eq!(top_rows.iter().min(), Some(&bottom));
    assert_eq!(top_rows.iter().max(), Some(&(bottom + r.height - 1)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Against the pixel sets: the intersection covers exactly the pixels
    /// both cover, `overlaps` says whether there is one, and `clamped` keeps
    /// exactly the pixels inside the viewport.
    #[test]
    fn rect_ops_agree_with_pixel_sets(a in (0u32..24, 0u32..24, 0u32..12, 0u32..12),
                                     b in (0u32..24, 0u32..24, 0u32..12, 0u32..12),
                                     size in (0u32..30, 0u32..30)) {
        let (a, b) = (rect(a.0, a.1, a.2, a.3), rect(b.0, b.1, b.2, b.3));
        let both: std::collections::BTreeSet<_> = pixels(a).intersection(&pixels(b)).copied().collect();
        match a.intersection(&b) {
            Some(i) => {
                prop_assert!(i.width >= 1 && i.height >= 1);
                prop_assert_eq!(pixels(i), both.clone());
            }
            None => prop_assert!(both.is_empty()),
        }
        prop_assert_eq!(a.overlaps(&b), !both.is_empty());
        prop_assert_eq!(a.overlaps(&b), b.overlaps(&a));
        let inside: std::collections::BTreeSet<_> =
            pixels(a).into_iter().filter(|&(x, y)| x < size.0 && y < size.1).collect();
        match a.clamped(UVec2::new(size.0, size.1)) {
            Some(c) => prop_assert_eq!(pixels(c), inside),
            None => prop_assert!(inside.is_empty()),
        }
    }

    /// No overflow or panic for any rectangles.
    #[test]
    fn rect_ops_any_values(a in any::<[u32; 4]>(), b in any::<[u32; 4]>(), v in any::<(u32, u32)>()) {
        let (a, b) = (rect(a[0], a[1], a[2], a[3]), rect(b[0], b[1], b[2], b[3]));
        if let Some(i) = a.intersection(&b) {
            prop_assert!(i.x >= a.x.max(b.x) && i.y >= a.y.max(b.y));
            prop_assert!(u64::from(i.x) + u64::from(i.width) <= u64::from(a.x) + u64::from(a.width));
            prop_assert!(u64::from(i.y) + u64::from(i.height) <= u64::from(b.y) + u64::from(b.height));
        }
        if let Some(c) = a.clamped(UVec2::new(v.0, v.1)) {
            prop_assert!(u64::from(c.x) + u64::from(c.width) <= u64::from(v.0));
            prop_assert!(u64::from(c.y) + u64::from(c.height) <= u64::from(v.1));
        }
    }
}
