//! Shared by the GPU tests: whether Vulkan is there, one app at a time.

#![allow(dead_code)]

use std::sync::Mutex;

/// One Bevy app at a time: each starts a renderer, and 2 cores are few.
pub static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Whether a Vulkan adapter exists (asked with Bevy's own wgpu before a
/// test starts Bevy, which panics without one). Without one the test says
/// so and passes, unless `SPECULUM_REQUIRE_GPU=1`.
pub fn vulkan() -> bool {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let found =
        bevy::tasks::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
            .is_ok();
    if !found {
        assert!(
            std::env::var("SPECULUM_REQUIRE_GPU").as_deref() != Ok("1"),
            "no Vulkan adapter, and SPECULUM_REQUIRE_GPU=1"
        );
        eprintln!("no Vulkan adapter: the Bevy tracer comparison is skipped");
    }
    found
}
