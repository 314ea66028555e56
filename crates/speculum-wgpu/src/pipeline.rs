//! Render pipelines, described by a [`PipelineKey`] and cached by it.
//!
//! ```text
//! shader      Scene (lit objects) | Mirror (flat polygon colour) | DepthReset (full screen, far depth)
//!             | TexturedMirror (reflection texture + surface) | Surface (a shiny mirror's own surface)
//! raster      cull none/back; front face Ccw, or Cw when the pass's view mirrors the world
//!             (odd number of reflections: det(view) < 0)
//! depth       compare + write; format Capabilities::depth_stencil_format()
//! stencil     compare + pass op (fail and depth-fail keep); reference set per draw;
//!             read and write masks 0xff
//! colour      Rgba8Unorm, write all or nothing, blend Replace | Modulate (dst * src)
//!             | ModulateConstant (dst * blend constant) | Add (dst + src)
//!             | ModulateConstantAdd (dst * blend constant + src)
//! samples     1 or 4
//! clipping    with clip distances: clip_distances[0] = dot(clip_plane, (p, 1)) and
//!             clip_distances[1..8] = dot(extra_clip[i], (p, 1)) in the vertex shader
//! ```
//!
//! Every pipeline shares one layout: group 0 is the pass block and group 1 the
//! drawable block, both with dynamic offsets (see [`crate::uniforms`]);
//! group 2 holds textures: for [`ShaderKind::TexturedMirror`] the
//! reflection (binding 0), its matrix (1) and the mirror's surface texture
//! (2), for [`ShaderKind::Surface`] the surface texture (binding 2) alone.

use std::collections::HashMap;

use crate::context::GpuContext;
use crate::depth_order::DepthOrder;
use crate::error::GpuError;
use crate::geometry::Vertex;
use crate::target::COLOR_FORMAT;
use crate::uniforms::{ObjectUniforms, PassUniforms};

const SCENE_WGSL: &str = include_str!("shaders/scene.wgsl");
const CURVED_WGSL: &str = include_str!("shaders/curved.wgsl");
const RAYCAST_WGSL: &str = include_str!("shaders/raycast.wgsl");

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
    /// Mirror polygons showing a reflection texture (group 2), modulated by
    /// the drawable's colour (its reflectance), plus the mirror's weighted
    /// surface `(1 - mix) * S` (zero for a plain mirror).
    TexturedMirror,
    /// A shiny mirror's own surface: `(1 - mix) * S` in front (`S` its base
    /// colour or bilinear texture sample, shaded like an object with the
    /// mirror's normal), `back_color` behind. The texture is group 2,
    /// binding 2 ([`Layouts::surface`]).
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
    /// ([`Layouts::world`]).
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
    fn state(self) -> Option<wgpu::BlendState> {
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
}

/// Bind group layouts shared by all pipelines.
#[derive(Debug)]
pub struct Layouts {
    /// Group 0: the pass block (dynamic offset).
    pub pass: wgpu::BindGroupLayout,
    /// Group 1: the drawable block (dynamic offset).
    pub object: wgpu::BindGroupLayout,
    /// Group 2 of [`ShaderKind::TexturedMirror`]: the reflection texture,
    /// its projective texture matrix and the mirror's surface texture.
    pub texture: wgpu::BindGroupLayout,
    /// Group 2 of [`ShaderKind::Surface`]: the surface texture at binding 2.
    pub surface: wgpu::BindGroupLayout,
    /// Group 2 of [`ShaderKind::RayCast`]: the scene buffer at binding 3
    /// (read-only storage, fragment stage); `None` on a device without
    /// storage buffers in fragment shaders (some GL ES 3.0 drivers), which
    /// cannot ray cast but draws everything else.
    pub world: Option<wgpu::BindGroupLayout>,
    pipeline: wgpu::PipelineLayout,
    world_pipeline: Option<wgpu::PipelineLayout>,
    textured_pipeline: wgpu::PipelineLayout,
    surface_pipeline: wgpu::PipelineLayout,
}

