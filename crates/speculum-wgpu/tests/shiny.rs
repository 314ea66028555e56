//! Shiny mirrors on the GPU against values worked out by hand (independent
//! of the reference tracer): a mirror filling the view, facing the camera,
//! reflecting only the background, in every technique and on every backend.
//!
//! ```text
//! camera   eye (0, 0, 5) looking down -z, fov_y 60 deg, 32 x 24 (aspect 4/3)
//!          the plane z = 0 is seen over |x| <= 5 tan 30 * 4/3 = 3.849, |y| <= 2.887
//! mirror   centre 0, normal +z, up +y, half_size (4, 3): it fills the view
//! pixel    mix * reflectance * background + (1 - mix) * S     (reflected rays meet nothing)
//! ```

mod common;

use common::check_pixels;
use common::reference::backends;
use speculum_scene::Scene;
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{GpuContext, GpuError, RenderOptions, Technique, render_scene};

/// The scene with `surface` (JSON), `shading` (JSON members, may be empty),
/// `max_bounces` and the mirror's `normal`; textures come from tests/scenes/.
fn scene(surface: &str, shading: &str, max_bounces: u32, normal_z: i32) -> Scene {
    let text = format!(
        r#"{{
  "camera": {{"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 32, "height": 24}},
  "background": [0.2, 0.4, 0.6], "max_bounces": {max_bounces} {shading},
  "mirrors": [{{"center": [0, 0, 0], "normal": [0, 0, {normal_z}], "up": [0, 1, 0],
               "half_size": [4, 3], "reflectance": [0.9, 0.8, 0.5],
               "surface": {surface} }}] }}"#
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    Scene::from_json_str_in(&text, "shiny-by-hand.json", &dir).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders with every technique that the context has; the clip-plane
/// technique is skipped (loudly) without CLIP_DISTANCES.
fn each_technique(
    name: &str,
    scene: &Scene,
    mut check: impl FnMut(&str, &speculum_scene::Rgba8Image),
) {
    for (backend, ctx) in backends(name) {
        for technique in Technique::ALL {
            let out = render(&ctx, scene, technique);
            match out {
                // The skip note (or the failure under SPECULUM_REQUIRE_GPU=1)
                // comes from require_or_skip.
                Err(GpuError::MissingFeature { .. })
                    if technique == Technique::ClipPlanes
                        && !require_or_skip(
                            &ctx,
                            Capability::ClipDistances,
                            &format!("{name} {backend} clip-planes"),
                        ) => {}
                Err(e) => panic!("{name} {backend} {technique:?}: {e}"),
                Ok(image) => check(&format!("{name}-{backend}-{}", technique.name()), &image),
            }
        }
    }
}

fn render(
    ctx: &GpuContext,
    scene: &Scene,
    technique: Technique,
) -> Result<speculum_scene::Rgba8Image, GpuError> {
    let options = RenderOptions {
        technique,
        ..RenderOptions::default()
    };
    render_scene(ctx, scene, &options).map(|o| o.image)
}

fn uniform(name: &str, scene: &Scene, want: [u8; 3]) {
    each_technique(name, scene, |label, image| {
        let n = check_pixels(label, image, |_, _| Some((want, 1)));
        assert_eq!(n, 32 * 24);
    });
}

#[test]
fn a_colour_surface_unlit_mixes_surface_and_reflection() {
    // mix 0.6, colour (1, 0.5, 0.2), reflectance (0.9, 0.8, 0.5), background (0.2, 0.4, 0.6):
    // r = 0.6 * 0.9 * 0.2 + 0.4 * 1.0 = 0.508 -> 129.5 -> 130
    // g = 0.6 * 0.8 * 0.4 + 0.4 * 0.5 = 0.392 -> 99.96 -> 100
    // b = 0.6 * 0.5 * 0.6 + 0.4 * 0.2 = 0.26  -> 66.3  -> 66
    let s = scene(r#"{"color": [1, 0.5, 0.2], "mix": 0.6}"#, "", 1, 1);
    uniform("shiny-unlit", &s, [130, 100, 66]);
}

#[test]
fn a_colour_surface_is_lit_with_the_mirror_normal_under_lambert() {
    // L = normalize(0, 3, 4) = (0, 0.6, 0.8), N = (0, 0, 1): dot 0.8;
    // factor = 0.25 + 0.75 * 0.8 = 0.85, S = (0.85, 0.425, 0.17):
    // r = 0.108 + 0.4 * 0.85 = 0.448 -> 114.2 -> 114
    // g = 0.192 + 0.4 * 0.425 = 0.362 -> 92.3 -> 92
    // b = 0.18 + 0.4 * 0.17 = 0.248 -> 63.2 -> 63
    let s = scene(
        r#"{"color": [1, 0.5, 0.2], "mix": 0.6}"#,
        r#", "shading": "lambert", "light": {"direction_to_light": [0, 3, 4], "ambient": 0.25}"#,
        1,
        1,
    );
    uniform("shiny-lambert-by-hand", &s, [114, 92, 63]);
}

#[test]
fn past_max_bounces_only_the_weighted_surface_remains() {
    // max_bounces 0: the reflection is black, pixel = 0.4 * (1, 0.5, 0.2)
    // = (0.4, 0.2, 0.08) -> (102, 51, 20.4 -> 20).
    let s = scene(r#"{"color": [1, 0.5, 0.2], "mix": 0.6}"#, "", 0, 1);
    uniform("shiny-no-bounce", &s, [102, 51, 20]);
}

#[test]
fn the_back_of_a_shiny_mirror_is_black() {
    // The mirror faces away from the camera (normal -z): black everywhere.
    let s = scene(r#"{"color": [1, 0.5, 0.2], "mix": 0.6}"#, "", 1, -1);
    uniform("shiny-back", &s, [0, 0, 0]);
}

#[test]
fn a_texture_is_mapped_and_sampled_bilinearly_with_clamping() {
    // black-white.png: 2 x 1, texel 0 black, texel 1 white. Mix 0.5.
    //
    // Pixel column i has its centre at ndc x = (i + 0.5) / 16 - 1, which the
    // camera maps to the plane z = 0 at x = ndc * 3.849 (5 tan 30 * 4/3);
    // the uv map gives u = (x + 4) / 8 (left edge u = 0), and v = 0.5 for
    // every row (one texel row: the sample does not depend on v). With
    // W = 2: X = 2u - 0.5, x0 = floor(X), and the clamped lerp between
    // texel 0 (0) and texel 1 (1) is clamp(X, 0, 1): black left of u = 0.25,
    // white right of u = 0.75, a ramp between.
    //
    // pixel = 0.5 * (0.9, 0.8, 0.5) * (0.2, 0.4, 0.6) + 0.5 * (g, g, g)
    //       = (0.09 + g / 2, 0.16 + g / 2, 0.15 + g / 2)
    let s = scene(r#"{"texture": "black-white.png", "mix": 0.5}"#, "", 1, 1);
    let half_width = 5.0 * (30f64.to_radians()).tan() * 4.0 / 3.0;
    let want = |i: u32| -> [u8; 3] {
        let ndc = (f64::from(i) + 0.5) / 16.0 - 1.0;
        let u = (ndc * half_width + 4.0) / 8.0;
        let g = (2.0 * u - 0.5).clamp(0.0, 1.0);
        [0.09, 0.16, 0.15].map(|c: f64| ((c + 0.5 * g) * 255.0).round() as u8)
    };
    // The ramp is really there: columns 0 and 31 are clamped, the middle is grey.
    assert_eq!(want(0), [23, 41, 38]);
    assert_eq!(want(31), [150, 168, 166]);
    each_technique("shiny-uv", &s, |label, image| {
        check_pixels(label, image, |x, _| Some((want(x), 1)));
    });
}
