//! Loading mesh objects from glTF 2.0 (`.gltf` with its buffers, or `.glb`):
//! every primitive of every mesh that the default scene's nodes reach, with
//! the node transforms, then the object's own transform.
//!
//! ```text
//! scene      the default scene ("scene"), else scene 0; none: an error
//! nodes      depth first from the scene's root nodes, in file order;
//!            world_gltf = M_root * ... * M_parent * M_node   (column vectors;
//!            M = matrix, or T * R * S from translation, rotation, scale)
//! vertex     world = object transform (translation + Rz Ry Rx (scale * p))
//!            applied to world_gltf * position
//! triangle   indices (or 0, 1, 2, ... without them) taken in threes,
//!            counter-clockwise in front; where det(world_gltf) < 0 the node
//!            mirrors the mesh and the winding flips (glTF 2.0, 3.7.2.1), so
//!            (a, b, c) is kept as (a, c, b): the normal
//!            normalize((b - a) x (c - a)) stays the outward one
//! colour     the base colour factor (RGB, linear) of the first primitive
//!            in that order (the default material's is [1, 1, 1])
//! ```
//!
//! Only mode TRIANGLES is read; POSITION must be float VEC3, indices
//! unsigned byte, short or int scalars; sparse accessors and accessors
//! without a buffer view are refused. Every accessor is checked against its
//! buffer view and every view against its buffer before a byte is read
//! through it, and every index against the vertex count. The triangles are
//! counted from the accessors' counts and checked against the limits before
//! any buffer is read.

use std::path::Path;

use crate::error::fmt_vec;
use crate::glam::{Mat4, Vec3};
use crate::gltf_file::GltfFile;
use crate::limits::Budget;
use crate::mesh::{MeshBuilder, MeshError, Transform, VertexError};
use crate::scene::MeshFile;

use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

/// A mesh loaded from a glTF model, and the colour the model gives it.
#[derive(Debug)]
pub(crate) struct GltfMesh {
    /// The world-space triangles.
    pub mesh: MeshFile,
    /// The base colour factor of its first primitive's material (RGB, linear).
    pub base_color: Vec3,
}

/// Loads a glTF model within the limits of `budget`, and counts it there.
pub(crate) fn load_gltf(
    file: &Path,
    transform: &Transform,
    budget: &mut Budget,
) -> Result<GltfMesh, MeshError> {
    let model = GltfFile::read(file, budget)?;
    let doc = &model.document;
    let at = |m: String| MeshError::Invalid(format!("{}: {m}", file.display()));
    let instances = instances(doc).map_err(at)?;

    // Everything the JSON alone can tell, before a buffer is read.
    let mut plans = Vec::new();
    let mut needed = vec![false; doc.buffers().len()];
    let mut triangles = 0u64;
    for (mesh, matrix) in &instances {
        for primitive in mesh.primitives() {
            let named = |m: String| at(format!("{}: {m}", primitive_name(mesh, &primitive)));
            let plan = Plan::new(&primitive).map_err(named)?;
            for accessor in std::iter::once(&plan.positions).chain(&plan.indices) {
                if let Some(view) = accessor.view() {
                    needed[view.buffer().index()] = true;
                }
            }
            triangles = triangles.saturating_add(plan.triangles as u64);
            plans.push((mesh, primitive, plan, *matrix));
        }
    }
    budget
        .check_mesh(triangles, true)
        .map_err(|e| MeshError::exceeded(file, e))?;
    let base_color = match plans.first() {
        Some((_, primitive, _, _)) => base_color(&primitive.material()).map_err(at)?,
        None => return Err(at(scene_name(doc) + " has no mesh primitives")),
    };

    let buffers = model.buffers(&needed, budget)?;
    let mut builder = MeshBuilder::new(transform);
    for (mesh, primitive, plan, matrix) in &plans {
        let named = |m: String| at(format!("{}: {m}", primitive_name(mesh, primitive)));
        plan.add_triangles(&buffers, *matrix, &mut builder)
            .map_err(named)?;
    }
    let mesh = builder.finish(file).ok_or_else(|| {
        at(format!(
            "{} has no triangles of non-zero area",
            scene_name(doc)
        ))
    })?;
    budget.add_mesh(triangles);
    Ok(GltfMesh { mesh, base_color })
}

/// The scene shown and its name in messages.
fn shown_scene(doc: &gltf::Document) -> Option<gltf::Scene<'_>> {
    doc.default_scene().or_else(|| doc.scenes().next())
}

fn scene_name(doc: &gltf::Document) -> String {
    match shown_scene(doc) {
        Some(s) => format!("scene {}", s.index()),
        None => "the model".to_owned(),
    }
}

