//! What the viewer shows, apart from the window: the scene (the last one
//! that loaded), the error of the last reload, the options of the panels
//! and the camera.

use std::path::PathBuf;

use speculum::glam::Vec3;
use speculum_scene::{Light, Scene, SceneCamera, Shading};
use speculum_wgpu::{
    ClipMethod, CurvedMethod, CurvedOptions, FrameCamera, GpuError, Overlay, RenderOptions,
    Technique,
};

use crate::command_prelude::{check_gpu_scene, load_gpu_scene};
use crate::error::CliError;
use crate::view::camera_control::{Fly, Orbit, Pose};

/// The camera controller in use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Controller {
    Orbit(Orbit),
    Fly(Fly),
}

impl Controller {
    pub(crate) fn pose(&self) -> Pose {
        match self {
            Controller::Orbit(o) => o.pose(),
            Controller::Fly(f) => f.pose(),
        }
    }

    /// The other controller, where this one is.
    pub(crate) fn switched(&self) -> Controller {
        match self {
            Controller::Orbit(o) => Controller::Fly(Fly::from_orbit(o)),
            Controller::Fly(f) => Controller::Orbit(Orbit::from_fly(f)),
        }
    }

    pub(crate) fn reset(&mut self) {
        match self {
            Controller::Orbit(o) => o.reset(),
            Controller::Fly(f) => f.reset(),
        }
    }

    pub(crate) fn name(&self) -> &'static str {
        match self {
            Controller::Orbit(_) => "orbit",
            Controller::Fly(_) => "fly",
        }
    }
}

/// The options the panels change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Settings {
    pub(crate) technique: Technique,
    pub(crate) clip: ClipMethod,
    pub(crate) max_bounces: Option<u32>,
    pub(crate) msaa: u32,
    pub(crate) cull: bool,
    pub(crate) scissor: bool,
    pub(crate) curved: CurvedMethod,
    pub(crate) overlay: Overlay,
    /// Outline every pass's scissor rectangle, labelled with its id.
    pub(crate) outlines: bool,
    /// Time the frame's render passes (where the adapter can).
    pub(crate) profile: bool,
    /// Lambert instead of the scene's unlit shading (or unlit instead of
    /// its Lambert); `None`: the scene's own.
    pub(crate) shading: Option<Shading>,
}

/// The options the command line starts with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Start {
    pub(crate) technique: Technique,
    pub(crate) max_bounces: Option<u32>,
    pub(crate) msaa: u32,
    /// `--stereo IPD`: both eyes side by side.
    pub(crate) stereo: Option<f32>,
}

/// The light of the shading switch when the scene has none.
pub(crate) const DEFAULT_LIGHT: Light = Light {
    direction_to_light: Vec3::new(0.3, 1.0, 0.5),
    ambient: 0.3,
};

/// The scene and what is shown of it.
pub(crate) struct Session {
    /// The scene file; `None` for the built-in demo.
    pub(crate) path: Option<PathBuf>,
    /// The last scene that loaded.
    pub(crate) scene: Scene,
    /// The error of the last reload, as `speculum render` prints it, or of
    /// a refused edit in a panel.
    pub(crate) error: Option<String>,
    /// How many reloads were tried.
    pub(crate) reloads: u64,
    /// How many edits were made to the scene in the window (a mirror's
    /// roughness), so that the 3D view prepares it again.
    pub(crate) edits: u64,
    pub(crate) settings: Settings,
    pub(crate) controller: Controller,
    /// The 3D view's size in pixels: `--size` (or the scene camera's) to
    /// start with, then what the window's layout leaves it.
    pub(crate) size: (u32, u32),
    /// `--stereo IPD`: the view shows two eyes this far apart side by side,
    /// each half its width (a column left black when the width is odd).
    pub(crate) stereo: Option<f32>,
}

