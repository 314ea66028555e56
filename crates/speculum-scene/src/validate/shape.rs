//! The planar shapes of mirrors, portals and water: a convex polygon, checked
//! as the planner checks it, and the rectangle form (centre, normal, up,
//! half size).

use crate::error::fmt_vec;
use crate::glam::{Vec2, Vec3};
use crate::scene::SceneMirror;

use super::context::{Ctx, PARALLEL_TOLERANCE, R, sin_angle};

/// A mirror polygon, checked by [`SceneMirror::polygon_plane`] (the core's
/// `speculum::convex_polygon_plane`, the planner's own check, so that it
/// takes every mirror and mirror indices stay the file's): its plane, or an
/// error at the vertex to blame (`speculum::PolygonError::vertex`, the one
/// the planner's message names).
pub(super) fn check_polygon(cx: &Ctx, vpath: &str, points: &[Vec3]) -> R<speculum::Plane> {
    use speculum::PolygonError as E;
    let n = points.len();
    let err = match SceneMirror::polygon_plane(points) {
        Ok(plane) => return Ok(plane),
        Err(err) => err,
    };
    let message = match err {
        E::TooFewVertices => format!("a polygon needs at least 3 vertices, got {n}"),
        E::TooManyVertices => format!(
            "a polygon may have at most {} vertices, got {n}",
            speculum::MAX_POLYGON_VERTICES
        ),
        E::NonFinite { .. } => "must be finite numbers".to_owned(),
        E::Degenerate => {
            "the polygon has (almost) no area: its vertices coincide or lie on one line".to_owned()
        }
        E::NonPlanar { .. } => format!(
            "the polygon is not planar: this vertex is off the plane of the others by more than \
             {:e} x the polygon's size",
            speculum::PLANARITY_TOLERANCE
        ),
        E::NonConvex {
            vertex,
            edge,
            index,
        } if vertex != edge => format!(
            "the polygon is not convex: the corner at this vertex turns the wrong way (vertex \
             {index} lies outside the edge from vertex {edge} to this one; the vertices must run \
             counter-clockwise around a convex polygon, seen from its reflecting side)"
        ),
        E::NonConvex { vertex, index, .. } => format!(
            "the polygon is not convex: it winds around more than once (vertex {index} lies \
             outside the edge from this vertex to vertex {})",
            (vertex + 1) % n
        ),
    };
    // The vertex the core blames, the one the planner's message names.
    match err.vertex() {
        Some(i) => cx.err(format!("{vpath}[{i}]"), message),
        None => cx.err(vpath, message),
    }
}

/// The rectangle form shared by mirrors, portals and water: its corners (the mirror
/// rule), the file's normal made unit and the corners' plane
/// ([`SceneMirror::polygon_plane`]), or an error naming the field.
pub(super) fn resolve_rectangle(
    cx: &Ctx,
    path: &str,
    center: Vec3,
    nrm: [f32; 3],
    up: [f32; 3],
    hs: [f32; 2],
) -> R<([Vec3; 4], Vec3, speculum::Plane)> {
    let normal = cx.nonzero(&format!("{path}.normal"), nrm)?;
    let up_unit = cx.nonzero(&format!("{path}.up"), up)?;
    if sin_angle(normal, up_unit) <= PARALLEL_TOLERANCE {
        return cx.err(
            format!("{path}.up"),
            format!(
                "must not be parallel to the normal, got up {} and normal {}",
                fmt_vec(&up),
                fmt_vec(&nrm)
            ),
        );
    }
    let hpath = format!("{path}.half_size");
    if !hs.iter().all(|c| c.is_finite()) {
        return cx.err(
            hpath,
            format!("must be finite numbers, got {}", fmt_vec(&hs)),
        );
    }
    if !hs.iter().all(|c| *c > 0.0) {
        return cx.err(hpath, format!("must be positive, got {}", fmt_vec(&hs)));
    }
    // The file's normal and up as written: speculum::rectangle_corners makes
    // them unit robustly, as plan::Mirror::rectangle does for a library user.
    let Some(corners) = SceneMirror::rectangle_corners(
        center,
        Vec3::from_array(nrm),
        Vec3::from_array(up),
        Vec2::from_array(hs),
    ) else {
        return cx.err(path, "the rectangle's corners are not finite numbers");
    };
    let plane = check_polygon(cx, path, &corners)?;
    Ok((corners, normal, plane))
}
