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
//!
//! A capability a test needs ([`require_or_skip`]) follows one rule:
//!
//! ```text
//! the device has it                                        -> true, the test runs it
//! it lacks it, SPECULUM_REQUIRE_GPU=1, and CI's adapter     -> the test fails, naming the
//!   for the device's backend offers it (Capability::in_ci)     backend and the capability
//! it lacks it otherwise                                    -> false, "SKIPPED: ..." on stderr
//! ```

use core::fmt;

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

/// A device capability that some tests need.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Capability {
    /// 4x multisampling of the colour and depth-stencil formats
    /// ([`crate::Capabilities::msaa4`]).
    Msaa4,
    /// Sample-rate shading ([`crate::Capabilities::sample_shading`]).
    SampleShading,
    /// Hardware clip distances ([`crate::Capabilities::clip_distances`]).
    ClipDistances,
    /// Multiview render passes ([`crate::Capabilities::multiview`]).
    Multiview,
}

impl Capability {
    /// Every capability here.
    pub const ALL: [Capability; 4] = [
        Capability::Msaa4,
        Capability::SampleShading,
        Capability::ClipDistances,
        Capability::Multiview,
    ];

    /// Whether `ctx` has it.
    pub fn of(self, ctx: &GpuContext) -> bool {
        let caps = ctx.capabilities();
        match self {
            Capability::Msaa4 => caps.msaa4,
            Capability::SampleShading => caps.sample_shading,
            Capability::ClipDistances => caps.clip_distances,
            Capability::Multiview => caps.multiview,
        }
    }

    /// Whether the adapter CI tests on for `backend` offers it, so that
    /// `SPECULUM_REQUIRE_GPU=1` requires it there. CI runs Mesa's software
    /// adapters; what they offer, as this crate's contexts see it (the
    /// tests print it: `capabilities_of_each_backend` in `tests/options.rs`):
    ///
    /// ```text
    ///                        Vulkan: lavapipe   GL: llvmpipe
    /// 4x MSAA                yes                yes
    /// sample-rate shading    yes                yes
    /// clip distances         yes                yes
    /// multiview              no (*)             no
    /// ```
    ///
    /// (*) lavapipe offers it, and a context requests it there only with
    /// [`crate::MultiviewRequest::Always`] (see
    /// [`crate::MultiviewRequest::Auto`]): the tests that draw multiview
    /// on lavapipe ask for it so and require it themselves.
    ///
    /// Other backends (Metal, DX12, a caller's device) require nothing.
    pub fn in_ci(self, backend: wgpu::Backend) -> bool {
        match self {
            Capability::Multiview => false,
            _ => matches!(backend, wgpu::Backend::Vulkan | wgpu::Backend::Gl),
        }
    }
}

impl fmt::Display for Capability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Capability::Msaa4 => "4x MSAA",
            Capability::SampleShading => "sample-rate shading (MULTISAMPLED_SHADING)",
            Capability::ClipDistances => "CLIP_DISTANCES",
            Capability::Multiview => "MULTIVIEW",
        })
    }
}

/// Whether test `test` can use `capability` on `ctx` (see the module
/// docs): `true` when the device has it; without it, a failure under
/// `SPECULUM_REQUIRE_GPU=1` where CI's adapter for the device's backend
/// offers it, else `false` and a loud skip note on stderr.
///
/// # Panics
///
/// When the device lacks a capability that `SPECULUM_REQUIRE_GPU=1`
/// requires on its backend: that is the point, the test must fail.
pub fn require_or_skip(ctx: &GpuContext, capability: Capability, test: &str) -> bool {
    let backend = ctx.adapter_info().map(|info| info.backend);
    match decide(capability.of(ctx), capability, backend, gpu_required()) {
        Decision::Run => true,
        Decision::Fail => panic!(
            "{test}: {REQUIRE_GPU_ENV}=1 requires {capability} on {} (CI's adapter there has \
             it), and {} lacks it",
            backend_name(backend),
            ctx.describe()
        ),
        Decision::Skip => {
            eprintln!(
                "SKIPPED: {test} needs {capability}, which {} lacks",
                ctx.describe()
            );
            false
        }
    }
}

/// What a test does about a capability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Decision {
    Run,
    Skip,
    Fail,
}

/// The rule of [`require_or_skip`]: whether the device `has` `capability`,
/// its `backend` (unknown for a caller's device), and whether a GPU is
/// `required`.
fn decide(
    has: bool,
    capability: Capability,
    backend: Option<wgpu::Backend>,
    required: bool,
) -> Decision {
    if has {
        Decision::Run
    } else if required && backend.is_some_and(|b| capability.in_ci(b)) {
        Decision::Fail
    } else {
        Decision::Skip
    }
}

/// `backend`'s name in messages.
fn backend_name(backend: Option<wgpu::Backend>) -> String {
    match backend {
        Some(wgpu::Backend::Vulkan) => Backend::Vulkan.name().to_owned(),
        Some(wgpu::Backend::Gl) => Backend::Gl.name().to_owned(),
        Some(other) => format!("{other:?}"),
        None => "an unknown backend".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_capability_fails_only_where_ci_offers_it_and_a_gpu_is_required() {
        use Decision::{Fail, Run, Skip};
        let vulkan = Some(wgpu::Backend::Vulkan);
        let gl = Some(wgpu::Backend::Gl);
        let metal = Some(wgpu::Backend::Metal);
        for capability in [
            Capability::Msaa4,
            Capability::SampleShading,
            Capability::ClipDistances,
        ] {
            for backend in [vulkan, gl, metal, None] {
                for required in [false, true] {
                    // Present: always runs.
                    assert_eq!(decide(true, capability, backend, required), Run);
                }
                // Missing and not required: a skip.
                assert_eq!(decide(false, capability, backend, false), Skip);
            }
            // Missing, required, on a backend whose CI adapter has it (the
            // table in `Capability::in_ci`: all three on both): a failure.
            assert_eq!(decide(false, capability, vulkan, true), Fail);
            assert_eq!(decide(false, capability, gl, true), Fail);
            // Nothing is known of Metal's or a caller's adapter.
            assert_eq!(decide(false, capability, metal, true), Skip);
            assert_eq!(decide(false, capability, None, true), Skip);
        }
        // Multiview: no default context of CI's adapters has it.
        for backend in [vulkan, gl] {
            assert_eq!(decide(false, Capability::Multiview, backend, true), Skip);
            assert_eq!(decide(true, Capability::Multiview, backend, true), Run);
        }
    }

    #[test]
    fn capabilities_and_backends_are_named() {
        assert_eq!(Capability::Msaa4.to_string(), "4x MSAA");
        assert!(
            Capability::SampleShading
                .to_string()
                .contains("sample-rate")
        );
        assert_eq!(Capability::ClipDistances.to_string(), "CLIP_DISTANCES");
        assert_eq!(Capability::Multiview.to_string(), "MULTIVIEW");
        assert_eq!(backend_name(Some(wgpu::Backend::Vulkan)), "vulkan");
        assert_eq!(backend_name(Some(wgpu::Backend::Gl)), "gl");
    }
}
