//! A pass under construction: its common fields, each eye's share with
//! what that eye's children need, and the window its rays start from.

use alloc::vec::Vec;

use crate::glam::Vec3;

use super::share::{EyeView, PassCommon};

/// A pass before its final id is known.
pub(crate) struct Node<const N: usize> {
    pub(crate) common: PassCommon,
    /// Each eye's share; `None` where that eye sees nothing of the pass.
    pub(crate) eyes: [Option<EyeNode>; N],
    /// Index of the parent in the emitted list.
    pub(crate) parent: Option<usize>,
    /// The polygon the pass's rays start from: its mirror's, moved by the
    /// magnification offset along the normal, or its exit portal's (empty
    /// for the camera).
    pub(crate) window: Vec<Vec3>,
}

/// One eye's share of a node, with what its children need.
pub(crate) struct EyeNode {
    /// Its frustum is also what a child inherits (moved through the
    /// child's surface); the camera's children inherit the camera's
    /// frustum without its far plane (`EyeSetup::sides`).
    pub(crate) share: EyeView,
    /// The largest coordinate of the virtual eyes and mirror planes along
    /// the path (at least 1): how large the rounding of its view can be.
    pub(crate) scale: f32,
    /// A bound on the rounding of `share.region`, in pixels (computed only
    /// when there are occluders).
    pub(crate) region_error: f32,
}
