// Glossy mirrors (every technique; outside the texture technique the
// reflection is rendered into a texture for them): the mirror polygon drawn from its
// reflection pass's colour (`reflection`, binding 0) and depth
// (`reflection_depth`, binding 5), filtered by the GGX lobe of the
// mirror's roughness. The core's `speculum::glossy_tap` is this filter in
// f64, with its formulas; here, for a fragment at world point x:
//
//   v = normalize(eye - x), n the mirror's normal, (t, b, n) its tangent frame
//   s = 1 / |p - x|, p the world point the reflection pass drew at x's texel (unprojected
//       from its depth); 0 where that texel kept the cleared far depth (the background)
//   for i in 0..N: u_i = ((i + 1/2) / N, reverseBits(i) / 2^32), m_i ~ VNDF(v, u_i),
//       l_i = reflect(v, m_i), w_i = G1(l_i) (0 below the mirror),
//       q_i = glossy_u.matrix * (s x + l_i, s)       the first guess: at x's distance
//       s_i = 1 / distance to what the pass drew at q_i's texel (as s)
//       c_i = bilinear texel at glossy_u.matrix * (s_i x + l_i, s_i)   one step towards
//             where the ray along l_i meets what the pass drew
//   colour = reflectance * sum_i w_i c_i / N + (1 - mix) * S
//
// The fixed-radius blur (params.w = 1), for measuring the lobe against the
// usual approach: N points of a disc of radius params.y texels around x's
// texel, weight 1. params.w = 2 writes the lobe's width instead: the
// weighted mean distance of the taps (clamped to the rectangle, as they
// are read) from x's texel, in texels / 64, in red.
struct GlossyUniforms {
    // World point -> projective texture coordinates (u, v, _, q) of the
    // reflection's rectangle, as TextureUniforms::matrix.
    matrix: mat4x4<f32>,
    // The reflection pass's NDC (x, y, depth, 1) -> homogeneous world point.
    unproject: mat4x4<f32>,
    // x: alpha = roughness^2; y: the fixed blur's radius in texels; z: the
    // cleared (far) depth of the reflection pass; w: the filter (0 lobe,
    // 1 fixed radius, 2 the lobe's width).
    params: vec4<f32>,
    // xy: the rectangle's width and height in texels; z: taps per fragment.
    size: vec4<u32>,
};

@group(2) @binding(4) var<uniform> glossy_u: GlossyUniforms;
// The depth aspect, as a float texture (its depth in x).
@group(2) @binding(5) var reflection_depth: texture_2d<f32>;

struct GlossyOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    //!CLIP_MEMBER
};

@vertex
fn vs_glossy(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> GlossyOut {
    //!VIEW_PASS
    var out: GlossyOut;
    let world = vec4<f32>(position, 1.0);
    out.clip_position = pass_u.projection * (pass_u.view * world);
    out.world = position;
    out.normal = normal;
    //!CLIP_WRITE
    return out;
}

// The reflection at texel coordinates `xy` (texel centres at + 0.5),
// bilinear, clamped to the rectangle.
fn glossy_bilinear(xy: vec2<f32>) -> vec3<f32> {
    let size = vec2<f32>(glossy_u.size.xy);
    let p = clamp(xy - 0.5, vec2<f32>(0.0), size - 1.0);
    let p0 = floor(p);
    let f = p - p0;
    let i0 = vec2<i32>(p0);
    let i1 = min(i0 + vec2<i32>(1, 1), vec2<i32>(glossy_u.size.xy) - vec2<i32>(1, 1));
    let c00 = textureLoad(reflection, i0, 0).rgb;
    let c10 = textureLoad(reflection, vec2<i32>(i1.x, i0.y), 0).rgb;
    let c01 = textureLoad(reflection, vec2<i32>(i0.x, i1.y), 0).rgb;
    let c11 = textureLoad(reflection, i1, 0).rgb;
    return mix(mix(c00, c10, f.x), mix(c01, c11, f.x), f.y);
}

// Heitz 2018, "Sampling the GGX Distribution of Visible Normals", as
// speculum::Ggx::sample_vndf: `v` in the local frame (z the normal).
fn glossy_vndf(v: vec3<f32>, alpha: f32, u: vec2<f32>) -> vec3<f32> {
    let vh = normalize(vec3<f32>(alpha * v.x, alpha * v.y, v.z));
    let lensq = vh.x * vh.x + vh.y * vh.y;
    var t1 = vec3<f32>(1.0, 0.0, 0.0);
    if lensq > 0.0 {
        t1 = vec3<f32>(-vh.y, vh.x, 0.0) * inverseSqrt(lensq);
    }
    let t2 = cross(vh, t1);
    let r = sqrt(u.x);
    let phi = 6.2831853 * u.y;
    let p1 = r * cos(phi);
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * sqrt(max(0.0, 1.0 - p1 * p1)) + s * r * sin(phi);
    let pz = sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2));
    let nh = t1 * p1 + t2 * p2 + vh * pz;
    return normalize(vec3<f32>(alpha * nh.x, alpha * nh.y, max(nh.z, 0.0)));
}

// Smith G1 of the local direction `l` (l.z > 0).
fn glossy_g1(l: vec3<f32>, alpha: f32) -> f32 {
    let z2 = l.z * l.z;
    let tan2 = max(0.0, 1.0 - z2) / z2;
    return 2.0 / (1.0 + sqrt(1.0 + alpha * alpha * tan2));
}

