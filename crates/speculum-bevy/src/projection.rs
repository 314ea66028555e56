//! Camera projections made by the core: a reflection pass's oblique one,
//! and a scene file's camera (finite far plane, reversed Z).

use bevy::camera::primitives::Frustum;
use bevy::camera::{CameraProjection, SubCameraView};
use bevy::math::Vec3A;
use bevy::math::primitives::HalfSpace;
use bevy::math::primitives::ViewFrustum;
use bevy::prelude::*;

/// A reflection pass's projection: the planner's oblique projection
/// (near plane on the mirror, infinite far, reversed Z), cropped to the
/// pass's scissor rectangle ([`speculum::crop_to_rect`]) for a camera whose
/// viewport is that rectangle. Bevy's frustum culling gets the crop's four
/// sides and the mirror's plane as the near plane; the portal frustum's
/// exact test comes after (see the crate docs).
#[derive(Clone, Debug)]
pub struct PassProjection {
    /// View to clip space.
    pub clip_from_view: Mat4,
    /// The plane the pass clips at (world space, kept side positive).
    pub clip_plane: Vec4,
    /// The main camera's projection, for what Bevy asks of the frustum's
    /// corners (directional lights' shadow cascades).
    pub main: PerspectiveProjection,
}

impl CameraProjection for PassProjection {
    fn get_clip_from_view(&self) -> Mat4 {
        self.clip_from_view
    }

    fn get_clip_from_view_for_sub(&self, _sub_view: &SubCameraView) -> Mat4 {
        // Passes never have sub views: the crop is the pass's own.
        self.clip_from_view
    }

    fn update(&mut self, _width: f32, _height: f32) {
        // The matrix is the planner's, for the main camera's viewport.
    }

    fn far(&self) -> f32 {
        f32::INFINITY
    }

    fn get_frustum_corners(&self, z_near: f32, z_far: f32) -> [Vec3A; 8] {
        self.main.get_frustum_corners(z_near, z_far)
    }

    fn compute_frustum(&self, camera_transform: &GlobalTransform) -> Frustum {
        let clip_from_world = self.clip_from_view * camera_transform.affine().inverse();
        let (row0, row1, row3) = (
            clip_from_world.row(0),
            clip_from_world.row(1),
            clip_from_world.row(3),
        );
        Frustum(ViewFrustum {
            half_spaces: [
                HalfSpace::new(row3 + row0),
                HalfSpace::new(row3 - row0),
                HalfSpace::new(row3 + row1),
                HalfSpace::new(row3 - row1),
                HalfSpace::new(self.clip_plane),
                // No far plane: reflections reach to infinity. (A zero
                // normal, Bevy's own "inactive" half-space, normalises to
                // NaN; this one holds every finite point.)
                HalfSpace::new(Vec4::new(1.0, 0.0, 0.0, f32::MAX)),
            ],
        })
    }
}

/// A speculum scene file's camera: [`speculum::perspective`] in
/// [`speculum::DepthRange::ReverseZ`] with the scene's near and far planes,
/// so that, as the scene format says, primary rays see only what lies
/// between them (Bevy's own perspective has no far plane). The aspect
/// follows the viewport.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenePerspective {
    /// Vertical field of view in radians, in `(0, pi)`.
    pub fov_y: f32,
    /// Width over height.
    pub aspect: f32,
    /// Near plane distance, positive.
    pub near: f32,
    /// Far plane distance, beyond `near`.
    pub far: f32,
}

impl ScenePerspective {
    fn as_bevy(&self) -> PerspectiveProjection {
        PerspectiveProjection {
            fov: self.fov_y,
            aspect_ratio: self.aspect,
            near: self.near,
            far: self.far,
            ..PerspectiveProjection::default()
        }
    }
}

impl CameraProjection for ScenePerspective {
    fn get_clip_from_view(&self) -> Mat4 {
        // The spawner checks the parameters; a projection that still makes
        // no matrix (an aspect of 0 before the first resize) draws nothing.
        speculum::perspective(
            self.fov_y,
            self.aspect,
            self.near,
            self.far,
            speculum::DepthRange::ReverseZ,
        )
        .unwrap_or(Mat4::ZERO)
    }

    fn get_clip_from_view_for_sub(&self, _sub_view: &SubCameraView) -> Mat4 {
        self.get_clip_from_view()
    }

    fn update(&mut self, width: f32, height: f32) {
        if width > 0.0 && height > 0.0 {
            self.aspect = width / height;
        }
    }

    fn far(&self) -> f32 {
        self.far
    }

    fn get_frustum_corners(&self, z_near: f32, z_far: f32) -> [Vec3A; 8] {
        self.as_bevy().get_frustum_corners(z_near, z_far)
    }
}
