//! Triangle meshes on the CPU side: boxes, UV spheres, mirror polygons,
//! the full-screen triangle, and their refinement (subdivision, and UV
//! spheres tessellated for their size on screen).
//!
//! ```text
//! winding     every triangle is counter-clockwise seen from outside (the side its
//!             normal points to); pipelines cull back faces with FrontFace::Ccw and
//!             flip to Cw in passes whose view has determinant < 0
//! normals     world-space, unit, outward; a sphere's vertex normal is (p - c) / r, so
//!             the normal interpolated over a facet and renormalised is exactly
//!             normalize(p - c) at the facet point p
//! indices     u32, three per triangle
//! ```

use speculum::glam::Vec3;

use crate::error::GpuError;

/// A vertex: world-space position and unit outward normal.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// World-space position.
    pub position: [f32; 3],
    /// World-space unit outward normal (unused by the mirror shader).
    pub normal: [f32; 3],
}

impl Vertex {
    const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

    /// The vertex buffer layout: location 0 position, location 1 normal.
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: core::mem::size_of::<Vertex>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &Self::ATTRIBUTES,
    };

    fn new(position: Vec3, normal: Vec3) -> Vertex {
        Vertex {
            position: position.to_array(),
            normal: normal.to_array(),
        }
    }
}

/// An indexed triangle mesh.
///
/// # Guarantees
///
/// Every index is less than the number of vertices, the index count is a
/// multiple of 3 and every coordinate is finite.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    vertices: Vec<Vertex>,
    indices: Vec<u32>,
}

impl Mesh {
    /// A mesh from vertices and indices, checked.
    ///
    /// ```
    /// use speculum_wgpu::low_level::{Mesh, Vertex};
    /// let v = |x: f32, y: f32| Vertex { position: [x, y, 0.0], normal: [0.0, 0.0, 1.0] };
    /// let tri = Mesh::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0)], vec![0, 1, 2]).unwrap();
    /// assert_eq!(tri.triangle_count(), 1);
    /// assert!(Mesh::new(vec![v(0.0, 0.0)], vec![0, 1, 2]).is_err());
    /// ```
    pub fn new(vertices: Vec<Vertex>, indices: Vec<u32>) -> Result<Mesh, GpuError> {
        if !indices.len().is_multiple_of(3) {
            return Err(GpuError::InvalidInput {
                what: "mesh.indices".into(),
                reason: format!("{} indices is not a multiple of 3", indices.len()),
            });
        }
        if let Some((i, &index)) = indices
            .iter()
            .enumerate()
            .find(|&(_, &index)| index as usize >= vertices.len())
        {
            return Err(GpuError::InvalidInput {
                what: format!("mesh.indices[{i}]"),
                reason: format!("index {index} but only {} vertices", vertices.len()),
            });
        }
        if let Some(i) = vertices
            .iter()
            .position(|v| !v.position.iter().chain(&v.normal).all(|c| c.is_finite()))
        {
            return Err(GpuError::InvalidInput {
                what: format!("mesh.vertices[{i}]"),
                reason: "non-finite coordinate".into(),
            });
        }
        u32::try_from(vertices.len()).map_err(|_| GpuError::InvalidInput {
            what: "mesh.vertices".into(),
            reason: "more than u32::MAX vertices".into(),
        })?;
        Ok(Mesh { vertices, indices })
    }

