//! `speculum view` end to end: a real window on an X server (Xvfb) and a
//! real driver (Mesa: Vulkan on lavapipe, GL on llvmpipe), driven by its
//! `--script` steps, checked against `speculum render`, the reference
//! tracer and a camera worked out here.
//!
//! Which drivers present to an Xvfb window is found at run time and
//! printed; each test runs on every backend that can. On Debian 12's Mesa
//! (22.3, checked 2026-12-17) both do: lavapipe through Vulkan's X11 WSI
//! (its surface can be read back, so `capture` reads the swapchain image)
//! and llvmpipe through EGL (its surface cannot: `capture` paints the
//! frame's panels and view again into a texture). Without Xvfb, or on a
//! backend that cannot present, the tests are skipped loudly; under
//! `SPECULUM_REQUIRE_GPU=1` (as CI sets, after installing Debian's `xvfb`)
//! they fail instead: every backend the GPU image tests run on (each one
//! with an adapter, as [`speculum_wgpu::testing::backends_or_skip`] finds
//! them) must present a window too, or every test here fails naming it.
#![cfg(feature = "view")]

use std::path::Path;
use std::process::{Command, Output};
use std::sync::OnceLock;

use speculum::glam::{Quat, Vec3};
use speculum_scene::Rgba8Image;
use speculum_scene::compare::{
    Agreement, MIN_COMPARED_FRACTION, REQUIRED_FRACTION, Reference, TOLERANCE,
};
use speculum_test_kit::{Need, repo, unavailable};

const BIN: &str = env!("CARGO_BIN_EXE_speculum");

/// The width of `speculum view`'s panels in pixels at one pixel a point
/// (360 points, as `speculum view --help` says).
const PANEL_PX: u32 = 360;

/// The X server of these tests (`speculum_test_kit::xvfb`).
fn display() -> Result<String, String> {
    speculum_test_kit::xvfb::display()
}

/// A private runtime folder for the drivers.
fn runtime_dir() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().unwrap()).path()
}

fn speculum(display: &str) -> Command {
    let mut c = Command::new(BIN);
    c.env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", runtime_dir())
        .env("LIBGL_ALWAYS_SOFTWARE", "1")
        .env("WGPU_DEBUG", "0");
    c
}

/// Runs `speculum view ARGS --script` with `script` in `dir`.
fn view(display: &str, dir: &Path, backend: &str, args: &[&str], script: &str) -> Output {
    let path = dir.join("steps.txt");
    std::fs::write(&path, script).unwrap();
    speculum(display)
        .current_dir(dir)
        .arg("view")
        .args(args)
        .args(["--backend", backend, "--script"])
        .arg(&path)
        .output()
        .unwrap()
}

