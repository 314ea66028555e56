//! Refraction at a flat interface: the exact virtual vertex against ray
//! tracing with Snell's law written here in f64, the paraxial matrix and
//! its error, the vector Snell's law, answers worked by hand.

mod common;

use common::*;
use proptest::prelude::*;
use speculum::glam::{DVec3, Vec3};
use speculum::{
    Plane, Refraction, RefractionError, RefractionView, critical_angle, paraxial_depth_error,
    paraxial_refraction_matrix, refract_direction, refraction_virtual_vertex,
};

// ---- independent reference computations (f64) ----

/// Where the ray `o + s d`, s > 0, meets the plane `n . x + k = 0`.
fn ray_plane(o: DVec3, d: DVec3, n: DVec3, k: f64) -> Option<DVec3> {
    let den = n.dot(d);
    let s = -(n.dot(o) + k) / den;
    (den != 0.0 && s > 0.0).then(|| o + s * d)
}

/// Snell's law by components: the tangential part of the unit direction
/// scales by n1 / n2, the normal part keeps its sign and takes up the rest.
fn snell(d: DVec3, n: DVec3, n1: f64, n2: f64) -> Option<DVec3> {
    let along = d.dot(n);
    let tangential = (d - along * n) * (n1 / n2);
    let rest = 1.0 - tangential.length_squared();
    (rest >= 0.0).then(|| tangential + along.signum() * rest.sqrt() * n)
}

fn dist_to_ray(o: DVec3, d: DVec3, x: DVec3) -> f64 {
    let s = (x - o).dot(d).max(0.0);
    (o + s * d - x).length()
}

/// Everything a refraction must satisfy, checked by tracing the eye's ray
/// towards V: it meets the interface at S, refracts there (Snell's law by
/// components) and passes through X; n1 sin theta1 = n2 sin theta2 at S; V
/// is on the normal through X, on X's side, at depth d tan theta2 / tan
/// theta1. With the eye in the denser medium too: every point has a
/// refraction, none is lost to total internal reflection.
fn check_refraction(
    p: &Plane,
    n1: f32,
    n2: f32,
    e: Vec3,
    x: Vec3,
    r: &Refraction,
) -> Result<(), TestCaseError> {
    let (nd, k) = (p.normal.as_dvec3(), p.d as f64);
    let (ed, xd) = (e.as_dvec3(), x.as_dvec3());
    let (s, v) = (r.point.as_dvec3(), r.virtual_vertex.as_dvec3());
    let scale = (ed.length() + xd.length() + k.abs()) as f32;
    let tol = 1e-5 * scale as f64;
    prop_assert!((nd.dot(s) + k).abs() <= tol, "S off the interface");
    let h = nd.dot(ed) + k;
    let depth = -(nd.dot(xd) + k);
    // V on the normal through X, on X's side.
    let off = v - xd;
    prop_assert!((off - off.dot(nd) * nd).length() <= tol, "V not above X");
    prop_assert!((nd.dot(v) + k) * h <= tol * h.abs(), "V on the eye's side");
    // Trace from E towards V.
    let d = (v - ed).normalize();
    let hit = ray_plane(ed, d, nd, k);
    prop_assert!(hit.is_some(), "the ray towards V misses the interface");
    let hit = hit.unwrap();
    let cos1 = d.dot(nd).abs();
    // At grazing angles the hit moves fast with the direction.
    prop_assert!(
        (hit - s).length() <= tol / cos1.max(1e-3),
        "hit {hit} vs S {s}"
    );
    let lever = 1.0 + (xd - s).length() / (ed - s).length().max(1e-9);
    let sin_out = (1.0 - cos1 * cos1).sqrt() * n1 as f64 / n2 as f64;
    let t = match snell(d, nd, n1 as f64, n2 as f64) {
        Some(t) => t,
        None => {
            // Only the f32 rounding of V can tip a ray that leaves at
            // grazing (a point just across the surface, far to the side)
            // past the critical angle.
            prop_assert!(
                sin_out < 1.0 + 1e-5,
                "total internal reflection on the way to a point"
            );
            return Ok(());
        }
    };
    // Near grazing exit, d theta2 / d theta1 = n1 cos theta1 / (n2 cos theta2)
    // amplifies the direction error.
    let amp = 1.0 + n1 as f64 * cos1 / (n2 as f64 * t.dot(nd).abs().max(1e-4));
    let miss = dist_to_ray(s, t, xd);
    prop_assert!(
        miss <= tol * lever * amp / cos1.max(1e-3),
        "refracted ray misses X by {miss}"
    );
    // Snell at S, from the solver's S alone.
    let (u1, u2) = ((s - ed).normalize(), (xd - s).normalize());
    let (sin1, sin2) = (u1.cross(nd).length(), u2.cross(nd).length());
    // S is good to tol; that tilts the two legs by tol / leg length.
    let snell_tol = 3.0 * (tol / (ed - s).length() + tol / (xd - s).length().max(tol)) + 1e-6;
    prop_assert!(
        (n1 as f64 * sin1 - n2 as f64 * sin2).abs() <= snell_tol,
        "Snell: {} vs {}",
        n1 as f64 * sin1,
        n2 as f64 * sin2
    );
    // Depth ratio tan theta2 / tan theta1, away from normal incidence and
    // from grazing (where the tangents measured from the f32 S are
    // ill-conditioned; the ray trace above covers those).
    let cos2 = (1.0 - sin2 * sin2).sqrt();
    if sin1 > 1e-2 && sin2 > 1e-2 && cos1 > 0.1 && cos2 > 0.1 && depth > 1e-2 {
        let ratio = (sin2 / cos2) / (sin1 / cos1);
        let apparent = -(nd.dot(v) + k);
        prop_assert!(
            (apparent - depth * ratio).abs() <= 1e-3 * (1.0 + depth * ratio) * lever,
            "apparent depth {apparent} vs {}",
            depth * ratio
        );
    }
    Ok(())
}

