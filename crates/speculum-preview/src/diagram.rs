//! [`Diagram`]: everything a diagram draws, as geometry, before any pixel.
//!
//! ```text
//! eye            the camera's eye; its wedge: the apex through the projected
//!                directions of the four frustum corner rays, `eye_reach` long
//!                (for a level camera in the top view its half-angle is
//!                atan(tan(fov_y / 2) * aspect))
//! pass           plan pass with path [.., m]: virtual eye = Pass::eye (from the core's
//!                planner); wedge = from the projected virtual eye through the projected
//!                vertices of mirror m; parent line = parent's eye -> centroid of m -> eye
//! mirror planes  the scene's Mirror::plane (the planner's plane of the same polygon)
//! pruned         for each drawn pass of depth < max_bounces and each mirror m that is not
//!                its last and not one of its children: the candidate the planner pruned;
//!                its eye = reflect_point(plane of m, pass eye); back-facing when the pass
//!                eye is not on the front side of m
//! mirrored scene (Mode::Scene) every object and every other mirror mapped by
//!                reflect_point through each first-level mirror's plane
//! ```

use speculum::plan::{Pass, Plan, Pruned};
use speculum::{
    magnification_plane, magnified_reflected_eye, magnified_window_point, reflect_point,
};
use speculum_scene::glam::{Vec2, Vec3};
use speculum_scene::{Mirror, Scene};

use crate::curved::{SphereMirrorMark, WaterMark, sphere_mirror_marks, water_marks};
use crate::footprint::{Footprint, farthest_pair, hull_of, twice_area};
use crate::label::{eye_label, mirror_label, path_label};
use crate::projection::{PageTransform, fit_points};
use crate::rays::{SampleRay, trace_samples};
use crate::{DiagramError, DiagramOptions, Mode, ViewAxis, ViewRect, Wedge};

/// The width of the legend panel at the right of the image, in pixels, for an image `width` wide.
pub(crate) fn legend_width(width: u32) -> f32 {
    (width as f32 * 0.3).clamp(0.0, 250.0).floor()
}

/// The camera's eye as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct EyeMark {
    /// World position.
    pub position: Vec3,
    /// Ground position.
    pub ground: Vec2,
    /// The view direction projected to the ground, unit length (zero when
    /// the camera looks straight along the view axis).
    pub forward: Vec2,
    /// The view wedge; `None` when the camera looks so steeply along the
    /// view axis that its footprint surrounds the eye.
    pub wedge: Option<Wedge>,
    /// How far (world units) the eye's wedge lines are drawn: the far
    /// plane's distance or the scene's size, whichever is smaller.
    pub reach: f32,
}

/// A mirror as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct MirrorMark {
    /// Position in the scene's `mirrors` array.
    pub index: usize,
    /// Its name: [`mirror_label`] of the index.
    pub label: String,
    /// The projected polygon (convex hull, counter-clockwise).
    pub outline: Vec<Vec2>,
    /// When the mirror is seen edge-on: the segment it projects to.
    pub segment: Option<[Vec2; 2]>,
    /// The projected centroid.
    pub center: Vec2,
    /// The projected unit normal (not renormalised: short when the mirror
    /// faces along the view axis).
    pub normal: Vec2,
    /// `dot(normal, towards the viewer)`: positive when the reflecting side faces the viewer.
    pub facing_viewer: f32,
    /// Linear RGB reflectance.
    pub reflectance: Vec3,
}

/// An object as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectMark {
    /// Position in the scene's `objects` array.
    pub index: usize,
    /// Its outline.
    pub footprint: Footprint,
    /// Linear RGB colour.
    pub color: Vec3,
}

/// A plan pass as drawn: its virtual eye and wedge.
#[derive(Debug, Clone, PartialEq)]
pub struct PassMark {
    /// Index in [`Plan::passes`].
    pub pass: usize,
    /// The parent pass's index.
    pub parent: usize,
    /// The pass's mirror path.
    pub mirror_path: Vec<usize>,
    /// The virtual eye, world space (the plan's [`Pass::eye`]).
    pub eye: Vec3,
    /// Its ground position.
    pub ground: Vec2,
    /// `E'`, `E''`, ... by depth ([`eye_label`]).
    pub label: String,
    /// The mirror path by mirror names (`AB`), with the offset of a
    /// magnifying mirror (`A (t +0.7)`).
    pub path_label: String,
    /// The wedge from the virtual eye through the pass's mirror (moved by
    /// its magnification offset along the normal, where the pass's rays
    /// start); `None` when the projected eye lies over the projected mirror.
    pub wedge: Option<Wedge>,
    /// The parent's eye, world space.
    pub parent_eye: Vec3,
    /// The centroid of the pass's mirror, world space.
    pub mirror_center: Vec3,
    /// The foot of the parent's eye on the mirror's plane (where the line
    /// from the parent's eye to this eye crosses it).
    pub foot: Vec3,
}

