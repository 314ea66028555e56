//! Validation: [`SceneDesc::resolve`] checks every rule of the scene format
//! and builds the resolved [`Scene`].
//!
//! Rules (each failure names the field's path):
//!
//! - every number finite (`1e39` overflows `f32` to infinity and is rejected);
//! - `camera`: `target != eye`; `up` non-zero and not parallel to
//!   `target - eye`; `0 < fov_y_deg < 180`; `0 < near < far`;
//!   `1 <= width, height <= MAX_IMAGE_SIZE`;
//! - colours (`background`, `color`, `reflectance`) in `[0, 1]`;
//! - `max_bounces <= MAX_BOUNCES`;
//! - `light` required with `"lambert"`; `direction_to_light` non-zero;
//!   `ambient` in `[0, 1]`;
//! - objects: the fields of their kind and no others; sizes, radii and
//!   scales positive; mesh files (OBJ, glTF) that exist and parse, and
//!   whose glTF primitives are triangles with in-range accessors and
//!   indices; `color` required for box, sphere and OBJ mesh (a glTF mesh
//!   without it takes its first primitive's base colour factor);
//! - every file the scene names: a regular file within the
//!   [`Limits`](crate::limits::Limits), checked before it is read or decoded;
//! - sphere mirrors: `radius` positive, `reflectance` in `[0, 1]`;
//! - water: the rectangle rules of mirrors (normal non-zero, `up` not
//!   parallel to it, `half_size` positive), `ior` finite and positive,
//!   `transmittance` in `[0, 1]`;
//! - mirrors: exactly one of the two forms; rectangle normal non-zero, `up`
//!   not parallel to it, `half_size` positive; polygon (or the rectangle's
//!   corners) planar and convex, as [`SceneMirror::polygon_plane`] (the core's
//!   `speculum::convex_polygon_plane`) checks it (at most
//!   `speculum::MAX_POLYGON_VERTICES` vertices, tolerances
//!   `speculum::PLANARITY_TOLERANCE` and `speculum::CONVEXITY_TOLERANCE`),
//!   so that the planner keeps every mirror; the mirror's `normal` is that
//!   plane's normal; `roughness` in `[0, 1]` (planar mirrors only);
//! - mirror `surface`: exactly one of `color` (in `[0, 1]`) and `texture`
//!   (an 8-bit RGB or RGBA PNG that exists, relative to the scene file's
//!   folder), `mix` in `[0, 1]`;
//! - portals: the rectangle rules of mirrors, no `vertices`; `id` non-empty
//!   and unique among portals; `to` the `id` of another portal (a near miss
//!   is suggested), whose `half_size` is the same; `transmittance` in
//!   `[0, 1]`.
//!
//! "Parallel" means the sine of the angle between the two vectors is at most
//! [`PARALLEL_TOLERANCE`].

use std::cell::RefCell;
use std::path::Path;
use std::sync::Arc;

mod context;
mod portals;
mod shape;

use crate::error::{SceneError, fmt_num, fmt_vec};
use crate::format::{
    CameraDesc, LightDesc, MirrorDesc, ObjectDesc, ObjectKind, ScaleDesc, SceneDesc, ShadingDesc,
    SurfaceDesc,
};
use crate::glam::Vec3;
use crate::gltf_mesh::load_gltf;
use crate::limits::{Budget, Limits, MAX_IMAGE_SIZE};
use crate::mesh::{MeshError, Transform, is_gltf, load_obj};
use crate::scene::{
    Light, Object, Scene, SceneCamera, SceneMirror, Shading, Shape, SphereMirror, Water,
};
use crate::surface::{Surface, SurfaceBase, Texture, TextureError};
pub use context::PARALLEL_TOLERANCE;
use context::{Ctx, R, sin_angle};
use portals::resolve_portals;
use shape::{check_polygon, resolve_rectangle};

/// The largest `max_bounces` a scene may ask for: the planner's work grows
/// exponentially with it, and the tracer's linearly.
pub const MAX_BOUNCES: u32 = 1024;

impl SceneDesc {
    /// Validates the description and resolves its geometry. Mesh paths are
    /// resolved relative to `base_dir`; `source` names the scene in errors.
    /// The files it names are read within [`Limits::DEFAULT`].
    pub fn resolve(&self, source: &str, base_dir: &Path) -> Result<Scene, SceneError> {
        self.resolve_with_limits(source, base_dir, &Limits::DEFAULT)
    }

