//! Bridges between touching boxes: the occluders the planner works with.
//!
//! ```text
//! boxes A, B; axis k; the other two axes i, j
//! bridge(A, B, k)   when [A.min_k, A.max_k] and [B.min_k, B.max_k] touch or overlap,
//!                   and A and B overlap with positive extent on i and on j:
//!                   k: [min(A.min_k, B.min_k), max(A.max_k, B.max_k)]
//!                   i, j: the intersection of A's and B's ranges
//! ```
//!
//! A bridge lies inside `A ∪ B` (over the common cross-section, A and B
//! cover the two touching intervals along `k`), so it hides only what they
//! hide, but as one convex occluder: a wall of two boxes side by side
//! becomes one box, and the seam between them, where the occlusion test
//! keeps a margin from each silhouette, is covered. A ray meeting a bridge
//! is inside `A` or `B` there, so a bridge may be used in a pass only where
//! both `A` and `B` keep clear of the pass's start surface: each blocker
//! names its sources.

use alloc::vec::Vec;

use crate::glam::Vec3;

use super::occluder::{Occluder, OccluderShape};

/// An occluder the test uses, with the one or two given occluders it lies
/// inside (indices into them; the same index twice for a given one).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Blocker {
    pub(crate) occluder: Occluder,
    pub(crate) sources: [usize; 2],
}

/// The given occluders, then the bridges between touching pairs of boxes
/// (one round: bridges are not bridged again), skipping a bridge that lies
/// inside one of its two boxes.
pub(crate) fn blockers(occluders: &[Occluder]) -> Vec<Blocker> {
    let mut out: Vec<Blocker> = occluders
        .iter()
        .enumerate()
        .map(|(i, o)| Blocker {
            occluder: *o,
            sources: [i, i],
        })
        .collect();
    let boxes: Vec<(usize, Vec3, Vec3)> = occluders
        .iter()
        .enumerate()
        .filter_map(|(i, o)| match o.shape() {
            OccluderShape::Aabb { min, max } => Some((i, min, max)),
            OccluderShape::Sphere { .. } => None,
        })
        .collect();
    for (n, &(i, amin, amax)) in boxes.iter().enumerate() {
        for &(j, bmin, bmax) in &boxes[n + 1..] {
            for k in 0..3 {
                if let Some(bridge) = bridge(amin, amax, bmin, bmax, k) {
                    out.push(Blocker {
                        occluder: bridge,
                        sources: [i, j],
                    });
                }
            }
        }
    }
    out
}

/// The bridge of boxes `a` and `b` along axis `k` (see the module docs),
/// unless it lies inside `a` or `b`.
fn bridge(amin: Vec3, amax: Vec3, bmin: Vec3, bmax: Vec3, k: usize) -> Option<Occluder> {
    if amax[k] < bmin[k] || bmax[k] < amin[k] {
        return None;
    }
    let mut min = amin.max(bmin);
    let mut max = amax.min(bmax);
    min[k] = amin[k].min(bmin[k]);
    max[k] = amax[k].max(bmax[k]);
    let inside = |lo: Vec3, hi: Vec3| lo.cmple(min).all() && max.cmple(hi).all();
    if inside(amin, amax) || inside(bmin, bmax) {
        return None;
    }
    // `aabb` refuses an empty cross-section (min >= max on i or j).
    Occluder::aabb(min, max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    fn b(lo: [f32; 3], hi: [f32; 3]) -> Occluder {
        Occluder::aabb(Vec3::from_array(lo), Vec3::from_array(hi)).unwrap()
    }

    #[test]
    fn two_halves_of_a_wall_make_the_wall() {
        let out = blockers(&[
            b([-3.0, 0.0, 0.0], [0.0, 3.0, 0.2]),
            b([0.0, 0.0, 0.0], [3.0, 3.0, 0.2]),
        ]);
        assert_eq!(out.len(), 3);
        assert_eq!(
            out[2].occluder.bounds(),
            (Vec3::new(-3.0, 0.0, 0.0), Vec3::new(3.0, 3.0, 0.2))
        );
        assert_eq!(out[2].sources, [0, 1]);
    }

    #[test]
    fn a_lintel_bridges_to_its_side_over_its_own_height() {
        // A side piece x in [0, 1], y in [0, 3], and a lintel over a door,
        // x in [1, 2], y in [2, 3]: the bridge is x in [0, 2], y in [2, 3].
        let out = blockers(&[
            b([0.0, 0.0, 0.0], [1.0, 3.0, 0.2]),
            b([1.0, 2.0, 0.0], [2.0, 3.0, 0.2]),
        ]);
        let bridges: Vec<_> = out[2..].iter().map(|x| x.occluder.bounds()).collect();
        assert_eq!(
            bridges,
            vec![(Vec3::new(0.0, 2.0, 0.0), Vec3::new(2.0, 3.0, 0.2))]
        );
    }

    #[test]
    fn boxes_apart_or_nested_make_no_bridge() {
        // A gap of 0.1 on x; a box inside another.
        assert_eq!(
            blockers(&[
                b([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
                b([1.1, 0.0, 0.0], [2.0, 1.0, 1.0])
            ])
            .len(),
            2
        );
        assert_eq!(
            blockers(&[
                b([0.0, 0.0, 0.0], [4.0, 4.0, 4.0]),
                b([1.0, 1.0, 1.0], [2.0, 2.0, 2.0])
            ])
            .len(),
            2
        );
    }
}
