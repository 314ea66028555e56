//! The points a glossy path draws its visible normals from: deterministic
//! (a function of the seed, the pixel, the sub-pixel sample, the path and
//! the glossy bounce only, so images do not depend on threads), and spread
//! evenly over the unit square across the paths of one pixel.
//!
//! ```text
//! paths i = 0..n of one (pixel, sub-pixel sample), glossy bounce k = 0, 1, ...:
//!   key_k   = hash(seed, x, y, sub-pixel sample, k)
//!   j       = i                          k = 0
//!             permute(i, n, key_k)       k > 0 (a bijection of 0..n: padding, so that
//!                                        the bounces' points are not correlated)
//!   point   = frac((j / n, radical_inverse_2(j)) + shift(key_k))
//! ```
//!
//! The first glossy bounce of the `n` paths is a Hammersley set moved by a
//! random shift (Cranley-Patterson rotation): each pixel's set is
//! stratified, and the shift makes the estimate unbiased and its errors
//! independent between pixels (noise, not a pattern). Deeper glossy
//! bounces take the same kind of set in a random order per bounce
//! (Kensler 2013, "Correlated Multi-Jittered Sampling", `permute`).

/// The draws of one path.
#[derive(Debug, Clone)]
pub(super) struct PathSampler {
    /// `hash(seed, x, y, sub-pixel sample)`.
    key: u64,
    /// This path's index among `count`.
    index: u32,
    /// Paths of this sub-pixel sample.
    count: u32,
    /// Glossy bounces drawn so far.
    depth: u64,
}

impl PathSampler {
    /// The sampler of path `index` of `count` (`index < count`) at pixel
    /// `(x, y)`, sub-pixel sample `sub`.
    pub(super) fn new(seed: u64, x: u32, y: u32, sub: u32, index: u32, count: u32) -> PathSampler {
        let key = hash(&[seed, u64::from(x), u64::from(y), u64::from(sub)]);
        PathSampler {
            key,
            index,
            count: count.max(1),
            depth: 0,
        }
    }

    /// The point of the unit square for the next glossy bounce.
    pub(super) fn next_2d(&mut self) -> [f64; 2] {
        let key = hash(&[self.key, self.depth]);
        let j = if self.depth == 0 {
            self.index
        } else {
            permute(self.index, self.count, key as u32)
        };
        self.depth += 1;
        let x = f64::from(j) / f64::from(self.count);
        let y = radical_inverse_2(j);
        let shift = hash(&[key, 1]);
        [
            fract(x + unit(shift)),
            fract(y + unit(shift.rotate_left(32))),
        ]
    }
}

/// The van der Corput radical inverse in base 2: `i`'s bits mirrored
/// about the binary point.
fn radical_inverse_2(i: u32) -> f64 {
    f64::from(i.reverse_bits()) / 4_294_967_296.0
}

fn fract(x: f64) -> f64 {
    x - x.floor()
}

/// The top 32 bits of `h` as a number in `[0, 1)`.
fn unit(h: u64) -> f64 {
    (h >> 32) as f64 / 4_294_967_296.0
}

/// splitmix64's finaliser, folded over `parts`.
fn hash(parts: &[u64]) -> u64 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    for &p in parts {
        let mut z = (h ^ p).wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h = z ^ (z >> 31);
    }
    h
}

/// A bijection of `0..l` chosen by `p` (Kensler 2013): each step below is
/// invertible on the low bits (xor, xor with a right shift of the masked
/// value, multiplication by an odd number), and values that land outside
/// `0..l` are walked on along their cycle.
fn permute(i: u32, l: u32, p: u32) -> u32 {
    if l <= 1 {
        return 0;
    }
    let mut w = l - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    let mut i = i;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | (p >> 27));
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    ((u64::from(i) + u64::from(p)) % u64::from(l)) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_is_a_bijection() {
        for l in [1u32, 2, 3, 7, 64, 100, 1000, 4097] {
            for p in [0u32, 1, 0xdead_beef, u32::MAX] {
                let mut seen = vec![false; l as usize];
                for i in 0..l {
                    let j = permute(i, l, p);
                    assert!(j < l, "l {l}, p {p}: {i} -> {j}");
                    assert!(!seen[j as usize], "l {l}, p {p}: {j} twice");
                    seen[j as usize] = true;
                }
            }
        }
    }

    #[test]
    fn the_first_bounce_is_stratified_and_the_second_too() {
        // 256 = 2^8 paths. Unshifted, the Hammersley set of 2^8 points is a
        // (0, 8, 2)-net in base 2: every column of width 1/256 and every
        // 1/16 x 1/16 cell holds exactly one point. Shifted mod 1, each column
        // still holds one, and a fixed cell overlaps four shifted cells, so at
        // most four. 256 plain random points leave about 94 of the 256 columns
        // empty (256 (255/256)^256).
        let n = 256;
        for depth in 0..2 {
            let mut columns = vec![0u32; n as usize];
            let mut cells = vec![0u32; 256];
            for i in 0..n {
                let mut s = PathSampler::new(42, 3, 4, 0, i, n);
                let mut u = s.next_2d();
                if depth == 1 {
                    u = s.next_2d();
                }
                assert!((0.0..1.0).contains(&u[0]) && (0.0..1.0).contains(&u[1]));
                columns[(u[0] * f64::from(n)) as usize] += 1;
                cells[(u[0] * 16.0) as usize * 16 + (u[1] * 16.0) as usize] += 1;
            }
            assert!(
                columns.iter().all(|&c| c == 1),
                "depth {depth}: {columns:?}"
            );
            assert!(
                cells.iter().all(|&c| c <= 4),
                "depth {depth}: a cell holds {:?}",
                cells.iter().max()
            );
        }
    }

    #[test]
    fn draws_depend_on_the_pixel_and_seed_only() {
        let a = PathSampler::new(1, 10, 20, 0, 5, 64).next_2d();
        assert_eq!(a, PathSampler::new(1, 10, 20, 0, 5, 64).next_2d());
        assert_ne!(a, PathSampler::new(2, 10, 20, 0, 5, 64).next_2d());
        assert_ne!(a, PathSampler::new(1, 11, 20, 0, 5, 64).next_2d());
        assert_ne!(a, PathSampler::new(1, 10, 20, 1, 5, 64).next_2d());
    }
}
