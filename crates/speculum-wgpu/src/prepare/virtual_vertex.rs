//! Convex sphere mirrors and flat water surfaces by virtual vertices: which
//! scenes the method draws exactly, and what it uploads for them (the
//! scene's objects refined, the surface's mesh). The draws are in
//! [`crate::technique::virtual_vertex`]: the reflected (refracted) scene
//! drawn with every vertex moved to its virtual vertex in the vertex shader
//! (`shaders/curved.wgsl`, f32 ports of the core's `sphere_reflection_point`
//! and `refraction_virtual_vertex`), masked by the stencil to the surface's
//! visible pixels.
//!
//! # Tessellation
//!
//! The map from a point to its virtual vertex is not linear and the
//! rasterizer interpolates linearly between vertices, so the objects drawn
//! inside are refined copies: every triangle split into a `k x k`
//! barycentric grid, `k = ceil(longest edge / max_edge)` (at most
//! [`crate::low_level::MAX_SUBDIVISIONS`]), spheres re-tessellated with rings of at most
//! `max_edge` (at most 256 rings), where `max_edge` is
//! [`crate::CurvedOptions::max_edge`] times the surface's size (the sphere's radius,
//! the water rectangle's larger half side). The tests in
//! `tests/curved.rs` measure the image error against the reference tracer at
//! two settings. The refinement depends on the scene and `max_edge` only, so
//! [`crate::Renderer::prepare`] builds it once per scene; the surface's own
//! mesh (a sphere tessellated for its size on screen) follows the camera
//! like every other sphere.
//!
//! # Scope
//!
//! The reflected (refracted) scene is the scene's objects only. So that no
//! image is silently wrong, [`crate::CurvedMethod::VirtualVertex`] refuses with a
//! [`GpuError`] a scene that has a sphere mirror or water surface together
//! with planar mirrors or another sphere mirror or water surface (the
//! reflection would have to show them, or a planar mirror's pass would have
//! to show the curved surface), a concave sphere mirror (up to four images
//! of a point: the single-image choice of the core's solver would tear; see
//! [`concave_reason`]), any technique other than the stencil technique, and
//! an adapter without `Features::CLIP_DISTANCES`. [`crate::CurvedMethod::Auto`],
//! the default, draws those scenes by ray casting instead
//! ([`crate::prepare::raycast`]).
//!
//! # Objects crossing the water plane or piercing a sphere mirror
//!
//! A sphere mirror: the part outside the ball is kept by the clip distance
//! `|X - C| - r`, the same construction as for the water plane below.
//!
//! Each vertex is moved by its own side: the refracted draw keeps the part
//! beyond the plane by the clip distance, interpolated linearly between the
//! vertex's original signed distances, so a triangle crossing the plane is
//! cut at the plane's crossing point of the original triangle, placed on
//! the segment between the virtual vertex beyond and the original vertex on
//! the eye's side: exact at the plane (the virtual vertex of a point on it
//! is the point) up to the linear interpolation, i.e. the same
//! tessellation-bounded error as everywhere else.

use speculum::glam::Vec3;
use speculum_scene::{Scene, Shape, SphereMirror, Water};

use crate::draw::gpu_scene::DrawObject;
use crate::draw::mesh::{MAX_SPHERE_RINGS, Mesh, SphereTessellation, Vertex, subdivide};
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::options::{CurvedMethod, CurvedOptions, Technique};

/// The curved surface of a scene that the virtual-vertex method draws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CurvedSurface {
    /// `Scene::sphere_mirrors[i]`, convex.
    Sphere(usize, SphereMirror),
    /// `Scene::water[i]`.
    Water(usize, Water),
}

/// Why the virtual-vertex method refuses a concave sphere mirror.
pub fn concave_reason(index: usize) -> String {
    format!(
        "sphere mirror {index} (Scene::sphere_mirrors[{index}]) is concave: inside a concave \
         mirror a scene point has up to four reflection points (Alhazen's problem), so one \
         virtual vertex per vertex draws only one image and tears where the chosen image \
         changes"
    )
}

