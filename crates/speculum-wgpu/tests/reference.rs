//! Scene images from the wgpu renderer against the CPU reference tracer,
//! on every backend (Vulkan and GL), away from edges (see
//! `common/reference.rs` for the edge definition and the tolerance).

mod common;

use common::reference::{Reference, TOLERANCE, backends, load_scene};
use speculum_wgpu::testing::{Capability, require_or_skip};
use speculum_wgpu::{GpuError, RenderOptions, Technique, render_scene};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;

/// The scenes whose plans the background technique handles: one level of
/// reflections, first-level mirrors apart on screen. The others must be
/// refused with `TechniqueNotApplicable`.
const BACKGROUND_APPLIES: [&str; 20] = [
    "orientation",
    "magnify-pair",
    "behind-mirror",
    "bounce-limit",
    "floor-mirror",
    "crossing-plane",
    "grazing-camera",
    "floor-under-camera",
    "tilted-mirror",
    "shiny-colour",
    "shiny-lambert",
    "shiny-texture",
    "shiny-bounce-limit",
    "huge-ground",
    "concave-dome",
    "water-mirror-bottom",
    "two-sphere-mirrors",
    "sphere-closeup-mirrors",
    "sphere-in-mirror-limit",
    "sphere-mirror-far-eye",
];

/// The scenes whose plans the clip-plane technique refuses (with
/// `TechniqueNotApplicable`): a window cut by its parent into more than 7
/// edges. (Sibling windows that overlap on screen are composed back to
/// front: `overlapping-mirrors`, `overlapping-wall-mirrors`.)
const CLIP_PLANES_REFUSED: [&str; 1] = ["tiny-near"];

/// Scenes checked on Vulkan only. `tiny-near` (near = 1e-7) needs the
/// float depth buffer with reversed Z: on Vulkan it gives 100 %; on wgpu's
/// GL backend the same depth format measured 97.2 % of non-edge pixels (the
/// former 24-bit buffer: about 43 % on Vulkan). The cause is in wgpu's GL
/// path: it does not use `glClipControl` but has naga rewrite every vertex
/// shader's output to GL's -1..1 depth (`gl_Position.z * 2.0 -
/// gl_Position.w`, naga's `WriterFlags::ADJUST_COORDINATE_SPACE`, set
/// unconditionally in wgpu-hal 30's GL device), and GL maps it back with
/// `(z + 1) / 2`: the round trip adds 1 to reversed Z's tiny far depths
/// and so rounds away the float buffer's precision there. Not hidden
/// behind a lower threshold: reported here and in docs/techniques.md.
const VULKAN_ONLY: [&str; 1] = ["tiny-near"];