    /// An axis-aligned box: 24 vertices (4 per face, with the face normal) and
    /// 12 triangles. Non-finite input gives a mesh that [`Mesh::new`] would
    /// reject; use [`Mesh::cuboid_checked`] for untrusted input.
    ///
    /// ```
    /// use speculum_wgpu::low_level::Mesh;
    /// use speculum::glam::Vec3;
    /// let b = Mesh::cuboid(Vec3::ZERO, Vec3::ONE);
    /// assert_eq!((b.vertices().len(), b.triangle_count()), (24, 12));
    /// ```
    pub fn cuboid(center: Vec3, half_extents: Vec3) -> Mesh {
        // (normal, u, v) with u x v = normal, so (-u-v, u-v, u+v, -u+v) runs
        // counter-clockwise seen from outside.
        let faces = [
            (Vec3::X, Vec3::Y, Vec3::Z),
            (Vec3::NEG_X, Vec3::Z, Vec3::Y),
            (Vec3::Y, Vec3::Z, Vec3::X),
            (Vec3::NEG_Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (Vec3::NEG_Z, Vec3::Y, Vec3::X),
        ];
        let mut vertices = Vec::with_capacity(24);
        let mut indices = Vec::with_capacity(36);
        for (n, u, v) in faces {
            let (n_off, u_off, v_off) = (n * half_extents, u * half_extents, v * half_extents);
            let base = vertices.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                vertices.push(Vertex::new(center + n_off + u_off * su + v_off * sv, n));
            }
            indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        Mesh { vertices, indices }
    }

    /// [`Mesh::cuboid`] for untrusted input: finite centre, positive finite
    /// half extents.
    pub fn cuboid_checked(center: Vec3, half_extents: Vec3) -> Result<Mesh, GpuError> {
        check_finite("center", center)?;
        if !(half_extents.is_finite() && half_extents.min_element() > 0.0) {
            return Err(GpuError::InvalidInput {
                what: "half_extents".into(),
                reason: format!("must be positive and finite, got {half_extents}"),
            });
        }
        Ok(Mesh::cuboid(center, half_extents))
    }

    /// A UV sphere with its vertices on the sphere (an inscribed polyhedron),
    /// poles on the y axis. See [`SphereTessellation`] for how far its
    /// silhouette is from the exact sphere's.
    pub fn uv_sphere(
        center: Vec3,
        radius: f32,
        tessellation: SphereTessellation,
    ) -> Result<Mesh, GpuError> {
        check_finite("center", center)?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(GpuError::InvalidInput {
                what: "radius".into(),
                reason: format!("must be positive and finite, got {radius}"),
            });
        }
        let t = tessellation.checked()?;
        let (rings, segments) = (t.rings, t.segments);
        let columns = segments + 1;
        let mut vertices = Vec::with_capacity(((rings + 1) * columns) as usize);
        for i in 0..=rings {
            for j in 0..=segments {
                let n = unit_sphere_point(i, j, t);
                vertices.push(Vertex::new(center + n * radius, n));
            }
        }
        let mut indices = Vec::with_capacity((rings * segments * 6) as usize);
        for i in 0..rings {
            for j in 0..segments {
                let a = i * columns + j; // (i, j)
                let b = a + 1; // (i, j + 1): east
                let c = a + columns + 1; // (i + 1, j + 1)
                let d = a + columns; // (i + 1, j): south
                // east x south is outward (see unit_sphere_point); the pole
                // rows would give zero-area triangles, which are left out.
                if i != 0 {
                    indices.extend_from_slice(&[a, b, c]);
                }
                if i != rings - 1 {
                    indices.extend_from_slice(&[a, c, d]);
                }
            }
        }
        Ok(Mesh { vertices, indices })
    }

    /// A convex polygon as a triangle fan from its first vertex, keeping the
    /// vertex order (counter-clockwise seen from the front stays
    /// counter-clockwise): the core's [`speculum::polygon_fan`]. `normal` is stored in every vertex; the caller
    /// passes the polygon's plane normal from the core (`Plane::from_polygon`).
    pub fn polygon(vertices: &[Vec3], normal: Vec3) -> Result<Mesh, GpuError> {
        if vertices.len() < 3 {
            return Err(GpuError::InvalidInput {
                what: "polygon".into(),
                reason: format!("needs at least 3 vertices, got {}", vertices.len()),
            });
        }
        for (i, &v) in vertices.iter().enumerate() {
            check_finite(&format!("polygon[{i}]"), v)?;
        }
        check_finite("polygon normal", normal)?;
        let verts = vertices.iter().map(|&p| Vertex::new(p, normal)).collect();
        let indices = speculum::polygon_fan(vertices.len()).flatten().collect();
        Ok(Mesh {
            vertices: verts,
            indices,
        })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Vertex] {
        &self.vertices
    }

