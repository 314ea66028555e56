//! Glossy mirrors on the command line: `trace` draws them (its paths and
//! seed flags), `render --technique texture` draws them on the GPU, and
//! `render` and `view` with another technique refuse them by name before
//! opening a GPU or a window, and write nothing.

mod common;

use common::{scene_path, skipped_without_gpu, speculum, speculum_with, stderr};

const REFUSAL: &str = "glossy.json: the `stencil` technique cannot render this scene: mirrors[0] \
                       is glossy (roughness 0.2): glossy mirrors are drawn by the texture \
                       technique (`--technique texture`, Technique::Texture)";

#[test]
fn render_draws_a_glossy_mirror_with_the_texture_technique() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("out.png");
    let out = speculum(&[
        "render",
        &scene_path("glossy.json"),
        "--technique",
        "texture",
        "--width",
        "64",
        "--height",
        "48",
        "-o",
        png.to_str().unwrap(),
    ]);
    if skipped_without_gpu(
        "render_draws_a_glossy_mirror_with_the_texture_technique",
        &out,
    ) {
        return;
    }
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(png.exists());
}

#[test]
fn render_refuses_a_glossy_mirror_by_name_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("out.png");
    let out = speculum(&[
        "render",
        &scene_path("glossy.json"),
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains(REFUSAL), "{}", stderr(&out));
    assert!(!png.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn view_refuses_a_glossy_mirror_before_it_opens_a_window() {
    let out = speculum_with(&["view", &scene_path("glossy.json")], |c| {
        c.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
    });
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains(REFUSAL), "{}", stderr(&out));
    assert!(!stderr(&out).contains("no display"), "{}", stderr(&out));
}

#[test]
fn trace_draws_glossy_mirrors_with_its_paths_and_seed() {
    let dir = tempfile::tempdir().unwrap();
    let trace = |name: &str, extra: &[&str]| {
        let png = dir.path().join(name);
        let mut args = vec![
            "trace".to_owned(),
            scene_path("glossy.json"),
            "-o".to_owned(),
            png.display().to_string(),
            "--width".to_owned(),
            "32".to_owned(),
            "--height".to_owned(),
            "24".to_owned(),
        ];
        args.extend(extra.iter().map(|s| (*s).to_owned()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = speculum(&args);
        assert!(out.status.success(), "{}", stderr(&out));
        (std::fs::read(&png).unwrap(), stderr(&out))
    };
    let (a, said) = trace("a.png", &["--rough-samples", "16"]);
    assert!(
        said.contains(
            "32x24, CPU reference, 1 ray per pixel, 16 paths per pixel on glossy mirrors (seed 0)"
        ),
        "{said}"
    );
    let (again, _) = trace("b.png", &["--rough-samples", "16", "--seed", "0"]);
    assert_eq!(a, again, "the same seed gives the same bytes");
    let (other, _) = trace("c.png", &["--rough-samples", "16", "--seed", "7"]);
    assert_ne!(a, other, "another seed draws other paths");
    // 2 x 2 grid points, 10 paths asked: 3 at each, 12 in all.
    let (_, said) = trace("d.png", &["--rough-samples", "10", "--samples", "2"]);
    assert!(
        said.contains("4 rays per pixel, 12 paths per pixel"),
        "{said}"
    );

    let out = speculum(&[
        "trace",
        &scene_path("glossy.json"),
        "-o",
        dir.path().join("e.png").to_str().unwrap(),
        "--rough-samples",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("invalid value '0' for '--rough-samples <N>'"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.path().join("e.png").exists());
}
