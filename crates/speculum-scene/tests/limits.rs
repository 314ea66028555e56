//! Limits on the files a scene names: each refuses what is over it (files
//! made here: `/dev/zero`, FIFOs, folders, a PNG whose header lies, OBJs
//! past a triangle limit) and loads real content at the limit. Small
//! limits are passed with `Scene::load_with_limits`, so the files stay tiny.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

use speculum_scene::limits::{Exceeded, FileError, FileKind, Found, Limit, Limits};
use speculum_scene::{MAX_IMAGE_SIZE, Scene, SceneError, SceneErrorKind, Shape};

/// A scene in `dir` with `objects` and `mirrors` (JSON array bodies).
fn scene(dir: &Path, objects: &str, mirrors: &str) -> PathBuf {
    let text = format!(
        r#"{{
  "camera": {{"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 4}},
  "background": [0, 0, 0], "max_bounces": 1,
  "objects": [{objects}], "mirrors": [{mirrors}]
}}"#
    );
    let path = dir.join("scene.json");
    std::fs::write(&path, text).unwrap();
    path
}

fn mesh_object(path: &str) -> String {
    format!(r#"{{"kind": "mesh", "path": "{path}", "color": [1, 1, 1]}}"#)
}

fn textured_mirror(texture: &str) -> String {
    format!(
        r#"{{"center": [0, 0, 0], "normal": [0, 0, 1], "up": [0, 1, 0], "half_size": [1, 1],
            "reflectance": [1, 1, 1], "surface": {{"texture": "{texture}", "mix": 0.5}}}}"#
    )
}

/// An OBJ of `n` separate triangles (each with its own three vertices, all
/// of non-zero area).
fn triangles_obj(n: usize) -> String {
    let mut s = String::new();
    for i in 0..n {
        let x = i as f32;
        s += &format!("v {x} 0 0\nv {} 0 0\nv {x} 1 0\n", x + 1.0);
        s += &format!("f {} {} {}\n", 3 * i + 1, 3 * i + 2, 3 * i + 3);
    }
    s
}

/// The limit a load was refused by, with the error's field path.
fn limit_of(err: &SceneError) -> (&str, Exceeded) {
    match &err.kind {
        SceneErrorKind::Limit { path, exceeded, .. } => (path, *exceeded),
        other => panic!("not a limit error: {other:?} ({err})"),
    }
}

/// Runs `f` on another thread and fails the test if it takes longer than
/// `secs` (a loader that blocks on a FIFO would never return).
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs))
        .expect("the loader returned in time")
}

fn mkfifo(path: &Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("run mkfifo");
    assert!(status.success(), "mkfifo {}", path.display());
}

/// The CRC-32 of PNG chunks (ISO 3309, reflected polynomial 0xEDB88320),
/// bit by bit: independent of the `png` crate.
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

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
}

/// A PNG of a signature, an IHDR that declares `width x height` 8-bit RGB,
/// an IDAT of an empty zlib stream and IEND: a header that lies (decoding
/// would find no pixels at all).
fn lying_png(width: u32, height: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&width.to_be_bytes());
    ihdr.extend_from_slice(&height.to_be_bytes());
    // bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    chunk(&mut out, b"IHDR", &ihdr);
    // zlib header 78 01, one final stored block of length 0 (01 0000 ffff),
    // Adler-32 of nothing (1).
    chunk(
        &mut out,
        b"IDAT",
        &[0x78, 0x01, 0x01, 0, 0, 0xff, 0xff, 0, 0, 0, 1],
    );
    chunk(&mut out, b"IEND", &[]);
    out
}

/// A real `width x height` 8-bit RGB PNG, mid grey.
fn grey_png(path: &Path, width: u32, height: u32) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let data = vec![128u8; (width * height * 3) as usize];
    enc.write_header().unwrap().write_image_data(&data).unwrap();
}

