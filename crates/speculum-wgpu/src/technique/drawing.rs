//! What a technique draws from: a [`Drawing`], one plan with its drawables
//! and settings, and the questions every technique asks of it (a pass's
//! rectangle, the objects it sees, the mirrors it draws black).
//!
//! (Not called a frame: [`crate::frame`] is the orchestration that checks,
//! plans, prepares the technique's inputs and records; a `Drawing` is the
//! part of that a technique sees, and the same for every technique.)
//!
//! ```text
//! pass_rect(P)         P's scissor, or the whole image without scissoring
//! visible_objects(P)   objects not Outside P's portal frustum (all without culling)
//! queries              with occlusion queries: each pass's query and whether it is hidden
//! black_mirrors(P)     mirrors P draws opaque black: not its own mirror, not in its plane,
//!                      without a child pass in P, not pruned as occluded in P (hidden at
//!                      every pixel centre), not Outside P's frustum
//! ```

use std::cell::RefCell;

use speculum::glam::UVec2;
use speculum::plan::{Pass, Plan};
use speculum::{Containment, ScissorRect};

use crate::gpu::formats::DepthOrder;
use crate::options::Overlay;
use crate::prepare::drawables::SceneDrawables;
use crate::prepare::layout::DrawableLayout;

/// Everything a technique needs to draw one plan.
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
    /// The mirror path of each query begun, in query order.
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

    /// The passes of `plan` not drawn: the hidden ones and their subtrees.
    pub(crate) fn skipped(&self, plan: &Plan) -> usize {
        let passes = plan.passes();
        let mut skipped = vec![false; passes.len()];
        for (i, pass) in passes.iter().enumerate() {
            skipped[i] = self.hidden[i] || pass.parent.is_some_and(|p| skipped[p]);
        }
        skipped.iter().filter(|&&s| s).count()
    }
}

impl Drawing<'_> {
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

    /// The pixel rectangle a pass draws in: its scissor, or the whole image.
    pub(crate) fn pass_rect(&self, pass: &Pass) -> ScissorRect {
        pass_rect(pass, self.scissor, UVec2::new(self.width, self.height))
    }

    /// The objects pass `pass` draws: all of them, or those not outside its
    /// frustum when culling.
    pub(crate) fn visible_objects<'f>(
        &'f self,
        pass: &'f Pass,
    ) -> impl Iterator<Item = usize> + 'f {
        self.drawables
            .object_bounds
            .iter()
            .enumerate()
            .filter(move |(_, b)| !self.cull || b.test(&pass.frustum) != Containment::Outside)
            .map(|(k, _)| k)
    }

    /// The mirrors pass `pass` draws opaque black: not its own, not in its
    /// plane, without a child pass, and (when culling) not outside its
    /// frustum.
    pub(crate) fn black_mirrors<'f>(&'f self, pass: &'f Pass) -> impl Iterator<Item = usize> + 'f {
        let passes = self.plan.passes();
        let d = self.drawables;
        (0..d.mirrors.len()).filter(move |&m| {
            // A mirror pruned as occluded in this pass shows no pixel
            // centre of it: drawing it black would change nothing.
            if pass.mirror() == Some(m)
                || pass.children.iter().any(|&c| passes[c].mirror() == Some(m))
                || pass.occluded_mirrors.contains(&m)
            {
                return false;
            }
            if pass
                .clip_plane
                .is_some_and(|plane| plane.contains_points(&d.mirrors[m].polygon))
            {
                return false;
            }
            !self.cull || d.mirrors[m].bounds.test(&pass.frustum) != Containment::Outside
        })
    }
}
