//! From a scene to the core's types: the camera's view and projection in a
//! chosen depth convention, and the mirrors as the planner takes them.
//!
//! ```text
//! view        speculum::look_at(eye, target, up)            (right-handed, -z forward)
//! projection  speculum::perspective(fov_y, width / height, near, far, depth_range)
//!             or perspective_infinite(..) with `infinite_far`
//! camera      plan::Camera::perspective(view, fov_y, near, far or infinity, (width, height),
//!             depth_range): the same projection, the convention given once
//! mirrors     plan::Mirror::new(vertices, reflectance)       (index = position in `mirrors`)
//!             .with_magnify(magnify)
//!             (a rectangle's vertices are plan::Mirror::rectangle's corners)
//! portals     plan::Portal::new(rectangle, transmittance, to)
//!             (index = position in `portals`, `to` resolved to an index)
//! occluders   plan::Occluder::aabb(center - half, center + half) per box object,
//!             plan::Occluder::sphere(center, radius) per sphere object; meshes none
//! ```

use speculum::glam::{Mat4, UVec2};
use speculum::plan::{self, Budgets, Plan, PlanError};
use speculum::{DepthRange, look_at, perspective, perspective_infinite};

use crate::Scene;
use crate::scene::Shape;

impl Shape {
    /// The planner's occluder for this object ([`Scene::plan_occluders`]
    /// takes one per object that has one): a box is its box, a sphere its
    /// ball, a mesh none.
    ///
    /// ```
    /// use speculum_scene::{Shape, glam::Vec3};
    /// let wall = Shape::Box {
    ///     center: Vec3::new(0.0, 1.0, 0.0),
    ///     half_extents: Vec3::new(2.0, 1.0, 0.1),
    /// };
    /// assert_eq!(wall.plan_occluder().unwrap().bounds(),
    ///            (Vec3::new(-2.0, 0.0, -0.1), Vec3::new(2.0, 2.0, 0.1)));
    /// ```
    pub fn plan_occluder(&self) -> Option<plan::Occluder> {
        match self {
            // The same f32 corners as the tracer's boxes.
            Shape::Box {
                center,
                half_extents,
            } => plan::Occluder::aabb(*center - *half_extents, *center + *half_extents),
            Shape::Sphere { center, radius } => plan::Occluder::sphere(*center, *radius),
            Shape::Mesh(_) => None,
        }
    }
}

/// How to plan a scene's reflection passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// The depth convention of the projections.
    pub depth_range: DepthRange,
    /// Put the far plane at infinity.
    pub infinite_far: bool,
    /// Override the scene's `max_bounces`.
    pub max_bounces: Option<u32>,
    /// Pruning budgets.
    pub budgets: Budgets,
    /// Prune the passes hidden behind the scene's boxes and spheres
    /// ([`Scene::plan_occluders`]; `pruned.occluded` counts them). On by
    /// default: it never prunes a pass that shows a pixel, so the image is
    /// the same either way, with fewer passes to draw.
    pub occlusion: bool,
}

impl Default for PlanOptions {
    fn default() -> PlanOptions {
        PlanOptions {
            depth_range: DepthRange::ZeroToOne,
            infinite_far: false,
            max_bounces: None,
            budgets: Budgets::default(),
            occlusion: true,
        }
    }
}

impl Scene {
    /// The camera's view matrix. A validated scene always has one (its
    /// `up` is not parallel to the view direction); the identity is
    /// returned only for a hand-built scene that breaks that rule.
    pub fn view(&self) -> Mat4 {
        let c = &self.camera;
        look_at(c.eye, c.target, c.up).unwrap_or(Mat4::IDENTITY)
    }

    /// The camera's projection in `depth_range`, with the far plane at
    /// infinity when `infinite_far`.
    pub fn projection(&self, depth_range: DepthRange, infinite_far: bool) -> Mat4 {
        let c = &self.camera;
        let p = if infinite_far {
            perspective_infinite(c.fov_y(), c.aspect(), c.near, depth_range)
        } else {
            perspective(c.fov_y(), c.aspect(), c.near, c.far, depth_range)
        };
        p.unwrap_or(Mat4::IDENTITY)
    }

