//! Compile-time check: with its feature `glam-0-32` (as speculum-bevy turns
//! it on), the core's API takes and returns this crate's own glam 0.32.1
//! types (the glam of Bevy 0.19), with no conversion. Its test runs in
//! `scripts/test`, on its own: in the same build as the workspace it would
//! turn the feature on for every crate.

/// A function of the user's glam: the core's result must be of this type.
pub fn f(m: glam::Mat4) -> glam::Mat4 {
    m
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_cores_matrix_is_this_crates_glam() {
        // The mirror y = 1, built from this crate's Vec3; the result goes
        // through `f`, which takes only this crate's Mat4.
        let plane = speculum::Plane::from_point_normal(glam::Vec3::Y, glam::Vec3::Y).unwrap();
        let r: glam::Mat4 = super::f(speculum::reflection_matrix(&plane));
        assert_eq!(
            r.transform_point3(glam::Vec3::new(3.0, 5.0, -4.0)),
            glam::Vec3::new(3.0, -3.0, -4.0)
        );
    }
}