/// Every mesh the shown scene's nodes reach, with its node's world matrix,
/// depth first in file order. A node reached twice (the nodes of a scene
/// must form trees; a cycle would never end) is an error.
fn instances(doc: &gltf::Document) -> Result<Vec<(gltf::Mesh<'_>, Mat4)>, String> {
    let Some(scene) = shown_scene(doc) else {
        return Err(
            "the model has no scenes, so no node places a mesh (glTF shows meshes \
                    through a scene's nodes)"
                .to_owned(),
        );
    };
    let mut seen = vec![false; doc.nodes().len()];
    let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
    stack.reverse();
    let mut out = Vec::new();
    while let Some((node, parent)) = stack.pop() {
        let i = node.index();
        if std::mem::replace(&mut seen[i], true) {
            return Err(format!(
                "node {i} is reached twice from scene {} (a scene's nodes must form trees)",
                scene.index()
            ));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            out.push((mesh, world));
        }
        let children: Vec<_> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|c| (c, world)));
    }
    Ok(out)
}

/// `mesh 0 ("Cube") primitive 1`, as messages name a primitive.
fn primitive_name(mesh: &gltf::Mesh, primitive: &gltf::Primitive) -> String {
    match mesh.name() {
        Some(name) => format!(
            "mesh {} ({name:?}) primitive {}",
            mesh.index(),
            primitive.index()
        ),
        None => format!("mesh {} primitive {}", mesh.index(), primitive.index()),
    }
}

/// The RGB of a material's base colour factor, which must be in `[0, 1]`.
fn base_color(material: &gltf::Material) -> Result<Vec3, String> {
    let [r, g, b, _] = material.pbr_metallic_roughness().base_color_factor();
    let rgb = [r, g, b];
    if rgb.iter().all(|c| (0.0..=1.0).contains(c)) {
        return Ok(Vec3::from_array(rgb));
    }
    let which = match (material.index(), material.name()) {
        (Some(i), Some(name)) => format!("material {i} ({name:?})"),
        (Some(i), None) => format!("material {i}"),
        (None, _) => "the default material".to_owned(),
    };
    Err(format!(
        "{which}: the base colour factor's red, green and blue must be in [0, 1], got {}",
        fmt_vec(&rgb)
    ))
}

/// A primitive checked against the JSON: what it reads, and how many triangles.
struct Plan<'a> {
    positions: gltf::Accessor<'a>,
    indices: Option<gltf::Accessor<'a>>,
    triangles: usize,
}

impl<'a> Plan<'a> {
    fn new(primitive: &gltf::Primitive<'a>) -> Result<Plan<'a>, String> {
        let mode = primitive.mode();
        if mode != Mode::Triangles {
            return Err(format!(
                "mode {}, only TRIANGLES is supported",
                mode_name(mode)
            ));
        }
        let positions = primitive
            .get(&gltf::Semantic::Positions)
            .ok_or_else(|| "has no POSITION attribute".to_owned())?;
        let (ty, dims) = (positions.data_type(), positions.dimensions());
        if (ty, dims) != (DataType::F32, Dimensions::Vec3) {
            return Err(format!(
                "POSITION (accessor {}) is {dims:?} of {ty:?}, glTF's positions are Vec3 of F32",
                positions.index()
            ));
        }
        let indices = primitive.indices();
        if let Some(ix) = &indices {
            let (ty, dims) = (ix.data_type(), ix.dimensions());
            if dims != Dimensions::Scalar
                || !matches!(ty, DataType::U8 | DataType::U16 | DataType::U32)
            {
                return Err(format!(
                    "the indices (accessor {}) are {dims:?} of {ty:?}, glTF's indices are \
                     Scalar of U8, U16 or U32",
                    ix.index()
                ));
            }
        }
        let (count, what) = match &indices {
            Some(ix) => (ix.count(), "indices"),
            None => (positions.count(), "vertices and no indices"),
        };
        if !count.is_multiple_of(3) {
            return Err(format!(
                "has {count} {what}, not a multiple of 3 (TRIANGLES takes them in threes)"
            ));
        }
        Ok(Plan {
            positions,
            indices,
            triangles: count / 3,
        })
    }

    /// Reads the primitive's triangles into `builder`, placed by `matrix`.
    fn add_triangles(
        &self,
        buffers: &[Option<Vec<u8>>],
        matrix: Mat4,
        builder: &mut MeshBuilder,
    ) -> Result<(), String> {
        let positions = Elements::new(&self.positions, "POSITION", buffers)?;
        let indices = match &self.indices {
            Some(ix) => Some(Elements::new(ix, "the indices", buffers)?),
            None => None,
        };
        let vertex_count = self.positions.count();
        let flip = matrix.determinant() < 0.0;
        let vertex = |k: usize| -> Result<Vec3, String> {
            let i = match &indices {
                Some(ix) => {
                    let i = ix.index(k);
                    if i >= vertex_count {
                        return Err(format!(
                            "index {i} (element {k} of accessor {}) is out of range: POSITION has \
                             {vertex_count} vertices",
                            ix.accessor
                        ));
                    }
                    i
                }
                None => k,
            };
            let p = positions.vec3(i);
            if !p.is_finite() {
                return Err(format!(
                    "POSITION {i} is not finite: {}",
                    fmt_vec(&p.to_array())
                ));
            }
            Ok(matrix.transform_point3(p))
        };
        for t in 0..self.triangles {
            let [a, b, c] = [vertex(3 * t)?, vertex(3 * t + 1)?, vertex(3 * t + 2)?];
            let triangle = if flip { [a, c, b] } else { [a, b, c] };
            builder.push(triangle).map_err(|e| match e {
                VertexError::NonFinite => {
                    format!("triangle {t}: a vertex is not finite after the node transforms")
                }
                VertexError::NonFiniteWorld => {
                    format!("triangle {t}: a vertex is not finite after the object's transform")
                }
            })?;
        }
        Ok(())
    }
}

fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Points => "POINTS",
        Mode::Lines => "LINES",
        Mode::LineLoop => "LINE_LOOP",
        Mode::LineStrip => "LINE_STRIP",
        Mode::Triangles => "TRIANGLES",
        Mode::TriangleStrip => "TRIANGLE_STRIP",
        Mode::TriangleFan => "TRIANGLE_FAN",
    }
}

