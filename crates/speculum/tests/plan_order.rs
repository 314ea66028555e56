//! `plan::back_to_front`: the order in which sibling passes' windows are
//! composed, on planned scenes with orders worked out by hand, and against
//! a brute-force ray cast to the mirror polygons.

use proptest::prelude::*;
use speculum::glam::{DVec3, UVec2, Vec2, Vec3};
use speculum::plan::{
    Budgets, Camera, Mirror, OrderError, Plan, Sibling, back_to_front, build, clip_convex,
    pixel_centers_covered,
};
use speculum::{DepthRange, look_at, perspective};

/// The eye at the origin looking down -z, vertical field of view `fov`.
fn camera(fov: f32, size: UVec2) -> Camera {
    let view = look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y).unwrap();
    let aspect = size.x as f32 / size.y as f32;
    let proj = perspective(fov, aspect, 0.05, 1000.0, DepthRange::ZeroToOne).unwrap();
    Camera::new(view, proj, size, DepthRange::ZeroToOne).unwrap()
}

/// 90 degrees, 100 x 100: the world point (x, y, z), z < 0, lands on pixel
/// px = 50 (1 + x / -z), py = 50 (1 - y / -z).
fn square_camera() -> Camera {
    camera(90f32.to_radians(), UVec2::new(100, 100))
}

/// A rectangle centred at `c` facing `n`, vertices counter-clockwise seen
/// from the front: right = up x n.
fn rect(c: Vec3, n: Vec3, up: Vec3, half_w: f32, half_h: f32) -> Mirror {
    let n = n.normalize();
    let right = up.cross(n).normalize();
    let up = n.cross(right);
    let v = vec![
        c - right * half_w - up * half_h,
        c + right * half_w - up * half_h,
        c + right * half_w + up * half_h,
        c - right * half_w + up * half_h,
    ];
    Mirror::new(v, Vec3::splat(0.9)).unwrap()
}

/// A wall mirror in the plane z = `z`, facing +z (the camera), over
/// `x0..x1` and `y0..y1`.
fn wall(x0: f32, x1: f32, y0: f32, y1: f32, z: f32) -> Mirror {
    let c = Vec3::new(0.5 * (x0 + x1), 0.5 * (y0 + y1), z);
    rect(c, Vec3::Z, Vec3::Y, 0.5 * (x1 - x0), 0.5 * (y1 - y0))
}

/// Prunes nothing that has a non-empty region.
fn everything() -> Budgets {
    Budgets {
        max_passes: 100_000,
        min_pixels: 0,
        min_weight: 0.0,
        stencil_bits: 16,
    }
}

fn paths(p: &Plan) -> Vec<Vec<usize>> {
    p.passes().iter().map(|q| q.mirror_path.clone()).collect()
}

/// Near wall at z = -2 over x -1..0.5, y -0.5..0.5: pixels x 25..62.5,
/// y 37.5..62.5. Far wall at z = -4 over x -1..2, y -1..1: pixels x
/// 37.5..75, y 37.5..62.5. They overlap in x 37.5..62.5 (26 x 26 pixel
/// centres, boundaries included), where every eye ray meets the near plane
/// at depth 2 and the far one at depth 4: the near wall is in front, so the
/// far one comes first, whichever order the mirror list has.
#[test]
fn parallel_walls_far_first() {
    let cam = square_camera();
    let near = wall(-1.0, 0.5, -0.5, 0.5, -2.0);
    let far = wall(-1.0, 2.0, -1.0, 1.0, -4.0);

    let p = build(&cam, &[near.clone(), far.clone()], 1, &everything()).unwrap();
    assert_eq!(paths(&p), vec![vec![], vec![0], vec![1]]);
    let overlap = clip_convex(&p.passes()[1].region, &p.passes()[2].region);
    assert_eq!(pixel_centers_covered(&overlap, u64::MAX), 26 * 26);
    // Pass 1 is the near wall, pass 2 the far one.
    assert_eq!(back_to_front(&p, 0), Ok(vec![2, 1]));

    let p = build(&cam, &[far, near], 1, &everything()).unwrap();
    assert_eq!(paths(&p), vec![vec![], vec![0], vec![1]]);
    // Now pass 1 is the far wall: plan order is already back to front.
    assert_eq!(back_to_front(&p, 0), Ok(vec![1, 2]));
    // Leaves have no children to order.
    assert_eq!(back_to_front(&p, 1), Ok(vec![]));
}

