//! A scene uploaded once for many frames: everything that depends on the
//! scene alone, on the GPU ([`crate::Renderer::prepare`]).
//!
//! ```text
//! drawables      objects, mirrors (weight, black, window), shading, background
//! ray casting    covering meshes and the scene buffer, when the scene has sphere mirrors or
//!                water and the device binds storage buffers in fragment shaders
//! virtual vertex the objects refined for the one convex sphere mirror or water surface,
//!                when the scene allows the method (CurvedOptions::method not RayCast)
//! planner        the mirrors and portals as the planner takes them
//! per frame      spheres (and huge boxes) tessellated for the frame's nearest eye: the
//!                meshes are uploaded again only when that tessellation changes
//! ```

use crate::gpu::occlusion::OcclusionQueries;
use speculum::glam::Vec3;
use speculum::plan;
use speculum_scene::Scene;

use crate::draw::gpu_scene::{DrawObject, GpuScene};
use crate::draw::mesh::SphereTessellation;
use crate::draw::pipeline::Layouts;
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::options::{CurvedMethod, CurvedOptions, GlossyFilter, RenderOptions};
use crate::prepare::drawables::{SceneDrawables, focal_px, focal_px_of};
use crate::prepare::layout::DrawableLayout;
use crate::prepare::raycast::scene_buffer;
use crate::prepare::virtual_vertex::{CurvedDraws, candidate, prepare as refine};

/// Refuses what the renderer does not draw, before anything is uploaded,
/// whatever the technique: nothing at present (a glossy mirror,
/// `roughness > 0`, is drawn by every technique, refused only when it
/// magnifies; see [`check_scene_for`]). Called by
/// [`crate::Renderer::prepare`], so `render_scene*` and every frame refuse
/// such a scene too; programs (the viewer) call it to refuse a scene before
/// they open a window.
///
/// # Errors
///
/// None at present; [`GpuError::Unsupported`] naming the part of the scene
/// for what no technique draws.
pub fn check_scene(_scene: &Scene) -> Result<(), GpuError> {
    Ok(())
}

/// [`check_scene`], and what `options` cannot draw of `scene` (checked
/// again by every frame). At present that depends on the scene alone:
/// glossy mirrors are drawn by every technique at every sample count, and
/// refused when they magnify. A program calls it to refuse a scene before
/// it opens a GPU or a window.
///
/// ```
/// use speculum_wgpu::{GpuError, RenderOptions, Technique, check_scene_for};
/// let json = include_str!("../../../scenes/glossy.json");
/// let mut scene = speculum_scene::Scene::from_json_str(json, "glossy.json").unwrap();
/// assert_eq!(scene.mirrors[0].roughness, 0.2);
/// for technique in Technique::ALL {
///     let options = RenderOptions { technique, ..RenderOptions::default() };
///     assert_eq!(check_scene_for(&scene, &options), Ok(()));
/// }
/// scene.mirrors[0].magnify = 0.5;
/// let refused = check_scene_for(&scene, &RenderOptions::default());
/// assert!(matches!(refused, Err(GpuError::Unsupported { what, .. }) if what == "mirrors[0]"));
/// ```
///
/// # Errors
///
/// [`GpuError::Unsupported`] for a magnifying glossy mirror, and those of
/// [`check_scene`].
pub fn check_scene_for(scene: &Scene, _options: &RenderOptions) -> Result<(), GpuError> {
    check_scene(scene)?;
    crate::technique::glossy::check(scene)
}

