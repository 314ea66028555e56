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
    // Clip distances 1..7 (the clip-plane technique); (0, 0, 0, 1) keeps all.
    extra_clip: array<vec4<f32>, 7>,
    // The curved surface of a sphere-mirror or water draw (curved.wgsl).
    curved: array<vec4<f32>, 3>,
    // xyz: the pass's eye (a reflection pass's virtual eye); w: how many
    // reflections lie before the pass (raycast.wgsl).
    eye: vec4<f32>,
    // The debug overlay (crate::Overlay): rgb a false colour, w how much of
    // it replaces what the pass draws (0: none, 1: all); the weight of a
    // reflection becomes 1 - w + w * 1 (the child shows through unchanged).
    overlay: vec4<f32>,
    // x: the factor of everything the pass draws itself (1, or below 1 for
    // a pass dimmed around an isolated one); y: the factor of the
    // background fills it draws for its children.
    dim: vec4<f32>,
    // The overlay of those fills: rgb a false colour, w how much of it.
    fill: vec4<f32>,
};

struct ObjectUniforms {
    // Front colour (object colour, or the weight of a mirror's reflection:
    // reflectance, or mix * reflectance for a shiny mirror).
    color: vec4<f32>,
    // Colour of back faces; used by the mirror shaders (black: a mirror is
    // opaque from behind).
    back_color: vec4<f32>,
    // A shiny mirror's surface: rgb its base colour (colour surfaces), w its
    // weight 1 - mix (0 without a surface).
    surface: vec4<f32>,
    // u = dot(uv_u.xyz, p) + uv_u.w, v = dot(uv_v.xyz, p) + uv_v.w for a
    // world point p of the mirror.
    uv_u: vec4<f32>,
    uv_v: vec4<f32>,
    // x: 1 when the base is `surface_texture`; y: 1 when `color` is the
    // weight of a reflection (the overlay makes it neutral), 2 when it fills
    // a child's window with the background (overlaid as the child's).
    flags: vec4<u32>,
};

