//! The window: a winit application drawing the session every frame into
//! an offscreen 3D view with [`Renderer::draw`], shown by egui at its exact
//! size in pixels beside the panels; input, hot reload, screenshots,
//! captures and the script.
//!
//! ```text
//! each frame   input -> script step -> reload (if a watched file changed) -> prepare
//!              (if the scene or shading changed) -> draw the 3D view -> egui (panels,
//!              image, outlines) into the surface -> submit -> capture -> present
//! surface      a non-sRGB RGBA8 or BGRA8 format where the window offers one, so the
//!              window shows the bytes `speculum render` writes (the renderer stores
//!              linear values, egui draws the view's texels unchanged: no filtering,
//!              no dithering); outdated or lost surfaces are configured or made again;
//!              a minimised window draws nothing
//! ```

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use speculum_preview::{DiagramOptions, render_diagram};
use speculum_wgpu::{
    ContextOptions, FrameReport, FrameTarget, GpuContext, Overlay, PassTiming, PreparedScene,
    Renderer, Technique, read_texture, render_scene_curved,
};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};
use winit::window::{Window, WindowId};

use crate::error::CliError;
use crate::render_cmd::write_image;
use crate::view::camera_control::FlyKeys;
use crate::view::panels::{self, Action, PanelState, Shown};
use crate::view::scene_file;
use crate::view::script::{Script, Step};
use crate::view::session::{Controller, Session};
use crate::view::watch::{self, Watcher};

/// How long `replace` waits for the reload.
const RELOAD_WAIT: Duration = Duration::from_secs(5);
/// How often the bird's-eye inset is drawn again while the camera moves.
const INSET_EVERY: Duration = Duration::from_millis(150);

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

/// The GPU side of the window.
struct Gpu {
    window: Arc<Window>,
    ctx: GpuContext,
    instance: wgpu::Instance,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    /// Screenshots' renderer (`speculum render`'s path), made on first use.
    shots: Option<Renderer>,
    prepared: Option<PreparedScene>,
    /// What `prepared` was prepared from: the reload count, shading, method.
    prepared_for: Option<(
        u64,
        Option<speculum_scene::Shading>,
        speculum_wgpu::CurvedMethod,
    )>,
    view: Option<ViewTexture>,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
}

/// The 3D view's texture, registered with egui.
struct ViewTexture {
    size: (u32, u32),
    /// Kept alive with its view.
    _texture: wgpu::Texture,
    view: wgpu::TextureView,
    id: egui::TextureId,
}

/// The pointer and keys.
#[derive(Default)]
struct Input {
    cursor: (f32, f32),
    modifiers: ModifiersState,
    /// The button of a drag that started in the 3D view, and where the
    /// pointer was last.
    drag: Option<(MouseButton, (f32, f32))>,
    fly: FlyKeys,
}

/// A script being run.
struct Runner {
    script: Script,
    next: usize,
    /// Frames to draw before the next step.
    wait: u32,
    pending: Option<Pending>,
}

/// A step that takes several frames.
enum Pending {
    Hold {
        key: KeyCode,
        frames: u32,
    },
    Drag {
        stage: u8,
        to: (f32, f32),
        button: MouseButton,
    },
    Reload {
        after: u64,
        deadline: Instant,
    },
    Time {
        left: u32,
        frames: u32,
        start: Instant,
    },
}

struct App {
    session: Session,
    runner: Option<Runner>,
    backend: speculum_wgpu::Backend,
    vsync: bool,
    screenshot_dir: PathBuf,
    quiet: bool,
    gpu: Option<Gpu>,
    result: Result<(), CliError>,
    input: Input,
    panels: PanelState,
    status: String,
    report: Option<FrameReport>,
    draw_error: Option<String>,
    timings: Vec<PassTiming>,
    last_frame: Option<Instant>,
    frame_ms: f64,
    inset: Option<egui::TextureHandle>,
    inset_for: Option<String>,
    inset_at: Option<Instant>,
    watcher: Option<Watcher>,
    reload_due: Option<Instant>,
    /// A capture asked for: the path, and whether of the whole window.
    capture: Option<(PathBuf, bool)>,
}

