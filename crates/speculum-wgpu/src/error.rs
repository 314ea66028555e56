//! The error type of the wgpu backend.
//!
//! Every fallible operation of this crate returns [`GpuError`]; nothing in the
//! crate panics on a missing adapter, a wgpu validation error or a failed
//! readback. wgpu reports its own errors asynchronously (error scopes, or the
//! device's uncaptured-error handler); [`crate::GpuContext::scoped`] turns them
//! into `Err(GpuError::Wgpu { .. })`.

use core::fmt;

/// What went wrong while creating a GPU context or rendering.
#[derive(Debug, Clone, PartialEq)]
pub enum GpuError {
    /// `WGPU_BACKEND` (or a backend name given by the caller) is not one of
    /// `vulkan`, `gl` or `auto`.
    UnknownBackend {
        /// The rejected value.
        value: String,
    },
    /// No graphics adapter was found for the requested backend.
    NoAdapter {
        /// The backend that was asked for, as text (`vulkan`, `gl` or `auto`).
        backend: String,
        /// What wgpu said.
        details: String,
    },
    /// The adapter refused to create a device.
    RequestDevice {
        /// What wgpu said.
        details: String,
    },
    /// wgpu reported an error (validation, out of memory or internal) during
    /// an operation of this crate.
    Wgpu {
        /// What the crate was doing, for example `"create render target"`.
        operation: &'static str,
        /// What wgpu said.
        details: String,
    },
    /// Mapping a readback buffer or waiting for the GPU failed.
    Readback {
        /// What wgpu said.
        details: String,
    },
    /// An image size is zero or larger than the device allows.
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// The device's largest 2D texture side.
        max: u32,
    },
    /// The sample count is not 1 or 4, or the adapter cannot multisample the
    /// colour or depth-stencil format 4 times.
    UnsupportedMsaa {
        /// Requested sample count.
        samples: u32,
    },
    /// The device lacks a feature the caller asked for.
    MissingFeature {
        /// The wgpu feature, for example `"CLIP_DISTANCES"`.
        feature: &'static str,
        /// The adapter, as [`crate::GpuContext::describe`] says.
        adapter: String,
        /// What to use instead.
        alternative: &'static str,
    },
    /// The technique cannot render this scene.
    TechniqueNotApplicable {
        /// The technique's name.
        technique: &'static str,
        /// Why, naming the mirrors involved.
        reason: String,
    },
    /// The planner could not plan the scene's reflection passes.
    Plan {
        /// What the planner said.
        details: String,
    },
    /// The texture given to [`crate::Renderer::draw`] cannot be drawn
    /// into: its format, usage, shape, or it was destroyed.
    InvalidTarget {
        /// What is wrong with it.
        reason: String,
    },
    /// A [`crate::PreparedScene`] drawn by a renderer on another device
    /// than the one it was prepared on.
    ForeignScene,
    /// The scene asks for something this renderer does not draw yet (a
    /// glossy mirror's `roughness`); `what` names the scene's field.
    Unsupported {
        /// Which part of the scene, for example `"mirrors[2]"`.
        what: String,
        /// What it asks for and what draws it instead.
        reason: String,
    },
    /// Input geometry or parameters are not usable; `what` names the field.
    InvalidInput {
        /// Which input, for example `"objects[2].mesh.indices[7]"`.
        what: String,
        /// Why it was rejected.
        reason: String,
    },
}

