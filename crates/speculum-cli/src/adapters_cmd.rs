//! `speculum adapters`: which GPU adapters `render` (and the GPU image
//! tests) can use, one line per API, asked the way they ask.
//!
//! ```text
//! vulkan: llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu, driver llvmpipe Mesa 22.3.6 (LLVM 15.0.6))
//! gl: none (no GPU adapter for backend `gl` (...); install ...)
//! ```
//!
//! Exit status 0 when at least one adapter exists, 1 when none does.

use speculum_wgpu::{Backend, ContextOptions, GpuContext, INSTALL_HINT};

use crate::command_prelude::CliError;

pub(crate) fn run() -> Result<(), CliError> {
    let mut found = 0;
    for backend in [Backend::Vulkan, Backend::Gl] {
        let options = ContextOptions {
            backend,
            ..ContextOptions::default()
        };
        match GpuContext::new(&options) {
            Ok(ctx) => {
                found += 1;
                println!("{}: {}", backend.name(), ctx.describe());
            }
            Err(e) => println!("{}: none ({e})", backend.name()),
        }
    }
    if found == 0 {
        return Err(CliError(format!(
            "no GPU adapter on Vulkan or GL; {INSTALL_HINT}"
        )));
    }
    Ok(())
}
