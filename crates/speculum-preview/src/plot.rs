//! Line plots for the docs (for example the paraxial refraction error
//! against the exact solution), drawn with the diagrams' font and colours.
//!
//! ```text
//! page: margin, then a plot area; data (x, y) maps linearly onto it, y up
//! axes at x_range.0 and y_range.0, grid lines at every tick
//! ```

use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

use crate::DiagramError;
use crate::options::{MAX_SIZE, MIN_SIZE};
use crate::text::{Align, Text};

/// One curve of a [`LinePlot`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Straight RGBA.
    pub rgba: [u8; 4],
    /// Points in data units, in drawing order.
    pub points: Vec<(f32, f32)>,
}

/// A plot of curves against linear axes.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// The x axis: label, range and tick spacing.
    pub x_axis: (String, (f32, f32), f32),
    /// The y axis: label, range and tick spacing.
    pub y_axis: (String, (f32, f32), f32),
    /// The curves.
    pub series: Vec<Series>,
}

impl LinePlot {
    /// Draws the plot on a `width x height` page.
    ///
    /// # Errors
    ///
    /// [`DiagramError::Size`] for a page outside `MIN_SIZE..=MAX_SIZE`,
    /// [`DiagramError::PlotAxis`] for an empty or non-finite axis range or tick.
    ///
    /// ```
    /// use speculum_preview::{LinePlot, Series};
    /// let plot = LinePlot {
    ///     title: "y = x".into(),
    ///     x_axis: ("x".into(), (0.0, 1.0), 0.5),
    ///     y_axis: ("y".into(), (0.0, 1.0), 0.5),
    ///     series: vec![Series { label: "x".into(), rgba: [200, 0, 0, 255], points: vec![(0.0, 0.0), (1.0, 1.0)] }],
    /// };
    /// let page = plot.draw(320, 240).unwrap();
    /// assert_eq!((page.width(), page.height()), (320, 240));
    /// ```
    pub fn draw(&self, width: u32, height: u32) -> Result<Pixmap, DiagramError> {
        for s in [width, height] {
            if !(MIN_SIZE..=MAX_SIZE).contains(&s) {
                return Err(DiagramError::Size { width, height });
            }
        }
        let ((x0, x1), xt) = (self.x_axis.1, self.x_axis.2);
        let ((y0, y1), yt) = (self.y_axis.1, self.y_axis.2);
        let ok = |a: f32, b: f32, t: f32| {
            a.is_finite() && b.is_finite() && b > a && t.is_finite() && t > 0.0
        };
        if !ok(x0, x1, xt) || !ok(y0, y1, yt) || (x1 - x0) / xt > 100.0 || (y1 - y0) / yt > 100.0 {
            return Err(DiagramError::PlotAxis);
        }
        let text = Text::new()?;
        let mut page = Pixmap::new(width, height).ok_or(DiagramError::Size { width, height })?;
        page.fill(Color::WHITE);
        let (w, h) = (width as f32, height as f32);
        let (left, right, top, bottom) = (64.0, w - 16.0, 40.0, h - 48.0);
        let px = |x: f32| left + (x - x0) / (x1 - x0) * (right - left);
        let py = |y: f32| bottom - (y - y0) / (y1 - y0) * (bottom - top);
        let line = |page: &mut Pixmap, pts: &[(f32, f32)], rgba: [u8; 4], width: f32| {
            let mut pb = PathBuilder::new();
            for (i, (x, y)) in pts.iter().enumerate() {
                if i == 0 {
                    pb.move_to(*x, *y);
                } else {
                    pb.line_to(*x, *y);
                }
            }
            if let Some(path) = pb.finish() {
                let mut paint = Paint::default();
                paint.set_color_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]);
                paint.anti_alias = true;
                let stroke = Stroke {
                    width,
                    ..Stroke::default()
                };
                page.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
            }
        };
        let grey = [210, 210, 210, 255];
        let ink = [40, 40, 40, 255];
        for x in ticks(x0, x1, xt) {
            line(&mut page, &[(px(x), top), (px(x), bottom)], grey, 1.0);
            text.draw(
                &mut page,
                &tick_label(x, xt),
                px(x),
                bottom + 18.0,
                12.0,
                Align::Center,
                ink,
            );
        }
        for y in ticks(y0, y1, yt) {
            line(&mut page, &[(left, py(y)), (right, py(y))], grey, 1.0);
            text.draw(
                &mut page,
                &tick_label(y, yt),
                left - 6.0,
                py(y) + 4.0,
                12.0,
                Align::Right,
                ink,
            );
        }
        line(
            &mut page,
            &[(left, top), (left, bottom), (right, bottom)],
            ink,
            1.5,
        );
        text.draw(
            &mut page,
            &self.x_axis.0,
            0.5 * (left + right),
            h - 10.0,
            13.0,
            Align::Center,
            ink,
        );
        text.draw(
            &mut page,
            &self.y_axis.0,
            8.0,
            top - 12.0,
            13.0,
            Align::Left,
            ink,
        );
        text.draw(
            &mut page,
            &self.title,
            0.5 * (left + right),
            20.0,
            15.0,
            Align::Center,
            ink,
        );
        let mut clip_mask =
            tiny_skia::Mask::new(width, height).ok_or(DiagramError::Size { width, height })?;
        if let Some(r) = Rect::from_ltrb(left, top, right, bottom) {
            clip_mask.fill_path(
                &PathBuilder::from_rect(r),
                FillRule::Winding,
                false,
                Transform::identity(),
            );
        }
        for (i, s) in self.series.iter().enumerate() {
            let pts: Vec<(f32, f32)> = s
                .points
                .iter()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| (px(*x), py(y.clamp(y0 - (y1 - y0), y1 + (y1 - y0)))))
                .collect();
            let mut layer =
                Pixmap::new(width, height).ok_or(DiagramError::Size { width, height })?;
            line(&mut layer, &pts, s.rgba, 2.0);
            page.draw_pixmap(
                0,
                0,
                layer.as_ref(),
                &tiny_skia::PixmapPaint::default(),
                Transform::identity(),
                Some(&clip_mask),
            );
            let ly = top + 18.0 + 18.0 * i as f32;
            line(
                &mut page,
                &[(left + 14.0, ly - 4.0), (left + 40.0, ly - 4.0)],
                s.rgba,
                2.0,
            );
            text.draw(&mut page, &s.label, left + 46.0, ly, 12.0, Align::Left, ink);
        }
        Ok(page)
    }
}

