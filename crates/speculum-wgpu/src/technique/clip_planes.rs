//! The clip-plane technique: no stencil. Each reflection pass is clipped by
//! hardware clip distances to the cone from its virtual eye through the
//! part of its mirror its parent sees, closed by the mirror plane (the
//! core's [`speculum::plan_clip_planes`]); a pass's geometry therefore
//! lands only on its window's pixels, and the passes are composed deepest
//! first, each parent drawing its mirrors over its children's images with a
//! multiplicative blend. A portal's pass (entry `A`, exit `B`) is clipped
//! the same way, to the cone from its virtual eye through the part of `A`
//! its parent sees moved onto `B` by the portal's motion (the pass draws
//! the world near `B`), closed by `B`'s plane; its parent draws `A` as it
//! draws a mirror, with the transmittance for the reflectance.
//!
//! ```text
//! pass blocks: the pass's view, the camera's projection, its clip planes S(P)
//!
//! frame:   clear to background; compose(0)
//! compose(P), scissor P.scissor (the whole image for pass 0):
//!   for each child C (mirror or portal m), back to front (speculum::plan::back_to_front_by,
//!   by the planes the parent draws them in: a portal's entry plane):
//!     reset    far depth over C.scissor (no colour)
//!     window   m with P's block, S(P), in the background colour, no depth test or write:
//!              C's window starts as C's background, over any earlier sibling behind it
//!     compose(C)                    C's window now holds C's image, unmodulated
//!     reset    far depth over C.scissor
//!     close    m with P's block: depth nearer + write, colour dst * reflectance
//!              (shiny: dst * mix * reflectance + (1 - mix) * S)
//!   reset    far depth over P.scissor
//!   depths   each child's m again, depth only (nearer + write)
//!   scene    P's objects and its mirrors without a pass (black; (1 - mix) * S in front
//!            for a shiny one), depth nearer + write
//!   glossy   each glossy child's mirror m, filtered from the texture its reflection C was
//!            rendered into before the frame's render pass (drawing::GlossyReflections),
//!            depth nearer + write; C is not composed above

//! ```
//!
//! Why it equals the stencil technique away from edges: at a pixel of C's
//! window, P's draws that follow the composition of C see C's image there
//! as the colour and the far depth; where `m` is P's nearest surface the
//! pixel keeps `reflectance * image(C)` (the mirror's draw), where one of
//! P's objects is nearer it replaces it, exactly as the stencil's close
//! step and P's later draws. Nothing of C reaches a pixel outside its
//! window (the clip planes). Siblings whose windows overlap are composed
//! back to front, so where two overlap the later one, the one in front,
//! replaces the earlier one's closed image with its own; the depth resets
//! before each child give it a clean depth buffer in its rectangle, and
//! the depth-only redraw of the children's mirrors restores, before P's
//! own scene, the depths those resets took.
//!
//! What it cannot do, refused with [`GpuError`]:
//!
//! - an adapter without `CLIP_DISTANCES` ([`GpuError::MissingFeature`]);
//! - a pass whose window needs more than [`speculum::MAX_CLIP_DISTANCES`]
//!   (8) planes: a window of more than 7 edges. A mirror of `k <= 7`
//!   vertices seen whole needs `k + 1` at any depth; a parent's window that
//!   cuts a child's mirror adds up to one edge per parent plane, so deep
//!   passes through partly visible mirrors are the ones refused
//!   ([`GpuError::TechniqueNotApplicable`]);
//! - two children of one pass that overlap on screen and cross there (each
//!   in front of the other somewhere), or siblings in front of each other in
//!   a cycle: no back-to-front order exists
//!   ([`GpuError::TechniqueNotApplicable`], naming the mirrors).

use speculum::glam::{Vec3, Vec4};
use speculum::plan::{self, OrderError, Pass, Plan, Surface, back_to_front_among};

use crate::draw::blocks::PassUniforms;
use crate::draw::recorder::Recorder;
use crate::draw::state::{BlendMode, CullMode, DrawState};
use crate::error::GpuError;
use crate::gpu::context::GpuContext;
use crate::technique::drawing::{Drawing, path_name, surface_name};
use crate::technique::draws::{draw_closing_mirror, draw_opaque};

