//! Glossy mirrors (`roughness > 0`), drawn as the texture technique draws
//! them in every technique: the mirror reads its reflection's colour and
//! depth and filters them by its GGX lobe (`glossy.wgsl`; the same filter in f64 is the core's
//! [`speculum::glossy_tap`], with its formulas).
//!
//! ```text
//! per mirror fragment x (N = speculum::glossy_taps(roughness).count taps, u_i the Hammersley set):
//!   s   = 1 / |p - x|, p = unproject(the reflection's depth at x's texel); 0 at the far depth
//!   l_i = reflect(v, m_i), m_i ~ VNDF(v, u_i), alpha = roughness^2;  w_i = G1(l_i)
//!   c   = reflectance * sum_i w_i bilinear(T (s x + l_i, s)) / N + (1 - mix) * S
//! T         = projective_texture_matrix_rect(C.projection * C.view, viewport, C.scissor)
//! unproject = (crop(C.scissor) * C's block projection * C.view)^-1    NDC -> world
//! prefiltered (roughness > 0.25): each tap read from the reflection's pyramid
//!             (crate::technique::pyramid) blurred over its share of the lobe
//! ```
//!
//! What this module adds to [`crate::technique::texture`]: the check of
//! which scenes and options it draws, the passes that lie in a glossy
//! mirror's reflection ([`reflected`]: the other techniques have the
//! texture technique render those, [`crate::technique::drawing::GlossyReflections`]),
//! the filter's uniforms and its bind group (the reflection's colour, the
//! mirror's surface, the uniforms and the reflection's depth aspect).

use speculum::glam::{DMat4, Mat4};
use speculum::plan::Plan;
use speculum::{MAX_GLOSSY_TAPS, glossy_taps, hammersley, vndf_disc_point};
use speculum_scene::Scene;

use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::gpu::target::RenderTarget;
use crate::options::GlossyFilter;
use crate::prepare::drawables::SceneDrawables;
use crate::prepare::layout::DrawableLayout;
use crate::technique::pyramid::Pyramid;
use crate::technique::recording::Recording;

/// `GlossyUniforms` in `glossy.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct GlossyUniforms {
    matrix: [f32; 16],
    unproject: [f32; 16],
    params: [f32; 4],
    size: [u32; 4],
    atlas: [u32; 4],
    disc: [[f32; 4]; 8],
}

/// How many taps the fixed-radius blur takes (a measurement switch,
/// [`GlossyFilter::FixedRadius`]): enough for a disc of 64 pixels.
const FIXED_TAPS: u32 = 64;

impl GlossyUniforms {
    /// The uniforms of a mirror of `roughness` showing a `width` x `height`
    /// reflection: `matrix` takes world points to its texture coordinates,
    /// `clip` (the projection and view it was drawn with) world points to its
    /// clip space, `far` is its cleared depth, `filter` the filter; `pyramid`
    /// the levels and rounded base size of its pyramid where its taps are
    /// prefiltered ([`prefilters`]), `None` for point taps (16 of them where
    /// the roughness asked for prefiltered ones and the pyramid did not fit).
    /// `None` when `clip` has no inverse.
    pub(crate) fn new(
        matrix: Mat4,
        clip: Mat4,
        far: f32,
        roughness: f32,
        filter: GlossyFilter,
        (width, height): (u32, u32),
        pyramid: Option<(u32, (u32, u32))>,
    ) -> Option<GlossyUniforms> {
        let clip = DMat4::from_cols_array(&clip.to_cols_array().map(f64::from));
        let det = clip.determinant();
        if det == 0.0 || det.is_nan() {
            return None;
        }
        let unproject = clip.inverse().as_mat4();
        if !unproject.is_finite() {
            return None;
        }
        let taps = glossy_taps(f64::from(roughness));
        // The lobe's width is measured with the most point taps.
        let count = match (filter, pyramid) {
            (GlossyFilter::FixedRadius(_), _) => FIXED_TAPS,
            (GlossyFilter::Width, _) => MAX_GLOSSY_TAPS,
            (_, Some(_)) => taps.count,
            (_, None) if taps.prefiltered => MAX_GLOSSY_TAPS,
            (_, None) => taps.count,
        };
        // No levels: the taps are read at points.
        let (levels, atlas) = pyramid.unwrap_or((0, (0, 0)));
        let (mode, radius) = match filter {
            GlossyFilter::Lobe => (0.0, 0.0),
            GlossyFilter::FixedRadius(r) => (1.0, r),
            GlossyFilter::Width => (2.0, 0.0),
        };
        Some(GlossyUniforms {
            matrix: matrix.to_cols_array(),
            unproject: unproject.to_cols_array(),
            params: [roughness * roughness, radius, far, mode],
            size: [width, height, count, levels],
            atlas: [atlas.0, atlas.1, 0, 0],
            disc: glossy_disc(count.min(MAX_GLOSSY_TAPS)),
        })
    }
}

