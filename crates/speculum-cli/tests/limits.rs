//! The limits on files, end to end: every command refuses a scene that
//! names `/dev/zero`, a FIFO, a folder, a PNG whose header declares 30000 x
//! 30000 pixels, or a file over its size limit, with exit status 1, a
//! message naming the field, the file and the limit, and no output file;
//! each within a time and memory bound.
//!
//! Memory is bounded by running the binary under `ulimit -v` (its address
//! space, which is at least its resident memory): a kernel-enforced cap
//! fails a run that ever needs more, however briefly, where sampling
//! `/proc/<pid>/status` could miss the peak of a process that lives a few
//! milliseconds. The files are made here, never stored.

#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The address-space cap of each run, in KiB: 200 MB, the most a refusal may take.
/// A refusal needs the binary and a few pages; the cases it guards took 5 GB
/// (the PNG) or grew without end (`/dev/zero`).
const MEMORY_KIB: u64 = 200 * 1024;

/// Each run must end within this (the refusals take milliseconds; the
/// margin is for a loaded machine). Past it the run is killed and the test fails.
const DEADLINE: Duration = Duration::from_secs(10);

/// Runs `speculum args` under the memory cap, killed at the deadline.
fn bounded(args: &[&str]) -> (Output, Duration) {
    let start = Instant::now();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_KIB} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_speculum"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run speculum under sh");
    loop {
        match child.try_wait().expect("wait for speculum") {
            Some(_) => break,
            None if start.elapsed() > DEADLINE => {
                let _ = child.kill();
                let _ = child.wait();
                panic!("speculum {args:?} ran past {DEADLINE:?}");
            }
            None => std::thread::sleep(Duration::from_millis(5)),
        }
    }
    let elapsed = start.elapsed();
    (
        child.wait_with_output().expect("speculum's output"),
        elapsed,
    )
}

/// A scene in `dir` (written as `name`) with `objects` and `mirrors`.
fn scene(dir: &Path, name: &str, objects: &str, mirrors: &str) -> PathBuf {
    let text = format!(
        r#"{{
  "camera": {{"eye": [0, 1.6, 4.5], "target": [0, 0.4, 0], "up": [0, 1, 0],
             "fov_y_deg": 55, "near": 0.1, "far": 100, "width": 32, "height": 24}},
  "background": [0.1, 0.12, 0.2], "max_bounces": 1,
  "objects": [{objects}], "mirrors": [{mirrors}]
}}"#
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn mesh(path: &Path) -> String {
    format!(
        r#"{{"kind": "mesh", "path": "{}", "color": [1, 1, 1]}}"#,
        path.display()
    )
}

fn textured_floor(texture: &Path) -> String {
    format!(
        r#"{{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1], "half_size": [2.5, 2],
            "reflectance": [0.7, 0.7, 0.75],
            "surface": {{"texture": "{}", "mix": 0.5}}}}"#,
        texture.display()
    )
}

/// PNG chunk CRC-32 (reflected polynomial 0xEDB88320), bit by bit.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A 68-byte PNG whose IHDR declares `w x h` 8-bit RGB (2.7 GB decoded at
/// 30000 x 30000), with an empty zlib stream as its only IDAT.
fn lying_png(w: u32, h: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = [0u8; 13];
    ihdr[..4].copy_from_slice(&w.to_be_bytes());
    ihdr[4..8].copy_from_slice(&h.to_be_bytes());
    ihdr[8..].copy_from_slice(&[8, 2, 0, 0, 0]);
    let idat = [0x78, 0x01, 0x01, 0, 0, 0xff, 0xff, 0, 0, 0, 1];
    for (kind, data) in [
        (b"IHDR", &ihdr[..]),
        (b"IDAT", &idat[..]),
        (b"IEND", &[][..]),
    ] {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let start = out.len();
        out.extend_from_slice(kind);
        out.extend_from_slice(data);
        let crc = crc32(&out[start..]);
        out.extend_from_slice(&crc.to_be_bytes());
    }
    out
}

/// A sparse file of `len` zero bytes: its size is real, its blocks are not.
fn sparse(path: &Path, len: u64) {
    std::fs::File::create(path).unwrap().set_len(len).unwrap();
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(status.success(), "mkfifo {}", path.display());
}

/// Runs every command on `scene` and checks the refusal: exit status 1,
/// each of `needles` in the message, no output file, within the bounds.
fn refused_by_every_command(dir: &Path, scene: &Path, needles: &[&str]) {
    for cmd in ["trace", "render", "plan", "diagram"] {
        let png = dir.join(format!("out-{cmd}.png"));
        let mut args = vec![cmd, scene.to_str().unwrap()];
        if cmd != "plan" {
            args.extend(["-o", png.to_str().unwrap()]);
        }
        let (out, elapsed) = bounded(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{cmd} {}: {err}",
            scene.display()
        );
        for needle in needles {
            assert!(err.contains(needle), "{cmd}: wanted {needle:?} in: {err}");
        }
        assert!(
            !err.contains("panicked"),
            "{cmd}: a refusal, not a panic: {err}"
        );
        assert!(out.stdout.is_empty(), "{cmd}: nothing on stdout");
        assert!(!png.exists(), "{cmd}: no output file");
        eprintln!("{cmd} {}: refused in {elapsed:?}", scene.display());
    }
}

