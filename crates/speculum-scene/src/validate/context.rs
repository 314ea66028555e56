//! What every rule of the validation is checked with: the file's name for
//! the messages, the limits' budget, and the checks on numbers and vectors
//! that name the field's path when they fail.

use std::cell::RefCell;

use crate::error::{SceneError, fmt_num, fmt_vec};
use crate::glam::Vec3;
use crate::limits::Budget;

/// Two directions count as parallel when the sine of their angle is at most this.
pub const PARALLEL_TOLERANCE: f32 = 1e-6;

pub(super) type R<T> = Result<T, SceneError>;

pub(super) struct Ctx<'a> {
    pub(super) source: &'a str,
    /// What the meshes and textures loaded so far cost against the limits.
    pub(super) budget: RefCell<Budget>,
}

impl Ctx<'_> {
    pub(super) fn err<T>(&self, path: impl Into<String>, message: impl Into<String>) -> R<T> {
        Err(SceneError::invalid(self.source, path, message))
    }

    pub(super) fn finite3(&self, path: &str, v: [f32; 3]) -> R<Vec3> {
        if v.iter().all(|c| c.is_finite()) {
            Ok(Vec3::from_array(v))
        } else {
            self.err(path, format!("must be finite numbers, got {}", fmt_vec(&v)))
        }
    }

    pub(super) fn finite(&self, path: &str, v: f32) -> R<f32> {
        if v.is_finite() {
            Ok(v)
        } else {
            self.err(path, format!("must be a finite number, got {}", fmt_num(v)))
        }
    }

    pub(super) fn color(&self, path: &str, v: [f32; 3]) -> R<Vec3> {
        let c = self.finite3(path, v)?;
        if v.iter().all(|c| (0.0..=1.0).contains(c)) {
            Ok(c)
        } else {
            self.err(
                path,
                format!("colour components must be in [0, 1], got {}", fmt_vec(&v)),
            )
        }
    }

    pub(super) fn unit_fraction(&self, path: &str, v: f32) -> R<f32> {
        self.finite(path, v)?;
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            self.err(path, format!("must be in [0, 1], got {}", fmt_num(v)))
        }
    }

    pub(super) fn positive3(&self, path: &str, v: [f32; 3]) -> R<Vec3> {
        let p = self.finite3(path, v)?;
        if v.iter().all(|c| *c > 0.0) {
            Ok(p)
        } else {
            self.err(path, format!("must be positive, got {}", fmt_vec(&v)))
        }
    }

    pub(super) fn nonzero(&self, path: &str, v: [f32; 3]) -> R<Vec3> {
        let p = self.finite3(path, v)?;
        // In f64: the squared length of a finite f32 vector near 1e38 would
        // overflow f32 and read as zero.
        match unit_f64(p) {
            Some(n) => Ok(n),
            None => self.err(path, format!("must not be zero, got {}", fmt_vec(&v))),
        }
    }
}

/// `v / |v|` computed in f64, so that neither tiny nor huge finite f32
/// vectors under- or overflow; `None` for the zero vector.
pub(super) fn unit_f64(v: Vec3) -> Option<Vec3> {
    v.as_dvec3().try_normalize().map(|n| n.as_vec3())
}

/// Sine of the angle between two unit vectors.
pub(super) fn sin_angle(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length()
}