/// The technique's name in messages.
const NAME: &str = "clip-planes";

/// Whether `ctx` can draw the technique: `Err` without hardware clip
/// distances.
pub(crate) fn check_device(ctx: &GpuContext) -> Result<(), GpuError> {
    if ctx.capabilities().clip_distances {
        return Ok(());
    }
    Err(GpuError::MissingFeature {
        feature: "CLIP_DISTANCES",
        adapter: ctx.describe(),
        alternative: "the clip-planes technique clips by hardware clip distances; use the \
                      stencil technique (--technique stencil) instead",
    })
}

/// The clip planes of every pass of `plan` and the back-to-front order of
/// its children, or why the technique does not apply (see the module docs).
/// `mirrors` are the polygons of the scene's mirrors, `portals` the
/// planner's portals; the passes `glossy` (those in a glossy mirror's
/// reflection, rendered into textures) are not clipped and not refused.
pub(crate) fn plane_sets(
    plan: &Plan,
    mirrors: &[&[Vec3]],
    portals: &[plan::Portal],
    glossy: &[bool],
) -> Result<ClipPlan, GpuError> {
    let refuse = |reason: String| GpuError::TechniqueNotApplicable {
        technique: NAME,
        reason,
    };
    let sets = pass_planes(plan, mirrors, portals);
    let passes = plan.passes();
    let glossy = |id: usize| glossy.get(id).copied().unwrap_or(false);
    for (pass, set) in passes.iter().zip(&sets) {
        if let Some(set) = set
            && !glossy(pass.id)
            && set.len() > speculum::MAX_CLIP_DISTANCES
        {
            return Err(refuse(format!(
                "pass {} (path {}) sees its {} through a window of {} edges and needs {} clip \
                 planes; the hardware has {} (a window of at most {} edges); use the stencil \
                 technique or fewer bounces",
                pass.id,
                path_name(pass),
                surface_name(pass),
                set.len() - 1,
                set.len(),
                speculum::MAX_CLIP_DISTANCES,
                speculum::MAX_CLIP_DISTANCES - 1
            )));
        }
    }
    // Where the parent draws each child: a mirror's plane, or a portal's
    // entry plane (the pass holds its exit's).
    let plane_of = |pass: &Pass| match pass.surface() {
        Some(Surface::Portal(p)) => portals.get(p).map(plan::Portal::plane),
        _ => pass.mirror_plane(),
    };
    let mut orders = Vec::with_capacity(passes.len());
    for pass in passes {
        if glossy(pass.id) {
            orders.push(Vec::new());
            continue;
        }
        // Glossy children are drawn after the others, with the depth test:
        // they need no place in the order.
        let order = back_to_front_among(plan, pass.id, plane_of, |c| !glossy(c)).map_err(|e| {
            // Mirrors by their indices; with a portal, each by its kind.
            let pair = |a: plan::Sibling, b: plan::Sibling| match (
                passes[a.pass].mirror(),
                passes[b.pass].mirror(),
            ) {
                (Some(ma), Some(mb)) => format!("mirrors {ma} and {mb}"),
                _ => format!(
                    "{} and {}",
                    surface_name(&passes[a.pass]),
                    surface_name(&passes[b.pass])
                ),
            };
            refuse(match e {
                OrderError::Crossing { a, b } => format!(
                    "{} (passes {} and {}) overlap on screen inside pass {} and each is in \
                     front of the other somewhere there: no order composes them without a \
                     stencil; use the stencil or texture technique",
                    pair(a, b),
                    a.pass,
                    b.pass,
                    pass.id
                ),
                OrderError::Cycle { a, b } => format!(
                    "{} (passes {} and {}) are in front of each other through other siblings \
                     inside pass {}: no order composes them without a stencil; use the \
                     stencil or texture technique",
                    pair(a, b),
                    a.pass,
                    b.pass,
                    pass.id
                ),
                other => other.to_string(),
            })
        })?;
        orders.push(order);
    }
    Ok(ClipPlan { sets, orders })
}

