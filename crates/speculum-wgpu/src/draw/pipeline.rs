//! Render pipelines, built on first use and cached by their
//! [`PipelineKey`], and the bind group layouts they share.
//!
//! ```text
//! depth       format Capabilities::depth_stencil_format()
//! colour      the key's format (the renderer's own targets: COLOR_FORMAT)
//! samples     1 or 4
//! clipping    with clip distances: clip_distances[0] = dot(clip_plane, (p, 1)) and
//!             clip_distances[1..8] = dot(extra_clip[i], (p, 1)) in the vertex shader
//! ```
//!
//! Every pipeline shares one layout: group 0 is the pass block and group 1 the
//! drawable block, both with dynamic offsets (see [`crate::draw::blocks`]);
//! group 2 holds textures: for [`ShaderKind::TexturedMirror`] the
//! reflection (binding 0), its matrix and size (1) and the mirror's surface texture
//! (2), for [`ShaderKind::GlossyMirror`] the reflection (0), the surface texture
//! (2), the filter's uniforms (4) and the reflection's depth (5), for
//! [`ShaderKind::Surface`] the surface texture (binding 2) alone.
//!
//! A multiview pipeline ([`PipelineKey::multiview`]) has the same groups
//! but for group 0, which holds two pass blocks, the left eye's (binding 0)
//! and the right eye's (binding 1), both with dynamic offsets
//! ([`Layouts::pass_multiview`]); it runs the multiview shader variant
//! ([`multiview_shader_source`]) with `multiview_mask` 0b11.

use std::collections::HashMap;
use std::num::NonZeroU32;

use crate::draw::blocks::{ObjectUniforms, PassUniforms};
use crate::draw::mesh::Vertex;
use crate::draw::shaders::{multiview_shader_source, sampled_shader_source, scene_shader_source};
use crate::draw::state::{CullMode, PipelineKey, ShaderKind};
use crate::error::GpuError;
use crate::gpu::context::GpuContext;

/// Bind group layouts shared by all pipelines.
#[derive(Debug)]
pub struct Layouts {
    /// Group 0: the pass block (dynamic offset).
    pub pass: wgpu::BindGroupLayout,
    /// Group 0 of multiview pipelines: the left eye's pass block (binding
    /// 0) and the right eye's (binding 1), each with a dynamic offset;
    /// `None` on a device without `Features::MULTIVIEW`.
    pub pass_multiview: Option<wgpu::BindGroupLayout>,
    /// Group 1: the drawable block (dynamic offset).
    pub object: wgpu::BindGroupLayout,
    /// Group 2 of [`ShaderKind::TexturedMirror`]: the reflection texture,
    /// its projective texture matrix and the mirror's surface texture.
    pub texture: wgpu::BindGroupLayout,
    /// Group 2 of [`ShaderKind::GlossyMirror`]: the reflection texture (0),
    /// the mirror's surface texture (2), the filter's uniforms (4,
    /// `GlossyUniforms` in `glossy.wgsl`), the reflection's depth (5) and
    /// its pyramid (6).
    pub glossy: wgpu::BindGroupLayout,
    /// Group 2 of [`ShaderKind::Surface`]: the surface texture at binding 2.
    pub surface: wgpu::BindGroupLayout,
    /// Group 2 of [`ShaderKind::RayCast`]: the scene buffer at binding 3
    /// (read-only storage, fragment stage); `None` on a device without
    /// storage buffers in fragment shaders (some GL ES 3.0 drivers), which
    /// cannot ray cast but draws everything else.
    pub world: Option<wgpu::BindGroupLayout>,
    /// The pipeline layouts with `pass` as group 0.
    pipelines: PipelineLayouts,
    /// The same with `pass_multiview` as group 0.
    multiview_pipelines: Option<PipelineLayouts>,
}

/// The pipeline layouts of one group 0: by shader kind, the groups their
/// shaders bind.
#[derive(Debug)]
struct PipelineLayouts {
    plain: wgpu::PipelineLayout,
    world: Option<wgpu::PipelineLayout>,
    textured: wgpu::PipelineLayout,
    glossy: wgpu::PipelineLayout,
    surface: wgpu::PipelineLayout,
}

/// The group layouts a pipeline layout is made of: group 1 and each
/// kind's group 2.
struct Groups<'a> {
    object: &'a wgpu::BindGroupLayout,
    texture: &'a wgpu::BindGroupLayout,
    glossy: &'a wgpu::BindGroupLayout,
    surface: &'a wgpu::BindGroupLayout,
    world: Option<&'a wgpu::BindGroupLayout>,
}

