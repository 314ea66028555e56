//! Sphere mirrors and water surfaces by per-pixel ray casting: exact where
//! the virtual-vertex method of [`crate::prepare::virtual_vertex`] cannot be, in every
//! technique, at any depth of planar reflection.
//!
//! ```text
//! drawable    a mesh covering the surface: the sphere's UV tessellation scaled out until
//!             every face lies outside the sphere (radius r / cos D, D the angular
//!             diameter of a face), the water rectangle itself; drawn two-sided with the
//!             pass's other opaque objects, in every pass (stencil, stencil-first,
//!             texture, background, clip-planes)
//! fragment    the eye ray of the pass (from its eye: the virtual eye in a reflection pass)
//!             through the fragment's world point, intersected with the exact surface:
//!             the first root in front of the eye that the pass can see (kept side of its
//!             clip planes; for the camera's own rays between near and far); none: discard
//!             depth = that point's depth (frag_depth), so the depth test is exact
//! colour      the reference tracer's loop from that hit, in f32 (shaders/raycast.wgsl):
//!             the surface's reflection or refraction, then whatever the ray meets
//!             (objects, planar mirrors with their shiny surfaces, sphere mirrors, water),
//!             counting the bounces already made in the pass (its depth) against
//!             max_bounces
//! ```
//!
//! # Why a second method
//!
//! A concave mirror shows a point up to four times (Alhazen's problem), and
//! the images meet at caustics where the map from a point to its image
//! folds: no single virtual vertex per vertex draws that, and drawing every
//! branch tears wherever a triangle straddles a fold. A sphere mirror seen
//! in a planar mirror, a planar mirror seen in a sphere mirror, and curved
//! surfaces seen in each other compose maps that the vertex shader would
//! have to invert per vertex and clip to polygons in a curved space. The
//! reflected ray of one pixel has none of these problems: it is what the
//! scene format defines. The cost is a loop over the scene per pixel of
//! the surface per bounce, each mesh walked through its bounding volume
//! hierarchy.
//!
//! # The scene buffer
//!
//! One read-only storage buffer of 16-byte slots (`vec4<u32>`), `f32`
//! values stored as their bits:
//!
//! ```text
//! slot 0      counts (objects, mirrors, sphere mirrors, water)
//! slot 1      first slot of each of those four tables
//! slot 2      (max_bounces, 0, 0, 0)
//! object      4 slots: (kind 0 box | 1 sphere | 2 mesh, first triangle slot, BVH nodes,
//!             first node slot), box (min, _) (max, _) | sphere (centre, radius) (_) |
//!             mesh bounds (min, _) (max, _), (colour, 0)
//! BVH node    2 slots: (min, triangle count), (max, first triangle | next node); see `BvhNode`
//! triangle    4 slots: (a, _) (b - a, _) (c - a, _) (stored normal, _), in the BVH's order
//! mirror      6 slots: (first vertex slot, vertex count, surface 0 none | 1 colour | 2 texture, 0),
//!             (unit normal, _), (reflectance, mix), (surface colour, _) or
//!             (first texel word, width, height, 0), uv_u, uv_v
//! vertex      1 slot: (position, _)
//! sphere      2 slots: (centre, radius), (reflectance, 1 concave | 0 convex)
//! water       3 slots: (first vertex slot, 4, 0, 0), (unit normal, ior), (transmittance, _)
//! texels      one u32 word each, r | g << 8 | b << 16, rows top to bottom
//! ```

use speculum::glam::{Vec3, Vec4};
use speculum_scene::{Scene, Shape, SurfaceBase};

use crate::draw::gpu_scene::DrawObject;
use crate::draw::mesh::{Mesh, SphereTessellation};
use crate::error::GpuError;
use crate::prepare::bounds::Bounds;

/// The rings of a ray-cast sphere mirror's covering mesh (twice as many
/// segments): faces span at most `pi / 24 + 2 pi / 48 = 0.26` rad, so the
/// mesh lies within 3.5 % of the radius outside the sphere.
const COVER_RINGS: u32 = 24;