#[test]
fn a_dev_zero_mesh_is_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(
        dir.path(),
        "zero-mesh.json",
        &mesh(Path::new("/dev/zero")),
        "",
    );
    refused_by_every_command(
        dir.path(),
        &s,
        &[
            "zero-mesh.json: objects[0].path: /dev/zero: it is a character device, not a regular file",
        ],
    );
}

#[test]
fn dev_zero_as_the_scene_is_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    refused_by_every_command(
        dir.path(),
        Path::new("/dev/zero"),
        &["error: /dev/zero: it is a character device, not a regular file"],
    );
}

#[test]
fn a_png_whose_header_declares_30000_pixels_a_side_is_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let bomb = dir.path().join("bomb.png");
    std::fs::write(&bomb, lying_png(30000, 30000)).unwrap();
    let s = scene(dir.path(), "bomb.json", "", &textured_floor(&bomb));
    refused_by_every_command(
        dir.path(),
        &s,
        &[
            "bomb.json: mirrors[0].surface.texture: ",
            "bomb.png: the texture is 30000 texels wide, more than the limit of 8192",
        ],
    );
}

#[test]
fn fifos_and_folders_are_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    mkfifo(&fifo);
    // Nothing writes to the FIFO: a command that opened it to read would
    // block until the deadline.
    refused_by_every_command(dir.path(), &fifo, &["pipe: it is a FIFO"]);
    let s = scene(dir.path(), "fifo-mesh.json", &mesh(&fifo), "");
    refused_by_every_command(dir.path(), &s, &["objects[0].path: ", "pipe: it is a FIFO"]);
    let s = scene(dir.path(), "fifo-texture.json", "", &textured_floor(&fifo));
    refused_by_every_command(
        dir.path(),
        &s,
        &["mirrors[0].surface.texture: ", "pipe: it is a FIFO"],
    );
    let folder = dir.path().join("models");
    std::fs::create_dir(&folder).unwrap();
    refused_by_every_command(dir.path(), &folder, &["models: it is a folder"]);
    let s = scene(dir.path(), "folder-mesh.json", &mesh(&folder), "");
    refused_by_every_command(
        dir.path(),
        &s,
        &["objects[0].path: ", "models: it is a folder"],
    );
}

#[test]
fn files_over_their_size_limits_are_refused_before_they_are_read() {
    // Sparse files one MiB over each default limit (docs/scene-format.md):
    // reading any of them would take far more than the memory cap.
    let dir = tempfile::tempdir().unwrap();
    let mib = 1u64 << 20;
    let big_scene = dir.path().join("big.json");
    sparse(&big_scene, 33 * mib);
    refused_by_every_command(
        dir.path(),
        &big_scene,
        &[
            "big.json: the file is 34603008 bytes, more than the limit of 33554432 bytes for a scene file",
        ],
    );
    let big_mesh = dir.path().join("big.obj");
    sparse(&big_mesh, 513 * mib);
    let s = scene(dir.path(), "big-mesh.json", &mesh(&big_mesh), "");
    refused_by_every_command(
        dir.path(),
        &s,
        &[
            "objects[0].path: ",
            "big.obj: the file is 537919488 bytes, more than the limit of 536870912 bytes for a mesh file",
        ],
    );
    let big_png = dir.path().join("big.png");
    sparse(&big_png, 321 * mib);
    let s = scene(
        dir.path(),
        "big-texture.json",
        "",
        &textured_floor(&big_png),
    );
    refused_by_every_command(
        dir.path(),
        &s,
        &[
            "mirrors[0].surface.texture: ",
            "big.png: the file is 336592896 bytes, more than the limit of 335544320 bytes for a texture file",
        ],
    );
}

#[test]
fn a_texture_within_the_limits_still_traces_under_the_same_bounds() {
    // The bounds are not what refuses the cases above: a real textured
    // scene runs to completion under them.
    let dir = tempfile::tempdir().unwrap();
    let texture = dir.path().join("checker.png");
    let file = std::fs::File::create(&texture).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), 64, 64);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let texels: Vec<u8> = (0..64 * 64)
        .flat_map(|i| {
            let on = ((i % 64) / 8 + (i / 64) / 8) % 2 == 0;
            [if on { 230 } else { 20 }; 3]
        })
        .collect();
    enc.write_header()
        .unwrap()
        .write_image_data(&texels)
        .unwrap();
    let s = scene(dir.path(), "ok.json", "", &textured_floor(&texture));
    let png = dir.path().join("ok.png");
    let (out, _) = bounded(&["trace", s.to_str().unwrap(), "-o", png.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(png.exists());
}
