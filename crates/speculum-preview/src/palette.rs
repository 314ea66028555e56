//! The diagram's colours, 8-bit sRGB-encoded as tiny-skia takes them.
//!
//! ```text
//! Rgba              [r, g, b, a], straight (not premultiplied) alpha
//! depth_color(d)    black for the eye, then a qualitative palette of eight by depth
//! mirror_color(r)   c_i = round(255 * (0.1 + 0.75 * clamp(r_i, 0, 1) * base_i)), base = (0.35, 0.65, 1.0)
//! linear_u8(c)      round(clamp(c, 0, 1) * 255), as the scene format writes images
//! ```

use speculum_scene::glam::Vec3;

/// A colour with straight alpha.
pub(crate) type Rgba = [u8; 4];

/// The page.
pub(crate) const BACKGROUND: Rgba = [250, 250, 246, 255];
/// Text, the eye, the scale bar.
pub(crate) const INK: Rgba = [30, 30, 30, 255];
/// Sample rays.
pub(crate) const RAY: Rgba = [0, 118, 122, 235];
/// Sample rays unfolded through their first mirror, and the lines to the
/// virtual eye they run to.
pub(crate) const RAY_FAINT: Rgba = [0, 118, 122, 120];
/// Pruned candidates.
pub(crate) const PRUNED: Rgba = [150, 150, 150, 170];
/// Water surfaces.
pub(crate) const WATER: [u8; 3] = [30, 150, 190];
/// Reflection points P on sphere mirrors.
pub(crate) const REFLECTION_POINT: [u8; 3] = [20, 50, 110];
/// Virtual vertices V and the light paths to them.
pub(crate) const VIRTUAL: [u8; 3] = [200, 30, 140];
/// Mirror labels.
pub(crate) const MIRROR_LABEL: Rgba = [20, 50, 110, 255];
/// The zigzag over a rough mirror's outline.
pub(crate) const ROUGH: Rgba = [255, 255, 255, 220];
/// Portals: footprints, front ticks and the links from entry to exit.
pub(crate) const PORTAL: [u8; 3] = [196, 92, 16];
/// Portal labels.
pub(crate) const PORTAL_LABEL: Rgba = [120, 50, 0, 255];
/// Water labels.
pub(crate) const WATER_LABEL: Rgba = [10, 80, 110, 255];
/// Secondary text in the legend.
pub(crate) const GRAY: Rgba = [60, 60, 60, 255];
/// The box behind labels.
pub(crate) const LABEL_BOX: Rgba = [255, 255, 255, 190];
/// Outlines around dots.
pub(crate) const WHITE: Rgba = [255, 255, 255, 255];

/// The colour of virtual eyes `depth` reflections deep (depth 0: the eye).
pub fn depth_color(depth: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 8] = [
        [214, 39, 40],
        [255, 127, 14],
        [44, 160, 44],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [23, 190, 207],
        [188, 189, 34],
    ];
    if depth == 0 {
        [0, 0, 0]
    } else {
        PALETTE[(depth - 1) % PALETTE.len()]
    }
}

/// The colour a mirror of linear reflectance `r` is drawn in: a mirror blue
/// scaled per channel, brighter for brighter mirrors.
///
/// ```text
/// c_i = round(255 * (0.1 + 0.75 * clamp(r_i, 0, 1) * base_i)),  base = (0.35, 0.65, 1.0)
/// ```
///
/// ```
/// // A perfect mirror: round(255 * (0.1 + 0.75 * base_i)) = (92, 150, 217).
/// assert_eq!(speculum_preview::mirror_color(speculum_preview::glam::Vec3::ONE), [92, 150, 217]);
/// ```
pub fn mirror_color(r: Vec3) -> [u8; 3] {
    let base = [0.35, 0.65, 1.0];
    let c = |i: usize| (255.0 * (0.1 + 0.75 * r[i].clamp(0.0, 1.0) * base[i])).round() as u8;
    [c(0), c(1), c(2)]
}

/// `round(clamp(c, 0, 1) * 255)`, as the scene format writes images.
pub(crate) fn linear_u8(c: Vec3) -> [u8; 3] {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    [q(c.x), q(c.y), q(c.z)]
}

/// `c` with alpha `a`.
pub(crate) fn with_alpha(c: [u8; 3], a: u8) -> Rgba {
    [c[0], c[1], c[2], a]
}
