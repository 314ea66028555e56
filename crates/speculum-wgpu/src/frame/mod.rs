//! One frame of a prepared scene recorded into a caller's encoder and
//! colour target ([`crate::Renderer::draw`]): four steps, each a function,
//! the technique chosen once (in step 3).
//!
//! ```text
//! 1 check     the scene was prepared on this device; the options against the device; the
//!             target is a live 2D single-sample RGBA8/BGRA8 (unorm or sRGB) texture with
//!             RENDER_ATTACHMENT (check.rs)
//! 2 plan      the camera's view, its projection for the target's aspect in the device's
//!             depth convention (ReverseZ with float depth, else ZeroToOne), max_bounces,
//!             default budgets; spheres and huge boxes tessellated for the plan's eyes,
//!             uploaded again only when that changes (PreparedScene::fit_meshes)
//! 3 inputs    one pass block per plan pass, then what the technique draws with
//!             (TechniqueInputs): its refusals, its own blocks (the texture crop, the clip
//!             planes, the virtual-vertex blocks), the stencil-first bases, the occlusion
//!             queries
//! 4 record    the blocks written into the renderer's uniform buffer (grown, with its bind
//!             group, only when too small); the renderer's depth-stencil (and 4x colour)
//!             textures, made again only when the target's size or format, the sample
//!             count or the layers change (resources.rs); the technique's render passes
//!             into the caller's encoder; then the occlusion queries and timings resolved
//! ```
//!
//! A stereo frame (stereo.rs) runs steps 3 and 4 per eye, or step 4 once
//! for both eyes into a layered target with multiview ([`RecordInto`]).
//!
//! Colour: the renderer computes linear RGB. An `Rgba8Unorm` (`Bgra8Unorm`)
//! target stores `round(clamp(c) * 255)` of it, the bytes `render_scene`
//! returns; an sRGB target stores the sRGB encoding of the same linear
//! colour (blending happens in linear, as the hardware decodes and encodes
//! around it), so a window shows the colours the scene file names.

mod check;
pub(crate) mod resources;
mod stereo;
pub(crate) mod target;

pub(crate) use stereo::draw_stereo;

use speculum::DepthRange;
use speculum::glam::{UVec2, Vec4};
use speculum::plan::{self, Budgets, Plan};

use crate::camera::FrameCamera;
use crate::draw::blocks::PassUniforms;
use crate::draw::pipeline::PipelineCache;
use crate::error::GpuError;
use crate::frame::check::{Checked, check};
use crate::frame::resources::{
    FrameResources, PROFILED_PASSES, ViewResources, fit_attachments, write_uniforms,
};
use crate::frame::target::{FrameReport, FrameTarget};
use crate::gpu::context::GpuContext;
use crate::gpu::formats::DepthOrder;
use crate::gpu::profiler::GpuProfiler;
use crate::options::{ClipMethod, Overlay, RenderOptions, Technique};
use crate::prepare::drawables::SceneDrawables;
use crate::prepared::PreparedScene;
use crate::technique::clip_planes::ClipPlan;
use crate::technique::drawing::{Drawing, PassQueries};
use crate::technique::recording::Recording;
use crate::technique::virtual_vertex::CurvedSlots;
use crate::technique::{
    background, clip_planes, glossy, stencil, stencil_first, texture, virtual_vertex,
};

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
    let checked = check(ctx, prepared, target, options, 1)?;
    let planned = plan_frame(ctx, prepared, camera, options, checked)?;
    let inputs = eye_inputs(ctx, prepared, camera, options, checked, planned)?;
    let parts = Parts {
        ctx,
        pipelines,
        resources,
        encoder,
    };
    record_eye(parts, prepared, target, options, checked, inputs, 0)
}

/// Step 3 of a frame whose plan is made: the plan with its technique's
/// inputs and pass blocks, or why the technique cannot draw it (nothing is
/// recorded yet).
struct EyeInputs {
    planned: Planned,
    inputs: TechniqueInputs,
    blocks: Vec<PassUniforms>,
    /// Which passes lie in a glossy mirror's reflection
    /// ([`glossy::reflected`]).
    glossy: Vec<bool>,
}

