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
//! portal pass    path [.., A] through portal A to B = A.to: virtual eye = Pass::eye
//!                (X_AB of the parent's, behind B); wedge = through the projected vertices
//!                of the exit B; parent line = parent's eye -> centre of A, the jump to the
//!                centre of B, -> eye (c_B lies on the segment: X_AB(e) - c_B = R (e - c_A))
//! mirror planes  the scene's SceneMirror::plane (the planner's plane of the same polygon)
//! pruned         for each drawn pass of depth < max_bounces and each mirror m that is not
//!                its last and not one of its children: the candidate the planner pruned;
//!                its eye = reflect_point(plane of m, pass eye); back-facing when the pass
//!                eye is not on the front side of m; likewise each portal A that is not the
//!                pass's exit and not one of its children, its eye X_AB(pass eye)
//! mirrored scene (Mode::Scene) every object, every other mirror and every portal mapped
//!                by reflect_point through each first-level mirror's plane; through a
//!                first-level portal A (exit B): mapped by X_BA, every portal but B (which
//!                X_BA lays onto A)
//! ```

use speculum::plan::{Pass, Plan, Pruned, Surface};
use speculum::{
    Plane, magnification_plane, magnified_reflected_eye, magnified_window_point, reflect_point,
};
use speculum_scene::glam::{Mat4, Vec2, Vec3};
use speculum_scene::{Scene, SceneMirror};

use crate::curved::{SphereMirrorMark, WaterMark, sphere_mirror_marks, water_marks};
use crate::footprint::{Footprint, farthest_pair, hull_of, twice_area};
use crate::label::{eye_label, mirror_label, surface_path_label};
use crate::portal::{PortalMark, passage, portal_marks, seen_through};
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
    /// The GGX roughness (0 for a perfect mirror; a rough one is drawn with
    /// a zigzag along its outline and its roughness beside its name).
    pub roughness: f32,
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
    /// The surfaces from the camera outwards (the plan's [`Pass::path`]):
    /// mirrors and portals.
    pub path: Vec<Surface>,
    /// The mirror indices of [`path`](Self::path), in order (the plan's
    /// [`Pass::mirror_path`]): the whole path when it holds no portal.
    pub mirror_path: Vec<usize>,
    /// The virtual eye, world space (the plan's [`Pass::eye`]).
    pub eye: Vec3,
    /// Its ground position.
    pub ground: Vec2,
    /// `E'`, `E''`, ... by depth, every surface counted ([`eye_label`]).
    pub label: String,
    /// The path by names ([`surface_path_label`]: `AB`, `A[blue]`), with
    /// the offset of a magnifying mirror (`A (t +0.7)`).
    pub path_label: String,
    /// The wedge from the virtual eye through the pass's last mirror (moved
    /// by its magnification offset along the normal, where the pass's rays
    /// start), or through the exit of its last portal; `None` when the
    /// projected eye lies over the projected window.
    pub wedge: Option<Wedge>,
    /// The parent's eye, world space.
    pub parent_eye: Vec3,
    /// The centroid of the pass's last mirror, or the centre of the portal
    /// it enters last, world space.
    pub surface_center: Vec3,
    /// For a pass whose last step is a portal: the centre of its exit,
    /// where the parent line goes on towards the virtual eye after the jump.
    pub exit_center: Option<Vec3>,
    /// For a pass whose last step is a mirror: the foot of the parent's
    /// eye on the mirror's plane (where the line from the parent's eye to
    /// this eye crosses it); `None` after a portal.
    pub foot: Option<Vec3>,
}

impl PassMark {
    /// The number of surfaces on the path: reflections and passages.
    pub fn depth(&self) -> usize {
        self.path.len()
    }

    /// The last surface of the path.
    pub fn surface(&self) -> Option<Surface> {
        self.path.last().copied()
    }

    /// Whether the last step of the path is a portal (the eye lies behind
    /// the exit, the wedge goes through the exit).
    pub fn through_portal(&self) -> bool {
        matches!(self.surface(), Some(Surface::Portal(_)))
    }
}

/// A candidate pass the planner pruned, drawn faintly where it faces its eye.
#[derive(Debug, Clone, PartialEq)]
pub struct PrunedMark {
    /// The pass it would have been a child of.
    pub parent: usize,
    /// The mirror it would have reflected in, or the portal it would have entered.
    pub surface: Surface,
    /// Its virtual eye, world space.
    pub eye: Vec3,
}

