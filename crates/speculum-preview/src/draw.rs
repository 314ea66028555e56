//! Drawing a [`Diagram`] into a tiny-skia [`Pixmap`]: every layer of
//! [`LAYERS`](crate::layers::LAYERS), bottom to top, on one canvas.

use tiny_skia::Pixmap;

use crate::DiagramError;
use crate::canvas::Canvas;
use crate::diagram::Diagram;
use crate::layers::LAYERS;
use crate::sheet::Sheet;
use crate::text::Text;

impl Diagram {
    /// Draws the diagram: its layers in order (background and grid, the
    /// mirrored scenes, pass wedges, objects, the eye's wedge, mirrors,
    /// portals, water and sphere mirrors, parent lines, pruned candidates, sample
    /// rays, virtual eyes, the eye, the scale bar, the legend).
    ///
    /// # Errors
    ///
    /// [`DiagramError::Size`] when the pixmap cannot be allocated,
    /// [`DiagramError::Font`] when the embedded font cannot be read.
    pub fn draw(&self) -> Result<Pixmap, DiagramError> {
        let (width, height) = self.options.size;
        let pixmap = Pixmap::new(width, height).ok_or(DiagramError::Size { width, height })?;
        let text = Text::new()?;
        let mut cv = Canvas {
            pixmap,
            text: &text,
        };
        let sheet = Sheet::new(self);
        for layer in &LAYERS {
            layer(&mut cv, &sheet);
        }
        Ok(cv.pixmap)
    }
}
