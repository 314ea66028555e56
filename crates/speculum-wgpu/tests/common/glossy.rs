//! Glossy mirrors against the tracer on the mirrors' pixels (the measures
//! are `speculum_scene::compare::masked_error` over `mirror_pixels`, as in
//! `examples/glossy_error.rs`): the converged reference and the GPU images.

use speculum_scene::{Rgba8Image, Scene, TraceOptions, compare};

/// The tracer's image of `scene`, one ray per pixel centre and `paths`
/// paths per glossy pixel (seed 0).
pub fn trace_glossy(scene: &Scene, paths: u32) -> Rgba8Image {
    compare::traced_rgba8(
        scene,
        &TraceOptions {
            rough_samples: paths,
            ..TraceOptions::default()
        },
    )
}

/// The texture technique's image of `scene` (at its camera's size) with its
/// glossy mirrors filtered by `filter`.
pub fn render_glossy(
    ctx: &speculum_wgpu::GpuContext,
    scene: &Scene,
    filter: speculum_wgpu::low_level::GlossyFilter,
) -> Result<Rgba8Image, speculum_wgpu::GpuError> {
    let options = speculum_wgpu::RenderOptions {
        technique: speculum_wgpu::Technique::Texture,
        ..speculum_wgpu::RenderOptions::default()
    };
    render_glossy_with(ctx, scene, filter, &options)
}

/// [`render_glossy`] with `options` (their technique and size are the
/// caller's).
pub fn render_glossy_with(
    ctx: &speculum_wgpu::GpuContext,
    scene: &Scene,
    filter: speculum_wgpu::low_level::GlossyFilter,
    options: &speculum_wgpu::RenderOptions,
) -> Result<Rgba8Image, speculum_wgpu::GpuError> {
    let mut renderer = speculum_wgpu::Renderer::new(ctx)?;
    let mut prepared = renderer.prepare(scene)?;
    prepared.set_glossy_filter(filter);
    let out = speculum_wgpu::render_prepared(&mut renderer, &mut prepared, &scene.camera, options)?;
    Ok(out.image)
}