/// Step 3 (see [`EyeInputs`]) for `planned`, the plan of `camera`.
fn eye_inputs(
    ctx: &GpuContext,
    prepared: &mut PreparedScene,
    camera: &FrameCamera,
    options: &RenderOptions,
    checked: Checked,
    planned: Planned,
) -> Result<EyeInputs, GpuError> {
    let glossy = glossy::reflected(&planned.plan, &prepared.drawables, prepared.layout);
    let (inputs, blocks) =
        technique_inputs(ctx, prepared, camera, options, checked, &planned, &glossy)?;
    Ok(EyeInputs {
        planned,
        inputs,
        blocks,
        glossy,
    })
}

/// Step 4 of a frame: `eye`'s plan recorded into `target` with the
/// renderer's `view`-th uniforms and textures (0 for a mono frame and a
/// stereo frame's left eye, 1 for its right eye), and the frame's report.
fn record_eye(
    parts: Parts<'_>,
    prepared: &mut PreparedScene,
    target: &FrameTarget<'_>,
    options: &RenderOptions,
    checked: Checked,
    eye: EyeInputs,
    view: usize,
) -> Result<FrameReport, GpuError> {
    let mut parts = parts;
    let EyeInputs {
        planned,
        inputs,
        blocks,
        glossy,
    } = eye;
    let drawing = drawing(prepared, checked, &planned, &inputs, &glossy, options);
    let into = RecordInto::View { target, view };
    record(
        &mut parts, prepared, &drawing, &inputs, &blocks, into, options,
    )?;
    let Parts {
        encoder, resources, ..
    } = parts;
    Ok(finish(
        encoder, prepared, resources, options, inputs, planned,
    ))
}

/// Where step 4 records.
#[derive(Clone, Copy)]
enum RecordInto<'t> {
    /// `target`, with the renderer's `view`-th uniforms and textures (0
    /// for a mono frame and a stereo frame's left eye, 1 for its right).
    View {
        target: &'t FrameTarget<'t>,
        view: usize,
    },
    /// `target`, both layers of a stereo frame's layered target, in
    /// multiview render passes: the blocks are the left eye's
    /// `right_eye_blocks` blocks, then the right eye's.
    Multiview {
        target: &'t FrameTarget<'t>,
        right_eye_blocks: usize,
    },
}

/// What step 2 made: the plan, the depth order it was made for, its
/// bounces, and whether the meshes were uploaded again for its eyes.
struct Planned {
    plan: Plan,
    depth: DepthOrder,
    max_bounces: u32,
    meshes_uploaded: bool,
}

/// What the technique draws with besides the [`Drawing`], one variant per
/// technique: made in step 3, before anything is recorded.
enum TechniqueInputs {
    /// The surface drawn by virtual vertices, and the occlusion queries.
    Stencil {
        curved: Option<CurvedSlots>,
        queries: Option<PassQueries>,
    },
    Texture,
    Background,
    /// Each pass's clip planes and its children back to front.
    ClipPlanes(ClipPlan),
    /// The stencil reference base of each first-level pass.
    StencilFirst {
        bases: Vec<u32>,
    },
}

impl TechniqueInputs {
    /// The frame's occlusion queries, when it has them.
    fn queries(&self) -> Option<&PassQueries> {
        if let TechniqueInputs::Stencil { queries, .. } = self {
            queries.as_ref()
        } else {
            None
        }
    }
}

/// The renderer's parts a frame records with, and the caller's encoder.
pub(crate) struct Parts<'r> {
    pub(crate) ctx: &'r GpuContext,
    pub(crate) pipelines: &'r mut PipelineCache,
    pub(crate) resources: &'r mut FrameResources,
    pub(crate) encoder: &'r mut wgpu::CommandEncoder,
}

/// Step 2: the plan for `camera` at the target's size, and the meshes and
/// the ray-cast bounces fitted to it.
fn plan_frame(
    ctx: &GpuContext,
    prepared: &mut PreparedScene,
    camera: &FrameCamera,
    options: &RenderOptions,
    checked: Checked,
) -> Result<Planned, GpuError> {
    let (plan_camera, depth) = plan_camera(ctx, camera, checked.size)?;
    let max_bounces = options.max_bounces.unwrap_or(prepared.scene.max_bounces);
    let plan = plan::build_world(
        &plan_camera,
        &world(prepared, options),
        max_bounces as usize,
        &Budgets::default(),
    )
    .map_err(plan_error)?;
    let eyes: Vec<_> = plan.passes().iter().map(|p| p.eye).collect();
    let meshes_uploaded = fit(prepared, checked, &eyes, camera, max_bounces)?;
    Ok(Planned {
        plan,
        depth,
        max_bounces,
        meshes_uploaded,
    })
}