    /// [`resolve`](Self::resolve), reading the files the scene names
    /// (meshes, textures) within `limits`.
    pub fn resolve_with_limits(
        &self,
        source: &str,
        base_dir: &Path,
        limits: &Limits,
    ) -> Result<Scene, SceneError> {
        let cx = Ctx {
            source,
            budget: RefCell::new(Budget::new(limits)),
        };
        let camera = resolve_camera(&cx, &self.camera)?;
        let background = cx.color("background", self.background)?;
        if self.max_bounces > MAX_BOUNCES {
            return cx.err(
                "max_bounces",
                format!("must be at most {MAX_BOUNCES}, got {}", self.max_bounces),
            );
        }
        let light = self
            .light
            .as_ref()
            .map(|l| resolve_light(&cx, l))
            .transpose()?;
        let shading = match (self.shading, light) {
            (ShadingDesc::Unlit, _) => Shading::Unlit,
            (ShadingDesc::Lambert, Some(light)) => Shading::Lambert(light),
            (ShadingDesc::Lambert, None) => {
                return cx.err("light", "is required with \"lambert\" shading");
            }
        };
        let mut objects = Vec::new();
        let mut sphere_mirrors = Vec::new();
        let mut water = Vec::new();
        for (i, o) in self.objects.iter().enumerate() {
            match resolve_object(&cx, &format!("objects[{i}]"), o, base_dir)? {
                Resolved::Object(object) => objects.push(object),
                Resolved::SphereMirror(sphere) => sphere_mirrors.push(sphere),
                Resolved::Water(w) => water.push(w),
            }
        }
        let mirrors = self
            .mirrors
            .iter()
            .enumerate()
            .map(|(i, m)| resolve_mirror(&cx, &format!("mirrors[{i}]"), m, base_dir))
            .collect::<R<Vec<_>>>()?;
        let portals = resolve_portals(&cx, &self.portals)?;
        Ok(Scene {
            source: source.to_owned(),
            camera,
            background,
            max_bounces: self.max_bounces,
            shading,
            objects,
            mirrors,
            sphere_mirrors,
            water,
            portals,
        })
    }
}

fn resolve_camera(cx: &Ctx, c: &CameraDesc) -> R<SceneCamera> {
    let eye = cx.finite3("camera.eye", c.eye)?;
    let target = cx.finite3("camera.target", c.target)?;
    let up_unit = cx.nonzero("camera.up", c.up)?;
    let Some(forward) = (target.as_dvec3() - eye.as_dvec3())
        .try_normalize()
        .map(|n| n.as_vec3())
    else {
        return cx.err(
            "camera.target",
            format!("must differ from camera.eye, both are {}", fmt_vec(&c.eye)),
        );
    };
    if sin_angle(forward, up_unit) <= PARALLEL_TOLERANCE {
        return cx.err(
            "camera.up",
            format!(
                "must not be parallel to the view direction (target - eye), got up {} and direction {}",
                fmt_vec(&c.up),
                fmt_vec(&forward.to_array())
            ),
        );
    }
    // The renderers build the view in f32 (speculum::look_at): an eye and
    // target so far apart that their difference overflows f32 cannot be.
    if speculum::look_at(eye, target, Vec3::from_array(c.up)).is_none() {
        return cx.err(
            "camera.target",
            format!(
                "the view from {} to {} cannot be built in f32: the coordinates are too large",
                fmt_vec(&c.eye),
                fmt_vec(&c.target)
            ),
        );
    }
    let fov = cx.finite("camera.fov_y_deg", c.fov_y_deg)?;
    if !(fov > 0.0 && fov < 180.0) {
        return cx.err(
            "camera.fov_y_deg",
            format!(
                "must be between 0 and 180 degrees (exclusive), got {}",
                fmt_num(fov)
            ),
        );
    }
    let near = cx.finite("camera.near", c.near)?;
    let far = cx.finite("camera.far", c.far)?;
    if near <= 0.0 {
        return cx.err(
            "camera.near",
            format!("must be positive, got {}", fmt_num(near)),
        );
    }
    if far <= near {
        return cx.err(
            "camera.far",
            format!(
                "must be greater than camera.near = {}, got {}",
                fmt_num(near),
                fmt_num(far)
            ),
        );
    }
    for (name, v) in [("camera.width", c.width), ("camera.height", c.height)] {
        if !(1..=MAX_IMAGE_SIZE).contains(&v) {
            return cx.err(
                name,
                format!("must be between 1 and {MAX_IMAGE_SIZE} pixels, got {v}"),
            );
        }
    }
    Ok(SceneCamera {
        eye,
        target,
        up: Vec3::from_array(c.up),
        fov_y_deg: fov,
        near,
        far,
        width: c.width,
        height: c.height,
    })
}

