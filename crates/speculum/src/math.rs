//! Scalar float functions that `core` lacks, from `std` or `libm`.

#[cfg(feature = "std")]
mod imp {
    pub fn sqrt(x: f32) -> f32 {
        x.sqrt()
    }
    pub fn tan(x: f32) -> f32 {
        x.tan()
    }
    pub fn floor(x: f32) -> f32 {
        x.floor()
    }
    pub fn ceil(x: f32) -> f32 {
        x.ceil()
    }
}

#[cfg(all(not(feature = "std"), feature = "libm"))]
mod imp {
    pub fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    pub fn tan(x: f32) -> f32 {
        libm::tanf(x)
    }
    pub fn floor(x: f32) -> f32 {
        libm::floorf(x)
    }
    pub fn ceil(x: f32) -> f32 {
        libm::ceilf(x)
    }
}

pub(crate) use imp::{ceil, floor, sqrt, tan};

/// `|x|` without `std`.
pub(crate) fn abs(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & 0x7fff_ffff)
}
