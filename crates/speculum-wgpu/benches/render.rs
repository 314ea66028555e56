//! Frame times of the wgpu renderer, side by side in one run (see
//! docs/performance.md for the ratios):
//!
//! ```text
//! mirrors        mirror-room with its mirrors vs the same scene without them
//! technique      stencil vs texture vs background on floor-mirror (all three apply)
//! cull_scissor   per-pass culling and scissor on vs off (corridor, 6 bounces)
//! gpu_vs_tracer  the stencil renderer vs the CPU reference tracer, same scene and size
//! frame          prepared frames (Renderer::draw, submit, wait; no readback) of mirror-room
//!                and of the same scene without mirrors at 320x240 and 1280x720, with the
//!                ideal ratio 1 + (pixel centres of the reflection passes) / (width x height)
//!                printed beside a measured one; the demo at 1280x720 (frames per second =
//!                1 / time); and the parts of a frame: planning alone, planning and recording
//!                without submitting
//! stereo         a stereo frame (Renderer::draw_stereo, two 1280x720 eyes 0.064 apart) of
//!                mirror-room and of the demo against the mono frame of the head's camera,
//!                and two mono frames (one per eye) against it, measured frame against frame;
//!                the same frame into the two layers of one texture (StereoMode::Multiview
//!                where the device has MULTIVIEW, else per eye: the mode is printed) against
//!                the frame into two views
//! portal_depth   prepared frames of scenes/portal-tunnel.json at 1280x720 with max_bounces
//!                0, 1, 2, 4, 6, 8 and 12, each beside its ideal ratio and its time measured
//!                against depth 0; written to target/portal-depth.csv for the plot
//! occlusion      prepared frames of scenes/house.json at 1280x720 with occlusion pruning,
//!                without it, and of the house with only the mirrors the tracer sees; a
//!                60-frame walk through the house with and without pruning and occlusion
//!                queries (passes planned and drawn per frame printed)
//! sphere_mirror  sphere-mirror (objects in front of a convex sphere mirror, drawn again
//!                refined through the virtual-vertex shader) at the default max_edge
//!                and at 1.0, vs the same scene without the sphere mirror
//! stencil_first  the default stencil order vs stencil-first vs clip-planes (mirror-room and
//!                three-mirrors; the images are asserted equal away from edges first)
//! ```
//!
//! Each iteration renders a whole frame and reads it back (the renderer
//! keeps its pipelines between frames). The backend comes from
//! `WGPU_BACKEND`; without an adapter only the tracer is measured.

use std::path::PathBuf;

use speculum::glam::Vec3;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use speculum_scene::PlanOptions;
use speculum_scene::trace::TraceOptions;
use speculum_scene::{Scene, Tracer};
use speculum_wgpu::{
    CurvedMethod, CurvedOptions, FrameCamera, FrameReport, FrameTarget, GpuContext, PreparedScene,
    RenderOptions, Renderer, StereoTarget, Technique, render_scene_curved, render_scene_with,
};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;

/// Frame pairs of the alternating measurements.
const PAIRS: usize = 61;

fn scene(name: &str) -> Scene {
    let path =
        speculum_test_kit::scene_fixture(std::path::Path::new(env!("CARGO_MANIFEST_DIR")), name);
    let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.camera.width = WIDTH;
    scene.camera.height = HEIGHT;
    scene
}

/// A render target the bench owns, as a program drawing into its own
/// frame would.
fn target(ctx: &GpuContext, width: u32, height: u32) -> wgpu::Texture {
    ctx.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("bench frame"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    })
}

/// A criterion bench `id` of `prepared`'s frames ([`prepared_frame`],
/// default options, submitted).
fn bench_prepared(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: impl Into<String>,
    renderer: &mut Renderer,
    prepared: &mut PreparedScene,
    view: &wgpu::TextureView,
    camera: &FrameCamera,
) {
    g.bench_function(id.into(), |b| {
        b.iter(|| {
            prepared_frame(
                renderer,
                prepared,
                view,
                camera,
                &RenderOptions::default(),
                true,
            )
        })
    });
}

