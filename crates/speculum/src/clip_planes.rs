//! The hardware clip planes of a reflection pass: the cone from the pass's
//! virtual eye through the part of its mirror that the parent pass sees,
//! closed by the mirror plane. With these planes a pass needs no stencil.
//!
//! ```text
//! planes are Vec4 (n, d): a point x is kept where dot((n, d), (x, 1)) >= 0
//!
//! root pass:            no planes (the viewport clips)
//! child C of P through mirror m (plane pi, front side positive), eye e = C.eye:
//!   window W = m clipped by every plane of P       (Sutherland-Hodgman, in P's world:
//!                                                    m is drawn as geometry of P)
//!   S(C)     = { plane through e, w_i, w_i+1, facing W's centroid : each edge of W }
//!            + { pi }                              (the mirror plane: what lies beyond it)
//! magnifying mirror (offset t, C.magnify): W + t n instead of W, pi moved by t (C.clip_plane):
//!   C's view maps x to M x = R x + t n, and M w = w + t n on the mirror (module `magnify`)
//! ```
//!
//! Why `W` and not the parent's planes reflected into the child: a point `x`
//! drawn in `C` (view `V_P * R`) is seen when the ray from `e` to `x` crosses
//! `W` beyond `pi`. Clipping `m` by `S(P)` is exactly the intersection of
//! the parent's window with the child's mirror ("children see through the
//! parent's window too"), expressed as a smaller window; after the bounce
//! at `m` the ray may go anywhere, so the parent's planes reflected by `R`
//! hold automatically for every point of the cone and add nothing. The set
//! therefore has `edges(W) + 1` planes at every depth: a convex mirror with
//! `k` vertices seen whole has `k + 1`; one cut by the parent's window can
//! gain up to one edge per plane of the parent.
//!
//! Hardware limit: [`MAX_CLIP_DISTANCES`] (8, wgpu's) planes, so a window
//! of at most 7 edges: a mirror of up to 7 vertices seen whole, at any
//! depth, and fewer where a parent's window cuts it.

use crate::glam::{Vec3, Vec4};
use alloc::vec::Vec;

use crate::Plane;
use crate::plan::{self, Pass, Plan, Surface};

/// The most clip distances a pass may use: wgpu's limit for
/// `Features::CLIP_DISTANCES`.
pub const MAX_CLIP_DISTANCES: usize = 8;

/// Signed distance of `p` to the plane `q = (n, d)`.
#[inline]
fn side(q: Vec4, p: Vec3) -> f32 {
    q.dot(p.extend(1.0))
}

/// The part of the convex polygon `polygon` on the kept side of every plane
/// (`dot(q, (x, 1)) >= 0`), by Sutherland-Hodgman clipping. Empty when
/// nothing (or fewer than 3 vertices) is left.
///
/// ```
/// use speculum::{clip_polygon_to_planes, glam::{Vec3, Vec4}};
/// // The square [-1, 1]^2 in z = 0, kept where x <= 0.5 (the plane -x + 0.5 >= 0).
/// let square = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
///               Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
/// let cut = clip_polygon_to_planes(&square, &[Vec4::new(-1.0, 0.0, 0.0, 0.5)]);
/// assert_eq!(cut.len(), 4);
/// assert!(cut.iter().all(|v| v.x <= 0.5 + 1e-6));
/// assert!(cut.contains(&Vec3::new(0.5, -1.0, 0.0)) && cut.contains(&Vec3::new(0.5, 1.0, 0.0)));
/// ```
pub fn clip_polygon_to_planes(polygon: &[Vec3], planes: &[Vec4]) -> Vec<Vec3> {
    let mut current: Vec<Vec3> = polygon.to_vec();
    for &q in planes {
        if current.len() < 3 {
            break;
        }
        let mut next = Vec::with_capacity(current.len() + 1);
        for i in 0..current.len() {
            let a = current[i];
            let b = current[(i + 1) % current.len()];
            let (sa, sb) = (side(q, a), side(q, b));
            if sa >= 0.0 {
                next.push(a);
            }
            if (sa >= 0.0) != (sb >= 0.0) {
                let t = sa / (sa - sb);
                next.push(a + (b - a) * t);
            }
        }
        current = next;
    }
    if current.len() < 3 {
        current.clear();
    }
    current
}

/// The clip planes of the cone from `eye` through the convex `window` (in
/// the mirror's plane), closed by `mirror_plane` (kept side positive): one
/// plane through `eye` and each edge, facing the window's centroid, then
/// the mirror plane. Zero-length edges add no plane. `None` when the window
/// has fewer than 3 vertices or the eye lies in the mirror plane.
///
/// ```
/// use speculum::{Plane, portal_clip_planes, glam::Vec3};
/// // A 2 x 2 window in z = 0 facing +z, the virtual eye behind it at z = -1.
/// let window = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
///               Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
/// let mirror = Plane::from_point_normal(Vec3::ZERO, Vec3::Z).unwrap();
/// let planes = portal_clip_planes(Vec3::new(0.0, 0.0, -1.0), &window, &mirror).unwrap();
/// assert_eq!(planes.len(), 5);
/// let kept = |x: Vec3| planes.iter().all(|q| q.dot(x.extend(1.0)) >= 0.0);
/// assert!(kept(Vec3::new(0.0, 0.0, 3.0)));   // straight through the window
/// assert!(!kept(Vec3::new(0.0, 0.0, -0.5))); // between the eye and the mirror
/// assert!(!kept(Vec3::new(5.0, 0.0, 1.0)));  // beside the cone (x > z + 1)
/// ```
pub fn portal_clip_planes(eye: Vec3, window: &[Vec3], mirror_plane: &Plane) -> Option<Vec<Vec4>> {
    if window.len() < 3 || !eye.is_finite() {
        return None;
    }
    let extent = window
        .iter()
        .map(|v| (*v - eye).length())
        .fold(0.0f32, f32::max);
    if !(mirror_plane.signed_distance(eye).abs() > 1e-6 * extent) {
        return None;
    }
    let centroid = window.iter().fold(Vec3::ZERO, |a, v| a + *v) / window.len() as f32;
    let mut planes = Vec::with_capacity(window.len() + 1);
    for (i, a) in window.iter().enumerate() {
        let b = window[(i + 1) % window.len()];
        let Some(mut edge) = Plane::from_points(eye, *a, b) else {
            continue;
        };
        if edge.signed_distance(centroid) < 0.0 {
            edge = edge.flipped();
        }
        planes.push(edge.to_vec4());
    }
    planes.push(mirror_plane.to_vec4());
    Some(planes)
}