/// The scene as seen through one first-level mirror or portal
/// ([`Mode::Scene`]): mirrored in the mirror, or moved by `X_BA` for a
/// portal A with exit B.
#[derive(Debug, Clone, PartialEq)]
pub struct MirroredScene {
    /// The mirror or (entry) portal.
    pub surface: Surface,
    /// The objects, mapped.
    pub objects: Vec<ObjectMark>,
    /// The mirrors' outlines, mapped (every mirror but the one reflected in).
    pub mirrors: Vec<Vec<Vec2>>,
    /// The portals' outlines, mapped (every portal but a passage's exit,
    /// which lands on the entry).
    pub portals: Vec<Vec<Vec2>>,
    /// The eye's wedge through the mirror or the entry portal: the part of
    /// the mapped scene it sees.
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
    /// Every portal of the scene.
    pub portals: Vec<PortalMark>,
    /// Every object of the scene.
    pub objects: Vec<ObjectMark>,
    /// The passes drawn: every pass but pass 0 up to the depth limit in
    /// [`Mode::Plan`], the first-level passes in the other modes, in plan order.
    pub passes: Vec<PassMark>,
    /// Passes in the plan besides the camera's (reflections and passages).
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
    /// [`DiagramError::PlanMismatch`] when the plan names a mirror or a
    /// portal the scene does not have.
    pub fn build(
        scene: &Scene,
        plan: &Plan,
        options: &DiagramOptions,
    ) -> Result<Diagram, DiagramError> {
        options.validate()?;
        for pass in plan.passes() {
            let missing = pass.path.iter().find(|s| match **s {
                Surface::Mirror(m) => m >= scene.mirrors.len(),
                Surface::Portal(p) => p >= scene.portals.len(),
            });
            if let Some(&surface) = missing {
                return Err(DiagramError::PlanMismatch {
                    pass: pass.id,
                    surface,
                    available: match surface {
                        Surface::Mirror(_) => scene.mirrors.len(),
                        Surface::Portal(_) => scene.portals.len(),
                    },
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
        let portals = portal_marks(&scene.portals, axis);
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
        scene_points.extend(portals.iter().flat_map(|p| p.outline.iter().copied()));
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
                    pts.extend(m.portals.iter().flatten().copied());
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
            portals,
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

fn mirror_mark(index: usize, mirror: &SceneMirror, axis: ViewAxis) -> MirrorMark {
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
        roughness: mirror.roughness,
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
    let parent = pass.parent?;
    let parent_eye = all.get(parent)?.eye;
    let ground = axis.ground(pass.eye);
    // The window the pass looks through (where its rays start), the centre
    // of the surface entered, the exit's centre and the foot on a mirror.
    let (window, entry_center, exit_center, foot): (Vec<Vec3>, Vec3, Option<Vec3>, Option<Vec3>) =
        match pass.surface()? {
            Surface::Mirror(m) => {
                let mirror = scene.mirrors.get(m)?;
                let plane = mirror.plane();
                // A magnifying mirror's pass sees from its shifted eye through
                // the mirror moved by its offset along the normal (the core's
                // `magnify`).
                let window = mirror
                    .vertices
                    .iter()
                    .map(|v| match plane {
                        Some(p) => magnified_window_point(*v, &p, pass.magnify),
                        None => *v,
                    })
                    .collect();
                let foot = plane.map_or(mirror.centroid(), |p| p.project_point(parent_eye));
                (window, mirror.centroid(), None, Some(foot))
            }
            Surface::Portal(a) => {
                let entry = scene.portals.get(a)?;
                let exit = scene.portals.get(entry.to)?;
                (
                    exit.vertices.to_vec(),
                    entry.rectangle.center,
                    Some(exit.rectangle.center),
                    None,
                )
            }
        };
    let projected: Vec<Vec2> = window.iter().map(|v| axis.ground(*v)).collect();
    let names = surface_path_label(&pass.path, &scene.portals);
    let path_label = if pass.magnify == 0.0 {
        names
    } else {
        format!("{names} (t {:+})", pass.magnify)
    };
    Some(PassMark {
        pass: pass.id,
        parent,
        path: pass.path.clone(),
        mirror_path: pass.mirror_path.clone(),
        eye: pass.eye,
        ground,
        label: eye_label(pass.depth()),
        path_label,
        wedge: Wedge::through(ground, &projected),
        parent_eye,
        surface_center: entry_center,
        exit_center,
        foot,
    })
}

/// The candidates the planner pruned below passes up to `max_depth - 1`
/// deep: (those facing their eye, how many face away). The planner tries,
/// below each pass, every mirror but the pass's last one and every portal
/// but the pass's exit.
fn pruned_candidates(scene: &Scene, all: &[Pass], max_depth: usize) -> (Vec<PrunedMark>, usize) {
    let bounces = (scene.max_bounces as usize).min(max_depth);
    let planes: Vec<_> = scene.mirrors.iter().map(SceneMirror::plane).collect();
    let mut facing = Vec::new();
    let mut back = 0;
    for pass in all.iter().filter(|p| p.depth() < bounces) {
        let children: Vec<Surface> = pass
            .children
            .iter()
            .filter_map(|&c| all.get(c)?.surface())
            .collect();
        for (m, plane) in planes.iter().enumerate() {
            let surface = Surface::Mirror(m);
            if pass.surface() == Some(surface) || children.contains(&surface) {
                continue;
            }
            let Some(plane) = plane else { continue };
            if plane.signed_distance(pass.eye) > 0.0 {
                facing.push(PrunedMark {
                    parent: pass.id,
                    surface,
                    eye: magnified_reflected_eye(pass.eye, plane, scene.mirrors[m].magnify),
                });
            } else {
                back += 1;
            }
        }
        let exit = pass
            .portal()
            .and_then(|a| scene.portals.get(a))
            .map(|a| a.to);
        for (a, portal) in scene.portals.iter().enumerate() {
            let surface = Surface::Portal(a);
            if exit == Some(a) || children.contains(&surface) {
                continue;
            }
            let Some(motion) = passage(&scene.portals, a) else {
                continue;
            };
            if portal.plane().signed_distance(pass.eye) > 0.0 {
                facing.push(PrunedMark {
                    parent: pass.id,
                    surface,
                    eye: motion.transform_point3(pass.eye),
                });
            } else {
                back += 1;
            }
        }
    }
    (facing, back)
}

/// How a pass's scene is mapped for the eye that looks through its first surface.
enum PointMap {
    /// Reflected in a plane.
    Reflect(Plane),
    /// Moved rigidly (a portal's `X_BA`).
    Move(Mat4),
}

impl PointMap {
    fn apply(&self, p: Vec3) -> Vec3 {
        match self {
            PointMap::Reflect(plane) => reflect_point(plane, p),
            PointMap::Move(m) => m.transform_point3(p),
        }
    }
}

/// The scene as the eye sees it through the first surface of `pass`: the
/// point map (the reflection, or `X_BA`), the mirror left out, the exit
/// portal left out, and the window polygon.
fn mirrored_scene(scene: &Scene, pass: &PassMark, axis: ViewAxis) -> Option<MirroredScene> {
    let surface = *pass.path.first()?;
    let (map, skip_mirror, skip_portal, window) = match surface {
        Surface::Mirror(mirror) => {
            let m = scene.mirrors.get(mirror)?;
            // The reflection, moved along the normal by a magnifying
            // mirror's offset (the reflection in the half-offset plane).
            let plane = magnification_plane(&m.plane()?, m.magnify);
            (
                PointMap::Reflect(plane),
                Some(mirror),
                None,
                m.vertices.to_vec(),
            )
        }
        Surface::Portal(entry) => {
            let motion = seen_through(&scene.portals, entry)?;
            let a = &scene.portals[entry];
            (
                PointMap::Move(motion),
                None,
                Some(a.to),
                a.vertices.to_vec(),
            )
        }
    };
    let map = |p: Vec3| map.apply(p);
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
        .filter(|(i, _)| Some(*i) != skip_mirror)
        .map(|(_, m)| hull_of(m.vertices.iter().map(|v| axis.ground(map(*v))).collect()))
        .collect();
    let portals = scene
        .portals
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != skip_portal)
        .map(|(_, p)| hull_of(p.vertices.iter().map(|v| axis.ground(map(*v))).collect()))
        .collect();
    let projected: Vec<Vec2> = window.iter().map(|v| axis.ground(*v)).collect();
    Some(MirroredScene {
        surface,
        objects,
        mirrors,
        portals,
        window: Wedge::through(axis.ground(scene.camera.eye), &projected),
    })
}
