//! Stereo frames ([`Renderer::draw_stereo`], [`render_scene_stereo`]) on
//! every backend (Vulkan and GL) and every technique: each half of the
//! side-by-side image is the mono frame of that eye's camera (the scene
//! with its eye and target moved by -r ipd/2 and +r ipd/2), byte for byte;
//! a pass that covers no pixel centre in one eye, kept for the other, draws
//! nothing there; a two-layer target holds what two views do, drawn with
//! multiview where the device has it and the frame allows, per eye
//! otherwise; and the refusals.

mod common;

use common::reference::{Reference, backends, load_scene};
use speculum::glam::Vec3;
use speculum::plan::Eye;
use speculum_scene::{Rgba8Image, Scene};
use speculum_wgpu::testing::{Capability, gpu_required, require_or_skip};
use speculum_wgpu::{
    Backend, ContextOptions, CurvedMethod, CurvedOptions, FrameCamera, FrameTarget, GpuContext,
    GpuError, MultiviewRequest, RenderOptions, Renderer, StereoMode, StereoReport, StereoTarget,
    Technique, read_texture, render_scene_stereo, render_scene_with,
};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

/// `scene` seen from one eye `ipd` apart from the other, moved by hand:
/// the camera's right vector `r = normalize(cross(target - eye, up))`,
/// the eye and target moved by `sign * r * ipd / 2`.
fn eye_scene(scene: &Scene, ipd: f32, sign: f32) -> Scene {
    let c = scene.camera;
    let r = (c.target - c.eye).cross(c.up).normalize();
    let mut moved = scene.clone();
    moved.camera.eye = c.eye + r * (sign * 0.5 * ipd);
    moved.camera.target = c.target + r * (sign * 0.5 * ipd);
    moved
}

/// The techniques drawn on `ctx`: clip-planes where it has clip distances.
fn techniques(ctx: &GpuContext, test: &str) -> Vec<Technique> {
    Technique::ALL
        .into_iter()
        .filter(|&t| {
            t != Technique::ClipPlanes || require_or_skip(ctx, Capability::ClipDistances, test)
        })
        .collect()
}

