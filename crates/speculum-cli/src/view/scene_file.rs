//! The scene format's `camera` block of the viewer's camera: as text to
//! copy, and written into the scene file in place of its own block, the
//! rest of the file kept byte for byte, atomically (a temporary file in the
//! same folder renamed over it).

use std::io::Write;
use std::path::Path;

use speculum_scene::SceneCamera;

use crate::error::CliError;
use crate::view::camera_control::Pose;

/// The `camera` block (a JSON object, no key) of `camera` moved to `pose`
/// and drawn at `size`. Numbers are printed in their shortest form that
/// reads back as the same `f32`.
///
/// ```text
/// {"eye": [0, 1.5, 6], "target": [0, 1, 0], "up": [0, 1, 0], "fov_y_deg": 50,
///  "near": 0.1, "far": 100, "width": 640, "height": 400}
/// ```
pub(crate) fn camera_block(camera: &SceneCamera, pose: &Pose, size: (u32, u32)) -> String {
    let v = |v: speculum::glam::Vec3| format!("[{}, {}, {}]", v.x, v.y, v.z);
    format!(
        "{{\n    \"eye\": {},\n    \"target\": {},\n    \"up\": {},\n    \"fov_y_deg\": {},\n    \
         \"near\": {},\n    \"far\": {},\n    \"width\": {},\n    \"height\": {}\n  }}",
        v(pose.eye),
        v(pose.target),
        v(pose.up),
        camera.fov_y_deg,
        camera.near,
        camera.far,
        size.0,
        size.1
    )
}

/// The byte range of the value of the top-level key `key` in the JSON
/// object `text`; `None` when `text` is not an object or has no such key.
fn top_level_value(text: &str, key: &str) -> Option<core::ops::Range<usize>> {
    let bytes = text.as_bytes();
    let mut i = skip_space(bytes, 0);
    if bytes.get(i) != Some(&b'{') {
        return None;
    }
    i += 1;
    loop {
        i = skip_space(bytes, i);
        match bytes.get(i)? {
            b'}' => return None,
            b',' => {
                i += 1;
                continue;
            }
            b'"' => {}
            _ => return None,
        }
        let key_end = skip_string(bytes, i)?;
        let name: String = serde_json::from_str(&text[i..key_end]).ok()?;
        i = skip_space(bytes, key_end);
        if bytes.get(i) != Some(&b':') {
            return None;
        }
        let start = skip_space(bytes, i + 1);
        let end = skip_value(bytes, start)?;
        if name == key {
            return Some(start..end);
        }
        i = end;
    }
}

fn skip_space(bytes: &[u8], mut i: usize) -> usize {
    while bytes.get(i).is_some_and(|b| b.is_ascii_whitespace()) {
        i += 1;
    }
    i
}

/// The end of the string starting at `i` (its opening quote).
fn skip_string(bytes: &[u8], mut i: usize) -> Option<usize> {
    i += 1;
    loop {
        match bytes.get(i)? {
            b'\\' => i += 2,
            b'"' => return Some(i + 1),
            _ => i += 1,
        }
    }
}

/// The end of the value starting at `i`.
fn skip_value(bytes: &[u8], mut i: usize) -> Option<usize> {
    match bytes.get(i)? {
        b'"' => skip_string(bytes, i),
        b'{' | b'[' => {
            let mut depth = 0usize;
            loop {
                match bytes.get(i)? {
                    b'"' => {
                        i = skip_string(bytes, i)?;
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return Some(i + 1);
                        }
                    }
                    _ => {}
                }
                i += 1;
            }
        }
        _ => {
            while bytes
                .get(i)
                .is_some_and(|b| !matches!(b, b',' | b'}' | b']') && !b.is_ascii_whitespace())
            {
                i += 1;
            }
            Some(i)
        }
    }
}

/// `text` with its top-level `camera` value replaced by `block`; the rest
/// byte for byte.
pub(crate) fn with_camera(text: &str, block: &str) -> Result<String, String> {
    let range = top_level_value(text, "camera")
        .ok_or_else(|| "the file is not a JSON object with a \"camera\" key".to_owned())?;
    Ok(format!(
        "{}{block}{}",
        &text[..range.start],
        &text[range.end..]
    ))
}

