//! Sample rays, and in the lecture's modes their unfolded form.
//!
//! ```text
//! ray        the polyline eye -> bounces -> end, a dot at each bounce (planar and
//!            sphere mirrors, water, portals), a cross at the end unless it escaped
//! jump       after a portal the ray goes on from the exit: the segment ends on the
//!            entry, the next starts on the exit (a ring there), a faint dotted link
//!            between them; after a magnifying mirror a short dotted jump
//! unfolded   Mode::Viewpoint and Mode::Scene, rays whose first bounce is a planar
//!            mirror or a portal: the part after it mapped back through it (reflected,
//!            or moved by X_BA), dashed (SampleRay::unfolded); Mode::Viewpoint also
//!            joins the first-level virtual eye to where the ray leaves that surface
//!            (the first hit; on the exit for a portal)
//! ```

use speculum::plan::Surface;
use speculum_scene::glam::Vec2;
use speculum_scene::{RayStop, SurfaceId};

use crate::canvas::Canvas;
use crate::options::Mode;
use crate::palette::{RAY, RAY_FAINT};
use crate::sheet::Sheet;

/// Every sample ray.
pub(crate) fn sample_rays(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let mode = s.d.options.mode;
    for (ray, unfolded) in s.d.rays.iter().zip(&s.d.unfolded) {
        if mode != Mode::Plan && unfolded.len() >= 2 {
            let pts: Vec<Vec2> = unfolded.iter().map(|p| s.world(*p)).collect();
            cv.stroke(&pts, RAY_FAINT, 1.0, Some([5.0, 4.0]), false);
            let first = ray.path().first().copied();
            if mode == Mode::Viewpoint
                && let Some(p) =
                    s.d.passes
                        .iter()
                        .find(|p| p.depth() == 1 && p.surface() == first)
            {
                // The virtual eye sees along the ray where it leaves the
                // surface: from the mirror's hit, from the exit's point.
                let leaves = match first {
                    Some(Surface::Portal(_)) => ray.origins[0],
                    _ => ray.points[1],
                };
                cv.line(
                    s.pg(p.ground),
                    s.world(leaves),
                    RAY_FAINT,
                    1.0,
                    Some([2.0, 3.0]),
                );
            }
        }
        let pts: Vec<Vec2> = ray.points.iter().map(|p| s.world(*p)).collect();
        if ray
            .origins
            .iter()
            .zip(&ray.points[1..])
            .all(|(o, p)| o == p)
        {
            cv.stroke(&pts, RAY, 1.3, None, false);
        } else {
            // After a magnifying mirror the ray goes on from its hit moved
            // along the normal: each segment from where it starts, and the
            // jump dotted.
            for (k, end) in pts.iter().enumerate().skip(1) {
                let start = match k {
                    1 => pts[0],
                    _ => s.world(ray.origins[k - 2]),
                };
                if k >= 2 && start != pts[k - 1] {
                    if matches!(ray.surfaces[k - 2], SurfaceId::Portal(_)) {
                        cv.line(pts[k - 1], start, RAY_FAINT, 0.8, Some([1.5, 3.5]));
                        cv.circle(start, 2.6, None, Some((RAY, 1.2, None)));
                    } else {
                        cv.line(pts[k - 1], start, RAY, 1.0, Some([2.0, 2.0]));
                    }
                }
                cv.stroke(&[start, *end], RAY, 1.3, None, false);
            }
        }
        let bounces = pts.get(1..pts.len().saturating_sub(1)).unwrap_or(&[]);
        for p in bounces {
            cv.circle(*p, 2.2, Some(RAY), None);
        }
        if let Some(&end) = pts.last()
            && ray.stop != RayStop::Background
        {
            cv.cross(end, 3.0, RAY, 1.3);
        }
    }
}
