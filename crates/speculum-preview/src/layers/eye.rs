//! The camera's eye: its view wedge (under the mirrors) and the eye itself
//! (on top of everything but the scale bar and the legend).
//!
//! ```text
//! wedge   filled faintly, edges from the eye `reach` long
//! eye     a black dot; an arrow 24 px along the projected view direction; the label
//!         "E" on the side opposite the view direction (up-left when looking along
//!         the view axis)
//! ```

use speculum_scene::glam::Vec2;

use crate::canvas::Canvas;
use crate::palette::{INK, WHITE};
use crate::sheet::Sheet;
use crate::text::Align;

/// The eye's view wedge.
pub(crate) fn wedge(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let eye = &s.d.eye;
    if let Some(w) = eye.wedge {
        let (l, r) = w.ends(eye.reach);
        let (apex, l, r) = (s.pg(w.apex), s.pg(l), s.pg(r));
        cv.fill(&[apex, r, l], [0, 0, 0, 12]);
        cv.line(apex, l, [70, 70, 70, 200], 1.2, None);
        cv.line(apex, r, [70, 70, 70, 200], 1.2, None);
    }
}

/// The eye, its view direction and its label.
pub(crate) fn eye(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let eye = &s.d.eye;
    let e = s.pg(eye.ground);
    if eye.forward != Vec2::ZERO {
        let f = Vec2::new(eye.forward.x, -eye.forward.y);
        let tip = e + f * 24.0;
        let side = f.perp() * 4.0;
        cv.line(e, tip, INK, 1.8, None);
        cv.fill(&[tip + f * 4.0, tip - side, tip + side], INK);
    }
    cv.circle(e, 5.5, Some(INK), Some((WHITE, 1.2, None)));
    // The label goes opposite the view direction.
    let away = if eye.forward == Vec2::ZERO {
        Vec2::new(-0.7, -0.7)
    } else {
        -Vec2::new(eye.forward.x, -eye.forward.y)
    };
    let align = if away.x > 0.3 {
        Align::Left
    } else if away.x < -0.3 {
        Align::Right
    } else {
        Align::Center
    };
    cv.label("E", e + away * 13.0 + Vec2::new(0.0, 5.0), 14.0, align, INK);
}
