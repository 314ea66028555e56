//! The PNG writer: 8-bit RGB, atomic.

use speculum_scene::glam::Vec3;
use speculum_scene::{LinearImage, write_rgb8_png};

fn decode(path: &std::path::Path) -> (u32, u32, png::ColorType, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, info.color_type, buf)
}

fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn writes_rgb8_and_replaces_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    // (0.5, 1.2, NaN) -> 128, 255, 0; (0.1, 0.9, -1) -> round(25.5) = 26, round(229.5) = 230, 0.
    let img = LinearImage::from_pixels(
        2,
        1,
        vec![Vec3::new(0.5, 1.2, f32::NAN), Vec3::new(0.1, 0.9, -1.0)],
    )
    .unwrap();
    img.write_png(&out).unwrap();
    let (w, h, color, data) = decode(&out);
    assert_eq!((w, h, color), (2, 1, png::ColorType::Rgb));
    assert_eq!(data, vec![128, 255, 0, 26, 230, 0]);
    // Overwriting replaces the file; no temporary file is left over.
    LinearImage::new(3, 2).write_png(&out).unwrap();
    assert_eq!(decode(&out).3, vec![0; 18]);
    assert_eq!(entries(dir.path()), vec!["out.png".to_owned()]);
}

#[test]
fn failures_leave_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    // Wrong data length.
    let err = write_rgb8_png(&out, 2, 2, &[0; 5]).unwrap_err();
    assert!(err.to_string().contains("expected 12 bytes"), "{err}");
    // Empty image.
    assert!(write_rgb8_png(&out, 0, 2, &[]).is_err());
    // Missing folder.
    let err = LinearImage::new(1, 1)
        .write_png(dir.path().join("no/such/dir/out.png"))
        .unwrap_err();
    assert!(err.to_string().starts_with("cannot write "), "{err}");
    assert!(entries(dir.path()).is_empty());
    // An existing file survives a failed write.
    LinearImage::new(1, 1).write_png(&out).unwrap();
    assert!(write_rgb8_png(&out, 2, 2, &[0; 5]).is_err());
    assert_eq!(decode(&out).3, vec![0, 0, 0]);
    assert_eq!(entries(dir.path()), vec!["out.png".to_owned()]);
}
