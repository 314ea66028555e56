//! `speculum plan --stereo IPD`: the scene's camera as a headset's pair
//! (`SceneCamera::stereo_pair`: its eye and target moved by -r IPD/2 and
//! +r IPD/2, as `speculum render --stereo` draws them), planned as one tree with the mono plan's
//! world and budgets, printed as a tree with both eyes' pixels or as the
//! stereo JSON object (docs/planner.md, "speculum plan --stereo").

use std::fmt::Write as _;

use serde_json::{Value, json};
use speculum::plan::{self, Eye, EyeView, PlanError, StereoPass, StereoPlan, World};
use speculum_scene::{PlanOptions, Scene};

use super::format::{
    self, EyeFields, mirror_legend, object, path_fields, path_label, portal_legend, vec3,
};
use crate::command_prelude::*;

/// Plans the pair and prints it.
pub(crate) fn run(
    scene: &Scene,
    options: &PlanOptions,
    ipd: f32,
    json: bool,
    depth: DepthRangeArg,
) -> Result<(), CliError> {
    let plan = plan_pair(scene, options, ipd)?;
    if json {
        let text = serde_json::to_string_pretty(&stereo_json(&plan, ipd, depth))
            .map_err(|e| CliError(format!("cannot format the plan: {e}")))?;
        println!("{text}");
    } else {
        print!("{}", stereo_tree(&plan, ipd, depth, scene));
    }
    Ok(())
}

/// The plan of the scene's camera as a headset pair `ipd` apart, with the
/// mirrors, portals, occluders, bounces and budgets `Scene::plan` gives
/// the mono camera: the same world, planned for `&[left, right]`.
fn plan_pair(scene: &Scene, options: &PlanOptions, ipd: f32) -> Result<StereoPlan, CliError> {
    let no_pair = || {
        CliError(format!(
            "--stereo {ipd}: the scene's camera gives no pair of eyes that far apart"
        ))
    };
    // Each eye is the scene's camera with its eye and target moved, as
    // `speculum render --stereo` draws it.
    let eye_camera = |camera: speculum_scene::SceneCamera| {
        let mut moved = scene.clone();
        moved.camera = camera;
        moved
            .plan_camera(options.depth_range, options.infinite_far)
            .ok_or(PlanError::InvalidCamera)
    };
    let [left, right] = scene.camera.stereo_pair(ipd).ok_or_else(no_pair)?;
    let pair = [eye_camera(left)?, eye_camera(right)?];
    let bounces = options.max_bounces.unwrap_or(scene.max_bounces) as usize;
    let occluders = if options.occlusion {
        scene.plan_occluders()
    } else {
        Vec::new()
    };
    let world = World {
        mirrors: &scene.plan_mirrors(),
        portals: &scene.plan_portals(),
        occluders: &occluders,
    };
    Ok(plan::build_world(&pair, &world, bounces, &options.budgets)?)
}

fn eye_fields(e: &EyeView) -> EyeFields<'_> {
    EyeFields {
        eye: e.eye,
        view: &e.view,
        projection: &e.projection,
        scissor: &e.scissor,
        pixels: e.pixels,
        region: &e.region,
    }
}

/// One eye's share as the mono JSON names a pass's eye fields; `null`
/// where that eye sees nothing of the pass.
fn eye_json(share: Option<&EyeView>) -> Value {
    share.map_or(Value::Null, |e| {
        let (matrices, pixels) = eye_fields(e).json();
        object(matrices.into_iter().chain(pixels))
    })
}

fn pass_json(p: &StereoPass) -> Value {
    let c = &p.common;
    let mut fields = vec![("id", json!(c.id)), ("parent", json!(c.parent))];
    fields.extend(path_fields(&c.path, &c.mirror_path));
    fields.push(("flips_winding", json!(c.flips_winding)));
    fields.push(("stencil_ref", json!(c.stencil_ref)));
    fields.push(("weight", vec3(c.weight)));
    fields.push((
        "eyes",
        Value::Array(Eye::BOTH.iter().map(|&e| eye_json(p.eye(e))).collect()),
    ));
    object(fields)
}

/// The `plan --stereo IPD --json` object: the mono object's keys, `ipd`,
/// each pass's eye fields under `eyes` ([left, right]), and the ideal
/// cost ratio.
fn stereo_json(plan: &StereoPlan, ipd: f32, depth: DepthRangeArg) -> Value {
    let viewport = plan.cameras()[Eye::Left].viewport;
    json!({
        "depth_range": depth.name(),
        "viewport": [viewport.x, viewport.y],
        "stereo": { "ipd": format::num(ipd), "eyes": ["left", "right"] },
        "stencil_bits": plan.stencil_bits(),
        "passes": plan.passes().iter().map(pass_json).collect::<Vec<_>>(),
        "pruned": format::pruned(&plan.pruned()),
        "ideal_cost_ratio": plan.ideal_cost_ratio(),
    })
}

/// One eye's part of a tree line: `left 120x80 at (3, 4) 9000 px`, or
/// `left -`.
fn eye_text(name: &str, share: Option<&EyeView>) -> String {
    share.map_or_else(
        || format!("{name} -"),
        |e| {
            format!(
                "{name} {}x{} at ({}, {}) {} px",
                e.scissor.width, e.scissor.height, e.scissor.x, e.scissor.y, e.pixels
            )
        },
    )
}

/// The readable shared tree.
fn stereo_tree(plan: &StereoPlan, ipd: f32, depth: DepthRangeArg, scene: &Scene) -> String {
    let viewport = plan.cameras()[Eye::Left].viewport;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} passes for two eyes {ipd} m apart, deepest {}, {} stencil bits, {}x{} pixels per eye, depth range {}",
        plan.passes().len(),
        plan.max_depth(),
        plan.stencil_bits(),
        viewport.x,
        viewport.y,
        depth.name()
    );
    let paths = || plan.passes().iter().map(|p| p.common.path.as_slice());
    if let Some(legend) = mirror_legend(paths()) {
        let _ = writeln!(out, "{legend}");
    }
    if let Some(legend) = portal_legend(paths(), scene) {
        let _ = writeln!(out, "{legend}");
    }
    let _ = writeln!(
        out,
        "each pass: scissor WxH at (x, y) and pixel centres per eye, `-` where that eye sees nothing of it"
    );
    for p in plan.passes() {
        let c = &p.common;
        let _ = writeln!(
            out,
            "{indent}#{id} {label}  stencil {}  weight ({:.3}, {:.3}, {:.3})  {}  {}{}",
            c.stencil_ref,
            c.weight.x,
            c.weight.y,
            c.weight.z,
            eye_text("left", p.eye(Eye::Left)),
            eye_text("right", p.eye(Eye::Right)),
            if c.flips_winding {
                "  flipped winding"
            } else {
                ""
            },
            indent = "  ".repeat(c.depth()),
            id = c.id,
            label = path_label(scene, &c.path),
        );
    }
    let _ = writeln!(out, "{}", format::pruned_line(&plan.pruned()));
    let _ = writeln!(
        out,
        "ideal cost ratio {:.3} (1 + both eyes' reflected pixel centres / both viewports' pixels)",
        plan.ideal_cost_ratio()
    );
    out
}
