//! Loading mesh objects: a Wavefront OBJ file (via `tobj`), triangulated and
//! moved to world space by the object's transform.
//!
//! ```text
//! world = translation + Rz(rz) * Ry(ry) * Rx(rx) * (scale * p)
//! normal of triangle (a, b, c) = normalize((b - a) x (c - a))   // CCW front
//! ```
//!
//! Scale factors are positive, so the transform keeps the winding and the
//! flat normal of the world-space triangle is its outward normal.

use std::io::BufReader;
use std::path::Path;

use crate::glam::{Mat3, Vec3};
use crate::scene::{Mesh, Triangle};

/// A validated model-to-world transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Transform {
    pub translation: Vec3,
    pub rotation_deg: Vec3,
    pub scale: Vec3,
}

impl Transform {
    pub(crate) fn apply(&self, p: Vec3) -> Vec3 {
        let r = self.rotation_deg;
        let rotation = Mat3::from_rotation_z(r.z.to_radians())
            * Mat3::from_rotation_y(r.y.to_radians())
            * Mat3::from_rotation_x(r.x.to_radians());
        self.translation + rotation * (self.scale * p)
    }
}

/// Loads an OBJ file; the error is a message for the `path` field.
pub(crate) fn load_obj(file: &Path, transform: &Transform) -> Result<Mesh, String> {
    let f = std::fs::File::open(file)
        .map_err(|e| format!("cannot open mesh file {}: {e}", file.display()))?;
    let mut reader = BufReader::new(f);
    // Separate position, normal and texture indices (single_index: false, the
    // default): only positions are used.
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..tobj::LoadOptions::default()
    };
    // Materials are not part of the scene format: never open .mtl files.
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| format!("cannot parse mesh file {} as OBJ: {e}", file.display()))?;

    let mut triangles = Vec::new();
    for model in &models {
        let positions = &model.mesh.positions;
        let vertex = |i: u32| -> Option<Vec3> {
            let i = i as usize;
            let p = positions.get(3 * i..3 * i + 3)?;
            Some(Vec3::new(p[0], p[1], p[2]))
        };
        for face in model.mesh.indices.chunks(3) {
            let [a, b, c] = face else {
                return Err(format!(
                    "mesh file {} has a face with fewer than 3 vertices",
                    file.display()
                ));
            };
            let (Some(a), Some(b), Some(c)) = (vertex(*a), vertex(*b), vertex(*c)) else {
                return Err(format!(
                    "mesh file {} has a face index out of range",
                    file.display()
                ));
            };
            if !(a.is_finite() && b.is_finite() && c.is_finite()) {
                return Err(format!(
                    "mesh file {} has a non-finite vertex",
                    file.display()
                ));
            }
            let [a, b, c] = [a, b, c].map(|p| transform.apply(p));
            if !(a.is_finite() && b.is_finite() && c.is_finite()) {
                return Err(format!(
                    "mesh file {}: a vertex is not finite after the transform",
                    file.display()
                ));
            }
            // Zero-area triangles have no normal and cover no pixel: drop them.
            if let Some(normal) = (b - a).cross(c - a).try_normalize() {
                triangles.push(Triangle {
                    vertices: [a, b, c],
                    normal,
                });
            }
        }
    }
    if triangles.is_empty() {
        return Err(format!(
            "mesh file {} has no triangles of non-zero area",
            file.display()
        ));
    }
    let mut bounds_min = Vec3::splat(f32::INFINITY);
    let mut bounds_max = Vec3::splat(f32::NEG_INFINITY);
    for t in &triangles {
        for v in t.vertices {
            bounds_min = bounds_min.min(v);
            bounds_max = bounds_max.max(v);
        }
    }
    Ok(Mesh {
        file: file.to_path_buf(),
        triangles,
        bounds_min,
        bounds_max,
    })
}
