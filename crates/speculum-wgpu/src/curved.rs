//! Convex sphere mirrors and flat water surfaces in the stencil technique:
//! the reflected (refracted) scene drawn with every vertex moved to its
//! virtual vertex in the vertex shader (`shaders/curved.wgsl`, f32 ports of
//! the core's `sphere_reflection_point` and `refraction_virtual_vertex`),
//! masked by the stencil to the surface's visible pixels.
//!
//! ```text
//! pass 0                  the scene drawn directly (the stencil technique's pass 0)
//! mark        surface S: front faces (sphere) / both sides, pixels whose eye ray
//!             refracts (water: fs_water_mask discards total internal reflection);
//!             depth nearer than what pass 0 drew, no depth or colour write,
//!             stencil REPLACE 1
//! black       S opaque black, both sides, depth nearer + write: its back (sphere seen
//!             from inside), the water's TIR pixels, and S past max_bounces (then stop)
//! open        where stencil = 1: far depth and the background colour
//! inside      the refined objects with vs_sphere_reflected / vs_water_refracted
//!             (the camera's projection with the far plane at infinity: only
//!             primary rays end at `far`),
//!             stencil EQUAL 1, depth nearer + write (the virtual vertex's depth),
//!             both sides (a reflection flips the winding), clip distance 0:
//!             sphere: |X - C| - r, -1e6 at a vertex with no reflection (its triangles
//!             vanish); a vertex inside the ball is placed at the image of its radial
//!             projection onto the sphere (a point on the mirror is its own image);
//!             water: the signed distance beyond the interface (the part on the eye's
//!             side is cut away at the plane, where the virtual vertex is the point)
//! close       depth reset where stencil = 1; S again, depth nearer-or-equal + write,
//!             colour dst * reflectance (transmittance) by the blend constant,
//!             stencil EQUAL 1 -> DECR (back to 0)
//! ```
//!
//! # Tessellation
//!
//! The map from a point to its virtual vertex is not linear and the
//! rasterizer interpolates linearly between vertices, so the objects drawn
//! inside are refined copies: every triangle split into a `k x k`
//! barycentric grid, `k = ceil(longest edge / max_edge)` (at most
//! [`MAX_SUBDIVISIONS`]), spheres re-tessellated with rings of at most
//! `max_edge` (at most 256 rings), where `max_edge` is
//! [`CurvedOptions::max_edge`] times the surface's size (the sphere's radius,
//! the water rectangle's larger half side). The tests in
//! `tests/curved.rs` measure the image error against the reference tracer at
//! two settings. A [`crate::Renderer`] keeps the last refinement and reuses
//! it while the objects, the surface, the eye, the image height, `max_edge`
//! and `max_bounces` stay the same.
//!
//! # Scope
//!
//! The reflected (refracted) scene is the scene's objects only. So that no
//! image is silently wrong, [`CurvedMethod::VirtualVertex`] refuses with a
//! [`GpuError`] a scene that has a sphere mirror or water surface together
//! with planar mirrors or another sphere mirror or water surface (the
//! reflection would have to show them, or a planar mirror's pass would have
//! to show the curved surface), a concave sphere mirror (up to four images
//! of a point: the single-image choice of the core's solver would tear; see
//! [`concave_reason`]), any technique other than the stencil technique, and
//! an adapter without `Features::CLIP_DISTANCES`. [`CurvedMethod::Auto`],
//! the default, draws those scenes by ray casting instead
//! ([`crate::raycast`]).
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

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::geometry::{Mesh, SphereTessellation, Vertex};
use crate::gpu_scene::DrawObject;
use crate::pipeline::{BlendMode, CullMode, DrawState, ShaderKind, StencilMode};
use crate::recorder::Recorder;
use crate::render::{Frame, Technique};
use crate::scene_adapter::{MAX_SPHERE_RINGS, SPHERE_TOLERANCE_PX};

/// The most grid cells along a triangle's side when refining it.
pub const MAX_SUBDIVISIONS: u32 = 128;

