//! The winit application: the state of the viewer and its event handler,
//! which only hands events on (to egui, the input, the frame). Each frame
//! is a short list of calls into the modules beside this one.
//!
//! ```text
//! each frame   clock -> script step -> reload (a watched file changed) -> surface texture
//!              -> egui layout (panels, and the 3D view filling what they leave) -> the 3D
//!              view drawn at that size -> panels painted -> submit -> capture -> present
//!              -> the panels' actions
//! ```

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use speculum_wgpu::{ContextOptions, FrameReport, GpuContext, Overlay, PassTiming};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{Window, WindowId};

use crate::error::CliError;
use crate::view::capture::{self, Request, Screenshots};
use crate::view::input::{self, Input, ViewArea};
use crate::view::inset::Inset;
use crate::view::painter::Painter;
use crate::view::panels::{self, Action, PanelState};
use crate::view::runner::{self, Command, Runner};
use crate::view::scene_file;
use crate::view::script::Script;
use crate::view::session::Session;
use crate::view::surface::Surface;
use crate::view::viewport::Viewport;
use crate::view::watch::SceneWatch;

mod frame;

/// Opens the window and runs until it closes (or the script ends).
pub(crate) fn run(
    session: Session,
    script: Option<Script>,
    options: WindowOptions,
) -> Result<(), CliError> {
    let event_loop = EventLoop::new().map_err(|e| {
        CliError(format!(
            "cannot open a window: {e}; `speculum render` and `speculum trace` work without one"
        ))
    })?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App::new(session, script, options);
    event_loop
        .run_app(&mut app)
        .map_err(|e| CliError(format!("the window's event loop failed: {e}")))?;
    app.result
}

/// How the window runs, from the command line.
pub(crate) struct WindowOptions {
    pub(crate) backend: speculum_wgpu::Backend,
    pub(crate) vsync: bool,
    /// Where F12 writes its screenshots.
    pub(crate) screenshot_dir: PathBuf,
    /// No `wrote ...` lines.
    pub(crate) quiet: bool,
}

/// The window and the GPU side of it.
struct Gpu {
    window: Arc<Window>,
    ctx: GpuContext,
    surface: Surface,
    viewport: Viewport,
    painter: Painter,
    shots: Screenshots,
}

struct App {
    session: Session,
    runner: Option<Runner>,
    options: WindowOptions,
    gpu: Option<Gpu>,
    result: Result<(), CliError>,
    input: Input,
    panels: PanelState,
    status: String,
    report: Option<FrameReport>,
    /// With `--stereo`, the last frame's pair plan.
    pair: Option<speculum::plan::StereoPlan>,
    draw_error: Option<String>,
    timings: Vec<PassTiming>,
    last_frame: Option<Instant>,
    frame_ms: f64,
    inset: Inset,
    watch: Option<SceneWatch>,
    capture: Option<Request>,
    /// The view's starting size, until the first layout has it (the window
    /// is asked once for the difference).
    start: Option<(u32, u32)>,
}

