//! Best-first construction of the pass tree.

use alloc::collections::BinaryHeap;
use alloc::vec;
use alloc::vec::Vec;
use core::cmp::Ordering;

use crate::glam::{Vec2, Vec3};

use super::bridge::blockers;
use super::occluder::Occluder;
use super::occlusion::{Rounding, Viewpoint};
use super::region::{clip_convex, pixel_centers_covered};
use super::surface::{Portal, Surface, World, check_portals};
use super::{Budgets, Camera, Mirror, Pass, Plan, PlanError, Pruned};
use crate::scissor::screen_polygon_clipped;
use crate::{
    Plane, PortalFrustum, ScissorRect, flips_winding, magnification_plane, magnified_reflected_eye,
    magnified_reflected_view, magnified_window_point, mirror_clip_plane, oblique_near_plane,
    offset_plane, rect_of_points,
};

/// A pass before its final id is known.
struct Node {
    pass: Pass,
    /// Index of the parent in the emitted list.
    parent: Option<usize>,
    /// Planes a child inherits (reflected through its mirror).
    inherit: PortalFrustum,
    /// The largest coordinate of the virtual eyes and mirror planes along
    /// the path (at least 1): how large the rounding of its view can be.
    scale: f32,
    /// A bound on the rounding of `pass.region`, in pixels (computed only
    /// when there are occluders).
    region_error: f32,
    /// The polygon the pass's rays start from: its mirror's, moved by the
    /// magnification offset along the normal, or its exit portal's (empty
    /// for the camera).
    window: Vec<Vec3>,
}

struct Candidate {
    value: f32,
    seq: usize,
    node: Node,
}

impl PartialEq for Candidate {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Candidate {}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        // Larger value first; among equals, the earlier generated first.
        self.value
            .total_cmp(&other.value)
            .then_with(|| other.seq.cmp(&self.seq))
    }
}

/// Plans the reflection passes for `camera` and `mirrors` up to
/// `max_bounces` reflections (see the [module docs](super)), with nothing
/// in the way: [`plan_with_occluders`] with no occluders.
///
/// # Errors
///
/// [`PlanError::StencilBits`] when the plan is deeper than
/// `budgets.stencil_bits` can count, [`PlanError::InvalidBudget`] for a
/// zero pass budget or a non-finite weight budget.
pub fn build(
    camera: &Camera,
    mirrors: &[Mirror],
    max_bounces: usize,
    budgets: &Budgets,
) -> Result<Plan, PlanError> {
    let world = World {
        mirrors,
        ..World::default()
    };
    build_world(camera, &world, max_bounces, budgets)
}

/// [`build`], also pruning the candidates hidden behind `occluders`
/// (counted in [`Pruned::occluded`]): a candidate whose whole window, seen
/// from its parent's eye, is covered at every pixel centre by occluders
/// that lie between that eye and its mirror. It never prunes a pass that
/// shows a pixel, so a renderer draws the same image from either plan (see
/// the [module docs](super#occlusion)).
///
/// ```
/// use speculum::{DepthRange, look_at, perspective, glam::{UVec2, Vec3}};
/// use speculum::plan::{plan_with_occluders, Budgets, Camera, Mirror, Occluder};
///
/// let view = look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y).unwrap();
/// let proj = perspective(1.0, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
/// let camera = Camera::new(view, proj, UVec2::new(64, 64), DepthRange::ZeroToOne).unwrap();
/// // A mirror on the wall z = -3 facing the eye, and a wall at z = 0 in between
/// // that covers everything the camera sees (x in [-10, 10], y in [-10, 10]).
/// let mirror = Mirror::new(vec![Vec3::new(-1.0, 0.0, -3.0), Vec3::new(1.0, 0.0, -3.0),
///                               Vec3::new(1.0, 2.0, -3.0), Vec3::new(-1.0, 2.0, -3.0)],
///                          Vec3::splat(0.9)).unwrap();
/// let wall = Occluder::aabb(Vec3::new(-10.0, -10.0, -0.1), Vec3::new(10.0, 10.0, 0.0)).unwrap();
/// let open = plan_with_occluders(&camera, &[mirror.clone()], &[], 1, &Budgets::default()).unwrap();
/// assert_eq!(open.passes().len(), 2);
/// let walled = plan_with_occluders(&camera, &[mirror], &[wall], 1, &Budgets::default()).unwrap();
/// assert_eq!(walled.passes().len(), 1);
/// assert_eq!(walled.pruned().occluded, 1);
/// ```
///
/// # Errors
///
/// As [`build`].
pub fn plan_with_occluders(
    camera: &Camera,
    mirrors: &[Mirror],
    occluders: &[Occluder],
    max_bounces: usize,
    budgets: &Budgets,
) -> Result<Plan, PlanError> {
    let world = World {
        mirrors,
        portals: &[],
        occluders,
    };
    build_world(camera, &world, max_bounces, budgets)
}