/// How sphere mirrors and water surfaces are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CurvedMethod {
    /// [`CurvedMethod::VirtualVertex`] where it applies (see the [module
    /// docs](self), "Scope"), [`CurvedMethod::RayCast`] elsewhere.
    #[default]
    Auto,
    /// This module: the reflected (refracted) objects drawn with each
    /// vertex at its virtual vertex. Only for the stencil technique, one
    /// convex sphere mirror or water surface, no planar mirrors, and an
    /// adapter with clip distances; other scenes are refused.
    VirtualVertex,
    /// Module [`crate::raycast`]: each pixel of the surface ray cast
    /// exactly; every technique, any mix of surfaces, concave mirrors.
    RayCast,
}

impl CurvedMethod {
    /// The name used in messages and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            CurvedMethod::Auto => "auto",
            CurvedMethod::VirtualVertex => "virtual-vertex",
            CurvedMethod::RayCast => "ray-cast",
        }
    }
}

/// How sphere mirrors and water surfaces are drawn, and how finely
/// geometry drawn through them by virtual vertices is tessellated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvedOptions {
    /// The longest edge of refined geometry, as a fraction of the surface's
    /// size (a sphere mirror's radius, a water rectangle's larger half
    /// side); positive and finite. Used by [`CurvedMethod::VirtualVertex`].
    pub max_edge: f32,
    /// The method.
    pub method: CurvedMethod,
    /// Ray casting walks each mesh through a bounding volume hierarchy
    /// (default `true`); `false` tests every triangle of a mesh for every
    /// ray, the same image more slowly (for comparison, as in the benches).
    pub mesh_hierarchy: bool,
}

impl CurvedOptions {
    /// The default method with refined edges of at most `max_edge`.
    pub fn with_max_edge(max_edge: f32) -> CurvedOptions {
        CurvedOptions {
            max_edge,
            ..CurvedOptions::default()
        }
    }
}

impl Default for CurvedOptions {
    /// `max_edge` 0.25: four times finer than the coarsest setting (1.0)
    /// at which every non-edge pixel of the test scenes was still within
    /// 3/255 of the reference tracer (see `tests/curved.rs`); the method
    /// [`CurvedMethod::Auto`], with mesh hierarchies.
    fn default() -> Self {
        CurvedOptions {
            max_edge: 0.25,
            method: CurvedMethod::Auto,
            mesh_hierarchy: true,
        }
    }
}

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
    /// Module [`crate::raycast`], for all of them.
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

