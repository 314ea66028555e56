//! `transformed_aabb` against Arvo's formula (an independent computation:
//! centre `M c`, half extents `|L| h` with `L` the linear part taken
//! entrywise absolute), and every point of the box inside the result.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat3, Mat4, Quat, Vec3};
use speculum::transformed_aabb;

fn affine() -> impl Strategy<Value = Mat4> {
    (
        point(1.0),
        -3.0f32..3.0,
        point(0.5).prop_map(|s| s.abs() + Vec3::splat(0.2)),
        point(20.0),
    )
        .prop_filter_map("zero axis", |(axis, angle, scale, shift)| {
            let axis = axis.try_normalize()?;
            Some(Mat4::from_scale_rotation_translation(
                scale,
                Quat::from_axis_angle(axis, angle),
                shift,
            ))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn the_box_is_arvos_and_holds_the_transformed_box(
        m in affine(),
        lo in point(5.0),
        size in point(3.0).prop_map(|s| s.abs()),
        t in (0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0),
    ) {
        let hi = lo + size;
        let (min, max) = transformed_aabb(m, lo, hi);
        let linear = Mat3::from_mat4(m);
        let abs = Mat3::from_cols(linear.x_axis.abs(), linear.y_axis.abs(), linear.z_axis.abs());
        let center = m.transform_point3((lo + hi) * 0.5);
        let half = abs * (size * 0.5);
        let tol = 1e-4 * (1.0 + center.abs().max_element() + half.max_element());
        prop_assert!(close3(min, center - half, tol), "{min} vs {}", center - half);
        prop_assert!(close3(max, center + half, tol), "{max} vs {}", center + half);
        let inside = m.transform_point3(lo + size * Vec3::new(t.0, t.1, t.2));
        prop_assert!(inside.cmpge(min - Vec3::splat(tol)).all() && inside.cmple(max + Vec3::splat(tol)).all());
    }
}
