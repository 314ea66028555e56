//! A stereo frame ([`crate::Renderer::draw_stereo`]): both eyes planned
//! together, each drawn from its share of the pair's plan, in one render
//! pass for both eyes (multiview) where it can be, else per eye.
//!
//! ```text
//! 1 check     each eye's target as a mono frame's (two views of one size and format, or
//!             the two layers of one texture, with COPY_DST at msaa 4: each eye is resolved
//!             into a texture of its own and copied into its layer); the cameras share fov_y, near and far; no
//!             occlusion queries; curved surfaces only by ray casting
//! 2 plan      one StereoPlan of the two cameras (speculum::plan::build_world of the pair);
//!             the meshes fitted once to every virtual eye of both eyes
//! 3 inputs    for each eye, left first: its eye plan (StereoPlan::eye_plan) with its pass
//!             blocks and technique inputs, as a mono frame's; an Overlay::Isolate(id) names
//!             a pass of the pair's plan, found in each eye's plan by its path
//! 4 record    multiview (multiview_fits: a layered target, Features::MULTIVIEW, one sample,
//!             a technique of one render pass, no glossy mirror, both eye plans with the
//!             same passes drawn alike): one walk of the left eye's plan, each draw for both
//!             layers, the left eye's blocks then the right eye's in one uniform array
//!             (frame::record_multiview);
//!             else per eye, left first: its plan drawn as a mono frame is, with that eye's
//!             uniforms and textures, into its target
//! ```
//!
//! Both eyes' technique inputs are made before either is recorded, so a
//! plan the technique refuses in one eye records nothing. Each eye's plan
//! equals its mono plan wherever the mono plan keeps the same passes, so
//! each eye's image is then the mono frame of its camera, byte for byte,
//! but where a sphere's tessellation (fitted once, to both eyes' virtual
//! eyes) differs from the one its mono frame fits. A multiview frame holds
//! in each layer what the frame drawn per eye does, byte for byte: the
//! pass blocks are the same, the draws of a pass are the same for both
//! eyes (the same passes, drawn alike, the same levels of detail), each
//! drawn in the rectangle holding both eyes' scissors (which only widens
//! where a pass may draw: the stencil, or the clip planes, keep each
//! eye's draws to its own window) and culled by both eyes' frusta (which
//! only keeps draws that cover no pixel of one eye). The report says how
//! the frame was drawn ([`StereoMode`]) and whether the device has
//! multiview.

use speculum::plan::{self, Budgets, Eye, Plan, StereoPlan};

use crate::camera::FrameCamera;
use crate::error::GpuError;
use crate::frame::check::{Checked, check};
use crate::frame::target::{FrameReport, FrameTarget, StereoMode, StereoReport, StereoTarget};
use crate::frame::{
    EyeInputs, Parts, Planned, RecordInto, TechniqueInputs, drawing, eye_inputs, finish, fit,
    plan_camera, plan_error, record, record_eye, world,
};
use crate::gpu::context::GpuContext;
use crate::options::{Overlay, RenderOptions};
use crate::prepared::PreparedScene;
use crate::technique::drawing::{Drawing, plan_focal_px};

