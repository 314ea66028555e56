//! Plain data that says how frames are drawn: the technique, the clipping
//! method, the per-frame options and how curved surfaces are drawn.
//!
//! ```text
//! Technique       stencil | texture | background | clip-planes | stencil-first
//! ClipMethod      oblique near plane | hardware clip distance
//! RenderOptions   technique, size overrides, max_bounces, msaa, clip, cull, scissor, occlusion,
//!                 occlusion queries, profile, overlay
//! Overlay         the depth false colours, or one pass isolated
//! CurvedOptions   how sphere mirrors and water are drawn, given when a scene is prepared:
//!                 the method, the refinement of virtual vertices (max_edge), mesh hierarchies
//!                 for ray casting
//! ```

/// How mirrors are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Technique {
    /// Recursive stencil masking (depth-count scheme), one render target.
    #[default]
    Stencil,
    /// Each reflection rendered into its own texture and projected onto its
    /// mirror, children first.
    Texture,
    /// The lecture's background-fill technique: only for one level of
    /// non-overlapping mirrors.
    Background,
    /// No stencil: each reflection clipped by hardware clip distances to
    /// its mirror's portal cone, passes composed deepest first. Needs
    /// `Features::CLIP_DISTANCES`, windows of at most 7 edges and children
    /// of one pass apart on screen (see module `clip_planes`).
    ClipPlanes,
    /// The stencil technique with every first-level mirror drawn into the
    /// stencil (its own reference) before any reflected scene, the stencil
    /// test on for each whole reflected scene.
    StencilFirst,
}

impl Technique {
    /// Every technique, in the order the documentation lists them.
    ///
    /// ```
    /// use speculum_wgpu::Technique;
    ///
    /// let names: Vec<&str> = Technique::ALL.iter().map(|t| t.name()).collect();
    /// assert_eq!(
    ///     names,
    ///     ["stencil", "texture", "background", "clip-planes", "stencil-first"]
    /// );
    /// ```
    pub const ALL: [Technique; 5] = [
        Technique::Stencil,
        Technique::Texture,
        Technique::Background,
        Technique::ClipPlanes,
        Technique::StencilFirst,
    ];

    /// The name used in messages and on the command line; [`str::parse`]
    /// takes it back.
    ///
    /// ```
    /// use speculum_wgpu::Technique;
    ///
    /// assert_eq!(Technique::ClipPlanes.name(), "clip-planes");
    /// assert_eq!("clip-planes".parse(), Ok(Technique::ClipPlanes));
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Technique::Stencil => "stencil",
            Technique::Texture => "texture",
            Technique::Background => "background",
            Technique::ClipPlanes => "clip-planes",
            Technique::StencilFirst => "stencil-first",
        }
    }
}

impl core::str::FromStr for Technique {
    type Err = ParseTechniqueError;

    /// The technique whose [`Technique::name`] is `s` exactly (no other
    /// spelling, case or surrounding space).
    ///
    /// ```
    /// use speculum_wgpu::Technique;
    ///
    /// assert_eq!("stencil-first".parse::<Technique>(), Ok(Technique::StencilFirst));
    /// let e = "Stencil".parse::<Technique>().unwrap_err();
    /// assert_eq!(
    ///     e.to_string(),
    ///     "unknown technique \"Stencil\": expected one of stencil, texture, background, \
    ///      clip-planes, stencil-first"
    /// );
    /// ```
    fn from_str(s: &str) -> Result<Technique, ParseTechniqueError> {
        Technique::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| ParseTechniqueError {
                value: s.to_owned(),
            })
    }
}

/// A string that names no [`Technique`] (see its `FromStr`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseTechniqueError {
    /// The string given.
    pub value: String,
}

impl core::fmt::Display for ParseTechniqueError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "unknown technique {:?}: expected one of ", self.value)?;
        for (i, t) in Technique::ALL.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(t.name())?;
        }
        Ok(())
    }
}

impl core::error::Error for ParseTechniqueError {}

