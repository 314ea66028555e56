//! The occlusion test of a candidate pass: is its whole window hidden,
//! at every pixel centre, behind occluders between its parent's eye and
//! its mirror?
//!
//! ```text
//! parent pass P: eye E (its virtual eye), view-projection M = projection * view, and the
//!   surface its rays start from: the near plane's rectangle for the camera, P's mirror
//!   polygon for a reflection (what P shows is the world beyond that mirror, seen from E),
//!   moved by P's magnification offset along its normal (in P's clip plane), P's exit
//!   portal for a passage
//! candidate child through surface c (a mirror, an entry portal), window W (its region,
//!   in P's pixels)
//!
//! an occluder O is usable in P   when it may appear in P (not outside P's frustum)
//!                                and keeps clear of the start surface by > m
//! its blocker in the child       B = O ∩ {beyond the start plane by m} ∩ {before c by m}
//!                                      ∩ {inside the guard band |x|, |y| <= 2w, w >= m}
//!                                (a sphere: its outline disc seen from E, inside the ball)
//! its silhouette                 S = hull(M B) in pixels, each edge moved in by e (below)
//! hidden                         no pixel centre left in grow(W, e_W) - S_1 - S_2 - ...
//!
//! rounding bound of a point x at clip w, in pixels (for the window: its vertices', and
//! its parent's window's):
//!   e(x, w) = OCCLUSION_MARGIN + PROJECTION_ERROR * focal * max(scale, |x|) / w
//!   focal   the projection's focal length in pixels
//!   scale   the largest coordinate of the virtual eyes and mirror planes along the path
//! ```
//!
//! Why this never hides a visible pixel: a ray of P through a pixel centre
//! `p` of `W` starts on the start surface `s` and reaches `c` at `t_c`
//! (else `p` shows no part of `c` in this pass). If `p` is inside some
//! `S_i`, the ray meets `B_i` at a point `x` with `t_s < t(x) < t_c`, since
//! `B_i` lies beyond the start plane and before `c`'s plane; `x` is in
//! `O_i`, and the ray starts outside `O_i` (which keeps clear of `s`), so it
//! enters `O_i`, and stops, at or before `x`: before `c`. Every pixel centre
//! of `W` is in some `S_i`, so no ray of the window reaches `c`, and the
//! child (with all its descendants, whose windows lie inside its own) shows
//! nothing. The margins absorb the rounding: the window grows and each
//! silhouette shrinks by a bound on the rounding of the `f32` projections,
//! which grows with the coordinates of the eyes along the path and with
//! nearness to the eye (blockers are cut to where it is under a pixel),
//! and the solids keep a relative margin of [`SPACE_MARGIN`] from the
//! planes. Pieces of the
//! window that cover no pixel centre are dropped as they appear, as the
//! `min_pixels` budget drops such regions: a pixel shows what its centre
//! sees.

use alloc::vec;
use alloc::vec::Vec;

use crate::glam::{Mat4, Vec2, Vec3, Vec4};

use super::Camera;
use super::bridge::Blocker;
use super::occluder::Occluder;
use super::region::{grown, pixel_centers_covered, subtract_convex};
use super::silhouette::silhouette;
use super::solid::Solid;
use crate::{Containment, DepthRange, Plane, PortalFrustum};

/// The least margin, in pixels, between a decided pixel centre and the
/// edge of a window or silhouette: the rounding of the clipping in pixel
/// coordinates. The projections add [`PROJECTION_ERROR`] to it.
pub const OCCLUSION_MARGIN: f32 = 1.0 / 256.0;

/// The bound on the relative rounding of the planner's `f32` projections,
/// in units of `focal * scale / w` pixels (see the module docs): 32 ulps,
/// about ten times the worst measured over random chains of up to four
/// reflections, where it stays under 3 ulps.
pub const PROJECTION_ERROR: f32 = 32.0 * f32::EPSILON;

/// The relative margin in space (times the scale, at least 1) by which an
/// occluder must keep clear of a pass's start surface, and its blocker of
/// the planes around it.
pub const SPACE_MARGIN: f32 = 1e-5;

/// How far past the viewport's sides (in units of its half size) a blocker
/// is kept: far enough not to matter, near enough that its pixel
/// coordinates stay accurate.
const GUARD_BAND: f32 = 2.0;

/// How the rounding of a pass's projection grows (see the module docs).
#[derive(Clone, Copy)]
pub(crate) struct Rounding {
    /// The focal length in pixels: the larger of the two axes'.
    focal: f32,
}

impl Rounding {
    pub(crate) fn new(camera: &Camera) -> Rounding {
        let size = camera.viewport.as_vec2();
        let p = camera.projection;
        Rounding {
            focal: (p.x_axis.x.abs() * size.x).max(p.y_axis.y.abs() * size.y) * 0.5,
        }
    }

