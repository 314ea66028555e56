//! A Bevy app with the three dependency lines of speculum-bevy's README,
//! resolved fresh: Bevy's `Vec3` goes into the core and Bevy's `Mat4`
//! comes back (one glam for both), and the plugin renders SCENE headless
//! in agreement with the reference tracer.
//!
//! ```text
//! fresh-bevy-app SCENE.json     exit 0: both hold; 1: a message says what failed
//! ```

use std::process::ExitCode;

use bevy::math::{Mat4, Vec3};
use speculum_bevy::speculum_scene::Scene;
use speculum_bevy::speculum_scene::compare::{Reference, TOLERANCE};

fn main() -> ExitCode {
    match run() {
        Ok(summary) => {
            println!("fresh-bevy-app: {summary}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("fresh-bevy-app: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<String, String> {
    // Bevy's types in and out of the core: this compiles only when the
    // core's glam is Bevy's.
    let plane = speculum::Plane::from_point_normal(Vec3::Y, Vec3::Y).ok_or("the plane y = 1")?;
    let reflection: Mat4 = speculum::reflection_matrix(&plane);
    let image_of = reflection.transform_point3(Vec3::new(3.0, 5.0, -4.0));
    if image_of != Vec3::new(3.0, -3.0, -4.0) {
        return Err(format!("the mirror y = 1 maps (3, 5, -4) to {image_of}, not (3, -3, -4)"));
    }

    let path = std::env::args().nth(1).ok_or("usage: fresh-bevy-app SCENE.json")?;
    let mut scene = Scene::load(&path).map_err(|e| e.to_string())?;
    scene.camera.width = 160;
    scene.camera.height = 120;
    let report = speculum_bevy::render_scene(&scene, &speculum_bevy::HeadlessOptions::default())
        .map_err(|e| format!("{path}: {e}"))?;
    let reference = Reference::trace(&scene);
    let agreement = reference.agreement(|x, y| report.image.rgb_at(x, y), TOLERANCE);
    agreement.check().map_err(|e| format!("{path} against the tracer: {e}"))?;
    Ok(format!(
        "Bevy's Vec3 in and Mat4 out of the core; {path} at 160x120, {} reflection passes: {}",
        report.frame.passes_drawn,
        agreement.summary()
    ))
}