/// How reflected geometry is clipped at the mirror plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ClipMethod {
    /// Lengyel's oblique near plane (the plan's projections): works everywhere.
    #[default]
    ObliqueNearPlane,
    /// A hardware clip distance with the camera's projection; needs
    /// `Features::CLIP_DISTANCES`.
    ClipDistances,
}

/// How a frame is drawn: by [`crate::render_scene`] (which also takes the
/// image size from here) and by [`crate::Renderer::draw`] (which draws at
/// its target's size and refuses a `width` or `height` that differs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// The technique.
    pub technique: Technique,
    /// Image width, overriding the scene's (the vertical fov is kept).
    pub width: Option<u32>,
    /// Image height, overriding the scene's.
    pub height: Option<u32>,
    /// Overrides the scene's `max_bounces`.
    pub max_bounces: Option<u32>,
    /// Samples per pixel: 1 or 4.
    pub msaa: u32,
    /// Clipping at the mirror plane.
    pub clip: ClipMethod,
    /// Cull each pass's objects to its portal frustum.
    pub cull: bool,
    /// Restrict each pass to its scissor rectangle.
    pub scissor: bool,
    /// Prune the passes whose mirror the scene's boxes hide at every pixel
    /// centre ([`speculum::plan::plan_with_occluders`]): the image is the
    /// same, the hidden reflections are not drawn. Only boxes occlude here
    /// (a sphere is drawn as a tessellation inside the true sphere, which
    /// may show a pixel the true sphere hides), and only with `msaa` 1 (the
    /// planner decides at pixel centres; samples elsewhere may see past an
    /// occluder's edge). `speculum plan` also counts spheres.
    pub occlusion: bool,
    /// Between frames (stencil technique only): each reflection's mirror
    /// mark counts its samples in an occlusion query, and a reflection
    /// whose mirror passed none when it was last marked draws only its
    /// mirror (as a mirror without a reflection) and skips its content and
    /// its subtree ([`crate::FrameReport::skipped`]). The results are one
    /// to three frames old (as many as are in flight): a mirror that comes
    /// into view shows black (or its shiny surface alone) for its first one
    /// to three frames, then its reflection. The results are read back when
    /// each frame's encoder is submitted: a frame drawn while three earlier
    /// ones are unsubmitted counts and skips nothing, and an encoder dropped
    /// unsubmitted costs its buffer for 16 draws. One camera per prepared
    /// scene (the results are the last frames', whatever their camera).
    /// [`crate::render_scene`] never uses them (one frame).
    pub occlusion_queries: bool,
    /// Collect GPU timings (where the adapter has timestamp queries).
    pub profile: bool,
    /// A debug view drawn by the passes themselves ([`Overlay`]); none by
    /// default.
    pub overlay: Overlay,
}

/// A debug view of a frame, drawn by the renderer's own passes (the same
/// stencil, depth, clipping and scissor as the image), not painted after.
///
/// ```text
/// None         the image
/// Depth        every colour a pass draws itself (objects, back faces, fills, mirrors without
///              a reflection, shiny surfaces) replaced by Overlay::depth_color(its depth), the
///              weights of reflections made 1: each pixel shows the depth of the pass that
///              drew it (the stencil technique's stencil value there)
/// Isolate(id)  pass `id` as in the image, every other pass's own colours times
///              Overlay::DIM (the weights of reflections unchanged)
/// ```
///
/// Curved surfaces drawn by virtual vertices are left as they are (they
/// are not passes of the plan); ray-cast ones take their pass's colour.
///
/// ```
/// use speculum_wgpu::Overlay;
/// assert_eq!(Overlay::depth_color(0), [0.4, 0.4, 0.4]);
/// assert_ne!(Overlay::depth_color(1), Overlay::depth_color(2));
/// // Depths past the palette share its last colour.
/// assert_eq!(Overlay::depth_color(99), Overlay::depth_color(Overlay::PALETTE.len() - 1));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Overlay {
    /// The image.
    #[default]
    None,
    /// Each pixel in the false colour of the depth of the pass that drew it.
    Depth,
    /// Pass `id` of the frame's plan as in the image, the others dimmed (an
    /// id the plan does not have dims every pass). In a stereo frame, `id`
    /// is a pass of the pair's plan ([`crate::StereoReport::plan`]).
    Isolate(usize),
}

