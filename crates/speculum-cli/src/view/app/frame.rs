//! One frame of the window, as the steps [`App::frame`] lists: the clock,
//! the script, the reload, the surface's texture, the inset, egui's layout
//! (which sizes the 3D view), the 3D view drawn, and the panels painted,
//! submitted, captured and presented.

use std::time::Instant;

use speculum_wgpu::Overlay;
use winit::event_loop::ActiveEventLoop;

use super::{App, Gpu};
use crate::error::CliError;
use crate::view::capture::{self, Region};
use crate::view::painter::Jobs;
use crate::view::panels::{self, Action, Shown};
use crate::view::session::Controller;

impl App {
    /// One frame, from the clock to the panels' actions.
    pub(super) fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<(), CliError> {
        let now = self.tick();
        self.run_script(event_loop)?;
        self.reload_if_due();
        let Some(frame) = self.acquire()? else {
            return Ok(());
        };
        self.update_inset(now);
        let (jobs, actions) = self.layout();
        self.follow_layout();
        let (view, timed) = self.draw_view();
        self.present(frame, jobs, view, timed)?;
        for action in actions {
            self.act(action);
        }
        Ok(())
    }

    /// The frame time (smoothed) and the fly camera's move since the last
    /// frame.
    fn tick(&mut self) -> Instant {
        let now = Instant::now();
        if let Some(last) = self.last_frame {
            let dt = now.duration_since(last).as_secs_f64();
            self.frame_ms = if self.frame_ms == 0.0 {
                dt * 1e3
            } else {
                0.9 * self.frame_ms + 0.1 * dt * 1e3
            };
            if let Controller::Fly(f) = &mut self.session.controller {
                f.advance(self.input.fly, dt.min(0.1) as f32);
            }
        }
        self.last_frame = Some(now);
        now
    }

    /// Reloads the scene when a watched file changed and settled.
    fn reload_if_due(&mut self) {
        if let Some(watch) = &mut self.watch
            && let Some(status) = watch.reload_if_due(&mut self.session)
        {
            self.status = status;
        }
    }

    /// The surface's texture of this frame (`None`: nothing to draw now).
    fn acquire(&mut self) -> Result<Option<wgpu::SurfaceTexture>, CliError> {
        let Some(gpu) = &mut self.gpu else {
            return Ok(None);
        };
        if !gpu.surface.resize(gpu.ctx.device()) {
            return Ok(None);
        }
        gpu.surface.acquire(gpu.ctx.device())
    }

    fn update_inset(&mut self, now: Instant) {
        if let Some(gpu) = &self.gpu {
            self.inset
                .update(gpu.painter.ctx(), &self.session, self.panels.axis, now);
        }
    }

    /// egui's layout of this frame: the panels, and the 3D view in what
    /// they leave.
    fn layout(&mut self) -> (Option<Jobs>, Vec<Action>) {
        let camera_block = self.camera_block();
        let Some(gpu) = &mut self.gpu else {
            return (None, Vec::new());
        };
        // The view's texture exists before the layout shows it.
        gpu.resize_view(self.session.size);
        self.panels.max_view_side = gpu.ctx.capabilities().max_texture_side;
        let shown = Shown {
            plan: self.report.as_ref().map(|r| &r.plan),
            skipped: self.report.as_ref().map_or(0, |r| r.skipped),
            frame_ms: self.frame_ms,
            timings: &self.timings,
            timestamps: gpu.ctx.capabilities().timestamps,
            view: gpu.painter.view(),
            inset: self.inset.texture(),
            status: &self.status,
            draw_error: self.draw_error.as_deref(),
            camera_block: &camera_block,
        };
        let mut actions = Vec::new();
        let (session, panel_state) = (&mut self.session, &mut self.panels);
        let jobs = gpu.painter.run(&gpu.window, gpu.surface.size(), |ui| {
            actions = panels::show(ui, session, panel_state, &shown);
        });
        (Some(jobs), actions)
    }

    /// The 3D view takes the size the layout left it; the first layout
    /// asks the window, once, to make it the starting size.
    fn follow_layout(&mut self) {
        let Some(size) = self.panels.view_size else {
            return;
        };
        if let Some(start) = self.start.take()
            && start != size
            && let Some(gpu) = &self.gpu
        {
            let now = gpu.window.inner_size();
            let want = winit::dpi::PhysicalSize::new(
                (now.width + start.0).saturating_sub(size.0).max(1),
                (now.height + start.1).saturating_sub(size.1).max(1),
            );
            let _ = gpu.window.request_inner_size(want);
        }
        self.session.size = size;
    }

