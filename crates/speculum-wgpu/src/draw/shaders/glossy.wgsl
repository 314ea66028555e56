// Glossy mirrors (every technique; outside the texture technique the
// reflection is rendered into a texture for them): the mirror polygon drawn from its
// reflection pass's colour (`reflection`, binding 0), depth
// (`reflection_depth`, binding 5) and pyramid (`reflection_pyramid`,
// binding 6), filtered by the GGX lobe of the mirror's roughness. The
// core's `speculum::glossy_tap` is this filter in f64, with its formulas;
// here, for a fragment at world point x:
//
//   v = normalize(eye - x), n the mirror's normal, (t, b, n) its tangent frame
//   s = 1 / |p - x|, p the world point the reflection pass drew at x's texel (unprojected
//       from its depth); 0 where that texel kept the cleared far depth (the background)
//   N, prefiltered = speculum::glossy_taps(roughness)     8 or 16 points; 8 prefiltered
//   for i in 0..N: u_i = speculum::hammersley(i, N) (glossy_u.disc), m_i ~ VNDF(v, u_i),
//       l_i = reflect(v, m_i), w_i = G1(l_i) (0 below the mirror),
//       q_i = glossy_u.matrix * (s x + l_i, s)       the first guess: at x's distance
//       s_i = 1 / distance to what the pass drew at q_i's texel (as s)
//       h_i = glossy_u.matrix * (s_i x + l_i, s_i)   one step towards where the ray along
//             l_i meets what the pass drew
//       c_i = bilinear texel at h_i (fs_glossy), or (fs_glossy_prefiltered) the pyramid at
//             h_i blurred by the variance Omega_i J1 J2 / 12: Omega_i = 1 / (N pdf(l_i)),
//             pdf = G1(v) D(m_i) / (4 v.n) (speculum::GlossyTap::pdf), J1, J2 the texels
//             per radian at h_i across and along the plane of incidence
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
    // xy: the rectangle's width and height in texels; z: taps per fragment;
    // w: the levels of its pyramid (0: the taps are read at points).
    size: vec4<u32>,
    // xy: the rounded size the pyramid's atlas is laid out for.
    atlas: vec4<u32>,
    // The lobe's taps as points of the unit disc, two per vec4:
    // sqrt(u.x) (cos, sin)(2 pi u.y) of speculum::hammersley(i, N).
    disc: array<vec4<f32>, 8>,
};

@group(2) @binding(4) var<uniform> glossy_u: GlossyUniforms;
// The depth aspect, as a float texture (its depth in x).
@group(2) @binding(5) var reflection_depth: texture_2d<f32>;
// The reflection's pyramid (technique/pyramid.rs): its levels side by side
// in one image, level k ceil(size / 2^k) texels of means of 2^k x 2^k
// reflection texels; for point taps the reflection again (never read).
@group(2) @binding(6) var reflection_pyramid: texture_2d<f32>;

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

// Level `k` of the reflection's pyramid (0: a copy of the reflection) at
// reflection texel coordinates `xy`, bilinear, clamped to that level's
// rectangle; the level starts at (W, H - H / 2^(k-1)) in the atlas for
// k >= 1 (technique/pyramid.rs).
fn glossy_level(k: u32, xy: vec2<f32>) -> vec3<f32> {
    let isize = vec2<i32>((glossy_u.size.xy + vec2<u32>((1u << k) - 1u)) >> vec2<u32>(k));
    let base = glossy_u.atlas.xy;
    let origin = select(vec2<i32>(0, 0), vec2<i32>(base) - vec2<i32>(0, i32(base.y >> (max(k, 1u) - 1u))), k > 0u);
    let p = clamp(xy / f32(1u << k) - 0.5, vec2<f32>(0.0), vec2<f32>(isize - vec2<i32>(1, 1)));
    let p0 = floor(p);
    let f = p - p0;
    let i0 = vec2<i32>(p0);
    let i1 = min(i0 + vec2<i32>(1, 1), isize - vec2<i32>(1, 1));
    let c00 = textureLoad(reflection_pyramid, origin + i0, 0).rgb;
    let c10 = textureLoad(reflection_pyramid, origin + vec2<i32>(i1.x, i0.y), 0).rgb;
    let c01 = textureLoad(reflection_pyramid, origin + vec2<i32>(i0.x, i1.y), 0).rgb;
    let c11 = textureLoad(reflection_pyramid, origin + i1, 0).rgb;
    return mix(mix(c00, c10, f.x), mix(c01, c11, f.x), f.y);
}

