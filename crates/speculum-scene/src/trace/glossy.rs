//! What a glossy mirror does to a ray: how the ray goes on (the lobe's
//! axis for single-ray queries, a drawn visible normal for the render's
//! paths), and the scattered direction in the world.
//!
//! ```text
//! frame     (t, b, n): a right-handed orthonormal frame around the mirror's unit normal n
//! v         -dir in that frame (z = cos theta_v > 0 on the front)
//! scatter   m ~ D_v (speculum::Ggx::sample_reflection), l = 2 (v.m) m - v back in the
//!           world, weight G1(l); None (black) when l points below the mirror
//! ```

use crate::glam::DVec3;
use speculum::Ggx;

use super::sampler::PathSampler;

/// How a ray goes on at a glossy mirror.
pub(super) enum Scatter {
    /// Along the lobe's axis (the perfect reflection): one path, as for a
    /// sharp mirror; `met` records that a glossy mirror was met.
    Axis { met: bool },
    /// By a visible normal drawn from the sampler, weighted by `G1(l)`.
    Sampled(PathSampler),
}

/// A glossy reflection of the ray along `dir` at a mirror of unit normal
/// `n` (`dot(dir, n) < 0`): the visible normal drawn from `u` in the frame
/// `(t, b, n)`, the reflected direction in the world and its weight `G1(l)`;
/// `None` when it points below the surface (the path is black).
pub(super) fn scatter_glossy(
    lobe: &Ggx,
    dir: DVec3,
    n: DVec3,
    u: [f64; 2],
) -> Option<(DVec3, f64)> {
    let (t, b) = orthonormal_frame(n);
    let v = -dir;
    let sample = lobe.sample_reflection([v.dot(t), v.dot(b), v.dot(n)], u)?;
    if sample.weight.is_nan() || sample.weight <= 0.0 {
        return None;
    }
    let [x, y, z] = sample.direction;
    let next = (t * x + b * y + n * z).try_normalize()?;
    Some((next, sample.weight))
}

/// Two unit vectors that make `(t, b, n)` a right-handed orthonormal frame
/// for the unit `n` (Duff et al. 2017, "Building an Orthonormal Basis,
/// Revisited").
fn orthonormal_frame(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        DVec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frame_is_orthonormal_and_right_handed() {
        for n in [
            DVec3::Z,
            DVec3::NEG_Z,
            DVec3::Y,
            DVec3::new(0.3, -0.5, 0.8).normalize(),
            DVec3::new(1e-9, 0.0, -1.0).normalize(),
        ] {
            let (t, b) = orthonormal_frame(n);
            for (x, y) in [(t, b), (t, n), (b, n)] {
                assert!(x.dot(y).abs() < 1e-12, "{n}: {x} . {y}");
            }
            assert!((t.length() - 1.0).abs() < 1e-12 && (b.length() - 1.0).abs() < 1e-12);
            assert!((t.cross(b) - n).length() < 1e-12, "{n}");
        }
    }

    #[test]
    fn a_scattered_ray_leaves_the_front_near_the_mirror_direction() {
        // A narrow lobe (roughness 0.1): the ray along (1, -1, 0)/sqrt 2 onto
        // the floor y = 0 goes on close to (1, 1, 0)/sqrt 2, above the floor.
        let lobe = Ggx::from_roughness(0.1).unwrap();
        let dir = DVec3::new(1.0, -1.0, 0.0).normalize();
        let (next, w) = scatter_glossy(&lobe, dir, DVec3::Y, [0.3, 0.6]).unwrap();
        assert!(next.y > 0.0 && next.dot(DVec3::new(1.0, 1.0, 0.0).normalize()) > 0.99);
        assert!(w > 0.9 && w <= 1.0);
    }
}
