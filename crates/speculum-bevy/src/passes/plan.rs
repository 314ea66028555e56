//! From the core's plan to what the plugin draws ([`PassPlan`]), a pure
//! conversion: each reflection pass's camera values and, for each pass and
//! mirror, which pass's texture the mirror shows there.
//!
//! ```text
//! pass p >= 1:   transform V_p^-1, projection crop_to_rect(viewport, s_p) P_p with s_p = scissor_p
//!                (at least 1 x 1), drawn into a texture of texture_size(s_p) at its top-left corner
//!                (viewport (0, 0, s_p.width, s_p.height)), order -depth_p,
//!                invert_culling = flips_winding_p, layers = the main camera's + layer first_layer + p - 1
//! surface j in q: the pass c = q's child through j (a mirror, or a portal entered there), if any:
//!                texture_from_world = S_c projective_texture_matrix_rect(P_c V_c, viewport, s_c) for a
//!                mirror, P_c V_q for a portal (the same pixel: the x, y and w rows of every pass's
//!                projection are the camera's, and V_c X = V_q on the entry); S_c scales the
//!                rectangle's [0, 1] to its share of the texture, s_c / texture_size(s_c);
//!                drawn in q >= 1 unless j is q's own mirror, the exit portal q looks out of,
//!                in q's clip plane (Plane::contains_points), or occluded in q
//! ```
//!
//! The surfaces are the mirrors, then the portals: [`PassPlan::mirrors`]
//! holds both, each with its [`Surface`].

use bevy::camera::Viewport;
use bevy::camera::visibility::RenderLayers;
use bevy::math::Affine3A;
use bevy::prelude::*;
use speculum::plan::Surface;
use speculum::{ScissorRect, TextureOrigin};

use super::components::PassCamera;
use crate::materials::MirrorMaterial;
use crate::projection::PassProjection;

/// A mirror or portal entity in this frame's plan (drawn alike: a
/// surface over a pass's texture, weighted).
#[derive(Clone, Debug)]
pub(crate) struct PlannedMirror {
    /// The mirror or portal entity.
    pub entity: Entity,
    /// Which surface of the core's plan it is.
    pub surface: Surface,
    /// For a portal, the portal it leads to.
    pub exit: Option<Surface>,
    /// Its world polygon, as the core's (for the surfaces in a pass's
    /// near plane).
    pub polygon: Vec<Vec3>,
    /// Its mesh, which its copies draw.
    pub mesh: Handle<Mesh>,
    /// Its world transform, which its copies take.
    pub transform: GlobalTransform,
    /// [`Mirror::reflection_weight`], or a portal's transmittance.
    pub weight: Vec3,
    /// [`Mirror::surface_term`]; zero for a portal.
    pub surface_term: Vec3,
    /// Its mirror material; `None` before the plugin has given it one.
    pub material: Option<Handle<MirrorMaterial>>,
}

/// What the pass cameras take from the main camera.
#[derive(Clone, Debug, Default)]
pub(crate) struct MainView {
    /// Its render layers (the passes add one of their own).
    pub layers: RenderLayers,
    /// Its MSAA.
    pub msaa: Msaa,
    /// Its perspective, for what Bevy asks of a frustum's corners.
    pub projection: PerspectiveProjection,
}

/// A reflection pass's camera values.
#[derive(Clone, Debug)]
pub(crate) struct PassView {
    /// `-depth`: deeper passes first, as a parent samples its children.
    pub order: isize,
    /// The pass flips the winding.
    pub invert_culling: bool,
    /// The pass's scissor rectangle, at its texture's top-left corner.
    pub viewport: Viewport,
    /// Its texture's size ([`texture_size`] of the scissor rectangle).
    pub texture_size: UVec2,
    /// The planner's projection cropped to the scissor rectangle.
    pub projection: PassProjection,
    /// `V_p^-1`.
    pub transform: Transform,
    /// The same, for the frame's visibility (before propagation runs again).
    pub global: GlobalTransform,
    /// The main camera's layers and the pass's own.
    pub layers: RenderLayers,
    /// The pass and its portal frustum.
    pub marker: PassCamera,
}

/// What a mirror shows in one pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MirrorLook {
    /// The pass seen through it (the pass's child through the mirror):
    /// `None` past the last bounce or where the planner pruned it.
    pub through: Option<usize>,
    /// World to that pass's projective texture coordinates; the identity
    /// without one.
    pub texture_from_world: Mat4,
    /// Whether the pass draws it: always in the main pass (the entity
    /// itself), elsewhere unless it is the pass's own mirror (on its near
    /// plane) or hidden at every pixel.
    pub shown: bool,
}

