//! Where a frame is drawn and what it drew: the caller's target and the
//! frame's report.

use speculum::plan::{Plan, Pruned};

/// Where [`crate::Renderer::draw`] draws: a view of the caller's texture
/// and the format it is viewed in.
#[derive(Debug, Clone, Copy)]
pub struct FrameTarget<'a> {
    /// A view of mip level 0 of a 2D texture with `RENDER_ATTACHMENT`.
    pub view: &'a wgpu::TextureView,
    /// The view's format: `Rgba8Unorm`, `Rgba8UnormSrgb`, `Bgra8Unorm` or
    /// `Bgra8UnormSrgb` (see [`crate::is_color_target_format`]).
    pub format: wgpu::TextureFormat,
}

impl<'a> FrameTarget<'a> {
    /// `view` in its texture's own format.
    pub fn new(view: &'a wgpu::TextureView) -> FrameTarget<'a> {
        FrameTarget {
            view,
            format: view.texture().format(),
        }
    }

    /// The target's width and height.
    pub fn size(&self) -> (u32, u32) {
        let t = self.view.texture();
        (t.width(), t.height())
    }
}

/// What one frame drew.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    /// Passes in the plan, the camera's included.
    pub passes: usize,
    /// Passes the planner left out, by reason.
    pub pruned: Pruned,
    /// The deepest reflection drawn.
    pub max_depth: usize,
    /// Whether the meshes were uploaded again for this frame's eyes (a
    /// sphere came near enough to need a finer tessellation, or went far
    /// enough for a coarser one).
    pub meshes_uploaded: bool,
    /// Whether the frame's render passes were timed: read the times with
    /// [`crate::Renderer::read_timings`] after submitting the encoder.
    pub timed: bool,
    /// Passes of the plan not drawn because their mirror passed no sample
    /// when it was last marked, with their subtrees
    /// ([`crate::RenderOptions::occlusion_queries`]); 0 without them.
    pub skipped: usize,
    /// The plan the frame drew: its passes (mirror path, view, scissor,
    /// stencil reference, pixels, weight) and what was pruned.
    pub plan: Plan,
}