#[test]
fn the_defaults_are_the_documented_values() {
    // docs/scene-format.md, "Limits on files": the texture limit is the
    // CLI's image limit; the rest are the documented numbers.
    let d = Limits::DEFAULT;
    assert_eq!(d.texture_size, MAX_IMAGE_SIZE);
    assert_eq!(d.scene_file_bytes, 32 << 20);
    assert_eq!(d.mesh_file_bytes, 512 << 20);
    assert_eq!(d.texture_file_bytes, 320 << 20);
    assert_eq!(d.mesh_triangles, 4 << 20);
    assert_eq!(d.scene_triangles, 8 << 20);
    assert_eq!(d.decoded_bytes, 1 << 30);
    // Three f32 vertices and an f32 normal: the size of a decoded triangle.
    assert_eq!(Limits::TRIANGLE_BYTES, 4 * 3 * 4);
    assert_eq!(
        Limits::TRIANGLE_BYTES,
        std::mem::size_of::<speculum_scene::Triangle>() as u64
    );
    assert_eq!(Limits::default(), d);
}

#[test]
fn dev_zero_is_refused_as_scene_mesh_and_texture() {
    let err = within(5, || Scene::load("/dev/zero").unwrap_err());
    assert_eq!(
        err.to_string(),
        "/dev/zero: it is a character device, not a regular file (only regular files are read)"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = scene(dir.path(), &mesh_object("/dev/zero"), "");
    let err = within(5, move || Scene::load(&path).unwrap_err());
    assert_eq!(err.path(), Some("objects[0].path"));
    assert!(
        err.to_string()
            .ends_with("objects[0].path: /dev/zero: it is a character device, not a regular file (only regular files are read)"),
        "{err}"
    );
    let path = scene(dir.path(), "", &textured_mirror("/dev/zero"));
    let err = within(5, move || Scene::load(&path).unwrap_err());
    assert_eq!(err.path(), Some("mirrors[0].surface.texture"));
    assert!(err.to_string().contains("character device"), "{err}");
}

#[test]
fn fifos_are_refused_without_blocking() {
    // Nothing ever writes to these FIFOs: a loader that opened one for
    // reading the ordinary way would block for ever.
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    mkfifo(&fifo);
    let f = fifo.clone();
    let err = within(5, move || Scene::load(&f).unwrap_err());
    assert!(
        matches!(&err.kind, SceneErrorKind::Invalid { path, message }
            if path.is_empty() && message.contains("a FIFO, not a regular file")),
        "{err}"
    );
    let path = scene(dir.path(), &mesh_object("pipe"), "");
    let err = within(5, move || Scene::load(&path).unwrap_err());
    assert_eq!(err.path(), Some("objects[0].path"));
    assert!(err.to_string().contains("pipe: it is a FIFO"), "{err}");
    let path = scene(dir.path(), "", &textured_mirror("pipe"));
    let err = within(5, move || Scene::load(&path).unwrap_err());
    assert_eq!(err.path(), Some("mirrors[0].surface.texture"));
    assert!(err.to_string().contains("pipe: it is a FIFO"), "{err}");
    // The opener itself, which a glTF loader or a viewer will use.
    let err = within(5, move || {
        Limits::DEFAULT.open(&fifo, FileKind::Mesh).unwrap_err()
    });
    assert_eq!(err, FileError::NotRegular { what: "a FIFO" });
}

#[test]
fn folders_are_refused_as_scene_mesh_and_texture() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("models")).unwrap();
    let err = Scene::load(dir.path()).unwrap_err();
    assert!(err.to_string().contains("it is a folder"), "{err}");
    let path = scene(dir.path(), &mesh_object("models"), "");
    let err = Scene::load(&path).unwrap_err();
    assert_eq!(err.path(), Some("objects[0].path"));
    assert!(err.to_string().contains("models: it is a folder"), "{err}");
    let path = scene(dir.path(), "", &textured_mirror("models"));
    let err = Scene::load(&path).unwrap_err();
    assert_eq!(err.path(), Some("mirrors[0].surface.texture"));
    assert!(err.to_string().contains("models: it is a folder"), "{err}");
}

