//! Best-first construction of the pass tree, for `N` cameras looking at
//! the same world at once: one eye for a mono plan, two for a stereo one.
//!
//! ```text
//! node        the pass's common fields, one Option<share> per eye, the window its rays
//!             start from (eye-free)
//! candidate   a child for every eye at once (module `child`), valued
//!             largest weight channel x the pixel centres of all the eyes' shares
//! emitted     best first until max_passes; then renumbered depth-first
//! ```
//!
//! With `N = 1` every step is the mono planner's: an eye's share is
//! computed by the same operations from the same inputs whatever `N` is,
//! so each eye's share of a pass equals its mono plan's wherever both
//! hold the pass (and the tree above it, which they then both hold).

use alloc::boxed::Box;
use alloc::collections::BinaryHeap;
use alloc::vec;
use alloc::vec::Vec;
use core::array;
use core::cmp::Ordering;

use crate::glam::{Vec2, Vec3};

use super::bridge::blockers;
use super::child::{EyeSetup, Frame, Stage, Step, child};
use super::node::{EyeNode, Node};
use super::occlusion::{PassFrame, Rounding, Viewpoint};
use super::share::{EyeView, PassCommon};
use super::surface::{Surface, World, check_portals};
use super::{Budgets, Camera, PlanError, Pruned};
use crate::scissor::clip_space_plane;
use crate::{PortalFrustum, ScissorRect};

/// A planned tree: each pass's common fields and its eyes' shares.
pub(crate) struct Tree<const N: usize> {
    pub(crate) passes: Vec<(PassCommon, [Option<EyeView>; N])>,
    pub(crate) pruned: Pruned,
    pub(crate) stencil_bits: u32,
}