/// `mesh` with every triangle split into a `k x k` barycentric grid,
/// `k = ceil(longest edge / max_edge)` clamped to `1..=MAX_SUBDIVISIONS`;
/// normals interpolated and renormalised; windings kept.
///
/// ```
/// use speculum_wgpu::{Mesh, curved::subdivide};
/// use speculum::glam::{Mat4, Vec3};
/// let cube = Mesh::cuboid(Vec3::ZERO, Vec3::ONE); // faces 2 x 2, diagonals 2.83
/// let fine = subdivide(&cube, 1.0);               // k = 3: 9 triangles each
/// assert_eq!(fine.triangle_count(), 12 * 9);
/// ```
pub fn subdivide(mesh: &Mesh, max_edge: f32) -> Mesh {
    let vertices = mesh.vertices();
    let mut out_vertices: Vec<Vertex> = Vec::new();
    let mut out_indices: Vec<u32> = Vec::new();
    for tri in mesh.indices().chunks_exact(3) {
        let v = [0, 1, 2].map(|i| vertices[tri[i] as usize]);
        let p = v.map(|x| Vec3::from_array(x.position));
        let n = v.map(|x| Vec3::from_array(x.normal));
        let longest = (p[1] - p[0])
            .length()
            .max((p[2] - p[1]).length())
            .max((p[0] - p[2]).length());
        let cells = (longest / max_edge).ceil();
        let k = if cells.is_finite() {
            (cells as u32).clamp(1, MAX_SUBDIVISIONS)
        } else {
            1
        };
        let base = out_vertices.len() as u32;
        // Grid point (i, j): a + (b - a) i / k + (c - a) j / k, i + j <= k,
        // stored row by row (i), j inside.
        let row_start = |i: u32| i * (k + 1) - i * (i.saturating_sub(1)) / 2;
        let at = |i: u32, j: u32| base + row_start(i) + j;
        for i in 0..=k {
            for j in 0..=(k - i) {
                let (wb, wc) = (i as f32 / k as f32, j as f32 / k as f32);
                let wa = 1.0 - wb - wc;
                let position = p[0] * wa + p[1] * wb + p[2] * wc;
                let normal = (n[0] * wa + n[1] * wb + n[2] * wc).try_normalize();
                out_vertices.push(Vertex {
                    position: position.to_array(),
                    normal: normal.unwrap_or(n[0]).to_array(),
                });
            }
        }
        for i in 0..k {
            for j in 0..(k - i) {
                out_indices.extend_from_slice(&[at(i, j), at(i + 1, j), at(i, j + 1)]);
                if i + j + 1 < k {
                    out_indices.extend_from_slice(&[at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
    }
    // Same finite positions and in-range indices as the input: valid.
    Mesh::new(out_vertices, out_indices).unwrap_or_default()
}

/// Everything the curved draws need, uploaded with the scene.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CurvedDraws {
    pub(crate) surface: CurvedSurface,
    /// Refined copies of the scene's objects, drawn inside.
    pub(crate) objects: Vec<DrawObject>,
    /// The surface's mesh (drawn black, as the mask and as the close).
    pub(crate) mesh: DrawObject,
    /// The pass block's `curved` parameters.
    pub(crate) params: [[f32; 4]; 3],
    /// Whether the surface shows anything (max_bounces >= 1).
    pub(crate) shows: bool,
}

/// Builds the refined objects and the surface mesh for `surface` seen from
/// the scene's camera on an image `height` pixels high.
pub(crate) fn prepare(
    scene: &Scene,
    surface: CurvedSurface,
    options: &CurvedOptions,
    height: u32,
    max_bounces: u32,
) -> Result<CurvedDraws, GpuError> {
    if !(options.max_edge.is_finite() && options.max_edge > 0.0) {
        return Err(GpuError::InvalidInput {
            what: "CurvedOptions::max_edge".into(),
            reason: format!("must be positive and finite, got {}", options.max_edge),
        });
    }
    let eye = scene.camera.eye;
    let (size, mesh, params) = match surface {
        CurvedSurface::Sphere(_, s) => {
            let focal_px = 0.5 * height as f32 / (0.5 * scene.camera.fov_y()).tan();
            let distance = eye.distance(s.center).max(1.05 * s.radius);
            let radius_px =
                focal_px * s.radius / (distance * distance - s.radius * s.radius).sqrt();
            let mut t = SphereTessellation::for_screen_radius(radius_px, SPHERE_TOLERANCE_PX);
            if t.rings > MAX_SPHERE_RINGS {
                t = SphereTessellation {
                    segments: 2 * MAX_SPHERE_RINGS,
                    rings: MAX_SPHERE_RINGS,
                };
            }
            let mesh = Mesh::uv_sphere(s.center, s.radius, t).map_err(|e| named(e, &surface))?;
            (
                s.radius,
                mesh,
                [
                    s.center.extend(s.radius).to_array(),
                    eye.extend(0.0).to_array(),
                    [0.0; 4],
                ],
            )
        }
        CurvedSurface::Water(_, w) => {
            let plane = w.plane().ok_or_else(|| GpuError::InvalidInput {
                what: name(&surface),
                reason: "zero or non-finite normal".into(),
            })?;
            let (n1, n2) = w.indices(eye);
            let half = w.vertices[0]
                .distance(w.vertices[1])
                .max(w.vertices[1].distance(w.vertices[2]))
                * 0.5;
            let mesh = Mesh::polygon(&w.vertices, w.normal).map_err(|e| named(e, &surface))?;
            (
                half,
                mesh,
                [
                    plane.to_vec4().to_array(),
                    eye.extend(0.0).to_array(),
                    [n1, n2, 0.0, 0.0],
                ],
            )
        }
    };
    let max_edge = options.max_edge * size;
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
    Ok(CurvedDraws {
        surface,
        objects,
        mesh: DrawObject {
            mesh,
            color: [0.0; 3],
        },
        params,
        shows: max_bounces >= 1,
    })
}

/// The last frame's [`CurvedDraws`] and everything [`prepare`] read to
/// build them, kept by a [`crate::Renderer`] so that repeated frames of one
/// scene (an animation that moves nothing, a benchmark) refine the objects
/// once.
#[derive(Debug, Default)]
pub(crate) struct CurvedCache {
    entry: Option<(CacheKey, CurvedDraws)>,
}

#[derive(Debug, Clone, PartialEq)]
struct CacheKey {
    objects: Vec<speculum_scene::Object>,
    surface: CurvedSurface,
    eye: Vec3,
    fov_y_deg: f32,
    height: u32,
    max_edge: f32,
    max_bounces: u32,
}

impl CurvedCache {
    /// [`prepare`]'s result for these arguments: the cached one when the
    /// last call had the same inputs, else a new one (then cached).
    pub(crate) fn get(
        &mut self,
        scene: &Scene,
        surface: CurvedSurface,
        options: &CurvedOptions,
        height: u32,
        max_bounces: u32,
    ) -> Result<CurvedDraws, GpuError> {
        let key = CacheKey {
            objects: scene.objects.clone(),
            surface,
            eye: scene.camera.eye,
            fov_y_deg: scene.camera.fov_y_deg,
            height,
            max_edge: options.max_edge,
            max_bounces,
        };
        if let Some((cached, draws)) = &self.entry
            && *cached == key
        {
            return Ok(draws.clone());
        }
        let draws = prepare(scene, surface, options, height, max_bounces)?;
        self.entry = Some((key, draws.clone()));
        Ok(draws)
    }
}

fn named(e: GpuError, surface: &CurvedSurface) -> GpuError {
    GpuError::InvalidInput {
        what: name(surface),
        reason: e.to_string(),
    }
}

/// Where the curved draws' drawables and pass block are.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CurvedSlots {
    /// The pass block with the camera and the curved parameters.
    pub(crate) block: usize,
    /// The same with the far plane at infinity
    /// ([`speculum::plan::Camera::reflection_projection`]): only primary
    /// rays end at `far`, and a virtual vertex lies as far away as its light
    /// path is long.
    pub(crate) inside_block: usize,
    /// Object drawables of the refined objects.
    pub(crate) first_object: usize,
    /// How many.
    pub(crate) object_count: usize,
    /// The mirror drawable of the surface (black).
    pub(crate) surface: usize,
}

/// Records pass 0 and the curved surface (see the module docs).
pub(crate) fn record(
    frame: &Frame<'_>,
    rec: &mut Recorder<'_>,
    draws: &CurvedDraws,
    slots: CurvedSlots,
) -> Result<(), GpuError> {
    crate::stencil::record(frame, rec)?;
    rec.use_pass(slots.block)?;
    rec.clear_scissor();
    let base = DrawState {
        cull: CullMode::None,
        flip_winding: false,
        depth_compare: frame.depth.nearer(),
        depth_write: true,
        stencil: None,
        color_write: true,
        blend: BlendMode::Replace,
        clip_distance: false,
    };
    let (front, mask_shader, shader, factor) = match draws.surface {
        CurvedSurface::Sphere(_, s) => (
            CullMode::Back,
            ShaderKind::Mirror,
            ShaderKind::SphereReflected,
            s.reflectance,
        ),
        CurvedSurface::Water(_, w) => (
            CullMode::None,
            ShaderKind::WaterMask,
            ShaderKind::WaterRefracted,
            w.transmittance,
        ),
    };
    if draws.shows {
        rec.set_stencil_reference(1);
        rec.draw_mirror_as(
            slots.surface,
            mask_shader,
            &DrawState {
                cull: front,
                depth_write: false,
                color_write: false,
                stencil: Some(StencilMode::REPLACE),
                ..base
            },
        )?;
    }
    rec.draw_mirror_as(slots.surface, ShaderKind::Mirror, &base)?;
    if !draws.shows {
        return Ok(());
    }
    rec.fill_background(frame.depth, Some(StencilMode::EQUAL))?;
    let inside = DrawState {
        stencil: Some(StencilMode::EQUAL),
        clip_distance: true,
        ..base
    };
    rec.use_pass(slots.inside_block)?;
    for k in slots.first_object..slots.first_object + slots.object_count {
        rec.draw_object_as(k, shader, &inside)?;
    }
    rec.use_pass(slots.block)?;
    rec.reset_depth(frame.depth, Some(StencilMode::EQUAL))?;
    rec.set_blend_constant(factor.to_array());
    rec.draw_mirror_as(
        slots.surface,
        ShaderKind::Mirror,
        &DrawState {
            cull: front,
            depth_compare: frame.depth.nearer_or_equal(),
            stencil: Some(StencilMode::EQUAL_DECREMENT),
            blend: BlendMode::ModulateConstant,
            ..base
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cache_returns_what_prepare_builds_for_the_scene_at_hand() {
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
        let mut cache = CurvedCache::default();
        let first = cache.get(&a, surface(&a), &options, 24, 1).unwrap();
        assert_eq!(first, prepare(&a, surface(&a), &options, 24, 1).unwrap());
        assert_eq!(cache.get(&a, surface(&a), &options, 24, 1).unwrap(), first);
        // The box moved: the cache must not hand back the old refinement.
        let moved = cache.get(&b, surface(&b), &options, 24, 1).unwrap();
        assert_ne!(moved, first);
        assert_eq!(moved, prepare(&b, surface(&b), &options, 24, 1).unwrap());
        // Nor for another tessellation or bounce count.
        let coarse = CurvedOptions::with_max_edge(1.0);
        assert_eq!(
            cache.get(&b, surface(&b), &coarse, 24, 1).unwrap(),
            prepare(&b, surface(&b), &coarse, 24, 1).unwrap()
        );
        assert!(!cache.get(&b, surface(&b), &coarse, 24, 0).unwrap().shows);
    }

    fn vector_area(t: [Vec3; 3]) -> Vec3 {
        0.5 * (t[1] - t[0]).cross(t[2] - t[0])
    }

    #[test]
    fn subdivision_keeps_area_winding_and_bounds_the_edges() {
        // A box 4 x 1 x 0.5: its faces' triangles have edges up to
        // sqrt(4^2 + 1^2) = 4.12; max_edge 0.3 gives k = ceil(4.12 / 0.3) = 14
        // on those. Every small triangle must face the way its parent does,
        // the vector areas must add up to the parent's, and no edge may be
        // longer than max_edge.
        let coarse = Mesh::cuboid(Vec3::new(1.0, 2.0, 3.0), Vec3::new(2.0, 0.5, 0.25));
        let max_edge = 0.3;
        let fine = subdivide(&coarse, max_edge);
        let total = |m: &Mesh| {
            m.triangles()
                .map(vector_area)
                .fold(Vec3::ZERO, |a, b| a + b)
        };
        let abs_total = |m: &Mesh| m.triangles().map(|t| vector_area(t).length()).sum::<f32>();
        assert!(
            total(&fine).length() < 1e-3,
            "closed surface: {}",
            total(&fine)
        );
        assert!((abs_total(&fine) - abs_total(&coarse)).abs() < 1e-3 * abs_total(&coarse));
        // Per parent face: group by the stored normal.
        for n in [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ] {
            let area: f32 = fine
                .indices()
                .chunks_exact(3)
                .filter(|t| Vec3::from_array(fine.vertices()[t[0] as usize].normal) == n)
                .map(|t| {
                    let p = [0, 1, 2]
                        .map(|i| Vec3::from_array(fine.vertices()[t[i] as usize].position));
                    let a = vector_area(p);
                    assert!(a.dot(n) > 0.0, "a sub-triangle of face {n} faces away");
                    a.dot(n)
                })
                .sum();
            let want = match (n.x != 0.0, n.y != 0.0) {
                (true, _) => 1.0 * 0.5,
                (_, true) => 4.0 * 0.5,
                _ => 4.0 * 1.0,
            };
            assert!((area - want).abs() < 1e-4, "face {n}: {area} vs {want}");
        }
        for t in fine.triangles() {
            for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                assert!(t[a].distance(t[b]) <= max_edge * 1.0001);
            }
        }
        // With edges shorter than max_edge: the same triangles, same order
        // and winding.
        let same: Vec<_> = subdivide(&coarse, 1000.0).triangles().collect();
        assert_eq!(same, coarse.triangles().collect::<Vec<_>>());
    }
}