fn name(surface: &CurvedSurface) -> String {
    match surface {
        CurvedSurface::Sphere(i, _) => format!("sphere mirror {i} (Scene::sphere_mirrors[{i}])"),
        CurvedSurface::Water(i, _) => format!("water surface {i} (Scene::water[{i}])"),
    }
}

/// How a frame draws the scene's curved surfaces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CurvedChoice {
    /// The scene has none.
    None,
    /// This module's virtual vertices, for the one surface.
    VirtualVertex(CurvedSurface),
    /// Ray casting ([`crate::prepare::raycast`]), for all of them.
    RayCast,
}

/// The method `options` picks for `scene` with `technique` on `ctx`.
///
/// # Errors
///
/// For [`CurvedMethod::VirtualVertex`], the refusal of
/// [`virtual_vertex_refusal`].
pub(crate) fn choose(
    ctx: &GpuContext,
    scene: &Scene,
    technique: Technique,
    options: &CurvedOptions,
) -> Result<CurvedChoice, GpuError> {
    if scene.sphere_mirrors.is_empty() && scene.water.is_empty() {
        return Ok(CurvedChoice::None);
    }
    match options.method {
        CurvedMethod::RayCast => Ok(CurvedChoice::RayCast),
        CurvedMethod::VirtualVertex => {
            virtual_vertex_refusal(ctx, scene, technique).map(CurvedChoice::VirtualVertex)
        }
        CurvedMethod::Auto => Ok(virtual_vertex_refusal(ctx, scene, technique)
            .map_or(CurvedChoice::RayCast, CurvedChoice::VirtualVertex)),
    }
}

/// The scene's one curved surface when the virtual-vertex method applies to
/// `scene` drawn with `technique` on `ctx`; `Err` says why it does not
/// (see the module docs). The scene must have a sphere mirror or water.
pub(crate) fn virtual_vertex_refusal(
    ctx: &GpuContext,
    scene: &Scene,
    technique: Technique,
) -> Result<CurvedSurface, GpuError> {
    let mut surfaces: Vec<CurvedSurface> = scene
        .sphere_mirrors
        .iter()
        .enumerate()
        .map(|(i, s)| CurvedSurface::Sphere(i, *s))
        .chain(
            scene
                .water
                .iter()
                .enumerate()
                .map(|(i, w)| CurvedSurface::Water(i, *w)),
        )
        .collect();
    let refuse = |reason: String| GpuError::TechniqueNotApplicable {
        technique: "virtual-vertex curved surfaces",
        reason,
    };
    let Some(first) = surfaces.first().copied() else {
        return Err(refuse(
            "the scene has no sphere mirror or water surface".into(),
        ));
    };
    let fallback = "; the ray-cast method (--curved ray-cast, the default's choice here) draws it";
    if technique != Technique::Stencil {
        return Err(refuse(format!(
            "{} is drawn by virtual vertices in the stencil technique only (--technique \
             stencil){fallback}",
            name(&first)
        )));
    }
    if let Some(CurvedSurface::Sphere(i, _)) = surfaces
        .iter()
        .find(|s| matches!(s, CurvedSurface::Sphere(_, m) if m.concave))
    {
        return Err(refuse(format!("{}{fallback}", concave_reason(*i))));
    }
    if !scene.mirrors.is_empty() {
        return Err(refuse(format!(
            "{} and {} planar mirror(s): virtual vertices draw the scene's objects only and \
             are not drawn inside planar mirror passes{fallback}",
            name(&first),
            scene.mirrors.len()
        )));
    }
    if surfaces.len() > 1 {
        let second = surfaces.swap_remove(1);
        return Err(refuse(format!(
            "{} and {}: virtual vertices draw the scene's objects only, not other sphere \
             mirrors or water{fallback}",
            name(&first),
            name(&second)
        )));
    }
    if !ctx.capabilities().clip_distances {
        return Err(GpuError::MissingFeature {
            feature: "CLIP_DISTANCES",
            adapter: ctx.describe(),
            alternative: "virtual vertices need hardware clip distances (vertices without an \
                          image remove their triangles); the ray-cast method (--curved \
                          ray-cast) does not",
        });
    }
    Ok(first)
}

