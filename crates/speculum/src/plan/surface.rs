//! The surfaces a pass can look through: mirrors and portals, and what the
//! planner is given.
//!
//! ```text
//! Surface::Mirror(i)   reflection in mirrors[i]:   view V R_i,     eye R_i(e),   winding flips
//! Surface::Portal(i)   passage through portals[i]: view V X_{j,i}, eye X_{i,j}(e), winding kept
//!                      j = portals[i].to() (see speculum::portal_transform)
//! ```

use core::fmt;

use crate::glam::{Mat4, Vec2, Vec3};

use super::{Mirror, Occluder};
use crate::{Plane, Rectangle, portal_transform};

/// One step of a pass's path: the surface the pass looks through.
///
/// Ordered mirrors first, then portals, each by index: the order of a
/// pass's children.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Surface {
    /// Reflected in `mirrors[i]`.
    Mirror(usize),
    /// Through `portals[i]`, coming out of `portals[portals[i].to()]`.
    Portal(usize),
}

impl Surface {
    /// The mirror's index, for a mirror.
    pub fn mirror(self) -> Option<usize> {
        match self {
            Surface::Mirror(i) => Some(i),
            Surface::Portal(_) => None,
        }
    }

    /// The entry portal's index, for a portal.
    pub fn portal(self) -> Option<usize> {
        match self {
            Surface::Portal(i) => Some(i),
            Surface::Mirror(_) => None,
        }
    }
}

impl fmt::Display for Surface {
    /// `m<i>` for a mirror, `p<i>` for a portal (the command line's and the
    /// JSON plan's names):
    ///
    /// ```
    /// use speculum::plan::Surface;
    /// assert_eq!(Surface::Mirror(1).to_string(), "m1");
    /// assert_eq!(Surface::Portal(0).to_string(), "p0");
    /// ```
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Surface::Mirror(i) => write!(f, "m{i}"),
            Surface::Portal(i) => write!(f, "p{i}"),
        }
    }
}

/// A one-sided rectangular portal: a ray entering its front comes out of
/// the front of portal [`to`](Self::to) at the same place turned half a
/// turn about the up axis ([`portal_transform`]), its colour
/// multiplied by [`transmittance`](Self::transmittance).
#[derive(Clone, Debug, PartialEq)]
pub struct Portal {
    rectangle: Rectangle,
    vertices: [Vec3; 4],
    transmittance: Vec3,
    to: usize,
}

impl Portal {
    /// A portal in the scene format's rectangle form, leading to the portal
    /// of index `to` in the same list (checked when planning: it must
    /// exist, be another portal and have the same `half_size`).
    ///
    /// # Errors
    ///
    /// [`PortalError::Rectangle`] when `normal` is zero, `up` is zero or
    /// parallel to it, a half size is not positive or anything is not
    /// finite; [`PortalError::Transmittance`] for a channel outside `[0, 1]`
    /// (or NaN).
    ///
    /// ```
    /// use speculum::{plan::{Portal, PortalError}, glam::{Vec2, Vec3}};
    /// let blue = Portal::rectangle(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec3::Y, Vec2::ONE,
    ///                              Vec3::ONE, 1).unwrap();
    /// assert_eq!(blue.to(), 1);
    /// assert_eq!(blue.vertices()[0], Vec3::new(-1.0, 0.0, -3.0));
    /// assert_eq!(Portal::rectangle(Vec3::ZERO, Vec3::Z, Vec3::Y, Vec2::ONE, Vec3::splat(2.0), 1),
    ///            Err(PortalError::Transmittance));
    /// ```
    pub fn rectangle(
        center: Vec3,
        normal: Vec3,
        up: Vec3,
        half_size: Vec2,
        transmittance: Vec3,
        to: usize,
    ) -> Result<Portal, PortalError> {
        let rectangle =
            Rectangle::new(center, normal, up, half_size).ok_or(PortalError::Rectangle)?;
        Portal::new(rectangle, transmittance, to)
    }

