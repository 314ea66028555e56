//! The legend panel at the right of the page: the title, the scene and
//! view, a key to every symbol drawn, the plan's pass and pruning counts,
//! the mirrors' reflectances and the portals' exits and transmittances.
//!
//! ```text
//! width    legend_width(page width) = floor(clamp(0.3 width, 0, 250)) px; none under 80
//! rows     top to bottom, each skipped (but still advancing) once below the page's
//!          bottom - 8 px; the mirror list ends with "... n more" when it runs out
//! ```

use speculum::plan::Surface;
use speculum_scene::SurfaceId;
use speculum_scene::glam::{Vec2, Vec3};

use crate::canvas::Canvas;
use crate::diagram::{PassMark, legend_width};
use crate::label::{eye_label, roughness_label};
use crate::options::Mode;
use crate::palette::{
    GRAY, INK, PORTAL, PRUNED, RAY, RAY_FAINT, REFLECTION_POINT, ROUGH, VIRTUAL, WATER, WHITE,
    depth_color, mirror_color, with_alpha,
};
use crate::sheet::Sheet;

/// The legend: the last layer.
pub(crate) fn legend(cv: &mut Canvas<'_>, s: &Sheet<'_>) {
    let (d, width, height) = (s.d, s.width, s.height);
    let lw = legend_width(width);
    if lw < 80.0 {
        return;
    }
    let x0 = width as f32 - lw;
    cv.rect(x0, 0.0, lw, height as f32, [242, 242, 236, 255]);
    cv.line(
        Vec2::new(x0 + 0.5, 0.0),
        Vec2::new(x0 + 0.5, height as f32),
        [190, 190, 180, 255],
        1.0,
        None,
    );
    let tx = x0 + 12.0;
    let sx = x0 + 20.0; // symbol centre
    let lx = x0 + 36.0; // text after a symbol
    let mut y = 24.0;
    let bottom = height as f32 - 8.0;
    let title = match d.options.mode {
        Mode::Plan => "Reflection plan",
        Mode::Viewpoint => "Reflection of the viewpoint",
        Mode::Scene => "Reflection of the scene",
    };
    cv.text(title, tx, y, 15.0, INK);
    y += 17.0;
    let source = std::path::Path::new(&d.source)
        .file_name()
        .map_or(d.source.clone(), |f| f.to_string_lossy().into_owned());
    cv.text(&source, tx, y, 11.0, [90, 90, 90, 255]);
    y += 14.0;
    cv.text(d.axis().describe(), tx, y, 11.0, [90, 90, 90, 255]);
    y += 22.0;

    let gray = GRAY;
    let row = |cv: &mut Canvas<'_>, y: &mut f32, s: &str, size: f32| {
        if *y < bottom {
            cv.text(s, lx, *y, size, gray);
        }
        *y += size + 6.0;
    };

    cv.circle(Vec2::new(sx, y - 4.0), 5.0, Some(INK), None);
    row(cv, &mut y, "E  eye, view wedge", 12.0);
    let mut depths: Vec<(usize, usize)> = Vec::new();
    for p in &d.passes {
        match depths.iter_mut().find(|(dd, _)| *dd == p.depth()) {
            Some((_, n)) => *n += 1,
            None => depths.push((p.depth(), 1)),
        }
    }
    depths.sort_unstable();
    if d.options.mode == Mode::Scene {
        depths.clear();
        let symbol = |cv: &mut Canvas<'_>, y: f32| {
            if y < bottom {
                let r = [
                    Vec2::new(sx - 7.0, y - 10.0),
                    Vec2::new(sx + 7.0, y - 10.0),
                    Vec2::new(sx + 7.0, y + 1.0),
                    Vec2::new(sx - 7.0, y + 1.0),
                ];
                cv.stroke(&r, [90, 90, 90, 200], 1.2, Some([3.0, 2.0]), true);
            }
        };
        let name = |s: Surface| match s {
            Surface::Mirror(i) => d.mirrors.get(i).map(|m| m.label.as_str()),
            Surface::Portal(i) => d.portals.get(i).map(|p| p.label.as_str()),
        };
        let names = |portal: bool| -> Vec<&str> {
            d.mirrored
                .iter()
                .filter(|m| matches!(m.surface, Surface::Portal(_)) == portal)
                .filter_map(|m| name(m.surface))
                .collect()
        };
        let (mirrored, through) = (names(false), names(true));
        if !mirrored.is_empty() || through.is_empty() {
            symbol(cv, y);
            let text = format!("scene mirrored in {}", mirrored.join(", "));
            row(cv, &mut y, &text, 12.0);
        }
        if !through.is_empty() {
            symbol(cv, y);
            let text = format!("scene through {}", through.join(", "));
            row(cv, &mut y, &text, 12.0);
        }
    }
    for (depth, n) in &depths {
        if y < bottom {
            cv.circle(
                Vec2::new(sx, y - 4.0),
                4.5,
                Some(with_alpha(depth_color(*depth), 255)),
                None,
            );
        }
        let s = format!(
            "{}  depth {depth}: {n} pass{}",
            eye_label(*depth),
            if *n == 1 { "" } else { "es" }
        );
        row(cv, &mut y, &s, 12.0);
    }
    if y < bottom {
        cv.line(
            Vec2::new(sx - 8.0, y - 4.0),
            Vec2::new(sx + 8.0, y - 4.0),
            with_alpha(mirror_color(Vec3::splat(0.9)), 255),
            5.0,
            None,
        );
        cv.line(
            Vec2::new(sx, y - 4.0),
            Vec2::new(sx, y - 13.0),
            with_alpha(mirror_color(Vec3::splat(0.9)), 255),
            2.5,
            None,
        );
    }
    row(cv, &mut y, "mirror, tick: front", 12.0);
    if d.mirrors.iter().any(|m| m.roughness > 0.0) {
        if y < bottom {
            let (a, b) = (Vec2::new(sx - 8.0, y - 4.0), Vec2::new(sx + 8.0, y - 4.0));
            cv.line(
                a,
                b,
                with_alpha(mirror_color(Vec3::splat(0.9)), 255),
                5.0,
                None,
            );
            cv.zigzag(a, b, 3.0, ROUGH);
        }
        row(cv, &mut y, "rough mirror (GGX roughness)", 12.0);
    }
    if !d.portals.is_empty() {
        let col = with_alpha(PORTAL, 255);
        if y < bottom {
            let (a, b) = (Vec2::new(sx - 8.0, y - 4.0), Vec2::new(sx + 8.0, y - 4.0));
            cv.line(a, b, col, 5.0, None);
            cv.line(a, b, WHITE, 1.2, None);
            cv.line(
                Vec2::new(sx, y - 4.0),
                Vec2::new(sx, y - 13.0),
                col,
                2.5,
                None,
            );
        }
        row(cv, &mut y, "portal [id], tick: front", 12.0);
        if y < bottom {
            let tip = Vec2::new(sx + 9.0, y - 4.0);
            cv.line(
                Vec2::new(sx - 9.0, y - 4.0),
                tip,
                with_alpha(PORTAL, 170),
                1.2,
                Some([6.0, 4.0]),
            );
            cv.fill(
                &[tip, tip + Vec2::new(-9.0, 4.0), tip + Vec2::new(-9.0, -4.0)],
                col,
            );
        }
        row(cv, &mut y, "entry to its exit", 12.0);
    }
    if d.passes.iter().any(PassMark::through_portal) && d.options.mode != Mode::Scene {
        if y < bottom {
            let (c, r) = (Vec2::new(sx, y - 4.0), 6.0);
            cv.fill(
                &[
                    c + Vec2::new(0.0, -r),
                    c + Vec2::new(r, 0.0),
                    c + Vec2::new(0.0, r),
                    c + Vec2::new(-r, 0.0),
                ],
                INK,
            );
        }
        row(cv, &mut y, "eye behind a portal's exit", 12.0);
    }
    if !d.sphere_mirrors.is_empty() {
        let col = with_alpha(mirror_color(Vec3::splat(0.9)), 255);
        if y < bottom {
            cv.circle(Vec2::new(sx, y - 4.0), 5.5, None, Some((col, 2.5, None)));
        }
        row(cv, &mut y, "sphere mirror, ticks: front", 12.0);
        if y < bottom {
            cv.circle(
                Vec2::new(sx - 5.0, y - 4.0),
                2.8,
                Some(with_alpha(REFLECTION_POINT, 255)),
                None,
            );
            cv.circle(
                Vec2::new(sx + 5.0, y - 4.0),
                3.2,
                None,
                Some((with_alpha(VIRTUAL, 255), 1.4, None)),
            );
        }
        row(cv, &mut y, "P reflection point, V virtual", 12.0);
        if y < bottom {
            cv.line(
                Vec2::new(sx - 8.0, y - 4.0),
                Vec2::new(sx + 8.0, y - 4.0),
                with_alpha(VIRTUAL, 150),
                1.0,
                None,
            );
        }
        row(cv, &mut y, "path E-P-X, dashed P-V", 12.0);
    }
    if !d.water.is_empty() {
        if y < bottom {
            cv.line(
                Vec2::new(sx - 8.0, y - 4.0),
                Vec2::new(sx + 8.0, y - 4.0),
                with_alpha(WATER, 255),
                4.0,
                Some([8.0, 3.0]),
            );
        }
        row(cv, &mut y, "water, tick: index 1 side", 12.0);
    }
    if !d.rays.is_empty() {
        if y < bottom {
            cv.line(
                Vec2::new(sx - 8.0, y - 4.0),
                Vec2::new(sx + 8.0, y - 4.0),
                RAY,
                1.5,
                None,
            );
        }
        row(cv, &mut y, &format!("sample rays ({})", d.rays.len()), 12.0);
        let jumps = d
            .rays
            .iter()
            .any(|r| r.surfaces.iter().any(|s| matches!(s, SurfaceId::Portal(_))));
        if jumps {
            if y < bottom {
                let (a, b) = (Vec2::new(sx - 8.0, y - 4.0), Vec2::new(sx + 8.0, y - 4.0));
                cv.line(a, b, RAY_FAINT, 0.8, Some([1.5, 3.5]));
                cv.circle(a, 2.2, Some(RAY), None);
                cv.circle(b, 2.6, None, Some((RAY, 1.2, None)));
            }
            row(cv, &mut y, "ray's jump, entry to exit", 12.0);
        }
        if d.options.mode != Mode::Plan {
            if y < bottom {
                cv.line(
                    Vec2::new(sx - 8.0, y - 4.0),
                    Vec2::new(sx + 8.0, y - 4.0),
                    RAY_FAINT,
                    1.0,
                    Some([5.0, 4.0]),
                );
            }
            row(cv, &mut y, "ray unfolded", 12.0);
        }
    }
    if d.options.mode == Mode::Plan {
        if y < bottom {
            cv.circle(
                Vec2::new(sx, y - 4.0),
                3.5,
                None,
                Some((PRUNED, 1.0, Some([2.0, 2.0]))),
            );
        }
        row(
            cv,
            &mut y,
            &format!("pruned, faces eye ({})", d.pruned_facing.len()),
            12.0,
        );
    }
    y += 6.0;
    let shown = d.passes.len();
    let depth_note = match d.options.depth {
        Some(n) if d.options.mode == Mode::Plan => format!(", depth <= {n}"),
        _ => String::new(),
    };
    if y < bottom {
        cv.text(
            &format!("passes drawn: {shown} of {}{depth_note}", d.plan_passes),
            tx,
            y,
            12.0,
            INK,
        );
    }
    y += 18.0;
    let p = d.pruned;
    if y < bottom {
        cv.text(
            &format!("pruned by the plan: {}", p.total()),
            tx,
            y,
            12.0,
            INK,
        );
    }
    y += 18.0;
    for (name, n) in [
        ("back-facing", p.back_facing),
        ("outside parent", p.outside_parent),
        ("too small", p.too_small),
        ("too dim", p.too_dim),
        ("over budget", p.budget),
        ("occluded", p.occluded),
    ] {
        if y < bottom {
            cv.text(&format!("{name}: {n}"), tx + 10.0, y, 11.5, gray);
        }
        y += 16.0;
    }
    y += 8.0;
    if !d.mirrors.is_empty() && y < bottom {
        cv.text("mirrors (reflectance)", tx, y, 12.0, INK);
        y += 18.0;
        for (i, m) in d.mirrors.iter().enumerate() {
            if y + 16.0 >= bottom && i + 1 < d.mirrors.len() {
                cv.text(
                    &format!("... {} more", d.mirrors.len() - i),
                    tx + 10.0,
                    y,
                    11.5,
                    gray,
                );
                break;
            }
            cv.rect(
                tx + 4.0,
                y - 9.0,
                10.0,
                10.0,
                with_alpha(mirror_color(m.reflectance), 255),
            );
            let r = m.reflectance;
            cv.text(
                &match m.roughness > 0.0 {
                    true => format!(
                        "{}  {:.2} {:.2} {:.2}  rough {}",
                        m.label,
                        r.x,
                        r.y,
                        r.z,
                        roughness_label(m.roughness)
                    ),
                    false => format!("{}  {:.2} {:.2} {:.2}", m.label, r.x, r.y, r.z),
                },
                tx + 20.0,
                y,
                11.5,
                gray,
            );
            y += 16.0;
        }
    }
    // The portals after the mirrors (no header: the arrow names the exit),
    // with the transmittance where it fits.
    if !d.portals.is_empty() && y < bottom {
        if d.mirrors.is_empty() {
            y += 8.0;
        }
        for (i, p) in d.portals.iter().enumerate() {
            if y + 16.0 >= bottom && i + 1 < d.portals.len() {
                cv.text(
                    &format!("... {} more", d.portals.len() - i),
                    tx + 10.0,
                    y,
                    11.5,
                    gray,
                );
                break;
            }
            if y >= bottom {
                break;
            }
            cv.rect(tx + 4.0, y - 9.0, 10.0, 10.0, with_alpha(PORTAL, 255));
            let exit = d.portals.get(p.to).map_or("?", |e| e.label.as_str());
            let t = p.transmittance;
            let link = format!("{} → {exit}", p.label);
            let full = format!("{link}  t {:.2} {:.2} {:.2}", t.x, t.y, t.z);
            let room = width as f32 - 4.0 - (tx + 20.0);
            let text = if cv.text.width(&full, 11.5) <= room {
                full
            } else {
                link
            };
            cv.text(&text, tx + 20.0, y, 11.5, gray);
            y += 16.0;
        }
    }
}
