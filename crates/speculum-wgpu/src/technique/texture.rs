//! The projected-texture technique: each pass rendered into a texture that
//! holds its scissor rectangle (in the texture's top-left corner: the
//! textures are kept between frames in a [`TexturePool`] and grow, never
//! shrink), children first (post-order), then the parent draws each child's
//! mirror sampling the child's texture with the core's
//! [`speculum::projective_texture_matrix_rect`].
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
//! A glossy mirror (`roughness > 0`) is drawn the same way from its child's
//! texture and depth, filtered by its GGX lobe ([`crate::technique::glossy`]).
//!
//! On mirror `m` a point and its reflection project to the same pixel (the
//! reflection fixes the mirror plane), so `T_C x` is the point's screen
//! position inside `C.scissor`: the texel whose centre is the fragment's
//! pixel centre. A magnifying mirror's map `M x = R x + t n` moves the
//! mirror's points by `t n`, so for `t != 0` the matrix is built from the
//! parent's view instead (`C.projection * P.view`): the same pixel (the x,
//! y and w rows of every pass's projection are the camera's), now for the
//! point as the parent draws it.
//!
//! The crop: with the rectangle `(x, y, w, h)` of a `W x H` viewport, a
//! pixel `px = (ndc_x + 1) W / 2` is the texel `px - x`, whose NDC in the
//! `w`-wide target is `2 (px - x) / w - 1 = (W / w) ndc_x + (W - 2x) / w - 1`.
//! With y down in pixels (`py = (1 - ndc_y) H / 2`) the same steps give
//! `ndc_y' = (H / h) ndc_y + 1 - (H - 2y) / h`. In clip space (times `w_clip`)
//! that is the core's [`speculum::crop_to_rect`].

use speculum::glam::{Mat4, UVec2};
use speculum::plan::Plan;
use speculum::{ScissorRect, TextureOrigin, crop_to_rect, projective_texture_matrix_rect};

use crate::draw::blocks::PassUniforms;
use crate::draw::recorder::PassTarget;
use crate::draw::state::DrawState;
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::formats::COLOR_FORMAT;
use crate::gpu::target::RenderTarget;
use crate::technique::drawing::{Drawing, GlossyReflection, GlossyReflections, pass_rect};
use crate::technique::draws::{draw_opaque, opaque_state};
use crate::technique::glossy::{self, GlossyUniforms};
use crate::technique::pyramid::{Downsample, Pyramid};
use crate::technique::recording::Recording;

/// The group-2 uniforms of [`crate::low_level::ShaderKind::TexturedMirror`], as
/// `TextureUniforms` in `scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct TextureUniforms {
    matrix: [f32; 16],
    size: [u32; 4],
}

/// The texture of one plan pass, kept between frames.
#[derive(Debug)]
struct Slot {
    target: RenderTarget,
    uniforms: wgpu::Buffer,
    /// Group 2 bind groups of this texture, by (scene, mirror).
    bindings: Vec<(u64, usize, wgpu::BindGroup)>,
    /// The glossy filter's uniforms, made when a glossy mirror first shows
    /// this texture; the texture's pyramid, made when a mirror first reads
    /// it prefiltered; the bind groups by (scene, mirror, prefiltered).
    glossy: Option<wgpu::Buffer>,
    pyramid: Option<Pyramid>,
    glossy_bindings: Vec<(u64, usize, bool, wgpu::BindGroup)>,
}

/// A child's mirror as its parent draws it: with its texture's group 2,
/// sharp or glossy.
struct ChildMirror {
    mirror: usize,
    binding: wgpu::BindGroup,
    /// `None` for a sharp mirror; for a glossy one whether its taps are
    /// prefiltered.
    glossy: Option<bool>,
}

/// The technique's textures, one per plan pass (by pass id), reused by the
/// frames that follow: a texture is made anew only when a pass's rectangle
/// outgrows it or the sample count changes.
#[derive(Debug, Default)]
pub struct TexturePool {
    slots: Vec<Option<Slot>>,
    /// The glossy pyramids' pipeline, made when one is first needed.
    downsample: Option<Downsample>,
}

