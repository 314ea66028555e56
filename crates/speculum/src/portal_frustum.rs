//! The frustum from an eye through a convex portal (a mirror seen from its
//! virtual eye), and culling against it.
//!
//! ```text
//! planes p_i = (n_i, d_i), inside where dot(n_i, x) + d_i >= 0 for every i
//!
//! side plane of edge (v_i, v_{i+1}):  through eye, v_i, v_{i+1}, facing the polygon's centroid
//! near plane:                          the polygon's plane, facing away from the eye
//! far plane (optional):                any plane the caller adds
//!
//! sphere (c, r):   outside      if some s_i(c) < -r
//!                  inside       if every s_i(c) >= r
//!                  intersecting otherwise (conservative: may be outside near corners)
//! box [lo, hi]:    per plane the corner farthest along n_i (the "p-vertex") and the nearest
//! ```
//!
//! For a mirror pass, the eye is the pass's virtual eye and the polygon the
//! mirror: the frustum holds the world-space points whose mirror images the
//! parent viewer sees through the mirror. Everything here is fixed-size, no
//! allocation.

use crate::glam::{Mat4, Vec3, Vec4};

use crate::{DepthRange, Plane, reflect_plane};

/// The most planes a [`PortalFrustum`] holds: a polygon's edges, its near
/// plane, a far plane and room for planes from a parent.
pub const MAX_FRUSTUM_PLANES: usize = 24;

/// Where a volume lies relative to a frustum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Containment {
    /// Entirely inside every plane.
    Inside,
    /// Neither provably inside nor provably outside.
    Intersecting,
    /// Entirely outside at least one plane.
    Outside,
}

/// A convex volume bounded by up to [`MAX_FRUSTUM_PLANES`] planes, inside on
/// each plane's front side.
///
/// # Guarantees
///
/// Every plane has a finite unit normal. The tests are conservative: what is
/// reported [`Containment::Outside`] is outside.
///
/// ```
/// use speculum::{PortalFrustum, Containment, glam::Vec3};
/// // A unit window in the plane z = 0, the eye 1 unit behind it at z = +1.
/// let window = [Vec3::new(-0.5, -0.5, 0.0), Vec3::new(0.5, -0.5, 0.0),
///               Vec3::new(0.5, 0.5, 0.0), Vec3::new(-0.5, 0.5, 0.0)];
/// let f = PortalFrustum::new(Vec3::new(0.0, 0.0, 1.0), &window).unwrap();
/// assert!(f.contains_point(Vec3::new(0.0, 0.0, -3.0)));   // straight through the window
/// assert!(!f.contains_point(Vec3::new(3.0, 0.0, -1.0)));  // beside it
/// assert!(!f.contains_point(Vec3::new(0.0, 0.0, 0.5)));   // between eye and window
/// assert_eq!(f.test_sphere(Vec3::new(0.0, 0.0, -3.0), 0.1), Containment::Inside);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PortalFrustum {
    planes: [Vec4; MAX_FRUSTUM_PLANES],
    len: usize,
}

impl PortalFrustum {
    /// The frustum from `eye` through the convex polygon `polygon`, with the
    /// polygon's plane as near plane (kept side away from the eye). Either
    /// winding works. `None` when the polygon has fewer than 3 or more than
    /// `MAX_FRUSTUM_PLANES - 2` vertices, is degenerate, or the eye lies in
    /// its plane.
    pub fn new(eye: Vec3, polygon: &[Vec3]) -> Option<PortalFrustum> {
        if polygon.len() < 3 || polygon.len() > MAX_FRUSTUM_PLANES - 2 || !eye.is_finite() {
            return None;
        }
        let mut near = Plane::from_polygon(polygon)?;
        let eye_side = near.signed_distance(eye);
        let extent = polygon
            .iter()
            .map(|v| (*v - eye).length())
            .fold(0.0f32, f32::max);
        if !(eye_side.abs() > 1e-6 * extent) {
            return None;
        }
        if eye_side > 0.0 {
            near = near.flipped();
        }
        let centroid = polygon.iter().fold(Vec3::ZERO, |a, v| a + *v) / polygon.len() as f32;
        let mut f = PortalFrustum::empty();
        for (i, a) in polygon.iter().enumerate() {
            let b = polygon[(i + 1) % polygon.len()];
            let Some(mut side) = Plane::from_points(eye, *a, b) else {
                continue; // a zero-length edge adds no constraint
            };
            if side.signed_distance(centroid) < 0.0 {
                side = side.flipped();
            }
            f.push(side.to_vec4());
        }
        f.push(near.to_vec4());
        Some(f)
    }