/// Renders `scene` in stereo with every technique on every backend and
/// checks each half against the mono frame of that eye, byte for byte
/// (where the mono frame is refused, as background-fill refuses deep
/// plans, the stereo frame must be refused too). A scene with sphere
/// objects may differ: a stereo frame tessellates each sphere once, for
/// the nearest virtual eye of both eyes, where each mono frame does for
/// its own; such a half must agree with the tracer instead. Returns the
/// halves equal to their mono frames and those checked with the tracer.
fn halves_are_mono(name: &str, scene: &Scene, ipd: f32) -> (usize, usize) {
    let (mut equal, mut traced) = (0, 0);
    let spheres = scene
        .objects
        .iter()
        .any(|o| matches!(o.shape, speculum_scene::Shape::Sphere { .. }));
    let references =
        [-1.0, 1.0].map(|sign| spheres.then(|| Reference::trace(&eye_scene(scene, ipd, sign))));
    for (backend, ctx) in backends(name) {
        let mut renderer = Renderer::new(&ctx).unwrap();
        for technique in techniques(&ctx, name) {
            let test = format!("{name} {backend} {}", technique.name());
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let stereo = render_scene_stereo(
                &mut renderer,
                scene,
                ipd,
                &options,
                &CurvedOptions::default(),
            );
            let monos: Vec<_> = [-1.0, 1.0]
                .map(|sign| {
                    render_scene_with(&mut renderer, &eye_scene(scene, ipd, sign), &options)
                })
                .into_iter()
                .collect();
            let stereo = match stereo {
                Ok(out) => out,
                Err(GpuError::TechniqueNotApplicable { reason, .. }) => {
                    assert!(
                        monos
                            .iter()
                            .all(|m| matches!(m, Err(GpuError::TechniqueNotApplicable { .. }))),
                        "{test}: stereo refused ({reason}) where mono draws"
                    );
                    eprintln!("{test}: refused like mono: {reason}");
                    continue;
                }
                Err(e) => panic!("{test}: {e}"),
            };
            assert_eq!(stereo.report.mode, StereoMode::PerEye);
            assert_eq!(
                (stereo.image.width(), stereo.image.height()),
                (2 * WIDTH, HEIGHT)
            );
            let halves = [
                stereo
                    .image
                    .crop(0, 0, WIDTH, stereo.image.height())
                    .unwrap(),
                stereo
                    .image
                    .crop(WIDTH, 0, WIDTH, stereo.image.height())
                    .unwrap(),
            ];
            assert_ne!(halves[0], halves[1], "{test}: the eyes see the same image");
            for (eye, mono) in Eye::BOTH.into_iter().zip(monos) {
                let mono = mono.unwrap_or_else(|e| panic!("{test} {eye:?} mono: {e}"));
                assert_eq!(
                    stereo.report.eyes[eye].passes, mono.passes,
                    "{test} {eye:?}"
                );
                if halves[eye] == mono.image {
                    equal += 1;
                } else if let Some(reference) = &references[eye] {
                    reference.check(&format!("stereo-{name}-{backend}-{eye:?}"), &halves[eye]);
                    traced += 1;
                } else {
                    common::save_actual(&format!("stereo-{name}-{backend}-{eye:?}"), &halves[eye]);
                    common::save_actual(&format!("mono-{name}-{backend}-{eye:?}"), &mono.image);
                    panic!("{test}: the {eye:?} half differs from the eye's mono frame");
                }
            }
            eprintln!(
                "{test}: {equal} halves so far equal to their mono frames, {traced} checked with \
                 the tracer ({} + {} passes, {} in the pair's plan)",
                stereo.report.eyes[0].passes,
                stereo.report.eyes[1].passes,
                stereo.report.plan.passes().len()
            );
        }
    }
    (equal, traced)
}

#[test]
fn mirror_room_halves_are_the_eyes_mono_frames() {
    let scene = load_scene("mirror-room", WIDTH, HEIGHT);
    let (equal, traced) = halves_are_mono("mirror-room", &scene, 0.3);
    eprintln!("mirror-room: {equal} halves equal to mono, {traced} checked with the tracer");
}

/// Scenes without spheres (the test scenes' spheres taken out): every
/// half is its mono frame, byte for byte.
#[test]
fn portal_and_mirror_halves_are_the_eyes_mono_frames() {
    for name in [
        "portal-in-mirror",
        "portal-tunnel",
        "overlapping-wall-mirrors",
        "tori",
    ] {
        let mut scene = load_scene(name, WIDTH, HEIGHT);
        scene
            .objects
            .retain(|o| !matches!(o.shape, speculum_scene::Shape::Sphere { .. }));
        let (equal, traced) = halves_are_mono(name, &scene, 0.2);
        assert_eq!(
            traced, 0,
            "{name}: no sphere, so no half is left to the tracer"
        );
        assert!(
            equal >= 8 || backends("count").is_empty(),
            "{name}: {equal} halves"
        );
    }
}

/// A scene whose spheres each eye tessellates differently: halves that
/// differ from their mono frames agree with the tracer.
#[test]
fn sphere_scene_halves_agree_with_mono_or_the_tracer() {
    let scene = load_scene("three-mirrors", WIDTH, HEIGHT);
    let (equal, traced) = halves_are_mono("three-mirrors", &scene, 0.2);
    eprintln!("three-mirrors: {equal} halves equal to mono, {traced} checked with the tracer");
}