// The pass block. The marker PASS_UNIFORMS (a `//!` line, replaced by
// shaders.rs) becomes the uniform `pass_u` at group 0, binding 0; in the
// multiview variant, the left eye's block at binding 0, the right eye's at
// binding 1, and `pass_u` a private copy of the block of the invocation's
// view, which the marker VIEW_PASS (the first line of every entry point)
// sets from VIEW_INDEX (its first parameter, the view index builtin); both
// are removed in the other variants.
//!PASS_UNIFORMS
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
fn vs_scene(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> SceneOut {
    //!VIEW_PASS
    var out: SceneOut;
    let world = vec4<f32>(position, 1.0);
    out.clip_position = pass_u.projection * (pass_u.view * world);
    // World-space normal: the reflection lives in the view matrix, so an
    // object seen in a mirror keeps its own world-space shading.
    out.normal = normal;
    //!CLIP_WRITE
    return out;
}

// The shading factor of a surface with world normal `normal`: 1 unlit,
// ambient + (1 - ambient) * max(0, dot(N, L)) under lambert.
fn shade_factor(normal: vec3<f32>) -> f32 {
    var shade = 1.0;
    if pass_u.mode.x == 1u {
        let n = normalize(normal);
        let l = normalize(pass_u.light.xyz);
        let ambient = pass_u.light.w;
        shade = ambient + (1.0 - ambient) * max(0.0, dot(n, l));
    }
    return shade;
}

// A colour the pass draws itself, under the pass's overlay: unchanged
// without one (mix(c, o, 0) * 1 = c exactly).
fn overlaid(c: vec3<f32>) -> vec3<f32> {
    return mix(c, pass_u.overlay.rgb, pass_u.overlay.w) * pass_u.dim.x;
}

// A background fill the pass draws for a child, under the overlay of
// its children's fills.
fn overlaid_fill(c: vec3<f32>) -> vec3<f32> {
    return mix(c, pass_u.fill.rgb, pass_u.fill.w) * pass_u.dim.y;
}

// The weight of a reflection under the overlay: 1 where the overlay is
// full, so the child's false colours show through unchanged.
fn overlaid_weight(weight: vec3<f32>) -> vec3<f32> {
    return mix(weight, vec3<f32>(1.0), pass_u.overlay.w);
}

@fragment
fn fs_scene(
    //!VIEW_INDEX
    in: SceneIn,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    return vec4<f32>(overlaid(object_u.color.rgb * shade_factor(in.normal)), 1.0);
}

// Mirror polygons: a flat colour, `color` on the front (counter-clockwise
// after the pipeline's winding flip) and `back_color` behind.
@fragment
fn fs_mirror(
    //!VIEW_INDEX
    @builtin(front_facing) front: bool,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    if front {
        if object_u.flags.y == 1u {
            return vec4<f32>(overlaid_weight(object_u.color.rgb), 1.0);
        }
        if object_u.flags.y == 2u {
            return vec4<f32>(overlaid_fill(object_u.color.rgb), 1.0);
        }
        return vec4<f32>(overlaid(object_u.color.rgb), 1.0);
    }
    return vec4<f32>(overlaid(object_u.back_color.rgb), 1.0);
}

// The full-screen triangle (-1,-1), (3,-1), (-1,3) at the far depth.
@vertex
fn vs_fullscreen(
    //!VIEW_INDEX
    @builtin(vertex_index) index: u32,
) -> @builtin(position) vec4<f32> {
    //!VIEW_PASS
    let x = select(-1.0, 3.0, index == 1u);
    let y = select(-1.0, 3.0, index == 2u);
    return vec4<f32>(x, y, FAR_DEPTH, 1.0);
}

// A mirror polygon at the far depth: a reflection pass's region fill and
// depth reset over its mirror's own pixels (the stencil test keeps them to
// the marked ones) rather than the whole scissor rectangle. x, y and w are
// the polygon's, so it covers every pixel and sample its mark covered (and,
// unclipped by the near plane, maybe more, which the stencil rejects).
@vertex
fn vs_far(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> @builtin(position) vec4<f32> {
    //!VIEW_PASS
    let clip = pass_u.projection * (pass_u.view * vec4<f32>(position, 1.0));
    return vec4<f32>(clip.xy, FAR_DEPTH * clip.w, clip.w);
}

// The depth reset writes no colour when its pipeline's write mask is empty;
// with colour writes on it is the region fill: the pass's background.
@fragment
fn fs_depth_reset(
    //!VIEW_INDEX
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    return vec4<f32>(overlaid(pass_u.background.rgb), 1.0);
}

// The same over a child's mirror, drawn by its parent: the child's
// background, overlaid as the parent's fills for its children.
@fragment
fn fs_far_fill(
    //!VIEW_INDEX
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    return vec4<f32>(overlaid_fill(pass_u.background.rgb), 1.0);
}

// Projected-texture mirrors: the mirror polygon drawn with the reflection
// rendered into the top-left `texture_u.size` texels of `reflection` (the
// reflection pass's scissor rectangle; the texture may be larger, as the
// renderer reuses textures between frames). `texture_u.matrix` maps a world
// point to projective texture coordinates (u, v, _, q) of that rectangle
// (the core's projective_texture_matrix_rect); u / q, v / q in [0, 1], v
// down. The texel is fetched without filtering: on the mirror, (u, v) is
// the screen position of the fragment, so pixel centres land on texel
// centres.
struct TextureUniforms {
    matrix: mat4x4<f32>,
    // xy: the rectangle's width and height in texels.
    size: vec4<u32>,
};

@group(2) @binding(0) var reflection: texture_2d<f32>;
@group(2) @binding(1) var<uniform> texture_u: TextureUniforms;

struct TexturedOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) tex: vec4<f32>,
    @location(1) world: vec3<f32>,
    @location(2) normal: vec3<f32>,
    //!CLIP_MEMBER
};

