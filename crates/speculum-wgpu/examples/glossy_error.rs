//! The error of the texture technique's glossy mirrors against the
//! reference tracer, on the mirrors' pixels, beside a fixed-radius blur of
//! the same average width (the usual approach): the table in
//! docs/techniques.md, "Glossy mirrors" (about two minutes on two cores in
//! the workspace's dev profile, which optimises).
//!
//! ```text
//! cargo run -p speculum-wgpu --example glossy_error -- [--size W H] [--paths N]
//!     [--convergence] [--write DIR]
//! ```
//!
//! For each scene (scenes/floor-mirror.json, mirror-room.json, glossy.json)
//! and roughness (0.05, 0.1, 0.2, 0.3, 0.5; every mirror of the scene set to
//! it), at W x H (160 x 120):
//!
//! ```text
//! mirror pixels   those whose primary ray meets a mirror first (the tracer's mirror_path)
//! reference       the tracer, one ray per pixel centre, N paths per glossy pixel (1024), seed 0
//! lobe            the texture technique (GlossyFilter::Lobe, the default)
//! width           the lobe's width at each mirror pixel: the weighted mean distance of 16 point
//!                 taps from the pixel, in pixels (GlossyFilter::Width), averaged over the mirror
//!                 pixels: w
//! fixed           a disc of 64 points, radius 3 w / 2 pixels (whose mean distance from its
//!                 centre is w), unweighted (GlossyFilter::FixedRadius): the usual approach
//! best fixed      the disc radius of the best PSNR among 0.5, 1, 2, 4, ... 64 pixels and 3 w / 2
//!                 (an oracle no renderer has: the fixed blur at its best)
//! MAE             mean |gpu - reference| over the mirror pixels' channels, in 8-bit levels
//! PSNR            10 log10(255^2 / mean squared difference), same pixels, dB
//! ```
//!
//! `--convergence` first says how far the reference is from one with four
//! times the paths (seed 1: independent points), on glossy.json at each
//! roughness. `--write DIR` writes every image as PNG.

use std::path::{Path, PathBuf};

use speculum_scene::compare::{self, masked_error as error};
use speculum_scene::{Rgba8Image, Scene, TraceOptions};
use speculum_wgpu::low_level::GlossyFilter;
use speculum_wgpu::{GpuContext, GpuError, RenderOptions, Renderer, Technique, render_prepared};

const SCENES: [&str; 3] = ["floor-mirror", "mirror-room", "glossy"];
const ROUGHNESS: [f32; 5] = [0.05, 0.1, 0.2, 0.3, 0.5];

struct Args {
    size: (u32, u32),
    paths: u32,
    convergence: bool,
    write: Option<PathBuf>,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        size: (160, 120),
        paths: 1024,
        convergence: false,
        write: None,
    };
    let mut it = std::env::args().skip(1);
    let number = |v: Option<String>, what: &str| -> Result<u32, String> {
        v.and_then(|v| v.parse().ok())
            .filter(|&n| n > 0)
            .ok_or_else(|| format!("{what} takes a positive integer"))
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "--size" => args.size = (number(it.next(), "--size")?, number(it.next(), "--size")?),
            "--paths" => args.paths = number(it.next(), "--paths")?,
            "--convergence" => args.convergence = true,
            "--write" => args.write = Some(it.next().ok_or("--write takes a folder")?.into()),
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(args)
}

/// The texture technique's image of `scene` with its glossy mirrors
/// filtered by `filter`.
fn render(
    renderer: &mut Renderer,
    scene: &Scene,
    filter: GlossyFilter,
) -> Result<Rgba8Image, GpuError> {
    let mut prepared = renderer.prepare(scene)?;
    prepared.set_glossy_filter(filter);
    let options = RenderOptions {
        technique: Technique::Texture,
        ..RenderOptions::default()
    };
    Ok(render_prepared(renderer, &mut prepared, &scene.camera, &options)?.image)
}

/// The mean of the lobe's width (pixels) over the mirror pixels.
fn mean_width(width_image: &Rgba8Image, mask: &[bool]) -> f64 {
    let w = width_image.width();
    let (mut sum, mut n) = (0.0, 0usize);
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let r = width_image.rgb_at(i as u32 % w, i as u32 / w)[0];
        sum += f64::from(r) / 255.0 * 64.0;
        n += 1;
    }
    sum / n.max(1) as f64
}