/// The planner's camera for `camera` drawing a `size` image on `ctx`, in
/// the device's depth convention (ReverseZ with float depth, else
/// ZeroToOne).
fn plan_camera(
    ctx: &GpuContext,
    camera: &FrameCamera,
    (width, height): (u32, u32),
) -> Result<(plan::Camera, DepthOrder), GpuError> {
    let (depth_range, depth) = if ctx.capabilities().float_depth {
        (DepthRange::ReverseZ, DepthOrder::Reversed)
    } else {
        (DepthRange::ZeroToOne, DepthOrder::Standard)
    };
    let projection = camera.projection(width, height, depth_range)?;
    let plan_camera = plan::Camera::new(
        camera.view(),
        projection,
        UVec2::new(width, height),
        depth_range,
    )
    .ok_or_else(|| plan_error(plan::PlanError::InvalidCamera))?;
    Ok((plan_camera, depth))
}

/// What the planner sees of the prepared scene: its mirrors, portals and,
/// with occlusion on (and one sample), its occluders.
fn world<'p>(prepared: &'p PreparedScene, options: &RenderOptions) -> plan::World<'p> {
    let occluders: &[plan::Occluder] = if options.occlusion && options.msaa == 1 {
        &prepared.occluders
    } else {
        &[]
    };
    plan::World {
        mirrors: &prepared.mirrors,
        portals: &prepared.portals,
        occluders,
    }
}

/// The planner's refusal as the renderer's error.
fn plan_error(e: plan::PlanError) -> GpuError {
    GpuError::Plan {
        details: e.to_string(),
    }
}

/// The meshes fitted to the plan's virtual `eyes` (and `camera`'s), and the
/// ray-cast surfaces' bounce count to `max_bounces`; whether the meshes
/// were uploaded again.
fn fit(
    prepared: &mut PreparedScene,
    checked: Checked,
    eyes: &[speculum::glam::Vec3],
    camera: &FrameCamera,
    max_bounces: u32,
) -> Result<bool, GpuError> {
    let height = checked.size.1;
    let meshes_uploaded = prepared.fit_meshes(eyes, camera.eye(), camera.fov_y_deg(), height)?;
    if checked.ray_cast && prepared.ray_cast_bounces != max_bounces {
        // Slot 2 of the scene buffer: (max_bounces, 0, 0, 0).
        prepared.gpu.write_ray_cast_slot(2, [max_bounces, 0, 0, 0]);
        prepared.ray_cast_bounces = max_bounces;
    }
    Ok(meshes_uploaded)
}

/// Step 3: the pass blocks and what the technique draws with (see
/// [`TechniqueInputs`]), or why it cannot draw the plan. Outside the
/// texture technique the passes `glossy` (in a glossy mirror's reflection)
/// get the texture technique's blocks: it renders them.
fn technique_inputs(
    ctx: &GpuContext,
    prepared: &mut PreparedScene,
    camera: &FrameCamera,
    options: &RenderOptions,
    checked: Checked,
    planned: &Planned,
    glossy: &[bool],
) -> Result<(TechniqueInputs, Vec<PassUniforms>), GpuError> {
    let plan = &planned.plan;
    let base = pass_blocks(
        &prepared.drawables,
        plan,
        options.clip == ClipMethod::ClipDistances,
        options.overlay,
    );
    let viewport = UVec2::from(checked.size);
    let textured = || texture::blocks(plan, viewport, options.scissor, &base);
    if options.technique == Technique::Texture {
        return Ok((TechniqueInputs::Texture, textured()));
    }
    let (inputs, mut blocks) = other_technique_inputs(
        ctx,
        prepared,
        camera,
        options,
        checked,
        planned,
        glossy,
        base.clone(),
    )?;
    if glossy.iter().any(|&g| g) {
        for (id, block) in textured().into_iter().enumerate() {
            if glossy[id] {
                blocks[id] = block;
            }
        }
    }
    Ok((inputs, blocks))
}

