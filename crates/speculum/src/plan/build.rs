//! The planner's entry points, for one camera or a pair: each is one
//! function generic over [`Views`], the one-eye or two-eye case of the
//! tree builder (module `tree`).

use super::occluder::Occluder;
use super::surface::World;
use super::tree::plan_tree;
use super::{Budgets, Camera, Mirror, Plan, PlanError};

/// What a plan is made for: one [`Camera`], which gets a mono [`Plan`],
/// or a pair `[left, right]: [Camera; 2]`, which gets a
/// [`StereoPlan`](super::StereoPlan) ([`Camera::stereo_pair`] makes a
/// headset's). [`build`], [`plan_with_occluders`] and [`build_world`]
/// take either. Sealed: the planner knows these two.
pub trait Views: sealed::Sealed {
    /// The plan these views get.
    type Plan;

    /// [`build_world`] for these views.
    ///
    /// # Errors
    ///
    /// As [`build_world`].
    fn plan_world(
        &self,
        world: &World,
        max_bounces: usize,
        budgets: &Budgets,
    ) -> Result<Self::Plan, PlanError>;
}

pub(crate) mod sealed {
    /// Only the planner's own views implement [`Views`](super::Views).
    pub trait Sealed {}
}

impl sealed::Sealed for Camera {}

impl Views for Camera {
    type Plan = Plan;

    fn plan_world(
        &self,
        world: &World,
        max_bounces: usize,
        budgets: &Budgets,
    ) -> Result<Plan, PlanError> {
        let tree = plan_tree(&[*self], world, max_bounces, budgets)?;
        // Every kept pass has its one eye's share (an eye without one sees
        // nothing of it, and a pass is kept only where an eye sees it).
        let passes = tree
            .passes
            .into_iter()
            .filter_map(|(common, [eye])| eye.map(|eye| common.with_eye(eye)))
            .collect();
        Ok(Plan {
            passes,
            pruned: tree.pruned,
            stencil_bits: tree.stencil_bits,
            camera: *self,
        })
    }
}

/// Plans the reflection passes for `camera` and `mirrors` up to
/// `max_bounces` reflections (see the [module docs](super)), with nothing
/// in the way: [`plan_with_occluders`] with no occluders. `camera` is one
/// [`Camera`] (a [`Plan`]) or a pair of eyes (a
/// [`StereoPlan`](super::StereoPlan), see [`Views`]).
///
/// # Errors
///
/// [`PlanError::StencilBits`] when the plan is deeper than
/// `budgets.stencil_bits` can count, [`PlanError::InvalidBudget`] for a
/// zero pass budget or a non-finite weight budget; for a pair,
/// [`PlanError::ViewportsDiffer`] or [`PlanError::DepthRangesDiffer`]
/// when the two cameras differ in pixel size or depth convention.
pub fn build<V: Views>(
    camera: &V,
    mirrors: &[Mirror],
    max_bounces: usize,
    budgets: &Budgets,
) -> Result<V::Plan, PlanError> {
    let world = World {
        mirrors,
        ..World::default()
    };
    build_world(camera, &world, max_bounces, budgets)
}

/// [`build`], also pruning the candidates hidden behind `occluders`
/// (counted in [`Pruned::occluded`](super::Pruned::occluded)): a candidate whose whole window, seen
/// from its parent's eye, is covered at every pixel centre by occluders
/// that lie between that eye and its mirror. It never prunes a pass that
/// shows a pixel, so a renderer draws the same image from either plan (see
/// the [module docs](super#occlusion)). For a pair of eyes, a candidate is
/// pruned as occluded when it is hidden in every eye that sees its
/// parent.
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
pub fn plan_with_occluders<V: Views>(
    camera: &V,
    mirrors: &[Mirror],
    occluders: &[Occluder],
    max_bounces: usize,
    budgets: &Budgets,
) -> Result<V::Plan, PlanError> {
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
/// [`path`](super::Pass::path) a list of [`Surface`](super::Surface)s (see the
/// [module docs](super)). With no portals it is [`plan_with_occluders`],
/// with no occluders either [`build`].
///
/// For a pair of eyes `[left, right]` it plans one tree for both, a
/// [`StereoPlan`](super::StereoPlan): each pass with its common fields
/// once and each eye's share, which equals that eye's mono plan's pass to
/// the bit wherever the mono plan has it (see
/// [`StereoPlan`](super::StereoPlan)).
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
/// Two eyes, each share its mono plan's pass:
///
/// ```
/// use speculum::{DepthRange, look_at, glam::{UVec2, Vec2, Vec3}};
/// use speculum::plan::{build_world, Budgets, Camera, Eye, Mirror, World};
///
/// let view = look_at(Vec3::new(0.0, 1.0, 2.0), Vec3::new(0.0, 1.0, -3.0), Vec3::Y).unwrap();
/// let head = Camera::perspective(view, 1.2, 0.1, 100.0, UVec2::new(64, 64),
///                                DepthRange::ZeroToOne).unwrap();
/// let eyes = head.stereo_pair(0.064).unwrap();
/// let wall = [Mirror::rectangle(Vec3::new(0.0, 1.0, -3.0), Vec3::Z, Vec3::Y, Vec2::ONE,
///                               Vec3::splat(0.9)).unwrap()];
/// let world = World { mirrors: &wall, ..World::default() };
/// let stereo = build_world(&eyes, &world, 1, &Budgets::default()).unwrap();
/// let mirror = &stereo.passes()[1];
/// assert_eq!(mirror.common.stencil_ref, 1);
/// for eye in Eye::BOTH {
///     let mono = build_world(&eyes[eye], &world, 1, &Budgets::default()).unwrap();
///     assert_eq!(mirror.eye_pass(eye).as_ref(), Some(&mono.passes()[1]));
/// }
/// ```
///
/// # Errors
///
/// As [`build`], and [`PlanError::Portal`] when a portal leads nowhere, to
/// itself, or to a portal of another size ([`check_portals`](super::check_portals)).
pub fn build_world<V: Views>(
    camera: &V,
    world: &World,
    max_bounces: usize,
    budgets: &Budgets,
) -> Result<V::Plan, PlanError> {
    camera.plan_world(world, max_bounces, budgets)
}
