//! Stereo plans: one pass tree for two eyes (a headset's, or any two
//! cameras of one pixel size and depth convention).
//!
//! See [`StereoPlan`] for what a stereo plan holds and how it is pruned.

use alloc::vec::Vec;
use core::ops::Index;

use super::build::Views;
use super::build::sealed::Sealed;
use super::share::{EyeView, PassCommon};
use super::surface::World;
use super::tree::plan_tree;
use super::{Budgets, Camera, Pass, Plan, PlanError, Pruned};

/// One of the two eyes of a stereo plan: the index of its share in
/// [`StereoPass::eyes`] and of its camera in [`StereoPlan::cameras`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Eye {
    /// Index 0.
    Left = 0,
    /// Index 1.
    Right = 1,
}

impl Eye {
    /// Both eyes, left first.
    pub const BOTH: [Eye; 2] = [Eye::Left, Eye::Right];
}

/// An eye indexes a pair, left first: `cameras[Eye::Left]`, `eyes[Eye::Right]`.
impl<T> Index<Eye> for [T; 2] {
    type Output = T;
    fn index(&self, eye: Eye) -> &T {
        &self[eye as usize]
    }
}

impl Camera {
    /// The usual headset pair from one camera and an interpupillary
    /// distance `ipd` (in world units): the eyes apart along the camera's
    /// right vector, with the same projection, viewport and depth range
    /// and parallel view axes, `[left, right]`.
    ///
    /// ```text
    /// r       the camera's right vector: the view's +x axis in world space
    /// left    eye - r ipd/2, looking at target - r ipd/2:   view T(+ipd/2, 0, 0) V
    /// right   eye + r ipd/2, looking at target + r ipd/2:   view T(-ipd/2, 0, 0) V
    /// ```
    ///
    /// (`T` a translation in view space, `V` this camera's view:
    /// [`crate::stereo_views`].) `None` when `ipd` is negative or not
    /// finite.
    ///
    /// ```
    /// use speculum::{DepthRange, look_at, glam::{UVec2, Vec3}};
    /// use speculum::plan::Camera;
    /// let view = look_at(Vec3::new(0.0, 1.6, 3.0), Vec3::new(0.0, 1.6, 0.0), Vec3::Y).unwrap();
    /// let head = Camera::perspective(view, 1.6, 0.05, 100.0, UVec2::new(800, 800),
    ///                                DepthRange::ZeroToOne).unwrap();
    /// let [left, right] = head.stereo_pair(0.064).unwrap();
    /// // The camera looks down -z, so its right vector is +x.
    /// assert!((left.eye() - Vec3::new(-0.032, 1.6, 3.0)).length() < 1e-6);
    /// assert!((right.eye() - Vec3::new(0.032, 1.6, 3.0)).length() < 1e-6);
    /// assert_eq!(left.projection, head.projection);
    /// assert!(head.stereo_pair(-0.064).is_none());
    /// ```
    pub fn stereo_pair(&self, ipd: f32) -> Option<[Camera; 2]> {
        let [left, right] = crate::stereo_views(self.view, ipd)?;
        let eye = |view| Camera::new(view, self.projection, self.viewport, self.depth_range);
        Some([eye(left)?, eye(right)?])
    }
}

/// One pass of a stereo plan: its common fields once, and each eye's share.
#[derive(Clone, Debug, PartialEq)]
pub struct StereoPass {
    /// What both eyes share: path, weight, stencil value, clip plane,
    /// winding, parent and children.
    pub common: PassCommon,
    /// `[left, right]` ([`Eye`]): each eye's view, virtual eye, oblique
    /// projection, region, pixels, scissor and frustum; `None` where that
    /// eye sees nothing of the pass (it faces away, its region is empty,
    /// or occluders hide it), so a renderer draws nothing of it, nor of
    /// the pass's descendants, in that eye.
    pub eyes: [Option<EyeView>; 2],
}

impl StereoPass {
    /// One eye's share.
    pub fn eye(&self, eye: Eye) -> Option<&EyeView> {
        self.eyes[eye].as_ref()
    }

