//! Drawing a [`Diagram`] into a tiny-skia [`Pixmap`].
//!
//! Layers, bottom to top: background and grid; mirrored scenes
//! ([`Mode::Scene`]); pass wedges; objects; the eye's wedge; mirrors; parent
//! lines; pruned candidates; sample rays; virtual eyes; the eye; the scale
//! bar; the legend panel at the right.

use speculum_scene::RayStop;
use speculum_scene::glam::{Vec2, Vec3};
use tiny_skia::{
    Color, FillRule, LineCap, Paint, PathBuilder, Pixmap, Rect, Stroke, StrokeDash, Transform,
};

use crate::diagram::{Diagram, MARGIN_PX, ObjectMark, legend_width};
use crate::footprint::Footprint;
use crate::label::eye_label;
use crate::text::{Align, Text};
use crate::{DiagramError, Mode};

type Rgba = [u8; 4];

const BACKGROUND: Rgba = [250, 250, 246, 255];
const INK: Rgba = [30, 30, 30, 255];
const RAY: Rgba = [0, 118, 122, 235];
const PRUNED: Rgba = [150, 150, 150, 170];
/// Water surfaces.
const WATER: [u8; 3] = [30, 150, 190];
/// Reflection points P on sphere mirrors.
const REFLECTION_POINT: [u8; 3] = [20, 50, 110];
/// Virtual vertices V and the light paths to them.
const VIRTUAL: [u8; 3] = [200, 30, 140];

/// The colour of virtual eyes `depth` reflections deep (depth 0: the eye).
pub fn depth_color(depth: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 8] = [
        [214, 39, 40],
        [255, 127, 14],
        [44, 160, 44],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [23, 190, 207],
        [188, 189, 34],
    ];
    if depth == 0 {
        [0, 0, 0]
    } else {
        PALETTE[(depth - 1) % PALETTE.len()]
    }
}

/// The colour a mirror of linear reflectance `r` is drawn in: a mirror blue
/// scaled per channel, brighter for brighter mirrors.
///
/// ```text
/// c_i = round(255 * (0.1 + 0.75 * clamp(r_i, 0, 1) * base_i)),  base = (0.35, 0.65, 1.0)
/// ```
pub fn mirror_color(r: Vec3) -> [u8; 3] {
    let base = [0.35, 0.65, 1.0];
    let c = |i: usize| (255.0 * (0.1 + 0.75 * r[i].clamp(0.0, 1.0) * base[i])).round() as u8;
    [c(0), c(1), c(2)]
}

/// `round(clamp(c, 0, 1) * 255)`, as the scene format writes images.
fn linear_u8(c: Vec3) -> [u8; 3] {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    [q(c.x), q(c.y), q(c.z)]
}

fn with_alpha(c: [u8; 3], a: u8) -> Rgba {
    [c[0], c[1], c[2], a]
}

struct Canvas<'t> {
    pixmap: Pixmap,
    text: &'t Text<'static>,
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

    fn stroke(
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

    fn line(&mut self, a: Vec2, b: Vec2, rgba: Rgba, width: f32, dash: Option<[f32; 2]>) {
        self.stroke(&[a, b], rgba, width, dash, false);
    }

    fn fill(&mut self, points: &[Vec2], rgba: Rgba) {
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

    fn circle(
        &mut self,
        c: Vec2,
        r: f32,
        fill: Option<Rgba>,
        stroke: Option<(Rgba, f32, Option<[f32; 2]>)>,
    ) {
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

    fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, rgba: Rgba) {
        if let Some(r) = Rect::from_xywh(x, y, w, h) {
            self.pixmap
                .fill_rect(r, &Self::paint(rgba), Transform::identity(), None);
        }
    }

    /// Text with a pale box behind it, so it reads over lines.
    fn label(&mut self, s: &str, at: Vec2, size: f32, align: Align, rgba: Rgba) {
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
            [255, 255, 255, 190],
        );
        self.text
            .draw(&mut self.pixmap, s, at.x, at.y, size, align, rgba);
    }

    fn text(&mut self, s: &str, x: f32, y: f32, size: f32, rgba: Rgba) -> f32 {
        self.text
            .draw(&mut self.pixmap, s, x, y, size, Align::Left, rgba)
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

fn format_length(v: f32) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s} {}", if v == 1.0 { "unit" } else { "units" })
}

