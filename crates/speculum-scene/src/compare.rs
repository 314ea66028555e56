//! Comparing an image with the reference tracer away from edges: the
//! definition every image test of the workspace uses.
//!
//! Edge pixels are defined from the reference alone, never from the GPU
//! image:
//!
//! ```text
//! key(x, y)   what the tracer's ray through the pixel centre ends on (object id,
//!             a surface's back, total internal reflection, bounce limit or background)
//!             and the surfaces on its path (planar mirrors, sphere mirrors, water)
//! edge        key differs from any of the 8 neighbours' keys, or the reference colour
//!             has a crease there: a second difference (x-1, x, x+1 along any of the 4
//!             directions) above 3 levels in some channel (two faces of one box, a
//!             shading kink); then dilated by 1 pixel
//! ```
//!
//! Why 3/255 away from edges: the GPU evaluates the same formulas in f32
//! (the tracer in f64) and stores each reflection level in 8 bits before
//! modulating it by the mirror's reflectance, so each level adds at most half
//! a level of rounding (0.5 + 0.5 r + 0.5 r^2 ... < 1.5 levels for r <= 1 at
//! two bounces); lambert normals of tessellated spheres are interpolated
//! vertex normals (exact at the facet point, which lies up to 1e-3 r inside
//! the sphere: well under a level). Rasterisation and the tracer may put a
//! pixel centre on different sides of a silhouette, which is why edge pixels
//! (and their 1-pixel neighbourhood, for sub-pixel offsets of silhouettes
//! and the sphere's facets) are not compared. 99.5% rather than 100%
//! leaves room for isolated pixels where a silhouette is within 1e-3 px of
//! a pixel centre on both sides of the dilation.

use crate::trace::{RayStop, SurfaceId, TraceOptions, Tracer};
use crate::{Rgba8Image, Scene};

/// Tolerance in 8-bit levels away from edges.
pub const TOLERANCE: u8 = 3;
/// Fraction of non-edge pixels that must be within [`TOLERANCE`].
pub const REQUIRED_FRACTION: f64 = 0.995;
/// The fewest non-edge pixels a comparison may rest on, as a fraction of
/// the image's pixels: a scene whose edge mask swallows the picture proves
/// nothing, and fails.
pub const MIN_COMPARED_FRACTION: f64 = 0.25;

/// The reference image (RGB8) and its edge mask.
pub struct Reference {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// RGB levels, row-major.
    pub rgb: Vec<[u8; 3]>,
    /// Edge pixels (not compared).
    pub edge: Vec<bool>,
}

impl Reference {
    /// Traces `scene` at its camera size (one ray per pixel, in parallel).
    pub fn trace(scene: &Scene) -> Reference {
        let tracer = Tracer::new(scene);
        let image = tracer.render(&TraceOptions {
            samples: 1,
            parallel: true,
            ..TraceOptions::default()
        });
        let (w, h) = (image.width(), image.height());
        let rgb: Vec<[u8; 3]> = image
            .to_rgb8()
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        // The stop (object, background, a surface's back, total internal
        // reflection, bounce limit) and every surface on the path, of every
        // kind (planar mirrors, sphere mirrors, water).
        let keys: Vec<(RayStop, Vec<SurfaceId>)> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let t = tracer.trace_pixel(x, y);
                (t.stop, t.bounces.iter().map(|b| b.surface).collect())
            })
            .collect();
        let at = |x: i64, y: i64| (y as usize) * w as usize + x as usize;
        let inside = |x: i64, y: i64| x >= 0 && y >= 0 && x < w as i64 && y < h as i64;
        let mut raw = vec![false; (w * h) as usize];
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                let i = at(x, y);
                let mut edge = false;
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if inside(x + dx, y + dy) && keys[at(x + dx, y + dy)] != keys[i] {
                            edge = true;
                        }
                    }
                }
                for (dx, dy) in [(1, 0), (0, 1), (1, 1), (1, -1)] {
                    if inside(x - dx, y - dy) && inside(x + dx, y + dy) {
                        let (a, b) = (rgb[at(x - dx, y - dy)], rgb[at(x + dx, y + dy)]);
                        for c in 0..3 {
                            let second =
                                i32::from(a[c]) + i32::from(b[c]) - 2 * i32::from(rgb[i][c]);
                            if second.abs() > i32::from(TOLERANCE) {
                                edge = true;
                            }
                        }
                    }
                }
                raw[i] = edge;
            }
        }
        let mut edge = raw.clone();
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                if raw[at(x, y)] {
                    for dy in -1..=1 {
                        for dx in -1..=1 {
                            if inside(x + dx, y + dy) {
                                edge[at(x + dx, y + dy)] = true;
                            }
                        }
                    }
                }
            }
        }
        Reference {
            width: w,
            height: h,
            rgb,
            edge,
        }
    }

    /// Over the non-edge pixels: the fraction where `pixel(x, y)` (RGB) is
    /// within `tolerance` levels of the reference in every channel, how many
    /// there are, and the largest difference in any channel.
    ///
    /// ```
    /// use speculum_scene::{Scene, compare::Reference};
    /// let scene = Scene::from_json_str(r#"{
    ///     "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 60,
    ///                "near": 0.1, "far": 10, "width": 8, "height": 6},
    ///     "background": [0.2, 0.4, 0.6], "max_bounces": 0, "objects": []}"#, "sky.json").unwrap();
    /// let reference = Reference::trace(&scene);
    /// let agreement = reference.agreement(|_, _| [51, 102, 153], 0);
    /// assert_eq!((agreement.fraction, agreement.compared, agreement.worst), (1.0, 48, 0));
    /// assert!(agreement.check().is_ok());
    /// let darker = reference.agreement(|_, _| [47, 102, 153], 3);
    /// assert_eq!((darker.fraction, darker.worst), (0.0, 4));
    /// assert!(darker.check().unwrap_err().contains("0.000 % of 48"));
    /// ```
    pub fn agreement(&self, pixel: impl Fn(u32, u32) -> [u8; 3], tolerance: u8) -> Agreement {
        let (mut good, mut compared, mut worst) = (0usize, 0usize, 0u8);
        for y in 0..self.height {
            for x in 0..self.width {
                let i = (y * self.width + x) as usize;
                if self.edge[i] {
                    continue;
                }
                compared += 1;
                let got = pixel(x, y);
                let d = (0..3)
                    .map(|c| got[c].abs_diff(self.rgb[i][c]))
                    .max()
                    .unwrap_or(0);
                worst = worst.max(d);
                if d <= tolerance {
                    good += 1;
                }
            }
        }
        Agreement {
            fraction: good as f64 / compared.max(1) as f64,
            compared,
            pixels: self.edge.len(),
            worst,
            tolerance,
        }
    }
}

