//! How objects are lit: the scene format's `"unlit"` and `"lambert"`.
//!
//! ```text
//! unlit     colour
//! lambert   colour * (ambient + (1 - ambient) * max(0, dot(N, L)))
//!           N: world-space outward unit normal, L = normalize(direction_to_light)
//! ```
//!
//! Lighting is evaluated in world space, so an object seen in a mirror has the
//! same shade as seen directly.

use speculum::glam::Vec3;

use crate::error::GpuError;

/// The shading model of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Shading {
    /// Objects show their colour.
    #[default]
    Unlit,
    /// A directional light with an ambient term.
    Lambert {
        /// Direction from a surface towards the light; need not be unit length.
        direction_to_light: Vec3,
        /// Ambient term in `[0, 1]`.
        ambient: f32,
    },
}

impl Shading {
    /// Checks the light: finite, non-zero direction and ambient in `[0, 1]`.
    ///
    /// ```
    /// use speculum_wgpu::Shading;
    /// use speculum::glam::Vec3;
    /// assert!(Shading::Lambert { direction_to_light: Vec3::Y, ambient: 0.25 }.validate().is_ok());
    /// assert!(Shading::Lambert { direction_to_light: Vec3::ZERO, ambient: 0.25 }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), GpuError> {
        match *self {
            Shading::Unlit => Ok(()),
            Shading::Lambert {
                direction_to_light,
                ambient,
            } => {
                if direction_to_light.try_normalize().is_none() {
                    return Err(GpuError::InvalidInput {
                        what: "light.direction_to_light".into(),
                        reason: format!("must be finite and non-zero, got {direction_to_light}"),
                    });
                }
                if !(0.0..=1.0).contains(&ambient) {
                    return Err(GpuError::InvalidInput {
                        what: "light.ambient".into(),
                        reason: format!("must be in [0, 1], got {ambient}"),
                    });
                }
                Ok(())
            }
        }
    }
}
