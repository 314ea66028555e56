//! Texture formats and the depth order: what the renderer's targets hold.
//!
//! ```text
//! colour     COLOR_FORMAT (Rgba8Unorm) for the renderer's own targets; a caller's target
//!            may be Rgba8Unorm, Bgra8Unorm or their sRGB forms (is_color_target_format)
//! depth      Depth32FloatStencil8 with reversed Z where the device has it, else
//!            Depth24PlusStencil8 with standard depth (depth_stencil_format); 8 stencil bits
//! wgpu clip space: z / w in [0, 1]
//! Standard   near -> 0, far -> 1, clear to 1, nearer = Less      (DepthRange::ZeroToOne)
//! Reversed   near -> 1, far -> 0, clear to 0, nearer = Greater   (DepthRange::ReverseZ)
//! ```
//!
//! GL-style projections (z / w in [-1, 1]) are not accepted by wgpu's
//! rasteriser as they are: the core builds the projection for the depth range
//! the backend asks for.

/// The colour format of the renderer's own targets (render_scene's image,
/// the texture technique's per-pass textures).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The depth-stencil format of targets on devices without
/// `DEPTH32FLOAT_STENCIL8` (8 stencil bits); see
/// [`crate::Capabilities::depth_stencil_format`].
pub const DEPTH_STENCIL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24PlusStencil8;

/// The colour formats [`crate::Renderer::draw`] renders into: 8-bit RGBA or
/// BGRA, unorm or sRGB.
///
/// ```
/// use speculum_wgpu::is_color_target_format;
/// assert!(is_color_target_format(wgpu::TextureFormat::Bgra8UnormSrgb));
/// assert!(!is_color_target_format(wgpu::TextureFormat::Rgba16Float));
/// ```
pub fn is_color_target_format(format: wgpu::TextureFormat) -> bool {
    matches!(
        format,
        wgpu::TextureFormat::Rgba8Unorm
            | wgpu::TextureFormat::Rgba8UnormSrgb
            | wgpu::TextureFormat::Bgra8Unorm
            | wgpu::TextureFormat::Bgra8UnormSrgb
    )
}

/// The depth-stencil format: `Depth32FloatStencil8` with float depth, else
/// [`DEPTH_STENCIL_FORMAT`].
pub(crate) fn depth_stencil_format(float_depth: bool) -> wgpu::TextureFormat {
    if float_depth {
        wgpu::TextureFormat::Depth32FloatStencil8
    } else {
        DEPTH_STENCIL_FORMAT
    }
}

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
    /// use speculum_wgpu::low_level::DepthOrder;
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
