//! The plan's passes: the wedge each virtual eye sees through its mirror
//! (or its portal's exit), the line from each virtual eye to its parent,
//! the pruned candidates and the virtual eyes themselves.
//!
//! ```text
//! wedge      filled at alpha 20 in the depth colour, then its edges: dashed from
//!            the virtual eye to the mirror (the exit), solid beyond (all fills
//!            before any edge)
//! parent     Mode::Plan: parent eye -> mirror centre -> eye; Mode::Viewpoint: parent
//!            eye -> eye dashed, a dot at the foot on the mirror's plane
//!            after a portal, both modes: parent eye -> entry centre, dotted jump to the
//!            exit centre, -> eye (dashed in Mode::Viewpoint), dots at both centres
//! pruned     Mode::Plan, at most 2000: a dashed grey circle at each candidate's eye
//! eyes       a dot in the depth colour, a diamond after a portal; labels (E'', and
//!            the path AB, A[blue]) for all when at most 48 are drawn, else for
//!            depth 1 only
//! ```

use speculum_scene::glam::Vec2;

use crate::canvas::Canvas;
use crate::options::Mode;
use crate::palette::{PRUNED, WHITE, depth_color, with_alpha};
use crate::sheet::Sheet;
use crate::text::Align;

/// The wedges of the virtual eyes: fills first, then their edges.
pub(crate) fn wedges(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let pg = |g: Vec2| s.pg(g);
    let eyes = s.eyes();
    for p in eyes {
        if let Some(w) = p.wedge {
            let (l, r) = w.ends(s.far);
            cv.fill(
                &[pg(w.right), pg(w.left), pg(l), pg(r)],
                with_alpha(depth_color(p.depth()), 20),
            );
        }
    }
    for p in eyes {
        let c = depth_color(p.depth());
        if let Some(w) = p.wedge {
            let (l, r) = w.ends(s.far);
            for (a, b) in [(w.left, l), (w.right, r)] {
                cv.line(pg(w.apex), pg(a), with_alpha(c, 110), 1.0, Some([4.0, 4.0]));
                cv.line(pg(a), pg(b), with_alpha(c, 130), 1.0, None);
            }
        }
    }
}

/// How each virtual eye relates to its parent.
pub(crate) fn parent_lines(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    for p in &s.d.passes {
        let c = depth_color(p.depth());
        if let Some(exit) = p.exit_center {
            // Through a portal: to the entry, the jump, from the exit on.
            let dash = match s.d.options.mode {
                Mode::Plan => None,
                Mode::Viewpoint => Some([5.0, 4.0]),
                Mode::Scene => continue,
            };
            let (entry, exit) = (s.world(p.surface_center), s.world(exit));
            cv.line(s.world(p.parent_eye), entry, with_alpha(c, 170), 0.9, dash);
            cv.line(entry, exit, with_alpha(c, 150), 0.9, Some([1.5, 3.0]));
            cv.line(exit, s.pg(p.ground), with_alpha(c, 170), 0.9, dash);
            for at in [entry, exit] {
                cv.circle(at, 2.5, Some(with_alpha(c, 220)), None);
            }
            continue;
        }
        match s.d.options.mode {
            Mode::Plan => {
                let pts = [
                    s.world(p.parent_eye),
                    s.world(p.surface_center),
                    s.pg(p.ground),
                ];
                cv.stroke(&pts, with_alpha(c, 170), 0.9, None, false);
            }
            Mode::Viewpoint => {
                cv.line(
                    s.world(p.parent_eye),
                    s.pg(p.ground),
                    with_alpha(c, 200),
                    1.2,
                    Some([5.0, 4.0]),
                );
                if let Some(foot) = p.foot {
                    cv.circle(s.world(foot), 2.5, Some(with_alpha(c, 220)), None);
                }
            }
            Mode::Scene => {}
        }
    }
}

/// The candidates the planner pruned whose mirror faces their eye.
pub(crate) fn pruned(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    if s.d.options.mode != Mode::Plan || s.d.pruned_facing.len() > 2000 {
        return;
    }
    for q in &s.d.pruned_facing {
        cv.circle(
            s.world(q.eye),
            3.5,
            None,
            Some((PRUNED, 1.0, Some([2.0, 2.0]))),
        );
    }
}

/// The virtual eyes, then their labels.
pub(crate) fn virtual_eyes(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let eyes = s.eyes();
    let label_all = eyes.len() <= 48;
    for p in eyes {
        let at = s.pg(p.ground);
        let c = with_alpha(depth_color(p.depth()), 255);
        if p.through_portal() {
            let r = 6.0;
            let diamond = [
                at + Vec2::new(0.0, -r),
                at + Vec2::new(r, 0.0),
                at + Vec2::new(0.0, r),
                at + Vec2::new(-r, 0.0),
            ];
            cv.fill(&diamond, c);
            cv.stroke(&diamond, WHITE, 1.0, None, true);
        } else {
            cv.circle(at, 4.5, Some(c), Some((WHITE, 1.0, None)));
        }
    }
    for p in eyes {
        if label_all || p.depth() == 1 {
            let at = s.pg(p.ground) + Vec2::new(7.0, -6.0);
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
}
