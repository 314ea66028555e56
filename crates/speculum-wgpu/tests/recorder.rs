//! The plan executor's primitives (`Renderer::record_frame` + `Recorder`):
//! winding flip, the stencil mark / open / close sequence of one mirror,
//! depth reset under a scissor, and hardware clip distances. Expected pixels
//! are worked out by hand with the camera of `common` (eye at z = 5, fov 60,
//! 40 x 40 pixels, so ndc = 1.732051 * coordinate / depth and
//! px = 20 + 20 * ndc_x, py = 20 - 20 * ndc_y).

mod common;

use common::*;
use speculum::ScissorRect;
use speculum::glam::{Mat4, Vec3, Vec4};
use speculum_scene::Rgba8Image;
use speculum_wgpu::Renderer;
use speculum_wgpu::low_level::{
    BlendMode, CameraMatrices, CullMode, DepthOrder, DrawObject, DrawState, FrameSettings, Light,
    LoadMode, Mesh, PassUniforms, Recorder, RenderTarget, Shading, StencilMode,
};
use speculum_wgpu::testing::{Capability, require_or_skip, test_context_or_skip};

const W: u32 = 40;
const BACKGROUND: [f32; 3] = [0.2, 0.4, 0.8]; // levels 51, 102, 204

fn camera() -> CameraMatrices {
    CameraMatrices {
        view: view_from(Vec3::new(0.0, 0.0, 5.0)),
        projection: perspective_zero_to_one(1.0, 0.1, 100.0),
    }
}

fn render(
    renderer: &mut Renderer,
    objects: &[DrawObject],
    mirrors: &[DrawObject],
    passes: &[PassUniforms],
    body: impl FnOnce(&mut Recorder<'_>) -> Result<(), speculum_wgpu::GpuError>,
) -> Rgba8Image {
    let ctx = renderer.context().clone();
    let target = RenderTarget::new(&ctx, W, W, 1).unwrap();
    let scene = renderer.upload_scene(objects, mirrors).unwrap();
    let load = LoadMode::Clear {
        background: BACKGROUND,
        depth: DepthOrder::Standard,
    };
    renderer
        .record_frame(&target, &scene, passes, load, None, body)
        .unwrap();
    target.read_image(&ctx).unwrap()
}

#[test]
fn mirrored_view_with_flipped_winding_gives_the_mirror_image() {
    let Some(ctx) = test_context_or_skip("mirrored_view_with_flipped_winding") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let shading = Shading::Lambert(Light {
        direction_to_light: Vec3::new(-1.0, 2.0, 2.0),
        ambient: 0.2,
    });
    let objects = [
        DrawObject {
            mesh: Mesh::cuboid(Vec3::new(1.0, 0.5, 0.0), Vec3::splat(0.5)),
            color: [1.0, 0.6, 0.2],
        },
        DrawObject {
            mesh: Mesh::cuboid(Vec3::new(-1.2, -0.7, -1.0), Vec3::new(0.3, 0.6, 0.4)),
            color: [0.2, 0.5, 1.0],
        },
    ];
    let cam = camera();
    let settings = FrameSettings {
        background: BACKGROUND,
        shading,
        ..FrameSettings::new(W, W)
    };
    let direct = renderer.render_direct(&cam, &objects, &settings).unwrap();

    // view' = diag(-1, 1, 1) * view has det -1: the image is mirrored left to
    // right (pixel x -> W - 1 - x, since centres x + .5 map to W - (x + .5)),
    // and every front face now runs clockwise on screen.
    let mirrored_view = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * cam.view;
    let passes = [PassUniforms::new(
        mirrored_view,
        cam.projection,
        None,
        &shading,
    )];
    let draw = |flip: bool| {
        move |rec: &mut Recorder<'_>| {
            rec.use_pass(0)?;
            let state = DrawState {
                flip_winding: flip,
                ..DrawState::opaque(DepthOrder::Standard)
            };
            rec.draw_object(0, &state)?;
            rec.draw_object(1, &state)
        }
    };
    let flipped = render(&mut renderer, &objects, &[], &passes, draw(true));
    check_pixels("flipped_winding", &flipped, |x, y| {
        let p = direct.pixel(W - 1 - x, y).unwrap();
        Some(([p[0], p[1], p[2]], 1))
    });
    // Negative control: without the flip the back faces are drawn instead.
    let unflipped = render(&mut renderer, &objects, &[], &passes, draw(false));
    let differing = (0..W * W)
        .filter(|i| unflipped.pixel(i % W, i / W) != flipped.pixel(i % W, i / W))
        .count();
    assert!(
        differing > 50,
        "only {differing} pixels differ without the winding flip"
    );
}

