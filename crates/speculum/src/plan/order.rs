//! The back-to-front order of sibling passes, for renderers that compose
//! each child's window over the earlier ones (the clip-plane technique,
//! which has no stencil to keep overlapping windows apart).
//!
//! ```text
//! parent pass   M = P V: P its projection (oblique; rows x, y, w are the camera's), V its
//!               view (world -> view, det < 0 for a reflection)
//! pixel         (px, py), top-left origin, y down, in a W x H viewport
//! NDC           q = (2 px / W - 1,  1 - 2 py / H,  1)
//! rows x, y, w  [A | b] = rows 0, 1, 3 of M (3 x 4):  (X, Y, W) = A x + b  for a world point x
//! ray           A x + b = t q, t = W > 0:   x(t) = c + t A^-1 q,   c = -A^-1 b  (the virtual eye)
//! child plane   s(x) = n.x + d,  s(c) = d - (A^-T n).b > 0  (a child faces its parent's eye)
//! hit           s(c) + t n.(A^-1 q) = 0   =>   g = 1/t = k.q,   k = -A^-T n / s(c)
//! ```
//!
//! So `g`, the reciprocal of the hit's clip `w` (its view depth), is linear
//! in `q`, hence affine in `(px, py)`: the perspective-correct
//! interpolation of `1/w` over a plane. The nearer of two children `a`,
//! `b` at a pixel is the one with the larger `g` (both are positive where
//! their windows are), and `f = g_a - g_b` is affine too. Over the convex
//! overlap `O` of their regions, `f` is a convex combination of its values
//! at `O`'s vertices, so those values decide everything exactly: where
//! `f > 0` (`a` in front) and where `f < 0` is `O` cut by one line, the
//! screen image of the line where the two planes meet.
//!
//! ```text
//! overlap   O = clip_convex(region_a, region_b); no pixel centre in O: no constraint
//! eps       1e-4 * max over O's vertices of max(g_a, g_b)   (relative depth tolerance)
//! a front   O clipped to f >= eps holds a pixel centre;   b front   O clipped to f <= -eps does
//! both      OrderError::Crossing;   one: the child in front comes later;
//! neither   no constraint (coplanar within eps: the two windows show the same image)
//! order     stable topological sort (Kahn, least plan position first); stuck: OrderError::Cycle
//! ```
//!
//! Decided at pixel centres, as the plan's regions are counted: a pair
//! whose planes meet in a line that grazes the overlap between pixel
//! centres is still ordered. Only the pass's window is compared, not what
//! the parent's scene draws in front of it (the depth test resolves that).

use alloc::vec;
use alloc::vec::Vec;
use core::fmt;

use crate::glam::Vec2;

use super::region::{clip_convex, pixel_centers_covered};
use super::{Pass, Plan};
use crate::Plane;
use crate::math::D3;

/// Depths closer than this, relative to the largest `1/t` over the overlap
/// (its nearest hit), are a tie.
const TOLERANCE: f64 = 1e-4;

/// A pass named in an [`OrderError`]: its id and its last mirror.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sibling {
    /// The pass's index in [`Plan::passes`].
    pub pass: usize,
    /// The pass's last mirror ([`Pass::mirror`]).
    pub mirror: usize,
}

impl Sibling {
    fn of(pass: &Pass) -> Sibling {
        Sibling {
            pass: pass.id,
            mirror: pass.mirror().unwrap_or_default(),
        }
    }
}

impl fmt::Display for Sibling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "pass {} (mirror {})", self.pass, self.mirror)
    }
}

/// Why [`back_to_front`] has no order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrderError {
    /// `parent` is not a pass of the plan, which has `passes` passes.
    ParentOutOfRange {
        /// The index asked for.
        parent: usize,
        /// [`Plan::passes`]'s length.
        passes: usize,
    },
    /// The two siblings' planes cross inside their overlap: each is in
    /// front of the other at some pixel centre of it (or, for input no
    /// planner makes, their depths there are not finite). `a` comes first
    /// in plan order.
    Crossing {
        /// The earlier sibling in plan order.
        a: Sibling,
        /// The later sibling in plan order.
        b: Sibling,
    },
    /// The "in front of" relation has a cycle (at least three siblings,
    /// each pair ordered where it overlaps): `a` is in front of `b` where
    /// they overlap, and `b` in front of `a` through the others.
    Cycle {
        /// In front of `b` where they overlap.
        a: Sibling,
        /// In front of `a` through the other siblings of the cycle.
        b: Sibling,
    },
}

