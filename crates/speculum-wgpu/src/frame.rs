//! One frame of a prepared scene recorded into a caller's encoder and
//! colour target: plan, fit the meshes, write the uniforms, dispatch by
//! technique ([`crate::Renderer::draw`]).
//!
//! ```text
//! 1 check     the scene was prepared on this device; the target is a live 2D single-sample
//!             RGBA8/BGRA8 (unorm or sRGB) texture with RENDER_ATTACHMENT; the options
//! 2 plan      the camera's view, its projection for the target's aspect in the device's
//!             depth convention (ReverseZ with float depth, else ZeroToOne), max_bounces,
//!             default budgets
//! 3 meshes    spheres and huge boxes tessellated for the plan's eyes: uploaded again
//!             only when that changes (PreparedScene::fit_meshes)
//! 4 uniforms  one pass block per plan pass (+ the virtual-vertex blocks), written into
//!             the renderer's uniform buffer (grown, with its bind group, only when too small)
//! 5 targets   the renderer's depth-stencil (and 4x colour) textures, made again only when
//!             the target's size or format or the sample count changes; the texture
//!             technique's per-pass textures from its pool
//! 6 record    the technique's render passes into the caller's encoder
//! ```
//!
//! Colour: the renderer computes linear RGB. An `Rgba8Unorm` (`Bgra8Unorm`)
//! target stores `round(clamp(c) * 255)` of it, the bytes `render_scene`
//! returns; an sRGB target stores the sRGB encoding of the same linear
//! colour (blending happens in linear, as the hardware decodes and encodes
//! around it), so a window shows the colours the scene file names.

use speculum::DepthRange;
use speculum::glam::Vec4;
use speculum::plan::{self, Budgets, Plan, Pruned};

use crate::camera::FrameCamera;
use crate::draw::blocks::PassUniforms;
use crate::draw::pipeline::PipelineCache;
use crate::draw::recorder::{PassInputs, PassTarget, Recorder};
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::formats::{DepthOrder, is_color_target_format};
use crate::gpu::occlusion::OcclusionQueries;
use crate::gpu::profiler::GpuProfiler;
use crate::gpu::uniform_array::UniformArray;
use crate::options::{ClipMethod, Overlay, RenderOptions, Technique};
use crate::prepare::virtual_vertex::{CurvedChoice, choose};
use crate::prepared::PreparedScene;
use crate::technique::frame::{Frame, PassQueries};
use crate::technique::texture::{TexturePool, TextureRecording};
use crate::technique::virtual_vertex::CurvedSlots;
use crate::technique::{background, clip_planes, stencil, stencil_first, texture, virtual_vertex};

/// The most passes profiled in one frame.
pub(crate) const PROFILED_PASSES: u32 = 256;

/// Where [`crate::Renderer::draw`] draws: a view of the caller's texture
/// and the format it is viewed in.
#[derive(Debug, Clone, Copy)]
pub struct FrameTarget<'a> {
    /// A view of mip level 0 of a 2D texture with `RENDER_ATTACHMENT`.
    pub view: &'a wgpu::TextureView,
    /// The view's format: `Rgba8Unorm`, `Rgba8UnormSrgb`, `Bgra8Unorm` or
    /// `Bgra8UnormSrgb` (see [`crate::is_color_target_format`]).
    pub format: wgpu::TextureFormat,
}

impl<'a> FrameTarget<'a> {
    /// `view` in its texture's own format.
    pub fn new(view: &'a wgpu::TextureView) -> FrameTarget<'a> {
        FrameTarget {
            view,
            format: view.texture().format(),
        }
    }

    /// The target's width and height.
    pub fn size(&self) -> (u32, u32) {
        let t = self.view.texture();
        (t.width(), t.height())
    }
}

/// What one frame drew.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    /// Passes in the plan, the camera's included.
    pub passes: usize,
    /// Passes the planner left out, by reason.
    pub pruned: Pruned,
    /// The deepest reflection drawn.
    pub max_depth: usize,
    /// Whether the meshes were uploaded again for this frame's eyes (a
    /// sphere came near enough to need a finer tessellation, or went far
    /// enough for a coarser one).
    pub meshes_uploaded: bool,
    /// Whether the frame's render passes were timed: read the times with
    /// [`crate::Renderer::read_timings`] after submitting the encoder.
    pub timed: bool,
    /// Passes of the plan not drawn because their mirror passed no sample
    /// when it was last marked, with their subtrees
    /// ([`crate::RenderOptions::occlusion_queries`]); 0 without them.
    pub skipped: usize,
    /// The plan the frame drew: its passes (mirror path, view, scissor,
    /// stencil reference, pixels, weight) and what was pruned.
    pub plan: Plan,
}

