//! Portals drawn by every planar technique, alone and with mirrors, against
//! the CPU reference tracer on every backend (Vulkan and GL), away from
//! edges (`common/reference.rs`): every non-edge pixel within the
//! tolerance. Background-fill draws one level of portals and refuses deeper
//! plans; portals with sphere mirrors or water are refused by every
//! technique.

mod common;

use common::reference::{Reference, TOLERANCE, backends, load_scene};
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{
    ClipMethod, GpuError, RenderOptions, Renderer, Technique, render_scene, render_scene_with,
};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

/// Renders `scene` with every technique on every backend and checks each
/// image against the tracer: all of the non-edge pixels within the
/// tolerance (the stats printed per technique and backend). With
/// `background_applies` false, background-fill must refuse the plan.
fn compare_scene(name: &str, scene: &speculum_scene::Scene, background_applies: bool) {
    let reference = Reference::trace(scene);
    for (backend, ctx) in backends(name) {
        for technique in Technique::ALL {
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let result = render_scene(&ctx, scene, &options);
            let test = format!("{name} {backend} {}", technique.name());
            if technique == Technique::ClipPlanes
                && !require_or_skip(&ctx, Capability::ClipDistances, &test)
            {
                assert!(
                    matches!(result, Err(GpuError::MissingFeature { .. })),
                    "{test}: clip-planes without CLIP_DISTANCES must refuse"
                );
                continue;
            }
            if technique == Technique::Background && !background_applies {
                match result {
                    Err(GpuError::TechniqueNotApplicable { reason, .. }) => {
                        eprintln!("{test}: refused: {reason}");
                        continue;
                    }
                    Err(other) => panic!("{test}: failed: {other}"),
                    Ok(out) => panic!("{test}: should refuse, rendered {} passes", out.passes),
                }
            }
            let out = result.unwrap_or_else(|e| panic!("{test}: {e}"));
            let (fraction, compared, worst) = reference.stats(&out.image, TOLERANCE);
            eprintln!(
                "{test}: {:.3}% of {compared} non-edge pixels within {TOLERANCE}/255 (worst {worst}), \
                 {} passes",
                100.0 * fraction,
                out.passes
            );
            let file = format!("{name}-{backend}-{}", technique.name());
            reference.check(&file, &out.image);
            if fraction < 1.0 {
                reference.save(&file, &out.image);
            }
            assert_eq!(
                fraction,
                1.0,
                "{test}: {:.3}% of the non-edge pixels agree (worst {worst}), not all",
                100.0 * fraction
            );
        }
    }
}

fn compare(name: &str, background_applies: bool) {
    let scene = load_scene(name, WIDTH, HEIGHT);
    compare_scene(name, &scene, background_applies);
}

/// Two facing portals: the room seen down a tunnel of six passages, the
/// last one black (the bounce limit).
#[test]
fn a_tunnel_of_facing_portals_matches_the_tracer() {
    compare("portal-tunnel", false);
}

/// A mirror on the wall the exit portal faces: seen through the portal, it
/// shows the exit's front again (a passage after a reflection).
#[test]
fn a_mirror_seen_through_a_portal_matches_the_tracer() {
    compare("portal-mirror-through", false);
}

/// A wall mirror showing a side wall's portal (a passage after a
/// reflection), the portal's exit on the opposite wall.
#[test]
fn a_portal_seen_in_a_mirror_matches_the_tracer() {
    compare("portal-in-mirror", false);
}

/// A one-way chain a -> b -> c -> a on three walls.
#[test]
fn a_one_way_chain_of_three_portals_matches_the_tracer() {
    compare("portal-chain", false);
}

/// A portal standing in the room with its back to the camera (black), its
/// entry on the back wall: one level, so background-fill draws it too.
#[test]
fn a_portal_seen_from_behind_is_black_like_the_tracer() {
    compare("portal-back", true);
}

/// The tunnel with a side mirror at max_bounces 2: the portal and the
/// mirror two surfaces deep are black, as in the tracer.
#[test]
fn portals_at_the_bounce_limit_are_black_like_the_tracer() {
    compare("portal-bounce-limit", false);
}

