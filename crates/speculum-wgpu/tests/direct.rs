//! `Renderer::render_direct` against numbers worked out by hand and an
//! independent ray caster. Runs on whichever backend WGPU_BACKEND names.

mod common;

use common::*;
use speculum::glam::Vec3;
use speculum_wgpu::low_level::{
    CameraMatrices, DepthOrder, DrawObject, FrameSettings, Light, Mesh, Shading, SphereTessellation,
};
use speculum_wgpu::testing::{Capability, require_or_skip, test_context_or_skip};
use speculum_wgpu::{GpuError, Renderer};

const BACKGROUND: [f32; 3] = [0.2, 0.4, 0.6]; // levels 51, 102, 153 exactly

fn lambert() -> Shading {
    // L = (-1, 2, 2) / 3, ambient 0.2.
    Shading::Lambert(Light {
        direction_to_light: Vec3::new(-1.0, 2.0, 2.0),
        ambient: 0.2,
    })
}

/// The box of the head-on test: centre (1, 0.5, 0), half extents 0.5, so
/// x in [0.5, 1.5], y in [0, 1], z in [-0.5, 0.5]; colour (1, 0.6, 0.2).
fn head_on_box() -> DrawObject {
    DrawObject {
        mesh: Mesh::cuboid(Vec3::new(1.0, 0.5, 0.0), Vec3::splat(0.5)),
        color: [1.0, 0.6, 0.2],
    }
}

fn head_on(samples: u32) {
    let name = format!("head_on_box_msaa{samples}");
    let Some(ctx) = test_context_or_skip(&name) else {
        return;
    };
    if samples == 4 && !require_or_skip(&ctx, Capability::Msaa4, &name) {
        return;
    }
    let mut renderer = Renderer::new(&ctx).unwrap();
    let (w, h) = (64u32, 48u32);
    let camera = CameraMatrices {
        view: view_from(Vec3::new(0.0, 0.0, 5.0)),
        projection: perspective_zero_to_one(w as f32 / h as f32, 0.1, 100.0),
    };
    let settings = FrameSettings {
        samples,
        background: BACKGROUND,
        shading: lambert(),
        ..FrameSettings::new(w, h)
    };
    let image = renderer
        .render_direct(&camera, &[head_on_box()], &settings)
        .unwrap();

    // Derivation. f = sqrt 3, a = 4/3, f/a = 1.299038. Pixel centre (i + .5,
    // j + .5) has ndc x = (i + .5) / 32 - 1, ndc y = 1 - (j + .5) / 24.
    // Front face z = 0.5, at depth 4.5: ndc x = 1.299038 x / 4.5 over
    // x in [0.5, 1.5] is [0.14434, 0.43301] -> px [36.62, 45.86] -> columns 37..=45;
    // ndc y = 1.732051 y / 4.5 over [0, 1] is [0, 0.38490] -> px [14.76, 24] ->
    // rows 15..=23. Its normal is +z: dot(N, L) = 2/3, shade 0.2 + 0.8 * 2/3
    // = 0.73333: colour (0.73333, 0.44, 0.14667) -> (187, 112, 37).
    // The left face (x = 0.5, normal -x) is seen from the eye at x = 0: the
    // ray through column 36 (ndc x = 0.140625) meets x = 0.5 at depth
    // 0.649519 / 0.140625 = 4.6188 (z = 0.381, on the face) where ndc y
    // = 0.375 y -> px [15, 24] -> rows 15..=23. dot(N, L) = 1/3, shade
    // 0.2 + 0.8 / 3 = 0.46667: (119, 71, 24). Top (+y) and bottom (y = 0,
    // edge-on) faces are not seen; nothing lies outside columns 36..=45 and
    // rows 15..=23.
    let front = [187u8, 112, 37];
    let left = [119u8, 71, 24];
    let bg = levels(BACKGROUND);
    let checked = check_pixels(&name, &image, |x, y| {
        let rows = 15..=23;
        let interior = (38..=44).contains(&x) && (16..=22).contains(&y);
        // With one sample, the edge pixels too: their centres are >= 0.12 px
        // inside the face (column 45.5 vs 45.86 is the tightest; the left face
        // column 36.5 is 0.12 px inside its span [35.78, 36.62]).
        let face = samples == 1 && (37..=45).contains(&x) && rows.contains(&y);
        if interior || face {
            Some((front, 1))
        } else if samples == 1 && x == 36 && rows.contains(&y) {
            Some((left, 1))
        } else if !(35..=46).contains(&x) || !(14..=24).contains(&y) {
            Some((bg, 0))
        } else {
            None // within a pixel of an edge, anti-aliased with 4 samples
        }
    });
    assert!(checked > 64 * 48 - 12 * 11);
}