impl fmt::Display for OrderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OrderError::ParentOutOfRange { parent, passes } => {
                write!(
                    f,
                    "pass {parent} is out of range: the plan has {passes} passes"
                )
            }
            OrderError::Crossing { a, b } => write!(
                f,
                "{a} and {b} cross where their regions overlap: each is in front of \
                 the other there, so they cannot be composed back to front"
            ),
            OrderError::Cycle { a, b } => write!(
                f,
                "{a} is in front of {b} where they overlap, and {b} in front of {a} \
                 through other siblings: the windows have no back-to-front order"
            ),
        }
    }
}

impl core::error::Error for OrderError {}

/// The children of pass `parent` in back-to-front order: an order in which
/// no child's window is in front of an earlier child's where their regions
/// overlap (share a pixel centre). Children that do not overlap keep their
/// plan order (a stable topological sort), so the result is deterministic.
///
/// "In front" is nearer along the ray from the parent's virtual eye
/// through the pixel centre to the children's mirror planes
/// ([`Pass::mirror_plane`]: where the parent draws them), the ray taken from the x, y and w rows of the
/// parent's `projection * view`:
///
/// ```text
/// pixel      (px, py), top-left origin, y down;  q = (2 px / W - 1, 1 - 2 py / H, 1)
/// ray        rows x, y, w of M = P V are [A | b]:  x(t) = eye + t A^-1 q,  t = clip w > 0
/// 1/t        g = -(A^-T n).q / s(eye) for the plane (n, d): affine in (px, py)
/// a over b   g_a - g_b >= eps at a pixel centre of the overlap, eps = 1e-4 max(g) there
/// ```
///
/// `g_a - g_b` being affine, its values at the overlap's vertices say
/// exactly where each child is in front (the overlap cut by one line); a
/// pair in front of each other at different pixel centres crosses.
///
/// # Errors
///
/// [`OrderError::ParentOutOfRange`] when `parent` is not a pass of `plan`;
/// [`OrderError::Crossing`] when two children cross inside their overlap;
/// [`OrderError::Cycle`] when the children overlap cyclically.
///
/// ```
/// use speculum::{DepthRange, look_at, perspective, glam::{UVec2, Vec3}};
/// use speculum::plan::{back_to_front, build, Budgets, Camera, Mirror};
///
/// let view = look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y).unwrap();
/// let proj = perspective(90f32.to_radians(), 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
/// let camera = Camera::new(view, proj, UVec2::new(100, 100), DepthRange::ZeroToOne).unwrap();
/// // Two wall mirrors facing the camera (+z): mirror 0 at z = -2, mirror 1
/// // behind it at z = -4, overlapping on screen around the view axis.
/// let wall = |x0: f32, x1: f32, h: f32, z: f32| {
///     Mirror::new(vec![Vec3::new(x0, -h, z), Vec3::new(x1, -h, z),
///                      Vec3::new(x1, h, z), Vec3::new(x0, h, z)], Vec3::splat(0.9)).unwrap()
/// };
/// let p = build(&camera, &[wall(-1.0, 0.5, 0.5, -2.0), wall(-1.0, 2.0, 1.0, -4.0)], 1,
///              &Budgets::default()).unwrap();
/// assert_eq!(p.passes()[0].children, vec![1, 2]);
/// // The far wall (pass 2) first, the near one over it.
/// assert_eq!(back_to_front(&p, 0), Ok(vec![2, 1]));
/// ```
pub fn back_to_front(plan: &Plan, parent: usize) -> Result<Vec<usize>, OrderError> {
    back_to_front_by(plan, parent, Pass::mirror_plane)
}

/// [`back_to_front`] with the plane where the parent draws each child
/// given by `plane_of`: [`Pass::mirror_plane`] for a mirror's pass; for a
/// portal's pass, which holds only its exit's plane, the caller's entry
/// portal's plane ([`Portal::plane`](super::Portal::plane) of the pass's
/// [`Pass::portal`]). A child without a plane (`None`) is ordered only
/// against siblings it does not overlap; overlapping one it is an
/// [`OrderError::Crossing`].
///
/// # Errors
///
/// As [`back_to_front`].
pub fn back_to_front_by(
    plan: &Plan,
    parent: usize,
    plane_of: impl Fn(&Pass) -> Option<Plane>,
) -> Result<Vec<usize>, OrderError> {
    back_to_front_among(plan, parent, plane_of, |_| true)
}

