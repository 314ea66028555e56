//! `speculum trace`: the CPU reference image.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use speculum_scene::{DEFAULT_ROUGH_SAMPLES, MAX_ROUGH_SAMPLES, MAX_SAMPLES, TraceOptions, Tracer};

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
    /// Glossy mirrors (roughness > 0): the paths that estimate a pixel
    /// whose ray meets one, spread over the N x N grid (the default keeps
    /// scenes/glossy.json within 1/255 of converged). Pixels that meet none
    /// take one ray per grid point.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_ROUGH_SAMPLES,
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_ROUGH_SAMPLES)))]
    rough_samples: u32,
    /// The seed of the glossy paths: the same seed gives the same image.
    #[arg(long, default_value_t = 0)]
    seed: u64,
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
        rough_samples: args.rough_samples,
        seed: args.seed,
    };
    let image = tracer.render_with_progress(&options, &|_, _| bar.inc(1));
    bar.finish_and_clear();
    image
        .write_png(&args.output)
        .map_err(|e| CliError(e.to_string()))?;
    let rays = args.samples * args.samples;
    let glossy = if scene.mirrors.iter().any(|m| m.roughness > 0.0) {
        let paths = args.rough_samples.div_ceil(rays) * rays;
        format!(
            ", {paths} paths per pixel on glossy mirrors (seed {})",
            args.seed
        )
    } else {
        String::new()
    };
    report_written(
        quiet,
        &args.output,
        &format!(
            "{}x{}, CPU reference, {rays} {} per pixel{glossy}",
            image.width(),
            image.height(),
            if rays == 1 { "ray" } else { "rays" }
        ),
    );
    Ok(())
}