/// Eyes at x = -0.5 (left) and +0.5 (right) looking down -z, 90 degrees,
/// 100 x 100 pixels: at depth 1 an eye at x = e sees x in [e - 1, e + 1],
/// a point (x, y, -1) on pixel x (x - e + 1) * 50. The mirror at z = -1,
/// x in [-1.2, -0.495]: the right eye sees x in [-0.5, -0.495], pixels x
/// in [0, 0.25], no pixel centre (the first is at 0.5), so its mono plan
/// prunes the pass as too small; the left eye sees all of it, pixels x in
/// [15, 50.25] (centres 15.5 to 49.5: 35 columns, of 24 rows, y in
/// [38, 62]). The pair keeps the pass with a right share of 0 pixels,
/// which every technique draws without touching a pixel: the right half is
/// the right eye's mono frame, in which the mirror is black, byte for byte.
#[test]
fn a_pass_without_pixels_in_one_eye_draws_nothing_there() {
    let scene = Scene::from_json_str(
        r#"{
      "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0],
                 "fov_y_deg": 90, "near": 0.1, "far": 100, "width": 100, "height": 100},
      "background": [0.1, 0.2, 0.3], "max_bounces": 2,
      "objects": [{"kind": "box", "center": [0, 0, 3], "half_extents": [4, 4, 0.5],
                   "color": [0.9, 0.6, 0.2]}],
      "mirrors": [{"center": [-0.8475, 0, -1], "normal": [0, 0, 1], "up": [0, 1, 0],
                   "half_size": [0.3525, 0.24], "reflectance": [0.8, 0.8, 0.8]}] }"#,
        "sliver.json",
    )
    .unwrap();
    for (backend, ctx) in backends("sliver") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        for technique in techniques(&ctx, "sliver") {
            let test = format!("sliver {backend} {}", technique.name());
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let out = render_scene_stereo(
                &mut renderer,
                &scene,
                1.0,
                &options,
                &CurvedOptions::default(),
            )
            .unwrap_or_else(|e| panic!("{test}: {e}"));
            let pair = &out.report.plan;
            assert_eq!(pair.passes().len(), 2, "{test}");
            let mirror = &pair.passes()[1];
            assert_eq!(mirror.eye(Eye::Right).map(|s| s.pixels), Some(0), "{test}");
            assert!(
                mirror.eye(Eye::Left).is_some_and(|s| s.pixels == 35 * 24),
                "{test}"
            );
            assert_eq!(
                out.report.eyes[Eye::Right].passes,
                2,
                "{test}: the right eye draws it"
            );
            for (eye, sign) in Eye::BOTH.into_iter().zip([-1.0, 1.0]) {
                let mono =
                    render_scene_with(&mut renderer, &eye_scene(&scene, 1.0, sign), &options)
                        .unwrap_or_else(|e| panic!("{test}: {e}"));
                let half = out
                    .image
                    .crop(eye as u32 * 100, 0, 100, out.image.height())
                    .unwrap();
                assert!(
                    half == mono.image,
                    "{test}: the {eye:?} half differs from mono"
                );
            }
            // The right mono frame has no pass for it: the pair drew one more.
            let right =
                render_scene_with(&mut renderer, &eye_scene(&scene, 1.0, 1.0), &options).unwrap();
            assert_eq!(right.passes, 1, "{test}");
            // The left half shows the reflected box: pixel (30, 50) is on the
            // mirror, 0.8 * 0.9 = 0.72 -> 184 red.
            let [r, ..] = out.image.pixel(30, 50).unwrap();
            assert_eq!(r, 184, "{test}");
        }
    }
}

