//! Rendering to pixels and writing PNG files without half-written output.

use std::path::Path;

use speculum::plan::Plan;
use speculum_scene::Scene;
use tiny_skia::Pixmap;

use crate::{Diagram, DiagramError, DiagramOptions};

/// Builds and draws the diagram of `scene` and its `plan`.
///
/// # Errors
///
/// [`Diagram::build`]'s and [`Diagram::draw`]'s errors.
pub fn render_diagram(
    scene: &Scene,
    plan: &Plan,
    options: &DiagramOptions,
) -> Result<Pixmap, DiagramError> {
    Diagram::build(scene, plan, options)?.draw()
}

/// The PNG bytes of `pixmap` (8-bit RGBA).
///
/// # Errors
///
/// [`DiagramError::Encode`].
pub fn encode_png(pixmap: &Pixmap) -> Result<Vec<u8>, DiagramError> {
    pixmap
        .encode_png()
        .map_err(|e| DiagramError::Encode(e.to_string()))
}

/// Writes `pixmap` as a PNG to `path`: into a temporary file in the same
/// folder, renamed over `path` once complete, so that `path` is either the
/// whole image or untouched.
///
/// # Errors
///
/// [`DiagramError::Encode`], or [`DiagramError::Io`] naming `path`.
pub fn write_png(pixmap: &Pixmap, path: impl AsRef<Path>) -> Result<(), DiagramError> {
    let path = path.as_ref();
    let bytes = encode_png(pixmap)?;
    let io = |e: std::io::Error| DiagramError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let name = path.file_name().ok_or_else(|| DiagramError::Io {
        path: path.to_path_buf(),
        message: "not a file name".to_string(),
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = std::fs::write(&tmp, &bytes).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}
