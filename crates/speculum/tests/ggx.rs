//! The GGX lobe of a rough mirror against independent computations:
//! quadrature of the distributions, hand-worked masking values, and a
//! chi-square test of the visible-normal sampler against the density it
//! claims.

use core::f64::consts::{FRAC_PI_2, PI};
use speculum::{Ggx, ggx_reflect};

/// The widths tested: roughness 0.05, 0.2, 0.5 and 1 (alpha = roughness^2).
const ALPHAS: [f64; 4] = [0.0025, 0.04, 0.25, 1.0];

fn dir(theta: f64, phi: f64) -> [f64; 3] {
    [
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `∫ f(w) dω` over the upper hemisphere by the midpoint rule in `(t, phi)`,
/// with `theta = atan(alpha tan(t pi / 2))` so that the points crowd where
/// a lobe of width `alpha` is (a change of variable, not the sampler):
/// `d theta / dt = (pi / 2) alpha sec^2(t pi / 2) / (1 + alpha^2 tan^2(t pi / 2))`.
fn hemisphere_integral(alpha: f64, nt: usize, nphi: usize, f: impl Fn([f64; 3]) -> f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) / nt as f64;
        let s = (t * FRAC_PI_2).tan();
        let theta = (alpha * s).atan();
        let sec2 = 1.0 + s * s;
        let dtheta = FRAC_PI_2 * alpha * sec2 / (1.0 + alpha * alpha * s * s) / nt as f64;
        for j in 0..nphi {
            let phi = 2.0 * PI * (j as f64 + 0.5) / nphi as f64;
            sum += f(dir(theta, phi)) * theta.sin() * dtheta * (2.0 * PI / nphi as f64);
        }
    }
    sum
}

#[test]
fn the_ndf_integrates_to_one_over_projected_area() {
    // ∫ D(m) cos(theta_m) dω = 2 pi ∫_0^{pi/2} D(theta) cos(theta) sin(theta) d theta,
    // by the plain midpoint rule in theta (400 000 steps: 640 per alpha of the
    // narrowest lobe).
    let n = 400_000;
    for alpha in ALPHAS {
        let g = Ggx::new(alpha).unwrap();
        let h = FRAC_PI_2 / n as f64;
        let integral: f64 = (0..n)
            .map(|i| {
                let theta = (i as f64 + 0.5) * h;
                g.ndf(dir(theta, 0.0)) * theta.cos() * theta.sin() * h
            })
            .sum::<f64>()
            * 2.0
            * PI;
        assert!(
            (integral - 1.0).abs() < 1e-4,
            "alpha {alpha}: ∫ D cos = {integral}"
        );
    }
}

#[test]
fn the_ndf_is_the_trowbridge_reitz_formula() {
    // alpha = 0.5, theta_m = 30 degrees, worked by hand:
    // cos^4 = (3/4)^2 = 9/16, tan^2 = 1/3, alpha^2 + tan^2 = 1/4 + 1/3 = 7/12,
    // D = (1/4) / (pi (9/16) (49/144)) = (1/4) (16 * 144) / (9 * 49 pi) = 64 / (49 pi).
    let g = Ggx::new(0.5).unwrap();
    let d = g.ndf(dir(30f64.to_radians(), 1.0));
    assert!((d - 64.0 / (49.0 * PI)).abs() < 1e-12, "{d}");
    assert_eq!(g.ndf([0.0, 1.0, 0.0]), 0.0);
    assert_eq!(g.ndf([0.0, 0.6, -0.8]), 0.0);
}

