//! Sphere mirrors and water (module `curved`) against the CPU reference
//! tracer on every backend (Vulkan and GL), and the refusals.
//!
//! # The tolerance, measured
//!
//! Virtual-vertex methods move each vertex to its exact image and let the
//! rasterizer interpolate linearly between them, while the true image of a
//! straight edge or a flat face is curved: the error is set by the
//! tessellation. `CurvedOptions::max_edge` (the longest refined edge as a
//! fraction of the surface's size: the sphere's radius, the water
//! rectangle's larger half side) was measured on both backends (lavapipe
//! and llvmpipe gave identical figures), at 160 x 120, over the pixels away
//! from edges (see `common/reference.rs`):
//!
//! ```text
//! scene                  max_edge 0.05   0.4     1.0     3.0            1000 (unrefined)
//!                        (the default 0.25: 100%, worst 1 on every scene, also with 4x MSAA)
//! sphere-mirror          100% (worst 1)  100/1   100/1   98.73% / 90    95.93% / 148
//! sphere-mirror-around   100% (worst 1)  100/1   100/1   98.80% / 92    91.10% / 92
//! water                  100% (worst 1)  100/1   100/1   100/1          100/1
//! water-stripes          100% (worst 1)  100/1   100/1   93.71% / 170   93.71% / 170
//! water-below (TIR)      100% (worst 1)  100/1   100/1   100/1          100/1
//! ```
//!
//! (percent of non-edge pixels within 3/255 / worst non-edge difference in
//! levels). `water` and `water-below` stay exact even unrefined because
//! their objects are flat-coloured faces whose refracted edges stay within
//! the 1-pixel edge band at this size; `water-stripes` (long thin bars on
//! the pool floor, seen obliquely) shows the curvature of refracted lines.
//! The worst difference of 1 level at the default (0.25) is the f32 / f64
//! rounding of the colour products, as for planar mirrors. The tests
//! therefore require the project's standard (99.5% within 3/255, room for
//! silhouettes within a hair of a pixel centre) and, stricter because it
//! was measured, no non-edge pixel off by more than [`WORST`] levels; and
//! they check that the unrefined drawing is measurably worse, so that the
//! refinement is shown to matter.

mod common;

use common::reference::{REQUIRED_FRACTION, Reference, TOLERANCE, backends, load_scene};
use speculum_scene::Scene;
use speculum_scene::trace::{RayStop, Tracer};
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{
    CurvedMethod, CurvedOptions, GpuError, RenderOptions, Renderer, Technique, render_scene,
    render_scene_curved,
};

/// The largest difference allowed at any non-edge pixel at the default
/// tessellation: measured 1 on both backends and every scene here; 8
/// leaves room for other drivers' f32 rounding of the solvers while still
/// failing on any misplaced edge (those differ by tens of levels).
const WORST: u8 = 8;

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

fn render(scene: &Scene, max_edge: f32) -> Vec<(&'static str, speculum_scene::Rgba8Image)> {
    render_with(
        scene,
        &CurvedOptions::with_max_edge(max_edge),
        &RenderOptions::default(),
    )
}

fn render_with(
    scene: &Scene,
    curved: &CurvedOptions,
    options: &RenderOptions,
) -> Vec<(&'static str, speculum_scene::Rgba8Image)> {
    backends("curved")
        .into_iter()
        .filter(|(backend, ctx)| {
            options.msaa != 4
                || require_or_skip(ctx, Capability::Msaa4, &format!("curved msaa4 {backend}"))
        })
        .map(|(backend, ctx)| {
            let mut renderer = Renderer::new(&ctx).unwrap();
            let image = render_scene_curved(&mut renderer, scene, options, curved)
                .unwrap_or_else(|e| panic!("{backend}: {e}"))
                .image;
            (backend, image)
        })
        .collect()
}

/// Renders `scene_name` at the default tessellation and checks it.
fn compare(scene_name: &str) {
    compare_scene(scene_name, &load_scene(scene_name, WIDTH, HEIGHT));
}

fn compare_scene(name: &str, scene: &Scene) {
    compare_scene_with(name, scene, &RenderOptions::default());
}