impl MirrorLook {
    /// A mirror with no pass behind it, drawn black.
    pub(crate) const BLACK: MirrorLook = MirrorLook {
        through: None,
        texture_from_world: Mat4::IDENTITY,
        shown: true,
    };
}

/// This frame's plan as the plugin draws it.
#[derive(Clone, Debug)]
pub(crate) struct PassPlan {
    /// What the passes take from the main camera.
    pub main: MainView,
    /// The planned mirrors by core mirror index, then the planned portals
    /// by core portal index.
    pub mirrors: Vec<PlannedMirror>,
    /// `views[p - 1]`: reflection pass `p`.
    pub views: Vec<PassView>,
    /// `looks[q][j]`: surface `mirrors[j]` in pass `q` (0: the main camera).
    pub looks: Vec<Vec<MirrorLook>>,
}

/// The [`PassPlan`] of this frame; `None` when nothing was planned.
#[derive(Resource, Default)]
pub(crate) struct FramePasses(pub Option<PassPlan>);

/// What the plugin draws of `plan` (see the module docs).
pub(crate) fn pass_plan(
    plan: &speculum::plan::Plan,
    mirrors: Vec<PlannedMirror>,
    main: MainView,
    first_layer: usize,
) -> PassPlan {
    let count = plan.passes().len();
    let views = (1..count)
        .map(|p| pass_view(plan, p, &main, first_layer))
        .collect();
    let looks = (0..count)
        .map(|q| {
            let exit = looks_out_of(plan, q, &mirrors);
            mirrors
                .iter()
                .map(|m| mirror_look(plan, q, m, exit))
                .collect()
        })
        .collect();
    PassPlan {
        main,
        mirrors,
        views,
        looks,
    }
}

/// The camera values of reflection pass `pass` of `plan`.
fn pass_view(
    plan: &speculum::plan::Plan,
    pass: usize,
    main: &MainView,
    first_layer: usize,
) -> PassView {
    let p = &plan.passes()[pass];
    let rect = drawn_rect(p.scissor);
    let world_from_view = p.view.inverse();
    PassView {
        order: -(p.depth() as isize),
        invert_culling: p.flips_winding,
        viewport: Viewport {
            physical_position: UVec2::ZERO,
            physical_size: UVec2::new(rect.width, rect.height),
            depth: 0.0..1.0,
        },
        texture_size: texture_size(rect, plan.camera().viewport),
        projection: PassProjection {
            clip_from_view: speculum::crop_to_rect(plan.camera().viewport, rect) * p.projection,
            clip_plane: p.clip_plane.map_or(Vec4::ZERO, |c| c.to_vec4()),
            main: main.projection.clone(),
        },
        transform: Transform::from_matrix(world_from_view),
        global: GlobalTransform::from(Affine3A::from_mat4(world_from_view)),
        layers: main
            .layers
            .union(&RenderLayers::layer(first_layer + pass - 1)),
        marker: PassCamera {
            pass,
            frustum: p.frustum,
        },
    }
}

/// What surface `mirror` shows in pass `pass` of `plan`.
fn mirror_look(
    plan: &speculum::plan::Plan,
    pass: usize,
    mirror: &PlannedMirror,
    exit: Option<Surface>,
) -> MirrorLook {
    let passes = plan.passes();
    let q = &passes[pass];
    let surface = mirror.surface;
    let through = q
        .children
        .iter()
        .copied()
        .find(|&c| passes[c].surface() == Some(surface));
    let occluded = match surface {
        Surface::Mirror(j) => q.occluded_mirrors.contains(&j),
        Surface::Portal(i) => q.occluded_portals.contains(&i),
    };
    MirrorLook {
        through,
        texture_from_world: through.map_or(Mat4::IDENTITY, |c| {
            // A portal's child sees the entry's points where the exit
            // is: the pixel is the parent's (see the module docs).
            let view = match surface {
                Surface::Mirror(_) => passes[c].view,
                Surface::Portal(_) => q.view,
            };
            texture_matrix(
                passes[c].projection * view,
                plan.camera().viewport,
                passes[c].scissor,
            )
        }),
        shown: pass == 0
            || !(q.mirror() == surface.mirror() && surface.mirror().is_some()
                || exit == Some(surface)
                || q.clip_plane
                    .is_some_and(|plane| plane.contains_points(&mirror.polygon))
                || occluded),
    }
}