/// The tunnel at max_bounces 1: one level of portals, which
/// background-fill draws as the other techniques do (the portal seen
/// through the portal black).
#[test]
fn background_fill_draws_one_level_of_portals() {
    let mut scene = load_scene("portal-tunnel", WIDTH, HEIGHT);
    scene.max_bounces = 1;
    compare_scene("portal-tunnel-one-level", &scene, true);
}

/// A standing portal in front of a wall mirror, overlapping it on screen
/// (its back black in the mirror): clip-planes composes the two siblings
/// back to front by the planes their parent draws them in (the portal's
/// entry plane), as the stencil does by depth.
#[test]
fn a_portal_in_front_of_a_mirror_matches_the_tracer() {
    compare("portal-before-mirror", false);
}

/// The options that change how the passes are drawn, with portals: clip
/// distances for the oblique near plane, 4x MSAA, no scissor, no culling,
/// the planner's occlusion off, and occlusion queries over three frames
/// (the later frames skip what the earlier ones found hidden), each image
/// against the tracer (every non-edge pixel within the tolerance), in the
/// stencil technique (and clip distances in stencil-first and texture).
#[test]
fn portal_scenes_match_the_tracer_with_every_drawing_option() {
    let base = RenderOptions::default();
    let variants: [(&str, Technique, RenderOptions); 8] = [
        (
            "clip-distances",
            Technique::Stencil,
            RenderOptions {
                clip: ClipMethod::ClipDistances,
                ..base
            },
        ),
        (
            "clip-distances",
            Technique::StencilFirst,
            RenderOptions {
                clip: ClipMethod::ClipDistances,
                ..base
            },
        ),
        (
            "clip-distances",
            Technique::Texture,
            RenderOptions {
                clip: ClipMethod::ClipDistances,
                ..base
            },
        ),
        (
            "msaa-4",
            Technique::Stencil,
            RenderOptions { msaa: 4, ..base },
        ),
        (
            "msaa-4",
            Technique::Texture,
            RenderOptions { msaa: 4, ..base },
        ),
        (
            "no-scissor",
            Technique::Stencil,
            RenderOptions {
                scissor: false,
                ..base
            },
        ),
        (
            "no-cull",
            Technique::Stencil,
            RenderOptions {
                cull: false,
                ..base
            },
        ),
        (
            "no-occlusion",
            Technique::Stencil,
            RenderOptions {
                occlusion: false,
                ..base
            },
        ),
    ];
    for name in ["portal-mirror-through", "portal-chain"] {
        let scene = load_scene(name, WIDTH, HEIGHT);
        let reference = Reference::trace(&scene);
        for (backend, ctx) in backends(name) {
            let check = |label: &str, image: &speculum_scene::Rgba8Image| {
                let (fraction, compared, worst) = reference.stats(image, TOLERANCE);
                eprintln!(
                    "{name} {backend} {label}: {:.3}% of {compared} non-edge pixels within \
                     {TOLERANCE}/255 (worst {worst})",
                    100.0 * fraction
                );
                if fraction < 1.0 {
                    reference.save(&format!("{name}-{backend}-{label}"), image);
                }
                assert_eq!(fraction, 1.0, "{name} {backend} {label} (worst {worst})");
            };
            for (label, technique, options) in &variants {
                let label = format!("{} {label}", technique.name());
                if options.clip == ClipMethod::ClipDistances
                    && !require_or_skip(&ctx, Capability::ClipDistances, &label)
                {
                    continue;
                }
                if options.msaa == 4 && !ctx.capabilities().msaa4 {
                    eprintln!("SKIPPED: {name} {backend} {label}: no 4x MSAA");
                    continue;
                }
                let options = RenderOptions {
                    technique: *technique,
                    ..*options
                };
                let out = render_scene(&ctx, &scene, &options)
                    .unwrap_or_else(|e| panic!("{name} {backend} {label}: {e}"));
                check(&label, &out.image);
            }
            let mut renderer = Renderer::new(&ctx).unwrap();
            let options = RenderOptions {
                occlusion_queries: true,
                occlusion: false,
                ..base
            };
            for frame in 0..3 {
                let out = render_scene_with(&mut renderer, &scene, &options)
                    .unwrap_or_else(|e| panic!("{name} {backend} queries frame {frame}: {e}"));
                check(
                    &format!("stencil occlusion-queries frame {frame}"),
                    &out.image,
                );
            }
        }
    }
}

