// Curved surfaces by per-pixel ray casting (module `raycast`): a sphere
// mirror or water surface is drawn as a mesh that covers it, and each of
// its fragments finds the exact surface point on its eye ray, then follows
// the reflected (refracted) ray through the whole scene, as the reference
// tracer does (crates/speculum-scene/src/trace.rs), in f32. Appended to
// scene.wgsl in both variants.
//
// The scene is one read-only storage buffer of 16-byte slots (group 2,
// binding 3), f32 values stored as their bits; see raycast.rs for the
// layout. pass_u.eye is the pass's eye (its virtual eye in a reflection
// pass) and, in w, how many reflections lie before it (the pass depth).
// A ray-cast drawable's colour block names its surface: color.x is the
// kind (1 sphere mirror, 2 water), color.y its index.

@group(2) @binding(3) var<storage, read> scene_data: array<vec4<u32>>;

const HIT_NONE: u32 = 0u;
const HIT_OBJECT: u32 = 1u;
const HIT_MIRROR: u32 = 2u;
const HIT_SPHERE: u32 = 3u;
const HIT_WATER: u32 = 4u;

// Secondary rays ignore hits nearer than this times max(1, |p|) (the
// largest coordinate of the point they leave): 100 times the tracer's
// 1e-7, 84 to 168 f32 ulps of |p|. It matters only where another surface
// touches the one the ray leaves.
const RAY_EPSILON: f32 = 1.0e-5;

fn slot(i: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(scene_data[i]);
}

struct Hit {
    t: f32,
    kind: u32,
    index: u32,
    // An object's shading normal (outward; a mesh triangle's stored normal).
    normal: vec3<f32>,
};

fn no_hit() -> Hit {
    return Hit(0.0, HIT_NONE, 0u, vec3<f32>(0.0));
}

// Slab test: the entry distance if in [t_min, t_max], else the exit
// distance if in it (the ray starts inside), with the face's outward
// normal; w < 0: no hit. Axes the ray runs parallel to are skipped, or
// miss when the origin is outside their slab.
fn ray_box(o: vec3<f32>, d: vec3<f32>, lo: vec3<f32>, hi: vec3<f32>, t_min: f32, t_max: f32) -> vec4<f32> {
    var t0 = -3.0e38;
    var t1 = 3.0e38;
    var axis0 = 0u;
    var axis1 = 0u;
    for (var a = 0u; a < 3u; a++) {
        if d[a] == 0.0 {
            if o[a] < lo[a] || o[a] > hi[a] {
                return vec4<f32>(0.0, 0.0, 0.0, -1.0);
            }
            continue;
        }
        var ta = (lo[a] - o[a]) / d[a];
        var tb = (hi[a] - o[a]) / d[a];
        if ta > tb {
            let s = ta;
            ta = tb;
            tb = s;
        }
        if ta > t0 {
            t0 = ta;
            axis0 = a;
        }
        if tb < t1 {
            t1 = tb;
            axis1 = a;
        }
    }
    if t0 > t1 {
        return vec4<f32>(0.0, 0.0, 0.0, -1.0);
    }
    var n = vec3<f32>(0.0);
    if t0 >= t_min && t0 <= t_max {
        n[axis0] = -sign(d[axis0]);
        return vec4<f32>(n, t0);
    }
    if t1 >= t_min && t1 <= t_max {
        n[axis1] = sign(d[axis1]);
        return vec4<f32>(n, t1);
    }
    return vec4<f32>(0.0, 0.0, 0.0, -1.0);
}

// Whether the line o + t d (any t) meets the box: the tracer's mesh
// bounds test.
fn line_crosses_box(o: vec3<f32>, d: vec3<f32>, lo: vec3<f32>, hi: vec3<f32>) -> bool {
    return box_overlaps(o, d, lo, hi, -3.0e38, 3.0e38);
}