impl Diagram {
    /// Draws the diagram.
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
        cv.pixmap.fill(Color::from_rgba8(
            BACKGROUND[0],
            BACKGROUND[1],
            BACKGROUND[2],
            255,
        ));
        let pg = |g: Vec2| self.page.to_page(g);
        let world = |p: Vec3| self.page.to_page(self.axis().ground(p));
        let far = (width + height) as f32 * 4.0 / self.page.scale; // past every edge, world units

        // Grid at the scale bar's step.
        let step = nice_length(120.0 / self.page.scale);
        let area_w = width as f32 - legend_width(width);
        let lo = self.page.to_ground(Vec2::new(0.0, height as f32));
        let hi = self.page.to_ground(Vec2::new(area_w, 0.0));
        if (hi.x - lo.x) / step < 200.0 && (hi.y - lo.y) / step < 200.0 {
            let mut u = (lo.x / step).ceil() * step;
            while u <= hi.x {
                let x = pg(Vec2::new(u, 0.0)).x;
                cv.line(
                    Vec2::new(x, 0.0),
                    Vec2::new(x, height as f32),
                    [0, 0, 0, 14],
                    1.0,
                    None,
                );
                u += step;
            }
            let mut v = (lo.y / step).ceil() * step;
            while v <= hi.y {
                let y = pg(Vec2::new(0.0, v)).y;
                cv.line(
                    Vec2::new(0.0, y),
                    Vec2::new(area_w, y),
                    [0, 0, 0, 14],
                    1.0,
                    None,
                );
                v += step;
            }
        }

        // Mirrored scenes, faintly.
        for ms in &self.mirrored {
            if let Some(w) = ms.window {
                let (l, r) = w.ends(far);
                cv.fill(&[pg(w.right), pg(w.left), pg(l), pg(r)], [0, 0, 0, 10]);
                for (a, b) in [(w.left, l), (w.right, r)] {
                    cv.line(pg(w.apex), pg(a), [60, 60, 60, 150], 1.0, None);
                    cv.line(pg(a), pg(b), [60, 60, 60, 110], 1.0, Some([6.0, 4.0]));
                }
            }
            for o in &ms.objects {
                draw_object(&mut cv, o, pg, 60, 110, Some([4.0, 3.0]));
            }
            for m in &ms.mirrors {
                let pts: Vec<Vec2> = m.iter().map(|g| pg(*g)).collect();
                cv.stroke(
                    &pts,
                    [90, 120, 170, 120],
                    2.0,
                    Some([4.0, 3.0]),
                    pts.len() > 2,
                );
            }
        }

        // Pass wedges (fills first, then their edges); the scene mode shows
        // the mirrored scene instead.
        let eyes: &[crate::PassMark] = if self.options.mode == Mode::Scene {
            &[]
        } else {
            &self.passes
        };
        for p in eyes {
            if let Some(w) = p.wedge {
                let (l, r) = w.ends(far);
                cv.fill(
                    &[pg(w.right), pg(w.left), pg(l), pg(r)],
                    with_alpha(depth_color(p.depth()), 20),
                );
            }
        }
        for p in eyes {
            let c = depth_color(p.depth());
            if let Some(w) = p.wedge {
                let (l, r) = w.ends(far);
                for (a, b) in [(w.left, l), (w.right, r)] {
                    cv.line(pg(w.apex), pg(a), with_alpha(c, 110), 1.0, Some([4.0, 4.0]));
                    cv.line(pg(a), pg(b), with_alpha(c, 130), 1.0, None);
                }
            }
        }

        // Large footprints (floors, walls) first, so that small objects stay visible.
        let mut order: Vec<&ObjectMark> = self.objects.iter().collect();
        order.sort_by(|a, b| footprint_area(&b.footprint).total_cmp(&footprint_area(&a.footprint)));
        for o in order {
            draw_object(&mut cv, o, pg, 90, 255, None);
        }