    /// One eye's share as a mono [`Pass`] (its ids those of the stereo
    /// plan), for a renderer that draws each eye on its own.
    pub fn eye_pass(&self, eye: Eye) -> Option<Pass> {
        let share = self.eyes[eye].clone()?;
        Some(self.common.clone().with_eye(share))
    }

    /// The pixel centres both eyes' regions cover together.
    pub fn pixels(&self) -> u64 {
        self.eyes.iter().flatten().map(|e| e.pixels).sum()
    }
}

/// A stereo plan: one tree of passes for two eyes, what was pruned, and
/// the stencil bits needed.
///
/// ```text
/// StereoPass        common   path, weight, stencil_ref, clip_plane, ... (PassCommon, once)
///                   eyes     [left, right]: Option<EyeView> (eye, view, oblique projection,
///                            region, pixels, scissor, frustum), None where that eye sees
///                            nothing of the pass
/// a pass exists     where either eye sees its surface (facing it, a non-empty region in
///                   the parent's share, at least min_pixels pixel centres, not hidden)
/// pruned            when no eye keeps it, once: as occluded when it is hidden in every
///                   eye, else under the furthest reason an eye in which it is not hidden
///                   reached (back_facing < too_dim < outside_parent < too_small)
/// max_passes        counts passes, once for both eyes
/// min_pixels        per eye: a pass is kept when one eye's region covers that many
/// value             largest weight channel x (left pixels + right pixels)
/// stencil_ref       the depth, one value for both eyes
/// ```
///
/// Each eye's share is computed by the same code, from the same inputs, as
/// that eye's mono plan ([`build_world`](super::build_world) of that
/// camera, the pair's plan being `build_world` of `[left, right]`): wherever the mono plan has a pass, the stereo plan has it too
/// (with budgets that prune by pass count, a mono plan may keep a pass
/// the pair leaves out) and the eye's share is the mono pass's fields, to
/// the bit. Where only the other eye sees a pass well enough, the pair
/// keeps it and this eye's share holds what it sees of it (a region too
/// small for the mono plan, which prunes it), or `None`.
#[derive(Clone, Debug, PartialEq)]
pub struct StereoPlan {
    passes: Vec<StereoPass>,
    pruned: Pruned,
    stencil_bits: u32,
    cameras: [Camera; 2],
}

impl StereoPlan {
    /// The passes, depth-first, pass 0 the two cameras.
    pub fn passes(&self) -> &[StereoPass] {
        &self.passes
    }

    /// Pruned candidates by reason, each counted once for both eyes.
    pub fn pruned(&self) -> Pruned {
        self.pruned
    }

    /// Stencil bits the depth-count scheme needs: `ceil(log2(max depth + 1))`.
    pub fn stencil_bits(&self) -> u32 {
        self.stencil_bits
    }

    /// The deepest pass's depth.
    pub fn max_depth(&self) -> usize {
        self.passes
            .iter()
            .map(|p| p.common.depth())
            .max()
            .unwrap_or(0)
    }

    /// The cameras planned for, `[left, right]`.
    pub fn cameras(&self) -> &[Camera; 2] {
        &self.cameras
    }

