//! Conservative volumes around drawables, for culling them to a pass's
//! portal frustum.
//!
//! ```text
//! box, mesh, mirror polygon   its axis-aligned bounding box
//! sphere                      the sphere itself
//! test                        Outside only when the volume lies wholly outside the frustum
//! ```

use speculum::glam::Vec3;
use speculum::{Containment, PortalFrustum};

/// A conservative volume around an object, for culling to a pass's frustum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bounds {
    /// A sphere.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
    /// An axis-aligned box.
    Aabb {
        /// Smallest corner.
        min: Vec3,
        /// Largest corner.
        max: Vec3,
    },
}

impl Bounds {
    /// Where the volume lies relative to `frustum`.
    ///
    /// ```
    /// use speculum::{Containment, PortalFrustum, glam::Vec3};
    /// use speculum_wgpu::low_level::Bounds;
    /// let window = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
    ///               Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
    /// let f = PortalFrustum::new(Vec3::new(0.0, 0.0, 1.0), &window).unwrap();
    /// let beside = Bounds::Aabb { min: Vec3::new(8.0, 0.0, -3.0), max: Vec3::new(9.0, 1.0, -2.0) };
    /// assert_eq!(beside.test(&f), Containment::Outside);
    /// let ahead = Bounds::Sphere { center: Vec3::new(0.0, 0.0, -3.0), radius: 0.5 };
    /// assert_ne!(ahead.test(&f), Containment::Outside);
    /// ```
    pub fn test(&self, frustum: &PortalFrustum) -> Containment {
        match *self {
            Bounds::Sphere { center, radius } => frustum.test_sphere(center, radius),
            Bounds::Aabb { min, max } => frustum.test_aabb(min, max),
        }
    }

    /// The axis-aligned box of `points`.
    pub fn of_points(points: &[Vec3]) -> Bounds {
        let min = points.iter().copied().fold(Vec3::INFINITY, Vec3::min);
        let max = points.iter().copied().fold(Vec3::NEG_INFINITY, Vec3::max);
        Bounds::Aabb { min, max }
    }
}