/// Siblings that do not overlap keep plan order, even when depth alone
/// would put them the other way round.
///
/// Near wall at z = -2 over x -1.5..-0.5 (pixels 12.5..37.5); far wall at
/// z = -4 over x 0..2 (pixels 50..75): apart, so [1, 2], not [2, 1].
///
/// Three walls, A at z = -3 over x -3..-1.5 (pixels 0..25), B at z = -2
/// over x 0..1.5 (pixels 50..87.5), C at z = -4 over x -0.5..2 (pixels
/// 43.75..75), all over y -0.5..0.5 (C over -1..1): only B and C overlap,
/// B in front, so C must precede B. The stable sort takes the earliest
/// ready pass each time: A (1), then C (3, ready; B waits for it), then B
/// (2): [1, 3, 2].
#[test]
fn apart_siblings_keep_plan_order() {
    let cam = square_camera();
    let near = wall(-1.5, -0.5, -0.5, 0.5, -2.0);
    let far = wall(0.0, 2.0, -0.5, 0.5, -4.0);
    let p = build(&cam, &[near, far], 1, &everything()).unwrap();
    assert_eq!(p.passes()[0].children, vec![1, 2]);
    assert_eq!(back_to_front(&p, 0), Ok(vec![1, 2]));

    let a = wall(-3.0, -1.5, -0.5, 0.5, -3.0);
    let b = wall(0.0, 1.5, -0.5, 0.5, -2.0);
    let c = wall(-0.5, 2.0, -1.0, 1.0, -4.0);
    let p = build(&cam, &[a, b, c], 1, &everything()).unwrap();
    assert_eq!(p.passes()[0].children, vec![1, 2, 3]);
    assert_eq!(back_to_front(&p, 0), Ok(vec![1, 3, 2]));
}

/// Two mirrors through (0, 0, -3) in an X: mirror 0 with normal along
/// (0.5, 0, 1), the plane z = -3 - x / 2; mirror 1 along (-0.5, 0, 1), the
/// plane z = -3 + x / 2. Each is 2 wide (half-width 1 along its own
/// horizontal axis, x within +-0.894) and 1 high. On screen mirror 0 spans
/// pixels x 32.5..63.0 (its left end x = -0.894 at z = -2.553, its right
/// end x = 0.894 at z = -3.447), mirror 1 the mirror image 37.0..67.5.
/// Left of the view axis (x < 0) mirror 0 is nearer (z > -3), right of it
/// mirror 1: they cross in the middle of their overlap, so no order exists.
#[test]
fn crossing_mirrors_are_refused() {
    let cam = square_camera();
    let c = Vec3::new(0.0, 0.0, -3.0);
    let m0 = rect(c, Vec3::new(0.5, 0.0, 1.0), Vec3::Y, 1.0, 0.5);
    let m1 = rect(c, Vec3::new(-0.5, 0.0, 1.0), Vec3::Y, 1.0, 0.5);
    let p = build(&cam, &[m0, m1], 1, &everything()).unwrap();
    assert_eq!(paths(&p), vec![vec![], vec![0], vec![1]]);
    let err = back_to_front(&p, 0).unwrap_err();
    assert_eq!(
        err,
        OrderError::Crossing {
            a: Sibling { pass: 1, mirror: 0 },
            b: Sibling { pass: 2, mirror: 1 },
        }
    );
    let text = err.to_string();
    assert!(
        text.contains("pass 1 (mirror 0)") && text.contains("pass 2 (mirror 1)"),
        "{text}"
    );
    // The same pair moved apart (mirror 1 slid 2 to the right, its plane
    // now z = -3 + (x - 2) / 2, which meets mirror 0's at x = 1, beyond
    // mirror 0's right end at 0.894): no overlap, plan order.
    let m0 = rect(c, Vec3::new(0.5, 0.0, 1.0), Vec3::Y, 1.0, 0.5);
    let m1 = rect(
        c + Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(-0.5, 0.0, 1.0),
        Vec3::Y,
        1.0,
        0.5,
    );
    let p = build(&cam, &[m0, m1], 1, &everything()).unwrap();
    assert_eq!(back_to_front(&p, 0), Ok(vec![1, 2]));
}