fn resolve_light(cx: &Ctx, l: &LightDesc) -> R<Light> {
    Ok(Light {
        direction_to_light: cx.nonzero("light.direction_to_light", l.direction_to_light)?,
        ambient: cx.unit_fraction("light.ambient", l.ambient)?,
    })
}

/// One entry of the file's `objects`, resolved.
enum Resolved {
    Object(Object),
    SphereMirror(SphereMirror),
    Water(Water),
}

fn resolve_object(cx: &Ctx, path: &str, o: &ObjectDesc, base_dir: &Path) -> R<Resolved> {
    let kind_name = o.kind.name();
    let allowed = o.kind.fields();
    let present = [
        ("color", o.color.is_some()),
        ("center", o.center.is_some()),
        ("half_extents", o.half_extents.is_some()),
        ("radius", o.radius.is_some()),
        ("path", o.path.is_some()),
        ("transform", o.transform.is_some()),
        ("reflectance", o.reflectance.is_some()),
        ("concave", o.concave.is_some()),
        ("normal", o.normal.is_some()),
        ("up", o.up.is_some()),
        ("half_size", o.half_size.is_some()),
        ("ior", o.ior.is_some()),
        ("transmittance", o.transmittance.is_some()),
    ];
    for (field, is_present) in present {
        if is_present && !allowed.contains(&field) {
            let near = match crate::wording::nearest(field, allowed) {
                Some(near) => format!(" (did you mean `{near}`?)"),
                None => String::new(),
            };
            return cx.err(
                format!("{path}.{field}"),
                format!(
                    "is not a field of a {kind_name}{near} (a {kind_name} has {})",
                    allowed.join(", ")
                ),
            );
        }
    }
    let missing = |field: &str| {
        SceneError::invalid(
            cx.source,
            path,
            format!("a {kind_name} needs the field `{field}`"),
        )
    };
    let center = || -> R<Vec3> {
        cx.finite3(
            &format!("{path}.center"),
            o.center.ok_or_else(|| missing("center"))?,
        )
    };
    let radius = || -> R<f32> {
        let radius_path = format!("{path}.radius");
        let radius = cx.finite(&radius_path, o.radius.ok_or_else(|| missing("radius"))?)?;
        if radius <= 0.0 {
            return cx.err(
                radius_path,
                format!("must be positive, got {}", fmt_num(radius)),
            );
        }
        Ok(radius)
    };
    let color = || -> R<Vec3> {
        cx.color(
            &format!("{path}.color"),
            o.color.ok_or_else(|| missing("color"))?,
        )
    };
    let shape = match o.kind {
        ObjectKind::Box => {
            let color = color()?;
            let center = center()?;
            let half = o.half_extents.ok_or_else(|| missing("half_extents"))?;
            let half_extents = cx.positive3(&format!("{path}.half_extents"), half)?;
            (
                color,
                Shape::Box {
                    center,
                    half_extents,
                },
            )
        }
        ObjectKind::Sphere => {
            let color = color()?;
            let center = center()?;
            let radius = radius()?;
            (color, Shape::Sphere { center, radius })
        }
        ObjectKind::Mesh => {
            let file = o.path.as_deref().ok_or_else(|| missing("path"))?;
            let resolved = base_dir.join(file);
            // An OBJ has no colour of its own: the scene must give one.
            let color = match o.color {
                Some(_) => Some(color()?),
                None if is_gltf(&resolved) => None,
                None => return Err(missing("color")),
            };
            let transform = resolve_transform(cx, path, o)?;
            let field = format!("{path}.path");
            let budget = &mut cx.budget.borrow_mut();
            let loaded = if is_gltf(&resolved) {
                load_gltf(&resolved, &transform, budget).map(|g| (g.mesh, Some(g.base_color)))
            } else {
                load_obj(&resolved, &transform, budget).map(|mesh| (mesh, None))
            };
            let (mesh, model_color) = loaded.map_err(|e| match e {
                MeshError::File(file, e) => SceneError::refused(cx.source, &field, &file, e),
                MeshError::Invalid(m) => SceneError::invalid(cx.source, &field, m),
            })?;
            // The scene's colour wins over the model's.
            let color = match (color, model_color) {
                (Some(c), _) | (None, Some(c)) => c,
                (None, None) => return Err(missing("color")),
            };
            (color, Shape::Mesh(mesh))
        }
        ObjectKind::SphereMirror => {
            let center = center()?;
            let radius = radius()?;
            let reflectance = cx.color(
                &format!("{path}.reflectance"),
                o.reflectance.ok_or_else(|| missing("reflectance"))?,
            )?;
            return Ok(Resolved::SphereMirror(SphereMirror {
                center,
                radius,
                reflectance,
                concave: o.concave.unwrap_or(false),
            }));
        }
        ObjectKind::Water => {
            let center = center()?;
            let normal = o.normal.ok_or_else(|| missing("normal"))?;
            let up = o.up.ok_or_else(|| missing("up"))?;
            let half_size = o.half_size.ok_or_else(|| missing("half_size"))?;
            let ior_path = format!("{path}.ior");
            let ior = cx.finite(&ior_path, o.ior.ok_or_else(|| missing("ior"))?)?;
            if ior <= 0.0 {
                return cx.err(ior_path, format!("must be positive, got {}", fmt_num(ior)));
            }
            let transmittance = cx.color(
                &format!("{path}.transmittance"),
                o.transmittance.ok_or_else(|| missing("transmittance"))?,
            )?;
            let (corners, normal, _) = resolve_rectangle(cx, path, center, normal, up, half_size)?;
            return Ok(Resolved::Water(Water {
                center,
                vertices: corners,
                normal,
                ior,
                transmittance,
            }));
        }
    };
    Ok(Resolved::Object(Object {
        color: shape.0,
        shape: shape.1,
    }))
}