#[test]
fn one_mirror_stencil_sequence_marks_opens_modulates_and_closes() {
    let Some(ctx) = test_context_or_skip("one_mirror_stencil_sequence") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let d = DepthOrder::Standard;
    // Mirror: the square x in [-1.5, -0.5], y in [-1, 1] at z = 0 (CCW seen
    // from +z). At depth 5: ndc x in [-0.5196, -0.1732] -> px [9.61, 16.54]
    // -> columns 10..=16; ndc y = +-0.3464 -> py [13.07, 26.93] -> rows 13..=26.
    let square = [
        Vec3::new(-1.5, -1.0, 0.0),
        Vec3::new(-0.5, -1.0, 0.0),
        Vec3::new(-0.5, 1.0, 0.0),
        Vec3::new(-1.5, 1.0, 0.0),
    ];
    let mirror = DrawObject {
        mesh: Mesh::polygon(&square, Vec3::Z).unwrap(),
        color: [0.6, 0.5, 1.0],
    };
    // Object 0, "inside the mirror": a bar x in [-3, 3], y in [-0.3, 0.3],
    // front at z = -0.75 (depth 5.75): ndc y = +-0.09037 -> py [18.19, 21.81]
    // -> rows 18..=21; ndc x = +-0.9037 -> columns 2..=37.
    let bar = DrawObject {
        mesh: Mesh::cuboid(Vec3::new(0.0, 0.0, -1.0), Vec3::new(3.0, 0.3, 0.25)),
        color: [0.0, 0.8, 0.0],
    };
    // Objects 1 and 2 cover the screen (front at depth 7.5 and 8.5).
    let red = DrawObject {
        mesh: Mesh::cuboid(Vec3::new(0.0, 0.0, -3.0), Vec3::new(10.0, 10.0, 0.5)),
        color: [1.0, 0.0, 0.0],
    };
    let blue = DrawObject {
        mesh: Mesh::cuboid(Vec3::new(0.0, 0.0, -4.0), Vec3::new(10.0, 10.0, 0.5)),
        color: [0.0, 0.0, 1.0],
    };
    let cam = camera();
    let passes = [PassUniforms::new(
        cam.view,
        cam.projection,
        None,
        &Shading::Unlit,
    )];
    let image = render(
        &mut renderer,
        &[bar, red, blue],
        &[mirror],
        &passes,
        |rec| {
            rec.use_pass(0)?;
            // 1 mark: stencil 0 -> 1 on the mirror, no colour, no depth write.
            let mark = DrawState {
                cull: CullMode::None,
                depth_compare: d.nearer_or_equal(),
                depth_write: false,
                stencil: Some(StencilMode::EQUAL_INCREMENT),
                color_write: false,
                ..DrawState::opaque(d)
            };
            rec.set_stencil_reference(0);
            rec.draw_mirror(0, &mark)?;
            // 2 open: far depth where stencil = 1.
            rec.set_stencil_reference(1);
            rec.reset_depth(d, Some(StencilMode::EQUAL))?;
            // 3 inside: the bar, only where stencil = 1.
            rec.draw_object(
                0,
                &DrawState {
                    stencil: Some(StencilMode::EQUAL),
                    ..DrawState::opaque(d)
                },
            )?;
            // 4 close: modulate by the reflectance, write the mirror's depth,
            // stencil 1 -> 0.
            let close = DrawState {
                cull: CullMode::None,
                depth_compare: d.nearer_or_equal(),
                stencil: Some(StencilMode::EQUAL_DECREMENT),
                blend: BlendMode::Modulate,
                ..DrawState::opaque(d)
            };
            rec.draw_mirror(0, &close)?;
            // Back at level 0: red where stencil = 0 and nearer than the stored
            // depth: everywhere but the mirror (its depth 5 beats 7.5).
            rec.set_stencil_reference(0);
            rec.draw_object(
                1,
                &DrawState {
                    stencil: Some(StencilMode::EQUAL),
                    ..DrawState::opaque(d)
                },
            )?;
            // Columns 0..=12 only: reset depth where stencil = 0, then blue.
            // Inside the mirror this happens only if step 4 decremented to 0.
            assert!(rec.set_scissor(ScissorRect {
                x: 0,
                y: 0,
                width: 13,
                height: W
            }));
            rec.reset_depth(d, Some(StencilMode::EQUAL))?;
            rec.draw_object(
                2,
                &DrawState {
                    stencil: Some(StencilMode::EQUAL),
                    ..DrawState::opaque(d)
                },
            )
        },
    );
    // Modulated levels: the 8-bit target holds 51/255 = 0.2, 102/255 = 0.4,
    // 204/255 = 0.8 exactly, so background * (0.6, 0.5, 1) = (0.12, 0.2, 0.8)
    // -> (31, 51, 204) and the bar (0, 0.8, 0) * (0.6, 0.5, 1) -> (0, 102, 0).
    let checked = check_pixels("one_mirror_stencil", &image, |x, y| {
        let in_mirror = (10..=16).contains(&x) && (13..=26).contains(&y);
        let near_mirror_edge = (9..=17).contains(&x) && (12..=27).contains(&y) && !in_mirror
            || in_mirror && (x == 10 || x == 16 || y == 13 || y == 26);
        let on_bar = (18..=21).contains(&y);
        let near_bar_edge = y == 17 || y == 18 || y == 21 || y == 22;
        if x <= 12 {
            Some(([0, 0, 255], 0)) // blue: the scissor is exactly columns 0..=12
        } else if near_mirror_edge || in_mirror && near_bar_edge {
            None
        } else if in_mirror && on_bar {
            Some(([0, 102, 0], 1))
        } else if in_mirror {
            Some(([31, 51, 204], 1))
        } else {
            Some(([255, 0, 0], 0))
        }
    });
    assert!(checked > 1200, "{checked}");
    // The blue columns include mirror pixels (columns 10 and 11 of rows
    // 14..=25): there the stencil was back to 0.
    assert_eq!(image.pixel(11, 20), Some([0, 0, 255, 255]));
}

