//! Comparing GPU images with the CPU reference tracer away from edges: the
//! workspace's one comparison (`speculum_test_kit::check_against` on
//! `speculum_scene::compare`: edges from the tracer alone, 3/255 on 99.5 %
//! of the other pixels, at least a quarter of the image compared); failures
//! write actual, expected and difference images.

use speculum_scene::{Rgba8Image, Scene, compare};
// The constants of the one comparison (not every test file that includes
// this module uses them).
#[allow(unused_imports)]
pub use speculum_scene::compare::{REQUIRED_FRACTION, TOLERANCE};
use speculum_test_kit::{check_against, output_dir, save_comparison, scene_fixture};

/// A scene from this crate's tests/scenes/, or, for the fixtures it shares
/// with the examples (corridor, floor-mirror, mirror-room, orientation),
/// from the repository's scenes/; resized to `width` x `height`.
pub fn load_scene(name: &str, width: u32, height: u32) -> Scene {
    let path = scene_fixture(std::path::Path::new(env!("CARGO_MANIFEST_DIR")), name);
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

    /// The workspace's verdict on `image` (printed; on failure the images
    /// are written and the test fails); the fraction within the tolerance.
    pub fn check(&self, name: &str, image: &Rgba8Image) -> f64 {
        check_against(name, &self.0, image).fraction
    }

    /// Writes NAME-actual.png, NAME-expected.png and NAME-difference.png.
    pub fn save(&self, name: &str, image: &Rgba8Image) {
        save_comparison(name, &self.0, image);
    }

    /// Over the non-edge pixels of `image`: the fraction within `tolerance`
    /// levels of the reference, how many there are, and the largest
    /// difference in any channel.
    pub fn stats(&self, image: &Rgba8Image, tolerance: u8) -> (f64, usize, u8) {
        let a = self.0.agreement(|x, y| image.rgb_at(x, y), tolerance);
        (a.fraction, a.compared, a.worst)
    }
}

/// Writes `image` to target/test-output/NAME.png (for a failing test).
pub fn write_png(name: &str, image: &Rgba8Image) {
    let Some(dir) = output_dir() else {
        return;
    };
    let path = dir.join(format!("{name}.png"));
    match image.write_png(&path) {
        Ok(()) => eprintln!("wrote {}", path.display()),
        Err(e) => eprintln!("{e}"),
    }
}

/// A context for each of Vulkan and GL that exists here (not every test
/// file that includes this module uses it).
#[allow(unused_imports)]
pub use speculum_wgpu::testing::backends_or_skip as backends;