/// [`back_to_front_by`] of the children `keep` accepts (by pass id), the
/// others left out of the order: a renderer that draws some children
/// another way (after the others, with the depth test) orders the rest.
///
/// ```
/// use speculum::{DepthRange, look_at, perspective, glam::{UVec2, Vec3}};
/// use speculum::plan::{build, back_to_front_among, Budgets, Camera, Mirror, Pass};
/// let view = look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y).unwrap();
/// let proj = perspective(90f32.to_radians(), 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
/// let camera = Camera::new(view, proj, UVec2::new(100, 100), DepthRange::ZeroToOne).unwrap();
/// let wall = |x0: f32, x1: f32, h: f32, z: f32| {
///     Mirror::new(vec![Vec3::new(x0, -h, z), Vec3::new(x1, -h, z),
///                      Vec3::new(x1, h, z), Vec3::new(x0, h, z)], Vec3::splat(0.9)).unwrap()
/// };
/// let p = build(&camera, &[wall(-1.0, 0.5, 0.5, -2.0), wall(-1.0, 2.0, 1.0, -4.0)], 1,
///              &Budgets::default()).unwrap();
/// assert_eq!(back_to_front_among(&p, 0, Pass::mirror_plane, |_| true), Ok(vec![2, 1]));
/// // Without the far wall's pass, the near one alone.
/// assert_eq!(back_to_front_among(&p, 0, Pass::mirror_plane, |id| id != 2), Ok(vec![1]));
/// ```
///
/// # Errors
///
/// As [`back_to_front`], among the children kept.
pub fn back_to_front_among(
    plan: &Plan,
    parent: usize,
    plane_of: impl Fn(&Pass) -> Option<Plane>,
    keep: impl Fn(usize) -> bool,
) -> Result<Vec<usize>, OrderError> {
    let passes = plan.passes();
    let parent_pass = passes.get(parent).ok_or(OrderError::ParentOutOfRange {
        parent,
        passes: passes.len(),
    })?;
    let kids: Vec<&Pass> = parent_pass
        .children
        .iter()
        .filter(|&&c| keep(c))
        .map(|&c| &passes[c])
        .collect();
    let k = kids.len();
    if k < 2 {
        return Ok(kids.iter().map(|kid| kid.id).collect());
    }
    let rays = Rays::new(parent_pass, plan.camera().viewport.as_vec2());
    let depths: Vec<Option<[f64; 3]>> = kids
        .iter()
        .map(|kid| {
            rays.as_ref()
                .zip(plane_of(kid))
                .and_then(|(r, plane)| r.inverse_depth(&plane))
        })
        .collect();
    // after[i]: the children in front of child i somewhere (so later);
    // preds[j]: the children child j is in front of.
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); k];
    let mut preds: Vec<Vec<usize>> = vec![Vec::new(); k];
    for i in 0..k {
        for j in i + 1..k {
            let front = match (depths[i], depths[j]) {
                (Some(gi), Some(gj)) => in_front(kids[i], gi, kids[j], gj),
                _ if overlap(kids[i], kids[j]).is_none() => Ok(None),
                _ => Err(()),
            };
            let (back, front) = match front.map_err(|()| OrderError::Crossing {
                a: Sibling::of(kids[i]),
                b: Sibling::of(kids[j]),
            })? {
                None => continue,
                Some(true) => (j, i),
                Some(false) => (i, j),
            };
            after[back].push(front);
            preds[front].push(back);
        }
    }
    // Kahn's algorithm, always taking the earliest ready child.
    let mut indegree: Vec<usize> = preds.iter().map(Vec::len).collect();
    let mut done = vec![false; k];
    let mut order = Vec::with_capacity(k);
    while order.len() < k {
        let Some(next) = (0..k).find(|&i| !done[i] && indegree[i] == 0) else {
            return Err(cycle(&kids, &preds, &done));
        };
        done[next] = true;
        order.push(kids[next].id);
        for &f in &after[next] {
            indegree[f] -= 1;
        }
    }
    Ok(order)
}

/// Two siblings of a cycle among the children not yet `done` (each of which
/// has a predecessor not done): walk back along predecessors until a child
/// repeats.
fn cycle(kids: &[&Pass], preds: &[Vec<usize>], done: &[bool]) -> OrderError {
    let mut seen = vec![false; kids.len()];
    let mut x = (0..kids.len()).find(|&i| !done[i]).unwrap_or_default();
    loop {
        seen[x] = true;
        // Some predecessor is not done, or `x` would have been ready.
        let Some(&u) = preds[x].iter().find(|&&u| !done[u]) else {
            break;
        };
        if seen[u] {
            // `x` is in front of `u`, and `u` reaches `x` back through the walk.
            return OrderError::Cycle {
                a: Sibling::of(kids[x]),
                b: Sibling::of(kids[u]),
            };
        }
        x = u;
    }
    // Unreachable for a stuck sort; name the child found, twice, rather than panic.
    OrderError::Cycle {
        a: Sibling::of(kids[x]),
        b: Sibling::of(kids[x]),
    }
}