#[test]
fn a_png_that_declares_30000_pixels_a_side_is_refused_from_its_header() {
    let dir = tempfile::tempdir().unwrap();
    let bomb = lying_png(30000, 30000);
    // 8 + 25 + 23 + 12 bytes: the file is tiny, only its header is big.
    assert_eq!(bomb.len(), 68);
    std::fs::write(dir.path().join("bomb.png"), &bomb).unwrap();
    // The header is well-formed (so the refusal is the limit's, not a CRC error).
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(dir.path().join("bomb.png")).unwrap(),
    ));
    assert_eq!(decoder.read_info().unwrap().info().size(), (30000, 30000));

    let path = scene(dir.path(), "", &textured_mirror("bomb.png"));
    let start = std::time::Instant::now();
    let err = Scene::load(&path).unwrap_err();
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "{:?}",
        start.elapsed()
    );
    let (field, exceeded) = limit_of(&err);
    assert_eq!(field, "mirrors[0].surface.texture");
    assert_eq!(
        exceeded,
        Exceeded {
            limit: Limit::TextureWidth,
            allowed: 8192,
            found: Found::Exactly(30000)
        }
    );
    assert!(
        err.to_string()
            .ends_with("bomb.png: the texture is 30000 texels wide, more than the limit of 8192"),
        "{err}"
    );
    // The height is checked too.
    std::fs::write(dir.path().join("tall.png"), lying_png(8, 8193)).unwrap();
    let path = scene(dir.path(), "", &textured_mirror("tall.png"));
    let (_, exceeded) = limit_of(&Scene::load(&path).unwrap_err());
    assert_eq!(exceeded.limit, Limit::TextureHeight);
    assert_eq!(exceeded.found, Found::Exactly(8193));
}

#[test]
fn textures_at_the_size_and_decoded_limits_load_and_one_texel_more_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    grey_png(&dir.path().join("4x3.png"), 4, 3);
    grey_png(&dir.path().join("5x3.png"), 5, 3);
    let path = scene(dir.path(), "", &textured_mirror("4x3.png"));
    let four = Limits {
        texture_size: 4,
        ..Limits::DEFAULT
    };
    let loaded = Scene::load_with_limits(&path, &four).unwrap();
    let Some(speculum_scene::SurfaceBase::Texture(t)) =
        loaded.mirrors[0].surface.as_ref().map(|s| &s.base)
    else {
        panic!("a textured mirror");
    };
    assert_eq!((t.width, t.height, t.rgb[0]), (4, 3, [128; 3]));
    let path = scene(dir.path(), "", &textured_mirror("5x3.png"));
    let (_, exceeded) = limit_of(&Scene::load_with_limits(&path, &four).unwrap_err());
    assert_eq!(
        exceeded,
        Exceeded {
            limit: Limit::TextureWidth,
            allowed: 4,
            found: Found::Exactly(5)
        }
    );
    // Decoded bytes: 4 x 3 texels x 3 bytes = 36; two such mirrors 72.
    let two = format!(
        "{},{}",
        textured_mirror("4x3.png"),
        textured_mirror("4x3.png")
    );
    let path = scene(dir.path(), "", &two);
    let at = Limits {
        decoded_bytes: 72,
        ..Limits::DEFAULT
    };
    assert_eq!(
        Scene::load_with_limits(&path, &at).unwrap().mirrors.len(),
        2
    );
    let under = Limits {
        decoded_bytes: 71,
        ..Limits::DEFAULT
    };
    let err = Scene::load_with_limits(&path, &under).unwrap_err();
    let (field, exceeded) = limit_of(&err);
    assert_eq!(field, "mirrors[1].surface.texture");
    assert_eq!(
        exceeded,
        Exceeded {
            limit: Limit::DecodedBytes,
            allowed: 71,
            found: Found::Exactly(72)
        }
    );
}