/// The backends whose driver presents to an Xvfb window here, found once
/// by opening the demo and quitting; see the module's doc for when a
/// backend that cannot present fails the tests.
fn backends() -> Vec<(&'static str, String)> {
    static FOUND: OnceLock<Result<Vec<(&'static str, String)>, String>> = OnceLock::new();
    match FOUND.get_or_init(find_backends) {
        Ok(found) => found.clone(),
        Err(e) => panic!("{e}"),
    }
}

fn find_backends() -> Result<Vec<(&'static str, String)>, String> {
    let display = match display() {
        Ok(d) => d,
        Err(e) => {
            unavailable(
                Need::Gpu,
                "the `speculum view` tests",
                format!("no Xvfb: {e}"),
            );
            return Ok(Vec::new());
        }
    };
    // The backends of the GPU image tests (under SPECULUM_REQUIRE_GPU=1 a
    // backend without an adapter fails here, as it fails them).
    let adapters: Vec<&'static str> = speculum_wgpu::testing::backends_or_skip("speculum view")
        .into_iter()
        .map(|(backend, _)| backend)
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let mut found = Vec::new();
    let mut failed = Vec::new();
    for backend in adapters {
        let out = view(
            &display,
            dir.path(),
            backend,
            &["--size", "64", "48"],
            "wait 2\nquit\n",
        );
        if out.status.success() {
            eprintln!("`speculum view` presents to an Xvfb window on {backend}");
            found.push((backend, display.clone()));
            continue;
        }
        let why = String::from_utf8_lossy(&out.stderr).trim().to_owned();
        if Need::Gpu.required() {
            failed.push(format!(
                "the GPU image tests run on {backend}, but `speculum view --backend {backend}` \
                 cannot present to an Xvfb window: {why}"
            ));
        } else {
            eprintln!(
                "SKIPPED: the `speculum view` tests on {backend}: it cannot present to an Xvfb \
                 window here: {why}"
            );
        }
    }
    if !failed.is_empty() {
        return Err(format!("SPECULUM_REQUIRE_GPU=1 but {}", failed.join("; ")));
    }
    if found.is_empty() {
        unavailable(
            Need::Gpu,
            "the `speculum view` tests",
            "no backend presents to an Xvfb window",
        );
    }
    Ok(found)
}

fn check(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: exit {:?}\nstderr:\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `speculum render ARGS -o OUT` on `backend`.
fn render(display: &str, backend: &str, args: &[&str], out: &Path) {
    let o = speculum(display)
        .arg("render")
        .args(args)
        .args(["--backend", backend, "--quiet", "-o"])
        .arg(out)
        .output()
        .unwrap();
    check(&o, "speculum render");
}

/// A PNG's size and RGB pixels.
fn read_png(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let image = Rgba8Image::read_png(path).unwrap_or_else(|e| panic!("{e}"));
    let pixels = (0..image.height())
        .flat_map(|y| (0..image.width()).map(move |x| (x, y)))
        .map(|(x, y)| image.rgb_at(x, y))
        .collect();
    (image.width(), image.height(), pixels)
}

/// The window's capture `got` against `render`'s image `want` of the same
/// view, by the workspace's verdict (`Agreement::check`: the tolerance,
/// 99.5 % and the floor on the pixels compared, reported). The reference
/// is `want` itself: the window's camera was moved by the script, so there
/// are no tracer keys, and the edges are `want`'s colour steps (a pixel
/// with a neighbour more than the tolerance away, as the tracer's crease
/// rule).
fn agreement(got: &Path, want: &Path) -> Agreement {
    let (w, h, a) = read_png(got);
    let (w2, h2, b) = read_png(want);
    assert_eq!((w, h), (w2, h2), "{} and {}", got.display(), want.display());
    let at = |x: i64, y: i64| (y * i64::from(w) + x) as usize;
    let edge = (0..i64::from(h))
        .flat_map(|y| (0..i64::from(w)).map(move |x| (x, y)))
        .map(|(x, y)| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let (nx, ny) = (x + dx, y + dy);
                    nx >= 0
                        && ny >= 0
                        && nx < i64::from(w)
                        && ny < i64::from(h)
                        && (0..3).any(|c| b[at(nx, ny)][c].abs_diff(b[at(x, y)][c]) > TOLERANCE)
                })
            })
        })
        .collect();
    let reference = Reference {
        width: w,
        height: h,
        rgb: b,
        edge,
    };
    reference.agreement(|x, y| a[(y * w + x) as usize], TOLERANCE)
}

fn same_pixels(a: &Path, b: &Path) -> bool {
    Rgba8Image::read_png(a).unwrap() == Rgba8Image::read_png(b).unwrap()
}