/// One slot of the scene buffer.
type Slot = [u32; 4];

fn f(v: Vec3, w: f32) -> Slot {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits(), w.to_bits()]
}

fn f4(v: Vec4) -> Slot {
    f(v.truncate(), v.w)
}

fn count(n: usize, what: &str) -> Result<u32, GpuError> {
    u32::try_from(n).map_err(|_| GpuError::InvalidInput {
        what: what.into(),
        reason: "too large for the ray-cast scene buffer".into(),
    })
}

/// The scene buffer of `scene` (see the [module docs](self)) for rays that
/// may make `max_bounces` reflections and refractions; with `hierarchy`
/// false every mesh is one leaf (every ray tests all its triangles: the
/// comparison for [`crate::CurvedOptions::mesh_hierarchy`]).
///
/// # Errors
///
/// [`GpuError::InvalidInput`] naming the part of the scene that does not
/// fit in 32-bit offsets.
pub fn scene_buffer(
    scene: &Scene,
    max_bounces: u32,
    hierarchy: bool,
) -> Result<Vec<Slot>, GpuError> {
    let leaf = if hierarchy {
        LEAF_TRIANGLES
    } else {
        usize::MAX
    };
    const HEADER: usize = 3;
    let objects_at = HEADER;
    let mirrors_at = objects_at + 4 * scene.objects.len();
    let spheres_at = mirrors_at + 6 * scene.mirrors.len();
    let waters_at = spheres_at + 2 * scene.sphere_mirrors.len();
    let mut tail_at = waters_at + 3 * scene.water.len();
    let mut slots: Vec<Slot> = vec![[0; 4]; tail_at];
    let mut tail: Vec<Slot> = Vec::new();
    let mut texels: Vec<u32> = Vec::new();
    slots[0] = [
        count(scene.objects.len(), "objects")?,
        count(scene.mirrors.len(), "mirrors")?,
        count(scene.sphere_mirrors.len(), "sphere mirrors")?,
        count(scene.water.len(), "water")?,
    ];
    slots[1] = [
        count(objects_at, "objects")?,
        count(mirrors_at, "mirrors")?,
        count(spheres_at, "sphere mirrors")?,
        count(waters_at, "water")?,
    ];
    slots[2] = [max_bounces, 0, 0, 0];
    for (i, object) in scene.objects.iter().enumerate() {
        let what = format!("objects[{i}]");
        let at = objects_at + 4 * i;
        let (head, a, b) = match &object.shape {
            Shape::Box {
                center,
                half_extents,
            } => (
                [0, 0, 0, 0],
                f(*center - *half_extents, 0.0),
                f(*center + *half_extents, 0.0),
            ),
            Shape::Sphere { center, radius } => {
                ([1, 0, 0, 0], f(*center, *radius), f(Vec3::ZERO, 0.0))
            }
            Shape::Mesh(mesh) => {
                let mut order: Vec<usize> = (0..mesh.triangles.len()).collect();
                let nodes = bvh(&mesh.triangles, &mut order, leaf);
                let first_node = count(tail_at + tail.len(), &what)?;
                for n in &nodes {
                    tail.push(f(n.min, f32::from_bits(n.count)));
                    tail.push(f(n.max, f32::from_bits(n.link)));
                }
                let first = count(tail_at + tail.len(), &what)?;
                for &k in &order {
                    let t = &mesh.triangles[k];
                    let [a, b, c] = t.vertices;
                    tail.extend_from_slice(&[
                        f(a, 0.0),
                        f(b - a, 0.0),
                        f(c - a, 0.0),
                        f(t.normal, 0.0),
                    ]);
                }
                (
                    [2, first, count(nodes.len(), &what)?, first_node],
                    f(mesh.bounds_min, 0.0),
                    f(mesh.bounds_max, 0.0),
                )
            }
        };
        slots[at] = head;
        slots[at + 1] = a;
        slots[at + 2] = b;
        slots[at + 3] = f(object.color, 0.0);
    }
    // Vertices of mirrors and water, and the texel words after them: their
    // positions are known only once every table and vertex is placed, so
    // texture heads are patched below.
    let mut texture_heads: Vec<(usize, usize)> = Vec::new();
    for (i, mirror) in scene.mirrors.iter().enumerate() {
        let what = format!("mirrors[{i}]");
        let at = mirrors_at + 6 * i;
        let first = count(tail_at + tail.len(), &what)?;
        tail.extend(mirror.vertices.iter().map(|v| f(*v, 0.0)));
        let normal = mirror.normal.normalize_or_zero();
        let (kind, mix) = match &mirror.surface {
            None => (0, 1.0),
            Some(s) => match &s.base {
                SurfaceBase::Color(_) => (1, s.mix),
                SurfaceBase::Texture(_) => (2, s.mix),
            },
        };
        slots[at] = [first, count(mirror.vertices.len(), &what)?, kind, 0];
        slots[at + 1] = f(normal, 0.0);
        slots[at + 2] = f(mirror.reflectance, mix);
        if let Some(s) = &mirror.surface {
            match &s.base {
                SurfaceBase::Color(c) => slots[at + 3] = f(*c, 0.0),
                SurfaceBase::Texture(t) => {
                    texture_heads.push((at + 3, texels.len()));
                    slots[at + 3] = [0, t.width, t.height, 0];
                    texels.extend(
                        t.rgb.iter().map(|c| {
                            u32::from(c[0]) | u32::from(c[1]) << 8 | u32::from(c[2]) << 16
                        }),
                    );
                }
            }
            slots[at + 4] = f4(s.uv_u);
            slots[at + 5] = f4(s.uv_v);
        }
    }
    for (i, s) in scene.sphere_mirrors.iter().enumerate() {
        let at = spheres_at + 2 * i;
        slots[at] = f(s.center, s.radius);
        slots[at + 1] = f(s.reflectance, if s.concave { 1.0 } else { 0.0 });
    }
    for (i, w) in scene.water.iter().enumerate() {
        let what = format!("water[{i}]");
        let at = waters_at + 3 * i;
        let first = count(tail_at + tail.len(), &what)?;
        tail.extend(w.vertices.iter().map(|v| f(*v, 0.0)));
        slots[at] = [first, 4, 0, 0];
        slots[at + 1] = f(w.normal.normalize_or_zero(), w.ior);
        slots[at + 2] = f(w.transmittance, 0.0);
    }
    slots.append(&mut tail);
    tail_at = slots.len();
    let texel_word = 4 * tail_at;
    for (head, first) in texture_heads {
        slots[head][0] = count(texel_word + first, "mirror textures")?;
    }
    texels.resize(texels.len().div_ceil(4) * 4, 0);
    slots.extend(texels.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]));
    Ok(slots)
}

