//! What selects a pipeline: the shader, the fixed-function draw state, the
//! sample count, the colour format and whether it draws two views
//! (multiview).
//!
//! ```text
//! shader      Scene (lit objects) | Mirror (flat polygon colour) | DepthReset (full screen, far depth)
//!             | TexturedMirror (reflection texture + surface) | GlossyMirror (the same, filtered by
//!             the GGX lobe) | GlossyPrefiltered (its taps blurred) | Surface (a shiny mirror's own
//!             surface)
//!             | SphereReflected | WaterRefracted | WaterMask (virtual vertices) | RayCast
//! raster      cull none/back; front face Ccw, or Cw when the pass's view mirrors the world
//!             (odd number of reflections: det(view) < 0)
//! depth       compare + write
//! stencil     compare + pass op (fail and depth-fail keep); reference set per draw;
//!             read and write masks 0xff
//! colour      write all or nothing, blend Replace | Modulate (dst * src)
//!             | ModulateConstant (dst * blend constant) | Add (dst + src)
//!             | ModulateConstantAdd (dst * blend constant + src)
//! multiview   one view, or two (view 0 the left eye with pass block binding 0, view 1 the
//!             right eye with binding 1)
//! ```

use crate::gpu::formats::DepthOrder;

/// Which shader a pipeline runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShaderKind {
    /// Objects with the pass's shading.
    Scene,
    /// Mirror polygons in a flat colour (front: `color`, back: `back_color`).
    Mirror,
    /// A full-screen triangle at the far depth of the given order, no vertex
    /// buffer; writes the pass block's background colour where the draw
    /// state writes colour.
    DepthReset(DepthOrder),
    /// A mirror polygon at the far depth of the given order (its screen
    /// position as drawn by the pass block, its depth the far value); the
    /// background colour where the draw state writes colour. The region
    /// fill and depth reset of a reflection over its mirror's pixels only.
    MirrorAtFar(DepthOrder),
    /// Mirror polygons showing a reflection texture (group 2), modulated by
    /// the drawable's colour (its reflectance), plus the mirror's weighted
    /// surface `(1 - mix) * S` (zero for a plain mirror).
    TexturedMirror,
    /// A glossy mirror (`roughness > 0`): as [`ShaderKind::TexturedMirror`]
    /// with the reflection filtered by the mirror's GGX lobe, widened by
    /// the distance read from the reflection's depth (`glossy.wgsl`,
    /// [`speculum::glossy_tap`]). Group 2 is `Layouts::glossy`.
    GlossyMirror,
    /// A rough glossy mirror ([`speculum::glossy_taps`] prefiltered): as
    /// [`ShaderKind::GlossyMirror`] with each tap read from the
    /// reflection's pyramid, blurred over its share of the lobe. Group 2 is
    /// `Layouts::glossy`.
    GlossyPrefiltered,
    /// A shiny mirror's own surface: `(1 - mix) * S` in front (`S` its base
    /// colour or bilinear texture sample, shaded like an object with the
    /// mirror's normal), `back_color` behind. The texture is group 2,
    /// binding 2 (`Layouts::surface`).
    Surface,
    /// Objects seen in a convex sphere mirror: each vertex moved to its
    /// virtual vertex (`curved.wgsl`), shaded as [`ShaderKind::Scene`].
    /// Needs the clip-distance shader variant.
    SphereReflected,
    /// Objects seen through a water surface: the part beyond it, each
    /// vertex moved to its refraction virtual vertex. Needs the
    /// clip-distance shader variant.
    WaterRefracted,
    /// A water rectangle's mask: discards pixels whose eye ray is totally
    /// internally reflected. Needs the clip-distance shader variant.
    WaterMask,
    /// A sphere mirror or water surface ray cast per pixel
    /// (`raycast.wgsl`): the exact surface point's depth and what its
    /// reflected (refracted) ray returns. Group 2 is the scene buffer
    /// (`Layouts::world`).
    RayCast,
}

impl ShaderKind {
    /// Whether the kind exists only in the clip-distance shader variant.
    pub fn needs_clip_distances(self) -> bool {
        matches!(
            self,
            ShaderKind::SphereReflected | ShaderKind::WaterRefracted | ShaderKind::WaterMask
        )
    }
}

/// Which faces are discarded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CullMode {
    /// Draw both sides.
    None,
    /// Discard back faces.
    Back,
}

/// A stencil test with what to do where it and the depth test pass (failing
/// fragments keep the stencil value).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct StencilMode {
    /// Compared as `reference compare stored`.
    pub compare: wgpu::CompareFunction,
    /// Applied where both tests pass.
    pub pass_op: wgpu::StencilOperation,
}

