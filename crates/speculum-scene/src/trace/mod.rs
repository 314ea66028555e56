//! The CPU reference ray tracer: the definition of a correct image.
//!
//! It follows "What a pixel shows" in `shared/scene-format.md` literally, in
//! `f64`, with no acceleration beyond a bounding-box test per mesh. It is
//! deliberately independent of the core crate's reflection math.
//!
//! ```text
//! pixel (px, py): (0, 0) top-left, x right, y down; its centre is (px + 0.5, py + 0.5)
//! image-plane point (x, y) in pixels -> ray from eye along
//!     normalize(forward + right * sx * tan(fov_y / 2) * aspect + up * sy * tan(fov_y / 2))
//!     sx = 2x / width - 1,  sy = 1 - 2y / height,  aspect = width / height
//! primary ray: only hits at view depth t * dot(dir, forward) in [near, far] count
//! nearest hit:
//!     object         -> shade(color, outward normal) (unlit: color; lambert: see Shading)
//!     nothing        -> background
//!     mirror, back   -> black     (dot(dir, n) > 0: the ray comes from behind)
//!     mirror, front  -> black if the ray already reflected max_bounces times, else
//!                       reflectance * trace(p + t n, dir - 2 dot(dir, n) n)   (no near/far),
//!                       t the mirror's `magnify` (0: from p itself);
//!                       a shiny mirror (with a surface) adds (1 - mix) * shade(base(p), n)
//!                       and weighs the reflection by mix (see `surface`);
//!                       a glossy mirror (roughness > 0) reflects about a visible normal
//!                       m ~ D_v (GGX, alpha = roughness^2) instead of n, its result times
//!                       G1(l) (black when l points below the mirror): see Glossy mirrors
//!     sphere mirror  -> n = (p - c) / r (outward); the reflecting side is the outside
//!                       (convex: dot(dir, n) < 0) or the inside (concave: dot(dir, n) > 0);
//!                       the other side: black; else as a mirror:
//!                       reflectance * trace(p, dir - 2 dot(dir, n) n)
//!     portal, back   -> black     (dot(dir, n_A) > 0)
//!     portal A, front-> black if the ray already passed max_bounces surfaces, else, B = A.to,
//!                       q = p - c_A:
//!                       transmittance * trace(c_B - (q.r_A) r_B + (q.u_A) u_B,
//!                                             -(dir.r_A) r_B + (dir.u_A) u_B - (dir.n_A) n_B)
//!                       (no near/far; the continued ray ignores B, which it leaves)
//!     water          -> from the normal's side (dot(dir, n) < 0): n1 = 1, n2 = ior, else
//!                       n1 = ior, n2 = 1; with f the normal facing the ray, cos_i = -dot(dir, f),
//!                       eta = n1 / n2, k = 1 - eta^2 (1 - cos_i^2):
//!                       k < 0 (total internal reflection): black, else
//!                       transmittance * trace(p, eta dir + (eta cos_i - sqrt(k)) f)
//! ```
//!
//! Every reflection (planar or sphere mirror), every passage through a
//! portal and every refraction (water) counts one bounce: a ray at a reflecting or refracting surface after
//! `max_bounces` of them returns black ([`RayStop::BounceLimit`]); the back
//! of a mirror and total internal reflection are black whatever the count.
//! The sphere and the refraction formulas here are the tracer's own (ray
//! against sphere, the vector form of Snell's law), independent of the core
//! crate's solvers, so that they can check them.
//!
//! A secondary ray ignores the mirror or water surface it leaves (a plane
//! cannot be hit again by a ray leaving it); leaving a sphere mirror it
//! can only meet that sphere at the chord's other end, `t = -2 dot(dir, p - c)`
//! (a concave mirror's rays cross the sphere), and that root is taken as
//! computed rather than re-solved. It ignores every hit closer than
//! [`SECONDARY_RAY_EPSILON`] times `max(1, |p|)` (the largest absolute
//! coordinate of the point `p` it leaves): a bound local to the point, so
//! that one huge object elsewhere in the scene does not make rays skip
//! nearby surfaces (in f64 it is still a million times the rounding error).
//!
//! A magnifying mirror (`magnify` t, the lecture's trick of moving the
//! reflected scene by `t` along the normal) continues the ray from
//! `p + t n`, not from `p`: the camera sees, beyond `p` on its ray `p + l
//! dir` (`l > 0`), the virtual points `R x + t n` of the real points `x`,
//! and solving `R x + t n = p + l dir` gives `x = (p + t n) + l (dir - 2
//! dot(dir, n) n)` (`docs/math.md`, "Magnifying mirrors"). The continued
//! ray only meets points with `s(x) >= t` (its `s` grows from `t`), so what
//! lies in front of a magnifying mirror nearer than `t` is not reflected,
//! and a minifying one (`t < 0`) reflects what lies up to `|t|` behind it;
//! the ray still ignores the mirror it leaves. Each bounce applies its own
//! mirror's `t` to the ray it continues, so the maps compose along the path.
//! This is the tracer's own derivation in ray terms, independent of the
//! core crate's `magnified_reflected_view`.
//!
//! # Glossy mirrors
//!
//! A mirror with `roughness > 0` reflects the GGX lobe of `alpha =
//! roughness^2` (Fresnel 1, Smith `G1(l) G1(v)`; the core's
//! [`speculum::Ggx`]): a pixel is `∫ f(l, v) L(l) cos(theta_l) dω_l` times
//! `reflectance`, estimated by [`Tracer::render`] as the mean over
//! [`TraceOptions::rough_samples`] paths of `G1(l) L(l)` for `l` reflected
//! about a visible normal drawn by Heitz's (2018) sampler
//! ([`speculum::Ggx::sample_reflection`]). The points it draws from are
//! a shifted Hammersley set per pixel (then randomly permuted for deeper
//! glossy bounces): a function of [`TraceOptions::seed`] and the pixel only,
//! so an image does not depend on the threads. Each scattered ray counts one
//! bounce; a path may meet any number of glossy and sharp mirrors within
//! `max_bounces`. A pixel whose rays meet no glossy mirror is traced with one
//! ray per grid point, exactly as without them (roughness 0 is today's mirror
//! to the bit).
//!
//! The single-ray queries ([`Tracer::trace_ray`], [`Tracer::trace_pixel`],
//! [`Tracer::trace_primary_at`]) follow one path: at a glossy mirror the
//! lobe's axis, the perfect reflection, so their path is the planner's
//! (the passes do not depend on roughness) and their colour is that of the
//! sharp mirror, not the glossy estimate.
//!
//! Boxes, spheres and meshes are surfaces: a primary ray whose near plane cuts
//! into a box sees the inside of its far wall, shaded with that wall's
//! outward normal. Mesh triangles are two-sided, with their flat CCW normal.

