//! A scene file rendered by Bevy without a window: the scene's camera at
//! the scene's size into an `Rgba8Unorm` image, read back.
//!
//! The pixel rule is the scene format's: the camera renders in HDR (half
//! floats) with no tonemapping or dithering, and Bevy's final pass writes
//! the linear colour into the 8-bit unorm image, which stores
//! `round(clamp(c) * 255)`: no sRGB encoding anywhere.

use std::sync::{Arc, Mutex};

use bevy::app::PluginsState;
use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::pipelined_rendering::PipelinedRenderingPlugin;
use bevy::render::render_resource::PollType;
use bevy::render::render_resource::{TextureFormat, TextureUsages};
use bevy::render::renderer::RenderDevice;
use bevy::render::settings::{Backends, RenderCreation, WgpuSettings};
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::render::{RenderApp, RenderPlugin};
use bevy::window::ExitCondition;

use crate::frame::SpeculumFrame;
use crate::materials::SceneObjectMaterial;
use speculum_scene::Rgba8Image;

use crate::plugin::SpeculumPlugin;
use crate::problem::SpeculumProblem;
use crate::settings::SpeculumSettings;
use crate::spawn::{UnsupportedScene, check_supported, spawn_scene};

/// The most frames [`render_scene`] renders before it gives up.
pub const MAX_FRAMES: u32 = 240;

/// What [`render_scene`] reports besides the image.
#[derive(Clone, Debug)]
pub struct HeadlessReport {
    /// The image.
    pub image: Rgba8Image,
    /// The plugin's account of the captured frame.
    pub frame: SpeculumFrame,
    /// Frames rendered until the image was steady.
    pub frames: u32,
}

/// Why a scene was not rendered.
#[derive(Debug)]
pub enum HeadlessError {
    /// The scene has a part this crate does not draw.
    Unsupported(UnsupportedScene),
    /// The image never became steady.
    NotSteady {
        /// Frames rendered.
        frames: u32,
    },
    /// The plugin could not plan ([`SpeculumFrame::planning_problem`]).
    Planning(SpeculumProblem),
}

impl core::fmt::Display for HeadlessError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            HeadlessError::Unsupported(u) => u.fmt(f),
            HeadlessError::NotSteady { frames } => write!(
                f,
                "the image did not become steady in {frames} frames (pipelines still compiling?)"
            ),
            HeadlessError::Planning(why) => write!(f, "cannot plan the mirrors: {why}"),
        }
    }
}

impl std::error::Error for HeadlessError {}

impl From<UnsupportedScene> for HeadlessError {
    fn from(u: UnsupportedScene) -> HeadlessError {
        HeadlessError::Unsupported(u)
    }
}

/// The last screenshot, handed from the observer to the frame loop.
#[derive(Resource, Clone, Default)]
struct Captured(Arc<Mutex<Option<Image>>>);

/// The image the scene's camera renders into.
#[derive(Resource)]
struct Target(Handle<Image>);

/// How [`HeadlessApp::new`] and [`render_scene`] render.
#[derive(Clone, Debug, Default)]
pub struct HeadlessOptions {
    /// The plugin's settings but `max_bounces`, which is the scene's (the
    /// default settings when `None`).
    pub settings: Option<SpeculumSettings>,
    /// The wgpu backends Bevy may use; `None` leaves it to Bevy (and to
    /// `WGPU_BACKEND`: `vulkan`, `gl`).
    pub backends: Option<Backends>,
}

/// A Bevy app that renders a scene's camera at the scene's size into an
/// image, one frame per [`update`](Self::update), with no window.
pub struct HeadlessApp {
    app: App,
    width: u32,
    height: u32,
    frames: u32,
}