/// The renderer's own textures of a frame: depth-stencil and, with MSAA,
/// the multisampled colour that resolves into the caller's target.
#[derive(Debug)]
struct Attachments {
    key: (u32, u32, wgpu::TextureFormat, u32),
    depth_stencil: wgpu::TextureView,
    multisampled: Option<wgpu::TextureView>,
}

/// Everything a renderer keeps between frames besides its pipelines.
#[derive(Debug, Default)]
pub(crate) struct FrameResources {
    uniforms: Option<(UniformArray, wgpu::BindGroup)>,
    attachments: Option<Attachments>,
    textures: TexturePool,
    pub(crate) profiler: Option<GpuProfiler>,
}

/// Checks `target` before anything is recorded into the caller's encoder.
fn check_target(ctx: &GpuContext, target: &FrameTarget<'_>) -> Result<(u32, u32), GpuError> {
    let refuse = |reason: String| GpuError::InvalidTarget { reason };
    let texture = target.view.texture();
    if !is_color_target_format(target.format) {
        return Err(refuse(format!(
            "format {:?}: the renderer draws into Rgba8Unorm, Rgba8UnormSrgb, Bgra8Unorm or \
             Bgra8UnormSrgb",
            target.format
        )));
    }
    if target.format.remove_srgb_suffix() != texture.format().remove_srgb_suffix() {
        return Err(refuse(format!(
            "the view is named {:?} but its texture is {:?}",
            target.format,
            texture.format()
        )));
    }
    if !texture
        .usage()
        .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
    {
        return Err(refuse(format!(
            "the texture's usage {:?} lacks RENDER_ATTACHMENT",
            texture.usage()
        )));
    }
    if texture.dimension() != wgpu::TextureDimension::D2
        || texture.depth_or_array_layers() != 1
        || texture.sample_count() != 1
    {
        return Err(refuse(format!(
            "needs a single-sample 2D texture of one layer, got {:?} with {} layers and {} \
             samples",
            texture.dimension(),
            texture.depth_or_array_layers(),
            texture.sample_count()
        )));
    }
    let (width, height) = (texture.width(), texture.height());
    let max = ctx.capabilities().max_texture_side;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(GpuError::InvalidSize { width, height, max });
    }
    // wgpu reports a destroyed texture only when the caller submits; making
    // a view of it fails at once, inside this error scope.
    ctx.scoped("check the frame target", |_| {
        ctx.create_texture_view(texture, &wgpu::TextureViewDescriptor::default())
    })
    .map_err(|e| {
        refuse(format!(
            "the texture cannot be drawn into (destroyed?): {e}"
        ))
    })?;
    Ok((width, height))
}