mod geometry;
mod glossy;
mod render;
mod sampler;

use crate::glam::{DVec3, Vec3};
use crate::image::LinearImage;
use crate::scene::{Scene, Shape};
use geometry::{
    PMirror, PPortal, PSphere, PWater, Prim, Tri, hit_box, hit_mesh, hit_polygon, hit_sphere,
    reflect, refract,
};
use glossy::{Scatter, scatter_glossy};
use speculum::Ggx;

/// The start offset of secondary rays, relative to the largest coordinate
/// of the point they leave (at least 1).
pub const SECONDARY_RAY_EPSILON: f64 = 1e-7;

/// The largest supersampling grid [`TraceOptions::samples`] may ask for.
pub const MAX_SAMPLES: u32 = 64;

/// The paths a pixel that meets a glossy mirror is estimated with by
/// default ([`TraceOptions::rough_samples`]): enough that the pixels of
/// `scenes/glossy.json` are within 1/255 of the converged value (see
/// "Glossy mirrors" in `docs/scene-format.md` for the measurement).
pub const DEFAULT_ROUGH_SAMPLES: u32 = 4096;

/// The most paths [`TraceOptions::rough_samples`] may ask for.
pub const MAX_ROUGH_SAMPLES: u32 = 1 << 20;

/// A ray: an origin and a unit direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where it starts.
    pub origin: Vec3,
    /// Unit direction.
    pub direction: Vec3,
}

