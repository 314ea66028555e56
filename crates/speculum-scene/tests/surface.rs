//! Shiny mirrors: the surface field's validation (with field paths) and the
//! tracer's definition `mix * reflectance * reflected + (1 - mix) * shaded
//! surface`, checked at pixels worked out by hand.

use std::path::{Path, PathBuf};

use speculum_scene::glam::{DVec3, Vec3};
use speculum_scene::{Scene, Tracer};
use speculum_test_kit::repo;

/// Writes an 8-bit PNG (`channels` 3 or 4) into a fresh temporary folder
/// and returns the folder.
fn png_dir(name: &str, w: u32, h: u32, channels: usize, bytes: &[u8]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let file = std::fs::File::create(dir.path().join(name)).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(if channels == 4 {
        png::ColorType::Rgba
    } else {
        png::ColorType::Rgb
    });
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(bytes).unwrap();
    dir
}

/// A camera at (0, 0, 5) looking at a 4 x 4 wall mirror at z = 0 (facing
/// +z) with `surface`, a blue background, one bounce, `shading`.
fn wall(surface: &str, shading: &str) -> String {
    format!(
        r#"{{
  "camera": {{"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 9, "height": 9}},
  "background": [0, 0, 1], "max_bounces": 1, {shading}
  "mirrors": [{{"center": [0, 0, 0], "normal": [0, 0, 1], "up": [0, 1, 0],
               "half_size": [2, 2], "reflectance": [0.5, 0.5, 0.5], "surface": {surface}}}]
}}"#
    )
}

fn load_in(text: &str, dir: &Path) -> Result<Scene, String> {
    let source: PathBuf = dir.join("scene.json");
    Scene::from_json_str(text, &source.display().to_string()).map_err(|e| e.to_string())
}