/// Replaces the camera block of the scene file at `path` by `block`,
/// atomically; the file must still parse as a scene afterwards.
pub(crate) fn write_camera(path: &Path, block: &str) -> Result<(), CliError> {
    let shown = path.display();
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError(format!("cannot read {shown}: {e}")))?;
    let edited = with_camera(&text, block).map_err(|e| CliError(format!("{shown}: {e}")))?;
    write_atomically(path, edited.as_bytes())
}

/// Writes `bytes` to `path` through a temporary file in its folder renamed
/// over it: a reader sees the old file or the new one, never a part.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let shown = path.display();
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut temp = tempfile::NamedTempFile::new_in(folder)
        .map_err(|e| CliError(format!("cannot write {shown}: {e}")))?;
    temp.write_all(bytes)
        .and_then(|()| temp.as_file().sync_all())
        .map_err(|e| CliError(format!("cannot write {shown}: {e}")))?;
    if let Ok(meta) = std::fs::metadata(path) {
        let _ = temp.as_file().set_permissions(meta.permissions());
    }
    temp.persist(path)
        .map_err(|e| CliError(format!("cannot write {shown}: {e}")))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use speculum::glam::Vec3;

    const FILE: &str = r#"{
  "background": [0, 0, 0.1],
  "camera": { "eye": [0, 1, 5], "target": [0, 1, 0], "up": [0, 1, 0],
              "fov_y_deg": 60, "near": 0.1, "far": 50, "width": 64, "height": 48 },
  "mirrors": [ { "vertices": [[0,0,0]], "note": "a \"camera\": {" } ],
  "max_bounces": 2
}
"#;

    #[test]
    fn the_camera_value_is_replaced_and_the_rest_kept_byte_for_byte() {
        let out = with_camera(FILE, "{}").unwrap();
        let start = FILE.find("{ \"eye\"").unwrap();
        let end = FILE.find("48 }").unwrap() + "48 }".len();
        assert_eq!(out, format!("{}{{}}{}", &FILE[..start], &FILE[end..]));
    }

    #[test]
    fn a_camera_key_inside_a_nested_string_or_object_is_not_the_camera() {
        let text = r#"{"objects": [{"camera": 1}], "s": "\"camera\": 2", "camera": 3}"#;
        assert_eq!(
            with_camera(text, "4").unwrap(),
            r#"{"objects": [{"camera": 1}], "s": "\"camera\": 2", "camera": 4}"#
        );
        assert!(with_camera("[1, 2]", "4").is_err());
        assert!(with_camera(r#"{"a": 1}"#, "4").is_err());
    }

    #[test]
    fn the_block_reads_back_as_the_same_camera() {
        let camera = SceneCamera {
            eye: Vec3::new(0.0, 1.0, 5.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fov_y_deg: 60.0,
            near: 0.1,
            far: 50.0,
            width: 64,
            height: 48,
        };
        let pose = Pose {
            eye: Vec3::new(0.1, 1.25, 4.875),
            target: Vec3::new(-0.3, 0.9, 0.0),
            up: Vec3::Y,
        };
        let block = camera_block(&camera, &pose, (320, 200));
        let edited = with_camera(FILE, &block).unwrap();
        let value: serde_json::Value = serde_json::from_str(&edited).unwrap();
        let cam = &value["camera"];
        let f = |v: &serde_json::Value| v.as_f64().unwrap() as f32;
        assert_eq!(f(&cam["eye"][0]), 0.1);
        assert_eq!(f(&cam["eye"][1]), 1.25);
        assert_eq!(f(&cam["target"][0]), -0.3);
        assert_eq!(f(&cam["fov_y_deg"]), 60.0);
        assert_eq!(cam["width"], 320);
        assert_eq!(cam["height"], 200);
        assert_eq!(value["max_bounces"], 2);
    }

    #[test]
    fn writing_replaces_the_file_whole() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        std::fs::write(&path, FILE).unwrap();
        write_camera(&path, "{\"x\": 1}").unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("\"camera\": {\"x\": 1},"));
        assert!(text.starts_with("{\n  \"background\""));
        // Only the file itself is left in the folder.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        // A file without a camera key is refused and left alone.
        std::fs::write(&path, "[1]").unwrap();
        assert!(write_camera(&path, "{}").is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "[1]");
    }
}
