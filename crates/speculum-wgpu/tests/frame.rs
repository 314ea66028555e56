//! The per-frame API (`Renderer::prepare` + `Renderer::draw`) on a device
//! and texture the caller owns: frames equal `render_scene` of the same
//! camera byte for byte, steady frames create no GPU object (counted by the
//! context's creation counter), sRGB and BGRA targets store what the
//! module docs of `src/frame/mod.rs` say, and bad targets or a scene
//! from another device are errors, with nothing recorded.
//!
//! Run on Vulkan (lavapipe) and GL (llvmpipe) where they exist.

mod common;

use common::reference::{backends, load_scene};
use speculum::glam::{Quat, Vec3};
use speculum_scene::Rgba8Image;
use speculum_scene::Scene;
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{
    CurvedMethod, CurvedOptions, FrameCamera, FrameTarget, GpuContext, GpuError, RenderOptions,
    Renderer, read_texture, render_scene, render_scene_curved,
};

const W: u32 = 96;
const H: u32 = 72;

/// The workspace's demo scene at W x H.
fn demo() -> Scene {
    let mut demo = Scene::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/demo.json"
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    demo.camera.width = W;
    demo.camera.height = H;
    demo
}

/// A texture the caller owns.
fn texture(
    ctx: &GpuContext,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    common::target_texture(ctx, (W, H), format, usage)
}

fn readable(ctx: &GpuContext, format: wgpu::TextureFormat) -> wgpu::Texture {
    common::readable_texture(ctx, (W, H), format)
}

/// The scene's camera turned about the vertical through its target by
/// `degrees`.
fn orbit(scene: &Scene, degrees: f32) -> FrameCamera {
    let c = scene.camera;
    let eye = c.target + Quat::from_axis_angle(Vec3::Y, degrees.to_radians()) * (c.eye - c.target);
    FrameCamera::look_at(eye, c.target, c.up, c.fov_y_deg, c.near, c.far).unwrap()
}

/// `scene` with its camera at `camera`'s eye, as a scene file would say.
fn with_eye(scene: &Scene, camera: &FrameCamera) -> Scene {
    let mut s = scene.clone();
    s.camera.eye = camera.eye();
    s
}

/// Draws one frame into `texture` and submits it; the error scope catches
/// anything wgpu reports for the whole frame.
fn draw(
    renderer: &mut Renderer,
    prepared: &mut speculum_wgpu::PreparedScene,
    view: &wgpu::TextureView,
    camera: &FrameCamera,
    options: &RenderOptions,
) -> Result<speculum_wgpu::FrameReport, GpuError> {
    let ctx = renderer.context().clone();
    ctx.scoped("test frame", |device| {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("test frame"),
        });
        let report = renderer.draw(
            &mut encoder,
            prepared,
            &FrameTarget::new(view),
            camera,
            options,
        );
        ctx.queue().submit([encoder.finish()]);
        report
    })?
}

fn first_difference(a: &Rgba8Image, b: &Rgba8Image) -> Option<(u32, u32, [u8; 4], [u8; 4])> {
    for y in 0..a.height() {
        for x in 0..a.width() {
            let (p, q) = (a.pixel(x, y)?, b.pixel(x, y)?);
            if p != q {
                return Some((x, y, p, q));
            }
        }
    }
    None
}