/// Records one stereo frame (see the module docs).
pub(crate) fn draw_stereo(
    parts: Parts<'_>,
    prepared: &mut PreparedScene,
    target: &StereoTarget<'_>,
    cameras: &[FrameCamera; 2],
    options: &RenderOptions,
) -> Result<StereoReport, GpuError> {
    let Parts {
        ctx,
        pipelines,
        resources,
        encoder,
    } = parts;
    check_cameras(cameras, options)?;
    let layer_views;
    let (targets, layers) = match target {
        StereoTarget::Views(views) => (*views, 1),
        StereoTarget::Layers(texture) => {
            layer_views = layers_of(ctx, texture)?;
            let [left, right] = &layer_views;
            let format = texture.format();
            let target = |view| FrameTarget { view, format };
            ([target(left), target(right)], 2)
        }
    };
    let checked = [
        check(ctx, prepared, &targets[0], options, layers)?,
        check(ctx, prepared, &targets[1], options, layers)?,
    ];
    let (size, format) = (checked[0].size, targets[0].format);
    if checked[1].size != size || targets[1].format != format {
        return Err(GpuError::InvalidTarget {
            reason: format!(
                "the two eyes' targets differ: left {} x {} {format:?}, right {} x {} {:?}; a \
                 stereo frame draws both eyes at one size and format",
                size.0, size.1, checked[1].size.0, checked[1].size.1, targets[1].format
            ),
        });
    }
    if let StereoTarget::Layers(texture) = target
        && options.msaa > 1
        && !texture.usage().contains(wgpu::TextureUsages::COPY_DST)
    {
        return Err(GpuError::InvalidTarget {
            reason: format!(
                "a layered stereo target drawn with msaa {} needs TextureUsages::COPY_DST: each \
                 eye is resolved into a texture of its own and copied into its layer",
                options.msaa
            ),
        });
    }
    if checked[0].virtual_vertex.is_some() {
        return Err(GpuError::TechniqueNotApplicable {
            technique: options.technique.name(),
            reason: "a stereo frame draws sphere mirrors and water by ray casting only (the \
                     virtual-vertex surface is tessellated for one eye): prepare the scene \
                     with CurvedMethod::RayCast"
                .into(),
        });
    }
    let (left, depth) = plan_camera(ctx, &cameras[0], size)?;
    let (right, _) = plan_camera(ctx, &cameras[1], size)?;
    let max_bounces = options.max_bounces.unwrap_or(prepared.scene.max_bounces);
    let pair = plan::build_world(
        &[left, right],
        &world(prepared, options),
        max_bounces as usize,
        &Budgets::default(),
    )
    .map_err(plan_error)?;
    let eyes: Vec<_> = pair
        .passes()
        .iter()
        .flat_map(|p| p.eyes.iter().flatten().map(|e| e.eye))
        .collect();
    let meshes_uploaded = fit(prepared, checked[0], &eyes, &cameras[0], max_bounces)?;
    // Both eyes' inputs first: an eye the technique cannot draw is refused
    // before anything is recorded.
    let eye_options = Eye::BOTH.map(|eye| RenderOptions {
        overlay: eye_overlay(options.overlay, &pair, eye),
        ..*options
    });
    let mut inputs = Vec::with_capacity(2);
    for eye in Eye::BOTH {
        let planned = Planned {
            plan: pair.eye_plan(eye),
            depth,
            max_bounces,
            meshes_uploaded,
        };
        let options = &eye_options[eye];
        inputs.push(eye_inputs(
            ctx,
            prepared,
            &cameras[eye],
            options,
            checked[eye],
            planned,
        )?);
    }
    let multiview = match target {
        StereoTarget::Layers(texture) if multiview_fits(ctx, prepared, options, &inputs) => {
            Some(*texture)
        }
        _ => None,
    };
    if let Some(texture) = multiview {
        let [left, right]: [EyeInputs; 2] =
            inputs.try_into().map_err(|_| GpuError::InvalidInput {
                what: "stereo frame".into(),
                reason: "not two eyes planned".into(),
            })?;
        let view = both_layers(ctx, texture)?;
        let target = FrameTarget {
            view: &view,
            format,
        };
        let parts = Parts {
            ctx,
            pipelines,
            resources,
            encoder,
        };
        // Both eyes' options differ at most in the overlay's isolated pass,
        // which has one id in both plans (they have the same passes).
        let options = &eye_options[Eye::Left];
        let eyes = record_multiview(parts, prepared, &target, options, checked[0], [left, right])?;
        return Ok(StereoReport {
            eyes,
            plan: pair,
            mode: StereoMode::Multiview,
            multiview_offered: ctx.capabilities().multiview,
        });
    }
    // A multisampled eye drawn into one layer resolves into a texture of
    // its own first, then is copied into its layer
    // (FrameResources::layer_resolve says why).
    let resolve = match target {
        StereoTarget::Layers(texture) if options.msaa > 1 => {
            Some((*texture, resources.layer_resolve(ctx, size, format)?))
        }
        _ => None,
    };
    let mut reports = Vec::with_capacity(2);
    for (eye, inputs) in Eye::BOTH.into_iter().zip(inputs) {
        let parts = Parts {
            ctx,
            pipelines: &mut *pipelines,
            resources: &mut *resources,
            encoder: &mut *encoder,
        };
        let options = &eye_options[eye];
        let view = eye as usize;
        let resolved;
        let target = match &resolve {
            Some((_, (_, scratch))) => {
                resolved = FrameTarget {
                    view: scratch,
                    format,
                };
                &resolved
            }
            None => &targets[eye],
        };
        reports.push(record_eye(
            parts,
            prepared,
            target,
            options,
            checked[eye],
            inputs,
            view,
        )?);
        if let Some((layered, (scratch, _))) = &resolve {
            copy_into_layer(encoder, scratch, layered, eye as u32, size);
        }
    }
    let [left, right]: [_; 2] = reports.try_into().map_err(|_| GpuError::InvalidInput {
        what: "stereo frame".into(),
        reason: "not two eyes drawn".into(),
    })?;
    Ok(StereoReport {
        eyes: [left, right],
        plan: pair,
        mode: StereoMode::PerEye,
        multiview_offered: ctx.capabilities().multiview,
    })
}

