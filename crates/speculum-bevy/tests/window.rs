//! A real window: `examples/mirror_room` opened on an X server (Xvfb,
//! `speculum_test_kit::xvfb`) with Vulkan (lavapipe presents through its
//! X11 WSI, as `speculum view`'s tests find), its window captured by Bevy's
//! own screenshot after 30 frames, and compared with the headless render
//! of the same scene (`render_scene`): the window is sRGB, so its bytes are
//! decoded to linear levels first, then compared by the workspace's one
//! comparison (edges from the tracer, 3/255 on 99.5 % of the other pixels).
//!
//! The example is the binary `cargo test -p speculum-bevy` builds beside
//! this test (examples are built with the tests; with only `--test window`
//! they are not, and this test says how to build them). Without Xvfb or a
//! Vulkan adapter the test skips loudly, or fails under
//! `SPECULUM_REQUIRE_GPU=1` (as in CI).

mod common;

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{ONE_AT_A_TIME, render_on_vulkan, vulkan};
use speculum_scene::compare::{Reference, TOLERANCE};
use speculum_scene::{Rgba8Image, Scene};
use speculum_test_kit::{Need, repo, unavailable};

/// The example binary built beside this test
/// (`target/<profile>/examples/mirror_room`).
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("the test's path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps/");
    profile_dir.join("examples").join(name)
}

/// The linear level of an sRGB-encoded byte (IEC 61966-2-1), rounded to
/// 8 bits as the scene format's pixel rule rounds.
fn srgb_to_linear(byte: u8) -> u8 {
    let c = f64::from(byte) / 255.0;
    let linear = if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    };
    (linear.clamp(0.0, 1.0) * 255.0).round() as u8
}

#[test]
fn srgb_decoding_matches_worked_values() {
    // 0 and 255 are fixed; 188 encodes 0.5 (0.50289 after rounding: 128);
    // 10 is in the linear segment: 10 / 255 / 12.92 * 255 = 0.77 -> 1.
    assert_eq!(srgb_to_linear(0), 0);
    assert_eq!(srgb_to_linear(255), 255);
    assert_eq!(srgb_to_linear(188), 128);
    assert_eq!(srgb_to_linear(10), 1);
}

#[test]
fn the_mirror_room_window_shows_the_headless_image() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let name = "the mirror_room window";
    let display = match speculum_test_kit::xvfb::display() {
        Ok(d) => d,
        Err(e) => return unavailable(Need::Gpu, name, format!("no Xvfb: {e}")),
    };
    if !vulkan() {
        return;
    }
    let binary = example("mirror_room");
    assert!(
        binary.is_file(),
        "{} is not built: `cargo test -p speculum-bevy` builds the examples with the tests \
         (or `cargo build -p speculum-bevy --examples` with the same profile)",
        binary.display()
    );
    // The demo's mirror room at the example's smallest window, 640 x 400,
    // so that the window is the scene's size.
    let mut scene = Scene::load(repo("scenes/mirror-room.json")).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width = 640;
    scene.camera.height = 400;
    let dir = tempfile::tempdir().unwrap();
    let scene_path = dir.path().join("mirror-room-640.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo("scenes/mirror-room.json")).unwrap())
            .unwrap();
    json["camera"]["width"] = 640.into();
    json["camera"]["height"] = 400.into();
    std::fs::write(&scene_path, json.to_string()).unwrap();
    assert_eq!(
        Scene::load(&scene_path)
            .unwrap_or_else(|e| panic!("{e}"))
            .camera,
        scene.camera,
        "the copy the window opens is the scene rendered headless"
    );

    let shot = dir.path().join("window.png");
    let runtime = tempfile::tempdir().unwrap();
    let mut child = Command::new(&binary)
        .arg(&scene_path)
        .args(["--bare", "--screenshot"])
        .arg(&shot)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", runtime.path())
        .env("WGPU_BACKEND", "vulkan")
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", binary.display()));
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > Duration::from_secs(300) {
            let _ = child.kill();
            panic!("{name}: no screenshot within 300 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(status.success(), "{name}: the example exited with {status}");
    let window = Rgba8Image::read_png(&shot).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(
        (window.width(), window.height()),
        (640, 400),
        "{name}: the window is not the scene's size"
    );

    let headless = render_on_vulkan(name, &scene);
    // The headless image against the window, edges from the tracer.
    let traced = Reference::trace(&scene);
    let reference = Reference {
        width: traced.width,
        height: traced.height,
        rgb: (0..traced.height)
            .flat_map(|y| (0..traced.width).map(move |x| (x, y)))
            .map(|(x, y)| headless.image.rgb_at(x, y))
            .collect(),
        edge: traced.edge,
    };
    let agreement = reference.agreement(|x, y| window.rgb_at(x, y).map(srgb_to_linear), TOLERANCE);
    eprintln!(
        "{name} against the headless render: {}",
        agreement.summary()
    );
    if let Err(why) = agreement.check() {
        if let Some(out) = speculum_test_kit::output_dir() {
            let _ = window.write_png(out.join("bevy-window-actual.png"));
            let _ = headless
                .image
                .write_png(out.join("bevy-window-headless.png"));
        }
        panic!("{name}: {why}");
    }
}
