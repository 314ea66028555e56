//! Spherical mirrors: the reflection point and virtual vertex, against ray
//! tracing written here in f64 (ray-sphere intersection, the law of
//! reflection), brute-force sampling of the great circle, and answers
//! worked by hand.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{DVec3, Vec3};
use speculum::{
    Plane, SphereError, SphereMirrorView, SphereReflection, SphereSide, reflect_point,
    sphere_reflection_point,
};

// ---- independent reference computations (f64) ----

/// The ray `o + s d` (d unit) against the sphere: the first hit with s > 0
/// from outside, the exit (the one positive root) from inside.
fn ray_sphere(o: DVec3, d: DVec3, c: DVec3, r: f64) -> Option<DVec3> {
    // |o + s d - c|^2 = r^2  =>  s^2 + 2 b s + k = 0, b = d.(o - c), k = |o - c|^2 - r^2
    let oc = o - c;
    let b = d.dot(oc);
    let k = oc.length_squared() - r * r;
    let disc = b * b - k;
    if disc < 0.0 {
        return None;
    }
    let q = disc.sqrt();
    let (s0, s1) = (-b - q, -b + q);
    let s = if s0 > 0.0 { s0 } else { s1 };
    (s > 0.0).then(|| o + s * d)
}

/// Distance from `x` to the ray `o + s d`, s >= 0 (d unit).
fn ray_distance(o: DVec3, d: DVec3, x: DVec3) -> f64 {
    let s = (x - o).dot(d).max(0.0);
    (o + s * d - x).length()
}

