//! Loading mesh objects: the object's transform and the world-space
//! triangles every mesh format shares ([`MeshBuilder`]), and the Wavefront
//! OBJ loader (via `tobj`), triangulated. glTF models are read by
//! [`crate::gltf_mesh`] into the same builder.
//!
//! ```text
//! world = translation + Rz(rz) * Ry(ry) * Rx(rx) * (scale * p)
//! normal of triangle (a, b, c) = normalize((b - a) x (c - a))   // CCW front
//! ```
//!
//! Scale factors are positive, so the transform keeps the winding and the
//! flat normal of the world-space triangle is its outward normal.

use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use crate::glam::{Mat3, Vec3};
use crate::limits::{Budget, Exceeded, FileError, FileKind, LimitedFile};
use crate::scene::{MeshFile, Triangle};

/// A validated model-to-world transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Transform {
    pub translation: Vec3,
    pub rotation_deg: Vec3,
    pub scale: Vec3,
}

impl Transform {
    pub(crate) fn apply(&self, p: Vec3) -> Vec3 {
        let r = self.rotation_deg;
        let rotation = Mat3::from_rotation_z(r.z.to_radians())
            * Mat3::from_rotation_y(r.y.to_radians())
            * Mat3::from_rotation_x(r.x.to_radians());
        self.translation + rotation * (self.scale * p)
    }
}

/// Why a mesh file was not loaded; the caller adds the field path.
#[derive(Debug)]
pub(crate) enum MeshError {
    /// The file named (the mesh file, or a file it refers to, such as a
    /// glTF buffer) was refused by [`Limits::open`](crate::limits::Limits::open):
    /// not a regular file, or over a limit (also found while reading).
    File(PathBuf, FileError),
    /// Unreadable or not a usable OBJ or glTF model: the message names the file.
    Invalid(String),
}

impl MeshError {
    /// The mesh file `file` could not be opened or read ([`Limits::open`](crate::limits::Limits::open)).
    pub(crate) fn opening(file: &Path, error: FileError) -> MeshError {
        match error {
            FileError::Io { message } => MeshError::Invalid(format!(
                "cannot open mesh file {}: {message}",
                file.display()
            )),
            refused => MeshError::File(file.to_path_buf(), refused),
        }
    }

    /// `file` over a triangle or decoded-bytes limit.
    pub(crate) fn exceeded(file: &Path, exceeded: Exceeded) -> MeshError {
        MeshError::File(file.to_path_buf(), FileError::Exceeded(exceeded))
    }
}

/// Whether `file` names a glTF model (`.gltf` or `.glb`, in any case);
/// every other file is read as OBJ.
pub(crate) fn is_gltf(file: &Path) -> bool {
    file.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// Loads an OBJ file within the limits of `budget`, and counts it there.
///
/// Triangles are counted as the bytes pass (see [`TriangleCounter`]), so
/// that a file over a triangle limit stops being read at the first
/// triangle past it; the count of the parsed file is checked again.
pub(crate) fn load_obj(
    file: &Path,
    transform: &Transform,
    budget: &mut Budget,
) -> Result<MeshFile, MeshError> {
    let f = budget
        .limits
        .open(file, FileKind::Mesh)
        .map_err(|e| MeshError::opening(file, e))?;
    let mut reader = BufReader::new(TriangleCounter::new(f, budget));
    // Separate position, normal and texture indices (single_index: false, the
    // default): only positions are used.
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..tobj::LoadOptions::default()
    };
    // Materials are not part of the scene format: never open .mtl files.
    let parsed = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    });
    let counter = reader.get_ref();
    if let Some(exceeded) = counter.exceeded {
        return Err(MeshError::exceeded(file, exceeded));
    }
    if counter.inner.overrun() {
        return Err(MeshError::File(
            file.to_path_buf(),
            counter.inner.overrun_error(),
        ));
    }
    let (models, _materials) = parsed.map_err(|e| {
        MeshError::Invalid(format!(
            "cannot parse mesh file {} as OBJ: {e}",
            file.display()
        ))
    })?;
    let read: u64 = models
        .iter()
        .map(|m| (m.mesh.indices.len() / 3) as u64)
        .sum();
    budget
        .check_mesh(read, true)
        .map_err(|e| MeshError::exceeded(file, e))?;
    let mesh = build_mesh(file, transform, &models).map_err(MeshError::Invalid)?;
    budget.add_mesh(read);
    Ok(mesh)
}

