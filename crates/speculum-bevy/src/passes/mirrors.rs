//! The mirrors of each pass: the mirror entities' own materials (what the
//! main camera sees in them), and in every reflection pass a copy of each
//! mirror on the pass's layer with a material of its own, made again when
//! the mirrors change and given this frame's values otherwise.

use bevy::asset::RenderAssetUsages;
use bevy::camera::visibility::RenderLayers;
use bevy::ecs::system::SystemParam;
use bevy::image::ImageSampler;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};

use super::components::{PassCamera, PassMirror};
use super::plan::{FramePasses, MirrorLook, PassPlan, PlannedMirror};
use super::pool::{MirrorCopy, PassPool, Slot, copies_match};
use crate::materials::{MirrorMaterial, MirrorParams};
use crate::mirror::Mirror;
use crate::portal::Portal;
use crate::settings::SpeculumSettings;

type MirrorEntityItem = (
    Entity,
    &'static Mirror,
    Option<&'static MeshMaterial3d<MirrorMaterial>>,
);

type PortalEntityItem = (
    Entity,
    &'static Portal,
    Option<&'static MeshMaterial3d<MirrorMaterial>>,
);

type CopyItem = (
    &'static mut Transform,
    &'static mut GlobalTransform,
    &'static mut Mesh3d,
    &'static mut Visibility,
);

/// The mirror copies (disjoint from the mirrors, the portals and the pass
/// cameras).
type CopyFilter = (
    With<PassMirror>,
    Without<Mirror>,
    Without<Portal>,
    Without<PassCamera>,
);

/// What the mirrors' system reads and changes.
#[derive(SystemParam)]
pub(crate) struct PassMirrors<'w, 's> {
    commands: Commands<'w, 's>,
    settings: Res<'w, SpeculumSettings>,
    passes: Res<'w, FramePasses>,
    pool: ResMut<'w, PassPool>,
    images: ResMut<'w, Assets<Image>>,
    materials: ResMut<'w, Assets<MirrorMaterial>>,
    mirrors: Query<'w, 's, MirrorEntityItem, (With<Mesh3d>, With<GlobalTransform>)>,
    portals: Query<'w, 's, PortalEntityItem, (With<Mesh3d>, With<GlobalTransform>)>,
    copies: Query<'w, 's, CopyItem, CopyFilter>,
}

/// Every mirror's material as each pass sees it; black everywhere when
/// nothing was planned.
pub(crate) fn sync_mirrors(p: PassMirrors) {
    let PassMirrors {
        mut commands,
        settings,
        passes,
        mut pool,
        mut images,
        mut materials,
        mirrors,
        portals,
        mut copies,
    } = p;
    let pool = &mut *pool;
    let black = pool
        .black
        .get_or_insert_with(|| images.add(black_image()))
        .clone();
    let Some(passes) = passes.0.as_ref() else {
        let surfaces = mirrors
            .iter()
            .map(|(e, m, h)| (e, m.reflection_weight(), m.surface_term(), h))
            .chain(
                portals
                    .iter()
                    .map(|(e, p, h)| (e, p.transmittance, Vec3::ZERO, h)),
            );
        for (entity, weight, surface, material) in surfaces {
            let params = mirror_params(&MirrorLook::BLACK, weight, surface);
            let material = material.map(|m| &m.0);
            set_entity_material(
                &mut commands,
                &mut materials,
                entity,
                material,
                params,
                black.clone(),
            );
        }
        return;
    };

    for (j, mirror) in passes.mirrors.iter().enumerate() {
        let look = &passes.looks[0][j];
        set_entity_material(
            &mut commands,
            &mut materials,
            mirror.entity,
            mirror.material.as_ref(),
            mirror_params(look, mirror.weight, mirror.surface_term),
            reflection(look, &pool.slots, &black),
        );
    }
    // The cameras' system has made a slot per reflection pass.
    for pass in 1..=passes.views.len().min(pool.slots.len()) {
        let slot = &mut pool.slots[pass - 1];
        if !copies_match(&slot.mirrors, passes.mirrors.iter().map(|m| m.entity)) {
            let layer = settings.first_layer + pass - 1;
            respawn_copies(
                &mut commands,
                &mut materials,
                slot,
                passes,
                pass,
                layer,
                &black,
            );
        }
        let slot = &pool.slots[pass - 1];
        for ((mirror, look), copy) in passes
            .mirrors
            .iter()
            .zip(&passes.looks[pass])
            .zip(&slot.mirrors)
        {
            let params = mirror_params(look, mirror.weight, mirror.surface_term);
            set_material(
                &mut materials,
                &copy.material,
                params,
                reflection(look, &pool.slots, &black),
            );
            update_copy(&mut commands, &mut copies, copy.entity, mirror, look.shown);
        }
    }
}

