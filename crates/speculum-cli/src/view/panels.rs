//! The viewer's egui panels: the options, the camera, the overlays with
//! their legend, the plan as a tree, timings and the bird's-eye inset; and
//! the 3D view, which fills what the panels leave, with the scissor
//! outlines over it.
//!
//! ```text
//! panel   on the right, PANEL_WIDTH points to start with, resizable (MIN_PANEL_WIDTH at
//!         least); scrolls vertically; its rows wrap at its width, and the inset scrolls
//!         sideways, so no row is cut at its edge
//! view    the rest of the window: floor(width * ppp) x floor(height * ppp) pixels (at most
//!         the device's largest texture), shown texel for texel at its top-left corner
//! ```

use speculum::plan::{Plan, Surface};
use speculum_preview::ViewAxis;
use speculum_scene::Shading;
use speculum_wgpu::{ClipMethod, CurvedMethod, Overlay, PassTiming, Technique};

use crate::view::session::{DEFAULT_LIGHT, Session};

/// What the user asked for in this frame, done by the window.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Action {
    Screenshot,
    CopyCamera,
    WriteCamera,
    ResetCamera,
    SwitchController,
    ToggleDepthOverlay,
    TogglePanels,
}

/// What the panels show besides the session.
pub(crate) struct Shown<'a> {
    pub(crate) plan: Option<&'a Plan>,
    pub(crate) skipped: usize,
    pub(crate) frame_ms: f64,
    pub(crate) timings: &'a [PassTiming],
    pub(crate) timestamps: bool,
    pub(crate) view: Option<egui::TextureId>,
    pub(crate) inset: Option<&'a egui::TextureHandle>,
    pub(crate) status: &'a str,
    pub(crate) draw_error: Option<&'a str>,
    pub(crate) camera_block: &'a str,
}

/// The state of the panels themselves.
pub(crate) struct PanelState {
    pub(crate) open: bool,
    pub(crate) axis: ViewAxis,
    /// The path (mirrors and portals) of the isolated pass (kept across
    /// frames, whose pass ids may change).
    pub(crate) isolated: Option<Vec<Surface>>,
    /// Where the 3D view was drawn, in points.
    pub(crate) view_rect: Option<egui::Rect>,
    /// The 3D view's size in pixels as the last layout left it.
    pub(crate) view_size: Option<(u32, u32)>,
    /// The largest side the view's texture may have.
    pub(crate) max_view_side: u32,
}

impl Default for PanelState {
    fn default() -> Self {
        PanelState {
            open: true,
            axis: ViewAxis::Top,
            isolated: None,
            view_rect: None,
            view_size: None,
            max_view_side: speculum_scene::MAX_IMAGE_SIZE,
        }
    }
}

/// The panels' width in points, until the user drags their edge.
pub(crate) const PANEL_WIDTH: f32 = 360.0;
/// The narrowest the panels may be dragged.
const MIN_PANEL_WIDTH: f32 = 240.0;

/// Lays out the whole window; returns the actions asked for.
pub(crate) fn show(
    ui: &mut egui::Ui,
    session: &mut Session,
    state: &mut PanelState,
    shown: &Shown<'_>,
) -> Vec<Action> {
    let mut actions = Vec::new();
    if state.open {
        egui::Panel::right("speculum panels")
            .resizable(true)
            .default_size(PANEL_WIDTH)
            .min_size(MIN_PANEL_WIDTH)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    // Rows wrap at the panel's width, in horizontal
                    // layouts too.
                    ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Wrap);
                    side(ui, session, state, shown, &mut actions);
                });
            });
    }
    egui::CentralPanel::no_frame().show(ui, |ui| {
        view(ui, session, state, shown);
    });
    actions
}

