//! What the commands share (as cargo's `command_prelude`): each command
//! starts with `use crate::command_prelude::*;`, and no command imports
//! another. The checks that run before any work (output path, overrides,
//! MSAA), the scene named on the command line, the `wrote ...` line, the
//! argument enums several commands take, and the PNG writer `render`, the
//! viewer's screenshots and its tests agree on.

use std::path::PathBuf;

pub(crate) use clap::{Args, ValueEnum};
use speculum_wgpu::{Backend, Technique};

use crate::demo;
pub(crate) use crate::error::CliError;

/// The one line on stderr that says what a command wrote, unless `--quiet`:
/// `wrote demo.png (640x400, 11 passes)`.
pub(crate) fn report_written(quiet: bool, path: &std::path::Path, what: &str) {
    if !quiet {
        eprintln!("wrote {} ({what})", path.display());
    }
}

/// The depth convention, as the CLI spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum DepthRangeArg {
    /// 0..1 (WebGPU, Vulkan, Direct3D, Metal).
    ZeroToOne,
    /// -1..1 (OpenGL).
    NegativeOneToOne,
    /// 1..0 (reversed 0..1 depth).
    ReverseZ,
}

impl DepthRangeArg {
    pub(crate) fn to_core(self) -> speculum::DepthRange {
        match self {
            DepthRangeArg::ZeroToOne => speculum::DepthRange::ZeroToOne,
            DepthRangeArg::NegativeOneToOne => speculum::DepthRange::NegOneToOne,
            DepthRangeArg::ReverseZ => speculum::DepthRange::ReverseZ,
        }
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            DepthRangeArg::ZeroToOne => "zero-to-one",
            DepthRangeArg::NegativeOneToOne => "negative-one-to-one",
            DepthRangeArg::ReverseZ => "reverse-z",
        }
    }
}

/// Fails early, before any work, when `path` cannot be an output file: its
/// folder does not exist, or it is itself a folder.
pub(crate) fn check_output(path: &std::path::Path) -> Result<(), CliError> {
    let shown = path.display();
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png && !path.is_dir() {
        return Err(CliError(format!(
            "cannot write {shown}: the output is a PNG, name it *.png"
        )));
    }
    if path.is_dir() || path.as_os_str().to_string_lossy().ends_with('/') {
        return Err(CliError(format!(
            "cannot write {shown}: it is a folder; give a file name such as {shown}/out.png"
        )));
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    if !folder.is_dir() {
        return Err(CliError(format!(
            "cannot write {shown}: the folder {} does not exist",
            folder.display()
        )));
    }
    Ok(())
}

/// The image size and bounce overrides that `render` and `trace` share.
#[derive(Args)]
pub(crate) struct ImageOverrides {
    /// Image width (the vertical field of view is kept).
    #[arg(long)]
    pub(crate) width: Option<u32>,
    /// Image height.
    #[arg(long)]
    pub(crate) height: Option<u32>,
    /// Override the scene's max_bounces.
    #[arg(long)]
    pub(crate) max_bounces: Option<u32>,
}

impl ImageOverrides {
    /// `Err` naming the flag that is out of the scene format's limits.
    pub(crate) fn check(&self) -> Result<(), CliError> {
        check_overrides(self.max_bounces, [self.width, self.height])
    }
}

/// Checks the command line's overrides against the scene format's limits.
pub(crate) fn check_overrides(
    max_bounces: Option<u32>,
    size: [Option<u32>; 2],
) -> Result<(), CliError> {
    if let Some(n) = max_bounces.filter(|&n| n > speculum_scene::MAX_BOUNCES) {
        return Err(CliError(format!(
            "--max-bounces must be at most {}, got {n}",
            speculum_scene::MAX_BOUNCES
        )));
    }
    for (flag, v) in ["--width", "--height"].into_iter().zip(size) {
        if let Some(v) = v.filter(|&v| v == 0 || v > speculum_scene::MAX_IMAGE_SIZE) {
            return Err(CliError(format!(
                "{flag} must be between 1 and {}, got {v}",
                speculum_scene::MAX_IMAGE_SIZE
            )));
        }
    }
    Ok(())
}

/// The scene named on the command line, or the demo scene; its warnings
/// go to stderr, each on a line starting with `warning:`.
pub(crate) fn load_scene(path: Option<&PathBuf>) -> Result<speculum_scene::Scene, CliError> {
    let scene = match path {
        Some(p) => speculum_scene::Scene::load(p).map_err(CliError::from)?,
        None => demo::scene()?,
    };
    for warning in scene.warnings() {
        eprintln!("warning: {warning}");
    }
    Ok(scene)
}

/// [`load_scene`] for the GPU commands (`render`, `view`): a scene the GPU
/// renderer does not draw with `technique` at `msaa` samples (a magnifying
/// glossy mirror) is refused here, before a
/// GPU or a window is opened, with the scene's name and the renderer's
/// reason (`speculum_wgpu::check_scene_for`).
pub(crate) fn load_gpu_scene(
    path: Option<&PathBuf>,
    technique: Technique,
    msaa: u32,
) -> Result<speculum_scene::Scene, CliError> {
    let scene = load_scene(path)?;
    check_gpu_scene(&scene, technique, msaa)?;
    Ok(scene)
}

/// `speculum_wgpu::check_scene_for`, its message prefixed with the scene's
/// name as a scene error's is: `magnify-glossy.json: mirrors[0]: a
/// magnifying glossy mirror ...`.
pub(crate) fn check_gpu_scene(
    scene: &speculum_scene::Scene,
    technique: Technique,
    msaa: u32,
) -> Result<(), CliError> {
    let options = speculum_wgpu::RenderOptions {
        technique,
        msaa,
        ..speculum_wgpu::RenderOptions::default()
    };
    speculum_wgpu::check_scene_for(scene, &options)
        .map_err(|e| CliError(format!("{}: {e}", scene.source)))
}

/// A technique on the command line: the names of [`Technique::ALL`]
/// (`Technique::name`), each with its one-line description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct TechniqueArg(pub(crate) Technique);

/// Every technique as an argument, in [`Technique::ALL`]'s order.
const TECHNIQUE_ARGS: [TechniqueArg; Technique::ALL.len()] = {
    let mut out = [TechniqueArg(Technique::Stencil); Technique::ALL.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = TechniqueArg(Technique::ALL[i]);
        i += 1;
    }
    out
};

impl ValueEnum for TechniqueArg {
    fn value_variants<'a>() -> &'a [TechniqueArg] {
        &TECHNIQUE_ARGS
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.name()).help(technique_help(self.0)))
    }
}

