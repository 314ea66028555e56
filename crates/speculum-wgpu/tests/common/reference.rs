//! Comparing GPU images with the CPU reference tracer away from edges: the
//! definition is `speculum_scene::compare` (edges from the tracer alone,
//! 3/255 on 99.5 % of the rest); here it meets `speculum_wgpu::Image`, and
//! failures write images.

use std::path::PathBuf;

use speculum_scene::Scene;
use speculum_scene::compare;
pub use speculum_scene::compare::{REQUIRED_FRACTION, TOLERANCE};
use speculum_wgpu::Image;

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

/// The reference image (RGB8) and its edge mask
/// ([`compare::Reference`], whose fields it shows).
pub struct Reference(pub compare::Reference);

impl std::ops::Deref for Reference {
    type Target = compare::Reference;
    fn deref(&self) -> &compare::Reference {
        &self.0
    }
}

impl Reference {
    /// Traces `scene` at its camera size.
    pub fn trace(scene: &Scene) -> Reference {
        Reference(compare::Reference::trace(scene))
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
        let a = self.0.agreement(
            |x, y| {
                let p = image.pixel(x, y).unwrap_or([0; 4]);
                [p[0], p[1], p[2]]
            },
            tolerance,
        );
        (a.fraction, a.compared, a.worst)
    }
}
