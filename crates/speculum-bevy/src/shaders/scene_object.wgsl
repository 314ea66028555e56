// speculum-bevy's material for the objects of a speculum scene file, shaded
// as the scene format defines (docs/scene-format.md, "What a pixel shows"):
//
//   unlit:    color
//   lambert:  color * (ambient + (1 - ambient) * max(0, dot(N, L)))
//
// N is the outward normal whichever side is seen (objects are drawn without
// back-face culling), L the unit direction to the light. No shadows.

#import bevy_pbr::forward_io::VertexOutput

struct SceneObjectParams {
    color: vec4<f32>,
    // xyz: L; w: ambient.
    light: vec4<f32>,
    // x: 1 for lambert, 0 for unlit.
    lit: vec4<f32>,
}

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> params: SceneObjectParams;

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    var shade = 1.0;
    if params.lit.x > 0.5 {
        let diffuse = max(0.0, dot(normalize(in.world_normal), params.light.xyz));
        shade = params.light.w + (1.0 - params.light.w) * diffuse;
    }
    return vec4<f32>(params.color.rgb * shade, 1.0);
}