impl App {
    fn new(session: Session, script: Option<Script>, options: WindowOptions) -> App {
        let (watch, status) = match &session.path {
            Some(path) => SceneWatch::new(path),
            None => (None, String::new()),
        };
        App {
            start: Some(session.size),
            session,
            runner: script.map(Runner::new),
            options,
            gpu: None,
            result: Ok(()),
            input: Input::default(),
            panels: PanelState::default(),
            status,
            report: None,
            pair: None,
            draw_error: None,
            timings: Vec::new(),
            last_frame: None,
            frame_ms: 0.0,
            inset: Inset::default(),
            watch,
            capture: None,
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: CliError) {
        if self.result.is_ok() {
            self.result = Err(error);
        }
        event_loop.exit();
    }

    /// The window (the view at its starting size beside the panels), its
    /// GPU context, surface, 3D view and egui.
    fn open(&self, event_loop: &ActiveEventLoop) -> Result<Gpu, CliError> {
        let (w, h) = self.session.size;
        let scale = event_loop
            .primary_monitor()
            .map_or(1.0, |m| m.scale_factor());
        let panel = (f64::from(panels::PANEL_WIDTH) * scale).ceil() as u32;
        let title = self
            .session
            .path
            .as_ref()
            .map_or_else(|| "demo".to_owned(), |p| p.display().to_string());
        let attributes = Window::default_attributes()
            .with_title(format!("speculum view: {title}"))
            .with_inner_size(winit::dpi::PhysicalSize::new(w + panel, h));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| CliError(format!("cannot open a window: {e}")))?,
        );
        let options = ContextOptions {
            backend: self.options.backend,
            ..ContextOptions::default()
        };
        let made = GpuContext::for_window(&options, window.clone()).map_err(|e| {
            CliError(format!(
                "{e}; `speculum render` and `speculum trace` work without a window"
            ))
        })?;
        let device = made.ctx.device();
        let surface = Surface::new(
            window.clone(),
            made.instance,
            made.surface,
            &made.adapter,
            device,
            self.options.vsync,
        )?;
        let max_side = made.ctx.capabilities().max_texture_side as usize;
        let painter = Painter::new(&window, device, surface.format(), max_side);
        Ok(Gpu {
            viewport: Viewport::new(&made.ctx)?,
            window,
            ctx: made.ctx,
            surface,
            painter,
            shots: Screenshots::default(),
        })
    }

    /// Where the 3D view is in the window, in pixels.
    fn view_area(&self) -> ViewArea {
        let ppp = self
            .gpu
            .as_ref()
            .map_or(1.0, |g| g.painter.ctx().pixels_per_point());
        let origin = self
            .panels
            .view_rect
            .map_or((0.0, 0.0), |r| (r.min.x * ppp, r.min.y * ppp));
        ViewArea {
            origin,
            size: self.session.size,
        }
    }

    fn key(&mut self, key: winit::keyboard::KeyCode, pressed: bool) {
        if let Some(action) = self.input.key(key, pressed) {
            self.act(action);
        }
    }

    /// Does what the panels or a key asked for; the outcome in the status.
    fn act(&mut self, action: Action) {
        let outcome = match action {
            Action::Screenshot => {
                let path = capture::next_screenshot(&self.options.screenshot_dir);
                self.screenshot(&path)
                    .map(|()| format!("wrote {}", path.display()))
            }
            Action::CopyCamera => {
                let block = self.camera_block();
                if let Some(g) = &self.gpu {
                    g.painter.ctx().copy_text(block);
                }
                Ok("copied the camera block".to_owned())
            }
            Action::WriteCamera => match self.session.path.clone() {
                Some(path) => scene_file::write_camera(&path, &self.camera_block())
                    .map(|()| format!("wrote the camera into {}", path.display())),
                None => Err(CliError("the built-in demo has no scene file".into())),
            },
            Action::ResetCamera => {
                self.session.controller.reset();
                Ok(String::new())
            }
            Action::SwitchController => {
                self.session.controller = self.session.controller.switched();
                Ok(format!("{} camera", self.session.controller.name()))
            }
            Action::ToggleDepthOverlay => {
                let s = &mut self.session.settings;
                s.overlay = if s.overlay == Overlay::Depth {
                    Overlay::None
                } else {
                    Overlay::Depth
                };
                Ok(String::new())
            }
            Action::TogglePanels => {
                self.panels.open = !self.panels.open;
                Ok(String::new())
            }
        };
        match outcome {
            Ok(s) if s.is_empty() => {}
            Ok(s) => {
                if !self.options.quiet && s.starts_with("wrote") {
                    eprintln!("{s}");
                }
                self.status = s;
            }
            Err(e) => self.status = format!("error: {e}"),
        }
    }

    fn camera_block(&self) -> String {
        scene_file::camera_block(
            &self.session.scene.camera,
            &self.session.controller.pose(),
            self.session.size,
        )
    }

    /// The 3D view as `speculum render` draws it at the view's current
    /// size, written to `path`.
    fn screenshot(&mut self, path: &std::path::Path) -> Result<(), CliError> {
        let gpu = self
            .gpu
            .as_mut()
            .ok_or_else(|| CliError("no window yet".into()))?;
        gpu.shots.write(&gpu.ctx, &self.session, path)
    }

    /// Does a script's command, as the user's input would.
    fn command(&mut self, command: Command, event_loop: &ActiveEventLoop) -> Result<(), CliError> {
        match command {
            Command::Key(key, pressed) => self.key(key, pressed),
            Command::Move(to) => self.input.moved(to, &mut self.session),
            Command::Press(button) => self.input.press(button, &self.view_area()),
            Command::Release(button) => self.input.release(button),
            Command::Scroll(n) => input::scroll(&mut self.session, n),
            Command::Resize(w, h) => {
                if let Some(g) = &self.gpu {
                    let _ = g
                        .window
                        .request_inner_size(winit::dpi::PhysicalSize::new(w, h));
                }
            }
            Command::Screenshot(path) => self.screenshot(&path)?,
            Command::Capture { path, whole } => self.capture = Some(Request { path, whole }),
            Command::Quit => event_loop.exit(),
        }
        Ok(())
    }

    /// The script's part of this frame; its failures name the step's line.
    fn run_script(&mut self, event_loop: &ActiveEventLoop) -> Result<(), CliError> {
        let view = self.view_area();
        let Some(runner) = &mut self.runner else {
            return Ok(());
        };
        let cx = runner::Context {
            session: &mut self.session,
            panels: &mut self.panels,
            plan: self.report.as_ref().map(|r| &r.plan),
            draw_error: self.draw_error.as_deref(),
            reload_due: self.watch.as_ref().is_some_and(SceneWatch::due),
            view,
        };
        let stepped = runner.step(cx);
        let place = runner.place();
        let commands = stepped.map_err(|e| CliError(format!("{place}: {e}")))?;
        for command in commands {
            self.command(command, event_loop)
                .map_err(|e| CliError(format!("{place}: {e}")))?;
        }
        Ok(())
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(gpu) => {
                gpu.window.request_redraw();
                self.gpu = Some(gpu);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gpu) = &mut self.gpu else {
            return;
        };
        let consumed = gpu.painter.on_window_event(&gpu.window, &event);
        let typing = gpu.painter.typing();
        let over_view = self.view_area().contains(self.input.cursor);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::ModifiersChanged(m) => self.input.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } if !typing => {
                if let PhysicalKey::Code(code) = event.physical_key
                    && !event.repeat
                {
                    self.key(code, event.state == ElementState::Pressed);
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let to = (position.x as f32, position.y as f32);
                self.input.moved(to, &mut self.session);
            }
            WindowEvent::MouseInput { state, button, .. } => match state {
                ElementState::Pressed if !consumed || over_view => {
                    self.input.press(button, &self.view_area());
                }
                ElementState::Pressed => {}
                ElementState::Released => self.input.release(button),
            },
            WindowEvent::MouseWheel { delta, .. } if over_view => {
                let notches = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 50.0,
                };
                input::scroll(&mut self.session, notches);
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(gpu) = &self.gpu {
            gpu.window.request_redraw();
        }
    }
}
