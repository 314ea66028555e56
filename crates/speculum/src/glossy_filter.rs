//! The glossy-mirror filter of a renderer that draws a rough mirror from
//! the image of its reflected pass: for each of a few GGX directions, where
//! to read that image, and with what weight. The wgpu renderer's shader
//! (`glossy.wgsl`) computes the same, in f32.
//!
//! ```text
//! x        a point of the mirror, n its unit normal (front side), v the unit direction from x
//!          to the eye (v.n > 0); directions point away from the mirror
//! s        1 / t, t the distance from x to what the perfect reflection meets (the reflected
//!          pass's depth at x's pixel); s = 0: at infinity (the pass's background)
//! u_i      the i-th of N points of the Hammersley set: ((i + 1/2) / N, radical inverse of i)
//! frame    (t, b, n) = tangent_frame(n); v_local = (v.t, v.b, v.n)
//! m_i      Ggx::sample_vndf(v_local, u_i), in world space
//! l_i      2 (v.m_i) m_i - v;   w_i = G1(l_i)  (0 where l_i.n <= 0)
//! tap_i    the homogeneous point (s x + l_i, s): the point x + t l_i, the direction l_i at infinity
//! s_i      1 / the distance from x to what the reflected pass drew at T tap_i's pixel
//! tap'_i   (s_i x + l_i, s_i): glossy_tap with s_i, one step towards where the ray along
//!          l_i meets what the pass drew
//! colour   reflectance * sum_i w_i c(T tap'_i) / N, T the matrix that takes a world point to
//!          where the reflected pass draws it (projective_texture_matrix_rect), c that image
//! ```
//!
//! This is the tracer's estimator (mean of `G1(l) L(l)` over visible
//! normals, see [`Ggx`]) with one approximation: the ray along `l_i` is
//! taken to meet what the reflected pass drew at the distance found by one
//! step from the central ray's (a ray that passes by a near object's edge
//! and goes on to the far background reads the background, not the
//! object), and what is there is what the pass drew at that point's pixel.
//! So the footprint widens with `t` (a rough floor shows the foot of a post
//! sharp and its top blurred), and with the angle of view (at grazing
//! angles the lobe stretches along the plane of incidence: a tilt `d` of
//! the microfacet across that plane turns `l` by about `2 d cos(theta_v)`,
//! in it by `2 d`). The mean of `w_i` is the directional albedo
//! `∫ f cos dω`, so the filter darkens as the tracer does.
//!
//! How many taps, and whether each is read at a point or blurred over the
//! solid angle `1 / (N pdf(l_i))` it stands for ([`GlossyTap::pdf`]):
//! [`glossy_taps`]. Blurred taps let a wide lobe take as few taps as a
//! narrow one.

use crate::ggx::{Ggx, ggx_reflect};
use crate::math::{D3, abs64, sqrt64};

/// The most taps [`glossy_taps`] asks for.
pub const MAX_GLOSSY_TAPS: u32 = 16;

/// How a renderer samples the lobe of a mirror of some roughness
/// ([`glossy_taps`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GlossyTaps {
    /// How many taps (Hammersley points) per pixel.
    pub count: u32,
    /// Whether each tap reads the reflected image blurred over its share
    /// of the lobe's solid angle, `1 / (count pdf)` ([`GlossyTap::pdf`]),
    /// rather than at a point.
    pub prefiltered: bool,
}

/// How many taps a renderer takes per pixel for a mirror of `roughness`,
/// and whether it blurs them: `N = 8 ceil(32 alpha)`, `alpha =
/// roughness^2`, read at points up to [`MAX_GLOSSY_TAPS`] (8 taps up to
/// roughness 0.177, 16 up to 0.25); beyond that, where the lobe would need
/// 24 to 64 points, 8 taps each blurred over its share of the lobe, so a
/// rough mirror costs what a barely rough one does. The lobe's footprint
/// grows as `alpha`, and so does the number of distinct texels its taps
/// must cover; measured against the tracer in docs/techniques.md ("Glossy
/// mirrors"). A roughness outside `(0, 1]` (or NaN) takes 8 point taps.
///
/// ```
/// # use speculum::{GlossyTaps, glossy_taps};
/// let points = |count| GlossyTaps { count, prefiltered: false };
/// assert_eq!(glossy_taps(0.05), points(8));
/// assert_eq!(glossy_taps(0.2), points(16));
/// assert_eq!(glossy_taps(0.25), points(16));
/// assert_eq!(glossy_taps(0.3), GlossyTaps { count: 8, prefiltered: true });
/// assert_eq!(glossy_taps(1.0), GlossyTaps { count: 8, prefiltered: true });
/// assert_eq!(glossy_taps(f64::NAN), points(8));
/// ```
pub fn glossy_taps(roughness: f64) -> GlossyTaps {
    if !(roughness > 0.0 && roughness <= 1.0) {
        return GlossyTaps {
            count: 8,
            prefiltered: false,
        };
    }
    let alpha = roughness * roughness;
    // ceil without std: 32 alpha is in (0, 32].
    let steps = 32.0 * alpha;
    let mut k = steps as u32;
    if (k as f64) < steps {
        k += 1;
    }
    let points = (8 * k).max(8);
    if points <= MAX_GLOSSY_TAPS {
        GlossyTaps {
            count: points,
            prefiltered: false,
        }
    } else {
        GlossyTaps {
            count: 8,
            prefiltered: true,
        }
    }
}

