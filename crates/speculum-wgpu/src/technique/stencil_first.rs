//! The stencil-first variant of the stencil technique: pass 0 drawn first,
//! then every first-level mirror marked in the stencil with its own
//! reference, then each first-level reflection with the stencil test on for
//! the whole reflected scene.
//!
//! ```text
//! pass 0, no stencil test:  objects, black mirrors, glossy first-level mirrors (filtered
//!                           from their reflections' textures: drawing::GlossyReflections)
//! mark:   each first-level mirror m_k: stencil REPLACE base_k, depth nearer + write,
//!         no colour (nearer mirrors win where they overlap)
//! each first-level pass C_k, stencil test on for the whole pass, scissor C_k.scissor:
//!   open    full screen where stencil = base_k: far depth, background
//!   inside  draw(C_k) with the depth-count scheme offset by base_k - 1
//!   close   m_k where stencil = base_k, depth always: colour dst * reflectance
//!           (dst * mix * reflectance + (1 - mix) * S when shiny)
//! ```

use speculum::plan::Plan;

use crate::draw::recorder::Recorder;
use crate::draw::state::{DrawState, StencilMode};
use crate::error::GpuError;
use crate::technique::drawing::Drawing;
use crate::technique::draws::{draw_closing_mirror, draw_opaque, opaque_state};
use crate::technique::stencil::draw_pass;

/// The stencil-first variant's reference bases for `plan`: first-level pass `k` (in
/// pass 0's child order) and its subtree use the values
/// `base_k ..= base_k + max_depth - 1`, `base_k = 1 + k * max_depth`, so
/// every first-level mirror has its own reference and the depth count
/// below it never reaches another's. `Err` when 8 bits do not hold them.
pub(crate) fn first_bases(plan: &Plan) -> Result<Vec<u32>, GpuError> {
    let first = &plan.passes()[0].children;
    let depth = plan.max_depth().max(1) as u64;
    let needed = first.len() as u64 * depth;
    if needed > 255 {
        return Err(GpuError::TechniqueNotApplicable {
            technique: "stencil-first",
            reason: format!(
                "{} first-level mirrors with passes {} reflections deep need {} stencil values \
                 (one range of {} per first-level mirror) and the stencil has 255; use the \
                 stencil technique or fewer bounces",
                first.len(),
                depth,
                needed,
                depth
            ),
        });
    }
    Ok((0..first.len() as u32)
        .map(|k| 1 + k * depth as u32)
        .collect())
}

/// Records the stencil-first variant (after [`first_bases`] passed):
///
/// ```text
/// pass 0, no stencil test:  objects, black mirrors, glossy first-level mirrors (filtered
///                           from their reflections' textures: drawing::GlossyReflections)
/// mark:   each first-level mirror m_k: stencil REPLACE base_k, depth nearer + write,
///         no colour (nearer mirrors win where they overlap)
/// each first-level pass C_k, stencil test on for the whole pass, scissor C_k.scissor:
///   open    full screen where stencil = base_k: far depth, background
///   inside  draw(C_k) with the depth-count scheme offset by base_k - 1
///   close   m_k where stencil = base_k, depth always: colour dst * reflectance
///           (dst * mix * reflectance + (1 - mix) * S when shiny)
/// ```
pub(crate) fn record_first(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    bases: &[u32],
) -> Result<(), GpuError> {
    let passes = drawing.plan.passes();
    let camera = &passes[0];
    rec.use_pass(0)?;
    rec.clear_scissor();
    let free = DrawState {
        stencil: None,
        ..opaque_state(drawing, camera)
    };
    draw_opaque(drawing, rec, camera, &free)?;
    for &c in &camera.children {
        if let (Some(m), Some(reflection)) =
            (drawing.surface(&passes[c]), drawing.glossy_reflection(c))
        {
            rec.draw_glossy_mirror(drawing.layout.mirror(m), &free, reflection)?;
        }
    }
    for (&c, &base) in camera.children.iter().zip(bases) {
        let Some(m) = drawing.surface(&passes[c]) else {
            continue;
        };
        if drawing.glossy_reflection(c).is_some() {
            continue;
        }
        rec.set_stencil_reference(base);
        rec.draw_mirror(
            drawing.layout.mirror(m),
            &DrawState {
                stencil: Some(StencilMode::REPLACE),
                color_write: false,
                ..free
            },
        )?;
    }
    for (&c, &base) in camera.children.iter().zip(bases) {
        let child = &passes[c];
        let Some(m) = drawing.surface(child) else {
            continue;
        };
        if drawing.glossy_reflection(c).is_some() {
            continue;
        }
        let rect = drawing.pass_rect(child);
        if !rec.set_scissor(rect) {
            continue;
        }
        rec.set_stencil_reference(base);
        rec.use_pass(c)?;
        rec.fill_background(drawing.depth, Some(StencilMode::EQUAL))?;
        draw_pass(drawing, rec, c, base - child.stencil_ref)?;
        rec.use_pass(0)?;
        rec.set_scissor(rect);
        rec.set_stencil_reference(base);
        draw_closing_mirror(
            drawing,
            rec,
            m,
            &DrawState {
                depth_compare: wgpu::CompareFunction::Always,
                depth_write: false,
                stencil: Some(StencilMode::EQUAL),
                ..free
            },
        )?;
    }
    Ok(())
}