    /// The 3D view drawn at the session's size: its commands, and whether
    /// the frame was timed.
    fn draw_view(&mut self) -> (Option<wgpu::CommandBuffer>, bool) {
        let overlay = self.overlay();
        let Some(gpu) = &mut self.gpu else {
            return (None, false);
        };
        gpu.resize_view(self.session.size);
        if let Some(prepared) = gpu.viewport.prepare(&self.session) {
            self.draw_error = prepared.err();
        }
        match gpu.viewport.draw(&gpu.ctx, &self.session, overlay) {
            Ok(Some(drawn)) => {
                let timed = drawn.report.timed;
                self.report = Some(drawn.report);
                self.pair = drawn.pair;
                if self.session.error.is_none() {
                    self.draw_error = None;
                }
                (Some(drawn.commands), timed)
            }
            Ok(None) => (None, false),
            Err(e) => {
                self.draw_error = Some(e);
                (None, false)
            }
        }
    }

    /// The overlay of this frame: the isolated pass found again in the
    /// last frame's plan by its path (the pair's plan with `--stereo`).
    fn overlay(&self) -> Overlay {
        match &self.panels.isolated {
            Some(path) => Overlay::Isolate(match &self.pair {
                Some(pair) => pair
                    .passes()
                    .iter()
                    .find(|p| &p.common.path == path)
                    .map_or(usize::MAX, |p| p.common.id),
                None => self
                    .report
                    .as_ref()
                    .and_then(|r| r.plan.passes().iter().find(|p| &p.path == path))
                    .map_or(usize::MAX, |p| p.id),
            }),
            None => self.session.settings.overlay,
        }
    }

    /// Paints the panels into `frame`, submits them after the 3D `view`,
    /// does the capture asked for and presents.
    fn present(
        &mut self,
        frame: wgpu::SurfaceTexture,
        jobs: Option<Jobs>,
        view: Option<wgpu::CommandBuffer>,
        timed: bool,
    ) -> Result<(), CliError> {
        let (Some(gpu), Some(jobs)) = (&mut self.gpu, jobs) else {
            return Ok(());
        };
        let device = gpu.ctx.device();
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("speculum view panels"),
        });
        let uploads = gpu
            .painter
            .upload(device, gpu.ctx.queue(), &mut encoder, &jobs);
        let target = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        gpu.painter.paint(&mut encoder, &target, &jobs);
        // Where the surface cannot be read back (GL), a capture paints the
        // same jobs into a texture of the surface's size and format.
        let offscreen = (self.capture.is_some() && !gpu.surface.readable()).then(|| {
            let size = (frame.texture.width(), frame.texture.height());
            let texture = capture::offscreen(device, size, gpu.surface.format());
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            gpu.painter.paint(&mut encoder, &view, &jobs);
            texture
        });
        gpu.painter.finish(jobs);
        gpu.ctx
            .queue()
            .submit(view.into_iter().chain(uploads).chain([encoder.finish()]));
        if timed {
            self.timings = gpu.viewport.read_timings();
        }
        let captured = self.capture.take().map(|request| {
            let ppp = gpu.painter.ctx().pixels_per_point();
            let region = match (request.whole, self.panels.view_rect) {
                (true, _) => Ok(None),
                (false, Some(r)) => Ok(Some(Region {
                    origin: (
                        (r.min.x * ppp).round() as u32,
                        (r.min.y * ppp).round() as u32,
                    ),
                    size: self.session.size,
                })),
                (false, None) => Err(CliError("capture: no view drawn yet".into())),
            };
            let texture = offscreen.as_ref().unwrap_or(&frame.texture);
            region.and_then(|region| capture::write(&gpu.ctx, texture, region, &request.path))
        });
        gpu.window.pre_present_notify();
        gpu.ctx.queue().present(frame);
        captured.transpose().map(|_| ())
    }
}

impl Gpu {
    /// Makes the 3D view's texture `size` pixels if it is not, and shows
    /// the new one where egui draws the view.
    fn resize_view(&mut self, size: (u32, u32)) {
        if let Some(view) = self.viewport.resize(self.ctx.device(), size) {
            self.painter.set_view(self.ctx.device(), view);
        }
    }
}