/// The most triangles in a leaf of a mesh's bounding volume hierarchy.
const LEAF_TRIANGLES: usize = 4;

/// A node of a mesh's bounding volume hierarchy, in depth-first order (a
/// node's first child follows it):
///
/// ```text
/// min, max    the box round its triangles, padded outwards by a relative 1e-5
///             of its own size (the shader widens it further by 4e-7 of the ray
///             origin's largest coordinate, where the slab test rounds): padding
///             only ever visits more nodes, so the nearest hit is the one the
///             triangles give, up to f32 rounding at their edges
/// count       leaf: its triangles, `link` the first (in the reordered list);
///             interior: 0, `link` the node after its subtree (where a ray that
///             misses the box goes on; a leaf's is always the next node)
/// ```
///
/// The shader walks it without a stack: at node `i`, a ray that meets the
/// box (within the nearest hit so far) tests a leaf's triangles and goes
/// on to `i + 1`; one that misses goes to `i + 1` from a leaf and to `link`
/// from an interior node. Every node is visited at most once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BvhNode {
    min: Vec3,
    max: Vec3,
    count: u32,
    link: u32,
}

/// The hierarchy of `triangles` (median split of the centroids along the
/// box's longest axis, leaves of at most `leaf` triangles), reordering
/// `order` (indices into `triangles`) so that each leaf's triangles are
/// consecutive.
fn bvh(triangles: &[speculum_scene::Triangle], order: &mut [usize], leaf: usize) -> Vec<BvhNode> {
    fn build(
        triangles: &[speculum_scene::Triangle],
        order: &mut [usize],
        first: usize,
        leaf: usize,
        nodes: &mut Vec<BvhNode>,
    ) {
        let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for &k in order.iter() {
            for v in triangles[k].vertices {
                min = min.min(v);
                max = max.max(v);
            }
        }
        let pad = (max - min).max_element() * 1e-5 + min.abs().max(max.abs()).max_element() * 1e-6;
        let at = nodes.len();
        nodes.push(BvhNode {
            min: min - Vec3::splat(pad),
            max: max + Vec3::splat(pad),
            count: 0,
            link: 0,
        });
        if order.len() <= leaf {
            nodes[at].count = order.len() as u32;
            nodes[at].link = first as u32;
            return;
        }
        let centroid = |k: usize| {
            let [a, b, c] = triangles[k].vertices;
            (a + b + c) / 3.0
        };
        let extent = max - min;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let half = order.len() / 2;
        order.select_nth_unstable_by(half, |&a, &b| {
            centroid(a)[axis].total_cmp(&centroid(b)[axis])
        });
        let (left, right) = order.split_at_mut(half);
        build(triangles, left, first, leaf, nodes);
        build(triangles, right, first + half, leaf, nodes);
        nodes[at].link = nodes.len() as u32;
    }
    let mut nodes = Vec::with_capacity(2 * order.len().div_ceil(leaf.clamp(1, LEAF_TRIANGLES)));
    if !order.is_empty() {
        build(triangles, order, 0, leaf.max(1), &mut nodes);
    }
    nodes
}