/// How to get a GPU adapter, printed with [`GpuError::NoAdapter`].
pub const INSTALL_HINT: &str = "install Mesa's Vulkan driver: apt-get install mesa-vulkan-drivers libvulkan1, or a GPU driver; \
without a GPU, `speculum trace` renders the same scene on the CPU";

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::UnknownBackend { value } => write!(
                f,
                "unknown GPU backend {value:?} (WGPU_BACKEND): expected `vulkan`, `gl` or `auto`"
            ),
            GpuError::NoAdapter { backend, details } => write!(
                f,
                "no GPU adapter for backend `{backend}` ({details}); {INSTALL_HINT}"
            ),
            GpuError::RequestDevice { details } => {
                write!(f, "the GPU adapter refused to create a device: {details}")
            }
            GpuError::Wgpu { operation, details } => {
                write!(f, "wgpu error during {operation}: {details}")
            }
            GpuError::Readback { details } => {
                write!(
                    f,
                    "reading the rendered image back from the GPU failed: {details}"
                )
            }
            GpuError::InvalidSize { width, height, max } => write!(
                f,
                "image size {width}x{height} is not usable: each side must be between 1 and {max} pixels on this device"
            ),
            GpuError::UnsupportedMsaa { samples } => write!(
                f,
                "{samples}x multisampling is not supported here: use 1 or 4 (and 4 only where the adapter supports it)"
            ),
            GpuError::MissingFeature {
                feature,
                adapter,
                alternative,
            } => write!(
                f,
                "the GPU adapter {adapter} lacks Features::{feature}; {alternative}"
            ),
            GpuError::TechniqueNotApplicable { technique, reason } => {
                write!(
                    f,
                    "the `{technique}` technique cannot render this scene: {reason}"
                )
            }
            GpuError::Plan { details } => {
                write!(f, "planning the reflection passes failed: {details}")
            }
            GpuError::InvalidTarget { reason } => write!(f, "frame target: {reason}"),
            GpuError::ForeignScene => write!(
                f,
                "the scene was prepared on another device than the renderer's: prepare it with \
                 this renderer"
            ),
            GpuError::Unsupported { what, reason } | GpuError::InvalidInput { what, reason } => {
                write!(f, "{what}: {reason}")
            }
        }
    }
}

impl std::error::Error for GpuError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_adapter_message_names_the_driver_and_the_cpu_alternative() {
        let e = GpuError::NoAdapter {
            backend: "vulkan".into(),
            details: "none found".into(),
        };
        let text = e.to_string();
        assert!(
            text.contains("apt-get install mesa-vulkan-drivers libvulkan1"),
            "{text}"
        );
        assert!(text.contains("speculum trace"), "{text}");
        assert!(text.contains("`vulkan`"), "{text}");
    }

    #[test]
    fn a_glossy_mirror_is_drawn_by_every_technique_and_refused_by_name_when_it_magnifies() {
        use speculum_scene::Scene;
        let json = r#"{
  "camera": {"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 8, "height": 6},
  "background": [0, 0, 0], "max_bounces": 2,
  "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
               "half_size": [2, 2], "reflectance": [1, 1, 1]},
              {"center": [0, 1, -2], "normal": [0, 0, 1], "up": [0, 1, 0],
               "half_size": [1, 1], "reflectance": [1, 1, 1], "roughness": 0.2}] }"#;
        let scene = Scene::from_json_str(json, "glossy.json").unwrap();
        assert_eq!(crate::check_scene(&scene), Ok(()));
        for technique in crate::Technique::ALL {
            for msaa in [1, 4] {
                let options = crate::RenderOptions {
                    technique,
                    msaa,
                    ..crate::RenderOptions::default()
                };
                assert_eq!(crate::check_scene_for(&scene, &options), Ok(()));
            }
        }
        let magnifying = json.replace(r#""roughness": 0.2"#, r#""roughness": 0.2, "magnify": 0.5"#);
        let scene = Scene::from_json_str(&magnifying, "glossy.json").unwrap();
        let err = crate::check_scene_for(&scene, &crate::RenderOptions::default()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "mirrors[1]: a magnifying glossy mirror (magnify 0.5, roughness 0.2) is not drawn by \
             the GPU renderer; `speculum trace` renders it"
        );
        let mut sharp = scene.clone();
        sharp.mirrors[1].roughness = 0.0;
        assert_eq!(
            crate::check_scene_for(&sharp, &crate::RenderOptions::default()),
            Ok(())
        );
    }
}
