//! The diagram's layers, bottom to top: [`LAYERS`] is the drawing order,
//! and [`Diagram::draw`](crate::Diagram::draw) draws them in turn.
//!
//! ```text
//!  1 page        background and grid                  page.rs
//!  2 mirrored    the mapped scenes (Mode::Scene)      scene.rs
//!  3 wedges      pass wedges: fills, then edges       passes.rs
//!  4 objects     footprints, largest first            scene.rs
//!  5 eye wedge   the eye's view wedge                 eye.rs
//!  6 mirrors     planar mirrors, ticks, labels        scene.rs
//!  7 portals     links to exits, portals, ticks, ids  portals.rs
//!  8 curved      water, sphere mirrors, P and V       scene.rs
//!  9 parents     each virtual eye to its parent       passes.rs
//! 10 pruned      pruned candidates (Mode::Plan)       passes.rs
//! 11 rays        sample rays (and unfolded)           rays.rs
//! 12 eyes        virtual eyes and their labels        passes.rs
//! 13 eye         the eye                              eye.rs
//! 14 scale bar                                        page.rs
//! 15 legend      the panel at the right               crate::legend
//! ```
//!
//! A layer reads the [`Sheet`] (the diagram and its page) and draws on the
//! [`Canvas`]; no layer calls another.

mod eye;
mod page;
mod passes;
mod portals;
mod rays;
mod scene;

use crate::canvas::Canvas;
use crate::legend;
use crate::sheet::Sheet;

/// Draws one layer.
pub(crate) type Layer = fn(&mut Canvas<'_>, &Sheet<'_>);

/// Every layer, bottom to top.
pub(crate) const LAYERS: [Layer; 15] = [
    page::background_and_grid,
    scene::mirrored_scenes,
    passes::wedges,
    scene::objects,
    eye::wedge,
    scene::mirrors,
    portals::portals,
    scene::curved_surfaces,
    passes::parent_lines,
    passes::pruned,
    rays::sample_rays,
    passes::virtual_eyes,
    eye::eye,
    page::scale_bar,
    legend::legend,
];
