//! `speculum diagram`: a bird's-eye diagram of the scene and its plan.

use std::path::PathBuf;

use speculum_preview::{DiagramOptions, Mode, ViewAxis, render_diagram, write_png};
use speculum_scene::PlanOptions;

use crate::command_prelude::*;

/// Arguments of `speculum diagram`.
#[derive(Args)]
pub(crate) struct DiagramArgs {
    /// Scene file (JSON); the built-in demo scene without one.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long)]
    output: PathBuf,
    /// What to draw: the whole plan, the eye and its mirror images
    /// ("Mirror Reflection of the Viewpoint", Figure 54 of the lecture
    /// "Advanced Shading Techniques"), or the scene mirrored ("Mirror
    /// Reflection of the Scene", its Figure 55).
    #[arg(long, value_parser = ["plan", "viewpoint", "scene"], default_value = "plan")]
    mode: String,
    /// Sample rays from the eye, traced through their bounces.
    #[arg(long, default_value_t = 0)]
    rays: u32,
    /// Image size in pixels.
    #[arg(long, num_args = 2, value_names = ["W", "H"], default_values_t = [800, 600])]
    size: Vec<u32>,
    /// Draw passes (and ray bounces) up to this depth only.
    #[arg(long)]
    depth: Option<usize>,
    /// Which way to look: down -y (top), down -z (front) or down -x (side).
    #[arg(long, value_parser = ["top", "front", "side"], default_value = "top")]
    axis: String,
}

pub(crate) fn run(args: &DiagramArgs, quiet: bool) -> Result<(), CliError> {
    let mode: Mode = args.mode.parse().map_err(|e| CliError(format!("{e}")))?;
    let axis: ViewAxis = args.axis.parse().map_err(|e| CliError(format!("{e}")))?;
    let size = match args.size.as_slice() {
        [w, h] => (*w, *h),
        _ => return Err(CliError("--size takes a width and a height".into())),
    };
    let options = DiagramOptions {
        mode,
        size,
        rays: args.rays,
        depth: args.depth,
        axis,
        ..DiagramOptions::default()
    };
    options.validate().map_err(|e| CliError(e.to_string()))?;
    check_output(&args.output)?;
    let scene = load_scene(args.scene.as_ref())?;
    let plan = scene.plan(&PlanOptions::default())?;
    let pixmap = render_diagram(&scene, &plan, &options).map_err(|e| CliError(e.to_string()))?;
    write_png(&pixmap, &args.output).map_err(|e| CliError(e.to_string()))?;
    let passes = plan.passes().len();
    report_written(
        quiet,
        &args.output,
        &format!(
            "{}x{} {} diagram, {passes} {}",
            pixmap.width(),
            pixmap.height(),
            args.mode,
            if passes == 1 { "pass" } else { "passes" }
        ),
    );
    Ok(())
}