fn compare(scene_name: &str) {
    let scene = load_scene(scene_name, WIDTH, HEIGHT);
    let reference = Reference::trace(&scene);
    for (backend, ctx) in backends(scene_name) {
        if backend == "gl" && VULKAN_ONLY.contains(&scene_name) {
            eprintln!("SKIPPED: {scene_name} on gl (see VULKAN_ONLY)");
            continue;
        }
        let mut images = Vec::new();
        // Stencil first: the others are compared with its image below.
        for technique in Technique::ALL {
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            let result = render_scene(&ctx, &scene, &options);
            if technique == Technique::ClipPlanes {
                let test = format!("{scene_name} {backend} clip-planes");
                if !require_or_skip(&ctx, Capability::ClipDistances, &test) {
                    assert!(
                        matches!(result, Err(GpuError::MissingFeature { .. })),
                        "{test}: clip-planes without CLIP_DISTANCES must refuse"
                    );
                    continue;
                }
                if CLIP_PLANES_REFUSED.contains(&scene_name) {
                    match result {
                        Err(GpuError::TechniqueNotApplicable { reason, .. }) => {
                            eprintln!("{scene_name}: clip-planes refused: {reason}");
                            continue;
                        }
                        Err(other) => panic!("{scene_name} {backend}: clip-planes failed: {other}"),
                        Ok(_) => panic!("{scene_name} {backend}: clip-planes should refuse"),
                    }
                }
            }
            if technique == Technique::Background && !BACKGROUND_APPLIES.contains(&scene_name) {
                match result {
                    Err(GpuError::TechniqueNotApplicable { reason, .. }) => {
                        eprintln!("{scene_name}: background refused: {reason}");
                        continue;
                    }
                    Err(other) => panic!("{scene_name} {backend}: background failed: {other}"),
                    Ok(out) => panic!(
                        "{scene_name} {backend}: background should refuse, rendered {} passes",
                        out.passes
                    ),
                }
            }
            let out =
                result.unwrap_or_else(|e| panic!("{scene_name} {backend} {technique:?}: {e}"));
            let name = format!("{scene_name}-{backend}-{}", technique.name());
            reference.check(&name, &out.image);
            images.push((technique, out.image));
        }
        // The techniques agree with each other away from edges: every
        // non-edge pixel within the tolerance of the stencil image's.
        let (stencil, rest) = images.split_first().expect("stencil rendered");
        for (technique, image) in rest {
            let mut differ = 0;
            for y in 0..HEIGHT {
                for x in 0..WIDTH {
                    if reference.edge[(y * WIDTH + x) as usize] {
                        continue;
                    }
                    let (a, b) = (stencil.1.pixel(x, y).unwrap(), image.pixel(x, y).unwrap());
                    if (0..3).any(|c| a[c].abs_diff(b[c]) > TOLERANCE) {
                        differ += 1;
                    }
                }
            }
            eprintln!(
                "{scene_name}-{backend}: {technique:?} vs stencil: {differ} non-edge pixels differ"
            );
            assert_eq!(
                differ, 0,
                "{scene_name} {backend}: {technique:?} disagrees with stencil"
            );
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
    overlapping_mirrors_match_the_tracer => "overlapping-mirrors",
    overlapping_wall_mirrors_match_the_tracer => "overlapping-wall-mirrors",
    // The camera inside a box (a room made of one box): its walls are seen
    // from inside, as back faces, which the renderer must not cull; the
    // magenta background must show nowhere.
    camera_inside_a_box_matches_the_tracer => "inside-box",
    // The corridor with far = 5: only primary rays stop at the far plane, so
    // the reflections (virtual eyes up to 23 units away) must not be cut off.
    reflections_reach_past_the_far_plane => "short-far",
    // near = 1e-7 with far = 100: a 24-bit depth buffer cannot order the
    // objects (about 9500 of 16800 pixels wrong); reversed Z in a float
    // depth buffer (DEPTH32FLOAT_STENCIL8, which the CI drivers have) can.
    a_tiny_near_plane_matches_the_tracer => "tiny-near",
    // A ground box of half-extent 1e5 just under a floor mirror: drawn as 2
    // triangles a face, depth interpolation across them hid the mirror (GL:
    // 48 % of non-edge pixels right; Vulkan's float depth alone copes);
    // huge faces are split (scene_adapter::huge_faces_split).
    a_huge_ground_box_matches_the_tracer => "huge-ground",
    // Shiny mirrors: mix * reflectance * reflected + (1 - mix) * S. A colour
    // surface unlit; colour surfaces under lambert on a tilted mirror (plus
    // one seen from behind: black); the marble floor (a 64 x 64 texture);
    // a 4 x 3 texture and a colour surface two bounces deep; and a shiny
    // mirror seen past max_bounces, where only (1 - mix) * S remains.
    shiny_colour_mirror_matches_the_tracer => "shiny-colour",
    shiny_lambert_mirrors_match_the_tracer => "shiny-lambert",
    textured_marble_floor_matches_the_tracer => "shiny-texture",
    shiny_mirrors_two_bounces_deep_match_the_tracer => "shiny-two-bounces",
    shiny_mirror_past_the_bounce_limit_matches_the_tracer => "shiny-bounce-limit",
    // Sphere mirrors and water that the virtual-vertex method refuses,
    // ray cast per pixel (module `raycast`), in every technique: inside a
    // concave mirror (several images of a point, three bounces deep); a
    // convex sphere mirror between two facing planar mirrors (it is seen
    // in their passes and shows them); water over a floor mirror (in,
    // down, back up and out: three bounces); two convex sphere mirrors
    // seeing each other, a concave one seen from outside (black) and a
    // shiny textured floor mirror.
    concave_sphere_mirror_matches_the_tracer => "concave-dome",
    sphere_mirror_between_planar_mirrors_matches_the_tracer => "sphere-between-mirrors",
    // scenes/statue-between-mirrors.json (the glTF statue, as .gltf and as
    // .glb, between two facing mirrors, six bounces) at this test's size.
    gltf_meshes_between_mirrors_match_the_tracer => "gltf-statue",
    water_over_a_mirror_matches_the_tracer => "water-mirror-bottom",
    // The same sphere filling the view: the planar mirrors it shows (the
    // one behind the camera in its middle) cover most of the image.
    planar_mirrors_seen_in_a_sphere_mirror_match_the_tracer => "sphere-closeup-mirrors",
    // two-sphere-mirrors with max_bounces 1: the sphere mirrors seen in the
    // shiny floor show only its surface (their reflection would be the
    // second bounce); seen directly they reflect.
    a_sphere_mirror_in_a_planar_mirror_counts_the_bounce => "sphere-in-mirror-limit",
    // A unit sphere mirror seen from 1000 units away through a 0.24 degree
    // field of view: ray against sphere in f32 must not cancel b^2 against
    // |o - c|^2 (the textbook discriminant gave a black, speckled rim;
    // found by review).
    a_distant_sphere_mirror_matches_the_tracer => "sphere-mirror-far-eye",
    sphere_mirrors_seeing_each_other_match_the_tracer => "two-sphere-mirrors",
    // The lecture's magnification trick (`magnify`): a magnifying and a
    // minifying wall mirror side by side (scenes/magnify.json, one bounce,
    // a wall 0.9 behind the minifying one, which shows up to 0.7 behind
    // it); a magnifying floor mirror with a minifying wall mirror at right
    // angles (two bounces, each mirror in the other); a pair of facing
    // magnifying mirrors three bounces deep, each bounce with its own
    // offset.
    magnifying_and_minifying_mirrors_match_the_tracer => "magnify-pair",
    magnifying_mirrors_two_bounces_deep_match_the_tracer => "magnify-two-bounces",
    facing_magnifying_mirrors_three_bounces_deep_match_the_tracer => "magnify-facing",
    // Two panes of one wall, the left minifying (t = -0.3: its pass keeps
    // what lies up to 0.3 behind the wall's plane, where the right pane is
    // seen from behind, black), the right magnifying (t = 0.3: the left
    // pane is clipped), and a magnifying mirror behind the camera.
    magnifying_panes_of_one_wall_match_the_tracer => "magnify-panes",
}
