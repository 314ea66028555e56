//! Offscreen render targets and reading them back.
//!
//! ```text
//! colour          Rgba8Unorm, linear: a component c is stored as round(clamp(c, 0, 1) * 255),
//!                 no sRGB encoding
//! MSAA            1 or 4 samples; with 4, a single-sample resolve texture receives the
//!                 average at the end of each render pass and is what is read back
//! depth-stencil   Depth24PlusStencil8, same sample count as the colour; with
//!                 RenderTarget::with_sampled_depth also bindable (its depth aspect) for reading
//! readback        rows padded to wgpu::COPY_BYTES_PER_ROW_ALIGNMENT (256) bytes in the
//!                 buffer, unpadded in the Rgba8Image (speculum_scene); row 0 is the top of the image
//! ```

use std::sync::mpsc;

use speculum_scene::Rgba8Image;

use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::formats::COLOR_FORMAT;
use crate::gpu::uniform_array::align_up;

/// A single-sample `width` x `height` colour texture of `format` that is
/// drawn into and copied from (`RENDER_ATTACHMENT | COPY_SRC`): an image
/// to read back, or a stereo eye to copy into its layer.
pub(crate) fn copyable_texture(
    ctx: &GpuContext,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    ctx.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Bytes per row in a readback buffer: `width * 4` rounded up to 256.
pub fn padded_bytes_per_row(width: u32) -> u32 {
    align_up(
        u64::from(width) * 4,
        u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT),
    ) as u32
}

/// Drops the padding at the end of each row.
fn unpad_rows(padded: &[u8], width: u32, height: u32) -> Vec<u8> {
    let row = width as usize * 4;
    let stride = padded_bytes_per_row(width) as usize;
    let mut out = Vec::with_capacity(row * height as usize);
    for r in 0..height as usize {
        out.extend_from_slice(&padded[r * stride..r * stride + row]);
    }
    out
}

/// A colour target (with its resolve texture when multisampled) and a
/// depth-stencil target of the same size.
#[derive(Debug)]
pub struct RenderTarget {
    width: u32,
    height: u32,
    samples: u32,
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    resolve: Option<(wgpu::Texture, wgpu::TextureView)>,
    depth_stencil_view: wgpu::TextureView,
    /// The depth aspect alone, for binding ([`RenderTarget::with_sampled_depth`]).
    depth_view: Option<wgpu::TextureView>,
}

impl RenderTarget {
    /// Creates the textures. `samples` is 1 or 4.
    pub fn new(
        ctx: &GpuContext,
        width: u32,
        height: u32,
        samples: u32,
    ) -> Result<RenderTarget, GpuError> {
        Self::build(ctx, width, height, samples, false)
    }

    /// [`RenderTarget::new`] whose depth can also be bound as a texture
    /// ([`RenderTarget::depth_view`]): the glossy mirrors of the texture
    /// technique read their reflection's depth.
    pub fn with_sampled_depth(
        ctx: &GpuContext,
        width: u32,
        height: u32,
        samples: u32,
    ) -> Result<RenderTarget, GpuError> {
        Self::build(ctx, width, height, samples, true)
    }

    fn build(
        ctx: &GpuContext,
        width: u32,
        height: u32,
        samples: u32,
        sampled_depth: bool,
    ) -> Result<RenderTarget, GpuError> {
        let caps = ctx.capabilities();
        let max = caps.max_texture_side;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GpuError::InvalidSize { width, height, max });
        }
        if !(samples == 1 || samples == 4 && caps.msaa4) {
            return Err(GpuError::UnsupportedMsaa { samples });
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        ctx.scoped("create render target", |_| {
            let texture = |label, format, samples, usage| {
                let t = ctx.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                });
                let v = ctx.create_texture_view(
                    &t,
                    &wgpu::TextureViewDescriptor {
                        label: Some(label),
                        ..Default::default()
                    },
                );
                (t, v)
            };
            // Resolved colour is read back, or sampled by the texture technique.
            let readable = wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING;
            let (color, color_view) = if samples == 1 {
                texture("speculum colour target", COLOR_FORMAT, 1, readable)
            } else {
                texture(
                    "speculum multisampled colour target",
                    COLOR_FORMAT,
                    samples,
                    wgpu::TextureUsages::RENDER_ATTACHMENT,
                )
            };
            let resolve = (samples > 1)
                .then(|| texture("speculum resolved colour target", COLOR_FORMAT, 1, readable));
            let depth_usage = if sampled_depth {
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING
            } else {
                wgpu::TextureUsages::RENDER_ATTACHMENT
            };
            let (depth, depth_stencil_view) = texture(
                "speculum depth-stencil target",
                ctx.capabilities().depth_stencil_format(),
                samples,
                depth_usage,
            );
            let depth_view = sampled_depth.then(|| {
                ctx.create_texture_view(
                    &depth,
                    &wgpu::TextureViewDescriptor {
                        label: Some("speculum depth target, depth aspect"),
                        aspect: wgpu::TextureAspect::DepthOnly,
                        ..Default::default()
                    },
                )
            });
            RenderTarget {
                width,
                height,
                samples,
                color,
                color_view,
                resolve,
                depth_stencil_view,
                depth_view,
            }
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Samples per pixel.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// The colour attachment for a render pass: the multisampled view with
    /// its resolve target, or the single-sample view.
    pub fn color_attachment(
        &self,
        load: wgpu::LoadOp<wgpu::Color>,
    ) -> wgpu::RenderPassColorAttachment<'_> {
        wgpu::RenderPassColorAttachment {
            view: &self.color_view,
            depth_slice: None,
            resolve_target: self.resolve.as_ref().map(|(_, v)| v),
            ops: wgpu::Operations {
                load,
                // The multisampled texture must keep its samples between the
                // passes of one frame; the resolve target gets the average.
                store: wgpu::StoreOp::Store,
            },
        }
    }

    /// The depth-stencil attachment for a render pass.
    pub fn depth_stencil_attachment(
        &self,
        depth_load: wgpu::LoadOp<f32>,
        stencil_load: wgpu::LoadOp<u32>,
    ) -> wgpu::RenderPassDepthStencilAttachment<'_> {
        wgpu::RenderPassDepthStencilAttachment {
            view: &self.depth_stencil_view,
            depth_ops: Some(wgpu::Operations {
                load: depth_load,
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: Some(wgpu::Operations {
                load: stencil_load,
                store: wgpu::StoreOp::Store,
            }),
        }
    }

    /// The depth aspect of the depth-stencil texture, for binding; `None`
    /// unless made by [`RenderTarget::with_sampled_depth`].
    pub fn depth_view(&self) -> Option<&wgpu::TextureView> {
        self.depth_view.as_ref()
    }

    /// A view of [`RenderTarget::resolved_texture`].
    pub fn resolved_view(&self) -> &wgpu::TextureView {
        self.resolve.as_ref().map_or(&self.color_view, |(_, v)| v)
    }

    /// The single-sample colour texture: the target itself, or its resolve
    /// texture with MSAA.
    pub fn resolved_texture(&self) -> &wgpu::Texture {
        self.resolve.as_ref().map_or(&self.color, |(t, _)| t)
    }

    /// Copies the colour back to the CPU, waiting for the GPU.
    pub fn read_image(&self, ctx: &GpuContext) -> Result<Rgba8Image, GpuError> {
        read_texture(ctx, self.resolved_texture())
    }
}