impl App {
    fn new(session: Session, script: Option<Script>, options: WindowOptions) -> App {
        let mut status = String::new();
        let watcher = match &session.path {
            Some(path) => match Watcher::new() {
                Ok(mut w) => {
                    let failures = w.watch(&watched_files(path));
                    if !failures.is_empty() {
                        status = failures.join("; ");
                    }
                    Some(w)
                }
                Err(e) => {
                    status = format!("no hot reload: {e}");
                    None
                }
            },
            None => None,
        };
        App {
            session,
            runner: script.map(|script| Runner {
                script,
                next: 0,
                wait: 0,
                pending: None,
            }),
            backend: options.backend,
            vsync: options.vsync,
            screenshot_dir: options.screenshot_dir,
            quiet: options.quiet,
            gpu: None,
            result: Ok(()),
            input: Input::default(),
            panels: PanelState::default(),
            status,
            report: None,
            draw_error: None,
            timings: Vec::new(),
            last_frame: None,
            frame_ms: 0.0,
            inset: None,
            inset_for: None,
            inset_at: None,
            watcher,
            reload_due: None,
            capture: None,
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: CliError) {
        if self.result.is_ok() {
            self.result = Err(error);
        }
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Gpu, CliError> {
        let (w, h) = self.session.size;
        let attributes = Window::default_attributes()
            .with_title(format!(
                "speculum view: {}",
                self.session
                    .path
                    .as_ref()
                    .map_or_else(|| "demo".to_owned(), |p| p.display().to_string())
            ))
            .with_inner_size(winit::dpi::PhysicalSize::new(
                w + panels::PANEL_WIDTH as u32 + 8,
                h.max(560),
            ));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| CliError(format!("cannot open a window: {e}")))?,
        );
        let options = ContextOptions {
            backend: self.backend,
            ..ContextOptions::default()
        };
        let made = GpuContext::for_window(&options, window.clone()).map_err(|e| {
            CliError(format!(
                "{e}; `speculum render` and `speculum trace` work without a window"
            ))
        })?;
        let caps = made.surface.get_capabilities(&made.adapter);
        let format = [
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureFormat::Bgra8Unorm,
        ]
        .into_iter()
        .find(|f| caps.formats.contains(f))
        .or_else(|| caps.formats.first().copied())
        .ok_or_else(|| CliError("the window's surface offers no format".into()))?;
        let size = window.inner_size();
        let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        if caps.usages.contains(wgpu::TextureUsages::COPY_SRC) {
            usage |= wgpu::TextureUsages::COPY_SRC;
        }
        let present_mode = if self.vsync {
            wgpu::PresentMode::AutoVsync
        } else {
            wgpu::PresentMode::AutoNoVsync
        };
        let config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        made.surface.configure(made.ctx.device(), &config);
        let renderer = Renderer::new(&made.ctx).map_err(|e| CliError(e.to_string()))?;
        let egui_ctx = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(made.ctx.capabilities().max_texture_side as usize),
        );
        let egui_renderer = egui_wgpu::Renderer::new(
            made.ctx.device(),
            format,
            egui_wgpu::RendererOptions::PREDICTABLE,
        );
        Ok(Gpu {
            window,
            ctx: made.ctx,
            instance: made.instance,
            surface: made.surface,
            config,
            renderer,
            shots: None,
            prepared: None,
            prepared_for: None,
            view: None,
            egui_ctx,
            egui_state,
            egui_renderer,
        })
    }
}

/// The scene file and the files it names.
fn watched_files(path: &Path) -> Vec<PathBuf> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let mut files = vec![path.to_path_buf()];
    files.extend(watch::named_files(path, &text));
    files
}

/// The first `screenshot-NNN.png` in `dir` that does not exist.
fn next_screenshot(dir: &Path) -> PathBuf {
    (1..)
        .map(|n| dir.join(format!("screenshot-{n:03}.png")))
        .find(|p| !p.exists())
        .unwrap_or_else(|| dir.join("screenshot.png"))
}

/// A key of the script by its name (as winit names key codes, without
/// `Key`: `F12`, `R`, `Tab`, `W`).
fn key_code(name: &str) -> Option<KeyCode> {
    Some(match name.to_ascii_uppercase().as_str() {
        "F1" => KeyCode::F1,
        "F12" => KeyCode::F12,
        "TAB" => KeyCode::Tab,
        "R" => KeyCode::KeyR,
        "O" => KeyCode::KeyO,
        "W" => KeyCode::KeyW,
        "A" => KeyCode::KeyA,
        "S" => KeyCode::KeyS,
        "D" => KeyCode::KeyD,
        "Q" => KeyCode::KeyQ,
        "E" => KeyCode::KeyE,
        "ESCAPE" => KeyCode::Escape,
        _ => return None,
    })
}