    /// A portal on `rectangle` (as [`Rectangle::new`] makes it: an
    /// orthonormal frame), leading to the portal of index `to`.
    ///
    /// # Errors
    ///
    /// [`PortalError::Transmittance`] for a channel outside `[0, 1]` (or
    /// NaN); [`PortalError::Rectangle`] when a number of the rectangle is
    /// not finite or a half size not positive.
    pub fn new(
        rectangle: Rectangle,
        transmittance: Vec3,
        to: usize,
    ) -> Result<Portal, PortalError> {
        let finite = [
            rectangle.center,
            rectangle.right,
            rectangle.up,
            rectangle.normal,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !(finite && rectangle.half_size.is_finite() && rectangle.half_size.min_element() > 0.0) {
            return Err(PortalError::Rectangle);
        }
        if !transmittance
            .to_array()
            .iter()
            .all(|c| (0.0..=1.0).contains(c))
        {
            return Err(PortalError::Transmittance);
        }
        Ok(Portal {
            rectangle,
            vertices: rectangle.corners(),
            transmittance,
            to,
        })
    }

    /// The rectangle: centre, frame and half sizes.
    pub fn rectangle_frame(&self) -> &Rectangle {
        &self.rectangle
    }

    /// The corners, counter-clockwise seen from the front.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The plane, front side (the side rays enter from and leave by) positive.
    pub fn plane(&self) -> Plane {
        self.rectangle.plane()
    }

    /// The colour factor of a passage, per channel.
    pub fn transmittance(&self) -> Vec3 {
        self.transmittance
    }

    /// The index of the portal rays come out of.
    pub fn to(&self) -> usize {
        self.to
    }

    /// The rigid motion from this portal to `exit` ([`portal_transform`]).
    pub fn transform_to(&self, exit: &Portal) -> Mat4 {
        portal_transform(&self.rectangle, &exit.rectangle)
    }
}

/// Why a [`Portal`] could not be made, or why a list of portals cannot be
/// planned ([`check_portals`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PortalError {
    /// [`Portal::rectangle`]: the normal is zero, `up` is zero or parallel
    /// to it, a half size is not positive, or a number is not finite.
    Rectangle,
    /// A transmittance channel is outside `[0, 1]` or NaN.
    Transmittance,
    /// `portals[portal].to()` names no portal of the list.
    NoExit {
        /// The portal.
        portal: usize,
        /// Its `to`.
        to: usize,
    },
    /// `portals[portal].to()` is the portal itself.
    ExitIsEntry {
        /// The portal.
        portal: usize,
    },
    /// A portal and its exit differ in size: a portal does not scale.
    SizesDiffer {
        /// The portal.
        portal: usize,
        /// Its exit.
        exit: usize,
    },
}

impl fmt::Display for PortalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            PortalError::Rectangle => f.write_str(
                "a rectangle needs a non-zero normal, an up direction not parallel to it and \
                 positive half sizes, all finite",
            ),
            PortalError::Transmittance => f.write_str("a transmittance must lie in [0, 1]"),
            PortalError::NoExit { portal, to } => {
                write!(
                    f,
                    "portal {portal} leads to portal {to}, which does not exist"
                )
            }
            PortalError::ExitIsEntry { portal } => {
                write!(f, "portal {portal} leads to itself")
            }
            PortalError::SizesDiffer { portal, exit } => write!(
                f,
                "portal {portal} and its exit, portal {exit}, differ in half_size (a portal \
                 does not scale)"
            ),
        }
    }
}

impl core::error::Error for PortalError {}

/// Checks that every portal leads to another portal of the list of the
/// same size: the first that does not, as [`PortalError::NoExit`],
/// [`PortalError::ExitIsEntry`] or [`PortalError::SizesDiffer`].
pub fn check_portals(portals: &[Portal]) -> Result<(), PortalError> {
    for (i, portal) in portals.iter().enumerate() {
        let exit = portals.get(portal.to).ok_or(PortalError::NoExit {
            portal: i,
            to: portal.to,
        })?;
        if portal.to == i {
            return Err(PortalError::ExitIsEntry { portal: i });
        }
        if exit.rectangle.half_size != portal.rectangle.half_size {
            return Err(PortalError::SizesDiffer {
                portal: i,
                exit: portal.to,
            });
        }
    }
    Ok(())
}

/// Everything the planner plans for besides the camera: the surfaces passes
/// look through and the occluders that hide them.
///
/// ```
/// use speculum::plan::{Mirror, World};
/// let mirrors: Vec<Mirror> = Vec::new();
/// let world = World { mirrors: &mirrors, ..World::default() };
/// assert!(world.portals.is_empty() && world.occluders.is_empty());
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct World<'a> {
    /// Planar mirrors, [`Surface::Mirror`] indices.
    pub mirrors: &'a [Mirror],
    /// Portals, [`Surface::Portal`] indices.
    pub portals: &'a [Portal],
    /// Opaque volumes ([`plan_with_occluders`](super::plan_with_occluders)).
    pub occluders: &'a [Occluder],
}