/// Copies a single-sample RGBA8 or BGRA8 texture (unorm or sRGB: the
/// stored bytes) with `COPY_SRC` back to the CPU as an RGBA image, waiting
/// for the GPU.
pub fn read_texture(ctx: &GpuContext, texture: &wgpu::Texture) -> Result<Rgba8Image, GpuError> {
    let (width, height) = (texture.width(), texture.height());
    let bgra = matches!(
        texture.format(),
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
    );
    if !(bgra
        || matches!(
            texture.format(),
            wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Rgba8UnormSrgb
        ))
        || texture.sample_count() != 1
        || !texture.usage().contains(wgpu::TextureUsages::COPY_SRC)
    {
        return Err(GpuError::InvalidInput {
            what: "texture to read back".into(),
            reason: format!(
                "needs a single-sample RGBA8 or BGRA8 texture with COPY_SRC, got {:?} x{} {:?}",
                texture.format(),
                texture.sample_count(),
                texture.usage()
            ),
        });
    }
    let stride = padded_bytes_per_row(width);
    let size = u64::from(stride) * u64::from(height);
    let buffer = ctx.scoped("copy image to readback buffer", |device| {
        let buffer = ctx.create_buffer(&wgpu::BufferDescriptor {
            label: Some("speculum readback buffer"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("speculum readback encoder"),
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(stride),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        ctx.queue().submit([encoder.finish()]);
        buffer
    })?;
    let padded = read_buffer(ctx, &buffer)?;
    let mut rgba = unpad_rows(&padded, width, height);
    if bgra {
        for pixel in rgba.chunks_exact_mut(4) {
            pixel.swap(0, 2);
        }
    }
    Rgba8Image::from_rgba(width, height, rgba).ok_or_else(|| GpuError::Readback {
        details: "readback buffer has the wrong size".into(),
    })
}

pub(crate) fn read_buffer(ctx: &GpuContext, buffer: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
    let (sender, receiver) = mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |result| {
        // The receiver outlives the poll below; a failed send only means it
        // was dropped early, and the recv below reports that.
        let _ = sender.send(result);
    });
    ctx.wait_idle()?;
    receiver
        .recv()
        .map_err(|_| GpuError::Readback {
            details: "the map callback never ran".into(),
        })?
        .map_err(|e| GpuError::Readback {
            details: e.to_string(),
        })?;
    let bytes = {
        let view = buffer
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback {
                details: e.to_string(),
            })?;
        view.to_vec()
    };
    buffer.unmap();
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_padded_to_256_bytes() {
        assert_eq!(padded_bytes_per_row(1), 256);
        assert_eq!(padded_bytes_per_row(64), 256);
        assert_eq!(padded_bytes_per_row(65), 512);
        assert_eq!(padded_bytes_per_row(256), 1024);
    }

    #[test]
    fn unpadding_keeps_each_row_and_drops_the_tail() {
        // 3x2 image: 12 bytes of pixels per row, 256 per padded row. Pixel
        // bytes hold (row * 100 + byte index), padding holds 0xEE.
        let (w, h) = (3u32, 2u32);
        let mut padded = vec![0xEEu8; 512];
        for r in 0..2usize {
            for b in 0..12usize {
                padded[r * 256 + b] = (r * 100 + b) as u8;
            }
        }
        let out = unpad_rows(&padded, w, h);
        let want: Vec<u8> = (0..2usize)
            .flat_map(|r| (0..12usize).map(move |b| (r * 100 + b) as u8))
            .collect();
        assert_eq!(out, want);
    }
}
