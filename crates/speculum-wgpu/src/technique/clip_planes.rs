//! The clip-plane technique: no stencil. Each reflection pass is clipped by
//! hardware clip distances to the cone from its virtual eye through the
//! part of its mirror its parent sees, closed by the mirror plane (the
//! core's [`speculum::plan_clip_planes`]); a pass's geometry therefore
//! lands only on its window's pixels, and the passes are composed deepest
//! first, each parent drawing its mirrors over its children's images with a
//! multiplicative blend.
//!
//! ```text
//! pass blocks: the pass's view, the camera's projection, its clip planes S(P)
//!
//! frame:   clear to background; compose(0)
//! compose(P), scissor P.scissor (the whole image for pass 0):
//!   for each child C (mirror m):
//!     window   m with P's block, S(P), in the background colour, no depth test or write:
//!              C's window starts as C's background
//!     compose(C)                    C's window now holds C's image, unmodulated
//!   reset    far depth over P.scissor (no colour)
//!   mirrors  each child's m with P's block: depth nearer + write, colour dst * reflectance
//!            (shiny: dst * mix * reflectance + (1 - mix) * S)
//!   scene    P's objects and its mirrors without a pass (black; (1 - mix) * S in front
//!            for a shiny one), depth nearer + write
//! ```
//!
//! Why it equals the stencil technique away from edges: at a pixel of C's
//! window, P's draws that follow the composition of C see C's image there
//! as the colour and the far depth; where `m` is P's nearest surface the
//! pixel keeps `reflectance * image(C)` (the mirror's draw), where one of
//! P's objects is nearer it replaces it, exactly as the stencil's close
//! step and P's later draws. Nothing of C reaches a pixel outside its
//! window (the clip planes), and the depth reset of a pass touches only
//! depth, which no earlier-finished pass needs again.
//!
//! What it cannot do, refused with [`GpuError`]:
//!
//! - an adapter without `CLIP_DISTANCES` ([`GpuError::MissingFeature`]);
//! - a pass whose window needs more than [`speculum::MAX_CLIP_DISTANCES`]
//!   (8) planes: a window of more than 7 edges. A mirror of `k <= 7`
//!   vertices seen whole needs `k + 1` at any depth; a parent's window that
//!   cuts a child's mirror adds up to one edge per parent plane, so deep
//!   passes through partly visible mirrors are the ones refused
//!   ([`GpuError::TechniqueNotApplicable`]);
//! - two children of one pass whose screen regions share a pixel centre:
//!   without a stencil the second child's image would overwrite the
//!   first's in the overlap before the mirrors are composed
//!   ([`GpuError::TechniqueNotApplicable`]).

use speculum::glam::Vec4;
use speculum::plan::{Plan, clip_convex, pixel_centers_covered};

use crate::draw::recorder::Recorder;
use crate::draw::state::{BlendMode, CullMode, DrawState};
use crate::error::GpuError;
use crate::technique::draws::{draw_closing_mirror, draw_opaque};
use crate::technique::frame::Frame;

/// The technique's name in messages.
const NAME: &str = "clip-planes";

/// The clip planes of every pass of `plan`, or why the technique does not
/// apply (see the module docs). `None` for a pass with an empty window.
pub(crate) fn plane_sets(
    plan: &Plan,
    mirrors: &[&[speculum::glam::Vec3]],
) -> Result<Vec<Option<Vec<Vec4>>>, GpuError> {
    let refuse = |reason: String| GpuError::TechniqueNotApplicable {
        technique: NAME,
        reason,
    };
    let sets = speculum::plan_clip_planes(plan, mirrors);
    let passes = plan.passes();
    for (pass, set) in passes.iter().zip(&sets) {
        if let Some(set) = set
            && set.len() > speculum::MAX_CLIP_DISTANCES
        {
            return Err(refuse(format!(
                "pass {} (mirror path {:?}) sees its mirror through a window of {} edges and \
                 needs {} clip planes; the hardware has {} (a window of at most {} edges); \
                 use the stencil technique or fewer bounces",
                pass.id,
                pass.mirror_path,
                set.len() - 1,
                set.len(),
                speculum::MAX_CLIP_DISTANCES,
                speculum::MAX_CLIP_DISTANCES - 1
            )));
        }
    }
    for pass in passes {
        for (i, &a) in pass.children.iter().enumerate() {
            for &b in &pass.children[i + 1..] {
                let overlap = clip_convex(&passes[a].region, &passes[b].region);
                if overlap.len() >= 3 && pixel_centers_covered(&overlap, 1) > 0 {
                    return Err(refuse(format!(
                        "mirror paths {:?} and {:?} overlap on screen inside pass {} and \
                         the clip-plane technique has no stencil to keep them apart; use the \
                         stencil or texture technique",
                        passes[a].mirror_path, passes[b].mirror_path, pass.id
                    )));
                }
            }
        }
    }
    Ok(sets)
}

/// Records the frame (after [`plane_sets`] passed); `sets` are its result.
pub(crate) fn record(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    sets: &[Option<Vec<Vec4>>],
) -> Result<(), GpuError> {
    compose(frame, rec, sets, 0)
}

/// The fixed-function state of pass `id`'s draws: clipped, no stencil.
fn state(frame: &Frame<'_>, id: usize) -> DrawState {
    let pass = &frame.plan.passes()[id];
    DrawState {
        cull: CullMode::Back,
        flip_winding: pass.flips_winding,
        depth_compare: frame.depth.nearer(),
        depth_write: true,
        stencil: None,
        color_write: true,
        blend: BlendMode::Replace,
        clip_distance: true,
    }
}

fn compose(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    sets: &[Option<Vec<Vec4>>],
    id: usize,
) -> Result<(), GpuError> {
    let passes = frame.plan.passes();
    let pass = &passes[id];
    let rect = if id == 0 {
        frame.full_rect()
    } else {
        frame.pass_rect(pass)
    };
    let opaque = state(frame, id);
    let children: Vec<(usize, usize)> = pass
        .children
        .iter()
        .filter(|&&c| sets[c].is_some())
        .filter_map(|&c| passes[c].mirror().map(|m| (c, m)))
        .collect();
    for &(c, m) in &children {
        if !rec.set_scissor(frame.pass_rect(&passes[c])) {
            continue;
        }
        rec.use_pass(id)?;
        rec.draw_mirror(
            frame.layout.window(m),
            &DrawState {
                depth_compare: wgpu::CompareFunction::Always,
                depth_write: false,
                ..opaque
            },
        )?;
        compose(frame, rec, sets, c)?;
    }
    if !rec.set_scissor(rect) {
        return Ok(());
    }
    rec.use_pass(id)?;
    rec.reset_depth(frame.depth, None)?;
    for &(_, m) in &children {
        draw_closing_mirror(frame, rec, m, &opaque)?;
    }
    draw_opaque(frame, rec, pass, &opaque)?;
    Ok(())
}