        // The eye's view wedge.
        if let Some(w) = self.eye.wedge {
            let (l, r) = w.ends(self.eye.reach);
            cv.fill(&[pg(w.apex), pg(r), pg(l)], [0, 0, 0, 12]);
            cv.line(pg(w.apex), pg(l), [70, 70, 70, 200], 1.2, None);
            cv.line(pg(w.apex), pg(r), [70, 70, 70, 200], 1.2, None);
        }

        // Mirrors.
        let label_mirrors = self.mirrors.len() <= 78;
        for m in &self.mirrors {
            let col = with_alpha(mirror_color(m.reflectance), 255);
            let center = pg(m.center);
            match m.segment {
                Some([a, b]) => cv.line(pg(a), pg(b), col, 5.0, None),
                None => {
                    let pts: Vec<Vec2> = m.outline.iter().map(|g| pg(*g)).collect();
                    cv.fill(&pts, with_alpha(mirror_color(m.reflectance), 40));
                    cv.stroke(&pts, col, 3.5, None, true);
                }
            }
            // Page direction of the normal (v up the page is -y in pixels).
            let n_page = Vec2::new(m.normal.x, -m.normal.y);
            let tick_dir = if n_page.length() > 0.2 {
                n_page.normalize()
            } else {
                Vec2::ZERO
            };
            if tick_dir != Vec2::ZERO {
                cv.line(center, center + tick_dir * 11.0, col, 2.5, None);
            } else if m.facing_viewer > 0.0 {
                // Facing the viewer: a dot in a circle.
                cv.circle(center, 5.0, None, Some((col, 1.8, None)));
                cv.circle(center, 1.8, Some(col), None);
            } else {
                // Facing away: a cross in a circle.
                cv.circle(center, 5.0, None, Some((col, 1.8, None)));
                let d = 3.5 * std::f32::consts::FRAC_1_SQRT_2;
                cv.line(
                    center - Vec2::splat(d),
                    center + Vec2::splat(d),
                    col,
                    1.5,
                    None,
                );
                cv.line(
                    center + Vec2::new(-d, d),
                    center + Vec2::new(d, -d),
                    col,
                    1.5,
                    None,
                );
            }
            if label_mirrors {
                let at = if tick_dir != Vec2::ZERO {
                    center - tick_dir * 14.0 + Vec2::new(0.0, 5.0)
                } else {
                    center + Vec2::new(9.0, -7.0)
                };
                let align = if tick_dir.x > 0.3 {
                    Align::Right
                } else if tick_dir.x < -0.3 {
                    Align::Left
                } else {
                    Align::Center
                };
                cv.label(&m.label, at, 13.0, align, [20, 50, 110, 255]);
            }
        }

        // Water surfaces and sphere mirrors, then the reflections in the spheres.
        for w in &self.water {
            draw_water(&mut cv, w, pg);
        }
        for sm in &self.sphere_mirrors {
            draw_sphere_mirror(&mut cv, sm, pg(sm.center), sm.radius * self.page.scale);
        }
        for sm in &self.sphere_mirrors {
            for r in &sm.reflections {
                let (e, p, x, v) = (
                    world(self.eye.position),
                    world(r.reflection_point),
                    world(r.point),
                    world(r.virtual_vertex),
                );
                cv.stroke(&[e, p, x], with_alpha(VIRTUAL, 150), 1.0, None, false);
                cv.line(p, v, with_alpha(VIRTUAL, 150), 1.0, Some([3.0, 3.0]));
                cv.circle(p, 2.8, Some(with_alpha(REFLECTION_POINT, 255)), None);
                cv.circle(v, 3.2, None, Some((with_alpha(VIRTUAL, 255), 1.4, None)));
            }
        }

        // How each virtual eye relates to its parent.
        for p in &self.passes {
            let c = depth_color(p.depth());
            match self.options.mode {
                Mode::Plan => {
                    let pts = [world(p.parent_eye), world(p.mirror_center), pg(p.ground)];
                    cv.stroke(&pts, with_alpha(c, 170), 0.9, None, false);
                }
                Mode::Viewpoint => {
                    cv.line(
                        world(p.parent_eye),
                        pg(p.ground),
                        with_alpha(c, 200),
                        1.2,
                        Some([5.0, 4.0]),
                    );
                    cv.circle(world(p.foot), 2.5, Some(with_alpha(c, 220)), None);
                }
                Mode::Scene => {}
            }
        }