fn compare_scene_with(name: &str, scene: &Scene, options: &RenderOptions) {
    compare_curved(name, scene, &CurvedOptions::default(), options);
}

fn compare_curved(name: &str, scene: &Scene, curved: &CurvedOptions, options: &RenderOptions) {
    let reference = Reference::trace(scene);
    for (backend, image) in render_with(scene, curved, options) {
        let label = format!("curved-{name}-{backend}");
        reference.check(&label, &image);
        let (_, total, worst) = reference.stats(&image, TOLERANCE);
        eprintln!("{label}: worst non-edge difference {worst} levels");
        assert!(total > 1000, "{label}: only {total} non-edge pixels");
        if worst > WORST {
            reference.save(&label, &image);
            panic!("{label}: a non-edge pixel is {worst} levels off (at most {WORST})");
        }
    }
}

#[test]
fn convex_sphere_mirror_matches_the_tracer() {
    compare("sphere-mirror");
    // With 4 samples every sample carries its own stencil and depth: the
    // same sequence works, and pixels away from edges resolve to the same.
    compare_scene_with(
        "sphere-mirror-msaa4",
        &load_scene("sphere-mirror", WIDTH, HEIGHT),
        &RenderOptions {
            msaa: 4,
            ..RenderOptions::default()
        },
    );
    compare_scene_with(
        "water-below-msaa4",
        &load_scene("water-below", WIDTH, HEIGHT),
        &RenderOptions {
            msaa: 4,
            ..RenderOptions::default()
        },
    );
}

#[test]
fn sphere_mirror_shows_what_is_behind_the_camera() {
    // A yellow wall behind the camera (z = 7, the eye at z = 4) is seen only
    // in the ball; the reference must show it, so the comparison covers it.
    let scene = load_scene("sphere-mirror-around", WIDTH, HEIGHT);
    let tracer = Tracer::new(&scene);
    let sees_wall = (0..HEIGHT)
        .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
        .filter(|&(x, y)| tracer.trace_pixel(x, y).stop == RayStop::Object(0))
        .count();
    assert!(sees_wall > 20, "the wall fills {sees_wall} pixels");
    compare("sphere-mirror-around");
}

#[test]
fn the_far_plane_limits_primary_rays_only() {
    // far = 5: the camera (z = 4) sees the ball (view depth about 3) and the
    // floor up to 5, but the wall behind it (z = 7) only along light paths
    // of about 3 + 6 = 9 > far, which the tracer follows (secondary rays
    // have no far limit) and the renderer must draw too.
    let mut scene = load_scene("sphere-mirror-around", WIDTH, HEIGHT);
    scene.camera.far = 5.0;
    let tracer = Tracer::new(&scene);
    let sees_wall = (0..HEIGHT)
        .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
        .filter(|&(x, y)| tracer.trace_pixel(x, y).stop == RayStop::Object(0))
        .count();
    assert!(sees_wall > 20, "the wall fills {sees_wall} pixels");
    compare_scene("sphere-mirror-far", &scene);
}

#[test]
fn water_seen_from_above_matches_the_tracer() {
    compare("water");
    compare("water-stripes");
}

#[test]
fn water_seen_from_below_matches_the_tracer_with_total_internal_reflection() {
    let scene = load_scene("water-below", WIDTH, HEIGHT);
    let tracer = Tracer::new(&scene);
    let tir = (0..HEIGHT)
        .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            matches!(
                tracer.trace_pixel(x, y).stop,
                RayStop::TotalInternalReflection(0)
            )
        })
        .count();
    let window = (0..HEIGHT)
        .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let t = tracer.trace_pixel(x, y);
            !t.bounces.is_empty() && matches!(t.stop, RayStop::Object(_) | RayStop::Background)
        })
        .count();
    assert!(
        tir > 1000 && window > 1000,
        "TIR {tir} and Snell's window {window} pixels"
    );
    compare_scene("water-below", &scene);
}