#[test]
fn a_coloured_shiny_mirror_mixes_its_colour_and_the_reflection() {
    // Centre pixel: the ray hits the mirror at the origin head-on and
    // reflects back to the camera's side, where nothing is: background
    // (0, 0, 1). mix 0.25, reflectance 0.5, colour (1, 0.4, 0), unlit:
    // 0.25 * 0.5 * (0, 0, 1) + 0.75 * (1, 0.4, 0) = (0.75, 0.3, 0.125).
    let text = wall(r#"{"color": [1, 0.4, 0], "mix": 0.25}"#, "");
    let scene = load_in(&text, Path::new(".")).unwrap();
    let got = Tracer::new(&scene).trace_pixel(4, 4).color;
    assert!((got - Vec3::new(0.75, 0.3, 0.125)).length() < 1e-6, "{got}");
    // Lambert, light straight along +z (N . L = 1), ambient 0.2: the
    // surface shades to its colour; light along +x (N . L = 0) gives 0.2 *
    // colour: 0.125 blue + 0.75 * 0.2 * (1, 0.4, 0) = (0.15, 0.06, 0.125).
    let lit = wall(
        r#"{"color": [1, 0.4, 0], "mix": 0.25}"#,
        r#""shading": "lambert", "light": {"direction_to_light": [1, 0, 0], "ambient": 0.2},"#,
    );
    let scene = load_in(&lit, Path::new(".")).unwrap();
    let got = Tracer::new(&scene).trace_pixel(4, 4).color;
    assert!(
        (got - Vec3::new(0.15, 0.06, 0.125)).length() < 1e-6,
        "{got}"
    );
}

#[test]
fn past_the_bounce_limit_a_shiny_mirror_shows_its_surface_only() {
    let text = wall(r#"{"color": [1, 0.4, 0], "mix": 0.25}"#, "")
        .replace(r#""max_bounces": 1"#, r#""max_bounces": 0"#);
    let scene = load_in(&text, Path::new(".")).unwrap();
    let got = Tracer::new(&scene).trace_pixel(4, 4).color;
    // 0.75 * (1, 0.4, 0), the reflection black.
    assert!((got - Vec3::new(0.75, 0.3, 0.0)).length() < 1e-6, "{got}");
}

#[test]
fn a_textured_mirror_shows_known_texels_upright() {
    // A 2 x 2 RGB texture: top row red, green; bottom row blue, white.
    // On the 4 x 4 mirror (x, y in [-2, 2]) uv = ((x + 2) / 4, (2 - y) / 4).
    // The point (-1.5, 1.5) has uv (0.125, 0.125): texel coordinates
    // (0.125 * 2 - 0.5) = -0.25 -> clamped to texel (0, 0): red, exactly.
    // (0, 0) has uv (0.5, 0.5): x = y = 0.5, halfway between all four:
    // (red + green + blue + white) / 4 = (0.5, 0.5, 0.5).
    let bytes = [255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255];
    let dir = png_dir("t.png", 2, 2, 3, &bytes);
    let text = wall(r#"{"texture": "t.png", "mix": 0}"#, "");
    let scene = load_in(&text, dir.path()).unwrap();
    let surface = scene.mirrors[0].surface.as_ref().unwrap();
    assert_eq!(
        surface.base_at(DVec3::new(-1.5, 1.5, 0.0)),
        DVec3::new(1.0, 0.0, 0.0)
    );
    assert_eq!(surface.base_at(DVec3::ZERO), DVec3::splat(0.5));
    // Bottom right (1.5, -1.5): uv (0.875, 0.875) -> white.
    assert_eq!(surface.base_at(DVec3::new(1.5, -1.5, 0.0)), DVec3::ONE);
    // mix 0: the centre pixel shows the texture's centre value.
    let got = Tracer::new(&scene).trace_pixel(4, 4).color;
    assert!((got - Vec3::splat(0.5)).length() < 1e-6, "{got}");
    // The ray through pixel (1, 1)'s centre: image-plane point (1.5, 1.5)
    // of 9, sx = sy = 2 * 1.5 / 9 - 1 = -2/3 (x) and +2/3 (y); with
    // tan(30 deg) = 1/sqrt(3) the direction is (-0.3849, 0.3849, -1): it
    // meets z = 0 at (-1.9245, 1.9245): uv (0.0189, 0.0189): texel (0, 0)
    // after clamping: red.
    let got = Tracer::new(&scene).trace_pixel(1, 1).color;
    assert!((got - Vec3::X).length() < 1e-6, "{got}");
    // An RGBA file works the same (alpha ignored).
    let rgba = [255, 0, 0, 7, 0, 255, 0, 7, 0, 0, 255, 7, 255, 255, 255, 7];
    let dir = png_dir("t.png", 2, 2, 4, &rgba);
    let scene = load_in(&text, dir.path()).unwrap();
    let got = Tracer::new(&scene).trace_pixel(1, 1).color;
    assert!((got - Vec3::X).length() < 1e-6, "{got}");
}

#[test]
fn bad_surfaces_are_rejected_with_their_field_paths() {
    let dir = png_dir("t.png", 1, 1, 3, &[1, 2, 3]);
    std::fs::write(dir.path().join("junk.png"), b"not a png").unwrap();
    let cases = [
        (
            r#"{"color": [1, 1, 1], "mix": 1.5}"#,
            "mirrors[0].surface.mix: must be in [0, 1], got 1.5",
        ),
        (
            r#"{"color": [1, 1, 1], "texture": "t.png", "mix": 0.5}"#,
            "mirrors[0].surface.texture: a surface has either a `color` or a `texture`, not both",
        ),
        (
            r#"{"mix": 0.5}"#,
            "mirrors[0].surface: a surface needs a `color` or a `texture`",
        ),
        (
            r#"{"color": [2, 0, 0], "mix": 0.5}"#,
            "mirrors[0].surface.color: colour components must be in [0, 1]",
        ),
        (
            r#"{"texture": "missing.png", "mix": 0.5}"#,
            "mirrors[0].surface.texture: cannot read the texture",
        ),
        (
            r#"{"texture": "junk.png", "mix": 0.5}"#,
            "is not a usable PNG",
        ),
        (
            r#"{"color": [1, 1, 1], "mix": 0.5, "gloss": 1}"#,
            "unknown field `gloss`",
        ),
    ];
    for (surface, want) in cases {
        let err = load_in(&wall(surface, ""), dir.path()).unwrap_err();
        assert!(err.contains(want), "{surface}: got {err:?}, want {want:?}");
    }
    // The good texture loads.
    assert!(load_in(&wall(r#"{"texture": "t.png", "mix": 0.5}"#, ""), dir.path()).is_ok());
}

#[test]
fn the_marble_floor_example_loads_and_its_floor_shows_the_marble() {
    let path = repo("scenes/marble-floor.json");
    let scene = Scene::load(&path).unwrap();
    let surface = scene.mirrors[0].surface.as_ref().unwrap();
    assert_eq!(surface.mix, 0.35);
    // A pixel low in the image sees the floor away from the objects: its
    // colour has the (1 - mix) share of the lit marble, so it differs from
    // the same scene with a plain mirror.
    let tracer = Tracer::new(&scene);
    let mut plain = scene.clone();
    plain.mirrors[0].surface = None;
    let plain_tracer = Tracer::new(&plain);
    let x = 160;
    let y = (0..240)
        .rev()
        .find(|&y| tracer.trace_pixel(x, y).mirror_path == [0])
        .expect("the floor is in view");
    let (a, b) = (
        tracer.trace_pixel(x, y).color,
        plain_tracer.trace_pixel(x, y).color,
    );
    assert!((a - b).length() > 0.05, "{a} vs {b}");
}