        if self.options.mode == Mode::Plan && self.pruned_facing.len() <= 2000 {
            for q in &self.pruned_facing {
                cv.circle(
                    world(q.eye),
                    3.5,
                    None,
                    Some((PRUNED, 1.0, Some([2.0, 2.0]))),
                );
            }
        }

        // Sample rays, and in the lecture's modes their unfolded form.
        for (ray, unfolded) in self.rays.iter().zip(&self.unfolded) {
            if self.options.mode != Mode::Plan && unfolded.len() >= 2 {
                let pts: Vec<Vec2> = unfolded.iter().map(|p| world(*p)).collect();
                cv.stroke(&pts, [0, 118, 122, 120], 1.0, Some([5.0, 4.0]), false);
                if self.options.mode == Mode::Viewpoint
                    && let Some(p) = self.passes.iter().find(|p| {
                        p.mirror_path.len() == 1 && p.mirror_path.first() == ray.mirror_path.first()
                    })
                {
                    cv.line(
                        pg(p.ground),
                        world(ray.points[1]),
                        [0, 118, 122, 120],
                        1.0,
                        Some([2.0, 3.0]),
                    );
                }
            }
            let pts: Vec<Vec2> = ray.points.iter().map(|p| world(*p)).collect();
            cv.stroke(&pts, RAY, 1.3, None, false);
            for p in &pts[1..pts.len().saturating_sub(1)] {
                cv.circle(*p, 2.2, Some(RAY), None);
            }
            if let Some(&end) = pts.last()
                && ray.stop != RayStop::Background
            {
                let d = 3.0;
                cv.line(end - Vec2::splat(d), end + Vec2::splat(d), RAY, 1.3, None);
                cv.line(
                    end + Vec2::new(-d, d),
                    end + Vec2::new(d, -d),
                    RAY,
                    1.3,
                    None,
                );
            }
        }

        // Virtual eyes and their labels.
        let label_all = eyes.len() <= 48;
        for p in eyes {
            let at = pg(p.ground);
            cv.circle(
                at,
                4.5,
                Some(with_alpha(depth_color(p.depth()), 255)),
                Some(([255, 255, 255, 255], 1.0, None)),
            );
        }
        for p in eyes {
            if label_all || p.depth() == 1 {
                let at = pg(p.ground) + Vec2::new(7.0, -6.0);
                let c = with_alpha(depth_color(p.depth()), 255);
                let w = cv.text.width(&p.label, 13.0);
                cv.label(&p.label, at, 13.0, Align::Left, c);
                cv.label(
                    &p.path_label,
                    at + Vec2::new(w + 1.0, 4.0),
                    9.5,
                    Align::Left,
                    c,
                );
            }
        }

        // The eye.
        let e = pg(self.eye.ground);
        if self.eye.forward != Vec2::ZERO {
            let f = Vec2::new(self.eye.forward.x, -self.eye.forward.y);
            let tip = e + f * 24.0;
            let side = f.perp() * 4.0;
            cv.line(e, tip, INK, 1.8, None);
            cv.fill(&[tip + f * 4.0, tip - side, tip + side], INK);
        }
        cv.circle(e, 5.5, Some(INK), Some(([255, 255, 255, 255], 1.2, None)));
        // The label goes opposite the view direction.
        let away = if self.eye.forward == Vec2::ZERO {
            Vec2::new(-0.7, -0.7)
        } else {
            -Vec2::new(self.eye.forward.x, -self.eye.forward.y)
        };
        let align = if away.x > 0.3 {
            Align::Left
        } else if away.x < -0.3 {
            Align::Right
        } else {
            Align::Center
        };
        cv.label("E", e + away * 13.0 + Vec2::new(0.0, 5.0), 14.0, align, INK);

        draw_scale_bar(&mut cv, self, step, height);
        draw_legend(&mut cv, self, width, height);
        Ok(cv.pixmap)
    }
}

fn footprint_area(f: &Footprint) -> f32 {
    match f {
        Footprint::Polygon(p) => crate::footprint::twice_area(p).abs() * 0.5,
        Footprint::Circle { radius, .. } => std::f32::consts::PI * radius * radius,
    }
}

