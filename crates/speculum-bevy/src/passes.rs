//! The per-frame systems: the core's plan from the main camera and the
//! mirror entities, one camera per reflection pass rendering into a texture
//! of its own, the mirror materials pointing at the passes behind them, and
//! the portal culling of each pass's objects.
//!
//! ```text
//! PostUpdate, after transform propagation, before Bevy's camera update:
//!   plan_passes   plan::build(main camera, mirrors) -> per pass p >= 1:
//!                 camera: view V_p (transform = V_p^-1), projection crop_to_rect(viewport, scissor_p) P_p
//!                         (oblique, reversed Z, infinite far), viewport = scissor_p in a full-size
//!                         Rgba16Float texture, order -depth (deepest first), invert_culling on odd depth,
//!                         render layers = the main camera's + layer first_layer + p - 1
//!                 mirrors: for each parent pass q and mirror j, the material of j in q samples the
//!                         texture of q's child through j with projective_texture_matrix(P_c V_c)
//!                         (the mirror entity itself for q = 0, a copy on q's layer otherwise)
//! PostUpdate, after Bevy's visibility check:
//!   cull_passes   each pass camera keeps the meshes whose world box meets the pass's portal frustum,
//!                 and none of the mirror entities (their copies stand in for them)
//! ```

use std::any::TypeId;
use std::collections::HashSet;

use bevy::asset::RenderAssetUsages;
use bevy::camera::primitives::Aabb;
use bevy::camera::visibility::{RenderLayers, VisibleEntities};
use bevy::camera::{Hdr, RenderTarget, Viewport};
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::image::ImageSampler;
use bevy::light::cluster::ClusterConfig;
use bevy::math::Affine3A;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use speculum::{Containment, PortalFrustum, TextureOrigin};

use crate::frame::SpeculumFrame;
use crate::materials::{MirrorMaterial, MirrorParams};
use crate::mirror::{Mirror, world_mirror};
use crate::projection::PassProjection;
use crate::settings::SpeculumSettings;

/// Marks the camera the plugin plans for. Optional when the app has one
/// active 3D camera (besides the plugin's own).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct SpeculumCamera;

/// A reflection pass's camera, made and moved by the plugin. Filter it out
/// of the app's own camera queries (`Without<PassCamera>`).
#[derive(Component, Clone, Debug)]
pub struct PassCamera {
    /// The pass's index in this frame's plan.
    pub pass: usize,
    frustum: PortalFrustum,
}

/// A copy of a mirror entity drawn in one reflection pass, with the
/// material of that mirror as that pass sees it.
#[derive(Component, Clone, Copy, Debug)]
pub struct PassMirror {
    /// The mirror entity it stands for.
    pub mirror: Entity,
}

/// The pass cameras, their textures and mirror copies, kept across frames.
#[derive(Resource, Default)]
pub(crate) struct PassPool {
    slots: Vec<Slot>,
    viewport: UVec2,
    black: Option<Handle<Image>>,
    reported: HashSet<Entity>,
}

/// What pass `index + 1` is drawn with.
struct Slot {
    camera: Entity,
    image: Handle<Image>,
    mirrors: Vec<MirrorCopy>,
}

/// A [`PassMirror`] entity of a slot.
struct MirrorCopy {
    entity: Entity,
    material: Handle<MirrorMaterial>,
    mirror: Entity,
}

/// A mirror entity as this frame sees it.
struct MirrorEntry {
    entity: Entity,
    mesh: Handle<Mesh>,
    transform: GlobalTransform,
    weight: Vec3,
    surface: Vec3,
    material: Option<Handle<MirrorMaterial>>,
}

type MainCameras<'w, 's> = Query<
    'w,
    's,
    (
        &'static Camera,
        &'static GlobalTransform,
        &'static Projection,
        Option<&'static RenderLayers>,
        Option<&'static Msaa>,
        Has<SpeculumCamera>,
    ),
    (With<Camera3d>, Without<PassCamera>, Without<PassMirror>),
>;