/// The clip planes of every pass of `plan`, by pass id: the core's
/// [`speculum::plan_clip_planes_with_portals`].
fn pass_planes(
    plan: &Plan,
    mirrors: &[&[Vec3]],
    portals: &[plan::Portal],
) -> Vec<Option<Vec<Vec4>>> {
    speculum::plan_clip_planes_with_portals(plan, mirrors, portals)
}

/// What the technique draws with: each pass's clip planes (`None` for an
/// empty window) and its children back to front.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ClipPlan {
    pub(crate) sets: Vec<Option<Vec<Vec4>>>,
    pub(crate) orders: Vec<Vec<usize>>,
}

/// The technique's pass blocks, from `blocks` (one per pass of `plan`):
/// the camera's projections (with the far plane at infinity in reflection
/// passes: only primary rays stop at `far`) and each pass's clip planes
/// from `clip`; `Err` when a pass needs more planes than a block holds.
/// The passes `glossy` keep their blocks (the texture technique draws
/// them).
pub(crate) fn blocks(
    plan: &Plan,
    clip: &ClipPlan,
    blocks: &[PassUniforms],
    glossy: &[bool],
) -> Result<Vec<PassUniforms>, GpuError> {
    let camera_projection = plan.camera().projection;
    let reflection_projection = plan.camera().reflection_projection();
    blocks
        .iter()
        .zip(plan.passes())
        .zip(&clip.sets)
        .map(|((block, pass), set)| {
            if glossy.get(pass.id).copied().unwrap_or(false) {
                return Ok(*block);
            }
            let planes = set.as_deref().unwrap_or(&[]);
            let projection = if pass.parent.is_some() {
                reflection_projection
            } else {
                camera_projection
            };
            PassUniforms {
                projection: projection.to_cols_array_2d(),
                ..*block
            }
            .with_clip_planes(planes)
            .ok_or_else(|| GpuError::TechniqueNotApplicable {
                technique: NAME,
                reason: format!("pass {} needs {} clip planes", pass.id, planes.len()),
            })
        })
        .collect()
}

/// Records the plan (after [`plane_sets`] passed); `clip` is its result.
pub(crate) fn record(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    clip: &ClipPlan,
) -> Result<(), GpuError> {
    compose(drawing, rec, clip, 0)
}

/// The fixed-function state of pass `id`'s draws: clipped, no stencil.
fn state(drawing: &Drawing<'_>, id: usize) -> DrawState {
    let pass = &drawing.plan.passes()[id];
    DrawState {
        cull: CullMode::Back,
        flip_winding: pass.flips_winding,
        depth_compare: drawing.depth.nearer(),
        depth_write: true,
        stencil: None,
        color_write: true,
        blend: BlendMode::Replace,
        clip_distance: true,
    }
}