#[test]
fn a_mesh_at_the_triangle_limit_loads_and_one_more_is_refused_before_the_rest_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let ten = Limits {
        mesh_triangles: 10,
        ..Limits::DEFAULT
    };
    std::fs::write(dir.path().join("ten.obj"), triangles_obj(10)).unwrap();
    let path = scene(dir.path(), &mesh_object("ten.obj"), "");
    let loaded = Scene::load_with_limits(&path, &ten).unwrap();
    let Shape::Mesh(mesh) = &loaded.objects[0].shape else {
        panic!("a mesh");
    };
    assert_eq!(mesh.triangles.len(), 10);

    // Eleven triangles, then a line that does not parse: a loader that
    // parsed the whole file before counting would report the bad line;
    // reading stops at the 11th triangle.
    let eleven = triangles_obj(11) + "v not a number\n" + &triangles_obj(1000);
    std::fs::write(dir.path().join("eleven.obj"), eleven).unwrap();
    let path = scene(dir.path(), &mesh_object("eleven.obj"), "");
    let err = Scene::load_with_limits(&path, &ten).unwrap_err();
    let (field, exceeded) = limit_of(&err);
    assert_eq!(field, "objects[0].path");
    assert_eq!(
        exceeded,
        Exceeded {
            limit: Limit::MeshTriangles,
            allowed: 10,
            found: Found::AtLeast(11)
        }
    );
    assert!(
        err.to_string().ends_with(
            "eleven.obj: the mesh has at least 11 triangles (reading stopped there), more than \
             the limit of 10 per mesh"
        ),
        "{err}"
    );
    // Without the limit, that file is refused for its bad line instead.
    let err = Scene::load(&path).unwrap_err();
    assert!(err.to_string().contains("cannot parse mesh file"), "{err}");

    // One polygon of 12 vertices is 10 triangles; 13 vertices are 11.
    let polygon = |n: usize| {
        let mut s = String::new();
        for i in 0..n {
            let a = i as f32 * std::f32::consts::TAU / n as f32;
            s += &format!("v {} {} 0\n", a.cos(), a.sin());
        }
        s + "f " + &(1..=n).map(|i| i.to_string()).collect::<Vec<_>>().join(" ") + "\n"
    };
    std::fs::write(dir.path().join("p12.obj"), polygon(12)).unwrap();
    std::fs::write(dir.path().join("p13.obj"), polygon(13)).unwrap();
    let path = scene(dir.path(), &mesh_object("p12.obj"), "");
    assert!(Scene::load_with_limits(&path, &ten).is_ok());
    let path = scene(dir.path(), &mesh_object("p13.obj"), "");
    let (_, exceeded) = limit_of(&Scene::load_with_limits(&path, &ten).unwrap_err());
    assert_eq!(exceeded.found, Found::AtLeast(11));
}

#[test]
fn the_scene_triangle_and_decoded_limits_count_every_mesh() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("five.obj"), triangles_obj(5)).unwrap();
    std::fs::write(dir.path().join("six.obj"), triangles_obj(6)).unwrap();
    let limits = Limits {
        scene_triangles: 10,
        ..Limits::DEFAULT
    };
    let two = |a: &str, b: &str| format!("{},{}", mesh_object(a), mesh_object(b));
    let path = scene(dir.path(), &two("five.obj", "five.obj"), "");
    assert_eq!(
        Scene::load_with_limits(&path, &limits)
            .unwrap()
            .objects
            .len(),
        2
    );
    // 5 + 6 = 11: the second mesh is refused, counted while it is read.
    let path = scene(dir.path(), &two("five.obj", "six.obj"), "");
    let err = Scene::load_with_limits(&path, &limits).unwrap_err();
    let (field, exceeded) = limit_of(&err);
    assert_eq!(field, "objects[1].path");
    assert_eq!(
        exceeded,
        Exceeded {
            limit: Limit::SceneTriangles,
            allowed: 10,
            found: Found::AtLeast(11)
        }
    );
    // Decoded bytes: 48 per triangle; ten triangles are 480 bytes.
    let bytes = Limits {
        decoded_bytes: 480,
        ..Limits::DEFAULT
    };
    let path = scene(dir.path(), &two("five.obj", "five.obj"), "");
    assert!(Scene::load_with_limits(&path, &bytes).is_ok());
    let path = scene(dir.path(), &two("five.obj", "six.obj"), "");
    let (_, exceeded) = limit_of(&Scene::load_with_limits(&path, &bytes).unwrap_err());
    assert_eq!(
        exceeded,
        Exceeded {
            limit: Limit::DecodedBytes,
            allowed: 480,
            found: Found::AtLeast(528)
        }
    );
}

