//! The interreflection planner: which reflection passes a renderer must draw.
//!
//! The lecture's recursion, made explicit: render the scene reflected in
//! `A`; inside it, the scene reflected in `B` as seen in `A`, clipped to the
//! intersection of `A` and `B` on screen; and so on up to `n` bounces. The
//! planner walks that tree once, on the CPU, and returns only the passes
//! that can change a pixel, so that a renderer executes a flat list.
//!
//! ```text
//! path [a, b]       seen in mirror a, then in mirror b as it appears in a
//! view              V R_a R_b                   virtual eye  R_b (R_a e)
//! projection        P with its far plane at infinity and its near plane on b
//!                   (oblique, per DepthRange): only primary rays stop at `far`
//! winding           flipped when the path holds an odd number of mirrors
//! region            b's polygon, clipped to a's front side, projected with P V R_a
//!                   (clipped in homogeneous space), intersected with a's region
//! weight            reflectance_a * reflectance_b (per channel)
//! stencil_ref       the depth (the depth-count stencil scheme), needing
//!                   ceil(log2(max depth + 1)) bits
//! portal b          (a Portal leading to portal b'): X_b = portal_transform(b, b') in the
//!                   place of R_b: view V R_a X_b^-1, eye X_b(R_a e), the clip plane and
//!                   the near plane on b' (where the pass's rays start), the frustum from
//!                   the eye through b', the region b's polygon as for a mirror, the weight
//!                   times b's transmittance, the winding not flipped (flips count mirrors)
//! magnifying b      (Mirror::with_magnify, offset t): R_b becomes M_b = T(t n_b) R_b in the
//!                   view and the eye (magnified_reflected_view, magnified_reflected_eye);
//!                   the clip plane is b's plane moved by t (offset_plane), the portal goes
//!                   from the eye through b's polygon moved by t n_b, the parent's frustum
//!                   is reflected in b's plane moved by t / 2 (magnification_plane)
//! ```
//!
//! A candidate child is pruned, and counted under the first reason that
//! applies, when
//!
//! 1. `back_facing`: its mirror does not face the parent's virtual eye (or,
//!    checked last, is so nearly edge-on that no oblique projection
//!    exists);
//! 2. `too_dim`: the largest channel of its weight is below
//!    [`Budgets::min_weight`];
//! 3. `outside_parent`: its region is empty;
//! 4. `too_small`: its region covers fewer than [`Budgets::min_pixels`] pixel
//!    centres;
//! 5. `occluded` (only with [`plan_with_occluders`]): its whole region is
//!    hidden, at every pixel centre, behind occluders between the parent's
//!    eye and its mirror (see [Occlusion](#occlusion));
//! 6. `budget`: it did not make the [`Budgets::max_passes`] most valuable
//!    passes (value = largest weight channel x pixel centres covered; value
//!    never grows down a path, so the kept passes form a tree). Only the
//!    candidates that were generated are counted, not their descendants.
//!
//! A mirror is never its own child: a planar mirror seen in itself always
//! faces away, and these are not counted. Nor is the exit of a portal
//! pass's portal (its rays leave it, and never meet it again before
//! something else); the entry itself may be seen again.
//!
//! The defaults prune nothing that changes a pixel of an 8-bit image: a
//! pass dimmer than half a level (0.5 / 255) rounds to the black the
//! renderer draws in its place, a pass that covers no pixel centre colours
//! no pixel. Only the pass budget (256 passes, the camera's included, so at
//! most 255 reflections deep, which fits 8 stencil bits) can drop visible
//! passes, and the plan says how many.
//!
//! # Occlusion
//!
//! [`plan_with_occluders`] takes [`Occluder`]s: opaque convex volumes
//! (axis-aligned boxes and spheres). A candidate child of pass `P` through
//! mirror `c` is pruned as `occluded` when, in `P`'s own pixels (so an
//! occluder seen in a reflection occludes there too), its region is covered
//! at every pixel centre by the silhouettes of occluders cut to lie between
//! `P`'s start surface (the near plane for the camera, `P`'s mirror for a
//! reflection) and `c`'s plane:
//!
//! ```text
//! usable in P     O not outside P's frustum, and clear of the start surface
//! blocker         O cut to beyond the start plane, before c's plane, inside a guard band
//! silhouette      hull of the blocker's projected vertices, shrunk by OCCLUSION_MARGIN px
//! hidden          region grown by OCCLUSION_MARGIN, minus each silhouette in turn
//!                 (convex pieces; a piece that covers no pixel centre is dropped): nothing left
//! ```
//!
//! Every ray of `P` through a covered pixel centre meets a blocker after
//! leaving the start surface and before `c`, and it enters the occluder
//! there or sooner, so it never reaches `c`: the pruned pass, and every
//! pass below it (which is never planned), shows nothing. A wall made of
//! several boxes hides what is behind it because the region is cut by one
//! silhouette after the other; two boxes that touch also make a bridge, the
//! box inside their union across the touching faces (two halves of a wall
//! make the whole wall), so that the margins the test keeps around each
//! silhouette leave no crack at the seam. Where occluders meet otherwise, a
//! pixel centre within the margins of their seam counts as visible (the
//! test stays on the safe side).
//!
//! Planning is best-first: the cost grows with the passes emitted (each
//! one generates at most `k - 1` candidates), not with the `k (k-1)^(n-1)`
//! paths it could have explored.
//!
//! # Stereo
//!
//! [`build_world`] (and [`build`], [`plan_with_occluders`]) of a pair of
//! cameras `[left, right]` plans one tree for two eyes
//! ([`Camera::stereo_pair`] makes a headset's pair): each [`StereoPass`]
//! holds its [`PassCommon`] fields once and an [`EyeView`] per eye that
//! sees it. A pass exists where either eye sees it; each eye's share is
//! that eye's mono plan's pass, to the bit, wherever the mono plan has it
//! (see [`StereoPlan`]).
//!
//! ```
//! use speculum::{DepthRange, look_at, glam::{UVec2, Vec2, Vec3}};
//! use speculum::plan::{self, Budgets, Camera, Mirror};
//!
//! let view = look_at(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, -1.0), Vec3::Y).unwrap();
//! // The depth convention is given once: the camera builds its projection.
//! let camera = Camera::perspective(view, 1.2, 0.1, 100.0, UVec2::new(64, 64),
//!                                  DepthRange::ZeroToOne).unwrap();
//! // Two facing mirrors 4 x 4, at z = -2 (facing +z) and z = 2 (facing -z).
//! let front = Mirror::rectangle(Vec3::new(0.0, 1.0, -2.0), Vec3::Z, Vec3::Y, Vec2::splat(2.0),
//!                               Vec3::splat(0.9)).unwrap();
//! let back = Mirror::rectangle(Vec3::new(0.0, 1.0, 2.0), Vec3::NEG_Z, Vec3::Y, Vec2::splat(2.0),
//!                              Vec3::splat(0.9)).unwrap();
//! let p = plan::build(&camera, &[front, back], 3, &Budgets::default()).unwrap();
//! // The camera sees only the front mirror: paths [0], [0, 1], [0, 1, 0].
//! let paths: Vec<_> = p.passes().iter().map(|pass| pass.mirror_path.clone()).collect();
//! assert_eq!(paths, vec![vec![], vec![0], vec![0, 1], vec![0, 1, 0]]);
//! assert_eq!(p.stencil_bits(), 2);
//! ```

