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
/// `base_k ..= base_k + max_depth - 1`, `base_k = 1 + k' * max_depth` (`k'`
/// counting the sharp first-level passes only), so every first-level mirror
/// has its own reference and the depth count below it never reaches
/// another's. A glossy first-level mirror (`glossy`: the passes in a glossy
/// mirror's reflection, rendered into textures) takes no stencil value and
/// its subtree does not count in `max_depth`; its base is 0, unused. `Err`
/// when 8 bits do not hold them.
pub(crate) fn first_bases(plan: &Plan, glossy: &[bool]) -> Result<Vec<u32>, GpuError> {
    let glossy = |id: usize| glossy.get(id).copied().unwrap_or(false);
    let passes = plan.passes();
    let first = &passes[0].children;
    let depth = passes
        .iter()
        .filter(|p| !glossy(p.id))
        .map(|p| p.depth())
        .max()
        .unwrap_or(0)
        .max(1) as u64;
    let sharp = first.iter().filter(|&&c| !glossy(c)).count() as u64;
    let needed = sharp * depth;
    if needed > 255 {
        return Err(GpuError::TechniqueNotApplicable {
            technique: "stencil-first",
            reason: format!(
                "{sharp} first-level mirrors with passes {depth} reflections deep need {needed} \
                 stencil values (one range of {depth} per first-level mirror) and the stencil \
                 has 255; use the stencil technique or fewer bounces",
            ),
        });
    }
    let mut k = 0;
    Ok(first
        .iter()
        .map(|&c| {
            if glossy(c) {
                return 0;
            }
            k += 1;
            1 + (k - 1) * depth as u32
        })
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
            rec.draw_glossy_mirror(
                drawing.layout.mirror(m),
                &free,
                &reflection.binding,
                reflection.prefiltered,
            )?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use speculum::glam::{UVec2, Vec3};
    use speculum::plan::{Budgets, Camera, Mirror, build};
    use speculum::{DepthRange, look_at, perspective};

    /// Two facing wall mirrors at z = -2 and z = 2 seen from between them,
    /// and a third beside the first: passes 3 reflections deep.
    fn plan() -> Plan {
        let view = look_at(Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.0, 0.0, -1.0), Vec3::Y).unwrap();
        let proj = perspective(1.4, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
        let camera = Camera::new(view, proj, UVec2::new(64, 64), DepthRange::ZeroToOne).unwrap();
        let wall = |x0: f32, x1: f32, z: f32| {
            let (a, b) = if z < 0.0 { (x0, x1) } else { (x1, x0) };
            Mirror::new(
                vec![
                    Vec3::new(a, -1.0, z),
                    Vec3::new(b, -1.0, z),
                    Vec3::new(b, 1.0, z),
                    Vec3::new(a, 1.0, z),
                ],
                Vec3::splat(0.9),
            )
            .unwrap()
        };
        let mirrors = [
            wall(-1.0, 0.0, -2.0),
            wall(0.2, 1.2, -2.0),
            wall(-1.0, 1.0, 2.0),
        ];
        build(&camera, &mirrors, 3, &Budgets::default()).unwrap()
    }

    #[test]
    fn a_glossy_first_level_mirror_takes_no_stencil_range() {
        let plan = plan();
        let passes = plan.passes();
        let first = passes[0].children.clone();
        assert_eq!(first.len(), 2, "the two mirrors in front");
        assert!(plan.max_depth() >= 2);
        let none = vec![false; passes.len()];
        let depth = plan.max_depth() as u32;
        assert_eq!(first_bases(&plan, &none).unwrap(), vec![1, 1 + depth]);
        // The first mirror glossy: its subtree lies in its reflection.
        let mut glossy = none.clone();
        for p in passes {
            glossy[p.id] = p.path.first() == passes[first[0]].path.first();
        }
        // Its base unused; the second mirror's range starts at 1.
        assert_eq!(first_bases(&plan, &glossy).unwrap(), vec![0, 1]);
    }
}