#[test]
fn past_max_bounces_and_from_inside_a_sphere_mirror_is_black() {
    let mut scene = load_scene("sphere-mirror-around", WIDTH, HEIGHT);
    scene.max_bounces = 0;
    compare_scene("sphere-mirror-bounce-limit", &scene);
    let mut water = load_scene("water", WIDTH, HEIGHT);
    water.max_bounces = 0;
    compare_scene("water-bounce-limit", &water);
    // The camera inside the ball: the convex mirror from inside is black.
    let mut inside = load_scene("sphere-mirror-around", WIDTH, HEIGHT);
    inside.camera.eye = speculum::glam::Vec3::new(0.1, 0.2, 0.3);
    inside.camera.target = speculum::glam::Vec3::new(0.0, 0.0, -1.0);
    compare_scene("sphere-mirror-inside", &inside);
}

#[test]
fn ray_casting_draws_the_virtual_vertex_scenes_as_well() {
    // The same scenes with CurvedMethod::RayCast: no tessellation error,
    // the same standard (and the same WORST) as the virtual vertices.
    let ray_cast = CurvedOptions {
        method: CurvedMethod::RayCast,
        ..CurvedOptions::default()
    };
    let options = RenderOptions::default();
    for name in [
        "sphere-mirror",
        "sphere-mirror-around",
        "sphere-mirror-pierced",
        "water",
        "water-stripes",
        "water-below",
    ] {
        let scene = load_scene(name, WIDTH, HEIGHT);
        compare_curved(&format!("{name}-ray-cast"), &scene, &ray_cast, &options);
    }
    let mut far = load_scene("sphere-mirror-around", WIDTH, HEIGHT);
    far.camera.far = 5.0;
    compare_curved("sphere-mirror-far-ray-cast", &far, &ray_cast, &options);
    let mut inside = load_scene("sphere-mirror-around", WIDTH, HEIGHT);
    inside.camera.eye = speculum::glam::Vec3::new(0.1, 0.2, 0.3);
    inside.camera.target = speculum::glam::Vec3::new(0.0, 0.0, -1.0);
    compare_curved(
        "sphere-mirror-inside-ray-cast",
        &inside,
        &ray_cast,
        &options,
    );
    let mut limit = load_scene("water-below", WIDTH, HEIGHT);
    limit.max_bounces = 0;
    compare_curved(
        "water-below-bounce-limit-ray-cast",
        &limit,
        &ray_cast,
        &options,
    );
    compare_curved(
        "sphere-mirror-msaa4-ray-cast",
        &load_scene("sphere-mirror", WIDTH, HEIGHT),
        &ray_cast,
        &RenderOptions {
            msaa: 4,
            ..RenderOptions::default()
        },
    );
}

#[test]
fn the_default_method_ray_casts_what_virtual_vertices_refuse() {
    // Auto: every technique, concave mirrors, curved surfaces with planar
    // mirrors and with each other render (and match the tracer; the
    // reference tests cover the images in every technique).
    let scenes = [
        scene_from(BALL, ""),
        scene_from(CUP, ""),
        scene_from(BALL, MIRROR),
        scene_from(&format!("{BALL}{POOL}"), ""),
    ];
    for (backend, ctx) in backends("curved auto") {
        for (k, scene) in scenes.iter().enumerate() {
            for technique in [
                Technique::Stencil,
                Technique::Texture,
                Technique::StencilFirst,
            ] {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                let out = render_scene(&ctx, scene, &options)
                    .unwrap_or_else(|e| panic!("{backend} scene {k} {technique:?}: {e}"));
                Reference::trace(scene).check(
                    &format!("curved-auto-{k}-{backend}-{}", technique.name()),
                    &out.image,
                );
            }
        }
    }
}

#[test]
fn unrefined_geometry_is_measurably_worse() {
    // The refinement is what makes the images agree: without it (max_edge
    // 1000, every triangle as the scene gives it) the sphere mirror and the
    // refracted stripes miss by more than the standard allows (measured
    // 95.9% and 93.7%).
    for name in ["sphere-mirror", "water-stripes"] {
        let scene = load_scene(name, WIDTH, HEIGHT);
        let reference = Reference::trace(&scene);
        for (backend, image) in render(&scene, 1000.0) {
            let (fraction, _, worst) = reference.stats(&image, TOLERANCE);
            eprintln!(
                "{name} {backend} unrefined: {:.3}% within {TOLERANCE}/255, worst {worst}",
                100.0 * fraction
            );
            assert!(
                fraction < REQUIRED_FRACTION && worst > WORST,
                "{name} {backend}: unrefined {fraction}, worst {worst}"
            );
        }
    }
}

