//! Screen-space footprints of polygons: clipping in homogeneous clip space,
//! pixel polygons and conservative scissor rectangles.
//!
//! ```text
//! clip   c = M (x, 1) = (X, Y, Z, W)       M = projection * view
//! keep   -W <= X <= W,  -W <= Y <= W,  W >= W_MIN      (Sutherland-Hodgman, in clip space)
//! pixel  px = (X/W + 1) / 2 * width,   py = (1 - Y/W) / 2 * height      (top-left origin, y down)
//! rect   x = floor(min px), y = floor(min py), right = ceil(max px), bottom = ceil(max py), clamped
//! ```
//!
//! A [`ScissorRect`] covers the half-open pixel ranges
//!
//! ```text
//! columns  x <= px < x + width        rows  y <= py < y + height      (u64 sums: no overflow)
//! empty    width == 0 or height == 0: covers no pixel
//! intersection  [max(x_a, x_b), min(x_a + w_a, x_b + w_b)) per axis, None when empty
//! overlaps      the intersection is not empty (they share a pixel)
//! clamped(W, H) the intersection with ScissorRect::full((W, H)) = [0, W) x [0, H)
//! ```
//!
//! Clipping before the divide is what makes a polygon that crosses the
//! eye plane (a floor running under the camera) come out right: dividing
//! its vertices behind the eye by their negative `w` would fling them to
//! the opposite side of the screen. Depth is not clipped: the footprint
//! includes parts nearer than the near plane, which only makes it larger.

use crate::glam::{Mat4, UVec2, Vec2, Vec3, Vec4};

use crate::MAX_POLYGON_VERTICES;
use crate::math::{ceil, floor};

/// `w` below which a clip-space point counts as at the eye.
const W_MIN: f32 = 1e-6;

/// Most vertices of a convex polygon after clipping: the input's (one more
/// for the planner's clipped mirrors) plus one per clip plane (five, and
/// one more for the planner's parent plane).
pub const MAX_CLIPPED_VERTICES: usize = MAX_POLYGON_VERTICES + 7;

/// A pixel rectangle, top-left origin, `x` right and `y` down: the columns
/// `x..x + width` and the rows `y..y + height` (see the module docs).
///
/// The rectangles [`scissor_rect`] and [`rect_of_points`] return, and the
/// planner's, are never empty; one built by hand (or `Default`) may be,
/// and then covers no pixel.
///
/// wgpu, Vulkan, Direct3D and Metal take it as it is. OpenGL's `glScissor`
/// counts rows from the bottom of the viewport instead
/// ([`y_from_bottom`](Self::y_from_bottom)):
///
/// ```text
/// wgpu      set_scissor_rect(x, y, width, height)
/// OpenGL    glScissor(x, viewport_height - (y + height), width, height)
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct ScissorRect {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width in pixels (at least 1 unless the rectangle is empty).
    pub width: u32,
    /// Height in pixels (at least 1 unless the rectangle is empty).
    pub height: u32,
}

impl ScissorRect {
    /// The whole viewport.
    pub fn full(viewport: UVec2) -> ScissorRect {
        ScissorRect {
            x: 0,
            y: 0,
            width: viewport.x,
            height: viewport.y,
        }
    }

    /// The rectangle's lowest row counted from the bottom of a viewport
    /// `viewport_height` rows high, as OpenGL's `glScissor` and
    /// `glViewport` take it: `viewport_height - (y + height)`. `None` when
    /// the rectangle reaches below the viewport.
    ///
    /// ```
    /// use speculum::ScissorRect;
    /// // Rows 10..30 of a 100-row viewport, counted from the top, are rows
    /// // 70..90 counted from the bottom: glScissor(x, 70, width, 20).
    /// let r = ScissorRect { x: 5, y: 10, width: 40, height: 20 };
    /// assert_eq!(r.y_from_bottom(100), Some(70));
    /// assert_eq!(r.y_from_bottom(25), None);
    /// ```
    pub fn y_from_bottom(&self, viewport_height: u32) -> Option<u32> {
        viewport_height.checked_sub(self.y.checked_add(self.height)?)
    }

    /// Number of pixels covered.
    pub fn area(&self) -> u64 {
        self.width as u64 * self.height as u64
    }

    /// Whether it covers no pixel (a zero width or height).
    pub fn is_empty(&self) -> bool {
        self.width == 0 || self.height == 0
    }