/// World-space triangles of the parsed models; the error is a message.
fn build_mesh(
    file: &Path,
    transform: &Transform,
    models: &[tobj::Model],
) -> Result<MeshFile, String> {
    let mut builder = MeshBuilder::new(transform);
    for model in models {
        let positions = &model.mesh.positions;
        let vertex = |i: u32| -> Option<Vec3> {
            let i = i as usize;
            let p = positions.get(3 * i..3 * i + 3)?;
            Some(Vec3::new(p[0], p[1], p[2]))
        };
        for face in model.mesh.indices.chunks(3) {
            let [a, b, c] = face else {
                return Err(format!(
                    "mesh file {} has a face with fewer than 3 vertices",
                    file.display()
                ));
            };
            let (Some(a), Some(b), Some(c)) = (vertex(*a), vertex(*b), vertex(*c)) else {
                return Err(format!(
                    "mesh file {} has a face index out of range",
                    file.display()
                ));
            };
            builder.push([a, b, c]).map_err(|e| match e {
                VertexError::NonFinite => {
                    format!("mesh file {} has a non-finite vertex", file.display())
                }
                VertexError::NonFiniteWorld => format!(
                    "mesh file {}: a vertex is not finite after the transform",
                    file.display()
                ),
            })?;
        }
    }
    builder.finish(file).ok_or_else(|| {
        format!(
            "mesh file {} has no triangles of non-zero area",
            file.display()
        )
    })
}

/// Why [`MeshBuilder::push`] refused a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum VertexError {
    /// A vertex as the file gives it is not finite.
    NonFinite,
    /// A vertex is not finite once transformed to world space.
    NonFiniteWorld,
}

/// Collects a mesh's world-space triangles, the same way for every file
/// format: the object's transform applied to each vertex, the flat normal
/// `normalize((b - a) x (c - a))`, zero-area triangles dropped, and the
/// bounds of what is kept.
pub(crate) struct MeshBuilder<'t> {
    transform: &'t Transform,
    triangles: Vec<Triangle>,
}

impl<'t> MeshBuilder<'t> {
    pub(crate) fn new(transform: &'t Transform) -> Self {
        MeshBuilder {
            transform,
            triangles: Vec::new(),
        }
    }

    /// Adds the triangle `(a, b, c)` of model space (counter-clockwise seen
    /// from its front), moved to world space by the object's transform.
    pub(crate) fn push(&mut self, model: [Vec3; 3]) -> Result<(), VertexError> {
        if !model.iter().all(|p| p.is_finite()) {
            return Err(VertexError::NonFinite);
        }
        let [a, b, c] = model.map(|p| self.transform.apply(p));
        if !(a.is_finite() && b.is_finite() && c.is_finite()) {
            return Err(VertexError::NonFiniteWorld);
        }
        // Zero-area triangles have no normal and cover no pixel: drop them.
        if let Some(normal) = (b - a).cross(c - a).try_normalize() {
            self.triangles.push(Triangle {
                vertices: [a, b, c],
                normal,
            });
        }
        Ok(())
    }

    /// The mesh of `file`; `None` if no triangle of non-zero area was added.
    pub(crate) fn finish(self, file: &Path) -> Option<MeshFile> {
        if self.triangles.is_empty() {
            return None;
        }
        let mut bounds_min = Vec3::splat(f32::INFINITY);
        let mut bounds_max = Vec3::splat(f32::NEG_INFINITY);
        for t in &self.triangles {
            for v in t.vertices {
                bounds_min = bounds_min.min(v);
                bounds_max = bounds_max.max(v);
            }
        }
        Some(MeshFile {
            file: file.to_path_buf(),
            triangles: self.triangles,
            bounds_min,
            bounds_max,
        })
    }
}

/// Counts the triangles of an OBJ's face lines as their bytes are read, the
/// way `tobj` triangulates them: a line whose first word is `f` with `n`
/// vertices gives `n - 2` triangles (none for fewer than 3). At the first
/// triangle past the budget, reading fails and `exceeded` says why.
///
/// Words are split at ASCII white space, so the count is never more than
/// the parser's (which also splits at Unicode white space); the parsed
/// count is checked again after parsing.
struct TriangleCounter<'b> {
    inner: LimitedFile,
    budget: &'b Budget,
    state: Line,
    triangles: u64,
    exceeded: Option<Exceeded>,
}

/// Where the counter is in the current line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Line {
    /// Before the first word.
    Start,
    /// In the first word; `true` while it is exactly `f` so far.
    First(bool),
    /// In a face line: in a word or not, and the vertices seen.
    Face { in_word: bool, vertices: u64 },
    /// In any other line.
    Other,
}

impl<'b> TriangleCounter<'b> {
    fn new(inner: LimitedFile, budget: &'b Budget) -> Self {
        TriangleCounter {
            inner,
            budget,
            state: Line::Start,
            triangles: 0,
            exceeded: None,
        }
    }

