//! Sphere mirrors and water surfaces in a diagram, with the reflection
//! points and virtual vertices of the objects seen in each sphere mirror.
//!
//! ```text
//! sphere mirror  a circle of its radius around its projected centre, ticks on the
//!                reflecting side (outside for convex, inside for concave)
//! reflections    for each object's reference point X (box and sphere: the centre;
//!                mesh: the centre of its bounds) the core's
//!                speculum::sphere_reflection_point(center, radius, eye, X, side):
//!                the reflection point P and the virtual vertex V; drawn as the
//!                light path E -> P -> X and the eye's ray continued P -> V;
//!                points without a reflection (behind the ball, eye on the wrong
//!                side) are left out
//! water          its rectangle's outline (a segment when seen edge-on), a tick on
//!                the side its normal points to (index 1)
//! ```
//!
//! Nothing here re-derives the reflection: P and V are the core's.

use speculum::sphere_reflection_point;
use speculum_scene::glam::{Vec2, Vec3};
use speculum_scene::{Scene, Shape};

use crate::ViewAxis;
use crate::footprint::{farthest_pair, hull_of, twice_area};

/// At most this many reflections are drawn per sphere mirror (the first
/// objects in file order), so that a large scene stays readable.
pub const MAX_SPHERE_REFLECTIONS: usize = 64;

/// A sphere mirror as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereMirrorMark {
    /// Position in the scene's `sphere_mirrors`.
    pub index: usize,
    /// `S1`, `S2`, ... (1-based).
    pub label: String,
    /// The projected centre.
    pub center: Vec2,
    /// The radius, world units.
    pub radius: f32,
    /// Whether the inside reflects.
    pub concave: bool,
    /// Linear RGB reflectance.
    pub reflectance: Vec3,
    /// The reflections of the objects' reference points seen from the eye.
    pub reflections: Vec<SphereReflectionMark>,
}

/// One object's reference point reflected in a sphere mirror (world space).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereReflectionMark {
    /// Position of the object in the scene's `objects`.
    pub object: usize,
    /// The reference point X.
    pub point: Vec3,
    /// The reflection point P on the sphere.
    pub reflection_point: Vec3,
    /// The virtual vertex V.
    pub virtual_vertex: Vec3,
}

/// A water surface as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterMark {
    /// Position in the scene's `water`.
    pub index: usize,
    /// `W1`, `W2`, ... (1-based).
    pub label: String,
    /// The projected rectangle (convex hull, counter-clockwise).
    pub outline: Vec<Vec2>,
    /// When it is seen edge-on: the segment it projects to.
    pub segment: Option<[Vec2; 2]>,
    /// The projected centre.
    pub center: Vec2,
    /// The projected unit normal (towards the side with index 1).
    pub normal: Vec2,
    /// The index of refraction on the other side.
    pub ior: f32,
}

/// The reference point of an object: the centre of a box or sphere, the
/// centre of a mesh's bounds.
pub fn reference_point(shape: &Shape) -> Vec3 {
    match shape {
        Shape::Box { center, .. } | Shape::Sphere { center, .. } => *center,
        Shape::Mesh(mesh) => (mesh.bounds_min + mesh.bounds_max) * 0.5,
    }
}

pub(crate) fn sphere_mirror_marks(scene: &Scene, axis: ViewAxis) -> Vec<SphereMirrorMark> {
    let eye = scene.camera.eye;
    scene
        .sphere_mirrors
        .iter()
        .enumerate()
        .map(|(index, s)| {
            let reflections = scene
                .objects
                .iter()
                .enumerate()
                .filter_map(|(object, o)| {
                    let x = reference_point(&o.shape);
                    let r = sphere_reflection_point(s.center, s.radius, eye, x, s.side()).ok()?;
                    Some(SphereReflectionMark {
                        object,
                        point: x,
                        reflection_point: r.point,
                        virtual_vertex: r.virtual_vertex,
                    })
                })
                .take(MAX_SPHERE_REFLECTIONS)
                .collect();
            SphereMirrorMark {
                index,
                label: format!("S{}", index + 1),
                center: axis.ground(s.center),
                radius: s.radius,
                concave: s.concave,
                reflectance: s.reflectance,
                reflections,
            }
        })
        .collect()
}

pub(crate) fn water_marks(scene: &Scene, axis: ViewAxis) -> Vec<WaterMark> {
    scene
        .water
        .iter()
        .enumerate()
        .map(|(index, w)| {
            let projected: Vec<Vec2> = w.vertices.iter().map(|v| axis.ground(*v)).collect();
            let outline = hull_of(projected.clone());
            let extent = farthest_pair(&projected)
                .map(|[a, b]| a.distance(b))
                .unwrap_or(0.0);
            let edge_on = outline.len() < 3 || twice_area(&outline).abs() <= 1e-3 * extent * extent;
            WaterMark {
                index,
                label: format!("W{}", index + 1),
                segment: if edge_on {
                    farthest_pair(&projected)
                } else {
                    None
                },
                outline,
                center: axis.ground(w.center),
                normal: Vec2::new(w.normal.dot(axis.right()), w.normal.dot(axis.up())),
                ior: w.ior,
            }
        })
        .collect()
}

impl SphereMirrorMark {
    /// Points whose bounding rectangle covers the circle and the markers.
    pub fn extent_points(&self, axis: ViewAxis) -> Vec<Vec2> {
        let mut pts = vec![
            self.center - Vec2::splat(self.radius),
            self.center + Vec2::splat(self.radius),
        ];
        for r in &self.reflections {
            pts.push(axis.ground(r.virtual_vertex));
        }
        pts
    }
}
