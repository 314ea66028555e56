//! Rough mirrors in diagrams: each mark carries its roughness, and a rough
//! mirror is drawn as the same mirror with a zigzag along its outline and
//! its roughness after its name. Checked against the same scene made sharp
//! (every roughness 0): the pictures differ, and only along the rough
//! mirrors' edges, at their names and in the legend.

use speculum_preview::glam::Vec2;
use speculum_preview::{Diagram, DiagramOptions};
use speculum_scene::{PlanOptions, Scene};

fn glossy() -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/glossy.json");
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn diagram(scene: &Scene) -> Diagram {
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    Diagram::build(scene, &plan, &DiagramOptions::default()).unwrap()
}

/// The distance from `p` to the segment `a -> b`.
fn to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    p.distance(a.lerp(b, t))
}

#[test]
fn rough_mirrors_are_marked_along_their_edges_and_named() {
    let rough = glossy();
    let mut sharp = rough.clone();
    for m in &mut sharp.mirrors {
        m.roughness = 0.0;
    }
    let (dr, ds) = (diagram(&rough), diagram(&sharp));
    let roughness: Vec<f32> = dr.mirrors.iter().map(|m| m.roughness).collect();
    assert_eq!(roughness, [0.2, 0.05]);
    assert!(ds.mirrors.iter().all(|m| m.roughness == 0.0));
    // Everything but the marks is laid out the same.
    assert_eq!(dr.page, ds.page);
    let (pr, ps) = (dr.draw().unwrap(), ds.draw().unwrap());
    let width = pr.width();
    let legend_x = width as f32 - (width as f32 * 0.3).clamp(0.0, 250.0).floor();
    // The page edges of every mirror (an outline seen from above), and the
    // pixels where its name may grow by " rough 0.05" (13 px text, 100 px
    // either side of its centre, 30 px above and below).
    let edges: Vec<[Vec2; 2]> = dr
        .mirrors
        .iter()
        .flat_map(|m| {
            let pts: Vec<Vec2> = m.outline.iter().map(|g| dr.page.to_page(*g)).collect();
            (0..pts.len()).map(move |i| [pts[i], pts[(i + 1) % pts.len()]])
        })
        .collect();
    let names: Vec<Vec2> = dr
        .mirrors
        .iter()
        .map(|m| dr.page.to_page(m.center))
        .collect();
    let (mut along, mut named, mut legend) = (0, 0, 0);
    for y in 0..pr.height() {
        for x in 0..width {
            if pr.pixel(x, y) == ps.pixel(x, y) {
                continue;
            }
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            if p.x >= legend_x {
                legend += 1;
            } else if edges
                .iter()
                .any(|[a, b]| to_segment(p, *a, *b) <= 1.5 + 6.0 * 0.2 + 1.5)
            {
                along += 1;
            } else if names
                .iter()
                .any(|c| (p.x - c.x).abs() <= 100.0 && (p.y - c.y).abs() <= 30.0)
            {
                named += 1;
            } else {
                panic!("pixel ({x}, {y}) changed away from the rough mirrors");
            }
        }
    }
    eprintln!("changed: {along} along the edges, {named} at the names, {legend} in the legend");
    assert!(along > 200, "{along} pixels along the edges");
    assert!(named > 50, "{named} pixels at the names");
    assert!(legend > 50, "{legend} pixels in the legend");
}