/// The scene's one curved surface when the scene alone allows virtual
/// vertices (one convex sphere mirror or water surface, no planar
/// mirrors) on a device with clip distances: what
/// [`crate::Renderer::prepare`] refines the objects for. `None` otherwise.
pub(crate) fn candidate(ctx: &GpuContext, scene: &Scene) -> Option<CurvedSurface> {
    if scene.sphere_mirrors.is_empty() && scene.water.is_empty() {
        return None;
    }
    virtual_vertex_refusal(ctx, scene, Technique::Stencil).ok()
}

/// Everything the curved draws need that depends on the scene alone.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CurvedDraws {
    pub(crate) surface: CurvedSurface,
    /// Refined copies of the scene's objects, drawn inside.
    pub(crate) objects: Vec<DrawObject>,
}

impl CurvedSurface {
    /// The surface's mesh seen from `eye` on an image whose focal length is
    /// `focal_px` (a sphere tessellated for its size on screen), drawn black
    /// as the mask and as the close, and what it was built for.
    pub(crate) fn mesh(
        &self,
        eye: Vec3,
        focal_px: f32,
    ) -> Result<(DrawObject, Option<SphereTessellation>), GpuError> {
        let t = self.tessellation(eye, focal_px);
        let mesh = match *self {
            CurvedSurface::Sphere(_, s) => {
                Mesh::uv_sphere(s.center, s.radius, t.unwrap_or_default())
            }
            CurvedSurface::Water(_, w) => Mesh::polygon(&w.vertices, w.normal),
        };
        let mesh = mesh.map_err(|e| named(e, self))?;
        Ok((
            DrawObject {
                mesh,
                color: [0.0; 3],
            },
            t,
        ))
    }

    /// The tessellation of the surface's mesh seen from `eye` (a sphere's;
    /// `None` for water, whose mesh is its rectangle).
    pub(crate) fn tessellation(&self, eye: Vec3, focal_px: f32) -> Option<SphereTessellation> {
        match *self {
            CurvedSurface::Sphere(_, s) => Some(SphereTessellation::for_sphere(
                s.radius,
                eye.distance(s.center),
                focal_px,
            )),
            CurvedSurface::Water(..) => None,
        }
    }

    /// The pass block's `curved` parameters for an eye at `eye`.
    pub(crate) fn params(&self, eye: Vec3) -> Result<[[f32; 4]; 3], GpuError> {
        Ok(match *self {
            CurvedSurface::Sphere(_, s) => [
                s.center.extend(s.radius).to_array(),
                eye.extend(0.0).to_array(),
                [0.0; 4],
            ],
            CurvedSurface::Water(_, w) => {
                let plane = w.plane().ok_or_else(|| GpuError::InvalidInput {
                    what: name(self),
                    reason: "zero or non-finite normal".into(),
                })?;
                let (n1, n2) = w.indices(eye);
                [
                    plane.to_vec4().to_array(),
                    eye.extend(0.0).to_array(),
                    [n1, n2, 0.0, 0.0],
                ]
            }
        })
    }

    /// The surface's size: a sphere's radius, a water rectangle's larger
    /// half side.
    fn size(&self) -> f32 {
        match *self {
            CurvedSurface::Sphere(_, s) => s.radius,
            CurvedSurface::Water(_, w) => {
                w.vertices[0]
                    .distance(w.vertices[1])
                    .max(w.vertices[1].distance(w.vertices[2]))
                    * 0.5
            }
        }
    }
}