#[test]
fn head_on_box_single_sample() {
    head_on(1);
}

#[test]
fn head_on_box_msaa4() {
    head_on(4);
}

#[test]
fn sphere_matches_an_independent_ray_caster() {
    let Some(ctx) = test_context_or_skip("sphere_matches_an_independent_ray_caster") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let (w, h) = (96u32, 72u32);
    let aspect = w as f32 / h as f32;
    let eye = Vec3::new(0.0, 0.0, 5.0);
    let camera = CameraMatrices {
        view: view_from(eye),
        projection: perspective_zero_to_one(aspect, 0.1, 100.0),
    };
    let (center, radius, color) = (Vec3::new(-0.8, -0.3, 0.0), 0.9f32, [0.3f32, 0.9, 0.5]);
    let sphere = DrawObject {
        mesh: Mesh::uv_sphere(center, radius, SphereTessellation::default()).unwrap(),
        color,
    };
    let settings = FrameSettings {
        background: BACKGROUND,
        shading: lambert(),
        ..FrameSettings::new(w, h)
    };
    let image = renderer
        .render_direct(&camera, &[sphere], &settings)
        .unwrap();

    // Independent ray cast: the ray from the eye through pixel centre
    // (i + .5, j + .5) has view (= world, the view is a translation)
    // direction (ndc_x a / f, ndc_y / f, -1).
    let l = Vec3::new(-1.0, 2.0, 2.0).normalize();
    // One pixel at the sphere's depth (5) spans 2 * 5 * tan(30 deg) / 72
    // = 0.0802 world units; pixels whose ray passes within 1.5 px of the
    // silhouette are not checked.
    let px = 2.0 * 5.0 / F / h as f32;
    let inside = std::cell::Cell::new(0usize);
    let checked = check_pixels("sphere_ray_cast", &image, |i, j| {
        let ndc_x = (i as f32 + 0.5) / w as f32 * 2.0 - 1.0;
        let ndc_y = 1.0 - (j as f32 + 0.5) / h as f32 * 2.0;
        let d = Vec3::new(ndc_x * aspect / F, ndc_y / F, -1.0).normalize();
        let oc = eye - center;
        let b = oc.dot(d);
        let miss_distance = (oc - d * b).length(); // closest approach to the centre
        if (miss_distance - radius).abs() < 1.5 * px {
            return None;
        }
        if miss_distance > radius {
            return Some((levels(BACKGROUND), 0));
        }
        let t = -b - (radius * radius - miss_distance * miss_distance).sqrt();
        let n = (eye + d * t - center) / radius;
        let shade = 0.2 + 0.8 * n.dot(l).max(0.0);
        inside.set(inside.get() + 1);
        Some((levels(color.map(|c| c * shade)), 2))
    });
    // The sphere's image has a radius of about 0.9 / 5 * sqrt(3) * 36 = 11 px:
    // about 380 pixels, of which those 1.5 px inside the rim are checked.
    assert!(
        inside.get() > 200,
        "only {} sphere pixels checked",
        inside.get()
    );
    // Unchecked: the 3 px band around the rim, about 2 pi 11 * 3 = 210 pixels.
    assert!(checked > (w * h) as usize - 300, "{checked}");
}

#[test]
fn nearer_box_hides_farther_one_with_both_depth_orders() {
    let Some(ctx) = test_context_or_skip("nearer_box_hides_farther_one") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let (w, h) = (40u32, 40u32);
    let view = view_from(Vec3::new(0.0, 0.0, 5.0));
    // Drawn far first, then near, then far again: only the depth test can
    // make the near box win at the centre.
    let far = DrawObject {
        mesh: Mesh::cuboid(Vec3::new(0.0, 0.0, -2.0), Vec3::splat(1.0)),
        color: [0.0, 0.0, 1.0],
    };
    let near = DrawObject {
        mesh: Mesh::cuboid(Vec3::new(0.0, 0.0, 1.0), Vec3::splat(0.3)),
        color: [1.0, 0.0, 0.0],
    };
    let objects = [far.clone(), near, far];
    let mut centre = Vec::new();
    for (depth, projection) in [
        (
            DepthOrder::Standard,
            perspective_zero_to_one(1.0, 0.1, 50.0),
        ),
        (DepthOrder::Reversed, perspective_reversed(1.0, 0.1, 50.0)),
    ] {
        let settings = FrameSettings {
            depth,
            ..FrameSettings::new(w, h)
        };
        let image = renderer
            .render_direct(&CameraMatrices { view, projection }, &objects, &settings)
            .unwrap();
        // The near box's front face (z = 1.3, depth 3.7) spans ndc
        // +-1.732 * 0.3 / 3.7 = +-0.1404 -> px 20 +- 2.81: columns and rows
        // 18..=21 are red; the far box (front z = -1, depth 6) spans
        // +-0.2887 -> px 20 +- 5.77: columns 15..=24 show blue around it.
        check_pixels(&format!("occlusion_{depth:?}"), &image, |x, y| {
            let red = (18..=21).contains(&x) && (18..=21).contains(&y);
            let blue_ring =
                (15..=24).contains(&x) && (15..=24).contains(&y) && !(17..=22).contains(&x);
            if red {
                Some(([255, 0, 0], 0))
            } else if blue_ring {
                Some(([0, 0, 255], 0))
            } else {
                None
            }
        });
        centre.push(image.pixel(20, 20).unwrap());
    }
    // Negative control: the reversed projection with the standard depth test
    // keeps the farther surface, so the depth order really is used.
    let wrong = FrameSettings {
        depth: DepthOrder::Standard,
        ..FrameSettings::new(w, h)
    };
    let image = renderer
        .render_direct(
            &CameraMatrices {
                view,
                projection: perspective_reversed(1.0, 0.1, 50.0),
            },
            &objects,
            &wrong,
        )
        .unwrap();
    assert_ne!(image.pixel(20, 20).unwrap(), centre[0]);
}