/// Step 4 of a stereo frame drawn with multiview: both eyes' plans (the
/// same passes, [`multiview_fits`]) recorded at once into
/// `target`, a two-layer view of the stereo target, the left eye's plan
/// walked with the right eye's beside it ([`Drawing::right_eye`]) and the
/// right eye's pass blocks after the left eye's; each eye's report.
fn record_multiview(
    parts: Parts<'_>,
    prepared: &mut PreparedScene,
    target: &FrameTarget<'_>,
    options: &RenderOptions,
    checked: Checked,
    [left, right]: [EyeInputs; 2],
) -> Result<[FrameReport; 2], GpuError> {
    let mut parts = parts;
    let right_eye_blocks = left.blocks.len();
    let blocks = [left.blocks.as_slice(), right.blocks.as_slice()].concat();
    let drawing = Drawing {
        right_eye: Some(&right.planned.plan),
        ..drawing(
            prepared,
            checked,
            &left.planned,
            &left.inputs,
            &left.glossy,
            options,
        )
    };
    let into = RecordInto::Multiview {
        target,
        right_eye_blocks,
    };
    record(
        &mut parts,
        prepared,
        &drawing,
        &left.inputs,
        &blocks,
        into,
        options,
    )?;
    let Parts {
        encoder, resources, ..
    } = parts;
    Ok([left, right].map(|eye| {
        finish(
            encoder,
            prepared,
            resources,
            options,
            eye.inputs,
            eye.planned,
        )
    }))
}

/// Whether the stereo frame whose eyes' `inputs` are made draws with
/// multiview into its layered target (see [`StereoMode::Multiview`]): the
/// device has `Features::MULTIVIEW`; one sample; a technique of one
/// render pass (not the texture technique, whose passes render into
/// textures of their own); no pass in a glossy mirror's reflection
/// (rendered into a texture first, as the texture technique does); and
/// both eyes' plans with the same passes, drawn alike: one tree of the
/// same paths, stencil references, windings and occluded surfaces, as many
/// pass blocks, the same technique inputs (the clip-plane technique's
/// orders of children, the stencil-first technique's bases) and the same
/// level of detail of every sphere in every pass. Anything else is drawn
/// per eye, as a frame in two views is.
fn multiview_fits(
    ctx: &GpuContext,
    prepared: &PreparedScene,
    options: &RenderOptions,
    inputs: &[EyeInputs],
) -> bool {
    let [left, right] = inputs else {
        return false;
    };
    let one_pass = !matches!(left.inputs, TechniqueInputs::Texture);
    let glossy = left.glossy.iter().chain(&right.glossy).any(|&g| g);
    ctx.capabilities().multiview
        && options.msaa == 1
        && one_pass
        && !glossy
        && left.blocks.len() == right.blocks.len()
        && same_passes(&left.planned.plan, &right.planned.plan)
        && same_inputs(&left.inputs, &right.inputs)
        && same_levels_of_detail(prepared, &left.planned.plan, &right.planned.plan)
}

/// Whether `left` and `right` have the same passes as far as a technique's
/// walk is concerned: everything but what each eye sees them by (eye,
/// matrices, region, pixels, scissor, frustum, weight), which the pass
/// blocks and [`crate::technique::drawing::Drawing::right_eye`] carry.
fn same_passes(left: &Plan, right: &Plan) -> bool {
    let (l, r) = (left.passes(), right.passes());
    l.len() == r.len()
        && l.iter().zip(r).all(|(a, b)| {
            a.id == b.id
                && a.parent == b.parent
                && a.children == b.children
                && a.path == b.path
                && a.stencil_ref == b.stencil_ref
                && a.flips_winding == b.flips_winding
                && a.clip_plane == b.clip_plane
                && a.occluded_mirrors == b.occluded_mirrors
                && a.occluded_portals == b.occluded_portals
        })
}

/// Whether the technique walks both eyes' plans alike: the clip-plane
/// technique the children in the same order, with planes in the same
/// passes; the stencil-first technique from the same bases.
fn same_inputs(left: &TechniqueInputs, right: &TechniqueInputs) -> bool {
    match (left, right) {
        (TechniqueInputs::ClipPlanes(l), TechniqueInputs::ClipPlanes(r)) => {
            l.orders == r.orders
                && l.sets.len() == r.sets.len()
                && l.sets
                    .iter()
                    .zip(&r.sets)
                    .all(|(a, b)| a.is_some() == b.is_some())
        }
        (
            TechniqueInputs::StencilFirst { bases: l },
            TechniqueInputs::StencilFirst { bases: r },
        ) => l == r,
        (
            TechniqueInputs::Stencil {
                curved: None,
                queries: None,
            },
            TechniqueInputs::Stencil {
                curved: None,
                queries: None,
            },
        )
        | (TechniqueInputs::Background, TechniqueInputs::Background) => true,
        _ => false,
    }
}

