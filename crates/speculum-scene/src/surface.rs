//! Shiny mirrors: a mirror's own surface (a colour or a PNG texture), mixed
//! with its reflection.
//!
//! ```text
//! front of a mirror:  mix * reflectance * reflected + (1 - mix) * shade(base(p), n)
//!                     (reflected = black past max_bounces); back: black
//! shade               unlit: base; lambert: base * (ambient + (1 - ambient) * max(0, n . L)),
//!                     n the mirror's unit normal
//! uv of a point p     r = normalize(v1 - v0), t = cross(n, r)  (t is the rectangle's `up`)
//!                     a = (p - v0) . r,  b = (p - v0) . t
//!                     [a_min, a_max] x [b_min, b_max]: the vertices' bounding rectangle
//!                     u = (a - a_min) / (a_max - a_min)       left to right
//!                     v = (b_max - b) / (b_max - b_min)       top to bottom
//!                     so a PNG appears upright seen from the front (for a rectangle:
//!                     u along r from -half_size.x, v from +half_size.y down)
//! bilinear, clamped   x = u W - 0.5, y = v H - 0.5 (texel centres at integer + 0.5 in uv * size)
//!                     x0 = floor(x), fx = x - x0 (same for y); indices clamped to [0, W-1], [0, H-1]
//!                     c = lerp(lerp(t[x0,y0], t[x0+1,y0], fx), lerp(t[x0,y1], t[x0+1,y1], fx), fy)
//!                     row 0 is the PNG's top row; texel = byte / 255 (linear, no gamma)
//! ```
//!
//! [`Surface::uv_u`] and [`Surface::uv_v`] hold the uv map as affine forms
//! `u = uv_u.xyz . p + uv_u.w`, so every renderer evaluates the same map.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::glam::{DVec3, Vec3, Vec4};
use crate::limits::{Budget, FileError, FileKind, Limits};

/// Why [`Texture::load`] refused a file.
#[derive(Debug, Clone, PartialEq)]
pub enum TextureError {
    /// Not a regular file, or over a limit ([`Limits`]).
    File {
        /// The file.
        file: PathBuf,
        /// Why it was refused.
        error: FileError,
    },
    /// Unreadable, or not an 8-bit RGB or RGBA PNG: the message names the file.
    Invalid(String),
}

impl core::fmt::Display for TextureError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TextureError::File { file, error } => write!(f, "{}: {error}", file.display()),
            TextureError::Invalid(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for TextureError {}

/// A decoding error, or the limit it came from when the file grew past
/// its size limit while it was decoded.
fn overrun_or(
    path: &Path,
    e: &png::DecodingError,
    other: impl Fn(String) -> TextureError,
) -> TextureError {
    if let png::DecodingError::IoError(io) = e
        && let Some(error) = io.get_ref().and_then(|r| r.downcast_ref::<FileError>())
    {
        return TextureError::File {
            file: path.to_path_buf(),
            error: error.clone(),
        };
    }
    other(e.to_string())
}

/// A decoded texture: 8-bit RGB texels, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// The file it was loaded from.
    pub file: PathBuf,
    /// Width in texels, at least 1.
    pub width: u32,
    /// Height in texels, at least 1.
    pub height: u32,
    /// RGB bytes, row-major from the top-left (alpha dropped).
    pub rgb: Vec<[u8; 3]>,
}

impl Texture {
    /// Loads an 8-bit RGB or RGBA PNG within `limits`.
    ///
    /// The file is opened with [`Limits::open`]; its width and height are
    /// checked against [`Limits::texture_size`] and its decoded size against
    /// [`Limits::decoded_bytes`] from the PNG header, before any pixel is
    /// decoded, so a small file that declares a huge image is refused at
    /// once. Decoding takes `width * height * channels` bytes besides the
    /// texture's own `width * height * 3`.
    pub fn load(path: &Path, limits: &Limits) -> Result<Texture, TextureError> {
        Texture::load_within(path, &mut Budget::new(limits))
    }