#[test]
fn g1_matches_hand_worked_values() {
    // G1 = 2 / (1 + sqrt(1 + alpha^2 tan^2 theta)):
    // alpha 1, 45 degrees: tan^2 = 1, G1 = 2 / (1 + sqrt 2) = 2 (sqrt 2 - 1) = 0.828427...
    // alpha 0.5, 60 degrees: tan^2 = 3, 1 + 0.75 = 7/4, G1 = 2 / (1 + sqrt(7) / 2)
    //     = 4 / (2 + sqrt 7) = 4 (sqrt 7 - 2) / 3 = 0.861002...
    // alpha 0.2, 30 degrees: tan^2 = 1/3, G1 = 2 / (1 + sqrt(1 + 0.04 / 3)) = 0.996689...
    let cases = [
        (1.0, 45.0, 0.828_427_124_746_190_3),
        (0.5, 60.0, 0.861_001_748_086_121),
        (0.2, 30.0, 0.996_688_705_414_994),
    ];
    for (alpha, deg, expected) in cases {
        let g = Ggx::new(alpha).unwrap();
        let v = dir(f64::to_radians(deg), 0.7);
        assert!(
            (g.g1(v) - expected).abs() < 1e-12,
            "alpha {alpha}, {deg} degrees: {}",
            g.g1(v)
        );
    }
    let g = Ggx::new(0.3).unwrap();
    assert_eq!(g.g1([0.0, 0.0, 1.0]), 1.0, "no masking head-on");
    assert_eq!(g.g1([1.0, 0.0, 0.0]), 0.0, "full masking at grazing");
    assert_eq!(g.g1([0.0, 0.6, -0.8]), 0.0, "below the surface");
    let (l, v) = (dir(0.4, 0.0), dir(1.1, 2.0));
    assert!((g.g2(l, v) - g.g1(l) * g.g1(v)).abs() < 1e-15);
}

#[test]
fn visible_normals_integrate_to_one_for_every_view() {
    // ∫ G1(v) max(0, v.m) D(m) / v.z dω_m = 1: the projected area of the
    // visible microfacets is that of the macro surface (Heitz 2014). A check of
    // D and G1 together, by quadrature.
    for alpha in ALPHAS {
        let g = Ggx::new(alpha).unwrap();
        for deg in [0.0, 30.0, 60.0, 80.0, 89.0] {
            let v = dir(f64::to_radians(deg), 0.3);
            let integral = hemisphere_integral(alpha, 800, 800, |m| g.vndf_pdf(v, m));
            assert!(
                (integral - 1.0).abs() < 2e-3,
                "alpha {alpha}, view at {deg} degrees: ∫ D_v = {integral}"
            );
        }
    }
}

/// A fixed-seed generator for the tests' random points (splitmix64).
struct SplitMix(u64);

impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn sampled_normals_follow_the_visible_normal_density() {
    // 100 000 normals from fixed-seed uniform points, binned in theta (16 bins of
    // equal projected-area mass of D: tan theta_k = alpha sqrt(k / (16 - k))) and
    // phi (8 bins); the expected count of each bin is N times the quadrature of
    // D_v over it (32 x 32 midpoints a bin). Chi-square over the 128 bins: 127
    // degrees of freedom, mean 127 and standard deviation 16; 230 is over six
    // standard deviations. Sampling D cos instead of D_v, or mirroring phi, gives
    // thousands.
    const N: usize = 100_000;
    const NT: usize = 16;
    const NP: usize = 8;
    for (alpha, deg) in [(0.04, 0.0), (0.04, 70.0), (0.25, 45.0), (1.0, 75.0)] {
        let g = Ggx::new(alpha).unwrap();
        let v = dir(f64::to_radians(deg), 0.0);
        let edges: Vec<f64> = (0..=NT)
            .map(|k| {
                if k == NT {
                    FRAC_PI_2
                } else {
                    (alpha * (k as f64 / (NT - k) as f64).sqrt()).atan()
                }
            })
            .collect();
        let bin_of = |m: [f64; 3]| {
            let theta = m[2].clamp(-1.0, 1.0).acos();
            let phi = m[1].atan2(m[0]).rem_euclid(2.0 * PI);
            let t = edges.partition_point(|&e| e <= theta).clamp(1, NT) - 1;
            let p = ((phi / (2.0 * PI) * NP as f64) as usize).min(NP - 1);
            t * NP + p
        };
        let mut observed = [0usize; NT * NP];
        let mut rng = SplitMix(0x5eed ^ ((deg as u64) << 8) ^ alpha.to_bits());
        for _ in 0..N {
            let u = [rng.next_f64(), rng.next_f64()];
            let m = g.sample_vndf(v, u).unwrap();
            assert!(m[2] > 0.0 && (dot(m, m) - 1.0).abs() < 1e-12);
            assert!(dot(m, v) >= -1e-12, "a sampled normal is visible: {m:?}");
            observed[bin_of(m)] += 1;
        }
        let mut chi2 = 0.0;
        let mut total = 0.0;
        for t in 0..NT {
            for p in 0..NP {
                let q = 32;
                let (t0, t1) = (edges[t], edges[t + 1]);
                let mut prob = 0.0;
                for i in 0..q {
                    let theta = t0 + (t1 - t0) * (i as f64 + 0.5) / q as f64;
                    for j in 0..q {
                        let phi = 2.0 * PI * (p as f64 + (j as f64 + 0.5) / q as f64) / NP as f64;
                        prob += g.vndf_pdf(v, dir(theta, phi))
                            * theta.sin()
                            * ((t1 - t0) / q as f64)
                            * (2.0 * PI / NP as f64 / q as f64);
                    }
                }
                total += prob;
                let expected = prob * N as f64;
                let o = observed[t * NP + p] as f64;
                if expected > 0.0 {
                    chi2 += (o - expected) * (o - expected) / expected;
                } else {
                    assert_eq!(o, 0.0, "samples where D_v is 0");
                }
            }
        }
        assert!((total - 1.0).abs() < 5e-3, "alpha {alpha}, {deg}: {total}");
        assert!(
            chi2 < 230.0,
            "alpha {alpha}, view {deg} degrees: chi2 {chi2}"
        );
    }
}