/// The rectangle a pass with scissor rectangle `scissor` draws: at least
/// one pixel each way (as [`speculum::crop_to_rect`] takes an empty one).
fn drawn_rect(scissor: ScissorRect) -> ScissorRect {
    ScissorRect {
        width: scissor.width.max(1),
        height: scissor.height.max(1),
        ..scissor
    }
}

/// The size of the texture a pass with scissor rectangle `rect` draws
/// into: each side rounded up to a step of a quarter of its power of two
/// (16 pixels up to 64), so that a rectangle that grows or shrinks by a few
/// pixels keeps its texture, and no larger than the viewport's side (nor
/// smaller than the rectangle's). At most 25 % more pixels than the
/// rectangle each way.
///
/// ```text
/// n <= 64: step 16;   n > 64: step 2^(floor(log2 n) - 2)   (65 -> 80, 256 -> 256, 257 -> 320)
/// ```
pub(crate) fn texture_size(rect: ScissorRect, viewport: UVec2) -> UVec2 {
    let side = |n: u32, max: u32| {
        let n = n.max(1);
        let step = if n <= 64 { 16 } else { 1 << (n.ilog2() - 2) };
        n.div_ceil(step).saturating_mul(step).min(max.max(n))
    };
    UVec2::new(side(rect.width, viewport.x), side(rect.height, viewport.y))
}

/// World to the texture coordinates of a pass drawn with `view_proj` into
/// its scissor rectangle `scissor` of a `viewport`-sized image, the
/// rectangle at the top-left corner of a [`texture_size`] texture.
fn texture_matrix(view_proj: Mat4, viewport: UVec2, scissor: ScissorRect) -> Mat4 {
    let rect = drawn_rect(scissor);
    let size = texture_size(rect, viewport).as_vec2();
    let share = Vec3::new(rect.width as f32 / size.x, rect.height as f32 / size.y, 1.0);
    // `None` only for an empty viewport, which a plan's camera never has.
    speculum::projective_texture_matrix_rect(view_proj, viewport, rect, TextureOrigin::TopLeft)
        .map_or(Mat4::IDENTITY, |in_rect| Mat4::from_scale(share) * in_rect)
}

/// The exit portal pass `pass` looks out of, when it is a portal pass
/// ([`PlannedMirror::exit`] of its entry).
fn looks_out_of(
    plan: &speculum::plan::Plan,
    pass: usize,
    mirrors: &[PlannedMirror],
) -> Option<Surface> {
    let entry = plan.passes()[pass].portal()?;
    mirrors
        .iter()
        .find(|m| m.surface == Surface::Portal(entry))
        .and_then(|m| m.exit)
}

#[cfg(test)]
mod tests {
    use std::f32::consts::FRAC_PI_2;

    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    /// A 2 x 2 mirror at z = `z` facing `facing` (+z or -z), as the core's.
    fn square(z: f32, facing: f32) -> speculum::plan::Mirror {
        speculum::plan::Mirror::rectangle(
            Vec3::new(0.0, 0.0, z),
            Vec3::new(0.0, 0.0, facing),
            Vec3::Y,
            Vec2::ONE,
            Vec3::splat(0.9),
        )
        .unwrap()
    }

    /// The corridors' camera: at the origin looking down -z, 90 degrees,
    /// 100 x 100 pixels, reverse Z.
    fn corridor_camera() -> speculum::plan::Camera {
        speculum::plan::Camera::perspective(
            Mat4::IDENTITY,
            FRAC_PI_2,
            0.1,
            f32::INFINITY,
            UVec2::new(100, 100),
            speculum::DepthRange::ReverseZ,
        )
        .unwrap()
    }

    /// The corridor by hand: the eye at the origin looking down -z (90
    /// degrees, 100 x 100 pixels), mirror A at z = -2 facing +z, mirror B
    /// at z = 2 facing -z. The eye sees only A; through A it sees B, and so
    /// on: at 3 bounces the passes are 0, [A], [A, B], [A, B, A].
    fn corridor_plan(bounces: usize) -> speculum::plan::Plan {
        let camera = corridor_camera();
        let mirrors = [square(-2.0, 1.0), square(2.0, -1.0)];
        speculum::plan::build(
            &camera,
            &mirrors,
            bounces,
            &speculum::plan::Budgets::default(),
        )
        .unwrap()
    }