    /// The indices, three per triangle.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The triangles' corner positions.
    pub fn triangles(&self) -> impl Iterator<Item = [Vec3; 3]> + '_ {
        self.indices.chunks_exact(3).map(|t| {
            [t[0], t[1], t[2]].map(|i| Vec3::from_array(self.vertices[i as usize].position))
        })
    }
}

/// Point (ring `i`, segment `j`) of the unit UV sphere:
///
/// ```text
/// theta = pi i / rings  (0 at the +y pole),  phi = 2 pi j / segments
/// p = (sin theta cos phi, cos theta, sin theta sin phi)
/// d/dphi (east) x d/dtheta (south) = sin theta * p: outward
/// ```
fn unit_sphere_point(i: u32, j: u32, t: SphereTessellation) -> Vec3 {
    let [x, y, z] = unit_sphere_point_f64(i, j, t);
    Vec3::new(x as f32, y as f32, z as f32)
}

fn unit_sphere_point_f64(i: u32, j: u32, t: SphereTessellation) -> [f64; 3] {
    let theta = core::f64::consts::PI * f64::from(i) / f64::from(t.rings);
    let phi = core::f64::consts::TAU * f64::from(j) / f64::from(t.segments);
    // Exact poles and seam, so the pole rows collapse to one point.
    let (st, ct) = if i == 0 {
        (0.0, 1.0)
    } else if i == t.rings {
        (0.0, -1.0)
    } else {
        theta.sin_cos()
    };
    let (sp, cp) = if j == t.segments {
        (0.0, 1.0)
    } else {
        phi.sin_cos()
    };
    [st * cp, ct, st * sp]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn check_finite(what: &str, v: Vec3) -> Result<(), GpuError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(GpuError::InvalidInput {
            what: what.to_owned(),
            reason: format!("non-finite coordinate in {v}"),
        })
    }
}

/// How finely a UV sphere is cut.
///
/// The mesh is inscribed: its silhouette lies inside the exact sphere's and
/// outside that of the sphere of radius `r (1 - e)`, where
/// `e = `[`SphereTessellation::max_relative_inward_error`] is the largest
/// gap between a facet plane and the sphere, relative to `r`. On screen the
/// silhouette is therefore at most about `e * R` pixels inside the exact one,
/// for a sphere whose image has radius `R` pixels. For the default 96 x 48,
/// `e` is about 1.07e-3 (derivation in
/// [`SphereTessellation::max_relative_inward_error`]), under 0.25 px up to
/// `R` = 230 px; [`SphereTessellation::for_screen_radius`] picks a finer one
/// for bigger spheres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SphereTessellation {
    /// Cuts around the y axis (longitude), at least 3.
    pub segments: u32,
    /// Cuts from pole to pole (latitude), at least 2.
    pub rings: u32,
}

impl Default for SphereTessellation {
    fn default() -> Self {
        SphereTessellation {
            segments: 96,
            rings: 48,
        }
    }
}

impl SphereTessellation {
    /// The most rings [`SphereTessellation::for_screen_radius`] returns.
    pub const MAX_RINGS: u32 = 1024;

    fn checked(self) -> Result<SphereTessellation, GpuError> {
        if self.segments < 3
            || self.rings < 2
            || self.rings > 4 * Self::MAX_RINGS
            || self.segments > 8 * Self::MAX_RINGS
        {
            return Err(GpuError::InvalidInput {
                what: "sphere tessellation".into(),
                reason: format!(
                    "needs 3..={} segments and 2..={} rings, got {} x {}",
                    8 * Self::MAX_RINGS,
                    4 * Self::MAX_RINGS,
                    self.segments,
                    self.rings
                ),
            });
        }
        Ok(self)
    }

