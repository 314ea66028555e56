//! What the mono and the stereo plan print alike: the names of the tree
//! (mirror letters, portal ids, their legends) and the JSON forms of
//! numbers, vectors, matrices, scissors, regions and pruning counts.

use std::collections::BTreeSet;

use serde_json::{Value, json};
use speculum::ScissorRect;
use speculum::glam::{Mat4, Vec2, Vec3};
use speculum::plan::{Pruned, Surface};
use speculum_scene::Scene;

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
/// B = mirrors[1]` for the mirrors the passes' paths use (the first few
/// when there are many); `None` when no path has a mirror.
pub(crate) fn mirror_legend<'a>(paths: impl Iterator<Item = &'a [Surface]>) -> Option<String> {
    const SHOWN: usize = 6;
    let used: BTreeSet<usize> = paths
        .flat_map(|p| p.iter().filter_map(|s| s.mirror()))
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
/// portals[0] (out of [orange])` for the portals the paths enter; `None`
/// when no path goes through a portal.
pub(crate) fn portal_legend<'a>(
    paths: impl Iterator<Item = &'a [Surface]>,
    scene: &Scene,
) -> Option<String> {
    let used: BTreeSet<usize> = paths
        .flat_map(|p| p.iter().filter_map(|s| s.portal()))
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

/// A pass's path as the tree names it: `camera`, or `A > [blue] > B`.
pub(crate) fn path_label(scene: &Scene, path: &[Surface]) -> String {
    if path.is_empty() {
        return "camera".to_string();
    }
    path.iter()
        .map(|&s| match s {
            Surface::Mirror(m) => mirror_name(m),
            Surface::Portal(i) => portal_name(scene, i),
        })
        .collect::<Vec<_>>()
        .join(" > ")
}

/// The tree's last line.
pub(crate) fn pruned_line(pr: &Pruned) -> String {
    format!(
        "pruned: {} back-facing, {} outside parent, {} too small, {} too dim, {} over budget, {} occluded",
        pr.back_facing, pr.outside_parent, pr.too_small, pr.too_dim, pr.budget, pr.occluded
    )
}

/// An `f32` as the shortest decimal that reads back as the same `f32`
/// (`1.6`, not `1.6000001430511475`).
pub(crate) fn num(x: f32) -> Value {
    x.to_string()
        .parse::<f64>()
        .ok()
        .and_then(serde_json::Number::from_f64)
        .map_or(Value::Null, Value::Number)
}

pub(crate) fn vec3(v: Vec3) -> Value {
    Value::Array(v.to_array().into_iter().map(num).collect())
}

pub(crate) fn mat4(m: &Mat4) -> Value {
    Value::Array(m.to_cols_array().into_iter().map(num).collect())
}

pub(crate) fn scissor(s: &ScissorRect) -> Value {
    json!({ "x": s.x, "y": s.y, "width": s.width, "height": s.height })
}

/// A region: its corners in pixels, `[[x, y], ...]`.
pub(crate) fn region(points: &[Vec2]) -> Value {
    Value::Array(
        points
            .iter()
            .map(|p| Value::Array(vec![num(p.x), num(p.y)]))
            .collect(),
    )
}

/// The `"path"` and (for an all-mirror path) `"mirror_path"` of a pass.
/// `mirror_path` only where the path is all mirrors, so that a
/// mirror-only reader never mistakes a portal pass for a reflection.
pub(crate) fn path_fields(path: &[Surface], mirror_path: &[usize]) -> Fields {
    let mut fields = vec![(
        "path",
        json!(path.iter().map(ToString::to_string).collect::<Vec<_>>()),
    )];
    if path.len() == mirror_path.len() {
        fields.push(("mirror_path", json!(mirror_path)));
    }
    fields
}

pub(crate) fn pruned(pr: &Pruned) -> Value {
    json!({
        "back_facing": pr.back_facing,
        "outside_parent": pr.outside_parent,
        "too_small": pr.too_small,
        "too_dim": pr.too_dim,
        "budget": pr.budget,
        "occluded": pr.occluded,
    })
}

/// Named JSON fields, in order.
pub(crate) type Fields = Vec<(&'static str, Value)>;

/// One eye's fields of a pass, in the order the mono JSON has them:
/// `eye`, `view`, `projection`, then `scissor`, `pixels`, `region`.
pub(crate) struct EyeFields<'a> {
    pub(crate) eye: Vec3,
    pub(crate) view: &'a Mat4,
    pub(crate) projection: &'a Mat4,
    pub(crate) scissor: &'a ScissorRect,
    pub(crate) pixels: u64,
    pub(crate) region: &'a [Vec2],
}

impl EyeFields<'_> {
    /// The matrices (`eye`, `view`, `projection`) and the pixels
    /// (`scissor`, `pixels`, `region`), apart: the mono JSON puts
    /// `flips_winding` between them.
    pub(crate) fn json(&self) -> (Fields, Fields) {
        (
            vec![
                ("eye", vec3(self.eye)),
                ("view", mat4(self.view)),
                ("projection", mat4(self.projection)),
            ],
            vec![
                ("scissor", scissor(self.scissor)),
                ("pixels", json!(self.pixels)),
                ("region", region(self.region)),
            ],
        )
    }
}

/// A JSON object from fields in order.
pub(crate) fn object(fields: impl IntoIterator<Item = (&'static str, Value)>) -> Value {
    Value::Object(
        fields
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
    )
}