fn side(
    ui: &mut egui::Ui,
    session: &mut Session,
    state: &mut PanelState,
    shown: &Shown<'_>,
    actions: &mut Vec<Action>,
) {
    let name = session
        .path
        .as_ref()
        .map_or_else(|| "built-in demo".to_owned(), |p| p.display().to_string());
    ui.heading(name);
    if let Some(error) = &session.error {
        ui.colored_label(egui::Color32::from_rgb(255, 90, 90), error);
        ui.label("(still showing the last scene that loaded)");
    }
    if let Some(error) = shown.draw_error {
        ui.colored_label(
            egui::Color32::from_rgb(255, 90, 90),
            format!("error: {error}"),
        );
    }
    if !shown.status.is_empty() {
        ui.label(shown.status);
    }
    ui.horizontal(|ui| {
        if ui.button("Screenshot (F12)").clicked() {
            actions.push(Action::Screenshot);
        }
        ui.label(format!("{} x {}", session.size.0, session.size.1));
    });

    egui::CollapsingHeader::new("Drawing")
        .default_open(true)
        .show(ui, |ui| drawing(ui, session));
    egui::CollapsingHeader::new("Camera")
        .default_open(true)
        .show(ui, |ui| camera(ui, session, shown, actions));
    egui::CollapsingHeader::new("Overlays")
        .default_open(true)
        .show(ui, |ui| overlays(ui, session, state));
    if !session.scene.mirrors.is_empty() {
        egui::CollapsingHeader::new("Mirrors")
            .default_open(false)
            .show(ui, |ui| mirrors(ui, session));
    }
    egui::CollapsingHeader::new("Plan")
        .default_open(true)
        .show(ui, |ui| plan(ui, session, state, shown));
    egui::CollapsingHeader::new("Timing")
        .default_open(true)
        .show(ui, |ui| timing(ui, session, shown));
    egui::CollapsingHeader::new("Bird's-eye")
        .default_open(true)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                for (axis, label) in [
                    (ViewAxis::Top, "top"),
                    (ViewAxis::Front, "front"),
                    (ViewAxis::Side, "side"),
                ] {
                    ui.radio_value(&mut state.axis, axis, label);
                }
            });
            if let Some(inset) = shown.inset {
                let size = inset.resolution_vec2() / ui.ctx().pixels_per_point();
                // The diagram's legend is on its right: scroll to it.
                egui::ScrollArea::horizontal()
                    .id_salt("speculum inset")
                    .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
                    .show(ui, |ui| ui.image((inset.id(), size)));
            }
        });
}

fn drawing(ui: &mut egui::Ui, session: &mut Session) {
    let s = &mut session.settings;
    egui::ComboBox::from_label("technique")
        .selected_text(s.technique.name())
        .show_ui(ui, |ui| {
            for t in Technique::ALL {
                ui.selectable_value(&mut s.technique, t, t.name());
            }
        });
    egui::ComboBox::from_label("clip")
        .selected_text(match s.clip {
            ClipMethod::ObliqueNearPlane => "oblique near plane",
            ClipMethod::ClipDistances => "clip distances",
        })
        .show_ui(ui, |ui| {
            ui.selectable_value(
                &mut s.clip,
                ClipMethod::ObliqueNearPlane,
                "oblique near plane",
            );
            ui.selectable_value(&mut s.clip, ClipMethod::ClipDistances, "clip distances");
        });
    let mut bounces = s.max_bounces.unwrap_or(session.scene.max_bounces);
    ui.add(egui::Slider::new(&mut bounces, 0..=12).text("max bounces"));
    if bounces != s.max_bounces.unwrap_or(session.scene.max_bounces) {
        s.max_bounces = Some(bounces);
    }
    ui.horizontal(|ui| {
        ui.label("MSAA");
        ui.radio_value(&mut s.msaa, 1, "1");
        ui.radio_value(&mut s.msaa, 4, "4");
    });
    ui.checkbox(&mut s.cull, "cull to each pass's frustum");
    ui.checkbox(&mut s.scissor, "scissor each pass");
    egui::ComboBox::from_label("curved")
        .selected_text(s.curved.name())
        .show_ui(ui, |ui| {
            for m in [
                CurvedMethod::Auto,
                CurvedMethod::VirtualVertex,
                CurvedMethod::RayCast,
            ] {
                ui.selectable_value(&mut s.curved, m, m.name());
            }
        });
    let scene_shading = session.scene.shading;
    let current = s.shading.unwrap_or(scene_shading);
    let mut lambert = matches!(current, Shading::Lambert(_));
    ui.horizontal(|ui| {
        ui.label("shading");
        ui.radio_value(&mut lambert, false, "unlit");
        ui.radio_value(&mut lambert, true, "lambert");
    });
    let wanted = match (lambert, scene_shading) {
        (true, Shading::Lambert(l)) => Shading::Lambert(l),
        (true, Shading::Unlit) => Shading::Lambert(DEFAULT_LIGHT),
        (false, _) => Shading::Unlit,
    };
    s.shading = (wanted != scene_shading).then_some(wanted);
}