/// What `--help` says of each technique.
fn technique_help(technique: Technique) -> &'static str {
    match technique {
        Technique::Stencil => "Recursive stencil masking",
        Technique::Texture => "Each reflection rendered to a texture and projected onto its mirror",
        Technique::Background => "Reflected scene, mirror, background fill, scene (one level)",
        Technique::ClipPlanes => "No stencil: hardware clip planes per pass, deepest passes first",
        Technique::StencilFirst => {
            "Every first-level mirror marked in the stencil before any reflection"
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum BackendArg {
    /// Vulkan, or GL when there is no Vulkan adapter (or WGPU_BACKEND's choice).
    Auto,
    /// Vulkan.
    Vulkan,
    /// OpenGL (EGL).
    Gl,
}

impl TechniqueArg {
    pub(crate) fn to_technique(self) -> Technique {
        self.0
    }
}

impl BackendArg {
    /// The backend; `Auto` is `WGPU_BACKEND`'s choice.
    pub(crate) fn to_backend(self) -> Result<Backend, CliError> {
        match self {
            BackendArg::Auto => Backend::from_env().map_err(|e| CliError(e.to_string())),
            BackendArg::Vulkan => Ok(Backend::Vulkan),
            BackendArg::Gl => Ok(Backend::Gl),
        }
    }
}

/// `--msaa` is 1 or 4.
/// `--stereo`'s value (`plan`, `render`, `view`): the interpupillary
/// distance in metres, a finite number, 0 or more.
pub(crate) fn parse_ipd(text: &str) -> Result<f32, String> {
    let ipd: f32 = text.trim().parse().map_err(|_| {
        "the interpupillary distance in metres must be a number, such as 0.064".to_string()
    })?;
    if !ipd.is_finite() || ipd < 0.0 {
        return Err("the interpupillary distance in metres must be finite and 0 or more".into());
    }
    Ok(ipd)
}

pub(crate) fn check_msaa(msaa: u32) -> Result<(), CliError> {
    if msaa != 1 && msaa != 4 {
        return Err(CliError(format!("--msaa must be 1 or 4, got {msaa}")));
    }
    Ok(())
}

/// Writes `image` as `speculum render` does: 8-bit RGB, the alpha dropped.
pub(crate) fn write_image(
    path: &std::path::Path,
    image: &speculum_scene::Rgba8Image,
) -> Result<(), CliError> {
    image.write_png(path).map_err(|e| CliError(e.to_string()))
}
