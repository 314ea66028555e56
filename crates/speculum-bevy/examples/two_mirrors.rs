//! What a Bevy app does to get recursive mirrors: add `SpeculumPlugin`, put
//! `Mirror` on two meshes. Bevy's own materials and lights; the camera
//! circles between the mirrors.
//!
//! ```text
//! cargo run --release -p speculum-bevy --example two_mirrors [--screenshot FILE]
//! ```
//!
//! `--screenshot FILE` writes the window after 30 frames and exits.

use std::f32::consts::FRAC_PI_2;
use std::process::ExitCode;

#[path = "common/screenshot.rs"]
mod screenshot;

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use speculum_bevy::{
    Mirror, MirrorSurface, SpeculumCamera, SpeculumFrame, SpeculumPlugin, SpeculumSettings,
};

#[derive(Component)]
struct Stats;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut app = App::new();
    app.add_plugins((DefaultPlugins, SpeculumPlugin))
        .insert_resource(SpeculumSettings {
            max_bounces: 6,
            ..default()
        })
        .add_systems(Startup, setup)
        .add_systems(Update, (circle, show_stats));
    screenshot::run(app, &args)
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    // Two 4 x 2.5 mirrors facing each other across z = 0. A Plane3d mesh
    // reflects on its +y side: turned by -90 degrees about x it faces +z.
    let mirror = meshes.add(Plane3d::default().mesh().size(4.0, 2.5));
    commands.spawn((
        Mesh3d(mirror.clone()),
        Transform::from_xyz(0.0, 1.25, -2.5).with_rotation(Quat::from_rotation_x(FRAC_PI_2)),
        Mirror::new(Vec3::splat(0.9)),
    ));
    commands.spawn((
        Mesh3d(mirror),
        Transform::from_xyz(0.0, 1.25, 2.5).with_rotation(Quat::from_rotation_x(-FRAC_PI_2)),
        // A faintly blue glass: 85 % reflection, 15 % of its own colour.
        Mirror {
            reflectance: Vec3::splat(0.95),
            surface: Some(MirrorSurface {
                color: Vec3::new(0.1, 0.2, 0.4),
                mix: 0.85,
            }),
        },
    ));
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(8.0, 8.0))),
        MeshMaterial3d(materials.add(Color::srgb(0.35, 0.3, 0.3))),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Sphere::new(0.4))),
        MeshMaterial3d(materials.add(Color::srgb(1.0, 0.7, 0.1))),
        Transform::from_xyz(0.0, 0.8, 0.0),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Cuboid::new(0.5, 0.5, 0.5))),
        MeshMaterial3d(materials.add(Color::srgb(0.2, 0.4, 1.0))),
        Transform::from_xyz(1.0, 0.25, 0.8),
    ));
    commands.spawn((
        PointLight {
            intensity: 2_000_000.0,
            ..default()
        },
        Transform::from_xyz(0.0, 3.0, 0.0),
    ));
    commands.spawn((
        Camera3d::default(),
        // This build has no tonemapping lookup tables.
        Tonemapping::None,
        Transform::from_xyz(1.5, 1.6, 1.8).looking_at(Vec3::new(0.0, 1.0, -2.5), Vec3::Y),
        SpeculumCamera,
    ));
    commands.spawn((
        Text::new(""),
        Node {
            position_type: PositionType::Absolute,
            top: px(8),
            left: px(8),
            ..default()
        },
        Stats,
    ));
}

/// The camera swings from side to side, looking at the far mirror.
fn circle(time: Res<Time>, mut cameras: Query<&mut Transform, With<SpeculumCamera>>) {
    let x = 1.5 * (0.3 * time.elapsed_secs()).sin();
    for mut transform in &mut cameras {
        *transform =
            Transform::from_xyz(x, 1.6, 1.8).looking_at(Vec3::new(0.0, 1.0, -2.5), Vec3::Y);
    }
}

fn show_stats(frame: Res<SpeculumFrame>, mut text: Query<&mut Text, With<Stats>>) {
    let line = format!(
        "{} reflection passes, {} pruned, {} objects culled from passes",
        frame.passes_drawn,
        frame.pruned.total(),
        frame.culled
    );
    for mut t in &mut text {
        if t.0 != line {
            t.0 = line.clone();
        }
    }
}
