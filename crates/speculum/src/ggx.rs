//! The GGX (Trowbridge-Reitz) microfacet model of a rough mirror, with
//! Smith shadowing-masking and visible-normal sampling: the math of a
//! mirror's `roughness` (Fresnel 1, so the only colour is the mirror's
//! reflectance).
//!
//! The formulas, in the local frame of the mirror, are on [`Ggx`].
//!
//! `∫ D(m) m.z dω = 1` over the hemisphere (the microfacets' projected area
//! is the macro surface's), and `∫ D_v(m) dω = 1` for every `v` above the
//! surface. This is Mitsuba 3's `roughconductor` with `distribution: ggx`,
//! `sample_visible: true` and a perfect reflector (`material: none`).

use crate::math::{D3, cos64, sin64, sqrt64};
use core::f64::consts::PI;

/// A GGX (Trowbridge-Reitz) distribution of microfacet normals with
/// isotropic width `alpha`:
///
/// ```text
/// local frame   z = the macro-surface normal; directions are unit and point away from the
///               surface (v towards the viewer, l towards what is reflected); f64
/// alpha         roughness^2 (0 < alpha <= 1)
/// D(m)          alpha^2 / (pi cos^4 tm (alpha^2 + tan^2 tm)^2)
///             = alpha^2 / (pi (m.z^2 (alpha^2 - 1) + 1)^2)           m.z > 0, else 0
/// G1(v)         2 / (1 + sqrt(1 + alpha^2 tan^2 tv)),  tan^2 tv = (1 - v.z^2) / v.z^2;  0 for v.z <= 0
/// G2(l, v)      G1(l) G1(v)                                         (separable Smith)
/// f(l, v)       D(h) G2(l, v) / (4 l.z v.z),  h = normalize(l + v)   (the BRDF, Fresnel 1)
/// D_v(m)        G1(v) max(0, v.m) D(m) / v.z                        (visible normals, Heitz 2014)
/// sampling      m ~ D_v (Heitz 2018), l = 2 (v.m) m - v,  pdf(l) = D_v(m) / (4 v.m)
/// weight        f(l, v) l.z / pdf(l) = G2(l, v) / G1(v) = G1(l)     (0 where l.z <= 0)
/// ```
///
/// # Guarantees
///
/// `alpha` is finite, `0 < alpha <= 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ggx {
    alpha: f64,
}

/// A reflected direction drawn from a [`Ggx`] lobe and its estimator
/// weight ([`Ggx::sample_reflection`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GgxSample {
    /// The microfacet normal drawn from the visible normals, unit, `z > 0`.
    pub normal: [f64; 3],
    /// The reflected direction `l = 2 (v.m) m - v`, unit (it may point
    /// below the surface, `z <= 0`; then `weight` is 0).
    pub direction: [f64; 3],
    /// `f(l, v) l.z / pdf(l) = G1(l)`, in `[0, 1]`.
    pub weight: f64,
}

impl Ggx {
    /// The distribution of width `alpha`; `None` unless `0 < alpha <= 1`
    /// (and finite).
    ///
    /// ```
    /// # use speculum::Ggx;
    /// assert_eq!(Ggx::new(0.25).map(|g| g.alpha()), Some(0.25));
    /// assert!(Ggx::new(0.0).is_none() && Ggx::new(f64::NAN).is_none() && Ggx::new(1.5).is_none());
    /// ```
    pub fn new(alpha: f64) -> Option<Ggx> {
        (alpha > 0.0 && alpha <= 1.0).then_some(Ggx { alpha })
    }

    /// The distribution of a mirror's `roughness`: `alpha = roughness^2`;
    /// `None` unless `0 < roughness <= 1` (roughness 0 is a perfect
    /// mirror, a delta, not a distribution). A roughness so small that its
    /// square underflows to 0 is `None` too.
    ///
    /// ```
    /// # use speculum::Ggx;
    /// assert_eq!(Ggx::from_roughness(0.2).map(|g| g.alpha()), Some(0.2f64 * 0.2));
    /// assert!(Ggx::from_roughness(0.0).is_none());
    /// ```
    pub fn from_roughness(roughness: f64) -> Option<Ggx> {
        if !(roughness > 0.0 && roughness <= 1.0) {
            return None;
        }
        Ggx::new(roughness * roughness)
    }

