//! Random scenes rendered by the GPU and compared with the CPU reference
//! tracer away from edges: scenes nobody chose, so that the renderer is
//! checked against the scene format's definition rather than against the
//! example scenes. Two families: sphere mirrors (convex and concave), water
//! and planar mirrors (the default method, and ray casting in the texture
//! technique); and planar mirrors only, rectangles and convex polygons up to
//! four bounces, in every technique, plain and (a third family) with random
//! magnification offsets; and rooms with portal pairs, portal chains and
//! mirrors, in every technique.
//!
//! The generator is a fixed-seed xorshift (the same scenes every run; set
//! `SPECULUM_RANDOM_SEED` to try others). Each scene is built as JSON and
//! goes through the same validation as a file.

mod common;

use common::reference::{Reference, backends};
use speculum::glam::Vec3;
use speculum_scene::trace::SurfaceId;
use speculum_scene::{Scene, Tracer};
use speculum_wgpu::{CurvedMethod, CurvedOptions, RenderOptions, Renderer, Technique};

const SCENES: usize = 24;
const DEFAULT_CURVED_SEED: u64 = 0x5eed_c0de_2026_1215;
const DEFAULT_PLANAR_SEED: u64 = 0x91a4_a12d_2026_1215;
const DEFAULT_MAGNIFY_SEED: u64 = 0x3a61_f1ed_2026_1217;
const DEFAULT_PORTAL_SEED: u64 = 0x9047_a15e_2026_1224;
const WIDTH: u32 = 64;
const HEIGHT: u32 = 48;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn vec(&mut self, lo: [f32; 3], hi: [f32; 3]) -> String {
        format!(
            "[{}, {}, {}]",
            self.range(lo[0], hi[0]),
            self.range(lo[1], hi[1]),
            self.range(lo[2], hi[2])
        )
    }
    fn color(&mut self) -> String {
        self.vec([0.1; 3], [1.0; 3])
    }
}

