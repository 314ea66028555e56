//! [`SampleRay`]: rays from the eye followed through their mirror bounces in
//! 3D, for drawing in the diagram.
//!
//! ```text
//! primary ray   Tracer::primary_ray_at(x, height / 2), x = (i + 0.5) width / n, i = 0..n
//! bounces       the reference tracer's (Tracer::trace_primary_at): its bounce points,
//!               planar mirrors only, at most max_bounces of them (the diagram's depth);
//!               the next planar mirror met is the BounceLimit
//! sphere mirror, water
//!               the ray stops there (RayStop::Surface): sample rays follow planar
//!               mirrors only; the diagram shows a sphere mirror's reflections as
//!               the core's reflection points and virtual vertices instead
//! end point     the tracer names what the last segment hit but not where: that one
//!               segment is intersected with that one object or surface (f32); an
//!               escaped ray is drawn to the far plane (primary segment) or `escape` long
//! ```
//!
//! The path is the reference tracer's, which derives reflection itself in
//! `f64`; the tests check its bounce points against the core crate's mirror
//! planes and law of reflection.

use speculum::Plane;
use speculum_scene::glam::{Vec2, Vec3};
use speculum_scene::{RayStop as TraceStop, Scene, Shape, SurfaceId, Tracer};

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
    let epsilon = tracer.epsilon() as f32 * 10.0;
    let cam = &scene.camera;
    let forward = cam.basis().forward;
    (0..n)
        .map(|i| {
            let x = (f64::from(i) + 0.5) * f64::from(cam.width) / f64::from(n);
            let y = f64::from(cam.height) * 0.5;
            let ray = tracer.primary_ray_at(x, y);
            let traced = tracer.trace_primary_at(x, y);
            let mut points = vec![ray.origin];
            let mut path = Vec::new();
            let mut stop = None;
            for bounce in &traced.bounces {
                points.push(bounce.point);
                match bounce.surface {
                    SurfaceId::Mirror(m) if path.len() < max_bounces => path.push(m),
                    SurfaceId::Mirror(m) => {
                        stop = Some(RayStop::BounceLimit(m));
                        break;
                    }
                    surface => {
                        stop = Some(RayStop::Surface(surface));
                        break;
                    }
                }
            }
            let stop = stop.unwrap_or_else(|| {
                // The last segment: from the eye within [near, far], or
                // from the last bounce.
                let (o, d, t_min, t_max) = match traced.bounces.last() {
                    Some(b) => (b.point, b.direction, epsilon, f32::INFINITY),
                    None => {
                        let df = ray.direction.dot(forward);
                        (ray.origin, ray.direction, cam.near / df, cam.far / df)
                    }
                };
                let (stop, t) = last_hit(scene, traced.stop, o, d, t_min, t_max);
                points.push(o + d * t.unwrap_or(t_max.min(escape)));
                stop
            });
            SampleRay {
                pixel: Vec2::new(x as f32, y as f32),
                points,
                mirror_path: path,
                stop,
            }
        })
        .collect()
}

/// How a ray ends whose tracing stopped with `stop` (no bounce there), and
/// the distance along its last segment `o + t d` to what stopped it (`None`
/// when it escaped, or if f32 misses what the tracer hit in f64).
fn last_hit(
    scene: &Scene,
    stop: TraceStop,
    o: Vec3,
    d: Vec3,
    t_min: f32,
    t_max: f32,
) -> (RayStop, Option<f32>) {
    let plane_t = |plane: Option<Plane>| {
        let plane = plane?;
        Some(-plane.signed_distance(o) / plane.normal.dot(d)).filter(|t| t.is_finite())
    };
    let surface_t = |surface: SurfaceId| match surface {
        SurfaceId::Mirror(m) => plane_t(mirror_plane(scene, m)),
        SurfaceId::SphereMirror(k) => {
            let s = scene.sphere_mirrors.get(k)?;
            let sphere = Shape::Sphere {
                center: s.center,
                radius: s.radius,
            };
            hit_shape(&sphere, o, d, t_min, t_max)
        }
        SurfaceId::Water(k) => plane_t(scene.water.get(k)?.plane()),
    };
    match stop {
        TraceStop::Background => (RayStop::Escaped, None),
        TraceStop::Object(i) => (
            RayStop::Object(i),
            scene
                .objects
                .get(i)
                .and_then(|obj| hit_shape(&obj.shape, o, d, t_min, t_max)),
        ),
        TraceStop::Back(s @ SurfaceId::Mirror(m)) => (RayStop::MirrorBack(m), surface_t(s)),
        TraceStop::BounceLimit(s @ SurfaceId::Mirror(m)) => (RayStop::BounceLimit(m), surface_t(s)),
        TraceStop::Back(s) | TraceStop::BounceLimit(s) => (RayStop::Surface(s), surface_t(s)),
        TraceStop::TotalInternalReflection(k) => {
            let s = SurfaceId::Water(k);
            (RayStop::Surface(s), surface_t(s))
        }
    }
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