fn draw_object(
    cv: &mut Canvas<'_>,
    o: &ObjectMark,
    pg: impl Fn(Vec2) -> Vec2,
    fill_a: u8,
    line_a: u8,
    dash: Option<[f32; 2]>,
) {
    let c = linear_u8(o.color);
    let dark = [
        (c[0] as f32 * 0.6) as u8,
        (c[1] as f32 * 0.6) as u8,
        (c[2] as f32 * 0.6) as u8,
    ];
    match &o.footprint {
        Footprint::Polygon(poly) => {
            let pts: Vec<Vec2> = poly.iter().map(|g| pg(*g)).collect();
            cv.fill(&pts, with_alpha(c, fill_a / 3));
            cv.stroke(&pts, with_alpha(dark, line_a), 1.5, dash, true);
        }
        Footprint::Circle { center, radius } => {
            let a = pg(*center);
            let r = (pg(*center + Vec2::new(*radius, 0.0)) - a).length();
            cv.circle(
                a,
                r,
                Some(with_alpha(c, fill_a)),
                Some((with_alpha(dark, line_a), 1.5, dash)),
            );
        }
    }
}

/// A sphere mirror: its circle (page centre `c`, page radius `r`), eight
/// ticks on the reflecting side (outside for convex, inside for concave)
/// and its label.
fn draw_sphere_mirror(cv: &mut Canvas<'_>, sm: &crate::SphereMirrorMark, c: Vec2, r: f32) {
    let col = with_alpha(mirror_color(sm.reflectance), 255);
    cv.circle(
        c,
        r,
        Some(with_alpha(mirror_color(sm.reflectance), 40)),
        Some((col, 3.5, None)),
    );
    let sign = if sm.concave { -1.0 } else { 1.0 };
    let tick = (r * 0.5).min(9.0);
    for k in 0..8 {
        let a = k as f32 * std::f32::consts::FRAC_PI_4;
        let dir = Vec2::new(a.cos(), a.sin());
        cv.line(c + dir * r, c + dir * (r + sign * tick), col, 2.0, None);
    }
    cv.label(
        &sm.label,
        c + Vec2::new(0.0, 5.0),
        13.0,
        Align::Center,
        [20, 50, 110, 255],
    );
}

/// A water surface: its outline (or segment) and a tick towards index 1.
fn draw_water(cv: &mut Canvas<'_>, w: &crate::WaterMark, pg: impl Fn(Vec2) -> Vec2) {
    let col = with_alpha(WATER, 255);
    match w.segment {
        Some([a, b]) => cv.line(pg(a), pg(b), col, 4.0, Some([8.0, 3.0])),
        None => {
            let pts: Vec<Vec2> = w.outline.iter().map(|g| pg(*g)).collect();
            cv.fill(&pts, with_alpha(WATER, 45));
            cv.stroke(&pts, col, 2.5, Some([8.0, 3.0]), true);
        }
    }
    let center = pg(w.center);
    let n_page = Vec2::new(w.normal.x, -w.normal.y);
    if n_page.length() > 0.2 {
        let t = n_page.normalize();
        cv.line(center, center + t * 11.0, col, 2.5, None);
        cv.label(
            &w.label,
            center - t * 14.0 + Vec2::new(0.0, 5.0),
            13.0,
            Align::Center,
            [10, 80, 110, 255],
        );
    } else {
        // The normal along the view axis: the index-1 side faces the viewer
        // or away; the label says which.
        cv.label(
            &w.label,
            center + Vec2::new(0.0, 5.0),
            13.0,
            Align::Center,
            [10, 80, 110, 255],
        );
    }
}

fn draw_scale_bar(cv: &mut Canvas<'_>, d: &Diagram, step: f32, height: u32) {
    let px = step * d.page.scale;
    let x0 = MARGIN_PX + 4.0;
    let y = height as f32 - MARGIN_PX - 4.0;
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
    cv.text(&format_length(step), x0, y - 8.0, 12.0, INK);
}