fn resolve_transform(cx: &Ctx, path: &str, o: &ObjectDesc) -> R<Transform> {
    let t = o.transform.clone().unwrap_or_default();
    let translation = match t.translation {
        Some(v) => cx.finite3(&format!("{path}.transform.translation"), v)?,
        None => Vec3::ZERO,
    };
    let rotation_deg = match t.rotation_deg {
        Some(v) => cx.finite3(&format!("{path}.transform.rotation_deg"), v)?,
        None => Vec3::ZERO,
    };
    let scale_path = format!("{path}.transform.scale");
    let scale = match t.scale {
        None => Vec3::ONE,
        Some(ScaleDesc::Uniform(s)) => {
            cx.finite(&scale_path, s)?;
            if s <= 0.0 {
                return cx.err(scale_path, format!("must be positive, got {}", fmt_num(s)));
            }
            Vec3::splat(s)
        }
        Some(ScaleDesc::PerAxis(v)) => cx.positive3(&scale_path, v)?,
    };
    Ok(Transform {
        translation,
        rotation_deg,
        scale,
    })
}

fn resolve_mirror(cx: &Ctx, path: &str, m: &MirrorDesc, base_dir: &Path) -> R<SceneMirror> {
    let mut mirror = resolve_mirror_shape(cx, path, m)?;
    if let Some(t) = m.magnify {
        mirror.magnify = resolve_magnify(cx, path, t, &mirror.vertices)?;
    }
    if let Some(r) = m.roughness {
        mirror.roughness = cx.unit_fraction(&format!("{path}.roughness"), r)?;
    }
    if let Some(desc) = &m.surface {
        mirror.surface = Some(resolve_surface(cx, path, desc, &mirror, base_dir)?);
    }
    Ok(mirror)
}

