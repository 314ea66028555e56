//! [`Rgba8Image`]: the workspace's one 8-bit image: what the GPU reads
//! back, what `speculum render` writes, what the tests compare.
//!
//! ```text
//! pixel (x, y)   rgba[4 (y * width + x) ..][..4]; (0, 0) is the top-left pixel
//! levels         linear: a component c is stored as round(clamp(c, 0, 1) * 255) (no sRGB)
//! PNG            written as 8-bit RGB (alpha dropped), atomically (write_rgb8_png);
//!                read from 8-bit (or 16-bit, stripped) grey, RGB or RGBA, alpha 255 where absent
//! ```

use std::path::Path;

use crate::image::{ImageError, write_rgb8_png};

/// An RGBA8 image, rows top to bottom, 4 bytes per pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rgba8Image {
    width: u32,
    height: u32,
    rgba: Vec<u8>,
}

impl Rgba8Image {
    /// An image from tightly packed RGBA bytes; `None` when the length is not
    /// `width * height * 4`.
    ///
    /// ```
    /// use speculum_scene::Rgba8Image;
    /// let img = Rgba8Image::from_rgba(2, 1, vec![255, 0, 0, 255, 0, 0, 255, 255]).unwrap();
    /// assert_eq!(img.pixel(1, 0), Some([0, 0, 255, 255]));
    /// assert_eq!(img.to_rgb(), vec![255, 0, 0, 0, 0, 255]);
    /// assert!(Rgba8Image::from_rgba(2, 2, vec![0; 4]).is_none());
    /// ```
    pub fn from_rgba(width: u32, height: u32, rgba: Vec<u8>) -> Option<Rgba8Image> {
        let expected = (width as usize)
            .checked_mul(height as usize)?
            .checked_mul(4)?;
        (rgba.len() == expected).then_some(Rgba8Image {
            width,
            height,
            rgba,
        })
    }