/// One random scene: a camera looking at the origin region, 1 to 4 boxes
/// and spheres; with `curved`, up to 2 sphere mirrors (sometimes a concave
/// dome round everything), sometimes a water surface and up to 2 planar
/// rectangles facing the middle, max_bounces 0 to 4; without, 1 to 4 planar
/// mirrors facing the middle (rectangles, triangles and regular pentagons),
/// max_bounces 1 to 4. Unlit or lambert.
fn scene(rng: &mut Rng, k: usize, curved: bool, magnify: bool) -> Scene {
    let mut objects = Vec::new();
    for _ in 0..1 + rng.below(4) {
        let at = rng.vec([-2.0, -0.5, -2.0], [2.0, 1.5, 1.0]);
        let color = rng.color();
        if rng.below(2) == 0 {
            let half = rng.vec([0.15; 3], [0.7; 3]);
            objects.push(format!(
                r#"{{"kind": "box", "center": {at}, "half_extents": {half}, "color": {color}}}"#
            ));
        } else {
            let r = rng.range(0.2, 0.7);
            objects.push(format!(
                r#"{{"kind": "sphere", "center": {at}, "radius": {r}, "color": {color}}}"#
            ));
        }
    }
    for _ in 0..if curved { rng.below(3) } else { 0 } {
        let at = rng.vec([-1.5, 0.0, -1.5], [1.5, 1.2, 0.5]);
        let r = rng.range(0.3, 0.9);
        let reflectance = rng.vec([0.5; 3], [1.0; 3]);
        objects.push(format!(
            r#"{{"kind": "sphere_mirror", "center": {at}, "radius": {r}, "reflectance": {reflectance}}}"#
        ));
    }
    if curved && rng.below(4) == 0 {
        // A dome round the camera and everything else.
        let reflectance = rng.vec([0.5; 3], [1.0; 3]);
        let r = rng.range(9.0, 12.0);
        objects.push(format!(
            r#"{{"kind": "sphere_mirror", "center": [0, 0.5, 0], "radius": {r}, "reflectance": {reflectance}, "concave": true}}"#
        ));
    }
    if curved && rng.below(3) == 0 {
        let y = rng.range(-0.8, -0.3);
        let half = rng.range(1.5, 3.0);
        let ior = rng.range(1.1, 1.6);
        let t = rng.vec([0.5; 3], [1.0; 3]);
        objects.push(format!(
            r#"{{"kind": "water", "center": [0, {y}, 0], "normal": [0, 1, 0], "up": [0, 0, -1], "half_size": [{half}, {half}], "ior": {ior}, "transmittance": {t}}}"#
        ));
    }
    let mut mirrors = Vec::new();
    if curved {
        for _ in 0..rng.below(3) {
            // On a circle of radius 3.5 round the middle, facing it.
            let a = rng.range(0.0, std::f32::consts::TAU);
            let (x, z) = (3.5 * a.cos(), 3.5 * a.sin() - 0.5);
            let y = rng.range(0.0, 1.0);
            let reflectance = rng.vec([0.5; 3], [1.0; 3]);
            let (w, h) = (rng.range(0.8, 2.5), rng.range(0.6, 1.5));
            mirrors.push(format!(
                r#"{{"center": [{x}, {y}, {z}], "normal": [{}, 0.1, {}], "up": [0, 1, 0], "half_size": [{w}, {h}], "reflectance": {reflectance}}}"#,
                -a.cos(),
                -a.sin()
            ));
        }
    } else {
        // A room 6 x 6: each wall (and the floor) a mirror with probability
        // 2/3, slightly tilted, a rectangle, triangle or regular pentagon.
        let walls: [([f32; 3], [f32; 3]); 5] = [
            ([-3.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
            ([3.0, 1.0, 0.0], [-1.0, 0.0, 0.0]),
            ([0.0, 1.0, -3.0], [0.0, 0.0, 1.0]),
            ([0.0, 1.0, 3.0], [0.0, 0.0, -1.0]),
            ([0.0, -0.8, 0.0], [0.0, 1.0, 0.0]),
        ];
        for (c, n) in walls {
            if rng.below(3) == 0 {
                continue;
            }
            let reflectance = rng.vec([0.5; 3], [1.0; 3]);
            let tilt = Vec3::new(
                rng.range(-0.1, 0.1),
                rng.range(-0.1, 0.1),
                rng.range(-0.1, 0.1),
            );
            let normal = Vec3::from(n) + tilt;
            let normal = normal.normalize();
            let up = if n[1] != 0.0 {
                [0.0, 0.0, -1.0]
            } else {
                [0.0, 1.0, 0.0]
            };
            let up = Vec3::from(up);
            let u = (up - normal * up.dot(normal)).normalize();
            let r = u.cross(normal);
            let (w, h) = (rng.range(1.2, 2.9), rng.range(0.8, 1.8));
            let center = Vec3::from(c);
            let sides = [3, 4, 5][rng.below(3) as usize];
            let vertices: Vec<String> = (0..sides)
                .map(|i| {
                    // Counter-clockwise about the normal: (r, u) is
                    // right-handed with it; a square's corners at 45 deg.
                    let t = std::f32::consts::TAU * (i as f32 + if sides == 4 { 0.5 } else { 0.0 })
                        / sides as f32;
                    let p = center + r * (w * t.cos()) + u * (h * t.sin());
                    format!("[{}, {}, {}]", p.x, p.y, p.z)
                })
                .collect();
            // The magnification trick, either way, up to half a metre.
            let trick = if magnify {
                format!(r#", "magnify": {}"#, rng.range(-0.5, 0.5))
            } else {
                String::new()
            };
            mirrors.push(format!(
                r#"{{"vertices": [{}], "reflectance": {reflectance}{trick}}}"#,
                vertices.join(", ")
            ));
        }
    }
    let eye = if curved {
        rng.vec([-3.0, 0.8, 3.0], [3.0, 3.0, 6.0])
    } else {
        rng.vec([-2.0, 0.3, -2.0], [2.0, 2.0, 2.0])
    };
    let target = if curved {
        rng.vec([-0.5, 0.0, -1.0], [0.5, 0.8, 0.0])
    } else {
        rng.vec([-2.5, -0.5, -2.5], [2.5, 1.5, 2.5])
    };
    let fov = rng.range(40.0, 80.0);
    let background = rng.color();
    let bounces = if curved {
        rng.below(5)
    } else {
        1 + rng.below(4)
    };
    let shading = if rng.below(2) == 0 {
        r#""shading": "unlit""#.to_owned()
    } else {
        let l = rng.vec([-1.0, 0.3, -1.0], [1.0, 1.0, 1.0]);
        let ambient = rng.range(0.1, 0.5);
        format!(
            r#""shading": "lambert", "light": {{"direction_to_light": {l}, "ambient": {ambient}}}"#
        )
    };
    let json = format!(
        r#"{{"camera": {{"eye": {eye}, "target": {target}, "up": [0, 1, 0], "fov_y_deg": {fov},
              "near": 0.1, "far": 100, "width": {WIDTH}, "height": {HEIGHT}}},
             "background": {background}, "max_bounces": {bounces}, {shading},
             "objects": [{}], "mirrors": [{}]}}"#,
        objects.join(", "),
        mirrors.join(", ")
    );
    Scene::from_json_str(&json, &format!("random-{k}.json"))
        .unwrap_or_else(|e| panic!("random scene {k} is invalid: {e}\n{json}"))
}

