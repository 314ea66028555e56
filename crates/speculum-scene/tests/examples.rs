//! The example scenes (the repository's scenes/, a superset of ../shared/scenes) load, and trace.

use std::path::PathBuf;

use speculum_scene::{Scene, TraceOptions, Tracer};

fn scenes_dir() -> PathBuf {
    speculum_test_kit::repo("scenes")
}

#[test]
fn every_example_scene_loads_and_traces() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenes_dir()).expect("the repository's scenes/ folder") {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        count += 1;
        // Rendering at the file's size must give finite colours in [0, 1]
        // (all colours and reflectances are in [0, 1], and so is the lambert factor,
        // and a glossy mirror's weights G1 are in [0, 1]). Glossy pixels take 16
        // paths here, not the default's: the bounds hold for any number.
        let image = Tracer::new(&scene).render(&TraceOptions {
            rough_samples: 16,
            ..TraceOptions::default()
        });
        assert_eq!(
            (image.width(), image.height()),
            (scene.camera.width, scene.camera.height)
        );
        assert!(
            image
                .pixels()
                .iter()
                .all(|p| p.is_finite() && p.min_element() >= 0.0 && p.max_element() <= 1.0 + 1e-6),
            "{}",
            path.display()
        );
    }
    assert!(
        count >= 4,
        "found only {count} scenes in {}",
        scenes_dir().display()
    );
}

#[test]
fn floor_mirror_scene_geometry() {
    // floor-mirror.json: center (0,0,0), normal +y, up -z, half_size (2.5, 2):
    // r = cross(u, n) = cross(-z, y) = +x, so the corners are
    // (-2.5,0,2), (2.5,0,2), (2.5,0,-2), (-2.5,0,-2).
    let scene = Scene::load(scenes_dir().join("floor-mirror.json")).unwrap();
    use speculum_scene::glam::Vec3;
    assert_eq!(
        scene.mirrors[0].vertices,
        vec![
            Vec3::new(-2.5, 0.0, 2.0),
            Vec3::new(2.5, 0.0, 2.0),
            Vec3::new(2.5, 0.0, -2.0),
            Vec3::new(-2.5, 0.0, -2.0)
        ]
    );
    assert_eq!(scene.mirrors[0].normal, Vec3::Y);
    assert_eq!(scene.max_bounces, 1);
}

#[test]
fn orientation_scene_puts_things_where_they_are() {
    // orientation.json: eye (0, 0, 5) looking at the origin, fov 60, 256 x 192,
    // so tan(30 deg) = 0.57735 and aspect = 4/3. A pixel (px, py) looks along
    // (sx * 0.57735 * 4/3, sy * 0.57735, -1), sx = 2 (px + 0.5) / 256 - 1, sy = 1 - 2 (py + 0.5) / 192.
    use speculum_scene::glam::Vec3;
    let scene = Scene::load(scenes_dir().join("orientation.json")).unwrap();
    let t = Tracer::new(&scene);
    // (78, 96): sx = -0.38672, sy = -0.00521; at the front faces z = 0.5 (4.5 away):
    // x = -0.38672 * 0.76980 * 4.5 = -1.340, y = -0.0135: the red box x in [-2, -1]. Left is -x.
    assert_eq!(t.trace_pixel(78, 96).color, Vec3::new(1.0, 0.0, 0.0));
    // (177, 96): sx = 0.38672 by symmetry: x = +1.340, the green box.
    assert_eq!(t.trace_pixel(177, 96).color, Vec3::new(0.0, 1.0, 0.0));
    // (128, 49): sx = 0.0039, sy = 0.484375; in the plane z = 0 (5 away):
    // (0.015, 1.398), 0.015 from the blue sphere's centre (0, 1.4), radius 0.4. Up is +y.
    assert_eq!(t.trace_pixel(128, 49).color, Vec3::new(0.0, 0.0, 1.0));
    // (128, 96): the ray near the axis passes between the boxes and below the sphere.
    assert_eq!(t.trace_pixel(128, 96).color, Vec3::splat(0.2));
}
