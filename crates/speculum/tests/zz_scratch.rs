use speculum::glam::{UVec2, Vec3};
use speculum::plan::{Budgets, Camera, Mirror, plan};
use speculum::{DepthRange, look_at, perspective};
fn rect(c: Vec3, n: Vec3, up: Vec3, half_w: f32, half_h: f32, reflectance: f32) -> Mirror {
    let right = up.cross(n).normalize();
    let up = n.cross(right);
    Mirror::new(vec![c - right * half_w - up * half_h, c + right * half_w - up * half_h, c + right * half_w + up * half_h, c - right * half_w + up * half_h], Vec3::splat(reflectance)).unwrap()
}
#[test]
fn scratch() {
    let mut mirrors = Vec::new();
    for i in 0..3 {
        let a = i as f32 * core::f32::consts::TAU / 3.0;
        let out = Vec3::new(a.cos(), a.sin(), 0.0);
        mirrors.push(rect(out + Vec3::new(0.0, 0.0, -1000.0), -out, Vec3::Z, 3f32.sqrt(), 1005.0, 0.9));
    }
    let view = look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y).unwrap();
    let proj = perspective(1.6, 1.0, 0.05, 5000.0, DepthRange::ZeroToOne).unwrap();
    let cam = Camera::new(view, proj, UVec2::new(256, 256), DepthRange::ZeroToOne).unwrap();
    let b = Budgets { max_passes: 100_000, min_pixels: 0, min_weight: 0.0, stencil_bits: 16 };
    for n in 1..=7 {
        let p = plan(&cam, &mirrors, n, &b).unwrap();
        let mut per = vec![0; n + 1];
        for pass in p.passes() { per[pass.depth()] += 1; }
        println!("n={n} per depth {:?} pruned {:?}", per, p.pruned());
    }
    let mut mirrors = Vec::new();
    for i in 0..1000 {
        let a = i as f32 * core::f32::consts::TAU / 1000.0;
        let out = Vec3::new(a.cos(), 0.0, a.sin());
        mirrors.push(rect(out * 10.0 + Vec3::Y, -out, Vec3::Y, 0.03, 1.0, 0.95));
    }
    let view = look_at(Vec3::new(0.3, 1.0, 0.2), Vec3::new(0.0, 1.0, -5.0), Vec3::Y).unwrap();
    let proj = perspective(1.3, 1.5, 0.05, 5000.0, DepthRange::ZeroToOne).unwrap();
    let cam = Camera::new(view, proj, UVec2::new(320, 200), DepthRange::ZeroToOne).unwrap();
    let t = std::time::Instant::now();
    let p = plan(&cam, &mirrors, 1000, &Budgets::default()).unwrap();
    println!("1000: {} passes max depth {} pruned {:?} in {:?}", p.passes().len(), p.max_depth(), p.pruned(), t.elapsed());
}
