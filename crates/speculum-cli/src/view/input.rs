//! The pointer and the keys over the window, as camera moves and actions:
//! a drag that starts in the 3D view orbits, pans or looks; the wheel over
//! it zooms; W A S D Q E are held for the fly camera; the other keys are
//! [`Action`]s for the application to do.

use winit::event::MouseButton;
use winit::keyboard::{KeyCode, ModifiersState};

use crate::view::camera_control::FlyKeys;
use crate::view::panels::Action;
use crate::view::session::{Controller, Session};

/// Where the 3D view is in the window, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ViewArea {
    /// The top-left corner.
    pub(crate) origin: (f32, f32),
    pub(crate) size: (u32, u32),
}

impl ViewArea {
    /// Whether the window pixel `p` is in the view.
    pub(crate) fn contains(&self, p: (f32, f32)) -> bool {
        let (x0, y0) = self.origin;
        let (w, h) = self.size;
        p.0 >= x0 && p.1 >= y0 && p.0 < x0 + w as f32 && p.1 < y0 + h as f32
    }
}

/// The pointer and keys.
#[derive(Default)]
pub(crate) struct Input {
    /// The pointer, in window pixels.
    pub(crate) cursor: (f32, f32),
    pub(crate) modifiers: ModifiersState,
    /// The button of a drag that started in the 3D view, and where the
    /// pointer was last.
    drag: Option<(MouseButton, (f32, f32))>,
    /// The fly camera's keys held.
    pub(crate) fly: FlyKeys,
}

impl Input {
    /// A key pressed or released outside a text field: the action it asks
    /// for, if any.
    pub(crate) fn key(&mut self, key: KeyCode, pressed: bool) -> Option<Action> {
        let fly = &mut self.fly;
        match key {
            KeyCode::KeyW => fly.forward = pressed,
            KeyCode::KeyS => fly.back = pressed,
            KeyCode::KeyA => fly.left = pressed,
            KeyCode::KeyD => fly.right = pressed,
            KeyCode::KeyQ => fly.down = pressed,
            KeyCode::KeyE => fly.up = pressed,
            _ if !pressed => {}
            KeyCode::F12 => return Some(Action::Screenshot),
            KeyCode::KeyR => return Some(Action::ResetCamera),
            KeyCode::Tab => return Some(Action::SwitchController),
            KeyCode::KeyO => return Some(Action::ToggleDepthOverlay),
            KeyCode::F1 => return Some(Action::TogglePanels),
            _ => {}
        }
        None
    }

    /// A button pressed at the pointer: a drag starts if it is in `view`.
    pub(crate) fn press(&mut self, button: MouseButton, view: &ViewArea) {
        if view.contains(self.cursor) && matches!(button, MouseButton::Left | MouseButton::Middle) {
            self.drag = Some((button, self.cursor));
        }
    }

    /// The pointer moved to `to`: a drag moves the session's camera.
    pub(crate) fn moved(&mut self, to: (f32, f32), session: &mut Session) {
        self.cursor = to;
        let Some((button, from)) = self.drag else {
            return;
        };
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        self.drag = Some((button, to));
        let pan = button == MouseButton::Middle || self.modifiers.shift_key();
        let fov = session.scene.camera.fov_y();
        let height = session.size.1;
        match &mut session.controller {
            Controller::Orbit(o) if pan => o.pan(dx, dy, fov, height),
            Controller::Orbit(o) => o.rotate(dx, dy),
            Controller::Fly(f) => f.turn(dx, dy),
        }
    }

    pub(crate) fn release(&mut self, button: MouseButton) {
        if self.drag.is_some_and(|(b, _)| b == button) {
            self.drag = None;
        }
    }
}

/// `notches` of the wheel over the view: the orbit camera zooms.
pub(crate) fn scroll(session: &mut Session, notches: f32) {
    if let Controller::Orbit(o) = &mut session.controller {
        o.zoom(notches);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_area_holds_its_pixels_and_no_others() {
        let view = ViewArea {
            origin: (10.0, 20.0),
            size: (4, 3),
        };
        assert!(view.contains((10.0, 20.0)));
        assert!(view.contains((13.9, 22.9)));
        assert!(!view.contains((14.0, 21.0)));
        assert!(!view.contains((11.0, 23.0)));
        assert!(!view.contains((9.9, 21.0)));
    }

    #[test]
    fn a_drag_starts_only_in_the_view_and_keys_map_to_actions() {
        let view = ViewArea {
            origin: (0.0, 0.0),
            size: (100, 100),
        };
        let mut input = Input {
            cursor: (150.0, 50.0),
            ..Input::default()
        };
        input.press(MouseButton::Left, &view);
        assert!(input.drag.is_none());
        input.cursor = (50.0, 50.0);
        input.press(MouseButton::Right, &view);
        assert!(input.drag.is_none());
        input.press(MouseButton::Left, &view);
        assert_eq!(input.drag, Some((MouseButton::Left, (50.0, 50.0))));
        input.release(MouseButton::Left);
        assert!(input.drag.is_none());
        assert_eq!(input.key(KeyCode::F12, true), Some(Action::Screenshot));
        assert_eq!(input.key(KeyCode::F12, false), None);
        assert_eq!(input.key(KeyCode::KeyW, true), None);
        assert!(input.fly.forward);
        assert_eq!(input.key(KeyCode::KeyW, false), None);
        assert!(!input.fly.forward);
    }
}
