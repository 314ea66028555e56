//! Occlusion pruning never loses a visible pixel (DESIGN.md, "Occlusion";
//! `docs/planner.md`): on random buildings, no pixel whose traced mirror
//! path goes through a pass that occlusion pruned, ever.
//!
//! Each scene is planned twice with budgets that prune nothing but empty
//! regions: without occluders (plan A) and with the scene's boxes and
//! spheres as occluders (plan B). A pass of A missing from B was pruned as
//! occluded, or lies below one that was. Every pixel centre is traced (no
//! edge margin: pruning a visible pass would lose whole pixels, not
//! edges), and every prefix of its mirror path that is a pass of A must be
//! a pass of B.
//!
//! The catch fraction: of the passes of A that no traced pixel reaches
//! (truly invisible at pixel centres), the share that B does not have.
//! The rest are hidden by what the test does not use (mirrors seen from
//! behind, objects that hide only part of a window and the rest of it by
//! another mirror's back, ...) or lie within the margins of a seam.
//!
//! The buildings (seeded, so failures reproduce): a grid of 2 x 2 to 3 x 3
//! rooms with walls of boxes, doorways with lintels between most rooms, a
//! floor and often a ceiling; one to three wall mirrors per room on the
//! inner faces, sometimes a floor mirror; boxes and balls on the floors;
//! the camera anywhere in a room, now and then outside the building.

use std::collections::HashSet;
use std::time::Instant;

use speculum::plan::{Budgets, Plan};
use speculum_scene::{PlanOptions, Scene, Tracer};
use speculum_tests::Rng;
use speculum_tests::building::random_building;

fn lenient(occlusion: bool) -> PlanOptions {
    PlanOptions {
        budgets: Budgets {
            max_passes: 50_000,
            min_pixels: 1,
            min_weight: 0.0,
            stencil_bits: 16,
        },
        occlusion,
        ..PlanOptions::default()
    }
}

fn paths(plan: &Plan) -> HashSet<Vec<usize>> {
    plan.passes()
        .iter()
        .map(|p| p.mirror_path.clone())
        .collect()
}

#[derive(Default)]
struct Tally {
    scenes: usize,
    passes_open: usize,
    passes_occluded: usize,
    pruned_occluded: usize,
    invisible: usize,
    caught: usize,
    reflected_pixels: usize,
    deep_pixels: usize,
    /// Passes of A missing from B at depth 2 or more: hidden in a reflection.
    pruned_deep: usize,
    skipped: usize,
}

/// Checks one scene; returns a message for the first lost pixel.
fn check(scene: &Scene, seed: u64, tally: &mut Tally) -> Result<(), String> {
    let open = scene.plan(&lenient(false)).map_err(|e| e.to_string())?;
    if open.pruned().budget > 0 {
        // Too many passes to compare: plan B would fill the budget with
        // passes A dropped.
        tally.skipped += 1;
        return Ok(());
    }
    let occluded = scene.plan(&lenient(true)).map_err(|e| e.to_string())?;
    let (a, b) = (paths(&open), paths(&occluded));
    assert!(b.is_subset(&a), "seed {seed}: plan B has a pass A lacks");
    let tracer = Tracer::new(scene);
    let mut reached: HashSet<Vec<usize>> = HashSet::new();
    for py in 0..scene.camera.height {
        for px in 0..scene.camera.width {
            let path = tracer.trace_pixel(px, py).mirror_path;
            tally.reflected_pixels += !path.is_empty() as usize;
            tally.deep_pixels += (path.len() >= 2) as usize;
            for k in 1..=path.len() {
                let prefix = &path[..k];
                if a.contains(prefix) && !b.contains(prefix) {
                    return Err(format!(
                        "seed {seed}: pixel ({px}, {py}) reflects along {path:?}, \
                         through {prefix:?}, which occlusion pruned"
                    ));
                }
                reached.insert(prefix.to_vec());
            }
        }
    }
    tally.scenes += 1;
    tally.passes_open += a.len();
    tally.passes_occluded += b.len();
    tally.pruned_occluded += occluded.pruned().occluded;
    tally.pruned_deep += a.iter().filter(|p| p.len() >= 2 && !b.contains(*p)).count();
    for p in a.iter().filter(|p| !p.is_empty() && !reached.contains(*p)) {
        tally.invisible += 1;
        tally.caught += !b.contains(p) as usize;
    }
    Ok(())
}

