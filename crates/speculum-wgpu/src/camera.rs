//! Cameras as the renderer takes them: a frame's camera for
//! [`crate::Renderer::draw`] (which may change every frame), and the raw
//! matrices of the low-level draw path.
//!
//! ```text
//! FrameCamera     eye, view = look_at(eye, target, up) (right-handed, -z forward), vertical
//!                 field of view, near and far; the projection is built per frame for the
//!                 target's aspect and the device's depth convention:
//!                 perspective(fov_y, width / height, near, far, ReverseZ or ZeroToOne)
//! CameraMatrices  view and projection as given (render_direct, record_frame)
//! ```

use speculum::glam::{Mat4, Vec3};
use speculum::{DepthRange, look_at, perspective};

use crate::error::GpuError;

/// The camera of one frame drawn by [`crate::Renderer::draw`].
///
/// ```
/// use speculum::glam::Vec3;
/// use speculum_wgpu::FrameCamera;
/// let camera = FrameCamera::look_at(Vec3::new(0.0, 2.0, 5.0), Vec3::ZERO, Vec3::Y, 60.0, 0.1, 100.0)
///     .unwrap();
/// assert_eq!(camera.eye(), Vec3::new(0.0, 2.0, 5.0));
/// // The eye looks at the origin: the origin is on the view's -z axis.
/// let origin = camera.view().transform_point3(Vec3::ZERO);
/// assert!(origin.x.abs() < 1e-6 && origin.y.abs() < 1e-6 && origin.z < 0.0);
/// assert!(FrameCamera::look_at(Vec3::ZERO, Vec3::ZERO, Vec3::Y, 60.0, 0.1, 100.0).is_err());
/// assert!(FrameCamera::look_at(Vec3::Z, Vec3::ZERO, Vec3::Y, 60.0, 1.0, 0.5).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameCamera {
    eye: Vec3,
    view: Mat4,
    fov_y_deg: f32,
    near: f32,
    far: f32,
}

impl FrameCamera {
    /// The camera at `eye` looking at `target` with `up` roughly up, as a
    /// scene file's `camera` block says it.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] naming the bad value: non-finite numbers,
    /// `target == eye`, `up` parallel to the view direction, a field of view
    /// outside `(0, 180)` degrees, or not `0 < near < far`.
    pub fn look_at(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y_deg: f32,
        near: f32,
        far: f32,
    ) -> Result<FrameCamera, GpuError> {
        let view = look_at(eye, target, up).ok_or_else(|| GpuError::InvalidInput {
            what: "camera".into(),
            reason: format!(
                "no view from eye {eye} to target {target} with up {up} (equal points, up \
                 parallel to the view direction, or non-finite)"
            ),
        })?;
        Self::new(eye, view, fov_y_deg, near, far)
    }

    /// The camera with world-to-view matrix `view` (right-handed, looking
    /// down its -z axis); the eye is `view^-1 (0, 0, 0)`.
    ///
    /// # Errors
    ///
    /// As [`FrameCamera::look_at`], and for a view that is not invertible.
    pub fn from_view(
        view: Mat4,
        fov_y_deg: f32,
        near: f32,
        far: f32,
    ) -> Result<FrameCamera, GpuError> {
        let det = view.determinant();
        let eye = view.inverse().transform_point3(Vec3::ZERO);
        if !(view.is_finite() && det.is_finite() && det != 0.0 && eye.is_finite()) {
            return Err(GpuError::InvalidInput {
                what: "camera.view".into(),
                reason: "not a finite, invertible matrix".into(),
            });
        }
        Self::new(eye, view, fov_y_deg, near, far)
    }

    /// A validated scene's camera (the one `render_scene` draws).
    ///
    /// # Errors
    ///
    /// As [`FrameCamera::look_at`] (only for a hand-built scene).
    pub fn of_scene(camera: &speculum_scene::SceneCamera) -> Result<FrameCamera, GpuError> {
        Self::look_at(
            camera.eye,
            camera.target,
            camera.up,
            camera.fov_y_deg,
            camera.near,
            camera.far,
        )
    }