    /// What one eye draws, as a mono [`Plan`]: the passes where that eye
    /// has a share and so do all their ancestors, in the same depth-first
    /// order, numbered again from 0 (`id`, `parent` and `children` follow;
    /// a child the eye does not see leaves its parent's `children`), with
    /// that eye's camera. [`Plan::pruned`] and [`Plan::stencil_bits`] are
    /// the pair's.
    ///
    /// Wherever this eye's mono plan keeps the same passes, its passes
    /// equal this plan's to the bit. Where the pair keeps a pass only the
    /// other eye sees well enough (too small in this eye for the budgets),
    /// this plan has it and the mono plan does not: drawn, that pass shows
    /// the reflection where the mono frame draws the surface without a
    /// child. A renderer draws each eye from its eye plan; the per-pixel
    /// queries ([`Plan::deepest_pass_at`], [`Plan::overlapping_children`])
    /// are those of the eye plan.
    ///
    /// ```
    /// use speculum::{DepthRange, look_at, perspective};
    /// use speculum::glam::{UVec2, Vec2, Vec3};
    /// use speculum::plan::{Budgets, Camera, Eye, Mirror, build};
    /// let view = look_at(Vec3::new(0.0, 1.0, 3.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y).unwrap();
    /// let projection = perspective(1.0, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
    /// let head = Camera::new(view, projection, UVec2::new(64, 64), DepthRange::ZeroToOne).unwrap();
    /// let eyes = head.stereo_pair(0.064).unwrap();
    /// let wall = Mirror::rectangle(Vec3::new(0.0, 1.0, -1.0), Vec3::Z, Vec3::Y,
    ///                              Vec2::new(1.0, 1.0), Vec3::splat(0.9)).unwrap();
    /// let pair = build(&eyes, &[wall.clone()], 2, &Budgets::default()).unwrap();
    /// let left = pair.eye_plan(Eye::Left);
    /// let mono = build(&eyes[Eye::Left], &[wall], 2, &Budgets::default()).unwrap();
    /// assert_eq!(left.passes(), mono.passes());
    /// assert_eq!(left.camera(), &eyes[Eye::Left]);
    /// ```
    pub fn eye_plan(&self, eye: Eye) -> Plan {
        // New ids by old id, for the passes this eye draws. Parents come
        // before their children, so a parent's entry is known first.
        let mut new_id: Vec<Option<usize>> = Vec::with_capacity(self.passes.len());
        let mut passes: Vec<Pass> = Vec::new();
        for stereo in &self.passes {
            let parent_drawn = match stereo.common.parent {
                None => Some(None),
                Some(parent) => new_id[parent].map(Some),
            };
            let pass = parent_drawn.and_then(|parent| {
                let mut pass = stereo.eye_pass(eye)?;
                pass.id = passes.len();
                pass.parent = parent;
                pass.children.clear();
                Some(pass)
            });
            new_id.push(pass.as_ref().map(|p| p.id));
            if let Some(pass) = pass {
                if let Some(parent) = pass.parent {
                    passes[parent].children.push(pass.id);
                }
                passes.push(pass);
            }
        }
        Plan {
            passes,
            pruned: self.pruned,
            stencil_bits: self.stencil_bits,
            camera: self.cameras[eye],
        }
    }

    /// The plan's fragment cost against the two cameras alone: 1 + the
    /// pixel centres of both eyes' reflection passes over both viewports'
    /// pixels (as [`Plan::ideal_cost_ratio`](super::Plan::ideal_cost_ratio)).
    pub fn ideal_cost_ratio(&self) -> f64 {
        let reflected: u64 = self.passes.iter().skip(1).map(StereoPass::pixels).sum();
        let viewport = self.cameras[0].viewport;
        1.0 + reflected as f64 / (2.0 * f64::from(viewport.x) * f64::from(viewport.y))
    }
}

impl Sealed for [Camera; 2] {}

impl Views for [Camera; 2] {
    type Plan = StereoPlan;

    fn plan_world(
        &self,
        world: &World,
        max_bounces: usize,
        budgets: &Budgets,
    ) -> Result<StereoPlan, PlanError> {
        let [left, right] = self;
        if left.viewport != right.viewport {
            return Err(PlanError::ViewportsDiffer {
                left: left.viewport,
                right: right.viewport,
            });
        }
        if left.depth_range != right.depth_range {
            return Err(PlanError::DepthRangesDiffer {
                left: left.depth_range,
                right: right.depth_range,
            });
        }
        let tree = plan_tree(self, world, max_bounces, budgets)?;
        let passes = tree
            .passes
            .into_iter()
            .map(|(common, eyes)| StereoPass { common, eyes })
            .collect();
        Ok(StereoPlan {
            passes,
            pruned: tree.pruned,
            stencil_bits: tree.stencil_bits,
            cameras: *self,
        })
    }
}
