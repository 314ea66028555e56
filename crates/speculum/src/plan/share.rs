//! A pass split by what depends on the camera: [`EyeView`], one eye's
//! fields, and [`PassCommon`], the fields every eye shares.
//!
//! ```text
//! EyeView      eye, view, projection, region, pixels, scissor, frustum
//! PassCommon   id, parent, children, path, mirror_path, clip_plane, magnify,
//!              flips_winding, stencil_ref, weight, occluded_mirrors, occluded_portals
//! Pass         a PassCommon with one EyeView (a mono plan's pass)
//! StereoPass   a PassCommon with an Option<EyeView> per eye
//! ```
//!
//! The planner builds mono and stereo plans with the same code, so an
//! eye's fields are computed by the same operations in both.

use alloc::vec::Vec;

use crate::glam::{Mat4, Vec2, Vec3};

use super::{Pass, Surface, mirror_plane};
use crate::{Plane, PortalFrustum, ScissorRect};

/// One eye's view of a pass: its camera through the pass's path, and the
/// pixels it may colour in that eye's image. Each field means what the
/// [`Pass`] field of the same name means, for that eye's camera.
#[derive(Clone, Debug, PartialEq)]
pub struct EyeView {
    /// The virtual eye in world space.
    pub eye: Vec3,
    /// World to the pass's view space: the eye's view times the path's
    /// reflections and portal motions.
    pub view: Mat4,
    /// The eye's projection with its near plane on the pass's clip plane
    /// (oblique); the eye's own projection for pass 0.
    pub projection: Mat4,
    /// The pixels this pass may colour in this eye's image: a convex
    /// polygon in pixel coordinates (top-left origin).
    pub region: Vec<Vec2>,
    /// Pixel centres inside `region`.
    pub pixels: u64,
    /// The conservative pixel rectangle around `region`.
    pub scissor: ScissorRect,
    /// World-space volume whose objects can appear in this eye's pass.
    pub frustum: PortalFrustum,
}

/// The fields of a pass that do not depend on the eye. Each means what
/// the [`Pass`] field of the same name means.
#[derive(Clone, Debug, PartialEq)]
pub struct PassCommon {
    /// Index in the plan's passes (depth-first, parents first).
    pub id: usize,
    /// The pass this one is seen in; `None` for pass 0, the cameras.
    pub parent: Option<usize>,
    /// The passes seen in this one, by surface.
    pub children: Vec<usize>,
    /// The surfaces from the camera outwards.
    pub path: Vec<Surface>,
    /// The mirror indices of [`path`](Self::path), in order.
    pub mirror_path: Vec<usize>,
    /// The plane the pass clips at, kept side positive (see [`Pass::clip_plane`]).
    pub clip_plane: Option<Plane>,
    /// The last mirror's magnification offset (see [`Pass::magnify`]).
    pub magnify: f32,
    /// Whether front faces wind the other way (an odd number of mirrors on the path).
    pub flips_winding: bool,
    /// Stencil value of the pass's pixels in the depth-count scheme (its depth).
    pub stencil_ref: u32,
    /// Product of the reflectances and transmittances along the path.
    pub weight: Vec3,
    /// The mirrors whose candidate pass in this one was pruned as occluded.
    pub occluded_mirrors: Vec<usize>,
    /// The portals whose candidate pass in this one was pruned as occluded.
    pub occluded_portals: Vec<usize>,
}

impl PassCommon {
    /// The number of surfaces (`path.len()`): reflections and passages.
    pub fn depth(&self) -> usize {
        self.path.len()
    }

    /// The last surface of the path; `None` for the cameras
    /// (`surface().and_then(Surface::mirror)` for its mirror).
    pub fn surface(&self) -> Option<Surface> {
        self.path.last().copied()
    }

    /// The last mirror's own plane, where the parent pass draws it (see
    /// [`Pass::mirror_plane`]); `None` unless the last surface is a mirror.
    pub fn mirror_plane(&self) -> Option<Plane> {
        mirror_plane(
            self.surface().and_then(Surface::mirror),
            self.clip_plane,
            self.magnify,
        )
    }

    /// The mono pass of one eye: these fields with that eye's.
    pub(crate) fn with_eye(self, eye: EyeView) -> Pass {
        Pass {
            id: self.id,
            parent: self.parent,
            children: self.children,
            path: self.path,
            mirror_path: self.mirror_path,
            eye: eye.eye,
            view: eye.view,
            projection: eye.projection,
            clip_plane: self.clip_plane,
            magnify: self.magnify,
            flips_winding: self.flips_winding,
            region: eye.region,
            pixels: eye.pixels,
            scissor: eye.scissor,
            stencil_ref: self.stencil_ref,
            weight: self.weight,
            frustum: eye.frustum,
            occluded_mirrors: self.occluded_mirrors,
            occluded_portals: self.occluded_portals,
        }
    }
}
