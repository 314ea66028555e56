//! The plugin's two materials: mirrors (the projected-texture technique)
//! and the objects of a speculum scene file (unlit or Lambert, as the scene
//! format shades them). Their WGSL is in `src/shaders/`.

use bevy::asset::{load_internal_asset, uuid_handle};
use bevy::mesh::MeshVertexBufferLayoutRef;
use bevy::pbr::{MaterialPipeline, MaterialPipelineKey, MeshPipelineKey};
use bevy::prelude::*;
use bevy::render::render_resource::{
    AsBindGroup, RenderPipelineDescriptor, ShaderType, SpecializedMeshPipelineError,
};
use bevy::shader::ShaderRef;

const MIRROR_SHADER: Handle<Shader> = uuid_handle!("5d0c2b8e-6a43-4f0e-9b0e-3c4f1f7a2d61");
const SCENE_OBJECT_SHADER: Handle<Shader> = uuid_handle!("a3e1f7c2-58b4-4d6a-8e2f-9b7d0c1e4f35");

/// Registers the shaders and both materials.
pub(crate) struct MaterialsPlugin;

impl Plugin for MaterialsPlugin {
    fn build(&self, app: &mut App) {
        load_internal_asset!(app, MIRROR_SHADER, "shaders/mirror.wgsl", Shader::from_wgsl);
        load_internal_asset!(
            app,
            SCENE_OBJECT_SHADER,
            "shaders/scene_object.wgsl",
            Shader::from_wgsl
        );
        app.add_plugins((
            MaterialPlugin::<MirrorMaterial>::default(),
            MaterialPlugin::<SceneObjectMaterial>::default(),
        ));
    }
}

/// No back-face culling (a mirror is black from behind, an object is a
/// surface seen from both sides), and in a pass that flips the winding the
/// shader told so (`SPECULUM_INVERTED`), where it needs the mirror's front.
fn two_sided(descriptor: &mut RenderPipelineDescriptor, mesh_key: MeshPipelineKey) {
    descriptor.primitive.cull_mode = None;
    if mesh_key.contains(MeshPipelineKey::INVERT_CULLING)
        && let Some(fragment) = descriptor.fragment.as_mut()
    {
        fragment.shader_defs.push("SPECULUM_INVERTED".into());
    }
}

/// The uniform block of [`MirrorMaterial`].
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct MirrorParams {
    /// World position to the child pass's projective texture coordinates
    /// ([`speculum::projective_texture_matrix_rect`] of its `P V` and
    /// scissor rectangle, scaled to the rectangle's share of the texture).
    pub texture_from_world: Mat4,
    /// `rgb`: `mix * reflectance`; `w`: 1 where the mirror has a pass, 0
    /// where its reflection is black (past the last bounce, or pruned).
    pub weight: Vec4,
    /// `rgb`: `(1 - mix) * surface colour`.
    pub surface: Vec4,
}

/// A mirror as one pass sees it: the texture of the pass through it,
/// sampled with the projective texture matrix. The plugin makes and updates
/// these every frame; each mirror entity and each mirror drawn in a
/// reflection pass has its own.
#[derive(Asset, TypePath, AsBindGroup, Debug, Clone)]
pub struct MirrorMaterial {
    /// The projected-texture uniforms.
    #[uniform(0)]
    pub params: MirrorParams,
    /// The child pass's colour (a 1 x 1 black image where there is none).
    #[texture(1)]
    #[sampler(2)]
    pub reflection: Handle<Image>,
}

impl Material for MirrorMaterial {
    fn fragment_shader() -> ShaderRef {
        ShaderRef::Handle(MIRROR_SHADER)
    }

    fn specialize(
        _pipeline: &MaterialPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        _layout: &MeshVertexBufferLayoutRef,
        key: MaterialPipelineKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        two_sided(descriptor, key.mesh_key);
        Ok(())
    }
}

/// The uniform block of [`SceneObjectMaterial`].
#[derive(Clone, Copy, Debug, Default, ShaderType)]
pub struct SceneObjectParams {
    /// Linear RGB colour (`w` unused).
    pub color: Vec4,
    /// `xyz`: unit direction to the light; `w`: the ambient term.
    pub light: Vec4,
    /// `x`: 1 for Lambert shading, 0 for unlit.
    pub lit: Vec4,
}

/// An object of a speculum scene: its colour, unlit or Lambert-lit by the
/// scene's directional light, without shadows, seen from both sides with
/// its outward normal (docs/scene-format.md). Lighting is the material's,
/// not Bevy's lights', so that it is the scene format's exactly.
#[derive(Asset, TypePath, AsBindGroup, Debug, Clone)]
pub struct SceneObjectMaterial {
    /// The shading uniforms.
    #[uniform(0)]
    pub params: SceneObjectParams,
}

impl SceneObjectMaterial {
    /// The material of an object of colour `color` under `shading`.
    pub fn new(color: Vec3, shading: &speculum_scene::Shading) -> SceneObjectMaterial {
        let (light, lit) = match shading {
            speculum_scene::Shading::Unlit => (Vec4::ZERO, 0.0),
            speculum_scene::Shading::Lambert(light) => {
                (light.direction_to_light.extend(light.ambient), 1.0)
            }
        };
        SceneObjectMaterial {
            params: SceneObjectParams {
                color: color.extend(1.0),
                light,
                lit: Vec4::new(lit, 0.0, 0.0, 0.0),
            },
        }
    }
}

impl Material for SceneObjectMaterial {
    fn fragment_shader() -> ShaderRef {
        ShaderRef::Handle(SCENE_OBJECT_SHADER)
    }

    fn specialize(
        _pipeline: &MaterialPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        _layout: &MeshVertexBufferLayoutRef,
        key: MaterialPipelineKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        two_sided(descriptor, key.mesh_key);
        Ok(())
    }
}