// ---- strategies ----

fn plane() -> impl Strategy<Value = Plane> {
    (unit(), coord(20.0)).prop_map(|(n, d)| Plane::new(n, d).unwrap())
}

fn index() -> impl Strategy<Value = f32> {
    prop_oneof![4 => 1.0f32..2.5, 1 => Just(1.0f32), 1 => Just(1.333f32)]
}

/// An interface, indices, an eye at height 0.01..20 on the front side and a
/// point at depth 0..20 on the back, up to 40 apart along the interface.
fn case() -> impl Strategy<Value = (Plane, f32, f32, Vec3, Vec3)> {
    (
        plane(),
        index(),
        index(),
        prop_oneof![3 => 0.05f32..20.0, 1 => 0.01f32..0.1],
        prop_oneof![3 => 0.05f32..20.0, 1 => 1e-4f32..0.1],
        coord(40.0),
        coord(40.0),
        coord(40.0),
        coord(40.0),
    )
        .prop_map(|(p, n1, n2, h, d, a, b, u, v)| {
            let (e1, e2) = basis(p.normal);
            let origin = p.project_point(Vec3::ZERO);
            let eye = origin + a * e1 + b * e2 + h * p.normal;
            let point = origin + u * e1 + v * e2 - d * p.normal;
            (p, n1, n2, eye, point)
        })
}

// ---- known answers ----