    /// Advances over `bytes`; `Err` at the first triangle over the budget.
    fn count(&mut self, mut bytes: &[u8]) -> Result<(), Exceeded> {
        while let Some((&b, rest)) = bytes.split_first() {
            if self.state == Line::Other {
                // Most bytes are in vertex lines: skip to the line's end.
                match bytes.iter().position(|&c| c == b'\n') {
                    Some(end) => {
                        bytes = &bytes[end + 1..];
                        self.state = Line::Start;
                        continue;
                    }
                    None => return Ok(()),
                }
            }
            bytes = rest;
            let space = matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c);
            self.state = match (self.state, b) {
                (_, b'\n') => Line::Start,
                (Line::Start, _) if space => Line::Start,
                (Line::Start, _) => Line::First(b == b'f'),
                (Line::First(true), _) if space => Line::Face {
                    in_word: false,
                    vertices: 0,
                },
                (Line::First(_), _) if space => Line::Other,
                (Line::First(_), _) => Line::First(false),
                (Line::Face { vertices, .. }, _) if space => Line::Face {
                    in_word: false,
                    vertices,
                },
                (
                    Line::Face {
                        in_word: true,
                        vertices,
                    },
                    _,
                ) => Line::Face {
                    in_word: true,
                    vertices,
                },
                (
                    Line::Face {
                        in_word: false,
                        vertices,
                    },
                    _,
                ) => {
                    if vertices >= 2 {
                        self.triangles += 1;
                        self.budget.check_mesh(self.triangles, false)?;
                    }
                    Line::Face {
                        in_word: true,
                        vertices: vertices + 1,
                    }
                }
                (Line::Other, _) => Line::Other,
            };
        }
        Ok(())
    }
}

impl Read for TriangleCounter<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if let Some(e) = self.exceeded {
            return Err(std::io::Error::other(e));
        }
        let n = self.inner.read(buf)?;
        if let Err(e) = self.count(&buf[..n]) {
            self.exceeded = Some(e);
            return Err(std::io::Error::other(e));
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::Limits;
    use proptest::prelude::*;

    /// What `tobj`, configured as `load_obj` configures it, triangulates `text` into.
    fn tobj_triangles(text: &str) -> Option<u64> {
        let options = tobj::LoadOptions {
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
            ..tobj::LoadOptions::default()
        };
        let (models, _) = tobj::load_obj_buf(&mut text.as_bytes(), &options, |_| {
            Err(tobj::LoadError::OpenFileFailed)
        })
        .ok()?;
        Some(
            models
                .iter()
                .map(|m| (m.mesh.indices.len() / 3) as u64)
                .sum(),
        )
    }

    fn line() -> impl Strategy<Value = String> {
        let word = prop::sample::select(vec!["1", "2", "3", "-1", "2/2", "3//1", "1/3/2"]);
        let gap = prop::sample::select(vec![" ", "\t", "  ", " \t"]);
        let face = (
            prop::sample::select(vec!["", " ", "\t"]),
            prop::collection::vec((gap, word), 0..9),
            prop::sample::select(vec!["", "\r", " "]),
        )
            .prop_map(|(lead, words, end)| {
                let body: String = words.iter().map(|(g, w)| format!("{g}{w}")).collect();
                format!("{lead}f{body}{end}")
            });
        let other = prop::sample::select(vec![
            "v 0.5 1 2",
            "vn 0 0 1",
            "vt 0 1",
            "# f 1 2 3",
            "",
            "l 1 2",
            "p 1",
            "o thing",
            "g group",
            "fo 1 2 3",
            "s off",
            "vf 1 2 3",
        ])
        .prop_map(str::to_owned);
        prop_oneof![face, other]
    }

    proptest! {
        /// The streaming count agrees with the parser's wherever the parser
        /// accepts the file, however the bytes are split.
        #[test]
        fn the_counter_agrees_with_tobj(lines in prop::collection::vec(line(), 0..30), chunk in 1usize..40) {
            let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 1 0\nvn 1 0 0\n".to_owned()
                + &lines.join("\n") + "\n";
            // (About half the cases parse; tobj rejects the others.)
            if let Some(want) = tobj_triangles(&text) {
                prop_assert_eq!(counted(&text, chunk), want, "{}", text);
            }
        }
    }

    /// The triangles the counter finds in `text`, fed in chunks of `chunk` bytes.
    fn counted(text: &str, chunk: usize) -> u64 {
        let budget = Budget::new(&Limits::DEFAULT);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.obj");
        std::fs::write(&path, text).unwrap();
        let file = Limits::DEFAULT.open(&path, FileKind::Mesh).unwrap();
        let mut c = TriangleCounter::new(file, &budget);
        for part in text.as_bytes().chunks(chunk) {
            c.count(part).unwrap();
        }
        c.triangles
    }

    #[test]
    fn the_counter_counts_faces_as_tobj_triangulates_them() {
        // By hand: a triangle (1), a quad (2), a pentagon with v/vt/vn words
        // and tabs (3), a line and a point (0), "fo" and "vf" lines (0), a
        // face whose "f" follows spaces (1), an "f" alone (0).
        let text = "v 0 0 0\nf 1 2 3\nf 1 2 3 4\r\nf\t1/1/1 2/2/2  3/3/3 4/4/4 5/5/5\n\
                    l 1 2\np 1\nfo 1 2 3\nvf 1 2 3\n   f 1 2 3\nf\n";
        for chunk in [1, 2, 3, 7, text.len()] {
            assert_eq!(counted(text, chunk), 7, "chunks of {chunk}");
        }
    }
}
