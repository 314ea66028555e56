//! Lengyel's oblique near plane for the three depth conventions, and the
//! clip-distance alternative.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{DVec4, Mat4, Vec3, Vec4};
use speculum::{
    DepthRange, ObliqueError, Plane, clip_distance_plane, look_at, mirror_clip_plane,
    oblique_near_plane, offset_plane, perspective, perspective_infinite, reflected_view,
};

/// A perspective projection as a renderer may hand it over: any of the
/// three conventions, finite or infinite far, off-centre, optionally with
/// y flipped (the Vulkan habit of negating row 1).
#[derive(Clone, Copy, Debug)]
struct Proj {
    fov: f32,
    aspect: f32,
    near: f32,
    far: Option<f32>,
    shift: (f32, f32),
    flip_y: bool,
}

impl Proj {
    fn matrix(&self, depth: DepthRange) -> Mat4 {
        self.matrix_with_near(self.near, depth)
    }

    fn matrix_with_near(&self, near: f32, depth: DepthRange) -> Mat4 {
        let mut p = match self.far {
            Some(far) => perspective(self.fov, self.aspect, near, far, depth).unwrap(),
            None => perspective_infinite(self.fov, self.aspect, near, depth).unwrap(),
        };
        // Off-centre: NDC x' = x + shift.x (row 0 column 2 is -shift because w = -z).
        p.z_axis.x = -self.shift.0;
        p.z_axis.y = -self.shift.1;
        if self.flip_y {
            p = Mat4::from_diagonal(Vec4::new(1.0, -1.0, 1.0, 1.0)) * p;
        }
        p
    }

    /// The view-space direction through NDC (x, y), at view depth z = -1.
    fn ray(&self, depth: DepthRange, x: f32, y: f32) -> Vec3 {
        let p = self.matrix(depth);
        // x_ndc = (a X + c Z) / -Z with Z = -1: X = (x + c) / a.
        Vec3::new(
            (x + p.z_axis.x) / p.x_axis.x,
            (y + p.z_axis.y) / p.y_axis.y,
            -1.0,
        )
    }
}

fn depth() -> impl Strategy<Value = DepthRange> {
    prop_oneof![
        Just(DepthRange::NegOneToOne),
        Just(DepthRange::ZeroToOne),
        Just(DepthRange::ReverseZ)
    ]
}

fn proj() -> impl Strategy<Value = Proj> {
    (
        0.2f32..2.6,
        0.3f32..3.0,
        1e-2f32..1.0,
        prop_oneof![3 => (5.0f32..500.0).prop_map(Some), 1 => Just(None)],
        prop_oneof![2 => Just((0.0f32, 0.0f32)), 1 => (-0.6f32..0.6, -0.6f32..0.6)],
        prop::bool::ANY,
    )
        .prop_map(|(fov, aspect, near, far, shift, flip_y)| Proj {
            fov,
            aspect,
            near,
            far: far.map(|f| f.max(near * 10.0)),
            shift,
            flip_y,
        })
}

/// A view-space clip plane with the camera strictly behind it, normalised.
fn clip_plane() -> impl Strategy<Value = Vec4> {
    (unit(), prop_oneof![-50.0f32..-0.05, -0.05f32..-1e-3]).prop_map(|(n, w)| n.extend(w))
}

fn ndc_depth(m: Mat4, p: Vec3) -> f32 {
    let c = m * p.extend(1.0);
    c.z / c.w
}

/// Whether `z` is within the depth range (tolerance `tol`).
fn in_range(depth: DepthRange, z: f32, tol: f32) -> bool {
    let (lo, hi) = match depth {
        DepthRange::NegOneToOne => (-1.0, 1.0),
        _ => (0.0, 1.0),
    };
    z >= lo - tol && z <= hi + tol
}

/// Whether `z` is beyond the near end of the range (clipped as too near).
fn before_near(depth: DepthRange, z: f32) -> bool {
    match depth {
        DepthRange::NegOneToOne => z < -1.0,
        DepthRange::ZeroToOne => z < 0.0,
        DepthRange::ReverseZ => z > 1.0,
    }
}