impl TexturePool {
    /// The slot of pass `id` in `slots`, at least `width` x `height` with
    /// `samples`.
    fn slot<'p>(
        slots: &'p mut Vec<Option<Slot>>,
        ctx: &GpuContext,
        id: usize,
        width: u32,
        height: u32,
        samples: u32,
    ) -> Result<&'p mut Slot, GpuError> {
        if slots.len() <= id {
            slots.resize_with(id + 1, || None);
        }
        let fits = slots[id].as_ref().is_some_and(|s| {
            s.target.width() >= width
                && s.target.height() >= height
                && s.target.samples() == samples
        });
        if !fits {
            let (w, h) = slots[id].as_ref().map_or((width, height), |s| {
                (s.target.width().max(width), s.target.height().max(height))
            });
            // Its depth is read by glossy mirrors, which are drawn with one
            // sample only (a multisampled depth stays a plain attachment: on
            // GL a bindable one is made otherwise, and measured to differ).
            let target = if samples == 1 {
                RenderTarget::with_sampled_depth(ctx, w, h, samples)?
            } else {
                RenderTarget::new(ctx, w, h, samples)?
            };
            let uniforms = ctx.scoped("create texture uniforms", |_| {
                ctx.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("speculum reflection texture uniforms"),
                    size: core::mem::size_of::<TextureUniforms>() as u64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            })?;
            slots[id] = Some(Slot {
                target,
                uniforms,
                bindings: Vec::new(),
                glossy: None,
                pyramid: None,
                glossy_bindings: Vec::new(),
            });
        }
        slots[id].as_mut().ok_or_else(|| GpuError::InvalidInput {
            what: "texture pool".into(),
            reason: format!("no slot {id}"),
        })
    }
}

/// The technique's pass blocks: each pass's projection followed by the
/// crop of its rectangle (of a `viewport`-sized image, the scissor with
/// `scissor`), so that the rectangle fills the texture's viewport.
pub(crate) fn blocks(
    plan: &Plan,
    viewport: UVec2,
    scissor: bool,
    passes: &[PassUniforms],
) -> Vec<PassUniforms> {
    plan.passes()
        .iter()
        .zip(passes)
        .map(|(pass, block)| {
            let rect = if pass.parent.is_none() {
                Some(ScissorRect::full(viewport))
            } else {
                pass_rect(pass, scissor, viewport).clamped(viewport)
            };
            let mut block = *block;
            if let Some(rect) = rect {
                let projection = Mat4::from_cols_array_2d(&block.projection);
                block.projection = (crop_to_rect(viewport, rect) * projection).to_cols_array_2d();
            }
            block
        })
        .collect()
}

/// Records the plan: every reflection into its texture, pass 0 into
/// `target` (the whole image). `blocks` are the pass blocks of [`blocks`]
/// (a glossy mirror unprojects its child's depth with them).
pub(crate) fn record(
    drawing: &Drawing<'_>,
    rec: &mut Recording<'_>,
    pool: &mut TexturePool,
    blocks: &[PassUniforms],
    target: PassTarget<'_>,
) -> Result<(), GpuError> {
    let children = render_children(drawing, rec, pool, blocks, 0)?;
    draw_pass(drawing, rec, 0, target, "texture pass 0", &children)
}

/// Renders the children of pass `id` into their textures; returns the
/// mirror and group-2 bind group of each one drawn.
fn render_children(
    drawing: &Drawing<'_>,
    rec: &mut Recording<'_>,
    pool: &mut TexturePool,
    blocks: &[PassUniforms],
    id: usize,
) -> Result<Vec<ChildMirror>, GpuError> {
    let passes = drawing.plan.passes();
    let mut out = Vec::with_capacity(passes[id].children.len());
    for &c in &passes[id].children {
        if let Some(child) = render_child(drawing, rec, pool, blocks, id, c)? {
            out.push(child);
        }
    }
    Ok(out)
}

/// Renders, for a technique other than this one, the reflection of each
/// glossy mirror whose parent that technique draws (pass `c` with
/// `inside[c]` and not `inside` its parent, [`glossy::reflected`]) into
/// its texture with its subtree, as this technique renders it; `blocks`
/// hold this technique's blocks for the passes `inside`. A glossy mirror
/// whose parent an occlusion query hides is not rendered.
pub(crate) fn record_glossy(
    drawing: &Drawing<'_>,
    rec: &mut Recording<'_>,
    pool: &mut TexturePool,
    blocks: &[PassUniforms],
    inside: &[bool],
) -> Result<GlossyReflections, GpuError> {
    let passes = drawing.plan.passes();
    let skipped = drawing.queries.map(|q| q.skipped_passes(drawing.plan));
    let mut by_pass = vec![None; passes.len()];
    for (c, pass) in passes.iter().enumerate() {
        let Some(parent) = pass.parent else {
            continue;
        };
        if !inside[c] || inside[parent] || skipped.as_ref().is_some_and(|s| s[parent]) {
            continue;
        }
        by_pass[c] = render_child(drawing, rec, pool, blocks, parent, c)?.and_then(|m| {
            m.glossy.map(|prefiltered| GlossyReflection {
                binding: m.binding,
                prefiltered,
            })
        });
    }
    Ok(GlossyReflections { by_pass })
}