    /// The pixels both rectangles cover; `None` when they share none (or
    /// either is empty).
    ///
    /// ```text
    /// x0 = max(a.x, b.x), x1 = min(a.x + a.width, b.x + b.width)   (the same for y)
    /// Some(x0, y0, x1 - x0, y1 - y0) when x1 > x0 and y1 > y0, else None
    /// ```
    ///
    /// ```
    /// use speculum::ScissorRect;
    /// // Columns 2..6 and 4..10 share 4..6; rows 0..3 and 1..9 share 1..3.
    /// let a = ScissorRect { x: 2, y: 0, width: 4, height: 3 };
    /// let b = ScissorRect { x: 4, y: 1, width: 6, height: 8 };
    /// assert_eq!(a.intersection(&b), Some(ScissorRect { x: 4, y: 1, width: 2, height: 2 }));
    /// // Columns 2..6 and 6..8 touch but share no pixel.
    /// let c = ScissorRect { x: 6, y: 0, width: 2, height: 3 };
    /// assert_eq!(a.intersection(&c), None);
    /// ```
    pub fn intersection(&self, other: &ScissorRect) -> Option<ScissorRect> {
        // In u64: `x + width` of two u32 cannot overflow there, and every
        // end is at least its start, so the result's sides fit in u32.
        let span = |start: u32, len: u32, other_start: u32, other_len: u32| {
            let lo = start.max(other_start);
            let hi = (u64::from(start) + u64::from(len))
                .min(u64::from(other_start) + u64::from(other_len));
            (hi > u64::from(lo)).then(|| (lo, (hi - u64::from(lo)) as u32))
        };
        let (x, width) = span(self.x, self.width, other.x, other.width)?;
        let (y, height) = span(self.y, self.height, other.y, other.height)?;
        Some(ScissorRect {
            x,
            y,
            width,
            height,
        })
    }

    /// The smallest rectangle holding both (what one scissor must be to
    /// let either draw, as for two eyes drawn by one render pass); an
    /// empty rectangle holds nothing, so the other is the answer.
    ///
    /// ```text
    /// x0 = min(a.x, b.x), x1 = max(a.x + a.width, b.x + b.width)   (the same for y)
    /// (x0, y0, x1 - x0, y1 - y0), the sides saturated at u32::MAX
    /// ```
    ///
    /// ```
    /// use speculum::ScissorRect;
    /// // Columns 2..6 and 4..10 give 2..10; rows 0..3 and 1..9 give 0..9.
    /// let a = ScissorRect { x: 2, y: 0, width: 4, height: 3 };
    /// let b = ScissorRect { x: 4, y: 1, width: 6, height: 8 };
    /// assert_eq!(a.union(&b), ScissorRect { x: 2, y: 0, width: 8, height: 9 });
    /// let empty = ScissorRect { x: 50, y: 50, width: 0, height: 0 };
    /// assert_eq!(a.union(&empty), a);
    /// assert_eq!(empty.union(&a), a);
    /// ```
    pub fn union(&self, other: &ScissorRect) -> ScissorRect {
        if self.is_empty() {
            return *other;
        }
        if other.is_empty() {
            return *self;
        }
        // In u64: `x + width` of two u32 cannot overflow there.
        let span = |start: u32, len: u32, other_start: u32, other_len: u32| {
            let lo = start.min(other_start);
            let hi = (u64::from(start) + u64::from(len))
                .max(u64::from(other_start) + u64::from(other_len));
            (lo, u32::try_from(hi - u64::from(lo)).unwrap_or(u32::MAX))
        };
        let (x, width) = span(self.x, self.width, other.x, other.width);
        let (y, height) = span(self.y, self.height, other.y, other.height);
        ScissorRect {
            x,
            y,
            width,
            height,
        }
    }

    /// Whether the rectangles share at least one pixel: their
    /// [`intersection`](Self::intersection) is not empty. Rectangles that
    /// only touch along an edge do not overlap; an empty one overlaps nothing.
    ///
    /// ```
    /// use speculum::ScissorRect;
    /// let left = ScissorRect { x: 0, y: 0, width: 10, height: 10 };
    /// // Columns 9..19 share column 9 with 0..10.
    /// assert!(left.overlaps(&ScissorRect { x: 9, y: 5, width: 10, height: 10 }));
    /// // Columns 10..20 start where 0..10 ends.
    /// assert!(!left.overlaps(&ScissorRect { x: 10, y: 0, width: 10, height: 10 }));
    /// ```
    pub fn overlaps(&self, other: &ScissorRect) -> bool {
        self.intersection(other).is_some()
    }

