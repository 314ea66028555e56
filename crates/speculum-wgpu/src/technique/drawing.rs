//! What a technique draws from: a [`Drawing`], one plan with its drawables
//! and settings, and the questions every technique asks of it (a pass's
//! rectangle, the objects it sees, the mirrors it draws black).
//!
//! (Not called a frame: [`crate::frame`] is the orchestration that checks,
//! plans, prepares the technique's inputs and records; a `Drawing` is the
//! part of that a technique sees, and the same for every technique.)
//!
//! ```text
//! pass_rect(P)         P's scissor, or the whole image without scissoring; in a multiview
//!                      drawing the smallest rectangle holding both eyes' scissors of P
//! focal_px()           the frame's focal length in pixels (what the spheres' levels of detail
//!                      are chosen for)
//! seen(B, P)           how bounds B lie in P's portal frustum; in a multiview drawing Outside
//!                      only where Outside both eyes' frusta, Inside only where Inside both
//! visible_objects(P)   objects not Outside P (seen), all without culling
//! queries              with occlusion queries: each pass's query and whether it is hidden
//! glossy_reflection(C) outside the texture technique: the reflection of C's glossy mirror,
//!                      rendered into a texture before the frame's render pass
//! surface(P)           the planar surface P is seen through (the one its parent draws): its
//!                      mirror, or its entry portal (DrawableLayout::surface)
//! black_mirrors(P)     planar surfaces P draws opaque black: not its own mirror, not the
//!                      exit portal it looks out of, not in its plane, without a child pass
//!                      in P, not pruned as occluded in P (hidden at every pixel centre),
//!                      not Outside P's frustum
//! ```
//!
//! A portal is drawn as a mirror is: its entry rectangle marks, fills and
//! closes over its child pass with the child's own matrices, weighted by
//! its transmittance; without a child (at the bounce limit, pruned, or seen
//! from behind) it is black, as the tracer's pixel there.
//!
//! A multiview drawing ([`Drawing::right_eye`]) walks the left eye's plan
//! and draws each pass for both eyes at once, the right eye with its own
//! pass blocks: the two plans have the same passes (ids, tree, stencil
//! references, windings, occluded surfaces: `frame::stereo` checks), so
//! only what a pass's rectangle and frustum decide differs between the
//! eyes, and both are taken over both eyes here. The levels of detail of
//! the spheres are chosen from the left eye's pass eyes, where
//! `frame::stereo` has checked the right eye's choose the same.

use std::cell::RefCell;

use speculum::glam::UVec2;
use speculum::plan::{Pass, Plan, Surface};
use speculum::{Containment, ScissorRect};

use crate::gpu::formats::DepthOrder;
use crate::options::{GlossyFilter, Overlay};
use crate::prepare::bounds::Bounds;
use crate::prepare::drawables::SceneDrawables;
use crate::prepare::layout::DrawableLayout;

/// Everything a technique needs to draw one plan.
#[derive(Clone, Copy)]
pub(crate) struct Drawing<'a> {
    pub(crate) plan: &'a Plan,
    pub(crate) drawables: &'a SceneDrawables,
    pub(crate) layout: DrawableLayout,
    pub(crate) depth: DepthOrder,
    pub(crate) clip_distances: bool,
    /// Whether the prepared ray-cast surfaces are drawn (sphere mirrors and
    /// water ray cast, not drawn by virtual vertices).
    pub(crate) ray_cast: bool,
    pub(crate) cull: bool,
    pub(crate) scissor: bool,
    pub(crate) width: u32,
    pub(crate) height: u32,
    /// The frame's occlusion queries, when on (stencil technique only).
    pub(crate) queries: Option<&'a PassQueries>,
    /// The frame's debug overlay.
    pub(crate) overlay: Overlay,
    /// How glossy mirrors are filtered.
    pub(crate) glossy: GlossyFilter,
    /// Which passes lie in a glossy mirror's reflection, by pass id
    /// (`technique::glossy::reflected`).
    pub(crate) in_glossy: &'a [bool],
    /// Outside the texture technique, the reflections of the glossy
    /// mirrors whose parents the technique draws.
    pub(crate) glossy_reflections: Option<&'a GlossyReflections>,
    /// In a multiview drawing, the right eye's plan, whose passes are
    /// `plan`'s (the left eye's) pass for pass; `None` drawing one view.
    pub(crate) right_eye: Option<&'a Plan>,
}