fn dv(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

/// The great circle of the sphere in the plane of C, E, X, sampled at `k`
/// angles: (point on sphere, outward normal). For collinear input any plane
/// containing the line.
fn great_circle(c: DVec3, r: f64, e: DVec3, x: DVec3, k: usize) -> Vec<(DVec3, DVec3)> {
    let a = if (e - c).length() > 0.0 {
        (e - c).normalize()
    } else {
        (x - c).normalize()
    };
    let mut b = (x - c) - a * a.dot(x - c);
    if b.length() < 1e-9 * (x - c).length().max(1e-300) {
        b = a.any_orthogonal_vector();
    }
    let b = b.normalize();
    (0..k)
        .map(|i| {
            let phi = i as f64 * std::f64::consts::TAU / k as f64;
            let n = phi.cos() * a + phi.sin() * b;
            (c + r * n, n)
        })
        .collect()
}

/// Everything a reflection must satisfy, checked by tracing the eye's ray
/// towards the virtual vertex: it hits the sphere at P, reflects there by
/// the law of reflection and passes through X; |V - P| = |X - P|; V is X
/// mirrored in the tangent plane at P.
fn check_reflection(
    c: Vec3,
    r: f32,
    e: Vec3,
    x: Vec3,
    side: SphereSide,
    got: &SphereReflection,
) -> Result<(), TestCaseError> {
    let (cd, rd, ed, xd) = (dv(c), r as f64, dv(e), dv(x));
    let (p, n, v) = (dv(got.point), dv(got.normal), dv(got.virtual_vertex));
    // f32 coordinates are good to about 6e-8 of their magnitude.
    let scale = (cd.length() + rd + ed.length() + xd.length()) as f32;
    let tol = 2e-5 * scale as f64;
    prop_assert!(((p - cd).length() - rd).abs() <= tol, "P off the sphere");
    let outward = (p - cd) / rd;
    let expect_n = match side {
        SphereSide::Convex => outward,
        SphereSide::Concave => -outward,
    };
    prop_assert!((n - expect_n).length() <= 1e-4, "normal {n} vs {expect_n}");
    // P in the plane of C, E, X.
    let plane_n = (ed - cd).cross(xd - cd);
    if plane_n.length() > 1e-3 * (ed - cd).length() * (xd - cd).length() {
        prop_assert!((p - cd).dot(plane_n.normalize()).abs() <= tol);
    }
    // Both E and X see P from the reflecting side.
    prop_assert!(n.dot(ed - p) >= -tol && n.dot(xd - p) >= -tol);
    // |V - P| = |X - P|.
    prop_assert!(((v - p).length() - (xd - p).length()).abs() <= tol);
    // V is X mirrored in the tangent plane at P (the crate's planar mirror).
    if let Some(tangent) = Plane::from_point_normal(got.point, got.normal) {
        let mirrored = dv(reflect_point(&tangent, x));
        prop_assert!(
            (mirrored - v).length() <= 4.0 * tol,
            "V {v} vs mirrored X {mirrored}"
        );
    }
    // Trace from E towards V: the hit is P, the reflected ray passes X.
    let dist_ep = (p - ed).length();
    if (v - ed).length() > 1e-3 * scale as f64 && dist_ep > 1e-3 * scale as f64 {
        let d = (v - ed).normalize();
        let Some(hit) = ray_sphere(ed, d, cd, rd) else {
            // Only a grazing ray may miss, by the rounding of V.
            let to_c = cd - ed;
            let closest = (to_c - to_c.dot(d) * d).length();
            let grazing = outward.dot((ed - p).normalize()).abs();
            prop_assert!(
                closest <= rd + tol && grazing < 1e-2,
                "the eye's ray towards V misses the sphere by {}",
                closest - rd
            );
            return Ok(());
        };
        // Near grazing incidence the hit moves fast with the direction.
        let cos_in = (-d.dot(outward)).abs().max(1e-3);
        prop_assert!((hit - p).length() <= tol / cos_in, "hit {hit} vs P {p}");
        let refl = d - 2.0 * d.dot(outward) * outward;
        let miss = ray_distance(p, refl, xd);
        prop_assert!(
            miss <= tol * (1.0 + (xd - p).length() / dist_ep) / cos_in,
            "reflected ray misses X by {miss}"
        );
    }
    Ok(())
}

// ---- strategies ----

fn dir() -> impl Strategy<Value = DVec3> {
    unit().prop_map(|u| u.as_dvec3())
}

/// A convex configuration: E and X outside the sphere, at 1.0001 to 30
/// radii (X also exactly on the sphere sometimes).
fn convex_case() -> impl Strategy<Value = (Vec3, f32, Vec3, Vec3)> {
    (
        point(20.0),
        0.05f32..10.0,
        dir(),
        prop_oneof![4 => 1.0001f64..30.0, 1 => 1.0001f64..1.01],
        dir(),
        prop_oneof![4 => 1.0f64..30.0, 1 => 1.0f64..1.01, 1 => Just(1.0)],
    )
        .prop_map(|(c, r, de, ke, dx, kx)| {
            let cd = c.as_dvec3();
            let rd = r as f64;
            let e = (cd + de * (ke * rd)).as_vec3();
            let x = (cd + dx * (kx * rd)).as_vec3();
            (c, r, e, x)
        })
}

/// A concave configuration: E strictly inside, X inside (or on) the sphere.
fn concave_case() -> impl Strategy<Value = (Vec3, f32, Vec3, Vec3)> {
    (
        point(20.0),
        0.05f32..10.0,
        dir(),
        prop_oneof![4 => 0.0f64..0.99, 1 => 0.95f64..0.999, 1 => Just(0.0)],
        dir(),
        prop_oneof![4 => 0.0f64..0.999, 1 => 0.95f64..0.9999],
    )
        .prop_map(|(c, r, de, ke, dx, kx)| {
            let cd = c.as_dvec3();
            let rd = r as f64;
            let e = (cd + de * (ke * rd)).as_vec3();
            let x = (cd + dx * (kx * rd)).as_vec3();
            (c, r, e, x)
        })
}

// ---- known answers ----

/// Eye (2, 3, 0) and point (-2, 3, 0), unit ball at the origin: symmetric
/// about the y axis, so the reflection point is on it, P = (0, 1, 0), normal
/// (0, 1, 0). V = P + |X - P| (P - E)/|P - E| with P - E = (-2, -2, 0),
/// |X - P| = |(-2, 2, 0)| = 2 sqrt2: V = (0, 1, 0) + 2 sqrt2 (-1, -1, 0)/sqrt2
/// = (-2, -1, 0), which is also X mirrored in the tangent plane y = 1.
#[test]
fn known_answer_convex_symmetric() {
    let r = sphere_reflection_point(
        Vec3::ZERO,
        1.0,
        Vec3::new(2.0, 3.0, 0.0),
        Vec3::new(-2.0, 3.0, 0.0),
        SphereSide::Convex,
    )
    .unwrap();
    assert!(close3(r.point, Vec3::Y, 1e-6), "{r:?}");
    assert!(close3(r.normal, Vec3::Y, 1e-6));
    assert!(close3(r.virtual_vertex, Vec3::new(-2.0, -1.0, 0.0), 1e-6));
}

/// Eye (0, 2, 0), point (2, 0, 0), unit ball: symmetric about the line at 45
/// degrees, P = (1, 1, 0)/sqrt2. |E - P| = |X - P|, so V = P + (P - E) =
/// 2P - E = (sqrt2, sqrt2 - 2, 0). Check against the tangent plane
/// n . x = 1: X . n - 1 = sqrt2 - 1, X - 2 (sqrt2 - 1) n = (2 - (2 - sqrt2),
/// -(2 - sqrt2)) = (sqrt2, sqrt2 - 2). Shifting everything by C = (1, -2, 3)
/// and scaling by 2.5 (radius 2.5) must give the same picture.
#[test]
fn known_answer_convex_quarter_turn() {
    let s = core::f32::consts::SQRT_2;
    for (c, k) in [(Vec3::ZERO, 1.0f32), (Vec3::new(1.0, -2.0, 3.0), 2.5)] {
        let r = sphere_reflection_point(
            c,
            k,
            c + k * Vec3::new(0.0, 2.0, 0.0),
            c + k * Vec3::new(2.0, 0.0, 0.0),
            SphereSide::Convex,
        )
        .unwrap();
        let p = Vec3::new(1.0, 1.0, 0.0) / s;
        assert!(close3(r.point, c + k * p, 1e-6), "{r:?}");
        assert!(close3(r.normal, p, 1e-6));
        assert!(close3(
            r.virtual_vertex,
            c + k * Vec3::new(s, s - 2.0, 0.0),
            1e-6
        ));
    }
}

/// Collinear input. Convex, E = X = (0, 5, 0): normal incidence at
/// P = (0, 1, 0), V = P + 4 (0, -1, 0) = (0, -3, 0). E = (0, 5, 0) and
/// X = (0, 2, 0) on the same ray: P = (0, 1, 0), V = P + 1 (0, -1, 0) =
/// (0, 0, 0). X = (0, -5, 0) straight behind: no point of the ball is seen
/// from both (each sees less than a hemisphere, the two caps face away).
#[test]
fn known_answer_convex_collinear() {
    let e = Vec3::new(0.0, 5.0, 0.0);
    let r = sphere_reflection_point(Vec3::ZERO, 1.0, e, e, SphereSide::Convex).unwrap();
    assert!(close3(r.point, Vec3::Y, 1e-6) && close3(r.normal, Vec3::Y, 1e-6));
    assert!(close3(r.virtual_vertex, Vec3::new(0.0, -3.0, 0.0), 1e-6));
    let r = sphere_reflection_point(
        Vec3::ZERO,
        1.0,
        e,
        Vec3::new(0.0, 2.0, 0.0),
        SphereSide::Convex,
    )
    .unwrap();
    assert!(close3(r.point, Vec3::Y, 1e-6));
    assert!(close3(r.virtual_vertex, Vec3::ZERO, 1e-6));
    assert_eq!(
        sphere_reflection_point(
            Vec3::ZERO,
            1.0,
            e,
            Vec3::new(0.0, -5.0, 0.0),
            SphereSide::Convex
        ),
        Err(SphereError::NotVisible)
    );
}

/// Silhouette. Eye (0, 2, 0) sees the unit ball for polar angles below 60
/// degrees (cos = r / e = 1/2); a point (0, 0, 2) sees the cap within 60
/// degrees of +z. Angles from +y: E's cap is [0, 60], X's is [30, 150]: they
/// overlap on [30, 60] and X is reflected (the symmetric answer at 45 degrees,
/// as above). Moving X to (0, -1, 1.2) puts its cap (centre at 140.2 degrees
/// from +y, half-width acos(1/|X|) = acos(1/1.562) = 50.2 degrees) at
/// [90, 190.4]: no overlap with [0, 60], so no reflection.
#[test]
fn known_answer_convex_silhouette() {
    let e = Vec3::new(0.0, 2.0, 0.0);
    assert!(
        sphere_reflection_point(
            Vec3::ZERO,
            1.0,
            e,
            Vec3::new(0.0, 0.0, 2.0),
            SphereSide::Convex
        )
        .is_ok()
    );
    assert_eq!(
        sphere_reflection_point(
            Vec3::ZERO,
            1.0,
            e,
            Vec3::new(0.0, -1.0, 1.2),
            SphereSide::Convex
        ),
        Err(SphereError::NotVisible)
    );
}

/// Concave, unit sphere. E = X = (0, 0.5, 0): the reflections are at
/// (0, 1, 0) (path 0.5 + 0.5 = 1) and (0, -1, 0) (path 3); the shortest is
/// chosen: P = (0, 1, 0), inward normal (0, -1, 0), V = P + 0.5 (0, 1, 0) =
/// (0, 1.5, 0). E at the centre, X = (0.5, 0, 0): every normal passes
/// through E, so P is on the line of X: (1, 0, 0) (path 1.5) or (-1, 0, 0)
/// (path 2.5); P = (1, 0, 0), V = P + 0.5 (1, 0, 0) = (1.5, 0, 0).
#[test]
fn known_answer_concave_axis() {
    let e = Vec3::new(0.0, 0.5, 0.0);
    let r = sphere_reflection_point(Vec3::ZERO, 1.0, e, e, SphereSide::Concave).unwrap();
    assert!(close3(r.point, Vec3::Y, 1e-6), "{r:?}");
    assert!(close3(r.normal, -Vec3::Y, 1e-6));
    assert!(close3(r.virtual_vertex, Vec3::new(0.0, 1.5, 0.0), 1e-6));
    let r = sphere_reflection_point(
        Vec3::ZERO,
        1.0,
        Vec3::ZERO,
        Vec3::new(0.5, 0.0, 0.0),
        SphereSide::Concave,
    )
    .unwrap();
    assert!(close3(r.point, Vec3::X, 1e-6), "{r:?}");
    assert!(close3(r.virtual_vertex, Vec3::new(1.5, 0.0, 0.0), 1e-6));
    assert_eq!(
        sphere_reflection_point(Vec3::ZERO, 1.0, Vec3::ZERO, Vec3::ZERO, SphereSide::Concave),
        Err(SphereError::Indeterminate)
    );
}

/// Concave, symmetric about the y axis, in the frame of the module docs
/// (x axis along the bisector, here +y): e = x, c = cos(theta/2), and the
/// quartic is Q(t) = t [4e (e + r c) t^2 + 4e (r c - e)].
///
/// E = (-0.3, 0.5, 0), X = (0.3, 0.5, 0): e = sqrt(0.34) = 0.5831,
/// c = 0.5 / 0.5831 = 0.8575, r c > e: the only root on the arc is t = 0,
/// P = (0, 1, 0), and |E - P| = |X - P| gives V = 2P - E = (0.3, 1.5, 0).
///
/// E = (-0.8, 0.3, 0), X = (0.8, 0.3, 0): e = 0.8544, c = 0.3511, r c < e:
/// t = 0 is the longest path on the arc and the two shortest are at
/// t = +-sqrt((e - r c) / (e + r c)) = +-sqrt(0.5033 / 1.2055) = +-0.6461,
/// angle 2 atan(0.6461) = 65.7 degrees either side of +y, equal in length
/// (a tie: either is right).
#[test]
fn known_answer_concave_symmetric() {
    let r = sphere_reflection_point(
        Vec3::ZERO,
        1.0,
        Vec3::new(-0.3, 0.5, 0.0),
        Vec3::new(0.3, 0.5, 0.0),
        SphereSide::Concave,
    )
    .unwrap();
    assert!(close3(r.point, Vec3::Y, 1e-6), "{r:?}");
    assert!(close3(r.virtual_vertex, Vec3::new(0.3, 1.5, 0.0), 1e-6));

    let r = sphere_reflection_point(
        Vec3::ZERO,
        1.0,
        Vec3::new(-0.8, 0.3, 0.0),
        Vec3::new(0.8, 0.3, 0.0),
        SphereSide::Concave,
    )
    .unwrap();
    let e = (0.64f64 + 0.09).sqrt();
    let c = 0.3 / e;
    let t = ((e - c) / (e + c)).sqrt();
    let phi = 2.0 * t.atan();
    assert!((t - 0.6461).abs() < 1e-4);
    let expect = Vec3::new(phi.sin() as f32, phi.cos() as f32, 0.0);
    let mirrored = Vec3::new(-expect.x, expect.y, 0.0);
    assert!(
        close3(r.point, expect, 1e-5) || close3(r.point, mirrored, 1e-5),
        "{r:?} vs +-{expect}"
    );
}

/// Wrong sides and bad input are errors naming the problem.
#[test]
fn errors() {
    let c = Vec3::ZERO;
    let out = Vec3::new(0.0, 3.0, 0.0);
    let inside = Vec3::new(0.0, 0.5, 0.0);
    use SphereSide::*;
    assert_eq!(
        sphere_reflection_point(c, 1.0, inside, out, Convex),
        Err(SphereError::EyeNotOutside)
    );
    assert_eq!(
        sphere_reflection_point(c, 1.0, Vec3::Y, out, Convex),
        Err(SphereError::EyeNotOutside)
    );
    assert_eq!(
        sphere_reflection_point(c, 1.0, out, inside, Convex),
        Err(SphereError::PointInside)
    );
    assert_eq!(
        sphere_reflection_point(c, 1.0, out, inside, Concave),
        Err(SphereError::EyeNotInside)
    );
    assert_eq!(
        sphere_reflection_point(c, 1.0, inside, out, Concave),
        Err(SphereError::PointOutside)
    );
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        assert_eq!(
            sphere_reflection_point(c, bad, out, out, Convex),
            Err(SphereError::InvalidSphere)
        );
    }
    assert_eq!(
        sphere_reflection_point(Vec3::NAN, 1.0, out, out, Convex),
        Err(SphereError::InvalidSphere)
    );
    assert_eq!(
        sphere_reflection_point(c, 1.0, out, Vec3::INFINITY, Convex),
        Err(SphereError::NonFinite)
    );
    assert!(!SphereError::NotVisible.to_string().is_empty());
}

