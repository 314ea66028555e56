//! The WGSL sources, assembled from the shader files beside this module.
//!
//! ```text
//! scene.wgsl + raycast.wgsl + glossy.wgsl  always (objects, mirrors, depth reset, textures,
//!                                          surfaces, ray casting, glossy mirrors)
//! + curved.wgsl                            with hardware clip distances (virtual vertices)
//! //!CLIP_* markers                        the clip-distance outputs, or nothing
//! //!SAMPLE_AT                             per-sample interpolation of the ray-cast shader
//! ```

const SCENE_WGSL: &str = include_str!("shaders/scene.wgsl");
const CURVED_WGSL: &str = include_str!("shaders/curved.wgsl");
const RAYCAST_WGSL: &str = include_str!("shaders/raycast.wgsl");
const GLOSSY_WGSL: &str = include_str!("shaders/glossy.wgsl");

/// The WGSL source, with or without hardware clip distances (the curved
/// draws' entry points, `curved.wgsl`, only with them).
pub fn scene_shader_source(clip_distances: bool) -> String {
    shader_source(clip_distances, false)
}

/// [`scene_shader_source`] with the ray-cast fragment shader run per sample
/// (`@interpolate(perspective, sample)`): for [`crate::low_level::ShaderKind::RayCast`] into
/// multisampled targets on devices with sample-rate shading
/// ([`crate::Capabilities::sample_shading`]).
pub fn sampled_shader_source(clip_distances: bool) -> String {
    shader_source(clip_distances, true)
}

pub(crate) fn shader_source(clip_distances: bool, sampled: bool) -> String {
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
    let mut source = [SCENE_WGSL, RAYCAST_WGSL, GLOSSY_WGSL]
        .concat()
        .replace("//!CLIP_ENABLE", enable)
        .replace("//!CLIP_MEMBER", member)
        .replace("//!CLIP_WRITE", write)
        .replace("//!SAMPLE_AT", sample_at);
    if clip_distances {
        source.push_str(CURVED_WGSL);
    }
    source
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_variants_parse_and_validate_with_naga() {
        // Both WGSL variants go through naga's parser and validator on the CPU
        // (no adapter needed), with the capabilities the variant needs.
        use wgpu::naga::valid::{Capabilities, ValidationFlags, Validator};
        for (clip, sampled) in [(false, false), (true, false), (false, true), (true, true)] {
            let source = shader_source(clip, sampled);
            assert_eq!(source.contains("interpolate(perspective, sample)"), sampled);
            assert!(!source.contains("//!SAMPLE_AT"), "unreplaced marker");
            assert_eq!(source.contains("clip_distances"), clip);
            assert!(!source.contains("//!CLIP"), "unreplaced marker");
            let module = wgpu::naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("clip={clip}: {}", e.emit_to_string(&source)));
            let mut caps = if clip {
                Capabilities::CLIP_DISTANCES
            } else {
                Capabilities::empty()
            };
            if sampled {
                caps |= Capabilities::MULTISAMPLED_SHADING;
            }
            Validator::new(ValidationFlags::all(), caps)
                .validate(&module)
                .unwrap_or_else(|e| panic!("clip={clip}: {e:?}"));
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