fn load(name: &str, (w, h): (u32, u32), roughness: f32) -> Result<Scene, String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(format!("{name}.json"));
    let mut scene = Scene::load(&path).map_err(|e| e.to_string())?;
    scene.camera.width = w;
    scene.camera.height = h;
    for m in &mut scene.mirrors {
        m.roughness = roughness;
    }
    Ok(scene)
}

fn save(dir: &Option<PathBuf>, name: &str, image: &Rgba8Image) {
    if let Some(dir) = dir {
        let path = dir.join(format!("{name}.png"));
        if let Err(e) = image.write_png(&path) {
            eprintln!("{e}");
        }
    }
}

/// The scene's tracer image with `paths` per glossy pixel and `seed`.
fn trace(scene: &Scene, paths: u32, seed: u64) -> Rgba8Image {
    let options = TraceOptions {
        rough_samples: paths,
        seed,
        ..TraceOptions::default()
    };
    compare::traced_rgba8(scene, &options)
}

fn main() -> Result<(), String> {
    let args = parse_args()?;
    if let Some(dir) = &args.write {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    let ctx = GpuContext::from_env().map_err(|e| e.to_string())?;
    println!(
        "{} x {}, reference: {} paths per glossy pixel; {}",
        args.size.0,
        args.size.1,
        args.paths,
        ctx.describe()
    );
    if args.convergence {
        println!(
            "\nreference ({} paths, seed 0) against 4x the paths (seed 1), glossy.json:",
            args.paths
        );
        println!("| roughness | MAE (levels) | PSNR (dB) | largest difference |");
        println!("|---|---|---|---|");
        for r in ROUGHNESS {
            let scene = load("glossy", args.size, r)?;
            let mask = compare::mirror_pixels(&scene);
            let (a, b) = (
                trace(&scene, args.paths, 0),
                trace(&scene, 4 * args.paths, 1),
            );
            let (mae, psnr) = error(&a, &b, &mask);
            let worst = mask
                .iter()
                .enumerate()
                .filter(|(_, m)| **m)
                .map(|(i, _)| {
                    let (x, y) = (i as u32 % a.width(), i as u32 / a.width());
                    let (p, q) = (a.rgb_at(x, y), b.rgb_at(x, y));
                    (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0)
                })
                .max()
                .unwrap_or(0);
            println!("| {r} | {mae:.3} | {psnr:.1} | {worst} |");
        }
    }
    let mut renderer = Renderer::new(&ctx).map_err(|e| e.to_string())?;
    println!(
        "\n| scene | roughness | mirror pixels | lobe MAE | lobe PSNR (dB) | fixed radius (px) | \
         fixed MAE | fixed PSNR (dB) | best fixed radius (px) | best fixed PSNR (dB) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for name in SCENES {
        let mask = compare::mirror_pixels(&load(name, args.size, 0.0)?);
        let count = mask.iter().filter(|m| **m).count();
        for r in ROUGHNESS {
            let scene = load(name, args.size, r)?;
            let reference = trace(&scene, args.paths, 0);
            let mut gpu = |filter| render(&mut renderer, &scene, filter).map_err(|e| e.to_string());
            let lobe = gpu(GlossyFilter::Lobe)?;
            let width = mean_width(&gpu(GlossyFilter::Width)?, &mask);
            let radius = 1.5 * width;
            let fixed = gpu(GlossyFilter::FixedRadius(radius as f32))?;
            let (lobe_mae, lobe_psnr) = error(&lobe, &reference, &mask);
            let (fixed_mae, fixed_psnr) = error(&fixed, &reference, &mask);
            let (mut best, mut best_psnr) = (radius, fixed_psnr);
            for k in -1..=6 {
                let r = 2f64.powi(k);
                let image = gpu(GlossyFilter::FixedRadius(r as f32))?;
                let psnr = error(&image, &reference, &mask).1;
                if psnr > best_psnr {
                    (best, best_psnr) = (r, psnr);
                }
            }
            println!(
                "| {name} | {r} | {count} | {lobe_mae:.2} | {lobe_psnr:.1} | {radius:.2} | \
                 {fixed_mae:.2} | {fixed_psnr:.1} | {best:.2} | {best_psnr:.1} |"
            );
            let tag = format!("{name}-{r}");
            save(&args.write, &format!("{tag}-reference"), &reference);
            save(&args.write, &format!("{tag}-lobe"), &lobe);
            save(&args.write, &format!("{tag}-fixed"), &fixed);
        }
    }
    Ok(())
}
