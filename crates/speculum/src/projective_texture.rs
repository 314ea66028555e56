//! Texture coordinates for the projected-texture technique.
//!
//! The reflection is rendered into a texture from the mirrored camera
//! `P V R`; the mirror is then drawn by the main camera, each of its points
//! sampling the texture where the mirrored camera saw it:
//!
//! ```text
//! T = B P V_mirrored                     (s, t, r, q) = T (x, 1);  sample at (s/q, t/q)
//!
//!          | .5   0  0  .5 |                       | .5   0  0  .5 |
//! B_down = |  0 -.5  0  .5 |  (wgpu, D3D,   B_up = |  0  .5  0  .5 |  (OpenGL: v up)
//!          |  0   0  1   0 |   Metal, Vulkan:      |  0   0  1   0 |
//!          |  0   0  0   1 |   v down)             |  0   0  0   1 |
//! ```
//!
//! The oblique near plane changes only the depth row, so `T` is the same
//! with or without it. On the mirror itself a point and its image project to
//! the same pixel (`R` fixes the plane), so there `(s/q, t/q)` is the main
//! camera's screen position of the point: the texture lines up with the
//! screen.

use crate::glam::{Mat4, UVec2, Vec4};

use crate::ScissorRect;

/// Where texture coordinate `v = 0` is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum TextureOrigin {
    /// `v = 0` at the top row (wgpu, WebGPU, Vulkan, Direct3D, Metal).
    #[default]
    TopLeft,
    /// `v = 0` at the bottom row (OpenGL).
    BottomLeft,
}

/// World position to projective texture coordinates of a reflection
/// rendered with `view_proj = P * V_mirrored` over the whole viewport; see
/// the module docs.
///
/// ```
/// use speculum::{projective_texture_matrix, TextureOrigin, glam::{Mat4, Vec4}};
/// let t = projective_texture_matrix(Mat4::IDENTITY, TextureOrigin::TopLeft);
/// // NDC top-left (-1, 1) is texel (0, 0) with v down.
/// let c = t * Vec4::new(-1.0, 1.0, 0.0, 1.0);
/// assert_eq!((c.x / c.w, c.y / c.w), (0.0, 0.0));
/// ```
pub fn projective_texture_matrix(view_proj: Mat4, origin: TextureOrigin) -> Mat4 {
    bias(origin) * view_proj
}

/// Like [`projective_texture_matrix`], for a texture that holds only the
/// pixel rectangle `rect` (top-left origin) of a `viewport`-sized image:
/// `(u, v) = ((px - rect.x) / rect.width, (py - rect.y) / rect.height)` for
/// [`TextureOrigin::TopLeft`], with `v` measured from the rectangle's bottom
/// for [`TextureOrigin::BottomLeft`]. `None` for an empty rectangle or viewport.
///
/// ```
/// use speculum::{projective_texture_matrix_rect, ScissorRect, TextureOrigin, glam::{Mat4, UVec2, Vec4}};
/// let rect = ScissorRect { x: 50, y: 0, width: 50, height: 100 };
/// let t = projective_texture_matrix_rect(Mat4::IDENTITY, UVec2::new(100, 100), rect, TextureOrigin::TopLeft).unwrap();
/// // The screen centre (pixel 50, 50) is the rectangle's left edge, half-way down.
/// let c = t * Vec4::new(0.0, 0.0, 0.0, 1.0);
/// assert_eq!((c.x / c.w, c.y / c.w), (0.0, 0.5));
/// ```
pub fn projective_texture_matrix_rect(
    view_proj: Mat4,
    viewport: UVec2,
    rect: ScissorRect,
    origin: TextureOrigin,
) -> Option<Mat4> {
    if rect.width == 0 || rect.height == 0 || viewport.x == 0 || viewport.y == 0 {
        return None;
    }
    let (w, h) = (viewport.x as f32, viewport.y as f32);
    let (rx, ry, rw, rh) = (
        rect.x as f32,
        rect.y as f32,
        rect.width as f32,
        rect.height as f32,
    );
    // Full-texture (u, v) -> rectangle (u, v): u' = (u w - rx) / rw, and for v
    // down v' = (v h - ry) / rh; for v up the rectangle's bottom row is h - ry - rh.
    let v_offset = match origin {
        TextureOrigin::TopLeft => ry,
        TextureOrigin::BottomLeft => h - ry - rh,
    };
    let crop = Mat4::from_cols(
        Vec4::new(w / rw, 0.0, 0.0, 0.0),
        Vec4::new(0.0, h / rh, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(-rx / rw, -v_offset / rh, 0.0, 1.0),
    );
    Some(crop * projective_texture_matrix(view_proj, origin))
}

fn bias(origin: TextureOrigin) -> Mat4 {
    let sy = match origin {
        TextureOrigin::TopLeft => -0.5,
        TextureOrigin::BottomLeft => 0.5,
    };
    Mat4::from_cols(
        Vec4::new(0.5, 0.0, 0.0, 0.0),
        Vec4::new(0.0, sy, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(0.5, 0.5, 0.0, 1.0),
    )
}