impl StencilMode {
    /// Test `reference == stored`, change nothing.
    pub const EQUAL: StencilMode = StencilMode {
        compare: wgpu::CompareFunction::Equal,
        pass_op: wgpu::StencilOperation::Keep,
    };
    /// Test `reference == stored`, then increment (clamped).
    pub const EQUAL_INCREMENT: StencilMode = StencilMode {
        compare: wgpu::CompareFunction::Equal,
        pass_op: wgpu::StencilOperation::IncrementClamp,
    };
    /// Test `reference == stored`, then decrement (clamped).
    pub const EQUAL_DECREMENT: StencilMode = StencilMode {
        compare: wgpu::CompareFunction::Equal,
        pass_op: wgpu::StencilOperation::DecrementClamp,
    };
    /// Always pass, write the reference.
    pub const REPLACE: StencilMode = StencilMode {
        compare: wgpu::CompareFunction::Always,
        pass_op: wgpu::StencilOperation::Replace,
    };
}

/// How a fragment's colour combines with the target's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BlendMode {
    /// Overwrite.
    Replace,
    /// `dst * src`: a mirror polygon drawn in its reflectance modulates the
    /// reflection already in the target.
    Modulate,
    /// `dst * constant`, with the constant set by
    /// `RenderPass::set_blend_constant`.
    ModulateConstant,
    /// `dst + src`, for accumulating weighted contributions.
    Add,
    /// `dst * constant + src`: a shiny mirror's close step, the reflection
    /// weighted by `mix * reflectance` (the constant) plus the weighted
    /// surface the shader outputs.
    ModulateConstantAdd,
}

impl BlendMode {
    pub(crate) fn state(self) -> Option<wgpu::BlendState> {
        use wgpu::{BlendComponent, BlendFactor as F, BlendOperation};
        let component = |src_factor, dst_factor| BlendComponent {
            src_factor,
            dst_factor,
            operation: BlendOperation::Add,
        };
        // Alpha is left as it is in the target (1 everywhere).
        let keep_alpha = component(F::Zero, F::One);
        match self {
            BlendMode::Replace => None,
            BlendMode::Modulate => Some(wgpu::BlendState {
                color: component(F::Zero, F::Src),
                alpha: keep_alpha,
            }),
            BlendMode::ModulateConstant => Some(wgpu::BlendState {
                color: component(F::Zero, F::Constant),
                alpha: keep_alpha,
            }),
            BlendMode::Add => Some(wgpu::BlendState {
                color: component(F::One, F::One),
                alpha: keep_alpha,
            }),
            BlendMode::ModulateConstantAdd => Some(wgpu::BlendState {
                color: component(F::One, F::Constant),
                alpha: keep_alpha,
            }),
        }
    }
}

/// The fixed-function state of a draw: everything in a pipeline but the
/// shader and the sample count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct DrawState {
    /// Face culling.
    pub cull: CullMode,
    /// Front faces are clockwise: set in passes whose view mirrors the world.
    pub flip_winding: bool,
    /// Depth test.
    pub depth_compare: wgpu::CompareFunction,
    /// Whether passing fragments write depth.
    pub depth_write: bool,
    /// Stencil test, or none (always pass, keep).
    pub stencil: Option<StencilMode>,
    /// Whether colour is written at all.
    pub color_write: bool,
    /// Colour blending.
    pub blend: BlendMode,
    /// Clip by the pass's world plane with a hardware clip distance
    /// (requires [`crate::Capabilities::clip_distances`]; ignored by the
    /// depth reset).
    pub clip_distance: bool,
}

impl DrawState {
    /// Opaque geometry: nearer-depth test and write, back faces culled, no
    /// stencil, colour replaced.
    pub fn opaque(depth: DepthOrder) -> DrawState {
        DrawState {
            cull: CullMode::Back,
            flip_winding: false,
            depth_compare: depth.nearer(),
            depth_write: true,
            stencil: None,
            color_write: true,
            blend: BlendMode::Replace,
            clip_distance: false,
        }
    }

    /// The same state without face culling. Scene objects are drawn so:
    /// they are surfaces, and where the near plane cuts into one the
    /// reference tracer sees the inside of its far wall (docs/scene-format.md,
    /// "Surfaces seen from inside").
    pub fn two_sided(self) -> DrawState {
        DrawState {
            cull: CullMode::None,
            ..self
        }
    }

    /// The depth reset: depth ALWAYS and written (to the far value), no
    /// colour, no culling, where `stencil` passes.
    pub fn depth_reset(stencil: Option<StencilMode>) -> DrawState {
        DrawState {
            cull: CullMode::None,
            flip_winding: false,
            depth_compare: wgpu::CompareFunction::Always,
            depth_write: true,
            stencil,
            color_write: false,
            blend: BlendMode::Replace,
            clip_distance: false,
        }
    }
}

/// Everything that selects a pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// The shader.
    pub shader: ShaderKind,
    /// Fixed-function state.
    pub state: DrawState,
    /// Samples per pixel: 1 or 4 (the target's).
    pub samples: u32,
    /// The colour target's format (see [`crate::is_color_target_format`]).
    pub format: wgpu::TextureFormat,
    /// A multiview pipeline of two views (`multiview_mask` 0b11, the
    /// multiview shader variant, group 0 holding both eyes' pass blocks):
    /// for the render passes of a stereo frame's layered target
    /// ([`crate::StereoMode::Multiview`]). Needs
    /// [`crate::Capabilities::multiview`] and one sample.
    pub multiview: bool,
}
