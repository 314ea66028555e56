//! Why a point has no reflection in a spherical mirror.

use core::fmt;

/// Why a point has no reflection in a spherical mirror.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SphereError {
    /// The centre is not finite or the radius is not finite and positive.
    InvalidSphere,
    /// The eye or the scene point has a non-finite coordinate.
    NonFinite,
    /// Convex mirror: the eye is not strictly outside the sphere.
    EyeNotOutside,
    /// Concave mirror: the eye is not strictly inside the sphere.
    EyeNotInside,
    /// Convex mirror: the scene point is inside the sphere.
    PointInside,
    /// Concave mirror: the scene point is outside the sphere.
    PointOutside,
    /// Convex mirror: no point of the sphere is seen from both the eye and
    /// the scene point (the point is behind the sphere): it has no
    /// reflection.
    NotVisible,
    /// Concave mirror with the eye and the scene point both at the centre:
    /// every point of the sphere reflects one into the other.
    Indeterminate,
    /// The result does not fit in `f32`.
    OutOfRange,
}

impl fmt::Display for SphereError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SphereError::InvalidSphere => {
                "the sphere's centre is not finite or its radius is not finite and positive"
            }
            SphereError::NonFinite => "the eye or the scene point is not finite",
            SphereError::EyeNotOutside => "convex mirror: the eye is not outside the sphere",
            SphereError::EyeNotInside => "concave mirror: the eye is not inside the sphere",
            SphereError::PointInside => "convex mirror: the scene point is inside the sphere",
            SphereError::PointOutside => "concave mirror: the scene point is outside the sphere",
            SphereError::NotVisible => {
                "convex mirror: no point of the sphere is seen from both the eye and the scene point"
            }
            SphereError::Indeterminate => {
                "concave mirror: the eye and the scene point are both at the centre"
            }
            SphereError::OutOfRange => "the reflection does not fit in f32",
        })
    }
}

impl core::error::Error for SphereError {}
