// speculum-bevy's mirror material: the projected-texture technique.
//
//   (s, t, r, q) = texture_from_world * (p, 1)     the child pass's texel at (s/q, t/q)
//   front:  weight * reflection + surface          weight = mix * reflectance, surface = (1 - mix) S
//   back:   black                                  a mirror is opaque from behind
//
// In a pass that flips the winding (odd depth) Bevy culls the other face and
// front_facing is true for faces wound clockwise on screen: SPECULUM_INVERTED
// turns it back, so that "front" is the mirror's reflecting side.

#import bevy_pbr::forward_io::VertexOutput

struct MirrorParams {
    texture_from_world: mat4x4<f32>,
    // rgb: mix * reflectance; w: 1 when the mirror has a pass here, else 0.
    weight: vec4<f32>,
    // rgb: (1 - mix) * surface colour.
    surface: vec4<f32>,
}

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> params: MirrorParams;
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var reflection: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(2) var reflection_sampler: sampler;

@fragment
fn fragment(in: VertexOutput, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
#ifdef SPECULUM_INVERTED
    let front = !is_front;
#else
    let front = is_front;
#endif
    if !front {
        return vec4<f32>(0.0, 0.0, 0.0, 1.0);
    }
    let c = params.texture_from_world * vec4<f32>(in.world_position.xyz, 1.0);
    let reflected = textureSampleLevel(reflection, reflection_sampler, c.xy / c.w, 0.0).rgb;
    return vec4<f32>(params.weight.w * params.weight.rgb * reflected + params.surface.rgb, 1.0);
}
