//! A candidate child of a pass, for every eye at once, or why there is none.
//!
//! ```text
//! per step (a mirror, a portal with its exit), once      the surface, its plane, the weight,
//!                                                        the clip plane, the window, the motion
//! per eye that has a share of the parent, in order        1 facing   2 (the weight)   3 region
//!                                                        4 pixels   5 occlusion   6 scissor
//!                                                        7 view, eye, oblique projection, frustum
//! kept                                                   some eye passes 1 to 7 with at least
//!                                                        min_pixels pixel centres
//! an eye's share                                         Some when it passes 1 to 7, a region
//!                                                        under min_pixels included (which
//!                                                        skips 5: hidden or not, it is small)
//! counted reason                                         occluded when hidden in every eye that
//!                                                        has a share of the parent, else the
//!                                                        furthest stage of the other eyes
//! ```
//!
//! With one eye this is the mono planner's test, step for step: the
//! reason is that eye's first failing test. With two, the pass exists
//! when either eye sees it well enough; the eye that saw it too small
//! keeps its share (its region, scissor and matrices), so a renderer
//! draws that eye's part too. An eye whose region is empty, which sees
//! the surface from behind, or whose region is hidden behind occluders,
//! has no share: it draws nothing of the pass, and none of its
//! descendants (their regions lie inside the pass's).

use alloc::vec::Vec;
use core::array;

use crate::glam::{Mat4, Vec2, Vec3, Vec4};

use super::node::{EyeNode, Node};
use super::occlusion::{Rounding, Viewpoint};
use super::region::{clip_convex, pixel_centers_covered};
use super::share::{EyeView, PassCommon};
use super::surface::{Portal, Surface};
use super::{Budgets, Camera, Mirror, Pruned};
use crate::scissor::screen_polygon_clip_space;
use crate::{
    Plane, PortalFrustum, flips_winding, magnification_plane, magnified_reflected_eye,
    magnified_reflected_view, magnified_window_point, mirror_clip_plane, oblique_near_plane,
    offset_plane, rect_of_points,
};

/// How far a candidate got in one eye, in the order of the tests (see
/// `verdict` for the reason counted).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Stage {
    /// The surface does not face the eye's virtual eye.
    BackFacing,
    /// The weight is below the budget (the same for every eye).
    TooDim,
    /// The region is empty.
    OutsideParent,
    /// The region covers fewer than `min_pixels` pixel centres.
    TooSmall,
    /// The region is hidden behind occluders.
    Occluded,
    /// The region has no pixel rectangle (counted as outside the parent).
    NoScissor,
    /// Seen edge-on: no oblique projection or portal frustum (counted as
    /// back-facing).
    EdgeOn,
}

impl Stage {
    pub(crate) fn count(self, pruned: &mut Pruned) {
        match self {
            Stage::BackFacing | Stage::EdgeOn => pruned.back_facing += 1,
            Stage::TooDim => pruned.too_dim += 1,
            Stage::OutsideParent | Stage::NoScissor => pruned.outside_parent += 1,
            Stage::TooSmall => pruned.too_small += 1,
            Stage::Occluded => pruned.occluded += 1,
        }
    }
}

/// A candidate step from a pass: a mirror, or a portal with its exit.
#[derive(Clone, Copy)]
pub(crate) enum Step<'a> {
    Mirror(usize, &'a Mirror),
    Portal(usize, &'a Portal, &'a Portal),
}

impl Step<'_> {
    pub(crate) fn surface(self) -> Surface {
        match self {
            Step::Mirror(i, _) => Surface::Mirror(i),
            Step::Portal(i, _, _) => Surface::Portal(i),
        }
    }

    /// The polygon the parent draws, and its plane.
    fn entry(&self) -> (&[Vec3], Plane) {
        match self {
            Step::Mirror(_, mirror) => (mirror.vertices(), *mirror.plane()),
            Step::Portal(_, portal, _) => (portal.vertices(), portal.plane()),
        }
    }

    fn factor(self) -> Vec3 {
        match self {
            Step::Mirror(_, mirror) => mirror.reflectance(),
            Step::Portal(_, portal, _) => portal.transmittance(),
        }
    }
}

/// One eye's camera, as every pass of that eye uses it.
pub(crate) struct EyeSetup<'a> {
    pub(crate) camera: &'a Camera,
    /// The rounding bound of its projections, when there are occluders.
    pub(crate) rounding: Option<Rounding>,
    /// The planes the camera's children inherit: its view volume without
    /// the far plane.
    pub(crate) sides: PortalFrustum,
}

/// One eye's parent pass, as its children are tested: its
/// view-projection, its clip plane in clip space, the planes its children
/// inherit and its occlusion viewpoint.
pub(crate) struct Frame<'a> {
    pub(crate) view_proj: Mat4,
    /// `Some(None)` without a clip plane; `None` when the plane has no
    /// finite clip-space form (no child is on screen then).
    pub(crate) clip: Option<Option<Vec4>>,
    pub(crate) inherit: &'a PortalFrustum,
    pub(crate) viewpoint: Option<Viewpoint<'a>>,
}