impl PassMark {
    /// The number of reflections.
    pub fn depth(&self) -> usize {
        self.mirror_path.len()
    }
}

/// A candidate pass the planner pruned, drawn faintly where it faces its eye.
#[derive(Debug, Clone, PartialEq)]
pub struct PrunedMark {
    /// The pass it would have been a child of.
    pub parent: usize,
    /// The mirror it would have reflected in.
    pub mirror: usize,
    /// Its virtual eye, world space.
    pub eye: Vec3,
}

/// The scene mirrored through one first-level mirror ([`Mode::Scene`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MirroredScene {
    /// The mirror.
    pub mirror: usize,
    /// The objects, mirrored.
    pub objects: Vec<ObjectMark>,
    /// The other mirrors' outlines, mirrored.
    pub mirrors: Vec<Vec<Vec2>>,
    /// The eye's wedge through the mirror: the part of the mirrored scene it sees.
    pub window: Option<Wedge>,
}

/// Everything a diagram draws, in ground coordinates (world units, see
/// [`ViewAxis`]), plus the page transform: build it, check it, draw it.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagram {
    /// The options it was built with.
    pub options: DiagramOptions,
    /// The scene's source name (file), for the legend.
    pub source: String,
    /// The ground rectangle shown.
    pub view: ViewRect,
    /// Ground to pixels.
    pub page: PageTransform,
    /// The camera's eye.
    pub eye: EyeMark,
    /// Every mirror of the scene.
    pub mirrors: Vec<MirrorMark>,
    /// Every object of the scene.
    pub objects: Vec<ObjectMark>,
    /// The passes drawn: every pass but pass 0 up to the depth limit in
    /// [`Mode::Plan`], the first-level passes in the other modes, in plan order.
    pub passes: Vec<PassMark>,
    /// Reflection passes in the plan.
    pub plan_passes: usize,
    /// Pruned candidates whose mirror faces their eye (drawn faintly, [`Mode::Plan`] only).
    pub pruned_facing: Vec<PrunedMark>,
    /// Pruned candidates whose mirror faces away from their eye (counted, not drawn).
    pub pruned_back_facing: usize,
    /// The plan's pruning counts.
    pub pruned: Pruned,
    /// Sample rays.
    pub rays: Vec<SampleRay>,
    /// Unfolded sample rays ([`SampleRay::unfolded`]), same order; drawn in
    /// [`Mode::Viewpoint`] and [`Mode::Scene`].
    pub unfolded: Vec<Vec<Vec3>>,
    /// The mirrored scenes ([`Mode::Scene`] only).
    pub mirrored: Vec<MirroredScene>,
    /// Every sphere mirror, with the reflections of the objects in it.
    pub sphere_mirrors: Vec<SphereMirrorMark>,
    /// Every water surface.
    pub water: Vec<WaterMark>,
}

