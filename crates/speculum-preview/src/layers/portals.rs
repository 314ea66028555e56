//! The portals: each entry linked to its exit, the footprints, the front
//! ticks and the ids.
//!
//! ```text
//! link       a dashed line from the portal's centre to its exit's, an arrowhead 10 px
//!            short of the exit's centre (a pair leading to each other: both ends)
//! portal     its segment (edge-on) 5 px wide, or its outline, in the portal colour with
//!            a white line along the middle (mirrors have none); a tick on the front
//!            side of the page normal, or facing the viewer a dot in a circle, away a
//!            cross in a circle, as a mirror's
//! label      the id in brackets, [blue], on the side opposite the tick
//! ```

use speculum_scene::glam::Vec2;

use crate::canvas::Canvas;
use crate::palette::{PORTAL, PORTAL_LABEL, WHITE, with_alpha};
use crate::sheet::Sheet;
use crate::text::Align;

/// Every portal with its link to its exit.
pub(crate) fn portals(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let pg = |g: Vec2| s.pg(g);
    let col = with_alpha(PORTAL, 255);
    for p in &s.d.portals {
        let (a, b) = (pg(p.center), pg(p.exit_center));
        let along = b - a;
        if along.length() < 24.0 {
            continue;
        }
        let dir = along.normalize();
        let tip = b - dir * 10.0;
        cv.line(a, tip, with_alpha(PORTAL, 170), 1.2, Some([6.0, 4.0]));
        let side = dir.perp() * 4.0;
        cv.fill(&[tip, tip - dir * 9.0 + side, tip - dir * 9.0 - side], col);
    }
    let label_portals = s.d.portals.len() <= 78;
    for p in &s.d.portals {
        let center = pg(p.center);
        match p.segment {
            Some([a, b]) => {
                cv.line(pg(a), pg(b), col, 5.0, None);
                cv.line(pg(a), pg(b), WHITE, 1.2, None);
            }
            None => {
                let pts: Vec<Vec2> = p.outline.iter().map(|g| pg(*g)).collect();
                cv.fill(&pts, with_alpha(PORTAL, 40));
                cv.stroke(&pts, col, 3.5, None, true);
                cv.stroke(&pts, WHITE, 1.0, None, true);
            }
        }
        // Page direction of the normal (v up the page is -y in pixels).
        let n_page = Vec2::new(p.normal.x, -p.normal.y);
        let tick_dir = if n_page.length() > 0.2 {
            n_page.normalize()
        } else {
            Vec2::ZERO
        };
        if tick_dir != Vec2::ZERO {
            cv.line(center, center + tick_dir * 11.0, col, 2.5, None);
        } else if p.facing_viewer > 0.0 {
            cv.circle(center, 5.0, None, Some((col, 1.8, None)));
            cv.circle(center, 1.8, Some(col), None);
        } else {
            cv.circle(center, 5.0, None, Some((col, 1.8, None)));
            cv.cross(center, 3.5 * std::f32::consts::FRAC_1_SQRT_2, col, 1.5);
        }
        if label_portals {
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
            cv.label(&p.label, at, 13.0, align, PORTAL_LABEL);
        }
    }
}
