//! The uniform blocks the shaders read: one per pass (camera, clip plane,
//! shading) and one per drawable (colours), laid out as in `scene.wgsl`.
//!
//! ```text
//! group 0 binding 0   PassUniforms    dynamic offset = pass index * stride
//! group 1 binding 0   ObjectUniforms  dynamic offset = drawable index * stride
//! stride = round_up(size_of block, min_uniform_buffer_offset_alignment)
//! ```

use speculum::glam::{Mat4, Vec4};

use speculum_scene::Shading;

/// The per-pass block, laid out as `PassUniforms` in `scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PassUniforms {
    /// World to view, column-major.
    pub view: [[f32; 4]; 4],
    /// View to clip (z / w in [0, 1]), column-major.
    pub projection: [[f32; 4]; 4],
    /// World-space clip plane `(n, d)`, kept side positive.
    pub clip_plane: [f32; 4],
    /// Direction to the light in xyz, ambient in w.
    pub light: [f32; 4],
    /// x: 0 unlit, 1 lambert.
    pub mode: [u32; 4],
    /// Linear RGB of pixels that show nothing, in xyz; written by the
    /// region fill ([`crate::low_level::Recorder::fill_background`]).
    pub background: [f32; 4],
    /// Further world-space clip planes `(n, d)` (kept side positive), clip
    /// distances 1 to 7 after [`PassUniforms::clip_plane`]; unused ones are
    /// [`PassUniforms::NO_CLIP`]. Set by the clip-plane technique.
    pub extra_clip: [[f32; 4]; PassUniforms::EXTRA_CLIP_PLANES],
    /// The curved surface of a sphere-mirror or water draw (module
    /// `curved`), unused by other draws:
    ///
    /// ```text
    /// sphere mirror   [0] = (centre, radius), [1] = (eye, 0), [2] unused
    /// water           [0] = (unit normal, d) of the interface plane,
    ///                 [1] = (eye, 0), [2] = (n1 on the eye's side, n2 on the other, 0, 0)
    /// ```
    pub curved: [[f32; 4]; 3],
    /// The pass's eye in xyz (the virtual eye of a reflection pass) and in
    /// w how many reflections lie before the pass (its depth): the ray-cast
    /// curved surfaces (module `raycast`) start their rays here.
    pub eye: [f32; 4],
    /// The debug overlay ([`crate::Overlay`]): a false colour in xyz and in
    /// w how much of it replaces the colours the pass draws itself (the
    /// weights of its reflections become neutral as much); zero: none.
    pub overlay: [f32; 4],
    /// x: the factor of the colours the pass draws itself (1; less for a
    /// pass dimmed around an isolated one); y: the factor of the background
    /// fills it draws for its children.
    pub dim: [f32; 4],
    /// The overlay of the background fills the pass draws for its children
    /// (their windows, before they draw): a false colour in xyz, in w how
    /// much of it replaces the background.
    pub fill: [f32; 4],
}

impl PassUniforms {
    /// The clip plane that keeps everything: `dot((0,0,0,1), (p, 1)) = 1 > 0`.
    pub const NO_CLIP: Vec4 = Vec4::new(0.0, 0.0, 0.0, 1.0);

    /// How many planes [`PassUniforms::extra_clip`] holds: with
    /// `clip_plane`, [`speculum::MAX_CLIP_DISTANCES`] in all.
    pub const EXTRA_CLIP_PLANES: usize = speculum::MAX_CLIP_DISTANCES - 1;

    /// The block for one pass. `clip_plane` is the world-space plane
    /// `(n, d)` whose positive side is kept; it takes effect only in
    /// pipelines built with clip distances.
    pub fn new(view: Mat4, projection: Mat4, clip_plane: Option<Vec4>, shading: &Shading) -> Self {
        let (light, mode) = match *shading {
            Shading::Unlit => ([0.0, 1.0, 0.0, 1.0], 0),
            Shading::Lambert(light) => {
                (light.direction_to_light.extend(light.ambient).to_array(), 1)
            }
        };
        PassUniforms {
            view: view.to_cols_array_2d(),
            projection: projection.to_cols_array_2d(),
            clip_plane: clip_plane.unwrap_or(Self::NO_CLIP).to_array(),
            light,
            mode: [mode, 0, 0, 0],
            background: [0.0, 0.0, 0.0, 1.0],
            extra_clip: [Self::NO_CLIP.to_array(); Self::EXTRA_CLIP_PLANES],
            curved: [[0.0; 4]; 3],
            eye: [0.0; 4],
            overlay: [0.0; 4],
            dim: [1.0; 4],
            fill: [0.0; 4],
        }
    }

    /// The same block under an overlay: `own` = (colour, amount, dim) of
    /// what the pass draws (the colour replacing `amount`, 0 to 1, then
    /// everything times `dim`), `fills` the same for the background fills
    /// it draws for its children ([`crate::Overlay::for_pass`],
    /// [`crate::Overlay::for_children`]).
    pub fn with_overlay(mut self, own: ([f32; 3], f32, f32), fills: ([f32; 3], f32, f32)) -> Self {
        let (color, amount, dim) = own;
        self.overlay = [color[0], color[1], color[2], amount];
        let (fill, fill_amount, fill_dim) = fills;
        self.fill = [fill[0], fill[1], fill[2], fill_amount];
        self.dim = [dim, fill_dim, 1.0, 1.0];
        self
    }

