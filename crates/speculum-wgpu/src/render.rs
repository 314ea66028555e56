//! Rendering a scene file's scene: plan, upload, execute a technique, read
//! back. The entry point of `speculum render`.
//!
//! ```text
//! 1 scene (width/height overridden, fov kept) -> plan (ZeroToOne, scene near/far,
//!   max_bounces overridden, default budgets)
//! 2 one pass block per plan pass: the pass's view; its oblique projection
//!   (ClipMethod::ObliqueNearPlane) or the camera's projection with the mirror plane
//!   as a hardware clip distance (ClipMethod::ClipDistances); pass 0 is the camera
//! 3 objects and mirror polygons uploaded once, shiny mirrors with their surfaces
//!   (colour or texture, uv map, weight 1 - mix)
//! 4 the technique draws the plan (see `stencil`, `texture`, `background`,
//!   `clip_planes`); the clip-plane technique replaces every mirror pass's
//!   projection by the camera's and clips by the core's plan_clip_planes;
//!   sphere mirrors and water by virtual vertices (`curved`, stencil only) or
//!   ray cast in every pass with the objects (`raycast`)
//! 5 the RGBA8 image is read back: round(clamp(c) * 255), no sRGB
//! ```

use speculum::DepthRange;
use speculum::glam::Vec4;
use speculum::plan::Plan;
use speculum_scene::{PlanOptions, Scene};

use crate::context::GpuContext;
use crate::curved::{CurvedChoice, CurvedOptions};
use crate::depth_order::DepthOrder;
use crate::error::GpuError;
use crate::profiler::PassTiming;
use crate::recorder::Recorder;
use crate::renderer::{LoadMode, Renderer};
use crate::scene_adapter::SceneDrawables;
use crate::target::{Image, RenderTarget};
use crate::uniforms::PassUniforms;

/// How mirrors are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Technique {
    /// Recursive stencil masking (depth-count scheme), one render target.
    #[default]
    Stencil,
    /// Each reflection rendered into its own texture and projected onto its
    /// mirror, children first.
    Texture,
    /// The lecture's background-fill technique: only for one level of
    /// non-overlapping mirrors.
    Background,
    /// No stencil: each reflection clipped by hardware clip distances to
    /// its mirror's portal cone, passes composed deepest first. Needs
    /// `Features::CLIP_DISTANCES`, windows of at most 7 edges and children
    /// of one pass apart on screen (see module `clip_planes`).
    ClipPlanes,
    /// The stencil technique with every first-level mirror drawn into the
    /// stencil (its own reference) before any reflected scene, the stencil
    /// test on for each whole reflected scene.
    StencilFirst,
}

impl Technique {
    /// The name used in messages and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Technique::Stencil => "stencil",
            Technique::Texture => "texture",
            Technique::Background => "background",
            Technique::ClipPlanes => "clip-planes",
            Technique::StencilFirst => "stencil-first",
        }
    }
}

/// How reflected geometry is clipped at the mirror plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ClipMethod {
    /// Lengyel's oblique near plane (the plan's projections): works everywhere.
    #[default]
    ObliqueNearPlane,
    /// A hardware clip distance with the camera's projection; needs
    /// `Features::CLIP_DISTANCES`.
    ClipDistances,
}

/// What [`render_scene`] does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// The technique.
    pub technique: Technique,
    /// Image width, overriding the scene's (the vertical fov is kept).
    pub width: Option<u32>,
    /// Image height, overriding the scene's.
    pub height: Option<u32>,
    /// Overrides the scene's `max_bounces`.
    pub max_bounces: Option<u32>,
    /// Samples per pixel: 1 or 4.
    pub msaa: u32,
    /// Clipping at the mirror plane.
    pub clip: ClipMethod,
    /// Cull each pass's objects to its portal frustum.
    pub cull: bool,
    /// Restrict each pass to its scissor rectangle.
    pub scissor: bool,
    /// Collect GPU timings (where the adapter has timestamp queries).
    pub profile: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            technique: Technique::Stencil,
            width: None,
            height: None,
            max_bounces: None,
            msaa: 1,
            clip: ClipMethod::ObliqueNearPlane,
            cull: true,
            scissor: true,
            profile: false,
        }
    }
}