#[test]
fn the_window_shows_what_render_writes_and_follows_technique_bounces_and_orbit() {
    let scene = repo("scenes/mirror-room.json");
    let scene_arg = scene.to_str().unwrap();
    for (backend, display) in backends() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let out = view(
            &display,
            d,
            backend,
            &[scene_arg, "--size", "320", "200"],
            "wait 3\nscreenshot start.png\ncapture start-window.png\n\
             set technique texture\nwait 2\nscreenshot texture.png\ncapture texture-window.png\n\
             set technique stencil\nset max-bounces 1\nwait 2\nscreenshot one-bounce.png\n\
             set max-bounces 3\ndrag 100 100 150 80\nwait 2\nscreenshot orbit.png\n\
             capture orbit-window.png\nresize 900 700\nwait 5\nscreenshot resized.png\n\
             capture resized-window.png\ncapture-window whole.png\nkey F1\nwait 3\n\
             screenshot no-panels.png\nquit\n",
        );
        check(&out, "speculum view");
        // `speculum render` of `scene` at `size` with `flags`.
        let render_at = |name: &str, scene: &str, (w, h): (u32, u32), flags: &[&str]| {
            let path = d.join(name);
            let (w, h) = (w.to_string(), h.to_string());
            let size = ["--width", w.as_str(), "--height", h.as_str()];
            render(
                &display,
                backend,
                &[&[scene][..], &size, flags].concat(),
                &path,
            );
            path
        };
        // ... at the view's starting size, `--size`.
        let render_as =
            |name: &str, scene: &str, flags: &[&str]| render_at(name, scene, (320, 200), flags);
        let same = |a: &Path, b: &Path, what: &str| {
            assert!(
                same_pixels(a, b),
                "{backend}: {what}: {} != {}",
                a.display(),
                b.display()
            );
        };
        let agrees = |got: &str, want: &Path, what: &str| {
            let agreement = agreement(&d.join(got), want);
            eprintln!("{backend}: {what}: {got}: {}", agreement.summary());
            if let Err(why) = agreement.check() {
                panic!("{backend}: {what}: {got}: {why}");
            }
            agreement.fraction
        };
        // The screenshot is `render`'s image, pixel for pixel; the window
        // itself shows it on at least 99.5 % of the non-edge pixels.
        let rendered = render_as("render.png", scene_arg, &[]);
        same(&d.join("start.png"), &rendered, "the screenshot");
        let shown = agrees("start-window.png", &rendered, "the window");
        // Another technique: the same image.
        let tex = render_as("render-texture.png", scene_arg, &["--technique", "texture"]);
        same(
            &d.join("texture.png"),
            &tex,
            "the texture technique's screenshot",
        );
        let equal = agrees("texture-window.png", &rendered, "switching the technique");
        // Max bounces: as `render --max-bounces`, and not the 3-bounce image.
        let one = render_as("render-one.png", scene_arg, &["--max-bounces", "1"]);
        same(&d.join("one-bounce.png"), &one, "max bounces 1");
        assert!(
            !same_pixels(&one, &rendered),
            "max bounces 1 must differ from 3"
        );
        // The orbit drag by (50, -20) pixels: yaw -0.5 rad about up through
        // the target, then pitch -0.2 rad (the eye lowered), worked out here
        // by rotations rather than by the controller's own formulas.
        let camera = orbit_camera(&scene, -0.5, -0.2);
        let moved = d.join("moved.json");
        let mut value: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
        value["camera"]["eye"] = serde_json::json!(camera.to_array());
        std::fs::write(&moved, value.to_string()).unwrap();
        let orbit_render = render_as("render-orbit.png", moved.to_str().unwrap(), &[]);
        let orbit = agrees("orbit.png", &orbit_render, "the orbit drag");
        assert!(
            !same_pixels(&d.join("orbit.png"), &rendered),
            "the drag moved nothing"
        );
        let window = agrees(
            "orbit-window.png",
            &orbit_render,
            "the window after the drag",
        );
        // A resized window: the view fills what the panels leave, and F12
        // writes `render`'s image at that size. The panels are PANEL_PX
        // wide on the right (`speculum view --help`; Xvfb draws a point as
        // one pixel); F1 hides them and the view is the whole window.
        let (ww, wh, _) = read_png(&d.join("whole.png"));
        assert_eq!(
            (ww, wh),
            (900, 700),
            "{backend}: the window was not resized"
        );
        let filled = (900 - PANEL_PX, 700);
        let (sw, sh, _) = read_png(&d.join("resized.png"));
        assert_eq!(
            (sw, sh),
            filled,
            "{backend}: the view does not fill the resized window beside the panels"
        );
        let orbit_filled = render_at("render-filled.png", moved.to_str().unwrap(), filled, &[]);
        same(
            &d.join("resized.png"),
            &orbit_filled,
            "the screenshot after a resize",
        );
        let resized = agrees("resized-window.png", &orbit_filled, "a resized window");
        let (nw, nh, _) = read_png(&d.join("no-panels.png"));
        assert_eq!(
            (nw, nh),
            (900, 700),
            "{backend}: without the panels the view is not the whole window"
        );
        let orbit_whole = render_at("render-whole.png", moved.to_str().unwrap(), (900, 700), &[]);
        same(
            &d.join("no-panels.png"),
            &orbit_whole,
            "the screenshot without the panels",
        );
        eprintln!(
            "{backend}: window vs render {shown}, texture technique {equal}, orbit {orbit}, \
             window after the drag {window}, after a resize {resized}"
        );
    }
}

