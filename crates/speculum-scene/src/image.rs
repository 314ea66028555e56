//! [`LinearImage`]: a linear RGB `f32` image, its 8-bit conversion and an atomic
//! PNG writer.
//!
//! ```text
//! pixel (x, y) is pixels[y * width + x]; (0, 0) is the top-left pixel
//! 8-bit value of a component c: round(clamp(c, 0, 1) * 255)   (no gamma; NaN -> 0)
//! ```
//!
//! [`write_rgb8_png`] writes to a temporary file in the destination's folder
//! and renames it over the destination, so a failed or interrupted write
//! never leaves a partial PNG behind.

use std::fmt;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::glam::Vec3;

/// A linear RGB image, row-major from the top-left pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearImage {
    width: u32,
    height: u32,
    pixels: Vec<Vec3>,
}

impl LinearImage {
    /// A black image.
    pub fn new(width: u32, height: u32) -> LinearImage {
        LinearImage {
            width,
            height,
            pixels: vec![Vec3::ZERO; width as usize * height as usize],
        }
    }

    /// An image from its pixels, row-major from the top-left; `None` if the
    /// count is not `width * height`.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<Vec3>) -> Option<LinearImage> {
        (pixels.len() == width as usize * height as usize).then_some(LinearImage {
            width,
            height,
            pixels,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// All pixels, row-major from the top-left.
    pub fn pixels(&self) -> &[Vec3] {
        &self.pixels
    }

    /// The pixel at column `x`, row `y` (row 0 at the top); `None` outside the image.
    pub fn get(&self, x: u32, y: u32) -> Option<Vec3> {
        if x < self.width && y < self.height {
            self.pixels
                .get(y as usize * self.width as usize + x as usize)
                .copied()
        } else {
            None
        }
    }

    /// Interleaved 8-bit RGB, `round(clamp(c, 0, 1) * 255)` per component.
    ///
    /// ```
    /// # use speculum_scene::{LinearImage, glam::Vec3};
    /// let img = LinearImage::from_pixels(2, 1, vec![Vec3::new(0.5, 1.5, -1.0), Vec3::new(0.2, 0.0, 1.0)]).unwrap();
    /// // 0.5 * 255 = 127.5 -> 128; 0.2 * 255 = 51.
    /// assert_eq!(img.to_rgb8(), vec![128, 255, 0, 51, 0, 255]);
    /// ```
    pub fn to_rgb8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|p| [to_u8(p.x), to_u8(p.y), to_u8(p.z)])
            .collect()
    }

    /// Writes the image as an 8-bit RGB PNG, atomically (see [`write_rgb8_png`]).
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), ImageError> {
        write_rgb8_png(path, self.width, self.height, &self.to_rgb8())
    }
}

/// `round(clamp(c, 0, 1) * 255)`; NaN gives 0.
pub fn to_u8(c: f32) -> u8 {
    if c.is_nan() {
        0
    } else {
        (c.clamp(0.0, 1.0) * 255.0).round() as u8
    }
}

/// A PNG that could not be written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImageError {
    /// The destination.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for ImageError {}

/// Writes interleaved 8-bit RGB data (`3 * width * height` bytes) as a PNG.
///
/// The data go to a temporary file in the destination's folder, which is
/// renamed over `path` only once it is complete: on any error the
/// temporary file is removed and `path` is untouched.
pub fn write_rgb8_png(
    path: impl AsRef<Path>,
    width: u32,
    height: u32,
    rgb: &[u8],
) -> Result<(), ImageError> {
    let path = path.as_ref();
    let fail = |message: String| ImageError {
        path: path.to_path_buf(),
        message,
    };
    if width == 0 || height == 0 {
        return Err(fail(format!(
            "an image must have at least one pixel, got {width}x{height}"
        )));
    }
    if rgb.len() as u64 != 3 * width as u64 * height as u64 {
        return Err(fail(format!(
            "expected {} bytes of RGB data for {width}x{height}, got {}",
            3 * width as u64 * height as u64,
            rgb.len()
        )));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".speculum-").suffix(".png.tmp");
    // A temporary file is private (0600) by default; the PNG is an ordinary output file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let tmp = builder.tempfile_in(dir).map_err(|e| {
        fail(format!(
            "cannot create a temporary file in {}: {e}",
            dir.display()
        ))
    })?;
    {
        let mut writer = BufWriter::new(tmp.as_file());
        let mut encoder = png::Encoder::new(&mut writer, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut png_writer = encoder.write_header().map_err(|e| fail(e.to_string()))?;
        png_writer
            .write_image_data(rgb)
            .map_err(|e| fail(e.to_string()))?;
        png_writer.finish().map_err(|e| fail(e.to_string()))?;
        writer.flush().map_err(|e| fail(e.to_string()))?;
    }
    tmp.as_file().sync_all().map_err(|e| fail(e.to_string()))?;
    tmp.persist(path).map_err(|e| fail(e.error.to_string()))?;
    Ok(())
}