/// The ticks from `start` to `end` every `step`, each computed from its
/// index (not by adding steps up, which drifts in `f32`).
fn ticks(start: f32, end: f32, step: f32) -> impl Iterator<Item = f32> {
    let n = ((end - start) / step + 1e-3).floor().max(0.0) as u32;
    (0..=n).map(move |i| start + i as f32 * step)
}

/// A tick's label with as many decimals as its `step` has (at most 6):
/// `1.3` for a step of 0.1, `2` for a step of 2, `0.25` for 0.25.
fn tick_label(value: f32, step: f32) -> String {
    let decimals = (0..6)
        .find(|&d| {
            let scaled = f64::from(step) * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-3 * scaled.max(1.0)
        })
        .unwrap_or(6) as usize;
    format!("{value:.decimals$}")
}

#[cfg(test)]
mod tick_tests {
    use super::{tick_label, ticks};

    #[test]
    fn ticks_do_not_drift_and_labels_keep_the_steps_decimals() {
        let ys: Vec<String> = ticks(0.8, 2.6, 0.1).map(|y| tick_label(y, 0.1)).collect();
        assert_eq!(ys.len(), 19);
        assert_eq!((ys[1].as_str(), ys[18].as_str()), ("0.9", "2.6"));
        let xs: Vec<String> = ticks(0.0, 12.0, 2.0).map(|x| tick_label(x, 2.0)).collect();
        assert_eq!(xs, ["0", "2", "4", "6", "8", "10", "12"]);
        assert_eq!(tick_label(0.75, 0.25), "0.75");
    }
}
