//! Depth conventions, view matrices and perspective projections.
//!
//! Right-handed view space: the camera looks down `-z`, `+y` is up, `+x` is
//! right. Clip space `(x, y, z, w)` with `w = -z_view`; after the divide,
//! `x, y` run from -1 (left, bottom) to +1 (right, top) and depth runs as the
//! [`DepthRange`] says:
//!
//! ```text
//! DepthRange      near -> far      APIs
//! NegOneToOne     -1  ->  1        OpenGL (default), WebGL
//! ZeroToOne        0  ->  1        WebGPU, Vulkan, Direct3D, Metal
//! ReverseZ         1  ->  0        any 0..1 API with reversed depth (test GREATER)
//! ```
//!
//! The perspective matrix, rows, with `f = 1 / tan(fov_y / 2)`, `a = aspect`,
//! `n`, `F` the near and far distances:
//!
//! ```text
//! | f/a  0   0   0 |      NegOneToOne: A = (F + n)/(n - F)   B = 2 F n/(n - F)   (infinite: A = -1, B = -2n)
//! | 0    f   0   0 |      ZeroToOne:   A = F/(n - F)         B = F n/(n - F)     (infinite: A = -1, B = -n)
//! | 0    0   A   B |      ReverseZ:    A = n/(F - n)         B = F n/(F - n)     (infinite: A =  0, B =  n)
//! | 0    0  -1   0 |
//! ```

use crate::glam::{Mat4, Vec3, Vec4};

use crate::math::tan;

/// The range clip-space depth maps to after the perspective divide.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum DepthRange {
    /// OpenGL: near -> -1, far -> +1.
    NegOneToOne,
    /// WebGPU, Vulkan, Direct3D, Metal: near -> 0, far -> 1.
    #[default]
    ZeroToOne,
    /// Reversed 0..1 depth: near -> 1, far -> 0.
    ReverseZ,
}

impl DepthRange {
    /// Normalised device depth of the near plane.
    ///
    /// ```
    /// use speculum::DepthRange;
    /// assert_eq!(DepthRange::NegOneToOne.near_ndc(), -1.0);
    /// assert_eq!(DepthRange::ReverseZ.near_ndc(), 1.0);
    /// ```
    pub fn near_ndc(self) -> f32 {
        match self {
            DepthRange::NegOneToOne => -1.0,
            DepthRange::ZeroToOne => 0.0,
            DepthRange::ReverseZ => 1.0,
        }
    }

    /// Normalised device depth of the far plane.
    ///
    /// ```
    /// use speculum::DepthRange;
    /// assert_eq!(DepthRange::ZeroToOne.far_ndc(), 1.0);
    /// assert_eq!(DepthRange::ReverseZ.far_ndc(), 0.0);
    /// ```
    pub fn far_ndc(self) -> f32 {
        match self {
            DepthRange::NegOneToOne | DepthRange::ZeroToOne => 1.0,
            DepthRange::ReverseZ => 0.0,
        }
    }
}

/// The right-handed view matrix of a camera at `eye` looking at `target`.
///
/// ```text
/// f = normalize(target - eye),  s = normalize(f x up),  u = s x f
/// rows: (s, -s.eye), (u, -u.eye), (-f, f.eye), (0, 0, 0, 1)
/// ```
///
/// `None` when `eye == target`, `up` is parallel to the view direction, or
/// anything is non-finite. `up` need not be orthogonal to the view direction.
///
/// ```
/// use speculum::{look_at, glam::Vec3};
/// let view = look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
/// // The target lies 5 units down -z in view space.
/// assert_eq!(view.transform_point3(Vec3::ZERO), Vec3::new(0.0, 0.0, -5.0));
/// assert!(look_at(Vec3::ZERO, Vec3::Y, Vec3::Y).is_none());
/// ```
pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Option<Mat4> {
    if !(eye.is_finite() && target.is_finite() && up.is_finite()) {
        return None;
    }
    let f = (target - eye).try_normalize()?;
    let s = f.cross(up.try_normalize()?);
    if !(s.length_squared() > 1e-10) {
        return None;
    }
    let s = s.try_normalize()?;
    let u = s.cross(f);
    Some(Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    ))
}