// The roots of |o + t d - c| = r for unit d, (near, far); w = 0: the line
// misses. With b = dot(d, o - c), the discriminant r^2 - |o - c|^2 + b^2
// is computed as r^2 - |q|^2 with q = (o - c) - b d, the vector from the
// centre to the line's nearest point: no cancellation of two large squares
// when the sphere is far from o (f32 has no digits to spare there).
fn sphere_roots(o: vec3<f32>, d: vec3<f32>, c: vec3<f32>, r: f32) -> vec3<f32> {
    let oc = o - c;
    let b = dot(d, oc);
    let q = oc - b * d;
    let disc = (r - length(q)) * (r + length(q));
    if disc < 0.0 {
        return vec3<f32>(0.0);
    }
    let s = sqrt(disc);
    return vec3<f32>(-b - s, -b + s, 1.0);
}

// Whether the ray meets the box at some t in [t_min, t_max].
fn box_overlaps(o: vec3<f32>, d: vec3<f32>, lo: vec3<f32>, hi: vec3<f32>, t_min: f32, t_max: f32) -> bool {
    var t0 = t_min;
    var t1 = t_max;
    for (var a = 0u; a < 3u; a++) {
        if d[a] == 0.0 {
            if o[a] < lo[a] || o[a] > hi[a] {
                return false;
            }
            continue;
        }
        let ta = (lo[a] - o[a]) / d[a];
        let tb = (hi[a] - o[a]) / d[a];
        t0 = max(t0, min(ta, tb));
        t1 = min(t1, max(ta, tb));
    }
    return t0 <= t1;
}

// |o + t d - c| = r for unit d: the smaller root in [t_min, t_max], else
// the larger; < 0: none.
fn ray_sphere(o: vec3<f32>, d: vec3<f32>, c: vec3<f32>, r: f32, t_min: f32, t_max: f32) -> f32 {
    let roots = sphere_roots(o, d, c, r);
    if roots.z == 0.0 {
        return -1.0;
    }
    if roots.x >= t_min && roots.x <= t_max {
        return roots.x;
    }
    if roots.y >= t_min && roots.y <= t_max {
        return roots.y;
    }
    return -1.0;
}

// A convex polygon of `count` vertex slots from `first` (counter-clockwise
// about `n`, edges inclusive), from either side; < 0: none.
fn ray_polygon(o: vec3<f32>, d: vec3<f32>, first: u32, count: u32, n: vec3<f32>, t_min: f32, t_max: f32) -> f32 {
    let denom = dot(d, n);
    if denom == 0.0 {
        return -1.0;
    }
    let t = dot(slot(first).xyz - o, n) / denom;
    if !(t >= t_min && t <= t_max) {
        return -1.0;
    }
    let p = o + d * t;
    for (var i = 0u; i < count; i++) {
        let a = slot(first + i).xyz;
        let b = slot(first + (i + 1u) % count).xyz;
        if dot(cross(b - a, p - a), n) < 0.0 {
            return -1.0;
        }
    }
    return t;
}