fn draw_legend(cv: &mut Canvas<'_>, d: &Diagram, width: u32, height: u32) {
    let lw = legend_width(width);
    if lw < 80.0 {
        return;
    }
    let x0 = width as f32 - lw;
    cv.rect(x0, 0.0, lw, height as f32, [242, 242, 236, 255]);
    cv.line(
        Vec2::new(x0 + 0.5, 0.0),
        Vec2::new(x0 + 0.5, height as f32),
        [190, 190, 180, 255],
        1.0,
        None,
    );
    let tx = x0 + 12.0;
    let sx = x0 + 20.0; // symbol centre
    let lx = x0 + 36.0; // text after a symbol
    let mut y = 24.0;
    let bottom = height as f32 - 8.0;
    let title = match d.options.mode {
        Mode::Plan => "Reflection plan",
        Mode::Viewpoint => "Reflection of the viewpoint",
        Mode::Scene => "Reflection of the scene",
    };
    cv.text(title, tx, y, 15.0, INK);
    y += 17.0;
    let source = std::path::Path::new(&d.source)
        .file_name()
        .map_or(d.source.clone(), |f| f.to_string_lossy().into_owned());
    cv.text(&source, tx, y, 11.0, [90, 90, 90, 255]);
    y += 14.0;
    cv.text(d.axis().describe(), tx, y, 11.0, [90, 90, 90, 255]);
    y += 22.0;

    let gray = [60, 60, 60, 255];
    let row = |cv: &mut Canvas<'_>, y: &mut f32, s: &str, size: f32| {
        if *y < bottom {
            cv.text(s, lx, *y, size, gray);
        }
        *y += size + 6.0;
    };

    cv.circle(Vec2::new(sx, y - 4.0), 5.0, Some(INK), None);
    row(cv, &mut y, "E  eye, view wedge", 12.0);
    let mut depths: Vec<(usize, usize)> = Vec::new();
    for p in &d.passes {
        match depths.iter_mut().find(|(dd, _)| *dd == p.depth()) {
            Some((_, n)) => *n += 1,
            None => depths.push((p.depth(), 1)),
        }
    }
    depths.sort_unstable();
    if d.options.mode == Mode::Scene {
        depths.clear();
        if y < bottom {
            let r = [
                Vec2::new(sx - 7.0, y - 10.0),
                Vec2::new(sx + 7.0, y - 10.0),
                Vec2::new(sx + 7.0, y + 1.0),
                Vec2::new(sx - 7.0, y + 1.0),
            ];
            cv.stroke(&r, [90, 90, 90, 200], 1.2, Some([3.0, 2.0]), true);
        }
        let names: Vec<&str> = d
            .mirrored
            .iter()
            .map(|m| d.mirrors[m.mirror].label.as_str())
            .collect();
        row(
            cv,
            &mut y,
            &format!("scene mirrored in {}", names.join(", ")),
            12.0,
        );
    }
    for (depth, n) in &depths {
        if y < bottom {
            cv.circle(
                Vec2::new(sx, y - 4.0),
                4.5,
                Some(with_alpha(depth_color(*depth), 255)),
                None,
            );
        }
        let s = format!(
            "{}  depth {depth}: {n} pass{}",
            eye_label(*depth),
            if *n == 1 { "" } else { "es" }
        );
        row(cv, &mut y, &s, 12.0);
    }
    if y < bottom {
        cv.line(
            Vec2::new(sx - 8.0, y - 4.0),
            Vec2::new(sx + 8.0, y - 4.0),
            with_alpha(mirror_color(Vec3::splat(0.9)), 255),
            5.0,
            None,
        );
        cv.line(
            Vec2::new(sx, y - 4.0),
            Vec2::new(sx, y - 13.0),
            with_alpha(mirror_color(Vec3::splat(0.9)), 255),
            2.5,
            None,
        );
    }
    row(cv, &mut y, "mirror, tick: front", 12.0);
    if !d.sphere_mirrors.is_empty() {
        let col = with_alpha(mirror_color(Vec3::splat(0.9)), 255);
        if y < bottom {
            cv.circle(Vec2::new(sx, y - 4.0), 5.5, None, Some((col, 2.5, None)));
        }
        row(cv, &mut y, "sphere mirror, ticks: front", 12.0);
        if y < bottom {
            cv.circle(
                Vec2::new(sx - 5.0, y - 4.0),
                2.8,
                Some(with_alpha(REFLECTION_POINT, 255)),
                None,
            );
            cv.circle(
                Vec2::new(sx + 5.0, y - 4.0),
                3.2,
                None,
                Some((with_alpha(VIRTUAL, 255), 1.4, None)),
            );
        }
        row(cv, &mut y, "P reflection point, V virtual", 12.0);
        if y < bottom {
            cv.line(
                Vec2::new(sx - 8.0, y - 4.0),
                Vec2::new(sx + 8.0, y - 4.0),
                with_alpha(VIRTUAL, 150),
                1.0,
                None,
            );
        }
        row(cv, &mut y, "path E-P-X, dashed P-V", 12.0);
    }
    if !d.water.is_empty() {
        if y < bottom {
            cv.line(
                Vec2::new(sx - 8.0, y - 4.0),
                Vec2::new(sx + 8.0, y - 4.0),
                with_alpha(WATER, 255),
                4.0,
                Some([8.0, 3.0]),
            );
        }
        row(cv, &mut y, "water, tick: index 1 side", 12.0);
    }
    if !d.rays.is_empty() {
        if y < bottom {
            cv.line(
                Vec2::new(sx - 8.0, y - 4.0),
                Vec2::new(sx + 8.0, y - 4.0),
                RAY,
                1.5,
                None,
            );
        }
        row(cv, &mut y, &format!("sample rays ({})", d.rays.len()), 12.0);
        if d.options.mode != Mode::Plan {
            if y < bottom {
                cv.line(
                    Vec2::new(sx - 8.0, y - 4.0),
                    Vec2::new(sx + 8.0, y - 4.0),
                    [0, 118, 122, 120],
                    1.0,
                    Some([5.0, 4.0]),
                );
            }
            row(cv, &mut y, "ray unfolded", 12.0);
        }
    }
    if d.options.mode == Mode::Plan {
        if y < bottom {
            cv.circle(
                Vec2::new(sx, y - 4.0),
                3.5,
                None,
                Some((PRUNED, 1.0, Some([2.0, 2.0]))),
            );
        }
        row(
            cv,
            &mut y,
            &format!("pruned, faces eye ({})", d.pruned_facing.len()),
            12.0,
        );
    }
    y += 6.0;
    let shown = d.passes.len();
    let depth_note = match d.options.depth {
        Some(n) if d.options.mode == Mode::Plan => format!(", depth <= {n}"),
        _ => String::new(),
    };
    if y < bottom {
        cv.text(
            &format!("passes drawn: {shown} of {}{depth_note}", d.plan_passes),
            tx,
            y,
            12.0,
            INK,
        );
    }
    y += 18.0;
    let p = d.pruned;
    if y < bottom {
        cv.text(
            &format!("pruned by the plan: {}", p.total()),
            tx,
            y,
            12.0,
            INK,
        );
    }
    y += 18.0;
    for (name, n) in [
        ("back-facing", p.back_facing),
        ("outside parent", p.outside_parent),
        ("too small", p.too_small),
        ("too dim", p.too_dim),
        ("over budget", p.budget),
    ] {
        if y < bottom {
            cv.text(&format!("{name}: {n}"), tx + 10.0, y, 11.5, gray);
        }
        y += 16.0;
    }
    y += 8.0;
    if !d.mirrors.is_empty() && y < bottom {
        cv.text("mirrors (reflectance)", tx, y, 12.0, INK);
        y += 18.0;
        for (i, m) in d.mirrors.iter().enumerate() {
            if y + 16.0 >= bottom && i + 1 < d.mirrors.len() {
                cv.text(
                    &format!("... {} more", d.mirrors.len() - i),
                    tx + 10.0,
                    y,
                    11.5,
                    gray,
                );
                break;
            }
            cv.rect(
                tx + 4.0,
                y - 9.0,
                10.0,
                10.0,
                with_alpha(mirror_color(m.reflectance), 255),
            );
            let r = m.reflectance;
            cv.text(
                &format!("{}  {:.2} {:.2} {:.2}", m.label, r.x, r.y, r.z),
                tx + 20.0,
                y,
                11.5,
                gray,
            );
            y += 16.0;
        }
    }
}