    /// The part of the rectangle inside a `viewport.x` x `viewport.y`
    /// viewport (top-left origin): its intersection with
    /// [`full(viewport)`](Self::full). `None` when nothing is left (the
    /// rectangle lies outside, or either is empty): a renderer then skips the
    /// draws meant for it (wgpu has no empty scissor).
    ///
    /// ```text
    /// x0 = min(x, W), x1 = min(x + width, W)    y0 = min(y, H), y1 = min(y + height, H)
    /// Some(x0, y0, x1 - x0, y1 - y0) when x1 > x0 and y1 > y0, else None
    /// ```
    ///
    /// ```
    /// use speculum::{ScissorRect, glam::UVec2};
    /// // Columns 90..130 of a 100-wide viewport keep 90..100; rows 10..30 stay.
    /// let r = ScissorRect { x: 90, y: 10, width: 40, height: 20 };
    /// assert_eq!(r.clamped(UVec2::new(100, 50)), Some(ScissorRect { x: 90, y: 10, width: 10, height: 20 }));
    /// // Starting at column 100, nothing is left.
    /// assert_eq!(ScissorRect { x: 100, ..r }.clamped(UVec2::new(100, 50)), None);
    /// ```
    pub fn clamped(self, viewport: UVec2) -> Option<ScissorRect> {
        self.intersection(&ScissorRect::full(viewport))
    }
}

/// A convex polygon in pixel coordinates (top-left origin), fixed capacity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenPolygon {
    points: [Vec2; MAX_CLIPPED_VERTICES],
    len: usize,
}

impl ScreenPolygon {
    /// The vertices, in order.
    pub fn points(&self) -> &[Vec2] {
        &self.points[..self.len]
    }
}

/// The part of the world-space convex polygon `points` that is on screen,
/// in pixel coordinates: clipped in homogeneous space against the four side
/// planes of the view volume (and `w > 0`), then divided and mapped to
/// pixels (see the module docs). `None` when nothing is left, the polygon
/// has more than [`MAX_POLYGON_VERTICES`] vertices, anything is
/// non-finite, or (for a non-convex input, which this does not accept)
/// the clipped outline outgrows [`MAX_CLIPPED_VERTICES`].
///
/// ```
/// use speculum::{screen_polygon, look_at, perspective, DepthRange, glam::{UVec2, Vec3}};
/// let view = look_at(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO, Vec3::Y).unwrap();
/// let proj = perspective(core::f32::consts::FRAC_PI_2, 1.0, 0.1, 10.0, DepthRange::ZeroToOne).unwrap();
/// // At distance 2 a 90-degree view is 4 units wide: a 2 x 2 square covers
/// // the middle half, pixels 25..75 (y down: its bottom edge is row 75).
/// let quad = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
///             Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
/// let poly = screen_polygon(&quad, proj * view, UVec2::new(100, 100)).unwrap();
/// assert!(poly.points()[0].abs_diff_eq(speculum::glam::Vec2::new(25.0, 75.0), 1e-3));
/// ```
pub fn screen_polygon(points: &[Vec3], view_proj: Mat4, viewport: UVec2) -> Option<ScreenPolygon> {
    if points.len() > MAX_POLYGON_VERTICES {
        return None;
    }
    screen_polygon_clipped(points, view_proj, viewport, None)
}

/// [`screen_polygon`], also clipped to `dot(world_plane, (x, 1)) >= 0` when
/// given; accepts one vertex more than `MAX_POLYGON_VERTICES`.
pub(crate) fn screen_polygon_clipped(
    points: &[Vec3],
    view_proj: Mat4,
    viewport: UVec2,
    world_plane: Option<Vec4>,
) -> Option<ScreenPolygon> {
    let clip_plane = match world_plane {
        Some(wp) => Some(clip_space_plane(view_proj, wp)?),
        None => None,
    };
    screen_polygon_clip_space(points, view_proj, viewport, clip_plane)
}

/// The world plane `wp` in the clip space of `view_proj`: with `c = M x`,
/// `dot(p, x) = dot(M^-T p, c)`. `None` when not finite. A caller that
/// clips many polygons by one plane makes it once for
/// [`screen_polygon_clip_space`].
pub(crate) fn clip_space_plane(view_proj: Mat4, wp: Vec4) -> Option<Vec4> {
    let cp = view_proj.inverse().transpose() * wp;
    cp.is_finite().then_some(cp)
}

