//! Glossy mirrors against the tracer on the mirrors' pixels: the measures
//! of `examples/glossy_error.rs` (MAE in 8-bit levels, PSNR in dB), the
//! converged reference and the mirror mask.

use speculum_scene::{Rgba8Image, Scene, TraceOptions, Tracer};

/// The tracer's image of `scene`, one ray per pixel centre and `paths`
/// paths per glossy pixel (seed 0).
pub fn trace_glossy(scene: &Scene, paths: u32) -> Rgba8Image {
    let linear = Tracer::new(scene).render(&TraceOptions {
        rough_samples: paths,
        ..TraceOptions::default()
    });
    let rgba = linear
        .to_rgb8()
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    Rgba8Image::from_rgba(linear.width(), linear.height(), rgba).expect("image size")
}

/// Which pixels' primary rays meet a mirror first (row-major).
pub fn mirror_mask(scene: &Scene) -> Vec<bool> {
    let tracer = Tracer::new(scene);
    let (w, h) = (scene.camera.width, scene.camera.height);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| !tracer.trace_pixel(x, y).mirror_path.is_empty())
        .collect()
}

/// (MAE in 8-bit levels, PSNR in dB) of `image` against `reference` over
/// the channels of the pixels of `mask`.
pub fn mirror_error(image: &Rgba8Image, reference: &Rgba8Image, mask: &[bool]) -> (f64, f64) {
    let w = image.width();
    let (mut abs, mut sq, mut n) = (0.0, 0.0, 0usize);
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let (a, b) = (image.rgb_at(x, y), reference.rgb_at(x, y));
        for c in 0..3 {
            let d = f64::from(a[c]) - f64::from(b[c]);
            abs += d.abs();
            sq += d * d;
            n += 1;
        }
    }
    let n = n.max(1) as f64;
    let psnr = 10.0 * (255.0 * 255.0 / (sq / n).max(1e-12)).log10();
    (abs / n, psnr)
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
    use speculum_wgpu::{FrameCamera, FrameTarget, Renderer};
    let mut renderer = Renderer::new(ctx)?;
    let mut prepared = renderer.prepare(scene)?;
    prepared.set_glossy_filter(filter);
    let size = (scene.camera.width, scene.camera.height);
    let texture = super::readable_texture(ctx, size, speculum_wgpu::COLOR_FORMAT);
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = ctx
        .device()
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("glossy test frame"),
        });
    renderer.draw(
        &mut encoder,
        &mut prepared,
        &FrameTarget::new(&view),
        &FrameCamera::of_scene(&scene.camera)?,
        options,
    )?;
    ctx.queue().submit([encoder.finish()]);
    speculum_wgpu::read_texture(ctx, &texture)
}