/// The views of a headset's two eyes `ipd` apart (world units) from the
/// head's `view`: the eyes moved along the view's right vector `r` (its +x
/// axis in world space), axes parallel, `[left, right]`:
///
/// ```text
/// left    T(+ipd/2, 0, 0) view     the eye at eye - r ipd/2
/// right   T(-ipd/2, 0, 0) view     the eye at eye + r ipd/2
/// ```
///
/// (`T` a translation in view space.) `None` for an `ipd` that is negative
/// or not finite.
///
/// ```
/// use speculum::{look_at, stereo_views, glam::Vec3};
/// let head = look_at(Vec3::new(0.0, 1.6, 3.0), Vec3::new(0.0, 1.6, 0.0), Vec3::Y).unwrap();
/// let [left, right] = stereo_views(head, 0.064).unwrap();
/// // Looking down -z, the right vector is +x.
/// let left_eye = left.inverse().transform_point3(Vec3::ZERO);
/// let right_eye = right.inverse().transform_point3(Vec3::ZERO);
/// assert!((left_eye - Vec3::new(-0.032, 1.6, 3.0)).length() < 1e-6);
/// assert!((right_eye - Vec3::new(0.032, 1.6, 3.0)).length() < 1e-6);
/// assert!(stereo_views(head, -0.1).is_none());
/// ```
pub fn stereo_views(view: Mat4, ipd: f32) -> Option<[Mat4; 2]> {
    if !(ipd.is_finite() && ipd >= 0.0) {
        return None;
    }
    let eye = |shift: f32| Mat4::from_translation(Vec3::new(shift, 0.0, 0.0)) * view;
    Some([eye(0.5 * ipd), eye(-0.5 * ipd)])
}

/// A right-handed perspective projection with a finite far plane for the
/// given depth convention (see the module table). `None` unless
/// `0 < fov_y < pi`, `aspect > 0` and `0 < near < far`, all finite.
///
/// ```
/// use speculum::{perspective, DepthRange, glam::Vec3};
/// let p = perspective(1.0, 1.5, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
/// let near = p.project_point3(Vec3::new(0.0, 0.0, -0.1));
/// let far = p.project_point3(Vec3::new(0.0, 0.0, -100.0));
/// assert!(near.z.abs() < 1e-6 && (far.z - 1.0).abs() < 1e-6);
/// ```
pub fn perspective(
    fov_y: f32,
    aspect: f32,
    near: f32,
    far: f32,
    depth: DepthRange,
) -> Option<Mat4> {
    if !(far.is_finite() && far > near) {
        return None;
    }
    let (a, b) = match depth {
        DepthRange::NegOneToOne => ((far + near) / (near - far), 2.0 * far * near / (near - far)),
        DepthRange::ZeroToOne => (far / (near - far), far * near / (near - far)),
        DepthRange::ReverseZ => (near / (far - near), far * near / (far - near)),
    };
    build(fov_y, aspect, near, a, b)
}

/// A right-handed perspective projection with the far plane at infinity.
/// `None` unless `0 < fov_y < pi`, `aspect > 0` and `near > 0`, all finite.
///
/// ```
/// use speculum::{perspective_infinite, DepthRange, glam::Vec3};
/// let p = perspective_infinite(1.0, 1.0, 0.5, DepthRange::ReverseZ).unwrap();
/// assert!((p.project_point3(Vec3::new(0.0, 0.0, -0.5)).z - 1.0).abs() < 1e-6);
/// assert!(p.project_point3(Vec3::new(0.0, 0.0, -1e6)).z < 1e-6);
/// ```
pub fn perspective_infinite(fov_y: f32, aspect: f32, near: f32, depth: DepthRange) -> Option<Mat4> {
    let (a, b) = match depth {
        DepthRange::NegOneToOne => (-1.0, -2.0 * near),
        DepthRange::ZeroToOne => (-1.0, -near),
        DepthRange::ReverseZ => (0.0, near),
    };
    build(fov_y, aspect, near, a, b)
}

