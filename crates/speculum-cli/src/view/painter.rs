//! egui in the window (after egui-wgpu's `winit::Painter`): its context and
//! winit state, its wgpu renderer and textures (the 3D view registered as
//! one), a frame's layout run and tessellated, and the result painted into
//! the surface's texture (or into another texture of the same size).
//!
//! ```text
//! run      winit input -> egui (the caller's layout) -> platform output -> paint jobs
//! upload   the frame's new and changed textures, then its vertex and index buffers
//! paint    the jobs into a target, cleared to the window's background first
//! finish   the textures egui no longer uses freed
//! ```

use winit::window::Window;

/// egui's state in the window.
pub(crate) struct Painter {
    ctx: egui::Context,
    state: egui_winit::State,
    renderer: egui_wgpu::Renderer,
    /// The 3D view's texture as egui knows it.
    view: Option<egui::TextureId>,
}

/// One frame of egui, laid out and tessellated.
pub(crate) struct Jobs {
    jobs: Vec<egui::ClippedPrimitive>,
    screen: egui_wgpu::ScreenDescriptor,
    textures: egui::TexturesDelta,
}

/// The window's background, around and under the panels.
const BACKGROUND: wgpu::Color = wgpu::Color {
    r: 0.05,
    g: 0.05,
    b: 0.05,
    a: 1.0,
};

impl Painter {
    /// egui for `window`, painting into textures of `format`.
    pub(crate) fn new(
        window: &Window,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        max_texture_side: usize,
    ) -> Painter {
        let ctx = egui::Context::default();
        let state = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(max_texture_side),
        );
        let renderer =
            egui_wgpu::Renderer::new(device, format, egui_wgpu::RendererOptions::PREDICTABLE);
        Painter {
            ctx,
            state,
            renderer,
            view: None,
        }
    }

    pub(crate) fn ctx(&self) -> &egui::Context {
        &self.ctx
    }

    /// Hands a window event to egui; whether egui used it.
    pub(crate) fn on_window_event(
        &mut self,
        window: &Window,
        event: &winit::event::WindowEvent,
    ) -> bool {
        self.state.on_window_event(window, event).consumed
    }

    /// Whether a text field has the keyboard.
    pub(crate) fn typing(&self) -> bool {
        self.ctx.egui_wants_keyboard_input()
    }

    /// The 3D view's texture id (`None` until [`Painter::set_view`]).
    pub(crate) fn view(&self) -> Option<egui::TextureId> {
        self.view
    }

    /// Shows `view` wherever the 3D view's texture id is drawn (the same id
    /// across the view's sizes), texel for texel.
    pub(crate) fn set_view(&mut self, device: &wgpu::Device, view: &wgpu::TextureView) {
        let filter = wgpu::FilterMode::Nearest;
        match self.view {
            Some(id) => self
                .renderer
                .update_egui_texture_from_wgpu_texture(device, view, filter, id),
            None => self.view = Some(self.renderer.register_native_texture(device, view, filter)),
        }
    }

    /// Runs `layout` on this frame's input and tessellates what it drew,
    /// for a target of `size` pixels (the surface's).
    pub(crate) fn run(
        &mut self,
        window: &Window,
        size: (u32, u32),
        layout: impl FnMut(&mut egui::Ui),
    ) -> Jobs {
        let raw = self.state.take_egui_input(window);
        let output = self.ctx.run_ui(raw, layout);
        self.state
            .handle_platform_output(window, output.platform_output);
        let jobs = self.ctx.tessellate(output.shapes, output.pixels_per_point);
        Jobs {
            jobs,
            screen: egui_wgpu::ScreenDescriptor {
                size_in_pixels: [size.0, size.1],
                pixels_per_point: output.pixels_per_point,
            },
            textures: output.textures_delta,
        }
    }

    /// Uploads `jobs`' textures and buffers; the command buffers to submit
    /// before `encoder`'s.
    pub(crate) fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        jobs: &Jobs,
    ) -> Vec<wgpu::CommandBuffer> {
        for (id, deltas) in &jobs.textures.set {
            for delta in deltas {
                self.renderer.update_texture(device, queue, *id, delta);
            }
        }
        self.renderer
            .update_buffers(device, queue, encoder, &jobs.jobs, &jobs.screen)
    }

    /// Paints `jobs` into `target`, cleared first.
    pub(crate) fn paint(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        jobs: &Jobs,
    ) {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("speculum view panels"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(BACKGROUND),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        self.renderer.render(&mut pass, &jobs.jobs, &jobs.screen);
    }

    /// Frees the textures `jobs` let go of.
    pub(crate) fn finish(&mut self, mut jobs: Jobs) {
        for id in &jobs.textures.free {
            self.renderer.free_texture(id);
        }
        // Applied (egui checks that every delta was).
        jobs.textures.clear();
    }
}