/// The glossy mirrors' reflections a technique other than the texture
/// technique draws with, by pass id: each rendered with its subtree into a
/// texture before the technique's render pass, as the texture technique
/// renders it (`technique::texture::record_glossy`), because the filter
/// reads the reflection around each pixel, beyond the mirror's outline,
/// where a reflection drawn in place through the stencil has the parent's
/// pixels. The technique draws such a mirror in its parent's pass as the
/// texture technique does, with the bind group here, and none of its
/// subtree.
#[derive(Debug, Default)]
pub(crate) struct GlossyReflections {
    pub(crate) by_pass: Vec<Option<GlossyReflection>>,
}

/// A glossy mirror's reflection as its parent draws it: the bind group of
/// [`crate::low_level::ShaderKind::GlossyMirror`] and whether its taps are
/// prefiltered (read from the reflection's pyramid:
/// [`crate::low_level::ShaderKind::GlossyPrefiltered`]).
#[derive(Debug, Clone)]
pub(crate) struct GlossyReflection {
    pub(crate) binding: wgpu::BindGroup,
    pub(crate) prefiltered: bool,
}

/// A frame's occlusion queries ([`crate::RenderOptions::occlusion_queries`]),
/// by pass id: whether a pass's mirror passed no sample when it was last
/// marked (the pass then draws only its mirror, as a mirror without a
/// child pass, and none of its content or subtree); and the queries begun,
/// numbered in the order the marks are recorded.
#[derive(Debug, Default)]
pub(crate) struct PassQueries {
    pub(crate) hidden: Vec<bool>,
    /// Whether the render pass has a query set to count into.
    pub(crate) counting: bool,
    /// The path of each query begun (its planar surfaces,
    /// [`DrawableLayout::path`]), in query order.
    pub(crate) begun: RefCell<Vec<Vec<usize>>>,
}

/// The pixel rectangle `pass` draws in: its scissor with `scissor`, else
/// the whole `viewport`.
pub(crate) fn pass_rect(pass: &Pass, scissor: bool, viewport: UVec2) -> ScissorRect {
    if scissor {
        pass.scissor
    } else {
        ScissorRect::full(viewport)
    }
}

/// The focal length in pixels of `plan` drawn `height` pixels high:
/// `height / 2` times its camera projection's `y` scale
/// ([`Drawing::focal_px`]).
pub(crate) fn plan_focal_px(plan: &Plan, height: u32) -> f32 {
    plan.passes().first().map_or(0.0, |camera| {
        camera.projection.y_axis.y * 0.5 * height as f32
    })
}

/// `pass`'s path in messages: its surfaces by the command line's names
/// (`m0 p1`: mirror 0, then portal 1), `camera` for pass 0.
pub(crate) fn path_name(pass: &Pass) -> String {
    if pass.path.is_empty() {
        return "camera".into();
    }
    let names: Vec<String> = pass.path.iter().map(ToString::to_string).collect();
    names.join(" ")
}

/// The surface `pass` is seen through in messages: `mirror i` or `portal i`.
pub(crate) fn surface_name(pass: &Pass) -> String {
    match pass.surface() {
        Some(Surface::Mirror(i)) => format!("mirror {i}"),
        Some(Surface::Portal(i)) => format!("portal {i}"),
        None => "the camera".into(),
    }
}

impl PassQueries {
    /// The query for the mark of `path`'s mirror about to be recorded, or
    /// `None` when the frame counts nothing.
    pub(crate) fn begin(&self, path: &[usize]) -> Option<u32> {
        if !self.counting {
            return None;
        }
        let mut begun = self.begun.borrow_mut();
        begun.push(path.to_vec());
        u32::try_from(begun.len() - 1).ok()
    }

    /// How many passes of `plan` are not drawn ([`PassQueries::skipped_passes`]).
    pub(crate) fn skipped(&self, plan: &Plan) -> usize {
        self.skipped_passes(plan).iter().filter(|&&s| s).count()
    }

    /// Whether each pass of `plan` is not drawn: the hidden ones and their
    /// subtrees.
    pub(crate) fn skipped_passes(&self, plan: &Plan) -> Vec<bool> {
        let passes = plan.passes();
        let mut skipped = vec![false; passes.len()];
        for (i, pass) in passes.iter().enumerate() {
            skipped[i] = self.hidden[i] || pass.parent.is_some_and(|p| skipped[p]);
        }
        skipped
    }
}