#[test]
fn frames_of_a_moving_camera_equal_render_scene_byte_for_byte() {
    // The demo scene (spheres, boxes, three mirrors, 5 bounces) and the
    // curved sphere-hall, whose sphere mirrors are ray cast.
    let demo = demo();
    let hall = load_scene("sphere-between-mirrors", W, H);
    for (backend, ctx) in backends("frames_equal_render_scene") {
        for (name, scene) in [("demo", &demo), ("sphere-between-mirrors", &hall)] {
            for technique in common::nested_techniques(&ctx) {
                for msaa in [1, 4] {
                    let options = RenderOptions {
                        technique,
                        msaa,
                        ..RenderOptions::default()
                    };
                    let mut renderer = Renderer::new(&ctx).unwrap();
                    let mut prepared = renderer.prepare(scene).unwrap();
                    let target = readable(&ctx, wgpu::TextureFormat::Rgba8Unorm);
                    let view = target.create_view(&Default::default());
                    for step in 0..4 {
                        let camera = orbit(scene, 7.0 * step as f32);
                        draw(&mut renderer, &mut prepared, &view, &camera, &options)
                            .unwrap_or_else(|e| panic!("{backend} {name} {technique:?}: {e}"));
                        let ours = read_texture(&ctx, &target).unwrap();
                        let want = render_scene(&ctx, &with_eye(scene, &camera), &options)
                            .unwrap()
                            .image;
                        assert!(
                            first_difference(&ours, &want).is_none(),
                            "{backend} {name} {technique:?} msaa {msaa} frame {step}: first \
                             difference (x, y, frame, render_scene) = {:?}",
                            first_difference(&ours, &want)
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn steady_frames_create_no_gpu_objects() {
    let demo = demo();
    let curved = load_scene("sphere-between-mirrors", W, H);
    for (backend, ctx) in backends("steady_frames_create_no_gpu_objects") {
        for (name, scene) in [("demo", &demo), ("sphere-between-mirrors", &curved)] {
            for technique in common::nested_techniques(&ctx) {
                for msaa in [1, 4] {
                    let options = RenderOptions {
                        technique,
                        msaa,
                        profile: true,
                        ..RenderOptions::default()
                    };
                    let mut renderer = Renderer::new(&ctx).unwrap();
                    let mut prepared = renderer.prepare(scene).unwrap();
                    let target = texture(
                        &ctx,
                        wgpu::TextureFormat::Bgra8UnormSrgb,
                        wgpu::TextureUsages::RENDER_ATTACHMENT,
                    );
                    let view = target.create_view(&Default::default());
                    let path: Vec<FrameCamera> =
                        (0..6).map(|k| orbit(scene, 3.0 * k as f32)).collect();
                    // The first round grows what the path needs: pipelines,
                    // uniform space, per-pass textures; the texture
                    // technique's bind groups of a texture that grew during
                    // the first round are made again in the second.
                    for _ in 0..2 {
                        for camera in &path {
                            draw(&mut renderer, &mut prepared, &view, camera, &options).unwrap();
                            renderer.read_timings().unwrap();
                        }
                    }
                    let before = ctx.created();
                    let mut uploads = 0;
                    for camera in &path {
                        let report =
                            draw(&mut renderer, &mut prepared, &view, camera, &options).unwrap();
                        renderer.read_timings().unwrap();
                        uploads += u64::from(report.meshes_uploaded);
                    }
                    let made = ctx.created().since(&before);
                    let label = format!("{backend} {name} {technique:?} msaa {msaa}");
                    // A frame whose eyes change a sphere's tessellation
                    // uploads the meshes again: one vertex and one index
                    // buffer. Nothing else is made, but the one texture view
                    // per frame that checks the target is alive.
                    assert_eq!(made.buffers, 2 * uploads, "{label}: {made:?}");
                    assert_eq!(made.textures, 0, "{label}: {made:?}");
                    assert_eq!(made.bind_groups, 0, "{label}: {made:?}");
                    assert_eq!(made.pipelines, 0, "{label}: {made:?}");
                    assert_eq!(
                        made.layouts + made.shader_modules + made.query_sets,
                        0,
                        "{label}"
                    );
                    assert_eq!(made.texture_views, path.len() as u64, "{label}: {made:?}");
                    eprintln!(
                        "{label}: {uploads} mesh uploads in {} steady frames",
                        path.len()
                    );
                }
            }
        }
    }
}

#[test]
fn the_same_camera_again_uploads_nothing() {
    // A camera that does not move: not even the meshes.
    let scene = load_scene("three-mirrors", W, H);
    for (backend, ctx) in backends("the_same_camera_again_uploads_nothing") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut prepared = renderer.prepare(&scene).unwrap();
        let target = readable(&ctx, wgpu::TextureFormat::Rgba8Unorm);
        let view = target.create_view(&Default::default());
        let camera = FrameCamera::of_scene(&scene.camera).unwrap();
        let options = RenderOptions::default();
        draw(&mut renderer, &mut prepared, &view, &camera, &options).unwrap();
        let before = ctx.created();
        for _ in 0..5 {
            let report = draw(&mut renderer, &mut prepared, &view, &camera, &options).unwrap();
            assert!(!report.meshes_uploaded, "{backend}");
        }
        let made = ctx.created().since(&before);
        assert_eq!(made.total() - made.texture_views, 0, "{backend}: {made:?}");
    }
}

/// sRGB encoding of a linear value in [0, 1] (IEC 61966-2-1).
fn srgb_encode(linear: f64) -> f64 {
    if linear <= 0.003_130_8 {
        12.92 * linear
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

#[test]
fn srgb_and_bgra_targets_store_what_the_docs_say() {
    // floor-mirror: one reflection, lit. The unorm target's bytes are
    // round(255 c) of the linear colour c; the sRGB target's are
    // round(255 srgb(c)). Blending in an sRGB target happens in linear, so
    // the two agree up to rounding: the unorm byte is c to within one level
    // (half a level where the reflection is stored before the mirror
    // modulates it, half where the result is), which srgb scales by its
    // slope (12.92 near black), and the sRGB byte is rounded itself (half a
    // level); hardware converts to sRGB within 0.6 of a level rather than
    // exactly (the tolerance Direct3D allows; lavapipe is 0.02 over the
    // exact bound): |srgb byte - 255 srgb(unorm byte / 255)| <= slope + 1.1.
    let scene = load_scene("floor-mirror", W, H);
    for (backend, ctx) in backends("srgb_and_bgra_targets") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut prepared = renderer.prepare(&scene).unwrap();
        let camera = FrameCamera::of_scene(&scene.camera).unwrap();
        let mut image = |format| {
            let target = readable(&ctx, format);
            let view = target.create_view(&Default::default());
            draw(
                &mut renderer,
                &mut prepared,
                &view,
                &camera,
                &RenderOptions::default(),
            )
            .unwrap();
            read_texture(&ctx, &target).unwrap()
        };
        let unorm = image(wgpu::TextureFormat::Rgba8Unorm);
        let bgra = image(wgpu::TextureFormat::Bgra8Unorm);
        assert!(
            first_difference(&unorm, &bgra).is_none(),
            "{backend}: BGRA differs"
        );
        let srgb = image(wgpu::TextureFormat::Rgba8UnormSrgb);
        let bgra_srgb = image(wgpu::TextureFormat::Bgra8UnormSrgb);
        assert!(
            first_difference(&srgb, &bgra_srgb).is_none(),
            "{backend}: BGRA sRGB differs"
        );
        let mut worst = 0.0f64;
        let mut changed = 0;
        for (u, s) in unorm
            .rgba()
            .chunks_exact(4)
            .zip(srgb.rgba().chunks_exact(4))
        {
            for c in 0..3 {
                let linear = f64::from(u[c]) / 255.0;
                let want = 255.0 * srgb_encode(linear);
                let slope = if linear <= 0.003_130_8 {
                    12.92
                } else {
                    1.055 / 2.4 * linear.powf(1.0 / 2.4 - 1.0)
                };
                let allowed = slope.min(12.92) + 1.1;
                let d = (f64::from(s[c]) - want).abs();
                worst = worst.max(d - allowed);
                changed += usize::from(s[c] != u[c]);
            }
        }
        assert!(
            worst <= 0.0,
            "{backend}: an sRGB byte is {worst} levels past its bound"
        );
        // The encoding did something: the scene's mid-tones brighten.
        assert!(
            changed > (W * H) as usize,
            "{backend}: only {changed} bytes changed"
        );
    }
}

#[test]
fn bad_targets_and_foreign_scenes_are_errors_with_nothing_recorded() {
    let scene = load_scene("floor-mirror", W, H);
    let contexts = backends("bad_targets_and_foreign_scenes");
    for (backend, ctx) in &contexts {
        let mut renderer = Renderer::new(ctx).unwrap();
        let mut prepared = renderer.prepare(&scene).unwrap();
        let camera = FrameCamera::of_scene(&scene.camera).unwrap();
        let options = RenderOptions::default();
        let refused = |renderer: &mut Renderer,
                       prepared: &mut speculum_wgpu::PreparedScene,
                       view: &wgpu::TextureView,
                       options: &RenderOptions| {
            ctx.scoped("refused frame", |device| {
                let mut encoder = device.create_command_encoder(&Default::default());
                let result = renderer.draw(
                    &mut encoder,
                    prepared,
                    &FrameTarget::new(view),
                    &camera,
                    options,
                );
                // Nothing was recorded: the empty encoder submits cleanly.
                ctx.queue().submit([encoder.finish()]);
                result
            })
            .unwrap_or_else(|e| panic!("{backend}: the refused frame recorded something: {e}"))
            .unwrap_err()
        };
        let float = texture(
            ctx,
            wgpu::TextureFormat::Rgba16Float,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let e = refused(
            &mut renderer,
            &mut prepared,
            &float.create_view(&Default::default()),
            &options,
        );
        assert!(
            matches!(&e, GpuError::InvalidTarget { reason } if reason.contains("Rgba16Float")),
            "{backend}: {e}"
        );
        let sampled_only = texture(
            ctx,
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let e = refused(
            &mut renderer,
            &mut prepared,
            &sampled_only.create_view(&Default::default()),
            &options,
        );
        assert!(
            matches!(&e, GpuError::InvalidTarget { reason } if reason.contains("RENDER_ATTACHMENT")),
            "{backend}: {e}"
        );
        // A view made while the texture lived, drawn into after it was
        // destroyed (a window's swap-chain texture after a resize).
        let destroyed = readable(ctx, wgpu::TextureFormat::Rgba8Unorm);
        let stale = destroyed.create_view(&Default::default());
        destroyed.destroy();
        let e = refused(&mut renderer, &mut prepared, &stale, &options);
        assert!(
            matches!(&e, GpuError::InvalidTarget { reason } if reason.contains("destroyed")),
            "{backend}: {e}"
        );
        let good = readable(ctx, wgpu::TextureFormat::Rgba8Unorm);
        let wrong_width = RenderOptions {
            width: Some(W + 1),
            ..options
        };
        let e = refused(
            &mut renderer,
            &mut prepared,
            &good.create_view(&Default::default()),
            &wrong_width,
        );
        assert!(
            matches!(&e, GpuError::InvalidInput { what, .. } if what.contains("width")),
            "{backend}: {e}"
        );
        // The same renderer still draws after the refusals.
        let view = good.create_view(&Default::default());
        draw(&mut renderer, &mut prepared, &view, &camera, &options).unwrap();
    }
    // A scene prepared on one device, drawn by a renderer on another.
    if let [(a, ctx_a), (b, ctx_b), ..] = contexts.as_slice() {
        let mut prepared = Renderer::new(ctx_a).unwrap().prepare(&scene).unwrap();
        let mut other = Renderer::new(ctx_b).unwrap();
        let target = readable(ctx_b, wgpu::TextureFormat::Rgba8Unorm);
        let view = target.create_view(&Default::default());
        let camera = FrameCamera::of_scene(&scene.camera).unwrap();
        let e = draw(
            &mut other,
            &mut prepared,
            &view,
            &camera,
            &RenderOptions::default(),
        )
        .unwrap_err();
        assert_eq!(e, GpuError::ForeignScene, "{a} scene on {b}");
    } else {
        eprintln!("SKIPPED: the foreign-scene check needs two devices (Vulkan and GL)");
    }
}

#[test]
fn curved_methods_prepared_once_draw_like_render_scene() {
    // The virtual-vertex method (one convex sphere mirror, stencil) and ray
    // casting of the same scene, from a prepared scene and a moved camera.
    let scene = load_scene("sphere-mirror", W, H);
    for (backend, ctx) in &backends("curved_methods_prepared_once") {
        for method in [CurvedMethod::Auto, CurvedMethod::RayCast] {
            // Auto draws this scene by virtual vertices, which clip by
            // clip distances (ray casting does not need them).
            if method == CurvedMethod::Auto
                && !require_or_skip(
                    ctx,
                    Capability::ClipDistances,
                    &format!("curved_methods_prepared_once {backend} virtual vertices"),
                )
            {
                continue;
            }
            let curved = CurvedOptions {
                method,
                ..CurvedOptions::default()
            };
            let options = RenderOptions::default();
            let mut renderer = Renderer::new(ctx).unwrap();
            let mut prepared = renderer.prepare_with(&scene, &curved).unwrap();
            let target = readable(ctx, wgpu::TextureFormat::Rgba8Unorm);
            let view = target.create_view(&Default::default());
            for step in 0..3 {
                let camera = orbit(&scene, 10.0 * step as f32);
                draw(&mut renderer, &mut prepared, &view, &camera, &options).unwrap();
                let ours = read_texture(ctx, &target).unwrap();
                let mut fresh = Renderer::new(ctx).unwrap();
                let want =
                    render_scene_curved(&mut fresh, &with_eye(&scene, &camera), &options, &curved)
                        .unwrap()
                        .image;
                assert!(
                    first_difference(&ours, &want).is_none(),
                    "{backend} {method:?} frame {step}: {:?}",
                    first_difference(&ours, &want)
                );
            }
        }
    }
}