/// The frame drawn into the two layers of one texture holds, layer by
/// layer, what the frame drawn into two textures holds, with one sample
/// and with four (each eye then resolved into the renderer's texture and
/// copied into its layer: resolved into a layer's view, both eyes landed
/// in layer 0 on lavapipe, and this test failed on "vulkan msaa 4"); a
/// layered target that takes no copies is refused at msaa 4.
#[test]
fn layers_hold_what_two_views_hold() {
    let scene = load_scene("mirror-room", WIDTH, HEIGHT);
    for (backend, ctx) in backends("layers") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        for msaa in [1, 4] {
            let options = RenderOptions {
                msaa,
                ..RenderOptions::default()
            };
            let test = format!("{backend} msaa {msaa}");
            let report = layers_equal_views(&ctx, &mut renderer, &test, &scene, &options);
            assert!(report.is_some(), "{test}");
            eprintln!("{test}: both layers equal the two views' images");
        }
        let mut prepared = renderer.prepare(&scene).unwrap();
        let pair = scene.camera.stereo_pair(0.2).unwrap();
        let cameras = pair.map(|c| FrameCamera::of_scene(&c).unwrap());
        let no_copies = ctx.device().create_texture(&wgpu::TextureDescriptor {
            label: Some("eyes without copies"),
            size: wgpu::Extent3d {
                width: WIDTH,
                height: HEIGHT,
                depth_or_array_layers: 2,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let msaa = RenderOptions {
            msaa: 4,
            ..RenderOptions::default()
        };
        let mut encoder = ctx.device().create_command_encoder(&Default::default());
        let target = StereoTarget::Layers(&no_copies);
        match renderer.draw_stereo(&mut encoder, &mut prepared, &target, &cameras, &msaa) {
            Err(GpuError::InvalidTarget { reason }) => {
                assert!(reason.contains("COPY_DST"), "{backend}: {reason}")
            }
            other => panic!("{backend}: {:?}", other.map(|r| r.mode)),
        }
    }
}

/// What a stereo frame refuses, by name, recording nothing.
#[test]
fn stereo_refusals_name_what_is_wrong() {
    let scene = load_scene("mirror-room", 32, 24);
    for (backend, ctx) in backends("refusals") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut prepared = renderer.prepare(&scene).unwrap();
        let head = FrameCamera::of_scene(&scene.camera).unwrap();
        let cameras = head.stereo_pair(0.1).unwrap();
        let format = wgpu::TextureFormat::Rgba8Unorm;
        let small = common::readable_texture(&ctx, (32, 24), format);
        let large = common::readable_texture(&ctx, (64, 24), format);
        let (sv, lv) = (
            small.create_view(&Default::default()),
            large.create_view(&Default::default()),
        );
        let mut draw =
            |target: &StereoTarget<'_>, cameras: &[FrameCamera; 2], options: &RenderOptions| {
                let mut encoder = ctx.device().create_command_encoder(&Default::default());
                renderer.draw_stereo(&mut encoder, &mut prepared, target, cameras, options)
            };
        let two = StereoTarget::Views([FrameTarget::new(&sv), FrameTarget::new(&lv)]);
        match draw(&two, &cameras, &RenderOptions::default()) {
            Err(GpuError::InvalidTarget { reason }) => {
                assert!(
                    reason.contains("32 x 24") && reason.contains("64 x 24"),
                    "{backend}: {reason}"
                )
            }
            other => panic!("{backend}: two sizes: {other:?}"),
        }
        let one = StereoTarget::Views([FrameTarget::new(&sv), FrameTarget::new(&sv)]);
        let queries = RenderOptions {
            occlusion_queries: true,
            ..RenderOptions::default()
        };
        match draw(&one, &cameras, &queries) {
            Err(GpuError::InvalidInput { what, .. }) => {
                assert_eq!(what, "RenderOptions::occlusion_queries", "{backend}")
            }
            other => panic!("{backend}: occlusion queries: {other:?}"),
        }
        let wide = FrameCamera::look_at(
            Vec3::new(0.1, 1.4, 2.6),
            Vec3::ZERO,
            Vec3::Y,
            90.0,
            0.05,
            50.0,
        )
        .unwrap();
        match draw(&one, &[cameras[0], wide], &RenderOptions::default()) {
            Err(GpuError::InvalidInput { what, reason }) => {
                assert_eq!(what, "stereo cameras", "{backend}");
                assert!(
                    reason.contains("65") && reason.contains("90"),
                    "{backend}: {reason}"
                );
            }
            other => panic!("{backend}: two fields of view: {other:?}"),
        }
        let flat = StereoTarget::Layers(&small);
        match draw(&flat, &cameras, &RenderOptions::default()) {
            Err(GpuError::InvalidTarget { reason }) => {
                assert!(reason.contains("two layers"), "{backend}: {reason}")
            }
            other => panic!("{backend}: one layer: {other:?}"),
        }
        assert!(matches!(
            head.stereo_pair(f32::NAN),
            Err(GpuError::InvalidInput { .. })
        ));
        assert!(matches!(
            render_scene_stereo(
                &mut renderer,
                &scene,
                -0.1,
                &RenderOptions::default(),
                &CurvedOptions::default()
            ),
            Err(GpuError::InvalidInput { .. })
        ));
    }
}

