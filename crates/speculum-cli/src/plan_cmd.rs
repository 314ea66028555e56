//! `speculum plan`: the reflection passes as a tree, or as the JSON object
//! of DESIGN.md; with `--stereo IPD`, the shared tree of a headset's two
//! eyes (`stereo`).

mod format;
mod stereo;

use std::fmt::Write as _;
use std::path::PathBuf;

use serde_json::{Value, json};
use speculum::plan::{Budgets, Plan};
use speculum_scene::PlanOptions;
use speculum_scene::Scene;

use crate::command_prelude::*;
use format::{EyeFields, mirror_legend, object, path_fields, path_label, portal_legend, vec3};

/// Arguments of `speculum plan`.
#[derive(Args)]
pub(crate) struct PlanArgs {
    /// Scene file (JSON); the built-in demo scene without one.
    scene: Option<PathBuf>,
    /// Print one JSON object instead of the tree.
    #[arg(long)]
    json: bool,
    /// Depth convention of the projection matrices.
    #[arg(long, value_enum, default_value = "zero-to-one")]
    depth_range: DepthRangeArg,
    /// Put the far plane at infinity.
    #[arg(long)]
    infinite_far: bool,
    /// Override the scene's max_bounces.
    #[arg(long)]
    max_bounces: Option<u32>,
    /// The most passes, the camera's own included.
    #[arg(long, default_value_t = Budgets::default().max_passes)]
    max_passes: usize,
    /// The fewest pixel centres a pass must cover.
    #[arg(long, default_value_t = Budgets::default().min_pixels)]
    min_pixels: u64,
    /// Keep the passes the scene's boxes and spheres hide (no occlusion pruning).
    #[arg(long)]
    no_occlusion: bool,
    /// Plan a headset's two eyes, IPD metres apart along the camera's right
    /// vector, as one tree: each pass with both eyes' pixels and scissors.
    #[arg(
        long,
        value_name = "IPD",
        allow_negative_numbers = true,
        value_parser = parse_ipd,
        long_help = "Plan a headset's two eyes as one tree: the left eye at eye - r IPD/2 \
looking at target - r IPD/2, the right at +, r the camera's right vector, IPD in metres \
(a finite number, 0 or more). Each pass shows both eyes' pixels and scissor rectangles \
(`-` where an eye sees nothing of it); with --json, each pass has `eyes`: [left, right], \
each eye's eye, view, projection, scissor, pixels and region as the mono JSON names them, \
or null (docs/planner.md, \"speculum plan --stereo\")."
    )]
    stereo: Option<f32>,
}

pub(crate) fn run(args: &PlanArgs) -> Result<(), CliError> {
    if args.max_passes == 0 {
        return Err(CliError("--max-passes must be at least 1".into()));
    }
    check_overrides(args.max_bounces, [None, None])?;
    let scene = load_scene(args.scene.as_ref())?;
    let options = PlanOptions {
        depth_range: args.depth_range.to_core(),
        infinite_far: args.infinite_far,
        max_bounces: args.max_bounces,
        budgets: Budgets {
            max_passes: args.max_passes,
            min_pixels: args.min_pixels,
            ..Budgets::default()
        },
        occlusion: !args.no_occlusion,
    };
    if let Some(ipd) = args.stereo {
        return stereo::run(&scene, &options, ipd, args.json, args.depth_range);
    }
    let plan = scene.plan(&options)?;
    if args.json {
        let text = serde_json::to_string_pretty(&plan_json(&plan, args.depth_range))
            .map_err(|e| CliError(format!("cannot format the plan: {e}")))?;
        println!("{text}");
    } else {
        print!("{}", plan_tree(&plan, args.depth_range, &scene));
    }
    Ok(())
}

/// The `plan --json` object of DESIGN.md.
pub(crate) fn plan_json(plan: &Plan, depth: DepthRangeArg) -> Value {
    let camera = plan.camera();
    let passes: Vec<Value> = plan
        .passes()
        .iter()
        .map(|p| {
            let (matrices, pixels) = EyeFields {
                eye: p.eye,
                view: &p.view,
                projection: &p.projection,
                scissor: &p.scissor,
                pixels: p.pixels,
                region: &p.region,
            }
            .json();
            let mut fields = vec![("id", json!(p.id)), ("parent", json!(p.parent))];
            fields.extend(path_fields(&p.path, &p.mirror_path));
            fields.extend(matrices);
            fields.push(("flips_winding", json!(p.flips_winding)));
            fields.extend(pixels);
            fields.push(("stencil_ref", json!(p.stencil_ref)));
            fields.push(("weight", vec3(p.weight)));
            object(fields)
        })
        .collect();
    json!({
        "depth_range": depth.name(),
        "viewport": [camera.viewport.x, camera.viewport.y],
        "stencil_bits": plan.stencil_bits(),
        "passes": passes,
        "pruned": format::pruned(&plan.pruned()),
    })
}

/// The readable tree.
fn plan_tree(plan: &Plan, depth: DepthRangeArg, scene: &Scene) -> String {
    let camera = plan.camera();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} passes, deepest {}, {} stencil bits, {}x{} pixels, depth range {}",
        plan.passes().len(),
        plan.max_depth(),
        plan.stencil_bits(),
        camera.viewport.x,
        camera.viewport.y,
        depth.name()
    );
    let paths = || plan.passes().iter().map(|p| p.path.as_slice());
    if let Some(legend) = mirror_legend(paths()) {
        let _ = writeln!(out, "{legend}");
    }
    if let Some(legend) = portal_legend(paths(), scene) {
        let _ = writeln!(out, "{legend}");
    }
    for p in plan.passes() {
        let indent = "  ".repeat(p.depth());
        let label = path_label(scene, &p.path);
        let _ = writeln!(
            out,
            "{indent}#{id} {label}  eye ({:.2}, {:.2}, {:.2})  scissor {}x{} at ({}, {})  {} px  stencil {}  weight ({:.3}, {:.3}, {:.3}){}",
            p.eye.x,
            p.eye.y,
            p.eye.z,
            p.scissor.width,
            p.scissor.height,
            p.scissor.x,
            p.scissor.y,
            p.pixels,
            p.stencil_ref,
            p.weight.x,
            p.weight.y,
            p.weight.z,
            if p.flips_winding {
                "  flipped winding"
            } else {
                ""
            },
            id = p.id,
        );
    }
    let _ = writeln!(out, "{}", format::pruned_line(&plan.pruned()));
    out
}