// The nearest hit with t in [t_min, inf) of a ray leaving surface
// (leave_kind, leave_index): the plane it leaves is skipped, a sphere it
// leaves can only be met at the chord's other end.
fn nearest(o: vec3<f32>, d: vec3<f32>, t_min: f32, leave_kind: u32, leave_index: u32) -> Hit {
    let counts = scene_data[0];
    let at = scene_data[1];
    var best = no_hit();
    var limit = 3.0e38;
    for (var i = 0u; i < counts.x; i++) {
        let base = at.x + 4u * i;
        let head = scene_data[base];
        let a = slot(base + 1u);
        let b = slot(base + 2u).xyz;
        if head.x == 0u {
            let h = ray_box(o, d, a.xyz, b, t_min, limit);
            if h.w >= 0.0 {
                limit = h.w;
                best = Hit(h.w, HIT_OBJECT, i, h.xyz);
            }
        } else if head.x == 1u {
            let t = ray_sphere(o, d, a.xyz, a.w, t_min, limit);
            if t >= 0.0 {
                limit = t;
                best = Hit(t, HIT_OBJECT, i, ((o - a.xyz) + d * t) / a.w);
            }
        } else {
            // A mesh: its bounding box, then its bounding volume hierarchy
            // (raycast.rs, BvhNode) walked without a stack, and two-sided
            // Moller-Trumbore in the leaves.
            if !line_crosses_box(o, d, a.xyz, b) {
                continue;
            }
            // The slab test rounds at the origin's scale: widen the boxes by
            // a few ulps of it (the nodes' own padding is at their scale).
            let grow = vec3<f32>(4.0e-7 * max(abs(o.x), max(abs(o.y), abs(o.z))));
            var n = 0u;
            while n < head.z {
                let lo = scene_data[head.w + 2u * n];
                let hi = scene_data[head.w + 2u * n + 1u];
                let meets = box_overlaps(o, d, bitcast<vec3<f32>>(lo.xyz) - grow, bitcast<vec3<f32>>(hi.xyz) + grow, t_min, limit);
                if lo.w == 0u && !meets {
                    n = hi.w;
                    continue;
                }
                n += 1u;
                if !meets {
                    continue;
                }
                for (var k = hi.w; k < hi.w + lo.w; k++) {
                    let tri = head.y + 4u * k;
                    let ta = slot(tri).xyz;
                    let e1 = slot(tri + 1u).xyz;
                    let e2 = slot(tri + 2u).xyz;
                    let p = cross(d, e2);
                    let det = dot(e1, p);
                    if det == 0.0 {
                        continue;
                    }
                    let inv = 1.0 / det;
                    let s = o - ta;
                    let u = dot(s, p) * inv;
                    if u < 0.0 || u > 1.0 {
                        continue;
                    }
                    let q = cross(s, e1);
                    let v = dot(d, q) * inv;
                    if v < 0.0 || u + v > 1.0 {
                        continue;
                    }
                    let t = dot(e2, q) * inv;
                    if t >= t_min && t <= limit {
                        limit = t;
                        best = Hit(t, HIT_OBJECT, i, slot(tri + 3u).xyz);
                    }
                }
            }
        }
    }
    for (var i = 0u; i < counts.y; i++) {
        if leave_kind == HIT_MIRROR && leave_index == i {
            continue;
        }
        let base = at.y + 6u * i;
        let head = scene_data[base];
        let t = ray_polygon(o, d, head.x, head.y, slot(base + 1u).xyz, t_min, limit);
        if t >= 0.0 {
            limit = t;
            best = Hit(t, HIT_MIRROR, i, vec3<f32>(0.0));
        }
    }
    for (var i = 0u; i < counts.z; i++) {
        let s = slot(at.z + 2u * i);
        var t = -1.0;
        if leave_kind == HIT_SPHERE && leave_index == i {
            let chord = -2.0 * dot(d, o - s.xyz);
            if chord >= t_min && chord <= limit {
                t = chord;
            }
        } else {
            t = ray_sphere(o, d, s.xyz, s.w, t_min, limit);
        }
        if t >= 0.0 {
            limit = t;
            best = Hit(t, HIT_SPHERE, i, vec3<f32>(0.0));
        }
    }
    for (var i = 0u; i < counts.w; i++) {
        if leave_kind == HIT_WATER && leave_index == i {
            continue;
        }
        let base = at.w + 3u * i;
        let head = scene_data[base];
        let t = ray_polygon(o, d, head.x, head.y, slot(base + 1u).xyz, t_min, limit);
        if t >= 0.0 {
            limit = t;
            best = Hit(t, HIT_WATER, i, vec3<f32>(0.0));
        }
    }
    return best;
}

fn texel(first: u32, size: vec2<i32>, x: i32, y: i32) -> vec3<f32> {
    let at = clamp(vec2<i32>(x, y), vec2<i32>(0, 0), size - vec2<i32>(1, 1));
    let word = first + u32(at.y * size.x + at.x);
    let rgb = scene_data[word / 4u][word % 4u];
    return vec3<f32>(f32(rgb & 0xffu), f32((rgb >> 8u) & 0xffu), f32((rgb >> 16u) & 0xffu)) / 255.0;
}

