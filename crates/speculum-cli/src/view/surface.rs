//! The window's surface: made for the window, configured at the window's
//! size, and each frame's texture acquired from it (after wgpu's examples'
//! `SurfaceWrapper::{resume, resize, acquire}`).
//!
//! ```text
//! format     a non-sRGB RGBA8 or BGRA8 format where the window offers one, so the window
//!            shows the bytes `speculum render` writes (the renderer stores linear values,
//!            egui draws the view's texels unchanged: no filtering, no dithering)
//! usage      RENDER_ATTACHMENT, and COPY_SRC where offered (`capture` reads the frame back;
//!            elsewhere it paints the frame again into a texture)
//! resize     configured again whenever the window's size differs from the configuration's;
//!            a minimised (0 x 0) window draws nothing
//! acquire    success or suboptimal: the frame's texture; timeout or occluded: skip the frame;
//!            outdated: configure again and skip; lost: make the surface again and skip
//! ```

use std::sync::Arc;

use winit::window::Window;

use crate::error::CliError;

/// A configured surface of a window.
pub(crate) struct Surface {
    window: Arc<Window>,
    /// What the surface was made by, to make it again when it is lost.
    instance: wgpu::Instance,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
}

impl Surface {
    /// Configures `surface` of `window` (made by `instance` for `adapter`)
    /// at the window's size.
    pub(crate) fn new(
        window: Arc<Window>,
        instance: wgpu::Instance,
        surface: wgpu::Surface<'static>,
        adapter: &wgpu::Adapter,
        device: &wgpu::Device,
        vsync: bool,
    ) -> Result<Surface, CliError> {
        let caps = surface.get_capabilities(adapter);
        let format = [
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureFormat::Bgra8Unorm,
        ]
        .into_iter()
        .find(|f| caps.formats.contains(f))
        .or_else(|| caps.formats.first().copied())
        .ok_or_else(|| CliError("the window's surface offers no format".into()))?;
        let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        if caps.usages.contains(wgpu::TextureUsages::COPY_SRC) {
            usage |= wgpu::TextureUsages::COPY_SRC;
        }
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: if vsync {
                wgpu::PresentMode::AutoVsync
            } else {
                wgpu::PresentMode::AutoNoVsync
            },
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(device, &config);
        Ok(Surface {
            window,
            instance,
            surface,
            config,
        })
    }

    /// The format of the frames' textures.
    pub(crate) fn format(&self) -> wgpu::TextureFormat {
        self.config.format
    }

    /// Whether a frame's texture can be copied from (read back).
    pub(crate) fn readable(&self) -> bool {
        self.config.usage.contains(wgpu::TextureUsages::COPY_SRC)
    }

    /// The configured size in pixels.
    pub(crate) fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Configures the surface again if the window's size changed; `false`
    /// while the window is minimised (nothing to draw into).
    pub(crate) fn resize(&mut self, device: &wgpu::Device) -> bool {
        let size = self.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return false;
        }
        if (self.config.width, self.config.height) != (size.width, size.height) {
            self.config.width = size.width;
            self.config.height = size.height;
            self.surface.configure(device, &self.config);
        }
        true
    }

    /// This frame's texture, or `None` when the frame is to be skipped
    /// (the surface is configured or made again for the next one).
    pub(crate) fn acquire(
        &mut self,
        device: &wgpu::Device,
    ) -> Result<Option<wgpu::SurfaceTexture>, CliError> {
        Ok(match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => Some(t),
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => None,
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(device, &self.config);
                None
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.surface = self
                    .instance
                    .create_surface(self.window.clone())
                    .map_err(|e| CliError(format!("the window's surface was lost: {e}")))?;
                self.surface.configure(device, &self.config);
                None
            }
            other => {
                return Err(CliError(format!("the window's surface failed: {other:?}")));
            }
        })
    }
}
