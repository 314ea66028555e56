//! [`SampleRay`]: rays from the eye followed through their mirror bounces in
//! 3D, for drawing in the diagram.
//!
//! ```text
//! primary ray   Tracer::primary_ray_at(x, height / 2), x = (i + 0.5) width / n, i = 0..n
//!               hits count at view depth in [near, far], as in the reference tracer
//! each segment  nearest hit among objects (box, sphere, mesh surfaces) and mirrors
//!               (the mirror just left is skipped; hits closer than epsilon ignored)
//! mirror front  dot(d, n) < 0: bounce with speculum::reflect_vector(plane, d)
//! mirror back   the ray stops (the mirror is opaque from behind)
//! sphere mirror, water
//!               the ray stops there (RayStop::Surface): sample rays follow planar
//!               mirrors only; the diagram shows a sphere mirror's reflections as
//!               the core's reflection points and virtual vertices instead
//! ```
//!
//! The bounce rule comes from the core crate; the scene crate's reference
//! tracer, which derives it independently, must agree on each ray's mirror
//! path (the tests check this).

use speculum::{Plane, reflect_vector};
use speculum_scene::glam::{Vec2, Vec3};
use speculum_scene::{Scene, Shape, Tracer};

/// How a sample ray's drawing ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RayStop {
    /// It hit nothing: drawn out to the edge of the diagram (or to the far
    /// plane for the primary segment).
    Escaped,
    /// It hit the object with this index.
    Object(usize),
    /// It hit the back of the mirror with this index.
    MirrorBack(usize),
    /// It reached the front of the mirror with this index with no bounce left.
    BounceLimit(usize),
    /// It reached a sphere mirror or a water surface, where sample rays stop.
    Surface(speculum_scene::SurfaceId),
}

/// One sample ray: its image-plane point and the polyline it follows.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRay {
    /// The image-plane point `(x, y)` in camera pixels that the primary ray passes through.
    pub pixel: Vec2,
    /// The eye, then each mirror hit, then the end point: a segment ends at its hit.
    pub points: Vec<Vec3>,
    /// The mirrors reflected from, in order (`points[k + 1]` lies on mirror `mirror_path[k]`).
    pub mirror_path: Vec<usize>,
    /// What ended it.
    pub stop: RayStop,
}

impl SampleRay {
    /// The points after the first bounce reflected back through the first
    /// mirror's plane: the ray as the eye sees it, straight through the
    /// mirror into the mirrored scene (starting at the first hit). Empty
    /// when the ray does not reflect.
    pub fn unfolded(&self, scene: &Scene) -> Vec<Vec3> {
        let Some(plane) = self
            .mirror_path
            .first()
            .and_then(|&m| mirror_plane(scene, m))
        else {
            return Vec::new();
        };
        self.points[1..]
            .iter()
            .map(|&p| speculum::reflect_point(&plane, p))
            .collect()
    }
}

/// The plane of mirror `index`, front side reflecting.
pub(crate) fn mirror_plane(scene: &Scene, index: usize) -> Option<Plane> {
    let m = scene.mirrors.get(index)?;
    Plane::from_point_normal(m.centroid(), m.normal)
}

/// Traces `n` sample rays across the middle row of the camera's image, with
/// at most `max_bounces` reflections, drawing escaped rays `escape` units long.
pub(crate) fn trace_samples(
    scene: &Scene,
    n: u32,
    max_bounces: usize,
    escape: f32,
) -> Vec<SampleRay> {
    if n == 0 {
        return Vec::new();
    }
    let tracer = Tracer::new(scene);
    let planes: Vec<Option<Plane>> = (0..scene.mirrors.len())
        .map(|i| mirror_plane(scene, i))
        .collect();
    let epsilon = tracer.epsilon() as f32 * 10.0;
    let cam = &scene.camera;
    let forward = cam.basis().forward;
    (0..n)
        .map(|i| {
            let x = (f64::from(i) + 0.5) * f64::from(cam.width) / f64::from(n);
            let y = f64::from(cam.height) * 0.5;
            let ray = tracer.primary_ray_at(x, y);
            let mut points = vec![ray.origin];
            let mut path = Vec::new();
            let (mut o, mut d) = (ray.origin, ray.direction);
            let df = d.dot(forward);
            let (mut t_min, mut t_max) = (cam.near / df, cam.far / df);
            let mut skip = None;
            let stop = loop {
                match nearest(scene, &planes, o, d, t_min, t_max, skip) {
                    None => {
                        points.push(o + d * t_max.min(escape));
                        break RayStop::Escaped;
                    }
                    Some((t, Hit::Object(i))) => {
                        points.push(o + d * t);
                        break RayStop::Object(i);
                    }
                    Some((t, Hit::Surface(s))) => {
                        points.push(o + d * t);
                        break RayStop::Surface(s);
                    }
                    Some((t, Hit::Mirror(m))) => {
                        let p = o + d * t;
                        points.push(p);
                        let Some(plane) = planes[m] else {
                            break RayStop::MirrorBack(m);
                        };
                        if d.dot(plane.normal) > 0.0 {
                            break RayStop::MirrorBack(m);
                        }
                        if path.len() >= max_bounces {
                            break RayStop::BounceLimit(m);
                        }
                        path.push(m);
                        d = reflect_vector(&plane, d).normalize();
                        o = p;
                        (t_min, t_max) = (epsilon, f32::INFINITY);
                        skip = Some(m);
                    }
                }
            };
            SampleRay {
                pixel: Vec2::new(x as f32, y as f32),
                points,
                mirror_path: path,
                stop,
            }
        })
        .collect()
}