/// `magnify`: finite, and at most the polygon's extent in size (the core's
/// [`speculum::max_magnify`], the bound `plan::Mirror::with_magnify` keeps).
fn resolve_magnify(cx: &Ctx, path: &str, t: f32, vertices: &[Vec3]) -> R<f32> {
    let field = format!("{path}.magnify");
    cx.finite(&field, t)?;
    let limit = speculum::max_magnify(vertices);
    if t.abs() > limit {
        return cx.err(
            field,
            format!(
                "must be at most the mirror's extent (the largest distance of a vertex from its \
                 centroid, {}) in size, got {}",
                fmt_num(limit),
                fmt_num(t)
            ),
        );
    }
    Ok(t)
}

fn resolve_surface(
    cx: &Ctx,
    path: &str,
    s: &SurfaceDesc,
    mirror: &SceneMirror,
    base_dir: &Path,
) -> R<Surface> {
    let spath = format!("{path}.surface");
    let mix = cx.unit_fraction(&format!("{spath}.mix"), s.mix)?;
    let base = match (&s.color, &s.texture) {
        (Some(_), Some(_)) => {
            return cx.err(
                format!("{spath}.texture"),
                "a surface has either a `color` or a `texture`, not both",
            );
        }
        (None, None) => {
            return cx.err(&spath, "a surface needs a `color` or a `texture`");
        }
        (Some(c), None) => SurfaceBase::Color(cx.color(&format!("{spath}.color"), *c)?),
        (None, Some(file)) => {
            let field = format!("{spath}.texture");
            let texture = Texture::load_within(&base_dir.join(file), &mut cx.budget.borrow_mut())
                .map_err(|e| match e {
                TextureError::File { file, error } => {
                    SceneError::refused(cx.source, &field, &file, error)
                }
                TextureError::Invalid(m) => SceneError::invalid(cx.source, &field, m),
            })?;
            SurfaceBase::Texture(Arc::new(texture))
        }
    };
    match Surface::new(base, mix, &mirror.vertices, mirror.normal) {
        Some(surface) => Ok(surface),
        None => cx.err(spath, "the mirror's texture frame is degenerate"),
    }
}

fn resolve_mirror_shape(cx: &Ctx, path: &str, m: &MirrorDesc) -> R<SceneMirror> {
    let reflectance = cx.color(&format!("{path}.reflectance"), m.reflectance)?;
    let rect_fields = [
        ("center", m.center.is_some()),
        ("normal", m.normal.is_some()),
        ("up", m.up.is_some()),
        ("half_size", m.half_size.is_some()),
    ];
    let any_rect = rect_fields.iter().any(|(_, p)| *p);
    match (&m.vertices, any_rect) {
        (Some(_), true) => {
            let field = rect_fields
                .iter()
                .find(|(_, p)| *p)
                .map_or("center", |(f, _)| *f);
            cx.err(
                format!("{path}.{field}"),
                "a mirror is either a rectangle (center, normal, up, half_size) or a polygon (vertices), \
                 not both",
            )
        }
        (Some(vertices), false) => {
            let vpath = format!("{path}.vertices");
            let mut points = Vec::with_capacity(vertices.len());
            for (i, v) in vertices.iter().enumerate() {
                points.push(cx.finite3(&format!("{vpath}[{i}]"), *v)?);
            }
            let plane = check_polygon(cx, &vpath, &points)?;
            Ok(SceneMirror {
                vertices: points,
                normal: plane.normal,
                reflectance,
                surface: None,
                magnify: 0.0,
                roughness: 0.0,
            })
        }
        (None, _) => {
            if let Some((field, _)) = rect_fields.iter().find(|(_, p)| !*p) {
                return cx.err(
                    path,
                    format!(
                        "a rectangle mirror needs the field `{field}` (or give `vertices` for a polygon mirror)"
                    ),
                );
            }
            // All four are present here.
            let (Some(c), Some(nrm), Some(up), Some(hs)) = (m.center, m.normal, m.up, m.half_size)
            else {
                return cx.err(
                    path,
                    "a rectangle mirror needs center, normal, up and half_size",
                );
            };
            let center = cx.finite3(&format!("{path}.center"), c)?;
            let (corners, _, plane) = resolve_rectangle(cx, path, center, nrm, up, hs)?;
            Ok(SceneMirror {
                vertices: corners.to_vec(),
                normal: plane.normal,
                reflectance,
                surface: None,
                magnify: 0.0,
                roughness: 0.0,
            })
        }
    }
}
