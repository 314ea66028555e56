//! Recording draws into one render pass: the primitive operations that a plan
//! executor strings together.
//!
//! ```text
//! use_pass(i)            bind pass block i (camera, projection, clip plane, shading); in a
//!                        multiview pass of n blocks per eye, block i for the left eye (view 0)
//!                        and block n + i for the right eye (view 1)
//! set_scissor(r)         restrict to a pixel rectangle (top-left origin)
//! set_stencil_reference  the reference the stencil tests and REPLACE use
//! draw_object(k, s)      object k with the Scene shader and draw state s
//! draw_mirror(m, s)      mirror polygon m with the Mirror shader
//! begin/end_occlusion_query(q)  count the samples of the draws between into query q
//! draw_mirror_surface    mirror polygon m's shiny surface with the Surface shader
//! reset_depth(order, s)  full-screen far depth where the stencil state s passes
//! fill_background(o, s)  the same, also writing the pass block's background colour
//! ```
//!
//! Errors (a pipeline that fails to build, an index out of range) are returned
//! from the call; wgpu validation errors of the recorded commands are reported
//! when the frame is submitted (see [`crate::Renderer::record_frame`]).

use speculum::ScissorRect;
use speculum::glam::UVec2;

use crate::draw::gpu_scene::GpuScene;
use crate::draw::pipeline::{PipelineCache, TWO_VIEWS};
use crate::draw::state::{DrawState, PipelineKey, ShaderKind, StencilMode};
use crate::error::GpuError;
use crate::gpu::formats::DepthOrder;
use crate::gpu::uniform_array::UniformArray;

/// What a render pass draws into: the colour attachment (with its resolve
/// target under MSAA) and the depth-stencil attachment, with what they
/// start from. A multiview pass ([`PassInputs::right_eye_blocks`]) draws
/// into two-layer array views of both.
#[derive(Debug)]
pub struct PassTarget<'t> {
    /// The colour attachment.
    pub color: wgpu::RenderPassColorAttachment<'t>,
    /// The depth-stencil attachment.
    pub depth_stencil: wgpu::RenderPassDepthStencilAttachment<'t>,
    /// The colour format (pipelines are built for it).
    pub format: wgpu::TextureFormat,
    /// Samples per pixel of both attachments.
    pub samples: u32,
    /// The part of the attachments drawn into, from their top-left corner:
    /// the viewport and the largest scissor (attachments may be larger).
    pub size: (u32, u32),
    /// The occlusion query set the pass's
    /// [`Recorder::begin_occlusion_query`] counts into, if any.
    pub occlusion_queries: Option<&'t wgpu::QuerySet>,
}

/// What the draws of one render pass read: the drawables, the pass blocks
/// and the pipelines.
#[derive(Debug)]
pub struct PassInputs<'r> {
    /// Pipelines by key.
    pub pipelines: &'r mut PipelineCache,
    /// The uploaded drawables.
    pub scene: &'r GpuScene,
    /// The pass blocks.
    pub pass_uniforms: &'r UniformArray,
    /// Group 0: `pass_uniforms` bound with a dynamic offset (two, of the
    /// same buffer, in a multiview pass).
    pub pass_bind_group: &'r wgpu::BindGroup,
    /// A multiview pass of two views (layer 0 the left eye, layer 1 the
    /// right): the number of the left eye's blocks, which come first in
    /// `pass_uniforms`, the right eye's after them, pass for pass. The
    /// pipelines are then multiview ([`PipelineKey::multiview`]) and
    /// `pass_bind_group` of [`crate::low_level::Layouts::pass_multiview`].
    /// `None` for a pass of one view.
    pub right_eye_blocks: Option<usize>,
}

/// Draws into an open render pass.
#[derive(Debug)]
pub struct Recorder<'r> {
    pub(crate) pass: wgpu::RenderPass<'r>,
    pub(crate) pipelines: &'r mut PipelineCache,
    pub(crate) scene: &'r GpuScene,
    pub(crate) pass_uniforms: &'r UniformArray,
    pub(crate) pass_bind_group: &'r wgpu::BindGroup,
    pub(crate) right_eye_blocks: Option<usize>,
    pub(crate) samples: u32,
    pub(crate) format: wgpu::TextureFormat,
    pub(crate) size: (u32, u32),
    pub(crate) current_pass: Option<usize>,
}

