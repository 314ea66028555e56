//! Occlusion queries between frames (`RenderOptions::occlusion_queries`):
//! a reflection whose mirror showed no sample in the previous frame is
//! skipped without changing a pixel; a mirror that comes into view is drawn
//! without its reflection (black) for one frame, then with it; steady
//! frames with queries create no GPU object; other techniques refuse them.
//!
//! The scene: two mirrors on the back wall, the right one behind a wall of
//! one box. The planner's own occlusion pruning is off here
//! (`occlusion: false`), so the hidden mirror's pass is planned and only
//! the queries can skip it. Run on Vulkan (lavapipe) and GL (llvmpipe)
//! where they exist.

mod common;

use common::reference::backends;
use speculum::glam::Vec3;
use speculum_scene::Rgba8Image;
use speculum_scene::Scene;
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{
    FrameCamera, FrameReport, FrameTarget, GpuContext, GpuError, PreparedScene, RenderOptions,
    Renderer, Technique, read_texture,
};

const W: u32 = 128;
const H: u32 = 96;

fn scene() -> Scene {
    Scene::from_json_str(
        r#"{
  "camera": {"eye": [0, 1.5, 6], "target": [0, 1, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.05, "far": 100, "width": 128, "height": 96},
  "background": [0.2, 0.3, 0.5], "max_bounces": 2,
  "shading": "lambert", "light": {"direction_to_light": [0.3, 1, 0.6], "ambient": 0.3},
  "objects": [
    {"kind": "box", "center": [0, -0.05, 0], "half_extents": [6, 0.05, 6], "color": [0.8, 0.75, 0.7]},
    {"kind": "box", "center": [1.5, 1.2, -1], "half_extents": [1.4, 1.2, 0.1], "color": [0.6, 0.6, 0.65]},
    {"kind": "sphere", "center": [-1, 0.5, 2], "radius": 0.5, "color": [0.9, 0.2, 0.2]},
    {"kind": "box", "center": [1.5, 0.4, 1.5], "half_extents": [0.4, 0.4, 0.4], "color": [0.2, 0.8, 0.3]},
    {"kind": "sphere", "center": [3.5, 0.6, -2], "radius": 0.6, "color": [0.9, 0.8, 0.1]}
  ],
  "mirrors": [
    {"center": [-1.5, 1.2, -3], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [1, 0.8],
     "reflectance": [0.85, 0.85, 0.85]},
    {"center": [1.5, 1.2, -3], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [1, 0.8],
     "reflectance": [0.8, 0.85, 0.9]}
  ]
}"#,
        "occlusion-queries.json",
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// The camera of the scene file: the right mirror is behind the wall.
fn hidden_view() -> FrameCamera {
    FrameCamera::look_at(
        Vec3::new(0.0, 1.5, 6.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::Y,
        60.0,
        0.05,
        100.0,
    )
    .unwrap()
}

/// Between the wall and the back wall: both mirrors in view.
fn open_view() -> FrameCamera {
    FrameCamera::look_at(
        Vec3::new(4.5, 1.5, -1.6),
        Vec3::new(0.0, 1.2, -3.0),
        Vec3::Y,
        70.0,
        0.05,
        100.0,
    )
    .unwrap()
}

fn options(queries: bool) -> RenderOptions {
    RenderOptions {
        occlusion: false,
        occlusion_queries: queries,
        ..RenderOptions::default()
    }
}

struct Target {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

fn target(ctx: &GpuContext) -> Target {
    let texture = common::readable_texture(ctx, (W, H), wgpu::TextureFormat::Rgba8Unorm);
    let view = texture.create_view(&Default::default());
    Target { texture, view }
}

/// Draws a frame, submits it, waits for it and reads it back.
fn frame(
    renderer: &mut Renderer,
    prepared: &mut PreparedScene,
    target: &Target,
    camera: &FrameCamera,
    options: &RenderOptions,
) -> Result<(FrameReport, Rgba8Image), GpuError> {
    let ctx = renderer.context().clone();
    let report = ctx.scoped("occlusion query frame", |device| {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("occlusion query frame"),
        });
        let report = renderer.draw(
            &mut encoder,
            prepared,
            &FrameTarget::new(&target.view),
            camera,
            options,
        );
        ctx.queue().submit([encoder.finish()]);
        report
    })??;
    ctx.wait_idle()?;
    Ok((report, read_texture(&ctx, &target.texture)?))
}

/// The pixels where `a` and `b` differ.
fn differences(a: &Rgba8Image, b: &Rgba8Image) -> Vec<(u32, u32, [u8; 4], [u8; 4])> {
    let mut out = Vec::new();
    for y in 0..a.height() {
        for x in 0..a.width() {
            let (p, q) = (a.pixel(x, y).unwrap(), b.pixel(x, y).unwrap());
            if p != q {
                out.push((x, y, p, q));
            }
        }
    }
    out
}

#[test]
fn hidden_reflections_are_skipped_and_a_mirror_coming_into_view_is_black_for_one_frame() {
    let scene = scene();
    for (backend, ctx) in backends("occlusion queries") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut with = renderer.prepare(&scene).unwrap();
        let mut without = renderer.prepare(&scene).unwrap();
        let t = target(&ctx);
        let (hidden, open) = (hidden_view(), open_view());
        let (plain, reference) =
            frame(&mut renderer, &mut without, &t, &hidden, &options(false)).unwrap();
        assert_eq!(plain.skipped, 0);

        // Frame 1: no results yet, everything drawn.
        let (report, image) = frame(&mut renderer, &mut with, &t, &hidden, &options(true)).unwrap();
        assert_eq!(report.passes, plain.passes, "{backend}");
        assert_eq!(report.skipped, 0, "{backend}: skipped with no results");
        assert!(
            differences(&image, &reference).is_empty(),
            "{backend}: frame 1"
        );

        // Frame 2: the right mirror passed no sample in frame 1: its pass
        // (and everything below it) is skipped, and no pixel changes.
        let (report, image) = frame(&mut renderer, &mut with, &t, &hidden, &options(true)).unwrap();
        assert!(
            report.skipped >= 1,
            "{backend}: nothing skipped: {report:?}"
        );
        assert!(
            report.skipped < report.passes - 1,
            "{backend}: the visible mirror was skipped"
        );
        let diff = differences(&image, &reference);
        assert!(
            diff.is_empty(),
            "{backend}: frame 2 differs at {:?}",
            diff.first()
        );
        eprintln!(
            "{backend}: {} passes, {} skipped behind the wall",
            report.passes, report.skipped
        );

        // Frame 3, the camera past the wall: the results still say hidden,
        // so the right mirror shows without its reflection (black) there,
        // and nowhere else differs.
        let (_, open_reference) =
            frame(&mut renderer, &mut without, &t, &open, &options(false)).unwrap();
        let (report, image) = frame(&mut renderer, &mut with, &t, &open, &options(true)).unwrap();
        assert!(report.skipped >= 1, "{backend}: frame 3 skipped nothing");
        let diff = differences(&image, &open_reference);
        assert!(
            diff.len() > 100,
            "{backend}: only {} pixels differ where the mirror came into view",
            diff.len()
        );
        for &(x, y, got, _) in &diff {
            assert_eq!(got, [0, 0, 0, 255], "{backend}: ({x}, {y}) is not black");
        }

        // Frame 4: the mirror passed samples in frame 3, so its reflection
        // is back: the frame equals the one drawn without queries.
        let (report, image) = frame(&mut renderer, &mut with, &t, &open, &options(true)).unwrap();
        assert_eq!(report.skipped, 0, "{backend}: frame 4 {report:?}");
        let diff = differences(&image, &open_reference);
        assert!(
            diff.is_empty(),
            "{backend}: frame 4 differs at {:?}",
            diff.first()
        );
    }
}

/// Encoders dropped without being submitted tie up the three readback
/// buffers: while none is free a frame counts and skips nothing (it draws
/// everything, so no stale result can hide a mirror), and after 16 draws
/// the lost buffers are made anew and skipping resumes.
#[test]
fn dropped_encoders_skip_nothing_until_their_buffers_are_made_anew() {
    let scene = scene();
    for (backend, ctx) in backends("dropped encoders with occlusion queries") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut prepared = renderer.prepare(&scene).unwrap();
        let mut without = renderer.prepare(&scene).unwrap();
        let t = target(&ctx);
        let camera = hidden_view();
        let (_, reference) =
            frame(&mut renderer, &mut without, &t, &camera, &options(false)).unwrap();
        for _ in 0..2 {
            frame(&mut renderer, &mut prepared, &t, &camera, &options(true)).unwrap();
        }
        for _ in 0..3 {
            let mut encoder = ctx.device().create_command_encoder(&Default::default());
            renderer
                .draw(
                    &mut encoder,
                    &mut prepared,
                    &FrameTarget::new(&t.view),
                    &camera,
                    &options(true),
                )
                .unwrap();
            drop(encoder);
        }
        let (report, image) =
            frame(&mut renderer, &mut prepared, &t, &camera, &options(true)).unwrap();
        assert_eq!(
            report.skipped, 0,
            "{backend}: skipped with every buffer lost"
        );
        assert!(differences(&image, &reference).is_empty(), "{backend}");
        let mut last = report;
        for _ in 0..24 {
            (last, _) = frame(&mut renderer, &mut prepared, &t, &camera, &options(true)).unwrap();
        }
        assert!(
            last.skipped >= 1,
            "{backend}: skipping never resumed: {last:?}"
        );
    }
}