impl Layouts {
    fn new(device: &wgpu::Device) -> Layouts {
        let uniform_layout = |label, size: usize, visibility| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries: &[wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(size as u64),
                    },
                    count: None,
                }],
            })
        };
        let pass = uniform_layout(
            "speculum pass uniforms layout",
            core::mem::size_of::<PassUniforms>(),
            wgpu::ShaderStages::VERTEX_FRAGMENT,
        );
        let object = uniform_layout(
            "speculum object uniforms layout",
            core::mem::size_of::<ObjectUniforms>(),
            wgpu::ShaderStages::FRAGMENT,
        );
        let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("speculum pipeline layout"),
            bind_group_layouts: &[Some(&pass), Some(&object)],
            immediate_size: 0,
        });
        let texture_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let texture = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("speculum reflection texture layout"),
            entries: &[
                texture_entry(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(64),
                    },
                    count: None,
                },
                texture_entry(2),
            ],
        });
        let surface = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("speculum surface texture layout"),
            entries: &[texture_entry(2)],
        });
        let world = (device.limits().max_storage_buffers_per_shader_stage > 0).then(|| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("speculum ray-cast scene layout"),
                entries: &[wgpu::BindGroupLayoutEntry {
                    binding: 3,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(48),
                    },
                    count: None,
                }],
            })
        });
        let world_pipeline = world.as_ref().map(|world| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("speculum ray-cast pipeline layout"),
                bind_group_layouts: &[Some(&pass), Some(&object), Some(world)],
                immediate_size: 0,
            })
        });
        let surface_pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("speculum surface pipeline layout"),
            bind_group_layouts: &[Some(&pass), Some(&object), Some(&surface)],
            immediate_size: 0,
        });
        let textured_pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("speculum textured mirror pipeline layout"),
            bind_group_layouts: &[Some(&pass), Some(&object), Some(&texture)],
            immediate_size: 0,
        });
        Layouts {
            pass,
            object,
            texture,
            surface,
            world,
            pipeline,
            world_pipeline,
            textured_pipeline,
            surface_pipeline,
        }
    }
}

/// The WGSL source, with or without hardware clip distances (the curved
/// draws' entry points, `curved.wgsl`, only with them).
pub fn scene_shader_source(clip_distances: bool) -> String {
    shader_source(clip_distances, false)
}

/// [`scene_shader_source`] with the ray-cast fragment shader run per sample
/// (`@interpolate(perspective, sample)`): for [`ShaderKind::RayCast`] into
/// multisampled targets on devices with sample-rate shading
/// ([`crate::Capabilities::sample_shading`]).
pub fn sampled_shader_source(clip_distances: bool) -> String {
    shader_source(clip_distances, true)
}

fn shader_source(clip_distances: bool, sampled: bool) -> String {
    let (enable, member, write) = if clip_distances {
        (
            "enable clip_distances;",
            "@builtin(clip_distances) clip: array<f32, 8>,",
            "out.clip[0] = dot(pass_u.clip_plane, world); \
             for (var i = 0u; i < 7u; i++) { out.clip[i + 1u] = dot(pass_u.extra_clip[i], world); }",
        )
    } else {
        ("", "", "")
    };
    let sample_at = if sampled {
        "@interpolate(perspective, sample)"
    } else {
        ""
    };
    let mut source = [SCENE_WGSL, RAYCAST_WGSL]
        .concat()
        .replace("//!CLIP_ENABLE", enable)
        .replace("//!CLIP_MEMBER", member)
        .replace("//!CLIP_WRITE", write)
        .replace("//!SAMPLE_AT", sample_at);
    if clip_distances {
        source.push_str(CURVED_WGSL);
    }
    source
}

/// Pipelines by key, built on first use.
#[derive(Debug)]
pub struct PipelineCache {
    ctx: GpuContext,
    layouts: Layouts,
    plain: wgpu::ShaderModule,
    clipped: Option<wgpu::ShaderModule>,
    /// [`sampled_shader_source`] without and with clip distances, compiled
    /// on first use.
    sampled: [Option<wgpu::ShaderModule>; 2],
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
}