/// The covering meshes of `scene`'s sphere mirrors then water surfaces,
/// with their culling bounds. Each drawable's colour names its surface for
/// the shader: `(1, i, 0)` sphere mirror `i`, `(2, i, 0)` water `i`.
///
/// # Errors
///
/// [`GpuError::InvalidInput`] naming a surface whose mesh cannot be built
/// (possible only for an unvalidated scene).
pub fn surfaces(scene: &Scene) -> Result<Vec<(DrawObject, Bounds)>, GpuError> {
    let t = SphereTessellation {
        segments: 2 * COVER_RINGS,
        rings: COVER_RINGS,
    };
    // Every point of a face is a convex combination of vertices at radius
    // R, no two more than D apart in angle, so it lies at least R cos D from
    // the centre; R = r / cos D puts every face outside the sphere.
    let diameter =
        core::f32::consts::PI / t.rings as f32 + 2.0 * core::f32::consts::PI / t.segments as f32;
    let scale = 1.0 / diameter.cos();
    let mut out = Vec::with_capacity(scene.sphere_mirrors.len() + scene.water.len());
    for (i, s) in scene.sphere_mirrors.iter().enumerate() {
        let radius = s.radius * scale;
        let mesh = Mesh::uv_sphere(s.center, radius, t).map_err(|e| GpuError::InvalidInput {
            what: format!("sphere mirror {i}"),
            reason: e.to_string(),
        })?;
        out.push((
            DrawObject {
                mesh,
                color: [1.0, i as f32, 0.0],
            },
            Bounds::Sphere {
                center: s.center,
                radius,
            },
        ));
    }
    for (i, w) in scene.water.iter().enumerate() {
        let mesh = Mesh::polygon(&w.vertices, w.normal).map_err(|e| GpuError::InvalidInput {
            what: format!("water surface {i}"),
            reason: e.to_string(),
        })?;
        out.push((
            DrawObject {
                mesh,
                color: [2.0, i as f32, 0.0],
            },
            Bounds::of_points(&w.vertices),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vec3(slot: Slot) -> Vec3 {
        Vec3::new(
            f32::from_bits(slot[0]),
            f32::from_bits(slot[1]),
            f32::from_bits(slot[2]),
        )
    }

    #[test]
    fn the_scene_buffer_has_the_documented_layout() {
        // One box, one sphere mirror, one shiny textured mirror (a 2 x 1
        // texture: red, then (1, 2, 3)), one water surface; max_bounces 5.
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("t.png");
        speculum_scene::write_rgb8_png(&png, 2, 1, &[255, 0, 0, 1, 2, 3]).unwrap();
        let json = r#"{
          "camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0],
                     "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 8, "height": 8},
          "background": [0, 0, 0], "max_bounces": 5,
          "objects": [
            {"kind": "box", "center": [1, 2, 3], "half_extents": [0.5, 1, 1.5], "color": [0.25, 0.5, 0.75]},
            {"kind": "sphere_mirror", "center": [0, 1, 0], "radius": 2, "reflectance": [1, 0.5, 0.25], "concave": true},
            {"kind": "water", "center": [0, -1, 0], "normal": [0, 2, 0], "up": [0, 0, -1],
             "half_size": [1, 1], "ior": 1.5, "transmittance": [1, 1, 1]}],
          "mirrors": [{"vertices": [[-1, 0, -2], [1, 0, -2], [1, 2, -2]], "reflectance": [0.5, 0.5, 0.5],
                       "surface": {"texture": "t.png", "mix": 0.25}}] }"#;
        let scene_file = dir.path().join("s.json");
        std::fs::write(&scene_file, json).unwrap();
        let scene = Scene::load(&scene_file).unwrap();
        let slots = scene_buffer(&scene, 5, true).unwrap();
        // Tables after the 3 header slots: 1 object (4 slots) at 3, 1
        // mirror (6) at 7, 1 sphere (2) at 13, 1 water (3) at 15; then the
        // mirror's 3 vertices at 18, the water's 4 at 21, the texels at
        // slot 25 = word 100.
        assert_eq!(slots[0], [1, 1, 1, 1]);
        assert_eq!(slots[1], [3, 7, 13, 15]);
        assert_eq!(slots[2], [5, 0, 0, 0]);
        assert_eq!(slots[3], [0, 0, 0, 0]);
        assert_eq!(vec3(slots[4]), Vec3::new(0.5, 1.0, 1.5));
        assert_eq!(vec3(slots[5]), Vec3::new(1.5, 3.0, 4.5));
        assert_eq!(vec3(slots[6]), Vec3::new(0.25, 0.5, 0.75));
        assert_eq!(slots[7][..3], [18, 3, 2]);
        assert_eq!(vec3(slots[8]), Vec3::Z);
        assert_eq!(f32::from_bits(slots[9][3]), 0.25);
        assert_eq!(slots[10][..3], [100, 2, 1]);
        assert_eq!(vec3(slots[13]), Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(f32::from_bits(slots[13][3]), 2.0);
        assert_eq!(f32::from_bits(slots[14][3]), 1.0, "concave");
        assert_eq!(slots[15][..2], [21, 4]);
        assert_eq!(vec3(slots[16]), Vec3::Y, "unit normal");
        assert_eq!(f32::from_bits(slots[16][3]), 1.5);
        assert_eq!(vec3(slots[18]), Vec3::new(-1.0, 0.0, -2.0));
        assert_eq!(vec3(slots[20]), Vec3::new(1.0, 2.0, -2.0));
        // Red = 0x0000ff; (1, 2, 3) = 0x030201.
        assert_eq!(slots.len(), 26);
        assert_eq!(slots[25], [0xff, 0x03_02_01, 0, 0]);
    }

    #[test]
    fn the_bvh_partitions_the_triangles_and_links_its_subtrees() {
        // 1000 pseudo-random triangles (an LCG, fixed): each appears in
        // exactly one leaf, leaves hold consecutive runs of at most
        // LEAF_TRIANGLES, every box holds its subtree's vertices, and each
        // interior node's link is the node after its subtree.
        let mut state = 12345u64;
        let mut r = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32 * 10.0 - 5.0
        };
        let triangles: Vec<speculum_scene::Triangle> = (0..1000)
            .map(|_| {
                let a = Vec3::new(r(), r(), r());
                let b = a + Vec3::new(r(), r(), r()) * 0.1;
                let c = a + Vec3::new(r(), r(), r()) * 0.1;
                speculum_scene::Triangle {
                    vertices: [a, b, c],
                    normal: (b - a).cross(c - a).normalize_or_zero(),
                }
            })
            .collect();
        let mut order: Vec<usize> = (0..triangles.len()).collect();
        let nodes = bvh(&triangles, &mut order, LEAF_TRIANGLES);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..1000).collect::<Vec<_>>());
        // Returns the end of the subtree at `i` and the triangle run it covers.
        fn check(
            nodes: &[BvhNode],
            i: usize,
            tris: &[speculum_scene::Triangle],
            order: &[usize],
        ) -> (usize, std::ops::Range<usize>) {
            let n = nodes[i];
            let (end, run) = if n.count > 0 {
                assert!(n.count as usize <= LEAF_TRIANGLES);
                (i + 1, n.link as usize..(n.link + n.count) as usize)
            } else {
                let (mid, left) = check(nodes, i + 1, tris, order);
                let (end, right) = check(nodes, mid, tris, order);
                assert_eq!(left.end, right.start, "node {i}: runs not consecutive");
                assert_eq!(n.link as usize, end, "node {i}: link");
                (end, left.start..right.end)
            };
            for &k in &order[run.clone()] {
                for v in tris[k].vertices {
                    assert!(v.cmpge(n.min).all() && v.cmple(n.max).all(), "node {i}");
                }
            }
            (end, run)
        }
        let (end, run) = check(&nodes, 0, &triangles, &order);
        assert_eq!(end, nodes.len());
        assert_eq!(run, 0..1000);
        assert!(bvh(&[], &mut [], LEAF_TRIANGLES).is_empty());
        // Without a hierarchy: one leaf with every triangle.
        let mut order: Vec<usize> = (0..triangles.len()).collect();
        let flat = bvh(&triangles, &mut order, usize::MAX);
        assert_eq!(flat.len(), 1);
        assert_eq!((flat[0].count, flat[0].link), (1000, 0));
    }

    #[test]
    fn covering_meshes_lie_outside_their_spheres() {
        let scene = Scene::from_json_str(
            r#"{"camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0],
                "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 8, "height": 8},
              "background": [0, 0, 0], "max_bounces": 1,
              "objects": [{"kind": "sphere_mirror", "center": [1, 2, 3], "radius": 0.5,
                           "reflectance": [1, 1, 1]}]}"#,
            "cover.json",
        )
        .unwrap();
        let surfaces = surfaces(&scene).unwrap();
        assert_eq!(surfaces.len(), 1);
        let (object, _) = &surfaces[0];
        assert_eq!(object.color, [1.0, 0.0, 0.0]);
        // Sample every triangle densely: no point may lie inside the sphere,
        // and none farther than 4 % of the radius outside it.
        let c = Vec3::new(1.0, 2.0, 3.0);
        let mut nearest = f32::INFINITY;
        let mut farthest = 0.0f32;
        for t in object.mesh.triangles() {
            for i in 0..=8 {
                for j in 0..=(8 - i) {
                    let (u, v) = (i as f32 / 8.0, j as f32 / 8.0);
                    let p = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
                    let d = p.distance(c);
                    nearest = nearest.min(d);
                    farthest = farthest.max(d);
                }
            }
        }
        assert!(nearest >= 0.5, "a face dips into the sphere: {nearest}");
        assert!(farthest <= 0.5 * 1.04, "{farthest}");
    }
}
