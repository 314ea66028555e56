//! Helpers for tests that need a GPU adapter.
//!
//! ```text
//! adapter found                      -> Some(context), the test runs
//! no adapter, SPECULUM_REQUIRE_GPU   -> the test fails (CI sets SPECULUM_REQUIRE_GPU=1)
//!   unset or not "1"
//! no adapter otherwise               -> None, "SKIPPED: no GPU adapter ..." on stderr
//! ```
//!
//! The backend comes from `WGPU_BACKEND` as for [`GpuContext::from_env`].

use crate::gpu::context::{Backend, ContextOptions, GpuContext};

/// The environment variable that turns a missing adapter into a failure.
pub const REQUIRE_GPU_ENV: &str = "SPECULUM_REQUIRE_GPU";

/// Whether `SPECULUM_REQUIRE_GPU=1`.
pub fn gpu_required() -> bool {
    std::env::var(REQUIRE_GPU_ENV).is_ok_and(|v| v.trim() == "1")
}

/// A context for test `test`, or `None` (with a loud note on stderr) when no
/// adapter exists and the GPU is not required.
///
/// # Panics
///
/// When no adapter exists and `SPECULUM_REQUIRE_GPU=1`: that is the point,
/// the test must fail.
pub fn test_context_or_skip(test: &str) -> Option<GpuContext> {
    match GpuContext::from_env() {
        Ok(ctx) => Some(ctx),
        Err(e) if gpu_required() => {
            panic!("{test}: {REQUIRE_GPU_ENV}=1 but no GPU context: {e}")
        }
        Err(e) => {
            eprintln!("SKIPPED: no GPU adapter for {test}: {e}");
            None
        }
    }
}

/// Whether the context has hardware clip distances; prints a loud skip note
/// (or fails under `SPECULUM_REQUIRE_GPU=1` when `required_in_ci`) when not.
///
/// # Panics
///
/// When the feature is missing, `required_in_ci` is set and
/// `SPECULUM_REQUIRE_GPU=1`.
pub fn has_clip_distances_or_skip(ctx: &GpuContext, test: &str, required_in_ci: bool) -> bool {
    if ctx.capabilities().clip_distances {
        return true;
    }
    if required_in_ci && gpu_required() {
        panic!(
            "{test}: the adapter {} lacks CLIP_DISTANCES",
            ctx.describe()
        );
    }
    eprintln!(
        "SKIPPED: {test} needs CLIP_DISTANCES, which {} lacks",
        ctx.describe()
    );
    false
}

/// A context for each of Vulkan and GL that exists here, named by its
/// backend; a missing one fails test `test` under `SPECULUM_REQUIRE_GPU=1`
/// and is a loud skip otherwise.
///
/// # Panics
///
/// When a backend has no adapter and `SPECULUM_REQUIRE_GPU=1`.
pub fn backends_or_skip(test: &str) -> Vec<(&'static str, GpuContext)> {
    let mut out = Vec::new();
    for backend in [Backend::Vulkan, Backend::Gl] {
        let options = ContextOptions {
            backend,
            ..ContextOptions::default()
        };
        match GpuContext::new(&options) {
            Ok(ctx) => out.push((backend.name(), ctx)),
            Err(e) if gpu_required() => {
                panic!(
                    "{test}: {REQUIRE_GPU_ENV}=1 but no {} context: {e}",
                    backend.name()
                )
            }
            Err(e) => eprintln!("SKIPPED: {test} on {}: {e}", backend.name()),
        }
    }
    out
}