#[test]
fn file_sizes_are_checked_before_reading_and_a_file_at_its_limit_loads() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("one.obj"), triangles_obj(1)).unwrap();
    grey_png(&dir.path().join("t.png"), 2, 2);
    let path = scene(
        dir.path(),
        &mesh_object("one.obj"),
        &textured_mirror("t.png"),
    );
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    let (scene_len, mesh_len, png_len) = (
        size(&path),
        size(&dir.path().join("one.obj")),
        size(&dir.path().join("t.png")),
    );
    let exact = Limits {
        scene_file_bytes: scene_len,
        mesh_file_bytes: mesh_len,
        texture_file_bytes: png_len,
        ..Limits::DEFAULT
    };
    assert!(Scene::load_with_limits(&path, &exact).is_ok());
    for (kind, field, smaller, len) in [
        (
            FileKind::Scene,
            "",
            Limits {
                scene_file_bytes: scene_len - 1,
                ..exact
            },
            scene_len,
        ),
        (
            FileKind::Mesh,
            "objects[0].path",
            Limits {
                mesh_file_bytes: mesh_len - 1,
                ..exact
            },
            mesh_len,
        ),
        (
            FileKind::Texture,
            "mirrors[0].surface.texture",
            Limits {
                texture_file_bytes: png_len - 1,
                ..exact
            },
            png_len,
        ),
    ] {
        let err = Scene::load_with_limits(&path, &smaller).unwrap_err();
        let (got_field, exceeded) = limit_of(&err);
        assert_eq!(got_field, field, "{kind}");
        assert_eq!(
            exceeded,
            Exceeded {
                limit: Limit::FileBytes(kind),
                allowed: len - 1,
                found: Found::Exactly(len)
            },
            "{kind}"
        );
        assert!(
            err.to_string().contains(&format!(
                "the file is {len} bytes, more than the limit of {} bytes for a {kind}",
                len - 1
            )),
            "{err}"
        );
    }
}

#[test]
fn a_file_that_grows_after_it_is_opened_is_read_to_its_limit_plus_one() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("growing.obj");
    std::fs::write(&path, b"12345").unwrap();
    let limits = Limits {
        mesh_file_bytes: 10,
        ..Limits::DEFAULT
    };
    let mut file = limits.open(&path, FileKind::Mesh).unwrap();
    assert_eq!(file.len(), 5);
    // Another program appends 1000 bytes after the size was checked.
    std::fs::OpenOptions::new()
        .append(true)
        .open(&path)
        .unwrap()
        .write_all(&[b'x'; 1000])
        .unwrap();
    let mut read = Vec::new();
    let err = file.read_to_end(&mut read).unwrap_err();
    assert!(file.overrun());
    assert!(read.len() <= 10, "{} bytes came through", read.len());
    assert_eq!(
        file.overrun_error(),
        FileError::Exceeded(Exceeded {
            limit: Limit::FileBytes(FileKind::Mesh),
            allowed: 10,
            found: Found::AtLeast(11)
        })
    );
    assert!(
        err.to_string().contains("grew to at least 11 bytes"),
        "{err}"
    );
    // And the whole-file reader says the same.
    assert_eq!(
        limits.read(&path, FileKind::Mesh).unwrap_err(),
        FileError::Exceeded(Exceeded {
            limit: Limit::FileBytes(FileKind::Mesh),
            allowed: 10,
            found: Found::Exactly(1005)
        })
    );
}

#[test]
fn a_missing_file_is_still_an_io_error_naming_it() {
    let err = Scene::load("/nonexistent/scene.json").unwrap_err();
    assert!(matches!(err.kind, SceneErrorKind::Io { .. }), "{err:?}");
    let dir = tempfile::tempdir().unwrap();
    let path = scene(dir.path(), &mesh_object("gone.obj"), "");
    let err = Scene::load(&path).unwrap_err();
    assert!(
        matches!(&err.kind, SceneErrorKind::Invalid { path, message }
            if path == "objects[0].path" && message.contains("cannot open mesh file") && message.contains("gone.obj")),
        "{err}"
    );
}
