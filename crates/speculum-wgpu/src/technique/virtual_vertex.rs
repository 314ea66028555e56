//! Convex sphere mirrors and water surfaces by virtual vertices, in the
//! stencil technique (what the method applies to, and the refined objects
//! it draws: [`crate::prepare::virtual_vertex`]).
//!
//! ```text
//! pass 0                  the scene drawn directly (the stencil technique's pass 0)
//! mark        surface S: front faces (sphere) / both sides, pixels whose eye ray
//!             refracts (water: fs_water_mask discards total internal reflection);
//!             depth nearer than what pass 0 drew, no depth or colour write,
//!             stencil REPLACE 1
//! black       S opaque black, both sides, depth nearer + write: its back (sphere seen
//!             from inside), the water's TIR pixels, and S past max_bounces (then stop)
//! open        where stencil = 1: far depth and the background colour
//! inside      the refined objects with vs_sphere_reflected / vs_water_refracted
//!             (the camera's projection with the far plane at infinity: only
//!             primary rays end at `far`),
//!             stencil EQUAL 1, depth nearer + write (the virtual vertex's depth),
//!             both sides (a reflection flips the winding), clip distance 0:
//!             sphere: |X - C| - r, -1e6 at a vertex with no reflection (its triangles
//!             vanish); a vertex inside the ball is placed at the image of its radial
//!             projection onto the sphere (a point on the mirror is its own image);
//!             water: the signed distance beyond the interface (the part on the eye's
//!             side is cut away at the plane, where the virtual vertex is the point)
//! close       depth reset where stencil = 1; S again, depth nearer-or-equal + write,
//!             colour dst * reflectance (transmittance) by the blend constant,
//!             stencil EQUAL 1 -> DECR (back to 0)
//! ```

use speculum::glam::Vec3;
use speculum::plan::Plan;

use crate::draw::blocks::PassUniforms;
use crate::draw::recorder::Recorder;
use crate::draw::state::{BlendMode, CullMode, DrawState, ShaderKind, StencilMode};
use crate::error::GpuError;
use crate::prepare::drawables::SceneDrawables;
use crate::prepare::virtual_vertex::CurvedSurface;
use crate::technique::drawing::Drawing;

/// Where the curved draws' drawables and pass block are.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CurvedSlots {
    /// The pass block with the camera and the curved parameters.
    pub(crate) block: usize,
    /// The same with the far plane at infinity
    /// ([`speculum::plan::Camera::reflection_projection`]): only primary
    /// rays end at `far`, and a virtual vertex lies as far away as its light
    /// path is long.
    pub(crate) inside_block: usize,
    /// The surface.
    pub(crate) surface: CurvedSurface,
    /// Whether the surface shows anything (max_bounces >= 1).
    pub(crate) shows: bool,
}

/// The curved draws' two pass blocks (the camera's view with `surface`'s
/// parameters for an eye at `eye`, with the camera's projection and with
/// its far plane at infinity) appended to `blocks`, and where they are;
/// the surface shows its reflection when `shows`.
pub(crate) fn slots(
    plan: &Plan,
    drawables: &SceneDrawables,
    eye: Vec3,
    surface: CurvedSurface,
    shows: bool,
    blocks: &mut Vec<PassUniforms>,
) -> Result<CurvedSlots, GpuError> {
    let params = surface.params(eye)?;
    let block = |projection| {
        PassUniforms::new(plan.camera().view, projection, None, &drawables.shading)
            .with_background(drawables.background)
            .with_eye(eye, 0)
            .with_curved(params)
    };
    blocks.push(block(plan.camera().projection));
    blocks.push(block(plan.camera().reflection_projection()));
    Ok(CurvedSlots {
        block: blocks.len() - 2,
        inside_block: blocks.len() - 1,
        surface,
        shows,
    })
}

/// Records pass 0 and the curved surface (see the module docs).
pub(crate) fn record(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    slots: CurvedSlots,
) -> Result<(), GpuError> {
    crate::technique::stencil::record(drawing, rec)?;
    let Some(surface) = drawing.layout.curved_surface() else {
        return Err(GpuError::InvalidInput {
            what: "virtual-vertex frame".into(),
            reason: "the prepared scene has no virtual-vertex surface".into(),
        });
    };
    rec.use_pass(slots.block)?;
    rec.clear_scissor();
    let base = DrawState {
        cull: CullMode::None,
        flip_winding: false,
        depth_compare: drawing.depth.nearer(),
        depth_write: true,
        stencil: None,
        color_write: true,
        blend: BlendMode::Replace,
        clip_distance: false,
    };
    let (front, mask_shader, shader, factor) = match slots.surface {
        CurvedSurface::Sphere(_, s) => (
            CullMode::Back,
            ShaderKind::Mirror,
            ShaderKind::SphereReflected,
            s.reflectance,
        ),
        CurvedSurface::Water(_, w) => (
            CullMode::None,
            ShaderKind::WaterMask,
            ShaderKind::WaterRefracted,
            w.transmittance,
        ),
    };
    if slots.shows {
        rec.set_stencil_reference(1);
        rec.draw_mirror_as(
            surface,
            mask_shader,
            &DrawState {
                cull: front,
                depth_write: false,
                color_write: false,
                stencil: Some(StencilMode::REPLACE),
                ..base
            },
        )?;
    }
    rec.draw_mirror_as(surface, ShaderKind::Mirror, &base)?;
    if !slots.shows {
        return Ok(());
    }
    rec.fill_background(drawing.depth, Some(StencilMode::EQUAL))?;
    let inside = DrawState {
        stencil: Some(StencilMode::EQUAL),
        clip_distance: true,
        ..base
    };
    rec.use_pass(slots.inside_block)?;
    for k in drawing.layout.refined() {
        rec.draw_object_as(k, shader, &inside)?;
    }
    rec.use_pass(slots.block)?;
    rec.reset_depth(drawing.depth, Some(StencilMode::EQUAL))?;
    rec.set_blend_constant(factor.to_array());
    rec.draw_mirror_as(
        surface,
        ShaderKind::Mirror,
        &DrawState {
            cull: front,
            depth_compare: drawing.depth.nearer_or_equal(),
            stencil: Some(StencilMode::EQUAL_DECREMENT),
            blend: BlendMode::ModulateConstant,
            ..base
        },
    )
}