// A shiny mirror's unlit base colour at p: its colour, or its texture
// sampled bilinearly as the tracer does (see surface_base in scene.wgsl).
fn mirror_base(base: u32, p: vec3<f32>) -> vec3<f32> {
    let head = scene_data[base];
    if head.z != 2u {
        return slot(base + 3u).xyz;
    }
    let tex = scene_data[base + 3u];
    let size = vec2<i32>(i32(tex.y), i32(tex.z));
    let uv_u = slot(base + 4u);
    let uv_v = slot(base + 5u);
    let u = dot(uv_u.xyz, p) + uv_u.w;
    let v = dot(uv_v.xyz, p) + uv_v.w;
    let x = clamp(u * f32(size.x) - 0.5, -1.0, f32(size.x));
    let y = clamp(v * f32(size.y) - 0.5, -1.0, f32(size.y));
    let x0 = floor(x);
    let y0 = floor(y);
    let i = i32(x0);
    let j = i32(y0);
    let top = mix(texel(tex.x, size, i, j), texel(tex.x, size, i + 1, j), x - x0);
    let bottom = mix(texel(tex.x, size, i, j + 1), texel(tex.x, size, i + 1, j + 1), x - x0);
    return mix(top, bottom, y - y0);
}

// Snell's law for unit d meeting a surface whose unit normal f faces it,
// eta = n1 / n2; w = 0: total internal reflection.
fn refract_ray(d: vec3<f32>, f: vec3<f32>, eta: f32) -> vec4<f32> {
    let cos_i = -dot(d, f);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(normalize(eta * d + (eta * cos_i - sqrt(k)) * f), 1.0);
}

// What a ray along d returns when its next hit is `first`, from o, with
// `bounces` reflections and refractions behind it: the tracer's loop.
fn shade_path(first: Hit, origin: vec3<f32>, direction: vec3<f32>, bounces_before: u32) -> vec3<f32> {
    let max_bounces = scene_data[2].x;
    let at = scene_data[1];
    var hit = first;
    var o = origin;
    var d = direction;
    var bounces = bounces_before;
    var gathered = vec3<f32>(0.0);
    var weight = vec3<f32>(1.0);
    // Each round ends the ray or counts one bounce: max_bounces + 1 rounds
    // at most (the scene format caps max_bounces at 1024).
    for (var round = 0u; round <= min(max_bounces, 1024u); round++) {
        if round > 0u {
            let scale = max(1.0, max(abs(o.x), max(abs(o.y), abs(o.z))));
            hit = nearest(o, d, RAY_EPSILON * scale, hit.kind, hit.index);
        }
        if hit.kind == HIT_NONE {
            return gathered + weight * pass_u.background.rgb;
        }
        let p = o + d * hit.t;
        var factor = vec3<f32>(1.0);
        var next = d;
        if hit.kind == HIT_OBJECT {
            let color = slot(at.x + 4u * hit.index + 3u).rgb;
            return gathered + weight * color * shade_factor(hit.normal);
        } else if hit.kind == HIT_MIRROR {
            let base = at.y + 6u * hit.index;
            let n = slot(base + 1u).xyz;
            if dot(d, n) > 0.0 {
                return gathered;
            }
            let rm = slot(base + 2u);
            var mix_weight = 1.0;
            if scene_data[base].z != 0u {
                mix_weight = rm.w;
                gathered += weight * (1.0 - mix_weight) * mirror_base(base, p) * shade_factor(n);
            }
            factor = mix_weight * rm.rgb;
            next = normalize(d - 2.0 * dot(d, n) * n);
        } else if hit.kind == HIT_SPHERE {
            let s = slot(at.z + 2u * hit.index);
            let m = slot(at.z + 2u * hit.index + 1u);
            // (o - c) + t d, not p - c: p is rounded at |p|, the sphere's
            // own scale may be much smaller.
            let outward = normalize((o - s.xyz) + d * hit.t);
            let dn = dot(d, outward);
            let concave = m.w > 0.5;
            if (concave && !(dn > 0.0)) || (!concave && !(dn < 0.0)) {
                return gathered;
            }
            factor = m.rgb;
            next = normalize(d - 2.0 * dn * outward);
        } else {
            let base = at.w + 3u * hit.index;
            let nw = slot(base + 1u);
            var n1 = 1.0;
            var n2 = nw.w;
            var f = nw.xyz;
            if !(dot(d, nw.xyz) < 0.0) {
                n1 = nw.w;
                n2 = 1.0;
                f = -nw.xyz;
            }
            let r = refract_ray(d, f, n1 / n2);
            if r.w == 0.0 {
                return gathered;
            }
            factor = slot(base + 2u).rgb;
            next = r.xyz;
        }
        if bounces >= max_bounces {
            return gathered;
        }
        bounces += 1u;
        weight *= factor;
        o = p;
        d = next;
    }
    return gathered;
}

