//! How objects are lit: the scene format's `"unlit"` and `"lambert"`
//! ([`speculum_scene::Shading`], the one definition), checked before it
//! reaches a pass block.
//!
//! ```text
//! unlit     colour
//! lambert   colour * (ambient + (1 - ambient) * max(0, dot(N, L)))
//!           N: world-space outward unit normal, L = normalize(direction_to_light)
//! ```
//!
//! Lighting is evaluated in world space, so an object seen in a mirror has the
//! same shade as seen directly.

use speculum_scene::Shading;

use crate::error::GpuError;

/// Checks the light of `shading`: a finite, non-zero direction (the shader
/// normalises it) and an ambient term in `[0, 1]`.
///
/// ```
/// use speculum_wgpu::low_level::{Light, Shading, validate_shading};
/// use speculum::glam::Vec3;
/// let lit = |d, ambient| Shading::Lambert(Light { direction_to_light: d, ambient });
/// assert!(validate_shading(&lit(Vec3::Y, 0.25)).is_ok());
/// assert!(validate_shading(&lit(Vec3::ZERO, 0.25)).is_err());
/// assert!(validate_shading(&lit(Vec3::Y, 1.5)).is_err());
/// ```
pub fn validate(shading: &Shading) -> Result<(), GpuError> {
    match *shading {
        Shading::Unlit => Ok(()),
        Shading::Lambert(light) => {
            let direction = light.direction_to_light;
            if direction.try_normalize().is_none() {
                return Err(GpuError::InvalidInput {
                    what: "light.direction_to_light".into(),
                    reason: format!("must be finite and non-zero, got {direction}"),
                });
            }
            if !(0.0..=1.0).contains(&light.ambient) {
                return Err(GpuError::InvalidInput {
                    what: "light.ambient".into(),
                    reason: format!("must be in [0, 1], got {}", light.ambient),
                });
            }
            Ok(())
        }
    }
}
