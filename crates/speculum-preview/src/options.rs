//! [`DiagramOptions`]: what a diagram shows and how large it is.

use std::fmt;
use std::str::FromStr;

use speculum_scene::glam::Vec2;

use crate::DiagramError;
use crate::projection::ViewAxis;

/// The smallest width and height of a diagram, in pixels.
pub const MIN_SIZE: u32 = 64;
/// The largest width and height of a diagram, in pixels.
pub const MAX_SIZE: u32 = 8192;
/// The most sample rays a diagram draws.
pub const MAX_RAYS: u32 = 10_000;

/// What a diagram shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// The whole plan: every pass's virtual eye, its wedge through its
    /// mirror, and a line back to its parent's eye (the default).
    #[default]
    Plan,
    /// The lecture's Figure 54, "Mirror Reflection of the Viewpoint": the
    /// eye and its mirror image behind each first-level mirror, joined
    /// through the mirror's plane.
    Viewpoint,
    /// The lecture's Figure 55, "Mirror Reflection of the Scene": the scene
    /// mirrored through each first-level mirror, drawn faintly, seen by the
    /// eye through the mirror as through a window.
    Scene,
}

impl Mode {
    /// The name used on the command line and in the legend.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Plan => "plan",
            Mode::Viewpoint => "viewpoint",
            Mode::Scene => "scene",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Mode {
    type Err = DiagramError;

    /// `plan`, `viewpoint` or `scene`.
    ///
    /// ```
    /// use speculum_preview::Mode;
    /// assert_eq!("viewpoint".parse::<Mode>().unwrap(), Mode::Viewpoint);
    /// assert!("tree".parse::<Mode>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Mode, DiagramError> {
        match s {
            "plan" => Ok(Mode::Plan),
            "viewpoint" => Ok(Mode::Viewpoint),
            "scene" => Ok(Mode::Scene),
            other => Err(DiagramError::UnknownMode(other.to_string())),
        }
    }
}

/// A rectangle of the ground plane, in world units: `u` to the right of the
/// page, `v` up the page (see [`ViewAxis`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewRect {
    /// The lower-left corner (smallest `u`, smallest `v`).
    pub min: Vec2,
    /// The upper-right corner.
    pub max: Vec2,
}

impl ViewRect {
    /// The rectangle from `min` to `max`; `None` unless both are finite and
    /// `max > min` on both axes.
    pub fn new(min: Vec2, max: Vec2) -> Option<ViewRect> {
        (min.is_finite() && max.is_finite() && max.x > min.x && max.y > min.y)
            .then_some(ViewRect { min, max })
    }

    /// `max - min`.
    pub fn size(&self) -> Vec2 {
        self.max - self.min
    }

    /// The centre.
    pub fn center(&self) -> Vec2 {
        (self.min + self.max) * 0.5
    }

    /// Whether `p` lies inside (boundary included).
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

/// How to draw a diagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiagramOptions {
    /// What to show (default [`Mode::Plan`]).
    pub mode: Mode,
    /// Image width and height in pixels (default 800 x 600), each in
    /// [`MIN_SIZE`]`..=`[`MAX_SIZE`]. The right part holds the legend.
    pub size: (u32, u32),
    /// Sample rays from the eye, spread evenly across the middle row of the
    /// camera's image and traced through their bounces (default 0, at most
    /// [`MAX_RAYS`]).
    pub rays: u32,
    /// Draw only passes at most this many surfaces deep (reflections and
    /// portal passages, default: all);
    /// sample rays are followed for at most this many bounces too.
    pub depth: Option<usize>,
    /// The ground plane the diagram is projected onto (default [`ViewAxis::Top`]).
    pub axis: ViewAxis,
    /// The ground rectangle to show; default: fitted to everything drawn,
    /// with a margin.
    pub view: Option<ViewRect>,
}

impl Default for DiagramOptions {
    fn default() -> DiagramOptions {
        DiagramOptions {
            mode: Mode::Plan,
            size: (800, 600),
            rays: 0,
            depth: None,
            axis: ViewAxis::Top,
            view: None,
        }
    }
}

impl DiagramOptions {
    /// Checks the ranges of the options.
    ///
    /// # Errors
    ///
    /// [`DiagramError::Size`], [`DiagramError::TooManyRays`] or
    /// [`DiagramError::View`] naming the value that is out of range.
    pub fn validate(&self) -> Result<(), DiagramError> {
        let (width, height) = self.size;
        let ok = |s: u32| (MIN_SIZE..=MAX_SIZE).contains(&s);
        if !ok(width) || !ok(height) {
            return Err(DiagramError::Size { width, height });
        }
        if self.rays > MAX_RAYS {
            return Err(DiagramError::TooManyRays { rays: self.rays });
        }
        if let Some(v) = self.view
            && ViewRect::new(v.min, v.max).is_none()
        {
            return Err(DiagramError::View {
                min: v.min,
                max: v.max,
            });
        }
        Ok(())
    }
}
