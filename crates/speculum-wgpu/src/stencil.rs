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
//!     open     full screen where stencil = L+1: far depth and the background colour
//!     inside   draw(C)
//!     close    far depth where stencil = L+1; m again where stencil = L+1 -> DECR,
//!              depth nearer-or-equal + write, colour dst * reflectance; a shiny
//!              mirror: dst * (mix * reflectance) + (1 - mix) * S (blend constant
//!              mix * reflectance, the Surface shader's output added)
//! ```
//!
//! A pixel of the mirror therefore ends as `reflectance * (what C drew)`
//! (`mix * reflectance * (what C drew) + (1 - mix) * S` when shiny), and the
//! mirror's own depth is back for what P draws later. The mirror drawables
//! are uploaded twice: `m` in the weight of its reflection (front) and black
//! (back), `mirror_count + m` black on both sides. `S` is the shiny surface
//! shaded like an object with the mirror's normal: its colour, or its
//! texture sampled bilinearly as the tracer does (see `scene.wgsl`).

use speculum::Containment;
use speculum::plan::Pass;

use crate::error::GpuError;
use crate::pipeline::{BlendMode, CullMode, DrawState, ShaderKind, StencilMode};
use crate::recorder::{PixelRect, Recorder};
use crate::render::Frame;
use crate::scene_adapter::Bounds;

/// The pixel rectangle a pass draws in: its scissor, or the whole image.
pub(crate) fn pass_rect(frame: &Frame<'_>, pass: &Pass) -> PixelRect {
    if frame.scissor {
        PixelRect {
            x: pass.scissor.x,
            y: pass.scissor.y,
            width: pass.scissor.width,
            height: pass.scissor.height,
        }
    } else {
        PixelRect {
            x: 0,
            y: 0,
            width: frame.width,
            height: frame.height,
        }
    }
}

/// The objects pass `pass` draws: all of them, or those not outside its
/// frustum when culling.
pub(crate) fn visible_objects<'f>(
    frame: &'f Frame<'_>,
    pass: &'f Pass,
) -> impl Iterator<Item = usize> + 'f {
    frame
        .drawables
        .object_bounds
        .iter()
        .enumerate()
        .filter(move |(_, b)| !frame.cull || b.test(&pass.frustum) != Containment::Outside)
        .map(|(k, _)| k)
}

/// The mirrors pass `pass` draws opaque black: not its own, not in its
/// plane, without a child pass, and (when culling) not outside its frustum.
pub(crate) fn black_mirrors<'f>(
    frame: &'f Frame<'_>,
    pass: &'f Pass,
) -> impl Iterator<Item = usize> + 'f {
    let passes = frame.plan.passes();
    let d = frame.drawables;
    (0..d.mirrors.len()).filter(move |&m| {
        if pass.mirror() == Some(m) || pass.children.iter().any(|&c| passes[c].mirror() == Some(m))
        {
            return false;
        }
        if let Some(plane) = pass.clip_plane {
            let scale = d.mirrors[m].mesh.vertices().iter().fold(1.0f32, |s, v| {
                s.max(v.position.iter().fold(0.0f32, |a, c| a.max(c.abs())))
            });
            let coplanar = d.mirrors[m].mesh.vertices().iter().all(|v| {
                plane
                    .signed_distance(speculum::glam::Vec3::from_array(v.position))
                    .abs()
                    <= 1e-5 * scale
            });
            if coplanar {
                return false;
            }
        }
        !frame.cull || d.mirror_bounds[m].test(&pass.frustum) != Containment::Outside
    })
}

/// Draws mirror `m`, which has no child pass, with `state`: black, or for
/// a shiny mirror `(1 - mix) * S` in front and black behind (the tracer's
/// pixel past `max_bounces`, where the reflection is black).
pub(crate) fn draw_childless_mirror(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    m: usize,
    state: &DrawState,
) -> Result<(), GpuError> {
    if frame.drawables.mirror_surfaces[m].is_some() {
        rec.draw_mirror_surface(m, state)
    } else {
        rec.draw_mirror(frame.drawables.mirrors.len() + m, state)
    }
}

/// Draws mirror `m` over its reflection (the target's colour) with `state`
/// (its blend replaced): `dst * reflectance`, or for a shiny mirror
/// `dst * (mix * reflectance) + (1 - mix) * S`.
pub(crate) fn draw_closing_mirror(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    m: usize,
    state: &DrawState,
) -> Result<(), GpuError> {
    if frame.drawables.mirror_surfaces[m].is_some() {
        rec.set_blend_constant(frame.drawables.mirrors[m].color);
        rec.draw_mirror_surface(
            m,
            &DrawState {
                blend: BlendMode::ModulateConstantAdd,
                ..*state
            },
        )
    } else {
        rec.draw_mirror(
            m,
            &DrawState {
                blend: BlendMode::Modulate,
                ..*state
            },
        )
    }
}

/// Draws what pass `pass` shows opaquely with `state`: its objects not
/// outside its frustum, two-sided, its ray-cast sphere mirrors and water
/// surfaces (module `raycast`; drawables after the objects), and its
/// mirrors without a child pass in black (both sides: past max_bounces,
/// pruned, or seen from behind).
pub(crate) fn draw_opaque(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    pass: &Pass,
    state: &DrawState,
) -> Result<(), GpuError> {
    let state = state.two_sided();
    for k in visible_objects(frame, pass) {
        rec.draw_object(k, &state)?;
    }
    let d = frame.drawables;
    for (k, bounds) in d.ray_cast_bounds.iter().enumerate() {
        let seen = bounds.test(&pass.frustum);
        if frame.cull && seen == Containment::Outside {
            continue;
        }
        // A sphere's covering mesh wholly inside the pass's frustum is cut
        // by no near, mirror or far plane, so its front faces cover every
        // pixel its back faces do: culling the back faces shades each pixel
        // once instead of twice (the shader writes its depth, so the second
        // fragment would run in full before failing the depth test).
        let state = if seen == Containment::Inside && matches!(bounds, Bounds::Sphere { .. }) {
            DrawState {
                cull: CullMode::Back,
                ..state
            }
        } else {
            state
        };
        rec.draw_object_as(d.objects.len() + k, ShaderKind::RayCast, &state)?;
    }
    for m in black_mirrors(frame, pass) {
        draw_childless_mirror(frame, rec, m, &state)?;
    }
    Ok(())
}

