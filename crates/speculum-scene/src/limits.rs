//! [`Limits`]: what a scene may make the loader read and decode, and the
//! one way this crate opens a file that a scene names ([`Limits::open`]).
//!
//! Scene files travel, and a file that names `/dev/zero` as its mesh, or a
//! 2.6 MB PNG that declares 30000 x 30000 pixels, must not stall or exhaust
//! the program that loads it. Every limit holds before the bytes it guards
//! are read or decoded:
//!
//! ```text
//! every file   a regular file (a folder, FIFO, device or socket is refused
//!              without reading; FIFOs are opened non-blocking, so even a
//!              path swapped after the check cannot stall the open)
//!              size <= its kind's byte limit, from the open handle's metadata;
//!              at most limit + 1 bytes are ever read (a file that grows is refused)
//! scene file   scene_file_bytes
//! mesh (OBJ)   mesh_file_bytes; triangles <= mesh_triangles, counted as the
//!              file is read (reading stops at the first triangle over)
//! mesh (glTF)  the .gltf or .glb and each buffer file: mesh_file_bytes, and
//!              all of them together too (buffers by their byteLength,
//!              before one is opened); its JSON's objects (each `{`) cost
//!              GLTF_OBJECT_BYTES (512) of decoded_bytes, before it is
//!              parsed; triangles <= mesh_triangles, counted from the
//!              accessors' counts before a buffer is read
//! texture PNG  texture_file_bytes; width, height <= texture_size, from the header
//! a scene      triangles of all its meshes <= scene_triangles;
//!              decoded bytes <= decoded_bytes, where a triangle costs
//!              TRIANGLE_BYTES (48) and a texel TEXEL_BYTES (3): what the
//!              resolved scene keeps
//! ```
//!
//! The glTF loader and a viewer's hot reload reuse the same opener;
//! [`Scene::load_with_limits`](crate::Scene::load_with_limits)
//! takes the limits as a parameter, so that a test can make them tiny.
//!
//! ```
//! use speculum_scene::limits::{FileError, FileKind, Limits};
//! // A folder is not a scene file: refused before anything is read.
//! let err = Limits::DEFAULT.open(std::env::temp_dir(), FileKind::Scene).unwrap_err();
//! assert_eq!(err, FileError::NotRegular { what: "a folder" });
//! ```

use core::fmt;
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::Path;

/// The largest image width or height a scene may ask for (the largest 2D
/// texture every wgpu adapter supports with default limits), and the
/// largest texture side of [`Limits::DEFAULT`].
pub const MAX_IMAGE_SIZE: u32 = 8192;

/// The limits on the files a scene names and on what they decode to.
///
/// [`Limits::DEFAULT`] is what [`Scene::load`](crate::Scene::load) uses;
/// the values and their reasons are in `docs/scene-format.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// The largest scene (JSON) file, in bytes.
    pub scene_file_bytes: u64,
    /// The largest mesh file (OBJ, or a glTF model with its buffer files), in bytes.
    pub mesh_file_bytes: u64,
    /// The largest texture (PNG) file, in bytes.
    pub texture_file_bytes: u64,
    /// The largest texture width and height, in texels.
    pub texture_size: u32,
    /// The most triangles one mesh file may have (after polygons are
    /// triangulated, before zero-area triangles are dropped).
    pub mesh_triangles: u64,
    /// The most triangles all the meshes of a scene may have together.
    pub scene_triangles: u64,
    /// The most bytes a scene's decoded assets may take
    /// ([`TRIANGLE_BYTES`](Self::TRIANGLE_BYTES) per triangle,
    /// [`TEXEL_BYTES`](Self::TEXEL_BYTES) per texel).
    pub decoded_bytes: u64,
}

const MIB: u64 = 1 << 20;

impl Limits {
    /// The default limits: generous for real content, small enough that a
    /// hostile file costs at most a few hundred MB and a few seconds.
    ///
    /// ```text
    /// scene_file_bytes    32 MiB      mesh_triangles    4 Mi (4 194 304)
    /// mesh_file_bytes    512 MiB      scene_triangles   8 Mi (8 388 608)
    /// texture_file_bytes 320 MiB      decoded_bytes      1 GiB
    /// texture_size      8192 (MAX_IMAGE_SIZE)
    /// ```
    pub const DEFAULT: Limits = Limits {
        scene_file_bytes: 32 * MIB,
        mesh_file_bytes: 512 * MIB,
        texture_file_bytes: 320 * MIB,
        texture_size: MAX_IMAGE_SIZE,
        mesh_triangles: 4 * MIB,
        scene_triangles: 8 * MIB,
        decoded_bytes: 1024 * MIB,
    };