/// A rendered image and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOutput {
    /// RGBA8, rows top to bottom.
    pub image: Image,
    /// GPU times (empty unless profiling on an adapter with timestamps).
    pub timings: Vec<PassTiming>,
    /// Passes in the plan, the camera's included.
    pub passes: usize,
}

/// Everything a technique needs to draw one frame.
pub(crate) struct Frame<'a> {
    pub(crate) plan: &'a Plan,
    pub(crate) drawables: &'a SceneDrawables,
    pub(crate) depth: DepthOrder,
    pub(crate) clip_distances: bool,
    pub(crate) cull: bool,
    pub(crate) scissor: bool,
    pub(crate) width: u32,
    pub(crate) height: u32,
}

/// Renders `scene` with `options` on `ctx`.
///
/// # Errors
///
/// Every failure is a [`GpuError`]: a bad size or sample count, clip
/// distances on an adapter without them, a technique that does not apply to
/// the scene, a planner error, or a wgpu error.
///
/// ```
/// use speculum_scene::Scene;
/// use speculum_wgpu::{GpuContext, RenderOptions, render_scene};
/// let Ok(ctx) = GpuContext::from_env() else { return };
/// let scene = Scene::from_json_str(r#"{
///   "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 16, "height": 16},
///   "background": [0, 0, 1], "max_bounces": 1,
///   "objects": [{"kind": "box", "center": [0, 0, 0], "half_extents": [0.5, 0.5, 0.5],
///                "color": [1, 0, 0]}] }"#, "doc.json").unwrap();
/// let out = render_scene(&ctx, &scene, &RenderOptions::default()).unwrap();
/// assert_eq!(out.image.pixel(8, 8), Some([255, 0, 0, 255]));
/// assert_eq!(out.image.pixel(0, 0), Some([0, 0, 255, 255]));
/// assert_eq!(out.passes, 1);
/// ```
pub fn render_scene(
    ctx: &GpuContext,
    scene: &Scene,
    options: &RenderOptions,
) -> Result<RenderOutput, GpuError> {
    let mut renderer = Renderer::new(ctx)?;
    render_scene_with(&mut renderer, scene, options)
}

/// [`render_scene`] with a renderer that keeps its pipelines, and the
/// virtual-vertex method's refined objects of the last scene, between
/// frames (for repeated frames, as in animations and benchmarks).
pub fn render_scene_with(
    renderer: &mut Renderer,
    scene: &Scene,
    options: &RenderOptions,
) -> Result<RenderOutput, GpuError> {
    render_scene_curved(renderer, scene, options, &CurvedOptions::default())
}