/// Plans the passes for `camera` through the mirrors and portals of
/// `world`, pruning what its occluders hide, up to `max_bounces` surfaces
/// deep (reflections and passages together): one tree, each pass's
/// [`path`](Pass::path) a list of [`Surface`]s (see the
/// [module docs](super)). With no portals it is [`plan_with_occluders`],
/// with no occluders either [`build`].
///
/// ```
/// use speculum::{DepthRange, look_at, glam::{UVec2, Vec2, Vec3}};
/// use speculum::plan::{build_world, Budgets, Camera, Portal, Surface, World};
///
/// let view = look_at(Vec3::new(0.0, 1.0, 2.0), Vec3::new(0.0, 1.0, -3.0), Vec3::Y).unwrap();
/// let camera = Camera::perspective(view, 1.2, 0.1, 100.0, UVec2::new(64, 64),
///                                  DepthRange::ZeroToOne).unwrap();
/// // A pair: on the wall z = -3 facing +z, and on the wall x = 3 facing -x.
/// let portals = [
///     Portal::rectangle(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec3::Y, Vec2::ONE, Vec3::ONE, 1)
///         .unwrap(),
///     Portal::rectangle(Vec3::new(3.0, 1.0, 0.0), Vec3::NEG_X, Vec3::Y, Vec2::ONE, Vec3::ONE, 0)
///         .unwrap(),
/// ];
/// let world = World { portals: &portals, ..World::default() };
/// let plan = build_world(&camera, &world, 2, &Budgets::default()).unwrap();
/// let through = &plan.passes()[1];
/// assert_eq!(through.path, vec![Surface::Portal(0)]);
/// assert!(!through.flips_winding);
/// // The virtual eye is behind the exit, as far as the eye is in front of the entry.
/// assert!((through.eye - Vec3::new(8.0, 1.0, 0.0)).length() < 1e-5);
/// ```
///
/// # Errors
///
/// As [`build`], and [`PlanError::Portal`] when a portal leads nowhere, to
/// itself, or to a portal of another size ([`check_portals`]).
pub fn build_world(
    camera: &Camera,
    world: &World,
    max_bounces: usize,
    budgets: &Budgets,
) -> Result<Plan, PlanError> {
    let World {
        mirrors,
        portals,
        occluders,
    } = *world;
    check_portals(portals).map_err(PlanError::Portal)?;
    if budgets.max_passes == 0 || !budgets.min_weight.is_finite() {
        return Err(PlanError::InvalidBudget);
    }
    let vp = camera.viewport;
    let size = vp.as_vec2();
    let view_proj = camera.projection * camera.view;
    let full = PortalFrustum::from_view_projection(view_proj, camera.depth_range, true);
    let sides = PortalFrustum::from_view_projection(view_proj, camera.depth_range, false);
    let (Some(full), Some(sides)) = (full, sides) else {
        return Err(PlanError::InvalidCamera);
    };
    let root = Node {
        pass: Pass {
            id: 0,
            parent: None,
            children: Vec::new(),
            path: Vec::new(),
            mirror_path: Vec::new(),
            eye: camera.eye(),
            view: camera.view,
            projection: camera.projection,
            clip_plane: None,
            magnify: 0.0,
            flips_winding: false,
            region: vec![
                Vec2::ZERO,
                Vec2::new(size.x, 0.0),
                size,
                Vec2::new(0.0, size.y),
            ],
            pixels: vp.x as u64 * vp.y as u64,
            scissor: ScissorRect::full(vp),
            stencil_ref: 0,
            weight: Vec3::ONE,
            frustum: full,
            occluded_mirrors: Vec::new(),
            occluded_portals: Vec::new(),
        },
        parent: None,
        inherit: sides,
        scale: camera.eye().abs().max_element().max(1.0),
        region_error: 0.0,
        window: Vec::new(),
    };

    let blockers = blockers(occluders);
    let rounding = Rounding::new(camera);
    let mut pruned = Pruned::default();
    let mut heap = BinaryHeap::new();
    let mut seq = 0;
    heap.push(Candidate {
        value: f32::INFINITY,
        seq,
        node: root,
    });
    let mut emitted: Vec<Node> = Vec::new();
    while let Some(Candidate { mut node, .. }) = heap.pop() {
        if emitted.len() >= budgets.max_passes {
            pruned.budget += 1 + heap.len();
            break;
        }
        let index = emitted.len();
        let mut occluded_mirrors = Vec::new();
        let mut occluded_portals = Vec::new();
        if node.pass.depth() < max_bounces {
            let through = node.pass.surface().map(|_| node.window.as_slice());
            let viewpoint = Viewpoint::new(
                camera, &node.pass, through, node.scale, occluders, &blockers,
            );
            // A pass's rays leave its exit portal and never meet it again.
            let exit = node.pass.portal().map(|p| portals[p].to());
            let steps = mirrors
                .iter()
                .enumerate()
                .filter(|&(mi, _)| node.pass.mirror() != Some(mi))
                .map(|(mi, mirror)| Step::Mirror(mi, mirror))
                .chain(
                    portals
                        .iter()
                        .enumerate()
                        .filter(|&(pi, _)| exit != Some(pi))
                        .map(|(pi, portal)| Step::Portal(pi, portal, &portals[portal.to()])),
                );
            for step in steps {
                let surface = step.surface();
                match child(
                    camera,
                    &node,
                    index,
                    step,
                    budgets,
                    (!occluders.is_empty()).then_some(&rounding),
                    viewpoint.as_ref(),
                ) {
                    Ok((value, child)) => {
                        seq += 1;
                        heap.push(Candidate {
                            value,
                            seq,
                            node: child,
                        });
                    }
                    Err(Reason::Occluded) => {
                        pruned.occluded += 1;
                        match surface {
                            Surface::Mirror(i) => occluded_mirrors.push(i),
                            Surface::Portal(i) => occluded_portals.push(i),
                        }
                    }
                    Err(reason) => reason.count(&mut pruned),
                }
            }
        }
        node.pass.occluded_mirrors = occluded_mirrors;
        node.pass.occluded_portals = occluded_portals;
        emitted.push(node);
    }

    let passes = depth_first(emitted);
    let max_depth = passes.iter().map(Pass::depth).max().unwrap_or(0) as u32;
    let stencil_bits = u32::BITS - max_depth.leading_zeros();
    if stencil_bits > budgets.stencil_bits {
        return Err(PlanError::StencilBits {
            needed: stencil_bits,
            available: budgets.stencil_bits,
        });
    }
    Ok(Plan {
        passes,
        pruned,
        stencil_bits,
        camera: *camera,
    })
}