/// Three planks around the triangle P0 = (-2, -1.5), P1 = (2, -1.5),
/// P2 = (0, 2) at depth about 5, each overlapping the next at a corner like
/// the three sticks of the classic puzzle: plank i runs from half a unit
/// before P_i (at z = -5.5) to half a unit past P_(i+1) (at z = -4.5), 0.4
/// wide. At P_(i+1), plank i is near its near end (z = -4.6 for plank 0,
/// 90% of the way along) and plank i+1 near its far end (z about -5.4),
/// 0.8 apart, while across the overlap (under 1 unit wide) each plank's
/// depth changes by about 0.2: no crossing, plank i in front of plank i+1.
/// So 0 over 1, 1 over 2, 2 over 0: a cycle, refused, naming two of the
/// three.
#[test]
fn cyclic_overlap_is_refused() {
    let cam = camera(90f32.to_radians(), UVec2::new(200, 200));
    let corners = [
        Vec3::new(-2.0, -1.5, 0.0),
        Vec3::new(2.0, -1.5, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ];
    let mut mirrors = Vec::new();
    for i in 0..3 {
        let (a, b) = (corners[i], corners[(i + 1) % 3]);
        let along = (b - a).normalize();
        let start = a - along * 0.5 + Vec3::new(0.0, 0.0, -5.5);
        let end = b + along * 0.5 + Vec3::new(0.0, 0.0, -4.5);
        let across = Vec3::Z.cross(along) * 0.2;
        let mut v = vec![start - across, end - across, end + across, start + across];
        if Mirror::new(v.clone(), Vec3::ONE).unwrap().plane().normal.z < 0.0 {
            v.reverse();
        }
        mirrors.push(Mirror::new(v, Vec3::ONE).unwrap());
    }
    let p = build(&cam, &mirrors, 1, &everything()).unwrap();
    assert_eq!(p.passes()[0].children, vec![1, 2, 3]);
    // Each pair alone is ordered, the plank in front last: at P1 plank 0
    // is over plank 1, at P2 plank 1 over 2, at P0 plank 2 over 0.
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        let pair = build(
            &cam,
            &[mirrors[i].clone(), mirrors[j].clone()],
            1,
            &everything(),
        )
        .unwrap();
        assert_eq!(back_to_front(&pair, 0), Ok(vec![2, 1]), "planks {i}, {j}");
    }
    match back_to_front(&p, 0) {
        Err(OrderError::Cycle { a, b }) => {
            assert_ne!(a.pass, b.pass);
            for s in [a, b] {
                assert!((1..=3).contains(&s.pass), "{s:?}");
                assert_eq!(s.mirror, s.pass - 1);
            }
            // `a` is in front of `b` where they overlap: plank i over i + 1.
            assert_eq!(b.mirror, (a.mirror + 1) % 3, "{a:?} {b:?}");
        }
        other => panic!("expected a cycle, got {other:?}"),
    }
}

