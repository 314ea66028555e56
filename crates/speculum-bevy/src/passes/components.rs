//! The components of the passes: the camera the plugin plans for, the
//! pass cameras and the mirror copies it makes.

use bevy::prelude::*;
use speculum::PortalFrustum;

/// Marks the camera the plugin plans for. Optional when the app has one
/// active 3D camera (besides the plugin's own).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct SpeculumCamera;

/// A reflection pass's camera, made and moved by the plugin. Filter it out
/// of the app's own camera queries (`Without<PassCamera>`).
#[derive(Component, Clone, Debug)]
pub struct PassCamera {
    /// The pass's index in this frame's plan.
    pub pass: usize,
    /// What the pass can see: the objects outside it are culled.
    pub(crate) frustum: PortalFrustum,
}

/// A copy of a mirror or portal entity drawn in one reflection pass, with
/// the material of that surface as that pass sees it.
#[derive(Component, Clone, Copy, Debug)]
pub struct PassMirror {
    /// The mirror or portal entity it stands for.
    pub mirror: Entity,
}