#[test]
fn random_curved_scenes_match_the_tracer() {
    let seed = std::env::var("SPECULUM_RANDOM_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_CURVED_SEED);
    eprintln!("SPECULUM_RANDOM_SEED={seed}");
    let mut rng = Rng(seed.max(1));
    let scenes: Vec<Scene> = (0..SCENES)
        .map(|k| scene(&mut rng, k, true, false))
        .collect();
    let curved = scenes
        .iter()
        .filter(|s| !s.sphere_mirrors.is_empty() || !s.water.is_empty())
        .count();
    assert!(
        curved >= SCENES / 2,
        "only {curved} scenes have curved surfaces"
    );
    // What the scenes exercise, from the tracer's paths through the pixel
    // centres: curved surfaces, and curved and planar mirrors on one path.
    let (mut via_curved, mut mixed, mut concave) = (0usize, 0usize, 0usize);
    for scene in &scenes {
        let tracer = Tracer::new(scene);
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let path = tracer.trace_pixel(x, y).bounces;
                let curved_here = path
                    .iter()
                    .any(|b| matches!(b.surface, SurfaceId::SphereMirror(_) | SurfaceId::Water(_)));
                via_curved += usize::from(curved_here);
                mixed += usize::from(
                    curved_here
                        && path
                            .iter()
                            .any(|b| matches!(b.surface, SurfaceId::Mirror(_))),
                );
                concave += usize::from(path.iter().any(|b| {
                    matches!(b.surface, SurfaceId::SphereMirror(i) if scene.sphere_mirrors[i].concave)
                }));
            }
        }
    }
    eprintln!(
        "pixels via curved surfaces: {via_curved}, with planar mirrors too: {mixed}, via a concave \
         mirror: {concave}"
    );
    // Measured 15767, 592 and 10982 with the default seed (the bounds hold
    // the default scenes to that); other seeds are for exploring, and may
    // exercise less.
    if seed == DEFAULT_CURVED_SEED {
        assert!(via_curved > 5000 && mixed > 200 && concave > 1000);
    }
    let ray_cast = CurvedOptions {
        method: CurvedMethod::RayCast,
        ..CurvedOptions::default()
    };
    for (backend, ctx) in backends("random curved scenes") {
        let mut renderer = Renderer::new(&ctx).unwrap();
        for (k, scene) in scenes.iter().enumerate() {
            let reference = Reference::trace(scene);
            for (label, technique, method) in [
                ("default", Technique::Stencil, CurvedOptions::default()),
                ("texture-ray-cast", Technique::Texture, ray_cast),
            ] {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                let out =
                    speculum_wgpu::render_scene_curved(&mut renderer, scene, &options, &method)
                        .unwrap_or_else(|e| panic!("random-{k} {backend} {label}: {e}"));
                reference.check(&format!("random-{k}-{backend}-{label}"), &out.image);
            }
        }
    }
}

#[test]
fn random_planar_scenes_match_the_tracer_in_every_technique() {
    check_planar(DEFAULT_PLANAR_SEED, false, "planar");
}

/// The same rooms with every mirror magnifying or minifying (a random
/// `magnify` in [-0.5, 0.5]).
#[test]
fn random_magnifying_scenes_match_the_tracer_in_every_technique() {
    check_planar(DEFAULT_MAGNIFY_SEED, true, "magnify");
}