mod bridge;
mod build;
mod child;
mod node;
mod occluder;
mod occlusion;
mod order;
mod region;
mod screen;
mod share;
mod silhouette;
mod solid;
mod stereo;
mod surface;
mod tree;

use alloc::vec::Vec;
use core::fmt;

use crate::glam::{Mat4, UVec2, Vec2, Vec3};

use crate::{
    DepthRange, Plane, PolygonError, PortalFrustum, ScissorRect, convex_polygon_plane,
    infinite_far, perspective, perspective_infinite, perspective_near_far, rectangle_corners,
};

/// The planner's entry point under a name that does not repeat its module's:
/// `speculum::plan::build(&camera, &mirrors, max_bounces, &budgets)`, the
/// same function as [`build()`].
pub use build::{Views, build, build_world, plan_with_occluders};
pub use occluder::{Occluder, OccluderShape};
pub use occlusion::{OCCLUSION_MARGIN, PROJECTION_ERROR, SPACE_MARGIN};
pub use order::{OrderError, Sibling, back_to_front, back_to_front_among, back_to_front_by};
pub use region::{clip_convex, pixel_centers_covered, polygon_area};
pub use share::{EyeView, PassCommon};
pub use stereo::{Eye, StereoPass, StereoPlan};
pub use surface::{Portal, PortalError, Surface, World, check_portals};