/// The eye of `scene`'s camera turned about the vertical through the
/// target by `yaw`, then about the horizontal axis perpendicular to the
/// view by `pitch` (negative: lowered), at the same distance.
fn orbit_camera(scene: &Path, yaw: f32, pitch: f32) -> Vec3 {
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(scene).unwrap()).unwrap();
    let v = |k: &str| {
        let a = &value["camera"][k];
        Vec3::new(
            a[0].as_f64().unwrap() as f32,
            a[1].as_f64().unwrap() as f32,
            a[2].as_f64().unwrap() as f32,
        )
    };
    let (eye, target) = (v("eye"), v("target"));
    let offset = Quat::from_axis_angle(Vec3::Y, yaw) * (eye - target);
    // Raising the pitch turns the offset towards +Y about offset x Y.
    let axis = offset.cross(Vec3::Y).normalize();
    target + Quat::from_axis_angle(axis, pitch) * offset
}

#[test]
fn edits_of_the_scene_file_reload_and_a_broken_edit_keeps_the_last_image() {
    for (backend, display) in backends() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let scene = d.join("room.json");
        std::fs::copy(repo("scenes/mirror-room.json"), &scene).unwrap();
        let text = std::fs::read_to_string(&scene).unwrap();
        let old = "\"color\":[0.5,0.6,0.8]";
        assert!(text.contains(old));
        let out = view(
            &display,
            d,
            backend,
            &["room.json", "--size", "160", "120"],
            "wait 2\nscreenshot a.png\n\
             replace room.json \"[0.5,0.6,0.8]\" \"[0.9,0.1,0.1]\"\nwait 2\nexpect-ok\nscreenshot b.png\n\
             replace room.json \"\\\"max_bounces\\\": 3\" \"\\\"max_bounces\\\": \\\"three\\\"\"\n\
             wait 2\nexpect-error \"max_bounces\"\nscreenshot c.png\ncapture c-window.png\n\
             replace room.json \"\\\"three\\\"\" \"2\"\nwait 2\nexpect-ok\nscreenshot d.png\nquit\n",
        );
        check(&out, "speculum view with edits");
        let size = ["--width", "160", "--height", "120"];
        // The colour edit shows, as `render` draws the edited file.
        let edited = d.join("edited.json");
        std::fs::write(&edited, text.replace(old, "\"color\":[0.9,0.1,0.1]")).unwrap();
        let want_b = d.join("render-b.png");
        render(
            &display,
            backend,
            &[&[edited.to_str().unwrap()][..], &size].concat(),
            &want_b,
        );
        assert!(
            same_pixels(&d.join("b.png"), &want_b),
            "{backend}: the colour edit"
        );
        assert!(
            !same_pixels(&d.join("a.png"), &d.join("b.png")),
            "the edit changed nothing"
        );
        // The broken edit: the last good image stays, and the message is
        // the one `render` prints for that file.
        assert!(
            same_pixels(&d.join("c.png"), &d.join("b.png")),
            "{backend}: kept image"
        );
        let broken = d.join("broken.json");
        std::fs::write(
            &broken,
            text.replace(old, "\"color\":[0.9,0.1,0.1]")
                .replace("\"max_bounces\": 3", "\"max_bounces\": \"three\""),
        )
        .unwrap();
        let o = speculum(&display)
            .current_dir(d)
            .args(["render", "broken.json", "-o", "x.png"])
            .output()
            .unwrap();
        assert!(!o.status.success());
        let render_error = String::from_utf8_lossy(&o.stderr).replace("broken.json", "room.json");
        let view_error = String::from_utf8_lossy(&out.stderr);
        let line = render_error
            .lines()
            .find(|l| l.starts_with("error:"))
            .unwrap();
        assert!(
            view_error.lines().any(|l| l == line),
            "{backend}: the viewer did not report `{line}`; it said:\n{view_error}"
        );
        // The fix recovers: max_bounces 2 now, as `render` draws it.
        let fixed = d.join("fixed.json");
        std::fs::write(
            &fixed,
            text.replace(old, "\"color\":[0.9,0.1,0.1]")
                .replace("\"max_bounces\": 3", "\"max_bounces\": 2"),
        )
        .unwrap();
        let want_d = d.join("render-d.png");
        render(
            &display,
            backend,
            &[&[fixed.to_str().unwrap()][..], &size].concat(),
            &want_d,
        );
        assert!(
            same_pixels(&d.join("d.png"), &want_d),
            "{backend}: the fixed edit"
        );
    }
}