impl<'r> Recorder<'r> {
    /// Begins a render pass on `encoder` into `target`, viewport and
    /// scissor the target's `size`, timed by `timestamps` if given.
    pub fn begin(
        encoder: &'r mut wgpu::CommandEncoder,
        target: PassTarget<'_>,
        inputs: PassInputs<'r>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> Recorder<'r> {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("speculum render pass"),
            color_attachments: &[Some(target.color)],
            depth_stencil_attachment: Some(target.depth_stencil),
            timestamp_writes: timestamps,
            occlusion_query_set: target.occlusion_queries,
            multiview_mask: inputs.right_eye_blocks.map(|_| TWO_VIEWS),
        });
        let (w, h) = target.size;
        pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
        let mut recorder = Recorder {
            pass,
            pipelines: inputs.pipelines,
            scene: inputs.scene,
            pass_uniforms: inputs.pass_uniforms,
            pass_bind_group: inputs.pass_bind_group,
            right_eye_blocks: inputs.right_eye_blocks,
            samples: target.samples,
            format: target.format,
            size: target.size,
            current_pass: None,
        };
        recorder.clear_scissor();
        recorder
    }

    /// Ends the render pass. wgpu's GL backend resolves multisampled
    /// targets with a framebuffer blit, which the scissor test still clips:
    /// the pass ends with the whole drawn area as scissor.
    pub fn end(mut self) {
        self.clear_scissor();
    }
}