    /// The largest distance between the unit sphere and the mesh's facets
    /// (`1 -` the smallest distance from the centre to a facet plane),
    /// computed over the actual triangles.
    ///
    /// ```text
    /// a triangle inscribed in a sphere of radius r, with circumradius rho, has its
    /// plane at sqrt(r^2 - rho^2) from the centre: error = r - sqrt(r^2 - rho^2)
    /// ~ rho^2 / 2r. For the quad at the equator split on its diagonal, with angular
    /// sides 2 pi / segments and pi / rings and segments = 2 rings, rho ~ half the
    /// diagonal = r pi / (sqrt 2 rings), so e ~ pi^2 / (4 rings^2): 1.07e-3 for 48.
    /// ```
    pub fn max_relative_inward_error(&self) -> f64 {
        let Ok(t) = self.checked() else {
            return 1.0;
        };
        let p = |i: u32, j: u32| unit_sphere_point_f64(i, j, t);
        // By symmetry about the y axis, one column of triangles suffices.
        let mut worst = 0.0f64;
        for i in 0..t.rings {
            let (a, b, c, d) = (p(i, 0), p(i, 1), p(i + 1, 1), p(i + 1, 0));
            for [p0, p1, p2] in [[a, b, c], [a, c, d]] {
                let n = cross(sub(p1, p0), sub(p2, p0));
                let len = dot(n, n).sqrt();
                if len < 1e-12 {
                    continue; // the zero-area pole triangles, not in the mesh
                }
                worst = worst.max(1.0 - (dot(n, p0) / len).abs());
            }
        }
        worst
    }

    /// The coarsest tessellation (with `segments = 2 rings`, at least 8 rings)
    /// whose silhouette is within `max_error_px` of the exact sphere's for a
    /// sphere whose image has radius `radius_px` pixels, up to
    /// [`SphereTessellation::MAX_RINGS`].
    ///
    /// ```
    /// use speculum_wgpu::low_level::SphereTessellation;
    /// let t = SphereTessellation::for_screen_radius(100.0, 0.25);
    /// assert!(t.max_relative_inward_error() * 100.0 <= 0.25);
    /// ```
    pub fn for_screen_radius(radius_px: f32, max_error_px: f32) -> SphereTessellation {
        let radius = f64::from(radius_px).max(1.0);
        let tolerance = f64::from(max_error_px).max(1e-3);
        // Start from the estimate e ~ pi^2 / (4 n^2) and correct upwards.
        let estimate = (core::f64::consts::PI * (radius / (4.0 * tolerance)).sqrt()).ceil();
        let mut rings = (estimate as u32).clamp(8, Self::MAX_RINGS);
        let at = |rings: u32| SphereTessellation {
            segments: 2 * rings,
            rings,
        };
        while rings > 8 && at(rings - 1).max_relative_inward_error() * radius <= tolerance {
            rings -= 1;
        }
        while rings < Self::MAX_RINGS && at(rings).max_relative_inward_error() * radius > tolerance
        {
            rings += 1;
        }
        at(rings)
    }
}

/// [`SphereTessellation::nearest_distance`] for a tessellation whose
/// [`SphereTessellation::max_relative_inward_error`] is `error` (computed
/// once, so that the distance can follow the frame's focal length).
pub fn nearest_distance_for_error(error: f64, radius: f32, focal_px: f32) -> f32 {
    if error <= 0.0 {
        return 1.05 * radius;
    }
    let r_max = f64::from(SPHERE_TOLERANCE_PX) / error;
    let d = f64::from(radius) * (1.0 + (f64::from(focal_px) / r_max).powi(2)).sqrt();
    // Rounded up a little: at the returned distance the f32 arithmetic of
    // for_sphere must still be within the tolerance.
    ((d * (1.0 + 1e-5)) as f32).max(1.05 * radius)
}