impl HeadlessApp {
    /// The app with the scene spawned ([`spawn_scene`]; the camera without
    /// MSAA) and its plugins finished; no frame rendered yet. Bevy panics
    /// when there is no adapter for `options.backends`.
    ///
    /// # Errors
    ///
    /// [`HeadlessError::Unsupported`] for a scene this crate does not draw.
    pub fn new(
        scene: &speculum_scene::Scene,
        options: &HeadlessOptions,
    ) -> Result<HeadlessApp, HeadlessError> {
        check_supported(scene)?;
        let (width, height) = (scene.camera.width, scene.camera.height);
        let mut app = App::new();
        let plugins = DefaultPlugins
            .set(WindowPlugin {
                primary_window: None,
                exit_condition: ExitCondition::DontExit,
                close_when_requested: false,
                ..default()
            })
            .set(RenderPlugin {
                render_creation: RenderCreation::Automatic(Box::new(WgpuSettings {
                    backends: options.backends.or(WgpuSettings::default().backends),
                    ..default()
                })),
                synchronous_pipeline_compilation: true,
                ..default()
            })
            // One frame rendered per update, not the previous one.
            .disable::<PipelinedRenderingPlugin>();
        #[cfg(feature = "window")]
        let plugins = plugins.disable::<bevy::winit::WinitPlugin>();
        app.add_plugins(plugins).add_plugins(SpeculumPlugin);
        app.insert_resource(Captured::default());

        let scene = scene.clone();
        let settings = options.settings.clone();
        app.add_systems(
            Startup,
            move |mut commands: Commands,
                  mut meshes: ResMut<Assets<Mesh>>,
                  mut materials: ResMut<Assets<SceneObjectMaterial>>,
                  mut images: ResMut<Assets<Image>>| {
                let mut image =
                    Image::new_target_texture(width, height, TextureFormat::Rgba8Unorm, None);
                image.texture_descriptor.usage |= TextureUsages::COPY_SRC;
                let target = images.add(image);
                // check_supported has passed, so this spawns.
                if let Ok(spawned) = spawn_scene(
                    &mut commands,
                    &mut meshes,
                    &mut materials,
                    settings.as_ref(),
                    &scene,
                ) {
                    commands
                        .entity(spawned.camera)
                        .insert((RenderTarget::Image(target.clone().into()), Msaa::Off));
                }
                commands.insert_resource(Target(target));
            },
        );

        // The runner's job, by hand: finish the plugins; frames are updates.
        while app.plugins_state() == PluginsState::Adding {
            bevy::tasks::tick_global_task_pools_on_main_thread();
        }
        app.finish();
        app.cleanup();
        Ok(HeadlessApp {
            app,
            width,
            height,
            frames: 0,
        })
    }

    /// Renders one frame.
    pub fn update(&mut self) {
        self.app.update();
        self.frames += 1;
    }

    /// Waits until the GPU has finished the frames submitted so far (Bevy
    /// submits without waiting when there is no window to present to).
    pub fn wait_for_gpu(&mut self) {
        if let Some(device) = self
            .app
            .get_sub_app(RenderApp)
            .and_then(|render| render.world().get_resource::<RenderDevice>())
        {
            let _ = device.poll(PollType::wait_indefinitely());
        }
    }

    /// The app's world (to move the camera, read [`SpeculumFrame`]).
    pub fn world_mut(&mut self) -> &mut World {
        self.app.world_mut()
    }

    /// Frames rendered so far.
    pub fn frames(&self) -> u32 {
        self.frames
    }

    /// Renders frames until two read-backs in a row (every third frame)
    /// are the same, at most [`MAX_FRAMES`] more, and returns that image:
    /// the first frames can miss pipelines still being made or pass cameras
    /// just spawned.
    ///
    /// # Errors
    ///
    /// [`HeadlessError::Planning`] when the plugin cannot plan,
    /// [`HeadlessError::NotSteady`] when the image keeps changing.
    pub fn steady_image(&mut self) -> Result<Rgba8Image, HeadlessError> {
        let mut previous: Option<Rgba8Image> = None;
        for frame in 1..=MAX_FRAMES {
            self.update();
            let world = self.app.world();
            let speculum = world.resource::<SpeculumFrame>();
            if speculum.plan.is_none()
                && let Some(problem) = speculum.planning_problem()
            {
                return Err(HeadlessError::Planning(problem.clone()));
            }
            let captured = world
                .resource::<Captured>()
                .0
                .lock()
                .ok()
                .and_then(|mut c| c.take());
            if let Some(image) = captured.and_then(|i| to_rgba8(&i, self.width, self.height)) {
                if previous.as_ref() == Some(&image) {
                    return Ok(image);
                }
                previous = Some(image);
            }
            // A read-back every third frame; it arrives a frame or two later.
            if frame % 3 == 0 {
                let target = world.resource::<Target>().0.clone();
                let captured = world.resource::<Captured>().clone();
                self.app
                    .world_mut()
                    .spawn(Screenshot::image(target))
                    .observe(move |event: On<ScreenshotCaptured>| {
                        if let Ok(mut slot) = captured.0.lock() {
                            *slot = Some(event.image.clone());
                        }
                    });
            }
        }
        Err(HeadlessError::NotSteady { frames: MAX_FRAMES })
    }
}

/// Renders `scene`'s camera at its size with the scene's `max_bounces`
/// ([`HeadlessApp`]) and returns its steady image, with the plugin's
/// account of that frame.
///
/// # Errors
///
/// [`HeadlessError`].
pub fn render_scene(
    scene: &speculum_scene::Scene,
    options: &HeadlessOptions,
) -> Result<HeadlessReport, HeadlessError> {
    let mut app = HeadlessApp::new(scene, options)?;
    let image = app.steady_image()?;
    let frames = app.frames();
    Ok(HeadlessReport {
        image,
        frame: app.world_mut().resource::<SpeculumFrame>().clone(),
        frames,
    })
}

/// A read-back `Rgba8Unorm` image as the workspace's 8-bit image, or
/// `None` when it is not the target's size.
fn to_rgba8(image: &Image, width: u32, height: u32) -> Option<Rgba8Image> {
    let data = image.data.as_ref()?;
    if image.width() != width || image.height() != height {
        return None;
    }
    Rgba8Image::from_rgba(width, height, data.clone())
}
