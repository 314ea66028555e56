//! Step 1 of a frame: everything that can be refused is refused before
//! anything is planned, uploaded or recorded.
//!
//! ```text
//! scene     prepared on this device; max_bounces within the scene format's limit;
//!           portals only without sphere mirrors and water (refused, never left out:
//!           the curved surfaces' shaders know nothing of portals)
//! curved    how the scene's sphere mirrors and water are drawn (virtual vertices or ray
//!           casting), and that the prepared scene can draw them so
//! device    msaa 1 or 4 (4 where the device has it); clip distances for
//!           ClipMethod::ClipDistances (the clip-planes technique checks its own need of
//!           them when it prepares its inputs)
//! options   occlusion queries only with the stencil technique; no magnifying glossy mirror
//!           (technique::glossy::check)
//! target    a live 2D single-sample RGBA8/BGRA8 (unorm or sRGB) texture with
//!           RENDER_ATTACHMENT, of a size the device draws; no width or height override
//!           that differs from it
//! ```

use crate::error::GpuError;
use crate::frame::target::FrameTarget;
use crate::gpu::context::GpuContext;
use crate::gpu::formats::is_color_target_format;
use crate::options::{ClipMethod, RenderOptions, Technique};
use crate::prepare::virtual_vertex::{CurvedChoice, CurvedSurface, choose};
use crate::prepared::PreparedScene;

/// What the checks found out.
#[derive(Debug, Clone, Copy)]
pub(super) struct Checked {
    /// The target's width and height.
    pub(super) size: (u32, u32),
    /// The curved surface drawn by virtual vertices, if any.
    pub(super) virtual_vertex: Option<CurvedSurface>,
    /// Whether the prepared ray-cast surfaces are drawn.
    pub(super) ray_cast: bool,
}

/// Checks the scene, the options against the device, and `target` (see the
/// module docs), in that order; `target`'s texture has `layers` layers (2
/// for a stereo frame drawn into the layers of one texture).
pub(super) fn check(
    ctx: &GpuContext,
    prepared: &PreparedScene,
    target: &FrameTarget<'_>,
    options: &RenderOptions,
    layers: u32,
) -> Result<Checked, GpuError> {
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
    let scene = &prepared.scene;
    if let Some(first) = scene.portals.first()
        && !(scene.sphere_mirrors.is_empty() && scene.water.is_empty())
    {
        return Err(GpuError::TechniqueNotApplicable {
            technique: options.technique.name(),
            reason: format!(
                "the scene has {} portal(s) (portals[0] \"{}\") and {} sphere mirror(s) and {} \
                 water surface(s): speculum-wgpu draws portals with planar mirrors only (its \
                 ray-cast and virtual-vertex curved surfaces neither pass rays through portals \
                 nor show through them); `speculum trace` renders the scene",
                scene.portals.len(),
                first.id,
                scene.sphere_mirrors.len(),
                scene.water.len()
            ),
        });
    }
    crate::technique::glossy::check(scene)?;
    let (virtual_vertex, ray_cast) = curved(ctx, prepared, options.technique)?;
    check_device(ctx, options)?;
    let size = check_target(ctx, target, layers)?;
    for (what, wanted, actual) in [
        ("width", options.width, size.0),
        ("height", options.height, size.1),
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
    Ok(Checked {
        size,
        virtual_vertex,
        ray_cast,
    })
}

/// How the scene's curved surfaces are drawn with `technique`: the surface
/// drawn by virtual vertices, and whether the ray-cast ones are; `Err` when
/// the prepared scene cannot draw them so.
fn curved(
    ctx: &GpuContext,
    prepared: &PreparedScene,
    technique: Technique,
) -> Result<(Option<CurvedSurface>, bool), GpuError> {
    match choose(ctx, &prepared.scene, technique, &prepared.curved)? {
        CurvedChoice::RayCast => match &prepared.ray_cast_error {
            Some(e) => Err(e.clone()),
            None => Ok((None, true)),
        },
        CurvedChoice::VirtualVertex(surface) => {
            if prepared.virtual_vertex.is_none() {
                return Err(GpuError::InvalidInput {
                    what: "prepared scene".into(),
                    reason: "prepared with CurvedMethod::RayCast: prepare it again with the \
                             virtual-vertex method to draw it so"
                        .into(),
                });
            }
            Ok((Some(surface), false))
        }
        CurvedChoice::None => Ok((None, false)),
    }
}

/// Checks the options that depend on the device, and occlusion queries
/// against the technique.
fn check_device(ctx: &GpuContext, options: &RenderOptions) -> Result<(), GpuError> {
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
    if options.clip == ClipMethod::ClipDistances && !ctx.capabilities().clip_distances {
        return Err(GpuError::MissingFeature {
            feature: "CLIP_DISTANCES",
            adapter: ctx.describe(),
            alternative: "use the oblique near plane (ClipMethod::ObliqueNearPlane) instead",
        });
    }
    Ok(())
}

/// Checks `target` (its texture of `layers` layers) before anything is
/// recorded into the caller's encoder.
fn check_target(
    ctx: &GpuContext,
    target: &FrameTarget<'_>,
    layers: u32,
) -> Result<(u32, u32), GpuError> {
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
        || texture.depth_or_array_layers() != layers
        || texture.sample_count() != 1
    {
        return Err(refuse(format!(
            "needs a single-sample 2D texture of {layers} layer(s), got {:?} with {} layers \
             and {} samples",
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