/// The lobe's `n` taps as points of the unit disc, two per row:
/// [`speculum::vndf_disc_point`] of the Hammersley points (the shader's
/// visible-normal sampling starts there, as [`speculum::Ggx::sample_vndf`]
/// does); rows past `n` are zero.
fn glossy_disc(n: u32) -> [[f32; 4]; 8] {
    let point = |i| {
        let [x, y] = vndf_disc_point(hammersley(i, n).unwrap_or([0.0, 0.0]));
        [x as f32, y as f32]
    };
    core::array::from_fn(|row| {
        let ([a, b], [c, d]) = (point(2 * row as u32), point(2 * row as u32 + 1));
        [a, b, c, d]
    })
}

/// Whether a mirror of `roughness` drawn with `filter` reads its taps
/// prefiltered ([`speculum::glossy_taps`]; the measurement filters read
/// points).
pub(crate) fn prefilters(roughness: f32, filter: GlossyFilter) -> bool {
    filter == GlossyFilter::Lobe && glossy_taps(f64::from(roughness)).prefiltered
}

/// Refuses the glossy mirrors the renderer does not draw: magnifying ones
/// (their scattered rays start off the mirror), naming the first.
///
/// # Errors
///
/// [`GpuError::Unsupported`] for a magnifying glossy mirror.
pub(crate) fn check(scene: &Scene) -> Result<(), GpuError> {
    if let Some((j, m)) = scene
        .mirrors
        .iter()
        .enumerate()
        .find(|(_, m)| m.roughness > 0.0 && m.magnify != 0.0)
    {
        return Err(GpuError::Unsupported {
            what: format!("mirrors[{j}]"),
            reason: format!(
                "a magnifying glossy mirror (magnify {}, roughness {}) is not drawn by the GPU \
                 renderer; `speculum trace` renders it",
                m.magnify, m.roughness
            ),
        });
    }
    Ok(())
}

/// Which passes of `plan` lie in a glossy mirror's reflection: the pass of
/// each glossy mirror (`roughness > 0` in `drawables`, its surfaces
/// numbered by `layout`) and every pass below it. A technique other than
/// the texture technique draws these as the texture technique does
/// ([`crate::technique::drawing::GlossyReflections`]); all `false` when
/// no mirror is glossy.
pub(crate) fn reflected(
    plan: &Plan,
    drawables: &SceneDrawables,
    layout: DrawableLayout,
) -> Vec<bool> {
    let passes = plan.passes();
    let mut inside = vec![false; passes.len()];
    // Passes are numbered depth first: a parent comes before its children.
    for (i, pass) in passes.iter().enumerate() {
        let glossy = pass
            .surface()
            .and_then(|s| drawables.mirrors.get(layout.surface(s)))
            .is_some_and(|d| d.roughness > 0.0);
        inside[i] = glossy || pass.parent.is_some_and(|p| inside[p]);
    }
    inside
}