/// Records one frame (see the module docs).
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw(
    ctx: &GpuContext,
    pipelines: &mut PipelineCache,
    resources: &mut FrameResources,
    encoder: &mut wgpu::CommandEncoder,
    prepared: &mut PreparedScene,
    target: &FrameTarget<'_>,
    camera: &FrameCamera,
    options: &RenderOptions,
) -> Result<FrameReport, GpuError> {
    if !prepared.gpu.is_on(ctx) {
        return Err(GpuError::ForeignScene);
    }
    if let Some(n) = options
        .max_bounces
        .filter(|&n| n > speculum_scene::MAX_BOUNCES)
    {
        return Err(GpuError::InvalidInput {
            what: "RenderOptions::max_bounces".into(),
            reason: format!(
                "at most {} (the scene format's limit), got {n}",
                speculum_scene::MAX_BOUNCES
            ),
        });
    }
    let curved_choice = choose(ctx, &prepared.scene, options.technique, &prepared.curved)?;
    let ray_cast = curved_choice == CurvedChoice::RayCast;
    if ray_cast && let Some(e) = &prepared.ray_cast_error {
        return Err(e.clone());
    }
    let vv_surface = match curved_choice {
        CurvedChoice::VirtualVertex(surface) => {
            if prepared.virtual_vertex.is_none() {
                return Err(GpuError::InvalidInput {
                    what: "prepared scene".into(),
                    reason: "prepared with CurvedMethod::RayCast: prepare it again with the \
                             virtual-vertex method to draw it so"
                        .into(),
                });
            }
            Some(surface)
        }
        CurvedChoice::None | CurvedChoice::RayCast => None,
    };
    if options.msaa != 1 && options.msaa != 4 {
        return Err(GpuError::UnsupportedMsaa {
            samples: options.msaa,
        });
    }
    if options.msaa == 4 && !ctx.capabilities().msaa4 {
        return Err(GpuError::UnsupportedMsaa { samples: 4 });
    }
    if options.occlusion_queries && options.technique != Technique::Stencil {
        return Err(GpuError::InvalidInput {
            what: "RenderOptions::occlusion_queries".into(),
            reason: format!(
                "the {} technique does not use them: occlusion queries work with the stencil \
                 technique",
                options.technique.name()
            ),
        });
    }
    let clip_distances = options.clip == ClipMethod::ClipDistances;
    if clip_distances && !ctx.capabilities().clip_distances {
        return Err(GpuError::MissingFeature {
            feature: "CLIP_DISTANCES",
            adapter: ctx.describe(),
            alternative: "use the oblique near plane (ClipMethod::ObliqueNearPlane) instead",
        });
    }
    let (width, height) = check_target(ctx, target)?;
    for (what, wanted, actual) in [
        ("width", options.width, width),
        ("height", options.height, height),
    ] {
        if let Some(w) = wanted.filter(|&w| w != actual) {
            return Err(GpuError::InvalidInput {
                what: format!("RenderOptions::{what}"),
                reason: format!(
                    "{w}, but the target is {actual}: a frame is drawn at its target's size \
                     (leave it None)"
                ),
            });
        }
    }
    let float_depth = ctx.capabilities().float_depth;
    let (depth_range, depth) = if float_depth {
        (DepthRange::ReverseZ, DepthOrder::Reversed)
    } else {
        (DepthRange::ZeroToOne, DepthOrder::Standard)
    };
    let projection = camera.projection(width, height, depth_range)?;
    let plan_camera = plan::Camera::new(
        camera.view(),
        projection,
        speculum::glam::UVec2::new(width, height),
        depth_range,
    )
    .ok_or_else(|| GpuError::Plan {
        details: plan::PlanError::InvalidCamera.to_string(),
    })?;
    let max_bounces = options.max_bounces.unwrap_or(prepared.scene.max_bounces);
    let occluders: &[plan::Occluder] = if options.occlusion && options.msaa == 1 {
        &prepared.occluders
    } else {
        &[]
    };
    let plan = plan::plan_with_occluders(
        &plan_camera,
        &prepared.mirrors,
        occluders,
        max_bounces as usize,
        &Budgets::default(),
    )
    .map_err(|e| GpuError::Plan {
        details: e.to_string(),
    })?;
    let eyes: Vec<_> = plan.passes().iter().map(|p| p.eye).collect();
    let meshes_uploaded = prepared.fit_meshes(&eyes, camera.eye(), camera.fov_y_deg(), height)?;
    if ray_cast && prepared.ray_cast_bounces != max_bounces {
        // Slot 2 of the scene buffer: (max_bounces, 0, 0, 0).
        prepared.gpu.write_ray_cast_slot(2, [max_bounces, 0, 0, 0]);
        prepared.ray_cast_bounces = max_bounces;
    }
    let clip_sets = if options.technique == Technique::ClipPlanes {
        if !ctx.capabilities().clip_distances {
            return Err(GpuError::MissingFeature {
                feature: "CLIP_DISTANCES",
                adapter: ctx.describe(),
                alternative: "the clip-planes technique clips by hardware clip distances; use \
                              the stencil technique (--technique stencil) instead",
            });
        }
        let polygons: Vec<&[speculum::glam::Vec3]> = prepared
            .scene
            .mirrors
            .iter()
            .map(|m| m.vertices.as_slice())
            .collect();
        Some(clip_planes::plane_sets(&plan, &polygons)?)
    } else {
        None
    };
    let mut blocks = pass_blocks(
        prepared,
        &plan,
        clip_distances,
        clip_sets.as_ref().map(|c| c.sets.as_slice()),
        options.overlay,
    )?;
    let curved_slots = match vv_surface {
        Some(surface) => {
            let params = surface.params(camera.eye())?;
            let d = &prepared.drawables;
            let block = |projection| {
                PassUniforms::new(plan.camera().view, projection, None, &d.shading)
                    .with_background(d.background)
                    .with_eye(camera.eye(), 0)
                    .with_curved(params)
            };
            blocks.push(block(plan.camera().projection));
            blocks.push(block(plan.camera().reflection_projection()));
            Some(CurvedSlots {
                block: blocks.len() - 2,
                inside_block: blocks.len() - 1,
                surface,
                shows: max_bounces >= 1,
            })
        }
        None => None,
    };
    let queries = if options.occlusion_queries {
        prepared.occlusion_queries.collect(ctx);
        let (mut queries, marks) = pass_queries(&plan, &prepared.occlusion_queries);
        let free = prepared.occlusion_queries.reserve(ctx, marks)?;
        if !free {
            // No readback buffer free (frames not yet submitted or still on
            // the GPU): nothing counts this frame, so nothing is skipped on
            // results that could not be renewed.
            queries.hidden.iter_mut().for_each(|h| *h = false);
        }
        queries.counting = free;
        Some(queries)
    } else {
        None
    };
    let skipped = queries.as_ref().map_or(0, |q| q.skipped(&plan));
    let query_set = match &queries {
        Some(q) if q.counting => prepared.occlusion_queries.query_set(),
        _ => None,
    };
    let frame = Frame {
        plan: &plan,
        drawables: &prepared.drawables,
        layout: prepared.layout,
        depth,
        clip_distances,
        ray_cast,
        cull: options.cull,
        scissor: options.scissor,
        width,
        height,
        queries: queries.as_ref(),
        overlay: options.overlay,
    };
    if options.technique == Technique::Background {
        background::check(&plan)?;
    }
    let bases = if options.technique == Technique::StencilFirst {
        Some(stencil_first::first_bases(&frame)?)
    } else {
        None
    };
    if options.technique == Technique::Texture {
        blocks = texture::blocks(&frame, &blocks);
    }
    if options.profile && resources.profiler.is_none() {
        resources.profiler = GpuProfiler::new(ctx, PROFILED_PASSES)?;
    }
    let FrameResources {
        uniforms,
        attachments,
        textures,
        profiler,
    } = resources;
    let (uniforms, bind_group) = write_uniforms(uniforms, ctx, pipelines, &blocks)?;
    let attachments =
        fit_attachments(attachments, ctx, width, height, target.format, options.msaa)?;
    let mut profiler = if options.profile {
        profiler.as_mut()
    } else {
        None
    };
    if let Some(p) = profiler.as_mut() {
        // Times of an earlier frame that were never read.
        p.discard();
    }
    let [r, g, b] = frame.background_of(&plan.passes()[0]);
    let clear = wgpu::Color {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: 1.0,
    };
    let color = match &attachments.multisampled {
        None => wgpu::RenderPassColorAttachment {
            view: target.view,
            depth_slice: None,
            resolve_target: None,
            ops: keep(wgpu::LoadOp::Clear(clear)),
        },
        // The multisampled texture keeps its samples between the render
        // passes of one frame; the caller's target gets their average.
        Some(multisampled) => wgpu::RenderPassColorAttachment {
            view: multisampled,
            depth_slice: None,
            resolve_target: Some(target.view),
            ops: keep(wgpu::LoadOp::Clear(clear)),
        },
    };
    let pass_target = PassTarget {
        color,
        depth_stencil: wgpu::RenderPassDepthStencilAttachment {
            view: &attachments.depth_stencil,
            depth_ops: Some(keep(wgpu::LoadOp::Clear(depth.far()))),
            stencil_ops: Some(keep(wgpu::LoadOp::Clear(0))),
        },
        format: target.format,
        samples: options.msaa,
        size: (width, height),
        occlusion_queries: query_set,
    };
    let scene = &prepared.gpu;
    if options.technique == Technique::Texture {
        let mut recording = TextureRecording {
            ctx,
            encoder: &mut *encoder,
            pipelines: &mut *pipelines,
            scene,
            uniforms,
            bind_group,
            samples: options.msaa,
            profiler: profiler.as_deref_mut(),
        };
        texture::record(&frame, &mut recording, textures, pass_target)?;
    } else {
        let label = format!("{} frame", options.technique.name());
        let timestamps = profiler.as_mut().and_then(|p| p.timestamp_writes(&label));
        let mut rec = Recorder::begin(
            &mut *encoder,
            pass_target,
            PassInputs {
                pipelines: &mut *pipelines,
                scene,
                pass_uniforms: uniforms,
                pass_bind_group: bind_group,
            },
            timestamps,
        );
        let result = match (options.technique, curved_slots) {
            (Technique::Stencil, Some(slots)) => virtual_vertex::record(&frame, &mut rec, slots),
            (Technique::Stencil | Technique::Texture, _) => stencil::record(&frame, &mut rec),
            (Technique::Background, _) => background::record(&frame, &mut rec),
            (Technique::StencilFirst, _) => {
                stencil_first::record_first(&frame, &mut rec, bases.as_deref().unwrap_or(&[]))
            }
            (Technique::ClipPlanes, _) => match &clip_sets {
                Some(clip) => clip_planes::record(&frame, &mut rec, clip),
                None => Ok(()),
            },
        };
        rec.end();
        result?;
    }
    if let Some(q) = queries.filter(|q| q.counting) {
        prepared
            .occlusion_queries
            .finish(encoder, q.begun.into_inner());
    }
    if let Some(p) = profiler.as_mut() {
        p.resolve(encoder);
    }
    Ok(FrameReport {
        passes: plan.passes().len(),
        pruned: plan.pruned(),
        max_depth: plan.max_depth(),
        meshes_uploaded,
        timed: profiler.is_some(),
        skipped,
        plan,
    })
}