    fn planned(index: u32) -> PlannedMirror {
        PlannedMirror {
            entity: Entity::from_raw_u32(index).unwrap(),
            surface: Surface::Mirror(index as usize - 1),
            exit: None,
            polygon: Vec::new(),
            mesh: Handle::default(),
            transform: GlobalTransform::IDENTITY,
            weight: Vec3::splat(0.9),
            surface_term: Vec3::ZERO,
            material: None,
        }
    }

    /// Each reflection pass's camera: its order is minus its depth, odd
    /// depths flip the winding, it sits at the virtual eye (R_A(0) =
    /// (0, 0, -4); R_B(R_A(0)) = 4 - (-4) = 8; R_A of that = -4 - 8 = -12)
    /// and draws the main camera's layer 0 and its own, 16 + p - 1.
    #[test]
    fn pass_views_of_the_corridor() {
        let plan = corridor_plan(3);
        let passes = pass_plan(&plan, vec![planned(1), planned(2)], MainView::default(), 16);
        assert_eq!(passes.views.len(), 3);
        for (p, eye_z) in [(1, -4.0), (2, 8.0), (3, -12.0)] {
            let v = &passes.views[p - 1];
            assert_eq!(v.marker.pass, p);
            assert_eq!(v.order, -(p as isize));
            assert_eq!(v.invert_culling, p % 2 == 1, "pass {p}");
            let eye = Vec3::new(0.0, 0.0, eye_z);
            assert!(
                close(v.transform.translation, eye),
                "pass {p}: {}",
                v.transform.translation
            );
            assert!(close(v.global.translation(), eye));
            assert_eq!(v.layers, RenderLayers::from_layers(&[0, 16 + p - 1]));
        }
        // A covers NDC [-0.5, 0.5] (1 unit at distance 2, tan 45 = 1):
        // pixels 25 to 75, give or take the scissor's rounding outwards;
        // the pass draws them at its texture's corner, a texture of 64 x 64
        // (50 rounded up to a step of 16).
        let scissor = plan.passes()[1].scissor;
        assert!(scissor.x.abs_diff(25) <= 1 && scissor.y.abs_diff(25) <= 1);
        let first = &passes.views[0];
        let size = first.viewport.physical_size;
        assert_eq!(first.viewport.physical_position, UVec2::ZERO);
        assert_eq!(size, UVec2::new(scissor.width, scissor.height));
        assert!(
            size.x.abs_diff(50) <= 2 && size.y.abs_diff(50) <= 2,
            "{size}"
        );
        assert_eq!(first.texture_size, UVec2::new(64, 64));
    }

    /// Texture sides by hand: steps of 16 up to 64, then a quarter of the
    /// power of two below; never past the viewport, never below the side.
    #[test]
    fn texture_sizes() {
        let side = |n: u32, max: u32| {
            let rect = ScissorRect {
                x: 0,
                y: 0,
                width: n,
                height: 1,
            };
            texture_size(rect, UVec2::new(max, 1000)).x
        };
        for (n, want) in [
            (0, 16),
            (1, 16),
            (16, 16),
            (17, 32),
            (50, 64),
            (64, 64),
            (65, 80),
            (129, 160),
            (256, 256),
            (257, 320),
            (1000, 1024),
        ] {
            assert_eq!(side(n, 4096), want, "side {n}");
        }
        assert_eq!(side(719, 720), 720, "the viewport's side caps it");
        assert_eq!(side(1280, 1280), 1280);
        assert_eq!(side(300, 200), 300, "never below the rectangle");
        for n in 1..3000 {
            let t = side(n, 4096);
            assert!(t >= n && t <= n + n / 4 + 16, "{n} -> {t}");
        }
    }

    /// The main camera's look into its first surface maps `point` to where
    /// pass 1 drew screen pixel `pixel`.
    fn assert_texel(passes: &PassPlan, plan: &speculum::plan::Plan, point: Vec3, pixel: Vec2) {
        let t = passes.looks[0][0].texture_from_world * point.extend(1.0);
        let want = texel(plan.passes()[1].scissor, plan.camera().viewport, pixel);
        let got = Vec2::new(t.x / t.w, t.y / t.w);
        assert!((got - want).abs().max_element() < 1e-5, "{got} {want}");
    }

    /// The texel a pass with scissor `scissor` drew screen pixel `p` at,
    /// in its texture's [0, 1] coordinates (the rectangle at the corner).
    fn texel(scissor: ScissorRect, viewport: UVec2, p: Vec2) -> Vec2 {
        let size = texture_size(scissor, viewport).as_vec2();
        (p - Vec2::new(scissor.x as f32, scissor.y as f32)) / size
    }

