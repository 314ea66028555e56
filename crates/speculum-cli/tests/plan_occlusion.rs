//! `speculum plan` and occlusion: the `pruned.occluded` count of the JSON
//! object (after the other keys) and of the tree's `pruned:` line.

mod common;

use common::*;

use speculum_test_kit::repo;

/// The eye at (0, 1, 4) looking down -z with a 90-degree square view; the
/// mirror on z = -4 (x in [-1, 1], y in [0, 2]) facing it covers the pixel
/// centres 44.5 .. 55.5 of 100 x 100 (px = 50 + 50 x / (4 - z)). A wall at
/// z in [-0.1, 0], in two halves x in [-3, 0] and [0, 3], y in [-2, 4],
/// projects to px, py in [12.5, 87.5] on its front face: it hides the
/// mirror, so the plan is the camera alone and one candidate is occluded.
const WALLED: &str = r#"{
 "camera": {"eye": [0, 1, 4], "target": [0, 1, 0], "up": [0, 1, 0], "fov_y_deg": 90,
            "near": 0.1, "far": 100, "width": 100, "height": 100},
 "background": [0, 0, 0], "max_bounces": 1,
 "objects": [
  {"kind": "box", "center": [-1.5, 1, -0.05], "half_extents": [1.5, 3, 0.05], "color": [1, 1, 1]},
  {"kind": "box", "center": [1.5, 1, -0.05], "half_extents": [1.5, 3, 0.05], "color": [1, 1, 1]}],
 "mirrors": [{"center": [0, 1, -4], "normal": [0, 0, 1], "up": [0, 1, 0],
              "half_size": [1, 1], "reflectance": [0.9, 0.9, 0.9]}]
}"#;

#[test]
fn plan_counts_the_passes_a_wall_hides() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("walled.json");
    std::fs::write(&scene, WALLED).unwrap();
    let scene = scene.display().to_string();
    let v: serde_json::Value =
        serde_json::from_str(&stdout(&speculum(&["plan", &scene, "--json"]))).unwrap();
    let keys: Vec<&str> = v["pruned"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        keys,
        [
            "back_facing",
            "outside_parent",
            "too_small",
            "too_dim",
            "budget",
            "occluded"
        ]
    );
    assert_eq!(v["pruned"]["occluded"], 1);
    assert_eq!(v["passes"].as_array().unwrap().len(), 1);
    let text = stdout(&speculum(&["plan", &scene]));
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("pruned:"), "{text}");
    assert!(last.ends_with(", 1 occluded"), "{last}");
}

#[test]
fn plan_reports_occluded_passes_in_the_house() {
    let house = repo("scenes/house.json").display().to_string();
    let v: serde_json::Value =
        serde_json::from_str(&stdout(&speculum(&["plan", &house, "--json"]))).unwrap();
    let occluded = v["pruned"]["occluded"].as_u64().unwrap();
    assert!(occluded > 0, "{}", v["pruned"]);
    let text = stdout(&speculum(&["plan", &house]));
    assert!(
        text.trim_end().ends_with(&format!(", {occluded} occluded")),
        "{text}"
    );
}