/// The main camera of a plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World to view (right-handed, looking down -z).
    pub view: Mat4,
    /// The camera's perspective projection (not oblique), in `depth_range`.
    pub projection: Mat4,
    /// Image size in pixels.
    pub viewport: UVec2,
    /// The depth convention of `projection` and of the passes' projections.
    pub depth_range: DepthRange,
    eye: Vec3,
    reflection_projection: Mat4,
}

impl Camera {
    /// The camera from its perspective parameters, with the depth
    /// convention given once: the projection is built here, so it cannot
    /// disagree with `depth_range`.
    ///
    /// ```text
    /// aspect      viewport.x / viewport.y
    /// projection  perspective(fov_y, aspect, near, far, depth_range)
    ///             perspective_infinite(fov_y, aspect, near, depth_range) when far is +infinity
    /// ```
    ///
    /// `None` when `view` is singular or non-finite, the viewport is empty,
    /// or the parameters make no projection (`0 < fov_y < pi`,
    /// `0 < near < far`).
    ///
    /// ```
    /// use speculum::{DepthRange, look_at, perspective, glam::{UVec2, Vec3}};
    /// use speculum::plan::Camera;
    /// let view = look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::ZERO, Vec3::Y).unwrap();
    /// let gl = Camera::perspective(view, 1.0, 0.1, 50.0, UVec2::new(800, 600),
    ///                              DepthRange::NegOneToOne).unwrap();
    /// let expected = perspective(1.0, 800.0 / 600.0, 0.1, 50.0, DepthRange::NegOneToOne).unwrap();
    /// assert_eq!((gl.projection, gl.depth_range), (expected, DepthRange::NegOneToOne));
    /// let endless = Camera::perspective(view, 1.0, 0.1, f32::INFINITY, UVec2::new(800, 600),
    ///                                   DepthRange::ReverseZ).unwrap();
    /// assert_eq!(endless.projection, endless.reflection_projection());
    /// assert!(Camera::perspective(view, 1.0, 0.1, 0.05, UVec2::new(8, 8),
    ///                             DepthRange::ZeroToOne).is_none());
    /// ```
    pub fn perspective(
        view: Mat4,
        fov_y: f32,
        near: f32,
        far: f32,
        viewport: UVec2,
        depth_range: DepthRange,
    ) -> Option<Camera> {
        if viewport.x == 0 || viewport.y == 0 {
            return None;
        }
        let aspect = viewport.x as f32 / viewport.y as f32;
        let projection = if far == f32::INFINITY {
            perspective_infinite(fov_y, aspect, near, depth_range)
        } else {
            perspective(fov_y, aspect, near, far, depth_range)
        }?;
        Camera::new(view, projection, viewport, depth_range)
    }

    /// A camera from a projection made elsewhere; `depth_range` must be the
    /// convention `projection` was made for. `None` when `view` is singular
    /// or non-finite, the viewport is empty, or `projection` is not a
    /// perspective projection of the form [`perspective`]
    /// makes (finite or infinite far) with `0 < near < far` in
    /// `depth_range` ([`perspective_near_far`]):
    /// that refuses a reversed-Z matrix with a forward convention and the
    /// other way round. An OpenGL matrix with `ZeroToOne` (or the other way
    /// round) cannot be refused, as it is also a valid matrix of the other
    /// convention with another near plane: prefer
    /// [`Camera::perspective`], which takes the convention once.
    pub fn new(
        view: Mat4,
        projection: Mat4,
        viewport: UVec2,
        depth_range: DepthRange,
    ) -> Option<Camera> {
        let det = view.determinant();
        if !(det.is_finite() && det != 0.0 && viewport.x > 0 && viewport.y > 0) {
            return None;
        }
        perspective_near_far(projection, depth_range)?;
        let reflection_projection = infinite_far(projection, depth_range)?;
        let eye = view.inverse().transform_point3(Vec3::ZERO);
        eye.is_finite().then_some(Camera {
            view,
            projection,
            viewport,
            depth_range,
            eye,
            reflection_projection,
        })
    }

