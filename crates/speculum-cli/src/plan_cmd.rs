//! `speculum plan`: the reflection passes as a tree, or as the JSON object
//! of DESIGN.md.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde_json::{Value, json};
use speculum::glam::{Mat4, Vec3};
use speculum::plan::{Budgets, Plan, Surface};
use speculum_scene::PlanOptions;
use speculum_scene::Scene;

use crate::command_prelude::*;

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

/// Mirror `i` as the diagrams name it: A, B, ..., Z, AA, AB, ...
pub(crate) fn mirror_name(mut i: usize) -> String {
    let mut name = String::new();
    loop {
        name.insert(0, (b'A' + (i % 26) as u8) as char);
        if i < 26 {
            return name;
        }
        i = i / 26 - 1;
    }
}

/// What the letters of the tree stand for, once: `mirrors: A = mirrors[0],
/// B = mirrors[1]` for the mirrors the passes use (the first few when
/// there are many); `None` when the plan has no reflection.
fn mirror_legend(plan: &Plan) -> Option<String> {
    const SHOWN: usize = 6;
    let used: std::collections::BTreeSet<usize> = plan
        .passes()
        .iter()
        .flat_map(|p| p.mirror_path.iter().copied())
        .collect();
    if used.is_empty() {
        return None;
    }
    let names: Vec<String> = used
        .iter()
        .take(SHOWN)
        .map(|&m| format!("{} = mirrors[{m}]", mirror_name(m)))
        .collect();
    let more = if used.len() > SHOWN {
        format!(
            ", ... ({} mirrors; A to Z, then AA, AB, ... by position in the scene's `mirrors`)",
            used.len()
        )
    } else {
        String::new()
    };
    Some(format!("mirrors: {}{more}", names.join(", ")))
}

/// A portal step as the tree names it: its id in brackets, `[blue]`.
fn portal_name(scene: &Scene, i: usize) -> String {
    scene
        .portals
        .get(i)
        .map_or_else(|| format!("[portals[{i}]]"), |p| format!("[{}]", p.id))
}

/// What the bracketed names of the tree stand for: `portals: [blue] =
/// portals[0] (out of [orange])` for the portals the passes enter; `None`
/// when no pass goes through a portal.
fn portal_legend(plan: &Plan, scene: &Scene) -> Option<String> {
    let used: std::collections::BTreeSet<usize> = plan
        .passes()
        .iter()
        .flat_map(|p| p.path.iter().filter_map(|s| s.portal()))
        .collect();
    if used.is_empty() {
        return None;
    }
    let names: Vec<String> = used
        .iter()
        .map(|&i| {
            let out = scene.portals.get(i).map_or(i, |p| p.to);
            format!(
                "{} = portals[{i}] (out of {})",
                portal_name(scene, i),
                portal_name(scene, out)
            )
        })
        .collect();
    Some(format!("portals: {}", names.join(", ")))
}

/// A pass's step as the tree names it.
fn step_name(scene: &Scene, step: Surface) -> String {
    match step {
        Surface::Mirror(m) => mirror_name(m),
        Surface::Portal(i) => portal_name(scene, i),
    }
}

/// An `f32` as the shortest decimal that reads back as the same `f32`
/// (`1.6`, not `1.6000001430511475`).
fn num(x: f32) -> Value {
    x.to_string()
        .parse::<f64>()
        .ok()
        .and_then(serde_json::Number::from_f64)
        .map_or(Value::Null, Value::Number)
}

fn vec3(v: Vec3) -> Value {
    Value::Array(v.to_array().into_iter().map(num).collect())
}

fn mat4(m: &Mat4) -> Value {
    Value::Array(m.to_cols_array().into_iter().map(num).collect())
}

/// The `plan --json` object of DESIGN.md.
pub(crate) fn plan_json(plan: &Plan, depth: DepthRangeArg) -> Value {
    let camera = plan.camera();
    let passes: Vec<Value> = plan
        .passes()
        .iter()
        .map(|p| {
            let mut pass = json!({
                "id": p.id,
                "parent": p.parent,
                "path": p.path.iter().map(ToString::to_string).collect::<Vec<_>>(),
                "mirror_path": p.mirror_path,
                "eye": vec3(p.eye),
                "view": mat4(&p.view),
                "projection": mat4(&p.projection),
                "flips_winding": p.flips_winding,
                "scissor": {
                    "x": p.scissor.x, "y": p.scissor.y,
                    "width": p.scissor.width, "height": p.scissor.height
                },
                "stencil_ref": p.stencil_ref,
                "weight": vec3(p.weight),
            });
            // `mirror_path` only where the path is all mirrors, so that a
            // mirror-only reader never mistakes a portal pass for a
            // reflection.
            if p.path.len() != p.mirror_path.len()
                && let Some(fields) = pass.as_object_mut()
            {
                fields.remove("mirror_path");
            }
            pass
        })
        .collect();
    let pruned = plan.pruned();
    json!({
        "depth_range": depth.name(),
        "viewport": [camera.viewport.x, camera.viewport.y],
        "stencil_bits": plan.stencil_bits(),
        "passes": passes,
        "pruned": {
            "back_facing": pruned.back_facing,
            "outside_parent": pruned.outside_parent,
            "too_small": pruned.too_small,
            "too_dim": pruned.too_dim,
            "budget": pruned.budget,
            "occluded": pruned.occluded,
        },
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
    if let Some(legend) = mirror_legend(plan) {
        let _ = writeln!(out, "{legend}");
    }
    if let Some(legend) = portal_legend(plan, scene) {
        let _ = writeln!(out, "{legend}");
    }
    for p in plan.passes() {
        let indent = "  ".repeat(p.depth());
        let label = if p.path.is_empty() {
            "camera".to_string()
        } else {
            p.path
                .iter()
                .map(|&s| step_name(scene, s))
                .collect::<Vec<_>>()
                .join(" > ")
        };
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
    let pr = plan.pruned();
    let _ = writeln!(
        out,
        "pruned: {} back-facing, {} outside parent, {} too small, {} too dim, {} over budget, {} occluded",
        pr.back_facing, pr.outside_parent, pr.too_small, pr.too_dim, pr.budget, pr.occluded
    );
    out
}