/// The bytes of an accessor's elements, checked to lie in its buffer view
/// and the view in its buffer: element `k` starts at `k * stride`.
struct Elements<'b> {
    accessor: usize,
    bytes: &'b [u8],
    stride: usize,
    data_type: DataType,
}

impl<'b> Elements<'b> {
    fn new(
        accessor: &gltf::Accessor,
        what: &str,
        buffers: &'b [Option<Vec<u8>>],
    ) -> Result<Elements<'b>, String> {
        let i = accessor.index();
        let name = format!("{what} (accessor {i})");
        if accessor.sparse().is_some() {
            return Err(format!("{name} is sparse, which is not supported"));
        }
        let Some(view) = accessor.view() else {
            return Err(format!(
                "{name} has no bufferView (accessors without data are not supported)"
            ));
        };
        let (v, b) = (view.index(), view.buffer().index());
        // The loader read every buffer that a planned accessor's view names.
        let data = buffers.get(b).and_then(Option::as_deref).unwrap_or(&[]);
        let view_bytes = view
            .offset()
            .checked_add(view.length())
            .and_then(|end| data.get(view.offset()..end))
            .ok_or_else(|| {
                format!(
                    "{name}: buffer view {v} (bytes {} to {} of buffer {b}) does not fit in the \
                     buffer's {} bytes",
                    view.offset(),
                    view.offset().saturating_add(view.length()),
                    data.len()
                )
            })?;
        let size = accessor.size();
        let stride = view.stride().unwrap_or(size);
        if stride < size {
            return Err(format!(
                "{name}: buffer view {v} has a byteStride of {stride}, less than the {size} bytes \
                 of an element"
            ));
        }
        let count = accessor.count();
        let span = match count {
            0 => Some(0),
            n => (n - 1)
                .checked_mul(stride)
                .and_then(|x| x.checked_add(size)),
        };
        let needs = span.and_then(|x| x.checked_add(accessor.offset()));
        let bytes = needs
            .and_then(|end| view_bytes.get(accessor.offset()..end))
            .ok_or_else(|| {
                format!(
                    "{name}: its {count} elements of {size} bytes (stride {stride}, from byte {}) \
                     do not fit in buffer view {v} of {} bytes",
                    accessor.offset(),
                    view_bytes.len()
                )
            })?;
        Ok(Elements {
            accessor: i,
            bytes,
            stride,
            data_type: accessor.data_type(),
        })
    }

    /// Little-endian `f32` number `j` of element `k`.
    fn f32_at(&self, k: usize, j: usize) -> f32 {
        let at = k * self.stride + 4 * j;
        let b = &self.bytes[at..at + 4];
        f32::from_le_bytes([b[0], b[1], b[2], b[3]])
    }

    /// Element `k` (in bounds: `new` checked them all) as a float VEC3.
    fn vec3(&self, k: usize) -> Vec3 {
        Vec3::new(self.f32_at(k, 0), self.f32_at(k, 1), self.f32_at(k, 2))
    }

    /// Element `k` as an unsigned index.
    fn index(&self, k: usize) -> usize {
        let at = k * self.stride;
        let b = &self.bytes[at..];
        match self.data_type {
            DataType::U8 => b[0] as usize,
            DataType::U16 => u16::from_le_bytes([b[0], b[1]]) as usize,
            _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize,
        }
    }
}