/// [`technique_inputs`] of every technique but the texture technique,
/// from the frame's pass `blocks`.
#[allow(clippy::too_many_arguments)]
fn other_technique_inputs(
    ctx: &GpuContext,
    prepared: &mut PreparedScene,
    camera: &FrameCamera,
    options: &RenderOptions,
    checked: Checked,
    planned: &Planned,
    glossy: &[bool],
    blocks: Vec<PassUniforms>,
) -> Result<(TechniqueInputs, Vec<PassUniforms>), GpuError> {
    let plan = &planned.plan;
    Ok(match options.technique {
        Technique::Stencil => {
            let mut blocks = blocks;
            let curved = checked
                .virtual_vertex
                .map(|surface| {
                    let shows = planned.max_bounces >= 1;
                    let d = &prepared.drawables;
                    virtual_vertex::slots(plan, d, camera.eye(), surface, shows, &mut blocks)
                })
                .transpose()?;
            let queries = options
                .occlusion_queries
                .then(|| {
                    let results = &mut prepared.occlusion_queries;
                    stencil::queries(ctx, plan, &prepared.layout, glossy, results)
                })
                .transpose()?;
            (TechniqueInputs::Stencil { curved, queries }, blocks)
        }
        Technique::Texture => (TechniqueInputs::Texture, blocks),
        Technique::Background => {
            background::check(plan, glossy)?;
            (TechniqueInputs::Background, blocks)
        }
        Technique::ClipPlanes => {
            clip_planes::check_device(ctx)?;
            let polygons: Vec<&[speculum::glam::Vec3]> = prepared
                .scene
                .mirrors
                .iter()
                .map(|m| m.vertices.as_slice())
                .collect();
            let clip = clip_planes::plane_sets(plan, &polygons, &prepared.portals, glossy)?;
            let blocks = clip_planes::blocks(plan, &clip, &blocks, glossy)?;
            (TechniqueInputs::ClipPlanes(clip), blocks)
        }
        Technique::StencilFirst => {
            let bases = stencil_first::first_bases(plan, glossy)?;
            (TechniqueInputs::StencilFirst { bases }, blocks)
        }
    })
}

/// What every technique draws from (see [`Drawing`]).
fn drawing<'a>(
    prepared: &'a PreparedScene,
    checked: Checked,
    planned: &'a Planned,
    inputs: &'a TechniqueInputs,
    glossy: &'a [bool],
    options: &RenderOptions,
) -> Drawing<'a> {
    Drawing {
        plan: &planned.plan,
        drawables: &prepared.drawables,
        layout: prepared.layout,
        depth: planned.depth,
        clip_distances: options.clip == ClipMethod::ClipDistances,
        ray_cast: checked.ray_cast,
        cull: options.cull,
        scissor: options.scissor,
        width: checked.size.0,
        height: checked.size.1,
        queries: inputs.queries(),
        overlay: options.overlay,
        glossy: prepared.glossy_filter,
        in_glossy: glossy,
        glossy_reflections: None,
        right_eye: None,
    }
}

