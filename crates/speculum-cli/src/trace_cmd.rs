//! `speculum trace`: the CPU reference image.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use speculum_scene::{MAX_SAMPLES, TraceOptions, Tracer};

use crate::command_prelude::*;

/// Arguments of `speculum trace`.
#[derive(Args)]
pub(crate) struct TraceArgs {
    /// Scene file (JSON); the built-in demo scene without one.
    scene: Option<PathBuf>,
    /// Output PNG (8-bit RGB).
    #[arg(short, long)]
    output: PathBuf,
    /// Supersampling: N x N rays per pixel, averaged (anti-aliased reference).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=MAX_SAMPLES as i64))]
    samples: u32,
    /// The same overrides as `render`.
    #[command(flatten)]
    overrides: ImageOverrides,
}

pub(crate) fn run(args: &TraceArgs, quiet: bool) -> Result<(), CliError> {
    check_output(&args.output)?;
    args.overrides.check()?;
    let mut scene = load_scene(args.scene.as_ref())?;
    let o = &args.overrides;
    scene.camera.width = o.width.unwrap_or(scene.camera.width);
    scene.camera.height = o.height.unwrap_or(scene.camera.height);
    scene.max_bounces = o.max_bounces.unwrap_or(scene.max_bounces);
    let tracer = Tracer::new(&scene);
    let rows = u64::from(scene.camera.height);
    // indicatif draws nothing when stderr is not a terminal.
    let bar = ProgressBar::new(rows).with_style(
        ProgressStyle::with_template("tracing {bar:40} {pos}/{len} rows, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let options = TraceOptions {
        samples: args.samples,
        parallel: true,
    };
    let image = tracer.render_with_progress(&options, &|_, _| bar.inc(1));
    bar.finish_and_clear();
    image
        .write_png(&args.output)
        .map_err(|e| CliError(e.to_string()))?;
    let rays = args.samples * args.samples;
    report_written(
        quiet,
        &args.output,
        &format!(
            "{}x{}, CPU reference, {rays} {} per pixel",
            image.width(),
            image.height(),
            if rays == 1 { "ray" } else { "rays" }
        ),
    );
    Ok(())
}