impl PipelineCache {
    /// Compiles the shaders (the clip-distance variant only where the device
    /// has the feature).
    pub fn new(ctx: &GpuContext) -> Result<PipelineCache, GpuError> {
        let module = |clip: bool, label| {
            ctx.scoped("compile scene shader", |device| {
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Wgsl(scene_shader_source(clip).into()),
                })
            })
        };
        let plain = module(false, "speculum scene shader")?;
        let clipped = if ctx.capabilities().clip_distances {
            Some(module(true, "speculum scene shader with clip distances")?)
        } else {
            None
        };
        let layouts = ctx.scoped("create pipeline layout", Layouts::new)?;
        Ok(PipelineCache {
            ctx: ctx.clone(),
            layouts,
            plain,
            clipped,
            sampled: [None, None],
            pipelines: HashMap::new(),
        })
    }

    /// The shared bind group layouts.
    pub fn layouts(&self) -> &Layouts {
        &self.layouts
    }

    /// Number of pipelines built so far.
    pub fn len(&self) -> usize {
        self.pipelines.len()
    }

    /// Whether no pipeline has been built yet.
    pub fn is_empty(&self) -> bool {
        self.pipelines.is_empty()
    }

    /// The pipeline for `key`, built on first use. Returns a handle (cheap to
    /// clone; wgpu keeps pipelines alive while a pass uses them).
    pub fn get(&mut self, key: &PipelineKey) -> Result<wgpu::RenderPipeline, GpuError> {
        if let Some(p) = self.pipelines.get(key) {
            return Ok(p.clone());
        }
        if self.per_sample(key) {
            let clip = usize::from(key.state.clip_distance);
            if self.sampled[clip].is_none() {
                let module = self.ctx.scoped("compile sampled scene shader", |device| {
                    device.create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some("speculum scene shader, ray cast per sample"),
                        source: wgpu::ShaderSource::Wgsl(sampled_shader_source(clip == 1).into()),
                    })
                })?;
                self.sampled[clip] = Some(module);
            }
        }
        let pipeline = self.build(key)?;
        self.pipelines.insert(*key, pipeline.clone());
        Ok(pipeline)
    }

    /// Whether `key`'s fragment shader runs per sample: a ray cast into a
    /// multisampled target on a device with sample-rate shading.
    fn per_sample(&self, key: &PipelineKey) -> bool {
        key.shader == ShaderKind::RayCast
            && key.samples > 1
            && self.ctx.capabilities().sample_shading
    }

    fn build(&self, key: &PipelineKey) -> Result<wgpu::RenderPipeline, GpuError> {
        if key.samples != 1 && key.samples != 4 {
            return Err(GpuError::UnsupportedMsaa {
                samples: key.samples,
            });
        }
        if key.samples == 4 && !self.ctx.capabilities().msaa4 {
            return Err(GpuError::UnsupportedMsaa { samples: 4 });
        }
        let clip = (key.state.clip_distance && !matches!(key.shader, ShaderKind::DepthReset(_)))
            || key.shader.needs_clip_distances();
        let module = match (clip, &self.clipped) {
            _ if self.per_sample(key) => {
                self.sampled[usize::from(clip)]
                    .as_ref()
                    .ok_or_else(|| GpuError::InvalidInput {
                        what: "pipeline".into(),
                        reason: "the per-sample shader was not compiled".into(),
                    })?
            }
            (false, _) => &self.plain,
            (true, Some(m)) => m,
            (true, None) => {
                return Err(GpuError::InvalidInput {
                    what: "pipeline clip_distance".into(),
                    reason: "the device was created without Features::CLIP_DISTANCES".into(),
                });
            }
        };
        let (vs, fs) = match key.shader {
            ShaderKind::Scene => ("vs_scene", "fs_scene"),
            ShaderKind::Mirror => ("vs_scene", "fs_mirror"),
            ShaderKind::DepthReset(_) => ("vs_fullscreen", "fs_depth_reset"),
            ShaderKind::TexturedMirror => ("vs_textured", "fs_textured"),
            ShaderKind::Surface => ("vs_surface", "fs_surface"),
            ShaderKind::SphereReflected => ("vs_sphere_reflected", "fs_scene"),
            ShaderKind::WaterRefracted => ("vs_water_refracted", "fs_scene"),
            ShaderKind::WaterMask => ("vs_surface", "fs_water_mask"),
            ShaderKind::RayCast => ("vs_raycast", "fs_raycast"),
        };
        let layout = match key.shader {
            ShaderKind::TexturedMirror => &self.layouts.textured_pipeline,
            ShaderKind::Surface => &self.layouts.surface_pipeline,
            ShaderKind::RayCast => self
                .layouts
                .world_pipeline
                .as_ref()
                .ok_or_else(|| crate::raycast::no_storage_buffers(&self.ctx))?,
            _ => &self.layouts.pipeline,
        };
        let far_constant;
        let constants: &[(&str, f64)] = match key.shader {
            ShaderKind::DepthReset(order) => {
                far_constant = [("FAR_DEPTH", f64::from(order.far()))];
                &far_constant
            }
            _ => &[],
        };
        let vertex_buffers: &[Option<wgpu::VertexBufferLayout<'_>>] = match key.shader {
            ShaderKind::DepthReset(_) => &[],
            _ => &[Some(Vertex::LAYOUT)],
        };
        let stencil_face = match key.state.stencil {
            None => wgpu::StencilFaceState::IGNORE,
            Some(s) => wgpu::StencilFaceState {
                compare: s.compare,
                fail_op: wgpu::StencilOperation::Keep,
                depth_fail_op: wgpu::StencilOperation::Keep,
                pass_op: s.pass_op,
            },
        };
        let label = format!("speculum pipeline {key:?}");
        self.ctx.scoped("create render pipeline", |device| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(&label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(vs),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        ..Default::default()
                    },
                    buffers: vertex_buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    strip_index_format: None,
                    front_face: if key.state.flip_winding {
                        wgpu::FrontFace::Cw
                    } else {
                        wgpu::FrontFace::Ccw
                    },
                    cull_mode: match key.state.cull {
                        CullMode::None => None,
                        CullMode::Back => Some(wgpu::Face::Back),
                    },
                    unclipped_depth: false,
                    polygon_mode: wgpu::PolygonMode::Fill,
                    conservative: false,
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: self.ctx.capabilities().depth_stencil_format(),
                    depth_write_enabled: Some(key.state.depth_write),
                    depth_compare: Some(key.state.depth_compare),
                    stencil: wgpu::StencilState {
                        front: stencil_face,
                        back: stencil_face,
                        read_mask: 0xff,
                        write_mask: 0xff,
                    },
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: key.samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fs),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        ..Default::default()
                    },
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend: key.state.blend.state(),
                        write_mask: if key.state.color_write {
                            wgpu::ColorWrites::ALL
                        } else {
                            wgpu::ColorWrites::empty()
                        },
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_variants_parse_and_validate_with_naga() {
        // Both WGSL variants go through naga's parser and validator on the CPU
        // (no adapter needed), with the capabilities the variant needs.
        use wgpu::naga::valid::{Capabilities, ValidationFlags, Validator};
        for (clip, sampled) in [(false, false), (true, false), (false, true), (true, true)] {
            let source = shader_source(clip, sampled);
            assert_eq!(source.contains("interpolate(perspective, sample)"), sampled);
            assert!(!source.contains("//!SAMPLE_AT"), "unreplaced marker");
            assert_eq!(source.contains("clip_distances"), clip);
            assert!(!source.contains("//!CLIP"), "unreplaced marker");
            let module = wgpu::naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("clip={clip}: {}", e.emit_to_string(&source)));
            let mut caps = if clip {
                Capabilities::CLIP_DISTANCES
            } else {
                Capabilities::empty()
            };
            if sampled {
                caps |= Capabilities::MULTISAMPLED_SHADING;
            }
            Validator::new(ValidationFlags::all(), caps)
                .validate(&module)
                .unwrap_or_else(|e| panic!("clip={clip}: {e:?}"));
            for entry in [
                "vs_scene",
                "fs_scene",
                "fs_mirror",
                "vs_fullscreen",
                "fs_depth_reset",
                "vs_textured",
                "fs_textured",
                "vs_surface",
                "fs_surface",
                "vs_raycast",
                "fs_raycast",
            ] {
                assert!(
                    module.entry_points.iter().any(|e| e.name == entry),
                    "{entry}"
                );
            }
            for entry in ["vs_sphere_reflected", "vs_water_refracted", "fs_water_mask"] {
                assert_eq!(
                    module.entry_points.iter().any(|e| e.name == entry),
                    clip,
                    "{entry}"
                );
            }
        }
    }
}