    /// The eye position in world space.
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// The projection reflection passes start from: `projection` with its
    /// far plane at infinity ([`infinite_far`]), since
    /// only primary rays stop at the far plane. Each pass's oblique
    /// projection is this one with its near plane on the pass's mirror; a
    /// renderer that clips with hardware clip distances instead draws
    /// reflection passes with this matrix.
    pub fn reflection_projection(&self) -> Mat4 {
        self.reflection_projection
    }
}

/// A one-sided planar mirror: a convex polygon, reflecting on the side from
/// which its vertices run counter-clockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    vertices: Vec<Vec3>,
    plane: Plane,
    reflectance: Vec3,
    magnify: f32,
}

impl Mirror {
    /// A mirror from its vertices (checked by
    /// [`convex_polygon_plane`]) and its
    /// reflectance per channel, each in `[0, 1]`.
    ///
    /// # Errors
    ///
    /// [`MirrorError::Polygon`] with the polygon's [`PolygonError`], or
    /// [`MirrorError::Reflectance`] for a channel outside `[0, 1]` (or NaN).
    pub fn new(vertices: Vec<Vec3>, reflectance: Vec3) -> Result<Mirror, MirrorError> {
        let plane = convex_polygon_plane(&vertices).map_err(MirrorError::Polygon)?;
        if !reflectance
            .to_array()
            .iter()
            .all(|c| (0.0..=1.0).contains(c))
        {
            return Err(MirrorError::Reflectance);
        }
        Ok(Mirror {
            vertices,
            plane,
            reflectance,
            magnify: 0.0,
        })
    }

    /// The same mirror with the lecture's magnification trick: its passes
    /// see the reflected scene moved by `offset` along the normal (towards
    /// the viewer for `offset > 0`; see [`magnified_reflected_view`](crate::magnified_reflected_view)).
    /// 0 (the default) is a plain mirror.
    ///
    /// # Errors
    ///
    /// [`MirrorError::Magnify`] when `offset` is not finite or `|offset|`
    /// exceeds [`max_magnify`](crate::max_magnify) of the vertices (the
    /// polygon's extent).
    ///
    /// ```
    /// use speculum::{plan::{Mirror, MirrorError}, glam::{Vec2, Vec3}};
    /// let floor = Mirror::rectangle(Vec3::ZERO, Vec3::Y, Vec3::NEG_Z, Vec2::splat(1.0),
    ///                               Vec3::ONE).unwrap();
    /// assert_eq!(floor.clone().with_magnify(0.5).unwrap().magnify(), 0.5);
    /// // The extent of a 2 x 2 square is sqrt(2).
    /// assert_eq!(floor.clone().with_magnify(1.5), Err(MirrorError::Magnify));
    /// assert_eq!(floor.with_magnify(f32::NAN), Err(MirrorError::Magnify));
    /// ```
    pub fn with_magnify(self, offset: f32) -> Result<Mirror, MirrorError> {
        if !(offset.abs() <= crate::max_magnify(&self.vertices)) {
            return Err(MirrorError::Magnify);
        }
        Ok(Mirror {
            magnify: offset,
            ..self
        })
    }

    /// A rectangular mirror in the scene format's rectangle form: its
    /// corners are [`rectangle_corners`]`(center,
    /// normal, up, half_size)`, counter-clockwise seen from the side
    /// `normal` points to (the reflecting side), `half_size` the half width
    /// (along `right = cross(up, normal)`) and half height (along `up` made
    /// orthogonal to `normal`).
    ///
    /// # Errors
    ///
    /// [`MirrorError::Rectangle`] when `normal` is zero, `up` is zero or
    /// parallel to it, a half size is not positive or anything is not
    /// finite; [`MirrorError::Reflectance`] as for [`Mirror::new`].
    ///
    /// ```
    /// use speculum::{plan::Mirror, glam::{Vec2, Vec3}};
    /// // A 4 x 2 wall mirror at z = -3 facing the viewer on +z.
    /// let wall = Mirror::rectangle(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec3::Y,
    ///                              Vec2::new(2.0, 1.0), Vec3::splat(0.9)).unwrap();
    /// assert_eq!(wall.vertices(), &[Vec3::new(-2.0, 0.0, -3.0), Vec3::new(2.0, 0.0, -3.0),
    ///                               Vec3::new(2.0, 2.0, -3.0), Vec3::new(-2.0, 2.0, -3.0)]);
    /// assert_eq!(wall.plane().normal, Vec3::Z);
    /// ```
    pub fn rectangle(
        center: Vec3,
        normal: Vec3,
        up: Vec3,
        half_size: Vec2,
        reflectance: Vec3,
    ) -> Result<Mirror, MirrorError> {
        let corners =
            rectangle_corners(center, normal, up, half_size).ok_or(MirrorError::Rectangle)?;
        Mirror::new(corners.to_vec(), reflectance)
    }

