//! Page furniture: the background, the grid and the scale bar.
//!
//! ```text
//! grid       lines at multiples of step (world units) over the drawing area (left of
//!            the legend), skipped when either direction would need 200 or more
//! scale bar  step long, bottom left, labelled "<step> unit(s)"
//! ```

use speculum_scene::glam::Vec2;

use crate::canvas::Canvas;
use crate::diagram::{MARGIN_PX, legend_width};
use crate::palette::{BACKGROUND, INK};
use crate::sheet::Sheet;

/// The page colour and the grid at the scale bar's step.
pub(crate) fn background_and_grid(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    cv.clear(BACKGROUND);
    let (page, step) = (&s.d.page, s.step);
    let height = s.height as f32;
    let area_w = s.width as f32 - legend_width(s.width);
    let lo = page.to_ground(Vec2::new(0.0, height));
    let hi = page.to_ground(Vec2::new(area_w, 0.0));
    if !((hi.x - lo.x) / step < 200.0 && (hi.y - lo.y) / step < 200.0) {
        return;
    }
    let grid = [0, 0, 0, 14];
    let mut u = (lo.x / step).ceil() * step;
    while u <= hi.x {
        let x = s.pg(Vec2::new(u, 0.0)).x;
        cv.line(Vec2::new(x, 0.0), Vec2::new(x, height), grid, 1.0, None);
        u += step;
    }
    let mut v = (lo.y / step).ceil() * step;
    while v <= hi.y {
        let y = s.pg(Vec2::new(0.0, v)).y;
        cv.line(Vec2::new(0.0, y), Vec2::new(area_w, y), grid, 1.0, None);
        v += step;
    }
}

/// A bar one grid step long, bottom left.
pub(crate) fn scale_bar(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let px = s.step * s.d.page.scale;
    let x0 = MARGIN_PX + 4.0;
    let y = s.height as f32 - MARGIN_PX - 4.0;
    cv.rect(
        x0 - 4.0,
        y - 20.0,
        px + 8.0 + 70.0,
        28.0,
        [255, 255, 255, 200],
    );
    cv.line(Vec2::new(x0, y), Vec2::new(x0 + px, y), INK, 2.0, None);
    for x in [x0, x0 + px] {
        cv.line(Vec2::new(x, y - 5.0), Vec2::new(x, y + 3.0), INK, 1.5, None);
    }
    cv.text(&format_length(s.step), x0, y - 8.0, 12.0, INK);
}

/// `v` with at most three decimals and its unit: `0.5 units`, `1 unit`.
fn format_length(v: f32) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s} {}", if v == 1.0 { "unit" } else { "units" })
}

#[cfg(test)]
mod tests {
    use super::format_length;

    #[test]
    fn lengths_read_as_written() {
        assert_eq!(format_length(1.0), "1 unit");
        assert_eq!(format_length(0.5), "0.5 units");
        assert_eq!(format_length(20.0), "20 units");
        assert_eq!(format_length(0.002), "0.002 units");
    }
}
