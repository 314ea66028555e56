//! `SpeculumPlugin`: the materials, the resources and the per-frame systems.

use bevy::camera::CameraUpdateSystems;
use bevy::camera::visibility::VisibilitySystems;
use bevy::prelude::*;
use bevy::transform::TransformSystems;

use crate::frame::SpeculumFrame;
use crate::materials::MaterialsPlugin;
use crate::passes::{PassPool, cull_passes, plan_passes};
use crate::settings::SpeculumSettings;

/// Recursive planar mirrors: add it, put a [`Mirror`](crate::Mirror) on
/// entities with flat convex meshes, and each frame the plugin plans the
/// reflection passes of the main camera and draws them (see the crate
/// docs). Keeps a [`SpeculumSettings`] the app inserted before it.
pub struct SpeculumPlugin;

impl Plugin for SpeculumPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins(MaterialsPlugin)
            .init_resource::<SpeculumSettings>()
            .init_resource::<SpeculumFrame>()
            .init_resource::<PassPool>()
            .add_systems(
                PostUpdate,
                (
                    // The transforms of this frame in, the cameras' values
                    // out before Bevy computes their matrices and frusta.
                    plan_passes
                        .after(TransformSystems::Propagate)
                        .before(CameraUpdateSystems),
                    cull_passes
                        .after(VisibilitySystems::CheckVisibility)
                        .before(VisibilitySystems::MarkNewlyHiddenEntitiesInvisible),
                ),
            );
    }
}