    fn new(
        eye: Vec3,
        view: Mat4,
        fov_y_deg: f32,
        near: f32,
        far: f32,
    ) -> Result<FrameCamera, GpuError> {
        if !(fov_y_deg.is_finite() && fov_y_deg > 0.0 && fov_y_deg < 180.0) {
            return Err(GpuError::InvalidInput {
                what: "camera.fov_y_deg".into(),
                reason: format!("must be in (0, 180), got {fov_y_deg}"),
            });
        }
        if !(near.is_finite() && far.is_finite() && near > 0.0 && near < far) {
            return Err(GpuError::InvalidInput {
                what: "camera.near/far".into(),
                reason: format!("needs 0 < near < far, got near {near} and far {far}"),
            });
        }
        Ok(FrameCamera {
            eye,
            view,
            fov_y_deg,
            near,
            far,
        })
    }

    /// The usual headset pair `[left, right]` from this camera and an
    /// interpupillary distance `ipd` (world units): the eyes apart along
    /// the camera's right vector `r` (the view's +x axis in world space),
    /// axes parallel, the same field of view, near and far. The left view
    /// is `T(+ipd/2, 0, 0) * view` (the eye at `eye - r ipd/2`), the right
    /// `T(-ipd/2, 0, 0) * view` ([`speculum::stereo_views`]).
    /// (For the cameras of a scene file with its eye and target so moved,
    /// to the bit, use [`speculum_scene::SceneCamera::stereo_pair`] and
    /// [`FrameCamera::of_scene`].)
    ///
    /// ```
    /// use speculum::glam::Vec3;
    /// use speculum_wgpu::FrameCamera;
    /// let head = FrameCamera::look_at(Vec3::new(0.0, 1.6, 3.0), Vec3::new(0.0, 1.6, 0.0),
    ///                                 Vec3::Y, 90.0, 0.05, 100.0).unwrap();
    /// let [left, right] = head.stereo_pair(0.064).unwrap();
    /// // Looking down -z, the right vector is +x.
    /// assert!((left.eye() - Vec3::new(-0.032, 1.6, 3.0)).length() < 1e-6);
    /// assert!((right.eye() - Vec3::new(0.032, 1.6, 3.0)).length() < 1e-6);
    /// assert!(head.stereo_pair(-1.0).is_err());
    /// ```
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] for an `ipd` that is negative or not finite.
    pub fn stereo_pair(&self, ipd: f32) -> Result<[FrameCamera; 2], GpuError> {
        let [left, right] =
            speculum::stereo_views(self.view, ipd).ok_or_else(|| GpuError::InvalidInput {
                what: "ipd".into(),
                reason: format!("the distance between the eyes must be finite and >= 0, got {ipd}"),
            })?;
        let eye = |view| Self::from_view(view, self.fov_y_deg, self.near, self.far);
        Ok([eye(left)?, eye(right)?])
    }

    /// The eye.
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// World to view.
    pub fn view(&self) -> Mat4 {
        self.view
    }

    /// Vertical field of view in degrees.
    pub fn fov_y_deg(&self) -> f32 {
        self.fov_y_deg
    }

    /// Vertical field of view in radians.
    pub fn fov_y(&self) -> f32 {
        self.fov_y_deg.to_radians()
    }

    /// View depth of the near plane.
    pub fn near(&self) -> f32 {
        self.near
    }

    /// View depth of the far plane.
    pub fn far(&self) -> f32 {
        self.far
    }

    /// The projection for a `width` x `height` image in `depth`:
    /// `perspective(fov_y, width / height, near, far, depth)`.
    ///
    /// # Errors
    ///
    /// [`GpuError::InvalidInput`] for an empty image.
    pub fn projection(&self, width: u32, height: u32, depth: DepthRange) -> Result<Mat4, GpuError> {
        perspective(
            self.fov_y(),
            width as f32 / height as f32,
            self.near,
            self.far,
            depth,
        )
        .ok_or_else(|| GpuError::InvalidInput {
            what: "camera".into(),
            reason: format!("no projection for a {width} x {height} image"),
        })
    }
}

/// A camera as the rasteriser sees it.
///
/// ```text
/// clip = projection * view * world    (column vectors, column-major)
/// z / w in [0, 1] (DepthOrder::Standard) or [1, 0] (DepthOrder::Reversed)
/// x / w = -1 is the left edge, y / w = +1 the top edge of the image
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraMatrices {
    /// World to view.
    pub view: Mat4,
    /// View to clip.
    pub projection: Mat4,
}

impl CameraMatrices {
    pub(crate) fn validate(&self) -> Result<(), GpuError> {
        for (what, m) in [
            ("camera.view", self.view),
            ("camera.projection", self.projection),
        ] {
            if !m.is_finite() {
                return Err(GpuError::InvalidInput {
                    what: what.into(),
                    reason: "non-finite matrix entry".into(),
                });
            }
        }
        Ok(())
    }
}