    /// The same block with the pass's `eye` and `depth` (reflections
    /// before it), see [`PassUniforms::eye`].
    pub fn with_eye(mut self, eye: speculum::glam::Vec3, depth: usize) -> Self {
        self.eye = eye.extend(depth as f32).to_array();
        self
    }

    /// The same block with the curved-surface parameters `curved` (see
    /// [`PassUniforms::curved`]).
    pub fn with_curved(mut self, curved: [[f32; 4]; 3]) -> Self {
        self.curved = curved;
        self
    }

    /// The same block clipped by `planes` (at most
    /// [`speculum::MAX_CLIP_DISTANCES`], kept side positive): the first
    /// becomes `clip_plane`, the rest `extra_clip`; missing ones keep
    /// everything. `None` when there are too many.
    pub fn with_clip_planes(mut self, planes: &[Vec4]) -> Option<Self> {
        if planes.len() > speculum::MAX_CLIP_DISTANCES {
            return None;
        }
        let mut all = [Self::NO_CLIP.to_array(); speculum::MAX_CLIP_DISTANCES];
        for (slot, p) in all.iter_mut().zip(planes) {
            *slot = p.to_array();
        }
        self.clip_plane = all[0];
        self.extra_clip.copy_from_slice(&all[1..]);
        Some(self)
    }

    /// The same block with `background` as the colour of the region fill.
    pub fn with_background(mut self, background: [f32; 3]) -> Self {
        self.background = [background[0], background[1], background[2], 1.0];
        self
    }
}

/// The per-drawable block, laid out as `ObjectUniforms` in `scene.wgsl`.
///
/// ```text
/// color           front colour; for a mirror the weight of its reflection
///                 (reflectance, or mix * reflectance for a shiny mirror)
/// back_color      back-face colour of the mirror shaders (black)
/// surface         a shiny mirror's surface: rgb its base colour (colour surfaces),
///                 w its weight 1 - mix (0: no surface)
/// uv_u, uv_v      u = dot(uv_u.xyz, p) + uv_u.w, v likewise (speculum_scene::Surface)
/// flags           x: 1 when the base is the surface texture (group 2 binding 2);
///                 y: 1 when `color` is the weight of a reflection, 2 when it fills a
///                 reflection's window with the background
/// ```
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ObjectUniforms {
    /// Front colour, linear RGB in xyz.
    pub color: [f32; 4],
    /// Back-face colour (mirror shaders only).
    pub back_color: [f32; 4],
    /// A shiny mirror's base colour in xyz and its surface weight
    /// `1 - mix` in w; all zero without a surface.
    pub surface: [f32; 4],
    /// The surface's `u` as an affine form of the world point.
    pub uv_u: [f32; 4],
    /// The surface's `v` as an affine form of the world point.
    pub uv_v: [f32; 4],
    /// x: 1 when the surface's base is its texture, 0 otherwise; y: 1 when
    /// `color` is the weight of a reflection (neutral under the depth
    /// overlay, [`crate::Overlay::Depth`]).
    pub flags: [u32; 4],
}

impl ObjectUniforms {
    /// A drawable with `color` in front and black behind, without a surface.
    pub fn new(color: [f32; 3]) -> Self {
        ObjectUniforms {
            color: [color[0], color[1], color[2], 1.0],
            back_color: [0.0, 0.0, 0.0, 1.0],
            surface: [0.0; 4],
            uv_u: [0.0; 4],
            uv_v: [0.0; 4],
            flags: [0; 4],
        }
    }

    /// The same block with a shiny mirror's `surface`: its weight
    /// `1 - mix`, its uv map and its base (colour, or the texture flag).
    pub fn with_surface(mut self, surface: &speculum_scene::Surface) -> Self {
        let (rgb, textured) = match &surface.base {
            speculum_scene::SurfaceBase::Color(c) => (c.to_array(), 0),
            speculum_scene::SurfaceBase::Texture(_) => ([0.0; 3], 1),
        };
        self.surface = [rgb[0], rgb[1], rgb[2], 1.0 - surface.mix];
        self.uv_u = surface.uv_u.to_array();
        self.uv_v = surface.uv_v.to_array();
        self.flags[0] = textured;
        self
    }

    /// The same block marked as the weight of a reflection (`flags.y`).
    pub fn as_weight(mut self) -> Self {
        self.flags[1] = 1;
        self
    }

    /// The same block marked as a window fill (`flags.y`): drawn for a
    /// child pass by its parent, overlaid as the child's fills.
    pub fn as_window_fill(mut self) -> Self {
        self.flags[1] = 2;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_match_the_wgsl_layout_sizes() {
        // WGSL uniform layout: two mat4x4<f32> (64 bytes each), four
        // 16-byte vectors, array<vec4<f32>, 7> (112 bytes), then
        // array<vec4<f32>, 3> (48 bytes), four vec4<f32> = 416 bytes;
        // ObjectUniforms is five vec4<f32> and one vec4<u32> = 96 bytes.
        assert_eq!(core::mem::size_of::<PassUniforms>(), 416);
        assert_eq!(core::mem::size_of::<ObjectUniforms>(), 96);
    }
}
