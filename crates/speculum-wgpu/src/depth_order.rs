//! Which way depth runs in the depth buffer.
//!
//! ```text
//! wgpu clip space: z / w in [0, 1]
//! Standard   near -> 0, far -> 1, clear to 1, nearer = Less      (DepthRange::ZeroToOne)
//! Reversed   near -> 1, far -> 0, clear to 0, nearer = Greater   (DepthRange::ReverseZ)
//! ```
//!
//! GL-style projections (z / w in [-1, 1]) are not accepted by wgpu's
//! rasteriser as they are: the core builds the projection for the depth range
//! the backend asks for.

/// The depth convention of the projections a frame is drawn with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DepthOrder {
    /// Near maps to 0 and far to 1.
    #[default]
    Standard,
    /// Near maps to 1 and far to 0 (better precision with floating-point depth).
    Reversed,
}

impl DepthOrder {
    /// The depth of the far plane, which the depth buffer is cleared and
    /// reset to.
    ///
    /// ```
    /// use speculum_wgpu::DepthOrder;
    /// assert_eq!(DepthOrder::Standard.far(), 1.0);
    /// assert_eq!(DepthOrder::Reversed.far(), 0.0);
    /// ```
    pub fn far(self) -> f32 {
        match self {
            DepthOrder::Standard => 1.0,
            DepthOrder::Reversed => 0.0,
        }
    }

    /// The test that passes for strictly nearer fragments.
    pub fn nearer(self) -> wgpu::CompareFunction {
        match self {
            DepthOrder::Standard => wgpu::CompareFunction::Less,
            DepthOrder::Reversed => wgpu::CompareFunction::Greater,
        }
    }

    /// The test that passes for nearer or equally near fragments (used to
    /// redraw a mirror polygon over its own depth).
    pub fn nearer_or_equal(self) -> wgpu::CompareFunction {
        match self {
            DepthOrder::Standard => wgpu::CompareFunction::LessEqual,
            DepthOrder::Reversed => wgpu::CompareFunction::GreaterEqual,
        }
    }
}