@vertex
fn vs_textured(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> TexturedOut {
    //!VIEW_PASS
    var out: TexturedOut;
    let world = vec4<f32>(position, 1.0);
    out.clip_position = pass_u.projection * (pass_u.view * world);
    out.tex = texture_u.matrix * world;
    out.world = position;
    out.normal = normal;
    //!CLIP_WRITE
    return out;
}

// One draw, two textures: color * reflection + (1 - mix) * S. For a plain
// mirror `color` is its reflectance and the surface weight is 0.
@fragment
fn fs_textured(
    //!VIEW_INDEX
    @location(0) tex: vec4<f32>,
    @location(1) world: vec3<f32>,
    @location(2) normal: vec3<f32>,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    let size = vec2<i32>(texture_u.size.xy);
    let uv = tex.xy / tex.w;
    let texel = clamp(vec2<i32>(floor(uv * vec2<f32>(size))), vec2<i32>(0, 0), size - vec2<i32>(1, 1));
    let c = textureLoad(reflection, texel, 0);
    let surface = (1.0 - pass_u.overlay.w) * pass_u.dim.x * weighted_surface(world, normal);
    return vec4<f32>(c.rgb * overlaid_weight(object_u.color.rgb) + surface, 1.0);
}

// Shiny mirrors: the mirror's own surface, shaded like an object with the
// mirror's world normal. Its texture (8-bit RGB(A), texel = byte / 255) is
// sampled by hand exactly as the reference tracer does, with no sampler:
//
//   x = u W - 0.5, y = v H - 0.5; x0 = floor(x), fx = x - x0 (same for y)
//   indices clamped to [0, W-1] x [0, H-1], row 0 the PNG's top row
//   c = lerp(lerp(t[x0,y0], t[x0+1,y0], fx), lerp(t[x0,y1], t[x0+1,y1], fx), fy)
//
// x and y are first clamped to [-1, W] and [-1, H]: beyond those every
// index clamps to the same border texel, and floor stays exactly
// representable as an i32.
@group(2) @binding(2) var surface_texture: texture_2d<f32>;

fn surface_texel(size: vec2<i32>, x: i32, y: i32) -> vec3<f32> {
    let at = clamp(vec2<i32>(x, y), vec2<i32>(0, 0), size - vec2<i32>(1, 1));
    return textureLoad(surface_texture, at, 0).rgb;
}

// The unlit base colour at world point `p`.
fn surface_base(p: vec3<f32>) -> vec3<f32> {
    if object_u.flags.x != 1u {
        return object_u.surface.rgb;
    }
    let size = vec2<i32>(textureDimensions(surface_texture));
    let u = dot(object_u.uv_u.xyz, p) + object_u.uv_u.w;
    let v = dot(object_u.uv_v.xyz, p) + object_u.uv_v.w;
    let x = clamp(u * f32(size.x) - 0.5, -1.0, f32(size.x));
    let y = clamp(v * f32(size.y) - 0.5, -1.0, f32(size.y));
    let x0 = floor(x);
    let y0 = floor(y);
    let fx = x - x0;
    let fy = y - y0;
    let i = i32(x0);
    let j = i32(y0);
    let top = mix(surface_texel(size, i, j), surface_texel(size, i + 1, j), fx);
    let bottom = mix(surface_texel(size, i, j + 1), surface_texel(size, i + 1, j + 1), fx);
    return mix(top, bottom, fy);
}

// (1 - mix) * S: the surface's share of a shiny mirror's front.
fn weighted_surface(p: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    return object_u.surface.w * surface_base(p) * shade_factor(normal);
}

struct SurfaceOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) world: vec3<f32>,
    //!CLIP_MEMBER
};

@vertex
fn vs_surface(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> SurfaceOut {
    //!VIEW_PASS
    var out: SurfaceOut;
    let world = vec4<f32>(position, 1.0);
    out.clip_position = pass_u.projection * (pass_u.view * world);
    out.normal = normal;
    out.world = position;
    //!CLIP_WRITE
    return out;
}

// A shiny mirror's front: (1 - mix) * S (the reflection's share is added
// by the blend, dst * mix * reflectance); its back: `back_color`.
@fragment
fn fs_surface(
    //!VIEW_INDEX
    @builtin(front_facing) front: bool,
    @location(0) normal: vec3<f32>,
    @location(1) world: vec3<f32>,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    if front {
        let weight = (1.0 - pass_u.overlay.w) * pass_u.dim.x;
        return vec4<f32>(weight * weighted_surface(world, normal), 1.0);
    }
    return vec4<f32>(overlaid(object_u.back_color.rgb), 1.0);
}