/// What a step does to a pass, the same for every eye.
struct Through {
    clip: Plane,
    magnify: f32,
    window: Vec<Vec3>,
    motion: Motion,
    /// The largest coordinate of the surface, the window and the two
    /// planes: the eye-free part of the child's scale.
    scale: f32,
}

enum Motion {
    /// A magnifying mirror (offset t) maps x to M x = R x + t n, the
    /// reflection in the plane moved by t / 2 (`half`).
    Mirror { plane: Plane, t: f32, half: Plane },
    /// A portal: the rigid motion from the entry to the exit, and back.
    Portal { motion: Mat4, back: Mat4 },
}

impl Through {
    // The pass clips at the plane moved by t, and its rays start on the
    // polygon moved by t n (module `magnify`); for t = 0 each of these is
    // the plain reflection's, exactly. A portal's pass clips at the exit,
    // where its rays start.
    fn new(step: Step, vertices: &[Vec3], plane: Plane) -> Through {
        let (clip, magnify, window, motion) = match step {
            Step::Mirror(_, mirror) => {
                let t = mirror.magnify();
                let window = vertices
                    .iter()
                    .map(|&w| magnified_window_point(w, &plane, t))
                    .collect();
                let half = magnification_plane(&plane, t);
                (
                    offset_plane(&plane, t),
                    t,
                    window,
                    Motion::Mirror { plane, t, half },
                )
            }
            Step::Portal(_, entry, exit) => {
                let motion = Motion::Portal {
                    motion: entry.transform_to(exit),
                    back: exit.transform_to(entry),
                };
                (exit.plane(), 0.0, exit.vertices().to_vec(), motion)
            }
        };
        let scale = vertices
            .iter()
            .chain(&window)
            .fold(plane.d.abs().max(clip.d.abs()), |s, v| {
                s.max(v.abs().max_element())
            });
        Through {
            clip,
            magnify,
            window,
            motion,
            scale,
        }
    }

    /// The virtual eye, the view and the frustum the parent's planes make
    /// in the child (before the portal through the window).
    fn apply(&self, eye: Vec3, view: Mat4, inherit: &PortalFrustum) -> (Vec3, Mat4, PortalFrustum) {
        match self.motion {
            Motion::Mirror { plane, t, half } => (
                magnified_reflected_eye(eye, &plane, t),
                magnified_reflected_view(view, &plane, t),
                inherit.reflected(&half),
            ),
            Motion::Portal { motion, back } => (
                motion.transform_point3(eye),
                view * back,
                inherit.moved(motion),
            ),
        }
    }
}

/// One eye's region of a candidate.
struct Look {
    region: Vec<Vec2>,
    pixels: u64,
    /// At least `min_pixels` pixel centres (and not hidden).
    large: bool,
    /// The rounding bound of `region` (computed for large regions when
    /// there are occluders).
    region_error: Option<f32>,
}

/// The child of `parent` (at `parent_index` in the emitted list) through
/// `step`, for every eye, with its value; or the stage that pruned it.
pub(crate) fn child<const N: usize>(
    eyes: &[EyeSetup; N],
    frames: &[Option<Frame>; N],
    parent: &Node<N>,
    parent_index: usize,
    step: Step,
    budgets: &Budgets,
) -> Result<(f32, Node<N>), Stage> {
    let (vertices, plane) = step.entry();
    let facing: [bool; N] = array::from_fn(|i| {
        parent.eyes[i].as_ref().is_some_and(|e| {
            let eye = e.share.eye;
            plane.signed_distance(eye) > 1e-6 * (1.0 + eye.length())
        })
    });
    if !facing.contains(&true) {
        return Err(Stage::BackFacing);
    }
    let weight = parent.common.weight * step.factor();
    if !(weight.max_element() >= budgets.min_weight) {
        return Err(Stage::TooDim);
    }
    let clip_plane = parent.common.clip_plane;
    // Each eye's stage, for the eyes that have a share of the parent.
    let mut stages: [Option<Stage>; N] =
        array::from_fn(|i| parent.eyes[i].as_ref().map(|_| Stage::BackFacing));
    let mut looks: [Option<Look>; N] = array::from_fn(|i| {
        let p = parent.eyes[i].as_ref().filter(|_| facing[i])?;
        let frame = frames[i].as_ref()?;
        let look = look(&eyes[i], frame, p, clip_plane, vertices, &plane, budgets);
        stages[i] = Some(
            look.as_ref()
                .map_or_else(|&stage| stage, |_| Stage::TooSmall),
        );
        look.ok()
    });
    if !looks.iter().flatten().any(|l| l.large) {
        return Err(verdict(&stages));
    }
    let through = Through::new(step, vertices, plane);
    let mut large = false;
    let children: [Option<EyeNode>; N] = array::from_fn(|i| {
        let look = looks[i].take()?;
        let (p, frame) = (parent.eyes[i].as_ref()?, frames[i].as_ref()?);
        let is_large = look.large;
        let child = eye_child(&eyes[i], frame, p, clip_plane, look, &through, vertices);
        large |= is_large && child.is_ok();
        if let Err(stage) = child {
            stages[i] = Some(stage);
        }
        child.ok()
    });
    if !large {
        return Err(verdict(&stages));
    }
    let pixels: u64 = children.iter().flatten().map(|e| e.share.pixels).sum();
    let mut path = parent.common.path.clone();
    path.push(step.surface());
    let mut mirror_path = parent.common.mirror_path.clone();
    if let Step::Mirror(mi, _) = step {
        mirror_path.push(mi);
    }
    let depth = path.len();
    let value = weight.max_element() * pixels as f32;
    Ok((
        value,
        Node {
            common: PassCommon {
                id: 0,
                parent: None,
                children: Vec::new(),
                flips_winding: flips_winding(mirror_path.len()),
                path,
                mirror_path,
                clip_plane: Some(through.clip),
                magnify: through.magnify,
                stencil_ref: depth as u32,
                weight,
                occluded_mirrors: Vec::new(),
                occluded_portals: Vec::new(),
            },
            eyes: children,
            parent: Some(parent_index),
            window: through.window,
        },
    ))
}