/// A candidate's value and its sequence number (the order it was made in).
struct Candidate {
    value: f32,
    seq: usize,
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

/// Plans the passes of `world` for the `cameras` together (all of one
/// viewport size: the callers check), up to `max_bounces` surfaces deep.
pub(crate) fn plan_tree<const N: usize>(
    cameras: &[Camera; N],
    world: &World,
    max_bounces: usize,
    budgets: &Budgets,
) -> Result<Tree<N>, PlanError> {
    let World {
        mirrors,
        portals,
        occluders,
    } = *world;
    check_portals(portals).map_err(PlanError::Portal)?;
    if budgets.max_passes == 0 || !budgets.min_weight.is_finite() {
        return Err(PlanError::InvalidBudget);
    }
    let mut roots = [const { None }; N];
    let mut sides = [PortalFrustum::empty(); N];
    for ((root, side), camera) in roots.iter_mut().zip(&mut sides).zip(cameras) {
        let (eye, planes) = root_eye(camera).ok_or(PlanError::InvalidCamera)?;
        (*root, *side) = (Some(eye), planes);
    }
    let root = Node {
        common: PassCommon {
            id: 0,
            parent: None,
            children: Vec::new(),
            path: Vec::new(),
            mirror_path: Vec::new(),
            clip_plane: None,
            magnify: 0.0,
            flips_winding: false,
            stencil_ref: 0,
            weight: Vec3::ONE,
            occluded_mirrors: Vec::new(),
            occluded_portals: Vec::new(),
        },
        eyes: roots,
        parent: None,
        window: Vec::new(),
    };

    let blockers = blockers(occluders);
    let setups: [EyeSetup; N] = array::from_fn(|i| EyeSetup {
        camera: &cameras[i],
        rounding: (!occluders.is_empty()).then(|| Rounding::new(&cameras[i])),
        sides: sides[i],
    });
    let mut pruned = Pruned::default();
    // The heap holds values and sequence numbers; the candidates wait in
    // `pending`, boxed, at their sequence number: nodes are large (a
    // frustum per eye), and neither the heap nor a growing list moves them.
    let mut heap = BinaryHeap::new();
    let mut pending: Vec<Option<Box<Node<N>>>> = vec![Some(Box::new(root))];
    heap.push(Candidate {
        value: f32::INFINITY,
        seq: 0,
    });
    let mut emitted: Vec<Box<Node<N>>> = Vec::new();
    while let Some(Candidate { seq: popped, .. }) = heap.pop() {
        if emitted.len() >= budgets.max_passes {
            pruned.budget += 1 + heap.len();
            break;
        }
        let Some(mut node) = pending[popped].take() else {
            continue;
        };
        let index = emitted.len();
        let mut occluded_mirrors = Vec::new();
        let mut occluded_portals = Vec::new();
        if node.common.depth() < max_bounces {
            let through = node.common.surface().map(|_| node.window.as_slice());
            let frames: [Option<Frame>; N] = array::from_fn(|i| {
                let eye = node.eyes[i].as_ref()?;
                let camera = &cameras[i];
                let view_proj = camera.projection * eye.share.view;
                let clip = match node.common.clip_plane {
                    Some(c) => clip_space_plane(view_proj, c.to_vec4()).map(Some),
                    None => Some(None),
                };
                let inherit = if node.common.path.is_empty() {
                    &setups[i].sides
                } else {
                    &eye.share.frustum
                };
                let pass = PassFrame {
                    view_proj,
                    eye: eye.share.eye,
                    frustum: &eye.share.frustum,
                    clip_plane: node.common.clip_plane,
                };
                let viewpoint =
                    Viewpoint::new(camera, pass, through, eye.scale, occluders, &blockers);
                Some(Frame {
                    view_proj,
                    clip,
                    inherit,
                    viewpoint,
                })
            });
            // A pass's rays leave its exit portal and never meet it again.
            let exit = node
                .common
                .surface()
                .and_then(Surface::portal)
                .map(|p| portals[p].to());
            let steps = mirrors
                .iter()
                .enumerate()
                .filter(|&(mi, _)| node.common.surface() != Some(Surface::Mirror(mi)))
                .map(|(mi, mirror)| Step::Mirror(mi, mirror))
                .chain(
                    portals
                        .iter()
                        .enumerate()
                        .filter(|&(pi, _)| exit != Some(pi))
                        .map(|(pi, portal)| Step::Portal(pi, portal, &portals[portal.to()])),
                );
            for step in steps {
                match child(&setups, &frames, &node, index, step, budgets) {
                    Ok((value, child)) => {
                        heap.push(Candidate {
                            value,
                            seq: pending.len(),
                        });
                        pending.push(Some(Box::new(child)));
                    }
                    Err(Stage::Occluded) => {
                        pruned.occluded += 1;
                        match step.surface() {
                            Surface::Mirror(i) => occluded_mirrors.push(i),
                            Surface::Portal(i) => occluded_portals.push(i),
                        }
                    }
                    Err(stage) => stage.count(&mut pruned),
                }
            }
        }
        node.common.occluded_mirrors = occluded_mirrors;
        node.common.occluded_portals = occluded_portals;
        emitted.push(node);
    }

    let passes = depth_first(emitted);
    let max_depth = passes.iter().map(|p| p.0.depth()).max().unwrap_or(0) as u32;
    let stencil_bits = u32::BITS - max_depth.leading_zeros();
    if stencil_bits > budgets.stencil_bits {
        return Err(PlanError::StencilBits {
            needed: stencil_bits,
            available: budgets.stencil_bits,
        });
    }
    Ok(Tree {
        passes,
        pruned,
        stencil_bits,
    })
}

/// Pass 0's share for one camera: the camera itself over its whole
/// viewport, and the planes its children inherit (the view volume without
/// its far plane); `None` when it has no view volume.
fn root_eye(camera: &Camera) -> Option<(EyeNode, PortalFrustum)> {
    let vp = camera.viewport;
    let size = vp.as_vec2();
    let view_proj = camera.projection * camera.view;
    let full = PortalFrustum::from_view_projection(view_proj, camera.depth_range, true)?;
    let sides = PortalFrustum::from_view_projection(view_proj, camera.depth_range, false)?;
    let root = EyeNode {
        share: EyeView {
            eye: camera.eye(),
            view: camera.view,
            projection: camera.projection,
            region: vec![
                Vec2::ZERO,
                Vec2::new(size.x, 0.0),
                size,
                Vec2::new(0.0, size.y),
            ],
            pixels: vp.x as u64 * vp.y as u64,
            scissor: ScissorRect::full(vp),
            frustum: full,
        },
        scale: camera.eye().abs().max_element().max(1.0),
        region_error: 0.0,
    };
    Some((root, sides))
}

/// Orders the emitted nodes depth-first (children by surface: mirrors by
/// index, then portals by index) and fills in ids, parents and children.
fn depth_first<const N: usize>(
    emitted: Vec<Box<Node<N>>>,
) -> Vec<(PassCommon, [Option<EyeView>; N])> {
    let n = emitted.len();
    let mut kids: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, node) in emitted.iter().enumerate() {
        if let Some(p) = node.parent {
            kids[p].push(i);
        }
    }
    for k in &mut kids {
        k.sort_by_key(|&i| emitted[i].common.surface());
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
    let mut slots: Vec<Option<Box<Node<N>>>> = emitted.into_iter().map(Some).collect();
    let mut passes = Vec::with_capacity(n);
    for &old in &order {
        let Some(node) = slots[old].take() else {
            continue;
        };
        let Node {
            mut common,
            eyes,
            parent,
            ..
        } = *node;
        common.id = new_id[old];
        common.parent = parent.map(|p| new_id[p]);
        common.children = kids[old].iter().map(|&k| new_id[k]).collect();
        passes.push((common, eyes.map(|e| e.map(|e| e.share))));
    }
    passes
}
