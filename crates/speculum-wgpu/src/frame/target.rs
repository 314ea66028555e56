//! Where a frame is drawn and what it drew: the caller's target and the
//! frame's report.

use speculum::plan::{Plan, Pruned, StereoPlan};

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

/// Where [`crate::Renderer::draw_stereo`] draws the two eyes.
#[derive(Debug, Clone, Copy)]
pub enum StereoTarget<'a> {
    /// One target per eye, `[left, right]`, each as [`FrameTarget`] asks,
    /// of one size and format.
    Views([FrameTarget<'a>; 2]),
    /// The two layers of one 2D texture (`depth_or_array_layers == 2`,
    /// single-sample, `RENDER_ATTACHMENT`, a [`FrameTarget`] format): layer
    /// 0 the left eye, layer 1 the right, as a headset's swapchain image.
    /// With [`crate::RenderOptions::msaa`] 4 it also needs `COPY_DST`: each
    /// eye is resolved into a texture of the renderer's and copied into its
    /// layer (a resolve straight into a layer's view was seen to land in
    /// layer 0 on lavapipe).
    Layers(&'a wgpu::Texture),
}

/// How a stereo frame was drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StereoMode {
    /// Each eye in its own render passes, left first, into one encoder:
    /// the plan made once for both eyes, the scene's meshes and uploads
    /// shared, the drawing done twice. Every stereo frame that
    /// [`StereoMode::Multiview`] does not draw.
    PerEye,
    /// Both eyes in one render pass into the two layers of a
    /// [`StereoTarget::Layers`] texture, with `wgpu::Features::MULTIVIEW`:
    /// each draw runs once for both layers, each layer with its eye's pass
    /// blocks; the left eye's plan is walked, each pass drawn in the
    /// rectangle holding both eyes' scissors and culled by both eyes'
    /// frusta. Each layer then holds, byte for byte, what
    /// [`StereoMode::PerEye`] draws there. Drawn only where all hold, else
    /// per eye:
    ///
    /// - the target is [`StereoTarget::Layers`] (two views are two
    ///   attachments, and a multiview pass draws the layers of one);
    /// - the device has `MULTIVIEW` ([`crate::Capabilities::multiview`]:
    ///   Vulkan, Metal, DX12; not wgpu's native GL; on lavapipe only when
    ///   asked for with [`crate::MultiviewRequest::Always`], see
    ///   [`crate::MultiviewRequest::Auto`]);
    /// - one sample ([`crate::RenderOptions::msaa`] 1: the multisampled
    ///   attachment and its resolve are single-layer);
    /// - a technique of one render pass: not [`crate::Technique::Texture`],
    ///   which renders each reflection in a render pass of its own texture;
    /// - no glossy mirror (roughness > 0) in the plan: its reflection is
    ///   rendered into a texture first, as the texture technique does;
    /// - both eyes' plans have the same passes (tree, paths, stencil
    ///   references, windings, occluded surfaces) and the technique walks
    ///   them alike (the clip-plane technique's back-to-front orders, the
    ///   stencil-first bases), with every sphere at the same level of
    ///   detail in both eyes' passes: one walk of the left eye's plan then
    ///   draws the right eye's too.
    Multiview,
}

/// What one stereo frame drew.
#[derive(Debug, Clone, PartialEq)]
pub struct StereoReport {
    /// Each eye's frame, `[left, right]`: its passes are the eye's plan
    /// ([`StereoPlan::eye_plan`]).
    pub eyes: [FrameReport; 2],
    /// The pair's plan: one tree of passes with both eyes' shares.
    pub plan: StereoPlan,
    /// How the frame was drawn.
    pub mode: StereoMode,
    /// Whether the device has `wgpu::Features::MULTIVIEW`
    /// ([`crate::Capabilities::multiview`], requested wherever the adapter
    /// offers it), which [`StereoMode::Multiview`] draws with.
    pub multiview_offered: bool,
}
