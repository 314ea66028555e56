//! The projected-texture technique: each pass rendered into a texture that
//! holds only its scissor rectangle, children first (post-order), then the
//! parent draws each child's mirror sampling the child's texture with the
//! core's [`speculum::projective_texture_matrix_rect`].
//!
//! ```text
//! render(P):
//!   for each child C: render(C)                  its texture, C.scissor-sized
//!   target P.scissor-sized, cleared to the background, far depth
//!   projection: crop(P.scissor) * P's projection  (the rectangle fills the target)
//!   objects not Outside P.frustum, mirrors without a child black (as in `stencil`;
//!   (1 - mix) * S in front for a shiny one)
//!   each child's mirror m, one draw with two textures (multitexture):
//!     colour = weight * texel(T_C * x) + (1 - mix) * S(x),
//!     weight = reflectance (mix * reflectance for a shiny mirror, else the surface term is 0),
//!     T_C = projective_texture_matrix_rect(C.projection * C.view, viewport, C.scissor)
//! ```
//!
//! On mirror `m` a point and its reflection project to the same pixel (the
//! reflection fixes the mirror plane), so `T_C x` is the point's screen
//! position inside `C.scissor`: the texel whose centre is the fragment's
//! pixel centre.
//!
//! The crop: with the rectangle `(x, y, w, h)` of a `W x H` viewport, a
//! pixel `px = (ndc_x + 1) W / 2` is the texel `px - x`, whose NDC in the
//! `w`-wide target is `2 (px - x) / w - 1 = (W / w) ndc_x + (W - 2x) / w - 1`.
//! With y down in pixels (`py = (1 - ndc_y) H / 2`) the same steps give
//! `ndc_y' = (H / h) ndc_y + 1 - (H - 2y) / h`. In clip space (times `w_clip`)
//! that is the core's [`speculum::crop_to_rect`].

use speculum::glam::{Mat4, UVec2};
use speculum::{ScissorRect, TextureOrigin, crop_to_rect, projective_texture_matrix_rect};

use crate::error::GpuError;
use crate::gpu_scene::GpuScene;
use crate::pipeline::DrawState;
use crate::recorder::PixelRect;
use crate::render::Frame;
use crate::renderer::{LoadMode, Renderer};
use crate::stencil::{draw_opaque, opaque_state, pass_rect};
use crate::target::RenderTarget;
use crate::uniforms::PassUniforms;

/// `rect` clamped to the viewport, or `None` when nothing is left.
fn clamped(rect: PixelRect, width: u32, height: u32) -> Option<ScissorRect> {
    let x0 = rect.x.min(width);
    let y0 = rect.y.min(height);
    let x1 = rect.x.saturating_add(rect.width).min(width);
    let y1 = rect.y.saturating_add(rect.height).min(height);
    (x1 > x0 && y1 > y0).then_some(ScissorRect {
        x: x0,
        y: y0,
        width: x1 - x0,
        height: y1 - y0,
    })
}

/// Renders the plan; returns pass 0's target (the image).
pub(crate) fn render(
    renderer: &mut Renderer,
    frame: &Frame<'_>,
    scene: &GpuScene,
    passes: &[PassUniforms],
    samples: u32,
    profile: bool,
) -> Result<RenderTarget, GpuError> {
    let full = PixelRect {
        x: 0,
        y: 0,
        width: frame.width,
        height: frame.height,
    };
    render_pass(renderer, frame, scene, passes, samples, profile, 0, full)?.ok_or_else(|| {
        GpuError::InvalidInput {
            what: "image size".into(),
            reason: "empty".into(),
        }
    })
}

#[allow(clippy::too_many_arguments)]
fn render_pass(
    renderer: &mut Renderer,
    frame: &Frame<'_>,
    scene: &GpuScene,
    passes: &[PassUniforms],
    samples: u32,
    profile: bool,
    id: usize,
    rect: PixelRect,
) -> Result<Option<RenderTarget>, GpuError> {
    let plan_passes = frame.plan.passes();
    let pass = &plan_passes[id];
    let Some(rect) = clamped(rect, frame.width, frame.height) else {
        return Ok(None);
    };
    let viewport = UVec2::new(frame.width, frame.height);
    let mut children = Vec::with_capacity(pass.children.len());
    for &c in &pass.children {
        let child = &plan_passes[c];
        let Some(m) = child.mirror() else {
            continue;
        };
        let child_rect = pass_rect(frame, child);
        let Some(target) = render_pass(
            renderer, frame, scene, passes, samples, profile, c, child_rect,
        )?
        else {
            continue;
        };
        let Some(child_rect) = clamped(child_rect, frame.width, frame.height) else {
            continue;
        };
        let matrix = projective_texture_matrix_rect(
            child.projection * child.view,
            viewport,
            child_rect,
            TextureOrigin::TopLeft,
        )
        .ok_or_else(|| GpuError::InvalidInput {
            what: format!("pass {c} texture matrix"),
            reason: "empty rectangle".into(),
        })?;
        let binding = renderer.reflection_binding(&target, matrix, scene, m)?;
        children.push((m, binding, target));
    }
    let ctx = renderer.context().clone();
    let target = RenderTarget::new(&ctx, rect.width, rect.height, samples)?;
    let mut block = passes[id];
    let projection = Mat4::from_cols_array_2d(&block.projection);
    block.projection = (crop_to_rect(viewport, rect) * projection).to_cols_array_2d();
    let label = format!("texture pass {id}");
    renderer.record_frame(
        &target,
        scene,
        &[block],
        LoadMode::Clear {
            background: frame.drawables.background,
            depth: frame.depth,
        },
        profile.then_some(label.as_str()),
        |rec| {
            rec.use_pass(0)?;
            let opaque = DrawState {
                stencil: None,
                ..opaque_state(frame, pass)
            };
            draw_opaque(frame, rec, pass, &opaque)?;
            for (m, binding, _) in &children {
                rec.draw_textured_mirror(*m, &opaque, binding)?;
            }
            Ok(())
        },
    )?;
    Ok(Some(target))
}
