//! The WGSL sources, assembled from the shader files beside this module.
//!
//! ```text
//! scene.wgsl + raycast.wgsl + glossy.wgsl  always (objects, mirrors, depth reset, textures,
//!                                          surfaces, ray casting, glossy mirrors)
//! + curved.wgsl                            with hardware clip distances (virtual vertices)
//! //!CLIP_* markers                        the clip-distance outputs, or nothing
//! //!SAMPLE_AT                             per-sample interpolation of the ray-cast shader
//! //!PASS_UNIFORMS                         the pass block: one uniform (pass_u, binding 0), or
//!                                          in the multiview variant the left eye's (binding 0)
//!                                          and the right eye's (binding 1) with pass_u a
//!                                          private copy of the view's
//! //!VIEW_INDEX, //!VIEW_PASS              each entry point's first parameter and first line:
//!                                          @builtin(view_index) and pass_u set from it
//!                                          (multiview), or nothing
//! ```
//!
//! Each marker is a line of its own (a `//!` line is a WGSL line comment,
//! so an unreplaced marker is ignored by the compiler, and the tests look
//! for none).

const SCENE_WGSL: &str = include_str!("shaders/scene.wgsl");
const CURVED_WGSL: &str = include_str!("shaders/curved.wgsl");
const RAYCAST_WGSL: &str = include_str!("shaders/raycast.wgsl");
const GLOSSY_WGSL: &str = include_str!("shaders/glossy.wgsl");

/// The pass block of the single-view variants.
const PASS_UNIFORMS: &str = "@group(0) @binding(0) var<uniform> pass_u: PassUniforms;";

/// The pass blocks of the multiview variant: each eye's block of the same
/// plan pass, and the one the invocation's view draws with.
const MULTIVIEW_PASS_UNIFORMS: &str = "\
@group(0) @binding(0) var<uniform> pass_left: PassUniforms;
@group(0) @binding(1) var<uniform> pass_right: PassUniforms;
var<private> pass_u: PassUniforms;
fn view_pass(view: u32) -> PassUniforms {
    if view == 0u {
        return pass_left;
    }
    return pass_right;
}";

/// The WGSL source, with or without hardware clip distances (the curved
/// draws' entry points, `curved.wgsl`, only with them).
pub fn scene_shader_source(clip_distances: bool) -> String {
    shader_source(clip_distances, false, false)
}

/// [`scene_shader_source`] with the ray-cast fragment shader run per sample
/// (`@interpolate(perspective, sample)`): for [`crate::low_level::ShaderKind::RayCast`] into
/// multisampled targets on devices with sample-rate shading
/// ([`crate::Capabilities::sample_shading`]).
pub fn sampled_shader_source(clip_distances: bool) -> String {
    shader_source(clip_distances, true, false)
}

/// [`scene_shader_source`] for multiview render passes of two views
/// ([`crate::low_level::PipelineKey::multiview`]): group 0 holds the left
/// eye's pass block at binding 0 and the right eye's at binding 1, and
/// every entry point draws with the block of its `@builtin(view_index)`.
/// Needs `Features::MULTIVIEW`.
pub fn multiview_shader_source(clip_distances: bool) -> String {
    shader_source(clip_distances, false, true)
}

pub(crate) fn shader_source(clip_distances: bool, sampled: bool, multiview: bool) -> String {
    let (enable, member, write) = if clip_distances {
        (
            "enable clip_distances;",
            "@builtin(clip_distances) clip: array<f32, 8>,",
            "out.clip[0] = dot(pass_u.clip_plane, world); \
             for (var i = 0u; i < 7u; i++) { out.clip[i + 1u] = dot(pass_u.extra_clip[i], world); }",
        )
    } else {
        ("", "", "")
    };
    let sample_at = if sampled {
        "@interpolate(perspective, sample)"
    } else {
        ""
    };
    let (pass_uniforms, view_index, view_pass) = if multiview {
        (
            MULTIVIEW_PASS_UNIFORMS,
            "@builtin(view_index) view_index: u32,",
            "pass_u = view_pass(view_index);",
        )
    } else {
        (PASS_UNIFORMS, "", "")
    };
    let mut source = [SCENE_WGSL, RAYCAST_WGSL, GLOSSY_WGSL].concat();
    if clip_distances {
        source.push_str(CURVED_WGSL);
    }
    source
        .replace("//!CLIP_ENABLE", enable)
        .replace("//!CLIP_MEMBER", member)
        .replace("//!CLIP_WRITE", write)
        .replace("//!SAMPLE_AT", sample_at)
        .replace("//!PASS_UNIFORMS", pass_uniforms)
        .replace("//!VIEW_INDEX", view_index)
        .replace("//!VIEW_PASS", view_pass)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_variants_parse_and_validate_with_naga() {
        // Both WGSL variants go through naga's parser and validator on the CPU
        // (no adapter needed), with the capabilities the variant needs.
        use wgpu::naga::valid::{Capabilities, ValidationFlags, Validator};
        for (clip, sampled, multiview) in [
            (false, false, false),
            (true, false, false),
            (false, true, false),
            (true, true, false),
            (false, false, true),
            (true, false, true),
        ] {
            let source = shader_source(clip, sampled, multiview);
            assert_eq!(source.contains("interpolate(perspective, sample)"), sampled);
            assert!(!source.contains("//!SAMPLE_AT"), "unreplaced marker");
            assert_eq!(source.contains("clip_distances"), clip);
            assert!(!source.contains("//!CLIP"), "unreplaced marker");
            assert!(!source.contains("//!PASS"), "unreplaced marker");
            assert!(!source.contains("//!VIEW"), "unreplaced marker");
            assert_eq!(source.contains("@builtin(view_index)"), multiview);
            let module = wgpu::naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| {
                panic!(
                    "clip={clip} multiview={multiview}: {}",
                    e.emit_to_string(&source)
                )
            });
            let mut caps = if clip {
                Capabilities::CLIP_DISTANCES
            } else {
                Capabilities::empty()
            };
            if sampled {
                caps |= Capabilities::MULTISAMPLED_SHADING;
            }
            if multiview {
                caps |= Capabilities::MULTIVIEW;
            }
            Validator::new(ValidationFlags::all(), caps)
                .validate(&module)
                .unwrap_or_else(|e| panic!("clip={clip} multiview={multiview}: {e:?}"));
            for entry in [
                "vs_scene",
                "fs_scene",
                "fs_mirror",
                "vs_fullscreen",
                "fs_depth_reset",
                "vs_far",
                "vs_textured",
                "fs_textured",
                "vs_surface",
                "fs_surface",
                "vs_raycast",
                "fs_raycast",
                "vs_glossy",
                "fs_glossy",
            ] {
                assert!(
                    module.entry_points.iter().any(|e| e.name == entry),
                    "{entry}"
                );
            }
            // Every entry point of the multiview variant draws with its
            // view's block: it takes the view index.
            use wgpu::naga::{Binding, BuiltIn};
            for entry in &module.entry_points {
                let view_index = entry
                    .function
                    .arguments
                    .iter()
                    .any(|a| a.binding == Some(Binding::BuiltIn(BuiltIn::ViewIndex)));
                assert_eq!(view_index, multiview, "{}", entry.name);
            }
            for entry in ["vs_sphere_reflected", "vs_water_refracted", "fs_water_mask"] {
                assert_eq!(
                    module.entry_points.iter().any(|e| e.name == entry),
                    clip,
                    "{entry}"
                );
            }
        }
    }
}
