//! [`Sheet`]: what every layer (and the legend) reads besides the canvas:
//! the diagram and the page quantities derived once per drawing.
//!
//! ```text
//! pg(g)      ground (u, v) -> page pixels (PageTransform::to_page)
//! world(p)   world point -> ground (the view axis) -> page pixels
//! far        (width + height) * 4 / scale world units: past every edge of the page
//! step       the grid and scale-bar length: nice_length(120 px / scale), world units
//! eyes       the passes whose virtual eyes and wedges are drawn: none in Mode::Scene
//! ```

use speculum_scene::glam::{Vec2, Vec3};

use crate::diagram::{Diagram, PassMark};
use crate::options::Mode;

/// The diagram being drawn and its page.
pub(crate) struct Sheet<'d> {
    /// The diagram.
    pub(crate) d: &'d Diagram,
    /// Page width in pixels.
    pub(crate) width: u32,
    /// Page height in pixels.
    pub(crate) height: u32,
    /// A length in world units that reaches past every edge of the page.
    pub(crate) far: f32,
    /// The grid and scale-bar step in world units.
    pub(crate) step: f32,
}

impl<'d> Sheet<'d> {
    pub(crate) fn new(d: &'d Diagram) -> Sheet<'d> {
        let (width, height) = d.options.size;
        Sheet {
            d,
            width,
            height,
            far: (width + height) as f32 * 4.0 / d.page.scale,
            step: nice_length(120.0 / d.page.scale),
        }
    }

    /// Ground to page pixels.
    pub(crate) fn pg(&self, g: Vec2) -> Vec2 {
        self.d.page.to_page(g)
    }

    /// World to page pixels, through the view axis.
    pub(crate) fn world(&self, p: Vec3) -> Vec2 {
        self.d.page.to_page(self.d.axis().ground(p))
    }

    /// The passes whose virtual eyes and wedges are drawn: the scene mode
    /// shows the mirrored scene instead.
    pub(crate) fn eyes(&self) -> &'d [PassMark] {
        if self.d.options.mode == Mode::Scene {
            &[]
        } else {
            &self.d.passes
        }
    }
}

/// The largest 1, 2 or 5 times a power of ten that is at most `x` (`x > 0`).
pub(crate) fn nice_length(x: f32) -> f32 {
    let p = 10f32.powf(x.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|v| *v <= x)
        .unwrap_or(p)
}

#[cfg(test)]
mod tests {
    use super::nice_length;

    /// 3.7 -> 2 (5 > 3.7); 0.06 -> 0.05; 120 -> 100; 1 -> 1.
    #[test]
    fn nice_lengths_by_hand() {
        assert_eq!(nice_length(3.7), 2.0);
        assert!((nice_length(0.06) - 0.05).abs() < 1e-7);
        assert_eq!(nice_length(120.0), 100.0);
        assert_eq!(nice_length(1.0), 1.0);
    }
}