impl PipelineLayouts {
    /// The layouts of `pass` (group 0) with `groups`, labelled with
    /// `label` (`""` or `"multiview "`).
    fn new(
        ctx: &GpuContext,
        pass: &wgpu::BindGroupLayout,
        groups: &Groups<'_>,
        label: &str,
    ) -> PipelineLayouts {
        let layout = |kind: &str, third: Option<&wgpu::BindGroupLayout>| {
            let label = format!("speculum {label}{kind}pipeline layout");
            ctx.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(&label),
                bind_group_layouts: &[Some(pass), Some(groups.object), third],
                immediate_size: 0,
            })
        };
        PipelineLayouts {
            plain: layout("", None),
            world: groups.world.map(|world| layout("ray-cast ", Some(world))),
            textured: layout("textured mirror ", Some(groups.texture)),
            glossy: layout("glossy mirror ", Some(groups.glossy)),
            surface: layout("surface ", Some(groups.surface)),
        }
    }
}

impl Layouts {
    fn new(ctx: &GpuContext) -> Layouts {
        let uniform_layout = |label, size: usize, visibility, bindings: u32| {
            let entries: Vec<_> = (0..bindings)
                .map(|binding| wgpu::BindGroupLayoutEntry {
                    binding,
                    visibility,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(size as u64),
                    },
                    count: None,
                })
                .collect();
            ctx.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries: &entries,
            })
        };
        let pass_size = core::mem::size_of::<PassUniforms>();
        let pass = uniform_layout(
            "speculum pass uniforms layout",
            pass_size,
            wgpu::ShaderStages::VERTEX_FRAGMENT,
            1,
        );
        let pass_multiview = ctx.capabilities().multiview.then(|| {
            uniform_layout(
                "speculum multiview pass uniforms layout",
                pass_size,
                wgpu::ShaderStages::VERTEX_FRAGMENT,
                2,
            )
        });
        let object = uniform_layout(
            "speculum object uniforms layout",
            core::mem::size_of::<ObjectUniforms>(),
            wgpu::ShaderStages::FRAGMENT,
            1,
        );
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
        let texture = ctx.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("speculum reflection texture layout"),
            entries: &[
                texture_entry(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(80),
                    },
                    count: None,
                },
                texture_entry(2),
            ],
        });
        let glossy = ctx.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("speculum glossy mirror layout"),
            entries: &[
                texture_entry(0),
                texture_entry(2),
                wgpu::BindGroupLayoutEntry {
                    binding: 4,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(304),
                    },
                    count: None,
                },
                // The depth aspect as an unfilterable float texture (WebGPU
                // allows it): naga's GLSL backend loads from no depth texture.
                texture_entry(5),
                // The reflection's pyramid, every level (technique/pyramid.rs).
                texture_entry(6),
            ],
        });
        let surface = ctx.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("speculum surface texture layout"),
            entries: &[texture_entry(2)],
        });
        let world = (ctx.device().limits().max_storage_buffers_per_shader_stage > 0).then(|| {
            ctx.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
        let groups = Groups {
            object: &object,
            texture: &texture,
            glossy: &glossy,
            surface: &surface,
            world: world.as_ref(),
        };
        let pipelines = PipelineLayouts::new(ctx, &pass, &groups, "");
        let multiview_pipelines = pass_multiview
            .as_ref()
            .map(|pass| PipelineLayouts::new(ctx, pass, &groups, "multiview "));
        Layouts {
            pass,
            pass_multiview,
            object,
            texture,
            glossy,
            surface,
            world,
            pipelines,
            multiview_pipelines,
        }
    }
}

/// The views of a multiview pipeline and render pass: layers 0 (the left
/// eye) and 1 (the right eye).
pub(crate) const TWO_VIEWS: NonZeroU32 = NonZeroU32::new(0b11).unwrap();

/// The error of a clip-distance pipeline on a device without the feature.
fn no_clip_distances() -> GpuError {
    GpuError::InvalidInput {
        what: "pipeline clip_distance".into(),
        reason: "the device was created without Features::CLIP_DISTANCES".into(),
    }
}

/// The error of a multiview pipeline on a device without the feature.
fn no_multiview(ctx: &GpuContext) -> GpuError {
    GpuError::MissingFeature {
        feature: "MULTIVIEW",
        adapter: ctx.describe(),
        alternative: "draw each eye in its own render passes (StereoMode::PerEye)",
    }
}

/// The error of ray casting on a device without storage buffers in
/// fragment shaders.
pub(crate) fn no_storage_buffers(ctx: &GpuContext) -> GpuError {
    GpuError::MissingFeature {
        feature: "storage buffers in fragment shaders",
        adapter: ctx.describe(),
        alternative: "sphere mirrors and water in this scene are ray cast per pixel from a \
                      storage buffer; render the scene with `speculum trace` instead",
    }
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
    /// [`multiview_shader_source`] without and with clip distances,
    /// compiled on first use.
    multiview: [Option<wgpu::ShaderModule>; 2],
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
}