/// One read of the reflected image ([`glossy_tap`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlossyTap {
    /// The homogeneous world point `(s x + l, s)`: where the scattered
    /// ray along `l` is taken to meet the reflected scene.
    pub point: [f64; 4],
    /// The reflected direction `l`, unit.
    pub direction: [f64; 3],
    /// Its estimator weight `G1(l)` (0 where `l` points below the mirror).
    pub weight: f64,
    /// The density, per steradian, of the reflected directions the taps
    /// are drawn from, at `l`: `D_v(m) / (4 v.m) = G1(v) D(m) / (4 v.n)`.
    /// Each of `N` taps so stands for a share `1 / (N pdf)` of the solid
    /// angle around it, which a renderer reading a prefiltered image can
    /// blur each tap by (`glossy.wgsl`: the level of the reflection's
    /// pyramid whose kernel covers that share).
    pub pdf: f64,
}

/// The `i`-th of the `n` points of the Hammersley set in the unit square:
/// `((i + 1/2) / n, radical inverse of i in base 2)`. `None` unless
/// `i < n`.
///
/// ```
/// # use speculum::hammersley;
/// assert_eq!(hammersley(0, 4), Some([0.125, 0.0]));
/// assert_eq!(hammersley(1, 4), Some([0.375, 0.5]));
/// assert_eq!(hammersley(3, 4), Some([0.875, 0.75]));
/// assert_eq!(hammersley(4, 4), None);
/// ```
pub fn hammersley(i: u32, n: u32) -> Option<[f64; 2]> {
    (i < n).then(|| {
        [
            (f64::from(i) + 0.5) / f64::from(n),
            f64::from(i.reverse_bits()) / 4_294_967_296.0,
        ]
    })
}

/// Two unit vectors `t`, `b` that make `(t, b, n)` a right-handed
/// orthonormal frame (`t x b = n`) around the unit normal `n` (Duff et
/// al. 2017, "Building an Orthonormal Basis, Revisited"). `None` unless
/// `n` is finite and of length 1 (within 1e-6).
///
/// ```
/// # use speculum::tangent_frame;
/// let (t, b) = tangent_frame([0.0, 0.0, 1.0]).unwrap();
/// assert_eq!((t, b), ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]));
/// assert!(tangent_frame([0.0, 0.0, 2.0]).is_none());
/// ```
pub fn tangent_frame(n: [f64; 3]) -> Option<([f64; 3], [f64; 3])> {
    let len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if !len2.is_finite() || abs64(len2 - 1.0) > 2e-6 {
        return None;
    }
    let sign = if n[2] >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n[2]);
    let b = n[0] * n[1] * a;
    Some((
        [1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]],
        [b, sign + n[1] * n[1] * a, -n[1]],
    ))
}

/// The tap of the point `u` of the unit square (see the module docs): the
/// visible normal drawn from `u` for the view `v` at the mirror point `x`
/// with normal `n`, the reflected direction and its weight, and the point
/// at `1 / inv_distance` along it. `None` when `v` is not above the mirror
/// (`v.n <= 0`), `n` is not unit, or `inv_distance` is negative or not
/// finite.
///
/// ```
/// # use speculum::{Ggx, glossy_tap};
/// let ggx = Ggx::from_roughness(0.2).unwrap();
/// // Looking straight down at a floor from 2 above, what it reflects 4 away.
/// let tap = glossy_tap(&ggx, [0.0; 3], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], 0.25, [0.0, 0.0]).unwrap();
/// // The corner u = (0, 0) is the macro normal: the perfect reflection.
/// let p = tap.point;
/// assert!((p[1] / p[3] - 4.0).abs() < 1e-9 && p[0].abs() < 1e-9 && p[2].abs() < 1e-9);
/// assert!(tap.weight > 0.99);
/// ```
pub fn glossy_tap(
    ggx: &Ggx,
    x: [f64; 3],
    n: [f64; 3],
    v: [f64; 3],
    inv_distance: f64,
    u: [f64; 2],
) -> Option<GlossyTap> {
    if !(inv_distance >= 0.0 && inv_distance.is_finite()) {
        return None;
    }
    let (t, b) = tangent_frame(n)?;
    let (t, b, nn, vv) = (
        D3::from_array(t),
        D3::from_array(b),
        D3::from_array(n),
        D3::from_array(v),
    );
    let local = [vv.dot(t), vv.dot(b), vv.dot(nn)];
    let m = ggx.sample_vndf(local, u)?;
    let l_local = ggx_reflect(local, m);
    let weight = ggx.g1(l_local);
    let vm = local[0] * m[0] + local[1] * m[1] + local[2] * m[2];
    let pdf = if vm > 0.0 {
        ggx.vndf_pdf(local, m) / (4.0 * vm)
    } else {
        0.0
    };
    let l = t * l_local[0] + b * l_local[1] + nn * l_local[2];
    let len = sqrt64(l.dot(l));
    let l = l * (1.0 / len);
    let p = D3::from_array(x) * inv_distance + l;
    Some(GlossyTap {
        point: [p.x, p.y, p.z, inv_distance],
        direction: l.to_array(),
        weight,
        pdf,
    })
}
