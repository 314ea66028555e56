//! The debug overlays ([`Overlay`]) against independent answers: the depth
//! overlay's colour at each pixel against the number of mirror bounces of
//! the reference tracer's ray through it, and an isolated pass against the
//! plain image (itself where the tracer's ray ends in that pass, the plain
//! image times `Overlay::DIM` elsewhere).

mod common;

use common::reference::{Reference, load_scene};
use speculum_scene::Rgba8Image;
use speculum_scene::trace::SurfaceId;
use speculum_scene::{Scene, Tracer};
use speculum_wgpu::testing::backends_or_skip;
use speculum_wgpu::{
    FrameCamera, FrameTarget, GpuContext, Overlay, RenderOptions, Renderer, read_texture,
};

const W: u32 = 160;
const H: u32 = 120;

/// One frame of `scene`'s camera: the image and the plan it drew.
fn frame(
    ctx: &GpuContext,
    scene: &Scene,
    options: &RenderOptions,
) -> (Rgba8Image, speculum::plan::Plan) {
    let mut renderer = Renderer::new(ctx).unwrap();
    let mut prepared = renderer.prepare(scene).unwrap();
    let size = (scene.camera.width, scene.camera.height);
    let texture = common::readable_texture(ctx, size, wgpu::TextureFormat::Rgba8Unorm);
    let view = texture.create_view(&Default::default());
    let camera = FrameCamera::of_scene(&scene.camera).unwrap();
    let mut encoder = ctx
        .device()
        .create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    let report = renderer
        .draw(
            &mut encoder,
            &mut prepared,
            &FrameTarget::new(&view),
            &camera,
            options,
        )
        .unwrap();
    ctx.queue().submit([encoder.finish()]);
    (read_texture(ctx, &texture).unwrap(), report.plan)
}

/// The planar mirrors the tracer's ray through each pixel centre reflects
/// off, in order (the mirror path of the pass that draws the pixel).
fn traced_paths(scene: &Scene) -> Vec<Vec<usize>> {
    let tracer = Tracer::new(scene);
    let (w, h) = (scene.camera.width, scene.camera.height);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            tracer
                .trace_pixel(x, y)
                .bounces
                .iter()
                .filter_map(|b| match b.surface {
                    SurfaceId::Mirror(m) => Some(m),
                    _ => None,
                })
                .collect()
        })
        .collect()
}

fn rgb(c: [f32; 3]) -> [u8; 3] {
    c.map(|v| (v * 255.0).round() as u8)
}

#[test]
fn the_depth_overlay_shows_the_depth_the_tracer_reaches_at_each_pixel() {
    for name in ["corridor", "mirror-room", "three-mirrors"] {
        let scene = load_scene(name, W, H);
        let reference = Reference::trace(&scene);
        let paths = traced_paths(&scene);
        // The palette must tell every depth reached here apart.
        let deepest = paths.iter().map(Vec::len).max().unwrap();
        assert!(
            deepest >= 2,
            "{name}: the test needs reflections of reflections"
        );
        for (backend, ctx) in backends_or_skip("the_depth_overlay_shows_the_traced_depth") {
            for technique in common::nested_techniques(&ctx) {
                let options = RenderOptions {
                    technique,
                    overlay: Overlay::Depth,
                    ..RenderOptions::default()
                };
                let (image, _) = frame(&ctx, &scene, &options);
                let (mut compared, mut agree) = (0usize, 0usize);
                let mut seen = vec![false; Overlay::PALETTE.len()];
                for (i, path) in paths.iter().enumerate() {
                    if reference.edge[i] {
                        continue;
                    }
                    let (x, y) = (i as u32 % W, i as u32 / W);
                    let got = image.pixel(x, y).unwrap();
                    let want = rgb(Overlay::depth_color(path.len()));
                    compared += 1;
                    if got[..3] == want {
                        agree += 1;
                        seen[path.len().min(Overlay::PALETTE.len() - 1)] = true;
                    }
                }
                let fraction = agree as f64 / compared as f64;
                eprintln!(
                    "{backend} {name} {technique:?}: depth overlay = traced depth on {agree} of \
                     {compared} non-edge pixels"
                );
                assert!(
                    fraction >= 0.995,
                    "{backend} {name} {technique:?}: the depth overlay agrees with the tracer's \
                     bounce count on {:.2} % of {compared} non-edge pixels",
                    100.0 * fraction
                );
                assert!(
                    seen[0] && seen[1] && seen[2],
                    "{name}: depths 0, 1 and 2 all shown"
                );
            }
        }
    }
}

#[test]
fn an_isolated_pass_is_as_drawn_and_every_other_pass_dimmed() {
    let scene = load_scene("corridor", W, H);
    let reference = Reference::trace(&scene);
    let paths = traced_paths(&scene);
    for (backend, ctx) in backends_or_skip("an_isolated_pass_is_as_drawn") {
        for technique in common::nested_techniques(&ctx) {
            let plain_options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let (plain, plan) = frame(&ctx, &scene, &plain_options);
            // A pass two reflections deep: its parent's and children's
            // pixels are dimmed around it.
            let chosen = plan
                .passes()
                .iter()
                .find(|p| p.depth() == 2 && !p.children.is_empty())
                .expect("the corridor has a pass two deep with children");
            let options = RenderOptions {
                overlay: Overlay::Isolate(chosen.id),
                ..plain_options
            };
            let (isolated, _) = frame(&ctx, &scene, &options);
            let (mut inside, mut outside, mut bad) = (0usize, 0usize, 0usize);
            for (i, path) in paths.iter().enumerate() {
                if reference.edge[i] {
                    continue;
                }
                let (x, y) = (i as u32 % W, i as u32 / W);
                let (p, q) = (plain.pixel(x, y).unwrap(), isolated.pixel(x, y).unwrap());
                let ok = if *path == chosen.mirror_path {
                    inside += 1;
                    p == q
                } else {
                    outside += 1;
                    // The pass's own colour times DIM, stored in 8 bits at
                    // each level: within 2 levels of the plain pixel's.
                    (0..3).all(|c| (f32::from(p[c]) * Overlay::DIM - f32::from(q[c])).abs() <= 2.0)
                };
                bad += usize::from(!ok);
            }
            assert!(
                inside > 50 && outside > 50,
                "{inside} inside, {outside} outside"
            );
            let fraction = 1.0 - bad as f64 / (inside + outside) as f64;
            eprintln!(
                "{backend} {technique:?}: isolating pass {}: {bad} wrong of {} ({inside} inside)",
                chosen.id,
                inside + outside
            );
            assert!(
                fraction >= 0.995,
                "{backend} {technique:?}: isolating pass {} ({:?}) is right on {:.2} % of the \
                 non-edge pixels ({inside} in the pass, {outside} outside)",
                chosen.id,
                chosen.mirror_path,
                100.0 * fraction
            );
        }
    }
}