/// One prepared frame: draw, submit, wait for the device.
fn prepared_frame(
    renderer: &mut Renderer,
    prepared: &mut PreparedScene,
    view: &wgpu::TextureView,
    camera: &FrameCamera,
    options: &RenderOptions,
    submit: bool,
) -> FrameReport {
    let ctx = renderer.context().clone();
    let mut encoder = ctx
        .device()
        .create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    let report = renderer
        .draw(
            &mut encoder,
            prepared,
            &FrameTarget::new(view),
            camera,
            options,
        )
        .expect("frame draws");
    if submit {
        ctx.queue().submit([encoder.finish()]);
        ctx.wait_idle().expect("device finishes");
    }
    report
}

/// The `frame` group (see the module docs).
fn frame_group(c: &mut Criterion, renderer: &mut Renderer) {
    let ctx = renderer.context().clone();
    let mut g = c.benchmark_group("frame");
    for (width, height) in [(320, 240), (1280, 720)] {
        let mut room = scene("mirror-room");
        room.camera.width = width;
        room.camera.height = height;
        let mut bare = room.clone();
        bare.mirrors.clear();
        let plan = room.plan(&PlanOptions::default()).expect("plans");
        let ideal = plan.ideal_cost_ratio();
        let texture = target(&ctx, width, height);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let camera = FrameCamera::of_scene(&room.camera).expect("camera");
        let mut prepared: Vec<PreparedScene> = [&room, &bare]
            .iter()
            .map(|s| renderer.prepare(s).expect("prepares"))
            .collect();
        for (label, prepared) in ["mirror-room", "mirror-room without mirrors"]
            .into_iter()
            .zip(&mut prepared)
        {
            bench_prepared(
                &mut g,
                format!("{label} {width}x{height}"),
                renderer,
                prepared,
                &view,
                &camera,
            );
        }
        let measured = {
            let [a, b] = &mut prepared[..] else {
                unreachable!("two scenes")
            };
            alternating_ratio(renderer, a, b, &view, &camera)
        };
        eprintln!(
            "frame {width}x{height}: {} passes, ideal ratio {ideal:.3}, measured (median of \
             {PAIRS} alternating pairs) {measured:.3}, {:.2} x the ideal",
            plan.passes().len(),
            measured / ideal
        );
        if width == 1280 {
            // The parts of a mirror-room frame: the plan alone, and the plan
            // with the recording of every draw, not submitted.
            let mirrors = room.plan_mirrors();
            let plan_camera = room
                .plan_camera(speculum::DepthRange::ReverseZ, false)
                .expect("camera");
            g.bench_function("mirror-room 1280x720 planning", |b| {
                b.iter(|| {
                    speculum::plan::build(
                        &plan_camera,
                        &mirrors,
                        room.max_bounces as usize,
                        &speculum::plan::Budgets::default(),
                    )
                    .expect("plans")
                })
            });
            let mut prepared = renderer.prepare(&room).expect("prepares");
            g.bench_function("mirror-room 1280x720 planning + recording", |b| {
                b.iter(|| {
                    prepared_frame(
                        renderer,
                        &mut prepared,
                        &view,
                        &camera,
                        &RenderOptions::default(),
                        false,
                    )
                })
            });
        }
    }
    let mut demo =
        Scene::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/demo.json"))
            .unwrap_or_else(|e| panic!("{e}"));
    demo.camera.width = 1280;
    demo.camera.height = 720;
    let texture = target(&ctx, 1280, 720);
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let camera = FrameCamera::of_scene(&demo.camera).expect("camera");
    let mut prepared = renderer.prepare(&demo).expect("prepares");
    bench_prepared(
        &mut g,
        "demo 1280x720",
        renderer,
        &mut prepared,
        &view,
        &camera,
    );
    g.finish();
}

/// The frame time of `a` over that of `b`, measured frame against frame,
/// the two alternating so that the machine's load drifts out of it: the
/// median over [`PAIRS`] pairs (criterion's figures are measured one
/// bench after the other).
fn alternating_ratio(
    renderer: &mut Renderer,
    a: &mut PreparedScene,
    b: &mut PreparedScene,
    view: &wgpu::TextureView,
    camera: &FrameCamera,
) -> f64 {
    let time = |renderer: &mut Renderer, prepared: &mut PreparedScene| {
        let t = std::time::Instant::now();
        prepared_frame(
            renderer,
            prepared,
            view,
            camera,
            &RenderOptions::default(),
            true,
        );
        t.elapsed().as_secs_f64()
    };
    alternating(renderer, |r| time(r, a), |r| time(r, b))
}