/// A copy takes its mirror's transform and mesh, and is shown or hidden.
fn update_copy(
    commands: &mut Commands,
    copies: &mut Query<CopyItem, CopyFilter>,
    copy: Entity,
    mirror: &PlannedMirror,
    shown: bool,
) {
    let visibility = if shown {
        Visibility::Inherited
    } else {
        Visibility::Hidden
    };
    match copies.get_mut(copy) {
        Ok((mut transform, mut global, mut mesh, mut vis)) => {
            transform.set_if_neq(mirror.transform.compute_transform());
            global.set_if_neq(mirror.transform);
            if mesh.0 != mirror.mesh {
                mesh.0 = mirror.mesh.clone();
            }
            vis.set_if_neq(visibility);
        }
        // Spawned this frame: its commands have not run yet.
        Err(_) => {
            commands.entity(copy).insert(visibility);
        }
    }
}

/// The reflection of a mirror without a pass: black.
fn black_image() -> Image {
    let mut image = Image::new_fill(
        Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        &[0, 0, 0, 255],
        TextureFormat::Rgba8Unorm,
        RenderAssetUsages::RENDER_WORLD,
    );
    image.sampler = ImageSampler::nearest();
    image
}

/// The material values of a mirror of reflection weight `weight` and
/// surface term `surface` showing `look`: `weight.w` is 1 where a pass
/// shows through it and 0 where it is black.
fn mirror_params(look: &MirrorLook, weight: Vec3, surface: Vec3) -> MirrorParams {
    MirrorParams {
        texture_from_world: look.texture_from_world,
        weight: weight.extend(if look.through.is_some() { 1.0 } else { 0.0 }),
        surface: surface.extend(0.0),
    }
}

/// The texture a mirror showing `look` samples: its pass's, or black.
fn reflection(look: &MirrorLook, slots: &[Slot], black: &Handle<Image>) -> Handle<Image> {
    look.through
        .and_then(|c| slots.get(c - 1))
        .map_or_else(|| black.clone(), |slot| slot.image.clone())
}

/// Writes a material only when it changes, so that a still frame
/// re-prepares nothing.
fn set_material(
    materials: &mut Assets<MirrorMaterial>,
    handle: &Handle<MirrorMaterial>,
    params: MirrorParams,
    reflection: Handle<Image>,
) {
    let same = materials
        .get(handle)
        .is_some_and(|m| m.params == params && m.reflection == reflection);
    if !same && let Some(mut material) = materials.get_mut(handle) {
        material.params = params;
        material.reflection = reflection;
    }
}

/// The material of a mirror entity as the main camera sees it: updated, or
/// made on first sight (replacing a `StandardMaterial` the entity had).
fn set_entity_material(
    commands: &mut Commands,
    materials: &mut Assets<MirrorMaterial>,
    entity: Entity,
    material: Option<&Handle<MirrorMaterial>>,
    params: MirrorParams,
    reflection: Handle<Image>,
) {
    match material {
        Some(handle) => set_material(materials, handle, params, reflection),
        None => {
            let handle = materials.add(MirrorMaterial { params, reflection });
            commands
                .entity(entity)
                .remove::<MeshMaterial3d<StandardMaterial>>()
                .insert(MeshMaterial3d(handle));
        }
    }
}

/// Makes the copies of a slot again, one per planned mirror, hidden until
/// this frame's values reach them.
fn respawn_copies(
    commands: &mut Commands,
    materials: &mut Assets<MirrorMaterial>,
    slot: &mut Slot,
    passes: &PassPlan,
    pass: usize,
    layer: usize,
    black: &Handle<Image>,
) {
    for copy in slot.mirrors.drain(..) {
        commands.entity(copy.entity).despawn();
    }
    for mirror in &passes.mirrors {
        let material = materials.add(MirrorMaterial {
            params: MirrorParams::default(),
            reflection: black.clone(),
        });
        let entity = spawn_copy(commands, mirror, material.clone(), pass, layer);
        slot.mirrors.push(MirrorCopy {
            entity,
            material,
            mirror: mirror.entity,
        });
    }
}

