//! The 3D view: the session's scene prepared for the GPU (again when the
//! scene file, the shading or the curved method changes) and drawn every
//! frame by [`Renderer::draw`] into an offscreen texture of the view's
//! size, made again whenever that size changes (the window shows it
//! beside the panels, texel for texel). With `--stereo`, by
//! [`Renderer::draw_stereo`] into a texture per eye, half the view wide,
//! each copied into its half.

use speculum::plan::StereoPlan;
use speculum_wgpu::{
    CurvedMethod, FrameReport, FrameTarget, GpuContext, Overlay, PreparedScene, Renderer,
    StereoTarget,
};

use crate::error::CliError;
use crate::view::session::Session;

/// What a prepared scene was prepared from: the reload and edit counts,
/// the shading switch and the curved method.
type PreparedFor = (u64, u64, Option<speculum_scene::Shading>, CurvedMethod);

/// The 3D view's renderer, prepared scene and texture.
pub(crate) struct Viewport {
    renderer: Renderer,
    prepared: Option<PreparedScene>,
    prepared_for: Option<PreparedFor>,
    texture: Option<ViewTexture>,
    /// With `--stereo`: each eye's texture, copied into the view's halves.
    eyes: Option<[ViewTexture; 2]>,
}

/// The texture the 3D view (or one eye of it) is drawn into.
struct ViewTexture {
    size: (u32, u32),
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl ViewTexture {
    /// A `size` texture the renderer draws into, egui shows, a capture
    /// reads and an eye's image is copied into.
    fn new(device: &wgpu::Device, label: &str, size: (u32, u32)) -> ViewTexture {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: speculum_wgpu::COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        ViewTexture {
            size,
            texture,
            view,
        }
    }
}

/// A frame of the 3D view, drawn.
pub(crate) struct Drawn {
    /// The frame's report; the left eye's with `--stereo`.
    pub(crate) report: FrameReport,
    /// With `--stereo`, the pair's plan (an isolated pass is one of its).
    pub(crate) pair: Option<StereoPlan>,
    /// The commands that draw it, to be submitted before the panels'.
    pub(crate) commands: wgpu::CommandBuffer,
}

impl Viewport {
    pub(crate) fn new(ctx: &GpuContext) -> Result<Viewport, CliError> {
        Ok(Viewport {
            renderer: Renderer::new(ctx).map_err(|e| CliError(e.to_string()))?,
            prepared: None,
            prepared_for: None,
            texture: None,
            eyes: None,
        })
    }

    /// Prepares the session's scene if it changed since it was last
    /// prepared: `Some` with the outcome then, `None` when nothing was to do.
    pub(crate) fn prepare(&mut self, session: &Session) -> Option<Result<(), String>> {
        let key = (
            session.reloads,
            session.edits,
            session.settings.shading,
            session.settings.curved,
        );
        if self.prepared_for == Some(key) && self.prepared.is_some() {
            return None;
        }
        self.prepared_for = Some(key);
        Some(
            match self
                .renderer
                .prepare_with(&session.shown_scene(), &session.curved_options())
            {
                Ok(p) => {
                    self.prepared = Some(p);
                    Ok(())
                }
                Err(e) => Err(e.to_string()),
            },
        )
    }

    /// Makes the view's texture `size` pixels if it is not: the new
    /// texture's view then (for egui to show), `None` otherwise.
    pub(crate) fn resize(
        &mut self,
        device: &wgpu::Device,
        size: (u32, u32),
    ) -> Option<&wgpu::TextureView> {
        if self.texture.as_ref().is_some_and(|t| t.size == size) {
            return None;
        }
        let made = self
            .texture
            .insert(ViewTexture::new(device, "speculum view", size));
        Some(&made.view)
    }

    /// Draws the session's frame with `overlay` into the view's texture:
    /// `Ok(None)` before a scene was prepared or a texture made, `Err` with
    /// the renderer's refusal (nothing of a refused frame is kept).
    pub(crate) fn draw(
        &mut self,
        ctx: &GpuContext,
        session: &Session,
        overlay: Overlay,
    ) -> Result<Option<Drawn>, String> {
        let (Some(prepared), Some(texture)) = (&mut self.prepared, &self.texture) else {
            return Ok(None);
        };
        let mut encoder = ctx
            .device()
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("speculum view frame"),
            });
        let mut options = session.frame_options();
        options.overlay = overlay;
        options.profile &= ctx.capabilities().timestamps;
        let Some(ipd) = session.stereo else {
            let report = session
                .frame_camera()
                .and_then(|camera| {
                    self.renderer.draw(
                        &mut encoder,
                        prepared,
                        &FrameTarget::new(&texture.view),
                        &camera,
                        &options,
                    )
                })
                .map_err(|e| e.to_string())?;
            return Ok(Some(Drawn {
                report,
                pair: None,
                commands: encoder.finish(),
            }));
        };
        // Two eyes: each drawn into its own texture, then copied into its
        // half of the view.
        let size = session.image_size();
        if size.0 == 0 {
            return Err("the view is too narrow for two eyes (--stereo): widen the window".into());
        }
        if self.eyes.as_ref().is_none_or(|e| e[0].size != size) {
            let eye = |label| ViewTexture::new(ctx.device(), label, size);
            self.eyes = Some([eye("speculum left eye"), eye("speculum right eye")]);
        }
        let Some(eyes) = &self.eyes else {
            return Ok(None);
        };
        options.profile = false;
        let report = session
            .frame_cameras(ipd)
            .and_then(|cameras| {
                let target =
                    StereoTarget::Views(eyes.each_ref().map(|e| FrameTarget::new(&e.view)));
                self.renderer
                    .draw_stereo(&mut encoder, prepared, &target, &cameras, &options)
            })
            .map_err(|e| e.to_string())?;
        for (half, eye) in eyes.iter().enumerate() {
            encoder.copy_texture_to_texture(
                eye.texture.as_image_copy(),
                wgpu::TexelCopyTextureInfo {
                    texture: &texture.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d {
                        x: half as u32 * size.0,
                        y: 0,
                        z: 0,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::Extent3d {
                    width: size.0,
                    height: size.1,
                    depth_or_array_layers: 1,
                },
            );
        }
        let [left, _] = report.eyes;
        Ok(Some(Drawn {
            report: left,
            pair: Some(report.plan),
            commands: encoder.finish(),
        }))
    }

    /// The GPU times of the last timed frame, once it was submitted.
    pub(crate) fn read_timings(&mut self) -> Vec<speculum_wgpu::PassTiming> {
        self.renderer.read_timings().unwrap_or_default()
    }
}
