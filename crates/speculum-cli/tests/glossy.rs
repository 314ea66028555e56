//! Glossy mirrors on the command line: `trace` draws them (its paths and
//! seed flags), `render` draws them on the GPU with every technique and
//! sample count, and `render` and `view` refuse a magnifying glossy mirror
//! by name before opening a GPU or a window, and write nothing.

mod common;

use common::{scene_path, skipped_without_gpu, speculum, speculum_with, stderr};

const REFUSAL: &str = "magnify-glossy.json: mirrors[0]: a magnifying glossy mirror (magnify 0.7, \
                       roughness 0.2) is not drawn by the GPU renderer; `speculum trace` \
                       renders it";

#[test]
fn render_draws_a_glossy_mirror_with_every_technique() {
    let dir = tempfile::tempdir().unwrap();
    // Each technique at one sample, the stencil technique at four, and
    // both eyes of a headset side by side: (flags, the image's width).
    let mut cases: Vec<(Vec<&str>, u32)> = [
        "stencil",
        "texture",
        "background",
        "clip-planes",
        "stencil-first",
    ]
    .iter()
    .map(|t| (vec!["--technique", *t], 64))
    .collect();
    cases.push((vec!["--msaa", "4"], 64));
    cases.push((vec!["--stereo", "0.064"], 128));
    for (i, (flags, width)) in cases.iter().enumerate() {
        let png = dir.path().join(format!("{i}.png"));
        let mut args = vec![
            "render".to_owned(),
            scene_path("glossy.json"),
            "--width".to_owned(),
            "64".to_owned(),
            "--height".to_owned(),
            "48".to_owned(),
            "-o".to_owned(),
            png.display().to_string(),
        ];
        args.extend(flags.iter().map(|f| (*f).to_owned()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = speculum(&args);
        if skipped_without_gpu("render_draws_a_glossy_mirror_with_every_technique", &out) {
            return;
        }
        let said = stderr(&out);
        if flags.contains(&"clip-planes") && said.contains("CLIP_DISTANCES") {
            // An adapter without clip distances refuses the technique.
            assert_eq!(out.status.code(), Some(1), "{said}");
            continue;
        }
        assert!(out.status.success(), "{flags:?}: {said}");
        let file = std::io::BufReader::new(std::fs::File::open(&png).unwrap());
        let reader = png::Decoder::new(file).read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (*width, 48));
    }
}

/// `scenes/glossy.json` with its floor magnifying (`magnify` 0.7), written
/// into `dir`.
fn magnifying_glossy_scene(dir: &std::path::Path) -> std::path::PathBuf {
    let json = std::fs::read_to_string(scene_path("glossy.json")).unwrap();
    let json = json.replacen(
        r#""roughness":0.2}"#,
        r#""roughness":0.2,"magnify":0.7}"#,
        1,
    );
    assert!(json.contains("magnify"), "the floor's entry changed");
    let path = dir.join("magnify-glossy.json");
    std::fs::write(&path, json).unwrap();
    path
}

#[test]
fn render_refuses_a_magnifying_glossy_mirror_by_name_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scene = magnifying_glossy_scene(dir.path());
    let out_dir = tempfile::tempdir().unwrap();
    let png = out_dir.path().join("out.png");
    let out = speculum(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains(REFUSAL), "{}", stderr(&out));
    assert!(!png.exists());
    assert_eq!(std::fs::read_dir(out_dir.path()).unwrap().count(), 0);
}

#[test]
fn view_refuses_a_magnifying_glossy_mirror_before_it_opens_a_window() {
    let dir = tempfile::tempdir().unwrap();
    let scene = magnifying_glossy_scene(dir.path());
    let out = speculum_with(&["view", scene.to_str().unwrap()], |c| {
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
