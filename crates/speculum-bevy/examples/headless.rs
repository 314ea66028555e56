//! Renders a speculum scene file with Bevy, without a window, into a PNG.
//!
//! ```text
//! cargo run --release -p speculum-bevy --example headless -- SCENE.json OUT.png
//! ```
//!
//! The scene's camera at the scene's size, its `max_bounces`, no MSAA; the
//! PNG holds `round(clamp(c) * 255)` of each pixel's linear colour (the
//! scene format's rule: no sRGB encoding, no tonemapping), written
//! atomically. Bad input (a missing or invalid scene, a part this crate
//! does not draw, an unwritable output) exits with status 1 and a message.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [scene_path, out] = args.as_slice() else {
        eprintln!("usage: headless SCENE.json OUT.png");
        return ExitCode::from(2);
    };
    match run(scene_path, out) {
        Ok(line) => {
            println!("{line}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Whether wgpu finds an adapter on the backends Bevy will try (Bevy
/// panics without one; this says so instead).
fn adapter_exists() -> bool {
    let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN);
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    bevy::tasks::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default())).is_ok()
}

fn run(scene_path: &str, out: &str) -> Result<String, String> {
    let scene = speculum_scene::Scene::load(scene_path).map_err(|e| e.to_string())?;
    speculum_bevy::check_supported(&scene).map_err(|e| format!("{scene_path}: {e}"))?;
    if !adapter_exists() {
        return Err(
            "no GPU adapter for Bevy (Vulkan; or set WGPU_BACKEND); `speculum render` \
                    and `speculum trace` also draw the scene"
                .into(),
        );
    }
    let report = speculum_bevy::render_scene(&scene, &speculum_bevy::HeadlessOptions::default())
        .map_err(|e| format!("{scene_path}: {e}"))?;
    let image = &report.image;
    image.write_png(out).map_err(|e| e.to_string())?;
    Ok(format!(
        "wrote {out} ({}x{}, {} reflection passes, {} objects culled from passes, steady after {} frames)",
        image.width(),
        image.height(),
        report.frame.passes_drawn,
        report.frame.culled,
        report.frames
    ))
}