impl Diagram {
    /// Lays out the diagram of `scene` and its `plan`.
    ///
    /// # Errors
    ///
    /// [`DiagramOptions::validate`]'s errors, and
    /// [`DiagramError::PlanMismatch`] when the plan names a mirror the scene
    /// does not have.
    pub fn build(
        scene: &Scene,
        plan: &Plan,
        options: &DiagramOptions,
    ) -> Result<Diagram, DiagramError> {
        options.validate()?;
        for pass in plan.passes() {
            if let Some(&mirror) = pass.mirror_path.iter().find(|&&m| m >= scene.mirrors.len()) {
                return Err(DiagramError::PlanMismatch {
                    pass: pass.id,
                    mirror,
                    mirrors: scene.mirrors.len(),
                });
            }
        }
        let axis = options.axis;
        let mirrors: Vec<MirrorMark> = scene
            .mirrors
            .iter()
            .enumerate()
            .map(|(index, m)| mirror_mark(index, m, axis))
            .collect();
        let objects: Vec<ObjectMark> = scene
            .objects
            .iter()
            .enumerate()
            .map(|(index, o)| ObjectMark {
                index,
                footprint: Footprint::of_shape(&o.shape, axis, |p| p),
                color: o.color,
            })
            .collect();

        let max_depth = match options.mode {
            Mode::Plan => options.depth.unwrap_or(usize::MAX),
            Mode::Viewpoint | Mode::Scene => options.depth.unwrap_or(1).min(1),
        };
        let all = plan.passes();
        let passes: Vec<PassMark> = all
            .iter()
            .filter(|p| p.depth() >= 1 && p.depth() <= max_depth)
            .filter_map(|p| pass_mark(scene, all, p, axis))
            .collect();

        let (pruned_facing, pruned_back_facing) = pruned_candidates(scene, all, max_depth);
        let sphere_mirrors = sphere_mirror_marks(scene, axis);
        let water = water_marks(scene, axis);

        let mirrored: Vec<MirroredScene> = if options.mode == Mode::Scene {
            passes
                .iter()
                .filter_map(|p| mirrored_scene(scene, p, axis))
                .collect()
        } else {
            Vec::new()
        };

        // The scene's extent sets the eye's reach; the view adds what is drawn.
        let eye_pos = scene.camera.eye;
        let mut scene_points: Vec<Vec2> =
            vec![axis.ground(eye_pos), axis.ground(scene.camera.target)];
        scene_points.extend(mirrors.iter().flat_map(|m| m.outline.iter().copied()));
        scene_points.extend(objects.iter().flat_map(|o| o.footprint.extent_points()));
        scene_points.extend(sphere_mirrors.iter().flat_map(|s| s.extent_points(axis)));
        scene_points.extend(water.iter().flat_map(|w| w.outline.iter().copied()));
        let scene_rect = fit_points(scene_points.iter().copied(), 0.0, 0.5).unwrap_or(ViewRect {
            min: Vec2::splat(-1.0),
            max: Vec2::splat(1.0),
        });
        let reach = scene.camera.far.min(scene_rect.size().length());
        let eye = eye_mark(scene, axis, reach);

        let view = match options.view {
            Some(v) => v,
            None => {
                let mut pts = scene_points;
                pts.extend(passes.iter().map(|p| p.ground));
                for m in &mirrored {
                    pts.extend(m.objects.iter().flat_map(|o| o.footprint.extent_points()));
                    pts.extend(m.mirrors.iter().flatten().copied());
                }
                fit_points(pts, 0.06, 0.25).unwrap_or(scene_rect)
            }
        };
        let (w, h) = (options.size.0 as f32, options.size.1 as f32);
        let area_origin = Vec2::splat(MARGIN_PX);
        let area_size = Vec2::new(
            w - legend_width(options.size.0) - 2.0 * MARGIN_PX,
            h - 2.0 * MARGIN_PX,
        )
        .max(Vec2::ONE);
        let page = PageTransform::fit(&view, area_origin, area_size);

        // Rays that escape are drawn past the page's far corner.
        let page_diag = (area_size / page.scale).length() + (eye.ground - view.center()).length();
        let bounces = (scene.max_bounces as usize).min(options.depth.unwrap_or(usize::MAX));
        let rays = trace_samples(scene, options.rays, bounces, page_diag);
        let unfolded = rays.iter().map(|r| r.unfolded(scene)).collect();

        Ok(Diagram {
            options: *options,
            source: scene.source.clone(),
            view,
            page,
            eye,
            mirrors,
            objects,
            passes,
            plan_passes: all.len().saturating_sub(1),
            pruned_facing,
            pruned_back_facing,
            pruned: plan.pruned(),
            rays,
            unfolded,
            mirrored,
            sphere_mirrors,
            water,
        })
    }

    /// The view axis.
    pub fn axis(&self) -> ViewAxis {
        self.options.axis
    }
}

/// The margin around the drawing area, in pixels.
pub(crate) const MARGIN_PX: f32 = 16.0;

fn mirror_mark(index: usize, mirror: &Mirror, axis: ViewAxis) -> MirrorMark {
    let normal = mirror.normal;
    let projected: Vec<Vec2> = mirror.vertices.iter().map(|v| axis.ground(*v)).collect();
    let outline = hull_of(projected.clone());
    let extent = farthest_pair(&projected)
        .map(|[a, b]| a.distance(b))
        .unwrap_or(0.0);
    let edge_on = outline.len() < 3 || twice_area(&outline).abs() <= 1e-3 * extent * extent;
    MirrorMark {
        index,
        label: mirror_label(index),
        segment: if edge_on {
            farthest_pair(&projected)
        } else {
            None
        },
        outline,
        center: axis.ground(mirror.centroid()),
        normal: Vec2::new(normal.dot(axis.right()), normal.dot(axis.up())),
        facing_viewer: normal.dot(axis.toward_viewer()),
        reflectance: mirror.reflectance,
    }
}

