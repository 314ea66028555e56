//! `speculum render --stereo IPD`: the two eyes side by side, each half
//! the mono `render` of a scene file whose camera is moved to that eye by
//! hand; the refusals of bad distances and of `--profile`.

mod common;

use common::{skipped_without_gpu, speculum, stderr, write};
use speculum_scene::Rgba8Image;
use speculum_scene::glam::Vec3;

/// A room of boxes with a wall mirror and a floor mirror, no spheres (a
/// stereo frame tessellates spheres once for both eyes), seen from an
/// oblique camera, so the right vector is not an axis.
fn room(eye: Vec3, target: Vec3) -> String {
    format!(
        r#"{{
  "camera": {{"eye": [{}, {}, {}], "target": [{}, {}, {}], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.05, "far": 50, "width": 96, "height": 64}},
  "background": [0.1, 0.1, 0.15], "max_bounces": 3,
  "shading": "lambert", "light": {{"direction_to_light": [0.4, 1, 0.6], "ambient": 0.3}},
  "objects": [
    {{"kind": "box", "center": [0, -0.05, 0], "half_extents": [3, 0.05, 3], "color": [0.6, 0.55, 0.5]}},
    {{"kind": "box", "center": [3.05, 1.5, 0], "half_extents": [0.05, 1.5, 3], "color": [0.5, 0.6, 0.8]}},
    {{"kind": "box", "center": [0, 1.5, 3.05], "half_extents": [3, 1.5, 0.05], "color": [0.7, 0.5, 0.6]}},
    {{"kind": "box", "center": [-0.6, 0.4, -0.4], "half_extents": [0.4, 0.4, 0.4], "color": [0.9, 0.2, 0.2]}},
    {{"kind": "box", "center": [0.8, 0.3, 0.5], "half_extents": [0.3, 0.3, 0.3], "color": [0.2, 0.4, 0.9]}}],
  "mirrors": [
    {{"center": [0, 1.4, -2.99], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [1.5, 1.0],
      "reflectance": [0.85, 0.85, 0.85]}},
    {{"center": [-2.99, 1.4, 0.2], "normal": [1, 0, 0], "up": [0, 1, 0], "half_size": [1.2, 1.0],
      "reflectance": [0.8, 0.85, 0.9]}}]
}}"#,
        eye.x, eye.y, eye.z, target.x, target.y, target.z
    )
}

#[test]
fn each_half_is_the_render_of_that_eyes_camera() {
    let test = "each_half_is_the_render_of_that_eyes_camera";
    let dir = tempfile::tempdir().unwrap();
    let (eye, target) = (Vec3::new(1.5, 1.4, 2.6), Vec3::new(-0.5, 0.8, -1.0));
    let scene = write(dir.path(), "room.json", &room(eye, target));
    let both = dir.path().join("both.png");
    for technique in ["stencil", "texture", "stencil-first"] {
        let out = speculum(&[
            "render",
            scene.to_str().unwrap(),
            "--stereo",
            "0.4",
            "--technique",
            technique,
            "-o",
            both.to_str().unwrap(),
        ]);
        if skipped_without_gpu(test, &out) {
            return;
        }
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(
            stderr(&out).contains("192x64, two eyes 0.4 apart"),
            "{}",
            stderr(&out)
        );
        let image = Rgba8Image::read_png(&both).unwrap();
        assert_eq!((image.width(), image.height()), (192, 64));
        // The right vector r = normalize(cross(target - eye, up)); each
        // eye's camera is the scene's moved by -r 0.2 (left) or +r 0.2.
        let r = (target - eye).cross(Vec3::Y).normalize();
        for (half, sign) in [(0, -1.0f32), (1, 1.0)] {
            let shift = r * (sign * 0.2);
            let moved = write(dir.path(), "eye.json", &room(eye + shift, target + shift));
            let mono = dir.path().join("eye.png");
            let out = speculum(&[
                "render",
                moved.to_str().unwrap(),
                "--technique",
                technique,
                "-o",
                mono.to_str().unwrap(),
            ]);
            assert!(out.status.success(), "{}", stderr(&out));
            let mono = Rgba8Image::read_png(&mono).unwrap();
            assert!(
                image.crop(half * 96, 0, 96, image.height()).unwrap() == mono,
                "{technique}: half {half} differs from the render of its eye's camera"
            );
        }
        assert_ne!(
            image.crop(0, 0, 96, image.height()).unwrap(),
            image.crop(96, 0, 96, image.height()).unwrap()
        );
    }
}

#[test]
fn bad_distances_and_profiles_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("out.png");
    for bad in ["-0.1", "nan", "inf", "abc", ""] {
        let out = speculum(&["render", "--stereo", bad, "-o", png.to_str().unwrap()]);
        assert!(!out.status.success(), "--stereo {bad:?} was accepted");
        assert!(stderr(&out).contains("--stereo"), "{bad}: {}", stderr(&out));
        assert!(!png.exists(), "{bad}: wrote an image");
    }
    let out = speculum(&[
        "render",
        "--stereo",
        "0.064",
        "--profile",
        "-o",
        png.to_str().unwrap(),
    ]);
    if skipped_without_gpu("bad_distances_and_profiles_are_refused", &out) {
        return;
    }
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("--profile"), "{}", stderr(&out));
    assert!(!png.exists());
}