type MirrorEntities<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static Mirror,
        &'static Mesh3d,
        &'static GlobalTransform,
        Option<&'static MeshMaterial3d<MirrorMaterial>>,
    ),
>;

type PassCameras<'w, 's> = Query<
    'w,
    's,
    (
        &'static mut Camera,
        &'static mut Projection,
        &'static mut Transform,
        &'static mut GlobalTransform,
        &'static mut RenderLayers,
        &'static mut Msaa,
        &'static mut PassCamera,
    ),
    (With<PassCamera>, Without<Mirror>, Without<PassMirror>),
>;

type PassMirrors<'w, 's> = Query<
    'w,
    's,
    (
        &'static mut Transform,
        &'static mut GlobalTransform,
        &'static mut Mesh3d,
        &'static mut Visibility,
    ),
    (With<PassMirror>, Without<Mirror>, Without<PassCamera>),
>;

/// A pass's colour texture: the main camera's size, linear half floats
/// (no 8-bit rounding between bounces), sampled texel for texel.
fn pass_image(size: UVec2) -> Image {
    let mut image = Image::new_target_texture(size.x, size.y, TextureFormat::Rgba16Float, None);
    image.sampler = ImageSampler::nearest();
    image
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

/// The camera values of pass `pass` of `plan`.
struct PassView {
    camera: Camera,
    projection: Projection,
    transform: Transform,
    global: GlobalTransform,
    layers: RenderLayers,
    marker: PassCamera,
}

fn pass_view(
    plan: &speculum::Plan,
    pass: usize,
    main_layers: &RenderLayers,
    main_projection: &PerspectiveProjection,
    first_layer: usize,
) -> PassView {
    let p = &plan.passes()[pass];
    let viewport = plan.camera().viewport;
    let rect = p.scissor;
    let world_from_view = p.view.inverse();
    PassView {
        camera: Camera {
            // Deeper passes first: a parent samples its children's textures.
            order: -(p.depth() as isize),
            invert_culling: p.flips_winding,
            viewport: Some(Viewport {
                physical_position: UVec2::new(rect.x, rect.y),
                physical_size: UVec2::new(rect.width.max(1), rect.height.max(1)),
                depth: 0.0..1.0,
            }),
            ..Camera::default()
        },
        projection: Projection::custom(PassProjection {
            clip_from_view: speculum::crop_to_rect(viewport, rect) * p.projection,
            clip_plane: p.clip_plane.map_or(Vec4::ZERO, |c| c.to_vec4()),
            main: main_projection.clone(),
        }),
        transform: Transform::from_matrix(world_from_view),
        global: GlobalTransform::from(Affine3A::from_mat4(world_from_view)),
        layers: main_layers.union(&RenderLayers::layer(first_layer + pass - 1)),
        marker: PassCamera {
            pass,
            frustum: p.frustum,
        },
    }
}

/// The material values of mirror `mirror` as pass `parent` sees it.
fn mirror_params(
    plan: &speculum::Plan,
    parent: usize,
    mirror: usize,
    entry: &MirrorEntry,
    slots: &[Slot],
    black: &Handle<Image>,
) -> (MirrorParams, Handle<Image>) {
    let passes = plan.passes();
    let child = passes[parent]
        .children
        .iter()
        .copied()
        .find(|&c| passes[c].mirror() == Some(mirror));
    let surface = entry.surface.extend(0.0);
    match child {
        Some(c) => (
            MirrorParams {
                texture_from_world: speculum::projective_texture_matrix(
                    passes[c].projection * passes[c].view,
                    TextureOrigin::TopLeft,
                ),
                weight: entry.weight.extend(1.0),
                surface,
            },
            slots[c - 1].image.clone(),
        ),
        None => (
            MirrorParams {
                texture_from_world: Mat4::IDENTITY,
                weight: entry.weight.extend(0.0),
                surface,
            },
            black.clone(),
        ),
    }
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

/// Plans this frame's passes and sets up their cameras and mirrors; see
/// the module docs.
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan_passes(
    mut commands: Commands,
    settings: Res<SpeculumSettings>,
    mut frame: ResMut<SpeculumFrame>,
    mut pool: ResMut<PassPool>,
    cameras: MainCameras,
    mirrors: MirrorEntities,
    mut pass_cameras: PassCameras,
    mut pass_mirrors: PassMirrors,
    meshes: Res<Assets<Mesh>>,
    mut images: ResMut<Assets<Image>>,
    mut materials: ResMut<Assets<MirrorMaterial>>,
) {
    frame.frames += 1;
    frame.plan = None;
    frame.passes_drawn = 0;
    frame.pruned = speculum::plan::Pruned::default();
    frame.problem = None;
    let pool = &mut *pool;
    let black = pool
        .black
        .get_or_insert_with(|| images.add(black_image()))
        .clone();

    let plan = match plan_frame(&settings, &cameras, &mirrors, &meshes, pool, &mut frame) {
        Ok(planned) => planned,
        Err(problem) => {
            frame.problem = Some(problem);
            None
        }
    };
    let Some((plan, entries, main_layers, main_msaa, main_projection)) = plan else {
        // Nothing to draw through: no passes, mirrors black.
        for slot in pool.slots.drain(..) {
            despawn_slot(&mut commands, &mut images, slot);
            frame.cameras_despawned += 1;
        }
        for (entity, mirror, _, _, material) in &mirrors {
            let params = MirrorParams {
                texture_from_world: Mat4::IDENTITY,
                weight: mirror.reflection_weight().extend(0.0),
                surface: mirror.surface_term().extend(0.0),
            };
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

    let viewport = plan.camera().viewport;
    if pool.viewport != viewport {
        for slot in &pool.slots {
            // The handle stays, so the cameras and materials keep it.
            let _ = images.insert(slot.image.id(), pass_image(viewport));
        }
        pool.viewport = viewport;
    }

    // One camera per reflection pass: spawned and despawned only when the
    // number of passes changes.
    let wanted = plan.passes().len() - 1;
    let mut views: Vec<Option<PassView>> = (1..=wanted)
        .map(|pass| {
            Some(pass_view(
                &plan,
                pass,
                &main_layers,
                &main_projection,
                settings.first_layer,
            ))
        })
        .collect();
    if pool.slots.len() > wanted {
        for slot in pool.slots.split_off(wanted) {
            despawn_slot(&mut commands, &mut images, slot);
            frame.cameras_despawned += 1;
        }
    }
    for pass in pool.slots.len() + 1..=wanted {
        let Some(view) = views[pass - 1].take() else {
            continue;
        };
        let image = images.add(pass_image(viewport));
        let camera = commands
            .spawn((
                Camera3d::default(),
                view.camera,
                RenderTarget::Image(image.clone().into()),
                view.projection,
                view.transform,
                view.global,
                view.layers,
                main_msaa,
                Hdr,
                Tonemapping::None,
                DebandDither::Disabled,
                // Bevy slices a view's frustum into light clusters by its
                // projection, which for an oblique one it cannot do: one
                // cluster, every light.
                ClusterConfig::Single,
                view.marker,
                Name::new(format!("speculum pass camera {pass}")),
            ))
            .id();
        pool.slots.push(Slot {
            camera,
            image,
            mirrors: Vec::new(),
        });
        frame.cameras_spawned += 1;
    }
    for pass in 1..=wanted {
        let slot = &pool.slots[pass - 1];
        if let Ok((
            mut camera,
            mut projection,
            mut transform,
            mut global,
            mut layers,
            mut msaa,
            mut marker,
        )) = pass_cameras.get_mut(slot.camera)
            && let Some(view) = views[pass - 1].take()
        {
            camera.order = view.camera.order;
            camera.invert_culling = view.camera.invert_culling;
            camera.viewport = view.camera.viewport;
            camera.is_active = true;
            *projection = view.projection;
            *transform = view.transform;
            *global = view.global;
            layers.set_if_neq(view.layers);
            msaa.set_if_neq(main_msaa);
            *marker = view.marker;
        }
    }

    // The mirrors of each pass: the entities themselves in the main
    // camera's, copies on the pass's own layer in the others.
    for (j, entry) in entries.iter().enumerate() {
        let (params, reflection) = mirror_params(&plan, 0, j, entry, &pool.slots, &black);
        set_entity_material(
            &mut commands,
            &mut materials,
            entry.entity,
            entry.material.as_ref(),
            params,
            reflection,
        );
    }
    for pass in 1..=wanted {
        let slot = &mut pool.slots[pass - 1];
        let stale = slot.mirrors.len() != entries.len()
            || slot
                .mirrors
                .iter()
                .zip(&entries)
                .any(|(copy, entry)| copy.mirror != entry.entity);
        if stale {
            for copy in slot.mirrors.drain(..) {
                commands.entity(copy.entity).despawn();
            }
            for entry in &entries {
                let material = materials.add(MirrorMaterial {
                    params: MirrorParams::default(),
                    reflection: black.clone(),
                });
                let entity = commands
                    .spawn((
                        Mesh3d(entry.mesh.clone()),
                        MeshMaterial3d(material.clone()),
                        entry.transform.compute_transform(),
                        entry.transform,
                        Visibility::Hidden,
                        RenderLayers::layer(settings.first_layer + pass - 1),
                        PassMirror {
                            mirror: entry.entity,
                        },
                        Name::new(format!("speculum mirror copy for pass {pass}")),
                    ))
                    .id();
                slot.mirrors.push(MirrorCopy {
                    entity,
                    material,
                    mirror: entry.entity,
                });
            }
        }
        let own = plan.passes()[pass].mirror();
        for (j, entry) in entries.iter().enumerate() {
            let (copy, material) = {
                let c = &pool.slots[pass - 1].mirrors[j];
                (c.entity, c.material.clone())
            };
            let (params, reflection) = mirror_params(&plan, pass, j, entry, &pool.slots, &black);
            set_material(&mut materials, &material, params, reflection);
            // The pass's own mirror is on its near plane (clipped), and an
            // occluded one is hidden at every pixel: neither is drawn.
            let shown = own != Some(j) && !plan.passes()[pass].occluded_mirrors.contains(&j);
            let visibility = if shown {
                Visibility::Inherited
            } else {
                Visibility::Hidden
            };
            match pass_mirrors.get_mut(copy) {
                Ok((mut transform, mut global, mut mesh, mut vis)) => {
                    transform.set_if_neq(entry.transform.compute_transform());
                    global.set_if_neq(entry.transform);
                    if mesh.0 != entry.mesh {
                        mesh.0 = entry.mesh.clone();
                    }
                    vis.set_if_neq(visibility);
                }
                Err(_) => {
                    commands.entity(copy).insert(visibility);
                }
            }
        }
    }

    frame.passes_drawn = wanted;
    frame.pruned = plan.pruned();
    frame.plan = Some(plan);
}

type Planned = (
    speculum::Plan,
    Vec<MirrorEntry>,
    RenderLayers,
    Msaa,
    PerspectiveProjection,
);

/// The main camera and the mirrors as the core sees them, and their plan;
/// `Ok(None)` before the camera has a size.
fn plan_frame(
    settings: &SpeculumSettings,
    cameras: &MainCameras,
    mirrors: &MirrorEntities,
    meshes: &Assets<Mesh>,
    pool: &mut PassPool,
    frame: &mut SpeculumFrame,
) -> Result<Option<Planned>, String> {
    let active: Vec<_> = cameras.iter().filter(|c| c.0.is_active).collect();
    let marked: Vec<_> = active.iter().filter(|c| c.5).collect();
    let main = match (marked.as_slice(), active.as_slice()) {
        ([one, ..], _) => **one,
        ([], [one]) => *one,
        ([], []) => return Err("no active 3D camera to plan for".into()),
        ([], many) => {
            return Err(format!(
                "{} active 3D cameras and none marked SpeculumCamera: mark the one that sees the mirrors",
                many.len()
            ));
        }
    };
    let (camera, transform, projection, layers, msaa, _) = main;
    let Some(viewport) = camera.physical_viewport_size() else {
        return Ok(None);
    };
    let view = Mat4::from(transform.affine().inverse());
    let clip_from_view = projection.get_clip_from_view();
    let core_camera = speculum::Camera::new(
        view,
        clip_from_view,
        viewport,
        speculum::DepthRange::ReverseZ,
    )
    .ok_or_else(|| {
        "the main camera's projection is not a reversed-Z perspective (Bevy's \
         PerspectiveProjection or speculum_bevy::ScenePerspective)"
            .to_string()
    })?;

    let mut sorted: Vec<_> = mirrors.iter().collect();
    sorted.sort_by_key(|m| m.0);
    let mut entries = Vec::new();
    let mut core_mirrors = Vec::new();
    let mut left_out = Vec::new();
    for (entity, mirror, mesh, world, material) in sorted {
        let Some(data) = meshes.get(&mesh.0) else {
            // Not loaded yet.
            continue;
        };
        match world_mirror(data, world, mirror) {
            Ok(m) => {
                core_mirrors.push(m);
                entries.push(MirrorEntry {
                    entity,
                    mesh: mesh.0.clone(),
                    transform: *world,
                    weight: mirror.reflection_weight(),
                    surface: mirror.surface_term(),
                    material: material.map(|m| m.0.clone()),
                });
            }
            Err(e) => {
                if pool.reported.insert(entity) {
                    warn!("speculum: mirror entity {entity} is left out: {e}");
                }
                left_out.push(format!("mirror entity {entity}: {e}"));
            }
        }
    }
    if !left_out.is_empty() {
        frame.problem = Some(left_out.join("; "));
    }
    let plan = speculum::plan::build(
        &core_camera,
        &core_mirrors,
        settings.max_bounces,
        &settings.budgets,
    )
    .map_err(|e| format!("planning failed: {e}"))?;
    let main_projection = match projection {
        Projection::Perspective(p) => p.clone(),
        _ => PerspectiveProjection::default(),
    };
    Ok(Some((
        plan,
        entries,
        layers.cloned().unwrap_or_default(),
        msaa.copied().unwrap_or_default(),
        main_projection,
    )))
}

fn despawn_slot(commands: &mut Commands, images: &mut Assets<Image>, slot: Slot) {
    commands.entity(slot.camera).despawn();
    for copy in slot.mirrors {
        commands.entity(copy.entity).despawn();
    }
    images.remove(slot.image.id());
}

/// Leaves out of each pass camera's visible meshes those outside its
/// portal frustum, and the mirror entities (their copies are drawn).
pub(crate) fn cull_passes(
    mut frame: ResMut<SpeculumFrame>,
    mut cameras: Query<(&PassCamera, &mut VisibleEntities)>,
    objects: Query<(Option<&Aabb>, &GlobalTransform, Has<Mirror>)>,
) {
    let mut culled = 0;
    for (pass, mut visible) in &mut cameras {
        let list = visible.get_mut(TypeId::of::<Mesh3d>());
        list.retain(|&entity| {
            let Ok((aabb, world, is_mirror)) = objects.get(entity) else {
                return true;
            };
            if is_mirror {
                return false;
            }
            let Some(aabb) = aabb else {
                return true;
            };
            let (min, max) = world_box(aabb, world);
            let keep = pass.frustum.test_aabb(min, max) != Containment::Outside;
            culled += usize::from(!keep);
            keep
        });
    }
    frame.culled = culled;
}

/// The world-space box around a local box under a transform.
fn world_box(aabb: &Aabb, world: &GlobalTransform) -> (Vec3, Vec3) {
    let (c, h) = (Vec3::from(aabb.center), Vec3::from(aabb.half_extents));
    let mut min = Vec3::splat(f32::INFINITY);
    let mut max = Vec3::splat(f32::NEG_INFINITY);
    for corner in 0..8 {
        let sign = Vec3::new(
            if corner & 1 == 0 { -1.0 } else { 1.0 },
            if corner & 2 == 0 { -1.0 } else { 1.0 },
            if corner & 4 == 0 { -1.0 } else { 1.0 },
        );
        let p = world.transform_point(c + sign * h);
        min = min.min(p);
        max = max.max(p);
    }
    (min, max)
}