/// A reflecting or refracting surface of a scene, by kind and index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SurfaceId {
    /// `Scene::mirrors[i]`: a planar mirror.
    Mirror(usize),
    /// `Scene::sphere_mirrors[i]`.
    SphereMirror(usize),
    /// `Scene::water[i]`.
    Water(usize),
    /// `Scene::portals[i]`: entered (a [`Bounce`] of it continues from
    /// its exit).
    Portal(usize),
}

/// What ended a traced ray, for every kind of surface: the one "how a ray
/// ended" of the workspace (the diagrams' sample rays end the same way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RayStop {
    /// It hit nothing: background.
    Background,
    /// It hit the object `Scene::objects[i]`.
    Object(usize),
    /// It hit the non-reflecting side of a planar or sphere mirror: black.
    Back(SurfaceId),
    /// It met the water surface `Scene::water[i]` from the denser side beyond
    /// the critical angle: black.
    TotalInternalReflection(usize),
    /// It met a reflecting or refracting surface after `max_bounces`
    /// reflections and refractions: black. The surface is not part of the path.
    BounceLimit(SurfaceId),
}

/// One reflection or refraction of a traced ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounce {
    /// The surface.
    pub surface: SurfaceId,
    /// Where the ray met it.
    pub point: Vec3,
    /// Where the continued ray starts: `point`, or for a magnifying planar
    /// mirror `point + magnify * normal`, or for a portal the point of its
    /// exit the ray leaves from.
    pub origin: Vec3,
    /// The unit direction of the ray leaving it (reflected or refracted).
    pub direction: Vec3,
}

/// The result of tracing one ray: its colour and its whole path, from the
/// eye through every bounce to where it ended.
///
/// ```text
/// path      origin, bounces[0].point, ..., bounces[k-1].point, last_hit (when Some)
/// segment i leaves bounces[i-1].origin (the ray's origin for i = 0) along
///           bounces[i-1].direction; bounces[i].origin = bounces[i].point except
///           after a magnifying mirror or a portal
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Traced {
    /// Linear RGB colour the ray returns.
    pub color: Vec3,
    /// Indices of the planar mirrors the ray reflected from, in order (sphere
    /// mirrors and water are in [`bounces`](Self::bounces) only).
    pub mirror_path: Vec<usize>,
    /// Every reflection and refraction, of every kind, in order.
    pub bounces: Vec<Bounce>,
    /// What ended the ray.
    pub stop: RayStop,
    /// Where the last segment ended: the point of what [`stop`](Self::stop)
    /// names (the object hit, the back of the mirror, the surface met at the
    /// bounce limit, the water surface that reflected totally). `None` when
    /// the ray hit nothing ([`RayStop::Background`]).
    pub last_hit: Option<Vec3>,
}

impl Traced {
    fn new(color: Vec3, stop: RayStop, last_hit: Option<DVec3>, bounces: Vec<Bounce>) -> Traced {
        let mirror_path = bounces
            .iter()
            .filter_map(|b| match b.surface {
                SurfaceId::Mirror(i) => Some(i),
                _ => None,
            })
            .collect();
        Traced {
            color,
            mirror_path,
            bounces,
            stop,
            last_hit: last_hit.map(|p| p.as_vec3()),
        }
    }
}