/// The uniform buffer of one reflection's glossy filter.
pub(crate) fn uniform_buffer(ctx: &GpuContext) -> Result<wgpu::Buffer, GpuError> {
    ctx.scoped("create glossy uniforms", |_| {
        ctx.create_buffer(&wgpu::BufferDescriptor {
            label: Some("speculum glossy mirror uniforms"),
            size: core::mem::size_of::<GlossyUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    })
}

/// The group-2 bind group of [`crate::low_level::ShaderKind::GlossyMirror`]:
/// `target`'s colour and depth, `uniforms`, mirror `m`'s surface and the
/// reflection's `pyramid` (for point taps, which never read it, the colour
/// again fills its binding).
pub(crate) fn bind_group(
    rec: &Recording<'_>,
    target: &RenderTarget,
    pyramid: Option<&Pyramid>,
    uniforms: &wgpu::Buffer,
    m: usize,
) -> Result<wgpu::BindGroup, GpuError> {
    let surface = rec.scene.surface_view(m)?;
    let depth = target.depth_view().ok_or_else(|| GpuError::InvalidInput {
        what: format!("mirror {m}'s reflection"),
        reason: "its depth cannot be bound".into(),
    })?;
    let layouts = rec.pipelines.layouts();
    rec.ctx.scoped("create glossy mirror binding", |_| {
        rec.ctx.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("speculum glossy mirror bind group"),
            layout: &layouts.glossy,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(target.resolved_view()),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(surface),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::TextureView(depth),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::TextureView(
                        pyramid.map_or(target.resolved_view(), Pyramid::view),
                    ),
                },
            ],
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uniforms_match_the_shader_layout() {
        // 2 mat4 + 3 vec4 + 8 vec4 = 304 bytes (the layout's min_binding_size).
        assert_eq!(core::mem::size_of::<GlossyUniforms>(), 304);
        assert_eq!(
            MAX_GLOSSY_TAPS, 16,
            "the disc holds two taps per vec4, eight vec4s"
        );
    }

    #[test]
    fn the_unprojection_inverts_the_clip_matrix() {
        use speculum::glam::Vec3;
        use speculum::{DepthRange, look_at, perspective};
        let view = look_at(Vec3::new(0.0, 2.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
        let clip = perspective(1.0, 1.5, 0.1, 100.0, DepthRange::ZeroToOne).unwrap() * view;
        let u = GlossyUniforms::new(
            Mat4::IDENTITY,
            clip,
            1.0,
            0.5,
            GlossyFilter::Lobe,
            (8, 4),
            Some((3, (8, 8))),
        )
        .unwrap();
        let back = Mat4::from_cols_array(&u.unproject) * clip;
        assert!(back.abs_diff_eq(Mat4::IDENTITY, 1e-4), "{back}");
        assert_eq!(u.params, [0.25, 0.0, 1.0, 0.0]);
        // Roughness 0.5: 8 taps, blurred by the pyramid's 3 levels.
        assert_eq!(u.size, [8, 4, 8, 3]);
        let taps = |roughness, filter, pyramid| {
            GlossyUniforms::new(
                Mat4::IDENTITY,
                clip,
                1.0,
                roughness,
                filter,
                (8, 4),
                pyramid,
            )
            .unwrap()
            .size
        };
        // Roughness 0.2: 16 point taps, no levels.
        assert_eq!(taps(0.2, GlossyFilter::Lobe, None), [8, 4, 16, 0]);
        // Roughness 0.5 whose pyramid did not fit: 16 point taps.
        assert_eq!(taps(0.5, GlossyFilter::Lobe, None), [8, 4, 16, 0]);
        // The measurement filters: 64 points for the fixed blur, 16 for the width.
        assert_eq!(
            taps(0.5, GlossyFilter::FixedRadius(2.0), None),
            [8, 4, 64, 0]
        );
        assert_eq!(taps(0.5, GlossyFilter::Width, None), [8, 4, 16, 0]);
        assert!(prefilters(0.5, GlossyFilter::Lobe));
        assert!(!prefilters(0.25, GlossyFilter::Lobe));
        assert!(!prefilters(0.5, GlossyFilter::Width));
        assert!(
            GlossyUniforms::new(
                Mat4::IDENTITY,
                Mat4::ZERO,
                1.0,
                0.5,
                GlossyFilter::Lobe,
                (8, 4),
                None
            )
            .is_none()
        );
    }
}