impl App {
    /// A key pressed or released outside a text field.
    fn on_key(&mut self, key: KeyCode, pressed: bool) -> Option<Action> {
        let fly = &mut self.input.fly;
        match key {
            KeyCode::KeyW => fly.forward = pressed,
            KeyCode::KeyS => fly.back = pressed,
            KeyCode::KeyA => fly.left = pressed,
            KeyCode::KeyD => fly.right = pressed,
            KeyCode::KeyQ => fly.down = pressed,
            KeyCode::KeyE => fly.up = pressed,
            _ if !pressed => {}
            KeyCode::F12 => return Some(Action::Screenshot),
            KeyCode::KeyR => return Some(Action::ResetCamera),
            KeyCode::Tab => return Some(Action::SwitchController),
            KeyCode::KeyO => {
                let s = &mut self.session.settings;
                s.overlay = if s.overlay == Overlay::Depth {
                    Overlay::None
                } else {
                    Overlay::Depth
                };
            }
            KeyCode::F1 => self.panels.open = !self.panels.open,
            _ => {}
        }
        None
    }

    /// The 3D view's top-left corner in window pixels.
    fn view_origin(&self) -> (f32, f32) {
        let ppp = self
            .gpu
            .as_ref()
            .map_or(1.0, |g| g.egui_ctx.pixels_per_point());
        self.panels
            .view_rect
            .map_or((0.0, 0.0), |r| (r.min.x * ppp, r.min.y * ppp))
    }

    /// Whether the window pixel `p` is in the 3D view.
    fn in_view(&self, p: (f32, f32)) -> bool {
        let (x0, y0) = self.view_origin();
        let (w, h) = self.session.size;
        p.0 >= x0 && p.1 >= y0 && p.0 < x0 + w as f32 && p.1 < y0 + h as f32
    }

    fn on_press(&mut self, button: MouseButton, at: (f32, f32)) {
        if self.in_view(at) && matches!(button, MouseButton::Left | MouseButton::Middle) {
            self.input.drag = Some((button, at));
        }
    }

    fn on_move(&mut self, to: (f32, f32)) {
        self.input.cursor = to;
        let Some((button, from)) = self.input.drag else {
            return;
        };
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        self.input.drag = Some((button, to));
        let pan = button == MouseButton::Middle || self.input.modifiers.shift_key();
        let fov = self.session.scene.camera.fov_y();
        let height = self.session.size.1;
        match &mut self.session.controller {
            Controller::Orbit(o) if pan => o.pan(dx, dy, fov, height),
            Controller::Orbit(o) => o.rotate(dx, dy),
            Controller::Fly(f) => f.turn(dx, dy),
        }
    }

    fn on_release(&mut self, button: MouseButton) {
        if self.input.drag.is_some_and(|(b, _)| b == button) {
            self.input.drag = None;
        }
    }

    fn on_scroll(&mut self, notches: f32) {
        if let Controller::Orbit(o) = &mut self.session.controller {
            o.zoom(notches);
        }
    }

