//! What the `speculum` binary prints around its work: on success one
//! `wrote ...` line on stderr (none with `--quiet`), warnings on lines of
//! their own starting with `warning:`, nothing that looks like an error,
//! Mesa's start-up noise included, however `XDG_RUNTIME_DIR` is set.

mod common;

use common::*;

use std::path::Path;
use std::process::Output;

/// The stderr of a successful run: exactly one `wrote PATH (DETAILS)` line,
/// every other line a warning, none starting with `error`. Returns DETAILS.
fn wrote_line(out: &Output, path: &Path) -> String {
    assert!(out.status.success(), "{}", stderr(out));
    let text = stderr(out);
    let mut wrote = Vec::new();
    for line in text.lines() {
        assert!(
            !line.trim_start().to_ascii_lowercase().starts_with("error"),
            "a line that looks like an error on success: {line:?} in\n{text}"
        );
        if let Some(rest) = line.strip_prefix("wrote ") {
            wrote.push(rest.to_owned());
        } else {
            assert!(line.starts_with("warning: "), "{line:?} in\n{text}");
        }
    }
    assert_eq!(wrote.len(), 1, "one `wrote` line in\n{text}");
    let prefix = format!("{} (", path.display());
    let details = wrote[0]
        .strip_prefix(&prefix)
        .and_then(|r| r.strip_suffix(')'))
        .unwrap_or_else(|| panic!("`wrote {prefix}...)`: {}", wrote[0]));
    details.to_owned()
}

/// The README's first command, as a new user runs it: with
/// `XDG_RUNTIME_DIR` unset (or empty, or not a folder) Mesa's drivers
/// would print `error: XDG_RUNTIME_DIR is invalid ...`; the CLI gives them
/// a private folder, so stderr holds only the `wrote` line.
#[test]
fn render_says_what_it_wrote_and_nothing_that_looks_like_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("demo.png");
    let args = [
        "render",
        "-o",
        png.to_str().unwrap(),
        "--width",
        "160",
        "--height",
        "100",
    ];
    let unset = speculum_with(&args, |c| {
        c.env_remove("XDG_RUNTIME_DIR");
    });
    if skipped_without_gpu("render_says_what_it_wrote", &unset) {
        return;
    }
    let details = wrote_line(&unset, &png);
    // The demo has three mirrors: more than the camera's own pass.
    let passes: usize = details
        .strip_prefix("160x100, ")
        .and_then(|r| r.strip_suffix(" passes"))
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("160x100, N passes: {details}"));
    assert!(passes > 1, "{details}");
    for value in ["", "relative/folder", "/nonexistent/runtime/dir"] {
        let out = speculum_with(&args, |c| {
            c.env("XDG_RUNTIME_DIR", value);
        });
        assert_eq!(wrote_line(&out, &png), details, "XDG_RUNTIME_DIR={value:?}");
    }
    // --quiet: nothing at all on stderr.
    let mut quiet = args.to_vec();
    quiet.push("--quiet");
    let out = speculum_with(&quiet, |c| {
        c.env_remove("XDG_RUNTIME_DIR");
    });
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stderr(&out), "");
    // A failure in the re-run command: its one error, its exit status.
    let bad = dir.path().join("bad.png");
    let out = speculum_with(
        &["render", "-o", bad.to_str().unwrap(), "--msaa", "3"],
        |c| {
            c.env_remove("XDG_RUNTIME_DIR");
        },
    );
    assert_eq!(out.status.code(), Some(1));
    let text = stderr(&out);
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(text.starts_with("error: --msaa"), "{text}");
    assert!(!bad.exists());
}