/// The pose of a scene's camera.
pub(crate) fn scene_pose(scene: &Scene) -> Pose {
    Pose {
        eye: scene.camera.eye,
        target: scene.camera.target,
        up: scene.camera.up,
    }
}

impl Session {
    /// Loads the scene file at `path` (the demo without one; its warnings
    /// on stderr, as `render`), to be drawn at `size` (the camera's
    /// without it) with the starting options `start`.
    pub(crate) fn open(
        path: Option<&PathBuf>,
        size: Option<(u32, u32)>,
        start: Start,
    ) -> Result<Session, CliError> {
        let scene = load_gpu_scene(path, start.technique, start.msaa)?;
        Ok(Session {
            path: path.cloned(),
            size: size.unwrap_or((scene.camera.width, scene.camera.height)),
            controller: Controller::Orbit(Orbit::new(scene_pose(&scene))),
            stereo: start.stereo,
            scene,
            error: None,
            reloads: 0,
            edits: 0,
            settings: Settings {
                technique: start.technique,
                clip: ClipMethod::ObliqueNearPlane,
                max_bounces: start.max_bounces,
                msaa: start.msaa,
                cull: true,
                scissor: true,
                curved: CurvedMethod::Auto,
                overlay: Overlay::None,
                outlines: false,
                profile: false,
                shading: None,
            },
        })
    }

    /// Reads the scene file again. A scene that loads replaces the shown
    /// one (the camera moves to its camera block only if that changed; the
    /// view keeps the window's size); one that does not is kept and the
    /// error shown. Returns whether the scene changed.
    pub(crate) fn reload(&mut self) -> bool {
        let Some(path) = &self.path else {
            return false;
        };
        self.reloads += 1;
        let loaded = Scene::load(path).map_err(CliError::from).and_then(|scene| {
            check_gpu_scene(&scene, self.settings.technique, self.settings.msaa)?;
            Ok(scene)
        });
        match loaded {
            Ok(scene) => {
                for warning in scene.warnings() {
                    eprintln!("warning: {warning}");
                }
                if scene.camera != self.scene.camera {
                    self.controller = Controller::Orbit(Orbit::new(scene_pose(&scene)));
                }
                self.scene = scene;
                self.error = None;
                true
            }
            Err(e) => {
                // In the window, and on stderr as `speculum render` prints it.
                let message = format!("error: {e}");
                eprintln!("{message}");
                self.error = Some(message);
                false
            }
        }
    }

    /// The scene as drawn now: the scene file's, with the camera at the
    /// controller's pose and the view's size, and the shading switch.
    pub(crate) fn shown_scene(&self) -> Scene {
        let mut scene = self.scene.clone();
        scene.camera = self.shown_camera();
        if let Some(shading) = self.settings.shading {
            scene.shading = shading;
        }
        scene
    }

    /// Sets `mirrors[index].roughness` of the shown scene (the panel's
    /// slider, the script's `set roughness:I R`), until the scene file
    /// reloads.
    pub(crate) fn set_roughness(&mut self, index: usize, roughness: f32) -> Result<(), String> {
        let count = self.scene.mirrors.len();
        let mirror =
            self.scene.mirrors.get_mut(index).ok_or_else(|| {
                format!("mirrors[{index}]: the scene has {count} planar mirror(s)")
            })?;
        if !(roughness.is_finite() && (0.0..=1.0).contains(&roughness)) {
            return Err(format!(
                "mirrors[{index}].roughness: must be in [0, 1], got {roughness}"
            ));
        }
        if mirror.roughness != roughness {
            let before = mirror.roughness;
            mirror.roughness = roughness;
            // What the renderer does not draw (a magnifying glossy mirror)
            // is refused, and the mirror keeps its roughness.
            let options = speculum_wgpu::RenderOptions::default();
            if let Err(e) = speculum_wgpu::check_scene_for(&self.scene, &options) {
                self.scene.mirrors[index].roughness = before;
                return Err(e.to_string());
            }
            self.edits += 1;
        }
        Ok(())
    }