/// The median over [`PAIRS`] pairs of `a()` over `b()` (each a frame's
/// seconds): [`speculum_test_kit::bench::alternating`].
fn alternating(
    renderer: &mut Renderer,
    a: impl FnMut(&mut Renderer) -> f64,
    b: impl FnMut(&mut Renderer) -> f64,
) -> f64 {
    speculum_test_kit::bench::alternating(renderer, PAIRS, a, b)
}

/// The `stereo` group (see the module docs): a stereo frame of two
/// 1280x720 eyes 0.064 apart against the mono frame of the head's camera
/// and against two mono frames (one per eye), for mirror-room and the
/// demo; and the planning alone, stereo against mono.
fn stereo_group(c: &mut Criterion, renderer: &mut Renderer) {
    let ctx = renderer.context().clone();
    let mut g = c.benchmark_group("stereo");
    let demo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/demo.json");
    let demo = Scene::load(demo).unwrap_or_else(|e| panic!("{e}"));
    for (name, mut s) in [("mirror-room", scene("mirror-room")), ("demo", demo)] {
        s.camera.width = 1280;
        s.camera.height = 720;
        let head = FrameCamera::of_scene(&s.camera).expect("camera");
        let pair = s.camera.stereo_pair(0.064).expect("pair");
        let eyes = pair.map(|c| FrameCamera::of_scene(&c).expect("camera"));
        let textures = [0, 1].map(|_| target(&ctx, 1280, 720));
        let views = textures
            .each_ref()
            .map(|t| t.create_view(&wgpu::TextureViewDescriptor::default()));
        let layered = ctx.device().create_texture(&wgpu::TextureDescriptor {
            label: Some("bench stereo layers"),
            size: wgpu::Extent3d {
                width: 1280,
                height: 720,
                depth_or_array_layers: 2,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let mut prepared = renderer.prepare(&s).expect("prepares");
        let mono = |r: &mut Renderer, p: &mut PreparedScene, camera: &FrameCamera| {
            let t = std::time::Instant::now();
            prepared_frame(r, p, &views[0], camera, &RenderOptions::default(), true);
            t.elapsed().as_secs_f64()
        };
        let stereo_into = |r: &mut Renderer, p: &mut PreparedScene, target: &StereoTarget<'_>| {
            let t = std::time::Instant::now();
            let mut encoder = ctx.device().create_command_encoder(&Default::default());
            let report = r
                .draw_stereo(&mut encoder, p, target, &eyes, &RenderOptions::default())
                .expect("stereo frame draws");
            ctx.queue().submit([encoder.finish()]);
            ctx.wait_idle().expect("device finishes");
            (t.elapsed().as_secs_f64(), report.mode)
        };
        let two_views = StereoTarget::Views(views.each_ref().map(FrameTarget::new));
        let layers = StereoTarget::Layers(&layered);
        let stereo = |r: &mut Renderer, p: &mut PreparedScene| stereo_into(r, p, &two_views).0;
        let stereo_layers = |r: &mut Renderer, p: &mut PreparedScene| stereo_into(r, p, &layers).0;
        g.bench_function(format!("{name} mono 1280x720"), |b| {
            b.iter(|| mono(renderer, &mut prepared, &head))
        });
        g.bench_function(format!("{name} stereo 2x1280x720"), |b| {
            b.iter(|| stereo(renderer, &mut prepared))
        });
        let (_, layers_mode) = stereo_into(renderer, &mut prepared, &layers);
        g.bench_function(
            format!("{name} stereo layers 2x1280x720 {layers_mode:?}"),
            |b| b.iter(|| stereo_layers(renderer, &mut prepared)),
        );
        let p = std::cell::RefCell::new(&mut prepared);
        let against_mono = alternating(
            renderer,
            |r| stereo(r, &mut p.borrow_mut()),
            |r| mono(r, &mut p.borrow_mut(), &head),
        );
        let two = |r: &mut Renderer| {
            let mut p = p.borrow_mut();
            mono(r, &mut p, &eyes[0]) + mono(r, &mut p, &eyes[1])
        };
        let two_monos = alternating(renderer, two, |r| mono(r, &mut p.borrow_mut(), &head));
        let layers_against_views = alternating(
            renderer,
            |r| stereo_layers(r, &mut p.borrow_mut()),
            |r| stereo(r, &mut p.borrow_mut()),
        );
        let plans = s.plan(&PlanOptions::default()).expect("plans");
        eprintln!(
            "stereo {name} 1280x720 per eye: a stereo frame {against_mono:.3} x the mono frame, \
             two mono frames {two_monos:.3} x (median of {PAIRS} alternating pairs; mono plan {} \
             passes, ideal ratio {:.3})",
            plans.passes().len(),
            plans.ideal_cost_ratio()
        );
        eprintln!(
            "stereo {name} 1280x720 into two layers ({layers_mode:?}): \
             {layers_against_views:.3} x the frame into two views (median of {PAIRS} \
             alternating pairs)"
        );
    }
    g.finish();
}

/// The `portal_depth` group (see the module docs): the tunnel's frame at
/// each recursion depth beside its ideal ratio; the figures are also
/// written to `target/portal-depth.csv` for
/// `cargo run -p speculum-preview --example frame_cost_plot`.
fn portal_depth_group(c: &mut Criterion, renderer: &mut Renderer) {
    let ctx = renderer.context().clone();
    let (width, height) = (1280, 720);
    let mut tunnel = Scene::load(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/portal-tunnel.json"),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    tunnel.camera.width = width;
    tunnel.camera.height = height;
    let texture = target(&ctx, width, height);
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let camera = FrameCamera::of_scene(&tunnel.camera).expect("camera");
    let at_depth = |depth: u32| {
        let mut s = tunnel.clone();
        s.max_bounces = depth;
        s
    };
    let mut flat = renderer.prepare(&at_depth(0)).expect("prepares");
    let started = std::time::SystemTime::now();
    let mut g = c.benchmark_group("portal_depth");
    let mut figures = Vec::new();
    for depth in [0, 1, 2, 4, 6, 8, 12] {
        let scene = at_depth(depth);
        let plan = scene.plan(&PlanOptions::default()).expect("plans");
        let ideal = plan.ideal_cost_ratio();
        let mut prepared = renderer.prepare(&scene).expect("prepares");
        let id = format!("tunnel depth {depth:2} 1280x720");
        bench_prepared(&mut g, &id, renderer, &mut prepared, &view, &camera);
        let alternating = alternating_ratio(renderer, &mut prepared, &mut flat, &view, &camera);
        eprintln!(
            "tunnel depth {depth:2}: {} passes, ideal ratio {ideal:.3}, measured against depth \
             0 (median of {PAIRS} alternating pairs) {alternating:.3}, {:.2} x the ideal",
            plan.passes().len(),
            alternating / ideal
        );
        figures.push((depth, plan.passes().len(), ideal, alternating, id));
    }
    g.finish();
    // Criterion's medians, from the estimates it has just written (none
    // when a filter left the group's benches out: an older run's file is
    // not read).
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"),
        PathBuf::from,
    );
    let median_ms = |id: &str| -> Option<f64> {
        let path = target
            .join("criterion/portal_depth")
            .join(id)
            .join("new/estimates.json");
        let written = std::fs::metadata(&path).and_then(|m| m.modified()).ok()?;
        if written < started {
            return None;
        }
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
        Some(json["median"]["point_estimate"].as_f64()? / 1e6)
    };
    let flat_ms = median_ms(&figures[0].4);
    let mut rows =
        vec!["depth,passes,ideal_ratio,alternating_ratio,criterion_ms,criterion_ratio".to_string()];
    for (depth, passes, ideal, alternating, id) in &figures {
        let (ms, ratio) = match (median_ms(id), flat_ms) {
            (Some(ms), Some(flat)) => (format!("{ms:.3}"), format!("{:.4}", ms / flat)),
            _ => (String::new(), String::new()),
        };
        eprintln!("tunnel depth {depth:2}: criterion median {ms} ms, {ratio} x depth 0");
        rows.push(format!(
            "{depth},{passes},{ideal:.4},{alternating:.4},{ms},{ratio}"
        ));
    }
    let csv = target.join("portal-depth.csv");
    match std::fs::write(&csv, rows.join("\n") + "\n") {
        Ok(()) => eprintln!("wrote {}", csv.display()),
        Err(e) => eprintln!("could not write {}: {e}", csv.display()),
    }
}

/// The `occlusion` group (see the module docs).
fn occlusion_group(c: &mut Criterion, renderer: &mut Renderer) {
    let ctx = renderer.context().clone();
    let (width, height) = (1280, 720);
    let mut house =
        Scene::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/house.json"))
            .unwrap_or_else(|e| panic!("{e}"));
    house.camera.width = width;
    house.camera.height = height;
    // The mirrors a traced pixel centre reflects in, at any depth.
    let tracer = Tracer::new(&house);
    let mut seen = vec![false; house.mirrors.len()];
    for y in 0..height {
        for x in 0..width {
            for m in tracer.trace_pixel(x, y).mirror_path {
                seen[m] = true;
            }
        }
    }
    let mut visible = house.clone();
    visible.mirrors = house
        .mirrors
        .iter()
        .zip(&seen)
        .filter(|&(_, &s)| s)
        .map(|(m, _)| m.clone())
        .collect();
    let texture = target(&ctx, width, height);
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let camera = FrameCamera::of_scene(&house.camera).expect("camera");
    let pruning = RenderOptions::default();
    let open = RenderOptions {
        occlusion: false,
        ..pruning
    };
    let mut g = c.benchmark_group("occlusion");
    for (label, scene, options) in [
        ("house 1280x720 with pruning", &house, &pruning),
        ("house 1280x720 without pruning", &house, &open),
        ("house 1280x720 only the traced mirrors", &visible, &pruning),
    ] {
        let mut prepared = renderer.prepare(scene).expect("prepares");
        let report = prepared_frame(renderer, &mut prepared, &view, &camera, options, true);
        eprintln!(
            "{label}: {} mirrors, {} passes, {} pruned as occluded",
            scene.mirrors.len(),
            report.passes,
            report.pruned.occluded
        );
        g.bench_function(label, |b| {
            b.iter(|| prepared_frame(renderer, &mut prepared, &view, &camera, options, true))
        });
    }
    // A 60-frame walk: out of the south room through its doorway, a turn
    // in the corridor, then east along it.
    let walk: Vec<FrameCamera> = (0..60).map(walk_camera).collect();
    let queries = |o: &RenderOptions| RenderOptions {
        occlusion_queries: true,
        ..*o
    };
    for (label, options) in [
        ("house walk of 60 frames, pruning", pruning),
        (
            "house walk of 60 frames, pruning and queries",
            queries(&pruning),
        ),
        ("house walk of 60 frames, no pruning", open),
        (
            "house walk of 60 frames, queries, no pruning",
            queries(&open),
        ),
    ] {
        let mut prepared = renderer.prepare(&house).expect("prepares");
        let (mut planned, mut drawn) = (0, 0);
        for camera in &walk {
            let report = prepared_frame(renderer, &mut prepared, &view, camera, &options, true);
            planned += report.passes;
            drawn += report.passes - report.skipped;
        }
        eprintln!(
            "{label}: {:.1} passes planned and {:.1} drawn per frame",
            planned as f64 / 60.0,
            drawn as f64 / 60.0
        );
        g.bench_function(label, |b| {
            b.iter(|| {
                for camera in &walk {
                    prepared_frame(renderer, &mut prepared, &view, camera, &options, true);
                }
            })
        });
    }
    g.finish();
}

/// Frame `k` of the house walk (see `scripts/gen_house.py` for the plan).
fn walk_camera(k: usize) -> FrameCamera {
    let t = k as f32 / 20.0;
    let (eye, look) = match k {
        // North through S1's doorway (x 6.5 to 7.5) into the corridor.
        0..20 => (Vec3::new(7.0, 1.6, 1.0 + 5.0 * t), Vec3::Z),
        // A quarter turn to the east in the corridor.
        20..40 => {
            let a = (t - 1.0) * std::f32::consts::FRAC_PI_2;
            (Vec3::new(7.0, 1.6, 6.0), Vec3::new(a.sin(), 0.0, a.cos()))
        }
        // East along the corridor.
        _ => (Vec3::new(7.0 + 10.0 * (t - 2.0), 1.6, 6.0), Vec3::X),
    };
    let target = eye + 5.0 * look + Vec3::new(0.0, -0.3, 0.0);
    FrameCamera::look_at(eye, target, Vec3::Y, 60.0, 0.05, 100.0).expect("camera")
}

fn bench(c: &mut Criterion) {
    let renderer = match GpuContext::from_env().and_then(|ctx| Renderer::new(&ctx)) {
        Ok(r) => Some(r),
        Err(e) => {
            eprintln!("SKIPPED GPU benches: {e}");
            None
        }
    };
    let floor = scene("floor-mirror");
    if let Some(mut renderer) = renderer {
        eprintln!("adapter: {}", renderer.context().describe());
        // The groups that print ratios measured outside criterion run only
        // when criterion's filter can select them.
        if selected("frame") {
            frame_group(c, &mut renderer);
        }
        if selected("stereo") {
            stereo_group(c, &mut renderer);
        }
        if selected("occlusion") {
            occlusion_group(c, &mut renderer);
        }
        if selected("portal_depth") {
            portal_depth_group(c, &mut renderer);
        }
        let frame = |renderer: &mut Renderer, scene: &Scene, options: &RenderOptions| {
            render_scene_with(renderer, scene, options).expect("frame renders")
        };
        let room = scene("mirror-room");
        let mut bare = room.clone();
        bare.mirrors.clear();
        let mut g = c.benchmark_group("mirrors");
        for (label, s) in [
            ("mirror-room", &room),
            ("mirror-room without mirrors", &bare),
        ] {
            g.bench_function(label, |b| {
                b.iter(|| frame(&mut renderer, s, &RenderOptions::default()))
            });
        }
        g.finish();

        let ball = scene("sphere-mirror");
        let mut no_ball = ball.clone();
        no_ball.sphere_mirrors.clear();
        let mut g = c.benchmark_group("sphere_mirror");
        let ray_cast = CurvedOptions {
            method: CurvedMethod::RayCast,
            ..CurvedOptions::default()
        };
        for (label, s, curved) in [
            (
                "with sphere mirror, virtual vertices, default max_edge",
                &ball,
                CurvedOptions::default(),
            ),
            (
                "with sphere mirror, virtual vertices, max_edge 1.0",
                &ball,
                CurvedOptions::with_max_edge(1.0),
            ),
            ("with sphere mirror, ray cast", &ball, ray_cast),
            ("without sphere mirror", &no_ball, CurvedOptions::default()),
        ] {
            g.bench_function(label, |b| {
                b.iter(|| {
                    render_scene_curved(&mut renderer, s, &RenderOptions::default(), &curved)
                        .expect("frame renders")
                })
            });
        }
        g.finish();

        // Sphere mirrors among planar mirrors (ray cast in every pass):
        // the hall against itself without its sphere mirror.
        let hall = scene("sphere-between-mirrors");
        let mut no_sphere = hall.clone();
        no_sphere.sphere_mirrors.clear();
        let mut g = c.benchmark_group("sphere_hall");
        for (label, s) in [
            ("with sphere mirror, ray cast", &hall),
            ("without sphere mirror", &no_sphere),
        ] {
            g.bench_function(label, |b| {
                b.iter(|| frame(&mut renderer, s, &RenderOptions::default()))
            });
        }
        g.finish();

        // Meshes seen in curved surfaces: two 1920-triangle tori in a
        // concave dome, ray cast with and without the meshes' hierarchies,
        // and the same scene without its curved surfaces.
        let tori = scene("tori");
        let mut flat_tori = tori.clone();
        flat_tori.sphere_mirrors.clear();
        let mut g = c.benchmark_group("ray_cast_meshes");
        for (label, s, hierarchy) in [
            ("tori, mesh hierarchy", &tori, true),
            ("tori, every triangle", &tori, false),
            ("tori without curved surfaces", &flat_tori, true),
        ] {
            let curved = CurvedOptions {
                mesh_hierarchy: hierarchy,
                ..CurvedOptions::default()
            };
            g.bench_function(label, |b| {
                b.iter(|| {
                    render_scene_curved(&mut renderer, s, &RenderOptions::default(), &curved)
                        .expect("frame renders")
                })
            });
        }
        g.finish();

        let mut g = c.benchmark_group("technique");
        for technique in [
            Technique::Stencil,
            Technique::Texture,
            Technique::Background,
        ] {
            let options = RenderOptions {
                technique,
                ..RenderOptions::default()
            };
            g.bench_function(technique.name(), |b| {
                b.iter(|| frame(&mut renderer, &floor, &options))
            });
        }
        g.finish();

        let corridor = scene("corridor");
        let mut g = c.benchmark_group("cull_scissor");
        for (label, on) in [("on", true), ("off", false)] {
            let options = RenderOptions {
                cull: on,
                scissor: on,
                ..RenderOptions::default()
            };
            g.bench_function(label, |b| {
                b.iter(|| frame(&mut renderer, &corridor, &options))
            });
        }
        g.finish();

        let mut g = c.benchmark_group("stencil_first");
        for name in ["mirror-room", "three-mirrors"] {
            let s = scene(name);
            let default = frame(&mut renderer, &s, &RenderOptions::default());
            for technique in [Technique::StencilFirst, Technique::ClipPlanes] {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                let Ok(other) = render_scene_with(&mut renderer, &s, &options) else {
                    eprintln!("{name}: {} does not apply here", technique.name());
                    continue;
                };
                // Same image: at most 1% of pixels (edges) differ by more than 3 levels.
                let (a, b) = (default.image.to_rgb(), other.image.to_rgb());
                let differ = a
                    .chunks_exact(3)
                    .zip(b.chunks_exact(3))
                    .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > 3))
                    .count();
                assert!(
                    differ * 100 <= a.len() / 3,
                    "{name}: {} differs from stencil in {differ} pixels",
                    technique.name()
                );
            }
            for technique in [
                Technique::Stencil,
                Technique::StencilFirst,
                Technique::ClipPlanes,
            ] {
                let options = RenderOptions {
                    technique,
                    ..RenderOptions::default()
                };
                if render_scene_with(&mut renderer, &s, &options).is_err() {
                    continue;
                }
                g.bench_function(format!("{name} {}", technique.name()), |b| {
                    b.iter(|| frame(&mut renderer, &s, &options))
                });
            }
        }
        g.finish();

        let mut g = c.benchmark_group("gpu_vs_tracer");
        g.bench_function("gpu stencil", |b| {
            b.iter(|| frame(&mut renderer, &floor, &RenderOptions::default()))
        });
        let tracer = Tracer::new(&floor);
        g.bench_function("cpu tracer", |b| {
            b.iter(|| tracer.render(&TraceOptions::default()))
        });
        g.finish();
    } else {
        let tracer = Tracer::new(&floor);
        let mut g = c.benchmark_group("gpu_vs_tracer");
        g.bench_function("cpu tracer", |b| {
            b.iter(|| tracer.render(&TraceOptions::default()))
        });
        g.finish();
    }
}

/// Whether criterion's filter (the bench's first argument that is not an
/// option, a regular expression over `group/bench`) may select a bench of
/// `group`: no filter, or one of its alternatives (`a|b`) not anchored at
/// the start (it may match anywhere) or anchored (`^...`) with a plain
/// leading text that `group/` starts with, or that starts with `group/`
/// (`'^stereo/'`, `^portal`, `'^frame/|^portal_depth/'`).
fn selected(group: &str) -> bool {
    let Some(filter) = std::env::args().skip(1).find(|a| !a.starts_with('-')) else {
        return true;
    };
    let group = format!("{group}/");
    filter.split('|').any(|alternative| {
        let Some(anchored) = alternative.strip_prefix('^') else {
            return true;
        };
        let plain: String = anchored
            .chars()
            .take_while(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | ' ' | '/'))
            .collect();
        group.starts_with(&plain) || plain.starts_with(&group)
    })
}

fn short() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = short();
    targets = bench
}
criterion_main!(benches);