/// The most grid cells along a triangle's side when refining it.
pub const MAX_SUBDIVISIONS: u32 = 128;

/// The most rings a scene sphere is tessellated with (512 segments x 256
/// rings, about 130 000 vertices). Its relative error is about
/// `pi^2 / (4 * 256^2) = 3.8e-5` (see [`SphereTessellation`]), so the
/// silhouette stays within 0.25 px up to a radius of about 6 600 px.
pub const MAX_SPHERE_RINGS: u32 = 256;

/// The silhouette tolerance of scene spheres, in pixels.
pub const SPHERE_TOLERANCE_PX: f32 = 0.25;

impl SphereTessellation {
    /// The tessellation of a sphere of `radius` seen from `distance` (from
    /// its centre; at least `1.05 * radius` is assumed) on an image whose
    /// focal length is `focal_px` pixels: its silhouette within
    /// [`SPHERE_TOLERANCE_PX`], at most [`MAX_SPHERE_RINGS`] rings.
    ///
    /// ```text
    /// angular radius asin(r / D); on screen tan(asin(r / D)) * focal = focal * r / sqrt(D^2 - r^2)
    /// ```
    ///
    /// ```
    /// use speculum_wgpu::low_level::SphereTessellation;
    /// // focal 50 px, r = 1 at D = 5: 50 / sqrt(24) = 10.2 px.
    /// assert_eq!(SphereTessellation::for_sphere(1.0, 5.0, 50.0),
    ///            SphereTessellation::for_screen_radius(50.0 / 24f32.sqrt(), 0.25));
    /// ```
    pub fn for_sphere(radius: f32, distance: f32, focal_px: f32) -> SphereTessellation {
        let distance = distance.max(1.05 * radius);
        let radius_px = focal_px * radius / (distance * distance - radius * radius).sqrt();
        let t = SphereTessellation::for_screen_radius(radius_px, SPHERE_TOLERANCE_PX);
        if t.rings > MAX_SPHERE_RINGS {
            SphereTessellation {
                segments: 2 * MAX_SPHERE_RINGS,
                rings: MAX_SPHERE_RINGS,
            }
        } else {
            t
        }
    }

    /// The nearest eye distance (from the centre) at which this
    /// tessellation of a sphere of `radius` meets [`SPHERE_TOLERANCE_PX`]
    /// on an image of focal length `focal_px`: from there on,
    /// [`SphereTessellation::for_sphere`] asks for no more rings. The
    /// inverse of `for_sphere` for a level of detail.
    ///
    /// ```text
    /// e(rings) R <= tolerance  <=>  R <= R_max = tolerance / e
    /// R = focal r / sqrt(D^2 - r^2) <= R_max  <=>  D >= r sqrt(1 + (focal / R_max)^2)
    /// ```
    ///
    /// ```
    /// use speculum_wgpu::low_level::SphereTessellation;
    /// let coarse = SphereTessellation { segments: 16, rings: 8 };
    /// let d = coarse.nearest_distance(1.0, 500.0);
    /// assert!(SphereTessellation::for_sphere(1.0, d, 500.0).rings <= 8);
    /// assert!(SphereTessellation::for_sphere(1.0, 0.9 * d, 500.0).rings > 8);
    /// ```
    pub fn nearest_distance(&self, radius: f32, focal_px: f32) -> f32 {
        nearest_distance_for_error(self.max_relative_inward_error(), radius, focal_px)
    }
}

/// The grid size [`subdivide`] splits triangle `p` into:
/// `ceil(longest edge / max_edge)` clamped to `1..=MAX_SUBDIVISIONS`.
fn subdivision_count(p: [Vec3; 3], max_edge: f32) -> u32 {
    let longest = (p[1] - p[0])
        .length()
        .max((p[2] - p[1]).length())
        .max((p[0] - p[2]).length());
    let cells = (longest / max_edge).ceil();
    if cells.is_finite() {
        (cells as u32).clamp(1, MAX_SUBDIVISIONS)
    } else {
        1
    }
}