    fn act(&mut self, action: Action) {
        let outcome = match action {
            Action::Screenshot => {
                let path = next_screenshot(&self.screenshot_dir);
                self.screenshot(&path)
                    .map(|()| format!("wrote {}", path.display()))
            }
            Action::CopyCamera => {
                let block = self.camera_block();
                if let Some(g) = &self.gpu {
                    g.egui_ctx.copy_text(block);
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
        };
        match outcome {
            Ok(s) if s.is_empty() => {}
            Ok(s) => {
                if !self.quiet && s.starts_with("wrote") {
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

    /// The 3D view as `speculum render` draws it, written to `path`.
    fn screenshot(&mut self, path: &Path) -> Result<(), CliError> {
        let gpu = self
            .gpu
            .as_mut()
            .ok_or_else(|| CliError("no window yet".into()))?;
        let shots = match &mut gpu.shots {
            Some(r) => r,
            None => gpu
                .shots
                .insert(Renderer::new(&gpu.ctx).map_err(|e| CliError(e.to_string()))?),
        };
        let out = render_scene_curved(
            shots,
            &self.session.shown_scene(),
            &self.session.image_options(),
            &self.session.curved_options(),
        )
        .map_err(|e| CliError(e.to_string()))?;
        write_image(path, &out.image)
    }

    /// Reloads the scene when a watched file changed and settled.
    fn reload_if_due(&mut self) {
        if let Some(w) = &self.watcher
            && w.changed()
        {
            self.reload_due = Some(Instant::now() + watch::SETTLE);
        }
        if self.reload_due.is_some_and(|t| Instant::now() >= t) {
            self.reload_due = None;
            self.session.reload();
            if let (Some(w), Some(path)) = (&mut self.watcher, &self.session.path) {
                let failures = w.watch(&watched_files(path));
                if !failures.is_empty() {
                    self.status = failures.join("; ");
                }
            }
        }
    }

    /// Runs the script's next step, if it is time; `Err` when it failed.
    fn step(&mut self, event_loop: &ActiveEventLoop) -> Result<(), CliError> {
        let Some(runner) = &mut self.runner else {
            return Ok(());
        };
        if runner.wait > 0 {
            runner.wait -= 1;
            return Ok(());
        }
        if let Some(pending) = runner.pending.take() {
            match pending {
                Pending::Hold { key, frames } => {
                    if frames == 0 {
                        self.on_key(key, false);
                    } else {
                        runner.pending = Some(Pending::Hold {
                            key,
                            frames: frames - 1,
                        });
                    }
                }
                Pending::Drag { stage, to, button } => {
                    if stage == 0 {
                        runner.pending = Some(Pending::Drag {
                            stage: 1,
                            to,
                            button,
                        });
                        self.on_move(to);
                    } else {
                        self.on_release(button);
                        self.input.modifiers = ModifiersState::empty();
                    }
                }
                Pending::Time {
                    left,
                    frames,
                    start,
                } => {
                    if left > 1 {
                        runner.pending = Some(Pending::Time {
                            left: left - 1,
                            frames,
                            start,
                        });
                    } else {
                        let seconds = start.elapsed().as_secs_f64();
                        let ms = seconds * 1e3 / f64::from(frames);
                        println!(
                            "{frames} frames in {seconds:.3} s: {ms:.2} ms a frame ({:.1} fps), \
                             {} x {}, {}",
                            1e3 / ms,
                            self.session.size.0,
                            self.session.size.1,
                            self.session.settings.technique.name()
                        );
                    }
                }
                Pending::Reload { after, deadline } => {
                    if self.session.reloads <= after || self.reload_due.is_some() {
                        if Instant::now() > deadline {
                            return Err(CliError(format!(
                                "the scene was not reloaded within {} s",
                                RELOAD_WAIT.as_secs()
                            )));
                        }
                        runner.pending = Some(Pending::Reload { after, deadline });
                    }
                }
            }
            return Ok(());
        }
        let Some((_, step)) = runner.script.steps.get(runner.next).cloned() else {
            event_loop.exit();
            return Ok(());
        };
        runner.next += 1;
        let origin = self.view_origin();
        let at = |p: (f32, f32)| (p.0 + origin.0, p.1 + origin.1);
        match step {
            Step::Wait(n) => {
                if let Some(r) = &mut self.runner {
                    r.wait = n;
                }
            }
            Step::Time(frames) => {
                if let Some(r) = &mut self.runner {
                    r.pending = Some(Pending::Time {
                        left: frames,
                        frames,
                        start: Instant::now(),
                    });
                }
            }
            Step::Key(name) => {
                let key = key_code(&name).ok_or_else(|| CliError(format!("no key `{name}`")))?;
                if let Some(action) = self.on_key(key, true) {
                    self.act(action);
                }
                self.on_key(key, false);
            }
            Step::Hold(name, frames) => {
                let key = key_code(&name).ok_or_else(|| CliError(format!("no key `{name}`")))?;
                self.on_key(key, true);
                if let Some(r) = &mut self.runner {
                    r.pending = Some(Pending::Hold { key, frames });
                }
            }
            Step::Drag { from, to, pan } => {
                if !self.in_view(at(from)) {
                    return Err(CliError(format!(
                        "drag from ({}, {}): outside the {} x {} view",
                        from.0, from.1, self.session.size.0, self.session.size.1
                    )));
                }
                let button = if pan {
                    MouseButton::Middle
                } else {
                    MouseButton::Left
                };
                self.on_move(at(from));
                self.on_press(button, at(from));
                if let Some(r) = &mut self.runner {
                    r.pending = Some(Pending::Drag {
                        stage: 0,
                        to: at(to),
                        button,
                    });
                }
            }
            Step::Scroll(n) => self.on_scroll(n),
            Step::Resize(w, h) => {
                if let Some(g) = &self.gpu {
                    let _ = g
                        .window
                        .request_inner_size(winit::dpi::PhysicalSize::new(w.max(1), h.max(1)));
                }
            }
            Step::Set(name, value) => self.set(&name, &value)?,
            Step::Screenshot(path) => {
                crate::check_output(&path)?;
                self.screenshot(&path)?;
            }
            Step::Capture(path) => {
                crate::check_output(&path)?;
                self.capture = Some((path, false));
            }
            Step::CaptureWindow(path) => {
                crate::check_output(&path)?;
                self.capture = Some((path, true));
            }
            Step::Replace { file, from, to } => {
                let text = std::fs::read_to_string(&file)
                    .map_err(|e| CliError(format!("cannot read {}: {e}", file.display())))?;
                if !text.contains(&from) {
                    return Err(CliError(format!("{} has no `{from}`", file.display())));
                }
                let after = self.session.reloads;
                scene_file::write_atomically(&file, text.replacen(&from, &to, 1).as_bytes())?;
                if let Some(r) = &mut self.runner {
                    r.pending = Some(Pending::Reload {
                        after,
                        deadline: Instant::now() + RELOAD_WAIT,
                    });
                }
            }
            Step::ExpectError(text) => match &self.session.error {
                Some(e) if e.contains(&text) => {}
                Some(e) => {
                    return Err(CliError(format!(
                        "expected an error with `{text}`, got: {e}"
                    )));
                }
                None => {
                    return Err(CliError(format!(
                        "expected an error with `{text}`, got none"
                    )));
                }
            },
            Step::ExpectOk => {
                if let Some(e) = self.session.error.as_ref().or(self.draw_error.as_ref()) {
                    return Err(CliError(format!("expected no error, got: {e}")));
                }
            }
            Step::Quit => event_loop.exit(),
        }
        Ok(())
    }

    /// `set NAME VALUE` of the script: the options of the panels.
    fn set(&mut self, name: &str, value: &str) -> Result<(), CliError> {
        let s = &mut self.session.settings;
        let bad = || CliError(format!("set {name}: bad value `{value}`"));
        let on_off = |v: &str| match v {
            "on" => Ok(true),
            "off" => Ok(false),
            _ => Err(bad()),
        };
        match name {
            "technique" => {
                s.technique = [
                    Technique::Stencil,
                    Technique::Texture,
                    Technique::Background,
                    Technique::ClipPlanes,
                    Technique::StencilFirst,
                ]
                .into_iter()
                .find(|t| t.name() == value)
                .ok_or_else(bad)?;
            }
            "max-bounces" => {
                let n: u32 = value.parse().map_err(|_| bad())?;
                crate::check_overrides(Some(n), [None, None])?;
                s.max_bounces = Some(n);
            }
            "msaa" => {
                s.msaa = match value {
                    "1" => 1,
                    "4" => 4,
                    _ => return Err(bad()),
                }
            }
            "overlay" => {
                s.overlay = Overlay::None;
                self.panels.isolated = None;
                match value {
                    "none" => {}
                    "depth" => self.session.settings.overlay = Overlay::Depth,
                    _ => {
                        let id: usize = value
                            .strip_prefix("isolate:")
                            .and_then(|v| v.parse().ok())
                            .ok_or_else(bad)?;
                        let path = self
                            .report
                            .as_ref()
                            .and_then(|r| r.plan.passes().get(id))
                            .map(|p| p.mirror_path.clone())
                            .ok_or_else(|| CliError(format!("set overlay: no pass {id}")))?;
                        self.panels.isolated = Some(path);
                    }
                }
            }
            "controller" => {
                let now = self.session.controller.name();
                if value != "orbit" && value != "fly" {
                    return Err(bad());
                }
                if value != now {
                    self.session.controller = self.session.controller.switched();
                }
            }
            "cull" => s.cull = on_off(value)?,
            "scissor" => s.scissor = on_off(value)?,
            "outlines" => s.outlines = on_off(value)?,
            "clip" => {
                s.clip = match value {
                    "oblique" => speculum_wgpu::ClipMethod::ObliqueNearPlane,
                    "clip-distances" => speculum_wgpu::ClipMethod::ClipDistances,
                    _ => return Err(bad()),
                }
            }
            _ => return Err(CliError(format!("set: no option `{name}`"))),
        }
        Ok(())
    }

    /// The overlay of this frame: the isolated pass found again in the
    /// last frame's plan by its mirror path.
    fn overlay(&self) -> Overlay {
        match &self.panels.isolated {
            Some(path) => Overlay::Isolate(
                self.report
                    .as_ref()
                    .and_then(|r| r.plan.passes().iter().find(|p| &p.mirror_path == path))
                    .map_or(usize::MAX, |p| p.id),
            ),
            None => self.session.settings.overlay,
        }
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<(), CliError> {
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
        if let Err(e) = self.step(event_loop) {
            let (name, line) = match &self.runner {
                Some(r) => (
                    r.script.name.clone(),
                    r.script
                        .steps
                        .get(r.next.saturating_sub(1))
                        .map_or(0, |s| s.0),
                ),
                None => (String::new(), 0),
            };
            return Err(CliError(format!("{name}:{line}: {e}")));
        }
        self.reload_if_due();
        let overlay = self.overlay();
        let session = &self.session;
        let Some(gpu) = &mut self.gpu else {
            return Ok(());
        };
        let size = gpu.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return Ok(());
        }
        // The prepared scene follows the scene file, the shading and the method.
        let key = (
            session.reloads,
            session.settings.shading,
            session.settings.curved,
        );
        if gpu.prepared_for != Some(key) || gpu.prepared.is_none() {
            match gpu
                .renderer
                .prepare_with(&session.shown_scene(), &session.curved_options())
            {
                Ok(p) => {
                    gpu.prepared = Some(p);
                    self.draw_error = None;
                }
                Err(e) => self.draw_error = Some(e.to_string()),
            }
            gpu.prepared_for = Some(key);
        }
        // The 3D view's texture, at the view's size.
        if gpu.view.as_ref().is_none_or(|v| v.size != session.size) {
            let texture = gpu.ctx.device().create_texture(&wgpu::TextureDescriptor {
                label: Some("speculum view"),
                size: wgpu::Extent3d {
                    width: session.size.0,
                    height: session.size.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: speculum_wgpu::COLOR_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let id = match gpu.view.take() {
                Some(old) => {
                    gpu.egui_renderer.update_egui_texture_from_wgpu_texture(
                        gpu.ctx.device(),
                        &view,
                        wgpu::FilterMode::Nearest,
                        old.id,
                    );
                    old.id
                }
                None => gpu.egui_renderer.register_native_texture(
                    gpu.ctx.device(),
                    &view,
                    wgpu::FilterMode::Nearest,
                ),
            };
            gpu.view = Some(ViewTexture {
                size: session.size,
                _texture: texture,
                view,
                id,
            });
        }
        let mut encoder =
            gpu.ctx
                .device()
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("speculum view frame"),
                });
        let mut timed = false;
        if let (Some(prepared), Some(view)) = (&mut gpu.prepared, &gpu.view) {
            let mut options = session.frame_options();
            options.overlay = overlay;
            options.profile &= gpu.ctx.capabilities().timestamps;
            let drawn = session.frame_camera().and_then(|camera| {
                gpu.renderer.draw(
                    &mut encoder,
                    prepared,
                    &FrameTarget::new(&view.view),
                    &camera,
                    &options,
                )
            });
            match drawn {
                Ok(report) => {
                    timed = report.timed;
                    self.report = Some(report);
                    if session.error.is_none() {
                        self.draw_error = None;
                    }
                }
                Err(e) => {
                    self.draw_error = Some(e.to_string());
                    // Nothing of a refused frame is submitted.
                    encoder =
                        gpu.ctx
                            .device()
                            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                                label: Some("speculum view frame"),
                            });
                }
            }
        }
        // The bird's-eye inset, drawn again when what it shows changed.
        let inset_key = format!(
            "{:?} {:?} {} {:?}",
            session.controller.pose(),
            self.panels.axis,
            session.reloads,
            session.settings.max_bounces
        );
        let inset_due = self.inset_for.as_deref() != Some(inset_key.as_str())
            && self
                .inset_at
                .is_none_or(|t| now.duration_since(t) >= INSET_EVERY);
        if inset_due {
            self.inset_at = Some(now);
            self.inset_for = Some(inset_key);
            let scene = session.shown_scene();
            let plan = scene.plan(&speculum_scene::PlanOptions {
                max_bounces: session.settings.max_bounces,
                ..speculum_scene::PlanOptions::default()
            });
            let options = DiagramOptions {
                size: (340, 255),
                axis: self.panels.axis,
                ..DiagramOptions::default()
            };
            if let Ok(plan) = plan
                && let Ok(pixmap) = render_diagram(&scene, &plan, &options)
            {
                let image = egui::ColorImage::from_rgba_premultiplied(
                    [pixmap.width() as usize, pixmap.height() as usize],
                    pixmap.data(),
                );
                match &mut self.inset {
                    Some(t) => t.set(image, egui::TextureOptions::NEAREST),
                    None => {
                        self.inset = Some(gpu.egui_ctx.load_texture(
                            "speculum inset",
                            image,
                            egui::TextureOptions::NEAREST,
                        ));
                    }
                }
            }
        }
        // The surface texture.
        if gpu.config.width != size.width || gpu.config.height != size.height {
            gpu.config.width = size.width;
            gpu.config.height = size.height;
            gpu.surface.configure(gpu.ctx.device(), &gpu.config);
        }
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                gpu.ctx.queue().submit([encoder.finish()]);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                gpu.surface.configure(gpu.ctx.device(), &gpu.config);
                gpu.ctx.queue().submit([encoder.finish()]);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                gpu.surface = gpu
                    .instance
                    .create_surface(gpu.window.clone())
                    .map_err(|e| CliError(format!("the window's surface was lost: {e}")))?;
                gpu.surface.configure(gpu.ctx.device(), &gpu.config);
                gpu.ctx.queue().submit([encoder.finish()]);
                return Ok(());
            }
            other => {
                return Err(CliError(format!("the window's surface failed: {other:?}")));
            }
        };
        let target = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        // The panels.
        let raw = gpu.egui_state.take_egui_input(&gpu.window);
        let camera_block = scene_file::camera_block(
            &self.session.scene.camera,
            &self.session.controller.pose(),
            self.session.size,
        );
        let shown = Shown {
            plan: self.report.as_ref().map(|r| &r.plan),
            skipped: self.report.as_ref().map_or(0, |r| r.skipped),
            frame_ms: self.frame_ms,
            timings: &self.timings,
            timestamps: gpu.ctx.capabilities().timestamps,
            view: gpu.view.as_ref().map(|v| v.id),
            inset: self.inset.as_ref(),
            status: &self.status,
            draw_error: self.draw_error.as_deref(),
            camera_block: &camera_block,
        };
        let mut actions = Vec::new();
        let session = &mut self.session;
        let panel_state = &mut self.panels;
        let mut output = gpu.egui_ctx.run_ui(raw, |ui| {
            actions = panels::show(ui, session, panel_state, &shown);
        });
        gpu.egui_state
            .handle_platform_output(&gpu.window, output.platform_output);
        let jobs = gpu
            .egui_ctx
            .tessellate(output.shapes, output.pixels_per_point);
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                gpu.egui_renderer
                    .update_texture(gpu.ctx.device(), gpu.ctx.queue(), *id, delta);
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [gpu.config.width, gpu.config.height],
            pixels_per_point: output.pixels_per_point,
        };
        let extra = gpu.egui_renderer.update_buffers(
            gpu.ctx.device(),
            gpu.ctx.queue(),
            &mut encoder,
            &jobs,
            &screen,
        );
        paint(&gpu.egui_renderer, &mut encoder, &target, &jobs, &screen);
        // A capture where the surface cannot be read back (GL): the same
        // paint jobs into a texture of the surface's size and format.
        let readable = gpu.config.usage.contains(wgpu::TextureUsages::COPY_SRC);
        let copy = match &self.capture {
            Some(_) if !readable => {
                let texture = gpu.ctx.device().create_texture(&wgpu::TextureDescriptor {
                    label: Some("speculum view capture"),
                    size: frame.texture.size(),
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: gpu.config.format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                    view_formats: &[],
                });
                let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
                paint(&gpu.egui_renderer, &mut encoder, &view, &jobs, &screen);
                Some(texture)
            }
            _ => None,
        };
        for id in &output.textures_delta.free {
            gpu.egui_renderer.free_texture(id);
        }
        // Applied above (egui checks that every delta was).
        output.textures_delta.clear();
        gpu.ctx
            .queue()
            .submit(extra.into_iter().chain([encoder.finish()]));
        if timed {
            self.timings = gpu.renderer.read_timings().unwrap_or_default();
        }
        if let Some((path, whole)) = self.capture.take() {
            let rect = if whole {
                None
            } else {
                Some(
                    self.panels
                        .view_rect
                        .ok_or_else(|| CliError("capture: no view drawn yet".into()))?,
                )
            };
            let result = capture(
                gpu,
                copy.as_ref().unwrap_or(&frame.texture),
                rect,
                self.session.size,
            )
            .and_then(|image| write_image(&path, &image));
            if let Err(e) = result {
                gpu.ctx.queue().present(frame);
                return Err(e);
            }
        }
        gpu.window.pre_present_notify();
        gpu.ctx.queue().present(frame);
        for action in actions {
            self.act(action);
        }
        Ok(())
    }
}

/// Paints egui's `jobs` into `target`, cleared first.
fn paint(
    renderer: &egui_wgpu::Renderer,
    encoder: &mut wgpu::CommandEncoder,
    target: &wgpu::TextureView,
    jobs: &[egui::ClippedPrimitive],
    screen: &egui_wgpu::ScreenDescriptor,
) {
    let mut pass = encoder
        .begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("speculum view panels"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: 0.05,
                        g: 0.05,
                        b: 0.05,
                        a: 1.0,
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
        .forget_lifetime();
    renderer.render(&mut pass, jobs, screen);
}

/// What the window shows, read back from its surface texture (or, where
/// the surface cannot be read back, from the same frame painted into a
/// texture), in RGBA:
/// the 3D view's rectangle `rect` (in points) of `size` pixels, or the
/// whole window.
fn capture(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    rect: Option<egui::Rect>,
    size: (u32, u32),
) -> Result<speculum_wgpu::Image, CliError> {
    let whole = read_texture(&gpu.ctx, texture).map_err(|e| CliError(format!("capture: {e}")))?;
    let ppp = gpu.egui_ctx.pixels_per_point();
    let ((x0, y0), (w, h)) = match rect {
        Some(rect) => (
            (
                (rect.min.x * ppp).round() as u32,
                (rect.min.y * ppp).round() as u32,
            ),
            size,
        ),
        None => ((0, 0), (whole.width(), whole.height())),
    };
    if x0 + w > whole.width() || y0 + h > whole.height() {
        return Err(CliError(format!(
            "capture: the {w} x {h} view does not fit in the {} x {} window",
            whole.width(),
            whole.height()
        )));
    }
    let mut rgba = Vec::with_capacity((w * h * 4) as usize);
    for y in y0..y0 + h {
        for x in x0..x0 + w {
            let p = whole.pixel(x, y).unwrap_or([0, 0, 0, 255]);
            rgba.extend_from_slice(&p);
        }
    }
    speculum_wgpu::Image::from_rgba(w, h, rgba)
        .ok_or_else(|| CliError("capture: bad image size".into()))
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
        let response = gpu.egui_state.on_window_event(&gpu.window, &event);
        let typing = gpu.egui_ctx.egui_wants_keyboard_input();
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
                    && let Some(action) = self.on_key(code, event.state == ElementState::Pressed)
                {
                    self.act(action);
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.on_move((position.x as f32, position.y as f32));
            }
            WindowEvent::MouseInput { state, button, .. } => match state {
                ElementState::Pressed if !response.consumed || self.in_view(self.input.cursor) => {
                    self.on_press(button, self.input.cursor);
                }
                ElementState::Pressed => {}
                ElementState::Released => self.on_release(button),
            },
            WindowEvent::MouseWheel { delta, .. } if self.in_view(self.input.cursor) => {
                let notches = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 50.0,
                };
                self.on_scroll(notches);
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