#[derive(Debug, Clone, Copy)]
enum Hit {
    Object(usize),
    Mirror(usize),
    Surface(speculum_scene::SurfaceId),
}

fn nearest(
    scene: &Scene,
    planes: &[Option<Plane>],
    o: Vec3,
    d: Vec3,
    t_min: f32,
    t_max: f32,
    skip: Option<usize>,
) -> Option<(f32, Hit)> {
    let mut best = None;
    let mut limit = t_max;
    for (i, obj) in scene.objects.iter().enumerate() {
        if let Some(t) = hit_shape(&obj.shape, o, d, t_min, limit) {
            limit = t;
            best = Some((t, Hit::Object(i)));
        }
    }
    for (i, m) in scene.mirrors.iter().enumerate() {
        if skip == Some(i) {
            continue;
        }
        let Some(plane) = planes[i] else { continue };
        let denom = plane.normal.dot(d);
        if denom == 0.0 {
            continue;
        }
        let t = -plane.signed_distance(o) / denom;
        if !(t >= t_min && t <= limit) {
            continue;
        }
        if inside_polygon(&m.vertices, plane.normal, o + d * t) {
            limit = t;
            best = Some((t, Hit::Mirror(i)));
        }
    }
    for (i, s) in scene.sphere_mirrors.iter().enumerate() {
        let sphere = Shape::Sphere {
            center: s.center,
            radius: s.radius,
        };
        if let Some(t) = hit_shape(&sphere, o, d, t_min, limit) {
            limit = t;
            best = Some((t, Hit::Surface(speculum_scene::SurfaceId::SphereMirror(i))));
        }
    }
    for (i, w) in scene.water.iter().enumerate() {
        let denom = w.normal.dot(d);
        if denom == 0.0 {
            continue;
        }
        let t = (w.center - o).dot(w.normal) / denom;
        if t >= t_min && t <= limit && inside_polygon(&w.vertices, w.normal, o + d * t) {
            limit = t;
            best = Some((t, Hit::Surface(speculum_scene::SurfaceId::Water(i))));
        }
    }
    best
}

/// Whether `p` (on the polygon's plane) lies inside the convex polygon whose
/// vertices run counter-clockwise around `normal`.
pub(crate) fn inside_polygon(vertices: &[Vec3], normal: Vec3, p: Vec3) -> bool {
    let k = vertices.len();
    (0..k).all(|i| {
        let (a, b) = (vertices[i], vertices[(i + 1) % k]);
        (b - a).cross(p - a).dot(normal) >= 0.0
    })
}

/// The nearest surface hit of a shape with `t` in `[t_min, t_max]`.
fn hit_shape(shape: &Shape, o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> Option<f32> {
    match shape {
        Shape::Box {
            center,
            half_extents,
        } => hit_box(
            o,
            d,
            *center - *half_extents,
            *center + *half_extents,
            t_min,
            t_max,
        ),
        Shape::Sphere { center, radius } => {
            // |o + t d - c|^2 = r^2 with |d| = 1: t^2 + 2 b t + c = 0.
            let oc = o - *center;
            let b = oc.dot(d);
            let c = oc.length_squared() - radius * radius;
            let disc = b * b - c;
            if disc < 0.0 {
                return None;
            }
            let s = disc.sqrt();
            [-b - s, -b + s]
                .into_iter()
                .find(|t| *t >= t_min && *t <= t_max)
        }
        Shape::Mesh(mesh) => {
            hit_box(
                o,
                d,
                mesh.bounds_min,
                mesh.bounds_max,
                f32::NEG_INFINITY,
                t_max,
            )?;
            let mut best: Option<f32> = None;
            for tri in &mesh.triangles {
                let [a, b, c] = tri.vertices;
                // Möller–Trumbore, two-sided.
                let (e1, e2) = (b - a, c - a);
                let pv = d.cross(e2);
                let det = e1.dot(pv);
                if det.abs() < 1e-12 {
                    continue;
                }
                let tv = o - a;
                let u = tv.dot(pv) / det;
                let qv = tv.cross(e1);
                let v = d.dot(qv) / det;
                let t = e2.dot(qv) / det;
                if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= t_min && t <= best.unwrap_or(t_max)
                {
                    best = Some(t);
                }
            }
            best
        }
    }
}

/// Slab test; the box is a surface: the entry, or the exit from inside.
fn hit_box(o: Vec3, d: Vec3, lo: Vec3, hi: Vec3, t_min: f32, t_max: f32) -> Option<f32> {
    let inv = d.recip();
    let (a, b) = ((lo - o) * inv, (hi - o) * inv);
    let (near, far) = (a.min(b), a.max(b));
    let t0 = near.max_element();
    let t1 = far.min_element();
    // NaN (a ray along a slab face) compares false: no hit.
    if t0.is_nan() || t1.is_nan() || t0 > t1 {
        return None;
    }
    [t0, t1].into_iter().find(|t| *t >= t_min && *t <= t_max)
}
