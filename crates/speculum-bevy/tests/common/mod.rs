//! Shared by the GPU tests: whether Vulkan is there, one app at a time,
//! a scene rendered headless on Vulkan.

#![allow(dead_code)]

use std::sync::Mutex;

use bevy::render::settings::Backends;
use speculum_bevy::{HeadlessOptions, HeadlessReport, render_scene};
use speculum_scene::Scene;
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

/// The headless options of the GPU tests: Vulkan, the adapter [`vulkan`]
/// asked for; the rest the defaults.
pub fn on_vulkan() -> HeadlessOptions {
    HeadlessOptions {
        backends: Some(Backends::VULKAN),
        ..HeadlessOptions::default()
    }
}

/// `scene` rendered headless on Vulkan ([`render_scene`] with
/// [`on_vulkan`]).
///
/// # Panics
///
/// When it cannot be rendered, with `name` and why.
pub fn render_on_vulkan(name: &str, scene: &Scene) -> HeadlessReport {
    render_scene(scene, &on_vulkan()).unwrap_or_else(|e| panic!("{name}: {e}"))
}