/// Random planar rooms from `default_seed` (or `SPECULUM_RANDOM_SEED`),
/// each compared with the tracer in every technique on every backend.
fn check_planar(default_seed: u64, magnify: bool, name: &str) {
    let seed = std::env::var("SPECULUM_RANDOM_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default_seed);
    eprintln!("SPECULUM_RANDOM_SEED={seed}");
    let mut rng = Rng(seed.max(1));
    let scenes: Vec<Scene> = (0..SCENES)
        .map(|k| scene(&mut rng, k, false, magnify))
        .collect();
    // What they exercise: pixels that see a mirror, and that see one in
    // another.
    let (mut reflected, mut deeper) = (0usize, 0usize);
    for scene in &scenes {
        let tracer = Tracer::new(scene);
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let n = tracer.trace_pixel(x, y).bounces.len();
                reflected += usize::from(n >= 1);
                deeper += usize::from(n >= 2);
            }
        }
    }
    eprintln!("pixels seeing a mirror: {reflected}, a mirror in a mirror: {deeper}");
    // Measured 9676 and 888 with the planar default seed, 14479 and 1381
    // with the magnifying one.
    if seed == default_seed {
        assert!(reflected > 5000 && deeper > 400);
    }
    render_every_technique(&scenes, name);
}

/// Renders each of `scenes` in every technique on every backend and
/// compares it with the tracer; background-fill and clip-planes may refuse
/// a plan they cannot draw, the others must not.
fn render_every_technique(scenes: &[Scene], name: &str) {
    for (backend, ctx) in backends(&format!("random {name} scenes")) {
        let mut renderer = Renderer::new(&ctx).unwrap();
        for (k, scene) in scenes.iter().enumerate() {
            let reference = Reference::trace(scene);
            for technique in Technique::ALL {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                match speculum_wgpu::render_scene_with(&mut renderer, scene, &options) {
                    Ok(out) => {
                        reference.check(
                            &format!("random-{name}-{k}-{backend}-{}", technique.name()),
                            &out.image,
                        );
                    }
                    // The restricted techniques may refuse a plan they
                    // cannot draw (several levels, overlapping siblings);
                    // the general ones must not.
                    Err(speculum_wgpu::GpuError::TechniqueNotApplicable { reason, .. })
                        if matches!(technique, Technique::Background | Technique::ClipPlanes) =>
                    {
                        eprintln!(
                            "random-{name}-{k} {backend}: {} refused: {reason}",
                            technique.name()
                        );
                    }
                    Err(e) => panic!("random-{name}-{k} {backend} {}: {e}", technique.name()),
                }
            }
        }
    }
}

