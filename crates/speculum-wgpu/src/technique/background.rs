//! The lecture's background-fill technique, for one level of reflections
//! whose mirrors do not overlap on screen (a portal is one level too: its
//! entry rectangle drawn as a mirror, with its pass's matrices).
//!
//! ```text
//! for each first-level pass C (mirror m), inside C.scissor:
//!   1 background colour and far depth; the reflected scene with C's block
//!     (oblique near plane or clip distance, flipped winding), no stencil
//!   2 clear depth; draw m with the camera, colour dst * reflectance, writing its depth
//!     (a shiny mirror: dst * mix * reflectance + (1 - mix) * S)
//! 3 the background: a full-screen triangle at the far depth, depth test nearer-or-equal,
//!   so it fills every pixel except the mirrors (which hold nearer depths)
//! 4 the unreflected scene: objects, and mirrors without a pass in black
//!   ((1 - mix) * S in front for a shiny one)
//! 5 each glossy mirror, filtered from the texture its reflection was rendered into before
//!   the frame's render pass (drawing::GlossyReflections; not drawn in steps 1 and 2), depth
//!   nearer + write; its reflection may hold reflections of its own
//! ```
//!
//! Without a stencil, step 1 of one mirror would overwrite another's result
//! where their rectangles overlap (a glossy mirror may overlap others: it is
//! drawn last, over what the depth test leaves it), and a reflection inside a reflection
//! would need the stencil again: such plans are refused with
//! [`GpuError::TechniqueNotApplicable`]. The reflections are always drawn
//! in their scissor rectangles (the technique needs them), whatever
//! [`crate::RenderOptions::scissor`] says.

use speculum::plan::Plan;

use crate::draw::recorder::Recorder;
use crate::draw::state::{CullMode, DrawState};
use crate::error::GpuError;
use crate::technique::drawing::{Drawing, path_name, surface_name};
use crate::technique::draws::{draw_closing_mirror, draw_opaque, opaque_state};

/// Whether the technique applies to `plan`: `Err` with the reason when it
/// does not. A pass inside a first-level glossy mirror's reflection
/// (its parent `glossy`: rendered into textures) may be deeper than one
/// level.
pub(crate) fn check(plan: &Plan, glossy: &[bool]) -> Result<(), GpuError> {
    let refuse = |reason: String| GpuError::TechniqueNotApplicable {
        technique: "background",
        reason,
    };
    let passes = plan.passes();
    let glossy = |id: usize| glossy.get(id).copied().unwrap_or(false);
    if let Some(deep) = passes
        .iter()
        .find(|p| p.depth() > 1 && !p.parent.is_some_and(glossy))
    {
        // A path of mirrors alone is named by its mirrors, as before
        // portals; one with a portal by its surfaces (`p0 m1`).
        let (steps, path) = if deep.mirror_path.len() == deep.depth() {
            ("reflections", format!("mirror path {:?}", deep.mirror_path))
        } else {
            ("surfaces", format!("path {}", path_name(deep)))
        };
        return Err(refuse(format!(
            "the plan has a pass {} {steps} deep ({path}) and background-fill draws one level; \
             use the stencil or texture technique, or max_bounces 1",
            deep.depth(),
        )));
    }
    // Two glossy mirrors, or a glossy and a sharp one, may overlap: the
    // glossy ones are drawn last, with the depth test.
    if let Some((a, b)) = plan.overlapping_children_among(0, |c| !glossy(c)) {
        let (ra, rb) = (passes[a].scissor, passes[b].scissor);
        let pair = match (passes[a].mirror(), passes[b].mirror()) {
            (Some(ma), Some(mb)) => format!("mirrors {ma} and {mb}"),
            _ => format!(
                "{} and {}",
                surface_name(&passes[a]),
                surface_name(&passes[b])
            ),
        };
        return Err(refuse(format!(
            "{pair} overlap on screen (rectangles {ra:?} and {rb:?}); use the stencil or \
             texture technique"
        )));
    }
    Ok(())
}

/// Records the frame (after [`check`] passed).
pub(crate) fn record(drawing: &Drawing<'_>, rec: &mut Recorder<'_>) -> Result<(), GpuError> {
    let passes = drawing.plan.passes();
    let camera = &passes[0];
    let camera_state = DrawState {
        stencil: None,
        ..opaque_state(drawing, camera)
    };
    for &c in &camera.children {
        let child = &passes[c];
        let Some(m) = drawing.surface(child) else {
            continue;
        };
        if drawing.glossy_reflection(c).is_some() {
            continue;
        }
        if !rec.set_scissor(child.scissor) {
            continue;
        }
        // 1 the reflected scene
        rec.use_pass(c)?;
        rec.fill_background(drawing.depth, None)?;
        let reflected = DrawState {
            stencil: None,
            ..opaque_state(drawing, child)
        };
        draw_opaque(drawing, rec, child, &reflected)?;
        // 2 the mirror, modulating the reflection
        rec.use_pass(0)?;
        rec.reset_depth(drawing.depth, None)?;
        draw_closing_mirror(drawing, rec, m, &camera_state)?;
    }
    rec.use_pass(0)?;
    rec.clear_scissor();
    // 3 the background, wherever no mirror wrote a depth
    rec.draw_full_screen(
        drawing.depth,
        &DrawState {
            cull: CullMode::None,
            depth_compare: drawing.depth.nearer_or_equal(),
            depth_write: false,
            ..camera_state
        },
    )?;
    // 4 the unreflected scene
    draw_opaque(drawing, rec, camera, &camera_state)?;
    // 5 the glossy mirrors
    for &c in &camera.children {
        if let (Some(m), Some(reflection)) =
            (drawing.surface(&passes[c]), drawing.glossy_reflection(c))
        {
            rec.draw_glossy_mirror(
                drawing.layout.mirror(m),
                &camera_state,
                &reflection.binding,
                reflection.prefiltered,
            )?;
        }
    }
    Ok(())
}