    /// What a decoded triangle costs against [`decoded_bytes`](Self::decoded_bytes):
    /// the size of a [`Triangle`](crate::Triangle) (three vertices and a
    /// normal, 4 x 3 x 4 bytes; `scene.rs` checks the two agree when it
    /// compiles).
    pub const TRIANGLE_BYTES: u64 = 48;

    /// What a decoded texel costs against [`decoded_bytes`](Self::decoded_bytes): RGB, 8 bits each.
    pub const TEXEL_BYTES: u64 = 3;

    /// What each `{` of a glTF model's JSON costs against
    /// [`decoded_bytes`](Self::decoded_bytes) while the JSON is parsed (and
    /// before): every JSON object may become a parsed glTF object, of which
    /// the largest, a node, takes 224 bytes (`gltf-json` 1.4); twice that
    /// leaves room for its vectors' growth. `{}` is a valid node in three
    /// bytes of JSON (`{},`), so without this a 512 MiB file could ask for
    /// 38 GB.
    pub const GLTF_OBJECT_BYTES: u64 = 512;

    /// The byte limit of a file of `kind`.
    pub fn file_bytes(&self, kind: FileKind) -> u64 {
        match kind {
            FileKind::Scene => self.scene_file_bytes,
            FileKind::Mesh => self.mesh_file_bytes,
            FileKind::Texture => self.texture_file_bytes,
        }
    }

    /// Opens `path` as a file of `kind`: refused unless it is a regular file
    /// within the kind's byte limit. The returned reader yields at most that
    /// many bytes; if the file grows past the limit while it is read, the
    /// read fails and [`LimitedFile::overrun`] says so.
    pub fn open(&self, path: impl AsRef<Path>, kind: FileKind) -> Result<LimitedFile, FileError> {
        let path = path.as_ref();
        let max = self.file_bytes(kind);
        // Look before opening: opening a device can have effects of its own.
        let meta = std::fs::metadata(path).map_err(FileError::io)?;
        check_regular(&meta)?;
        let file = open_nonblocking(path).map_err(FileError::io)?;
        // And again on the handle: the path may have changed in between.
        let meta = file.metadata().map_err(FileError::io)?;
        check_regular(&meta)?;
        if meta.len() > max {
            return Err(FileError::Exceeded(Exceeded {
                limit: Limit::FileBytes(kind),
                allowed: max,
                found: Found::Exactly(meta.len()),
            }));
        }
        Ok(LimitedFile {
            file,
            kind,
            max,
            pos: 0,
            overrun: false,
            len: meta.len(),
        })
    }

    /// Reads a whole file of `kind` (see [`open`](Self::open)).
    pub fn read(&self, path: impl AsRef<Path>, kind: FileKind) -> Result<Vec<u8>, FileError> {
        let mut file = self.open(path, kind)?;
        let capacity = usize::try_from(file.len()).unwrap_or(0);
        let mut bytes = Vec::with_capacity(capacity);
        match file.read_to_end(&mut bytes) {
            Ok(_) => Ok(bytes),
            Err(_) if file.overrun() => Err(file.overrun_error()),
            Err(e) => Err(FileError::io(e)),
        }
    }
}

impl Default for Limits {
    fn default() -> Limits {
        Limits::DEFAULT
    }
}

/// The kinds of file a scene can name (the scene file itself included).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FileKind {
    /// A scene (JSON) file.
    Scene,
    /// A mesh file: OBJ, glTF (`.gltf`, `.glb`) or a glTF buffer.
    Mesh,
    /// A texture (PNG) file.
    Texture,
}

impl fmt::Display for FileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FileKind::Scene => "scene file",
            FileKind::Mesh => "mesh file",
            FileKind::Texture => "texture file",
        })
    }
}

/// Which limit was exceeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limit {
    /// The size of a file of this kind.
    FileBytes(FileKind),
    /// The bytes of a glTF model and the buffer files it reads, together
    /// (against [`Limits::mesh_file_bytes`]).
    ModelBytes,
    /// A texture's width.
    TextureWidth,
    /// A texture's height.
    TextureHeight,
    /// The triangles of one mesh.
    MeshTriangles,
    /// The triangles of all of a scene's meshes.
    SceneTriangles,
    /// The decoded bytes of a scene's meshes and textures.
    DecodedBytes,
}