/// Siblings seen inside a reflection. Mirror 0 is a large wall at z = -5
/// facing +z (the camera); mirrors 1 (z = 2, over x -3..2) and 2 (z = 4,
/// over x -1..5), both 3 high and facing -z, are behind the camera, so the
/// camera sees them only in mirror 0. Reflected in z = -5 (z -> -10 - z)
/// they lie at z = -12 and -14, pixels x 50 (1 + x / 12) = 37.5..58.3 and
/// 50 (1 + x / 14) = 46.4..67.9: they overlap, and along every ray from the
/// virtual eye (0, 0, -10) mirror 1 is 12 away and mirror 2 14. So in pass
/// [0], [0, 2] first and [0, 1] over it.
///
/// With three bounces the plan also has [0, 1, 0] and [0, 2, 0] (mirror 0
/// faces the virtual eyes at z = 14 and 18; [0, 1, 2] and [0, 2, 1] face
/// away), so depth-first the passes are [], [0], [0, 1], [0, 1, 0],
/// [0, 2], [0, 2, 0].
#[test]
fn siblings_inside_a_reflection() {
    let cam = square_camera();
    let big = rect(Vec3::new(0.0, 0.0, -5.0), Vec3::Z, Vec3::Y, 10.0, 10.0);
    let near = rect(Vec3::new(-0.5, 0.0, 2.0), -Vec3::Z, Vec3::Y, 2.5, 1.5);
    let far = rect(Vec3::new(2.0, 0.0, 4.0), -Vec3::Z, Vec3::Y, 3.0, 1.5);
    let p = build(
        &cam,
        &[big.clone(), near.clone(), far.clone()],
        3,
        &everything(),
    )
    .unwrap();
    assert_eq!(
        paths(&p),
        vec![
            vec![],
            vec![0],
            vec![0, 1],
            vec![0, 1, 0],
            vec![0, 2],
            vec![0, 2, 0]
        ]
    );
    assert!((p.passes()[1].eye - Vec3::new(0.0, 0.0, -10.0)).length() < 1e-5);
    assert_eq!(p.passes()[1].children, vec![2, 4]);
    assert_eq!(back_to_front(&p, 1), Ok(vec![4, 2]));
    assert_eq!(back_to_front(&p, 0), Ok(vec![1]));
    assert_eq!(back_to_front(&p, 2), Ok(vec![3]));

    // The mirror list the other way round: [0, 1] is now the far mirror.
    let p = build(&cam, &[big, far, near], 3, &everything()).unwrap();
    assert_eq!(p.passes()[1].children, vec![2, 4]);
    assert_eq!(p.passes()[2].mirror_path, vec![0, 1]);
    assert_eq!(back_to_front(&p, 1), Ok(vec![2, 4]));
}

#[test]
fn parent_out_of_range_is_an_error() {
    let cam = square_camera();
    let p = build(&cam, &[wall(-1.0, 1.0, -1.0, 1.0, -2.0)], 1, &everything()).unwrap();
    assert_eq!(p.passes().len(), 2);
    for parent in [2, 3, usize::MAX] {
        let err = back_to_front(&p, parent).unwrap_err();
        assert_eq!(err, OrderError::ParentOutOfRange { parent, passes: 2 });
        assert!(err.to_string().contains("out of range"));
    }
    let _: &dyn std::error::Error = &OrderError::ParentOutOfRange {
        parent: 2,
        passes: 2,
    };
}

// ---------------------------------------------------------------------------
// Brute force: rays from the camera's own parameters to the mirror polygons.

const FOV: f32 = 1.0;
const SIZE: UVec2 = UVec2::new(64, 48);

/// The eye ray through a pixel centre, straight from the field of view (no
/// matrices): direction (x tan(fov/2) aspect, y tan(fov/2), -1), so its ray
/// parameter is the view depth.
fn eye_ray(px: f64, py: f64) -> DVec3 {
    let (w, h) = (SIZE.x as f64, SIZE.y as f64);
    let t = (FOV as f64 * 0.5).tan();
    let x = 2.0 * px / w - 1.0;
    let y = 1.0 - 2.0 * py / h;
    DVec3::new(x * t * w / h, y * t, -1.0)
}

