//! Text rasterised with ab_glyph from the embedded DejaVu Sans (the `dejavu`
//! crate), blended into the pixmap by coverage. Integer blending, so the
//! same pixels come out on every machine.
//!
//! ```text
//! alpha = round(coverage * color.alpha * 255)
//! dst   = src_premultiplied(alpha) + round(dst * (255 - alpha) / 255)     per channel
//! ```

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use tiny_skia::{Pixmap, PremultipliedColorU8};

use crate::DiagramError;

/// The diagram's font.
pub(crate) struct Text<'f> {
    font: FontRef<'f>,
}

/// Where a piece of text is anchored horizontally.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Align {
    Left,
    Center,
    Right,
}

impl Text<'static> {
    pub(crate) fn new() -> Result<Text<'static>, DiagramError> {
        let font =
            FontRef::try_from_slice(dejavu::sans::regular()).map_err(|_| DiagramError::Font)?;
        Ok(Text { font })
    }
}

impl Text<'_> {
    /// The advance width of `s` at `size` pixels.
    pub(crate) fn width(&self, s: &str, size: f32) -> f32 {
        let f = self.font.as_scaled(PxScale::from(size));
        let mut w = 0.0;
        let mut prev = None;
        for c in s.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                w += f.kern(p, id);
            }
            w += f.h_advance(id);
            prev = Some(id);
        }
        w
    }

    /// The ascent at `size` pixels.
    pub(crate) fn ascent(&self, size: f32) -> f32 {
        self.font.as_scaled(PxScale::from(size)).ascent()
    }

    /// Draws `s` with its baseline at `y`, anchored at `x`; returns the advance width.
    #[allow(clippy::too_many_arguments)] // a text call reads best with its style inline
    pub(crate) fn draw(
        &self,
        pixmap: &mut Pixmap,
        s: &str,
        x: f32,
        y: f32,
        size: f32,
        align: Align,
        rgba: [u8; 4],
    ) -> f32 {
        let width = self.width(s, size);
        let x0 = match align {
            Align::Left => x,
            Align::Center => x - width * 0.5,
            Align::Right => x - width,
        };
        // Whole pixels for the pen start, so that labels do not blur differently by position.
        let (x0, y) = (x0.round(), y.round());
        let scale = PxScale::from(size);
        let f = self.font.as_scaled(scale);
        let (pw, ph) = (pixmap.width() as i64, pixmap.height() as i64);
        let mut caret = x0;
        let mut prev = None;
        for c in s.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                caret += f.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scale, point(caret, y));
            caret += f.h_advance(id);
            prev = Some(id);
            let Some(outlined) = self.font.outline_glyph(glyph) else {
                continue;
            };
            let b = outlined.px_bounds();
            let (bx, by) = (b.min.x as i64, b.min.y as i64);
            let pixels = pixmap.pixels_mut();
            outlined.draw(|gx, gy, coverage| {
                let (px, py) = (bx + i64::from(gx), by + i64::from(gy));
                if px < 0 || py < 0 || px >= pw || py >= ph {
                    return;
                }
                let i = (py * pw + px) as usize;
                pixels[i] = blend(pixels[i], rgba, coverage);
            });
        }
        width
    }
}

/// Source-over of `rgba` (straight alpha) at `coverage` onto a premultiplied pixel.
fn blend(dst: PremultipliedColorU8, rgba: [u8; 4], coverage: f32) -> PremultipliedColorU8 {
    let a = (coverage.clamp(0.0, 1.0) * f32::from(rgba[3])).round() as u32; // 0..=255
    if a == 0 {
        return dst;
    }
    let premul = |c: u8| (u32::from(c) * a + 127) / 255;
    let keep = |d: u8| (u32::from(d) * (255 - a) + 127) / 255;
    let r = premul(rgba[0]) + keep(dst.red());
    let g = premul(rgba[1]) + keep(dst.green());
    let bl = premul(rgba[2]) + keep(dst.blue());
    let al = a + keep(dst.alpha());
    let al = al.min(255);
    let c = |v: u32| v.min(al) as u8;
    PremultipliedColorU8::from_rgba(c(r), c(g), c(bl), al as u8).unwrap_or(dst)
}
