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
    pub fn sin(x: f32) -> f32 {
        x.sin()
    }
    pub fn cos(x: f32) -> f32 {
        x.cos()
    }
    pub fn asin(x: f32) -> f32 {
        x.asin()
    }
    pub fn sqrt64(x: f64) -> f64 {
        x.sqrt()
    }
    pub fn sin64(x: f64) -> f64 {
        x.sin()
    }
    pub fn cos64(x: f64) -> f64 {
        x.cos()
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
    pub fn sin(x: f32) -> f32 {
        libm::sinf(x)
    }
    pub fn cos(x: f32) -> f32 {
        libm::cosf(x)
    }
    pub fn asin(x: f32) -> f32 {
        libm::asinf(x)
    }
    pub fn sqrt64(x: f64) -> f64 {
        libm::sqrt(x)
    }
    pub fn sin64(x: f64) -> f64 {
        libm::sin(x)
    }
    pub fn cos64(x: f64) -> f64 {
        libm::cos(x)
    }
}

pub(crate) use imp::{asin, ceil, cos, cos64, floor, sin, sin64, sqrt, sqrt64, tan};

/// `|x|` without `std`.
pub(crate) fn abs(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & 0x7fff_ffff)
}

/// `|x|` for `f64` without `std`.
pub(crate) fn abs64(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & 0x7fff_ffff_ffff_ffff)
}

/// A 3-vector of `f64`, for the few solvers that need more than `f32`
/// precision (glam's `f64` types are not enabled for this crate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct D3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl D3 {
    pub const fn new(x: f64, y: f64, z: f64) -> D3 {
        D3 { x, y, z }
    }
    pub const fn from_array(a: [f64; 3]) -> D3 {
        D3::new(a[0], a[1], a[2])
    }
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
    pub fn from_vec3(v: crate::glam::Vec3) -> D3 {
        D3::new(v.x as f64, v.y as f64, v.z as f64)
    }
    pub fn to_vec3(self) -> crate::glam::Vec3 {
        crate::glam::Vec3::new(self.x as f32, self.y as f32, self.z as f32)
    }
    pub fn dot(self, o: D3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    pub fn length(self) -> f64 {
        sqrt64(self.dot(self))
    }
    /// A unit vector orthogonal to `self` (which must be non-zero): the
    /// cross product with the axis least aligned with it, normalised.
    pub fn any_orthogonal(self) -> D3 {
        let (ax, ay, az) = (abs64(self.x), abs64(self.y), abs64(self.z));
        let helper = if ax <= ay && ax <= az {
            D3::new(1.0, 0.0, 0.0)
        } else if ay <= az {
            D3::new(0.0, 1.0, 0.0)
        } else {
            D3::new(0.0, 0.0, 1.0)
        };
        let c = self.cross(helper);
        c * (1.0 / c.length())
    }
    pub fn cross(self, o: D3) -> D3 {
        D3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
}

impl core::ops::Add for D3 {
    type Output = D3;
    fn add(self, o: D3) -> D3 {
        D3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl core::ops::Sub for D3 {
    type Output = D3;
    fn sub(self, o: D3) -> D3 {
        D3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl core::ops::Mul<f64> for D3 {
    type Output = D3;
    fn mul(self, k: f64) -> D3 {
        D3::new(self.x * k, self.y * k, self.z * k)
    }
}