/// Step 4: writes `blocks`, fits the attachments to the target, and
/// records the technique's render passes (see [`RecordInto`]).
fn record(
    parts: &mut Parts<'_>,
    prepared: &PreparedScene,
    drawing: &Drawing<'_>,
    inputs: &TechniqueInputs,
    blocks: &[PassUniforms],
    into: RecordInto<'_>,
    options: &RenderOptions,
) -> Result<(), GpuError> {
    let (target, view, right_eye_blocks) = match into {
        RecordInto::View { target, view } => (target, view, None),
        RecordInto::Multiview {
            target,
            right_eye_blocks,
        } => (target, 0, Some(right_eye_blocks)),
    };
    let multiview = right_eye_blocks.is_some();
    if multiview
        && (options.msaa != 1
            || matches!(inputs, TechniqueInputs::Texture)
            || drawing.in_glossy.iter().any(|&g| g))
    {
        return Err(GpuError::InvalidInput {
            what: "multiview frame".into(),
            reason: "multiview draws one render pass of one sample, without the texture \
                     technique and glossy mirrors"
                .into(),
        });
    }
    let Parts {
        ctx,
        pipelines,
        resources,
        encoder,
    } = parts;
    let ctx = *ctx;
    if options.profile && resources.profiler.is_none() {
        resources.profiler = GpuProfiler::new(ctx, PROFILED_PASSES)?;
    }
    let FrameResources {
        views,
        multiview: multiview_uniforms,
        attachments,
        profiler,
        ..
    } = resources;
    let ViewResources { uniforms, textures } = &mut views[view];
    let uniforms = if multiview {
        multiview_uniforms
    } else {
        uniforms
    };
    let (uniforms, bind_group) = write_uniforms(uniforms, ctx, pipelines, blocks, multiview)?;
    let size = (drawing.width, drawing.height);
    let layers = if multiview { 2 } else { 1 };
    let attachments = fit_attachments(attachments, ctx, size, target.format, options.msaa, layers)?;
    let mut profiler = if options.profile {
        profiler.as_mut()
    } else {
        None
    };
    if let Some(p) = profiler.as_mut().filter(|_| view == 0) {
        // Times of an earlier frame that were never read.
        p.discard();
    }
    let query_set = match inputs.queries() {
        Some(q) if q.counting => prepared.occlusion_queries.query_set(),
        _ => None,
    };
    let clear = drawing.background_of(&drawing.plan.passes()[0]);
    let pass_target = attachments.pass_target(target, clear, drawing.depth, query_set);
    let mut rec = Recording {
        ctx,
        encoder,
        pipelines,
        scene: &prepared.gpu,
        uniforms,
        bind_group,
        right_eye_blocks,
        samples: options.msaa,
        profiler,
    };
    let label = format!("{} frame", options.technique.name());
    // Outside the texture technique, the glossy mirrors' reflections first,
    // into the texture technique's textures.
    let reflections = match inputs {
        TechniqueInputs::Texture => None,
        _ if drawing.in_glossy.iter().any(|&g| g) => Some(texture::record_glossy(
            drawing,
            &mut rec,
            textures,
            blocks,
            drawing.in_glossy,
        )?),
        _ => None,
    };
    let drawing = &Drawing {
        glossy_reflections: reflections.as_ref(),
        ..*drawing
    };
    match inputs {
        TechniqueInputs::Stencil {
            curved: Some(slots),
            ..
        } => rec.one_pass(pass_target, &label, |r| {
            virtual_vertex::record(drawing, r, *slots)
        }),
        TechniqueInputs::Stencil { curved: None, .. } => {
            rec.one_pass(pass_target, &label, |r| stencil::record(drawing, r))
        }
        TechniqueInputs::Texture => {
            texture::record(drawing, &mut rec, textures, blocks, pass_target)
        }
        TechniqueInputs::Background => {
            rec.one_pass(pass_target, &label, |r| background::record(drawing, r))
        }
        TechniqueInputs::ClipPlanes(clip) => rec.one_pass(pass_target, &label, |r| {
            clip_planes::record(drawing, r, clip)
        }),
        TechniqueInputs::StencilFirst { bases } => rec.one_pass(pass_target, &label, |r| {
            stencil_first::record_first(drawing, r, bases)
        }),
    }
}

/// After recording: the occlusion queries and the timings resolved into
/// `encoder`, and the frame's report.
fn finish(
    encoder: &mut wgpu::CommandEncoder,
    prepared: &mut PreparedScene,
    resources: &mut FrameResources,
    options: &RenderOptions,
    inputs: TechniqueInputs,
    planned: Planned,
) -> FrameReport {
    let queries = match inputs {
        TechniqueInputs::Stencil { queries, .. } => queries,
        _ => None,
    };
    let skipped = queries.as_ref().map_or(0, |q| q.skipped(&planned.plan));
    if let Some(q) = queries.filter(|q| q.counting) {
        prepared
            .occlusion_queries
            .finish(encoder, q.begun.into_inner());
    }
    let profiler = resources.profiler.as_mut().filter(|_| options.profile);
    let timed = profiler.is_some();
    if let Some(p) = profiler {
        p.resolve(encoder);
    }
    let plan = planned.plan;
    FrameReport {
        passes: plan.passes().len(),
        pruned: plan.pruned(),
        max_depth: plan.max_depth(),
        meshes_uploaded: planned.meshes_uploaded,
        timed,
        skipped,
        plan,
    }
}

/// The pass blocks of `plan` from its `drawables`: each pass's view; its
/// oblique projection (oblique near plane) or, with `clip_distances`, the
/// camera's reflection projection with the mirror plane as a hardware clip
/// distance; its eye, background and `overlay` colours.
fn pass_blocks(
    drawables: &SceneDrawables,
    plan: &Plan,
    clip_distances: bool,
    overlay: Overlay,
) -> Vec<PassUniforms> {
    let d = drawables;
    // Reflection passes clipped by clip distances start from the camera's
    // projection with its far plane at infinity: only primary rays stop at
    // `far` (the plan's oblique projections are built from the same matrix).
    let reflection_projection = plan.camera().reflection_projection();
    plan.passes()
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
        .collect()
}
