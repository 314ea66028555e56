//! The portals: each a rectangle (the mirror rectangle's rules, no
//! `vertices`), then the links by `id` (unique, non-empty; `to` another
//! portal's id, near misses suggested; the same `half_size` as its exit).

use crate::error::fmt_vec;
use crate::format::PortalDesc;
use crate::glam::{Vec2, Vec3};
use crate::scene::Portal;

use super::context::{Ctx, R};
use super::shape::resolve_rectangle;

/// The portals: each a rectangle, then the links by `id` (see the module
/// docs).
pub(super) fn resolve_portals(cx: &Ctx, descs: &[PortalDesc]) -> R<Vec<Portal>> {
    let mut portals = Vec::with_capacity(descs.len());
    for (i, p) in descs.iter().enumerate() {
        let path = format!("portals[{i}]");
        if p.vertices.is_some() {
            return cx.err(
                format!("{path}.vertices"),
                "a portal is a rectangle (center, normal, up, half_size); `vertices` are for \
                 mirrors only",
            );
        }
        if p.id.is_empty() {
            return cx.err(format!("{path}.id"), "must not be empty");
        }
        if let Some(first) = descs[..i].iter().position(|q| q.id == p.id) {
            return cx.err(
                format!("{path}.id"),
                format!("\"{}\" is already the id of portals[{first}]", p.id),
            );
        }
        let center = cx.finite3(&format!("{path}.center"), p.center)?;
        resolve_rectangle(cx, &path, center, p.normal, p.up, p.half_size)?;
        let Some(rectangle) = speculum::Rectangle::new(
            center,
            Vec3::from_array(p.normal),
            Vec3::from_array(p.up),
            Vec2::from_array(p.half_size),
        ) else {
            return cx.err(path, "the rectangle's corners are not finite numbers");
        };
        let transmittance = match p.transmittance {
            Some(t) => cx.color(&format!("{path}.transmittance"), t)?,
            None => Vec3::ONE,
        };
        portals.push(Portal {
            id: p.id.clone(),
            rectangle,
            vertices: rectangle.corners(),
            transmittance,
            to: 0,
        });
    }
    let ids: Vec<&str> = descs.iter().map(|p| p.id.as_str()).collect();
    for (i, p) in descs.iter().enumerate() {
        let field = format!("portals[{i}].to");
        let Some(to) = ids.iter().position(|id| *id == p.to) else {
            let near = match crate::wording::nearest(&p.to, &ids) {
                Some(near) => format!(" (did you mean \"{near}\"?)"),
                None => String::new(),
            };
            let known = ids
                .iter()
                .map(|id| format!("\"{id}\""))
                .collect::<Vec<_>>()
                .join(", ");
            return cx.err(
                field,
                format!(
                    "names no portal: \"{}\"{near}; the portals are {known}",
                    p.to
                ),
            );
        };
        if to == i {
            return cx.err(
                field,
                format!(
                    "is the portal's own id \"{}\"; a portal leads to another",
                    p.id
                ),
            );
        }
        if descs[to].half_size != p.half_size {
            return cx.err(
                format!("portals[{i}].half_size"),
                format!(
                    "must equal the half_size of its exit portals[{to}] (\"{}\", {}): a portal \
                     does not scale, got {}",
                    descs[to].id,
                    fmt_vec(&descs[to].half_size),
                    fmt_vec(&p.half_size)
                ),
            );
        }
        portals[i].to = to;
    }
    Ok(portals)
}