    /// `e(x, w)` for a point of largest coordinate `magnitude` at clip
    /// `w`, in a pass of scale `scale`: infinite at or behind the eye plane.
    pub(crate) fn error(&self, scale: f32, magnitude: f32, w: f32) -> f32 {
        if !(w > 0.0) {
            return f32::INFINITY;
        }
        OCCLUSION_MARGIN + PROJECTION_ERROR * self.focal * scale.max(magnitude) / w
    }

    /// The rounding bound of the region of the child through the surface
    /// `vertices` (a mirror, an entry portal) of a pass (its
    /// view-projection `view_proj`, its clip plane `clip_plane`, of scale
    /// `scale`, its own region's bound `parent`): the
    /// larger of the parent's and that of the surface's part on screen (cut
    /// to the front of the pass's mirror and to the view volume's sides),
    /// at its nearest point. Infinite when that part is empty or reaches the
    /// eye plane.
    pub(crate) fn window_error(
        &self,
        view_proj: Mat4,
        clip_plane: Option<Plane>,
        scale: f32,
        parent: f32,
        vertices: &[Vec3],
    ) -> f32 {
        let rows = view_proj.transpose();
        let (r1, r2, r4) = (rows.x_axis, rows.y_axis, rows.w_axis);
        let mut part = Solid::polygon(vertices);
        if let Some(plane) = clip_plane {
            part.cut(plane.to_vec4());
        }
        for q in [r4 - r1, r4 + r1, r4 - r2, r4 + r2] {
            part.cut(q);
        }
        let w = part
            .points()
            .iter()
            .map(|p| r4.dot(p.extend(1.0)))
            .fold(f32::INFINITY, f32::min);
        if part.is_empty() || !w.is_finite() {
            return f32::INFINITY;
        }
        let magnitude = vertices
            .iter()
            .fold(0.0f32, |m, v| m.max(v.abs().max_element()));
        parent.max(self.error(scale, magnitude, w))
    }
}

/// What the occlusion test reads of one eye's pass.
#[derive(Clone, Copy)]
pub(crate) struct PassFrame<'p> {
    /// The camera's projection times the pass's view.
    pub(crate) view_proj: Mat4,
    /// The virtual eye.
    pub(crate) eye: Vec3,
    /// The pass's frustum.
    pub(crate) frustum: &'p PortalFrustum,
    /// The pass's clip plane (`None` for the camera).
    pub(crate) clip_plane: Option<Plane>,
}

/// A parent pass as the occlusion test sees it.
pub(crate) struct Viewpoint<'a> {
    eye: Vec3,
    view_proj: Mat4,
    size: Vec2,
    rounding: Rounding,
    /// The largest coordinate of the virtual eyes and mirrors of the path.
    scale: f32,
    /// Planes every blocker is cut by: the start plane and the guard band,
    /// each kept side positive.
    planes: [Vec4; 5],
    /// The view depth `w`, as a plane (unit normal).
    depth: Vec4,
    /// The blockers usable in this pass.
    occluders: Vec<&'a Occluder>,
}

