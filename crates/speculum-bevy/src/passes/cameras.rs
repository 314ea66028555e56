//! The pass cameras' lifecycle: one camera and one texture per reflection
//! pass, spawned and despawned only when the number of passes changes, and
//! every frame given their pass's values from the [`PassPlan`]; a texture
//! is the size of its pass's scissor rectangle, rounded up
//! ([`super::plan::texture_size`]), made again only when that size changes.

use bevy::camera::visibility::RenderLayers;
use bevy::camera::{CameraOutputMode, Hdr, RenderTarget};
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::ecs::query::QueryItem;
use bevy::ecs::system::SystemParam;
use bevy::image::ImageSampler;
use bevy::light::cluster::ClusterConfig;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;

use super::components::{PassCamera, PassMirror};
use super::plan::{FramePasses, PassPlan, PassView};
use super::pool::{PassPool, Slot, SlotChanges};
use crate::frame::SpeculumFrame;
use crate::mirror::Mirror;

type PassCameraItem = (
    &'static mut Camera,
    &'static mut Projection,
    &'static mut Transform,
    &'static mut GlobalTransform,
    &'static mut RenderLayers,
    &'static mut Msaa,
    &'static mut PassCamera,
);

/// The plugin's pass cameras (disjoint from the mirrors and their copies).
type PassCameraFilter = (With<PassCamera>, Without<Mirror>, Without<PassMirror>);

/// What the pass cameras' system reads and changes.
#[derive(SystemParam)]
pub(crate) struct PassCameras<'w, 's> {
    commands: Commands<'w, 's>,
    passes: Res<'w, FramePasses>,
    pool: ResMut<'w, PassPool>,
    frame: ResMut<'w, SpeculumFrame>,
    images: ResMut<'w, Assets<Image>>,
    cameras: Query<'w, 's, PassCameraItem, PassCameraFilter>,
}

/// One camera per reflection pass of this frame: the extra ones despawned,
/// the missing ones spawned, the others given their pass's values; all
/// despawned when nothing was planned.
pub(crate) fn sync_pass_cameras(p: PassCameras) {
    let PassCameras {
        mut commands,
        passes,
        mut pool,
        mut frame,
        mut images,
        mut cameras,
    } = p;
    let pool = &mut *pool;
    let Some(passes) = passes.0.as_ref() else {
        // Nothing to draw through: no passes.
        despawn_slots(&mut commands, &mut images, pool, 0, &mut frame);
        return;
    };
    let changes = SlotChanges::new(pool.slots.len(), passes.views.len());
    despawn_slots(
        &mut commands,
        &mut images,
        pool,
        changes.despawn.start,
        &mut frame,
    );
    for index in changes.kept() {
        let (slot, view) = (&mut pool.slots[index], &passes.views[index]);
        if slot.size != view.texture_size {
            // The handle stays, so the camera and the materials keep it.
            let _ = images.insert(slot.image.id(), pass_image(view.texture_size));
            slot.size = view.texture_size;
            frame.textures_resized += 1;
        }
        if let Ok(camera) = cameras.get_mut(slot.camera) {
            update_camera(camera, view, passes.main.msaa);
        }
    }
    for index in changes.spawn {
        let size = passes.views[index].texture_size;
        let image = images.add(pass_image(size));
        let camera = spawn_camera(&mut commands, passes, index + 1, image.clone());
        pool.slots.push(Slot {
            camera,
            image,
            size,
            mirrors: Vec::new(),
        });
        frame.cameras_spawned += 1;
    }
}

/// A pass's colour texture of `size` texels: linear half floats (no
/// 8-bit rounding between bounces), sampled texel for texel.
fn pass_image(size: UVec2) -> Image {
    let mut image = Image::new_target_texture(size.x, size.y, TextureFormat::Rgba16Float, None);
    image.sampler = ImageSampler::nearest();
    image
}

/// Despawns the slots from `keep` on.
fn despawn_slots(
    commands: &mut Commands,
    images: &mut Assets<Image>,
    pool: &mut PassPool,
    keep: usize,
    frame: &mut SpeculumFrame,
) {
    if pool.slots.len() > keep {
        for slot in pool.slots.split_off(keep) {
            slot.despawn(commands, images);
            frame.cameras_despawned += 1;
        }
    }
}

/// Spawns the camera of reflection pass `pass`, rendering into `image`.
fn spawn_camera(
    commands: &mut Commands,
    passes: &PassPlan,
    pass: usize,
    image: Handle<Image>,
) -> Entity {
    let view = &passes.views[pass - 1];
    commands
        .spawn((
            Camera3d::default(),
            Camera {
                order: view.order,
                invert_culling: view.invert_culling,
                viewport: Some(view.viewport.clone()),
                // The pass is copied into its texture inside its viewport,
                // the only texels a mirror samples: no clear of the rest.
                output_mode: CameraOutputMode::Write {
                    blend_state: None,
                    clear_color: ClearColorConfig::None,
                },
                ..Camera::default()
            },
            RenderTarget::Image(image.into()),
            Projection::custom(view.projection.clone()),
            view.transform,
            view.global,
            view.layers.clone(),
            passes.main.msaa,
            Hdr,
            Tonemapping::None,
            DebandDither::Disabled,
            // Bevy slices a view's frustum into light clusters by its
            // projection, which for an oblique one it cannot do: one
            // cluster, every light.
            ClusterConfig::Single,
            view.marker.clone(),
            Name::new(format!("speculum pass camera {pass}")),
        ))
        .id()
}

/// A kept camera takes its pass's values of this frame.
fn update_camera(
    (mut camera, mut projection, mut transform, mut global, mut layers, mut msaa, mut marker): QueryItem<'_, '_, PassCameraItem>,
    view: &PassView,
    main_msaa: Msaa,
) {
    camera.order = view.order;
    camera.invert_culling = view.invert_culling;
    camera.viewport = Some(view.viewport.clone());
    camera.is_active = true;
    *projection = Projection::custom(view.projection.clone());
    *transform = view.transform;
    *global = view.global;
    layers.set_if_neq(view.layers.clone());
    msaa.set_if_neq(main_msaa);
    *marker = view.marker.clone();
}
