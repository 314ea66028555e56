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
//!   objects not Outside P.frustum, mirrors without a child black (as in `stencil`)
//!   each child's mirror m: colour = reflectance * texel(T_C * x),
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
//! that is the matrix of [`crop_to_rect`].

use speculum::glam::{Mat4, UVec2, Vec4};
use speculum::{ScissorRect, TextureOrigin, projective_texture_matrix_rect};

use crate::error::GpuError;
use crate::gpu_scene::GpuScene;
use crate::pipeline::DrawState;
use crate::recorder::PixelRect;
use crate::render::Frame;
use crate::renderer::{LoadMode, Renderer};
use crate::stencil::{black_mirrors, opaque_state, pass_rect, visible_objects};
use crate::target::RenderTarget;
use crate::uniforms::PassUniforms;

/// The clip-space map that makes pixel rectangle `rect` of a `viewport`
/// fill a target of the rectangle's size (see the module docs).
///
/// ```
/// use speculum::{ScissorRect, glam::{UVec2, Vec4}};
/// use speculum_wgpu::texture::crop_to_rect;
/// // The right half of a 100 x 50 viewport: NDC x = 0 is its left edge.
/// let m = crop_to_rect(UVec2::new(100, 50), ScissorRect { x: 50, y: 0, width: 50, height: 50 });
/// assert_eq!(m * Vec4::new(0.0, 1.0, 0.5, 1.0), Vec4::new(-1.0, 1.0, 0.5, 1.0));
/// assert_eq!(m * Vec4::new(1.0, -1.0, 0.5, 1.0), Vec4::new(1.0, -1.0, 0.5, 1.0));
/// ```
pub fn crop_to_rect(viewport: UVec2, rect: ScissorRect) -> Mat4 {
    let (vw, vh) = (viewport.x as f32, viewport.y as f32);
    let (x, y, w, h) = (
        rect.x as f32,
        rect.y as f32,
        rect.width.max(1) as f32,
        rect.height.max(1) as f32,
    );
    Mat4::from_cols(
        Vec4::new(vw / w, 0.0, 0.0, 0.0),
        Vec4::new(0.0, vh / h, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new((vw - 2.0 * x) / w - 1.0, 1.0 - (vh - 2.0 * y) / h, 0.0, 1.0),
    )
}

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
        let binding = renderer.reflection_binding(&target, matrix)?;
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
            for k in visible_objects(frame, pass) {
                rec.draw_object(k, &opaque)?;
            }
            let black = DrawState {
                cull: crate::pipeline::CullMode::None,
                ..opaque
            };
            let mirror_count = frame.drawables.mirrors.len();
            for m in black_mirrors(frame, pass) {
                rec.draw_mirror(mirror_count + m, &black)?;
            }
            for (m, binding, _) in &children {
                rec.draw_textured_mirror(*m, &opaque, binding)?;
            }
            Ok(())
        },
    )?;
    Ok(Some(target))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crop_maps_the_rectangle_corners_to_the_target_corners() {
        // Viewport 200 x 100, rectangle x 40..120, y 10..60. Its corners in
        // viewport NDC: x = 2 px / 200 - 1 -> -0.6 and 0.2; y = 1 - 2 py / 100
        // -> 0.8 and -0.2. They must land on the target's NDC corners.
        let m = crop_to_rect(
            UVec2::new(200, 100),
            ScissorRect {
                x: 40,
                y: 10,
                width: 80,
                height: 50,
            },
        );
        for (ndc, want) in [
            ((-0.6, 0.8), (-1.0, 1.0)),
            ((0.2, -0.2), (1.0, -1.0)),
            ((-0.2, 0.3), (0.0, 0.0)),
        ] {
            // With w = 2 to check that the map is homogeneous.
            let c = m * Vec4::new(2.0 * ndc.0, 2.0 * ndc.1, 0.7, 2.0);
            assert!((c.x / c.w - want.0).abs() < 1e-6, "{ndc:?}: {c}");
            assert!((c.y / c.w - want.1).abs() < 1e-6, "{ndc:?}: {c}");
            assert_eq!((c.z, c.w), (0.7, 2.0));
        }
    }
}
