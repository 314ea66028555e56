//! The CLI's error: a message for stderr.

use std::fmt;

/// A failure to report on stderr with exit status 1.
#[derive(Debug)]
pub(crate) struct CliError(pub String);

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<speculum_scene::SceneError> for CliError {
    fn from(e: speculum_scene::SceneError) -> CliError {
        CliError(e.to_string())
    }
}

impl From<speculum::plan::PlanError> for CliError {
    fn from(e: speculum::plan::PlanError) -> CliError {
        CliError(format!("cannot plan the reflections: {e}"))
    }
}