fn camera(ui: &mut egui::Ui, session: &Session, shown: &Shown<'_>, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        ui.label(format!("controller: {}", session.controller.name()));
        if ui.button("switch (Tab)").clicked() {
            actions.push(Action::SwitchController);
        }
        if ui.button("reset (R)").clicked() {
            actions.push(Action::ResetCamera);
        }
    });
    ui.label(match session.controller {
        crate::view::session::Controller::Orbit(_) => {
            "drag: rotate · wheel: zoom · shift- or middle-drag: pan"
        }
        crate::view::session::Controller::Fly(_) => "W A S D, Q E: move · drag: look",
    });
    ui.horizontal(|ui| {
        if ui.button("copy camera block").clicked() {
            actions.push(Action::CopyCamera);
        }
        let can_write = session.path.is_some();
        if ui
            .add_enabled(can_write, egui::Button::new("write into scene file"))
            .clicked()
        {
            actions.push(Action::WriteCamera);
        }
    });
    let mut block = shown.camera_block.to_owned();
    ui.add(
        egui::TextEdit::multiline(&mut block)
            .font(egui::TextStyle::Monospace)
            .desired_width(f32::INFINITY)
            .desired_rows(4),
    );
}

fn overlays(ui: &mut egui::Ui, session: &mut Session, state: &mut PanelState) {
    let s = &mut session.settings;
    let mut depth = s.overlay == Overlay::Depth;
    ui.checkbox(&mut depth, "reflection depth (O)");
    if depth {
        s.overlay = Overlay::Depth;
        state.isolated = None;
        ui.horizontal_wrapped(|ui| {
            for (k, c) in Overlay::PALETTE.iter().enumerate() {
                let color = egui::Color32::from_rgb(
                    (c[0] * 255.0).round() as u8,
                    (c[1] * 255.0).round() as u8,
                    (c[2] * 255.0).round() as u8,
                );
                let (rect, _) =
                    ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
                ui.painter().rect_filled(rect, 2.0, color);
                let last = k + 1 == Overlay::PALETTE.len();
                ui.label(if last { format!("{k}+") } else { k.to_string() });
            }
        });
    } else if s.overlay == Overlay::Depth {
        s.overlay = Overlay::None;
    }
    ui.checkbox(&mut s.outlines, "scissor rectangles");
    if state.isolated.is_some() {
        ui.horizontal(|ui| {
            ui.label("one pass isolated (click it again to show all)");
            if ui.button("show all").clicked() {
                state.isolated = None;
            }
        });
    }
}

/// Each planar mirror's roughness, editable (every technique draws glossy
/// mirrors; a magnifying mirror stays sharp, said in the view's error
/// line).
fn mirrors(ui: &mut egui::Ui, session: &mut Session) {
    ui.label("roughness (GGX; 0 is a perfect mirror)");
    for index in 0..session.scene.mirrors.len() {
        let mut roughness = session.scene.mirrors[index].roughness;
        let slider = egui::Slider::new(&mut roughness, 0.0..=1.0)
            .step_by(0.01)
            .text(format!(
                "{} mirrors[{index}]",
                speculum_preview::mirror_label(index)
            ));
        if ui.add(slider).changed()
            && let Err(e) = session.set_roughness(index, roughness)
        {
            // The slider keeps to [0, 1]; what is refused is a magnifying
            // mirror made glossy: the mirror keeps its roughness.
            session.error = Some(format!("error: {e}"));
        }
    }
}

fn plan(ui: &mut egui::Ui, session: &Session, state: &mut PanelState, shown: &Shown<'_>) {
    let Some(plan) = shown.plan else {
        ui.label("no frame drawn yet");
        return;
    };
    if let Some(ipd) = session.stereo {
        ui.label(format!(
            "two eyes {ipd} apart, planned as one tree; the left eye's passes:"
        ));
    }
    let pruned = plan.pruned();
    ui.label(format!(
        "{} passes, {} deep, {} stencil bits",
        plan.passes().len(),
        plan.max_depth(),
        plan.stencil_bits()
    ));
    ui.label(format!(
        "pruned: {pruned}; {} skipped by queries",
        shown.skipped
    ));
    ui.label("click a pass to isolate it");
    pass_row(ui, state, plan, 0);
}