// The reflection at texel coordinates `xy` blurred by a kernel of
// variance `var_t` texels^2 per axis: between the two levels of the
// pyramid whose kernels' variances (0 for level 0, 4^k / 4 - 1/12 for
// level k >= 1) hold it, interpolated by variance.
fn glossy_blurred(xy: vec2<f32>, var_t: f32) -> vec3<f32> {
    let top = glossy_u.size.w;
    // NaN (an overflowed derivative) reads as 0, and the level is clamped
    // as a float first: a float out of u32's range converts differently on
    // each backend.
    let v = select(0.0, min(var_t, 1e12), var_t > 0.0);
    let k = floor(0.5 * log2(4.0 * v + 1.0 / 3.0));
    let k0 = min(u32(clamp(k, 0.0, f32(top))), top);
    let k1 = min(k0 + 1u, top);
    let v0 = select(0.0, exp2(2.0 * f32(k0)) / 4.0 - 1.0 / 12.0, k0 > 0u);
    let v1 = exp2(2.0 * f32(k1)) / 4.0 - 1.0 / 12.0;
    let f = select(1.0, clamp((v - v0) / max(v1 - v0, 1e-6), 0.0, 1.0), v <= v1);
    return mix(glossy_level(k0, xy), glossy_level(k1, xy), f);
}

// The derivative of the texel coordinates of the homogeneous tap `h`
// (texture coordinates) along `d` (the texture coordinates of a direction).
fn glossy_texel_derivative(h: vec4<f32>, d: vec4<f32>) -> vec2<f32> {
    let w = max(h.w, 1e-20);
    return (d.xy / w - (h.xy / w) * (d.w / w)) * vec2<f32>(glossy_u.size.xy);
}

// The GGX distribution of normals at a normal whose cosine to the
// mirror's is `z` (speculum::Ggx::ndf).
fn glossy_ndf(z: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let d = z * z * (a2 - 1.0) + 1.0;
    return a2 / (3.14159265 * d * d);
}