#[test]
fn clip_distance_removes_the_negative_side_of_the_pass_plane() {
    let Some(ctx) = test_context_or_skip("clip_distance_removes_the_negative_side") else {
        return;
    };
    if !require_or_skip(
        &ctx,
        Capability::ClipDistances,
        "clip_distance_removes_the_negative_side",
    ) {
        return;
    }
    let mut renderer = Renderer::new(&ctx).unwrap();
    // A white box x in [-1, 1], y in [-0.5, 0.5], front z = 0.5 (depth 4.5):
    // ndc x = +-0.3849 -> px [12.3, 27.7]; ndc y = +-0.1925 -> rows 16..=23.
    // The plane x = 0, normal +x, keeps px >= 20: columns 20..=27.
    let white = DrawObject {
        mesh: Mesh::cuboid(Vec3::ZERO, Vec3::new(1.0, 0.5, 0.5)),
        color: [1.0; 3],
    };
    let cam = camera();
    let plane = Vec4::new(1.0, 0.0, 0.0, 0.0);
    let passes = [PassUniforms::new(
        cam.view,
        cam.projection,
        Some(plane),
        &Shading::Unlit,
    )];
    let draw = |clip: bool| {
        move |rec: &mut Recorder<'_>| {
            rec.use_pass(0)?;
            rec.draw_object(
                0,
                &DrawState {
                    clip_distance: clip,
                    ..DrawState::opaque(DepthOrder::Standard)
                },
            )
        }
    };
    let clipped = render(
        &mut renderer,
        std::slice::from_ref(&white),
        &[],
        &passes,
        draw(true),
    );
    check_pixels("clip_distance", &clipped, |x, y| match (x, y) {
        (21..=26, 17..=22) => Some(([255, 255, 255], 0)),
        (13..=18, 17..=22) => Some((levels(BACKGROUND), 0)),
        _ => None,
    });
    // Negative control: the same pass without the clip distance draws both halves.
    let whole = render(&mut renderer, &[white], &[], &passes, draw(false));
    assert_eq!(whole.pixel(15, 20), Some([255, 255, 255, 255]));
}

#[test]
fn recorder_rejects_out_of_range_indices_and_draws_before_use_pass() {
    let Some(ctx) = test_context_or_skip("recorder_rejects_out_of_range") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let target = RenderTarget::new(&ctx, 8, 8, 1).unwrap();
    let scene = renderer.upload_scene(&[], &[]).unwrap();
    let cam = camera();
    let passes = [PassUniforms::new(
        cam.view,
        cam.projection,
        None,
        &Shading::Unlit,
    )];
    let state = DrawState::opaque(DepthOrder::Standard);
    let load = LoadMode::Clear {
        background: BACKGROUND,
        depth: DepthOrder::Standard,
    };
    let e = renderer
        .record_frame(&target, &scene, &passes, load, None, |rec| {
            rec.reset_depth(DepthOrder::Standard, None)
        })
        .unwrap_err();
    assert!(e.to_string().contains("use_pass"), "{e}");
    let e = renderer
        .record_frame(&target, &scene, &passes, load, None, |rec| {
            rec.use_pass(0)?;
            rec.draw_object(0, &state)
        })
        .unwrap_err();
    assert!(e.to_string().contains("object 0"), "{e}");
    let e = renderer
        .record_frame(&target, &scene, &passes, load, None, |rec| rec.use_pass(1))
        .unwrap_err();
    assert!(e.to_string().contains("pass 1"), "{e}");
}