/// Water y = 0, n1 = 3, n2 = 4 (relative index 4/3 exactly). Eye E = (0, 3, 0),
/// fish X = (7, -4, 0). Try sin theta1 = 0.8 (tan 4/3): S is 3 * 4/3 = 4 across;
/// sin theta2 = 0.8 * 3/4 = 0.6 (tan 3/4), so from S the ray reaches depth 4
/// after 4 * 3/4 = 3 more: x = 7, it is the solution. Apparent depth
/// d tan theta2 / tan theta1 = 4 * (3/4) / (4/3) = 9/4; the formula
/// d / sqrt(n^2 + (n^2 - 1) t^2) = 4 / sqrt(16/9 + (7/9)(16/9)) = 4 / (16/9) agrees.
/// The ray E + s (4, -3, 0) reaches x = 7 at s = 7/4, y = 3 - 21/4 = -9/4. So
/// S = (4, 0, 0), V = (7, -2.25, 0).
///
/// Reversed (eye in the denser medium): E = (7, -4, 0) with n1 = 4, X = (0, 3, 0)
/// with n2 = 3. The same light path, S = (4, 0, 0); the eye's ray from S goes
/// along (-3, 4, 0) and meets x = 0 at height 4 * 4/3 = 16/3: V = (0, 16/3, 0)
/// (apparent height 3 * (4/3) / (3/4) = 16/3).
#[test]
fn known_answer_3_4_5() {
    let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let r = refraction_virtual_vertex(
        &water,
        3.0,
        4.0,
        Vec3::new(0.0, 3.0, 0.0),
        Vec3::new(7.0, -4.0, 0.0),
    )
    .unwrap();
    assert!(close3(r.point, Vec3::new(4.0, 0.0, 0.0), 1e-6), "{r:?}");
    assert!(close3(r.virtual_vertex, Vec3::new(7.0, -2.25, 0.0), 1e-6));
    let r = refraction_virtual_vertex(
        &water,
        4.0,
        3.0,
        Vec3::new(7.0, -4.0, 0.0),
        Vec3::new(0.0, 3.0, 0.0),
    )
    .unwrap();
    assert!(close3(r.point, Vec3::new(4.0, 0.0, 0.0), 1e-6), "{r:?}");
    assert!(close3(
        r.virtual_vertex,
        Vec3::new(0.0, 16.0 / 3.0, 0.0),
        1e-6
    ));
    // The interface's orientation does not matter.
    let flipped = water.flipped();
    let r2 = refraction_virtual_vertex(
        &flipped,
        4.0,
        3.0,
        Vec3::new(7.0, -4.0, 0.0),
        Vec3::new(0.0, 3.0, 0.0),
    )
    .unwrap();
    assert!(close3(r2.virtual_vertex, r.virtual_vertex, 1e-6));
}

/// Normal incidence: eye straight above the point, S is the foot, and the
/// apparent depth is d n1 / n2: 2 * 1 / 1.333 = 1.50038 for water, 2 * 1.333
/// = 2.666 looking up from under water. A point on the surface is itself.
#[test]
fn known_answer_normal_incidence() {
    let water = Plane::from_point_normal(Vec3::new(0.0, 1.0, 0.0), Vec3::Y).unwrap();
    let e = Vec3::new(0.5, 6.0, -2.0);
    let x = Vec3::new(0.5, -1.0, -2.0);
    let r = refraction_virtual_vertex(&water, 1.0, 1.333, e, x).unwrap();
    assert!(close3(r.point, Vec3::new(0.5, 1.0, -2.0), 1e-6), "{r:?}");
    assert!(close3(
        r.virtual_vertex,
        Vec3::new(0.5, 1.0 - 2.0 / 1.333, -2.0),
        1e-6
    ));
    let r = refraction_virtual_vertex(&water, 1.333, 1.0, x, e).unwrap();
    assert!(close3(
        r.virtual_vertex,
        Vec3::new(0.5, 1.0 + 5.0 * 1.333, -2.0),
        1e-6
    ));
    let on = Vec3::new(3.0, 1.0, 4.0);
    let r = refraction_virtual_vertex(&water, 1.0, 1.333, e, on).unwrap();
    assert_eq!((r.point, r.virtual_vertex), (on, on));
}

/// Paraxial matrix, n1 = 3, n2 = 4, interface y = 1 (normal +y, d = -1):
/// x' = x + (3/4 - 1)(y - 1) e_y, so (1, -3, 2) (depth 4) goes to
/// (1, 1 - 3, 2) = (1, -2, 2); points on y = 1 stay; det = 3/4.
#[test]
fn known_answer_paraxial_matrix() {
    let p = Plane::from_point_normal(Vec3::Y, Vec3::Y).unwrap();
    let m = paraxial_refraction_matrix(&p, 3.0, 4.0).unwrap();
    assert!(close3(
        m.transform_point3(Vec3::new(1.0, -3.0, 2.0)),
        Vec3::new(1.0, -2.0, 2.0),
        1e-6
    ));
    assert!(close3(
        m.transform_point3(Vec3::new(5.0, 1.0, -7.0)),
        Vec3::new(5.0, 1.0, -7.0),
        1e-6
    ));
    assert!(close(m.determinant(), 0.75, 1e-6));
    assert_eq!(paraxial_refraction_matrix(&p, 0.0, 1.0), None);
    assert_eq!(paraxial_refraction_matrix(&p, 1.0, f32::NAN), None);
}