/// The grid size of each triangle of `mesh` in [`subdivide`]`(mesh,
/// max_edge)`: equal counts give equal subdivided meshes.
///
/// ```
/// use speculum_wgpu::low_level::{Mesh, subdivide, subdivision_counts};
/// use speculum::glam::Vec3;
/// let cube = Mesh::cuboid(Vec3::ZERO, Vec3::ONE); // diagonals 2.83
/// assert_eq!(subdivision_counts(&cube, 1.0), vec![3; 12]);
/// ```
pub fn subdivision_counts(mesh: &Mesh, max_edge: f32) -> Vec<u32> {
    mesh.triangles()
        .map(|p| subdivision_count(p, max_edge))
        .collect()
}

/// `mesh` with every triangle split into a `k x k` barycentric grid,
/// `k = ceil(longest edge / max_edge)` clamped to `1..=MAX_SUBDIVISIONS`;
/// normals interpolated and renormalised; windings kept.
///
/// ```
/// use speculum_wgpu::low_level::{Mesh, subdivide};
/// use speculum::glam::{Mat4, Vec3};
/// let cube = Mesh::cuboid(Vec3::ZERO, Vec3::ONE); // faces 2 x 2, diagonals 2.83
/// let fine = subdivide(&cube, 1.0);               // k = 3: 9 triangles each
/// assert_eq!(fine.triangle_count(), 12 * 9);
/// ```
pub fn subdivide(mesh: &Mesh, max_edge: f32) -> Mesh {
    let vertices = mesh.vertices();
    let mut out_vertices: Vec<Vertex> = Vec::new();
    let mut out_indices: Vec<u32> = Vec::new();
    for tri in mesh.indices().chunks_exact(3) {
        let v = [0, 1, 2].map(|i| vertices[tri[i] as usize]);
        let p = v.map(|x| Vec3::from_array(x.position));
        let n = v.map(|x| Vec3::from_array(x.normal));
        let k = subdivision_count(p, max_edge);
        let base = out_vertices.len() as u32;
        // Grid point (i, j): a + (b - a) i / k + (c - a) j / k, i + j <= k,
        // stored row by row (i), j inside.
        let row_start = |i: u32| i * (k + 1) - i * (i.saturating_sub(1)) / 2;
        let at = |i: u32, j: u32| base + row_start(i) + j;
        for i in 0..=k {
            for j in 0..=(k - i) {
                let (wb, wc) = (i as f32 / k as f32, j as f32 / k as f32);
                let wa = 1.0 - wb - wc;
                let position = p[0] * wa + p[1] * wb + p[2] * wc;
                let normal = (n[0] * wa + n[1] * wb + n[2] * wc).try_normalize();
                out_vertices.push(Vertex {
                    position: position.to_array(),
                    normal: normal.unwrap_or(n[0]).to_array(),
                });
            }
        }
        for i in 0..k {
            for j in 0..(k - i) {
                out_indices.extend_from_slice(&[at(i, j), at(i + 1, j), at(i, j + 1)]);
                if i + j + 1 < k {
                    out_indices.extend_from_slice(&[at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
    }
    // Same finite positions and in-range indices as the input: valid.
    Mesh::new(out_vertices, out_indices).unwrap_or_default()
}

/// The full-screen triangle in clip space (w = 1): it covers
/// `[-1, 1] x [-1, 1]` and is counter-clockwise. The depth-reset shader builds
/// the same three points from the vertex index.
pub const FULLSCREEN_TRIANGLE: [[f32; 2]; 3] = [[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]];

#[cfg(test)]
mod tests {
    use super::*;

    fn face_normal(t: [Vec3; 3]) -> Vec3 {
        (t[1] - t[0]).cross(t[2] - t[0])
    }

    #[test]
    fn cuboid_triangles_run_counter_clockwise_seen_from_outside() {
        let center = Vec3::new(1.0, -2.0, 0.5);
        let b = Mesh::cuboid(center, Vec3::new(0.5, 1.0, 2.0));
        assert_eq!(b.triangle_count(), 12);
        for (k, t) in b.triangles().enumerate() {
            let n = face_normal(t);
            let centroid = (t[0] + t[1] + t[2]) / 3.0;
            assert!(n.dot(centroid - center) > 0.0, "triangle {k} faces inwards");
            // The stored normal is the unit face normal.
            let stored = Vec3::from_array(b.vertices()[b.indices()[3 * k] as usize].normal);
            assert!((stored - n.normalize()).length() < 1e-6, "triangle {k}");
        }
        // Corners are exactly centre +- half extents.
        for v in b.vertices() {
            let d = (Vec3::from_array(v.position) - center).abs();
            assert_eq!(d, Vec3::new(0.5, 1.0, 2.0));
        }
    }

    #[test]
    fn sphere_triangles_face_outwards_and_vertices_lie_on_the_sphere() {
        let center = Vec3::new(0.0, 1.0, -3.0);
        let t = SphereTessellation {
            segments: 12,
            rings: 6,
        };
        let s = Mesh::uv_sphere(center, 2.0, t).unwrap();
        // 12 x 6 quads minus one triangle per quad in the two pole rows.
        assert_eq!(s.triangle_count(), 12 * 6 * 2 - 2 * 12);
        for (k, tri) in s.triangles().enumerate() {
            let n = face_normal(tri);
            assert!(n.length() > 1e-4, "triangle {k} is degenerate");
            let centroid = (tri[0] + tri[1] + tri[2]) / 3.0;
            assert!(n.dot(centroid - center) > 0.0, "triangle {k} faces inwards");
        }
        for v in s.vertices() {
            let p = Vec3::from_array(v.position);
            assert!(((p - center).length() - 2.0).abs() < 1e-5);
            assert!((Vec3::from_array(v.normal) - (p - center) / 2.0).length() < 1e-5);
        }
    }

    #[test]
    fn sphere_error_matches_the_small_angle_estimate() {
        // e ~ pi^2 / (4 rings^2) for segments = 2 rings (see the doc
        // derivation); the exact value is within 5% of it for 48 rings.
        let e = SphereTessellation::default().max_relative_inward_error();
        let estimate = core::f64::consts::PI.powi(2) / (4.0 * 48.0 * 48.0);
        assert!((e / estimate - 1.0).abs() < 0.05, "{e} vs {estimate}");
        assert!(e * 230.0 < 0.25);
    }

    #[test]
    fn for_screen_radius_is_the_coarsest_that_meets_the_tolerance() {
        for (radius, tol) in [(10.0, 0.25), (100.0, 0.25), (400.0, 0.1), (1000.0, 0.25)] {
            let t = SphereTessellation::for_screen_radius(radius, tol);
            let e = t.max_relative_inward_error() * f64::from(radius);
            assert!(e <= f64::from(tol), "{radius}: {t:?} gives {e}");
            if t.rings > 8 {
                let coarser = SphereTessellation {
                    segments: 2 * (t.rings - 1),
                    rings: t.rings - 1,
                };
                assert!(coarser.max_relative_inward_error() * f64::from(radius) > f64::from(tol));
            }
        }
    }

    #[test]
    fn polygon_fan_keeps_the_winding_and_rejects_bad_input() {
        let square = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let m = Mesh::polygon(&square, Vec3::Z).unwrap();
        assert_eq!(m.indices(), &[0, 1, 2, 0, 2, 3]);
        for t in m.triangles() {
            assert!(face_normal(t).dot(Vec3::Z) > 0.0);
        }
        assert!(Mesh::polygon(&square[..2], Vec3::Z).is_err());
        assert!(Mesh::polygon(&[Vec3::ZERO, Vec3::X, Vec3::NAN], Vec3::Z).is_err());
        assert!(Mesh::uv_sphere(Vec3::ZERO, -1.0, SphereTessellation::default()).is_err());
        assert!(Mesh::cuboid_checked(Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0)).is_err());
    }

    #[test]
    fn fullscreen_triangle_covers_clip_space_counter_clockwise() {
        let [a, b, c] = FULLSCREEN_TRIANGLE.map(speculum::glam::Vec2::from_array);
        assert!((b - a).perp_dot(c - a) > 0.0);
        // Every corner of clip space is inside or on the triangle: all three
        // edge functions are >= 0 for a counter-clockwise triangle.
        let edge = |p: speculum::glam::Vec2, q: speculum::glam::Vec2, x: speculum::glam::Vec2| {
            (q - p).perp_dot(x - p)
        };
        for corner in [[-1.0f32, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]] {
            let x = speculum::glam::Vec2::from_array(corner);
            assert!(edge(a, b, x) >= 0.0 && edge(b, c, x) >= 0.0 && edge(c, a, x) >= 0.0);
        }
    }

    fn vector_area(t: [Vec3; 3]) -> Vec3 {
        0.5 * (t[1] - t[0]).cross(t[2] - t[0])
    }

    #[test]
    fn subdivision_keeps_area_winding_and_bounds_the_edges() {
        // A box 4 x 1 x 0.5: its faces' triangles have edges up to
        // sqrt(4^2 + 1^2) = 4.12; max_edge 0.3 gives k = ceil(4.12 / 0.3) = 14
        // on those. Every small triangle must face the way its parent does,
        // the vector areas must add up to the parent's, and no edge may be
        // longer than max_edge.
        let coarse = Mesh::cuboid(Vec3::new(1.0, 2.0, 3.0), Vec3::new(2.0, 0.5, 0.25));
        let max_edge = 0.3;
        let fine = subdivide(&coarse, max_edge);
        let total = |m: &Mesh| {
            m.triangles()
                .map(vector_area)
                .fold(Vec3::ZERO, |a, b| a + b)
        };
        let abs_total = |m: &Mesh| m.triangles().map(|t| vector_area(t).length()).sum::<f32>();
        assert!(
            total(&fine).length() < 1e-3,
            "closed surface: {}",
            total(&fine)
        );
        assert!((abs_total(&fine) - abs_total(&coarse)).abs() < 1e-3 * abs_total(&coarse));
        // Per parent face: group by the stored normal.
        for n in [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ] {
            let area: f32 = fine
                .indices()
                .chunks_exact(3)
                .filter(|t| Vec3::from_array(fine.vertices()[t[0] as usize].normal) == n)
                .map(|t| {
                    let p = [0, 1, 2]
                        .map(|i| Vec3::from_array(fine.vertices()[t[i] as usize].position));
                    let a = vector_area(p);
                    assert!(a.dot(n) > 0.0, "a sub-triangle of face {n} faces away");
                    a.dot(n)
                })
                .sum();
            let want = match (n.x != 0.0, n.y != 0.0) {
                (true, _) => 1.0 * 0.5,
                (_, true) => 4.0 * 0.5,
                _ => 4.0 * 1.0,
            };
            assert!((area - want).abs() < 1e-4, "face {n}: {area} vs {want}");
        }
        for t in fine.triangles() {
            for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                assert!(t[a].distance(t[b]) <= max_edge * 1.0001);
            }
        }
        // With edges shorter than max_edge: the same triangles, same order
        // and winding.
        let same: Vec<_> = subdivide(&coarse, 1000.0).triangles().collect();
        assert_eq!(same, coarse.triangles().collect::<Vec<_>>());
    }
}
