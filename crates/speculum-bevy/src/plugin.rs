//! `SpeculumPlugin`: the materials, the resources and the per-frame systems.

use bevy::prelude::*;

use crate::frame::SpeculumFrame;
use crate::materials::MaterialsPlugin;
use crate::passes::PassesPlugin;
use crate::settings::SpeculumSettings;

/// Recursive planar mirrors and portals: add it, put a
/// [`Mirror`](crate::Mirror) on entities with flat convex meshes, a
/// [`Portal`](crate::Portal) on flat rectangles, an
/// [`Occluder`](crate::Occluder) on opaque boxes, and each frame the plugin
/// plans the passes of the main camera and draws them (see the crate
/// docs). Keeps a [`SpeculumSettings`] the app inserted before it.
pub struct SpeculumPlugin;

impl Plugin for SpeculumPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins((MaterialsPlugin, PassesPlugin))
            .init_resource::<SpeculumSettings>()
            .init_resource::<SpeculumFrame>();
    }
}