/// The errors of rendering `scene` with `technique` and, explicitly, the
/// virtual-vertex method, on every backend.
fn refusal(scene: &Scene, technique: Technique) -> Vec<GpuError> {
    backends("curved refusals")
        .into_iter()
        .map(|(backend, ctx)| {
            let mut renderer = Renderer::new(&ctx).unwrap();
            match render_scene_curved(
                &mut renderer,
                scene,
                &RenderOptions {
                    technique,
                    ..RenderOptions::default()
                },
                &CurvedOptions {
                    method: CurvedMethod::VirtualVertex,
                    ..CurvedOptions::default()
                },
            ) {
                Ok(_) => panic!("{backend}: rendered a scene it must refuse"),
                Err(e) => e,
            }
        })
        .collect()
}

fn scene_from(objects: &str, mirrors: &str) -> Scene {
    Scene::from_json_str(
        &format!(
            r#"{{
  "camera": {{"eye": [0, 1, 5], "target": [0, 0.5, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 32, "height": 24}},
  "background": [0, 0, 0], "max_bounces": 2,
  "objects": [{{"kind": "box", "center": [2, 0, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 0, 0]}}{objects}],
  "mirrors": [{mirrors}] }}"#
        ),
        "refusal.json",
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

const BALL: &str =
    r#", {"kind": "sphere_mirror", "center": [0, 0.5, 0], "radius": 1, "reflectance": [1, 1, 1]}"#;
const CUP: &str = r#", {"kind": "sphere_mirror", "center": [0, 0.5, 0], "radius": 10, "reflectance": [1, 1, 1], "concave": true}"#;
const POOL: &str = r#", {"kind": "water", "center": [0, -1, 0], "normal": [0, 1, 0], "up": [0, 0, -1], "half_size": [3, 3], "ior": 1.333, "transmittance": [1, 1, 1]}"#;
const MIRROR: &str = r#"{"center": [0, 0, -3], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [2, 2], "reflectance": [1, 1, 1]}"#;

fn assert_refused(errors: &[GpuError], technique: &str, words: &[&str]) {
    for e in errors {
        let text = e.to_string();
        assert!(
            matches!(e, GpuError::TechniqueNotApplicable { technique: t, .. } if *t == technique),
            "{text}"
        );
        for w in words {
            assert!(text.contains(w), "{text:?} lacks {w:?}");
        }
    }
}

/// The refusals' technique name.
const VV: &str = "virtual-vertex curved surfaces";

#[test]
fn other_techniques_refuse_virtual_vertices() {
    for technique in Technique::ALL
        .into_iter()
        .filter(|&t| t != Technique::Stencil)
    {
        let errors = refusal(&scene_from(BALL, ""), technique);
        assert_refused(&errors, VV, &["sphere mirror 0", "stencil", "ray-cast"]);
        let errors = refusal(&scene_from(POOL, ""), technique);
        assert_refused(&errors, VV, &["water surface 0", "stencil", "ray-cast"]);
    }
}

#[test]
fn virtual_vertices_refuse_what_they_cannot_draw() {
    assert_refused(
        &refusal(&scene_from(CUP, ""), Technique::Stencil),
        VV,
        &["sphere mirror 0", "concave", "four reflection points"],
    );
    assert_refused(
        &refusal(&scene_from(BALL, MIRROR), Technique::Stencil),
        VV,
        &["sphere mirror 0", "1 planar mirror"],
    );
    assert_refused(
        &refusal(
            &scene_from(&format!("{BALL}{POOL}"), ""),
            Technique::Stencil,
        ),
        VV,
        &[
            "sphere mirror 0",
            "water surface 0",
            "not other sphere mirrors",
        ],
    );
    assert_refused(
        &refusal(
            &scene_from(&format!("{BALL}{BALL}"), ""),
            Technique::Stencil,
        ),
        VV,
        &["sphere mirror 0", "sphere mirror 1"],
    );
}

#[test]
fn a_non_positive_max_edge_is_rejected() {
    let scene = scene_from(BALL, "");
    for (backend, ctx) in backends("curved max_edge") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        for max_edge in [0.0, -1.0, f32::NAN] {
            let e = render_scene_curved(
                &mut renderer,
                &scene,
                &RenderOptions::default(),
                &CurvedOptions::with_max_edge(max_edge),
            )
            .err()
            .unwrap_or_else(|| panic!("{backend}: max_edge {max_edge} accepted"));
            assert!(e.to_string().contains("max_edge"), "{e}");
        }
    }
}