    /// The planner's camera, built by [`plan::Camera::perspective`] from the
    /// scene's field of view, near and far (infinite when `infinite_far`)
    /// and image size, with the depth convention given once. `None` only
    /// for a hand-built scene that breaks the format's rules.
    pub fn plan_camera(&self, depth_range: DepthRange, infinite_far: bool) -> Option<plan::Camera> {
        let c = &self.camera;
        let far = if infinite_far { f32::INFINITY } else { c.far };
        plan::Camera::perspective(
            self.view(),
            c.fov_y(),
            c.near,
            far,
            UVec2::new(c.width, c.height),
            depth_range,
        )
    }

    /// The mirrors as the planner takes them, in file order, with their
    /// magnification offsets. Validation checks the same polygon rules and
    /// the same bound on `magnify`, so this keeps every mirror.
    pub fn plan_mirrors(&self) -> Vec<plan::Mirror> {
        self.mirrors
            .iter()
            .filter_map(|m| {
                plan::Mirror::new(m.vertices.clone(), m.reflectance)
                    .and_then(|p| p.with_magnify(m.magnify))
                    .ok()
            })
            .collect()
    }

    /// The portals as the planner takes them, in file order, each leading
    /// to the index of its exit. Validation checks the same rectangle
    /// rules, so this keeps every portal.
    pub fn plan_portals(&self) -> Vec<plan::Portal> {
        self.portals
            .iter()
            .filter_map(|p| plan::Portal::new(p.rectangle, p.transmittance, p.to).ok())
            .collect()
    }

    /// The occluders of the planner, in object order: each box and each
    /// sphere among [`Scene::objects`]. A mesh is none (its bounding box is
    /// not opaque everywhere, and nothing proves the mesh closed and
    /// convex); nor are sphere mirrors and water, whose pixels show
    /// reflections of their own.
    ///
    /// ```
    /// # use speculum_scene::Scene;
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 1, 4], "target": [0, 1, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 8, "height": 6},
    ///   "background": [0, 0, 0], "max_bounces": 1,
    ///   "objects": [{"kind": "box", "center": [0, 1, 0], "half_extents": [2, 1, 0.1],
    ///                "color": [1, 1, 1]},
    ///               {"kind": "sphere", "center": [0, 1, -2], "radius": 0.5, "color": [1, 0, 0]}],
    ///   "mirrors": [] }"#, "doc.json").unwrap();
    /// let occluders = scene.plan_occluders();
    /// assert_eq!(occluders.len(), 2);
    /// assert_eq!(occluders[0].bounds().0, speculum::glam::Vec3::new(-2.0, 0.0, -0.1));
    /// ```
    pub fn plan_occluders(&self) -> Vec<plan::Occluder> {
        self.objects
            .iter()
            .filter_map(|o| o.shape.plan_occluder())
            .collect()
    }

    /// The plan of this scene's passes through its mirrors and portals
    /// (with its occluders when `options.occlusion`).
    ///
    /// # Errors
    ///
    /// The planner's [`PlanError`].
    ///
    /// ```
    /// # use speculum_scene::{PlanOptions, Scene};
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 64, "height": 48},
    ///   "background": [0, 0, 0], "max_bounces": 2,
    ///   "mirrors": [{"center": [0, 0, 0], "normal": [0, 1, 0], "up": [0, 0, -1],
    ///                "half_size": [2, 2], "reflectance": [0.8, 0.8, 0.8]}] }"#, "doc.json").unwrap();
    /// let plan = scene.plan(&PlanOptions::default()).unwrap();
    /// assert_eq!(plan.passes().len(), 2); // the camera and the floor's reflection
    /// ```
    pub fn plan(&self, options: &PlanOptions) -> Result<Plan, PlanError> {
        let camera = self
            .plan_camera(options.depth_range, options.infinite_far)
            .ok_or(PlanError::InvalidCamera)?;
        let bounces = options.max_bounces.unwrap_or(self.max_bounces) as usize;
        let occluders = if options.occlusion {
            self.plan_occluders()
        } else {
            Vec::new()
        };
        let world = plan::World {
            mirrors: &self.plan_mirrors(),
            portals: &self.plan_portals(),
            occluders: &occluders,
        };
        plan::build_world(&camera, &world, bounces, &options.budgets)
    }
}