/// Options of [`Tracer::render`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TraceOptions {
    /// Supersampling: `samples x samples` stratified rays per pixel (grid cell
    /// centres), averaged in linear RGB (a box filter). 1 traces pixel
    /// centres only. Clamped to `1..=MAX_SAMPLES`.
    pub samples: u32,
    /// Trace rows on all cores (rayon) rather than on the calling thread.
    /// The image is the same either way.
    pub parallel: bool,
    /// Glossy mirrors: the paths a pixel is estimated with when its ray
    /// meets a mirror with `roughness > 0` (spread over the
    /// `samples x samples` grid: `ceil(rough_samples / samples^2)` paths
    /// at each of its points that meets one). Pixels that meet none take
    /// one ray per grid point, as without glossy mirrors. Clamped to
    /// `1..=MAX_ROUGH_SAMPLES`.
    pub rough_samples: u32,
    /// The seed of the glossy paths' points: the same seed gives the same
    /// image, whatever the threads.
    pub seed: u64,
}

impl Default for TraceOptions {
    fn default() -> Self {
        TraceOptions {
            samples: 1,
            parallel: true,
            rough_samples: DEFAULT_ROUGH_SAMPLES,
            seed: 0,
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum HitWhat {
    Object { index: usize, normal: DVec3 },
    Mirror { index: usize },
    SphereMirror { index: usize },
    Water { index: usize },
    Portal { index: usize },
}

/// A scene prepared for tracing (converted to `f64`). Build once, trace many rays.
#[derive(Debug, Clone)]
pub struct Tracer<'a> {
    scene: &'a Scene,
    prims: Vec<Prim>,
    mirrors: Vec<PMirror>,
    /// Each mirror's GGX lobe; `None` for a perfect mirror.
    lobes: Vec<Option<Ggx>>,
    spheres: Vec<PSphere>,
    waters: Vec<PWater>,
    portals: Vec<PPortal>,
    eye: DVec3,
    right: DVec3,
    up: DVec3,
    forward: DVec3,
    tan_half_fov: f64,
    epsilon: f64,
}

impl<'a> Tracer<'a> {
    /// Prepares `scene` for tracing.
    pub fn new(scene: &'a Scene) -> Tracer<'a> {
        let cam = &scene.camera;
        let eye = cam.eye.as_dvec3();
        let forward = (cam.target.as_dvec3() - eye).normalize();
        let right = forward.cross(cam.up.as_dvec3()).normalize();
        let up = right.cross(forward);
        let mut scale = 1.0f64
            .max(eye.abs().max_element())
            .max(cam.target.as_dvec3().abs().max_element());
        let prims = scene
            .objects
            .iter()
            .map(|o| {
                let (lo, hi) = o.shape.bounds();
                scale = scale
                    .max(lo.as_dvec3().abs().max_element())
                    .max(hi.as_dvec3().abs().max_element());
                match &o.shape {
                    Shape::Box {
                        center,
                        half_extents,
                    } => Prim::Box {
                        min: (*center - *half_extents).as_dvec3(),
                        max: (*center + *half_extents).as_dvec3(),
                    },
                    Shape::Sphere { center, radius } => Prim::Sphere {
                        center: center.as_dvec3(),
                        radius: f64::from(*radius),
                    },
                    Shape::Mesh(mesh) => Prim::Mesh {
                        min: mesh.bounds_min.as_dvec3(),
                        max: mesh.bounds_max.as_dvec3(),
                        triangles: mesh
                            .triangles
                            .iter()
                            .map(|t| {
                                let [a, b, c] = t.vertices.map(|v| v.as_dvec3());
                                Tri {
                                    a,
                                    e1: b - a,
                                    e2: c - a,
                                    normal: t.normal.as_dvec3(),
                                }
                            })
                            .collect(),
                    },
                }
            })
            .collect();
        let mirrors = scene
            .mirrors
            .iter()
            .map(|m| {
                let vertices: Vec<DVec3> = m.vertices.iter().map(|v| v.as_dvec3()).collect();
                for v in &vertices {
                    scale = scale.max(v.abs().max_element());
                }
                PMirror {
                    vertices,
                    normal: m.normal.as_dvec3().normalize(),
                }
            })
            .collect();
        let spheres = scene
            .sphere_mirrors
            .iter()
            .map(|m| {
                let center = m.center.as_dvec3();
                let radius = f64::from(m.radius);
                scale = scale.max(center.abs().max_element() + radius);
                PSphere {
                    center,
                    radius,
                    concave: m.concave,
                }
            })
            .collect();
        let waters = scene
            .water
            .iter()
            .map(|w| {
                let vertices: Vec<DVec3> = w.vertices.iter().map(|v| v.as_dvec3()).collect();
                for v in &vertices {
                    scale = scale.max(v.abs().max_element());
                }
                PWater {
                    polygon: PMirror {
                        vertices,
                        normal: w.normal.as_dvec3().normalize(),
                    },
                    ior: f64::from(w.ior),
                }
            })
            .collect();
        let portals = scene
            .portals
            .iter()
            .map(|p| {
                let vertices: Vec<DVec3> = p.vertices.iter().map(|v| v.as_dvec3()).collect();
                for v in &vertices {
                    scale = scale.max(v.abs().max_element());
                }
                let r = &p.rectangle;
                PPortal {
                    polygon: PMirror {
                        vertices,
                        normal: r.normal.as_dvec3(),
                    },
                    center: r.center.as_dvec3(),
                    right: r.right.as_dvec3(),
                    up: r.up.as_dvec3(),
                    to: p.to,
                }
            })
            .collect();
        Tracer {
            scene,
            prims,
            mirrors,
            lobes: scene.mirrors.iter().map(|m| m.lobe()).collect(),
            spheres,
            waters,
            portals,
            eye,
            right,
            up,
            forward,
            tan_half_fov: (f64::from(cam.fov_y_deg).to_radians() * 0.5).tan(),
            epsilon: SECONDARY_RAY_EPSILON * scale,
        }
    }

    /// The scene being traced.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// A scene-wide bound on the distance below which a secondary ray
    /// ignores hits: [`SECONDARY_RAY_EPSILON`] times the scene's scale (its
    /// largest absolute coordinate, at least 1). The tracer uses the
    /// smaller local bound `SECONDARY_RAY_EPSILON * max(1, |p|)` at each
    /// point `p`; this one suits approximate (f32) users such as diagrams.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    fn primary_dir(&self, x: f64, y: f64) -> DVec3 {
        let cam = &self.scene.camera;
        let (w, h) = (f64::from(cam.width), f64::from(cam.height));
        let sx = 2.0 * x / w - 1.0;
        let sy = 1.0 - 2.0 * y / h;
        (self.forward
            + self.right * (sx * self.tan_half_fov * (w / h))
            + self.up * (sy * self.tan_half_fov))
            .normalize()
    }

    /// The primary ray through the centre of pixel `(px, py)` (top-left origin).
    pub fn primary_ray(&self, px: u32, py: u32) -> Ray {
        self.primary_ray_at(f64::from(px) + 0.5, f64::from(py) + 0.5)
    }

    /// The primary ray through image-plane point `(x, y)` in pixels, `(0, 0)`
    /// being the top-left corner of the image (pixel centres are at `+0.5`).
    pub fn primary_ray_at(&self, x: f64, y: f64) -> Ray {
        Ray {
            origin: self.eye.as_vec3(),
            direction: self.primary_dir(x, y).as_vec3(),
        }
    }

    /// Traces the primary ray through the centre of pixel `(px, py)`.
    pub fn trace_pixel(&self, px: u32, py: u32) -> Traced {
        self.trace_primary_at(f64::from(px) + 0.5, f64::from(py) + 0.5)
    }

    /// Traces the primary ray through image-plane point `(x, y)` (see
    /// [`primary_ray_at`](Self::primary_ray_at)), with near/far clipping.
    pub fn trace_primary_at(&self, x: f64, y: f64) -> Traced {
        let mut bounces = Vec::new();
        let (color, stop, hit) = self.trace_from(
            self.eye,
            self.primary_dir(x, y),
            true,
            Some(&mut bounces),
            &mut Scatter::Axis { met: false },
        );
        Traced::new(color, stop, hit, bounces)
    }

    /// Traces a ray from `origin` along `direction` (any non-zero length)
    /// as a secondary ray: no near/far clipping, hits at `t > 0` count.
    /// A zero or non-finite direction returns the background.
    pub fn trace_ray(&self, origin: Vec3, direction: Vec3) -> Traced {
        let mut bounces = Vec::new();
        let (color, stop, hit) = match direction.as_dvec3().try_normalize() {
            Some(d) if origin.is_finite() => self.trace_from(
                origin.as_dvec3(),
                d,
                false,
                Some(&mut bounces),
                &mut Scatter::Axis { met: false },
            ),
            _ => (self.scene.background, RayStop::Background, None),
        };
        Traced::new(color, stop, hit, bounces)
    }

    /// The colour, what ended the ray and where (`None`: it escaped).
    fn trace_from(
        &self,
        mut origin: DVec3,
        mut dir: DVec3,
        primary: bool,
        mut path: Option<&mut Vec<Bounce>>,
        scatter: &mut Scatter,
    ) -> (Vec3, RayStop, Option<DVec3>) {
        let scene = self.scene;
        let (mut t_min, mut t_max) = if primary {
            // View depth = t * dot(dir, forward); dot > 0 for every ray inside a fov < 180.
            let df = dir.dot(self.forward);
            (
                f64::from(scene.camera.near) / df,
                f64::from(scene.camera.far) / df,
            )
        } else {
            // `t > 0`: the smallest positive t_min.
            (f64::MIN_POSITIVE, f64::INFINITY)
        };
        // Colour gathered from shiny mirrors' own surfaces on the way, and
        // the weight of what the ray finds next (all in f32, as before).
        let mut gathered = Vec3::ZERO;
        let mut weight = Vec3::ONE;
        let mut bounces = 0u32;
        let mut leaving = None;
        loop {
            let Some((t, what)) = self.nearest(origin, dir, t_min, t_max, leaving) else {
                return (
                    gathered + weight * scene.background,
                    RayStop::Background,
                    None,
                );
            };
            let hit = origin + dir * t;
            // The surface met, the factor on what the continued ray returns,
            // the continued direction, and where the continued ray starts.
            let (surface, factor, next, start) = match what {
                HitWhat::Object { index, normal } => {
                    let color = scene.objects[index].color;
                    return (
                        gathered + weight * scene.shading.shade(color, normal.as_vec3()),
                        RayStop::Object(index),
                        Some(hit),
                    );
                }
                HitWhat::Mirror { index } => {
                    let surface = SurfaceId::Mirror(index);
                    let n = self.mirrors[index].normal;
                    let dn = dir.dot(n);
                    if dn > 0.0 {
                        return (gathered, RayStop::Back(surface), Some(hit));
                    }
                    let mirror = &scene.mirrors[index];
                    // A shiny mirror: (1 - mix) * shaded surface now, and
                    // mix * reflectance times what the reflected ray returns.
                    let mut mix = 1.0f32;
                    if let Some(surface) = &mirror.surface {
                        let base = surface.base_at(hit).as_vec3();
                        mix = surface.mix;
                        gathered += weight * (1.0 - mix) * scene.shading.shade(base, mirror.normal);
                    }
                    // A magnifying mirror: the ray continues from p + t n.
                    let start = if mirror.magnify == 0.0 {
                        hit
                    } else {
                        hit + n * f64::from(mirror.magnify)
                    };
                    let (next, lobe_weight) = match self.lobes[index] {
                        None => (reflect(dir, n), None),
                        Some(lobe) => match scatter {
                            Scatter::Axis { met } => {
                                *met = true;
                                (reflect(dir, n), None)
                            }
                            Scatter::Sampled(sampler) => {
                                match scatter_glossy(&lobe, dir, n, sampler.next_2d()) {
                                    Some((next, weight)) => (next, Some(weight)),
                                    // Reflected below the surface: black. Only
                                    // `sample` draws paths, and it keeps only the colour.
                                    None => return (gathered, RayStop::Back(surface), Some(hit)),
                                }
                            }
                        },
                    };
                    let factor = match lobe_weight {
                        None => mix * mirror.reflectance,
                        Some(w) => mix * mirror.reflectance * w as f32,
                    };
                    (surface, factor, next, start)
                }
                HitWhat::SphereMirror { index } => {
                    let surface = SurfaceId::SphereMirror(index);
                    let sphere = &self.spheres[index];
                    let outward = (hit - sphere.center) / sphere.radius;
                    let dn = dir.dot(outward);
                    // Convex: only rays coming from outside (dn < 0) reflect;
                    // concave: only rays from inside (dn > 0).
                    let front = if sphere.concave { dn > 0.0 } else { dn < 0.0 };
                    if !front {
                        return (gathered, RayStop::Back(surface), Some(hit));
                    }
                    let reflectance = scene.sphere_mirrors[index].reflectance;
                    (surface, reflectance, reflect(dir, outward), hit)
                }
                HitWhat::Water { index } => {
                    let water = &self.waters[index];
                    let n = water.polygon.normal;
                    let (n1, n2, facing) = if dir.dot(n) < 0.0 {
                        (1.0, water.ior, n)
                    } else {
                        (water.ior, 1.0, -n)
                    };
                    let Some(refracted) = refract(dir, facing, n1 / n2) else {
                        return (gathered, RayStop::TotalInternalReflection(index), Some(hit));
                    };
                    let transmittance = scene.water[index].transmittance;
                    (SurfaceId::Water(index), transmittance, refracted, hit)
                }
                HitWhat::Portal { index } => {
                    let surface = SurfaceId::Portal(index);
                    let a = &self.portals[index];
                    let na = a.polygon.normal;
                    if dir.dot(na) > 0.0 {
                        return (gathered, RayStop::Back(surface), Some(hit));
                    }
                    // Out of the exit, at the same place turned half a
                    // turn about the up axis.
                    let b = &self.portals[a.to];
                    let nb = b.polygon.normal;
                    let q = hit - a.center;
                    let start = b.center - q.dot(a.right) * b.right + q.dot(a.up) * b.up;
                    let next = (-dir.dot(a.right) * b.right + dir.dot(a.up) * b.up
                        - dir.dot(na) * nb)
                        .normalize();
                    let transmittance = scene.portals[index].transmittance;
                    (surface, transmittance, next, start)
                }
            };
            if bounces >= scene.max_bounces {
                return (gathered, RayStop::BounceLimit(surface), Some(hit));
            }
            bounces += 1;
            weight *= factor;
            if let Some(p) = path.as_deref_mut() {
                p.push(Bounce {
                    surface,
                    point: hit.as_vec3(),
                    origin: start.as_vec3(),
                    direction: next.as_vec3(),
                });
            }
            origin = start;
            dir = next;
            t_min = SECONDARY_RAY_EPSILON * start.abs().max_element().max(1.0);
            t_max = f64::INFINITY;
            // The continued ray leaves the surface it met, or a portal's exit.
            leaving = Some(match surface {
                SurfaceId::Portal(i) => SurfaceId::Portal(self.portals[i].to),
                other => other,
            });
        }
    }

    /// The nearest hit with `t_min <= t <= t_max`, for a ray leaving the
    /// surface `leaving` (if any).
    fn nearest(
        &self,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        t_max: f64,
        leaving: Option<SurfaceId>,
    ) -> Option<(f64, HitWhat)> {
        let mut best: Option<(f64, HitWhat)> = None;
        let mut limit = t_max;
        for (index, prim) in self.prims.iter().enumerate() {
            let hit = match prim {
                Prim::Box { min, max } => hit_box(o, d, *min, *max, t_min, limit),
                Prim::Sphere { center, radius } => hit_sphere(o, d, *center, *radius, t_min, limit),
                Prim::Mesh {
                    min,
                    max,
                    triangles,
                } => hit_mesh(o, d, *min, *max, triangles, t_min, limit),
            };
            if let Some((t, normal)) = hit {
                limit = t;
                best = Some((t, HitWhat::Object { index, normal }));
            }
        }
        for (index, mirror) in self.mirrors.iter().enumerate() {
            if leaving == Some(SurfaceId::Mirror(index)) {
                continue;
            }
            if let Some(t) = hit_polygon(o, d, mirror, t_min, limit) {
                limit = t;
                best = Some((t, HitWhat::Mirror { index }));
            }
        }
        for (index, sphere) in self.spheres.iter().enumerate() {
            let t = if leaving == Some(SurfaceId::SphereMirror(index)) {
                // The ray starts on this sphere: the chord's other end.
                Some(-2.0 * d.dot(o - sphere.center)).filter(|t| (t_min..=limit).contains(t))
            } else {
                hit_sphere(o, d, sphere.center, sphere.radius, t_min, limit).map(|(t, _)| t)
            };
            if let Some(t) = t {
                limit = t;
                best = Some((t, HitWhat::SphereMirror { index }));
            }
        }
        for (index, water) in self.waters.iter().enumerate() {
            if leaving == Some(SurfaceId::Water(index)) {
                continue;
            }
            if let Some(t) = hit_polygon(o, d, &water.polygon, t_min, limit) {
                limit = t;
                best = Some((t, HitWhat::Water { index }));
            }
        }
        for (index, portal) in self.portals.iter().enumerate() {
            if leaving == Some(SurfaceId::Portal(index)) {
                continue;
            }
            if let Some(t) = hit_polygon(o, d, &portal.polygon, t_min, limit) {
                limit = t;
                best = Some((t, HitWhat::Portal { index }));
            }
        }
        best
    }
}

/// Traces one ray from `origin` along `direction` in `scene` (see
/// [`Tracer::trace_ray`]). Builds a [`Tracer`] per call: for many rays, build one.
///
/// ```
/// # use speculum_scene::{Scene, trace, glam::Vec3};
/// // A floor mirror at y = 0 facing up, a red box standing on it, x in [1.5, 2.5], y in [0, 2].
/// let scene = Scene::from_json_str(r#"{
///   "camera": {"eye": [0, 1, 0], "target": [1, 1, 0], "up": [0, 1, 0],
///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 4},
///   "background": [0, 0, 1], "max_bounces": 2,
///   "objects": [{"kind": "box", "center": [2, 1, 0], "half_extents": [0.5, 1, 0.5], "color": [1, 0, 0]}],
///   "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [1, 0, 0],
///                "half_size": [10, 10], "reflectance": [0.5, 0.5, 0.5]}] }"#, "doc.json").unwrap();
/// // From (0, 1, 0) down-right at 45 degrees: the ray hits the floor at (1, 0, 0), goes up
/// // along (1, 1, 0) and meets the box's face x = 1.5 at height 0.5: red, halved by the mirror.
/// let hit = trace::trace_ray(&scene, Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, -1.0, 0.0));
/// assert_eq!(hit.mirror_path, vec![0]);
/// assert!((hit.color - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-6);
/// ```
pub fn trace_ray(scene: &Scene, origin: Vec3, direction: Vec3) -> Traced {
    Tracer::new(scene).trace_ray(origin, direction)
}

/// The primary ray through the centre of pixel `(px, py)` (see [`Tracer::primary_ray`]).
pub fn primary_ray(scene: &Scene, px: u32, py: u32) -> Ray {
    Tracer::new(scene).primary_ray(px, py)
}

/// Renders `scene` (see [`Tracer::render`]).
pub fn render(scene: &Scene, options: &TraceOptions) -> LinearImage {
    Tracer::new(scene).render(options)
}
