//! One way for speculum-wgpu's benches to compare two frames on a machine
//! whose speed drifts: frame against frame, alternating, the median of the
//! ratios.

/// The median over `pairs` pairs (at least one) of `a(state)` over
/// `b(state)` (each a frame's seconds), every other pair in the other
/// order, so that neither frame is always the one drawn right after the
/// other, and the machine's drift between two benches measured a minute
/// apart stays out of it.
///
/// ```
/// # use speculum_test_kit::bench::alternating;
/// let mut calls = 0;
/// let ratio = alternating(&mut calls, 5, |n| { *n += 1; 3.0 }, |n| { *n += 1; 2.0 });
/// assert_eq!((ratio, calls), (1.5, 10));
/// ```
pub fn alternating<S>(
    state: &mut S,
    pairs: usize,
    mut a: impl FnMut(&mut S) -> f64,
    mut b: impl FnMut(&mut S) -> f64,
) -> f64 {
    let mut ratios: Vec<f64> = (0..pairs.max(1))
        .map(|i| {
            if i % 2 == 0 {
                let ta = a(state);
                ta / b(state)
            } else {
                let tb = b(state);
                a(state) / tb
            }
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    ratios[ratios.len() / 2]
}