    /// The vertices, counter-clockwise seen from the front.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The plane, front side reflecting.
    pub fn plane(&self) -> &Plane {
        &self.plane
    }

    /// Reflectance per channel.
    pub fn reflectance(&self) -> Vec3 {
        self.reflectance
    }

    /// The magnification offset along the normal (0 for a plain mirror).
    pub fn magnify(&self) -> f32 {
        self.magnify
    }
}

/// Why a [`Mirror`] could not be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MirrorError {
    /// The vertices are not a convex planar polygon.
    Polygon(PolygonError),
    /// A reflectance channel is outside `[0, 1]` or NaN.
    Reflectance,
    /// [`Mirror::rectangle`]: the normal is zero, `up` is zero or parallel
    /// to it, a half size is not positive, or a number is not finite.
    Rectangle,
    /// [`Mirror::with_magnify`]: the offset is not finite or larger than
    /// the polygon's extent.
    Magnify,
}

impl fmt::Display for MirrorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MirrorError::Polygon(e) => e.fmt(f),
            MirrorError::Reflectance => f.write_str("a reflectance must lie in [0, 1]"),
            MirrorError::Rectangle => f.write_str(
                "a rectangle needs a non-zero normal, an up direction not parallel to it and \
                 positive half sizes, all finite",
            ),
            MirrorError::Magnify => f.write_str(
                "a magnification offset must be finite and at most the mirror's extent (the \
                 largest distance of a vertex from its centroid)",
            ),
        }
    }
}

impl core::error::Error for MirrorError {}

/// Limits on the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budgets {
    /// The most passes, the camera's own included (default 256: 255
    /// reflection passes, at most 255 deep, which fits 8 stencil bits).
    pub max_passes: usize,
    /// The fewest pixel centres a pass's region must cover (default 1).
    pub min_pixels: u64,
    /// The smallest largest-channel weight a pass may have (default 0.5 / 255).
    pub min_weight: f32,
    /// Stencil bits available (default 8).
    pub stencil_bits: u32,
}

impl Default for Budgets {
    fn default() -> Budgets {
        Budgets {
            max_passes: 256,
            min_pixels: 1,
            min_weight: 0.5 / 255.0,
            stencil_bits: 8,
        }
    }
}

/// One pass of a plan: the scene drawn through a path of mirrors and portals.
#[derive(Clone, Debug, PartialEq)]
pub struct Pass {
    /// Index in [`Plan::passes`]; passes are in depth-first order, parents first.
    pub id: usize,
    /// The pass this one is seen in; `None` for pass 0, the camera itself.
    pub parent: Option<usize>,
    /// The passes seen in this one, by mirror index.
    pub children: Vec<usize>,
    /// The surfaces from the camera outwards.
    pub path: Vec<Surface>,
    /// The mirror indices of [`path`](Self::path), in order: the whole path
    /// when it holds no portal.
    pub mirror_path: Vec<usize>,
    /// The virtual eye in world space.
    pub eye: Vec3,
    /// `V R_a R_b ...`: world to the pass's view space (each factor
    /// `T(t n) R` for a magnifying mirror, [`crate::magnified_reflected_view`]).
    pub view: Mat4,
    /// The camera's projection with its near plane on the last mirror (a
    /// portal's exit) (oblique); the camera's projection for pass 0.
    pub projection: Mat4,
    /// The plane the pass clips at, kept side positive (for clip distances):
    /// the last mirror's world plane, moved by [`magnify`](Self::magnify)
    /// along its normal ([`crate::offset_plane`]); [`Pass::mirror_plane`]
    /// is the mirror's own. For a portal, the exit portal's plane.
    pub clip_plane: Option<Plane>,
    /// The last mirror's magnification offset ([`Mirror::magnify`]); 0 for
    /// the camera and for plain mirrors. The pass's rays start on its
    /// window moved by `magnify` along the mirror's normal.
    pub magnify: f32,
    /// Whether front faces wind the other way (an odd number of mirrors on the path).
    pub flips_winding: bool,
    /// The pixels this pass may colour: a convex polygon in pixel coordinates.
    pub region: Vec<Vec2>,
    /// Pixel centres inside `region`.
    pub pixels: u64,
    /// The conservative pixel rectangle around `region`.
    pub scissor: ScissorRect,
    /// Stencil value of the pass's pixels in the depth-count scheme (its depth).
    pub stencil_ref: u32,
    /// Product of the reflectances and transmittances along the path.
    pub weight: Vec3,
    /// World-space volume whose objects can appear in this pass (conservative).
    pub frustum: PortalFrustum,
    /// The mirrors whose candidate pass in this one was pruned as occluded
    /// ([`Pruned::occluded`]): hidden at every pixel centre of `region`,
    /// so a renderer may leave them out of this pass altogether.
    pub occluded_mirrors: Vec<usize>,
    /// The portals whose candidate pass in this one was pruned as occluded.
    pub occluded_portals: Vec<usize>,
}