/// Known answer from Lengyel's formula, worked by hand.
///
/// ```text
/// P: fov 90 (f = 1), aspect 1, n = 1, F = 3, 0..1:  A = F/(n - F) = -1.5,  B = F n/(n - F) = -1.5
/// C = (1, 0, -1, -2): the plane x - z = 2 (through (0, 0, -2) and (1, 0, -1)), camera at
///     the origin on its negative side (C.w = -2), kept side x - z > 2.
/// q = ((sgn C.x + 0)/1, (sgn C.y + 0)/1, -1, (1 + A)/B) = (1, 0, -1, (-0.5)/(-1.5)) = (1, 0, -1, 1/3)
/// C.q = 1 + 0 + 1 - 2/3 = 4/3
/// M3' = C / (C.q) = (3/4, 0, -3/4, -3/2)
/// check: (0, 0, -2) on the plane: 0 + 1.5 - 1.5 = 0  -> depth 0
///        q: 3/4 + 3/4 - 1/2 = 1 = w (w = -z = 1)       -> depth 1
/// GL:  M3' = 2 C/(C.q) - M4 = (3/2, 0, -3/2, -3) - (0, 0, -1, 0) = (3/2, 0, -1/2, -3)
///      (GL's q: (1 + A_gl)/B_gl with A_gl = -2, B_gl = -3: q.w = 1/3, the same corner)
/// rev: M3' = M4 - C/(C.q) = (-3/4, 0, -1/4, 3/2)
/// ```
#[test]
fn known_answer_tilted_plane() {
    let c = Vec4::new(1.0, 0.0, -1.0, -2.0);
    let fov = core::f32::consts::FRAC_PI_2;
    for (depth, row) in [
        (DepthRange::ZeroToOne, Vec4::new(0.75, 0.0, -0.75, -1.5)),
        (DepthRange::NegOneToOne, Vec4::new(1.5, 0.0, -0.5, -3.0)),
        (DepthRange::ReverseZ, Vec4::new(-0.75, 0.0, -0.25, 1.5)),
    ] {
        let p = perspective(fov, 1.0, 1.0, 3.0, depth).unwrap();
        let o = oblique_near_plane(p, c, depth).unwrap();
        assert!(close4(o.row(2), row, 1e-6), "{depth:?}: {:?}", o.row(2));
        for i in [0, 1, 3] {
            assert_eq!(o.row(i), p.row(i));
        }
    }
}

#[test]
fn errors_not_garbage() {
    let p = perspective(1.0, 1.0, 0.1, 100.0, DepthRange::ZeroToOne).unwrap();
    let d = DepthRange::ZeroToOne;
    // Camera on the plane, and in front of it.
    assert_eq!(
        oblique_near_plane(p, Vec4::new(0.0, 0.0, -1.0, 0.0), d),
        Err(ObliqueError::CameraNotBehindPlane)
    );
    assert_eq!(
        oblique_near_plane(p, Vec4::new(0.0, 0.0, -1.0, 2.0), d),
        Err(ObliqueError::CameraNotBehindPlane)
    );
    // Kept side facing the camera, behind it: nothing of the frustum is kept.
    assert_eq!(
        oblique_near_plane(p, Vec4::new(0.0, 0.0, 1.0, -2.0), d),
        Err(ObliqueError::PlaneOutsideFrustum)
    );
    assert_eq!(
        oblique_near_plane(p, Vec4::ZERO, d),
        Err(ObliqueError::InvalidPlane)
    );
    assert_eq!(
        oblique_near_plane(p, Vec4::new(f32::NAN, 0.0, -1.0, -1.0), d),
        Err(ObliqueError::InvalidPlane)
    );
    // Orthographic: w row (0, 0, 0, 1).
    let ortho = Mat4::from_cols(
        Vec4::new(1.0, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 1.0, 0.0, 0.0),
        Vec4::new(0.0, 0.0, -0.01, 0.0),
        Vec4::new(0.0, 0.0, 0.0, 1.0),
    );
    assert_eq!(
        oblique_near_plane(ortho, Vec4::new(0.0, 0.0, -1.0, -2.0), d),
        Err(ObliqueError::NotPerspective)
    );
    assert_eq!(
        oblique_near_plane(Mat4::IDENTITY, Vec4::new(0.0, 0.0, -1.0, -2.0), d),
        Err(ObliqueError::NotPerspective)
    );
    let mut nan = p;
    nan.x_axis.x = f32::NAN;
    assert_eq!(
        oblique_near_plane(nan, Vec4::new(0.0, 0.0, -1.0, -2.0), d),
        Err(ObliqueError::NotPerspective)
    );
}