#[test]
fn steady_frames_with_queries_create_no_gpu_objects() {
    let scene = scene();
    for (backend, ctx) in backends("steady frames with occlusion queries") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut prepared = renderer.prepare(&scene).unwrap();
        let t = target(&ctx);
        let cameras = [hidden_view(), open_view()];
        for k in 0..6 {
            frame(
                &mut renderer,
                &mut prepared,
                &t,
                &cameras[k % 2],
                &options(true),
            )
            .unwrap();
        }
        let before = ctx.created();
        let mut uploads = 0;
        for k in 0..6 {
            let ctx = renderer.context().clone();
            ctx.scoped("steady frame", |device| {
                let mut encoder = device.create_command_encoder(&Default::default());
                let report = renderer
                    .draw(
                        &mut encoder,
                        &mut prepared,
                        &FrameTarget::new(&t.view),
                        &cameras[k % 2],
                        &options(true),
                    )
                    .unwrap();
                uploads += u64::from(report.meshes_uploaded);
                ctx.queue().submit([encoder.finish()]);
            })
            .unwrap();
        }
        ctx.wait_idle().unwrap();
        let made = ctx.created().since(&before);
        // The one texture view per frame that checks the target is alive,
        // and a vertex and an index buffer when the new eye changes a
        // sphere's tessellation; nothing for the queries.
        assert_eq!(made.buffers, 2 * uploads, "{backend}: {made:?}");
        assert_eq!(made.query_sets, 0, "{backend}: {made:?}");
        assert_eq!(made.texture_views, 6, "{backend}: {made:?}");
        assert_eq!(made.total(), 6 + 2 * uploads, "{backend}: {made:?}");
    }
}

#[test]
fn other_techniques_refuse_occlusion_queries() {
    let scene = scene();
    for (backend, ctx) in backends("occlusion query refusals") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        let mut prepared = renderer.prepare(&scene).unwrap();
        let t = target(&ctx);
        // Clip-planes where the device can draw it at all: without clip
        // distances it is refused for that first.
        let others = Technique::ALL.into_iter().filter(|&t| {
            t != Technique::Stencil
                && (t != Technique::ClipPlanes
                    || require_or_skip(&ctx, Capability::ClipDistances, "clip-planes refusal"))
        });
        for technique in others {
            let err = frame(
                &mut renderer,
                &mut prepared,
                &t,
                &hidden_view(),
                &RenderOptions {
                    technique,
                    ..options(true)
                },
            )
            .unwrap_err();
            let message = err.to_string();
            assert!(
                message.contains("occlusion_queries") && message.contains("stencil technique"),
                "{backend} {technique:?}: {message}"
            );
        }
    }
}