/// Whether every sphere object is drawn at the same level of detail in
/// each pass of both eyes (chosen by the distance from the pass's eye,
/// `SceneDrawables::lod_for`): a multiview drawing draws one mesh for both.
fn same_levels_of_detail(prepared: &PreparedScene, left: &Plan, right: &Plan) -> bool {
    let d = &prepared.drawables;
    // The focal length a Drawing chooses with: both eyes share the
    // projection's y scale and the height.
    let focal = plan_focal_px(left, left.camera().viewport.y);
    left.passes().iter().zip(right.passes()).all(|(a, b)| {
        (0..d.object_bounds.len()).all(|k| d.lod_for(k, a.eye, focal) == d.lod_for(k, b.eye, focal))
    })
}

/// `overlay` for `eye`: [`Overlay::Isolate`] names a pass of the `pair`'s
/// plan, which the eye's plan ([`StereoPlan::eye_plan`]) numbers by its
/// own ids: the pass of the same path, or none.
fn eye_overlay(overlay: Overlay, pair: &StereoPlan, eye: Eye) -> Overlay {
    match overlay {
        Overlay::Isolate(id) => {
            let drawn = pair.eye_plan(eye);
            let path = pair.passes().get(id).map(|p| &p.common.path);
            let found = drawn.passes().iter().find(|p| Some(&p.path) == path);
            Overlay::Isolate(found.map_or(usize::MAX, |p| p.id))
        }
        other => other,
    }
}

/// The pair's cameras share one field of view, near and far (the meshes
/// are fitted once for both), and the options draw no occlusion queries
/// (their results are kept per pass of one eye).
fn check_cameras(cameras: &[FrameCamera; 2], options: &RenderOptions) -> Result<(), GpuError> {
    let [l, r] = cameras;
    if (l.fov_y_deg(), l.near(), l.far()) != (r.fov_y_deg(), r.near(), r.far()) {
        return Err(GpuError::InvalidInput {
            what: "stereo cameras".into(),
            reason: format!(
                "the eyes' fov_y_deg, near and far differ (left {}, {}, {}; right {}, {}, {}): \
                 a stereo frame draws two eyes of one projection",
                l.fov_y_deg(),
                l.near(),
                l.far(),
                r.fov_y_deg(),
                r.near(),
                r.far()
            ),
        });
    }
    if options.occlusion_queries {
        return Err(GpuError::InvalidInput {
            what: "RenderOptions::occlusion_queries".into(),
            reason: "not drawn in stereo frames (the queries are kept per pass of one eye): \
                     turn them off for draw_stereo"
                .into(),
        });
    }
    Ok(())
}

/// Copies `eye` (a `size` single-layer texture) into layer `layer` of
/// `layered`.
fn copy_into_layer(
    encoder: &mut wgpu::CommandEncoder,
    eye: &wgpu::Texture,
    layered: &wgpu::Texture,
    layer: u32,
    (width, height): (u32, u32),
) {
    encoder.copy_texture_to_texture(
        eye.as_image_copy(),
        wgpu::TexelCopyTextureInfo {
            texture: layered,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: 0,
                y: 0,
                z: layer,
            },
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
}

/// A 2D-array view of both layers of `texture`, the colour attachment of
/// a multiview render pass (its shape is checked by [`layers_of`]).
fn both_layers(ctx: &GpuContext, texture: &wgpu::Texture) -> Result<wgpu::TextureView, GpuError> {
    ctx.scoped("view the stereo target's layers", |_| {
        ctx.create_texture_view(
            texture,
            &wgpu::TextureViewDescriptor {
                label: Some("speculum stereo eyes"),
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                base_array_layer: 0,
                array_layer_count: Some(2),
                ..Default::default()
            },
        )
    })
    .map_err(|e| GpuError::InvalidTarget {
        reason: format!("the layered texture cannot be drawn into (destroyed?): {e}"),
    })
}

/// Views of layers 0 (left) and 1 (right) of `texture`; its shape is
/// checked with each eye's target.
fn layers_of(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
) -> Result<[wgpu::TextureView; 2], GpuError> {
    if texture.depth_or_array_layers() != 2 || texture.dimension() != wgpu::TextureDimension::D2 {
        return Err(GpuError::InvalidTarget {
            reason: format!(
                "a stereo frame's layered target is a 2D texture of two layers (left, right), \
                 got {:?} with {} layers",
                texture.dimension(),
                texture.depth_or_array_layers()
            ),
        });
    }
    let layer = |base_array_layer| {
        ctx.create_texture_view(
            texture,
            &wgpu::TextureViewDescriptor {
                label: Some("speculum stereo eye"),
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer,
                array_layer_count: Some(1),
                ..Default::default()
            },
        )
    };
    ctx.scoped("view the stereo target's layers", |_| [layer(0), layer(1)])
        .map_err(|e| GpuError::InvalidTarget {
            reason: format!("the layered texture cannot be drawn into (destroyed?): {e}"),
        })
}