#[test]
fn the_depth_overlay_in_the_window_shows_the_depth_the_tracer_reaches() {
    let scene_path = repo("scenes/corridor.json");
    let mut scene = speculum_scene::Scene::load(&scene_path).unwrap();
    let (w, h) = (200u32, 150u32);
    scene.camera.width = w;
    scene.camera.height = h;
    let tracer = speculum_scene::Tracer::new(&scene);
    let keys: Vec<(usize, String)> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let t = tracer.trace_pixel(x, y);
            (
                t.bounces.len(),
                format!(
                    "{:?} {:?}",
                    t.stop,
                    t.bounces.iter().map(|b| b.surface).collect::<Vec<_>>()
                ),
            )
        })
        .collect();
    for (backend, display) in backends() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let out = view(
            &display,
            d,
            backend,
            &[scene_path.to_str().unwrap(), "--size", "200", "150"],
            "wait 2\nset overlay depth\nwait 2\ncapture depth.png\nkey O\nwait 2\ncapture plain.png\nquit\n",
        );
        check(&out, "speculum view --overlay");
        let (_, _, pixels) = read_png(&d.join("depth.png"));
        let at = |x: i64, y: i64| (y * i64::from(w) + x) as usize;
        let (mut n, mut ok) = (0usize, 0usize);
        let mut depths = std::collections::BTreeSet::new();
        for y in 1..i64::from(h) - 1 {
            for x in 1..i64::from(w) - 1 {
                let key = &keys[at(x, y)];
                let edge =
                    (-1..=1).any(|dy| (-1..=1).any(|dx| keys[at(x + dx, y + dy)].1 != key.1));
                if edge {
                    continue;
                }
                n += 1;
                let c = speculum_wgpu::Overlay::depth_color(key.0);
                let want = c.map(|v| (v * 255.0).round() as u8);
                if pixels[at(x, y)] == want {
                    ok += 1;
                    depths.insert(key.0);
                }
            }
        }
        // The same verdict as every image comparison: the fraction, and a
        // floor on the pixels compared (the interior less the tracer's edges).
        let fraction = ok as f64 / n as f64;
        let pixels = (w * h) as usize;
        eprintln!(
            "{backend}: the depth overlay shows the traced depth on {:.3} % of {n} non-edge pixels \
             ({:.1} % of {pixels})",
            100.0 * fraction,
            100.0 * n as f64 / pixels as f64
        );
        assert!(
            n as f64 >= MIN_COMPARED_FRACTION * pixels as f64,
            "{backend}: only {n} of {pixels} pixels compared"
        );
        assert!(
            fraction >= REQUIRED_FRACTION,
            "{backend}: the window's depth overlay shows the traced depth on {fraction} of {n}"
        );
        assert!(depths.len() >= 3, "{backend}: depths shown {depths:?}");
        // O turned the overlay off again.
        assert!(!same_pixels(&d.join("depth.png"), &d.join("plain.png")));
    }
}