fn pass_row(ui: &mut egui::Ui, state: &mut PanelState, plan: &Plan, id: usize) {
    let pass = &plan.passes()[id];
    let w = pass.weight;
    let path: Vec<String> = pass.path.iter().map(ToString::to_string).collect();
    let text = format!(
        "#{} [{}]  {} px  w ({:.2}, {:.2}, {:.2})  stencil {}",
        pass.id,
        path.join(", "),
        pass.pixels,
        w.x,
        w.y,
        w.z,
        pass.stencil_ref
    );
    let selected = state.isolated.as_deref() == Some(pass.path.as_slice());
    let mut row = |ui: &mut egui::Ui| {
        if ui.selectable_label(selected, text.clone()).clicked() {
            state.isolated = if selected {
                None
            } else {
                Some(pass.path.clone())
            };
        }
    };
    if pass.children.is_empty() {
        ui.horizontal(|ui| {
            ui.add_space(18.0);
            row(ui);
        });
    } else {
        let header = egui::collapsing_header::CollapsingState::load_with_default_open(
            ui.ctx(),
            ui.make_persistent_id(("pass", &pass.path)),
            true,
        );
        header.show_header(ui, |ui| row(ui)).body(|ui| {
            for &c in &pass.children {
                pass_row(ui, state, plan, c);
            }
        });
    }
}

fn timing(ui: &mut egui::Ui, session: &mut Session, shown: &Shown<'_>) {
    let fps = if shown.frame_ms > 0.0 {
        1000.0 / shown.frame_ms
    } else {
        0.0
    };
    ui.label(format!("frame {:.2} ms ({fps:.1} fps)", shown.frame_ms));
    if shown.timestamps {
        ui.checkbox(&mut session.settings.profile, "GPU time per render pass");
        for t in shown.timings {
            ui.label(format!("{:<28} {:>8.3} ms", t.label, t.nanoseconds / 1e6));
        }
    } else {
        ui.label("no GPU times: the adapter has no timestamp queries");
    }
}

/// The 3D view filling the space left, in whole pixels, and the outlines
/// over it; the size it takes goes into `state.view_size`.
fn view(ui: &mut egui::Ui, session: &Session, state: &mut PanelState, shown: &Shown<'_>) {
    let ppp = ui.ctx().pixels_per_point();
    let space = ui.available_rect_before_wrap().size() * ppp;
    let side = |points: f32| (points.floor().max(1.0) as u32).min(state.max_view_side.max(1));
    let pixels = (side(space.x), side(space.y));
    state.view_size = Some(pixels);
    let Some(texture) = shown.view else {
        return;
    };
    // The texture is this size by the time the frame is painted.
    let size = egui::vec2(pixels.0 as f32, pixels.1 as f32) / ppp;
    let response = ui.add(egui::Image::new((texture, size)).sense(egui::Sense::hover()));
    let rect = response.rect;
    state.view_rect = Some(rect);
    if session.settings.outlines
        && let Some(plan) = shown.plan
    {
        let painter = ui.painter_at(rect);
        for pass in plan.passes() {
            let s = pass.scissor;
            if s.width == 0 || s.height == 0 {
                continue;
            }
            let min = rect.min + egui::vec2(s.x as f32, s.y as f32) / ppp;
            let max = min + egui::vec2(s.width as f32, s.height as f32) / ppp;
            // White with a dark edge: visible on the image and on the
            // depth overlay's false colours alike.
            let r = egui::Rect::from_min_max(min, max);
            painter.rect_stroke(
                r,
                0.0,
                egui::Stroke::new(3.0, egui::Color32::from_black_alpha(160)),
                egui::StrokeKind::Inside,
            );
            painter.rect_stroke(
                r,
                0.0,
                egui::Stroke::new(1.0, egui::Color32::WHITE),
                egui::StrokeKind::Inside,
            );
            let galley = painter.layout_no_wrap(
                format!("#{}", pass.id),
                egui::FontId::monospace(12.0),
                egui::Color32::WHITE,
            );
            let at = min + egui::vec2(4.0, 3.0);
            painter.rect_filled(
                egui::Rect::from_min_size(at, galley.size()).expand(1.0),
                2.0,
                egui::Color32::from_black_alpha(160),
            );
            painter.galley(at, galley, egui::Color32::WHITE);
        }
    }
}
