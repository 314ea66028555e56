//! The viewer's cameras as plain math, without a window: an orbit camera
//! (drag to rotate about a target, wheel to zoom, shift- or middle-drag to
//! pan) and a fly camera (WASD, Q/E, mouse look), both starting from the
//! scene file's camera exactly.
//!
//! Both work in the frame of the scene camera's up hint `U` (normalised)
//! and the horizontal direction `H` from the target to the starting eye:
//!
//! ```text
//! direction(yaw, pitch) = cos(pitch) (cos(yaw) H + sin(yaw) (U x H)) + sin(pitch) U
//!
//! orbit   eye = target + distance * direction(yaw, pitch)
//!         drag by (dx, dy) pixels: yaw -= dx * RADIANS_PER_PIXEL,
//!                                  pitch += dy * RADIANS_PER_PIXEL, |pitch| <= MAX_PITCH
//!         (dragging right turns the eye clockwise about U seen from above: the scene
//!         turns with the pointer; dragging down raises the eye)
//!         wheel by n notches: distance *= ZOOM_PER_NOTCH^n (n > 0: closer)
//!         pan by (dx, dy) pixels: eye and target move by
//!             (-dx right + dy up) * 2 distance tan(fov_y / 2) / height
//!         (the point under the pointer at the target's depth follows it)
//! fly     look direction direction(yaw, pitch), the eye moves by
//!         speed * seconds along it (W, S), the camera's right (D, A) and U (E, Q);
//!         speed = the starting eye-target distance per second;
//!         mouse look: yaw -= dx * RADIANS_PER_PIXEL, pitch -= dy * RADIANS_PER_PIXEL
//! ```
//!
//! Until the first move a camera is the scene's own (`eye`, `target` and
//! `up` as written, bit for bit), so the first frame is `speculum render`'s.

use speculum::glam::Vec3;

/// Radians of yaw or pitch per pixel of drag.
pub(crate) const RADIANS_PER_PIXEL: f32 = 0.01;
/// The largest pitch either camera reaches, just short of the up axis.
pub(crate) const MAX_PITCH: f32 = 1.5;
/// The factor of the orbit distance per wheel notch towards the target.
pub(crate) const ZOOM_PER_NOTCH: f32 = 0.9;

/// Where a camera is: what a scene file's `camera` block says of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pose {
    pub(crate) eye: Vec3,
    pub(crate) target: Vec3,
    pub(crate) up: Vec3,
}

/// The frame `(H, U x H, U)` of a starting pose, and its yaw and pitch.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Frame {
    horizontal: Vec3,
    side: Vec3,
    up: Vec3,
}

impl Frame {
    /// The frame of `pose`, with the yaw (0) and pitch of its view from
    /// the target to the eye.
    fn of(pose: &Pose) -> (Frame, f32) {
        let up = pose.up.normalize_or(Vec3::Y);
        let offset = pose.eye - pose.target;
        let level = offset - up * offset.dot(up);
        let horizontal = level
            .try_normalize()
            .unwrap_or_else(|| up.any_orthonormal_vector());
        let side = up.cross(horizontal);
        let length = offset.length();
        let pitch = if length > 0.0 {
            (offset.dot(up) / length).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        };
        (
            Frame {
                horizontal,
                side,
                up,
            },
            pitch,
        )
    }

    fn direction(&self, yaw: f32, pitch: f32) -> Vec3 {
        (self.horizontal * yaw.cos() + self.side * yaw.sin()) * pitch.cos() + self.up * pitch.sin()
    }
}

/// Drag to rotate about the target, wheel to zoom, pan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Orbit {
    start: Pose,
    frame: Frame,
    /// The pose shown: the start's until the first move.
    pose: Pose,
    yaw: f32,
    pitch: f32,
    distance: f32,
}

impl Orbit {
    /// The orbit camera at `start`, about its target.
    pub(crate) fn new(start: Pose) -> Orbit {
        let (frame, pitch) = Frame::of(&start);
        Orbit {
            start,
            frame,
            pose: start,
            yaw: 0.0,
            pitch,
            distance: start.eye.distance(start.target),
        }
    }

    /// The pose shown.
    pub(crate) fn pose(&self) -> Pose {
        self.pose
    }

    /// Back to the starting pose.
    pub(crate) fn reset(&mut self) {
        *self = Orbit::new(self.start);
    }

    fn place(&mut self) {
        let eye = self.pose.target + self.frame.direction(self.yaw, self.pitch) * self.distance;
        self.pose = Pose { eye, ..self.pose };
    }