/// [`screen_polygon_clipped`] with its plane already in clip space
/// ([`clip_space_plane`]).
pub(crate) fn screen_polygon_clip_space(
    points: &[Vec3],
    view_proj: Mat4,
    viewport: UVec2,
    clip_plane: Option<Vec4>,
) -> Option<ScreenPolygon> {
    if points.len() < 3 || points.len() > MAX_POLYGON_VERTICES + 1 || !view_proj.is_finite() {
        return None;
    }
    let mut a = [Vec4::ZERO; MAX_CLIPPED_VERTICES];
    let mut b = [Vec4::ZERO; MAX_CLIPPED_VERTICES];
    for (slot, p) in a.iter_mut().zip(points) {
        if !p.is_finite() {
            return None;
        }
        *slot = view_proj * p.extend(1.0);
    }
    let mut len = points.len();
    // Each plane as the coefficients of (X, Y, Z, W) and an offset: inside
    // where dot(plane, c) >= offset.
    let planes = [
        (Vec4::new(0.0, 0.0, 0.0, 1.0), W_MIN),
        (Vec4::new(1.0, 0.0, 0.0, 1.0), 0.0),
        (Vec4::new(-1.0, 0.0, 0.0, 1.0), 0.0),
        (Vec4::new(0.0, 1.0, 0.0, 1.0), 0.0),
        (Vec4::new(0.0, -1.0, 0.0, 1.0), 0.0),
    ];
    // Ping-pong between the two buffers by reference.
    let (mut cur, mut next) = (&mut a, &mut b);
    if let Some(cp) = clip_plane {
        len = clip_step(&mut cur, &mut next, len, |c| cp.dot(c))?;
    }
    for (plane, offset) in planes {
        len = clip_step(&mut cur, &mut next, len, |c| plane.dot(c) - offset)?;
    }
    let size = viewport.as_vec2();
    let mut out = ScreenPolygon {
        points: [Vec2::ZERO; MAX_CLIPPED_VERTICES],
        len,
    };
    for (o, c) in out.points.iter_mut().zip(&cur[..len]) {
        // The clip keeps the exact polygon inside [-1, 1]^2; the clamp only
        // removes rounding, which the divide amplifies for vertices made
        // where an edge crosses w = W_MIN (NDC off by a few percent there).
        let ndc = Vec2::new(c.x / c.w, c.y / c.w).clamp(Vec2::splat(-1.0), Vec2::ONE);
        *o = Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y);
        if !o.is_finite() {
            return None;
        }
    }
    Some(out)
}

/// Clips the first `len` vertices of `cur` to `dist >= 0` into `next` and
/// swaps the two; `None` when fewer than 3 vertices are left (or the
/// outline overflows). A plane that keeps every vertex changes nothing:
/// it is skipped.
fn clip_step<'b>(
    cur: &mut &'b mut [Vec4; MAX_CLIPPED_VERTICES],
    next: &mut &'b mut [Vec4; MAX_CLIPPED_VERTICES],
    len: usize,
    dist: impl Fn(Vec4) -> f32,
) -> Option<usize> {
    if cur[..len].iter().all(|c| dist(*c) >= 0.0) {
        return Some(len);
    }
    let n = clip_against(&cur[..len], next, dist)?;
    core::mem::swap(cur, next);
    (n >= 3).then_some(n)
}

/// One Sutherland-Hodgman step: the part of `input` where `dist >= 0`.
/// A convex polygon gains at most one vertex per step; a non-convex one
/// can gain more, and if that overflows the capacity the result is `None`
/// rather than a polygon with vertices silently missing.
fn clip_against(
    input: &[Vec4],
    out: &mut [Vec4; MAX_CLIPPED_VERTICES],
    dist: impl Fn(Vec4) -> f32,
) -> Option<usize> {
    let mut len = 0;
    let mut push = |p: Vec4, len: &mut usize| {
        if *len < MAX_CLIPPED_VERTICES {
            out[*len] = p;
            *len += 1;
            true
        } else {
            false
        }
    };
    for (i, &cur) in input.iter().enumerate() {
        let next = input[(i + 1) % input.len()];
        let (dc, dn) = (dist(cur), dist(next));
        if dc >= 0.0 && !push(cur, &mut len) {
            return None;
        }
        if (dc >= 0.0) != (dn >= 0.0) {
            let t = dc / (dc - dn);
            if !push(cur + (next - cur) * t, &mut len) {
                return None;
            }
        }
    }
    Some(len)
}

