//! Render options that must not change the image (clip method, culling and
//! scissor, the technique where several apply), and options that must be
//! refused with an error.

mod common;

use common::reference::{Reference, backends, load_scene, write_png};
use speculum_wgpu::{
    Backend, ClipMethod, ContextOptions, GpuContext, GpuError, Image, RenderOptions, Technique,
    render_scene,
};

const SCENES: [&str; 7] = [
    "mirror-room",
    "corridor",
    "three-mirrors",
    "crossing-plane",
    "floor-under-camera",
    "shiny-two-bounces",
    "short-far",
];

/// Pixels where the two images differ by more than `tolerance` levels in a
/// channel, outside the reference's edge mask (None: everywhere).
fn differing(a: &Image, b: &Image, mask: Option<&Reference>, tolerance: u8) -> usize {
    let mut n = 0;
    for y in 0..a.height() {
        for x in 0..a.width() {
            if mask.is_some_and(|r| r.edge[(y * a.width() + x) as usize]) {
                continue;
            }
            let (p, q) = (a.pixel(x, y).unwrap(), b.pixel(x, y).unwrap());
            if (0..3).any(|c| p[c].abs_diff(q[c]) > tolerance) {
                n += 1;
            }
        }
    }
    n
}

fn save_pair(name: &str, a: &Image, b: &Image) {
    write_png(&format!("{name}-a"), a.width(), a.height(), &a.to_rgb());
    write_png(&format!("{name}-b"), b.width(), b.height(), &b.to_rgb());
}

#[test]
fn culling_and_scissor_do_not_change_the_image() {
    for (backend, ctx) in backends("culling_and_scissor") {
        for (name, technique) in SCENES
            .iter()
            .flat_map(|&n| [(n, Technique::Stencil), (n, Technique::Texture)])
        {
            let scene = load_scene(name, 160, 120);
            let with = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let on = render_scene(&ctx, &scene, &with).unwrap();
            let off = render_scene(
                &ctx,
                &scene,
                &RenderOptions {
                    cull: false,
                    scissor: false,
                    ..with
                },
            )
            .unwrap();
            // Culling drops only objects outside a pass's frustum and the
            // scissor only pixels outside its region: the same draws reach
            // every visible pixel, so the images are identical.
            let n = differing(&on.image, &off.image, None, 0);
            if n != 0 {
                save_pair(
                    &format!("cull-{name}-{backend}-{}", technique.name()),
                    &on.image,
                    &off.image,
                );
            }
            assert_eq!(n, 0, "{name} {technique:?} on {backend}: {n} pixels differ");
        }
    }
}

#[test]
fn clip_distances_and_the_oblique_near_plane_give_the_same_image() {
    for (backend, ctx) in backends("clip_distances") {
        assert!(
            ctx.capabilities().clip_distances || !speculum_wgpu::testing::gpu_required(),
            "{backend}: CI adapters have CLIP_DISTANCES"
        );
        if !ctx.capabilities().clip_distances {
            eprintln!("SKIPPED: {backend} lacks CLIP_DISTANCES");
            continue;
        }
        for (name, technique) in SCENES
            .iter()
            .flat_map(|&n| [(n, Technique::Stencil), (n, Technique::Texture)])
        {
            let scene = load_scene(name, 160, 120);
            let reference = Reference::trace(&scene);
            let with = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let oblique = render_scene(&ctx, &scene, &with).unwrap();
            let hardware = render_scene(
                &ctx,
                &scene,
                &RenderOptions {
                    clip: ClipMethod::ClipDistances,
                    ..with
                },
            )
            .unwrap();
            // Both clip at the same plane; the depth values differ (another
            // depth row), so only pixels where two surfaces are nearly
            // equally deep could resolve differently: edges by definition.
            let n = differing(&oblique.image, &hardware.image, Some(&reference), 0);
            if n != 0 {
                save_pair(
                    &format!("clip-{name}-{backend}-{}", technique.name()),
                    &oblique.image,
                    &hardware.image,
                );
            }
            assert_eq!(
                n, 0,
                "{name} {technique:?} on {backend}: {n} non-edge pixels differ"
            );
            reference.check(
                &format!("{name}-{backend}-{}-clip-distances", technique.name()),
                &hardware.image,
            );
        }
    }
}

#[test]
fn msaa4_matches_the_tracer_away_from_edges() {
    for (backend, ctx) in backends("msaa4") {
        if !ctx.capabilities().msaa4 {
            eprintln!("SKIPPED: {backend} cannot multisample 4x");
            continue;
        }
        for name in [
            "corridor",
            "coloured-two-bounces",
            "shiny-texture",
            "shiny-two-bounces",
        ] {
            let scene = load_scene(name, 160, 120);
            let reference = Reference::trace(&scene);
            let out = render_scene(
                &ctx,
                &scene,
                &RenderOptions {
                    msaa: 4,
                    ..RenderOptions::default()
                },
            )
            .unwrap();
            reference.check(&format!("{name}-{backend}-msaa4"), &out.image);
        }
    }
}

#[test]
fn bad_options_are_errors_naming_the_problem() {
    let scene = load_scene("floor-mirror", 32, 24);
    for (backend, ctx) in backends("bad_options") {
        let err = render_scene(
            &ctx,
            &scene,
            &RenderOptions {
                msaa: 2,
                ..RenderOptions::default()
            },
        )
        .unwrap_err();
        assert_eq!(err, GpuError::UnsupportedMsaa { samples: 2 }, "{backend}");
        let err = render_scene(
            &ctx,
            &scene,
            &RenderOptions {
                width: Some(0),
                ..RenderOptions::default()
            },
        )
        .unwrap_err();
        assert!(
            matches!(err, GpuError::InvalidSize { width: 0, .. }),
            "{backend}: {err}"
        );
        // A device created without CLIP_DISTANCES refuses the hardware clip
        // plane and names the alternative.
        let backend_kind = Backend::parse(backend).unwrap();
        let plain = GpuContext::new(&ContextOptions {
            backend: backend_kind,
            clip_distances: false,
            timestamps: false,
        })
        .unwrap();
        let err = render_scene(
            &plain,
            &scene,
            &RenderOptions {
                clip: ClipMethod::ClipDistances,
                ..RenderOptions::default()
            },
        )
        .unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("CLIP_DISTANCES") && text.contains("oblique"),
            "{text}"
        );
    }
}

#[test]
fn background_refuses_deep_plans_and_overlapping_mirrors_by_name() {
    for (backend, ctx) in backends("background_refuses") {
        for (name, bounces, wanted) in [
            ("corridor", None, "2 reflections deep"),
            ("overlapping-mirrors", None, "mirrors 0 and 1 overlap"),
        ] {
            let scene = load_scene(name, 64, 48);
            let err = render_scene(
                &ctx,
                &scene,
                &RenderOptions {
                    technique: Technique::Background,
                    max_bounces: bounces,
                    ..RenderOptions::default()
                },
            )
            .unwrap_err();
            let text = err.to_string();
            assert!(
                matches!(
                    err,
                    GpuError::TechniqueNotApplicable {
                        technique: "background",
                        ..
                    }
                ) && text.contains(wanted),
                "{name} on {backend}: {text}"
            );
        }
        // One bounce makes the corridor a one-level plan with one mirror in view.
        let scene = load_scene("corridor", 64, 48);
        let out = render_scene(
            &ctx,
            &scene,
            &RenderOptions {
                technique: Technique::Background,
                max_bounces: Some(1),
                ..RenderOptions::default()
            },
        );
        assert!(out.is_ok(), "{backend}: {:?}", out.err());
    }
}