impl Drawing<'_> {
    /// The frame's focal length in pixels: `height / 2` times the camera
    /// projection's `y` scale (`1 / tan(fov_y / 2)`; every pass's projection
    /// keeps it, the oblique near plane changes only the depth row).
    pub(crate) fn focal_px(&self) -> f32 {
        plan_focal_px(self.plan, self.height)
    }

    /// The background colour pass `pass` starts from (cleared to, where a
    /// technique clears), under the frame's overlay.
    pub(crate) fn background_of(&self, pass: &Pass) -> [f32; 3] {
        self.overlay
            .apply(pass.id, pass.depth(), self.drawables.background)
    }

    /// The whole image.
    pub(crate) fn full_rect(&self) -> ScissorRect {
        ScissorRect::full(UVec2::new(self.width, self.height))
    }

    /// The pixel rectangle a pass draws in: its scissor, or the whole
    /// image; in a multiview drawing the smallest rectangle holding both
    /// eyes' scissors.
    pub(crate) fn pass_rect(&self, pass: &Pass) -> ScissorRect {
        let viewport = UVec2::new(self.width, self.height);
        let left = pass_rect(pass, self.scissor, viewport);
        match self.right_pass(pass) {
            Some(right) => left.union(&pass_rect(right, self.scissor, viewport)),
            None => left,
        }
    }

    /// The right eye's pass of the left eye's `pass` in a multiview
    /// drawing.
    fn right_pass(&self, pass: &Pass) -> Option<&Pass> {
        self.right_eye?.passes().get(pass.id)
    }

    /// How `bounds` lie in pass `pass`'s portal frustum; in a multiview
    /// drawing over both eyes' frusta: `Outside` only where outside both,
    /// `Inside` only where inside both.
    pub(crate) fn seen(&self, bounds: &Bounds, pass: &Pass) -> Containment {
        let left = bounds.test(&pass.frustum);
        match self
            .right_pass(pass)
            .map(|right| bounds.test(&right.frustum))
        {
            None => left,
            Some(right) if right == left => left,
            Some(_) => Containment::Intersecting,
        }
    }

    /// The objects pass `pass` draws: all of them, or those not outside its
    /// frustum ([`Drawing::seen`]) when culling.
    pub(crate) fn visible_objects<'f>(
        &'f self,
        pass: &'f Pass,
    ) -> impl Iterator<Item = usize> + 'f {
        self.drawables
            .object_bounds
            .iter()
            .enumerate()
            .filter(move |(_, b)| !self.cull || self.seen(b, pass) != Containment::Outside)
            .map(|(k, _)| k)
    }

    /// The bind group that draws pass `pass`'s glossy mirror from its
    /// reflection's texture ([`GlossyReflections`]), when the technique
    /// draws it that way.
    pub(crate) fn glossy_reflection(&self, pass: usize) -> Option<&GlossyReflection> {
        self.glossy_reflections?.by_pass.get(pass)?.as_ref()
    }

    /// The planar surface (mirror or entry portal, as
    /// [`DrawableLayout::surface`] numbers them) that pass `pass` is seen
    /// through; `None` for the camera.
    pub(crate) fn surface(&self, pass: &Pass) -> Option<usize> {
        pass.surface().map(|s| self.layout.surface(s))
    }

    /// The planar surfaces pass `pass` draws opaque black: not its own
    /// mirror, not the exit portal it looks out of, not in its plane,
    /// without a child pass, and (when culling) not outside its frustum.
    pub(crate) fn black_mirrors<'f>(&'f self, pass: &'f Pass) -> impl Iterator<Item = usize> + 'f {
        let passes = self.plan.passes();
        let d = self.drawables;
        let exit = pass
            .portal()
            .and_then(|p| d.portal_exits.get(p))
            .map(|&to| self.layout.surface(Surface::Portal(to)));
        (0..d.mirrors.len()).filter(move |&m| {
            // A surface pruned as occluded in this pass shows no pixel
            // centre of it: drawing it black would change nothing.
            if pass.mirror() == Some(m)
                || exit == Some(m)
                || pass
                    .children
                    .iter()
                    .any(|&c| self.surface(&passes[c]) == Some(m))
                || pass.occluded_mirrors.contains(&m)
                || pass
                    .occluded_portals
                    .iter()
                    .any(|&p| self.layout.surface(Surface::Portal(p)) == m)
            {
                return false;
            }
            if pass
                .clip_plane
                .is_some_and(|plane| plane.contains_points(&d.mirrors[m].polygon))
            {
                return false;
            }
            !self.cull || self.seen(&d.mirrors[m].bounds, pass) != Containment::Outside
        })
    }
}