/// Where the ray from the origin along `d` meets the convex polygon, at
/// least `margin` (relative to its size) inside every edge; `None` if it
/// misses, or is too near an edge to tell.
fn hit_polygon(poly: &[Vec3], d: DVec3, margin: f64) -> Option<f64> {
    let v: Vec<DVec3> = poly.iter().map(|p| p.as_dvec3()).collect();
    let n = (v[1] - v[0]).cross(v[2] - v[0]).normalize();
    let size = v.iter().map(|p| (*p - v[0]).length()).fold(0.0, f64::max);
    let t = n.dot(v[0]) / n.dot(d);
    if !(t > 0.0 && t.is_finite()) {
        return None;
    }
    let x = d * t;
    let inside = (0..v.len()).all(|i| {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        (b - a).normalize().cross(x - a).dot(n) >= margin * size
    });
    inside.then_some(t)
}

/// Where the ray meets the polygon's plane (for the crossing check).
fn hit_plane(poly: &[Vec3], d: DVec3) -> f64 {
    let v: Vec<DVec3> = poly.iter().map(|p| p.as_dvec3()).collect();
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    n.dot(v[0]) / n.dot(d)
}

/// Whether the convex pixel polygon contains `p`, within `tol` pixels.
fn region_contains(poly: &[Vec2], p: Vec2, tol: f32) -> bool {
    let area: f32 = (0..poly.len())
        .map(|i| poly[i].perp_dot(poly[(i + 1) % poly.len()]))
        .sum();
    poly.len() >= 3
        && (0..poly.len()).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            area.signum() * (b - a).perp_dot(p - a) >= -tol * (b - a).length()
        })
}

/// A rectangle from its parameters: centre on the ray through NDC
/// (`sx`, `sy`) at depth `t`, shifted by `offset`; normal `-ray + tilt`
/// (turned to face the eye); spun by `spin` about it.
#[derive(Clone, Copy, Debug)]
struct RectParams {
    t: f32,
    offset: Vec3,
    tilt: Vec3,
    spin: f32,
    half: (f32, f32),
}

fn make_rect(sx: f32, sy: f32, r: RectParams) -> Option<Mirror> {
    let aspect = SIZE.x as f32 / SIZE.y as f32;
    let k = (FOV * 0.5).tan();
    let ray = Vec3::new(sx * k * aspect, sy * k, -1.0);
    let c = ray * r.t + r.offset;
    let mut n = (-ray.normalize() + r.tilt).try_normalize()?;
    if n.dot(-c) < 0.0 {
        n = -n;
    }
    let helper = if n.y.abs() < 0.9 { Vec3::Y } else { Vec3::X };
    let right0 = helper.cross(n).normalize();
    let up0 = n.cross(right0);
    let up = up0 * r.spin.cos() + right0 * r.spin.sin();
    let right = up.cross(n);
    let v = vec![
        c - right * r.half.0 - up * r.half.1,
        c + right * r.half.0 - up * r.half.1,
        c + right * r.half.0 + up * r.half.1,
        c - right * r.half.0 + up * r.half.1,
    ];
    Mirror::new(v, Vec3::splat(0.9)).ok()
}

#[derive(Debug, PartialEq)]
enum Outcome {
    /// Fewer than two siblings under the parent (a mirror culled or back-facing).
    Skipped,
    /// Ordered; this many pixel centres (seen in both mirrors) checked.
    Ordered(usize),
    /// Refused as crossing, and the brute force found both orders.
    Crossing,
}

/// The mirror `m` reflected in the plane z = -5 (z -> -10 - z), its
/// vertices reversed so that it faces the image of what `m` faced.
fn reflected_in_back_wall(m: &Mirror) -> Mirror {
    let v = m.vertices().iter().rev();
    let v = v.map(|p| Vec3::new(p.x, p.y, -10.0 - p.z)).collect();
    Mirror::new(v, m.reflectance()).unwrap()
}

