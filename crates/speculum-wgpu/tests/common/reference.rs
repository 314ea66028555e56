//! Comparing GPU images with the CPU reference tracer away from edges.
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

use std::path::PathBuf;

use speculum_scene::trace::{RayStop, SurfaceId, TraceOptions};
use speculum_scene::{Scene, Tracer};
use speculum_wgpu::Image;

/// Tolerance in 8-bit levels away from edges.
pub const TOLERANCE: u8 = 3;
/// Fraction of non-edge pixels that must be within [`TOLERANCE`].
pub const REQUIRED_FRACTION: f64 = 0.995;

/// A scene from tests/scenes/, resized to `width` x `height`.
pub fn load_scene(name: &str, width: u32, height: u32) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(format!("{name}.json"));
    let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width = width;
    scene.camera.height = height;
    scene
}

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
    /// Traces `scene` at its camera size.
    pub fn trace(scene: &Scene) -> Reference {
        let tracer = Tracer::new(scene);
        let image = tracer.render(&TraceOptions {
            samples: 1,
            parallel: true,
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

    /// Fraction of non-edge pixels of `image` within [`TOLERANCE`] of the
    /// reference, and the number of non-edge pixels.
    pub fn fraction_within(&self, image: &Image) -> (f64, usize) {
        let (fraction, total, _) = self.stats(image, TOLERANCE);
        (fraction, total)
    }

    /// Asserts the fraction; on failure writes actual, expected and
    /// difference PNGs under target/test-output/.
    pub fn check(&self, name: &str, image: &Image) -> f64 {
        assert_eq!((image.width(), image.height()), (self.width, self.height));
        let (fraction, total) = self.fraction_within(image);
        let all = (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let (got, want) = (
                    image.pixel(x, y).unwrap_or([0; 4]),
                    self.rgb[(y * self.width + x) as usize],
                );
                (0..3).all(|c| got[c].abs_diff(want[c]) <= TOLERANCE)
            })
            .count();
        eprintln!(
            "{name}: {:.4}% of {total} non-edge pixels within {TOLERANCE}/255 ({:.2}% of all {} pixels)",
            fraction * 100.0,
            100.0 * all as f64 / self.rgb.len() as f64,
            self.rgb.len()
        );
        if fraction < REQUIRED_FRACTION {
            self.save(name, image);
            panic!(
                "{name}: only {:.3}% of {total} non-edge pixels within {TOLERANCE}/255 (need {:.1}%)",
                fraction * 100.0,
                REQUIRED_FRACTION * 100.0
            );
        }
        fraction
    }

    /// Writes NAME-actual.png, NAME-expected.png and NAME-difference.png
    /// (|difference| x 8, edge pixels dark blue).
    pub fn save(&self, name: &str, image: &Image) {
        let actual: Vec<u8> = image.to_rgb();
        let expected: Vec<u8> = self.rgb.iter().flatten().copied().collect();
        let diff: Vec<u8> = (0..self.rgb.len())
            .flat_map(|i| {
                if self.edge[i] {
                    return [0, 0, 60];
                }
                let mut d = [0u8; 3];
                for c in 0..3 {
                    d[c] =
                        (actual[3 * i + c].abs_diff(expected[3 * i + c]) as u32 * 8).min(255) as u8;
                }
                d
            })
            .collect();
        for (suffix, data) in [
            ("actual", &actual),
            ("expected", &expected),
            ("difference", &diff),
        ] {
            write_png(&format!("{name}-{suffix}"), self.width, self.height, data);
        }
    }
}

/// Writes an RGB8 PNG to target/test-output/NAME.png.
pub fn write_png(name: &str, width: u32, height: u32, rgb: &[u8]) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/test-output");
    if std::fs::create_dir_all(&dir).is_err() {
        return;
    }
    let path = dir.join(format!("{name}.png"));
    let Ok(file) = std::fs::File::create(&path) else {
        return;
    };
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    if let Ok(mut writer) = encoder.write_header() {
        let _ = writer.write_image_data(rgb);
    }
    eprintln!("wrote {}", path.display());
}

/// A context for each of Vulkan and GL that exists here (not every test
/// file that includes this module uses it).
#[allow(unused_imports)]
pub use speculum_wgpu::testing::backends_or_skip as backends;

impl Reference {
    /// Over the non-edge pixels of `image`: the fraction within `tolerance`
    /// levels of the reference, how many there are, and the largest
    /// difference in any channel.
    pub fn stats(&self, image: &Image, tolerance: u8) -> (f64, usize, u8) {
        let (mut good, mut total, mut worst) = (0usize, 0usize, 0u8);
        for y in 0..self.height {
            for x in 0..self.width {
                let i = (y * self.width + x) as usize;
                if self.edge[i] {
                    continue;
                }
                total += 1;
                let got = image.pixel(x, y).unwrap_or([0; 4]);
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
        (good as f64 / total.max(1) as f64, total, worst)
    }
}