/// The paraxial depth error cos theta2 / cos theta1 - 1 for water (n2 / n1 =
/// 1.333), by hand:
///
/// ```text
///  0 deg: 0
/// 30 deg: sin2 = 0.5 / 1.333 = 0.37509, cos2 = 0.92698, cos1 = 0.86603 -> 0.07038
/// 45 deg: sin2 = 0.70711 / 1.333 = 0.53046, cos2 = 0.84771, cos1 = 0.70711 -> 0.19885
/// 60 deg: sin2 = 0.86603 / 1.333 = 0.64968, cos2 = 0.76021, cos1 = 0.5 -> 0.52042
/// ```
///
/// The figures docs/curved-and-refraction.md gives (0%, about 7% at 30
/// degrees, about 20% at 45) hold.
/// The angle is the eye-side angle of incidence at S (the viewing angle of
/// the water), and the error is relative to the exact apparent depth.
#[test]
fn known_answer_paraxial_error_water() {
    for (deg, want) in [
        (0.0f32, 0.0f32),
        (30.0, 0.07038),
        (45.0, 0.19885),
        (60.0, 0.52042),
    ] {
        let got = paraxial_depth_error(1.0, 1.333, deg.to_radians()).unwrap();
        assert!((got - want).abs() < 2e-4, "{deg}: {got} vs {want}");
    }
    // From under water the paraxial image is too shallow, and beyond the
    // critical angle asin(1 / 1.333) = 48.6 degrees there is no ray.
    let below = paraxial_depth_error(1.333, 1.0, 30f32.to_radians()).unwrap();
    // sin2 = 0.5 * 1.333 = 0.6665, cos2 = 0.74551, / 0.86603 - 1 = -0.13916
    assert!((below + 0.13916).abs() < 2e-4, "{below}");
    assert_eq!(paraxial_depth_error(1.333, 1.0, 50f32.to_radians()), None);
    assert_eq!(
        paraxial_depth_error(1.0, 1.333, core::f32::consts::FRAC_PI_2),
        None
    );
}

/// The error table of docs/curved-and-refraction.md, printed by
/// `cargo test -p speculum --test refraction paraxial_error_table -- --nocapture`:
/// each row from `paraxial_depth_error` and, independently, from the exact
/// solver on a scene built for that angle (eye 1 above the water, point 1
/// below, placed by Snell's law written here), which must agree.
#[test]
fn paraxial_error_table() {
    let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    println!(
        "| eye-side angle | water 1.333: formula | exact solver | glass 1.5 | from under water |"
    );
    println!("|---|---|---|---|---|");
    for deg in (0..=80).step_by(5) {
        let th = (deg as f64).to_radians();
        let mut row = format!("| {deg} |");
        for (col, (n1, n2)) in [(1.0f32, 1.333f32), (1.0, 1.333), (1.0, 1.5), (1.333, 1.0)]
            .into_iter()
            .enumerate()
        {
            let formula = paraxial_depth_error(n1, n2, th as f32);
            let sin2 = th.sin() * n1 as f64 / n2 as f64;
            if col == 1 {
                // The exact solver's apparent depth for the eye (0, 1, 0) and
                // the point where the refracted ray reaches depth 1.
                let t1 = th.tan();
                let t2 = sin2 / (1.0 - sin2 * sin2).sqrt();
                let x = Vec3::new((t1 + t2) as f32, -1.0, 0.0);
                let r = refraction_virtual_vertex(&water, n1, n2, Vec3::Y, x).unwrap();
                let exact_depth = -r.virtual_vertex.y as f64;
                let err = (n1 / n2) as f64 / exact_depth - 1.0;
                let f = formula.unwrap() as f64;
                assert!((err - f).abs() <= 1e-4 * (1.0 + f), "{deg}: {err} vs {f}");
                row += &format!(" {:.2}% |", 100.0 * err);
            } else {
                match formula {
                    Some(f) => row += &format!(" {:.2}% |", 100.0 * f),
                    None => row += " TIR |",
                }
            }
        }
        println!("{row}");
    }
}