/// Plans the two mirrors and checks `back_to_front` against the brute
/// force: every pixel centre inside both regions where the eye ray hits
/// both polygons (clear of their edges) must see the later pass nearer (to
/// within 1e-3 of the depth: the planner's tolerance is 1e-4 of the
/// overlap's nearest depth, which can be a few times nearer than the
/// pixel's); a refused crossing must show each mirror nearer somewhere.
///
/// `reflected`: the pair is seen in a reflection instead. Mirror 0 is then
/// a wall at z = -5 facing the camera and filling the screen, and the two
/// mirrors are the pair reflected in it, behind the camera facing the
/// virtual eye (0, 0, -10). Unfolded, the ray from the camera through a
/// pixel meets the reflected pair where the straight ray meets the
/// original pair, at the same distances, so the brute force is the same,
/// counting only hits beyond the wall (depth > 5), the parts the pass [0]
/// shows.
fn check_pair(
    sx: f32,
    sy: f32,
    a: RectParams,
    b: RectParams,
    swap: bool,
    reflected: bool,
) -> Result<Outcome, String> {
    let (Some(ma), Some(mb)) = (make_rect(sx, sy, a), make_rect(sx, sy, b)) else {
        return Ok(Outcome::Skipped);
    };
    let pair = if swap { [mb, ma] } else { [ma, mb] };
    let mut mirrors = pair.to_vec();
    let (mut first, mut parent_path, mut beyond) = (0, vec![], 0.0);
    if reflected {
        let back = rect(Vec3::new(0.0, 0.0, -5.0), Vec3::Z, Vec3::Y, 10.0, 10.0);
        mirrors = vec![
            back,
            reflected_in_back_wall(&pair[0]),
            reflected_in_back_wall(&pair[1]),
        ];
        (first, parent_path, beyond) = (1, vec![0], 5.0 * (1.0 + 1e-4));
    }
    let bounces = if reflected { 2 } else { 1 };
    let p =
        build(&camera(FOV, SIZE), &mirrors, bounces, &everything()).map_err(|e| e.to_string())?;
    let Some(parent) = p.passes().iter().position(|q| q.mirror_path == parent_path) else {
        return Ok(Outcome::Skipped);
    };
    let kids = &p.passes()[parent].children;
    if kids.len() < 2 {
        return Ok(Outcome::Skipped);
    }
    let pass = |id: usize| &p.passes()[id];
    let poly = |id: usize| pair[pass(id).mirror().unwrap() - first].vertices();
    let hit = |id: usize, d: DVec3| hit_polygon(poly(id), d, 1e-4).filter(|&t| t > beyond);
    let centres =
        || (0..SIZE.y).flat_map(|y| (0..SIZE.x).map(move |x| (x as f32 + 0.5, y as f32 + 0.5)));
    let in_both = |px: f32, py: f32| {
        kids.iter()
            .all(|&k| region_contains(&pass(k).region, Vec2::new(px, py), 1e-3))
    };
    match back_to_front(&p, parent) {
        Ok(order) => {
            let mut sorted = order.clone();
            sorted.sort();
            if sorted != *kids {
                return Err(format!("{order:?} is not a permutation of {kids:?}"));
            }
            let (early, late) = (order[0], order[1]);
            let mut checked = 0;
            for (px, py) in centres() {
                if !in_both(px, py) {
                    continue;
                }
                let d = eye_ray(px as f64, py as f64);
                let (Some(te), Some(tl)) = (hit(early, d), hit(late, d)) else {
                    continue;
                };
                checked += 1;
                if tl > te * (1.0 + 1e-3) {
                    return Err(format!(
                        "pixel ({px}, {py}): pass {late} (later) at depth {tl} is behind pass {early} at {te}"
                    ));
                }
            }
            Ok(Outcome::Ordered(checked))
        }
        Err(OrderError::Crossing { a, b }) => {
            if (a.pass, b.pass) != (kids[0], kids[1]) {
                return Err(format!("crossing names {a:?}, {b:?}, not {kids:?}"));
            }
            let (mut a_front, mut b_front) = (false, false);
            for (px, py) in centres() {
                if !in_both(px, py) {
                    continue;
                }
                let d = eye_ray(px as f64, py as f64);
                let (ta, tb) = (hit_plane(poly(a.pass), d), hit_plane(poly(b.pass), d));
                a_front |= ta < tb * (1.0 - 1e-5);
                b_front |= tb < ta * (1.0 - 1e-5);
            }
            if a_front && b_front {
                Ok(Outcome::Crossing)
            } else {
                Err(format!(
                    "refused as crossing, but a in front: {a_front}, b in front: {b_front}"
                ))
            }
        }
        Err(e) => Err(format!("unexpected {e}")),
    }
}