fn eye_mark(scene: &Scene, axis: ViewAxis, reach: f32) -> EyeMark {
    let cam = &scene.camera;
    let basis = cam.basis();
    let ty = (cam.fov_y() * 0.5).tan();
    let tx = ty * cam.aspect();
    let ground = axis.ground(cam.eye);
    // The four corner rays of the view frustum, `reach` long, projected.
    let corners: Vec<Vec2> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(sx, sy)| {
            let d = (basis.forward + basis.right * (sx * tx) + basis.up * (sy * ty)).normalize();
            axis.ground(cam.eye + d * reach)
        })
        .collect();
    let wedge = Wedge::through(ground, &corners);
    let f = Vec2::new(
        basis.forward.dot(axis.right()),
        basis.forward.dot(axis.up()),
    );
    EyeMark {
        position: cam.eye,
        ground,
        forward: f.normalize_or_zero(),
        wedge,
        reach,
    }
}

fn pass_mark(scene: &Scene, all: &[Pass], pass: &Pass, axis: ViewAxis) -> Option<PassMark> {
    let mirror_index = pass.mirror()?;
    let parent = pass.parent?;
    let mirror = &scene.mirrors[mirror_index];
    let parent_eye = all.get(parent)?.eye;
    let ground = axis.ground(pass.eye);
    let plane = mirror.plane();
    // A magnifying mirror's pass sees from its shifted eye through the
    // mirror moved by its offset along the normal (the core's `magnify`).
    let projected: Vec<Vec2> = mirror
        .vertices
        .iter()
        .map(|v| match plane {
            Some(p) => axis.ground(magnified_window_point(*v, &p, pass.magnify)),
            None => axis.ground(*v),
        })
        .collect();
    let foot = plane.map_or(mirror.centroid(), |p| p.project_point(parent_eye));
    let path_label = if pass.magnify == 0.0 {
        path_label(&pass.mirror_path)
    } else {
        format!("{} (t {:+})", path_label(&pass.mirror_path), pass.magnify)
    };
    Some(PassMark {
        pass: pass.id,
        parent,
        mirror_path: pass.mirror_path.clone(),
        eye: pass.eye,
        ground,
        label: eye_label(pass.depth()),
        path_label,
        wedge: Wedge::through(ground, &projected),
        parent_eye,
        mirror_center: mirror.centroid(),
        foot,
    })
}

/// The candidates the planner pruned below passes up to `max_depth - 1`
/// deep: (those facing their eye, how many face away).
fn pruned_candidates(scene: &Scene, all: &[Pass], max_depth: usize) -> (Vec<PrunedMark>, usize) {
    let bounces = (scene.max_bounces as usize).min(max_depth);
    let planes: Vec<_> = scene.mirrors.iter().map(Mirror::plane).collect();
    let mut facing = Vec::new();
    let mut back = 0;
    for pass in all.iter().filter(|p| p.depth() < bounces) {
        let children: Vec<usize> = pass
            .children
            .iter()
            .filter_map(|&c| all.get(c)?.mirror())
            .collect();
        for (m, plane) in planes.iter().enumerate() {
            if pass.mirror() == Some(m) || children.contains(&m) {
                continue;
            }
            let Some(plane) = plane else { continue };
            if plane.signed_distance(pass.eye) > 0.0 {
                facing.push(PrunedMark {
                    parent: pass.id,
                    mirror: m,
                    eye: magnified_reflected_eye(pass.eye, plane, scene.mirrors[m].magnify),
                });
            } else {
                back += 1;
            }
        }
    }
    (facing, back)
}

fn mirrored_scene(scene: &Scene, pass: &PassMark, axis: ViewAxis) -> Option<MirroredScene> {
    let mirror = *pass.mirror_path.first()?;
    let plane = scene.mirrors.get(mirror)?.plane()?;
    // The point map of the pass: the reflection, moved along the normal by
    // a magnifying mirror's offset (the reflection in the half-offset plane).
    let plane = magnification_plane(&plane, scene.mirrors[mirror].magnify);
    let map = |p: Vec3| reflect_point(&plane, p);
    let objects = scene
        .objects
        .iter()
        .enumerate()
        .map(|(index, o)| ObjectMark {
            index,
            footprint: Footprint::of_shape(&o.shape, axis, map),
            color: o.color,
        })
        .collect();
    let mirrors = scene
        .mirrors
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != mirror)
        .map(|(_, m)| hull_of(m.vertices.iter().map(|v| axis.ground(map(*v))).collect()))
        .collect();
    let projected: Vec<Vec2> = scene.mirrors[mirror]
        .vertices
        .iter()
        .map(|v| axis.ground(*v))
        .collect();
    Some(MirroredScene {
        mirror,
        objects,
        mirrors,
        window: Wedge::through(axis.ground(scene.camera.eye), &projected),
    })
}
