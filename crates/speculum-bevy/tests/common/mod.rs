//! Shared by the GPU tests: whether Vulkan is there, one app at a time.

#![allow(dead_code)]

use std::sync::Mutex;

use speculum_test_kit::{Need, unavailable};

/// One Bevy app at a time: each starts a renderer, and 2 cores are few.
pub static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Whether a Vulkan adapter exists (asked with Bevy's own wgpu before a
/// test starts Bevy, which panics without one). Without one the test skips
/// loudly, or fails where a GPU is required (`speculum_test_kit::require`).
pub fn vulkan() -> bool {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let found =
        bevy::tasks::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
            .is_ok();
    if !found {
        unavailable(Need::Gpu, "speculum-bevy's GPU tests", "no Vulkan adapter");
    }
    found
}