/// Renders child `c` of pass `id` (and its subtree) into its texture;
/// returns its mirror's draw, or `None` when it has no surface or its
/// rectangle is empty.
fn render_child(
    drawing: &Drawing<'_>,
    rec: &mut Recording<'_>,
    pool: &mut TexturePool,
    blocks: &[PassUniforms],
    id: usize,
    c: usize,
) -> Result<Option<ChildMirror>, GpuError> {
    let passes = drawing.plan.passes();
    let viewport = UVec2::new(drawing.width, drawing.height);
    let child = &passes[c];
    let Some(m) = drawing.surface(child) else {
        return Ok(None);
    };
    let Some(rect) = drawing.pass_rect(child).clamped(viewport) else {
        return Ok(None);
    };
    let grandchildren = render_children(drawing, rec, pool, blocks, c)?;
    // A glossy mirror's reflection, and all below it, with one sample: the
    // filter reads its depth, and blurs its edges more than samples would
    // smooth them. The glossy mirror itself has the frame's samples.
    let samples = if drawing.in_glossy.get(c).copied().unwrap_or(false) {
        1
    } else {
        rec.samples
    };
    let TexturePool { slots, downsample } = pool;
    let slot = TexturePool::slot(slots, rec.ctx, c, rect.width, rect.height, samples)?;
    let pass_target = PassTarget {
        color: slot
            .target
            .color_attachment(wgpu::LoadOp::Clear(background(drawing, child))),
        depth_stencil: slot.target.depth_stencil_attachment(
            wgpu::LoadOp::Clear(drawing.depth.far()),
            wgpu::LoadOp::Clear(0),
        ),
        format: COLOR_FORMAT,
        samples,
        size: (rect.width, rect.height),
        occlusion_queries: None,
    };
    let label = format!("texture pass {c}");
    draw_pass(drawing, rec, c, pass_target, &label, &grandchildren)?;
    // The fragment's own pixel (see the module docs).
    let view = if child.magnify == 0.0 && child.portal().is_none() {
        child.view
    } else {
        passes[id].view
    };
    let matrix = projective_texture_matrix_rect(
        child.projection * view,
        viewport,
        rect,
        TextureOrigin::TopLeft,
    )
    .ok_or_else(|| GpuError::InvalidInput {
        what: format!("pass {c} texture matrix"),
        reason: "empty rectangle".into(),
    })?;
    if !matrix.is_finite() {
        return Err(GpuError::InvalidInput {
            what: format!("pass {c} texture matrix"),
            reason: "non-finite entry".into(),
        });
    }
    let uniforms = TextureUniforms {
        matrix: matrix.to_cols_array(),
        size: [rect.width, rect.height, 0, 0],
    };
    rec.ctx
        .queue()
        .write_buffer(&slot.uniforms, 0, bytemuck::bytes_of(&uniforms));
    let roughness = drawing
        .drawables
        .mirrors
        .get(m)
        .map_or(0.0, |d| d.roughness);
    let child_mirror = if roughness > 0.0 {
        // Prefiltered where the filter and the roughness ask for it and the
        // pyramid fits the device; point taps otherwise.
        let mut pyramid = None;
        if glossy::prefilters(roughness, drawing.glossy) && Pyramid::fits(rec.ctx, &slot.target) {
            let downsample = match downsample {
                Some(d) => d,
                None => downsample.insert(Downsample::new(rec.ctx)?),
            };
            if slot.pyramid.is_none() {
                slot.pyramid = Some(Pyramid::new(rec.ctx, downsample, &slot.target)?);
            }
            if let Some(p) = slot.pyramid.as_ref() {
                let rect_size = (rect.width, rect.height);
                p.record(rec.ctx, rec.encoder, downsample, &slot.target, rect_size);
                pyramid = Some((p.levels(), p.base()));
            }
        }
        let uniforms = glossy_uniforms(drawing, blocks, c, matrix, rect, roughness, pyramid)?;
        ChildMirror {
            mirror: m,
            binding: glossy_binding(rec, slot, m, &uniforms, pyramid.is_some())?,
            glossy: Some(pyramid.is_some()),
        }
    } else {
        ChildMirror {
            mirror: m,
            binding: binding(rec, slot, m)?,
            glossy: None,
        }
    };
    Ok(Some(child_mirror))
}

