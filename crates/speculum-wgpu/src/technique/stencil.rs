//! The stencil technique: the plan's tree drawn depth first into one target,
//! each reflection masked to its mirror by the depth-count stencil scheme.
//!
//! ```text
//! draw(pass P, level L = P.stencil_ref), scissor = P.scissor, stencil EQUAL L:
//!   objects not Outside P.frustum           depth nearer + write, winding flipped by parity
//!   mirrors without a child pass in P       opaque black, both sides (past max_bounces,
//!                                           pruned, or seen from behind); a shiny one
//!                                           shows (1 - mix) * S in front (its reflection
//!                                           is black). P's own mirror and mirrors in its
//!                                           plane are skipped (they lie on P's near plane)
//!   for each child C (mirror m, level L+1), scissor = C.scissor:
//!     mark     m, front faces, stencil EQUAL L -> INCR, depth nearer, no colour or depth write
//!     open     m at the far depth where stencil = L+1 (P's view: the pixels the mark
//!              covered): far depth and the background colour
//!     inside   draw(C)
//!     close    m where stencil = L+1 -> DECR, depth always (the marked pixels are where m
//!              passed the depth test) + write, colour dst * reflectance; a shiny
//!              mirror: dst * (mix * reflectance) + (1 - mix) * S (blend constant
//!              mix * reflectance, the Surface shader's output added)
//!   a glossy mirror m (its reflection C rendered into a texture before the frame's render
//!   pass, as the texture technique renders it: drawing::GlossyReflections), instead:
//!     m filtered from C's texture (glossy.wgsl), stencil EQUAL L, depth nearer + write
//!   with occlusion queries, the mark counts m's samples; when m passed none when it was
//!   last marked, m is drawn as without a child where stencil = L+1 -> DECR (no open,
//!   inside or close)
//! ```
//!
//! A pixel of the mirror therefore ends as `reflectance * (what C drew)`
//! (`mix * reflectance * (what C drew) + (1 - mix) * S` when shiny), and the
//! mirror's own depth is back for what P draws later. The mirror drawables
//! are uploaded twice: `layout.mirror(m)` in the weight of its reflection
//! (front) and black (back), `layout.black(m)` black on both sides. `S` is the shiny surface
//! shaded like an object with the mirror's normal: its colour, or its
//! texture sampled bilinearly as the tracer does (see `scene.wgsl`).

use speculum::plan::Plan;

use crate::draw::recorder::Recorder;
use crate::draw::state::{DrawState, StencilMode};
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::occlusion::OcclusionQueries;
use crate::prepare::layout::DrawableLayout;
use crate::technique::drawing::{Drawing, PassQueries};
use crate::technique::draws::{
    draw_childless_mirror, draw_closing_mirror, draw_opaque, opaque_state,
};

/// The occlusion queries of `plan`'s frame (paths keyed by `layout`'s
/// planar surfaces), from `results` (the newest
/// results of earlier frames, collected here first) with the marks it
/// records reserved: each pass hidden where its mirror passed no sample
/// when last marked (only passes whose parent draws its content are
/// marked, and none that lies in a glossy mirror's reflection, `glossy`:
/// those are not marked but rendered into textures); nothing hidden and
/// nothing counted when no readback buffer is free.
pub(crate) fn queries(
    ctx: &GpuContext,
    plan: &Plan,
    layout: &DrawableLayout,
    glossy: &[bool],
    results: &mut OcclusionQueries,
) -> Result<PassQueries, GpuError> {
    results.collect(ctx);
    let passes = plan.passes();
    let mut queries = PassQueries {
        hidden: vec![false; passes.len()],
        ..PassQueries::default()
    };
    let mut marks = 0;
    // Whether a pass's content is drawn; passes are numbered depth first,
    // so a parent comes before its children.
    let mut content = vec![false; passes.len()];
    for (i, pass) in passes.iter().enumerate() {
        let Some(parent) = pass.parent else {
            content[i] = true;
            continue;
        };
        if !content[parent] || glossy.get(i).copied().unwrap_or(false) {
            continue;
        }
        marks += 1;
        // Keyed by the path's planar surfaces, as the marks are.
        queries.hidden[i] = results.hidden(&layout.path(&pass.path));
        content[i] = !queries.hidden[i];
    }
    let free = results.reserve(ctx, marks)?;
    if !free {
        // No readback buffer free (frames not yet submitted or still on
        // the GPU): nothing counts this frame, so nothing is skipped on
        // results that could not be renewed.
        queries.hidden.iter_mut().for_each(|h| *h = false);
    }
    queries.counting = free;
    Ok(queries)
}