#[test]
fn trace_and_diagram_say_what_they_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("ref.png");
    let out = speculum(&[
        "trace",
        &scene_path("floor-mirror.json"),
        "-o",
        png.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "24",
        "--samples",
        "2",
    ]);
    // 2 x 2 samples: 4 rays per pixel.
    assert_eq!(
        wrote_line(&out, &png),
        "32x24, CPU reference, 4 rays per pixel"
    );
    let out = speculum(&[
        "trace",
        &scene_path("floor-mirror.json"),
        "-o",
        png.to_str().unwrap(),
        "--width",
        "8",
        "--height",
        "6",
        "-q",
    ]);
    assert!(out.status.success());
    assert_eq!(stderr(&out), "");

    let diagram = dir.path().join("d.png");
    let out = speculum(&[
        "diagram",
        &scene_path("corridor.json"),
        "-o",
        diagram.to_str().unwrap(),
        "--size",
        "300",
        "200",
    ]);
    // The corridor: the camera and 6 bounces between two facing mirrors
    // (its plan, worked in the planner's tests): 7 passes.
    assert_eq!(wrote_line(&out, &diagram), "300x200 plan diagram, 7 passes");
}

/// A polygon mirror listed clockwise faces the wall it hangs on: the scene
/// is valid, every command works, and each says so once, naming
/// `mirrors[0]` and what to do.
#[test]
fn a_mirror_facing_the_wall_is_a_warning_not_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "wall.json",
        r#"{
 "camera": {"eye": [0, 1, 5], "target": [0, 1, 0], "up": [0, 1, 0], "fov_y_deg": 60,
            "near": 0.1, "far": 100, "width": 32, "height": 24},
 "background": [0.2, 0.2, 0.3], "max_bounces": 2,
 "objects": [{"kind": "box", "center": [0, 0.5, 0], "half_extents": [0.5, 0.5, 0.5], "color": [1, 0, 0]}],
 "mirrors": [{"vertices": [[-2, 0, -3], [-2, 2, -3], [2, 2, -3], [2, 0, -3]], "reflectance": [0.9, 0.9, 0.9]}]
}"#,
    );
    let png = dir.path().join("wall.png");
    for args in [
        vec!["plan", scene.to_str().unwrap()],
        vec![
            "trace",
            scene.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
        ],
        vec![
            "diagram",
            scene.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
        ],
    ] {
        let out = speculum(&args);
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
        let text = stderr(&out);
        let warnings: Vec<&str> = text
            .lines()
            .filter(|l| l.starts_with("warning: "))
            .collect();
        assert_eq!(warnings.len(), 1, "{args:?}: {text}");
        assert!(
            warnings[0].contains("wall.json: mirrors[0]: ")
                && warnings[0].contains("reverse order"),
            "{}",
            warnings[0]
        );
    }
}

/// The tree names mirrors by letter; the legend says once which is which.
#[test]
fn plan_says_which_mirror_each_letter_is() {
    let out = speculum(&["plan", &scene_path("demo.json")]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    let legend: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("mirrors: "))
        .collect();
    // The demo's three mirrors, in file order.
    assert_eq!(
        legend,
        ["mirrors: A = mirrors[0], B = mirrors[1], C = mirrors[2]"],
        "{text}"
    );
    assert_eq!(text.matches("A = mirrors[0]").count(), 1);
    // No mirror, no legend.
    let out = speculum(&["plan", &scene_path("orientation.json")]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains("mirrors: "), "{text}");
}

#[test]
fn help_names_the_lecture() {
    let out = speculum(&["diagram", "--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("Advanced Shading Techniques"), "{help}");
    assert!(help.contains("Figure 54"), "{help}");
}

/// `speculum adapters` names what Vulkan and GL offer, the way `render`
/// and the GPU tests ask for it.
#[test]
fn adapters_lists_vulkan_and_gl() {
    let out = speculum_with(&["adapters"], |c| {
        c.env_remove("XDG_RUNTIME_DIR");
    });
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert!(
        lines[0].starts_with("vulkan: ") && lines[1].starts_with("gl: "),
        "{text}"
    );
    let found = lines.iter().filter(|l| !l.contains(": none (")).count();
    if found == 0 {
        assert_eq!(out.status.code(), Some(1));
        assert!(
            stderr(&out).starts_with("error: no GPU adapter"),
            "{}",
            stderr(&out)
        );
        assert!(
            std::env::var("SPECULUM_REQUIRE_GPU").as_deref() != Ok("1"),
            "SPECULUM_REQUIRE_GPU=1 but no adapter: {text}"
        );
    } else {
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(stderr(&out), "", "nothing on stderr: no Mesa noise");
    }
}