/// What was found, where a limit was exceeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Found {
    /// The exact value (from metadata or a header, or after reading it all).
    Exactly(u64),
    /// A lower bound: reading stopped as soon as the value passed the limit.
    AtLeast(u64),
}

impl Found {
    /// The value found (a lower bound for [`Found::AtLeast`]).
    pub fn value(self) -> u64 {
        match self {
            Found::Exactly(v) | Found::AtLeast(v) => v,
        }
    }
}

/// A limit, its value and what was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Exceeded {
    /// Which limit.
    pub limit: Limit,
    /// Its value.
    pub allowed: u64,
    /// What was found, more than `allowed`.
    pub found: Found,
}

impl fmt::Display for Exceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.allowed;
        let (v, stopped) = match self.found {
            Found::Exactly(v) => (v.to_string(), ""),
            Found::AtLeast(v) => (format!("at least {v}"), " (reading stopped there)"),
        };
        match self.limit {
            Limit::FileBytes(kind) => match self.found {
                Found::Exactly(_) => write!(
                    f,
                    "the file is {v} bytes, more than the limit of {a} bytes for a {kind}"
                ),
                Found::AtLeast(_) => write!(
                    f,
                    "the file grew to {v} bytes while it was read, more than the limit of {a} \
                     bytes for a {kind}"
                ),
            },
            Limit::ModelBytes => write!(
                f,
                "the model and its buffer files are {v} bytes together, more than the limit of \
                 {a} bytes for a mesh file"
            ),
            Limit::TextureWidth => write!(
                f,
                "the texture is {v} texels wide, more than the limit of {a}"
            ),
            Limit::TextureHeight => write!(
                f,
                "the texture is {v} texels high, more than the limit of {a}"
            ),
            Limit::MeshTriangles => write!(
                f,
                "the mesh has {v} triangles{stopped}, more than the limit of {a} per mesh"
            ),
            Limit::SceneTriangles => write!(
                f,
                "the scene's meshes have {v} triangles together with this one{stopped}, more \
                 than the limit of {a} per scene"
            ),
            Limit::DecodedBytes => write!(
                f,
                "the scene's meshes and textures take {v} bytes decoded with this file{stopped}, \
                 more than the limit of {a} bytes per scene"
            ),
        }
    }
}

impl std::error::Error for Exceeded {}

/// Why [`Limits::open`] or [`Limits::read`] refused a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileError {
    /// The operating system could not open or read it.
    Io {
        /// Its message.
        message: String,
    },
    /// It is not a regular file: `what` it is, e.g. `"a folder"`, `"a FIFO"`.
    NotRegular {
        /// What the path is, with its article.
        what: &'static str,
    },
    /// It is larger than its kind's limit.
    Exceeded(Exceeded),
}

impl FileError {
    fn io(e: io::Error) -> FileError {
        FileError::Io {
            message: e.to_string(),
        }
    }
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileError::Io { message } => f.write_str(message),
            FileError::NotRegular { what } => {
                write!(
                    f,
                    "it is {what}, not a regular file (only regular files are read)"
                )
            }
            FileError::Exceeded(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for FileError {}

fn check_regular(meta: &std::fs::Metadata) -> Result<(), FileError> {
    let t = meta.file_type();
    if t.is_file() {
        return Ok(());
    }
    let what = if t.is_dir() {
        "a folder"
    } else {
        special_kind(&t)
    };
    Err(FileError::NotRegular { what })
}

#[cfg(unix)]
fn special_kind(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &std::fs::FileType) -> &'static str {
    "not a regular file"
}

/// Opens for reading without blocking on a FIFO (the non-blocking flag does
/// nothing to reads of a regular file).
#[cfg(unix)]
fn open_nonblocking(path: &Path) -> io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
}

#[cfg(not(unix))]
fn open_nonblocking(path: &Path) -> io::Result<File> {
    File::open(path)
}

/// A regular file opened by [`Limits::open`]: reads and seeks like a
/// [`File`], but never yields a byte past its kind's limit.
///
/// Reading up to `limit + 1` bytes tells a file that grew after the size
/// check: that read fails, and [`overrun`](Self::overrun) turns true.
#[derive(Debug)]
pub struct LimitedFile {
    file: File,
    kind: FileKind,
    max: u64,
    pos: u64,
    overrun: bool,
    len: u64,
}

impl LimitedFile {
    /// The file's size when it was opened (at most the limit).
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the file was empty when it was opened.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether a read found the file longer than the limit.
    pub fn overrun(&self) -> bool {
        self.overrun
    }

