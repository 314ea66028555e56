//! Compile-time check: the core's API takes and returns this crate's own
//! glam 0.32.1 types (the glam of Bevy 0.19), with no conversion.
//! Its test runs with the workspace's (`scripts/test`).

/// A function of the user's glam: the core's result must be of this type.
pub fn f(m: glam::Mat4) -> glam::Mat4 {
    m
}