impl Pass {
    /// The number of surfaces (`path.len()`): reflections and passages.
    pub fn depth(&self) -> usize {
        self.path.len()
    }

    /// The last surface of the path; `None` for the camera.
    pub fn surface(&self) -> Option<Surface> {
        self.path.last().copied()
    }

    /// The last surface of the path when it is a mirror.
    pub fn mirror(&self) -> Option<usize> {
        self.surface().and_then(Surface::mirror)
    }

    /// The last surface of the path when it is a portal (the entry).
    pub fn portal(&self) -> Option<usize> {
        self.surface().and_then(Surface::portal)
    }

    /// The last mirror's plane, where the parent pass draws the mirror:
    /// [`clip_plane`](Self::clip_plane) moved back by
    /// [`magnify`](Self::magnify) (the clip plane itself for a plain
    /// mirror); `None` unless the last surface is a mirror.
    pub fn mirror_plane(&self) -> Option<Plane> {
        mirror_plane(self.mirror(), self.clip_plane, self.magnify)
    }
}

/// The own plane of the last mirror `mirror` of a pass (`None` when the
/// last surface is no mirror): `clip_plane` moved back by `magnify`.
fn mirror_plane(mirror: Option<usize>, clip_plane: Option<Plane>, magnify: f32) -> Option<Plane> {
    mirror?;
    let plane = clip_plane?;
    Some(if magnify == 0.0 {
        plane
    } else {
        crate::offset_plane(&plane, -magnify)
    })
}

/// How many candidate passes were pruned, by reason (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Pruned {
    /// Mirror faces away from (or is edge-on to) the parent's virtual eye.
    pub back_facing: usize,
    /// Region empty after clipping to the parent's.
    pub outside_parent: usize,
    /// Fewer pixel centres than the budget.
    pub too_small: usize,
    /// Weight below the budget.
    pub too_dim: usize,
    /// Past the pass budget.
    pub budget: usize,
    /// Window hidden behind occluders ([`plan_with_occluders`]).
    pub occluded: usize,
}

impl Pruned {
    /// The total.
    pub fn total(&self) -> usize {
        self.back_facing
            + self.outside_parent
            + self.too_small
            + self.too_dim
            + self.budget
            + self.occluded
    }
}

impl fmt::Display for Pruned {
    /// Every reason with its count, for a status line:
    ///
    /// ```
    /// use speculum::plan::Pruned;
    /// let p = Pruned { back_facing: 2, too_small: 1, ..Pruned::default() };
    /// assert_eq!(p.to_string(), "2 back-facing, 0 outside the parent, 1 too small, \
    ///                            0 too dim, 0 over budget, 0 occluded");
    /// ```
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} back-facing, {} outside the parent, {} too small, {} too dim, {} over budget, \
             {} occluded",
            self.back_facing,
            self.outside_parent,
            self.too_small,
            self.too_dim,
            self.budget,
            self.occluded
        )
    }
}