/// The occlusion queries of `plan`'s frame from `results` (the newest
/// results of earlier frames): each pass hidden where its mirror passed no
/// sample when last marked (only passes whose parent draws its content are
/// marked); and how many marks the frame records at most.
fn pass_queries(plan: &Plan, results: &OcclusionQueries) -> (PassQueries, u32) {
    let passes = plan.passes();
    let mut queries = PassQueries {
        hidden: vec![false; passes.len()],
        ..PassQueries::default()
    };
    let mut marks = 0;
    // Whether a pass's content is drawn; passes are numbered depth first,
    // so a parent comes before its children.
    let mut content = vec![false; passes.len()];
    for (i, pass) in passes.iter().enumerate() {
        let Some(parent) = pass.parent else {
            content[i] = true;
            continue;
        };
        if !content[parent] {
            continue;
        }
        marks += 1;
        queries.hidden[i] = results.hidden(&pass.mirror_path);
        content[i] = !queries.hidden[i];
    }
    (queries, marks)
}

/// `load`, then stored.
fn keep<T>(load: wgpu::LoadOp<T>) -> wgpu::Operations<T> {
    wgpu::Operations {
        load,
        store: wgpu::StoreOp::Store,
    }
}

/// Writes `blocks` into the renderer's uniform buffer, made or grown (with
/// its bind group) only when it is missing or too small.
fn write_uniforms<'u>(
    uniforms: &'u mut Option<(UniformArray, wgpu::BindGroup)>,
    ctx: &GpuContext,
    pipelines: &PipelineCache,
    blocks: &[PassUniforms],
) -> Result<(&'u UniformArray, &'u wgpu::BindGroup), GpuError> {
    let layout = &pipelines.layouts().pass;
    let bind = |array: &UniformArray| {
        ctx.scoped("bind pass uniforms", |_| {
            array.bind_group(ctx, layout, "speculum pass bind group")
        })
    };
    match uniforms {
        Some((array, group)) => {
            if array.write(ctx, blocks)? {
                *group = bind(array)?;
            }
        }
        None => {
            let array = UniformArray::new(ctx, "speculum pass uniforms", blocks)?;
            let group = bind(&array)?;
            *uniforms = Some((array, group));
        }
    }
    let (array, group) = uniforms.as_ref().ok_or_else(|| GpuError::InvalidInput {
        what: "frame uniforms".into(),
        reason: "not written".into(),
    })?;
    Ok((array, group))
}