/// The prepared view's errors: the sphere and the eye are checked when the
/// view is made, a point when it is reflected; the same errors the one-off
/// function names.
#[test]
fn view_errors() {
    use SphereSide::*;
    let c = Vec3::ZERO;
    let out = Vec3::new(0.0, 3.0, 0.0);
    let inside = Vec3::new(0.0, 0.5, 0.0);
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        assert_eq!(
            SphereMirrorView::new(c, bad, out, Convex),
            Err(SphereError::InvalidSphere)
        );
    }
    assert_eq!(
        SphereMirrorView::new(Vec3::NAN, 1.0, out, Convex),
        Err(SphereError::InvalidSphere)
    );
    assert_eq!(
        SphereMirrorView::new(c, 1.0, Vec3::INFINITY, Convex),
        Err(SphereError::NonFinite)
    );
    assert_eq!(
        SphereMirrorView::new(c, 1.0, inside, Convex),
        Err(SphereError::EyeNotOutside)
    );
    assert_eq!(
        SphereMirrorView::new(c, 1.0, Vec3::Y, Convex),
        Err(SphereError::EyeNotOutside)
    );
    assert_eq!(
        SphereMirrorView::new(c, 1.0, out, Concave),
        Err(SphereError::EyeNotInside)
    );
    let convex = SphereMirrorView::new(c, 1.0, out, Convex).unwrap();
    assert_eq!(convex.reflect(inside), Err(SphereError::PointInside));
    assert_eq!(
        convex.reflect(Vec3::new(f32::NAN, 2.0, 0.0)),
        Err(SphereError::NonFinite)
    );
    assert_eq!(
        convex.reflect(Vec3::new(0.0, 2.0, f32::NEG_INFINITY)),
        Err(SphereError::NonFinite)
    );
    assert_eq!(
        convex.reflect(Vec3::new(0.0, -5.0, 0.0)),
        Err(SphereError::NotVisible)
    );
    let concave = SphereMirrorView::new(c, 1.0, inside, Concave).unwrap();
    assert_eq!(concave.reflect(out), Err(SphereError::PointOutside));
    let centre = SphereMirrorView::new(c, 1.0, Vec3::ZERO, Concave).unwrap();
    assert_eq!(centre.reflect(Vec3::ZERO), Err(SphereError::Indeterminate));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// Convex: ray tracing agrees with every reflection found, and a point
    /// is reported invisible exactly when no sampled point of the great
    /// circle is seen from both E and X (up to a grazing margin).
    #[test]
    fn convex_agrees_with_ray_tracing((c, r, e, x) in convex_case()) {
        let got = sphere_reflection_point(c, r, e, x, SphereSide::Convex);
        let (cd, rd, ed, xd) = (dv(c), r as f64, dv(e), dv(x));
        let circle = great_circle(cd, rd, ed, xd, 2048);
        let seen_by_both = |margin: f64| circle.iter().any(|(p, n)| {
            n.dot((ed - *p).normalize()) > margin && n.dot((xd - *p).normalize()) > margin
        });
        match got {
            Ok(refl) => check_reflection(c, r, e, x, SphereSide::Convex, &refl)?,
            Err(SphereError::NotVisible) => prop_assert!(!seen_by_both(1e-3), "visible but NotVisible"),
            Err(other) => {
                // Rounding of the f32 inputs (half an ulp of |C| + r) can put
                // E or X a hair inside.
                let (ke, kx) = ((ed - cd).length() / rd, (xd - cd).length() / rd);
                let slack = 2e-7 * (1.0 + cd.length() / rd);
                prop_assert!(
                    matches!(other, SphereError::EyeNotOutside if ke <= 1.0001 + slack)
                        || matches!(other, SphereError::PointInside if kx >= 1.0 - slack),
                    "{other:?}"
                );
            }
        }
    }

    /// Convex: on the arc seen from both E and X, the law of reflection has
    /// exactly one solution (the claim the solver's bracket rests on),
    /// counted as sign changes of sin(angle n -> PE) + sin(angle n -> PX)
    /// over 4096 samples of the great circle.
    #[test]
    fn convex_has_one_reflection_point((c, r, e, x) in convex_case()) {
        let (cd, rd, ed, xd) = (dv(c), r as f64, dv(e), dv(x));
        let plane_n = (ed - cd).cross(xd - cd);
        prop_assume!(plane_n.length() > 1e-6 * (ed - cd).length() * (xd - cd).length());
        let axis = plane_n.normalize();
        let circle = great_circle(cd, rd, ed, xd, 4096);
        let k = circle.len();
        let f: Vec<Option<f64>> = circle.iter().map(|(p, n)| {
            let (ue, ux) = ((ed - *p).normalize(), (xd - *p).normalize());
            (n.dot(ue) > 0.0 && n.dot(ux) > 0.0)
                .then(|| n.cross(ue).dot(axis) + n.cross(ux).dot(axis))
        }).collect();
        let mut changes = 0;
        let mut visible = 0;
        for i in 0..k {
            if let (Some(a), Some(b)) = (f[i], f[(i + 1) % k]) {
                visible += 1;
                if (a > 0.0) != (b > 0.0) {
                    changes += 1;
                }
            }
        }
        // Points hidden from each other (no common arc) have nothing to count.
        if visible >= 4 {
            prop_assert_eq!(changes, 1);
        }
    }

    /// Concave: ray tracing agrees, and the chosen reflection is the
    /// shortest light path |E - P| + |P - X| over 20000 samples of the great
    /// circle (a denser sampling than any tie the tolerance admits).
    #[test]
    fn concave_agrees_with_ray_tracing_and_is_shortest((c, r, e, x) in concave_case()) {
        let got = sphere_reflection_point(c, r, e, x, SphereSide::Concave);
        let (cd, rd, ed, xd) = (dv(c), r as f64, dv(e), dv(x));
        let refl = match got {
            Ok(refl) => refl,
            Err(SphereError::Indeterminate) => {
                prop_assert!(ed == cd && xd == cd);
                return Ok(());
            }
            Err(other) => {
                let kx = (xd - cd).length() / rd;
                let slack = 2e-7 * (1.0 + cd.length() / rd);
                prop_assert!(matches!(other, SphereError::PointOutside if kx >= 0.9999 - slack), "{other:?}");
                return Ok(());
            }
        };
        check_reflection(c, r, e, x, SphereSide::Concave, &refl)?;
        let circle = great_circle(cd, rd, ed, xd, 20000);
        let shortest = circle.iter()
            .map(|(p, _)| (ed - *p).length() + (xd - *p).length())
            .fold(f64::INFINITY, f64::min);
        let p = dv(refl.point);
        let len = (ed - p).length() + (xd - p).length();
        let scale = cd.length() + rd;
        prop_assert!(len <= shortest + 1e-5 * scale, "path {len} vs shortest sampled {shortest}");
    }

    /// The prepared view, made once for an eye, agrees exactly with the
    /// one-off function for every point it reflects (the case's point,
    /// points on the line through C and E in front of the sphere and behind
    /// it, a point on the sphere, random points around), and what it returns
    /// passes the same checks: ray tracing for a reflection, and for
    /// `NotVisible` no sampled point of the great circle seen from both.
    #[test]
    fn view_agrees_with_function_convex((c, r, e, x) in convex_case(),
                                        more in proptest::collection::vec((dir(), 1.0f64..30.0), 1..6)) {
        let view = SphereMirrorView::new(c, r, e, SphereSide::Convex).unwrap();
        let (cd, rd, ed) = (dv(c), r as f64, dv(e));
        let toward = (ed - cd).normalize();
        let mut points = vec![
            x,
            (cd + toward * (0.5 * (ed - cd).length() + 0.6 * rd)).as_vec3(),
            (cd - toward * (2.0 * rd)).as_vec3(),
            (cd + dv(x - c).normalize() * rd).as_vec3(),
        ];
        points.extend(more.iter().map(|(d, k)| (cd + *d * (k * rd)).as_vec3()));
        for q in points {
            let prepared = view.reflect(q);
            prop_assert_eq!(prepared, sphere_reflection_point(c, r, e, q, SphereSide::Convex), "point {}", q);
            match prepared {
                Ok(refl) => check_reflection(c, r, e, q, SphereSide::Convex, &refl)?,
                Err(SphereError::NotVisible) => {
                    let qd = dv(q);
                    let circle = great_circle(cd, rd, ed, qd, 2048);
                    let seen = circle.iter().any(|(p, n)| {
                        n.dot((ed - *p).normalize()) > 1e-3 && n.dot((qd - *p).normalize()) > 1e-3
                    });
                    prop_assert!(!seen, "visible but NotVisible: {}", q);
                }
                // Rounding of the f32 point can put it a hair inside.
                Err(SphereError::PointInside) => prop_assert!((dv(q) - cd).length() <= rd * (1.0 + 1e-6) + 1e-6 * cd.length()),
                Err(other) => return Err(TestCaseError::fail(format!("{other:?} for {q}"))),
            }
        }
    }

    /// The same for a concave mirror: the view agrees exactly with the
    /// one-off function, and its reflections pass ray tracing.
    #[test]
    fn view_agrees_with_function_concave((c, r, e, x) in concave_case(),
                                         more in proptest::collection::vec((dir(), 0.0f64..0.999), 1..6)) {
        let view = match SphereMirrorView::new(c, r, e, SphereSide::Concave) {
            Ok(view) => view,
            // Rounding of the f32 eye can put it on the sphere.
            Err(err) => {
                prop_assert_eq!(err, SphereError::EyeNotInside);
                prop_assert!(((dv(e) - dv(c)).length() / r as f64) > 0.998);
                return Ok(());
            }
        };
        let cd = dv(c);
        let mut points = vec![x, e, c];
        points.extend(more.iter().map(|(d, k)| (cd + *d * (k * r as f64)).as_vec3()));
        for q in points {
            let prepared = view.reflect(q);
            prop_assert_eq!(prepared, sphere_reflection_point(c, r, e, q, SphereSide::Concave), "point {}", q);
            if let Ok(refl) = prepared {
                check_reflection(c, r, e, q, SphereSide::Concave, &refl)?;
            }
        }
    }

    /// A sphere of huge radius tends to the planar mirror. The sphere of
    /// radius R under the plane y = 0 (centre (0, -R, 0)) deviates from it
    /// by the sag s^2 / (2R) at lateral distance s, and a convex mirror of
    /// focal length R/2 images a point at distance l at l (1 - 2 l / R) to
    /// first order: V moves by about 2 l^2 / R. With l <= |E| + |X| the
    /// bound 4 (|E| + |X|)^2 / R holds with room, and it shrinks as 1/R.
    #[test]
    fn huge_radius_tends_to_planar_mirror(
        ex in -5.0f32..5.0, ey in 0.5f32..5.0, ez in -5.0f32..5.0,
        xx in -5.0f32..5.0, xy in 0.0f32..5.0, xz in -5.0f32..5.0,
        big in prop_oneof![Just(1.0e3f32), Just(1.0e4f32), Just(1.0e5f32)],
    ) {
        let (e, x) = (Vec3::new(ex, ey, ez), Vec3::new(xx, xy, xz));
        let c = Vec3::new(0.0, -big, 0.0);
        let got = sphere_reflection_point(c, big, e, x, SphereSide::Convex);
        let floor = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
        let planar = reflect_point(&floor, x);
        let l = e.length() + x.length();
        let refl = got.unwrap();
        // Plus f32 rounding of the result's coordinates near the origin.
        let bound = 4.0 * l * l / big + 1e-5 * l;
        prop_assert!((refl.virtual_vertex - planar).length() <= bound,
            "V {} vs planar {} (bound {})", refl.virtual_vertex, planar, bound);
        prop_assert!((refl.normal - Vec3::Y).length() <= 2.0 * l / big + 1e-6);
    }

    /// Nothing panics, and whatever comes back is finite.
    #[test]
    fn no_panic_any_bits(c in any_vec3(), r in any_f32(), e in any_vec3(), x in any_vec3(),
                         sane_r in 0.01f32..100.0, se in point(100.0), sx in point(100.0),
                         mix in 0usize..4, concave in any::<bool>()) {
        let side = if concave { SphereSide::Concave } else { SphereSide::Convex };
        // Arbitrary bits everywhere, or one arbitrary argument among sane ones.
        let (c, r, e, x) = match mix {
            0 => (c, r, e, x),
            1 => (Vec3::ZERO, sane_r, e, sx),
            2 => (Vec3::ZERO, sane_r, se, x),
            _ => (Vec3::ZERO, r, se, sx),
        };
        if let Ok(refl) = sphere_reflection_point(c, r, e, x, side) {
            prop_assert!(refl.point.is_finite() && refl.normal.is_finite() && refl.virtual_vertex.is_finite());
        }
        if let Ok(view) = SphereMirrorView::new(c, r, e, side) {
            let got = view.reflect(x);
            prop_assert_eq!(got, sphere_reflection_point(c, r, e, x, side));
            if let Ok(refl) = got {
                prop_assert!(refl.point.is_finite() && refl.normal.is_finite() && refl.virtual_vertex.is_finite());
            }
        }
    }
}
