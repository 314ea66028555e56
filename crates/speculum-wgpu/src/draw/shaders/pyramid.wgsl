// One level of a glossy reflection's pyramid (technique/pyramid.rs), in
// its atlas: each texel the mean of the 2 x 2 texels of the level above,
// whose rectangle is `level.source.zw` texels at `level.source.xy` (texels
// past its edge repeat the edge). Level k's texel (i, j) so averages the
// 2^k x 2^k texels of the reflection whose centre is 2^k (i + 1/2, j + 1/2).
struct Level {
    // xy: where the level above starts in the atlas; zw: its size.
    source: vec4<u32>,
    // xy: where this level starts (its scissor rectangle in the scratch image).
    dest: vec4<u32>,
};

@group(0) @binding(0) var atlas: texture_2d<f32>;
@group(0) @binding(1) var<uniform> level: Level;

// One triangle that covers the target; the scissor keeps the level.
@vertex
fn vs_pyramid(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32((i << 1u) & 2u);
    let y = f32(i & 2u);
    return vec4<f32>(2.0 * x - 1.0, 1.0 - 2.0 * y, 0.0, 1.0);
}

@fragment
fn fs_pyramid(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(floor(p.xy)) - vec2<i32>(level.dest.xy);
    let last = vec2<i32>(level.source.zw) - vec2<i32>(1, 1);
    let o = vec2<i32>(level.source.xy);
    let i0 = min(texel * 2, last);
    let i1 = min(i0 + vec2<i32>(1, 1), last);
    let c = textureLoad(atlas, o + i0, 0) + textureLoad(atlas, o + vec2<i32>(i1.x, i0.y), 0)
        + textureLoad(atlas, o + vec2<i32>(i0.x, i1.y), 0) + textureLoad(atlas, o + i1, 0);
    return 0.25 * c;
}