    /// A drag by `(dx, dy)` pixels (right, down).
    pub(crate) fn rotate(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * RADIANS_PER_PIXEL;
        self.pitch = (self.pitch + dy * RADIANS_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
        self.place();
    }

    /// `notches` of the wheel (positive: towards the target).
    pub(crate) fn zoom(&mut self, notches: f32) {
        self.distance = (self.distance * ZOOM_PER_NOTCH.powf(notches)).clamp(1e-3, 1e6);
        self.place();
    }

    /// A pan by `(dx, dy)` pixels of a view `height` pixels high with
    /// vertical field of view `fov_y` (radians).
    pub(crate) fn pan(&mut self, dx: f32, dy: f32, fov_y: f32, height: u32) {
        let per_pixel = 2.0 * self.distance * (0.5 * fov_y).tan() / height.max(1) as f32;
        let forward = (self.pose.target - self.pose.eye).normalize_or_zero();
        let right = forward.cross(self.frame.up).normalize_or_zero();
        let up = right.cross(forward);
        let shift = (-right * dx + up * dy) * per_pixel;
        self.pose = Pose {
            eye: self.pose.eye + shift,
            target: self.pose.target + shift,
            up: self.pose.up,
        };
    }

    /// The orbit camera looking as `fly` does, about the point its target
    /// is at.
    pub(crate) fn from_fly(fly: &Fly) -> Orbit {
        let mut orbit = Orbit::new(fly.start);
        orbit.pose = fly.pose();
        let (_, pitch) = Frame::of(&Pose {
            eye: orbit.pose.eye,
            target: orbit.pose.target,
            up: orbit.start.up,
        });
        orbit.pitch = pitch;
        orbit.yaw = fly.yaw - core::f32::consts::PI;
        orbit.distance = orbit.pose.eye.distance(orbit.pose.target);
        orbit
    }
}

/// Which keys of the fly camera are held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct FlyKeys {
    pub(crate) forward: bool,
    pub(crate) back: bool,
    pub(crate) left: bool,
    pub(crate) right: bool,
    pub(crate) down: bool,
    pub(crate) up: bool,
}

impl FlyKeys {
    /// Whether any key is held.
    pub(crate) fn any(&self) -> bool {
        self.forward || self.back || self.left || self.right || self.down || self.up
    }
}

/// WASD, Q/E and mouse look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Fly {
    start: Pose,
    frame: Frame,
    pose: Pose,
    /// Yaw and pitch of the look direction (eye to target).
    yaw: f32,
    pitch: f32,
    /// Scene units per second.
    speed: f32,
}

impl Fly {
    /// The fly camera at `start`.
    pub(crate) fn new(start: Pose) -> Fly {
        let (frame, pitch) = Frame::of(&start);
        // The look direction is the reverse of the target-to-eye one.
        Fly {
            start,
            frame,
            pose: start,
            yaw: core::f32::consts::PI,
            pitch: -pitch,
            speed: start.eye.distance(start.target),
        }
    }

    /// The fly camera where `orbit` is.
    pub(crate) fn from_orbit(orbit: &Orbit) -> Fly {
        let pose = orbit.pose();
        let mut fly = Fly::new(orbit.start);
        fly.pose = pose;
        fly.yaw = orbit.yaw + core::f32::consts::PI;
        fly.pitch = -orbit.pitch;
        fly
    }

    /// The pose shown.
    pub(crate) fn pose(&self) -> Pose {
        self.pose
    }

    /// Back to the starting pose.
    pub(crate) fn reset(&mut self) {
        *self = Fly::new(self.start);
    }

    fn look(&self) -> Vec3 {
        self.frame.direction(self.yaw, self.pitch)
    }

    fn aim(&mut self) {
        let reach = self.pose.eye.distance(self.pose.target).max(1e-3);
        self.pose.target = self.pose.eye + self.look() * reach;
    }

