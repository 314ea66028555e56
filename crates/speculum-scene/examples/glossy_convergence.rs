//! How far a glossy scene's trace is from converged: renders it once with
//! `REF` paths per glossy pixel (seed 1) and then with each `N` (seed 0),
//! and reports, for each `N`, the differences from the reference on the
//! pixels whose ray meets a glossy mirror: the largest and the 99th
//! percentile over their channels, in linear units (and in 255ths) and in
//! 8-bit levels.
//!
//! ```text
//! cargo run -p speculum-scene --example glossy_convergence -- SCENE.json [REF [N ...]]
//!     (default: scenes/glossy.json, REF = 16 x the default paths, N = the default)
//! ```

use std::time::Instant;

use speculum_scene::{DEFAULT_ROUGH_SAMPLES, LinearImage, Scene, TraceOptions, Tracer, to_u8};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().map_or("scenes/glossy.json", String::as_str);
    let reference_paths: u32 = match args.get(1) {
        Some(a) => a.parse()?,
        None => 16 * DEFAULT_ROUGH_SAMPLES,
    };
    let mut counts = args[2.min(args.len())..]
        .iter()
        .map(|a| a.parse::<u32>())
        .collect::<Result<Vec<_>, _>>()?;
    if counts.is_empty() {
        counts.push(DEFAULT_ROUGH_SAMPLES);
    }
    let scene = Scene::load(path)?;
    let tracer = Tracer::new(&scene);
    let render = |paths: u32, seed: u64| {
        let start = Instant::now();
        let image = tracer.render(&TraceOptions {
            rough_samples: paths,
            seed,
            ..TraceOptions::default()
        });
        (image, start.elapsed().as_secs_f64())
    };
    let glossy: Vec<(u32, u32)> = (0..scene.camera.height)
        .flat_map(|y| (0..scene.camera.width).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let path = tracer.trace_pixel(x, y);
            path.mirror_path
                .iter()
                .any(|&i| scene.mirrors[i].roughness > 0.0)
        })
        .collect();
    let (reference, took) = render(reference_paths, 1);
    println!(
        "{path}: {} glossy pixels of {}; reference {reference_paths} paths ({took:.1} s)",
        glossy.len(),
        scene.camera.width * scene.camera.height
    );
    for n in counts {
        let (image, took) = render(n, 0);
        report(n, took, &image, &reference, &glossy);
    }
    Ok(())
}

fn report(n: u32, took: f64, image: &LinearImage, reference: &LinearImage, pixels: &[(u32, u32)]) {
    let mut linear = Vec::new();
    let mut levels = Vec::new();
    for &(x, y) in pixels {
        let (Some(a), Some(b)) = (image.get(x, y), reference.get(x, y)) else {
            continue;
        };
        for c in 0..3 {
            linear.push((a[c] - b[c]).abs());
            levels.push(to_u8(a[c]).abs_diff(to_u8(b[c])));
        }
    }
    linear.sort_by(f32::total_cmp);
    levels.sort_unstable();
    let p99 = |len: usize| (len * 99 / 100).min(len.saturating_sub(1));
    let (Some(max), Some(p)) = (linear.last(), linear.get(p99(linear.len()))) else {
        println!("{n} paths: no glossy pixels");
        return;
    };
    let off = levels.iter().filter(|&&l| l > 0).count();
    println!(
        "{n} paths ({took:.1} s): linear max {max:.5} ({:.2}/255), 99th percentile {p:.5} \
         ({:.2}/255); 8-bit max {} levels, {off} of {} channels differ",
        max * 255.0,
        p * 255.0,
        levels.last().copied().unwrap_or(0),
        levels.len()
    );
}
