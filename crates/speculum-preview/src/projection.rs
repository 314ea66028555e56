//! The orthographic projection of a diagram: world space onto a ground
//! plane, and the ground plane onto the page's pixels.
//!
//! ```text
//! ground coordinates (u, v), world units: u = dot(p, right), v = dot(p, up)
//!   Top   (default) looking down -y:  right = +x, up = -z, towards the viewer = +y
//!   Front looking down -z:            right = +x, up = +y, towards the viewer = +z
//!   Side  looking down -x:            right = -z, up = +y, towards the viewer = +x
//! (right, up, towards the viewer) is right-handed: cross(right, up) = towards the viewer
//! page (pixels, origin top-left, y down):
//!   px = area_center.x + (u - view_center.u) * scale
//!   py = area_center.y - (v - view_center.v) * scale
//! ```

use std::fmt;
use std::str::FromStr;

use speculum_scene::glam::{Vec2, Vec3};

use crate::{DiagramError, ViewRect};

/// The direction the diagram looks along.
///
/// ```text
/// Top   looking down -y: right = +x, up = -z
/// Front looking down -z: right = +x, up = +y
/// Side  looking down -x: right = -z, up = +y
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ViewAxis {
    /// Top-down, looking down -y: x right, -z up on the page.
    #[default]
    Top,
    /// From the front, looking down -z: x right, y up.
    Front,
    /// From the side, looking down -x: -z right, y up.
    Side,
}

impl ViewAxis {
    /// The world direction to the right of the page.
    pub fn right(self) -> Vec3 {
        match self {
            ViewAxis::Top | ViewAxis::Front => Vec3::X,
            ViewAxis::Side => Vec3::NEG_Z,
        }
    }

    /// The world direction up the page.
    pub fn up(self) -> Vec3 {
        match self {
            ViewAxis::Top => Vec3::NEG_Z,
            ViewAxis::Front | ViewAxis::Side => Vec3::Y,
        }
    }

    /// The world direction out of the page, towards the viewer: `cross(right, up)`.
    pub fn toward_viewer(self) -> Vec3 {
        match self {
            ViewAxis::Top => Vec3::Y,
            ViewAxis::Front => Vec3::Z,
            ViewAxis::Side => Vec3::X,
        }
    }

    /// The ground coordinates of a world point.
    ///
    /// ```
    /// use speculum_preview::ViewAxis;
    /// use speculum_preview::glam::{Vec2, Vec3};
    /// // Top view: x stays x, and -z goes up the page.
    /// assert_eq!(ViewAxis::Top.ground(Vec3::new(1.0, 7.0, -2.0)), Vec2::new(1.0, 2.0));
    /// ```
    pub fn ground(self, p: Vec3) -> Vec2 {
        Vec2::new(p.dot(self.right()), p.dot(self.up()))
    }

    /// A short description for the legend.
    pub fn describe(self) -> &'static str {
        match self {
            ViewAxis::Top => "top view: x right, -z up",
            ViewAxis::Front => "front view: x right, y up",
            ViewAxis::Side => "side view: -z right, y up",
        }
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ViewAxis::Top => "top",
            ViewAxis::Front => "front",
            ViewAxis::Side => "side",
        }
    }
}

impl fmt::Display for ViewAxis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ViewAxis {
    type Err = DiagramError;

    /// `top`, `front` or `side`.
    fn from_str(s: &str) -> Result<ViewAxis, DiagramError> {
        match s {
            "top" => Ok(ViewAxis::Top),
            "front" => Ok(ViewAxis::Front),
            "side" => Ok(ViewAxis::Side),
            other => Err(DiagramError::UnknownAxis(other.to_string())),
        }
    }
}

/// The map from ground coordinates to page pixels: a uniform scale that
/// fits the view rectangle into the drawing area, centred.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageTransform {
    /// Pixels per world unit.
    pub scale: f32,
    /// The ground point at the centre of the drawing area.
    pub view_center: Vec2,
    /// The drawing area's centre, in pixels.
    pub area_center: Vec2,
}

impl PageTransform {
    /// Fits `view` into the pixel rectangle at `area_origin` of `area_size`.
    pub fn fit(view: &ViewRect, area_origin: Vec2, area_size: Vec2) -> PageTransform {
        let s = view.size();
        let scale = (area_size.x / s.x).min(area_size.y / s.y);
        PageTransform {
            scale,
            view_center: view.center(),
            area_center: area_origin + area_size * 0.5,
        }
    }

    /// The pixel position of ground point `g`.
    pub fn to_page(&self, g: Vec2) -> Vec2 {
        let d = (g - self.view_center) * self.scale;
        Vec2::new(self.area_center.x + d.x, self.area_center.y - d.y)
    }

    /// The ground point at pixel position `p` (the inverse of [`to_page`](Self::to_page)).
    pub fn to_ground(&self, p: Vec2) -> Vec2 {
        let d = Vec2::new(p.x - self.area_center.x, self.area_center.y - p.y) / self.scale;
        self.view_center + d
    }
}

/// The bounding rectangle of `points` with a margin of `margin` times its
/// larger side on each side (at least `min_margin` world units), and at
/// least `min_size` across. `None` for no (finite) points.
pub(crate) fn fit_points(
    points: impl IntoIterator<Item = Vec2>,
    margin: f32,
    min_margin: f32,
) -> Option<ViewRect> {
    let mut lo = Vec2::splat(f32::INFINITY);
    let mut hi = Vec2::splat(f32::NEG_INFINITY);
    for p in points.into_iter().filter(|p| p.is_finite()) {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if !(lo.x <= hi.x && lo.y <= hi.y) {
        return None;
    }
    let pad = ((hi - lo).max_element() * margin).max(min_margin);
    ViewRect::new(lo - Vec2::splat(pad), hi + Vec2::splat(pad))
}
