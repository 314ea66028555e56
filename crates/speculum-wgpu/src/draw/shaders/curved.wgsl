// Curved reflectors and refraction: the virtual-vertex vertex shaders
// (module `curved`). Appended to scene.wgsl in its clip-distance variant
// only: every draw here clips by clip_distances[0].
//
// pass_u.curved (see uniforms.rs):
//   sphere mirror  [0] = (centre, radius), [1] = (eye, 0)
//   water          [0] = (unit normal n, d) of the interface, [1] = (eye, 0),
//                  [2] = (n1 on the eye's side, n2 on the other, 0, 0)
//
// These are f32 ports of the core crate's f64 solvers
// (crates/speculum/src/sphere_mirror.rs, refraction.rs; derivations in
// docs/curved-and-refraction.md), which the CPU tests check them against
// through the rendered images.

// A clip distance far below zero: a triangle with one vertex that has no
// image keeps at most a 1e-6 sliver next to the others.
const NO_IMAGE: f32 = -1.0e6;

// (Q, Q') of Q(t) = a (t^4 - 1) + b t^3 + d t.
fn quartic(q: vec3<f32>, t: f32) -> vec2<f32> {
    let t2 = t * t;
    return vec2<f32>(
        q.x * (t2 * t2 - 1.0) + t * (q.y * t2 + q.z),
        t2 * (4.0 * q.x * t + 3.0 * q.y) + q.z,
    );
}

// ((1 - t^2), 2 t) / (1 + t^2).
fn unit_at(t: f32) -> vec2<f32> {
    let t2 = t * t;
    return vec2<f32>(1.0 - t2, 2.0 * t) / (1.0 + t2);
}

fn any_orthogonal(u: vec3<f32>) -> vec3<f32> {
    var axis = vec3<f32>(1.0, 0.0, 0.0);
    if abs(u.x) > 0.5 {
        axis = vec3<f32>(0.0, 1.0, 0.0);
    }
    return normalize(axis - u * dot(axis, u));
}

// The convex sphere mirror's virtual vertex of world point x for the eye:
// xyz V, w 1 where x has a reflection, w -1 where it has none (eye not
// outside, x inside, or no point of the sphere seen from both).
fn sphere_virtual_vertex(c: vec3<f32>, r: f32, eye: vec3<f32>, x: vec3<f32>) -> vec4<f32> {
    let de = eye - c;
    let dx = x - c;
    let e = length(de);
    let xl = length(dx);
    if !(e > r) || !(xl >= r) {
        return vec4<f32>(x, -1.0);
    }
    // The plane of C, E, X: u towards E, v perpendicular on X's side.
    let u = de / e;
    let xc = dot(dx, u);
    let w = dx - u * xc;
    let wl = length(w);
    var v = any_orthogonal(u);
    var xs = 0.0;
    if wl > 1.0e-6 * xl {
        v = w / wl;
        xs = wl;
    }
    // (cos, sin) of theta / 2 without cancellation.
    var h = vec2<f32>(xs, xl - xc);
    if xc >= 0.0 {
        h = vec2<f32>(xl + xc, xs);
    }
    let hl = length(h);
    var cs = 1.0;
    var sn = 0.0;
    if hl > 0.0 {
        cs = h.x / hl;
        sn = h.y / hl;
    }
    let b1 = u * cs + v * sn;
    let b2 = v * cs - u * sn;
    let eye2 = vec2<f32>(e * cs, -e * sn);
    let point2 = vec2<f32>(xl * cs, xl * sn);
    let q = vec3<f32>(
        r * (xl - e) * sn,
        4.0 * e * xl + 2.0 * r * (e + xl) * cs,
        2.0 * r * (e + xl) * cs - 4.0 * e * xl,
    );
    let half_arc = sn / (1.0 + cs);
    // Halley from the bisector, accepted when it converges on the arc to a
    // point seen from both (the root is unique there).
    var t = 0.0;
    var found = false;
    for (var i = 0; i < 8; i++) {
        let fd = quartic(q, t);
        let ddf = 6.0 * t * (2.0 * q.x * t + q.y);
        let step = 2.0 * fd.x * fd.y / (2.0 * fd.y * fd.y - fd.x * ddf);
        t -= step;
        if !(abs(t) <= half_arc) {
            break;
        }
        if abs(step) <= 1.0e-5 {
            let n = unit_at(t);
            let p = r * n;
            found = dot(eye2 - p, n) > 0.0 && dot(point2 - p, n) > 0.0;
            break;
        }
    }
    if !found {
        // The part of the arc seen from both, [lo, hi], and a bracketed
        // Newton / bisection solve in it.
        let ca_e = r / e;
        let sa_e = sqrt((e - r) * (e + r)) / e;
        let ca_x = r / xl;
        let sa_x = sqrt((xl - r) * (xl + r)) / xl;
        let t_x = (sn * ca_x - cs * sa_x) / (1.0 + cs * ca_x + sn * sa_x);
        let t_e = (cs * sa_e - sn * ca_e) / (1.0 + cs * ca_e + sn * sa_e);
        var lo = max(t_x, -half_arc);
        var hi = min(t_e, half_arc);
        if !(lo <= hi) {
            return vec4<f32>(x, -1.0);
        }
        let flo = quartic(q, lo).x;
        let fhi = quartic(q, hi).x;
        if (flo > 0.0) == (fhi > 0.0) {
            t = select(hi, lo, abs(flo) <= abs(fhi));
        } else {
            let rising = fhi > 0.0;
            t = clamp(0.0, lo, hi);
            for (var i = 0; i < 60; i++) {
                let fd = quartic(q, t);
                if fd.x == 0.0 {
                    break;
                }
                if (fd.x > 0.0) == rising {
                    hi = t;
                } else {
                    lo = t;
                }
                var next = t - fd.x / fd.y;
                if !(next > lo && next < hi) {
                    next = 0.5 * (lo + hi);
                }
                let done = abs(next - t) <= 1.0e-7 || hi - lo <= 1.0e-7;
                t = next;
                if done {
                    break;
                }
            }
        }
    }
    // V = X mirrored in the tangent plane at P.
    let n = unit_at(t);
    let k = 2.0 * dot(point2 - r * n, n);
    let v2 = point2 - k * n;
    return vec4<f32>(c + b1 * v2.x + b2 * v2.y, 1.0);
}

