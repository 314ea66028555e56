//! A speculum scene file in a Bevy window: an orbit camera, keys for the
//! number of bounces, and the plugin's account of each frame on screen.
//!
//! ```text
//! cargo run --release -p speculum-bevy --example mirror_room [SCENE.json] [--bare] [--screenshot FILE]
//! ```
//!
//! Drag with the left button to orbit the scene's target, scroll to move
//! closer; 0 to 9 set the number of bounces, + and - change it. Without a
//! scene file, `scenes/mirror-room.json`. `--screenshot FILE` writes the
//! window after 30 frames and exits; `--bare` leaves out the frame's account
//! (the window then shows what `render_scene` renders, sRGB-encoded:
//! `tests/window.rs` compares the two). Colours: Bevy's window is sRGB,
//! so the scene's linear colours are shown sRGB-encoded (lighter than the
//! PNGs of `speculum render`, which store them as they are).

use std::process::ExitCode;

#[path = "common/screenshot.rs"]
mod screenshot;

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy::window::WindowResolution;
use speculum_bevy::{
    SceneObjectMaterial, SpeculumCamera, SpeculumFrame, SpeculumPlugin, SpeculumSettings,
    spawn_scene,
};

/// The scene to spawn, loaded before the app starts.
#[derive(Resource)]
struct SceneFile(speculum_scene::Scene);

/// `--bare`: the scene alone, without the frame's account on screen.
#[derive(Resource)]
struct Bare(bool);

/// The orbit camera's state: the point it turns around and its distance.
#[derive(Component)]
struct Orbit {
    target: Vec3,
    distance: f32,
}

#[derive(Component)]
struct Stats;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // The scene: the first argument that is neither a flag nor the file
    // after `--screenshot`.
    let path = args
        .iter()
        .enumerate()
        .find(|(i, a)| !a.starts_with("--") && (*i == 0 || args[i - 1] != "--screenshot"))
        .map(|(_, a)| a.clone())
        .unwrap_or_else(|| {
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/mirror-room.json").into()
        });
    let bare = args.iter().any(|a| a == "--bare");
    let scene = match speculum_scene::Scene::load(&path) {
        Ok(scene) => scene,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if let Err(e) = speculum_bevy::check_supported(&scene) {
        eprintln!("error: {path}: {e}");
        return ExitCode::FAILURE;
    }
    let (width, height) = (scene.camera.width, scene.camera.height);
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: format!("speculum-bevy: {path}"),
            resolution: WindowResolution::new(width.max(640), height.max(400)),
            ..default()
        }),
        ..default()
    }))
    .add_plugins(SpeculumPlugin)
    .insert_resource(SceneFile(scene))
    .insert_resource(Bare(bare))
    .add_systems(Startup, setup)
    .add_systems(Update, (orbit, bounce_keys, show_stats));
    screenshot::run(app, &args)
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<SceneObjectMaterial>>,
    settings: Res<SpeculumSettings>,
    scene: Res<SceneFile>,
    bare: Res<Bare>,
) {
    let scene = &scene.0;
    // check_supported passed in main.
    let Ok(spawned) = spawn_scene(
        &mut commands,
        &mut meshes,
        &mut materials,
        Some(&settings),
        scene,
    ) else {
        return;
    };
    commands.entity(spawned.camera).insert(Orbit {
        target: scene.camera.target,
        distance: (scene.camera.eye - scene.camera.target).length(),
    });
    if bare.0 {
        return;
    }
    commands.spawn((
        Text::new(""),
        TextFont {
            font_size: FontSize::Px(13.0),
            ..default()
        },
        Node {
            position_type: PositionType::Absolute,
            top: px(8),
            left: px(8),
            ..default()
        },
        Stats,
    ));
}

/// Left drag turns the camera around its target (0.005 rad a pixel), the
/// wheel moves it closer or farther (x 0.9 a notch).
fn orbit(
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    mut cameras: Query<(&mut Transform, &mut Orbit), With<SpeculumCamera>>,
) {
    for (mut transform, mut orbit) in &mut cameras {
        if buttons.pressed(MouseButton::Left) && motion.delta != Vec2::ZERO {
            let (yaw, pitch, _) = transform.rotation.to_euler(EulerRot::YXZ);
            let pitch = (pitch - 0.005 * motion.delta.y).clamp(-1.5, 1.5);
            let yaw = yaw - 0.005 * motion.delta.x;
            transform.rotation = Quat::from_euler(EulerRot::YXZ, yaw, pitch, 0.0);
        }
        if scroll.delta.y != 0.0 {
            orbit.distance *= 0.9f32.powf(scroll.delta.y.signum());
        }
        transform.translation = orbit.target - transform.forward() * orbit.distance;
    }
}

/// 0 to 9 set the bounces, + and - change them.
fn bounce_keys(keys: Res<ButtonInput<KeyCode>>, mut settings: ResMut<SpeculumSettings>) {
    const DIGITS: [KeyCode; 10] = [
        KeyCode::Digit0,
        KeyCode::Digit1,
        KeyCode::Digit2,
        KeyCode::Digit3,
        KeyCode::Digit4,
        KeyCode::Digit5,
        KeyCode::Digit6,
        KeyCode::Digit7,
        KeyCode::Digit8,
        KeyCode::Digit9,
    ];
    for (n, key) in DIGITS.iter().enumerate() {
        if keys.just_pressed(*key) {
            settings.max_bounces = n;
        }
    }
    if keys.just_pressed(KeyCode::Equal) || keys.just_pressed(KeyCode::NumpadAdd) {
        settings.max_bounces = (settings.max_bounces + 1).min(speculum_scene::MAX_BOUNCES as usize);
    }
    if keys.just_pressed(KeyCode::Minus) || keys.just_pressed(KeyCode::NumpadSubtract) {
        settings.max_bounces = settings.max_bounces.saturating_sub(1);
    }
}

fn show_stats(
    frame: Res<SpeculumFrame>,
    settings: Res<SpeculumSettings>,
    time: Res<Time>,
    mut text: Query<&mut Text, With<Stats>>,
) {
    let line = match &frame.plan {
        Some(plan) => format!(
            "max bounces {} (keys 0-9, +, -), {} passes drawn, deepest {}, ideal cost x{:.2}\n\
             pruned: {}\n\
             {} objects culled from passes, {:.1} ms a frame",
            settings.max_bounces,
            frame.passes_drawn,
            plan.max_depth(),
            frame.ideal_ratio(),
            frame.pruned,
            frame.culled,
            1000.0 * time.delta_secs(),
        ),
        None => match frame.planning_problem() {
            Some(problem) => format!("no plan: {problem}"),
            None => "no plan: the camera has no size yet".to_string(),
        },
    };
    for mut t in &mut text {
        if t.0 != line {
            t.0 = line.clone();
        }
    }
}