// The texel coordinates (x right, y down, texel centres at + 0.5) of a
// homogeneous world point; `ok` false where it lies behind the pass's eye.
struct GlossyTexel {
    xy: vec2<f32>,
    ok: bool,
};

// From the texture coordinates `tex` (u, v, _, q) = glossy_u.matrix * point.
fn glossy_texel(tex: vec4<f32>) -> GlossyTexel {
    var out: GlossyTexel;
    out.ok = tex.w > 0.0;
    out.xy = tex.xy / max(tex.w, 1e-20) * vec2<f32>(glossy_u.size.xy);
    return out;
}

// 1 / distance from `x` to what the reflection pass drew at `texel`; 0 at
// the far depth (the pass's background: infinitely far).
fn glossy_inv_distance(x: vec3<f32>, texel: vec2<i32>) -> f32 {
    let z = textureLoad(reflection_depth, texel, 0).x;
    if z == glossy_u.params.z {
        return 0.0;
    }
    let size = vec2<f32>(glossy_u.size.xy);
    let ndc = vec2<f32>(
        (f32(texel.x) + 0.5) / size.x * 2.0 - 1.0,
        1.0 - (f32(texel.y) + 0.5) / size.y * 2.0,
    );
    let h = glossy_u.unproject * vec4<f32>(ndc, z, 1.0);
    let d = length(h.xyz - h.w * x);
    return min(abs(h.w) / max(d, 1e-30), 1e6);
}

@fragment
fn fs_glossy(
    //!VIEW_INDEX
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    let isize = vec2<i32>(glossy_u.size.xy);
    // The matrix is linear: the texture coordinates of (s x + l, s) are
    // s c0 + T (l, 0), so each tap projects its direction once.
    let c0 = glossy_u.matrix * vec4<f32>(world, 1.0);
    let centre = glossy_texel(c0).xy;
    let texel = clamp(vec2<i32>(floor(centre)), vec2<i32>(0, 0), isize - vec2<i32>(1, 1));
    let count = max(glossy_u.size.z, 1u);
    let mode = u32(glossy_u.params.w);
    var sum = vec3<f32>(0.0);
    if mode == 1u {
        for (var i = 0u; i < count; i++) {
            let r = glossy_u.params.y * sqrt((f32(i) + 0.5) / f32(count));
            let phi = 6.2831853 * f32(reverseBits(i)) * 2.3283064e-10;
            sum += glossy_bilinear(centre + r * vec2<f32>(cos(phi), sin(phi)));
        }
    } else {
        let alpha = glossy_u.params.x;
        let n = normalize(normal);
        let v = normalize(pass_u.eye.xyz - world);
        // speculum::tangent_frame (Duff et al. 2017).
        let sign = select(-1.0, 1.0, n.z >= 0.0);
        let a = -1.0 / (sign + n.z);
        let bb = n.x * n.y * a;
        let t = vec3<f32>(1.0 + sign * n.x * n.x * a, sign * bb, -sign * n.x);
        let b = vec3<f32>(bb, sign + n.y * n.y * a, -n.y);
        let vl = vec3<f32>(dot(v, t), dot(v, b), max(dot(v, n), 1e-4));
        let s = glossy_inv_distance(world, texel);
        var width = 0.0;
        var weights = 0.0;
        for (var i = 0u; i < count; i++) {
            let u = vec2<f32>((f32(i) + 0.5) / f32(count), f32(reverseBits(i)) * 2.3283064e-10);
            let m = glossy_vndf(vl, alpha, u);
            let ll = 2.0 * dot(vl, m) * m - vl;
            if ll.z <= 0.0 {
                continue;
            }
            let w = glossy_g1(ll, alpha);
            let l = t * ll.x + b * ll.y + n * ll.z;
            let tl = glossy_u.matrix * vec4<f32>(l, 0.0);
            var tap = glossy_texel(s * c0 + tl);
            if tap.ok {
                // One step towards where the ray along l meets what the
                // pass drew: the distance read at the first guess's texel.
                let at = clamp(vec2<i32>(floor(tap.xy)), vec2<i32>(0, 0), isize - vec2<i32>(1, 1));
                let si = glossy_inv_distance(world, at);
                let refined = glossy_texel(si * c0 + tl);
                if refined.ok {
                    tap = refined;
                }
            }
            if tap.ok {
                sum += w * glossy_bilinear(tap.xy);
                let size = vec2<f32>(glossy_u.size.xy);
                let d = clamp(tap.xy, vec2<f32>(0.5), size - 0.5) - centre;
                width += w * length(d);
            } else {
                // Behind the pass's eye: the central texel stands in.
                sum += w * glossy_bilinear(centre);
            }
            weights += w;
        }
        if mode == 2u {
            return vec4<f32>(min(width / max(weights, 1e-6) / 64.0, 1.0), 0.0, 0.0, 1.0);
        }
    }
    let c = sum / f32(count);
    let surface = (1.0 - pass_u.overlay.w) * pass_u.dim.x * weighted_surface(world, normal);
    return vec4<f32>(c * overlaid_weight(object_u.color.rgb) + surface, 1.0);
}
