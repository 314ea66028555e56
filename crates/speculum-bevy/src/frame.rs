//! `SpeculumFrame`: what the plugin planned and drew this frame.

use bevy::prelude::*;

use crate::problem::SpeculumProblem;

/// This frame's plan and what became of it, for the app to show or check.
#[derive(Resource, Clone, Debug, Default)]
pub struct SpeculumFrame {
    /// The plan of this frame; `None` before the main camera has a size, or
    /// when [`planning_problem`](Self::planning_problem) says why not.
    pub plan: Option<speculum::plan::Plan>,
    /// Reflection passes drawn (each by a camera of its own): the plan's
    /// passes but the main camera's.
    pub passes_drawn: usize,
    /// Of [`passes_drawn`](Self::passes_drawn), those seen through a
    /// portal (the others through a mirror).
    pub portal_passes: usize,
    /// The candidate passes the planner left out, by reason (those hidden
    /// behind [`Occluder`](crate::Occluder)s in `occluded`).
    pub pruned: speculum::plan::Pruned,
    /// Objects left out of a pass because they are outside its portal
    /// frustum, summed over the passes.
    pub culled: usize,
    /// Pass cameras created and despawned since the app started: they
    /// change only when the number of passes does.
    pub cameras_spawned: usize,
    /// See [`cameras_spawned`](Self::cameras_spawned).
    pub cameras_despawned: usize,
    /// Pass textures made again since the app started, for a pass whose
    /// scissor rectangle changed size past its texture's rounding (each
    /// texture is its pass's scissor rectangle, rounded up).
    pub textures_resized: usize,
    /// This frame's problems: the mirror, portal and occluder entities left
    /// out of the plan, and
    /// what stopped planning (then last). The plugin logs each the first
    /// frame it appears.
    pub problems: Vec<SpeculumProblem>,
    /// Frames planned since the app started.
    pub frames: u64,
}

impl SpeculumFrame {
    /// [`speculum::plan::Plan::ideal_cost_ratio`] of this frame's plan; 1 without one.
    pub fn ideal_ratio(&self) -> f64 {
        self.plan
            .as_ref()
            .map_or(1.0, speculum::plan::Plan::ideal_cost_ratio)
    }

    /// Why there is no plan this frame, when a problem stopped it (`None`
    /// with a plan, and before the main camera has a size).
    pub fn planning_problem(&self) -> Option<&SpeculumProblem> {
        self.problems.iter().find(|p| p.stops_planning())
    }

    /// A new frame: counted, with nothing planned, drawn or wrong yet (the
    /// counts since the app started are kept).
    pub(crate) fn begin(&mut self) {
        self.frames += 1;
        self.plan = None;
        self.passes_drawn = 0;
        self.portal_passes = 0;
        self.pruned = speculum::plan::Pruned::default();
        self.problems.clear();
    }
}
