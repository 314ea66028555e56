//! Render options that must not change the image (clip method, culling and
//! scissor, the technique where several apply), and options that must be
//! refused with an error.

mod common;

use common::reference::{Reference, backends, load_scene, write_png};
use speculum_scene::Rgba8Image;
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{
    Backend, ClipMethod, ContextOptions, GpuContext, GpuError, RenderOptions, Technique,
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
fn differing(a: &Rgba8Image, b: &Rgba8Image, mask: Option<&Reference>, tolerance: u8) -> usize {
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

fn save_pair(name: &str, a: &Rgba8Image, b: &Rgba8Image) {
    write_png(&format!("{name}-a"), a);
    write_png(&format!("{name}-b"), b);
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
            // every visible pixel, so the stencil images are identical. The
            // texture technique draws a scissored pass into a texture of
            // its rectangle with the projection cropped to it, whose float
            // arithmetic rounds a shaded value differently now and then:
            // one level in a channel at most (seen once: 151 against 152
            // on one pixel of three-mirrors).
            let tolerance = match technique {
                Technique::Texture => 1,
                _ => 0,
            };
            let n = differing(&on.image, &off.image, None, tolerance);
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

/// What each backend's adapter offers of the capabilities the tests need
/// (printed: the table in `Capability::in_ci` comes from here); under
/// `SPECULUM_REQUIRE_GPU=1` each one CI's adapter offers must be there.
#[test]
fn capabilities_of_each_backend() {
    for (backend, ctx) in backends("capabilities") {
        for capability in Capability::ALL {
            eprintln!(
                "{backend} ({}): {capability}: {}",
                ctx.describe(),
                capability.of(&ctx)
            );
            require_or_skip(&ctx, capability, &format!("capabilities {backend}"));
        }
    }
}

/// A real device without clip distances (asked for without them): under
/// `SPECULUM_REQUIRE_GPU=1` the check fails, naming the backend and the
/// capability; otherwise it is a skip (`false`).
#[test]
fn a_missing_capability_fails_under_require_gpu_and_skips_otherwise() {
    for backend in [Backend::Vulkan, Backend::Gl] {
        let options = ContextOptions {
            backend,
            clip_distances: false,
            ..ContextOptions::default()
        };
        let Ok(ctx) = GpuContext::new(&options) else {
            eprintln!("SKIPPED: no {} context", backend.name());
            continue;
        };
        assert!(!Capability::ClipDistances.of(&ctx), "{}", backend.name());
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            require_or_skip(&ctx, Capability::ClipDistances, "pretend test")
        }));
        if speculum_wgpu::testing::gpu_required() {
            let message = outcome.expect_err("required and missing: a failure");
            let message = message
                .downcast_ref::<String>()
                .cloned()
                .unwrap_or_default();
            assert!(
                message.contains("CLIP_DISTANCES") && message.contains(backend.name()),
                "{message}"
            );
        } else {
            assert!(matches!(outcome, Ok(false)), "{}", backend.name());
        }
    }
}

#[test]
fn clip_distances_and_the_oblique_near_plane_give_the_same_image() {
    for (backend, ctx) in backends("clip_distances") {
        if !require_or_skip(
            &ctx,
            Capability::ClipDistances,
            &format!("clip_distances {backend}"),
        ) {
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
        if !require_or_skip(&ctx, Capability::Msaa4, &format!("msaa4 {backend}")) {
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
            ..ContextOptions::default()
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