/// Total internal reflection of view rays, by hand: water to air, the
/// critical angle is asin(1 / 1.333) = 48.606 degrees.
#[test]
fn known_answer_critical_angle() {
    let a = critical_angle(1.333, 1.0).unwrap();
    assert!((a.to_degrees() - 48.606).abs() < 1e-3, "{}", a.to_degrees());
    assert_eq!(critical_angle(1.0, 1.333), None);
    assert_eq!(critical_angle(1.0, 1.0), None);
    // Just inside and just beyond it.
    let inside = (a - 1e-3).sin();
    let beyond = (a + 1e-3).sin();
    let up = |s: f32| Vec3::new(s, (1.0 - s * s).sqrt(), 0.0);
    assert!(refract_direction(up(inside), Vec3::Y, 1.333, 1.0).is_some());
    assert_eq!(refract_direction(up(beyond), Vec3::Y, 1.333, 1.0), None);
}

#[test]
fn errors() {
    let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let (e, x) = (Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, -1.0, 0.0));
    let f = |p: &Plane, n1, n2, e, x| refraction_virtual_vertex(p, n1, n2, e, x);
    assert_eq!(
        f(&water, 1.0, 1.333, e, Vec3::new(1.0, 2.0, 0.0)),
        Err(RefractionError::SameSide)
    );
    assert_eq!(
        f(&water, 1.0, 1.333, Vec3::new(2.0, 0.0, 0.0), x),
        Err(RefractionError::EyeOnInterface)
    );
    assert_eq!(
        f(&water, 0.0, 1.0, e, x),
        Err(RefractionError::InvalidIndex)
    );
    assert_eq!(
        f(&water, 1.0, f32::INFINITY, e, x),
        Err(RefractionError::InvalidIndex)
    );
    assert_eq!(
        f(&water, 1.0, 1.0, Vec3::NAN, x),
        Err(RefractionError::NonFinite)
    );
    let broken = Plane {
        normal: Vec3::ZERO,
        d: 0.0,
    };
    assert_eq!(
        f(&broken, 1.0, 1.0, e, x),
        Err(RefractionError::InvalidInterface)
    );
    assert!(!RefractionError::SameSide.to_string().is_empty());
}

/// The prepared view's errors, and the checks it shares with the one-off
/// function: the indices and the interface are checked when the view is
/// made, the eye too; a point, when it is refracted.
#[test]
fn view_errors() {
    let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let e = Vec3::new(0.0, 1.0, 0.0);
    let new = |p: &Plane, n1, n2, e| RefractionView::new(p, n1, n2, e);
    assert_eq!(new(&water, 0.0, 1.0, e), Err(RefractionError::InvalidIndex));
    assert_eq!(
        new(&water, 1.0, f32::NAN, e),
        Err(RefractionError::InvalidIndex)
    );
    let broken = Plane {
        normal: Vec3::ZERO,
        d: 0.0,
    };
    assert_eq!(
        new(&broken, 1.0, 1.0, e),
        Err(RefractionError::InvalidInterface)
    );
    let infinite = Plane {
        normal: Vec3::Y,
        d: f32::INFINITY,
    };
    assert_eq!(
        new(&infinite, 1.0, 1.0, e),
        Err(RefractionError::InvalidInterface)
    );
    assert_eq!(
        new(&water, 1.0, 1.333, Vec3::new(0.0, f32::NAN, 0.0)),
        Err(RefractionError::NonFinite)
    );
    assert_eq!(
        new(&water, 1.0, 1.333, Vec3::new(3.0, 0.0, -1.0)),
        Err(RefractionError::EyeOnInterface)
    );
    let view = new(&water, 1.0, 1.333, e).unwrap();
    assert_eq!(
        view.refract(Vec3::new(1.0, f32::INFINITY, 0.0)),
        Err(RefractionError::NonFinite)
    );
    assert_eq!(
        view.refract(Vec3::new(f32::NAN, -1.0, 0.0)),
        Err(RefractionError::NonFinite)
    );
    assert_eq!(
        view.refract(Vec3::new(1.0, 2.0, 0.0)),
        Err(RefractionError::SameSide)
    );
    // On the interface: the point itself.
    let on = Vec3::new(2.0, 0.0, -3.0);
    let r = view.refract(on).unwrap();
    assert_eq!((r.point, r.virtual_vertex), (on, on));
    // Straight below the eye (no horizontal direction): depth n1 / n2 = 1 / 1.333.
    let r = view.refract(Vec3::new(0.0, -2.0, 0.0)).unwrap();
    assert!(close3(r.point, Vec3::ZERO, 1e-6), "{r:?}");
    assert!(close3(
        r.virtual_vertex,
        Vec3::new(0.0, -2.0 / 1.333, 0.0),
        1e-6
    ));
}