/// The same perspective projection with its far plane moved to infinity:
/// the depth row's `(A, B)` replaced by its limit for `F -> infinity`, the
/// near distance recovered from `(A, B)` (see the module table):
///
/// ```text
/// NegOneToOne  n = B / (A - 1)   ->  A = -1, B = -2n
/// ZeroToOne    n = B / A         ->  A = -1, B = -n
/// ReverseZ     n = B / (A + 1)   ->  A =  0, B =  n
/// ```
///
/// Reflection passes use it: only primary rays stop at the far plane, and
/// what a mirror shows can lie farther from its virtual eye than `far`.
/// An already infinite projection comes back unchanged. `None` unless
/// `projection` has the form of the module table (w row `(0, 0, -1, 0)`,
/// depth row `(0, 0, A, B)`) with a positive near distance.
///
/// ```
/// use speculum::{infinite_far, perspective, perspective_infinite, DepthRange};
/// for depth in [DepthRange::NegOneToOne, DepthRange::ZeroToOne, DepthRange::ReverseZ] {
///     let finite = perspective(1.0, 1.5, 0.25, 40.0, depth).unwrap();
///     let expected = perspective_infinite(1.0, 1.5, 0.25, depth).unwrap();
///     assert!(infinite_far(finite, depth).unwrap().abs_diff_eq(expected, 1e-5));
///     assert!(infinite_far(expected, depth).unwrap().abs_diff_eq(expected, 1e-6));
/// }
/// ```
pub fn infinite_far(projection: Mat4, depth: DepthRange) -> Option<Mat4> {
    let p = projection;
    let w_row = Vec4::new(p.x_axis.w, p.y_axis.w, p.z_axis.w, p.w_axis.w);
    if !p.is_finite()
        || w_row != Vec4::new(0.0, 0.0, -1.0, 0.0)
        || p.x_axis.z != 0.0
        || p.y_axis.z != 0.0
    {
        return None;
    }
    let (a, b) = (p.z_axis.z, p.w_axis.z);
    let near = match depth {
        DepthRange::NegOneToOne => b / (a - 1.0),
        DepthRange::ZeroToOne => b / a,
        DepthRange::ReverseZ => b / (a + 1.0),
    };
    if !(near.is_finite() && near > 0.0) {
        return None;
    }
    let (a, b) = match depth {
        DepthRange::NegOneToOne => (-1.0, -2.0 * near),
        DepthRange::ZeroToOne => (-1.0, -near),
        DepthRange::ReverseZ => (0.0, near),
    };
    let mut out = p;
    out.z_axis.z = a;
    out.w_axis.z = b;
    Some(out)
}

/// The near and far distances of a perspective projection of the form of
/// the module table, read in the depth convention `depth` (`far` is
/// infinite for an infinite far plane):
///
/// ```text
///              near           far
/// NegOneToOne  B / (A - 1)    B / (A + 1)
/// ZeroToOne    B / A          B / (A + 1)
/// ReverseZ     B / (A + 1)    B / A               (B / 0 = infinity)
/// ```
///
/// `None` unless `projection` has that form with `0 < near < far`. A matrix
/// made for reversed depth read as a forward one (or the other way round)
/// gives `far <= near` and is refused. An OpenGL matrix read as 0..1 is not:
/// `perspective(fov, a, n, F, NegOneToOne)` is, up to rounding,
/// `perspective(fov, a, 2 F n / (F + n), F, ZeroToOne)`, so no test of the
/// matrix can tell them apart; give the convention once, as
/// [`plan::Camera::perspective`](crate::plan::Camera::perspective) does.
///
/// ```
/// use speculum::{perspective, perspective_near_far, DepthRange};
/// let p = perspective(1.0, 1.5, 0.5, 40.0, DepthRange::ReverseZ).unwrap();
/// let (near, far) = perspective_near_far(p, DepthRange::ReverseZ).unwrap();
/// assert!((near - 0.5).abs() < 1e-6 && (far - 40.0).abs() < 1e-3);
/// assert_eq!(perspective_near_far(p, DepthRange::ZeroToOne), None);
/// ```
pub fn perspective_near_far(projection: Mat4, depth: DepthRange) -> Option<(f32, f32)> {
    let p = projection;
    let w_row = Vec4::new(p.x_axis.w, p.y_axis.w, p.z_axis.w, p.w_axis.w);
    if !p.is_finite()
        || w_row != Vec4::new(0.0, 0.0, -1.0, 0.0)
        || p.x_axis.z != 0.0
        || p.y_axis.z != 0.0
    {
        return None;
    }
    let (a, b) = (p.z_axis.z, p.w_axis.z);
    let (near_den, far_den) = match depth {
        DepthRange::NegOneToOne => (a - 1.0, a + 1.0),
        DepthRange::ZeroToOne => (a, a + 1.0),
        DepthRange::ReverseZ => (a + 1.0, a),
    };
    let near = b / near_den;
    let far = if far_den == 0.0 {
        f32::INFINITY
    } else {
        b / far_den
    };
    (near.is_finite() && near > 0.0 && far > near).then_some((near, far))
}

fn build(fov_y: f32, aspect: f32, near: f32, a: f32, b: f32) -> Option<Mat4> {
    let valid = fov_y.is_finite()
        && fov_y > 0.0
        && fov_y < core::f32::consts::PI
        && aspect.is_finite()
        && aspect > 0.0
        && near.is_finite()
        && near > 0.0;
    if !valid {
        return None;
    }
    let f = 1.0 / tan(0.5 * fov_y);
    let m = Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, a, -1.0),
        Vec4::new(0.0, 0.0, b, 0.0),
    );
    m.is_finite().then_some(m)
}