/// A sphere mirror drawn by virtual vertices is tessellated for one eye:
/// refused, and drawn when prepared for ray casting.
#[test]
fn virtual_vertices_are_refused_and_ray_casting_draws() {
    let scene = load_scene("sphere-mirror", 64, 48);
    for (backend, ctx) in backends("virtual vertices") {
        if !require_or_skip(&ctx, Capability::ClipDistances, "virtual vertices") {
            continue;
        }
        let mut renderer = Renderer::new(&ctx).unwrap();
        let options = RenderOptions::default();
        match render_scene_stereo(
            &mut renderer,
            &scene,
            0.1,
            &options,
            &CurvedOptions::default(),
        ) {
            Err(GpuError::TechniqueNotApplicable { reason, .. }) => {
                assert!(
                    reason.contains("CurvedMethod::RayCast"),
                    "{backend}: {reason}"
                )
            }
            other => panic!("{backend}: virtual vertices: {other:?}"),
        }
        let ray_cast = CurvedOptions {
            method: CurvedMethod::RayCast,
            ..CurvedOptions::default()
        };
        let out = render_scene_stereo(&mut renderer, &scene, 0.1, &options, &ray_cast)
            .unwrap_or_else(|e| panic!("{backend}: ray cast: {e}"));
        assert_eq!(out.image.width(), 128);
    }
}

/// `Overlay::Isolate` names a pass of the pair's plan: each half is the
/// mono frame isolating the pass of the same path in that eye's plan.
#[test]
fn isolate_names_a_pass_of_the_pairs_plan() {
    let mut scene = load_scene("overlapping-wall-mirrors", WIDTH, HEIGHT);
    scene
        .objects
        .retain(|o| !matches!(o.shape, speculum_scene::Shape::Sphere { .. }));
    for (backend, ctx) in backends("isolate") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let plain = render_scene_stereo(
            &mut renderer,
            &scene,
            0.2,
            &RenderOptions::default(),
            &CurvedOptions::default(),
        )
        .unwrap();
        let pair = &plain.report.plan;
        let chosen = pair.passes().len() - 1;
        let path = &pair.passes()[chosen].common.path;
        let isolate = |id| RenderOptions {
            overlay: speculum_wgpu::Overlay::Isolate(id),
            ..RenderOptions::default()
        };
        let out = render_scene_stereo(
            &mut renderer,
            &scene,
            0.2,
            &isolate(chosen),
            &CurvedOptions::default(),
        )
        .unwrap();
        assert_ne!(
            out.image, plain.image,
            "{backend}: the overlay changed nothing"
        );
        for (eye, sign) in Eye::BOTH.into_iter().zip([-1.0, 1.0]) {
            let drawn = &plain.report.eyes[eye].plan;
            let id = drawn
                .passes()
                .iter()
                .find(|p| &p.path == path)
                .map_or(usize::MAX, |p| p.id);
            let mono =
                render_scene_with(&mut renderer, &eye_scene(&scene, 0.2, sign), &isolate(id))
                    .unwrap();
            let half = out
                .image
                .crop(eye as u32 * WIDTH, 0, WIDTH, out.image.height())
                .unwrap();
            assert!(
                half == mono.image,
                "{backend} {eye:?}: isolating {path:?} (id {id})"
            );
        }
    }
}