#[test]
fn a_failing_step_exits_1_naming_its_line_and_a_bad_script_never_opens() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.txt");
    std::fs::write(&path, "wait 1\nfly away\n").unwrap();
    let o = Command::new(BIN)
        .args(["view", "--script"])
        .arg(&path)
        .env("DISPLAY", ":0")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("s.txt:2: unknown step `fly`"), "{err}");
    for (backend, display) in backends() {
        let out = view(
            &display,
            dir.path(),
            backend,
            &["--size", "64", "48"],
            "wait 1\nexpect-error \"anything\"\nquit\n",
        );
        assert_eq!(out.status.code(), Some(1), "{backend}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("steps.txt:2: expected an error with `anything`, got none"),
            "{err}"
        );
    }
}

#[test]
fn without_a_display_the_viewer_says_what_is_missing() {
    let o = Command::new(BIN)
        .arg("view")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no display"), "{err}");
    assert!(
        err.contains("`speculum render` and `speculum trace` work without one"),
        "{err}"
    );
}

#[test]
fn an_edit_of_a_mesh_the_scene_names_reloads_it() {
    for (backend, display) in backends() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let scenes = repo("crates/speculum-wgpu/tests/scenes");
        for f in ["tori.json", "torus.obj"] {
            std::fs::copy(scenes.join(f), d.join(f)).unwrap();
        }
        let out = view(
            &display,
            d,
            backend,
            &["tori.json", "--size", "160", "120"],
            "wait 2\nscreenshot a.png\n\
             replace torus.obj \"v 0.850000 0.000000 0.000000\" \"v 1.850000 0.000000 0.000000\"\n\
             wait 2\nexpect-ok\nscreenshot b.png\nquit\n",
        );
        check(&out, "speculum view with a mesh edit");
        // `render` of the files as they are now (the edited mesh).
        let want = d.join("render.png");
        render(
            &display,
            backend,
            &[
                d.join("tori.json").to_str().unwrap(),
                "--width",
                "160",
                "--height",
                "120",
            ],
            &want,
        );
        assert!(
            same_pixels(&d.join("b.png"), &want),
            "{backend}: the mesh edit"
        );
        assert!(
            !same_pixels(&d.join("a.png"), &d.join("b.png")),
            "{backend}: the mesh edit changed nothing"
        );
    }
}

#[test]
fn a_gltf_model_views_as_it_renders() {
    let scene = repo("scenes/statue-between-mirrors.json");
    let scene_arg = scene.to_str().unwrap();
    for (backend, display) in backends() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let out = view(
            &display,
            d,
            backend,
            &[scene_arg, "--size", "200", "150"],
            "wait 2\nexpect-ok\nscreenshot shot.png\ncapture window.png\nquit\n",
        );
        check(&out, "speculum view of a glTF model");
        let want = d.join("render.png");
        render(
            &display,
            backend,
            &[scene_arg, "--width", "200", "--height", "150"],
            &want,
        );
        assert!(
            same_pixels(&d.join("shot.png"), &want),
            "{backend}: glTF screenshot"
        );
        let shown = agreement(&d.join("window.png"), &want);
        eprintln!("{backend}: the glTF scene's window: {}", shown.summary());
        if let Err(why) = shown.check() {
            panic!("{backend}: the window shows the glTF scene: {why}");
        }
    }
}