// Heitz 2018, "Sampling the GGX Distribution of Visible Normals", as
// speculum::Ggx::sample_vndf: `v` in the local frame (z the normal).
// `d` is the point of the unit disc sqrt(u.x) (cos, sin)(2 pi u.y).
fn glossy_vndf(v: vec3<f32>, alpha: f32, d: vec2<f32>) -> vec3<f32> {
    let vh = normalize(vec3<f32>(alpha * v.x, alpha * v.y, v.z));
    let lensq = vh.x * vh.x + vh.y * vh.y;
    var t1 = vec3<f32>(1.0, 0.0, 0.0);
    if lensq > 0.0 {
        t1 = vec3<f32>(-vh.y, vh.x, 0.0) * inverseSqrt(lensq);
    }
    let t2 = cross(vh, t1);
    let p1 = d.x;
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * sqrt(max(0.0, 1.0 - p1 * p1)) + s * d.y;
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

// Tap `i` of the lobe, its disc point turned by the unit `turn` (cos, sin),
// at the mirror point `x` (local view `vl`, tangent
// frame (t, b, n), texture coordinates c0 of x, s = 1 / the reflected
// distance at x's texel): its weight G1(l) (0 below the mirror), the
// homogeneous texture coordinates h where it reads (one depth step from
// x's distance), their texel and whether it lies in front of the pass's
// eye, and the cosine of its microfacet normal.
struct LobeTap {
    w: f32,
    h: vec4<f32>,
    xy: vec2<f32>,
    ok: bool,
    mz: f32,
};

fn glossy_lobe_tap(
    i: u32,
    turn: vec2<f32>,
    vl: vec3<f32>,
    alpha: f32,
    t: vec3<f32>,
    b: vec3<f32>,
    n: vec3<f32>,
    c0: vec4<f32>,
    s: f32,
    x: vec3<f32>,
) -> LobeTap {
    var out: LobeTap;
    let pair = glossy_u.disc[i / 2u];
    let p = select(pair.xy, pair.zw, (i & 1u) == 1u);
    let m = glossy_vndf(vl, alpha, vec2<f32>(turn.x * p.x - turn.y * p.y, turn.y * p.x + turn.x * p.y));
    out.mz = m.z;
    let ll = 2.0 * dot(vl, m) * m - vl;
    if ll.z <= 0.0 {
        out.w = 0.0;
        out.ok = false;
        return out;
    }
    out.w = glossy_g1(ll, alpha);
    let l = t * ll.x + b * ll.y + n * ll.z;
    let tl = glossy_u.matrix * vec4<f32>(l, 0.0);
    out.h = s * c0 + tl;
    var tap = glossy_texel(out.h);
    if tap.ok {
        // One step towards where the ray along l meets what the pass
        // drew: the distance read at the first guess's texel.
        let isize = vec2<i32>(glossy_u.size.xy);
        let at = clamp(vec2<i32>(floor(tap.xy)), vec2<i32>(0, 0), isize - vec2<i32>(1, 1));
        let si = glossy_inv_distance(x, at);
        let refined = glossy_texel(si * c0 + tl);
        if refined.ok {
            tap = refined;
            out.h = si * c0 + tl;
        }
    }
    out.xy = tap.xy;
    out.ok = tap.ok;
    return out;
}

// What every tap of one fragment shares: the mirror's tangent frame
// (t, b, n), the view (v) and the view in that frame (vl), the texture
// coordinates of x (c0) and its texel (centre), and s = 1 / the reflected
// distance at that texel.
struct LobeSetup {
    t: vec3<f32>,
    b: vec3<f32>,
    n: vec3<f32>,
    v: vec3<f32>,
    vl: vec3<f32>,
    c0: vec4<f32>,
    centre: vec2<f32>,
    s: f32,
};

fn glossy_setup(world: vec3<f32>, normal: vec3<f32>) -> LobeSetup {
    var out: LobeSetup;
    let isize = vec2<i32>(glossy_u.size.xy);
    // The matrix is linear: the texture coordinates of (s x + l, s) are
    // s c0 + T (l, 0), so each tap projects its direction once.
    out.c0 = glossy_u.matrix * vec4<f32>(world, 1.0);
    out.centre = glossy_texel(out.c0).xy;
    let texel = clamp(vec2<i32>(floor(out.centre)), vec2<i32>(0, 0), isize - vec2<i32>(1, 1));
    let n = normalize(normal);
    let v = normalize(pass_u.eye.xyz - world);
    // speculum::tangent_frame (Duff et al. 2017).
    let sign = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (sign + n.z);
    let bb = n.x * n.y * a;
    out.t = vec3<f32>(1.0 + sign * n.x * n.x * a, sign * bb, -sign * n.x);
    out.b = vec3<f32>(bb, sign + n.y * n.y * a, -n.y);
    out.n = n;
    out.v = v;
    out.vl = vec3<f32>(dot(v, out.t), dot(v, out.b), max(dot(v, n), 1e-4));
    out.s = glossy_inv_distance(world, texel);
    return out;
}

// The mirror's colour from the filtered reflection `c`.
fn glossy_colour(c: vec3<f32>, world: vec3<f32>, normal: vec3<f32>) -> vec4<f32> {
    let surface = (1.0 - pass_u.overlay.w) * pass_u.dim.x * weighted_surface(world, normal);
    return vec4<f32>(c * overlaid_weight(object_u.color.rgb) + surface, 1.0);
}

// The taps read at points (speculum::glossy_taps up to roughness 0.25),
// and the measurement modes (GlossyFilter).
@fragment
fn fs_glossy(
    //!VIEW_INDEX
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    let count = max(glossy_u.size.z, 1u);
    let mode = u32(glossy_u.params.w);
    var sum = vec3<f32>(0.0);
    if mode == 1u {
        let centre = glossy_texel(glossy_u.matrix * vec4<f32>(world, 1.0)).xy;
        for (var i = 0u; i < count; i++) {
            let r = glossy_u.params.y * sqrt((f32(i) + 0.5) / f32(count));
            let phi = 6.2831853 * f32(reverseBits(i)) * 2.3283064e-10;
            sum += glossy_bilinear(centre + r * vec2<f32>(cos(phi), sin(phi)));
        }
        return glossy_colour(sum / f32(count), world, normal);
    }
    let alpha = glossy_u.params.x;
    let f = glossy_setup(world, normal);
    var width = 0.0;
    var weights = 0.0;
    for (var i = 0u; i < count; i++) {
        let tap = glossy_lobe_tap(i, vec2<f32>(1.0, 0.0), f.vl, alpha, f.t, f.b, f.n, f.c0, f.s, world);
        if tap.ok {
            sum += tap.w * glossy_bilinear(tap.xy);
            let size = vec2<f32>(glossy_u.size.xy);
            let d = clamp(tap.xy, vec2<f32>(0.5), size - 0.5) - f.centre;
            width += tap.w * length(d);
        } else if tap.w > 0.0 {
            // Behind the pass's eye: the central texel stands in.
            sum += tap.w * glossy_bilinear(f.centre);
        }
        weights += tap.w;
    }
    if mode == 2u {
        return vec4<f32>(min(width / max(weights, 1e-6) / 64.0, 1.0), 0.0, 0.0, 1.0);
    }
    return glossy_colour(sum / f32(count), world, normal);
}

// The prefiltered taps (speculum::glossy_taps beyond roughness 0.25): each
// tap's share of solid angle taken to texels^2 where it lands (the lobe's
// two axes projected at the tap's point), read from the pyramid with the
// variance of a square of that area. The taps' disc is turned about the
// normal by an angle from the pixel (interleaved gradient noise, Jimenez
// 2014): the same 8 directions at every pixel drew 8 faint copies of the
// reflection in a star, a turn per pixel draws a fine grain instead. Its
// own entry point, not a branch: a software rasteriser pays for both sides
// of a branch.
@fragment
fn fs_glossy_prefiltered(
    //!VIEW_INDEX
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    let count = max(glossy_u.size.z, 1u);
    let alpha = glossy_u.params.x;
    let f = glossy_setup(world, normal);
    // The density of the taps' directions is G1(v) D(m) / (4 v.n)
    // (speculum::GlossyTap::pdf): each tap stands for 1 / (N pdf)
    // steradians around it.
    let share = 4.0 * f.vl.z / (f32(count) * glossy_g1(f.vl, alpha));
    // Two unit directions across the mirror direction (the lobe's axes),
    // as texture coordinates.
    let l0 = 2.0 * dot(f.v, f.n) * f.n - f.v;
    var e1 = cross(l0, f.n);
    if dot(e1, e1) < 1e-12 {
        e1 = f.t;
    }
    e1 = normalize(e1);
    let d1 = glossy_u.matrix * vec4<f32>(e1, 0.0);
    let d2 = glossy_u.matrix * vec4<f32>(cross(l0, e1), 0.0);
    let g = fract(52.9829189 * fract(dot(floor(clip.xy), vec2<f32>(0.06711056, 0.00583715))));
    let turn = vec2<f32>(cos(6.2831853 * g), sin(6.2831853 * g));
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < count; i++) {
        let tap = glossy_lobe_tap(i, turn, f.vl, alpha, f.t, f.b, f.n, f.c0, f.s, world);
        if tap.ok {
            let omega = share / glossy_ndf(tap.mz, alpha);
            let j1 = length(glossy_texel_derivative(tap.h, d1));
            let j2 = length(glossy_texel_derivative(tap.h, d2));
            sum += tap.w * glossy_blurred(tap.xy, omega * j1 * j2 / 12.0);
        } else if tap.w > 0.0 {
            sum += tap.w * glossy_bilinear(f.centre);
        }
    }
    return glossy_colour(sum / f32(count), world, normal);
}