/// The rows x, y, w of the parent's `M = P V` in `f64`, and the
/// pixel-to-NDC map.
struct Rays {
    /// `A^-T` as its rows: `(A^-T n)_i = cof[i] . n / det`.
    cof: [D3; 3],
    det: f64,
    /// The `w` column of rows x, y, w.
    b: D3,
    size: (f64, f64),
}

impl Rays {
    fn new(parent: &Pass, size: Vec2) -> Option<Rays> {
        let (p, v) = (parent.projection, parent.view);
        let row = |i: usize| {
            let r = p.row(i);
            let col = |c: usize| {
                let vc = v.col(c);
                (0..4).map(|j| r[j] as f64 * vc[j] as f64).sum::<f64>()
            };
            (D3::new(col(0), col(1), col(2)), col(3))
        };
        let ((r0, b0), (r1, b1), (r2, b2)) = (row(0), row(1), row(3));
        let cof = [r1.cross(r2), r2.cross(r0), r0.cross(r1)];
        let det = r0.dot(cof[0]);
        (det.is_finite() && det != 0.0).then_some(Rays {
            cof,
            det,
            b: D3::new(b0, b1, b2),
            size: (size.x as f64, size.y as f64),
        })
    }

    /// `g = 1/t` of a child's `plane` as `g = k0 px + k1 py + k2` (see the
    /// module docs); `None` unless finite and facing the eye.
    fn inverse_depth(&self, plane: &Plane) -> Option<[f64; 3]> {
        let n = D3::from_vec3(plane.normal);
        let m = D3::new(
            self.cof[0].dot(n) / self.det,
            self.cof[1].dot(n) / self.det,
            self.cof[2].dot(n) / self.det,
        );
        let s = plane.d as f64 - m.dot(self.b);
        if !(s > 0.0) {
            return None;
        }
        let k = m * (-1.0 / s);
        // q = (2 px / W - 1, 1 - 2 py / H, 1).
        let (w, h) = self.size;
        let g = [2.0 * k.x / w, -2.0 * k.y / h, k.z - k.x + k.y];
        g.iter().all(|c| c.is_finite()).then_some(g)
    }
}

fn eval(g: [f64; 3], p: Vec2) -> f64 {
    g[0] * p.x as f64 + g[1] * p.y as f64 + g[2]
}

/// The overlap of two siblings' regions, when it holds a pixel centre.
fn overlap(a: &Pass, b: &Pass) -> Option<Vec<Vec2>> {
    let (sa, sb) = (a.scissor, b.scissor);
    let apart = sa.x >= sb.x + sb.width
        || sb.x >= sa.x + sa.width
        || sa.y >= sb.y + sb.height
        || sb.y >= sa.y + sa.height;
    if apart {
        return None;
    }
    let o = clip_convex(&a.region, &b.region);
    (pixel_centers_covered(&o, 1) > 0).then_some(o)
}

/// Whether `a` is in front of `b` where they overlap: `Some(true)` or
/// `Some(false)`, `None` when they do not overlap or tie throughout,
/// `Err` when each is in front somewhere (or the depths are not finite).
fn in_front(a: &Pass, ga: [f64; 3], b: &Pass, gb: [f64; 3]) -> Result<Option<bool>, ()> {
    let Some(o) = overlap(a, b) else {
        return Ok(None);
    };
    let (mut f, mut scale) = (Vec::with_capacity(o.len()), 0.0f64);
    for &p in &o {
        let (x, y) = (eval(ga, p), eval(gb, p));
        f.push(x - y);
        scale = scale.max(x).max(y);
    }
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(());
    }
    let eps = TOLERANCE * scale;
    let a_front = covers_where(&o, &f, 1.0, eps);
    let b_front = covers_where(&o, &f, -1.0, eps);
    match (a_front, b_front) {
        (true, true) => Err(()),
        (true, false) => Ok(Some(true)),
        (false, true) => Ok(Some(false)),
        (false, false) => Ok(None),
    }
}

/// Whether the part of the convex polygon where `sign * f - eps >= 0` (`f`
/// affine, given at the vertices) holds a pixel centre.
fn covers_where(poly: &[Vec2], f: &[f64], sign: f64, eps: f64) -> bool {
    let h = |i: usize| sign * f[i] - eps;
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let j = (i + 1) % poly.len();
        let (hi, hj) = (h(i), h(j));
        if hi >= 0.0 {
            out.push(poly[i]);
        }
        if (hi >= 0.0) != (hj >= 0.0) {
            let t = (hi / (hi - hj)) as f32;
            out.push(poly[i] + (poly[j] - poly[i]) * t);
        }
    }
    pixel_centers_covered(&out, 1) > 0
}
