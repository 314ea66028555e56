//! The per-frame systems, one module per lifecycle, in this order:
//!
//! ```text
//! PostUpdate, after transform propagation, before Bevy's camera update:
//!   PassSystems::Plan      frame_plan::plan_frame     speculum::plan::build_world(main camera, mirrors,
//!                                                     portals, occluders) into
//!                                                     SpeculumFrame::plan; what each pass draws into
//!                                                     plan::FramePasses (no entity changed)
//!   PassSystems::Cameras   cameras::sync_pass_cameras one camera and texture per reflection pass, spawned
//!                                                     and despawned only when the number of passes changes
//!   PassSystems::Mirrors   mirrors::sync_mirrors      the mirror and portal entities' materials (the main
//!                                                     camera's view), per pass a copy of each on the pass's layer
//! PostUpdate, after Bevy's visibility check:
//!   PassSystems::Cull      cull::cull_passes          each pass camera keeps the meshes whose world box meets
//!                                                     its portal frustum, and none of the mirror and portal
//!                                                     entities
//! ```
//!
//! [`plan`] is the pure conversion from the core's plan to the
//! [`plan::PassPlan`], [`portal_links`] checks the portal entities' links
//! for the plan, [`components`] holds the components, [`pool`] what
//! is kept across frames; the systems talk through [`plan::FramePasses`]
//! and the pool. Each system's parameters are one `SystemParam` bundle.

mod cameras;
mod components;
mod cull;
mod frame_plan;
mod mirrors;
mod plan;
mod pool;
mod portal_links;
#[cfg(test)]
mod tests;

use bevy::camera::CameraUpdateSystems;
use bevy::camera::visibility::VisibilitySystems;
use bevy::prelude::*;
use bevy::transform::TransformSystems;

pub use components::{PassCamera, PassMirror, SpeculumCamera};

/// The plugin's systems, in the order of the module docs.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum PassSystems {
    /// The plan of the frame.
    Plan,
    /// The pass cameras.
    Cameras,
    /// The mirror materials and copies.
    Mirrors,
    /// Portal culling.
    Cull,
}

/// The pass systems, their order and their resources.
pub(crate) struct PassesPlugin;

impl Plugin for PassesPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<pool::PassPool>()
            .init_resource::<plan::FramePasses>()
            .configure_sets(
                PostUpdate,
                (
                    // The transforms of this frame in, the cameras' values
                    // out before Bevy computes their matrices and frusta.
                    (
                        PassSystems::Plan,
                        PassSystems::Cameras,
                        PassSystems::Mirrors,
                    )
                        .chain()
                        .after(TransformSystems::Propagate)
                        .before(CameraUpdateSystems),
                    PassSystems::Cull
                        .after(VisibilitySystems::CheckVisibility)
                        .before(VisibilitySystems::MarkNewlyHiddenEntitiesInvisible),
                ),
            )
            .add_systems(
                PostUpdate,
                (
                    frame_plan::plan_frame.in_set(PassSystems::Plan),
                    cameras::sync_pass_cameras.in_set(PassSystems::Cameras),
                    mirrors::sync_mirrors.in_set(PassSystems::Mirrors),
                    cull::cull_passes.in_set(PassSystems::Cull),
                ),
            );
    }
}