/// The fixed-function state of pass `pass`'s opaque draws.
pub(crate) fn opaque_state(frame: &Frame<'_>, pass: &Pass) -> DrawState {
    DrawState {
        cull: CullMode::Back,
        flip_winding: pass.flips_winding,
        depth_compare: frame.depth.nearer(),
        depth_write: true,
        stencil: Some(StencilMode::EQUAL),
        color_write: true,
        blend: BlendMode::Replace,
        clip_distance: frame.clip_distances && pass.parent.is_some(),
    }
}

/// Records the whole plan (pass 0 and, recursively, its children).
pub(crate) fn record(frame: &Frame<'_>, rec: &mut Recorder<'_>) -> Result<(), GpuError> {
    draw_pass(frame, rec, 0, 0)
}

/// The stencil-first variant's reference bases: first-level pass `k` (in
/// pass 0's child order) and its subtree use the values
/// `base_k ..= base_k + max_depth - 1`, `base_k = 1 + k * max_depth`, so
/// every first-level mirror has its own reference and the depth count
/// below it never reaches another's. `Err` when 8 bits do not hold them.
pub(crate) fn first_bases(frame: &Frame<'_>) -> Result<Vec<u32>, GpuError> {
    let plan = frame.plan;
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
/// pass 0, no stencil test:  objects, black mirrors
/// mark:   each first-level mirror m_k: stencil REPLACE base_k, depth nearer + write,
///         no colour (nearer mirrors win where they overlap)
/// each first-level pass C_k, stencil test on for the whole pass, scissor C_k.scissor:
///   open    full screen where stencil = base_k: far depth, background
///   inside  draw(C_k) with the depth-count scheme offset by base_k - 1
///   close   m_k where stencil = base_k, depth always: colour dst * reflectance
///           (dst * mix * reflectance + (1 - mix) * S when shiny)
/// ```
pub(crate) fn record_first(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    bases: &[u32],
) -> Result<(), GpuError> {
    let passes = frame.plan.passes();
    let camera = &passes[0];
    rec.use_pass(0)?;
    rec.clear_scissor();
    let free = DrawState {
        stencil: None,
        ..opaque_state(frame, camera)
    };
    draw_opaque(frame, rec, camera, &free)?;
    for (&c, &base) in camera.children.iter().zip(bases) {
        let Some(m) = passes[c].mirror() else {
            continue;
        };
        rec.set_stencil_reference(base);
        rec.draw_mirror(
            m,
            &DrawState {
                stencil: Some(StencilMode::REPLACE),
                color_write: false,
                ..free
            },
        )?;
    }
    for (&c, &base) in camera.children.iter().zip(bases) {
        let child = &passes[c];
        let Some(m) = child.mirror() else {
            continue;
        };
        let rect = pass_rect(frame, child);
        if !rec.set_scissor(rect) {
            continue;
        }
        rec.set_stencil_reference(base);
        rec.use_pass(c)?;
        rec.fill_background(frame.depth, Some(StencilMode::EQUAL))?;
        draw_pass(frame, rec, c, base - child.stencil_ref)?;
        rec.use_pass(0)?;
        rec.set_scissor(rect);
        rec.set_stencil_reference(base);
        draw_closing_mirror(
            frame,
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

/// Draws pass `id` and its subtree with stencil levels `stencil_ref + offset`.
fn draw_pass(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    id: usize,
    offset: u32,
) -> Result<(), GpuError> {
    let passes = frame.plan.passes();
    let pass = &passes[id];
    let level = pass.stencil_ref + offset;
    rec.use_pass(id)?;
    if !rec.set_scissor(pass_rect(frame, pass)) {
        return Ok(());
    }
    rec.set_stencil_reference(level);
    let opaque = opaque_state(frame, pass);
    draw_opaque(frame, rec, pass, &opaque)?;
    for &c in &pass.children {
        let child = &passes[c];
        let Some(m) = child.mirror() else {
            continue;
        };
        let rect = pass_rect(frame, child);
        if !rec.set_scissor(rect) {
            continue;
        }
        rec.set_stencil_reference(level);
        rec.draw_mirror(
            m,
            &DrawState {
                depth_write: false,
                stencil: Some(StencilMode::EQUAL_INCREMENT),
                color_write: false,
                ..opaque
            },
        )?;
        rec.set_stencil_reference(child.stencil_ref + offset);
        rec.use_pass(c)?;
        rec.fill_background(frame.depth, Some(StencilMode::EQUAL))?;
        draw_pass(frame, rec, c, offset)?;
        rec.use_pass(id)?;
        rec.set_scissor(rect);
        rec.set_stencil_reference(child.stencil_ref + offset);
        rec.reset_depth(frame.depth, Some(StencilMode::EQUAL))?;
        draw_closing_mirror(
            frame,
            rec,
            m,
            &DrawState {
                depth_compare: frame.depth.nearer_or_equal(),
                stencil: Some(StencilMode::EQUAL_DECREMENT),
                ..opaque
            },
        )?;
    }
    Ok(())
}
