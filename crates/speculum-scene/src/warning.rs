//! [`SceneWarning`]: what a valid scene probably did not mean.
//!
//! A warning never rejects a scene; the tools print it and go on. One
//! check so far:
//!
//! ```text
//! mirror k faces nothing   s(x) = dot(n_k, x) + d_k  (the mirror's plane, front where n_k points)
//!                          s(eye) <= 0, and s(p) <= 0 for every point p of every sphere
//!                          mirror, water surface and other mirror (sphere mirrors by
//!                          centre and radius, polygons by their vertices)
//! ```
//!
//! Then no ray can reach the mirror's front: a ray of the image starts at
//! the eye, or continues from a mirror (planar or spherical) or a water
//! surface, and all of them are behind the plane (or on it); a ray that
//! starts behind the plane crosses it from behind. Objects do not count:
//! nothing continues from a box, a ball or a mesh, so the wall or floor a
//! mirror is fixed to, which always reaches past its plane, does not hide
//! the mistake. The mirror shows only its back, which is black: almost
//! always a polygon listed clockwise where counter-clockwise was meant (or
//! a rectangle's normal pointing into the wall). The test is conservative:
//! any source of rays touching the front half-space, however far from the
//! mirror, silences it.

use core::fmt;

use crate::glam::Vec3;
use crate::scene::Scene;

/// A remark on a valid scene, naming the file and the field.
///
/// ```text
/// scenes/x.json: mirrors[1]: the reflecting side faces away from the camera and from everything else ...
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneWarning {
    /// The file (or other source name) the scene came from.
    pub source: String,
    /// Path of the field, e.g. `mirrors[1]`.
    pub path: String,
    /// What looks wrong and what to do about it.
    pub message: String,
}

impl fmt::Display for SceneWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.source, self.path, self.message)
    }
}

impl Scene {
    /// The scene's warnings (see the [module docs](crate::warning)), in the
    /// order of the fields they name; empty for most scenes.
    ///
    /// ```
    /// # use speculum_scene::Scene;
    /// // A wall mirror at z = -3 listed clockwise seen from the camera on +z:
    /// // it faces the wall (-z), away from the camera and the box.
    /// let scene = Scene::from_json_str(r#"{
    ///   "camera": {"eye": [0, 1, 5], "target": [0, 1, 0], "up": [0, 1, 0],
    ///              "fov_y_deg": 60, "near": 0.1, "far": 100, "width": 4, "height": 3},
    ///   "background": [0, 0, 0], "max_bounces": 1,
    ///   "objects": [{"kind": "box", "center": [0, 0.5, 0], "half_extents": [0.5, 0.5, 0.5],
    ///                "color": [1, 0, 0]}],
    ///   "mirrors": [{"vertices": [[-2, 0, -3], [-2, 2, -3], [2, 2, -3], [2, 0, -3]],
    ///                "reflectance": [1, 1, 1]}] }"#, "wall.json").unwrap();
    /// let warnings = scene.warnings();
    /// assert_eq!(warnings.len(), 1);
    /// assert!(warnings[0].to_string().starts_with("wall.json: mirrors[0]: "));
    /// ```
    pub fn warnings(&self) -> Vec<SceneWarning> {
        let mut out = Vec::new();
        for (k, mirror) in self.mirrors.iter().enumerate() {
            let Some(plane) = mirror.plane() else {
                continue;
            };
            let in_front = |p: Vec3| plane.signed_distance(p) > 0.0;
            let faces_something = in_front(self.camera.eye)
                || self
                    .sphere_mirrors
                    .iter()
                    .any(|s| plane.signed_distance(s.center) + s.radius > 0.0)
                || self
                    .water
                    .iter()
                    .any(|w| w.vertices.iter().any(|v| in_front(*v)))
                || self
                    .mirrors
                    .iter()
                    .enumerate()
                    .any(|(j, other)| j != k && other.vertices.iter().any(|v| in_front(*v)));
            if !faces_something {
                out.push(SceneWarning {
                    source: self.source.clone(),
                    path: format!("mirrors[{k}]"),
                    message: "the reflecting side faces away from the camera and from \
                              everything else in the scene, so the mirror can only show its \
                              black back; to turn it round, list its vertices in the reverse \
                              order (for a rectangle: negate its normal)"
                        .to_owned(),
                });
            }
        }
        out
    }
}