enum Reason {
    BackFacing,
    TooDim,
    OutsideParent,
    TooSmall,
    Occluded,
}

impl Reason {
    fn count(self, pruned: &mut Pruned) {
        match self {
            Reason::BackFacing => pruned.back_facing += 1,
            Reason::TooDim => pruned.too_dim += 1,
            Reason::OutsideParent => pruned.outside_parent += 1,
            Reason::TooSmall => pruned.too_small += 1,
            Reason::Occluded => pruned.occluded += 1,
        }
    }
}

/// A candidate step from a pass: a mirror, or a portal with its exit.
#[derive(Clone, Copy)]
enum Step<'a> {
    Mirror(usize, &'a Mirror),
    Portal(usize, &'a Portal, &'a Portal),
}

impl Step<'_> {
    fn surface(self) -> Surface {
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

/// The child of `parent` through `step`, or why there is none.
fn child(
    camera: &Camera,
    parent: &Node,
    parent_index: usize,
    step: Step,
    budgets: &Budgets,
    rounding: Option<&Rounding>,
    viewpoint: Option<&Viewpoint>,
) -> Result<(f32, Node), Reason> {
    let p = &parent.pass;
    let (vertices, plane) = step.entry();
    let facing = plane.signed_distance(p.eye);
    if !(facing > 1e-6 * (1.0 + p.eye.length())) {
        return Err(Reason::BackFacing);
    }
    let weight = p.weight * step.factor();
    if !(weight.max_element() >= budgets.min_weight) {
        return Err(Reason::TooDim);
    }
    // The surface as drawn in the parent's pass: clipped to the front of
    // the parent's clip plane, projected with the parent's camera, inside
    // its region.
    let screen = screen_polygon_clipped(
        vertices,
        camera.projection * p.view,
        camera.viewport,
        p.clip_plane.map(|c| c.to_vec4()),
    )
    .ok_or(Reason::OutsideParent)?;
    let region = clip_convex(screen.points(), &p.region);
    if region.is_empty() {
        return Err(Reason::OutsideParent);
    }
    let pixels = pixel_centers_covered(&region, u64::MAX);
    if pixels < budgets.min_pixels {
        return Err(Reason::TooSmall);
    }
    let region_error = rounding.map_or(0.0, |r| {
        r.window_error(camera, p, parent.scale, parent.region_error, vertices)
    });
    if viewpoint.is_some_and(|v| v.hides(&region, region_error, vertices, &plane)) {
        return Err(Reason::Occluded);
    }
    let scissor = rect_of_points(&region, camera.viewport).ok_or(Reason::OutsideParent)?;
    // The pass's camera. With the surface facing the eye and on screen, the
    // oblique projection and the portal frustum exist unless the virtual
    // eye is numerically in the clip plane: seen edge-on, counted as facing
    // away.
    let (view, eye, clip, magnify, window, moved) = match step {
        // A magnifying mirror (offset t) maps x to M x = R x + t n, the
        // reflection in the plane moved by t / 2: the pass clips at the
        // plane moved by t, and its rays start on the polygon moved by t n
        // (module `magnify`); for t = 0 each of these is the plain
        // reflection's, exactly.
        Step::Mirror(_, mirror) => {
            let t = mirror.magnify();
            let window: Vec<Vec3> = vertices
                .iter()
                .map(|&w| magnified_window_point(w, &plane, t))
                .collect();
            (
                magnified_reflected_view(p.view, &plane, t),
                magnified_reflected_eye(p.eye, &plane, t),
                offset_plane(&plane, t),
                t,
                window,
                parent.inherit.reflected(&magnification_plane(&plane, t)),
            )
        }
        // A portal: the rigid motion X from the entry to the exit; the pass
        // clips at the exit, where its rays start.
        Step::Portal(_, entry, exit) => {
            let motion = entry.transform_to(exit);
            (
                p.view * exit.transform_to(entry),
                motion.transform_point3(p.eye),
                exit.plane(),
                0.0,
                exit.vertices().to_vec(),
                parent.inherit.moved(motion),
            )
        }
    };
    let projection = mirror_clip_plane(view, &clip)
        .and_then(|c| {
            oblique_near_plane(camera.reflection_projection(), c, camera.depth_range).ok()
        })
        .ok_or(Reason::BackFacing)?;
    let portal = PortalFrustum::new(eye, &window).ok_or(Reason::BackFacing)?;
    let frustum = portal.intersect(&moved);
    let mut path = p.path.clone();
    path.push(step.surface());
    let mut mirror_path = p.mirror_path.clone();
    if let Step::Mirror(mi, _) = step {
        mirror_path.push(mi);
    }
    let depth = path.len();
    let value = weight.max_element() * pixels as f32;
    Ok((
        value,
        Node {
            pass: Pass {
                id: 0,
                parent: None,
                children: Vec::new(),
                flips_winding: flips_winding(mirror_path.len()),
                path,
                mirror_path,
                eye,
                view,
                projection,
                clip_plane: Some(clip),
                magnify,
                region,
                pixels,
                scissor,
                stencil_ref: depth as u32,
                weight,
                frustum,
                occluded_mirrors: Vec::new(),
                occluded_portals: Vec::new(),
            },
            parent: Some(parent_index),
            inherit: frustum,
            scale: vertices
                .iter()
                .chain(&window)
                .fold(parent.scale.max(eye.abs().max_element()), |s, v| {
                    s.max(v.abs().max_element())
                })
                .max(plane.d.abs())
                .max(clip.d.abs()),
            region_error,
            window,
        },
    ))
}

/// Orders the emitted nodes depth-first (children by surface: mirrors by
/// index, then portals by index) and
/// fills in ids, parents and children.
fn depth_first(emitted: Vec<Node>) -> Vec<Pass> {
    let n = emitted.len();
    let mut kids: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, node) in emitted.iter().enumerate() {
        if let Some(p) = node.parent {
            kids[p].push(i);
        }
    }
    for k in &mut kids {
        k.sort_by_key(|&i| emitted[i].pass.surface());
    }
    let mut order = Vec::with_capacity(n);
    let mut stack = vec![0usize];
    while let Some(i) = stack.pop() {
        order.push(i);
        stack.extend(kids[i].iter().rev());
    }
    let mut new_id = vec![0usize; n];
    for (new, &old) in order.iter().enumerate() {
        new_id[old] = new;
    }
    let mut slots: Vec<Option<Node>> = emitted.into_iter().map(Some).collect();
    let mut passes = Vec::with_capacity(n);
    for &old in &order {
        let Some(node) = slots[old].take() else {
            continue;
        };
        let mut pass = node.pass;
        pass.id = new_id[old];
        pass.parent = node.parent.map(|p| new_id[p]);
        pass.children = kids[old].iter().map(|&k| new_id[k]).collect();
        passes.push(pass);
    }
    passes
}
