//! The draws every technique shares: a pass's opaque content (objects,
//! ray-cast surfaces, black mirrors), a mirror without a child, and a
//! mirror closing over its reflection.
//!
//! ```text
//! opaque_state(P)         back faces culled, winding flipped by P's parity, depth nearer +
//!                         write, stencil EQUAL, clip distance in reflection passes when used
//! draw_opaque(P, s)       P's objects two-sided, its ray-cast surfaces, its black mirrors
//! draw_childless_mirror   black, or (1 - mix) * S in front for a shiny mirror
//! draw_closing_mirror     dst * reflectance, or dst * (mix * reflectance) + (1 - mix) * S
//! ```

use speculum::Containment;
use speculum::plan::Pass;

use crate::draw::recorder::Recorder;
use crate::draw::state::{BlendMode, CullMode, DrawState, ShaderKind, StencilMode};
use crate::error::GpuError;
use crate::prepare::bounds::Bounds;
use crate::technique::drawing::Drawing;

/// Draws mirror `m`, which has no child pass, with `state`: black, or for
/// a shiny mirror `(1 - mix) * S` in front and black behind (the tracer's
/// pixel past `max_bounces`, where the reflection is black).
pub(crate) fn draw_childless_mirror(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    m: usize,
    state: &DrawState,
) -> Result<(), GpuError> {
    if drawing.drawables.mirrors[m].surface.is_some() {
        rec.draw_mirror_surface(drawing.layout.mirror(m), state)
    } else {
        rec.draw_mirror(drawing.layout.black(m), state)
    }
}

/// Draws mirror `m` over its reflection (the target's colour) with `state`
/// (its blend replaced): `dst * reflectance`, or for a shiny mirror
/// `dst * (mix * reflectance) + (1 - mix) * S`.
pub(crate) fn draw_closing_mirror(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    m: usize,
    state: &DrawState,
) -> Result<(), GpuError> {
    if drawing.drawables.mirrors[m].surface.is_some() {
        rec.set_blend_constant(drawing.drawables.mirrors[m].object.color);
        rec.draw_mirror_surface(
            drawing.layout.mirror(m),
            &DrawState {
                blend: BlendMode::ModulateConstantAdd,
                ..*state
            },
        )
    } else {
        rec.draw_mirror(
            drawing.layout.mirror(m),
            &DrawState {
                blend: BlendMode::Modulate,
                ..*state
            },
        )
    }
}

/// Draws what pass `pass` shows opaquely with `state`: its objects not
/// outside its frustum, two-sided, its ray-cast sphere mirrors and water
/// surfaces ([`crate::prepare::raycast`]), and its
/// mirrors without a child pass in black (both sides: past max_bounces,
/// pruned, or seen from behind).
pub(crate) fn draw_opaque(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    pass: &Pass,
    state: &DrawState,
) -> Result<(), GpuError> {
    let state = state.two_sided();
    for k in drawing.visible_objects(pass) {
        // A sphere seen from far enough (most reflection passes' eyes are
        // farther than the camera) at a coarser level of detail that still
        // meets the silhouette tolerance there.
        let drawable = match drawing.drawables.lod_for(k, pass.eye, drawing.focal_px()) {
            Some(j) => drawing.layout.lod(j),
            None => drawing.layout.object(k),
        };
        rec.draw_object(drawable, &state)?;
    }
    let d = drawing.drawables;
    let ray_cast = if drawing.ray_cast {
        d.ray_cast_bounds.as_slice()
    } else {
        &[]
    };
    for (k, bounds) in ray_cast.iter().enumerate() {
        let seen = drawing.seen(bounds, pass);
        if drawing.cull && seen == Containment::Outside {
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
        rec.draw_object_as(drawing.layout.ray_cast(k), ShaderKind::RayCast, &state)?;
    }
    for m in drawing.black_mirrors(pass) {
        draw_childless_mirror(drawing, rec, m, &state)?;
    }
    Ok(())
}

/// The fixed-function state of pass `pass`'s opaque draws.
pub(crate) fn opaque_state(drawing: &Drawing<'_>, pass: &Pass) -> DrawState {
    DrawState {
        cull: CullMode::Back,
        flip_winding: pass.flips_winding,
        depth_compare: drawing.depth.nearer(),
        depth_write: true,
        stencil: Some(StencilMode::EQUAL),
        color_write: true,
        blend: BlendMode::Replace,
        clip_distance: drawing.clip_distances && pass.parent.is_some(),
    }
}