/// The glossy filter's uniforms of pass `c` (texture matrix `matrix`, its
/// rectangle `rect`) for a mirror of `roughness`: its depth is unprojected
/// with the block it was drawn with.
fn glossy_uniforms(
    drawing: &Drawing<'_>,
    blocks: &[PassUniforms],
    c: usize,
    matrix: Mat4,
    rect: ScissorRect,
    roughness: f32,
    pyramid: Option<(u32, (u32, u32))>,
) -> Result<GlossyUniforms, GpuError> {
    let block = blocks.get(c).ok_or_else(|| GpuError::InvalidInput {
        what: format!("pass {c}"),
        reason: "has no pass block".into(),
    })?;
    let clip = Mat4::from_cols_array_2d(&block.projection) * Mat4::from_cols_array_2d(&block.view);
    let size = (rect.width, rect.height);
    GlossyUniforms::new(
        matrix,
        clip,
        drawing.depth.far(),
        roughness,
        drawing.glossy,
        size,
        pyramid,
    )
    .ok_or_else(|| GpuError::InvalidInput {
        what: format!("pass {c} projection"),
        reason: "has no inverse".into(),
    })
}

/// [`binding`] for a glossy mirror: writes `uniforms` to the slot's glossy
/// buffer (made on first use), the group of
/// [`crate::low_level::ShaderKind::GlossyMirror`], with the slot's pyramid
/// where `prefiltered`.
fn glossy_binding(
    rec: &Recording<'_>,
    slot: &mut Slot,
    m: usize,
    uniforms: &GlossyUniforms,
    prefiltered: bool,
) -> Result<wgpu::BindGroup, GpuError> {
    if slot.glossy.is_none() {
        slot.glossy = Some(glossy::uniform_buffer(rec.ctx)?);
    }
    let Some(buffer) = slot.glossy.as_ref() else {
        return Err(GpuError::InvalidInput {
            what: "glossy uniforms".into(),
            reason: "not made".into(),
        });
    };
    rec.ctx
        .queue()
        .write_buffer(buffer, 0, bytemuck::bytes_of(uniforms));
    let scene_id = rec.scene.id();
    if let Some((_, _, _, group)) = slot
        .glossy_bindings
        .iter()
        .find(|(s, mirror, p, _)| *s == scene_id && *mirror == m && *p == prefiltered)
    {
        return Ok(group.clone());
    }
    let pyramid = if prefiltered {
        slot.pyramid.as_ref()
    } else {
        None
    };
    let group = glossy::bind_group(rec, &slot.target, pyramid, buffer, m)?;
    if slot.glossy_bindings.len() >= 64 {
        slot.glossy_bindings.remove(0);
    }
    slot.glossy_bindings
        .push((scene_id, m, prefiltered, group.clone()));
    Ok(group)
}

/// The group-2 bind group of [`crate::low_level::ShaderKind::TexturedMirror`] for
/// mirror `m` showing `slot`'s texture: made on first use.
fn binding(rec: &Recording<'_>, slot: &mut Slot, m: usize) -> Result<wgpu::BindGroup, GpuError> {
    let scene_id = rec.scene.id();
    if let Some((_, _, group)) = slot
        .bindings
        .iter()
        .find(|(s, mirror, _)| *s == scene_id && *mirror == m)
    {
        return Ok(group.clone());
    }
    let surface = rec.scene.surface_view(m)?;
    let layouts = rec.pipelines.layouts();
    let group = rec.ctx.scoped("create reflection texture binding", |_| {
        rec.ctx.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("speculum reflection texture bind group"),
            layout: &layouts.texture,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(slot.target.resolved_view()),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: slot.uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(surface),
                },
            ],
        })
    })?;
    // A scene dropped since keeps its bind groups only until the slot is
    // remade; the most recent scenes stay.
    if slot.bindings.len() >= 64 {
        slot.bindings.remove(0);
    }
    slot.bindings.push((scene_id, m, group.clone()));
    Ok(group)
}

/// The clear colour of pass `pass`'s texture: its background (overlaid).
fn background(drawing: &Drawing<'_>, pass: &speculum::plan::Pass) -> wgpu::Color {
    let [r, g, b] = drawing.background_of(pass);
    wgpu::Color {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: 1.0,
    }
}

/// Draws pass `id` into `target`: its objects and black mirrors, and each
/// child's mirror showing the child's texture.
fn draw_pass(
    drawing: &Drawing<'_>,
    rec: &mut Recording<'_>,
    id: usize,
    target: PassTarget<'_>,
    label: &str,
    children: &[ChildMirror],
) -> Result<(), GpuError> {
    let pass = &drawing.plan.passes()[id];
    rec.one_pass(target, label, |recorder| {
        recorder.use_pass(id)?;
        let opaque = DrawState {
            stencil: None,
            ..opaque_state(drawing, pass)
        };
        draw_opaque(drawing, recorder, pass, &opaque)?;
        for child in children {
            let index = drawing.layout.mirror(child.mirror);
            if let Some(prefiltered) = child.glossy {
                recorder.draw_glossy_mirror(index, &opaque, &child.binding, prefiltered)?;
            } else {
                recorder.draw_textured_mirror(index, &opaque, &child.binding)?;
            }
        }
        Ok(())
    })
}
