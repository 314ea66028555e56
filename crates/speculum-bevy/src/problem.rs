//! `SpeculumProblem`: the plugin's one error channel. Whatever keeps a
//! frame from being planned, or a mirror entity out of the plan, is one of
//! these values in that frame's
//! [`SpeculumFrame::problems`](crate::SpeculumFrame::problems), and the
//! plugin logs it (`warn!`) the first frame it appears, never again.

use std::collections::HashSet;

use bevy::prelude::*;

use crate::mirror::MirrorMeshError;
use crate::occluder::OccluderError;
use crate::portal::PortalMeshError;

/// Why the plugin planned nothing this frame, or left a mirror out.
#[derive(Clone, Debug, PartialEq)]
pub enum SpeculumProblem {
    /// There is no active 3D camera besides the plugin's own.
    NoCamera,
    /// Several active 3D cameras and none marked
    /// [`SpeculumCamera`](crate::SpeculumCamera).
    UnmarkedCameras {
        /// The active 3D cameras.
        active: usize,
    },
    /// The main camera's projection is not a reversed-Z perspective.
    NotPerspective,
    /// The core's planner refused the camera or the settings.
    Planning(speculum::plan::PlanError),
    /// A mirror entity's mesh makes no mirror: the entity is left out of
    /// the plan, the other mirrors are drawn.
    MirrorLeftOut {
        /// The mirror entity.
        entity: Entity,
        /// What is wrong with its mesh.
        error: MirrorMeshError,
    },
    /// A [`Portal`](crate::Portal) entity makes no portal: it is left out
    /// of the plan (drawn black), and so are the portals that lead to it.
    PortalLeftOut {
        /// The portal entity.
        entity: Entity,
        /// What is wrong with it.
        error: PortalMeshError,
    },
    /// An [`Occluder`](crate::Occluder) entity makes no occluder: it is
    /// left out of the plan (which then prunes less, never wrongly).
    OccluderLeftOut {
        /// The occluder entity.
        entity: Entity,
        /// What is wrong with it.
        error: OccluderError,
    },
}

impl SpeculumProblem {
    /// Whether the problem keeps the whole frame from being planned (the
    /// others leave one entity out).
    pub fn stops_planning(&self) -> bool {
        !matches!(
            self,
            SpeculumProblem::MirrorLeftOut { .. }
                | SpeculumProblem::PortalLeftOut { .. }
                | SpeculumProblem::OccluderLeftOut { .. }
        )
    }
}

impl core::fmt::Display for SpeculumProblem {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SpeculumProblem::NoCamera => f.write_str("no active 3D camera to plan for"),
            SpeculumProblem::UnmarkedCameras { active } => write!(
                f,
                "{active} active 3D cameras and none marked SpeculumCamera: mark the one that sees the mirrors"
            ),
            SpeculumProblem::NotPerspective => f.write_str(
                "the main camera's projection is not a reversed-Z perspective (Bevy's \
                 PerspectiveProjection or speculum_bevy::ScenePerspective)",
            ),
            SpeculumProblem::Planning(e) => write!(f, "planning failed: {e}"),
            SpeculumProblem::MirrorLeftOut { entity, error } => {
                write!(f, "mirror entity {entity} is left out: {error}")
            }
            SpeculumProblem::PortalLeftOut { entity, error } => {
                write!(f, "portal entity {entity} is left out: {error}")
            }
            SpeculumProblem::OccluderLeftOut { entity, error } => {
                write!(f, "occluder entity {entity} is left out: {error}")
            }
        }
    }
}

impl std::error::Error for SpeculumProblem {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SpeculumProblem::Planning(e) => Some(e),
            SpeculumProblem::MirrorLeftOut { error, .. } => Some(error),
            SpeculumProblem::PortalLeftOut { error, .. } => Some(error),
            SpeculumProblem::OccluderLeftOut { error, .. } => Some(error),
            _ => None,
        }
    }
}

/// The problems logged so far: each message once, the first frame it
/// appears.
#[derive(Default)]
pub(crate) struct ProblemLog {
    logged: HashSet<String>,
}

impl ProblemLog {
    /// Logs those of `problems` not logged before; returns how many.
    pub(crate) fn report(&mut self, problems: &[SpeculumProblem]) -> usize {
        let mut new = 0;
        for problem in problems {
            let message = problem.to_string();
            if !self.logged.contains(&message) {
                warn!("speculum: {message}");
                self.logged.insert(message);
                new += 1;
            }
        }
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn left_out(index: u32) -> SpeculumProblem {
        SpeculumProblem::MirrorLeftOut {
            entity: Entity::from_raw_u32(index).unwrap(),
            error: MirrorMeshError::NotTriangles,
        }
    }

    /// A problem is logged the first frame it appears; one seen before is
    /// not, however often it comes back, and a new one is.
    #[test]
    fn each_problem_logged_once() {
        let mut log = ProblemLog::default();
        assert_eq!(log.report(&[SpeculumProblem::NoCamera, left_out(3)]), 2);
        assert_eq!(log.report(&[SpeculumProblem::NoCamera, left_out(3)]), 0);
        // Another entity with the same error is another problem.
        assert_eq!(log.report(&[left_out(3), left_out(4)]), 1);
        assert_eq!(log.report(&[]), 0);
    }

    /// A mirror or an occluder left out still leaves a plan; every other
    /// problem stops it.
    #[test]
    fn which_problems_stop_planning() {
        assert!(!left_out(1).stops_planning());
        let occluder = SpeculumProblem::OccluderLeftOut {
            entity: Entity::from_raw_u32(2).unwrap(),
            error: OccluderError::NoVolume,
        };
        assert!(!occluder.stops_planning());
        assert!(
            occluder
                .to_string()
                .ends_with("is left out: the occluder's world box is flat or not finite")
        );
        for stopping in [
            SpeculumProblem::NoCamera,
            SpeculumProblem::UnmarkedCameras { active: 2 },
            SpeculumProblem::NotPerspective,
            SpeculumProblem::Planning(speculum::plan::PlanError::InvalidBudget),
        ] {
            assert!(stopping.stops_planning(), "{stopping}");
        }
    }

    /// The messages name what to do, and the core's error is the source.
    #[test]
    fn messages() {
        assert_eq!(
            SpeculumProblem::UnmarkedCameras { active: 3 }.to_string(),
            "3 active 3D cameras and none marked SpeculumCamera: mark the one that sees the mirrors"
        );
        let planning = SpeculumProblem::Planning(speculum::plan::PlanError::InvalidCamera);
        assert_eq!(
            planning.to_string(),
            "planning failed: the camera has no view volume"
        );
        assert!(std::error::Error::source(&planning).is_some());
        assert!(
            left_out(7)
                .to_string()
                .ends_with("is left out: the mesh is not a triangle list")
        );
    }
}