/// `scene` drawn in stereo (eyes `ipd` apart) with `options` into the two
/// layers of one texture: the report and each layer's image.
fn draw_layers(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    ipd: f32,
    options: &RenderOptions,
) -> Result<(StereoReport, [Rgba8Image; 2]), GpuError> {
    let (width, height) = (scene.camera.width, scene.camera.height);
    let pair = scene.camera.stereo_pair(ipd).unwrap();
    let cameras = pair.map(|c| FrameCamera::of_scene(&c).unwrap());
    let mut prepared = renderer.prepare(scene)?;
    let device = ctx.device();
    let layered = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("eyes"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 2,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let copies = [0, 1].map(|_| {
        common::target_texture(
            ctx,
            (width, height),
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::COPY_SRC,
        )
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    let report = renderer.draw_stereo(
        &mut encoder,
        &mut prepared,
        &StereoTarget::Layers(&layered),
        &cameras,
        options,
    )?;
    for (layer, copy) in copies.iter().enumerate() {
        encoder.copy_texture_to_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &layered,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: 0,
                    z: layer as u32,
                },
                aspect: wgpu::TextureAspect::All,
            },
            copy.as_image_copy(),
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }
    ctx.queue().submit([encoder.finish()]);
    let [left, right] = copies.each_ref().map(|copy| read_texture(ctx, copy));
    Ok((report, [left?, right?]))
}

/// Draws `scene` with `options` into two views (per eye) and into the
/// layers of one texture, checks that each layer is its view's image,
/// byte for byte, and that both frames drew the same plans; returns the
/// layered frame's report, or `None` where the technique refuses the plan
/// (both frames must then refuse it).
fn layers_equal_views(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    test: &str,
    scene: &Scene,
    options: &RenderOptions,
) -> Option<StereoReport> {
    let ipd = 0.2;
    let views = render_scene_stereo(renderer, scene, ipd, options, &CurvedOptions::default());
    let layers = draw_layers(ctx, renderer, scene, ipd, options);
    let (views, (report, images)) = match (views, layers) {
        (Ok(views), Ok(layers)) => (views, layers),
        (
            Err(GpuError::TechniqueNotApplicable { reason, .. }),
            Err(GpuError::TechniqueNotApplicable { .. }),
        ) => {
            eprintln!("{test}: both refused: {reason}");
            return None;
        }
        (views, layers) => panic!(
            "{test}: views {:?}, layers {:?}",
            views.map(|v| v.report.mode),
            layers.map(|l| l.0.mode)
        ),
    };
    assert_eq!(views.report.mode, StereoMode::PerEye, "{test}: two views");
    assert_eq!(report.plan, views.report.plan, "{test}");
    for eye in Eye::BOTH {
        assert_eq!(
            report.eyes[eye].plan, views.report.eyes[eye].plan,
            "{test} {eye:?}"
        );
        let (width, height) = (scene.camera.width, scene.camera.height);
        let half = views
            .image
            .crop(eye as u32 * width, 0, width, height)
            .unwrap();
        if images[eye] != half {
            let name = format!("stereo-layers-{}-{eye:?}", test.replace(' ', "-"));
            common::save_actual(&name, &images[eye]);
            common::save_actual(&format!("{name}-views"), &half);
            panic!(
                "{test}: the {eye:?} layer ({:?}) differs from its view (PerEye)",
                report.mode
            );
        }
    }
    Some(report)
}

/// Whether the eyes' plans of `report` have the same passes, by path and
/// parent (what multiview needs of a plan, besides the technique's walk).
fn same_paths(report: &StereoReport) -> bool {
    let [l, r] = [0, 1].map(|eye| report.eyes[eye].plan.passes());
    l.len() == r.len()
        && l.iter()
            .zip(r)
            .all(|(a, b)| (&a.path, a.parent, &a.children) == (&b.path, b.parent, &b.children))
}

/// A Vulkan context that requests multiview even on lavapipe
/// ([`MultiviewRequest::Always`]), which must have it under
/// `SPECULUM_REQUIRE_GPU=1` (CI's lavapipe offers it); `None` (a loud
/// skip) elsewhere.
fn multiview_context(test: &str) -> Option<GpuContext> {
    let options = ContextOptions {
        backend: Backend::Vulkan,
        multiview: MultiviewRequest::Always,
        ..ContextOptions::default()
    };
    match GpuContext::new(&options) {
        Ok(ctx) if ctx.capabilities().multiview => Some(ctx),
        found => {
            let why = match found {
                Ok(ctx) => format!("{} has no MULTIVIEW", ctx.describe()),
                Err(e) => e.to_string(),
            };
            assert!(!gpu_required(), "{test}: {why}");
            eprintln!("SKIPPED: {test}: {why}");
            None
        }
    }
}

/// A room-free scene whose every triangle lies inside both eyes' view
/// volumes, of every pass (eyes 0.2 apart at the origin looking down -z,
/// 60 degrees, 160 x 120): a mirror 1.2 x 0.8 at z = -3 (x in [-0.6, 0.6]
/// from 3 away: within the +-1.15 x +-0.87 each eye sees at depth 3, less
/// 0.1 for the eye's offset), a box in front of it, and one behind the
/// eyes seen in it (from the virtual eye at z = -6 it lies 7.5 away, well
/// inside the mirror's window). lavapipe's second view loses the
/// triangles its clipper cuts (see `MultiviewRequest::Auto`): here none
/// is cut but the full-screen triangle of a depth reset or region fill.
fn unclipped_scene() -> Scene {
    Scene::from_json_str(
        r#"{
      "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0],
                 "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 160, "height": 120},
      "background": [0.1, 0.2, 0.3], "max_bounces": 2, "shading": "lambert",
      "light": {"direction_to_light": [0.3, 1, 0.5], "ambient": 0.3},
      "objects": [{"kind": "box", "center": [0.3, 0.1, -2.2], "half_extents": [0.1, 0.1, 0.1],
                   "color": [0.9, 0.6, 0.2]},
                  {"kind": "box", "center": [-0.1, -0.1, 1.5], "half_extents": [0.15, 0.15, 0.15],
                   "color": [0.2, 0.6, 0.9]}],
      "mirrors": [{"center": [0, 0, -3], "normal": [0, 0, 1], "up": [0, 1, 0],
                   "half_size": [0.6, 0.4], "reflectance": [0.8, 0.8, 0.8]}] }"#,
        "unclipped.json",
    )
    .unwrap()
}