/// A portal with a sphere mirror, or with water: refused by every
/// technique, naming the portals and the curved surfaces.
#[test]
fn portals_with_curved_surfaces_are_refused() {
    let base = load_scene("portal-back", WIDTH, HEIGHT);
    let mut with_sphere = base.clone();
    with_sphere.sphere_mirrors = load_scene("sphere-mirror", WIDTH, HEIGHT).sphere_mirrors;
    let mut with_water = base;
    with_water.water = load_scene("water", WIDTH, HEIGHT).water;
    assert!(!with_sphere.sphere_mirrors.is_empty() && !with_water.water.is_empty());
    for (backend, ctx) in backends("portals with curved surfaces") {
        for (what, scene) in [("sphere mirror", &with_sphere), ("water", &with_water)] {
            for technique in Technique::ALL {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                match render_scene(&ctx, scene, &options) {
                    Err(GpuError::TechniqueNotApplicable { reason, .. }) => {
                        assert!(
                            reason.contains("portal") && reason.contains("\"front\""),
                            "{backend} {what} {technique:?}: {reason}"
                        );
                        assert!(
                            reason.contains("sphere mirror") && reason.contains("water"),
                            "{backend} {what} {technique:?}: {reason}"
                        );
                    }
                    Err(other) => panic!("{backend} {what} {technique:?}: {other}"),
                    Ok(_) => panic!("{backend} {what} {technique:?}: drawn, not refused"),
                }
            }
        }
    }
}

/// The scenes show what the tests above say they do: the plan of each (the
/// core planner's, at the scene's max_bounces) has the paths named, by the
/// command line's names (`p0 m0`: portal 0, then mirror 0).
#[test]
fn the_scenes_plan_the_passages_they_are_named_for() {
    let cases: [(&str, &[&str]); 7] = [
        ("portal-tunnel", &["p0 p0 p0 p0 p0 p0"]),
        ("portal-mirror-through", &["p0 m0", "p0 m0 p1"]),
        ("portal-in-mirror", &["m0 p1"]),
        // a -> b, then c -> a, then b -> c.
        ("portal-chain", &["p0 p2 p1", "p0 p0 p2 p1"]),
        ("portal-back", &["p0"]),
        ("portal-before-mirror", &["m0", "p0"]),
        // Two deep at max_bounces 2: the portal and the mirror seen there
        // are black.
        ("portal-bounce-limit", &["p0 p0", "p0 m0", "m0"]),
    ];
    for (name, wanted) in cases {
        let scene = load_scene(name, WIDTH, HEIGHT);
        let plan = scene
            .plan(&speculum_scene::PlanOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let paths: Vec<String> = plan
            .passes()
            .iter()
            .map(|p| {
                let names: Vec<String> = p.path.iter().map(ToString::to_string).collect();
                names.join(" ")
            })
            .collect();
        eprintln!("{name}: {paths:?}");
        for path in wanted {
            assert!(
                paths.iter().any(|p| p == path),
                "{name}: no pass {path} in {paths:?}"
            );
        }
        if matches!(name, "portal-tunnel" | "portal-bounce-limit") {
            assert_eq!(
                plan.max_depth(),
                scene.max_bounces as usize,
                "{name}: the plan reaches the bounce limit"
            );
        }
    }
    // The standing portal is seen from behind in the camera's pass.
    let scene = load_scene("portal-back", WIDTH, HEIGHT);
    let plan = scene.plan(&speculum_scene::PlanOptions::default()).unwrap();
    assert!(plan.pruned().back_facing >= 1, "{:?}", plan.pruned());
}
