// speculum scene shaders: objects, mirror polygons and the depth reset.
//
// Conventions: world space is right-handed; matrices are column-major and
// act on column vectors; clip = projection * view * world. The clip plane is
// a world-space plane (n, d) with the kept side positive:
// clip distance = dot(n, p) + d. (0, 0, 0, 1) keeps everything.
//
// The line `//!CLIP_ENABLE`, the member `//!CLIP_MEMBER` and the statement
// `//!CLIP_WRITE` are replaced by pipeline.rs: with Features::CLIP_DISTANCES
// they become the hardware clip distance, without it they are removed.
//!CLIP_ENABLE

struct PassUniforms {
    view: mat4x4<f32>,
    projection: mat4x4<f32>,
    clip_plane: vec4<f32>,
    // xyz: direction to the light (not necessarily unit), w: ambient.
    light: vec4<f32>,
    // x: 0 unlit, 1 lambert.
    mode: vec4<u32>,
    // rgb: the background colour written by the region fill.
    background: vec4<f32>,
};

struct ObjectUniforms {
    // Front colour (object colour, or a mirror's reflectance when modulating).
    color: vec4<f32>,
    // Colour of back faces; used by the mirror shader (black: a mirror is
    // opaque from behind).
    back_color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> pass_u: PassUniforms;
@group(1) @binding(0) var<uniform> object_u: ObjectUniforms;

// Depth written by the depth reset: 1 for standard depth, 0 for reversed.
override FAR_DEPTH: f32 = 1.0;

struct SceneOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) normal: vec3<f32>,
    //!CLIP_MEMBER
};

struct SceneIn {
    @builtin(position) frag_position: vec4<f32>,
    @location(0) normal: vec3<f32>,
};

@vertex
fn vs_scene(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> SceneOut {
    var out: SceneOut;
    let world = vec4<f32>(position, 1.0);
    out.clip_position = pass_u.projection * (pass_u.view * world);
    // World-space normal: the reflection lives in the view matrix, so an
    // object seen in a mirror keeps its own world-space shading.
    out.normal = normal;
    //!CLIP_WRITE
    return out;
}

@fragment
fn fs_scene(in: SceneIn) -> @location(0) vec4<f32> {
    var shade = 1.0;
    if pass_u.mode.x == 1u {
        // color * (ambient + (1 - ambient) * max(0, dot(N, L)))
        let n = normalize(in.normal);
        let l = normalize(pass_u.light.xyz);
        let ambient = pass_u.light.w;
        shade = ambient + (1.0 - ambient) * max(0.0, dot(n, l));
    }
    return vec4<f32>(object_u.color.rgb * shade, 1.0);
}

// Mirror polygons: a flat colour, `color` on the front (counter-clockwise
// after the pipeline's winding flip) and `back_color` behind.
@fragment
fn fs_mirror(@builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    if front {
        return vec4<f32>(object_u.color.rgb, 1.0);
    }
    return vec4<f32>(object_u.back_color.rgb, 1.0);
}

// The full-screen triangle (-1,-1), (3,-1), (-1,3) at the far depth.
@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let x = select(-1.0, 3.0, index == 1u);
    let y = select(-1.0, 3.0, index == 2u);
    return vec4<f32>(x, y, FAR_DEPTH, 1.0);
}

// The depth reset writes no colour when its pipeline's write mask is empty;
// with colour writes on it is the region fill: the pass's background.
@fragment
fn fs_depth_reset() -> @location(0) vec4<f32> {
    return vec4<f32>(pass_u.background.rgb, 1.0);
}

// Projected-texture mirrors: the mirror polygon drawn with the reflection
// rendered into `reflection` (which holds only the reflection pass's
// scissor rectangle). `texture_u.matrix` maps a world point to projective
// texture coordinates (u, v, _, q) of that rectangle (the core's
// projective_texture_matrix_rect); u / q, v / q in [0, 1], v down. The
// texel is fetched without filtering: on the mirror, (u, v) is the screen
// position of the fragment, so pixel centres land on texel centres.
struct TextureUniforms {
    matrix: mat4x4<f32>,
};

@group(2) @binding(0) var reflection: texture_2d<f32>;
@group(2) @binding(1) var<uniform> texture_u: TextureUniforms;

struct TexturedOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) tex: vec4<f32>,
    //!CLIP_MEMBER
};

@vertex
fn vs_textured(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> TexturedOut {
    var out: TexturedOut;
    let world = vec4<f32>(position, 1.0);
    out.clip_position = pass_u.projection * (pass_u.view * world);
    out.tex = texture_u.matrix * world;
    //!CLIP_WRITE
    return out;
}

@fragment
fn fs_textured(@location(0) tex: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(reflection));
    let uv = tex.xy / tex.w;
    let texel = clamp(vec2<i32>(floor(uv * vec2<f32>(size))), vec2<i32>(0, 0), size - vec2<i32>(1, 1));
    let c = textureLoad(reflection, texel, 0);
    return vec4<f32>(c.rgb * object_u.color.rgb, 1.0);
}