/// Records the whole plan (pass 0 and, recursively, its children).
pub(crate) fn record(drawing: &Drawing<'_>, rec: &mut Recorder<'_>) -> Result<(), GpuError> {
    draw_pass(drawing, rec, 0, 0)
}

/// Draws pass `id` and its subtree with stencil levels `stencil_ref + offset`.
pub(crate) fn draw_pass(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    id: usize,
    offset: u32,
) -> Result<(), GpuError> {
    let passes = drawing.plan.passes();
    let pass = &passes[id];
    let level = pass.stencil_ref + offset;
    rec.use_pass(id)?;
    if !rec.set_scissor(drawing.pass_rect(pass)) {
        return Ok(());
    }
    rec.set_stencil_reference(level);
    let opaque = opaque_state(drawing, pass);
    draw_opaque(drawing, rec, pass, &opaque)?;
    for &c in &pass.children {
        let child = &passes[c];
        // Its mirror, or its entry portal: drawn the same way.
        let Some(m) = drawing.surface(child) else {
            continue;
        };
        let rect = drawing.pass_rect(child);
        if !rec.set_scissor(rect) {
            continue;
        }
        rec.set_stencil_reference(level);
        if let Some(reflection) = drawing.glossy_reflection(c) {
            // Its reflection is in a texture: drawn as the parent's opaque
            // content is, the stencil kept.
            rec.draw_glossy_mirror(
                drawing.layout.mirror(m),
                &opaque,
                &reflection.binding,
                reflection.prefiltered,
            )?;
            continue;
        }
        let query = drawing
            .queries
            .and_then(|q| q.begin(&drawing.layout.path(&child.path)));
        if let Some(q) = query {
            rec.begin_occlusion_query(q);
        }
        let marked = rec.draw_mirror(
            drawing.layout.mirror(m),
            &DrawState {
                depth_write: false,
                stencil: Some(StencilMode::EQUAL_INCREMENT),
                color_write: false,
                ..opaque
            },
        );
        // Ended before any error goes up: a query left open would fail the
        // whole encoder.
        if query.is_some() {
            rec.end_occlusion_query();
        }
        marked?;
        rec.set_stencil_reference(child.stencil_ref + offset);
        // The pixels at L+1 are those where m passed the depth test when
        // marked: the closing draw covers them whatever C leaves in the
        // depth buffer (the same pixels as a reset to far and a
        // nearer-or-equal test), and takes the stencil back to L.
        let close = DrawState {
            depth_compare: wgpu::CompareFunction::Always,
            stencil: Some(StencilMode::EQUAL_DECREMENT),
            ..opaque
        };
        if drawing.queries.is_some_and(|q| q.hidden[c]) {
            // No sample of m passed when it was last marked: m is drawn as
            // a mirror without a child over what the mark covered now
            // (nothing, while it stays hidden).
            draw_childless_mirror(drawing, rec, m, &close)?;
            continue;
        }
        rec.fill_mirror(
            drawing.layout.mirror(m),
            drawing.depth,
            Some(StencilMode::EQUAL),
        )?;
        draw_pass(drawing, rec, c, offset)?;
        rec.use_pass(id)?;
        rec.set_scissor(rect);
        rec.set_stencil_reference(child.stencil_ref + offset);
        draw_closing_mirror(drawing, rec, m, &close)?;
    }
    Ok(())
}