/// The depth-stencil (and multisampled colour) textures for a `width` x
/// `height` target of `format` at `samples`, made again only when one of
/// those changes.
fn fit_attachments<'a>(
    attachments: &'a mut Option<Attachments>,
    ctx: &GpuContext,
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    samples: u32,
) -> Result<&'a Attachments, GpuError> {
    let key = (width, height, format, samples);
    if attachments.as_ref().is_none_or(|a| a.key != key) {
        let made = ctx.scoped("create frame attachments", |_| {
            let texture = |label, format, usage| {
                let t = ctx.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                });
                ctx.create_texture_view(&t, &wgpu::TextureViewDescriptor::default())
            };
            Attachments {
                key,
                depth_stencil: texture(
                    "speculum frame depth-stencil",
                    ctx.capabilities().depth_stencil_format(),
                    wgpu::TextureUsages::RENDER_ATTACHMENT,
                ),
                multisampled: (samples > 1).then(|| {
                    texture(
                        "speculum frame multisampled colour",
                        format,
                        wgpu::TextureUsages::RENDER_ATTACHMENT,
                    )
                }),
            }
        })?;
        *attachments = Some(made);
    }
    attachments.as_ref().ok_or_else(|| GpuError::InvalidInput {
        what: "frame attachments".into(),
        reason: "not made".into(),
    })
}