    /// The planes of a view-projection matrix's view volume (Gribb and
    /// Hartmann), for the given depth convention: left, right, bottom, top,
    /// near and, when `include_far`, far. An infinite far plane is dropped.
    /// `None` when the matrix is not finite or degenerate.
    ///
    /// ```text
    /// rows r1 r2 r3 r4 of M = P V:  left r4 + r1, right r4 - r1, bottom r4 + r2, top r4 - r2
    /// near: r4 + r3 (NegOneToOne), r3 (ZeroToOne), r4 - r3 (ReverseZ)
    /// far:  r4 - r3 (NegOneToOne, ZeroToOne), r3 (ReverseZ)
    /// ```
    ///
    /// ```
    /// use speculum::{PortalFrustum, DepthRange, look_at, perspective, glam::Vec3};
    /// let view = look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
    /// let proj = perspective(1.0, 1.0, 0.1, 10.0, DepthRange::ZeroToOne).unwrap();
    /// let f = PortalFrustum::from_view_projection(proj * view, DepthRange::ZeroToOne, true).unwrap();
    /// assert!(f.contains_point(Vec3::ZERO));
    /// assert!(!f.contains_point(Vec3::new(0.0, 0.0, 6.0))); // behind the camera
    /// ```
    pub fn from_view_projection(
        m: Mat4,
        depth: DepthRange,
        include_far: bool,
    ) -> Option<PortalFrustum> {
        if !m.is_finite() {
            return None;
        }
        let t = m.transpose();
        let (r1, r2, r3, r4) = (t.x_axis, t.y_axis, t.z_axis, t.w_axis);
        let (near, far) = match depth {
            DepthRange::NegOneToOne => (r4 + r3, r4 - r3),
            DepthRange::ZeroToOne => (r3, r4 - r3),
            DepthRange::ReverseZ => (r4 - r3, r3),
        };
        let mut f = PortalFrustum::empty();
        for (i, p) in [r4 + r1, r4 - r1, r4 + r2, r4 - r2, near, far]
            .into_iter()
            .enumerate()
        {
            if i == 5 && !include_far {
                break;
            }
            if let Some(plane) = Plane::from_vec4(p) {
                f.push(plane.to_vec4());
            }
        }
        (f.len >= 5).then_some(f)
    }

    pub(crate) fn empty() -> PortalFrustum {
        PortalFrustum {
            planes: [Vec4::ZERO; MAX_FRUSTUM_PLANES],
            len: 0,
        }
    }

    /// Adds a plane (inside on its front side). Returns `false`, leaving the
    /// frustum unchanged, when it is full; dropping a plane only makes the
    /// frustum larger, so culling stays conservative.
    pub fn push(&mut self, plane: Vec4) -> bool {
        match Plane::from_vec4(plane) {
            Some(p) if self.len < MAX_FRUSTUM_PLANES => {
                self.planes[self.len] = p.to_vec4();
                self.len += 1;
                true
            }
            _ => false,
        }
    }

    /// The same frustum with a far plane added (inside on its front side).
    pub fn with_far(mut self, far: &Plane) -> PortalFrustum {
        self.push(far.to_vec4());
        self
    }

    /// The planes, each `(n, d)` with inside `dot(n, x) + d >= 0`.
    pub fn planes(&self) -> &[Vec4] {
        &self.planes[..self.len]
    }

    /// The intersection with `other`: this frustum's planes followed by as
    /// many of `other`'s as fit (see [`push`](Self::push)).
    pub fn intersect(&self, other: &PortalFrustum) -> PortalFrustum {
        let mut f = *self;
        for p in other.planes() {
            if !f.push(*p) {
                break;
            }
        }
        f
    }

    /// The frustum reflected through `mirror`: it contains `R x` exactly
    /// when this one contains `x`. A child pass culls with
    /// `portal.intersect(&parent.reflected(mirror))`.
    pub fn reflected(&self, mirror: &Plane) -> PortalFrustum {
        let mut f = PortalFrustum::empty();
        for p in self.planes() {
            let plane = Plane {
                normal: p.truncate(),
                d: p.w,
            };
            f.push(reflect_plane(mirror, &plane).to_vec4());
        }
        f
    }

    /// The frustum moved by the rigid motion `motion` (a rotation and a
    /// translation, as [`portal_transform`](crate::portal_transform)
    /// makes): it contains `motion(x)` exactly when this one contains `x`.
    /// A portal pass culls with `portal.intersect(&parent.moved(X_AB))`, as
    /// a mirror pass does with [`reflected`](Self::reflected).
    ///
    /// ```text
    /// plane (n, d), motion x -> R x + t:   (R n, d - dot(R n, t))
    /// ```
    ///
    /// ```
    /// use speculum::{PortalFrustum, glam::{Mat4, Vec3}};
    /// let window = [Vec3::new(-0.5, -0.5, 0.0), Vec3::new(0.5, -0.5, 0.0),
    ///               Vec3::new(0.5, 0.5, 0.0), Vec3::new(-0.5, 0.5, 0.0)];
    /// let f = PortalFrustum::new(Vec3::new(0.0, 0.0, 1.0), &window).unwrap();
    /// let shift = Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0));
    /// assert!(f.moved(shift).contains_point(Vec3::new(10.0, 0.0, -3.0)));
    /// assert!(!f.moved(shift).contains_point(Vec3::new(0.0, 0.0, -3.0)));
    /// ```
    pub fn moved(&self, motion: Mat4) -> PortalFrustum {
        let translation = motion.w_axis.truncate();
        let mut f = PortalFrustum::empty();
        for p in self.planes() {
            let normal = motion.transform_vector3(p.truncate());
            f.push(normal.extend(p.w - normal.dot(translation)));
        }
        f
    }