/// Points where the solver's three fixed steps do not reach the root and
/// the safeguarded iteration finishes the job (found by searching for
/// them: an eye just above the water and a deep point far off, or from under
/// water a point just above the surface, far to the side). The results are
/// checked against ray tracing like every other.
#[test]
fn solver_fallback_cases_agree_with_ray_tracing() {
    let water = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
    let cases = [
        (
            1.0,
            1.333,
            Vec3::new(0.0, 0.0014489299, 0.0),
            Vec3::new(7.274679, -7.6039, 0.0),
        ),
        (
            1.0,
            1.333,
            Vec3::new(0.0, 0.0014576032, 0.0),
            Vec3::new(10.363461, -10.902228, 0.0),
        ),
        (
            1.0,
            1.333,
            Vec3::new(0.0, 0.0080038225, 0.0),
            Vec3::new(1.9118288, -1.970616, 0.0),
        ),
        (
            1.333,
            1.0,
            Vec3::new(0.0, 0.08586601, 0.0),
            Vec3::new(0.0829076, -0.0005726311, 0.0),
        ),
        (
            1.333,
            1.0,
            Vec3::new(0.0, 3.875875, 0.0),
            Vec3::new(4.401611, -0.00039743527, 0.0),
        ),
    ];
    for (n1, n2, e, x) in cases {
        let r = refraction_virtual_vertex(&water, n1, n2, e, x).unwrap();
        check_refraction(&water, n1, n2, e, x, &r).unwrap();
        let view = RefractionView::new(&water, n1, n2, e).unwrap();
        assert_eq!(view.refract(x), Ok(r));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// Ray tracing agrees: the eye's ray towards V meets the interface at S,
    /// refracts there (Snell's law by components) and passes through X;
    /// n1 sin theta1 = n2 sin theta2 at S; V is on the normal through X, on
    /// X's side, at depth d tan theta2 / tan theta1. With the eye in the
    /// denser medium too: every point has a refraction, none is lost to
    /// total internal reflection.
    #[test]
    fn agrees_with_ray_tracing((p, n1, n2, e, x) in case()) {
        let r = refraction_virtual_vertex(&p, n1, n2, e, x);
        let r = match r {
            Ok(r) => r,
            // Heights are at least 0.01 (the eye) and 1e-4 (the point),
            // far above the rounding of the f32 inputs: nothing else may fail.
            Err(err) => return Err(TestCaseError::fail(format!("{err:?}"))),
        };
        check_refraction(&p, n1, n2, e, x, &r)?;
    }

    /// The prepared view, made once for an eye, agrees exactly with the
    /// one-off function for every point it refracts: the point of the case,
    /// points scattered around it, one straight below (or above) the eye,
    /// one on the interface and one on the eye's side; and what it returns
    /// passes the ray-tracing checks.
    #[test]
    fn view_agrees_with_function((p, n1, n2, e, x) in case(),
                                 offsets in proptest::collection::vec((coord(40.0), coord(40.0), 1e-4f32..20.0), 1..8)) {
        let view = RefractionView::new(&p, n1, n2, e).unwrap();
        let (e1, e2) = basis(p.normal);
        let origin = p.project_point(Vec3::ZERO);
        let mut points = vec![
            x,
            p.project_point(e) - 2.0 * p.normal,
            p.project_point(x),
            e + p.normal,
        ];
        points.extend(offsets.iter().map(|&(u, v, d)| origin + u * e1 + v * e2 - d * p.normal));
        for q in points {
            let once = refraction_virtual_vertex(&p, n1, n2, e, q);
            let prepared = view.refract(q);
            prop_assert_eq!(prepared, once, "point {}", q);
            if let Ok(r) = prepared
                && p.signed_distance(q) < -1e-3
            {
                check_refraction(&p, n1, n2, e, q, &r)?;
            }
        }
    }

    /// Eyes and points from just beside the interface to far from it
    /// (log-uniform heights 1e-3 to 20 and depths 1e-4 to 20, up to 80
    /// apart): the range where the solver's fixed steps sometimes fall
    /// short and the safeguarded iteration finishes. Ray tracing agrees.
    #[test]
    fn near_and_far_agree_with_ray_tracing(
        n1 in index(), n2 in index(),
        lh in -3.0f32..1.3, ld in -4.0f32..1.3, across in 1e-3f32..80.0, turn in 0.0f32..6.3,
    ) {
        let water = Plane::from_point_normal(Vec3::new(0.5, -1.0, 2.0), Vec3::new(0.0, 0.6, 0.8)).unwrap();
        let (e1, e2) = basis(water.normal);
        let foot = water.project_point(Vec3::ZERO);
        let e = foot + 10f32.powf(lh) * water.normal;
        let x = foot + across * (turn.cos() * e1 + turn.sin() * e2) - 10f32.powf(ld) * water.normal;
        let r = refraction_virtual_vertex(&water, n1, n2, e, x);
        let r = match r {
            Ok(r) => r,
            Err(err) => return Err(TestCaseError::fail(format!("{err:?}"))),
        };
        check_refraction(&water, n1, n2, e, x, &r)?;
        prop_assert_eq!(RefractionView::new(&water, n1, n2, e).unwrap().refract(x), Ok(r));
    }

    /// V tends to X as n2 tends to n1: with n2 = n1 (1 + delta) the depth
    /// changes by d (1 - tan theta2 / tan theta1) = d delta (1 + tan^2 theta1)
    /// to first order, and tan theta1 <= x / h.
    #[test]
    fn tends_to_the_point_as_indices_meet((p, n1, _n2, e, x) in case(),
                                          delta in prop_oneof![Just(0.0f32), Just(1e-4f32), Just(-1e-4f32), Just(1e-2f32)]) {
        let n2 = n1 * (1.0 + delta);
        let r = refraction_virtual_vertex(&p, n1, n2, e, x).unwrap();
        let h = p.signed_distance(e) as f64;
        let depth = -p.signed_distance(x) as f64;
        let off = (x - e) - p.normal * (x - e).dot(p.normal);
        let tan_max = off.length() as f64 / h;
        let scale = (e.length() + x.length() + p.d.abs()) as f64;
        let first_order = depth * (delta as f64).abs() * (1.0 + tan_max * tan_max);
        let bound = 1.5 * first_order + 2e-6 * scale;
        let moved = (r.virtual_vertex - x).length() as f64;
        // The expansion holds while |delta| (1 + tan^2) is small; beyond
        // (from the denser side near the critical angle) V runs off.
        if first_order <= 0.05 * depth {
            prop_assert!(moved <= bound, "|V - X| = {moved} > {bound}");
        }
        if delta == 0.0 {
            prop_assert!(moved <= 2e-6 * scale);
        }
    }

    /// The paraxial matrix: det n1/n2, interface points fixed, depth scaled
    /// by n1/n2 along the normal, lateral position kept; the exact V has
    /// the same lateral position and the depth error the formula says.
    #[test]
    fn paraxial_matrix_and_its_error((p, n1, n2, e, x) in case()) {
        let m = paraxial_refraction_matrix(&p, n1, n2).unwrap();
        prop_assert!(close(m.determinant(), n1 / n2, 1e-4));
        let on = p.project_point(x);
        let scale = e.length() + x.length() + p.d.abs();
        prop_assert!((m.transform_point3(on) - on).length() <= 1e-5 * scale);
        let y = m.transform_point3(x);
        let depth = -p.signed_distance(x);
        prop_assert!((-p.signed_distance(y) - depth * n1 / n2).abs() <= 1e-5 * scale);
        prop_assert!((p.project_point(y) - on).length() <= 1e-5 * scale);
        // Against the exact solver, at the angle of incidence its S gives.
        let r = refraction_virtual_vertex(&p, n1, n2, e, x).unwrap();
        let u1 = (r.point - e).as_dvec3().normalize();
        let theta1 = u1.dot(p.normal.as_dvec3()).abs().min(1.0).acos();
        let steep = theta1 < 1.2 && depth > 0.05;
        if let (true, Some(f)) = (steep, paraxial_depth_error(n1, n2, theta1 as f32)) {
            let exact = -p.signed_distance(r.virtual_vertex) as f64;
            let err = (depth * n1 / n2) as f64 / exact - 1.0;
            // V is good to tol (relative depth tol / exact); theta1 comes
            // from S, good to tol / |E - S| radians, and d f / d theta1 is
            // (1 + f) tan theta1 (1 - tan^2 theta2 / tan^2 theta1... ) <= 3 (1 + f) below 1.2 rad.
            let tol = 1e-5 * scale as f64;
            let slack = 1e-4 + tol / exact + 3.0 * tol / (r.point - e).length() as f64;
            prop_assert!((err - f as f64).abs() <= (1.0 + f.abs() as f64) * slack,
                "error {err} vs formula {f}");
        }
    }

    /// The vector Snell's law against the component form above.
    #[test]
    fn refract_direction_is_snell(i in unit(), n in unit(), n1 in index(), n2 in index()) {
        let got = refract_direction(i, n, n1, n2);
        let nd = n.as_dvec3();
        let cos = i.as_dvec3().dot(nd);
        if cos.abs() <= 1e-3 {
            // Along the surface: no refraction to compare.
            return Ok(());
        }
        let want = snell(i.as_dvec3(), nd, n1 as f64, n2 as f64);
        match (got, want) {
            (Some(g), Some(w)) => prop_assert!((g.as_dvec3() - w).length() <= 1e-4, "{g} vs {w}"),
            (None, None) => {}
            (g, w) => {
                // Only at the critical angle itself may rounding disagree.
                let sin = (1.0 - cos * cos).sqrt() * n1 as f64 / n2 as f64;
                prop_assert!((sin - 1.0).abs() < 1e-4, "{g:?} vs {w:?}");
            }
        }
    }

    /// Nothing panics, and whatever comes back is finite.
    #[test]
    fn no_panic_any_bits(nv in any_vec3(), d in any_f32(), n1 in any_f32(), n2 in any_f32(),
                         e in any_vec3(), x in any_vec3(), a in any_f32(),
                         sane in plane(), se in point(100.0), sx in point(100.0), mix in 0usize..4) {
        let raw = Plane { normal: nv, d };
        let (p, n1, n2, e, x) = match mix {
            0 => (raw, n1, n2, e, x),
            1 => (sane, 1.0, 1.333, e, sx),
            2 => (sane, 1.333, 1.0, se, x),
            _ => (sane, n1, n2, se, sx),
        };
        if let Ok(r) = refraction_virtual_vertex(&p, n1, n2, e, x) {
            prop_assert!(r.point.is_finite() && r.virtual_vertex.is_finite());
        }
        if let Ok(view) = RefractionView::new(&p, n1, n2, e) {
            let got = view.refract(x);
            prop_assert_eq!(got, refraction_virtual_vertex(&p, n1, n2, e, x));
            if let Ok(r) = got {
                prop_assert!(r.point.is_finite() && r.virtual_vertex.is_finite());
            }
        }
        if let Some(m) = paraxial_refraction_matrix(&p, n1, n2) {
            prop_assert!(m.is_finite());
        }
        if let Some(v) = paraxial_depth_error(n1, n2, a) {
            prop_assert!(v.is_finite());
        }
        if let Some(v) = critical_angle(n1, n2) {
            prop_assert!(v.is_finite());
        }
        if let Some(v) = refract_direction(e, nv, n1, n2) {
            prop_assert!(v.is_finite() && (v.length() - 1.0).abs() < 1e-4);
        }
    }
}