fn rect_params() -> impl Strategy<Value = RectParams> {
    (
        1.0f32..12.0,
        (-0.5f32..0.5, -0.5f32..0.5, -0.5f32..0.5),
        (-0.9f32..0.9, -0.9f32..0.9, -0.9f32..0.9),
        0.0f32..core::f32::consts::TAU,
        (0.1f32..3.0, 0.1f32..3.0),
    )
        .prop_map(|(t, o, tilt, spin, half)| RectParams {
            t,
            offset: Vec3::new(o.0, o.1, o.2),
            tilt: Vec3::new(tilt.0, tilt.1, tilt.2),
            spin,
            half,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Random pairs of rectangular mirrors around one eye ray (so they
    /// usually overlap on screen), at random depths, tilts and sizes, in
    /// either list order.
    #[test]
    fn order_agrees_with_ray_casting(sx in -0.7f32..0.7, sy in -0.7f32..0.7,
                                     a in rect_params(), b in rect_params(), swap in any::<bool>(),
                                     reflected in any::<bool>()) {
        let outcome = check_pair(sx, sy, a, b, swap, reflected);
        prop_assert!(outcome.is_ok(), "{}", outcome.unwrap_err());
    }
}

/// The property above is not vacuous: over a fixed sweep of 400 cases,
/// half of them seen in a reflection, many pairs are ordered with pixels
/// checked and some are refused as crossing, in both settings (at the time
/// of writing: 165 and 78 ordered, 33 and 17 refused).
#[test]
fn sweep_orders_and_refuses() {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut lerp = |lo: f32, hi: f32| lo + (hi - lo) * next();
    let params = |lerp: &mut dyn FnMut(f32, f32) -> f32| RectParams {
        t: lerp(1.0, 12.0),
        offset: Vec3::new(lerp(-0.5, 0.5), lerp(-0.5, 0.5), lerp(-0.5, 0.5)),
        tilt: Vec3::new(lerp(-0.9, 0.9), lerp(-0.9, 0.9), lerp(-0.9, 0.9)),
        spin: lerp(0.0, core::f32::consts::TAU),
        half: (lerp(0.1, 3.0), lerp(0.1, 3.0)),
    };
    // Per setting (direct, reflected): pairs ordered with pixels checked,
    // and pairs refused.
    let (mut ordered, mut crossing) = ([0; 2], [0; 2]);
    for i in 0..400 {
        let (sx, sy) = (lerp(-0.7, 0.7), lerp(-0.7, 0.7));
        let a = params(&mut lerp);
        let b = params(&mut lerp);
        let reflected = i % 4 >= 2;
        match check_pair(sx, sy, a, b, i % 2 == 1, reflected) {
            Ok(Outcome::Ordered(n)) => ordered[reflected as usize] += (n > 0) as usize,
            Ok(Outcome::Crossing) => crossing[reflected as usize] += 1,
            Ok(Outcome::Skipped) => {}
            Err(e) => panic!("case {i}: {e}"),
        }
    }
    assert!(
        ordered[0] >= 100 && ordered[1] >= 40 && crossing[0] >= 15 && crossing[1] >= 8,
        "ordered {ordered:?}, crossing {crossing:?}"
    );
}