/// A scene on the GPU, drawn by [`crate::Renderer::draw`] as often as
/// wanted, from any camera.
#[derive(Debug)]
pub struct PreparedScene {
    pub(crate) scene: Scene,
    pub(crate) curved: CurvedOptions,
    pub(crate) drawables: SceneDrawables,
    pub(crate) virtual_vertex: Option<CurvedDraws>,
    /// The virtual-vertex surface's mesh and the sphere tessellation it was
    /// built for.
    surface: Option<(DrawObject, Option<SphereTessellation>)>,
    pub(crate) layout: DrawableLayout,
    pub(crate) gpu: GpuScene,
    pub(crate) mirrors: Vec<plan::Mirror>,
    /// The portals as the planner takes them.
    pub(crate) portals: Vec<plan::Portal>,
    /// The scene's boxes as the planner's occluders (see
    /// [`crate::RenderOptions::occlusion`]).
    pub(crate) occluders: Vec<plan::Occluder>,
    /// The occlusion queries of its last frames
    /// ([`crate::RenderOptions::occlusion_queries`]).
    pub(crate) occlusion_queries: OcclusionQueries,
    /// Why ray casting is not possible, for a scene with curved surfaces.
    pub(crate) ray_cast_error: Option<GpuError>,
    /// The `max_bounces` in the ray-cast scene buffer's header.
    pub(crate) ray_cast_bounces: u32,
    /// The eyes and height the meshes were last built for.
    height: u32,
    /// How its glossy mirrors are filtered ([`PreparedScene::set_glossy_filter`]).
    pub(crate) glossy_filter: GlossyFilter,
}

impl PreparedScene {
    /// Uploads `scene` (see the module docs).
    pub(crate) fn new(
        ctx: &GpuContext,
        layouts: &Layouts,
        scene: &Scene,
        curved: &CurvedOptions,
    ) -> Result<PreparedScene, GpuError> {
        check_scene(scene)?;
        let height = scene.camera.height;
        let mut drawables = SceneDrawables::new(scene, &[], height)?;
        let has_curved = !(scene.sphere_mirrors.is_empty() && scene.water.is_empty());
        let mut ray_cast_error = None;
        let mut slots = None;
        if has_curved {
            drawables = drawables.with_ray_cast_surfaces(scene)?;
            let buffer = scene_buffer(scene, scene.max_bounces, curved.mesh_hierarchy)?;
            match crate::draw::gpu_scene::check_ray_cast(
                ctx,
                core::mem::size_of_val(buffer.as_slice()) as u64,
            ) {
                Ok(()) => slots = Some(buffer),
                Err(e) => ray_cast_error = Some(e),
            }
        }
        let virtual_vertex = match (curved.method, candidate(ctx, scene)) {
            (CurvedMethod::RayCast, _) | (_, None) => None,
            (_, Some(surface)) => Some(refine(scene, surface, curved)?),
        };
        let focal = focal_px(scene, height);
        let surface = virtual_vertex
            .as_ref()
            .map(|d| d.surface.mesh(scene.camera.eye, focal))
            .transpose()?;
        let layout = DrawableLayout {
            objects: drawables.objects.len(),
            ray_cast: drawables.ray_cast.len(),
            refined: virtual_vertex.as_ref().map_or(0, |d| d.objects.len()),
            lods: drawables.sphere_lods.len(),
            mirrors: drawables.mirrors.len(),
            portals: drawables.portal_exits.len(),
            curved_surface: surface.is_some(),
        };
        let (objects, mirrors) =
            upload_lists(&drawables, virtual_vertex.as_ref(), surface.as_ref());
        let surfaces: Vec<_> = drawables
            .mirrors
            .iter()
            .map(|m| m.surface.clone())
            .collect();
        let fills = layout.window(0)..layout.window(layout.mirrors);
        let mut gpu =
            GpuScene::upload_with_fills(ctx, layouts, &objects, &mirrors, &surfaces, fills)?;
        if let Some(slots) = &slots {
            gpu.set_ray_cast_scene(ctx, layouts, slots)?;
        }
        Ok(PreparedScene {
            scene: scene.clone(),
            curved: *curved,
            drawables,
            virtual_vertex,
            surface,
            layout,
            gpu,
            mirrors: scene.plan_mirrors(),
            portals: scene.plan_portals(),
            occluders: scene
                .plan_occluders()
                .into_iter()
                .filter(|o| matches!(o.shape(), plan::OccluderShape::Aabb { .. }))
                .collect(),
            occlusion_queries: OcclusionQueries::default(),
            ray_cast_error,
            ray_cast_bounces: scene.max_bounces,
            height,
            glossy_filter: GlossyFilter::default(),
        })
    }