/// Refines `scene`'s objects for `surface` (see the module docs,
/// "Tessellation").
pub(crate) fn prepare(
    scene: &Scene,
    surface: CurvedSurface,
    options: &CurvedOptions,
) -> Result<CurvedDraws, GpuError> {
    if !(options.max_edge.is_finite() && options.max_edge > 0.0) {
        return Err(GpuError::InvalidInput {
            what: "CurvedOptions::max_edge".into(),
            reason: format!("must be positive and finite, got {}", options.max_edge),
        });
    }
    let max_edge = options.max_edge * surface.size();
    let mut objects = Vec::with_capacity(scene.objects.len());
    for (k, object) in scene.objects.iter().enumerate() {
        let mesh = match &object.shape {
            Shape::Sphere { center, radius } => {
                let rings = ((core::f32::consts::PI * radius / max_edge).ceil() as u32)
                    .clamp(8, MAX_SPHERE_RINGS);
                Mesh::uv_sphere(
                    *center,
                    *radius,
                    SphereTessellation {
                        segments: 2 * rings,
                        rings,
                    },
                )
                .map_err(|e| named(e, &surface))?
            }
            Shape::Box {
                center,
                half_extents,
            } => subdivide(
                &Mesh::cuboid_checked(*center, *half_extents).map_err(|e| {
                    GpuError::InvalidInput {
                        what: format!("objects[{k}]"),
                        reason: e.to_string(),
                    }
                })?,
                max_edge,
            ),
            Shape::Mesh(m) => {
                let mut vertices = Vec::with_capacity(m.triangles.len() * 3);
                for t in &m.triangles {
                    for v in t.vertices {
                        vertices.push(Vertex {
                            position: v.to_array(),
                            normal: t.normal.to_array(),
                        });
                    }
                }
                let count = vertices.len() as u32;
                let mesh = Mesh::new(vertices, (0..count).collect()).map_err(|e| {
                    GpuError::InvalidInput {
                        what: format!("objects[{k}]"),
                        reason: e.to_string(),
                    }
                })?;
                subdivide(&mesh, max_edge)
            }
        };
        objects.push(DrawObject {
            mesh,
            color: object.color.to_array(),
        });
    }
    Ok(CurvedDraws { surface, objects })
}

fn named(e: GpuError, surface: &CurvedSurface) -> GpuError {
    GpuError::InvalidInput {
        what: name(surface),
        reason: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refinement_follows_the_scene_and_max_edge() {
        let json = |x: f32| {
            format!(
                r#"{{"camera": {{"eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0],
                    "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 32, "height": 24}},
                  "background": [0, 0, 0], "max_bounces": 1,
                  "objects": [{{"kind": "sphere_mirror", "center": [0, 0, 0], "radius": 1,
                                "reflectance": [1, 1, 1]}},
                              {{"kind": "box", "center": [{x}, 0, 2], "half_extents": [0.5, 0.5, 0.5],
                                "color": [1, 0, 0]}}]}}"#
            )
        };
        let a = Scene::from_json_str(&json(2.0), "a.json").unwrap();
        let b = Scene::from_json_str(&json(-2.0), "b.json").unwrap();
        let surface = |s: &Scene| CurvedSurface::Sphere(0, s.sphere_mirrors[0]);
        let options = CurvedOptions::default();
        let first = prepare(&a, surface(&a), &options).unwrap();
        // max_edge 0.25 of the radius 1: the box's faces (diagonal 1.41) in
        // 6 x 6 grids, 12 * 36 triangles.
        assert_eq!(first.objects[0].mesh.triangle_count(), 12 * 36);
        // The box moved: the refinement moves with it.
        let moved = prepare(&b, surface(&b), &options).unwrap();
        assert_ne!(moved, first);
        // A coarser max_edge, 1.0: 2 x 2 grids.
        let coarse = prepare(&b, surface(&b), &CurvedOptions::with_max_edge(1.0)).unwrap();
        assert_eq!(coarse.objects[0].mesh.triangle_count(), 12 * 4);
        assert!(prepare(&b, surface(&b), &CurvedOptions::with_max_edge(0.0)).is_err());
    }
}
