//! Mirrored cameras.
//!
//! ```text
//! world point x, mirror plane with reflection R (R R = I, det R = -1)
//!
//! mirrored view    V' = V R                 (det -1: front faces wind the other way)
//! virtual eye      e' = R e                 (the eye's mirror image behind the mirror)
//! path [a, b]      V' = V R_a R_b,  e' = R_b (R_a e)
//! parity           m reflections: det = (-1)^m, winding flips when m is odd
//!
//! proper camera    V'' = S V R,  S = diag(-1, 1, 1, 1)   (det +1: no culling change)
//!                  V R = S V'', so the V'' image is V R's image mirrored left-right
//! ```
//!
//! Which to use: `V R` keeps the image where the mirror shows it (render into
//! the main framebuffer through a stencil, or into a texture sampled with the
//! main camera's screen coordinates), at the price of flipping the front-face
//! winding on odd depths. `S V R` keeps the winding and the view a rotation
//! (useful where a renderer assumes `det V = +1`, e.g. for camera-relative
//! normals or a lookAt-based camera API), but its image is mirrored
//! left-right: undo it by using the projection `P S` (which flips the winding
//! again) or, for a reflection texture, by sampling at `u -> 1 - u` (three.js's
//! Reflector does this).

use crate::glam::{Mat4, Vec3, Vec4};

use crate::{Plane, reflect_point, reflection_matrix};

/// The mirrored camera `view * R`: renders the scene as it appears in the
/// mirror `plane`, from the main camera's screen position. Its determinant is
/// `-det(view)`, so front faces flip; see [`flips_winding`].
///
/// ```
/// use speculum::{Plane, look_at, reflected_view, glam::Vec3};
/// let view = look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::ZERO, Vec3::Y).unwrap();
/// let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
/// let mirrored = reflected_view(view, &floor);
/// // A point above the floor is seen where its image below the floor is.
/// let p = Vec3::new(0.5, 2.0, 0.0);
/// let image = Vec3::new(0.5, -2.0, 0.0);
/// assert!(mirrored.transform_point3(p).abs_diff_eq(view.transform_point3(image), 1e-5));
/// ```
pub fn reflected_view(view: Mat4, plane: &Plane) -> Mat4 {
    view * reflection_matrix(plane)
}

/// The virtual eye: the mirror image `R e` of the eye `e`.
///
/// ```
/// use speculum::{Plane, reflected_eye, glam::Vec3};
/// let wall = Plane::from_point_normal(Vec3::new(0.0, 0.0, -3.0), Vec3::Z).unwrap();
/// assert_eq!(reflected_eye(Vec3::new(0.0, 2.0, 5.0), &wall), Vec3::new(0.0, 2.0, -11.0));
/// ```
#[inline]
pub fn reflected_eye(eye: Vec3, plane: &Plane) -> Vec3 {
    reflect_point(plane, eye)
}

/// Whether a camera seen through `depth` reflections renders front faces
/// with the opposite winding: true for odd depths (`det = (-1)^depth`).
///
/// ```
/// use speculum::flips_winding;
/// assert!(!flips_winding(0) && flips_winding(1) && !flips_winding(2));
/// ```
#[inline]
pub fn flips_winding(depth: usize) -> bool {
    depth % 2 == 1
}

/// The proper (det +1) mirrored camera `S * view * R` with
/// `S = diag(-1, 1, 1, 1)`: it keeps front-face winding, but its image is the
/// mirror image (left-right) of [`reflected_view`]'s. See the module docs for
/// when to use which.
///
/// ```
/// use speculum::{Plane, look_at, reflected_view, reflected_view_proper, glam::{Mat4, Vec3, Vec4}};
/// let view = look_at(Vec3::new(1.0, 1.0, 4.0), Vec3::ZERO, Vec3::Y).unwrap();
/// let wall = Plane::from_point_normal(Vec3::new(0.0, 0.0, -2.0), Vec3::Z).unwrap();
/// let proper = reflected_view_proper(view, &wall);
/// assert!((proper.determinant() - 1.0).abs() < 1e-5);
/// let flip_x = Mat4::from_diagonal(Vec4::new(-1.0, 1.0, 1.0, 1.0));
/// assert!((flip_x * proper).abs_diff_eq(reflected_view(view, &wall), 1e-5));
/// ```
pub fn reflected_view_proper(view: Mat4, plane: &Plane) -> Mat4 {
    Mat4::from_diagonal(Vec4::new(-1.0, 1.0, 1.0, 1.0)) * reflected_view(view, plane)
}