    /// The error of a file found past its limit while reading.
    pub fn overrun_error(&self) -> FileError {
        FileError::Exceeded(Exceeded {
            limit: Limit::FileBytes(self.kind),
            allowed: self.max,
            found: Found::AtLeast(self.max.saturating_add(1)),
        })
    }
}

impl Read for LimitedFile {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.overrun {
            return Err(io::Error::other(self.overrun_error()));
        }
        // One byte past the limit is allowed in, to tell "grew" from "ended".
        let room = self.max.saturating_add(1).saturating_sub(self.pos);
        let take = usize::try_from(room).map_or(buf.len(), |r| r.min(buf.len()));
        if take == 0 {
            return Ok(0);
        }
        let n = self.file.read(&mut buf[..take])?;
        self.pos += n as u64;
        if self.pos > self.max {
            self.overrun = true;
            return Err(io::Error::other(self.overrun_error()));
        }
        Ok(n)
    }
}

impl Seek for LimitedFile {
    fn seek(&mut self, to: SeekFrom) -> io::Result<u64> {
        self.pos = self.file.seek(to)?;
        Ok(self.pos)
    }
}

/// What a scene has decoded so far, against its limits.
#[derive(Debug, Clone)]
pub(crate) struct Budget {
    pub(crate) limits: Limits,
    triangles: u64,
    decoded: u64,
}

impl Budget {
    pub(crate) fn new(limits: &Limits) -> Budget {
        Budget {
            limits: *limits,
            triangles: 0,
            decoded: 0,
        }
    }

    /// Whether one more mesh with `triangles` triangles fits; `exact` says
    /// whether the count is final or a count so far.
    pub(crate) fn check_mesh(&self, triangles: u64, exact: bool) -> Result<(), Exceeded> {
        let found = |v| {
            if exact {
                Found::Exactly(v)
            } else {
                Found::AtLeast(v)
            }
        };
        let l = &self.limits;
        if triangles > l.mesh_triangles {
            return Err(Exceeded {
                limit: Limit::MeshTriangles,
                allowed: l.mesh_triangles,
                found: found(triangles),
            });
        }
        let total = self.triangles.saturating_add(triangles);
        if total > l.scene_triangles {
            return Err(Exceeded {
                limit: Limit::SceneTriangles,
                allowed: l.scene_triangles,
                found: found(total),
            });
        }
        self.check_bytes(triangles.saturating_mul(Limits::TRIANGLE_BYTES), found)
    }

    /// Whether a texture of `width x height` texels fits.
    pub(crate) fn check_texture(&self, width: u32, height: u32) -> Result<(), Exceeded> {
        let size = self.limits.texture_size;
        for (limit, v) in [(Limit::TextureWidth, width), (Limit::TextureHeight, height)] {
            if v > size {
                return Err(Exceeded {
                    limit,
                    allowed: u64::from(size),
                    found: Found::Exactly(u64::from(v)),
                });
            }
        }
        let texels = u64::from(width) * u64::from(height);
        self.check_bytes(texels.saturating_mul(Limits::TEXEL_BYTES), Found::Exactly)
    }

    fn check_bytes(&self, bytes: u64, found: impl Fn(u64) -> Found) -> Result<(), Exceeded> {
        let total = self.decoded.saturating_add(bytes);
        if total > self.limits.decoded_bytes {
            return Err(Exceeded {
                limit: Limit::DecodedBytes,
                allowed: self.limits.decoded_bytes,
                found: found(total),
            });
        }
        Ok(())
    }

    /// Whether `bytes` more fit for a while (memory that a loader needs
    /// while it runs and gives back, such as a parsed glTF document).
    pub(crate) fn check_transient(&self, bytes: u64) -> Result<(), Exceeded> {
        self.check_bytes(bytes, Found::Exactly)
    }

    /// Counts a mesh that was loaded (after [`check_mesh`](Self::check_mesh)).
    pub(crate) fn add_mesh(&mut self, triangles: u64) {
        self.triangles = self.triangles.saturating_add(triangles);
        self.decoded = self
            .decoded
            .saturating_add(triangles.saturating_mul(Limits::TRIANGLE_BYTES));
    }

    /// Counts a texture that was loaded (after [`check_texture`](Self::check_texture)).
    pub(crate) fn add_texture(&mut self, width: u32, height: u32) {
        let texels = u64::from(width) * u64::from(height);
        self.decoded = self
            .decoded
            .saturating_add(texels.saturating_mul(Limits::TEXEL_BYTES));
    }
}
