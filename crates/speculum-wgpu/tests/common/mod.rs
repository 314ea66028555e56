//! Shared helpers of the GPU image tests: hand-written camera matrices (kept
//! independent of the library and of the core) and failure images.

#![allow(dead_code)]

pub mod glossy;
pub mod reference;

use speculum::glam::{Mat4, Vec3};
use speculum_scene::Rgba8Image;
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{GpuContext, Technique};

/// A `width` x `height` single-sample texture of `format` with `usage`,
/// owned by the test as a program owns its frame's target.
pub fn target_texture(
    ctx: &GpuContext,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    ctx.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("test frame"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// [`target_texture`] that a frame is drawn into and read back from.
pub fn readable_texture(
    ctx: &GpuContext,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    target_texture(
        ctx,
        size,
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    )
}

/// The techniques that draw plans of several levels on `ctx` (all but the
/// one-level background technique; clip-planes where the adapter has clip
/// distances, else a loud skip, or a failure under `SPECULUM_REQUIRE_GPU=1`).
pub fn nested_techniques(ctx: &GpuContext) -> Vec<Technique> {
    Technique::ALL
        .into_iter()
        .filter(|&t| t != Technique::Background)
        .filter(|&t| {
            t != Technique::ClipPlanes
                || require_or_skip(ctx, Capability::ClipDistances, "the clip-planes technique")
        })
        .collect()
}

/// Vertical field of view of every test camera: 60 degrees, so
/// f = 1 / tan(30 deg) = sqrt(3).
pub const F: f32 = 1.732_050_8;

/// A view that looks down -z from `eye` (no rotation): view = translate(-eye).
pub fn view_from(eye: Vec3) -> Mat4 {
    Mat4::from_translation(-eye)
}

/// Perspective, right-handed, z / w in [0, 1] (near -> 0, far -> 1):
///
/// ```text
/// [ f/a 0  0            0             ]
/// [ 0   f  0            0             ]
/// [ 0   0  far/(n-far)  n*far/(n-far) ]
/// [ 0   0  -1           0             ]
/// ```
pub fn perspective_zero_to_one(aspect: f32, near: f32, far: f32) -> Mat4 {
    Mat4::from_cols_array(&[
        F / aspect,
        0.0,
        0.0,
        0.0,
        0.0,
        F,
        0.0,
        0.0,
        0.0,
        0.0,
        far / (near - far),
        -1.0,
        0.0,
        0.0,
        near * far / (near - far),
        0.0,
    ])
}

/// Perspective with reversed depth (near -> 1, far -> 0): the depth row is
/// (0, 0, n/(far-n), far*n/(far-n)); at z = -n it gives n / n = 1, at
/// z = -far it gives 0.
pub fn perspective_reversed(aspect: f32, near: f32, far: f32) -> Mat4 {
    Mat4::from_cols_array(&[
        F / aspect,
        0.0,
        0.0,
        0.0,
        0.0,
        F,
        0.0,
        0.0,
        0.0,
        0.0,
        near / (far - near),
        -1.0,
        0.0,
        0.0,
        far * near / (far - near),
        0.0,
    ])
}

/// round(clamp(c) * 255), as the scene format writes a component.
pub fn level(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// RGB levels of a linear colour.
pub fn levels(c: [f32; 3]) -> [u8; 3] {
    c.map(level)
}

/// Whether each component of `got` is within `tolerance` levels of `want`.
pub fn close(got: [u8; 4], want: [u8; 3], tolerance: u8) -> bool {
    (0..3).all(|i| got[i].abs_diff(want[i]) <= tolerance)
}

/// Writes `image` to target/test-output/NAME-actual.png (for a failing test).
pub fn save_actual(name: &str, image: &Rgba8Image) {
    reference::write_png(&format!("{name}-actual"), image);
}

/// Checks every pixel with `expect(x, y) -> Some((rgb, tolerance))` (None:
/// not checked); on failure saves the image and panics listing the first
/// mismatches.
pub fn check_pixels(
    name: &str,
    image: &Rgba8Image,
    expect: impl Fn(u32, u32) -> Option<([u8; 3], u8)>,
) -> usize {
    let mut checked = 0;
    let mut bad = Vec::new();
    for y in 0..image.height() {
        for x in 0..image.width() {
            if let Some((want, tol)) = expect(x, y) {
                checked += 1;
                let got = image.pixel(x, y).unwrap();
                if !close(got, want, tol) {
                    bad.push(format!("({x},{y}) got {:?} want {want:?}", &got[..3]));
                }
            }
        }
    }
    if !bad.is_empty() {
        save_actual(name, image);
        panic!(
            "{name}: {} of {checked} pixels differ, first: {:?}",
            bad.len(),
            &bad[..bad.len().min(8)]
        );
    }
    checked
}