/// [`render_scene_with`] with the method for sphere mirrors and water
/// surfaces, and the tessellation of geometry seen in them by virtual
/// vertices, set by `curved` (see [`crate::curved`] and [`crate::raycast`]).
///
/// # Errors
///
/// Those of [`render_scene`], and for a scene with a sphere mirror or a
/// water surface: with [`crate::CurvedMethod::VirtualVertex`],
/// [`GpuError::TechniqueNotApplicable`] for a scene or technique it cannot
/// draw exactly and [`GpuError::MissingFeature`] without `CLIP_DISTANCES`;
/// [`GpuError::InvalidInput`] for a `max_edge` that is not positive when
/// virtual vertices are used; when ray casting, [`GpuError::MissingFeature`]
/// on an adapter without storage buffers in fragment shaders and
/// [`GpuError::InvalidInput`] for a scene too large to bind.
pub fn render_scene_curved(
    renderer: &mut Renderer,
    scene: &Scene,
    options: &RenderOptions,
    curved: &CurvedOptions,
) -> Result<RenderOutput, GpuError> {
    let ctx = renderer.context().clone();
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
    let curved_choice = crate::curved::choose(&ctx, scene, options.technique, curved)?;
    let curved_surface = match curved_choice {
        CurvedChoice::VirtualVertex(surface) => Some(surface),
        CurvedChoice::None | CurvedChoice::RayCast => None,
    };
    if options.msaa != 1 && options.msaa != 4 {
        return Err(GpuError::UnsupportedMsaa {
            samples: options.msaa,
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
    let mut scene = scene.clone();
    if let Some(w) = options.width {
        scene.camera.width = w;
    }
    if let Some(h) = options.height {
        scene.camera.height = h;
    }
    let (width, height) = (scene.camera.width, scene.camera.height);
    let max = ctx.capabilities().max_texture_side;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(GpuError::InvalidSize { width, height, max });
    }
    let plan = scene
        .plan(&PlanOptions {
            depth_range: if ctx.capabilities().float_depth {
                DepthRange::ReverseZ
            } else {
                DepthRange::ZeroToOne
            },
            infinite_far: false,
            max_bounces: options.max_bounces,
            ..PlanOptions::default()
        })
        .map_err(|e| GpuError::Plan {
            details: e.to_string(),
        })?;
    let eyes: Vec<_> = plan.passes().iter().map(|p| p.eye).collect();
    let mut drawables = SceneDrawables::new(&scene, &eyes, height)?;
    let max_bounces = options.max_bounces.unwrap_or(scene.max_bounces);
    let ray_cast_scene = if curved_choice == CurvedChoice::RayCast {
        drawables = drawables.with_ray_cast_surfaces(&scene)?;
        let slots = crate::raycast::scene_buffer(&scene, max_bounces, curved.mesh_hierarchy)?;
        crate::raycast::check(&ctx, core::mem::size_of_val(slots.as_slice()) as u64)?;
        Some(slots)
    } else {
        None
    };
    let camera_projection = plan.camera().projection;
    // Reflection passes clipped by clip distances start from the camera's
    // projection with its far plane at infinity: only primary rays stop at
    // `far` (the plan's oblique projections are built from the same matrix).
    let reflection_projection = plan.camera().reflection_projection();
    let clip_sets = if options.technique == Technique::ClipPlanes {
        if !ctx.capabilities().clip_distances {
            return Err(GpuError::MissingFeature {
                feature: "CLIP_DISTANCES",
                adapter: ctx.describe(),
                alternative: "the clip-planes technique clips by hardware clip distances; use \
                              the stencil technique (--technique stencil) instead",
            });
        }
        let polygons: Vec<&[speculum::glam::Vec3]> = scene
            .mirrors
            .iter()
            .map(|m| m.vertices.as_slice())
            .collect();
        Some(crate::clip_planes::plane_sets(&plan, &polygons)?)
    } else {
        None
    };
    let mut passes: Vec<PassUniforms> = plan
        .passes()
        .iter()
        .map(|pass| {
            let clip_plane: Option<Vec4> = pass.clip_plane.map(|p| p.to_vec4());
            let projection = if clip_distances && pass.parent.is_some() {
                reflection_projection
            } else {
                pass.projection
            };
            PassUniforms::new(pass.view, projection, clip_plane, &drawables.shading)
                .with_background(drawables.background)
                .with_eye(pass.eye, pass.depth())
        })
        .collect();
    if let Some(sets) = &clip_sets {
        for ((block, pass), set) in passes.iter_mut().zip(plan.passes()).zip(sets) {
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
    let curved_draws = curved_surface
        .map(|s| {
            renderer
                .curved_cache
                .get(&scene, s, curved, height, max_bounces)
        })
        .transpose()?;
    let curved_slots = curved_draws.as_ref().map(|d| {
        let block = |projection| {
            PassUniforms::new(plan.camera().view, projection, None, &drawables.shading)
                .with_background(drawables.background)
                .with_eye(scene.camera.eye, 0)
                .with_curved(d.params)
        };
        passes.push(block(camera_projection));
        passes.push(block(reflection_projection));
        crate::curved::CurvedSlots {
            block: passes.len() - 2,
            inside_block: passes.len() - 1,
            first_object: drawables.objects.len() + drawables.ray_cast.len(),
            object_count: d.objects.len(),
            surface: 3 * drawables.mirrors.len(),
        }
    });
    let frame = Frame {
        plan: &plan,
        drawables: &drawables,
        depth: if ctx.capabilities().float_depth {
            DepthOrder::Reversed
        } else {
            DepthOrder::Standard
        },
        clip_distances,
        cull: options.cull,
        scissor: options.scissor,
        width,
        height,
    };
    renderer.clear_timings();
    // Mirror drawables: m in the weight of its reflection (with its shiny
    // surface, if any), mirror_count + m black, 2 * mirror_count + m in the
    // background colour (the clip-plane technique's window fill).
    let mirrors: Vec<_> = drawables
        .mirrors
        .iter()
        .cloned()
        .chain(drawables.mirrors.iter().map(|m| crate::DrawObject {
            mesh: m.mesh.clone(),
            color: [0.0; 3],
        }))
        .chain(drawables.mirrors.iter().map(|m| crate::DrawObject {
            mesh: m.mesh.clone(),
            color: drawables.background,
        }))
        .chain(curved_draws.iter().map(|d| d.mesh.clone()))
        .collect();
    // Objects: the scene's, then the ray-cast surfaces (module `raycast`),
    // then the virtual-vertex method's refined objects.
    let objects: Vec<_> = drawables
        .objects
        .iter()
        .chain(&drawables.ray_cast)
        .chain(curved_draws.iter().flat_map(|d| d.objects.iter()))
        .cloned()
        .collect();
    let mut gpu_scene =
        renderer.upload_scene_with_surfaces(&objects, &mirrors, &drawables.mirror_surfaces)?;
    if let Some(slots) = &ray_cast_scene {
        gpu_scene.set_ray_cast_scene(&ctx, renderer.pipelines().layouts(), slots)?;
    }
    // Every technique but `texture` draws the whole frame into one target.
    let mut one_target = |label: &str,
                          body: &mut dyn FnMut(&mut Recorder<'_>) -> Result<(), GpuError>|
     -> Result<Image, GpuError> {
        let target = RenderTarget::new(&ctx, width, height, options.msaa)?;
        renderer.record_frame(
            &target,
            &gpu_scene,
            &passes,
            LoadMode::Clear {
                background: drawables.background,
                depth: frame.depth,
            },
            options.profile.then_some(label),
            |rec| body(rec),
        )?;
        target.read_image(&ctx)
    };
    let image = match options.technique {
        Technique::Stencil => one_target("stencil frame", &mut |rec| match (
            &curved_draws,
            curved_slots,
        ) {
            (Some(draws), Some(slots)) => crate::curved::record(&frame, rec, draws, slots),
            _ => crate::stencil::record(&frame, rec),
        })?,
        Technique::Background => {
            crate::background::check(&plan)?;
            one_target("background frame", &mut |rec| {
                crate::background::record(&frame, rec)
            })?
        }
        Technique::StencilFirst => {
            let bases = crate::stencil::first_bases(&frame)?;
            one_target("stencil-first frame", &mut |rec| {
                crate::stencil::record_first(&frame, rec, &bases)
            })?
        }
        Technique::ClipPlanes => {
            let sets = clip_sets.as_deref().unwrap_or(&[]);
            one_target("clip-planes frame", &mut |rec| {
                crate::clip_planes::record(&frame, rec, sets)
            })?
        }
        Technique::Texture => crate::texture::render(
            renderer,
            &frame,
            &gpu_scene,
            &passes,
            options.msaa,
            options.profile,
        )?
        .read_image(&ctx)?,
    };
    Ok(RenderOutput {
        image,
        timings: renderer.last_timings().to_vec(),
        passes: plan.passes().len(),
    })
}
