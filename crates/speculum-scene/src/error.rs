//! [`SceneError`]: why a scene file was rejected, and where.
//!
//! Every error names the file (the `source` given to the loader) and, where
//! it can, the path of the field in the JSON document, written the way the
//! scene format documents it: `camera.fov_y_deg`, `mirrors[1].half_size`,
//! `mirrors[0].vertices[3]`. JSON syntax errors carry the line and column.
//!
//! ```text
//! scenes/x.json: mirrors[1].half_size: must be positive, got [0, 2]
//! scenes/x.json: line 4, column 17: expected `,` or `}`
//! scenes/x.json: camera.eye[1]: line 3, column 20: number out of range
//! scenes/x.json: objects[0].path: /dev/zero: it is a character device, not a regular file (only regular files are read)
//! scenes/x.json: mirrors[0].surface.texture: scenes/bomb.png: the texture is 30000 texels wide, more than the limit of 8192
//! ```

use core::fmt;
use std::path::{Path, PathBuf};

use crate::limits::{Exceeded, FileError};

/// A scene that could not be read, parsed or validated.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file (or other source name) the scene came from.
    pub source: String,
    /// What went wrong.
    pub kind: SceneErrorKind,
}

/// The kinds of [`SceneError`].
#[derive(Debug, Clone, PartialEq)]
pub enum SceneErrorKind {
    /// The file could not be read.
    Io {
        /// The operating system's message.
        message: String,
    },
    /// The text is not JSON (or ends early), or a number does not fit an `f64`.
    Syntax {
        /// Path of the value being read when the parser stopped (may be empty).
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde_json's message, without its position.
        message: String,
    },
    /// The JSON does not have the shape of a scene: a missing or unknown
    /// field, a value of the wrong type, a number out of range.
    Structure {
        /// Path of the field, empty for the document itself.
        path: String,
        /// 1-based line where the problem was found.
        line: usize,
        /// 1-based column where the problem was found.
        column: usize,
        /// serde_json's message, without its position.
        message: String,
    },
    /// A field has a value the scene format does not allow.
    Invalid {
        /// Path of the field, e.g. `mirrors[1].half_size`.
        path: String,
        /// What is wrong, e.g. `must be positive, got [0, 2]`.
        message: String,
    },
    /// A file was refused before it was read or decoded: over one of the
    /// [`Limits`](crate::limits::Limits).
    Limit {
        /// Path of the field that names the file (`objects[2].path`), empty
        /// for the scene file itself.
        path: String,
        /// The file refused; `None` for the scene file itself.
        file: Option<PathBuf>,
        /// Which limit, its value and what was found.
        exceeded: Exceeded,
    },
}

impl SceneError {
    pub(crate) fn invalid(
        source: &str,
        path: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        SceneError {
            source: source.to_owned(),
            kind: SceneErrorKind::Invalid {
                path: path.into(),
                message: message.into(),
            },
        }
    }

    /// A file named by the field at `path` was refused by
    /// [`Limits::open`](crate::limits::Limits::open) or a decoded limit.
    pub(crate) fn refused(source: &str, path: &str, file: &Path, error: FileError) -> Self {
        let kind = match error {
            FileError::Exceeded(exceeded) => SceneErrorKind::Limit {
                path: path.to_owned(),
                file: Some(file.to_path_buf()),
                exceeded,
            },
            other => SceneErrorKind::Invalid {
                path: path.to_owned(),
                message: format!("{}: {other}", file.display()),
            },
        };
        SceneError {
            source: source.to_owned(),
            kind,
        }
    }

    /// The field path the error is about, if it has one (empty for the document itself).
    pub fn path(&self) -> Option<&str> {
        match &self.kind {
            SceneErrorKind::Syntax { path, .. }
            | SceneErrorKind::Structure { path, .. }
            | SceneErrorKind::Invalid { path, .. }
            | SceneErrorKind::Limit { path, .. } => Some(path),
            SceneErrorKind::Io { .. } => None,
        }
    }

    /// serde's error at `path` while reading `text`, its message in the
    /// scene format's words ([`crate::wording`]).
    pub(crate) fn from_json(
        source: &str,
        path: String,
        inner: serde_json::Error,
        text: &str,
    ) -> Self {
        let line = inner.line();
        let column = inner.column();
        let message = strip_position(&inner.to_string(), line, column);
        // serde_path_to_error writes the document root as ".", and a field
        // whose name was never read (the text ended first) as "?".
        let path = path.trim_end_matches(".?").trim_end_matches('?').to_owned();
        let path = if path == "." { String::new() } else { path };
        let message = match inner.classify() {
            serde_json::error::Category::Data | serde_json::error::Category::Syntax => {
                // Only an error needs the document as a value (for an
                // object's kind); it parses unless the JSON is broken.
                let document = if message.starts_with("unknown field") {
                    serde_json::from_str::<serde_json::Value>(text).ok()
                } else {
                    None
                };
                crate::wording::reword(&path, &message, document.as_ref())
            }
            _ => message,
        };
        let kind = match inner.classify() {
            serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
                SceneErrorKind::Syntax {
                    path,
                    line,
                    column,
                    message,
                }
            }
            serde_json::error::Category::Io => SceneErrorKind::Io { message },
            serde_json::error::Category::Data => SceneErrorKind::Structure {
                path,
                line,
                column,
                message,
            },
        };
        SceneError {
            source: source.to_owned(),
            kind,
        }
    }
}

/// serde_json appends " at line L column C" to its messages; we print the
/// position our own way.
fn strip_position(message: &str, line: usize, column: usize) -> String {
    let suffix = format!(" at line {line} column {column}");
    message.strip_suffix(&suffix).unwrap_or(message).to_owned()
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.source)?;
        match &self.kind {
            SceneErrorKind::Io { message } => write!(f, "cannot read the scene: {message}"),
            SceneErrorKind::Syntax {
                path,
                line,
                column,
                message,
            } => {
                if !path.is_empty() {
                    write!(f, "{path}: ")?;
                }
                write!(f, "line {line}, column {column}: {message}")
            }
            SceneErrorKind::Structure {
                path,
                line,
                column,
                message,
            } => {
                if !path.is_empty() {
                    write!(f, "{path}: ")?;
                }
                write!(f, "{message} (line {line}, column {column})")
            }
            SceneErrorKind::Invalid { path, message } => {
                if !path.is_empty() {
                    write!(f, "{path}: ")?;
                }
                write!(f, "{message}")
            }
            SceneErrorKind::Limit {
                path,
                file,
                exceeded,
            } => {
                if !path.is_empty() {
                    write!(f, "{path}: ")?;
                }
                if let Some(file) = file {
                    write!(f, "{}: ", file.display())?;
                }
                write!(f, "{exceeded}")
            }
        }
    }
}

impl std::error::Error for SceneError {}

/// Formats a vector the way the error messages show it: `[0, 2]`, `[0.5, inf, 1]`.
pub(crate) fn fmt_vec(values: &[f32]) -> String {
    let parts: Vec<String> = values.iter().map(|v| fmt_num(*v)).collect();
    format!("[{}]", parts.join(", "))
}

/// Formats a number: integers without a fraction, infinities as `inf`.
pub(crate) fn fmt_num(v: f32) -> String {
    if v.is_nan() {
        "NaN".to_owned()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{v}")
    }
}