#[test]
fn profiler_times_the_direct_pass_where_timestamps_exist() {
    let Some(ctx) = test_context_or_skip("profiler_times_the_direct_pass") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let settings = FrameSettings {
        profile: true,
        ..FrameSettings::new(16, 16)
    };
    let camera = CameraMatrices {
        view: view_from(Vec3::new(0.0, 0.0, 5.0)),
        projection: perspective_zero_to_one(1.0, 0.1, 100.0),
    };
    renderer
        .render_direct(&camera, &[head_on_box()], &settings)
        .unwrap();
    if !ctx.capabilities().timestamps {
        assert!(renderer.last_timings().is_empty());
        eprintln!(
            "SKIPPED: timing check: {} has no TIMESTAMP_QUERY",
            ctx.describe()
        );
        return;
    }
    let timings = renderer.last_timings();
    assert_eq!(timings.len(), 1, "{timings:?}");
    assert_eq!(timings[0].label, "direct");
    assert!(
        timings[0].nanoseconds > 0.0 && timings[0].nanoseconds.is_finite(),
        "{timings:?}"
    );
    // A frame without profiling clears them.
    let plain = FrameSettings::new(16, 16);
    renderer
        .render_direct(&camera, &[head_on_box()], &plain)
        .unwrap();
    assert!(renderer.last_timings().is_empty());
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let Some(ctx) = test_context_or_skip("bad_input_is_an_error_not_a_panic") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    let camera = CameraMatrices {
        view: view_from(Vec3::new(0.0, 0.0, 5.0)),
        projection: perspective_zero_to_one(1.0, 0.1, 100.0),
    };
    let objects = [head_on_box()];
    let zero = renderer.render_direct(&camera, &objects, &FrameSettings::new(0, 10));
    assert!(
        matches!(zero, Err(GpuError::InvalidSize { width: 0, .. })),
        "{zero:?}"
    );
    let huge = renderer.render_direct(&camera, &objects, &FrameSettings::new(1 << 20, 4));
    assert!(
        matches!(huge, Err(GpuError::InvalidSize { .. })),
        "{huge:?}"
    );
    let msaa2 = FrameSettings {
        samples: 2,
        ..FrameSettings::new(8, 8)
    };
    assert!(matches!(
        renderer.render_direct(&camera, &objects, &msaa2),
        Err(GpuError::UnsupportedMsaa { samples: 2 })
    ));
    let mut nan = camera;
    nan.view.x_axis.x = f32::NAN;
    let e = renderer
        .render_direct(&nan, &objects, &FrameSettings::new(8, 8))
        .unwrap_err();
    assert!(e.to_string().contains("camera.view"), "{e}");
    let dark = FrameSettings {
        shading: Shading::Lambert(Light {
            direction_to_light: Vec3::ZERO,
            ambient: 0.5,
        }),
        ..FrameSettings::new(8, 8)
    };
    let e = renderer
        .render_direct(&camera, &objects, &dark)
        .unwrap_err();
    assert!(e.to_string().contains("direction_to_light"), "{e}");
    let bad_color = [DrawObject {
        color: [f32::NAN, 0.0, 0.0],
        ..head_on_box()
    }];
    let e = renderer
        .render_direct(&camera, &bad_color, &FrameSettings::new(8, 8))
        .unwrap_err();
    assert!(e.to_string().contains("objects[0].color"), "{e}");
    // The renderer still works afterwards.
    assert!(
        renderer
            .render_direct(&camera, &objects, &FrameSettings::new(8, 8))
            .is_ok()
    );
}
