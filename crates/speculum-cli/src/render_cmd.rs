//! `speculum render`: the scene on the GPU, by executing its plan.

use std::path::PathBuf;

use speculum_wgpu::{
    ClipMethod, ContextOptions, CurvedMethod, CurvedOptions, GpuContext, Overlay, RenderOptions,
    Renderer, render_scene_curved, render_scene_stereo,
};

use crate::command_prelude::*;

/// Arguments of `speculum render`.
#[derive(Args)]
pub(crate) struct RenderArgs {
    /// Scene file (JSON); the built-in demo scene without one.
    scene: Option<PathBuf>,
    /// Output PNG (8-bit RGB).
    #[arg(short, long)]
    output: PathBuf,
    /// How mirrors are drawn.
    #[arg(long, value_enum, default_value = "stencil")]
    technique: TechniqueArg,
    #[command(flatten)]
    overrides: ImageOverrides,
    /// Samples per pixel.
    #[arg(long, default_value_t = 1)]
    msaa: u32,
    /// GPU API (WGPU_BACKEND also selects it).
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendArg,
    /// Clip at the mirror plane with an oblique near plane or hardware clip distances.
    #[arg(long, value_enum, default_value = "oblique")]
    clip: ClipArg,
    /// Draw every object in every pass (no culling to the mirror's frustum).
    #[arg(long)]
    no_cull: bool,
    /// Do not restrict passes to their scissor rectangles.
    #[arg(long)]
    no_scissor: bool,
    /// Draw the reflections the scene's boxes hide too (no occlusion pruning;
    /// the image is the same).
    #[arg(long)]
    no_occlusion: bool,
    /// Print GPU time per pass (where the adapter has timestamp queries).
    #[arg(long)]
    profile: bool,
    /// How sphere mirrors and water are drawn.
    #[arg(long, value_enum, default_value = "auto")]
    curved: CurvedArg,
    /// Virtual vertices: the longest edge of geometry seen in a sphere
    /// mirror or through water, as a fraction of the surface's size
    /// (radius, larger half side).
    #[arg(long, default_value_t = CurvedOptions::default().max_edge)]
    max_edge: f32,
    /// A debug view drawn by the passes: `depth` colours each pixel by the
    /// reflection depth of the pass that drew it (0 grey, 1 blue, 2 green,
    /// 3 yellow, 4 orange, 5 red, 6 magenta, 7 cyan, 8 and deeper white).
    #[arg(long, value_enum, default_value = "none")]
    overlay: OverlayArg,
    /// Render a headset's two eyes, IPD metres apart, side by side.
    #[arg(
        long,
        value_name = "IPD",
        allow_negative_numbers = true,
        value_parser = parse_ipd,
        long_help = "Render a headset's two eyes side by side into one PNG twice the width: the left eye (left half) at eye - r IPD/2 looking at target - r IPD/2, the right at +, r the camera's right vector, IPD in metres (a finite number, 0 or more). The eyes are planned as one tree (`speculum plan --stereo IPD`) and each drawn from its share; each half is the mono render of that eye's camera (README, \"Stereo\")."
    )]
    stereo: Option<f32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum OverlayArg {
    /// The image.
    None,
    /// The depth of the pass that drew each pixel, in false colours.
    Depth,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum CurvedArg {
    /// Virtual vertices where they apply (stencil technique, one convex sphere mirror or water
    /// surface, no planar mirrors), ray casting elsewhere.
    Auto,
    /// Each vertex of the reflected (refracted) scene moved to its image; refuses other scenes.
    VirtualVertex,
    /// Each pixel of the surface ray cast exactly: any technique and mix of surfaces.
    RayCast,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum ClipArg {
    /// Lengyel's oblique near plane.
    Oblique,
    /// Hardware clip distances (CLIP_DISTANCES).
    ClipDistances,
}

pub(crate) fn run(args: &RenderArgs, quiet: bool) -> Result<(), CliError> {
    check_msaa(args.msaa)?;
    check_output(&args.output)?;
    args.overrides.check()?;
    if !(args.max_edge.is_finite() && args.max_edge > 0.0) {
        return Err(CliError(format!(
            "--max-edge must be positive and finite, got {}",
            args.max_edge
        )));
    }
    let scene = load_gpu_scene(
        args.scene.as_ref(),
        args.technique.to_technique(),
        args.msaa,
    )?;
    let backend = args.backend.to_backend()?;
    let ctx = GpuContext::new(&ContextOptions {
        backend,
        ..ContextOptions::default()
    })
    .map_err(|e| CliError(e.to_string()))?;
    let options = RenderOptions {
        technique: args.technique.to_technique(),
        width: args.overrides.width,
        height: args.overrides.height,
        max_bounces: args.overrides.max_bounces,
        msaa: args.msaa,
        clip: match args.clip {
            ClipArg::Oblique => ClipMethod::ObliqueNearPlane,
            ClipArg::ClipDistances => ClipMethod::ClipDistances,
        },
        cull: !args.no_cull,
        scissor: !args.no_scissor,
        occlusion: !args.no_occlusion,
        // One frame: nothing earlier to learn from.
        occlusion_queries: false,
        profile: args.profile,
        overlay: match args.overlay {
            OverlayArg::None => Overlay::None,
            OverlayArg::Depth => Overlay::Depth,
        },
    };
    let curved = CurvedOptions {
        max_edge: args.max_edge,
        method: match args.curved {
            CurvedArg::Auto => CurvedMethod::Auto,
            CurvedArg::VirtualVertex => CurvedMethod::VirtualVertex,
            CurvedArg::RayCast => CurvedMethod::RayCast,
        },
        ..CurvedOptions::default()
    };
    let mut renderer = Renderer::new(&ctx).map_err(|e| CliError(e.to_string()))?;
    if let Some(ipd) = args.stereo {
        if args.profile {
            return Err(CliError(
                "--profile times mono frames: leave out --stereo to time one".into(),
            ));
        }
        let out = render_scene_stereo(&mut renderer, &scene, ipd, &options, &curved)
            .map_err(|e| CliError(e.to_string()))?;
        write_image(&args.output, &out.image)?;
        let [left, right] = &out.report.eyes;
        report_written(
            quiet,
            &args.output,
            &format!(
                "{}x{}, two eyes {ipd} apart: {} passes planned, {} drawn in the left eye, {} in \
                 the right",
                out.image.width(),
                out.image.height(),
                out.report.plan.passes().len(),
                left.passes,
                right.passes
            ),
        );
        return Ok(());
    }
    let out = render_scene_curved(&mut renderer, &scene, &options, &curved)
        .map_err(|e| CliError(e.to_string()))?;
    // The renderer plans with the default budgets; say so when the pass
    // budget, the one budget that can drop visible reflections, did.
    let plan_options = speculum_scene::PlanOptions {
        max_bounces: args.overrides.max_bounces,
        ..speculum_scene::PlanOptions::default()
    };
    if let Ok(plan) = scene.plan(&plan_options) {
        let dropped = plan.pruned().budget;
        if dropped > 0 {
            eprintln!(
                "warning: the pass budget ({} passes) left out {dropped} candidate reflection \
                 passes; deep reflections may show black (see `speculum plan` for the tree)",
                plan_options.budgets.max_passes
            );
        }
    }
    let image = &out.image;
    write_image(&args.output, image)?;
    let passes = if out.passes == 1 { "pass" } else { "passes" };
    report_written(
        quiet,
        &args.output,
        &format!(
            "{}x{}, {} {passes}",
            image.width(),
            image.height(),
            out.passes
        ),
    );
    if args.profile {
        if out.timings.is_empty() {
            eprintln!("warning: no GPU timings: the adapter has no timestamp queries");
        } else {
            println!("{:<40} {:>12}", "pass", "GPU time");
            let mut total = 0.0f64;
            for t in &out.timings {
                total += t.nanoseconds;
                println!("{:<40} {:>9.3} ms", t.label, t.nanoseconds / 1e6);
            }
            println!("{:<40} {:>9.3} ms", "total", total / 1e6);
        }
    }
    Ok(())
}