    /// [`load`](Self::load) against what a scene has decoded so far.
    pub(crate) fn load_within(path: &Path, budget: &mut Budget) -> Result<Texture, TextureError> {
        let file = budget
            .limits
            .open(path, FileKind::Texture)
            .map_err(|e| match e {
                FileError::Io { message } => TextureError::Invalid(format!(
                    "cannot read the texture {}: {message}",
                    path.display()
                )),
                error => TextureError::File {
                    file: path.to_path_buf(),
                    error,
                },
            })?;
        let bad = |e: String| {
            TextureError::Invalid(format!("{} is not a usable PNG: {e}", path.display()))
        };
        let mut reader = png::Decoder::new(std::io::BufReader::new(file))
            .read_info()
            .map_err(|e| overrun_or(path, &e, bad))?;
        let info = reader.info();
        let (w, h) = (info.width, info.height);
        if info.bit_depth != png::BitDepth::Eight {
            return Err(bad(format!(
                "{:?}-bit samples; textures must be 8-bit RGB or RGBA",
                info.bit_depth
            )));
        }
        let channels = match info.color_type {
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            other => {
                return Err(bad(format!(
                    "colour type {other:?}; textures must be 8-bit RGB or RGBA"
                )));
            }
        };
        budget.check_texture(w, h).map_err(|e| TextureError::File {
            file: path.to_path_buf(),
            error: FileError::Exceeded(e),
        })?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| bad("too large".into()))?;
        let mut buf = vec![0u8; size];
        let frame = reader
            .next_frame(&mut buf)
            .map_err(|e| overrun_or(path, &e, bad))?;
        let rgb = buf[..frame.line_size * h as usize]
            .chunks_exact(frame.line_size)
            .flat_map(|row| {
                row[..w as usize * channels]
                    .chunks_exact(channels)
                    .map(|c| [c[0], c[1], c[2]])
            })
            .collect();
        budget.add_texture(w, h);
        Ok(Texture {
            file: path.to_path_buf(),
            width: w,
            height: h,
            rgb,
        })
    }

    /// The texel at column `x`, row `y`, clamped to the texture, as linear
    /// RGB (`byte / 255`).
    pub fn texel(&self, x: i64, y: i64) -> DVec3 {
        let x = x.clamp(0, i64::from(self.width) - 1) as usize;
        let y = y.clamp(0, i64::from(self.height) - 1) as usize;
        let c = self.rgb[y * self.width as usize + x];
        DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])) / 255.0
    }

    /// Bilinear, clamped sample at `(u, v)` (see the [module docs](self)).
    ///
    /// ```
    /// # use speculum_scene::{Texture, glam::DVec3};
    /// // 2 x 1: black, white. u = 0.5 is halfway between the texel centres 0.25 and 0.75.
    /// let t = Texture { file: "t.png".into(), width: 2, height: 1, rgb: vec![[0; 3], [255; 3]] };
    /// assert_eq!(t.sample(0.5, 0.5), DVec3::splat(0.5));
    /// assert_eq!(t.sample(0.1, 0.5), DVec3::ZERO); // clamped at the left texel
    /// ```
    pub fn sample(&self, u: f64, v: f64) -> DVec3 {
        let x = u * f64::from(self.width) - 0.5;
        let y = v * f64::from(self.height) - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.texel(x0, y0).lerp(self.texel(x0 + 1, y0), fx);
        let bottom = self.texel(x0, y0 + 1).lerp(self.texel(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }
}

/// What a shiny mirror's surface shows before lighting.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceBase {
    /// One linear RGB colour.
    Color(Vec3),
    /// A texture mapped over the mirror (see the [module docs](self)).
    Texture(Arc<Texture>),
}

/// A shiny mirror's surface, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// Colour or texture.
    pub base: SurfaceBase,
    /// Weight of the reflection in `[0, 1]`.
    pub mix: f32,
    /// `u = uv_u.xyz . p + uv_u.w` for a world point `p` on the mirror.
    pub uv_u: Vec4,
    /// `v = uv_v.xyz . p + uv_v.w`.
    pub uv_v: Vec4,
}

impl Surface {
    /// The surface of the mirror with `vertices` (counter-clockwise about
    /// the unit `normal`), with the uv map of the [module docs](self).
    /// `None` for a degenerate polygon.
    ///
    /// ```
    /// # use speculum_scene::{Surface, SurfaceBase, glam::Vec3};
    /// // A 4 x 2 wall mirror facing +z: corners (-2,-1), (2,-1), (2,1), (-2,1) at z = 0.
    /// let v = [Vec3::new(-2.0, -1.0, 0.0), Vec3::new(2.0, -1.0, 0.0),
    ///          Vec3::new(2.0, 1.0, 0.0), Vec3::new(-2.0, 1.0, 0.0)];
    /// let s = Surface::new(SurfaceBase::Color(Vec3::ONE), 0.5, &v, Vec3::Z).unwrap();
    /// // Top-left corner: uv (0, 0); bottom-right: (1, 1); the centre: (0.5, 0.5).
    /// assert_eq!(s.uv(Vec3::new(-2.0, 1.0, 0.0)), (0.0, 0.0));
    /// assert_eq!(s.uv(Vec3::new(2.0, -1.0, 0.0)), (1.0, 1.0));
    /// assert_eq!(s.uv(Vec3::ZERO), (0.5, 0.5));
    /// ```
    pub fn new(base: SurfaceBase, mix: f32, vertices: &[Vec3], normal: Vec3) -> Option<Surface> {
        let (&v0, &v1) = (vertices.first()?, vertices.get(1)?);
        let r = (v1 - v0).try_normalize()?;
        let t = normal.cross(r).try_normalize()?;
        let (mut a0, mut a1, mut b0, mut b1) = (f32::MAX, f32::MIN, f32::MAX, f32::MIN);
        for v in vertices {
            let (a, b) = ((*v - v0).dot(r), (*v - v0).dot(t));
            a0 = a0.min(a);
            a1 = a1.max(a);
            b0 = b0.min(b);
            b1 = b1.max(b);
        }
        if !(a1 - a0 > 0.0 && b1 - b0 > 0.0) {
            return None;
        }
        // u = ((p - v0) . r - a0) / (a1 - a0);  v = (b1 - (p - v0) . t) / (b1 - b0)
        let su = r / (a1 - a0);
        let sv = -t / (b1 - b0);
        let uv_u = su.extend(-(v0.dot(r) + a0) / (a1 - a0));
        let uv_v = sv.extend((b1 + v0.dot(t)) / (b1 - b0));
        (uv_u.is_finite() && uv_v.is_finite()).then_some(Surface {
            base,
            mix,
            uv_u,
            uv_v,
        })
    }

    /// The uv of a world point (in `f32`, as the affine forms give it).
    pub fn uv(&self, p: Vec3) -> (f32, f32) {
        (
            self.uv_u.truncate().dot(p) + self.uv_u.w,
            self.uv_v.truncate().dot(p) + self.uv_v.w,
        )
    }

    /// The unlit base colour at world point `p`, in `f64`.
    pub fn base_at(&self, p: DVec3) -> DVec3 {
        match &self.base {
            SurfaceBase::Color(c) => c.as_dvec3(),
            SurfaceBase::Texture(t) => {
                let u = self.uv_u.truncate().as_dvec3().dot(p) + f64::from(self.uv_u.w);
                let v = self.uv_v.truncate().as_dvec3().dot(p) + f64::from(self.uv_v.w);
                t.sample(u, v)
            }
        }
    }
}