impl Recorder<'_> {
    /// Counts the samples of the following draws that pass the depth and
    /// stencil tests into query `index` of the pass's occlusion query set
    /// (see [`PassTarget::occlusion_queries`]), until
    /// [`Recorder::end_occlusion_query`].
    pub fn begin_occlusion_query(&mut self, index: u32) {
        self.pass.begin_occlusion_query(index);
    }

    /// Ends the occlusion query begun last.
    pub fn end_occlusion_query(&mut self) {
        self.pass.end_occlusion_query();
    }

    /// Binds pass block `index` for the following draws: in a multiview
    /// pass of `n` blocks per eye, block `index` for the left eye and
    /// block `n + index` for the right.
    pub fn use_pass(&mut self, index: usize) -> Result<(), GpuError> {
        let offset = |block: usize| {
            self.pass_uniforms
                .offset(block)
                .ok_or_else(|| GpuError::InvalidInput {
                    what: format!("pass {index}"),
                    reason: format!(
                        "block {block} was asked for and only {} pass blocks were uploaded",
                        self.pass_uniforms.len()
                    ),
                })
        };
        match self.right_eye_blocks {
            None => {
                let left = offset(index)?;
                self.pass.set_bind_group(0, self.pass_bind_group, &[left]);
            }
            Some(n) => {
                let both = [offset(index)?, offset(n + index)?];
                self.pass.set_bind_group(0, self.pass_bind_group, &both);
            }
        }
        self.current_pass = Some(index);
        Ok(())
    }

    /// Restricts the following draws to `rect`, clamped to the target, and
    /// returns `true`. When the clamped rectangle is empty, the scissor is
    /// left as it was and `false` tells the caller to skip the draws meant
    /// for it (wgpu has no empty scissor).
    pub fn set_scissor(&mut self, rect: ScissorRect) -> bool {
        let (w, h) = self.size;
        let Some(r) = rect.clamped(UVec2::new(w, h)) else {
            return false;
        };
        self.pass.set_scissor_rect(r.x, r.y, r.width, r.height);
        true
    }

    /// Resets the scissor to the whole target.
    pub fn clear_scissor(&mut self) {
        self.pass.set_scissor_rect(0, 0, self.size.0, self.size.1);
    }

    /// The stencil reference for the following draws.
    pub fn set_stencil_reference(&mut self, reference: u32) {
        self.pass.set_stencil_reference(reference);
    }

    /// The blend constant used by [`crate::low_level::BlendMode::ModulateConstant`].
    pub fn set_blend_constant(&mut self, rgb: [f32; 3]) {
        self.pass.set_blend_constant(wgpu::Color {
            r: f64::from(rgb[0]),
            g: f64::from(rgb[1]),
            b: f64::from(rgb[2]),
            a: 1.0,
        });
    }

    /// Draws object `index` with the Scene shader.
    pub fn draw_object(&mut self, index: usize, state: &DrawState) -> Result<(), GpuError> {
        if index >= self.scene.object_count() {
            return Err(GpuError::InvalidInput {
                what: format!("object {index}"),
                reason: format!("the scene has {} objects", self.scene.object_count()),
            });
        }
        self.draw_drawable(index, ShaderKind::Scene, state)
    }

    /// Draws object `index` with `shader` (one that takes the object
    /// vertex layout: [`ShaderKind::Scene`], [`ShaderKind::SphereReflected`],
    /// [`ShaderKind::WaterRefracted`], [`ShaderKind::RayCast`], which binds
    /// the scene buffer of [`crate::low_level::GpuScene::set_ray_cast_scene`]).
    pub fn draw_object_as(
        &mut self,
        index: usize,
        shader: ShaderKind,
        state: &DrawState,
    ) -> Result<(), GpuError> {
        if index >= self.scene.object_count() {
            return Err(GpuError::InvalidInput {
                what: format!("object {index}"),
                reason: format!("the scene has {} objects", self.scene.object_count()),
            });
        }
        if shader == ShaderKind::RayCast {
            let group =
                self.scene
                    .ray_cast_bind_group
                    .as_ref()
                    .ok_or_else(|| GpuError::InvalidInput {
                        what: format!("object {index}"),
                        reason: "drawn ray cast before GpuScene::set_ray_cast_scene".into(),
                    })?;
            self.pass.set_bind_group(2, group, &[]);
        }
        self.draw_drawable(index, shader, state)
    }

    /// Draws mirror drawable `index` with `shader` (one that needs no
    /// group 2: [`ShaderKind::Mirror`], [`ShaderKind::WaterMask`]).
    pub fn draw_mirror_as(
        &mut self,
        index: usize,
        shader: ShaderKind,
        state: &DrawState,
    ) -> Result<(), GpuError> {
        let drawable = self.mirror_drawable(index)?;
        self.draw_drawable(drawable, shader, state)
    }

    /// The drawable of mirror `index`, or an error naming it.
    fn mirror_drawable(&self, index: usize) -> Result<usize, GpuError> {
        if index >= self.scene.mirror_count() {
            return Err(GpuError::InvalidInput {
                what: format!("mirror {index}"),
                reason: format!("the scene has {} mirrors", self.scene.mirror_count()),
            });
        }
        Ok(self.scene.object_count() + index)
    }

    /// Draws mirror polygon `index` with the Mirror shader (front: its
    /// colour, back: black).
    pub fn draw_mirror(&mut self, index: usize, state: &DrawState) -> Result<(), GpuError> {
        self.draw_mirror_as(index, ShaderKind::Mirror, state)
    }

    /// Draws mirror polygon `index` showing the reflection texture bound by
    /// `texture` (a bind group of [`crate::draw::pipeline::Layouts::texture`], see
    /// `technique::texture`), modulated by the mirror's
    /// colour.
    pub fn draw_textured_mirror(
        &mut self,
        index: usize,
        state: &DrawState,
        texture: &wgpu::BindGroup,
    ) -> Result<(), GpuError> {
        let drawable = self.mirror_drawable(index)?;
        self.pass.set_bind_group(2, texture, &[]);
        self.draw_drawable(drawable, ShaderKind::TexturedMirror, state)
    }

    /// Draws mirror polygon `index` as a glossy mirror
    /// ([`ShaderKind::GlossyMirror`], or [`ShaderKind::GlossyPrefiltered`]
    /// where `prefiltered`: [`speculum::glossy_taps`]) with `texture` as
    /// group 2 (the reflection's colour, depth and pyramid, the mirror's
    /// surface, the filter's uniforms: `Layouts::glossy`).
    pub fn draw_glossy_mirror(
        &mut self,
        index: usize,
        state: &DrawState,
        texture: &wgpu::BindGroup,
        prefiltered: bool,
    ) -> Result<(), GpuError> {
        let drawable = self.mirror_drawable(index)?;
        self.pass.set_bind_group(2, texture, &[]);
        let kind = if prefiltered {
            ShaderKind::GlossyPrefiltered
        } else {
            ShaderKind::GlossyMirror
        };
        self.draw_drawable(drawable, kind, state)
    }

    /// Draws mirror polygon `index` with the Surface shader: in front
    /// `(1 - mix) * S`, its shiny surface (uploaded with
    /// [`crate::low_level::GpuScene::upload_with_surfaces`]; zero for a mirror without
    /// one) shaded with the pass's shading, behind its back colour (black).
    /// With [`crate::low_level::BlendMode::ModulateConstantAdd`] and the blend constant
    /// `mix * reflectance` this is a shiny mirror's close step.
    pub fn draw_mirror_surface(&mut self, index: usize, state: &DrawState) -> Result<(), GpuError> {
        let drawable = self.mirror_drawable(index)?;
        let Some(group) = self.scene.surface_bind_groups.get(index) else {
            return Err(GpuError::InvalidInput {
                what: format!("mirror {index}"),
                reason: "has no surface bind group".into(),
            });
        };
        self.pass.set_bind_group(2, group, &[]);
        self.draw_drawable(drawable, ShaderKind::Surface, state)
    }

    /// A full-screen triangle at the far depth of `order` with `state`
    /// (colour: the pass block's background), over the scissor rectangle.
    pub fn draw_full_screen(
        &mut self,
        order: DepthOrder,
        state: &DrawState,
    ) -> Result<(), GpuError> {
        self.full_screen(order, *state)
    }

    /// Writes the far depth of `order` over the scissor rectangle where
    /// `stencil` passes (with the current stencil reference).
    pub fn reset_depth(
        &mut self,
        order: DepthOrder,
        stencil: Option<StencilMode>,
    ) -> Result<(), GpuError> {
        self.full_screen(order, DrawState::depth_reset(stencil))
    }

    /// Like [`Recorder::reset_depth`], and also writes the current pass
    /// block's background colour: a reflection pass starts from its
    /// background inside its mirror.
    pub fn fill_background(
        &mut self,
        order: DepthOrder,
        stencil: Option<StencilMode>,
    ) -> Result<(), GpuError> {
        let state = DrawState {
            color_write: true,
            ..DrawState::depth_reset(stencil)
        };
        self.full_screen(order, state)
    }

    /// Writes the far depth of `order` over mirror drawable `index` (drawn
    /// with the current pass block) where `stencil` passes: the depth reset
    /// of a reflection over its mirror's pixels only.
    pub fn reset_mirror_depth(
        &mut self,
        index: usize,
        order: DepthOrder,
        stencil: Option<StencilMode>,
    ) -> Result<(), GpuError> {
        self.draw_mirror_as(
            index,
            ShaderKind::MirrorAtFar(order),
            &DrawState::depth_reset(stencil),
        )
    }

    /// Like [`Recorder::reset_mirror_depth`], and also writes the current
    /// pass block's background colour: a reflection starts from its
    /// background inside its mirror.
    pub fn fill_mirror(
        &mut self,
        index: usize,
        order: DepthOrder,
        stencil: Option<StencilMode>,
    ) -> Result<(), GpuError> {
        let state = DrawState {
            color_write: true,
            ..DrawState::depth_reset(stencil)
        };
        self.draw_mirror_as(index, ShaderKind::MirrorAtFar(order), &state)
    }

    fn full_screen(&mut self, order: DepthOrder, state: DrawState) -> Result<(), GpuError> {
        let key = PipelineKey {
            shader: ShaderKind::DepthReset(order),
            state,
            samples: self.samples,
            format: self.format,
            multiview: self.right_eye_blocks.is_some(),
        };
        let pipeline = self.pipelines.get(&key)?;
        self.require_pass()?;
        self.pass.set_pipeline(&pipeline);
        // The object group is part of the layout; any block will do.
        self.pass
            .set_bind_group(1, &self.scene.color_bind_group, &[0]);
        self.pass.draw(0..3, 0..1);
        Ok(())
    }

    fn require_pass(&self) -> Result<(), GpuError> {
        self.current_pass.map(|_| ()).ok_or(GpuError::InvalidInput {
            what: "recorder".into(),
            reason: "use_pass must be called before drawing".into(),
        })
    }

    fn draw_drawable(
        &mut self,
        drawable: usize,
        shader: ShaderKind,
        state: &DrawState,
    ) -> Result<(), GpuError> {
        self.require_pass()?;
        let key = PipelineKey {
            shader,
            state: *state,
            samples: self.samples,
            format: self.format,
            multiview: self.right_eye_blocks.is_some(),
        };
        let pipeline = self.pipelines.get(&key)?;
        let (Some(range), Some(offset)) = (
            self.scene.range(drawable),
            self.scene.colors.offset(drawable),
        ) else {
            return Err(GpuError::InvalidInput {
                what: format!("drawable {drawable}"),
                reason: "not in the uploaded scene".into(),
            });
        };
        if range.index_count == 0 {
            return Ok(());
        }
        self.pass.set_pipeline(&pipeline);
        self.pass
            .set_bind_group(1, &self.scene.color_bind_group, &[offset]);
        self.pass
            .set_vertex_buffer(0, self.scene.vertices.slice(..));
        self.pass
            .set_index_buffer(self.scene.indices.slice(..), wgpu::IndexFormat::Uint32);
        self.pass.draw_indexed(
            range.first_index..range.first_index + range.index_count,
            range.base_vertex,
            0..1,
        );
        Ok(())
    }
}
