//! The glossy-mirror filter's taps: weights that integrate to the
//! directional albedo, a footprint that grows with the distance and
//! stretches at grazing angles.

use speculum::{Ggx, GlossyTap, glossy_tap, hammersley, tangent_frame};

const N: u32 = 1024;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The view at `theta` from the floor's normal (+y), in the x-y plane.
fn view(theta: f64) -> [f64; 3] {
    [theta.sin(), theta.cos(), 0.0]
}

fn taps(roughness: f64, v: [f64; 3], s: f64) -> Vec<GlossyTap> {
    let ggx = Ggx::from_roughness(roughness).unwrap();
    (0..N)
        .map(|i| {
            let u = hammersley(i, N).unwrap();
            glossy_tap(&ggx, [0.5, 0.0, -1.0], [0.0, 1.0, 0.0], v, s, u).unwrap()
        })
        .collect()
}

#[test]
fn tangent_frames_are_orthonormal_and_right_handed() {
    for n in [
        [0.0, 1.0, 0.0],
        [0.0, 0.0, -1.0],
        [0.6, 0.0, 0.8],
        [-0.48, 0.6, -0.64],
        [0.0, -1.0, 0.0],
    ] {
        let (t, b) = tangent_frame(n).unwrap();
        let cross = [
            t[1] * b[2] - t[2] * b[1],
            t[2] * b[0] - t[0] * b[2],
            t[0] * b[1] - t[1] * b[0],
        ];
        for (got, want) in [
            (dot(t, t), 1.0),
            (dot(b, b), 1.0),
            (dot(t, b), 0.0),
            (dot(t, n), 0.0),
            (dot(b, n), 0.0),
        ] {
            assert!((got - want).abs() < 1e-12, "{n:?}: {got} != {want}");
        }
        for c in 0..3 {
            assert!((cross[c] - n[c]).abs() < 1e-12, "{n:?}");
        }
    }
}

#[test]
fn the_mean_weight_is_the_directional_albedo() {
    // The albedo by the midpoint rule over the hemisphere, an
    // independent computation: ∫ f(l, v) l.z dω in (theta, phi).
    for (roughness, theta_v) in [(0.2, 0.0), (0.5, 0.5), (0.5, 1.2)] {
        let ggx = Ggx::from_roughness(roughness).unwrap();
        let vl = [f64::sin(theta_v), 0.0, f64::cos(theta_v)];
        let (nt, np) = (800, 400);
        let mut albedo = 0.0;
        for i in 0..nt {
            let th = (f64::from(i) + 0.5) / f64::from(nt) * core::f64::consts::FRAC_PI_2;
            for j in 0..np {
                let ph = (f64::from(j) + 0.5) / f64::from(np) * 2.0 * core::f64::consts::PI;
                let l = [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()];
                albedo += ggx.brdf(l, vl) * l[2] * th.sin();
            }
        }
        albedo *= core::f64::consts::FRAC_PI_2 / f64::from(nt) * 2.0 * core::f64::consts::PI
            / f64::from(np);
        let t = taps(roughness, view(theta_v), 0.5);
        let mean = t.iter().map(|t| t.weight).sum::<f64>() / f64::from(N);
        assert!(
            (mean - albedo).abs() < 0.01,
            "roughness {roughness}, theta_v {theta_v}: taps {mean}, integral {albedo}"
        );
    }
}

#[test]
fn each_tap_stands_for_its_share_of_the_solid_angle() {
    // The taps' shares 1 / (N pdf) are an importance-sampled estimate of
    // solid angle: over the directions above the mirror they sum to the
    // hemisphere's 2 pi, and weighted by l.n to its projected pi (worked
    // by hand), if `pdf` is the density the taps are drawn from.
    let n = 1 << 16;
    for (roughness, theta_v) in [(0.6, 0.0), (0.7, 0.6), (0.9, 1.0)] {
        let ggx = Ggx::from_roughness(roughness).unwrap();
        let (mut omega, mut projected) = (0.0, 0.0);
        for i in 0..n {
            let u = hammersley(i, n).unwrap();
            let t = glossy_tap(&ggx, [0.0; 3], [0.0, 1.0, 0.0], view(theta_v), 0.5, u).unwrap();
            if t.direction[1] > 0.0 {
                assert!(t.pdf > 0.0 && t.pdf.is_finite(), "{t:?}");
                omega += 1.0 / (f64::from(n) * t.pdf);
                projected += t.direction[1] / (f64::from(n) * t.pdf);
            }
        }
        let pi = core::f64::consts::PI;
        for (got, want, what) in [
            (omega, 2.0 * pi, "solid angle"),
            (projected, pi, "projected"),
        ] {
            assert!(
                (got - want).abs() < 0.02 * want,
                "roughness {roughness}, theta_v {theta_v}: {what} {got}, want {want}"
            );
        }
    }
}