    /// Which pass each mirror shows where: the main pass sees pass 1 in A
    /// and none in B (behind the eye); pass 1 = [A] draws B (showing pass
    /// 2) but not its own A; pass 2 = [A, B] draws A (showing pass 3) but
    /// not B; pass 3 = [A, B, A] draws B, black: a fourth bounce is past
    /// the limit.
    #[test]
    fn mirror_looks_of_the_corridor() {
        let plan = corridor_plan(3);
        let passes = pass_plan(&plan, vec![planned(1), planned(2)], MainView::default(), 16);
        let through = |q: usize| -> Vec<(Option<usize>, bool)> {
            passes.looks[q]
                .iter()
                .map(|l| (l.through, l.shown))
                .collect()
        };
        assert_eq!(through(0), [(Some(1), true), (None, true)]);
        assert_eq!(through(1), [(None, false), (Some(2), true)]);
        assert_eq!(through(2), [(Some(3), true), (None, false)]);
        assert_eq!(through(3), [(None, false), (None, true)]);
        assert_eq!(passes.looks[0][1].texture_from_world, Mat4::IDENTITY);
    }

    /// The main camera's look into A maps a point of A to where pass 1 drew
    /// it. By hand: (0.5, 0.5, -2) on A reflects to (0.5, 0.5, -2) in pass
    /// 1's view space (V = I, R_A: z -> -4 - z), NDC (0.5 / 2, 0.5 / 2) =
    /// (0.25, 0.25) at 90 degrees, screen pixel (62.5, 37.5) with y down;
    /// in pass 1's texture that pixel is at its scissor's corner plus
    /// (62.5 - x, 37.5 - y).
    #[test]
    fn texture_coordinates_through_a() {
        let plan = corridor_plan(1);
        let passes = pass_plan(&plan, vec![planned(1), planned(2)], MainView::default(), 16);
        assert_texel(
            &passes,
            &plan,
            Vec3::new(0.5, 0.5, -2.0),
            Vec2::new(62.5, 37.5),
        );
    }

    /// The corridor's squares as portals, A (z = -2, facing +z) leading to
    /// B (z = 2, facing -z) and back, at 2 bounces: passes 0, [A], [A, A]
    /// (through A the eye comes out of B going -z and sees A again). The
    /// main camera's look into A maps (0.5, 0.5, -2) to the pixel the main
    /// camera sees it at, as for a mirror: pixel (62.5, 37.5) (pass 1's own
    /// view, its eye at z = 4, would put it at 0.5 / 6 of the half width:
    /// pixel 54.2). Pass 1 hides its copy of B (the exit it looks out
    /// of, in its near plane) and shows A, which shows pass 2.
    #[test]
    fn portal_looks_of_the_corridor() {
        let camera = corridor_camera();
        let portal = |z: f32, facing: f32, to| {
            speculum::plan::Portal::rectangle(
                Vec3::new(0.0, 0.0, z),
                Vec3::new(0.0, 0.0, facing),
                Vec3::Y,
                Vec2::ONE,
                Vec3::ONE,
                to,
            )
            .unwrap()
        };
        let portals = [portal(-2.0, 1.0, 1), portal(2.0, -1.0, 0)];
        let world = speculum::plan::World {
            portals: &portals,
            ..speculum::plan::World::default()
        };
        let plan =
            speculum::plan::build_world(&camera, &world, 2, &speculum::plan::Budgets::default())
                .unwrap();
        let surfaces = (0..2)
            .map(|i| PlannedMirror {
                surface: Surface::Portal(i),
                exit: Some(Surface::Portal(1 - i)),
                polygon: portals[i].vertices().to_vec(),
                ..planned(i as u32 + 1)
            })
            .collect();
        let passes = pass_plan(&plan, surfaces, MainView::default(), 16);
        assert_eq!(passes.views.len(), 2);
        assert_texel(
            &passes,
            &plan,
            Vec3::new(0.5, 0.5, -2.0),
            Vec2::new(62.5, 37.5),
        );
        let through = |q: usize| -> Vec<(Option<usize>, bool)> {
            passes.looks[q]
                .iter()
                .map(|l| (l.through, l.shown))
                .collect()
        };
        assert_eq!(through(0), [(Some(1), true), (None, true)]);
        assert_eq!(through(1), [(Some(2), true), (None, false)]);
        assert_eq!(through(2), [(None, true), (None, false)]);
    }
}