/// Regression: a y-flipped projection (row 1 negated, as Vulkan renderers
/// do). Lengyel's corner uses the signs of the plane in clip space,
/// sgn(C.x / P00) and sgn(C.y / P11); taking sgn(C.y) picked the wrong far
/// corner, tilting the far plane into the frustum. Case: fov 90, n = 1,
/// F = 3, 0..1, C = (0, 1, -1, -2)/sqrt2 (the plane y - z = 2). With y
/// flipped, view-space y > 0 is the bottom of the screen; the far corner
/// farthest along C is (x, y, z) = (+-3, 3, -3) (C = (3 + 3 - 2)/sqrt2 > 0),
/// which must get depth exactly 1. Before the fix the corner (., -3, -3),
/// with C < 0, was taken, C.q came out negative and the call failed with
/// `PlaneOutsideFrustum` although the plane cuts the frustum.
#[test]
fn regression_flipped_y_far_corner() {
    let fov = core::f32::consts::FRAC_PI_2;
    let p = Mat4::from_diagonal(Vec4::new(1.0, -1.0, 1.0, 1.0))
        * perspective(fov, 1.0, 1.0, 3.0, DepthRange::ZeroToOne).unwrap();
    let c = Vec4::new(0.0, 1.0, -1.0, -2.0) / 2f32.sqrt();
    let o = oblique_near_plane(p, c, DepthRange::ZeroToOne).unwrap();
    for x in [-3.0, 3.0] {
        assert!(close(ndc_depth(o, Vec3::new(x, 3.0, -3.0)), 1.0, 1e-5));
    }
    // A kept point inside the frustum (C = (2 + 2.9 - 2)/sqrt2 > 0, |y| < -z): in range.
    let inside = ndc_depth(o, Vec3::new(0.0, 2.0, -2.9));
    assert!(in_range(DepthRange::ZeroToOne, inside, 1e-5), "{inside}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// The clip plane is the new near plane, the far corner the far depth,
    /// and only the depth row changes. When the function refuses the plane
    /// as leaving nothing of the frustum, that is checked independently.
    /// The reference values are computed in f64 from the f32 matrix itself:
    /// with near/far ratios of 1e-4 the f32 entry `A` fixes the far distance
    /// only to a few parts in 1e4, so the nominal far is not the matrix's far.
    #[test]
    fn near_plane_and_far_corner(pr in proj(), depth in depth(), c in clip_plane(), samples in proptest::collection::vec((-1.0f32..1.0, -1.0f32..1.0), 8)) {
        let p = pr.matrix(depth);
        let pd = p.as_dmat4();
        let cd = c.as_dvec4();
        // The four far corners of the original frustum: points (finite far)
        // or directions (w = 0, infinite far), from P^-1 of the NDC corners.
        let inv = pd.inverse();
        let corners: Vec<DVec4> = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
            .iter()
            .map(|&(x, y)| {
                let k = inv * DVec4::new(x, y, depth.far_ndc() as f64, 1.0);
                if pr.far.is_some() { k / k.w } else { pr.ray(depth, x as f32, y as f32).as_dvec3().extend(0.0) }
            })
            .collect();
        let value = |k: &DVec4| cd.dot(*k);
        let magnitude = |k: &DVec4| cd.abs().dot(k.abs());
        let best = corners.iter().max_by(|a, b| value(a).total_cmp(&value(b))).copied().unwrap();
        let o = match oblique_near_plane(p, c, depth) {
            Ok(o) => o,
            Err(ObliqueError::PlaneOutsideFrustum) => {
                // Refused: no far corner is on the kept side (to rounding).
                prop_assert!(value(&best) <= 1e-5 * magnitude(&best), "refused but corner value {}", value(&best));
                return Ok(());
            }
            Err(e) => return Err(TestCaseError::fail(format!("{e:?}"))),
        };
        prop_assert!(o.is_finite());
        for i in [0, 1, 3] {
            prop_assert_eq!(o.row(i), p.row(i));
        }
        // Well-conditioned cases only: the corner clearly on the kept side.
        prop_assume!(value(&best) > 1e-3 * magnitude(&best));
        let od = o.as_dmat4();
        let depth_of = |k: DVec4| { let h = od * k; (h.z / h.w) as f32 };
        // The corner farthest along C gets the far depth; the rest are in range.
        prop_assert!(close(depth_of(best), depth.far_ndc(), 1e-3), "far corner depth {} ({:?})", depth_of(best), depth);
        for k in &corners {
            if value(k) > 0.0 {
                prop_assert!(in_range(depth, depth_of(*k), 1e-3), "corner depth {}", depth_of(*k));
            }
        }
        // Points of the plane inside the frustum get the near depth.
        for (x, y) in samples {
            let d = pr.ray(depth, x, y).as_dvec3();
            let denom = cd.truncate().dot(d);
            if denom.abs() < 1e-3 { continue; }
            let t = -cd.w / denom;
            if t <= 0.0 || t.is_nan() || pr.far.is_some_and(|f| t > f as f64) { continue; }
            let z = depth_of((d * t).extend(1.0));
            prop_assert!(close(z, depth.near_ndc(), 1e-3), "on-plane depth {} at t = {}", z, t);
        }
    }

    /// Points in the original frustum: behind the mirror (C < 0) clipped as
    /// too near, in front of it (C > 0) and before the far plane kept.
    #[test]
    fn clips_behind_keeps_in_front(pr in proj(), depth in depth(), c in clip_plane(),
                                   samples in proptest::collection::vec((-1.0f32..1.0, -1.0f32..1.0, 0.0f32..1.0), 16)) {
        let p = pr.matrix(depth);
        let Ok(o) = oblique_near_plane(p, c, depth) else { return Ok(()) };
        let max_t = pr.far.unwrap_or(1e4);
        for (x, y, s) in samples {
            let pt = pr.ray(depth, x, y) * (pr.near * 0.01 + s * max_t);
            let side = c.dot(pt.extend(1.0));
            let z = ndc_depth(o, pt);
            let scale = c.truncate().length() * pt.length() + c.w.abs();
            if side < -1e-3 * scale {
                prop_assert!(before_near(depth, z), "behind the plane but depth {} ({:?})", z, depth);
            } else if side > 1e-3 * scale {
                prop_assert!(in_range(depth, z, 1e-3), "in front but depth {} ({:?})", z, depth);
            }
        }
    }

    /// The three conventions agree: 0..1 row = (GL row + M4)/2 and reversed
    /// row = M4 - 0..1 row (the same frustum, so the same corner q).
    #[test]
    fn conventions_agree(pr in proj(), c in clip_plane()) {
        let gl = oblique_near_plane(pr.matrix(DepthRange::NegOneToOne), c, DepthRange::NegOneToOne);
        let zo = oblique_near_plane(pr.matrix(DepthRange::ZeroToOne), c, DepthRange::ZeroToOne);
        let rev = oblique_near_plane(pr.matrix(DepthRange::ReverseZ), c, DepthRange::ReverseZ);
        match (gl, zo, rev) {
            (Ok(gl), Ok(zo), Ok(rev)) => {
                let m4 = zo.row(3);
                let tol = 1e-4 * (1.0 + zo.row(2).length());
                prop_assert!(close4(zo.row(2), 0.5 * (gl.row(2) + m4), tol), "{:?} vs {:?}", zo.row(2), gl.row(2));
                prop_assert!(close4(rev.row(2), m4 - zo.row(2), tol));
            }
            (Err(a), Err(b), Err(c)) => prop_assert!(a == b && b == c),
            other => {
                // The conventions may disagree only at the refusal threshold.
                let ok = [other.0.is_ok(), other.1.is_ok(), other.2.is_ok()];
                let errs = [other.0.err(), other.1.err(), other.2.err()];
                prop_assert!(errs.iter().flatten().all(|e| *e == ObliqueError::PlaneOutsideFrustum), "{:?} {:?}", ok, errs);
            }
        }
    }

    /// A fronto-parallel plane at distance d is the standard projection with
    /// near = d and the same far. The expected depth row is built in f64
    /// from the f32 matrix's own far distance (see `near_plane_and_far_corner`):
    ///
    /// ```text
    /// far from the entries:  A z + B = -z_far z at z = -F  =>  F = B / (A + z_far)
    /// rows for near d:        GL (F + d)/(d - F), 2 F d/(d - F); 0..1 F/(d - F), F d/(d - F);
    ///                         reversed d/(F - d), F d/(F - d); infinite F: the limits
    /// ```
    #[test]
    fn fronto_parallel_is_standard(pr in proj(), depth in depth(), s in 0.0f32..1.0) {
        let p = pr.matrix(depth);
        let (a, b) = (p.z_axis.z as f64, p.w_axis.z as f64);
        let far = pr.far.map(|_| b / (a + depth.far_ndc() as f64));
        let d = match far {
            Some(f) => pr.near as f64 + s as f64 * (f - pr.near as f64) * 0.9,
            None => pr.near as f64 + s as f64 * 100.0,
        };
        let (ea, eb) = match (depth, far) {
            (DepthRange::NegOneToOne, Some(f)) => ((f + d) / (d - f), 2.0 * f * d / (d - f)),
            (DepthRange::ZeroToOne, Some(f)) => (f / (d - f), f * d / (d - f)),
            (DepthRange::ReverseZ, Some(f)) => (d / (f - d), f * d / (f - d)),
            (DepthRange::NegOneToOne, None) => (-1.0, -2.0 * d),
            (DepthRange::ZeroToOne, None) => (-1.0, -d),
            (DepthRange::ReverseZ, None) => (0.0, d),
        };
        let o = oblique_near_plane(p, Vec4::new(0.0, 0.0, -1.0, -d as f32), depth).unwrap();
        let mut expected = p;
        expected.z_axis.z = ea as f32;
        expected.w_axis.z = eb as f32;
        prop_assert!(close_mat(o, expected, 1e-3), "{:?} vs {:?}", o, expected);
        prop_assert!(o.row(2).x == 0.0 && o.row(2).y == 0.0);
    }

    /// The mirror's view-space plane and the clip-distance plane keep the
    /// same points: in a mirror pass, depth in range <=> clip distance >= 0,
    /// for points in the mirrored camera's frustum.
    #[test]
    fn clip_distance_agrees_with_oblique(eye in point(20.0), target in point(20.0), n in unit(), pt in point(20.0),
                                         depth in depth(), samples in proptest::collection::vec(point(40.0), 16)) {
        let Some(view) = look_at(eye, target, Vec3::new(0.01, 1.0, 0.02)) else { return Ok(()) };
        // The mirror faces the eye (turned round when it does not).
        let mut mirror = Plane::from_point_normal(pt, n).unwrap();
        if mirror.signed_distance(eye) < 0.0 {
            mirror = mirror.flipped();
        }
        prop_assume!(mirror.signed_distance(eye) > 0.05);
        let pass = reflected_view(view, &mirror);
        let c = mirror_clip_plane(pass, &mirror).unwrap();
        // C.w is the virtual eye's signed distance: minus the eye's.
        prop_assert!(close(c.w, -mirror.signed_distance(eye), 1e-3));
        let p = perspective(1.2, 1.3, 0.05, 200.0, depth).unwrap();
        let Ok(o) = oblique_near_plane(p, c, depth) else { return Ok(()) };
        let cd = clip_distance_plane(&mirror);
        for x in samples {
            let h = p * pass * x.extend(1.0);
            // Inside the original frustum's sides and in front of the camera only.
            if !(h.w > 1e-2 && h.x.abs() < h.w && h.y.abs() < h.w) { continue; }
            let s = cd.dot(x.extend(1.0));
            prop_assert!(close(c.dot((pass * x.extend(1.0)).truncate().extend(1.0)), s, 1e-3));
            let z = ndc_depth(o * pass, x);
            if s > 1e-2 && (-(pass.transform_point3(x).z)) < 200.0 {
                prop_assert!(in_range(depth, z, 1e-3), "kept by clip distance, depth {}", z);
            } else if s < -1e-2 {
                prop_assert!(before_near(depth, z), "clipped by clip distance, depth {}", z);
            }
        }
        // The bias: a negative offset moves the plane behind the surface.
        let biased = offset_plane(&mirror, -0.01);
        prop_assert!(close(biased.signed_distance(pt), 0.01, 1e-4));
    }

    #[test]
    fn no_panic_any_bits(m in any_mat4(), c in any_vec4(), depth in depth(), pr in proj()) {
        for (m, c) in [(m, c), (pr.matrix(depth), c), (m, Vec4::new(0.1, 0.2, -1.0, -1.0))] {
            if let Ok(o) = oblique_near_plane(m, c, depth) {
                prop_assert!(o.is_finite());
            }
        }
    }
}
