//! speculum's mirrors drawn into a program's own wgpu device and texture.
//!
//! ```text
//! cargo run -p speculum-wgpu --example own_device [SCENE.json] [OUT.png]
//! ```
//!
//! The program makes its own instance, adapter, device and texture, as an
//! engine would; hands the device to `GpuContext::from_existing`; prepares
//! the scene once; then draws a few frames with a camera that orbits the
//! scene's target, each recorded into the program's own command encoder;
//! and writes the last frame to a PNG (default `own_device.png`). Without a
//! scene file it draws the workspace's demo scene (`scenes/demo.json`).

use std::path::PathBuf;
use std::process::ExitCode;

use speculum::glam::{Quat, Vec3};
use speculum_scene::Scene;
use speculum_wgpu::{FrameCamera, FrameTarget, GpuContext, RenderOptions, Renderer, read_texture};

/// Frames drawn, and the angle the camera turns between two of them.
const FRAMES: u32 = 8;
const STEP_DEG: f32 = 4.0;

fn main() -> ExitCode {
    match run() {
        Ok(path) => {
            println!("wrote {}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<PathBuf, Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let scene_path = args.next().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/demo.json")
    });
    let out = args
        .next()
        .map_or_else(|| PathBuf::from("own_device.png"), PathBuf::from);
    let scene = Scene::load(&scene_path)?;

    // The program's own device, as an engine makes it.
    // WGPU_BACKEND=vulkan|gl picks the API, as for speculum itself.
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| format!("no graphics adapter ({e}); {}", speculum_wgpu::INSTALL_HINT))?;
    // Float depth and clip distances are used where the adapter has them.
    let wanted = wgpu::Features::DEPTH32FLOAT_STENCIL8 | wgpu::Features::CLIP_DISTANCES;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("own_device example"),
        required_features: wanted & adapter.features(),
        required_limits: adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))?;
    let (width, height) = (scene.camera.width, scene.camera.height);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("own_device frame"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());

    // speculum on that device: prepare once, draw every frame.
    let ctx = GpuContext::from_existing(device.clone(), queue.clone(), Some(&adapter));
    let mut renderer = Renderer::new(&ctx)?;
    let mut prepared = renderer.prepare(&scene)?;
    let c = scene.camera;
    for frame in 0..FRAMES {
        let turn = Quat::from_axis_angle(Vec3::Y, (STEP_DEG * frame as f32).to_radians());
        let eye = c.target + turn * (c.eye - c.target);
        let camera = FrameCamera::look_at(eye, c.target, c.up, c.fov_y_deg, c.near, c.far)?;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("own_device frame"),
        });
        let report = renderer.draw(
            &mut encoder,
            &mut prepared,
            &FrameTarget::new(&view),
            &camera,
            &RenderOptions::default(),
        )?;
        queue.submit([encoder.finish()]);
        println!(
            "frame {frame}: eye ({:.2}, {:.2}, {:.2}), {} passes",
            eye.x, eye.y, eye.z, report.passes
        );
    }
    let image = read_texture(&ctx, &texture)?;
    speculum_scene::write_rgb8_png(&out, width, height, &image.to_rgb())?;
    Ok(out)
}
