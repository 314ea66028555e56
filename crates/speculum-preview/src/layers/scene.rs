//! The scene's own things: objects, planar mirrors, water and sphere
//! mirrors, and (in [`Mode::Scene`](crate::Mode::Scene)) the scene mirrored
//! through each first-level mirror, or moved through each first-level
//! portal (by `X_BA`, entry A, exit B).
//!
//! ```text
//! mapped scene   the eye's window (the wedge through the mirror or entry), the objects
//!                and mirrors dashed and faint, the portals dashed in the portal colour
//! object         footprint filled at a third of its alpha, outlined 0.6 times darker
//! mirror         its segment (edge-on) or outline, a tick on the reflecting side of the
//!                page normal; facing the viewer: a dot in a circle, away: a cross; a rough
//!                one (roughness > 0) also a white zigzag along it, 1.5 + 6 roughness px
//!                either side, and "rough R" after its name (sample rays leave it along
//!                the mirror direction, the centre of its lobe)
//! sphere mirror  a circle, eight ticks on the reflecting side (out: convex, in: concave)
//! reflection     E -> P -> X in the virtual colour, P -> V dashed, dots at P and V
//! water          dashed outline (or segment), a tick towards index 1
//! ```

use speculum_scene::glam::Vec2;

use crate::canvas::Canvas;
use crate::curved::{SphereMirrorMark, WaterMark};
use crate::diagram::ObjectMark;
use crate::footprint::{Footprint, twice_area};
use crate::label::roughness_label;
use crate::palette::{
    MIRROR_LABEL, PORTAL, REFLECTION_POINT, ROUGH, VIRTUAL, WATER, WATER_LABEL, linear_u8,
    mirror_color, with_alpha,
};
use crate::sheet::Sheet;
use crate::text::Align;

/// The scene mirrored through each first-level mirror (moved through each
/// first-level portal), faintly, with the eye's window through that
/// mirror (entry).
pub(crate) fn mirrored_scenes(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let pg = |g: Vec2| s.pg(g);
    for ms in &s.d.mirrored {
        if let Some(w) = ms.window {
            let (l, r) = w.ends(s.far);
            cv.fill(&[pg(w.right), pg(w.left), pg(l), pg(r)], [0, 0, 0, 10]);
            for (a, b) in [(w.left, l), (w.right, r)] {
                cv.line(pg(w.apex), pg(a), [60, 60, 60, 150], 1.0, None);
                cv.line(pg(a), pg(b), [60, 60, 60, 110], 1.0, Some([6.0, 4.0]));
            }
        }
        for o in &ms.objects {
            draw_object(cv, o, pg, 60, 110, Some([4.0, 3.0]));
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
        for p in &ms.portals {
            let pts: Vec<Vec2> = p.iter().map(|g| pg(*g)).collect();
            cv.stroke(
                &pts,
                with_alpha(PORTAL, 130),
                2.0,
                Some([4.0, 3.0]),
                pts.len() > 2,
            );
        }
    }
}

/// The objects, large footprints (floors, walls) first, so that small
/// objects stay visible.
pub(crate) fn objects(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let mut order: Vec<&ObjectMark> = s.d.objects.iter().collect();
    order.sort_by(|a, b| footprint_area(&b.footprint).total_cmp(&footprint_area(&a.footprint)));
    for o in order {
        draw_object(cv, o, |g| s.pg(g), 90, 255, None);
    }
}

/// The planar mirrors with their reflecting side and names.
pub(crate) fn mirrors(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let pg = |g: Vec2| s.pg(g);
    let label_mirrors = s.d.mirrors.len() <= 78;
    for m in &s.d.mirrors {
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
        if m.roughness > 0.0 {
            let amplitude = 1.5 + 6.0 * m.roughness;
            let corners: Vec<Vec2> = match m.segment {
                Some([a, b]) => vec![pg(a), pg(b)],
                None => m.outline.iter().map(|g| pg(*g)).collect(),
            };
            let closed = m.segment.is_none();
            let edges = corners.len() - usize::from(!closed);
            for i in 0..edges {
                let (a, b) = (corners[i], corners[(i + 1) % corners.len()]);
                cv.zigzag(a, b, amplitude, ROUGH);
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
            cv.cross(center, 3.5 * std::f32::consts::FRAC_1_SQRT_2, col, 1.5);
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
            let label = if m.roughness > 0.0 {
                format!("{} rough {}", m.label, roughness_label(m.roughness))
            } else {
                m.label.clone()
            };
            cv.label(&label, at, 13.0, align, MIRROR_LABEL);
        }
    }
}

/// Water surfaces and sphere mirrors, then the reflections in the spheres.
pub(crate) fn curved_surfaces(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    for w in &s.d.water {
        draw_water(cv, w, |g| s.pg(g));
    }
    for sm in &s.d.sphere_mirrors {
        draw_sphere_mirror(cv, sm, s.pg(sm.center), sm.radius * s.d.page.scale);
    }
    for sm in &s.d.sphere_mirrors {
        for r in &sm.reflections {
            let (e, p, x, v) = (
                s.world(s.d.eye.position),
                s.world(r.reflection_point),
                s.world(r.point),
                s.world(r.virtual_vertex),
            );
            cv.stroke(&[e, p, x], with_alpha(VIRTUAL, 150), 1.0, None, false);
            cv.line(p, v, with_alpha(VIRTUAL, 150), 1.0, Some([3.0, 3.0]));
            cv.circle(p, 2.8, Some(with_alpha(REFLECTION_POINT, 255)), None);
            cv.circle(v, 3.2, None, Some((with_alpha(VIRTUAL, 255), 1.4, None)));
        }
    }
}

fn footprint_area(f: &Footprint) -> f32 {
    match f {
        Footprint::Polygon(p) => twice_area(p).abs() * 0.5,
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
fn draw_sphere_mirror(cv: &mut Canvas<'_>, sm: &SphereMirrorMark, c: Vec2, r: f32) {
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
        MIRROR_LABEL,
    );
}

/// A water surface: its outline (or segment) and a tick towards index 1.
fn draw_water(cv: &mut Canvas<'_>, w: &WaterMark, pg: impl Fn(Vec2) -> Vec2) {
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
            WATER_LABEL,
        );
    } else {
        // The normal along the view axis: the index-1 side faces the viewer
        // or away; the label says which.
        cv.label(
            &w.label,
            center + Vec2::new(0.0, 5.0),
            13.0,
            Align::Center,
            WATER_LABEL,
        );
    }
}
