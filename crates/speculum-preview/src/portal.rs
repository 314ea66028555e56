//! [`PortalMark`]: a portal as drawn, and the portal's motion `X_AB` as the
//! diagram uses it.
//!
//! ```text
//! footprint  the projected rectangle (convex hull), or its segment when seen edge-on,
//!            as a mirror's (MirrorMark)
//! front      the projected unit normal and dot(normal, towards the viewer), as a mirror's
//! link       from the portal's centre to its exit's (Portal::to), both projected
//! motion     X_AB = speculum::portal_transform(A, B): a ray entering A's front at p along
//!            d goes on from X_AB(p) along R d; what lies beyond B is seen through A
//!            where X_BA = X_AB^-1 puts it
//! ```

use speculum::portal_transform;
use speculum_scene::Portal;
use speculum_scene::glam::{Mat4, Vec2, Vec3};

use crate::footprint::{farthest_pair, hull_of, twice_area};
use crate::label::portal_label;
use crate::projection::ViewAxis;

/// A portal as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct PortalMark {
    /// Position in the scene's `portals` array.
    pub index: usize,
    /// Its name: [`portal_label`], the id in brackets (`[blue]`).
    pub label: String,
    /// The index of its exit, the portal a ray entering this one comes out of.
    pub to: usize,
    /// The projected rectangle (convex hull, counter-clockwise).
    pub outline: Vec<Vec2>,
    /// When the portal is seen edge-on: the segment it projects to.
    pub segment: Option<[Vec2; 2]>,
    /// The projected centre.
    pub center: Vec2,
    /// The projected centre of its exit: the link from entry to exit ends there.
    pub exit_center: Vec2,
    /// The projected unit normal of its front (not renormalised: short when
    /// the portal faces along the view axis).
    pub normal: Vec2,
    /// `dot(normal, towards the viewer)`: positive when the front faces the viewer.
    pub facing_viewer: f32,
    /// Its transmittance (linear RGB).
    pub transmittance: Vec3,
}

/// Every portal of `portals` (the scene's) as drawn.
pub(crate) fn portal_marks(portals: &[Portal], axis: ViewAxis) -> Vec<PortalMark> {
    portals
        .iter()
        .enumerate()
        .map(|(index, p)| {
            let projected: Vec<Vec2> = p.vertices.iter().map(|v| axis.ground(*v)).collect();
            let outline = hull_of(projected.clone());
            let extent = farthest_pair(&projected)
                .map(|[a, b]| a.distance(b))
                .unwrap_or(0.0);
            let edge_on = outline.len() < 3 || twice_area(&outline).abs() <= 1e-3 * extent * extent;
            let n = p.rectangle.normal;
            let exit = portals.get(p.to).unwrap_or(p);
            PortalMark {
                index,
                label: portal_label(portals, index),
                to: p.to,
                segment: if edge_on {
                    farthest_pair(&projected)
                } else {
                    None
                },
                outline,
                center: axis.ground(p.rectangle.center),
                exit_center: axis.ground(exit.rectangle.center),
                normal: Vec2::new(n.dot(axis.right()), n.dot(axis.up())),
                facing_viewer: n.dot(axis.toward_viewer()),
                transmittance: p.transmittance,
            }
        })
        .collect()
}

/// `X_AB` for a passage through `portals[entry]`: the motion onto its
/// exit; `None` when either index is not in `portals`.
pub(crate) fn passage(portals: &[Portal], entry: usize) -> Option<Mat4> {
    let a = portals.get(entry)?;
    let b = portals.get(a.to)?;
    Some(portal_transform(&a.rectangle, &b.rectangle))
}

/// `X_BA` for a passage through `portals[entry]`: where the viewer, looking
/// into the entry, sees what lies beyond its exit; `None` when either index
/// is not in `portals`.
pub(crate) fn seen_through(portals: &[Portal], entry: usize) -> Option<Mat4> {
    let a = portals.get(entry)?;
    let b = portals.get(a.to)?;
    Some(portal_transform(&b.rectangle, &a.rectangle))
}