/// The smallest pixel rectangle (top-left origin) that contains every pixel
/// the polygon covers on screen; conservative (see the module docs). `None`
/// when the polygon is entirely off screen or degenerate.
///
/// ```
/// use speculum::{scissor_rect, ScissorRect, look_at, perspective, DepthRange, glam::{UVec2, Vec3}};
/// let view = look_at(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO, Vec3::Y).unwrap();
/// let proj = perspective(core::f32::consts::FRAC_PI_2, 1.0, 0.1, 10.0, DepthRange::ZeroToOne).unwrap();
/// // At distance 2 a 90-degree view is 4 units wide: x in [0, 1] is NDC [0, 0.5],
/// // pixels [50, 75]; y in [-1, 1] is NDC [-0.5, 0.5], rows [25, 75].
/// let quad = [Vec3::new(0.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
///             Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
/// let r = scissor_rect(&quad, proj * view, UVec2::new(100, 100)).unwrap();
/// assert_eq!(r, ScissorRect { x: 50, y: 25, width: 25, height: 50 });
/// ```
pub fn scissor_rect(points: &[Vec3], view_proj: Mat4, viewport: UVec2) -> Option<ScissorRect> {
    let poly = screen_polygon(points, view_proj, viewport)?;
    rect_of_points(poly.points(), viewport)
}

/// The conservative pixel rectangle around pixel-space points, clamped to
/// the viewport; `None` when it is empty.
///
/// ```
/// use speculum::{rect_of_points, ScissorRect, glam::{UVec2, Vec2}};
/// let r = rect_of_points(&[Vec2::new(1.5, 2.2), Vec2::new(4.1, 3.0)], UVec2::new(10, 10)).unwrap();
/// assert_eq!(r, ScissorRect { x: 1, y: 2, width: 4, height: 1 });
/// ```
pub fn rect_of_points(points: &[Vec2], viewport: UVec2) -> Option<ScissorRect> {
    if points.is_empty() {
        return None;
    }
    let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
    for p in points {
        if !p.is_finite() {
            return None;
        }
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    // Clamp in integers: a viewport side above 2^24 does not round-trip
    // through f32 (`as u32` saturates and maps NaN to 0).
    let x0 = (floor(lo.x).max(0.0) as u32).min(viewport.x);
    let y0 = (floor(lo.y).max(0.0) as u32).min(viewport.y);
    let x1 = (ceil(hi.x).max(0.0) as u32).min(viewport.x);
    let y1 = (ceil(hi.y).max(0.0) as u32).min(viewport.y);
    if !(x1 > x0 && y1 > y0) {
        return None;
    }
    Some(ScissorRect {
        x: x0,
        y: y0,
        width: x1 - x0,
        height: y1 - y0,
    })
}

/// The clip-space map that makes the pixel rectangle `rect` (top-left
/// origin) of a `viewport` fill a target of the rectangle's size: render a
/// pass into a texture that holds only its scissor rectangle with
/// `crop_to_rect(viewport, rect) * projection`.
///
/// ```text
/// rect (x, y, w, h) of a W x H viewport; pixel px = (ndc_x + 1) W / 2 is texel px - x,
/// whose NDC in the w-wide target is 2 (px - x) / w - 1 = (W / w) ndc_x + (W - 2x) / w - 1;
/// with y down (py = (1 - ndc_y) H / 2): ndc_y' = (H / h) ndc_y + 1 - (H - 2y) / h.
/// In clip space (times w): x' = (W/w) x + ((W - 2x)/w - 1) w, y' = (H/h) y + (1 - (H - 2y)/h) w.
/// ```
///
/// An empty rectangle is treated as 1 x 1 pixels.
///
/// ```
/// use speculum::{ScissorRect, glam::{UVec2, Vec4}};
/// use speculum::crop_to_rect;
/// // The right half of a 100 x 50 viewport: NDC x = 0 is its left edge.
/// let m = crop_to_rect(UVec2::new(100, 50), ScissorRect { x: 50, y: 0, width: 50, height: 50 });
/// assert_eq!(m * Vec4::new(0.0, 1.0, 0.5, 1.0), Vec4::new(-1.0, 1.0, 0.5, 1.0));
/// assert_eq!(m * Vec4::new(1.0, -1.0, 0.5, 1.0), Vec4::new(1.0, -1.0, 0.5, 1.0));
/// ```
pub fn crop_to_rect(viewport: UVec2, rect: ScissorRect) -> Mat4 {
    let (vw, vh) = (viewport.x as f32, viewport.y as f32);
    let (x, y, w, h) = (
        rect.x as f32,
        rect.y as f32,
        rect.width.max(1) as f32,
        rect.height.max(1) as f32,
    );
    Mat4::from_cols(
        Vec4::new(vw / w, 0.0, 0.0, 0.0),
        Vec4::new(0.0, vh / h, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new((vw - 2.0 * x) / w - 1.0, 1.0 - (vh - 2.0 * y) / h, 0.0, 1.0),
    )
}
