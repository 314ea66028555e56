//! The bird's-eye inset: the diagram of `speculum diagram` (the eye, the
//! mirrors, the virtual eyes and the plan's passes, with its legend) of
//! the scene as shown, drawn again into an egui texture when what it
//! shows changes, at most every [`INSET_EVERY`] while the camera moves.
//!
//! ```text
//! key    the camera's pose, the projection axis, the reload count, max bounces
//! size   INSET_SIZE: wide enough for the diagram's legend (0.3 of the width) to hold its
//!        rows; the panel shows it at that size in a horizontal scroll area
//! ```

use std::time::{Duration, Instant};

use speculum_preview::{DiagramOptions, ViewAxis, render_diagram};

use crate::view::session::Session;

/// How often the inset is drawn again while the camera moves.
pub(crate) const INSET_EVERY: Duration = Duration::from_millis(150);

/// The inset's size in pixels (its legend is 192 pixels wide).
pub(crate) const INSET_SIZE: (u32, u32) = (640, 480);

/// The inset's texture and what it was drawn for.
#[derive(Default)]
pub(crate) struct Inset {
    texture: Option<egui::TextureHandle>,
    drawn_for: Option<String>,
    drawn_at: Option<Instant>,
}

impl Inset {
    /// The texture, once drawn.
    pub(crate) fn texture(&self) -> Option<&egui::TextureHandle> {
        self.texture.as_ref()
    }

    /// Draws the inset again if what it shows changed (and it was not
    /// drawn within [`INSET_EVERY`] of `now`).
    pub(crate) fn update(
        &mut self,
        ctx: &egui::Context,
        session: &Session,
        axis: ViewAxis,
        now: Instant,
    ) {
        let key = format!(
            "{:?} {:?} {} {:?}",
            session.controller.pose(),
            axis,
            session.reloads,
            session.settings.max_bounces
        );
        let due = self.drawn_for.as_deref() != Some(key.as_str())
            && self
                .drawn_at
                .is_none_or(|t| now.duration_since(t) >= INSET_EVERY);
        if !due {
            return;
        }
        self.drawn_at = Some(now);
        self.drawn_for = Some(key);
        let scene = session.shown_scene();
        let plan = scene.plan(&speculum_scene::PlanOptions {
            max_bounces: session.settings.max_bounces,
            ..speculum_scene::PlanOptions::default()
        });
        let options = DiagramOptions {
            size: INSET_SIZE,
            axis,
            ..DiagramOptions::default()
        };
        let Ok(plan) = plan else {
            return;
        };
        let Ok(pixmap) = render_diagram(&scene, &plan, &options) else {
            return;
        };
        let image = egui::ColorImage::from_rgba_premultiplied(
            [pixmap.width() as usize, pixmap.height() as usize],
            pixmap.data(),
        );
        match &mut self.texture {
            Some(t) => t.set(image, egui::TextureOptions::NEAREST),
            None => {
                self.texture =
                    Some(ctx.load_texture("speculum inset", image, egui::TextureOptions::NEAREST));
            }
        }
    }
}