impl Overlay {
    /// The false colours of depths 0, 1, 2, ... (linear RGB, each channel a
    /// multiple of 0.2, so exactly `51 k` in 8 bits); deeper passes share
    /// the last.
    pub const PALETTE: [[f32; 3]; 9] = [
        [0.4, 0.4, 0.4],
        [0.2, 0.4, 1.0],
        [0.2, 0.8, 0.2],
        [1.0, 0.8, 0.0],
        [1.0, 0.4, 0.0],
        [0.8, 0.0, 0.0],
        [0.8, 0.2, 0.8],
        [0.0, 0.8, 0.8],
        [1.0, 1.0, 1.0],
    ];

    /// What the passes other than the isolated one keep of their colours.
    pub const DIM: f32 = 0.2;

    /// The false colour of reflection depth `depth`.
    pub fn depth_color(depth: usize) -> [f32; 3] {
        Self::PALETTE[depth.min(Self::PALETTE.len() - 1)]
    }

    /// `(colour, amount, dim)` of the colours pass `id` at `depth` draws
    /// ([`crate::low_level::PassUniforms::with_overlay`]).
    pub fn for_pass(self, id: usize, depth: usize) -> ([f32; 3], f32, f32) {
        match self {
            Overlay::None => ([0.0; 3], 0.0, 1.0),
            Overlay::Depth => (Self::depth_color(depth), 1.0, 1.0),
            Overlay::Isolate(chosen) if chosen == id => ([0.0; 3], 0.0, 1.0),
            Overlay::Isolate(_) => ([0.0; 3], 0.0, Self::DIM),
        }
    }

    /// `(colour, amount, dim)` of the background fills a pass at `depth`
    /// with children `children` draws for them before they draw (the
    /// children's depth; under isolation undimmed when the isolated pass is
    /// one of them, so its siblings' fills are then undimmed too).
    pub fn for_children(self, children: &[usize], depth: usize) -> ([f32; 3], f32, f32) {
        match self {
            Overlay::None => ([0.0; 3], 0.0, 1.0),
            Overlay::Depth => (Self::depth_color(depth + 1), 1.0, 1.0),
            Overlay::Isolate(chosen) if children.contains(&chosen) => ([0.0; 3], 0.0, 1.0),
            Overlay::Isolate(_) => ([0.0; 3], 0.0, Self::DIM),
        }
    }

    /// `color` drawn by pass `id` at `depth` under the overlay, as the
    /// shaders compute it: `mix(color, overlay colour, amount) * dim`;
    /// `color` itself without an overlay.
    pub fn apply(self, id: usize, depth: usize, color: [f32; 3]) -> [f32; 3] {
        let (o, amount, dim) = self.for_pass(id, depth);
        if amount == 0.0 && dim == 1.0 {
            return color;
        }
        [0, 1, 2].map(|c| (color[c] * (1.0 - amount) + o[c] * amount) * dim)
    }

    /// The name used in messages and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Overlay::None => "none",
            Overlay::Depth => "depth",
            Overlay::Isolate(_) => "isolate",
        }
    }
}

/// How the texture technique filters a glossy mirror's reflection: a
/// switch for measuring the filter (`examples/glossy_error.rs`), set on a
/// prepared scene with [`crate::PreparedScene::set_glossy_filter`].
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum GlossyFilter {
    /// The GGX lobe, widened by the reflected distance and the angle of
    /// view (`glossy.wgsl`, [`speculum::glossy_tap`]), its taps read at
    /// points or prefiltered as [`speculum::glossy_taps`] says.
    #[default]
    Lobe,
    /// The usual approach: a disc of this radius in pixels (64 points),
    /// the same at every pixel, unweighted.
    FixedRadius(f32),
    /// Not an image: each glossy mirror pixel's red is the lobe's width,
    /// the weighted mean distance of 16 point taps from the pixel in
    /// pixels, divided by 64 (clamped to 1): what a fixed blur is matched
    /// to.
    Width,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            technique: Technique::Stencil,
            width: None,
            height: None,
            max_bounces: None,
            msaa: 1,
            clip: ClipMethod::ObliqueNearPlane,
            cull: true,
            scissor: true,
            occlusion: true,
            occlusion_queries: false,
            profile: false,
            overlay: Overlay::None,
        }
    }
}

