//! `speculum`: render, trace, plan and diagram mirror scenes.

mod adapters_cmd;
mod demo;
mod diagram_cmd;
mod error;
mod plan_cmd;
mod render_cmd;
mod runtime_dir;
mod trace_cmd;
#[cfg(feature = "view")]
mod view;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use crate::error::CliError;

#[derive(Parser)]
#[command(
    name = "speculum",
    version,
    about = "Real-time planar mirrors: render, ray trace, plan and diagram mirror scenes",
    long_about = "Real-time planar mirrors: render a JSON scene on the GPU with the stencil, \
projected-texture, background-fill, clip-plane or stencil-first technique (spherical mirrors \
and water by virtual vertices or per-pixel ray casting), ray trace the reference image on the CPU, \
print the plan of reflection passes, or draw a bird's-eye diagram. Without a scene file \
each command uses the built-in demo scene. The techniques are those of the lecture \"Advanced \
Shading Techniques\" on reflection (planar and curved reflectors, interreflections, refraction). \
On success, render, trace and diagram print one line on stderr saying what they wrote; \
problems with a scene that do not stop it print lines starting with `warning:`.",
    after_help = "Examples:\n  speculum render -o demo.png\n  speculum trace scenes/corridor.json -o ref.png --samples 2\n  \
speculum plan scenes/corridor.json --json\n  speculum diagram -o diagram.png\n  speculum adapters"
)]
struct Cli {
    /// Do not print the `wrote ...` line on success (warnings and errors still print).
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render the scene on the GPU (stencil, texture, background, clip-planes or stencil-first).
    #[command(
        after_help = "Examples:\n  speculum render -o demo.png\n  speculum render scenes/corridor.json -o corridor.png --technique texture --msaa 4\n  \
speculum render scenes/mirror-room.json -o room.png --backend gl --profile\n  \
speculum render scenes/concave-mirror.json -o concave.png --curved ray-cast"
    )]
    Render(render_cmd::RenderArgs),
    /// Print the plan of reflection passes.
    #[command(
        after_help = "Examples:\n  speculum plan\n  speculum plan scenes/mirror-room.json --json --depth-range reverse-z"
    )]
    Plan(plan_cmd::PlanArgs),
    /// Render the reference image with the CPU ray tracer.
    #[command(
        after_help = "Example:\n  speculum trace scenes/floor-mirror.json -o reference.png --samples 3"
    )]
    Trace(trace_cmd::TraceArgs),
    /// Draw a bird's-eye diagram of the eye, mirrors, virtual eyes and passes.
    #[command(
        after_help = "Examples:\n  speculum diagram -o plan.png --rays 12\n  speculum diagram scenes/corridor.json -o eyes.png --mode viewpoint --depth 3"
    )]
    Diagram(diagram_cmd::DiagramArgs),
    /// List the GPU adapters `render` can use, on Vulkan and on GL.
    #[command(after_help = "Example:\n  speculum adapters")]
    Adapters,
    /// Show the scene live in a window: panels, plan tree, overlays,
    /// bird's-eye inset, hot reload, screenshots.
    #[cfg(feature = "view")]
    #[command(after_help = view::HELP)]
    View(view::ViewArgs),
}

impl Command {
    /// Whether the command starts a GPU driver.
    fn uses_gpu(&self) -> bool {
        match self {
            Command::Render(_) | Command::Adapters => true,
            #[cfg(feature = "view")]
            Command::View(_) => true,
            _ => false,
        }
    }
}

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
#[derive(clap::Args)]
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

fn main() -> ExitCode {
    // Usage errors exit with 1 like every other error (clap's default is 2);
    // --help and --version print and exit with 0.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            };
            let _ = e.print();
            return code;
        }
    };
    if cli.command.uses_gpu()
        && let Some(code) = runtime_dir::rerun_if_needed()
    {
        return code;
    }
    let quiet = cli.quiet;
    let result = match &cli.command {
        Command::Render(args) => render_cmd::run(args, quiet),
        Command::Plan(args) => plan_cmd::run(args),
        Command::Trace(args) => trace_cmd::run(args, quiet),
        Command::Diagram(args) => diagram_cmd::run(args, quiet),
        Command::Adapters => adapters_cmd::run(),
        #[cfg(feature = "view")]
        Command::View(args) => view::run(args, quiet),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