/// How an image agrees with a [`Reference`] away from edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Agreement {
    /// The fraction of non-edge pixels within the tolerance.
    pub fraction: f64,
    /// The number of non-edge pixels.
    pub compared: usize,
    /// The number of pixels in the image.
    pub pixels: usize,
    /// The largest difference in any channel at a non-edge pixel.
    pub worst: u8,
    /// The tolerance the fraction counts within, in levels.
    pub tolerance: u8,
}

impl Agreement {
    /// The workspace's verdict: `Ok` when at least [`REQUIRED_FRACTION`] of
    /// the non-edge pixels are within the tolerance and those pixels are at
    /// least [`MIN_COMPARED_FRACTION`] of the image; otherwise the
    /// [`summary`](Agreement::summary) and what is missing.
    pub fn check(&self) -> Result<(), String> {
        if (self.compared as f64) < MIN_COMPARED_FRACTION * self.pixels as f64 {
            return Err(format!(
                "{}: too few pixels compared (need {:.0} % of the image)",
                self.summary(),
                100.0 * MIN_COMPARED_FRACTION
            ));
        }
        if self.fraction < REQUIRED_FRACTION {
            return Err(format!(
                "{}: need {:.1} % within {}/255",
                self.summary(),
                100.0 * REQUIRED_FRACTION,
                self.tolerance
            ));
        }
        Ok(())
    }

    /// `99.981 % of 15370 non-edge pixels (80.1 % of 19200) within 3/255
    /// (worst 1)`.
    pub fn summary(&self) -> String {
        format!(
            "{:.3} % of {} non-edge pixels ({:.1} % of {}) within {}/255 (worst {})",
            100.0 * self.fraction,
            self.compared,
            100.0 * self.compared as f64 / self.pixels.max(1) as f64,
            self.pixels,
            self.tolerance,
            self.worst
        )
    }
}

/// The tracer's image of `scene` with `options` as RGBA8: each channel
/// `round(clamp(c) * 255)` of the linear colour, alpha 255 (the bytes a
/// GPU image of the scene is compared with).
pub fn traced_rgba8(scene: &Scene, options: &TraceOptions) -> Rgba8Image {
    let linear = Tracer::new(scene).render(options);
    let rgb = linear.to_rgb8();
    // The sizes come from one image: always consistent.
    Rgba8Image::from_rgb(linear.width(), linear.height(), &rgb)
        .unwrap_or_else(|| unreachable!("an image's own size"))
}

/// The mirrors' pixels: whether each pixel's primary ray (through its
/// centre) meets a planar mirror first, row-major.
pub fn mirror_pixels(scene: &Scene) -> Vec<bool> {
    let tracer = Tracer::new(scene);
    let (w, h) = (scene.camera.width, scene.camera.height);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| !tracer.trace_pixel(x, y).mirror_path.is_empty())
        .collect()
}

/// The error of `image` against `reference` over the RGB channels of the
/// pixels `mask` selects (row-major, as [`mirror_pixels`]): the mean
/// absolute difference in 8-bit levels and the PSNR in dB,
/// `10 log10(255^2 / mean squared difference)` (infinite for equal
/// pixels; `(0, inf)` for an empty mask).
///
/// ```
/// # use speculum_scene::{Rgba8Image, compare::masked_error};
/// let a = Rgba8Image::from_rgb(2, 1, &[10, 10, 10, 0, 0, 0]).unwrap();
/// let b = Rgba8Image::from_rgb(2, 1, &[13, 13, 13, 99, 99, 99]).unwrap();
/// let (mae, psnr) = masked_error(&a, &b, &[true, false]);
/// assert_eq!(mae, 3.0);
/// assert!((psnr - 10.0 * (255.0f64 * 255.0 / 9.0).log10()).abs() < 1e-12);
/// ```
pub fn masked_error(image: &Rgba8Image, reference: &Rgba8Image, mask: &[bool]) -> (f64, f64) {
    let w = image.width().max(1);
    let (mut abs, mut sq, mut n) = (0.0, 0.0, 0usize);
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let (a, b) = (image.rgb_at(x, y), reference.rgb_at(x, y));
        for c in 0..3 {
            let d = f64::from(a[c]) - f64::from(b[c]);
            abs += d.abs();
            sq += d * d;
            n += 1;
        }
    }
    if n == 0 {
        return (0.0, f64::INFINITY);
    }
    let n = n as f64;
    let mse = sq / n;
    let psnr = if mse > 0.0 {
        10.0 * (255.0 * 255.0 / mse).log10()
    } else {
        f64::INFINITY
    };
    (abs / n, psnr)
}