    /// The scene's camera at the controller's pose and the view's size.
    fn shown_camera(&self) -> SceneCamera {
        let pose = self.controller.pose();
        SceneCamera {
            eye: pose.eye,
            target: pose.target,
            up: pose.up,
            width: self.size.0,
            height: self.size.1,
            ..self.scene.camera
        }
    }

    /// The size of what one camera draws: the view's, or with `--stereo`
    /// one eye's half of it.
    pub(crate) fn image_size(&self) -> (u32, u32) {
        match self.stereo {
            Some(_) => (self.size.0 / 2, self.size.1),
            None => self.size,
        }
    }

    /// The eyes of a stereo frame `ipd` apart, `[left, right]`: the shown
    /// scene's camera moved as `speculum render --stereo` moves it.
    pub(crate) fn frame_cameras(&self, ipd: f32) -> Result<[FrameCamera; 2], GpuError> {
        let pair =
            self.shown_scene()
                .camera
                .stereo_pair(ipd)
                .ok_or_else(|| GpuError::InvalidInput {
                    what: "--stereo".into(),
                    reason: format!("no pair of eyes {ipd} apart"),
                })?;
        Ok([
            FrameCamera::of_scene(&pair[0])?,
            FrameCamera::of_scene(&pair[1])?,
        ])
    }

    /// The camera of the frame.
    pub(crate) fn frame_camera(&self) -> Result<FrameCamera, GpuError> {
        let pose = self.controller.pose();
        let c = &self.scene.camera;
        FrameCamera::look_at(pose.eye, pose.target, pose.up, c.fov_y_deg, c.near, c.far)
    }

    /// The options of a frame drawn into the window, with the overlay.
    pub(crate) fn frame_options(&self) -> RenderOptions {
        RenderOptions {
            overlay: self.settings.overlay,
            profile: self.settings.profile,
            ..self.image_options()
        }
    }

    /// The options `speculum render` would be given for the image shown:
    /// no overlay, no timing, the view's size (one eye's with `--stereo`).
    pub(crate) fn image_options(&self) -> RenderOptions {
        let s = &self.settings;
        let (width, height) = self.image_size();
        RenderOptions {
            technique: s.technique,
            width: Some(width),
            height: Some(height),
            max_bounces: s.max_bounces,
            msaa: s.msaa,
            clip: s.clip,
            cull: s.cull,
            scissor: s.scissor,
            ..RenderOptions::default()
        }
    }

    /// How curved surfaces are drawn.
    pub(crate) fn curved_options(&self) -> CurvedOptions {
        CurvedOptions {
            method: self.settings.curved,
            ..CurvedOptions::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(name: &str) -> Session {
        let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes")).join(name);
        let start = Start {
            technique: Technique::Stencil,
            max_bounces: None,
            msaa: 1,
            stereo: None,
        };
        Session::open(Some(&path), None, start).unwrap()
    }

    #[test]
    fn a_roughness_edit_counts_once_and_a_magnifying_mirror_stays_sharp() {
        let mut floor = open("floor-mirror.json");
        floor.set_roughness(0, 0.3).unwrap();
        floor.set_roughness(0, 0.3).unwrap();
        assert_eq!((floor.scene.mirrors[0].roughness, floor.edits), (0.3, 1));
        let err = floor.set_roughness(0, 1.5).unwrap_err();
        assert_eq!(err, "mirrors[0].roughness: must be in [0, 1], got 1.5");

        let mut magnify = open("magnify.json");
        let err = magnify.set_roughness(0, 0.2).unwrap_err();
        assert_eq!(
            err,
            "mirrors[0]: a magnifying glossy mirror (magnify 0.7, roughness 0.2) is not drawn by \
             the GPU renderer; `speculum trace` renders it"
        );
        assert_eq!(
            (magnify.scene.mirrors[0].roughness, magnify.edits),
            (0.0, 0)
        );
    }
}
