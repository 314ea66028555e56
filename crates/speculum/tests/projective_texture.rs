//! Projective texture coordinates of a reflection texture.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{Mat4, UVec2, Vec2, Vec3, Vec4};
use speculum::{
    DepthRange, Plane, ScissorRect, TextureOrigin, look_at, mirror_clip_plane, oblique_near_plane,
    perspective, projective_texture_matrix, projective_texture_matrix_rect, reflected_view,
};

fn uv(t: Mat4, x: Vec3) -> Vec2 {
    let c = t * x.extend(1.0);
    Vec2::new(c.x / c.w, c.y / c.w)
}

/// Known answer: with view_proj = identity, NDC (x, y) = (0.5, -0.5) is
/// u = (0.5 + 1)/2 = 0.75 and v = (1 - (-0.5))/2 = 0.75 with v down, or
/// (1 + (-0.5))/2 = 0.25 with v up. In a crop to the rectangle x 50..100,
/// y 50..100 of a 100 x 100 image, the pixel (75, 75) is u = 25/50 = 0.5,
/// v = 0.5 (v down, from row 50); v up: rows 0..50 counted from the bottom
/// are the rectangle, the pixel is 25 rows above the bottom -> 0.5.
#[test]
fn known_answer_bias() {
    let p = Vec3::new(0.5, -0.5, 0.0);
    assert!(
        uv(
            projective_texture_matrix(Mat4::IDENTITY, TextureOrigin::TopLeft),
            p
        )
        .abs_diff_eq(Vec2::new(0.75, 0.75), 1e-6)
    );
    assert!(
        uv(
            projective_texture_matrix(Mat4::IDENTITY, TextureOrigin::BottomLeft),
            p
        )
        .abs_diff_eq(Vec2::new(0.75, 0.25), 1e-6)
    );
    let rect = ScissorRect {
        x: 50,
        y: 50,
        width: 50,
        height: 50,
    };
    for origin in [TextureOrigin::TopLeft, TextureOrigin::BottomLeft] {
        let t = projective_texture_matrix_rect(Mat4::IDENTITY, UVec2::new(100, 100), rect, origin)
            .unwrap();
        assert!(
            uv(t, p).abs_diff_eq(Vec2::new(0.5, 0.5), 1e-6),
            "{origin:?}"
        );
    }
    // The rectangle's top-left pixel corner (50, 50) is NDC (0, 0): (0, 0) v down, (0, 1) v up.
    let t = projective_texture_matrix_rect(
        Mat4::IDENTITY,
        UVec2::new(100, 100),
        rect,
        TextureOrigin::BottomLeft,
    )
    .unwrap();
    assert!(uv(t, Vec3::ZERO).abs_diff_eq(Vec2::new(0.0, 1.0), 1e-6));
    assert!(
        projective_texture_matrix_rect(
            Mat4::IDENTITY,
            UVec2::new(100, 100),
            ScissorRect::default(),
            TextureOrigin::TopLeft
        )
        .is_none()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// On the mirror, the texture coordinates are the main camera's screen
    /// position of the point, for both origins, with or without the oblique
    /// near plane; the rect variant is the crop of the full one.
    #[test]
    fn coordinates_on_the_mirror_are_the_screen_position(eye in point(20.0), target in point(20.0), n in unit(), c in point(20.0),
                                                         u in -5.0f32..5.0, v in -5.0f32..5.0, depth in prop_oneof![
            Just(DepthRange::NegOneToOne), Just(DepthRange::ZeroToOne), Just(DepthRange::ReverseZ)],
                                                         rect in (0u32..300, 0u32..200, 1u32..300, 1u32..200)) {
        let Some(view) = look_at(eye, target, Vec3::new(0.03, 1.0, 0.01)) else { return Ok(()) };
        let mut mirror = Plane::from_point_normal(c, n).unwrap();
        if mirror.signed_distance(eye) < 0.0 { mirror = mirror.flipped(); }
        prop_assume!(mirror.signed_distance(eye) > 0.05);
        let proj = perspective(1.1, 1.5, 0.05, 200.0, depth).unwrap();
        let pass = reflected_view(view, &mirror);
        let (e1, e2) = basis(mirror.normal);
        let x = mirror.project_point(c) + u * e1 + v * e2;
        let screen = proj * view * x.extend(1.0);
        prop_assume!(screen.w > 1e-2);
        let ndc = Vec2::new(screen.x / screen.w, screen.y / screen.w);
        let viewport = UVec2::new(300, 200);
        let tol = 2e-3 * (1.0 + ndc.abs().max_element());
        let oblique = mirror_clip_plane(pass, &mirror).and_then(|cp| oblique_near_plane(proj, cp, depth).ok());
        for p in [Some(proj), oblique].into_iter().flatten() {
            for origin in [TextureOrigin::TopLeft, TextureOrigin::BottomLeft] {
                let t = projective_texture_matrix(p * pass, origin);
                let expected = match origin {
                    TextureOrigin::TopLeft => Vec2::new((ndc.x + 1.0) / 2.0, (1.0 - ndc.y) / 2.0),
                    TextureOrigin::BottomLeft => Vec2::new((ndc.x + 1.0) / 2.0, (1.0 + ndc.y) / 2.0),
                };
                prop_assert!(uv(t, x).abs_diff_eq(expected, tol), "{:?}: {:?} vs {:?}", origin, uv(t, x), expected);
                // The crop: pixel position relative to the rectangle.
                let r = ScissorRect { x: rect.0, y: rect.1, width: rect.2, height: rect.3 };
                let tr = projective_texture_matrix_rect(p * pass, viewport, r, origin).unwrap();
                let px = Vec2::new(expected.x * 300.0, match origin {
                    TextureOrigin::TopLeft => expected.y * 200.0,
                    TextureOrigin::BottomLeft => (1.0 - expected.y) * 200.0,
                });
                let local = Vec2::new((px.x - r.x as f32) / r.width as f32, (px.y - r.y as f32) / r.height as f32);
                let cropped = match origin {
                    TextureOrigin::TopLeft => local,
                    TextureOrigin::BottomLeft => Vec2::new(local.x, 1.0 - local.y),
                };
                let tol_px = tol * 300.0 / r.width.min(r.height) as f32;
                prop_assert!(uv(tr, x).abs_diff_eq(cropped, tol_px), "{:?}: {:?} vs {:?}", origin, uv(tr, x), cropped);
            }
        }
    }

    #[test]
    fn no_panic_any_bits(m in any_mat4(), size in (any::<u32>(), any::<u32>()), r in (any::<u32>(), any::<u32>(), any::<u32>(), any::<u32>())) {
        let _ = projective_texture_matrix(m, TextureOrigin::TopLeft);
        let rect = ScissorRect { x: r.0, y: r.1, width: r.2, height: r.3 };
        if let Some(t) = projective_texture_matrix_rect(Mat4::IDENTITY, UVec2::new(size.0, size.1), rect, TextureOrigin::BottomLeft) {
            prop_assert!(t.is_finite());
            prop_assert!(t * Vec4::W != Vec4::ZERO);
        }
    }
}