// The marker SAMPLE_AT (pipeline.rs) is the perspective, per-sample
// interpolation attribute in the module for multisampled targets on devices with sample-rate shading:
// the fragment shader then runs per sample, at the sample's position, so
// the outline, depth and colour of a ray-cast surface are resolved like any
// multisampled edge; elsewhere it is removed (one ray per pixel centre).
struct RayCastOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0)
    //!SAMPLE_AT
    world: vec3<f32>,
    //!CLIP_MEMBER
};

@vertex
fn vs_raycast(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> RayCastOut {
    //!VIEW_PASS
    var out: RayCastOut;
    let world = vec4<f32>(position, 1.0);
    out.clip_position = pass_u.projection * (pass_u.view * world);
    out.world = position;
    //!CLIP_WRITE
    return out;
}

// Whether surface point p is one this pass's rays can meet: in front of
// the eye, on the kept side of every clip plane (a reflection pass's
// mirror plane, the clip-plane technique's portal planes) and, for the
// camera's own rays (no reflection before them), between near and far
// (0 <= z <= w in both depth orders).
fn seen_by_pass(p: vec3<f32>) -> bool {
    let x = vec4<f32>(p, 1.0);
    let clip = pass_u.projection * (pass_u.view * x);
    if !(clip.w > 0.0) || dot(pass_u.clip_plane, x) < 0.0 {
        return false;
    }
    for (var i = 0u; i < 7u; i++) {
        if dot(pass_u.extra_clip[i], x) < 0.0 {
            return false;
        }
    }
    return pass_u.eye.w > 0.5 || (clip.z >= 0.0 && clip.z <= clip.w);
}

struct RayCastFragment {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_raycast(
    //!VIEW_INDEX
    @location(0)
    //!SAMPLE_AT
    world: vec3<f32>,
) -> RayCastFragment {
    //!VIEW_PASS
    let eye = pass_u.eye.xyz;
    let d = normalize(world - eye);
    let kind = u32(object_u.color.x + 0.5);
    let index = u32(object_u.color.y + 0.5);
    let at = scene_data[1];
    var hit = no_hit();
    if kind == 1u {
        let s = slot(at.z + 2u * index);
        let roots = sphere_roots(eye, d, s.xyz, s.w);
        if roots.z != 0.0 {
            for (var k = 0; k < 2; k++) {
                let t = select(roots.x, roots.y, k == 1);
                if t > 0.0 && seen_by_pass(eye + d * t) {
                    hit = Hit(t, HIT_SPHERE, index, vec3<f32>(0.0));
                    break;
                }
            }
        }
    } else {
        let base = at.w + 3u * index;
        let n = slot(base + 1u).xyz;
        let denom = dot(d, n);
        if denom != 0.0 {
            let t = dot(slot(scene_data[base].x).xyz - eye, n) / denom;
            if t > 0.0 && seen_by_pass(eye + d * t) {
                hit = Hit(t, HIT_WATER, index, vec3<f32>(0.0));
            }
        }
    }
    if hit.kind == HIT_NONE {
        discard;
    }
    let p = eye + d * hit.t;
    let clip = pass_u.projection * (pass_u.view * vec4<f32>(p, 1.0));
    var out: RayCastFragment;
    out.color = vec4<f32>(overlaid(shade_path(hit, eye, d, u32(pass_u.eye.w + 0.5))), 1.0);
    out.depth = clamp(clip.z / clip.w, 0.0, 1.0);
    return out;
}