    /// An opaque image from tightly packed RGB bytes; `None` when the
    /// length is not `width * height * 3`.
    ///
    /// ```
    /// use speculum_scene::Rgba8Image;
    /// let img = Rgba8Image::from_rgb(1, 1, &[10, 20, 30]).unwrap();
    /// assert_eq!(img.pixel(0, 0), Some([10, 20, 30, 255]));
    /// ```
    pub fn from_rgb(width: u32, height: u32, rgb: &[u8]) -> Option<Rgba8Image> {
        let expected = (width as usize)
            .checked_mul(height as usize)?
            .checked_mul(3)?;
        (rgb.len() == expected).then(|| Rgba8Image {
            width,
            height,
            rgba: rgb
                .chunks_exact(3)
                .flat_map(|c| [c[0], c[1], c[2], 255])
                .collect(),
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

    /// The RGBA bytes.
    pub fn rgba(&self) -> &[u8] {
        &self.rgba
    }

    /// The RGBA bytes, owned.
    pub fn into_rgba(self) -> Vec<u8> {
        self.rgba
    }

    /// `left` and `right` side by side: `left.width() + right.width()`
    /// wide, `left` in the left columns; `None` when their heights differ.
    ///
    /// ```
    /// # use speculum_scene::Rgba8Image;
    /// let red = Rgba8Image::from_rgb(1, 2, &[255, 0, 0, 255, 0, 0]).unwrap();
    /// let blue = Rgba8Image::from_rgb(2, 2, &[0, 0, 255].repeat(4)).unwrap();
    /// let both = Rgba8Image::side_by_side(&red, &blue).unwrap();
    /// assert_eq!((both.width(), both.height()), (3, 2));
    /// assert_eq!(both.pixel(0, 1), Some([255, 0, 0, 255]));
    /// assert_eq!(both.pixel(1, 1), Some([0, 0, 255, 255]));
    /// assert!(Rgba8Image::side_by_side(&red, &Rgba8Image::from_rgb(1, 1, &[0; 3]).unwrap()).is_none());
    /// ```
    pub fn side_by_side(left: &Rgba8Image, right: &Rgba8Image) -> Option<Rgba8Image> {
        if left.height != right.height {
            return None;
        }
        let (l, r) = (left.width as usize * 4, right.width as usize * 4);
        let mut rgba = Vec::with_capacity(left.rgba.len() + right.rgba.len());
        for y in 0..left.height as usize {
            rgba.extend_from_slice(&left.rgba[y * l..(y + 1) * l]);
            rgba.extend_from_slice(&right.rgba[y * r..(y + 1) * r]);
        }
        Rgba8Image::from_rgba(left.width + right.width, left.height, rgba)
    }

    /// The `width` x `height` rectangle of this image whose top-left pixel
    /// is `(x, y)`; `None` when it does not fit inside.
    ///
    /// ```
    /// # use speculum_scene::Rgba8Image;
    /// let image = Rgba8Image::from_rgb(3, 1, &[1, 1, 1, 2, 2, 2, 3, 3, 3]).unwrap();
    /// let right = image.crop(1, 0, 2, 1).unwrap();
    /// assert_eq!(right.pixel(0, 0), Some([2, 2, 2, 255]));
    /// assert!(image.crop(2, 0, 2, 1).is_none());
    /// ```
    pub fn crop(&self, x: u32, y: u32, width: u32, height: u32) -> Option<Rgba8Image> {
        let fits =
            |at: u32, size: u32, whole: u32| at.checked_add(size).is_some_and(|e| e <= whole);
        if !(fits(x, width, self.width) && fits(y, height, self.height)) {
            return None;
        }
        let (stride, row) = (self.width as usize * 4, width as usize * 4);
        let mut rgba = Vec::with_capacity(row * height as usize);
        for r in y as usize..(y + height) as usize {
            let start = r * stride + x as usize * 4;
            rgba.extend_from_slice(&self.rgba[start..start + row]);
        }
        Rgba8Image::from_rgba(width, height, rgba)
    }

    /// Pixel `(x, y)`, `(0, 0)` the top-left; `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let at = (y as usize * self.width as usize + x as usize) * 4;
        self.rgba.get(at..at + 4).map(|p| [p[0], p[1], p[2], p[3]])
    }

    /// The RGB of pixel `(x, y)`; black outside the image.
    pub fn rgb_at(&self, x: u32, y: u32) -> [u8; 3] {
        self.pixel(x, y).map_or([0; 3], |p| [p[0], p[1], p[2]])
    }

    /// The RGB bytes (alpha dropped), as written to an 8-bit RGB PNG.
    pub fn to_rgb(&self) -> Vec<u8> {
        self.rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    }

    /// Writes the image as `speculum render` does: an 8-bit RGB PNG, the
    /// alpha dropped, atomically (see [`write_rgb8_png`]).
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), ImageError> {
        write_rgb8_png(path, self.width, self.height, &self.to_rgb())
    }

    /// Reads an 8-bit (or 16-bit, stripped to 8) grey, grey-alpha, RGB or
    /// RGBA PNG; palettes are expanded. The message names the file.
    ///
    /// ```
    /// use speculum_scene::Rgba8Image;
    /// let dir = tempfile::tempdir().unwrap();
    /// let path = dir.path().join("two.png");
    /// let img = Rgba8Image::from_rgb(2, 1, &[1, 2, 3, 250, 251, 252]).unwrap();
    /// img.write_png(&path).unwrap();
    /// assert_eq!(Rgba8Image::read_png(&path).unwrap(), img);
    /// assert!(Rgba8Image::read_png(dir.path().join("none.png")).unwrap_err().contains("none.png"));
    /// ```
    pub fn read_png(path: impl AsRef<Path>) -> Result<Rgba8Image, String> {
        let path = path.as_ref();
        let fail = |e: &dyn std::fmt::Display| format!("cannot read {}: {e}", path.display());
        let file = std::fs::File::open(path).map_err(|e| fail(&e))?;
        let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
        decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = decoder.read_info().map_err(|e| fail(&e))?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| fail(&"the image is too large"))?;
        let mut buf = vec![0; size];
        let info = reader.next_frame(&mut buf).map_err(|e| fail(&e))?;
        let channels = info.color_type.samples();
        let rgba = buf[..info.buffer_size()]
            .chunks_exact(channels)
            .flat_map(|c| match c.len() {
                1 => [c[0], c[0], c[0], 255],
                2 => [c[0], c[0], c[0], c[1]],
                3 => [c[0], c[1], c[2], 255],
                _ => [c[0], c[1], c[2], c[3]],
            })
            .collect();
        Ok(Rgba8Image {
            width: info.width,
            height: info.height,
            rgba,
        })
    }
}