#[test]
fn a_narrow_lobe_reads_the_perfect_reflection() {
    // Roughness 0.01 (alpha 1e-4) seen at 40 degrees: every tap is near
    // the point 2 along the mirror direction. GGX has long tails: the
    // last Hammersley point (u = 1 - 1/2048) draws a slope of about
    // alpha sqrt(u / (1 - u)) = 45 alpha, which turns l by twice that,
    // 0.009 rad, 0.018 at distance 2.
    let v = view(0.7);
    let r = [-v[0], v[1], v[2]];
    for t in taps(0.01, v, 0.5) {
        let p = [t.point[0] / 0.5, t.point[1] / 0.5, t.point[2] / 0.5];
        let want = [0.5 + 2.0 * r[0], 2.0 * r[1], -1.0 + 2.0 * r[2]];
        for c in 0..3 {
            assert!((p[c] - want[c]).abs() < 0.02, "{p:?} vs {want:?}");
        }
        assert!(t.weight > 0.999);
    }
}

#[test]
fn the_footprint_grows_with_the_distance() {
    // The same directions at distance 1 and 3: the taps' offsets from
    // the central point scale by 3 (a point and its direction: (s x + l) / s).
    let v = view(0.4);
    let r = [-v[0], v[1], v[2]];
    let spread = |s: f64| {
        taps(0.3, v, s)
            .iter()
            .map(|t| {
                let p = [t.point[0] / s, t.point[1] / s, t.point[2] / s];
                let c = [0.5 + r[0] / s, r[1] / s, -1.0 + r[2] / s];
                dot(
                    [p[0] - c[0], p[1] - c[1], p[2] - c[2]],
                    [p[0] - c[0], p[1] - c[1], p[2] - c[2]],
                )
                .sqrt()
            })
            .sum::<f64>()
    };
    let ratio = spread(1.0 / 3.0) / spread(1.0);
    assert!((ratio - 3.0).abs() < 1e-9, "{ratio}");
}

#[test]
fn at_grazing_angles_the_lobe_stretches_along_the_plane_of_incidence() {
    // Mean absolute angle of l from the mirror direction r, in the
    // plane of incidence (x-y) and across it (z). Head-on the lobe is
    // round; at 75 degrees the across spread shrinks by about
    // cos(75 deg) = 0.26 relative to the in-plane one.
    let anisotropy = |theta: f64| {
        let v = view(theta);
        let r = [-v[0], v[1], v[2]];
        let in_plane_axis = [r[1], -r[0], 0.0];
        let (mut along, mut across) = (0.0, 0.0);
        for t in taps(0.3, v, 0.5) {
            along += dot(t.direction, in_plane_axis).abs();
            across += t.direction[2].abs();
        }
        along / across
    };
    let head_on = anisotropy(0.0);
    assert!((head_on - 1.0).abs() < 0.05, "{head_on}");
    let grazing = anisotropy(75f64.to_radians());
    assert!(grazing > 2.0, "{grazing}");
}

#[test]
fn degenerate_input_has_no_tap() {
    let ggx = Ggx::from_roughness(0.3).unwrap();
    let n = [0.0, 1.0, 0.0];
    assert!(glossy_tap(&ggx, [0.0; 3], n, [0.0, -1.0, 0.0], 1.0, [0.5, 0.5]).is_none());
    assert!(glossy_tap(&ggx, [0.0; 3], n, [0.0, 1.0, 0.0], -1.0, [0.5, 0.5]).is_none());
    assert!(glossy_tap(&ggx, [0.0; 3], n, [0.0, 1.0, 0.0], f64::NAN, [0.5, 0.5]).is_none());
    assert!(glossy_tap(&ggx, [0.0; 3], [0.0; 3], [0.0, 1.0, 0.0], 1.0, [0.5, 0.5]).is_none());
    // At infinity the tap is the direction itself.
    let t = glossy_tap(&ggx, [1.0, 2.0, 3.0], n, [0.0, 1.0, 0.0], 0.0, [0.5, 0.5]).unwrap();
    assert_eq!(t.point[3], 0.0);
    assert_eq!([t.point[0], t.point[1], t.point[2]], t.direction);
}