/// A copy of `mirror` on `layer` for reflection pass `pass`.
fn spawn_copy(
    commands: &mut Commands,
    mirror: &PlannedMirror,
    material: Handle<MirrorMaterial>,
    pass: usize,
    layer: usize,
) -> Entity {
    commands
        .spawn((
            Mesh3d(mirror.mesh.clone()),
            MeshMaterial3d(material),
            mirror.transform.compute_transform(),
            mirror.transform,
            Visibility::Hidden,
            RenderLayers::layer(layer),
            PassMirror {
                mirror: mirror.entity,
            },
            Name::new(format!("speculum mirror copy for pass {pass}")),
        ))
        .id()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slots(count: usize, images: &mut Assets<Image>) -> Vec<Slot> {
        (0..count)
            .map(|i| Slot {
                camera: Entity::from_raw_u32(i as u32 + 1).unwrap(),
                image: images.add(black_image()),
                size: UVec2::ONE,
                mirrors: Vec::new(),
            })
            .collect()
    }

    /// A mirror with a pass behind it: that pass's texture matrix, its
    /// weight with w = 1, its surface with w = 0; without: the identity,
    /// w = 0 (the shader draws black times the weight plus the surface).
    #[test]
    fn material_values() {
        let (weight, surface) = (Vec3::new(0.5, 0.6, 0.7), Vec3::new(0.1, 0.2, 0.3));
        let matrix = Mat4::from_scale(Vec3::splat(2.0));
        let look = MirrorLook {
            through: Some(2),
            texture_from_world: matrix,
            shown: true,
        };
        assert_eq!(
            mirror_params(&look, weight, surface),
            MirrorParams {
                texture_from_world: matrix,
                weight: Vec4::new(0.5, 0.6, 0.7, 1.0),
                surface: Vec4::new(0.1, 0.2, 0.3, 0.0),
            }
        );
        assert_eq!(
            mirror_params(&MirrorLook::BLACK, weight, surface),
            MirrorParams {
                texture_from_world: Mat4::IDENTITY,
                weight: Vec4::new(0.5, 0.6, 0.7, 0.0),
                surface: Vec4::new(0.1, 0.2, 0.3, 0.0),
            }
        );
    }

    /// Pass 2 is drawn into slot 1; no pass, or one without a slot, is
    /// black.
    #[test]
    fn reflection_textures() {
        let mut images = Assets::<Image>::default();
        let black = images.add(black_image());
        let slots = slots(3, &mut images);
        let through = |pass| MirrorLook {
            through: pass,
            ..MirrorLook::BLACK
        };
        assert_eq!(
            reflection(&through(Some(2)), &slots, &black),
            slots[1].image
        );
        assert_eq!(
            reflection(&through(Some(1)), &slots, &black),
            slots[0].image
        );
        assert_eq!(reflection(&through(None), &slots, &black), black);
        assert_eq!(reflection(&through(Some(4)), &slots, &black), black);
    }

    /// A material takes new values, and back again.
    #[test]
    fn materials_take_new_values() {
        let mut images = Assets::<Image>::default();
        let (black, other) = (images.add(black_image()), images.add(black_image()));
        let mut materials = Assets::<MirrorMaterial>::default();
        let handle = materials.add(MirrorMaterial {
            params: MirrorParams::default(),
            reflection: black.clone(),
        });
        let params = MirrorParams {
            weight: Vec4::new(0.9, 0.9, 0.9, 1.0),
            ..MirrorParams::default()
        };
        set_material(&mut materials, &handle, params, other.clone());
        let m = materials.get(&handle).unwrap();
        assert_eq!((m.params, &m.reflection), (params, &other));
        set_material(
            &mut materials,
            &handle,
            MirrorParams::default(),
            black.clone(),
        );
        let m = materials.get(&handle).unwrap();
        assert_eq!((m.params, &m.reflection), (MirrorParams::default(), &black));
    }
}