    /// Sets how this scene's glossy mirrors are filtered
    /// (a switch for measuring the filter; the GGX lobe by default).
    #[doc(hidden)]
    pub fn set_glossy_filter(&mut self, filter: GlossyFilter) {
        self.glossy_filter = filter;
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The options the scene was prepared with.
    pub fn curved_options(&self) -> &CurvedOptions {
        &self.curved
    }

    /// The uploaded drawables.
    pub fn gpu_scene(&self) -> &GpuScene {
        &self.gpu
    }

    /// Makes the meshes fit a frame seen from `eyes` (the plan's eyes; the
    /// camera's first) on an image `height` pixels high with vertical field
    /// of view `fov_y_deg`: uploads them again only when a sphere's
    /// tessellation or a huge box's split changes. Returns whether it did.
    pub(crate) fn fit_meshes(
        &mut self,
        eyes: &[Vec3],
        camera_eye: Vec3,
        fov_y_deg: f32,
        height: u32,
    ) -> Result<bool, GpuError> {
        let details = SceneDrawables::details(&self.scene, eyes, fov_y_deg, height);
        let focal = focal_px_of(fov_y_deg, height);
        let surface_tessellation = self
            .virtual_vertex
            .as_ref()
            .map(|d| d.surface.tessellation(camera_eye, focal));
        let surface_same = surface_tessellation == self.surface.as_ref().map(|(_, t)| *t);
        if details == self.drawables.details && surface_same && height == self.height {
            return Ok(false);
        }
        // The drawables follow the frame's camera (the tessellation reads
        // the field of view from the scene): rebuilt from a copy of the
        // scene with the frame's.
        let mut scene = self.scene.clone();
        scene.camera.fov_y_deg = fov_y_deg;
        scene.camera.height = height;
        let mut drawables = SceneDrawables::new(&scene, eyes, height)?;
        drawables.ray_cast = std::mem::take(&mut self.drawables.ray_cast);
        drawables.ray_cast_bounds = std::mem::take(&mut self.drawables.ray_cast_bounds);
        self.drawables = drawables;
        self.surface = self
            .virtual_vertex
            .as_ref()
            .map(|d| d.surface.mesh(camera_eye, focal))
            .transpose()?;
        self.height = height;
        let (objects, mirrors) = upload_lists(
            &self.drawables,
            self.virtual_vertex.as_ref(),
            self.surface.as_ref(),
        );
        self.gpu.replace_meshes(&objects, &mirrors)?;
        Ok(true)
    }
}

/// The object and mirror drawables in the order of [`DrawableLayout`].
fn upload_lists(
    drawables: &SceneDrawables,
    virtual_vertex: Option<&CurvedDraws>,
    surface: Option<&(DrawObject, Option<SphereTessellation>)>,
) -> (Vec<DrawObject>, Vec<DrawObject>) {
    let objects = drawables
        .objects
        .iter()
        .chain(&drawables.ray_cast)
        .chain(virtual_vertex.iter().flat_map(|d| d.objects.iter()))
        .chain(drawables.sphere_lods.iter().map(|l| &l.object_mesh))
        .cloned()
        .collect();
    let mirrors = drawables
        .mirrors
        .iter()
        .map(|m| m.object.clone())
        .chain(drawables.mirrors.iter().map(|m| DrawObject {
            mesh: m.object.mesh.clone(),
            color: [0.0; 3],
        }))
        .chain(drawables.mirrors.iter().map(|m| DrawObject {
            mesh: m.object.mesh.clone(),
            color: drawables.background,
        }))
        .chain(surface.map(|(mesh, _)| mesh.clone()))
        .collect();
    (objects, mirrors)
}
