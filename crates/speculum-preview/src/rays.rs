//! [`SampleRay`]: rays from the eye followed through their bounces in 3D,
//! for drawing in the diagram.
//!
//! ```text
//! primary ray   Tracer::primary_ray_at(x, height / 2), x = (i + 0.5) width / n, i = 0..n
//! path          the reference tracer's (Tracer::trace_primary_at): the eye, each bounce
//!               point (planar and sphere mirrors reflect, water refracts, a portal
//!               passes it on), then where the last segment ended (Traced::last_hit)
//! jump          a segment starts where the tracer's ray leaves its bounce (Bounce::origin):
//!               on the exit B for a portal A (X_AB of the hit), off a magnifying mirror
//! depth         at most max_bounces bounces (the diagram's depth): the surface of the
//!               next one is the end, RayStop::BounceLimit, at its bounce point
//! escaped       RayStop::Background: the last segment is drawn to the far plane (the
//!               primary segment) or `escape` long (after a bounce)
//! ```
//!
//! Nothing here intersects rays with the scene: the path is the reference
//! tracer's, which derives reflection and refraction itself in `f64`; the
//! tests check its bounce points against the core crate's mirror planes
//! and the laws of reflection and refraction.

use speculum::plan::Surface;
use speculum_scene::glam::{Vec2, Vec3};
use speculum_scene::{RayStop, Scene, SurfaceId, Tracer};

use crate::portal::seen_through;

/// One sample ray: its image-plane point and the polyline it follows.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRay {
    /// The image-plane point `(x, y)` in camera pixels that the primary ray passes through.
    pub pixel: Vec2,
    /// The eye, then each bounce point, then the end point: a segment ends at its hit.
    pub points: Vec<Vec3>,
    /// The surfaces bounced off (reflected from or refracted through), in
    /// order: `points[k + 1]` lies on `surfaces[k]`.
    pub surfaces: Vec<SurfaceId>,
    /// Where the ray leaves each bounce (`origins[k]` for `surfaces[k]`):
    /// `points[k + 1]`, or off it by a magnifying mirror's offset along its
    /// normal, or for a portal the point on its exit where the ray goes on
    /// (the tracer's `Bounce::origin`).
    pub origins: Vec<Vec3>,
    /// The planar mirrors among [`surfaces`](Self::surfaces), in order (as
    /// the tracer's `Traced::mirror_path`).
    pub mirror_path: Vec<usize>,
    /// What ended it: the tracer's [`RayStop`], or
    /// [`RayStop::BounceLimit`] where the diagram's depth cut it short.
    pub stop: RayStop,
}

impl SampleRay {
    /// The planar mirrors and portals among [`surfaces`](Self::surfaces),
    /// in order, as the plan names them: the path of the pass whose pixels
    /// the ray is seen in.
    pub fn path(&self) -> Vec<Surface> {
        self.surfaces
            .iter()
            .filter_map(|s| match *s {
                SurfaceId::Mirror(m) => Some(Surface::Mirror(m)),
                SurfaceId::Portal(p) => Some(Surface::Portal(p)),
                _ => None,
            })
            .collect()
    }

    /// The points after the first bounce mapped back through the first
    /// surface: reflected through the first mirror's plane, or moved by
    /// `X_BA` after a first portal A with exit B. It is the ray as the eye
    /// sees it, straight through the mirror (the entry) into the mapped
    /// scene, starting at the first hit, up to the hit on the next portal
    /// (where the ray jumps again). Empty when the ray does not begin with a
    /// planar mirror or a portal.
    pub fn unfolded(&self, scene: &Scene) -> Vec<Vec3> {
        // After a later portal the ray goes on elsewhere: stop at its hit.
        let end = self
            .surfaces
            .iter()
            .skip(1)
            .position(|s| matches!(s, SurfaceId::Portal(_)))
            .map_or(self.points.len(), |k| k + 3);
        let rest = &self.points[1..end];
        let mirror = match self.surfaces.first() {
            Some(&SurfaceId::Mirror(m)) => scene.mirrors.get(m),
            Some(&SurfaceId::Portal(a)) => {
                let Some(motion) = seen_through(&scene.portals, a) else {
                    return Vec::new();
                };
                let mut unfolded = vec![rest[0]];
                unfolded.extend(rest[1..].iter().map(|&p| motion.transform_point3(p)));
                return unfolded;
            }
            _ => None,
        };
        let Some((plane, t)) = mirror.and_then(|m| Some((m.plane()?, m.magnify))) else {
            return Vec::new();
        };
        if t == 0.0 {
            return rest
                .iter()
                .map(|&p| speculum::reflect_point(&plane, p))
                .collect();
        }
        // A magnifying mirror: the eye sees x at M x = R x + t n, the
        // reflection in the half-offset plane, straight on from the hit.
        let half = speculum::magnification_plane(&plane, t);
        let mut unfolded = vec![rest[0]];
        unfolded.extend(rest[1..].iter().map(|&p| speculum::reflect_point(&half, p)));
        unfolded
    }
}

/// Traces `n` sample rays across the middle row of the camera's image, with
/// at most `max_bounces` bounces, drawing escaped rays `escape` units long.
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
    let cam = &scene.camera;
    let forward = cam.basis().forward;
    (0..n)
        .map(|i| {
            let x = (f64::from(i) + 0.5) * f64::from(cam.width) / f64::from(n);
            let y = f64::from(cam.height) * 0.5;
            let ray = tracer.primary_ray_at(x, y);
            let traced = tracer.trace_primary_at(x, y);
            let mut points = vec![ray.origin];
            let mut surfaces = Vec::new();
            let mut origins = Vec::new();
            let (mut stop, mut end) = (traced.stop, traced.last_hit);
            for bounce in &traced.bounces {
                if surfaces.len() >= max_bounces {
                    stop = RayStop::BounceLimit(bounce.surface);
                    end = Some(bounce.point);
                    break;
                }
                points.push(bounce.point);
                surfaces.push(bounce.surface);
                origins.push(bounce.origin);
            }
            // Only a ray that escaped has no end point; it kept every bounce.
            points.push(end.unwrap_or_else(|| match traced.bounces.last() {
                Some(b) => b.origin + b.direction * escape,
                None => {
                    let far = cam.far / ray.direction.dot(forward);
                    ray.origin + ray.direction * far.min(escape)
                }
            }));
            let mirror_path = surfaces
                .iter()
                .filter_map(|s| match s {
                    SurfaceId::Mirror(m) => Some(*m),
                    _ => None,
                })
                .collect();
            SampleRay {
                pixel: Vec2::new(x as f32, y as f32),
                points,
                surfaces,
                origins,
                mirror_path,
                stop,
            }
        })
        .collect()
}