/// A random room with portals: 1 to 4 boxes and spheres, one or two pairs
/// of portals (each pair leading both ways, or, with three portals, a
/// one-way chain a -> b -> c -> a), each on its own wall or the floor, and
/// up to two mirrors on the walls left, max_bounces 1 to 4.
fn portal_scene(rng: &mut Rng, k: usize) -> Scene {
    let mut objects = Vec::new();
    for _ in 0..1 + rng.below(4) {
        let at = rng.vec([-2.0, -0.5, -2.0], [2.0, 1.5, 1.0]);
        let color = rng.color();
        if rng.below(2) == 0 {
            let half = rng.vec([0.15; 3], [0.7; 3]);
            objects.push(format!(
                r#"{{"kind": "box", "center": {at}, "half_extents": {half}, "color": {color}}}"#
            ));
        } else {
            let r = rng.range(0.2, 0.7);
            objects.push(format!(
                r#"{{"kind": "sphere", "center": {at}, "radius": {r}, "color": {color}}}"#
            ));
        }
    }
    // The walls of a 6 x 6 room and its floor, shuffled: portals take the
    // first, mirrors the next.
    let mut walls: Vec<([f32; 3], [f32; 3])> = vec![
        ([-3.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
        ([3.0, 1.0, 0.0], [-1.0, 0.0, 0.0]),
        ([0.0, 1.0, -3.0], [0.0, 0.0, 1.0]),
        ([0.0, 1.0, 3.0], [0.0, 0.0, -1.0]),
        ([0.0, -0.8, 0.0], [0.0, 1.0, 0.0]),
    ];
    for i in (1..walls.len()).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        walls.swap(i, j);
    }
    let up_of = |n: [f32; 3]| {
        if n[1] != 0.0 {
            "[0, 0, -1]"
        } else {
            "[0, 1, 0]"
        }
    };
    // 2 portals (a pair), 3 (a chain) or 4 (two pairs).
    let count = 2 + rng.below(3) as usize;
    let (w, h) = (rng.range(0.6, 1.6), rng.range(0.5, 1.2));
    let (w2, h2) = (rng.range(0.6, 1.6), rng.range(0.5, 1.2));
    let mut portals = Vec::new();
    for (i, (c, n)) in walls.iter().take(count).enumerate() {
        let to = match count {
            3 => (i + 1) % 3,
            _ => i ^ 1,
        };
        // Two pairs may differ in size; a pair (or the chain) shares one.
        let (hw, hh) = if count == 4 && i >= 2 {
            (w2, h2)
        } else {
            (w, h)
        };
        // Along the wall, away from its centre by up to a metre.
        let shift = Vec3::from(*n).cross(Vec3::Y).normalize_or(Vec3::X) * rng.range(-1.0, 1.0);
        let center = Vec3::from(*c) + shift;
        let t = rng.vec([0.6; 3], [1.0; 3]);
        portals.push(format!(
            r#"{{"id": "p{i}", "center": [{}, {}, {}], "normal": {:?}, "up": {}, "half_size": [{hw}, {hh}], "to": "p{to}", "transmittance": {t}}}"#,
            center.x,
            center.y,
            center.z,
            n,
            up_of(*n)
        ));
    }
    let mut mirrors = Vec::new();
    for (c, n) in walls.iter().skip(count).take(rng.below(3) as usize) {
        let reflectance = rng.vec([0.5; 3], [1.0; 3]);
        let (mw, mh) = (rng.range(1.0, 2.5), rng.range(0.6, 1.5));
        mirrors.push(format!(
            r#"{{"center": {c:?}, "normal": {n:?}, "up": {}, "half_size": [{mw}, {mh}], "reflectance": {reflectance}}}"#,
            up_of(*n)
        ));
    }
    let eye = rng.vec([-2.0, 0.3, -2.0], [2.0, 2.0, 2.0]);
    let target = rng.vec([-2.5, -0.5, -2.5], [2.5, 1.5, 2.5]);
    let fov = rng.range(40.0, 80.0);
    let background = rng.color();
    let bounces = 1 + rng.below(4);
    let shading = if rng.below(2) == 0 {
        r#""shading": "unlit""#.to_owned()
    } else {
        let l = rng.vec([-1.0, 0.3, -1.0], [1.0, 1.0, 1.0]);
        let ambient = rng.range(0.1, 0.5);
        format!(
            r#""shading": "lambert", "light": {{"direction_to_light": {l}, "ambient": {ambient}}}"#
        )
    };
    let json = format!(
        r#"{{"camera": {{"eye": {eye}, "target": {target}, "up": [0, 1, 0], "fov_y_deg": {fov},
              "near": 0.1, "far": 100, "width": {WIDTH}, "height": {HEIGHT}}},
             "background": {background}, "max_bounces": {bounces}, {shading},
             "objects": [{}], "mirrors": [{}], "portals": [{}]}}"#,
        objects.join(", "),
        mirrors.join(", "),
        portals.join(", ")
    );
    Scene::from_json_str(&json, &format!("random-portals-{k}.json"))
        .unwrap_or_else(|e| panic!("random portal scene {k} is invalid: {e}\n{json}"))
}

/// Random rooms with portal pairs and chains, and mirrors, in every
/// technique on every backend.
#[test]
fn random_portal_scenes_match_the_tracer_in_every_technique() {
    let seed = std::env::var("SPECULUM_RANDOM_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_PORTAL_SEED);
    eprintln!("SPECULUM_RANDOM_SEED={seed}");
    let mut rng = Rng(seed.max(1));
    let scenes: Vec<Scene> = (0..SCENES).map(|k| portal_scene(&mut rng, k)).collect();
    // What they exercise: pixels through a portal, through one and a
    // mirror on one path, and through two passages.
    let (mut through, mut mixed, mut twice) = (0usize, 0usize, 0usize);
    for scene in &scenes {
        let tracer = Tracer::new(scene);
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let path = tracer.trace_pixel(x, y).bounces;
                let passages = path
                    .iter()
                    .filter(|b| matches!(b.surface, SurfaceId::Portal(_)))
                    .count();
                through += usize::from(passages >= 1);
                twice += usize::from(passages >= 2);
                mixed += usize::from(
                    passages >= 1
                        && path
                            .iter()
                            .any(|b| matches!(b.surface, SurfaceId::Mirror(_))),
                );
            }
        }
    }
    eprintln!(
        "pixels through a portal: {through}, through a portal and a mirror: {mixed}, through \
         two passages: {twice}"
    );
    // Measured 9472, 1527 and 738 with the default seed.
    if seed == DEFAULT_PORTAL_SEED {
        assert!(through > 5000 && mixed > 800 && twice > 400);
    }
    render_every_technique(&scenes, "portals");
}