/// The clip planes of a child pass (see the `clip_planes` module docs): the cone
/// from `eye` through `mirror` clipped by the parent's planes `parent`,
/// closed by `mirror_plane`. `None` when nothing of the mirror is left
/// inside the parent's planes.
pub fn child_clip_planes(
    parent: &[Vec4],
    eye: Vec3,
    mirror: &[Vec3],
    mirror_plane: &Plane,
) -> Option<Vec<Vec4>> {
    let window = clip_polygon_to_planes(mirror, parent);
    portal_clip_planes(eye, &window, mirror_plane)
}

/// The clip planes of every pass of `plan`, indexed by pass id: pass 0 has
/// none; a mirror pass gets [`child_clip_planes`] of its parent's set, its
/// eye, its mirror (`mirrors[pass.mirror()]`, world space) and its
/// `clip_plane`; for a magnifying mirror the window, clipped by the
/// parent's planes, is moved by `pass.magnify` along the normal
/// ([`magnified_window_point`](crate::magnified_window_point)), into the
/// clip plane. `None` for a pass whose window is empty (nothing to draw)
/// or whose mirror index has no polygon in `mirrors`; a child of such a
/// pass is `None` too. The count of a set may exceed
/// [`MAX_CLIP_DISTANCES`]: the caller decides what to do with it.
pub fn plan_clip_planes(plan: &Plan, mirrors: &[&[Vec3]]) -> Vec<Option<Vec<Vec4>>> {
    plan_clip_planes_with_portals(plan, mirrors, &[])
}

/// [`plan_clip_planes`] for a plan through mirrors and portals: a portal
/// pass (entry `A`, exit `B`, [`plan::Portal`]) gets the cone from its
/// virtual eye through `A`, clipped by its parent's planes and moved onto
/// `B` by `A`'s motion ([`plan::Portal::transform_to`]: the pass draws the
/// world near `B`), closed by its clip plane (`B`'s plane).
///
/// ```text
/// mirror pass   portal_clip_planes(eye, clip(mirror, parent), clip_plane)
/// portal pass   portal_clip_planes(eye, X_AB clip(A, parent), B's plane)
/// ```
///
/// `None` for a pass whose window is empty, whose surface index has no
/// polygon or portal here, and for its subtree.
pub fn plan_clip_planes_with_portals(
    plan: &Plan,
    mirrors: &[&[Vec3]],
    portals: &[plan::Portal],
) -> Vec<Option<Vec<Vec4>>> {
    let passes = plan.passes();
    let mut sets: Vec<Option<Vec<Vec4>>> = Vec::with_capacity(passes.len());
    for (id, pass) in passes.iter().enumerate() {
        let set = match (pass.parent, pass.surface(), pass.clip_plane) {
            (None, _, _) => Some(Vec::new()),
            (Some(parent), Some(surface), Some(plane)) if parent < id => {
                match (sets[parent].as_deref(), surface) {
                    (Some(parent_set), Surface::Mirror(m)) => {
                        mirror_planes(pass, parent_set, mirrors.get(m).copied(), plane)
                    }
                    (Some(parent_set), Surface::Portal(p)) => {
                        portal_planes(pass, parent_set, portals, p, plane)
                    }
                    (None, _) => None,
                }
            }
            _ => None,
        };
        sets.push(set);
    }
    sets
}

/// A mirror pass's planes (see [`plan_clip_planes`]).
fn mirror_planes(
    pass: &Pass,
    parent_set: &[Vec4],
    polygon: Option<&[Vec3]>,
    plane: Plane,
) -> Option<Vec<Vec4>> {
    let polygon = polygon?;
    if pass.magnify == 0.0 {
        return child_clip_planes(parent_set, pass.eye, polygon, &plane);
    }
    let mirror = pass.mirror_plane().unwrap_or(plane);
    let window: Vec<Vec3> = clip_polygon_to_planes(polygon, parent_set)
        .into_iter()
        .map(|w| crate::magnified_window_point(w, &mirror, pass.magnify))
        .collect();
    portal_clip_planes(pass.eye, &window, &plane)
}

/// A portal pass's planes (see [`plan_clip_planes_with_portals`]): `p` is
/// its entry.
fn portal_planes(
    pass: &Pass,
    parent_set: &[Vec4],
    portals: &[plan::Portal],
    p: usize,
    exit_plane: Plane,
) -> Option<Vec<Vec4>> {
    let entry = portals.get(p)?;
    let exit = portals.get(entry.to())?;
    let motion = entry.transform_to(exit);
    let window: Vec<Vec3> = clip_polygon_to_planes(entry.vertices(), parent_set)
        .into_iter()
        .map(|w| motion.transform_point3(w))
        .collect();
    portal_clip_planes(pass.eye, &window, &exit_plane)
}
