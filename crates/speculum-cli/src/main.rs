//! `speculum`: render, trace, plan and diagram mirror scenes. This file
//! only parses the command line and dispatches: what the commands share is
//! in `command_prelude`, each command in its own `*_cmd` module.

mod adapters_cmd;
mod command_prelude;
mod demo;
mod diagram_cmd;
mod error;
mod plan_cmd;
mod render_cmd;
mod runtime_dir;
mod trace_cmd;
#[cfg(feature = "view")]
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
        after_help = "Examples:\n  speculum plan\n  speculum plan scenes/mirror-room.json --json --depth-range reverse-z\n  speculum plan scenes/mirror-room.json --stereo 0.064"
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
