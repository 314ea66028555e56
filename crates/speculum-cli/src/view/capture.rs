//! Images out of the window (after egui-wgpu's `capture.rs` and rerun's
//! `texture_readback.rs`): F12's screenshots, drawn again by `speculum
//! render`'s own path, and the script's captures, read back from what the
//! window shows.
//!
//! ```text
//! screenshot   render_scene_curved(shown scene, image options, curved options) at the view's
//!              current size -> the PNG `speculum render` writes for the same scene, camera,
//!              options and size, byte for byte (with --stereo, render_scene_stereo: the PNG
//!              of `speculum render --stereo`)
//! capture      the frame's surface texture read back (Vulkan: COPY_SRC) or, where the surface
//!              cannot be (GL), the same paint jobs painted again into a texture of its size
//!              and format; then the 3D view's rectangle of it, or the whole window
//! ```

use std::path::{Path, PathBuf};

use speculum_scene::Rgba8Image;
use speculum_wgpu::{GpuContext, Renderer, read_texture, render_scene_curved, render_scene_stereo};

use crate::command_prelude::write_image;
use crate::error::CliError;
use crate::view::session::Session;

/// Screenshots' renderer (`speculum render`'s path), made on first use.
#[derive(Default)]
pub(crate) struct Screenshots {
    renderer: Option<Renderer>,
}

impl Screenshots {
    /// The 3D view as `speculum render` draws it, written to `path`.
    pub(crate) fn write(
        &mut self,
        ctx: &GpuContext,
        session: &Session,
        path: &Path,
    ) -> Result<(), CliError> {
        let renderer = match &mut self.renderer {
            Some(r) => r,
            None => self
                .renderer
                .insert(Renderer::new(ctx).map_err(|e| CliError(e.to_string()))?),
        };
        let scene = session.shown_scene();
        let (options, curved) = (session.image_options(), session.curved_options());
        let image = match session.stereo {
            Some(ipd) => {
                render_scene_stereo(renderer, &scene, ipd, &options, &curved).map(|out| out.image)
            }
            None => render_scene_curved(renderer, &scene, &options, &curved).map(|out| out.image),
        }
        .map_err(|e| CliError(e.to_string()))?;
        write_image(path, &image)
    }
}

/// The first `screenshot-NNN.png` in `dir` that does not exist.
pub(crate) fn next_screenshot(dir: &Path) -> PathBuf {
    (1..)
        .map(|n| dir.join(format!("screenshot-{n:03}.png")))
        .find(|p| !p.exists())
        .unwrap_or_else(|| dir.join("screenshot.png"))
}

/// A capture asked for, done at the end of the next frame.
pub(crate) struct Request {
    pub(crate) path: PathBuf,
    /// The whole window rather than the 3D view.
    pub(crate) whole: bool,
}

/// A rectangle of the window in pixels: its top-left corner and size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Region {
    pub(crate) origin: (u32, u32),
    pub(crate) size: (u32, u32),
}

/// A texture to paint the frame into again where the surface's cannot be
/// read back: `size` pixels of `format`.
pub(crate) fn offscreen(
    device: &wgpu::Device,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("speculum view capture"),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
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

/// `region` of what `texture` (the frame, submitted) shows, or all of it,
/// written to `path` as `speculum render` writes its images.
pub(crate) fn write(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    region: Option<Region>,
    path: &Path,
) -> Result<(), CliError> {
    let whole = read_texture(ctx, texture).map_err(|e| CliError(format!("capture: {e}")))?;
    let image = match region {
        Some(region) => crop(&whole, region)?,
        None => whole,
    };
    write_image(path, &image)
}

/// `region` of `image`, which it must fit in.
fn crop(image: &Rgba8Image, region: Region) -> Result<Rgba8Image, CliError> {
    let ((x0, y0), (w, h)) = (region.origin, region.size);
    image.crop(x0, y0, w, h).ok_or_else(|| {
        CliError(format!(
            "capture: the {w} x {h} view does not fit in the {} x {} window",
            image.width(),
            image.height()
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_region_is_cropped_and_must_fit() {
        let rgba: Vec<u8> = (0..4 * 3).flat_map(|i| [i as u8, 0, 0, 255]).collect();
        let image = Rgba8Image::from_rgba(4, 3, rgba).unwrap();
        let region = Region {
            origin: (1, 1),
            size: (2, 2),
        };
        let part = crop(&image, region).unwrap();
        assert_eq!((part.width(), part.height()), (2, 2));
        assert_eq!(part.pixel(0, 0), Some([5, 0, 0, 255]));
        assert_eq!(part.pixel(1, 1), Some([10, 0, 0, 255]));
        let too_big = Region {
            origin: (3, 0),
            size: (2, 1),
        };
        assert!(crop(&image, too_big).is_err());
    }

    #[test]
    fn screenshots_are_numbered_from_the_first_free_name() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(
            next_screenshot(dir.path()),
            dir.path().join("screenshot-001.png")
        );
        std::fs::write(dir.path().join("screenshot-001.png"), b"").unwrap();
        assert_eq!(
            next_screenshot(dir.path()),
            dir.path().join("screenshot-002.png")
        );
    }
}