// Objects seen in a convex sphere mirror: each vertex at its virtual
// vertex (its depth is the virtual vertex's: |E - V| is the light path
// length), lit with its own world normal. Clip distance 0 is the distance
// outside the sphere, |X - C| - r: a triangle running into the mirror is
// cut where it meets the surface (a vertex inside is placed at the image
// of its radial projection onto the sphere, which is that point itself, so
// the cut lands on the surface up to the linear interpolation); vertices
// without a reflection clip their triangles away.
@vertex
fn vs_sphere_reflected(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> SceneOut {
    //!VIEW_PASS
    var out: SceneOut;
    let c = pass_u.curved[0].xyz;
    let r = pass_u.curved[0].w;
    let xl = length(position - c);
    var projected = position;
    if xl < r && xl > 0.0 {
        projected = c + (position - c) * (r * (1.0 + 1.0e-6) / xl);
    }
    let image = sphere_virtual_vertex(c, r, pass_u.curved[1].xyz, projected);
    out.clip_position = pass_u.projection * (pass_u.view * vec4<f32>(image.xyz, 1.0));
    out.normal = normal;
    for (var i = 0u; i < 8u; i++) {
        out.clip[i] = 1.0;
    }
    out.clip[0] = xl - r;
    if image.w < 0.0 {
        out.clip[0] = NO_IMAGE;
    }
    return out;
}

// The root of F(tau) = a tau + b tau / sqrt(m^2 + (m^2 - 1) tau^2) - x,
// a, b, x > 0, m >= 1: Newton from the paraxial guess, below the root; F is
// increasing and concave, so the iterates rise monotonically to it.
fn rarer_tangent(a: f32, b: f32, m: f32, x: f32) -> f32 {
    let m2 = m * m;
    var tau = x * m / (a * m + b);
    for (var i = 0; i < 32; i++) {
        let inv = inverseSqrt(m2 + (m2 - 1.0) * tau * tau);
        let f = a * tau + b * tau * inv - x;
        if !(f < 0.0) {
            break;
        }
        let step = -f / (a + b * m2 * inv * inv * inv);
        tau += step;
        if !(step > 1.0e-6 * tau) {
            break;
        }
    }
    return tau;
}

// The refraction virtual vertex of world point x (xyz) and its signed
// distance to the interface on the side away from the eye (w, positive
// there).
fn refraction_virtual_vertex(x: vec3<f32>) -> vec4<f32> {
    let plane = pass_u.curved[0];
    let eye = pass_u.curved[1].xyz;
    let n1 = pass_u.curved[2].x;
    let n2 = pass_u.curved[2].y;
    let se = dot(plane.xyz, eye) + plane.w;
    let sx = dot(plane.xyz, x) + plane.w;
    let beyond = select(sx, -sx, se > 0.0);
    if !(beyond > 0.0) {
        return vec4<f32>(x, beyond);
    }
    let up = select(-plane.xyz, plane.xyz, se > 0.0);
    let h = abs(se);
    let depth = abs(sx);
    let eye_foot = eye - up * h;
    let point_foot = x + up * depth;
    let dist = length(point_foot - eye_foot);
    let nn = n2 / n1;
    var apparent = depth / nn;
    if dist > 0.0 {
        if nn >= 1.0 {
            let tau = rarer_tangent(h, depth, nn, dist);
            apparent = depth * inverseSqrt(nn * nn + (nn * nn - 1.0) * tau * tau);
        } else {
            let m = 1.0 / nn;
            let tau = rarer_tangent(depth, h, m, dist);
            apparent = depth * sqrt(m * m + (m * m - 1.0) * tau * tau);
        }
    }
    return vec4<f32>(point_foot - up * apparent, beyond);
}

// Objects seen through water: the part beyond the interface (clip distance
// 0 at the plane, where the virtual vertex is the point itself), each
// vertex at its refraction virtual vertex, lit with its world normal.
@vertex
fn vs_water_refracted(
    //!VIEW_INDEX
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
) -> SceneOut {
    //!VIEW_PASS
    var out: SceneOut;
    let image = refraction_virtual_vertex(position);
    out.clip_position = pass_u.projection * (pass_u.view * vec4<f32>(image.xyz, 1.0));
    out.normal = normal;
    for (var i = 0u; i < 8u; i++) {
        out.clip[i] = 1.0;
    }
    out.clip[0] = image.w;
    return out;
}

// The water rectangle's mask: discards the pixels whose eye ray is totally
// internally reflected (k = 1 - eta^2 (1 - cos_i^2) < 0, eta = n1 / n2).
@fragment
fn fs_water_mask(
    //!VIEW_INDEX
    @location(1) world: vec3<f32>,
) -> @location(0) vec4<f32> {
    //!VIEW_PASS
    let d = normalize(world - pass_u.curved[1].xyz);
    let cos_i = dot(d, pass_u.curved[0].xyz);
    let eta = pass_u.curved[2].x / pass_u.curved[2].y;
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        discard;
    }
    return vec4<f32>(0.0, 0.0, 0.0, 1.0);
}