#[test]
fn the_sample_weight_is_the_brdf_times_cosine_over_the_pdf() {
    // At each sampled l: f(l, v) l.z / (D_v(m) / (4 v.m)) from the definitions
    // (brdf and vndf_pdf) equals the weight the sampler reports, G1(l).
    let mut rng = SplitMix(7);
    for alpha in ALPHAS {
        let g = Ggx::new(alpha).unwrap();
        for _ in 0..2000 {
            let v = dir(rng.next_f64() * 1.5, rng.next_f64() * 2.0 * PI);
            let s = g
                .sample_reflection(v, [rng.next_f64(), rng.next_f64()])
                .unwrap();
            assert_eq!(s.direction, ggx_reflect(v, s.normal));
            if s.direction[2] <= 0.0 {
                assert_eq!(s.weight, 0.0);
                continue;
            }
            let pdf = g.vndf_pdf(v, s.normal) / (4.0 * dot(v, s.normal));
            let ratio = g.brdf(s.direction, v) * s.direction[2] / pdf;
            assert!(
                (ratio - s.weight).abs() <= 1e-9 * ratio.max(1.0),
                "alpha {alpha}: {ratio} vs {}",
                s.weight
            );
            assert!((0.0..=1.0).contains(&s.weight));
        }
    }
}

#[test]
fn degenerate_input_has_no_answer() {
    assert!(Ggx::new(-0.1).is_none());
    assert!(Ggx::new(f64::INFINITY).is_none());
    assert!(Ggx::from_roughness(f64::NAN).is_none());
    assert!(Ggx::from_roughness(1.01).is_none());
    assert!(
        Ggx::from_roughness(1e-300).is_none(),
        "alpha underflows to 0"
    );
    let g = Ggx::from_roughness(1.0).unwrap();
    assert!(g.sample_vndf([0.0, 0.0, -1.0], [0.5, 0.5]).is_none());
    assert!(g.sample_vndf([f64::NAN, 0.0, 1.0], [0.5, 0.5]).is_none());
    assert!(g.sample_reflection([0.0, 1.0, 0.0], [0.5, 0.5]).is_none());
    // Points outside the square are clamped, never NaN.
    let m = g.sample_vndf([0.0, 0.0, 1.0], [2.0, -1.0]).unwrap();
    assert!(m.iter().all(|c| c.is_finite()));
}