#[test]
fn objects_piercing_a_sphere_mirror_are_cut_at_its_surface() {
    // A bar runs into the ball, the floor cuts through its bottom and a
    // green ball overlaps it: the reflected parts must end at the mirror's
    // surface, where a point is its own image.
    compare("sphere-mirror-pierced");
}

#[test]
fn a_device_without_fragment_storage_buffers_draws_planar_mirrors_and_refuses_ray_casting() {
    // Some GL ES 3.0 drivers have no storage buffers in fragment shaders.
    // A device created with that limit at 0 must still render planar
    // mirrors (and virtual vertices), and refuse ray casting clearly.
    let required = speculum_wgpu::testing::gpu_required();
    for backends in [wgpu::Backends::VULKAN, wgpu::Backends::GL] {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let adapter = match pollster::block_on(
            instance.request_adapter(&wgpu::RequestAdapterOptions::default()),
        ) {
            Ok(a) => a,
            Err(e) if required => panic!("SPECULUM_REQUIRE_GPU=1 but no {backends:?} adapter: {e}"),
            Err(e) => {
                eprintln!("SKIPPED: {backends:?}: {e}");
                continue;
            }
        };
        let limits = wgpu::Limits {
            max_storage_buffers_per_shader_stage: 0,
            ..adapter.limits()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            required_features: adapter.features() & wgpu::Features::CLIP_DISTANCES,
            required_limits: limits,
            ..wgpu::DeviceDescriptor::default()
        }))
        .unwrap_or_else(|e| panic!("{backends:?}: {e}"));
        assert_eq!(device.limits().max_storage_buffers_per_shader_stage, 0);
        let ctx = speculum_wgpu::GpuContext::from_existing(device, queue, Some(&adapter));
        let planar = scene_from("", MIRROR);
        let out = render_scene(&ctx, &planar, &RenderOptions::default())
            .unwrap_or_else(|e| panic!("{backends:?}: planar mirrors: {e}"));
        Reference::trace(&planar).check(&format!("no-storage-{backends:?}"), &out.image);
        match render_scene(&ctx, &scene_from(CUP, ""), &RenderOptions::default()) {
            Err(GpuError::MissingFeature { feature, .. }) => {
                assert_eq!(feature, "storage buffers in fragment shaders")
            }
            other => panic!("{backends:?}: ray casting without storage buffers gave {other:?}"),
        }
    }
}

#[test]
fn ray_cast_silhouettes_agree_with_the_tracer_to_the_pixel() {
    // Ray casting evaluates the tracer's ray through each pixel centre, so
    // unlike rasterised silhouettes its edges agree too: here every pixel
    // is compared, edges included. Measured 99.9 to 100 % on both backends;
    // the textbook discriminant b^2 - (|o - c|^2 - r^2) in f32 gave 98.35 %
    // on the distant sphere (a speckled rim), so 99.5 % is a real bound.
    let ray_cast = CurvedOptions {
        method: CurvedMethod::RayCast,
        ..CurvedOptions::default()
    };
    for name in [
        "sphere-mirror",
        "sphere-mirror-far-eye",
        "concave-dome",
        "water-stripes",
    ] {
        let scene = load_scene(name, WIDTH, HEIGHT);
        let reference = Reference::trace(&scene);
        for (backend, image) in render_with(&scene, &ray_cast, &RenderOptions::default()) {
            let mut close = 0usize;
            for y in 0..HEIGHT {
                for x in 0..WIDTH {
                    let want = reference.rgb[(y * WIDTH + x) as usize];
                    let got = image.pixel(x, y).unwrap();
                    if (0..3).all(|c| want[c].abs_diff(got[c]) <= TOLERANCE) {
                        close += 1;
                    }
                }
            }
            let fraction = close as f64 / f64::from(WIDTH * HEIGHT);
            eprintln!("{name} {backend}: {:.3}% of all pixels", 100.0 * fraction);
            assert!(fraction >= 0.995, "{name} {backend}: {fraction}");
        }
    }
}