/// `name` from the environment, or `default`.
fn env_or(name: &str, default: u32) -> u32 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// 1000 buildings of 96 x 72 pixels; `SPECULUM_BUILDINGS` and
/// `SPECULUM_BUILDING_WIDTH` ask for more (a longer soak).
#[test]
fn occlusion_never_prunes_a_visible_pass() {
    let start = Instant::now();
    let count = env_or("SPECULUM_BUILDINGS", 1000) as usize;
    let width = env_or("SPECULUM_BUILDING_WIDTH", 96).max(4);
    let mut tally = Tally::default();
    let mut seed = 1u64;
    while tally.scenes < count {
        let mut rng = Rng::new(seed);
        let text = random_building(&mut rng, width).to_string();
        seed += 1;
        // A camera looking at a point next to it (or straight up or down)
        // has no view: such a scene is refused, and skipped.
        let Ok(scene) = Scene::from_json_str(&text, "building.json") else {
            tally.skipped += 1;
            continue;
        };
        if let Err(e) = check(&scene, seed - 1, &mut tally) {
            panic!("{e}");
        }
    }
    assert!(
        tally.skipped < 2 + count / 50,
        "{} scenes skipped",
        tally.skipped
    );
    let fraction = tally.caught as f64 / tally.invisible.max(1) as f64;
    eprintln!(
        "{} buildings ({} skipped) in {:.1} s: {} passes without occluders, {} with ({} \
         candidates pruned as occluded; {} passes 2 or more deep gone); {} reflected pixels, \
         {} 2 or more deep; {} passes no pixel reaches, {} of them pruned: catch fraction {:.3}",
        tally.scenes,
        tally.skipped,
        start.elapsed().as_secs_f64(),
        tally.passes_open,
        tally.passes_occluded,
        tally.pruned_occluded,
        tally.pruned_deep,
        tally.reflected_pixels,
        tally.deep_pixels,
        tally.invisible,
        tally.caught,
        fraction
    );
    // The check must have had something to check: pruning happened, and
    // pixels were seen in mirrors.
    assert!(
        tally.pruned_occluded > count / 10,
        "only {} occluded",
        tally.pruned_occluded
    );
    assert!(
        tally.reflected_pixels > count * 10,
        "only {} reflected pixels",
        tally.reflected_pixels
    );
}

/// `scenes/house.json` (see `scripts/gen_house.py`): mirror `6 i + k` is
/// mirror `k` of south room `S_i` (`k` = 0, 1, 2) or of north room `N_i`
/// (`k` = 3, 4, 5); 24 and up are the corridor's and the floor mirror.
#[test]
fn the_house_loses_no_pixel_and_prunes_what_its_walls_hide() {
    let path = speculum_test_kit::repo("scenes/house.json");
    let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let with = scene.plan(&PlanOptions::default()).expect("plans");
    let without = scene
        .plan(&PlanOptions {
            occlusion: false,
            ..PlanOptions::default()
        })
        .expect("plans");
    eprintln!(
        "house.json, default budgets: {} passes with occluders ({:?}), {} without ({:?})",
        with.passes().len(),
        with.pruned(),
        without.passes().len(),
        without.pruned()
    );
    // The camera stands in S1 (x in [5, 10], z in [0, 5]) and looks north
    // through its doorway, across the corridor and through N1's doorway:
    // no ray reaches N0, N2, N3, S2 or S3 but through walls (N1 and S1 have
    // no doorway east or west on their side, except S0-S1), so no mirror of
    // those rooms may be seen directly.
    let hidden = |m: usize| matches!(m, 3..=5 | 12..=23);
    for pass in with.passes().iter().filter(|p| p.depth() == 1) {
        assert!(
            !hidden(pass.mirror_path[0]),
            "pass {} sees mirror {} through a wall",
            pass.id,
            pass.mirror_path[0]
        );
    }
    assert!(with.pruned().occluded > 0);
    assert!(with.passes().len() < without.passes().len());
    let mut tally = Tally::default();
    check(&scene, 0, &mut tally).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(tally.scenes, 1, "house.json was skipped");
    eprintln!(
        "house.json, lenient budgets: {} passes without occluders, {} with; {} passes no pixel \
         reaches, {} of them pruned: catch fraction {:.3}",
        tally.passes_open,
        tally.passes_occluded,
        tally.invisible,
        tally.caught,
        tally.caught as f64 / tally.invisible.max(1) as f64
    );
}
