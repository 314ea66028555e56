//! Golden images, exact to the pixel: every scene in `tests/scenes/` in
//! every mode.
//!
//! Regenerate (after checking the new pictures by eye) with
//!
//! ```text
//! SPECULUM_BLESS=1 cargo test -p speculum-preview --test golden
//! ```
//!
//! On a mismatch the test writes `<name>-actual.png` and
//! `<name>-difference.png` (differing pixels red, the rest faded) under
//! `target/tmp/speculum-preview-golden/`, never into the source tree.

use std::path::{Path, PathBuf};

use speculum_preview::{DiagramOptions, Mode, Pixmap, encode_png, render_diagram};
use speculum_scene::{PlanOptions, Scene};

const MODES: [Mode; 3] = [Mode::Plan, Mode::Viewpoint, Mode::Scene];

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The options every golden image uses.
fn golden_options(mode: Mode) -> DiagramOptions {
    DiagramOptions {
        mode,
        size: (720, 480),
        rays: 9,
        ..DiagramOptions::default()
    }
}

fn difference(expected: &Pixmap, actual: &Pixmap) -> Pixmap {
    let mut diff = Pixmap::new(actual.width(), actual.height()).expect("same size as actual");
    for (i, (px, a)) in diff
        .data_mut()
        .chunks_exact_mut(4)
        .zip(actual.data().chunks_exact(4))
        .enumerate()
    {
        let e = &expected.data()[i * 4..i * 4 + 4];
        if e != a {
            px.copy_from_slice(&[255, 0, 0, 255]);
        } else {
            let g = 255 - (255 - a[1]) / 4;
            px.copy_from_slice(&[g, g, g, 255]);
        }
    }
    diff
}

/// Renders `scene_file` in every mode and compares with (or, blessing, writes) the goldens.
fn check_scene(scene_file: &str) {
    check_scene_modes(scene_file, &MODES);
}

/// Renders `scene_file` in `modes` and compares with (or, blessing, writes) the goldens.
fn check_scene_modes(scene_file: &str, modes: &[Mode]) {
    let bless = std::env::var_os("SPECULUM_BLESS").is_some_and(|v| v != "0");
    let scene =
        Scene::load(manifest().join("tests/scenes").join(scene_file)).expect("example scene loads");
    let plan = scene
        .plan(&PlanOptions::default())
        .expect("example scene plans");
    let stem = scene_file.trim_end_matches(".json");
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("speculum-preview-golden");
    let mut failures = Vec::new();
    for &mode in modes {
        let name = format!("{stem}-{mode}");
        let actual = render_diagram(&scene, &plan, &golden_options(mode)).expect("diagram renders");
        let golden_path = manifest().join("tests/images").join(format!("{name}.png"));
        if bless {
            std::fs::write(&golden_path, encode_png(&actual).unwrap()).unwrap();
            continue;
        }
        let expected = match std::fs::read(&golden_path) {
            Ok(bytes) => Pixmap::decode_png(&bytes).expect("golden image decodes"),
            Err(e) => {
                failures.push(format!(
                    "{}: {e} (bless with SPECULUM_BLESS=1)",
                    golden_path.display()
                ));
                continue;
            }
        };
        let same_size = (expected.width(), expected.height()) == (actual.width(), actual.height());
        if same_size && expected.data() == actual.data() {
            continue;
        }
        std::fs::create_dir_all(&out_dir).unwrap();
        let actual_path = out_dir.join(format!("{name}-actual.png"));
        std::fs::write(&actual_path, encode_png(&actual).unwrap()).unwrap();
        let mut note = format!(
            "{name}: differs from {}; actual: {}",
            golden_path.display(),
            actual_path.display()
        );
        if same_size {
            let diff_path = out_dir.join(format!("{name}-difference.png"));
            std::fs::write(
                &diff_path,
                encode_png(&difference(&expected, &actual)).unwrap(),
            )
            .unwrap();
            let n = expected
                .data()
                .chunks_exact(4)
                .zip(actual.data().chunks_exact(4))
                .filter(|(a, b)| a != b)
                .count();
            note += &format!(", {n} pixels differ, difference: {}", diff_path.display());
        } else {
            note += &format!(
                ", size {}x{} vs golden {}x{}",
                actual.width(),
                actual.height(),
                expected.width(),
                expected.height()
            );
        }
        failures.push(note);
    }
    assert!(
        failures.is_empty(),
        "golden image mismatches:\n{}",
        failures.join("\n")
    );
}

/// A convex sphere mirror among objects (no planar mirror, so the three
/// modes would draw the same): the ball, the reflection point P and the
/// virtual vertex V of each object's centre, and a water puddle.
#[test]
fn sphere_mirror() {
    check_scene_modes("sphere-mirror.json", &[Mode::Plan]);
}

#[test]
fn corridor() {
    check_scene("corridor.json");
}

#[test]
fn floor_mirror() {
    check_scene("floor-mirror.json");
}

#[test]
fn mirror_room() {
    check_scene("mirror-room.json");
}

#[test]
fn orientation() {
    check_scene("orientation.json");
}

/// A room with a pair of portals (blue on the back wall, orange on the
/// right wall, each the other's exit) and a mirror: portal footprints and
/// links, virtual eyes behind the exits (plain and after the mirror),
/// rays jumping from entry to exit, the scene moved through blue.
#[test]
fn portal_room() {
    check_scene("portal-room.json");
}

/// Drawing twice gives the same pixels (no hidden state, no randomness).
#[test]
fn drawing_is_deterministic() {
    let scene = Scene::load(manifest().join("tests/scenes/mirror-room.json")).unwrap();
    let plan = scene.plan(&PlanOptions::default()).unwrap();
    let a = render_diagram(&scene, &plan, &golden_options(Mode::Plan)).unwrap();
    let b = render_diagram(&scene, &plan, &golden_options(Mode::Plan)).unwrap();
    assert_eq!(a.data(), b.data());
}