    /// The width `alpha`.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The normal distribution `D(m)` of a unit microfacet normal `m` in the
    /// local frame: `alpha^2 / (pi (m.z^2 (alpha^2 - 1) + 1)^2)`, 0 for
    /// `m.z <= 0`.
    ///
    /// ```
    /// # use speculum::Ggx;
    /// // At the macro normal D = 1 / (pi alpha^2).
    /// let g = Ggx::new(0.5).unwrap();
    /// assert!((g.ndf([0.0, 0.0, 1.0]) - 1.0 / (std::f64::consts::PI * 0.25)).abs() < 1e-12);
    /// ```
    pub fn ndf(&self, m: [f64; 3]) -> f64 {
        let z = m[2];
        if !(z > 0.0) {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        let k = z * z * (a2 - 1.0) + 1.0;
        a2 / (PI * k * k)
    }

    /// Smith's masking `G1(v)` of a unit direction `v` in the local frame:
    /// `2 / (1 + sqrt(1 + alpha^2 tan^2 theta_v))`, 0 for `v.z <= 0`.
    ///
    /// ```
    /// # use speculum::Ggx;
    /// // alpha = 1, theta = 45 degrees: tan^2 = 1, G1 = 2 / (1 + sqrt 2).
    /// let g = Ggx::new(1.0).unwrap();
    /// let h = std::f64::consts::FRAC_1_SQRT_2;
    /// assert!((g.g1([h, 0.0, h]) - 2.0 / (1.0 + 2f64.sqrt())).abs() < 1e-12);
    /// ```
    pub fn g1(&self, v: [f64; 3]) -> f64 {
        let z = v[2];
        if !(z > 0.0) {
            return 0.0;
        }
        let z2 = (z * z).min(1.0);
        let tan2 = (1.0 - z2) / z2;
        2.0 / (1.0 + sqrt64(1.0 + self.alpha * self.alpha * tan2))
    }

    /// The shadowing-masking `G2(l, v) = G1(l) G1(v)`.
    pub fn g2(&self, l: [f64; 3], v: [f64; 3]) -> f64 {
        self.g1(l) * self.g1(v)
    }

    /// The BRDF with Fresnel 1: `D(h) G2(l, v) / (4 l.z v.z)`, `h =
    /// normalize(l + v)`; 0 unless both directions are above the surface.
    pub fn brdf(&self, l: [f64; 3], v: [f64; 3]) -> f64 {
        if !(l[2] > 0.0 && v[2] > 0.0) {
            return 0.0;
        }
        let Some(h) = normalize(D3::from_array(l) + D3::from_array(v)) else {
            return 0.0;
        };
        self.ndf(h.to_array()) * self.g2(l, v) / (4.0 * l[2] * v[2])
    }

    /// The density of visible normals `D_v(m) = G1(v) max(0, v.m) D(m) /
    /// v.z` (per unit solid angle of `m`), 0 for `v.z <= 0`.
    pub fn vndf_pdf(&self, v: [f64; 3], m: [f64; 3]) -> f64 {
        if !(v[2] > 0.0) {
            return 0.0;
        }
        self.g1(v) * D3::from_array(v).dot(D3::from_array(m)).max(0.0) * self.ndf(m) / v[2]
    }

    /// A microfacet normal drawn from the visible normals `D_v` of the unit
    /// view direction `v`, from a point `u` of the unit square (Heitz 2018,
    /// "Sampling the GGX Distribution of Visible Normals", JCGT 7(4)):
    ///
    /// ```text
    /// vh = normalize(alpha v.x, alpha v.y, v.z)           the view in the hemisphere configuration
    /// t1 = normalize(-vh.y, vh.x, 0) (x where vh = z),  t2 = vh x t1
    /// r = sqrt(u0), phi = 2 pi u1, p1 = r cos phi, p2 = r sin phi
    /// s = (1 + vh.z) / 2, p2 = (1 - s) sqrt(1 - p1^2) + s p2
    /// nh = p1 t1 + p2 t2 + sqrt(max(0, 1 - p1^2 - p2^2)) vh
    /// m = normalize(alpha nh.x, alpha nh.y, max(0, nh.z))
    /// ```
    ///
    /// The map from the square is continuous, so stratified or
    /// low-discrepancy points stay well spread over the lobe. `None` when
    /// `v` is not above the surface (`v.z <= 0`) or not finite.
    ///
    /// ```
    /// # use speculum::Ggx;
    /// let g = Ggx::new(0.3).unwrap();
    /// let m = g.sample_vndf([0.0, 0.0, 1.0], [0.0, 0.0]).unwrap();
    /// // Looking straight down, the square's corner u = (0, 0) is the macro normal.
    /// assert!((m[2] - 1.0).abs() < 1e-12);
    /// assert!(g.sample_vndf([1.0, 0.0, 0.0], [0.5, 0.5]).is_none());
    /// ```
    pub fn sample_vndf(&self, v: [f64; 3], u: [f64; 2]) -> Option<[f64; 3]> {
        if !(v[2] > 0.0) || !v.iter().all(|c| c.is_finite()) {
            return None;
        }
        let a = self.alpha;
        let vh = normalize(D3::new(a * v[0], a * v[1], v[2]))?;
        let lensq = vh.x * vh.x + vh.y * vh.y;
        let t1 = if lensq > 0.0 {
            D3::new(-vh.y, vh.x, 0.0) * (1.0 / sqrt64(lensq))
        } else {
            D3::new(1.0, 0.0, 0.0)
        };
        let t2 = vh.cross(t1);
        let [p1, mut p2] = vndf_disc_point(u);
        let s = 0.5 * (1.0 + vh.z);
        p2 = (1.0 - s) * sqrt64((1.0 - p1 * p1).max(0.0)) + s * p2;
        let pz = sqrt64((1.0 - p1 * p1 - p2 * p2).max(0.0));
        let nh = t1 * p1 + t2 * p2 + vh * pz;
        normalize(D3::new(a * nh.x, a * nh.y, nh.z.max(0.0))).map(D3::to_array)
    }

    /// One reflected direction for the view `v`: a visible normal `m` from
    /// [`sample_vndf`](Self::sample_vndf), `l = 2 (v.m) m - v`, and the
    /// estimator's weight `G1(l)` (0 when `l` points below the surface),
    /// so that the mean of `weight * L(l)` over `u` uniform in the square
    /// is `∫ f(l, v) L(l) l.z dω_l`. `None` as for `sample_vndf`.
    ///
    /// ```
    /// # use speculum::Ggx;
    /// let g = Ggx::new(0.04).unwrap();
    /// let s = g.sample_reflection([0.0, 0.0, 1.0], [0.25, 0.75]).unwrap();
    /// // A narrow lobe: the reflection stays close to the normal, and the weight close to 1.
    /// assert!(s.direction[2] > 0.99 && s.weight > 0.99 && s.weight <= 1.0);
    /// ```
    pub fn sample_reflection(&self, v: [f64; 3], u: [f64; 2]) -> Option<GgxSample> {
        let m = self.sample_vndf(v, u)?;
        let direction = ggx_reflect(v, m);
        Some(GgxSample {
            normal: m,
            direction,
            weight: self.g1(direction),
        })
    }
}

/// The point of the unit disc that [`Ggx::sample_vndf`] starts from for
/// the point `u` of the unit square: `sqrt(u0) (cos, sin)(2 pi u1)`
/// (`u0` clamped to `[0, 1]`). A renderer that draws the same points for
/// every pixel can make these once (`speculum-wgpu`'s glossy filter).
///
/// ```
/// # use speculum::vndf_disc_point;
/// let [x, y] = vndf_disc_point([0.25, 0.25]);
/// assert!(x.abs() < 1e-12 && (y - 0.5).abs() < 1e-12);
/// ```
pub fn vndf_disc_point(u: [f64; 2]) -> [f64; 2] {
    let r = sqrt64(u[0].clamp(0.0, 1.0));
    let phi = 2.0 * PI * u[1];
    [r * cos64(phi), r * sin64(phi)]
}

/// `2 (v.m) m - v`: `v` reflected about the unit normal `m` (both pointing
/// away from the surface).
///
/// ```
/// # use speculum::ggx_reflect;
/// assert_eq!(ggx_reflect([0.6, 0.0, 0.8], [0.0, 0.0, 1.0]), [-0.6, 0.0, 0.8]);
/// ```
pub fn ggx_reflect(v: [f64; 3], m: [f64; 3]) -> [f64; 3] {
    let (v, m) = (D3::from_array(v), D3::from_array(m));
    (m * (2.0 * v.dot(m)) - v).to_array()
}

fn normalize(v: D3) -> Option<D3> {
    let len = v.length();
    (len > 0.0 && len.is_finite()).then(|| v * (1.0 / len))
}