impl<'a> Viewpoint<'a> {
    /// The viewpoint of a pass of `camera` (its view-projection
    /// `view_proj`, virtual eye `eye`, frustum `frustum` and clip plane
    /// `clip_plane`, seen through `window`, its last mirror's
    /// polygon moved by its magnification offset, where its rays start;
    /// `None` for the camera), of scale `scale` (the largest coordinate of
    /// the virtual eyes and mirror planes along its path, at least 1), with
    /// the `blockers` (made of `occluders`) usable in it; `None` when none
    /// is usable (or the pass's matrices are degenerate).
    pub(crate) fn new(
        camera: &Camera,
        pass: PassFrame<'_>,
        window: Option<&[Vec3]>,
        scale: f32,
        occluders: &[Occluder],
        blockers: &'a [Blocker],
    ) -> Option<Viewpoint<'a>> {
        if blockers.is_empty() {
            return None;
        }
        let view_proj = pass.view_proj;
        let rows = view_proj.transpose();
        let (r1, r2, r4) = (rows.x_axis, rows.y_axis, rows.w_axis);
        let near_rect;
        let (start_plane, start): (Plane, &[Vec3]) = match (window, pass.clip_plane) {
            (Some(w), Some(plane)) => (plane, w),
            _ => {
                let (plane, rect) = near_plane(view_proj, camera.depth_range)?;
                near_rect = rect;
                (plane, &near_rect[..])
            }
        };
        let scale = start
            .iter()
            .fold(scale.max(1.0), |s, v| s.max(v.abs().max_element()));
        let margin = SPACE_MARGIN * scale;
        let depth = Plane::from_vec4(r4)?.to_vec4();
        let planes = [
            start_plane.to_vec4() - Vec4::W * margin,
            GUARD_BAND * r4 - r1,
            GUARD_BAND * r4 + r1,
            GUARD_BAND * r4 - r2,
            GUARD_BAND * r4 + r2,
        ];
        if !planes.iter().all(|q| q.is_finite()) {
            return None;
        }
        let margin_of = |o: &Occluder| SPACE_MARGIN * scale.max(o.magnitude());
        // Which given occluders keep clear of the start surface: a blocker
        // is usable only where all its sources do.
        let clear: Vec<bool> = occluders
            .iter()
            .map(|o| o.apart_from(start, margin_of(o)))
            .collect();
        let occluders: Vec<&Occluder> = blockers
            .iter()
            .filter(|b| b.sources.iter().all(|&i| clear.get(i) == Some(&true)))
            .map(|b| &b.occluder)
            .filter(|o| {
                let (lo, hi) = o.bounds();
                pass.frustum.test_aabb(lo, hi) != Containment::Outside
            })
            .collect();
        (!occluders.is_empty()).then(|| Viewpoint {
            eye: pass.eye,
            view_proj,
            size: camera.viewport.as_vec2(),
            rounding: Rounding::new(camera),
            scale,
            planes,
            depth,
            occluders,
        })
    }

    /// Whether the child through the surface `vertices` in `plane` (a
    /// mirror, an entry portal), with window `window` (its region
    /// in this pass's pixels, rounded by at most `window_error` pixels), is
    /// hidden at every pixel centre (see the module docs). `false` when the
    /// window covers no pixel centre.
    pub(crate) fn hides(
        &self,
        window: &[Vec2],
        window_error: f32,
        vertices: &[Vec3],
        plane: &Plane,
    ) -> bool {
        if !window_error.is_finite() {
            return false;
        }
        let mut pieces = vec![grown(window, window_error)];
        let covers = |p: &[Vec2]| pixel_centers_covered(p, 1) > 0;
        if !covers(&pieces[0]) {
            return false;
        }
        // The cone from the eye through the surface, without its near plane
        // (the surface's, pushed last): an occluder outside it hides nothing.
        let Some(cone) = PortalFrustum::new(self.eye, vertices) else {
            return false;
        };
        let sides = &cone.planes()[..cone.planes().len() - 1];
        let before = plane.to_vec4();
        let mut next = Vec::new();
        for &occluder in &self.occluders {
            let scale = self.scale.max(occluder.magnitude());
            let m = SPACE_MARGIN * scale;
            if !(occluder.max_distance(before) > m)
                || sides.iter().any(|q| occluder.max_distance(*q) < 0.0)
            {
                continue;
            }
            let Some(mut solid) = occluder.solid(self.eye, m) else {
                continue;
            };
            for q in self.planes {
                solid.cut(q);
            }
            solid.cut(before - Vec4::W * m);
            // Nearer than this, a vertex's rounding bound exceeds a pixel.
            let near = (self.rounding.error(scale, 0.0, 1.0) - OCCLUSION_MARGIN).max(m);
            solid.cut(self.depth - Vec4::W * near);
            if solid.is_empty() {
                continue;
            }
            let hole = silhouette(&solid, self.view_proj, self.size, |v, w| {
                self.rounding.error(scale, v.abs().max_element(), w)
            });
            if hole.len() < 3 {
                continue;
            }
            next.clear();
            for piece in &pieces {
                subtract_convex(piece, &hole, &mut next, covers);
            }
            core::mem::swap(&mut pieces, &mut next);
            if pieces.is_empty() {
                return true;
            }
        }
        false
    }
}

/// The camera's near plane (kept side away from the eye) and the corners
/// of the view volume's near face, from the view-projection matrix.
///
/// ```text
/// rows r1 .. r4 of M:  near r4 + r3 (NegOneToOne), r3 (ZeroToOne), r4 - r3 (ReverseZ)
/// corners              M^-1 (x, y, z_near, 1), x, y in {-1, 1}, z_near -1, 0, 1 respectively
/// ```
fn near_plane(view_proj: Mat4, depth: DepthRange) -> Option<(Plane, [Vec3; 4])> {
    let rows = view_proj.transpose();
    let (r3, r4) = (rows.z_axis, rows.w_axis);
    let (q, z) = match depth {
        DepthRange::NegOneToOne => (r4 + r3, -1.0),
        DepthRange::ZeroToOne => (r3, 0.0),
        DepthRange::ReverseZ => (r4 - r3, 1.0),
    };
    let plane = Plane::from_vec4(q)?;
    let inverse = view_proj.inverse();
    let corner = |x: f32, y: f32| {
        let p = inverse * Vec4::new(x, y, z, 1.0);
        p.truncate() / p.w
    };
    let rect = [
        corner(-1.0, -1.0),
        corner(1.0, -1.0),
        corner(1.0, 1.0),
        corner(-1.0, 1.0),
    ];
    rect.iter().all(|v| v.is_finite()).then_some((plane, rect))
}