#[test]
fn meshes_seen_in_curved_surfaces_match_the_tracer() {
    // Two tori of 1920 triangles each (the ray cast walks each mesh's
    // bounding volume hierarchy) inside a concave dome, with a convex sphere
    // mirror and a floor mirror: every object is seen in curved surfaces,
    // up to three bounces.
    // tests/scenes/tori.json with torus.obj (scripts/gen_torus.py).
    let scene = load_scene("tori", WIDTH, HEIGHT);
    assert_eq!(
        scene
            .objects
            .iter()
            .filter(
                |o| matches!(&o.shape, speculum_scene::Shape::Mesh(m) if m.triangles.len() == 1920)
            )
            .count(),
        2
    );
    compare_scene("tori", &scene);
    // Without the hierarchy (every triangle tested): the same image.
    let flat = CurvedOptions {
        mesh_hierarchy: false,
        ..CurvedOptions::default()
    };
    compare_curved("tori-flat", &scene, &flat, &RenderOptions::default());
}

#[test]
fn ray_cast_outlines_are_multisampled_like_other_edges() {
    // With 4x MSAA and sample-rate shading the ray cast runs per sample, so
    // every pixel (edges included) should be the mean of the tracer's rays
    // through the four standard sample positions (Vulkan's and D3D's 4x
    // pattern), up to the 8-bit storage of each sample. Rasterised edges
    // (the objects seen directly) are resolved from the same positions.
    const SAMPLES: [(f64, f64); 4] = [
        (0.375, 0.125),
        (0.875, 0.375),
        (0.125, 0.625),
        (0.625, 0.875),
    ];
    let ray_cast = CurvedOptions {
        method: CurvedMethod::RayCast,
        ..CurvedOptions::default()
    };
    let scene = load_scene("sphere-mirror-far-eye", WIDTH, HEIGHT);
    let tracer = Tracer::new(&scene);
    let reference: Vec<[u8; 3]> = (0..HEIGHT)
        .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
        .map(|(x, y)| {
            let sum = SAMPLES
                .iter()
                .fold(speculum::glam::Vec3::ZERO, |s, (dx, dy)| {
                    s + tracer
                        .trace_primary_at(f64::from(x) + dx, f64::from(y) + dy)
                        .color
                        .clamp(speculum::glam::Vec3::ZERO, speculum::glam::Vec3::ONE)
                });
            (sum / 4.0).to_array().map(|c| (c * 255.0).round() as u8)
        })
        .collect();
    for (backend, ctx) in backends("ray-cast msaa") {
        if !require_or_skip(
            &ctx,
            Capability::SampleShading,
            &format!("ray-cast msaa {backend}"),
        ) {
            continue;
        }
        let mut renderer = Renderer::new(&ctx).unwrap();
        let image = render_scene_curved(
            &mut renderer,
            &scene,
            &RenderOptions {
                msaa: 4,
                ..RenderOptions::default()
            },
            &ray_cast,
        )
        .unwrap()
        .image;
        let close = (0..HEIGHT)
            .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let got = image.pixel(x, y).unwrap();
                let want = reference[(y * WIDTH + x) as usize];
                (0..3).all(|c| got[c].abs_diff(want[c]) <= TOLERANCE)
            })
            .count();
        let fraction = close as f64 / f64::from(WIDTH * HEIGHT);
        eprintln!("{backend}: {:.3}% of all pixels", 100.0 * fraction);
        assert!(fraction >= 0.995, "{backend}: {fraction}");
    }
}
