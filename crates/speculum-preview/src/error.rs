//! [`DiagramError`]: why a diagram could not be made or written.

use std::fmt;
use std::path::PathBuf;

use speculum::plan::Surface;
use speculum_scene::glam::Vec2;

/// Why a diagram could not be built, drawn or written.
#[derive(Debug, Clone, PartialEq)]
pub enum DiagramError {
    /// The image size is outside
    /// [`MIN_SIZE`](crate::MIN_SIZE)`..=`[`MAX_SIZE`](crate::MAX_SIZE) in either direction.
    Size {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// More sample rays than [`MAX_RAYS`](crate::MAX_RAYS).
    TooManyRays {
        /// Requested number of rays.
        rays: u32,
    },
    /// An explicit view rectangle that is not finite or has no area.
    View {
        /// The rectangle's minimum corner, as given.
        min: Vec2,
        /// The rectangle's maximum corner, as given.
        max: Vec2,
    },
    /// A plot's axis range or tick spacing is empty or not finite.
    PlotAxis,
    /// The plan names a mirror or a portal the scene does not have: it was
    /// made for another scene.
    PlanMismatch {
        /// The pass naming the surface.
        pass: usize,
        /// The surface it names (its index too large).
        surface: Surface,
        /// How many mirrors (for a mirror) or portals (for a portal) the scene has.
        available: usize,
    },
    /// A mode name that is not `plan`, `viewpoint` or `scene`.
    UnknownMode(String),
    /// A view axis name that is not `top`, `front` or `side`.
    UnknownAxis(String),
    /// The embedded font could not be read (a build problem, not an input problem).
    Font,
    /// PNG encoding failed.
    Encode(String),
    /// Writing the output file failed.
    Io {
        /// The file being written.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
}

impl fmt::Display for DiagramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DiagramError::PlotAxis => {
                write!(
                    f,
                    "a plot axis has an empty or non-finite range or tick spacing"
                )
            }
            DiagramError::Size { width, height } => write!(
                f,
                "diagram size {width}x{height} is out of range: each side must be in {}..={} pixels",
                crate::MIN_SIZE,
                crate::MAX_SIZE
            ),
            DiagramError::TooManyRays { rays } => {
                write!(
                    f,
                    "{rays} sample rays requested; at most {} are drawn",
                    crate::MAX_RAYS
                )
            }
            DiagramError::View { min, max } => write!(
                f,
                "view rectangle [{}, {}]..[{}, {}] must be finite with max > min on both axes",
                min.x, min.y, max.x, max.y
            ),
            DiagramError::PlanMismatch {
                pass,
                surface,
                available,
            } => {
                let (kind, index) = match *surface {
                    Surface::Mirror(i) => ("mirror", i),
                    Surface::Portal(i) => ("portal", i),
                };
                write!(
                    f,
                    "plan pass {pass} names {kind} {index} but the scene has {available} {kind}s; \
                     the plan was made for another scene"
                )
            }
            DiagramError::UnknownMode(s) => {
                write!(
                    f,
                    "unknown diagram mode `{s}`: expected plan, viewpoint or scene"
                )
            }
            DiagramError::UnknownAxis(s) => {
                write!(f, "unknown view axis `{s}`: expected top, front or side")
            }
            DiagramError::Font => write!(f, "the embedded DejaVu Sans font could not be read"),
            DiagramError::Encode(m) => write!(f, "PNG encoding failed: {m}"),
            DiagramError::Io { path, message } => write!(f, "{}: {message}", path.display()),
        }
    }
}

impl std::error::Error for DiagramError {}