    /// Whether `p` is inside (on or in front of every plane).
    pub fn contains_point(&self, p: Vec3) -> bool {
        let p = p.extend(1.0);
        self.planes().iter().all(|q| q.dot(p) >= 0.0)
    }

    /// Where the sphere lies (see the module docs). Non-finite input is
    /// never `Inside`, and `Outside` only where a plane's comparison proves
    /// it (a NaN distance proves nothing), exactly as
    /// [`cull_spheres`](Self::cull_spheres) decides.
    pub fn test_sphere(&self, center: Vec3, radius: f32) -> Containment {
        let mut inside = true;
        for q in self.planes() {
            let s = distance(*q, center.x, center.y, center.z);
            if s < -radius {
                return Containment::Outside;
            }
            inside &= s >= radius;
        }
        if inside {
            Containment::Inside
        } else {
            Containment::Intersecting
        }
    }

    /// Where the axis-aligned box `[min, max]` lies.
    pub fn test_aabb(&self, min: Vec3, max: Vec3) -> Containment {
        if !(min.is_finite() && max.is_finite()) {
            return Containment::Intersecting;
        }
        let mut inside = true;
        for q in self.planes() {
            let n = q.truncate();
            let far = Vec3::select(n.cmpge(Vec3::ZERO), max, min);
            let near = Vec3::select(n.cmpge(Vec3::ZERO), min, max);
            if n.dot(far) + q.w < 0.0 {
                return Containment::Outside;
            }
            inside &= n.dot(near) + q.w >= 0.0;
        }
        if inside {
            Containment::Inside
        } else {
            Containment::Intersecting
        }
    }

    /// Batched sphere culling, structure-of-arrays: `visible[i]` becomes
    /// whether sphere `i` (centre `(x[i], y[i], z[i])`, radius `r[i]`) is not
    /// outside. Processes the shortest of the slices' lengths and returns
    /// how many spheres are visible. Branch-free over fixed-size chunks, so
    /// the compiler vectorises it.
    ///
    /// ```
    /// use speculum::{PortalFrustum, glam::Vec3};
    /// let window = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0),
    ///               Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
    /// let f = PortalFrustum::new(Vec3::new(0.0, 0.0, 1.0), &window).unwrap();
    /// let (x, y, z, r) = ([0.0, 9.0], [0.0, 0.0], [-2.0, -2.0], [0.5, 0.5]);
    /// let mut visible = [false; 2];
    /// assert_eq!(f.cull_spheres(&x, &y, &z, &r, &mut visible), 1);
    /// assert_eq!(visible, [true, false]);
    /// ```
    pub fn cull_spheres(
        &self,
        x: &[f32],
        y: &[f32],
        z: &[f32],
        r: &[f32],
        visible: &mut [bool],
    ) -> usize {
        const LANES: usize = 16;
        let n = x
            .len()
            .min(y.len())
            .min(z.len())
            .min(r.len())
            .min(visible.len());
        let planes = self.planes();
        let mut count = 0;
        let mut start = 0;
        while start + LANES <= n {
            let (xs, ys, zs, rs) = (
                &x[start..start + LANES],
                &y[start..start + LANES],
                &z[start..start + LANES],
                &r[start..start + LANES],
            );
            let mut keep = [true; LANES];
            for q in planes {
                for k in 0..LANES {
                    let s = distance(*q, xs[k], ys[k], zs[k]);
                    // `!(s < -r)`, not `s >= -r`: a NaN keeps the sphere, as in test_sphere.
                    keep[k] &= !(s < -rs[k]);
                }
            }
            for k in 0..LANES {
                visible[start + k] = keep[k];
                count += keep[k] as usize;
            }
            start += LANES;
        }
        for i in start..n {
            let keep = planes
                .iter()
                .all(|q| !(distance(*q, x[i], y[i], z[i]) < -r[i]));
            visible[i] = keep;
            count += keep as usize;
        }
        count
    }
}

/// The signed distance of `(x, y, z)` to the plane `q`, evaluated in one
/// fixed order so that [`PortalFrustum::test_sphere`] and
/// [`PortalFrustum::cull_spheres`] round identically.
#[inline(always)]
fn distance(q: Vec4, x: f32, y: f32, z: f32) -> f32 {
    q.x * x + q.y * y + q.z * z + q.w
}