    /// Mouse look by `(dx, dy)` pixels (right, down).
    pub(crate) fn turn(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * RADIANS_PER_PIXEL;
        self.pitch = (self.pitch - dy * RADIANS_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
        self.aim();
    }

    /// Moves for `seconds` with `keys` held.
    pub(crate) fn advance(&mut self, keys: FlyKeys, seconds: f32) {
        if !keys.any() {
            return;
        }
        let look = (self.pose.target - self.pose.eye).normalize_or_zero();
        let right = look.cross(self.frame.up).normalize_or_zero();
        let axis = |plus: bool, minus: bool| f32::from(u8::from(plus)) - f32::from(u8::from(minus));
        let step = look * axis(keys.forward, keys.back)
            + right * axis(keys.right, keys.left)
            + self.frame.up * axis(keys.up, keys.down);
        let shift = step * self.speed * seconds;
        self.pose.eye += shift;
        self.pose.target += shift;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn start() -> Pose {
        Pose {
            eye: Vec3::new(0.0, 2.0, 8.0),
            target: Vec3::new(0.0, 2.0, 0.0),
            up: Vec3::new(0.0, 3.0, 0.0),
        }
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        a.distance(b) < 1e-4
    }

    #[test]
    fn both_cameras_start_as_the_scene_camera_bit_for_bit() {
        let p = Pose {
            eye: Vec3::new(0.1, 0.7, 3.3),
            target: Vec3::new(-0.2, 0.3, 0.0),
            up: Vec3::new(0.0, 1.0, 0.1),
        };
        assert_eq!(Orbit::new(p).pose(), p);
        assert_eq!(Fly::new(p).pose(), p);
    }

    #[test]
    fn a_drag_right_turns_the_eye_clockwise_about_up_seen_from_above() {
        // 100 px right: yaw -1 rad. From above (+y, looking down -y) with x
        // right, z towards the viewer... worked by hand: H = +z, U x H = y x z
        // = +x; the eye at target + 8 (cos(-1) z + sin(-1) x).
        let mut o = Orbit::new(start());
        o.rotate(100.0, 0.0);
        let expected = Vec3::new(8.0 * (-1.0f32).sin(), 2.0, 8.0 * (-1.0f32).cos());
        assert!(close(o.pose().eye, expected), "{}", o.pose().eye);
        assert_eq!(o.pose().target, start().target);
        assert_eq!(o.pose().up, start().up);
        // The distance is kept and the drag back returns (up to rounding).
        o.rotate(-100.0, 0.0);
        assert!(close(o.pose().eye, start().eye));
    }

    #[test]
    fn a_drag_down_raises_the_eye_and_stops_short_of_the_pole() {
        let mut o = Orbit::new(start());
        o.rotate(0.0, 50.0);
        let e = o.pose().eye;
        assert!(close(
            e,
            Vec3::new(0.0, 2.0 + 8.0 * 0.5f32.sin(), 8.0 * 0.5f32.cos())
        ));
        o.rotate(0.0, 10_000.0);
        let e = o.pose().eye - o.pose().target;
        assert!((e.y / e.length() - MAX_PITCH.sin()).abs() < 1e-5);
    }

    #[test]
    fn wheel_notches_scale_the_distance() {
        let mut o = Orbit::new(start());
        o.zoom(2.0);
        assert!((o.pose().eye.distance(o.pose().target) - 8.0 * 0.81).abs() < 1e-4);
        o.zoom(-2.0);
        assert!(close(o.pose().eye, start().eye));
    }

    #[test]
    fn a_pan_moves_the_target_point_with_the_pointer() {
        // fov 90 degrees, 400 px high, distance 8: 2 * 8 * tan(45) / 400 =
        // 0.04 units per pixel at the target's depth. Looking down -z with
        // y up, right is +x: 10 px right moves the scene right, so the
        // camera 0.4 left.
        let mut o = Orbit::new(start());
        o.pan(10.0, 0.0, core::f32::consts::FRAC_PI_2, 400);
        assert!(close(o.pose().target, Vec3::new(-0.4, 2.0, 0.0)));
        assert!(close(o.pose().eye, Vec3::new(-0.4, 2.0, 8.0)));
        o.pan(0.0, 10.0, core::f32::consts::FRAC_PI_2, 400);
        assert!(close(o.pose().target, Vec3::new(-0.4, 2.4, 0.0)));
    }

    #[test]
    fn reset_returns_to_the_start() {
        let mut o = Orbit::new(start());
        o.rotate(30.0, 20.0);
        o.reset();
        assert_eq!(o.pose(), start());
        let mut f = Fly::new(start());
        f.turn(5.0, 5.0);
        f.reset();
        assert_eq!(f.pose(), start());
    }

    #[test]
    fn fly_keys_move_along_the_look_right_and_up() {
        // Looking down -z from (0, 2, 8); speed 8 units per second.
        let mut f = Fly::new(start());
        f.advance(
            FlyKeys {
                forward: true,
                ..FlyKeys::default()
            },
            0.5,
        );
        assert!(close(f.pose().eye, Vec3::new(0.0, 2.0, 4.0)));
        f.advance(
            FlyKeys {
                right: true,
                up: true,
                ..FlyKeys::default()
            },
            0.25,
        );
        assert!(close(f.pose().eye, Vec3::new(2.0, 4.0, 4.0)));
        // The target moves with the eye.
        assert!(close(
            f.pose().target - f.pose().eye,
            start().target - start().eye
        ));
    }

    #[test]
    fn fly_mouse_look_turns_about_the_eye() {
        let mut f = Fly::new(start());
        // 10 px right: the look turns right (clockwise from above) by 0.1 rad.
        f.turn(10.0, 0.0);
        let look = (f.pose().target - f.pose().eye).normalize();
        assert!(
            close(look, Vec3::new(0.1f32.sin(), 0.0, -(0.1f32.cos()))),
            "{look}"
        );
        assert_eq!(f.pose().eye, start().eye);
    }

    #[test]
    fn switching_controllers_keeps_the_pose() {
        let mut o = Orbit::new(start());
        o.rotate(40.0, -25.0);
        let f = Fly::from_orbit(&o);
        assert_eq!(f.pose(), o.pose());
        let mut back = Orbit::from_fly(&f);
        assert_eq!(back.pose(), o.pose());
        // And moving on from there continues smoothly.
        let mut o2 = o;
        o2.rotate(1.0, 1.0);
        back.rotate(1.0, 1.0);
        assert!(close(back.pose().eye, o2.pose().eye));
    }
}