#[test]
fn stereo_shows_both_eyes_as_render_stereo_writes_them() {
    let scene = repo("scenes/mirror-room.json");
    let scene_arg = scene.to_str().unwrap();
    for (backend, display) in backends() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let out = view(
            &display,
            d,
            backend,
            &[scene_arg, "--size", "240", "100", "--stereo", "0.3"],
            "wait 2\nexpect-ok\nscreenshot shot.png\ncapture window.png\nquit\n",
        );
        check(&out, "speculum view --stereo");
        let want = d.join("render.png");
        render(
            &display,
            backend,
            &[
                scene_arg, "--width", "120", "--height", "100", "--stereo", "0.3",
            ],
            &want,
        );
        assert!(
            same_pixels(&d.join("shot.png"), &want),
            "{backend}: the stereo screenshot is render --stereo's image"
        );
        let shown = agreement(&d.join("window.png"), &want);
        eprintln!("{backend}: the stereo window: {}", shown.summary());
        if let Err(why) = shown.check() {
            panic!("{backend}: the window shows both eyes: {why}");
        }
        // The two halves are two eyes, not one image twice.
        let both = Rgba8Image::read_png(d.join("window.png")).unwrap();
        let differ = (0..100)
            .flat_map(|y| (0..120).map(move |x| (x, y)))
            .filter(|&(x, y)| both.pixel(x, y) != both.pixel(x + 120, y))
            .count();
        assert!(
            differ > 500,
            "{backend}: the halves differ at {differ} pixels only"
        );
    }
}

#[test]
fn a_mirrors_roughness_edited_in_the_window_draws_as_render_draws_it() {
    let scene = repo("scenes/floor-mirror.json");
    let scene_arg = scene.to_str().unwrap();
    let text = std::fs::read_to_string(&scene).unwrap();
    for (backend, display) in backends() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let out = view(
            &display,
            d,
            backend,
            &[scene_arg, "--size", "160", "120", "--technique", "texture"],
            "wait 2\nscreenshot sharp.png\nset roughness:0 0.3\nwait 3\nexpect-ok\n\
             screenshot rough.png\ncapture rough-window.png\nset roughness:0 2\nquit\n",
        );
        // The last step fails: the roughness is out of range, named with its line.
        assert_eq!(
            out.status.code(),
            Some(1),
            "{backend}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("steps.txt:8")
                && err.contains("mirrors[0].roughness: must be in [0, 1], got 2"),
            "{backend}: {err}"
        );
        // The same scene file with the floor at 0.3, rendered.
        let rough_scene = d.join("rough.json");
        let edited = text.replacen("\"reflectance\"", "\"roughness\": 0.3, \"reflectance\"", 1);
        assert_ne!(edited, text, "the floor mirror has a reflectance");
        std::fs::write(&rough_scene, edited).unwrap();
        let want = d.join("render.png");
        render(
            &display,
            backend,
            &[
                rough_scene.to_str().unwrap(),
                "--width",
                "160",
                "--height",
                "120",
                "--technique",
                "texture",
            ],
            &want,
        );
        assert!(
            same_pixels(&d.join("rough.png"), &want),
            "{backend}: the edited screenshot"
        );
        assert!(
            !same_pixels(&d.join("sharp.png"), &want),
            "{backend}: the edit changed nothing"
        );
        let shown = agreement(&d.join("rough-window.png"), &want);
        eprintln!("{backend}: the rough floor's window: {}", shown.summary());
        if let Err(why) = shown.check() {
            panic!("{backend}: the window shows the rough floor: {why}");
        }
    }
}