/// The reason a candidate no eye keeps is pruned for, from each eye's
/// stage (`None` for an eye without a share of the parent): occluded when
/// it is hidden in every eye, else the furthest stage of the eyes in
/// which it is not hidden (a share that passed every test but was too
/// small counts as too small).
fn verdict(stages: &[Option<Stage>]) -> Stage {
    let mut shown = stages.iter().flatten().filter(|&&s| s != Stage::Occluded);
    let first = shown.next();
    first.map_or(Stage::Occluded, |&s| shown.fold(s, |a, &b| a.max(b)))
}

/// One eye's region of the surface `vertices` (in `plane`) as drawn in
/// its parent pass `p` (clip plane `clip_plane`): clipped to the front of
/// the parent's clip plane, projected with the parent's camera, inside
/// its region; whether it is large enough, and then whether it is hidden.
fn look(
    setup: &EyeSetup,
    frame: &Frame,
    p: &EyeNode,
    clip_plane: Option<Plane>,
    vertices: &[Vec3],
    plane: &Plane,
    budgets: &Budgets,
) -> Result<Look, Stage> {
    let viewport = setup.camera.viewport;
    let clip = frame.clip.ok_or(Stage::OutsideParent)?;
    let screen = screen_polygon_clip_space(vertices, frame.view_proj, viewport, clip)
        .ok_or(Stage::OutsideParent)?;
    let region = clip_convex(screen.points(), &p.share.region);
    if region.is_empty() {
        return Err(Stage::OutsideParent);
    }
    let pixels = pixel_centers_covered(&region, u64::MAX);
    if pixels < budgets.min_pixels {
        return Ok(Look {
            region,
            pixels,
            large: false,
            region_error: None,
        });
    }
    let region_error = window_error(setup, frame, p, clip_plane, vertices);
    if frame
        .viewpoint
        .as_ref()
        .is_some_and(|v| v.hides(&region, region_error, vertices, plane))
    {
        return Err(Stage::Occluded);
    }
    Ok(Look {
        region,
        pixels,
        large: true,
        region_error: Some(region_error),
    })
}

/// The rounding bound of a child's region in one eye (0 without occluders).
fn window_error(
    setup: &EyeSetup,
    frame: &Frame,
    p: &EyeNode,
    clip_plane: Option<Plane>,
    vertices: &[Vec3],
) -> f32 {
    setup.rounding.map_or(0.0, |r| {
        r.window_error(
            frame.view_proj,
            clip_plane,
            p.scale,
            p.region_error,
            vertices,
        )
    })
}

/// One eye's share of the child through `through`, given its `look`;
/// with the oblique projection and the portal frustum, which exist unless
/// the virtual eye is numerically in the clip plane (seen edge-on).
fn eye_child(
    setup: &EyeSetup,
    frame: &Frame,
    p: &EyeNode,
    clip_plane: Option<Plane>,
    look: Look,
    through: &Through,
    vertices: &[Vec3],
) -> Result<EyeNode, Stage> {
    let camera = setup.camera;
    let scissor = rect_of_points(&look.region, camera.viewport).ok_or(Stage::NoScissor)?;
    let (eye, view, moved) = through.apply(p.share.eye, p.share.view, frame.inherit);
    let projection = mirror_clip_plane(view, &through.clip)
        .and_then(|c| {
            oblique_near_plane(camera.reflection_projection(), c, camera.depth_range).ok()
        })
        .ok_or(Stage::EdgeOn)?;
    let portal = PortalFrustum::new(eye, &through.window).ok_or(Stage::EdgeOn)?;
    let frustum = portal.intersect(&moved);
    let region_error = look
        .region_error
        .unwrap_or_else(|| window_error(setup, frame, p, clip_plane, vertices));
    Ok(EyeNode {
        share: EyeView {
            eye,
            view,
            projection,
            region: look.region,
            pixels: look.pixels,
            scissor,
            frustum,
        },
        scale: p.scale.max(eye.abs().max_element()).max(through.scale),
        region_error,
    })
}