impl PipelineCache {
    /// Compiles the shaders (the clip-distance variant only where the device
    /// has the feature).
    pub fn new(ctx: &GpuContext) -> Result<PipelineCache, GpuError> {
        let module = |clip: bool, label| {
            ctx.scoped("compile scene shader", |_| {
                ctx.create_shader_module(wgpu::ShaderModuleDescriptor {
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
        let layouts = ctx.scoped("create pipeline layout", |_| Layouts::new(ctx))?;
        Ok(PipelineCache {
            ctx: ctx.clone(),
            layouts,
            plain,
            clipped,
            sampled: [None, None],
            multiview: [None, None],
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
        if key.multiview {
            self.compile_multiview(key)?;
        } else if self.per_sample(key) {
            let clip = usize::from(key.state.clip_distance);
            if self.sampled[clip].is_none() {
                let module = self.ctx.scoped("compile sampled scene shader", |_| {
                    self.ctx.create_shader_module(wgpu::ShaderModuleDescriptor {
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

    /// Compiles the multiview shader variant `key` needs, on first use; an
    /// error where the device has no `Features::MULTIVIEW` or the key more
    /// than one sample (multiview pipelines draw single-sample layers).
    fn compile_multiview(&mut self, key: &PipelineKey) -> Result<(), GpuError> {
        if self.layouts.multiview_pipelines.is_none() {
            return Err(no_multiview(&self.ctx));
        }
        if key.samples != 1 {
            return Err(GpuError::InvalidInput {
                what: "pipeline multiview".into(),
                reason: format!(
                    "multiview pipelines draw one sample per pixel, the key has {}",
                    key.samples
                ),
            });
        }
        let clip = usize::from(self.clipped_module(key));
        if clip == 1 && self.clipped.is_none() {
            return Err(no_clip_distances());
        }
        if self.multiview[clip].is_none() {
            let module = self.ctx.scoped("compile multiview scene shader", |_| {
                self.ctx.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("speculum scene shader, multiview"),
                    source: wgpu::ShaderSource::Wgsl(multiview_shader_source(clip == 1).into()),
                })
            })?;
            self.multiview[clip] = Some(module);
        }
        Ok(())
    }

    /// Whether `key`'s shader is the clip-distance variant: with clip
    /// distances on (the depth reset and far fill clip nothing) or for a
    /// kind only that variant has.
    fn clipped_module(&self, key: &PipelineKey) -> bool {
        (key.state.clip_distance
            && !matches!(
                key.shader,
                ShaderKind::DepthReset(_) | ShaderKind::MirrorAtFar(_)
            ))
            || key.shader.needs_clip_distances()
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
        let clip = self.clipped_module(key);
        let module = match (clip, &self.clipped) {
            _ if key.multiview => self.multiview[usize::from(clip)].as_ref().ok_or_else(|| {
                GpuError::InvalidInput {
                    what: "pipeline".into(),
                    reason: "the multiview shader was not compiled".into(),
                }
            })?,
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
            (true, None) => return Err(no_clip_distances()),
        };
        let (vs, fs) = match key.shader {
            ShaderKind::Scene => ("vs_scene", "fs_scene"),
            ShaderKind::Mirror => ("vs_scene", "fs_mirror"),
            ShaderKind::DepthReset(_) => ("vs_fullscreen", "fs_depth_reset"),
            ShaderKind::MirrorAtFar(_) => ("vs_far", "fs_far_fill"),
            ShaderKind::TexturedMirror => ("vs_textured", "fs_textured"),
            ShaderKind::GlossyMirror => ("vs_glossy", "fs_glossy"),
            ShaderKind::GlossyPrefiltered => ("vs_glossy", "fs_glossy_prefiltered"),
            ShaderKind::Surface => ("vs_surface", "fs_surface"),
            ShaderKind::SphereReflected => ("vs_sphere_reflected", "fs_scene"),
            ShaderKind::WaterRefracted => ("vs_water_refracted", "fs_scene"),
            ShaderKind::WaterMask => ("vs_surface", "fs_water_mask"),
            ShaderKind::RayCast => ("vs_raycast", "fs_raycast"),
        };
        let layouts = if key.multiview {
            self.layouts
                .multiview_pipelines
                .as_ref()
                .ok_or_else(|| no_multiview(&self.ctx))?
        } else {
            &self.layouts.pipelines
        };
        let layout = match key.shader {
            ShaderKind::TexturedMirror => &layouts.textured,
            ShaderKind::GlossyMirror | ShaderKind::GlossyPrefiltered => &layouts.glossy,
            ShaderKind::Surface => &layouts.surface,
            ShaderKind::RayCast => layouts
                .world
                .as_ref()
                .ok_or_else(|| no_storage_buffers(&self.ctx))?,
            _ => &layouts.plain,
        };
        let far_constant;
        let constants: &[(&str, f64)] = match key.shader {
            ShaderKind::DepthReset(order) | ShaderKind::MirrorAtFar(order) => {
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
        self.ctx.scoped("create render pipeline", |_| {
            self.ctx
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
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
                            format: key.format,
                            blend: key.state.blend.state(),
                            write_mask: if key.state.color_write {
                                wgpu::ColorWrites::ALL
                            } else {
                                wgpu::ColorWrites::empty()
                            },
                        })],
                    }),
                    multiview_mask: key.multiview.then_some(TWO_VIEWS),
                    cache: None,
                })
        })
    }
}