/// With multiview (lavapipe, asked for it), a layered stereo frame of the
/// stencil, clip-plane and stencil-first techniques is drawn in one render
/// pass ([`StereoMode::Multiview`]), and each layer is, byte for byte, what
/// the frame drawn per eye into two views holds. The background-fill
/// technique is drawn with multiview too, and its right layer is not
/// compared: its region fill is a full-screen triangle, which lavapipe's
/// clipper cuts (see [`unclipped_scene`]).
#[test]
fn multiview_layers_hold_what_per_eye_views_hold() {
    let Some(ctx) = multiview_context("multiview layers") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let scene = unclipped_scene();
    for technique in techniques(&ctx, "multiview layers") {
        let test = format!("unclipped {}", technique.name());
        let options = RenderOptions {
            technique,
            ..RenderOptions::default()
        };
        match technique {
            Technique::Texture => continue,
            Technique::Background => {
                let (report, _) = draw_layers(&ctx, &mut renderer, &scene, 0.2, &options)
                    .unwrap_or_else(|e| panic!("{test}: {e}"));
                assert_eq!(report.mode, StereoMode::Multiview, "{test}");
                continue;
            }
            _ => {}
        }
        let report = layers_equal_views(&ctx, &mut renderer, &test, &scene, &options)
            .unwrap_or_else(|| panic!("{test}: refused"));
        assert!(same_paths(&report), "{test}");
        assert_eq!(report.plan.passes().len(), 2, "{test}: the mirror's pass");
        assert_eq!(report.mode, StereoMode::Multiview, "{test}");
        assert!(report.multiview_offered, "{test}");
        eprintln!("{test}: Multiview, both layers equal the views");
    }
}