fn compose(
    drawing: &Drawing<'_>,
    rec: &mut Recorder<'_>,
    clip: &ClipPlan,
    id: usize,
) -> Result<(), GpuError> {
    let passes = drawing.plan.passes();
    let pass = &passes[id];
    let rect = if id == 0 {
        drawing.full_rect()
    } else {
        drawing.pass_rect(pass)
    };
    let opaque = state(drawing, id);
    let children: Vec<(usize, usize)> = clip.orders[id]
        .iter()
        .filter(|&&c| clip.sets[c].is_some() && drawing.glossy_reflection(c).is_none())
        .filter_map(|&c| drawing.surface(&passes[c]).map(|m| (c, m)))
        .collect();
    for &(c, m) in &children {
        let child_rect = drawing.pass_rect(&passes[c]);
        if !rec.set_scissor(child_rect) {
            continue;
        }
        rec.use_pass(id)?;
        rec.reset_depth(drawing.depth, None)?;
        rec.draw_mirror(
            drawing.layout.window(m),
            &DrawState {
                depth_compare: wgpu::CompareFunction::Always,
                depth_write: false,
                ..opaque
            },
        )?;
        compose(drawing, rec, clip, c)?;
        rec.set_scissor(child_rect);
        rec.use_pass(id)?;
        rec.reset_depth(drawing.depth, None)?;
        draw_closing_mirror(drawing, rec, m, &opaque)?;
    }
    if !rec.set_scissor(rect) {
        return Ok(());
    }
    rec.use_pass(id)?;
    rec.reset_depth(drawing.depth, None)?;
    for &(_, m) in &children {
        rec.draw_mirror(
            drawing.layout.mirror(m),
            &DrawState {
                color_write: false,
                ..opaque
            },
        )?;
    }
    draw_opaque(drawing, rec, pass, &opaque)?;
    for &c in &pass.children {
        if let (Some(m), Some(reflection)) =
            (drawing.surface(&passes[c]), drawing.glossy_reflection(c))
        {
            rec.draw_glossy_mirror(
                drawing.layout.mirror(m),
                &opaque,
                &reflection.binding,
                reflection.prefiltered,
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scene of this crate's tests/scenes/.
    fn scene(name: &str) -> speculum_scene::Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/scenes")
            .join(format!("{name}.json"));
        speculum_scene::Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Without portals the planes are the core's, to the bit (so a mirror
    /// scene draws as it did before portals): plain and magnifying
    /// mirrors, several bounces deep.
    #[test]
    fn mirror_passes_get_the_cores_planes_exactly() {
        for name in ["three-mirrors", "magnify-facing", "magnify-panes"] {
            let scene = scene(name);
            let plan = scene
                .plan(&speculum_scene::PlanOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(plan.passes().len() > 2, "{name}: {}", plan.passes().len());
            let polygons: Vec<&[Vec3]> = scene
                .mirrors
                .iter()
                .map(|m| m.vertices.as_slice())
                .collect();
            let ours = pass_planes(&plan, &polygons, &[]);
            let core = speculum::plan_clip_planes(&plan, &polygons);
            let bits = |sets: &[Option<Vec<Vec4>>]| -> Vec<Option<Vec<[u32; 4]>>> {
                sets.iter()
                    .map(|s| {
                        s.as_ref().map(|planes| {
                            planes
                                .iter()
                                .map(|p| p.to_array().map(f32::to_bits))
                                .collect()
                        })
                    })
                    .collect()
            };
            assert_eq!(bits(&ours), bits(&core), "{name}");
        }
    }

    /// A portal's pass is clipped to the cone through its entry moved onto
    /// its exit: the planes keep the exit's centre pushed a little along
    /// its normal (seen through the window's middle) and drop a point
    /// behind the exit.
    #[test]
    fn a_portal_pass_is_clipped_to_the_cone_through_its_exit() {
        let scene = scene("portal-tunnel");
        let plan = scene.plan(&speculum_scene::PlanOptions::default()).unwrap();
        let portals = scene.plan_portals();
        let sets = pass_planes(&plan, &[], &portals);
        let pass = &plan.passes()[1];
        assert_eq!(pass.portal(), Some(0));
        let planes = sets[1].as_ref().expect("the first passage has planes");
        // The window is the whole entry rectangle: 4 edges and the exit plane.
        assert_eq!(planes.len(), 5);
        let exit = &scene.portals[scene.portals[0].to].rectangle;
        let kept = |x: Vec3| planes.iter().all(|q| q.dot(x.extend(1.0)) >= 0.0);
        assert!(kept(exit.center + 0.5 * exit.normal));
        assert!(!kept(exit.center - 0.5 * exit.normal));
        // Just past the exit near its corner (half size 1.4 x 1.0): inside
        // the cone, which there is the exit rectangle itself.
        let corner = exit.center + 0.02 * exit.normal;
        assert!(kept(corner + 1.3 * exit.right + 0.9 * exit.up));
        assert!(kept(corner - 1.3 * exit.right - 0.9 * exit.up));
        // Beside the exit, outside the cone from the virtual eye.
        assert!(!kept(exit.center + 0.1 * exit.normal + 3.0 * exit.right));
    }
}
