//! The built-in demo scene: a lit floor mirror between a pair of facing
//! wall mirrors, with a few objects (`scenes/demo.json` in the repository).

use speculum_scene::Scene;

use crate::error::CliError;

/// The demo scene's JSON text. `src/demo.json` is a link to the
/// repository's `scenes/demo.json`, so that the published crate (which
/// holds the linked file's text) builds without the repository.
pub(crate) const DEMO_JSON: &str = include_str!("demo.json");

/// The demo scene, parsed and validated.
pub(crate) fn scene() -> Result<Scene, CliError> {
    Scene::from_json_str(DEMO_JSON, "<built-in demo scene>").map_err(CliError::from)
}