/// Without multiview (GL: llvmpipe has none; Vulkan: lavapipe's default
/// context does not ask for it) a layered frame of every technique is
/// drawn per eye, in the test scenes without spheres, and holds what two
/// views hold.
#[test]
fn layers_without_multiview_are_drawn_per_eye() {
    for (backend, ctx) in backends("per eye") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        for name in ["mirror-room", "portal-in-mirror", "tori"] {
            let mut scene = load_scene(name, WIDTH, HEIGHT);
            scene
                .objects
                .retain(|o| !matches!(o.shape, speculum_scene::Shape::Sphere { .. }));
            for technique in techniques(&ctx, name) {
                let test = format!("{name} {backend} {}", technique.name());
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                let Some(report) = layers_equal_views(&ctx, &mut renderer, &test, &scene, &options)
                else {
                    continue;
                };
                let expected = if ctx.capabilities().multiview && same_paths(&report) {
                    StereoMode::Multiview
                } else {
                    StereoMode::PerEye
                };
                assert_eq!(report.mode, expected, "{test}");
                assert_eq!(
                    report.multiview_offered,
                    ctx.capabilities().multiview,
                    "{test}"
                );
            }
        }
    }
}

/// What multiview cannot draw is drawn per eye into the layers even where
/// the device has it: the texture technique (a render pass per
/// reflection), 4x multisampling, and a glossy mirror (its reflection
/// rendered into a texture first); each such frame holds what two views
/// hold.
#[test]
fn layers_fall_back_to_per_eye_where_multiview_cannot_draw() {
    let Some(ctx) = multiview_context("per eye fallbacks") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let scene = unclipped_scene();
    let mut glossy = scene.clone();
    glossy.mirrors[0].roughness = 0.2;
    let texture = RenderOptions {
        technique: Technique::Texture,
        ..RenderOptions::default()
    };
    for (what, scene, options) in [
        ("texture technique", &scene, texture),
        ("glossy", &glossy, RenderOptions::default()),
    ] {
        let report = layers_equal_views(&ctx, &mut renderer, what, scene, &options);
        assert_eq!(report.map(|r| r.mode), Some(StereoMode::PerEye), "{what}");
    }
    // 4x: drawn per eye, each eye resolved into the renderer's texture and
    // copied into its layer.
    if require_or_skip(&ctx, Capability::Msaa4, "per eye msaa 4") {
        let msaa = RenderOptions {
            msaa: 4,
            ..RenderOptions::default()
        };
        let report = layers_equal_views(&ctx, &mut renderer, "msaa 4", &scene, &msaa);
        assert_eq!(report.map(|r| r.mode), Some(StereoMode::PerEye), "msaa 4");
    }
    // The same scene in one sample, opaque, with the stencil technique:
    // the fallbacks above are the options' and the mirror's.
    let report = layers_equal_views(
        &ctx,
        &mut renderer,
        "stencil",
        &scene,
        &RenderOptions::default(),
    );
    assert_eq!(report.map(|r| r.mode), Some(StereoMode::Multiview));
}