/// How sphere mirrors and water surfaces are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CurvedMethod {
    /// [`CurvedMethod::VirtualVertex`] where it applies (see
    /// `prepare::virtual_vertex`, "Scope"), [`CurvedMethod::RayCast`]
    /// elsewhere.
    #[default]
    Auto,
    /// The reflected (refracted) objects drawn with each
    /// vertex at its virtual vertex. Only for the stencil technique, one
    /// convex sphere mirror or water surface, no planar mirrors, and an
    /// adapter with clip distances; other scenes are refused.
    VirtualVertex,
    /// `prepare::raycast`: each pixel of the surface ray cast
    /// exactly; every technique, any mix of surfaces, concave mirrors.
    RayCast,
}

impl CurvedMethod {
    /// The name used in messages and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            CurvedMethod::Auto => "auto",
            CurvedMethod::VirtualVertex => "virtual-vertex",
            CurvedMethod::RayCast => "ray-cast",
        }
    }
}

/// How sphere mirrors and water surfaces are drawn, and how finely
/// geometry drawn through them by virtual vertices is tessellated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvedOptions {
    /// The longest edge of refined geometry, as a fraction of the surface's
    /// size (a sphere mirror's radius, a water rectangle's larger half
    /// side); positive and finite. Used by [`CurvedMethod::VirtualVertex`].
    pub max_edge: f32,
    /// The method.
    pub method: CurvedMethod,
    /// Ray casting walks each mesh through a bounding volume hierarchy
    /// (default `true`); `false` tests every triangle of a mesh for every
    /// ray, the same image more slowly (for comparison, as in the benches).
    pub mesh_hierarchy: bool,
}

impl CurvedOptions {
    /// The default method with refined edges of at most `max_edge`.
    pub fn with_max_edge(max_edge: f32) -> CurvedOptions {
        CurvedOptions {
            max_edge,
            ..CurvedOptions::default()
        }
    }
}

impl Default for CurvedOptions {
    /// `max_edge` 0.25: four times finer than the coarsest setting (1.0)
    /// at which every non-edge pixel of the test scenes was still within
    /// 3/255 of the reference tracer (see `tests/curved.rs`); the method
    /// [`CurvedMethod::Auto`], with mesh hierarchies.
    fn default() -> Self {
        CurvedOptions {
            max_edge: 0.25,
            method: CurvedMethod::Auto,
            mesh_hierarchy: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_technique_parses_from_its_name_and_nothing_else_does() {
        // The five names as the command line documents them (DESIGN.md),
        // written out here rather than taken from `name`.
        let expected = [
            ("stencil", Technique::Stencil),
            ("texture", Technique::Texture),
            ("background", Technique::Background),
            ("clip-planes", Technique::ClipPlanes),
            ("stencil-first", Technique::StencilFirst),
        ];
        assert_eq!(Technique::ALL, expected.map(|(_, t)| t));
        for (name, technique) in expected {
            assert_eq!(name.parse::<Technique>(), Ok(technique), "{name}");
            assert_eq!(technique.name(), name);
        }
        for bad in [
            "",
            "Stencil",
            " stencil",
            "stencil ",
            "clip_planes",
            "clipplanes",
            "stencil-",
            "textures",
            "none",
        ] {
            let e = bad.parse::<Technique>().unwrap_err();
            assert_eq!(e.value, bad);
            let message = e.to_string();
            assert!(message.contains(&format!("{bad:?}")), "{message}");
            for (name, _) in expected {
                assert!(message.contains(name), "{message} lacks {name}");
            }
        }
    }
}
