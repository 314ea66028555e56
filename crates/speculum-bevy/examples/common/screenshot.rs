//! `--screenshot FILE`: the window after `frames` frames, written as an
//! 8-bit RGB PNG (the bytes the window shows: sRGB-encoded), then exit.

use std::path::PathBuf;

use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};

/// The file to write, from `--screenshot FILE` among the arguments.
pub fn requested(args: &[String]) -> Option<PathBuf> {
    let i = args.iter().position(|a| a == "--screenshot")?;
    args.get(i + 1).map(PathBuf::from)
}

/// Runs `app`, with the screenshot after 30 frames when the arguments ask
/// for one; the exit code says whether the app ended well.
pub fn run(mut app: App, args: &[String]) -> std::process::ExitCode {
    if let Some(path) = requested(args) {
        add(&mut app, path, 30);
    }
    if app.run().is_success() {
        std::process::ExitCode::SUCCESS
    } else {
        std::process::ExitCode::FAILURE
    }
}

/// Adds the screenshot after `frames` frames.
fn add(app: &mut App, path: PathBuf, frames: u32) {
    app.add_systems(Update, move |mut n: Local<u32>, mut commands: Commands| {
        *n += 1;
        if *n != frames {
            return;
        }
        let path = path.clone();
        commands.spawn(Screenshot::primary_window()).observe(
            move |event: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
                let image = &event.image;
                let Some(data) = image.data.as_ref() else {
                    return;
                };
                let bgra = matches!(
                    image.texture_descriptor.format,
                    TextureFormat::Bgra8Unorm | TextureFormat::Bgra8UnormSrgb
                );
                let rgb: Vec<u8> = data
                    .chunks_exact(4)
                    .flat_map(|p| {
                        if bgra {
                            [p[2], p[1], p[0]]
                        } else {
                            [p[0], p[1], p[2]]
                        }
                    })
                    .collect();
                match speculum_scene::write_rgb8_png(&path, image.width(), image.height(), &rgb) {
                    Ok(()) => {
                        println!("wrote {}", path.display());
                        exit.write(AppExit::Success);
                    }
                    Err(e) => {
                        eprintln!("error: {e}");
                        exit.write(AppExit::error());
                    }
                }
            },
        );
    });
}
