//! [`Canvas`]: the drawing primitives every layer uses, over a tiny-skia
//! [`Pixmap`].
//!
//! ```text
//! coordinates  page pixels, origin top-left, y down
//! paint        anti-aliased, straight-alpha Rgba (see palette)
//! stroke       round caps; dashed strokes ([on, off] pixels) have butt caps
//! degenerate   a non-finite point, a path of fewer than two points (three for a
//!              fill), a circle of non-positive radius: nothing is drawn
//! ```

use speculum_scene::glam::Vec2;
use tiny_skia::{
    Color, FillRule, LineCap, Paint, PathBuilder, Pixmap, Rect, Stroke, StrokeDash, Transform,
};

use crate::palette::{LABEL_BOX, Rgba};
use crate::text::{Align, Text};

/// A circle's outline: its colour, width and optional dash.
pub(crate) type Outline = (Rgba, f32, Option<[f32; 2]>);

/// A pixmap with the diagram's font.
pub(crate) struct Canvas<'t> {
    pub(crate) pixmap: Pixmap,
    pub(crate) text: &'t Text<'static>,
}

impl Canvas<'_> {
    fn paint(rgba: Rgba) -> Paint<'static> {
        let mut p = Paint::default();
        p.set_color(Color::from_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]));
        p.anti_alias = true;
        p
    }

    fn path(points: &[Vec2], close: bool) -> Option<tiny_skia::Path> {
        let (first, rest) = points.split_first()?;
        if !points.iter().all(|p| p.is_finite()) {
            return None;
        }
        let mut pb = PathBuilder::new();
        pb.move_to(first.x, first.y);
        for p in rest {
            pb.line_to(p.x, p.y);
        }
        if close {
            pb.close();
        }
        pb.finish()
    }

    /// Fills the whole pixmap.
    pub(crate) fn clear(&mut self, rgba: Rgba) {
        self.pixmap
            .fill(Color::from_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]));
    }

    /// A polyline (closed when `close`).
    pub(crate) fn stroke(
        &mut self,
        points: &[Vec2],
        rgba: Rgba,
        width: f32,
        dash: Option<[f32; 2]>,
        close: bool,
    ) {
        let Some(path) = Self::path(points, close) else {
            return;
        };
        let mut stroke = Stroke {
            width,
            line_cap: LineCap::Round,
            ..Stroke::default()
        };
        if let Some([on, off]) = dash {
            stroke.dash = StrokeDash::new(vec![on, off], 0.0);
            stroke.line_cap = LineCap::Butt;
        }
        self.pixmap.stroke_path(
            &path,
            &Self::paint(rgba),
            &stroke,
            Transform::identity(),
            None,
        );
    }

    /// A zigzag along `a -> b`, 1.2 px wide: a point every 5 px along it,
    /// `amplitude` px to alternate sides, the ends on the segment (a rough
    /// mirror's mark).
    pub(crate) fn zigzag(&mut self, a: Vec2, b: Vec2, amplitude: f32, rgba: Rgba) {
        let n = ((a.distance(b) / 5.0).round() as usize).max(1);
        let across = (b - a).perp().normalize_or_zero() * amplitude;
        let points: Vec<Vec2> = (0..=n)
            .map(|i| {
                let side = if i == 0 || i == n {
                    0.0
                } else if i % 2 == 0 {
                    -1.0
                } else {
                    1.0
                };
                a.lerp(b, i as f32 / n as f32) + across * side
            })
            .collect();
        self.stroke(&points, rgba, 1.2, None, false);
    }

    /// A segment.
    pub(crate) fn line(
        &mut self,
        a: Vec2,
        b: Vec2,
        rgba: Rgba,
        width: f32,
        dash: Option<[f32; 2]>,
    ) {
        self.stroke(&[a, b], rgba, width, dash, false);
    }

    /// A filled polygon (non-zero winding).
    pub(crate) fn fill(&mut self, points: &[Vec2], rgba: Rgba) {
        if points.len() < 3 {
            return;
        }
        let Some(path) = Self::path(points, true) else {
            return;
        };
        self.pixmap.fill_path(
            &path,
            &Self::paint(rgba),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }

    /// A circle, filled and/or outlined.
    pub(crate) fn circle(&mut self, c: Vec2, r: f32, fill: Option<Rgba>, stroke: Option<Outline>) {
        if !c.is_finite() || r.is_nan() || r <= 0.0 {
            return;
        }
        let Some(path) = PathBuilder::from_circle(c.x, c.y, r) else {
            return;
        };
        if let Some(f) = fill {
            self.pixmap.fill_path(
                &path,
                &Self::paint(f),
                FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
        if let Some((rgba, width, dash)) = stroke {
            let mut s = Stroke {
                width,
                ..Stroke::default()
            };
            if let Some([on, off]) = dash {
                s.dash = StrokeDash::new(vec![on, off], 0.0);
            }
            self.pixmap
                .stroke_path(&path, &Self::paint(rgba), &s, Transform::identity(), None);
        }
    }

    /// An axis-aligned filled rectangle.
    pub(crate) fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, rgba: Rgba) {
        if let Some(r) = Rect::from_xywh(x, y, w, h) {
            self.pixmap
                .fill_rect(r, &Self::paint(rgba), Transform::identity(), None);
        }
    }

    /// A cross of two diagonals, `d` from the centre along each axis.
    pub(crate) fn cross(&mut self, c: Vec2, d: f32, rgba: Rgba, width: f32) {
        self.line(c - Vec2::splat(d), c + Vec2::splat(d), rgba, width, None);
        self.line(
            c + Vec2::new(-d, d),
            c + Vec2::new(d, -d),
            rgba,
            width,
            None,
        );
    }

    /// Text with a pale box behind it, so it reads over lines.
    pub(crate) fn label(&mut self, s: &str, at: Vec2, size: f32, align: Align, rgba: Rgba) {
        if !at.is_finite() {
            return;
        }
        let w = self.text.width(s, size);
        let x0 = match align {
            Align::Left => at.x,
            Align::Center => at.x - w * 0.5,
            Align::Right => at.x - w,
        };
        let asc = self.text.ascent(size);
        self.rect(
            x0.round() - 2.0,
            (at.y - asc).round() - 1.0,
            w + 4.0,
            asc + size * 0.3 + 2.0,
            LABEL_BOX,
        );
        self.text
            .draw(&mut self.pixmap, s, at.x, at.y, size, align, rgba);
    }

    /// Left-aligned text at baseline `y`; returns its advance.
    pub(crate) fn text(&mut self, s: &str, x: f32, y: f32, size: f32, rgba: Rgba) -> f32 {
        self.text
            .draw(&mut self.pixmap, s, x, y, size, Align::Left, rgba)
    }
}