/// The pass blocks of `plan`: each pass's view; its oblique projection
/// (oblique near plane) or the camera's reflection projection with the
/// mirror plane as a hardware clip distance; with the clip-plane technique
/// the camera's projections and the pass's clip planes.
fn pass_blocks(
    prepared: &PreparedScene,
    plan: &Plan,
    clip_distances: bool,
    clip_sets: Option<&[Option<Vec<Vec4>>]>,
    overlay: Overlay,
) -> Result<Vec<PassUniforms>, GpuError> {
    let d = &prepared.drawables;
    let camera_projection = plan.camera().projection;
    // Reflection passes clipped by clip distances start from the camera's
    // projection with its far plane at infinity: only primary rays stop at
    // `far` (the plan's oblique projections are built from the same matrix).
    let reflection_projection = plan.camera().reflection_projection();
    let mut blocks: Vec<PassUniforms> = plan
        .passes()
        .iter()
        .map(|pass| {
            let clip_plane: Option<Vec4> = pass.clip_plane.map(|p| p.to_vec4());
            let projection = if clip_distances && pass.parent.is_some() {
                reflection_projection
            } else {
                pass.projection
            };
            PassUniforms::new(pass.view, projection, clip_plane, &d.shading)
                .with_background(d.background)
                .with_eye(pass.eye, pass.depth())
                .with_overlay(
                    overlay.for_pass(pass.id, pass.depth()),
                    overlay.for_children(&pass.children, pass.depth()),
                )
        })
        .collect();
    if let Some(sets) = clip_sets {
        for ((block, pass), set) in blocks.iter_mut().zip(plan.passes()).zip(sets) {
            let planes = set.as_deref().unwrap_or(&[]);
            let projection = if pass.parent.is_some() {
                reflection_projection
            } else {
                camera_projection
            };
            let clipped = PassUniforms {
                projection: projection.to_cols_array_2d(),
                ..*block
            }
            .with_clip_planes(planes)
            .ok_or_else(|| GpuError::TechniqueNotApplicable {
                technique: "clip-planes",
                reason: format!("pass {} needs {} clip planes", pass.id, planes.len()),
            })?;
            *block = clipped;
        }
    }
    Ok(blocks)
}
