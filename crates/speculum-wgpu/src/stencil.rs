//! The stencil technique: the plan's tree drawn depth first into one target,
//! each reflection masked to its mirror by the depth-count stencil scheme.
//!
//! ```text
//! draw(pass P, level L = P.stencil_ref), scissor = P.scissor, stencil EQUAL L:
//!   objects not Outside P.frustum           depth nearer + write, winding flipped by parity
//!   mirrors without a child pass in P       opaque black, both sides (past max_bounces,
//!                                           pruned, or seen from behind); P's own mirror
//!                                           and mirrors in its plane are skipped (they lie
//!                                           on P's near plane)
//!   for each child C (mirror m, level L+1), scissor = C.scissor:
//!     mark     m, front faces, stencil EQUAL L -> INCR, depth nearer, no colour or depth write
//!     open     full screen where stencil = L+1: far depth and the background colour
//!     inside   draw(C)
//!     close    far depth where stencil = L+1; m again where stencil = L+1 -> DECR,
//!              depth nearer-or-equal + write, colour dst * reflectance
//! ```
//!
//! A pixel of the mirror therefore ends as `reflectance * (what C drew)`,
//! and the mirror's own depth is back for what P draws later. The mirror
//! drawables are uploaded twice: `m` in its reflectance (front) and black
//! (back), `mirror_count + m` black on both sides.

use speculum::Containment;
use speculum::plan::Pass;

use crate::error::GpuError;
use crate::pipeline::{BlendMode, CullMode, DrawState, StencilMode};
use crate::recorder::{PixelRect, Recorder};
use crate::render::Frame;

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
    draw_pass(frame, rec, 0)
}

fn draw_pass(frame: &Frame<'_>, rec: &mut Recorder<'_>, id: usize) -> Result<(), GpuError> {
    let passes = frame.plan.passes();
    let pass = &passes[id];
    let level = pass.stencil_ref;
    let mirror_count = frame.drawables.mirrors.len();
    rec.use_pass(id)?;
    if !rec.set_scissor(pass_rect(frame, pass)) {
        return Ok(());
    }
    rec.set_stencil_reference(level);
    let opaque = opaque_state(frame, pass);
    for k in visible_objects(frame, pass) {
        rec.draw_object(k, &opaque)?;
    }
    let black = DrawState {
        cull: CullMode::None,
        ..opaque
    };
    for m in black_mirrors(frame, pass) {
        rec.draw_mirror(mirror_count + m, &black)?;
    }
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
        rec.set_stencil_reference(child.stencil_ref);
        rec.use_pass(c)?;
        rec.fill_background(frame.depth, Some(StencilMode::EQUAL))?;
        draw_pass(frame, rec, c)?;
        rec.use_pass(id)?;
        rec.set_scissor(rect);
        rec.set_stencil_reference(child.stencil_ref);
        rec.reset_depth(frame.depth, Some(StencilMode::EQUAL))?;
        rec.draw_mirror(
            m,
            &DrawState {
                depth_compare: frame.depth.nearer_or_equal(),
                stencil: Some(StencilMode::EQUAL_DECREMENT),
                blend: BlendMode::Modulate,
                ..opaque
            },
        )?;
    }
    Ok(())
}