/// A plan: the passes, what was pruned, and the stencil bits needed.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    passes: Vec<Pass>,
    pruned: Pruned,
    stencil_bits: u32,
    camera: Camera,
}

impl Plan {
    /// The passes, depth-first, pass 0 the camera.
    pub fn passes(&self) -> &[Pass] {
        &self.passes
    }

    /// Pruned candidates by reason.
    pub fn pruned(&self) -> Pruned {
        self.pruned
    }

    /// Stencil bits the depth-count scheme needs: `ceil(log2(max depth + 1))`.
    pub fn stencil_bits(&self) -> u32 {
        self.stencil_bits
    }

    /// The deepest pass's depth.
    pub fn max_depth(&self) -> usize {
        self.passes.iter().map(Pass::depth).max().unwrap_or(0)
    }

    /// The camera planned for.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The plan's fragment cost against the camera alone: 1 + the pixel
    /// centres of the reflection passes over the viewport's pixels. It is
    /// the ideal frame-time ratio, mirrors to no mirrors, of a renderer whose
    /// cost is the pixels it shades once each.
    ///
    /// ```
    /// use speculum::{DepthRange, look_at, plan, glam::{UVec2, Vec2, Vec3}};
    /// use speculum::plan::{Budgets, Camera, Mirror};
    /// let view = look_at(Vec3::new(0.0, 2.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
    /// let camera = Camera::perspective(view, 1.0, 0.1, 100.0, UVec2::new(64, 48),
    ///                                  DepthRange::ZeroToOne).unwrap();
    /// let floor = Mirror::rectangle(Vec3::ZERO, Vec3::Y, Vec3::NEG_Z, Vec2::splat(3.0),
    ///                               Vec3::splat(0.8)).unwrap();
    /// let p = plan::build(&camera, &[floor], 1, &Budgets::default()).unwrap();
    /// let floor_pixels = p.passes()[1].pixels as f64;
    /// assert_eq!(p.ideal_cost_ratio(), 1.0 + floor_pixels / (64.0 * 48.0));
    /// ```
    pub fn ideal_cost_ratio(&self) -> f64 {
        let reflected: u64 = self.passes.iter().skip(1).map(|p| p.pixels).sum();
        let viewport = self.camera.viewport;
        1.0 + reflected as f64 / (f64::from(viewport.x) * f64::from(viewport.y))
    }
}

/// Why no plan could be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanError {
    /// The plan needs more stencil bits than [`Budgets::stencil_bits`].
    StencilBits {
        /// Bits the plan needs.
        needed: u32,
        /// Bits available.
        available: u32,
    },
    /// A budget is out of range (`max_passes` 0, or `min_weight` not finite).
    InvalidBudget,
    /// The camera has no view volume (its view-projection matrix has no
    /// finite frustum planes).
    InvalidCamera,
    /// A portal leads nowhere, to itself, or to a portal of another size
    /// ([`check_portals`]).
    Portal(PortalError),
    /// A stereo plan's two cameras have viewports of different sizes.
    ViewportsDiffer {
        /// The left camera's viewport.
        left: UVec2,
        /// The right camera's viewport.
        right: UVec2,
    },
    /// A stereo plan's two cameras have different depth conventions.
    DepthRangesDiffer {
        /// The left camera's.
        left: DepthRange,
        /// The right camera's.
        right: DepthRange,
    },
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            PlanError::StencilBits { needed, available } => write!(
                f,
                "the plan needs {needed} stencil bits but {available} are available; \
                 lower max_bounces or max_passes"
            ),
            PlanError::InvalidBudget => {
                write!(f, "max_passes must be at least 1 and min_weight finite")
            }
            PlanError::InvalidCamera => write!(f, "the camera has no view volume"),
            PlanError::Portal(e) => e.fmt(f),
            PlanError::ViewportsDiffer { left, right } => write!(
                f,
                "the two eyes' viewports differ: {}x{} (left) and {}x{} (right); a stereo plan \
                 needs one pixel size",
                left.x, left.y, right.x, right.y
            ),
            PlanError::DepthRangesDiffer { left, right } => write!(
                f,
                "the two eyes' depth ranges differ: {left:?} (left) and {right:?} (right)"
            ),
        }
    }
}

impl core::error::Error for PlanError {}
