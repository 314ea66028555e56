//! Scene images from the wgpu renderer against the CPU reference tracer,
//! on every backend (Vulkan and GL), away from edges (see
//! `common/reference.rs` for the edge definition and the tolerance).

mod common;

use common::reference::{Reference, backends, load_scene};
use speculum_wgpu::{RenderOptions, Technique, render_scene};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

fn techniques_for(scene: &str) -> Vec<Technique> {
    let _ = scene;
    vec![Technique::Stencil]
}

fn compare(scene_name: &str) {
    let scene = load_scene(scene_name, WIDTH, HEIGHT);
    let reference = Reference::trace(&scene);
    for (backend, ctx) in backends(scene_name) {
        for technique in techniques_for(scene_name) {
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let out = render_scene(&ctx, &scene, &options)
                .unwrap_or_else(|e| panic!("{scene_name} {backend} {technique:?}: {e}"));
            let name = format!("{scene_name}-{backend}-{}", technique.name());
            reference.check(&name, &out.image);
        }
    }
}

macro_rules! scene_tests {
    ($($test:ident => $file:literal),* $(,)?) => {
        $(
            #[test]
            fn $test() {
                compare($file);
            }
        )*
    };
}

scene_tests! {
    orientation_matches_the_tracer => "orientation",
    floor_mirror_matches_the_tracer => "floor-mirror",
    mirror_room_matches_the_tracer => "mirror-room",
    corridor_matches_the_tracer => "corridor",
    tilted_mirror_matches_the_tracer => "tilted-mirror",
    object_crossing_the_mirror_plane_matches_the_tracer => "crossing-plane",
    object_behind_the_mirror_matches_the_tracer => "behind-mirror",
    grazing_camera_matches_the_tracer => "grazing-camera",
    three_facing_mirrors_match_the_tracer => "three-mirrors",
    coloured_mirrors_two_bounces_deep_match_the_tracer => "coloured-two-bounces",
    floor_mirror_under_the_camera_matches_the_tracer => "floor-under-camera",
    bounce_limit_shows_black_like_the_tracer => "bounce-limit",
}
