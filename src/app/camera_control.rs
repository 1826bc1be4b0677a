//! Moving the view: fly like the classic program, or orbit around a point.
//!
//! Fly: W/A/S/D move along the view and sideways, Q/E down and up, at the camera's move
//! speed, while the viewport has keyboard focus (click it); right-drag looks around
//! (mouse sensitivity in degrees per pixel, pitch within `scene::PITCH_DEG`); the wheel zooms the
//! field of view within `scene::FOV_DEG`'s editor range. Orbit: left-drag turns around the target, middle-drag (or
//! Shift+left-drag) pans it, the wheel dollies. Both act on the *view* camera; the preset's
//! camera changes only when the user says so.

use egui::{Key, PointerButton};
use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::scene::{Camera, FOV_DEG, PITCH_DEG};

/// How the mouse moves the camera.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum CameraMode {
    /// WASD/QE and mouse look, as in the classic program.
    #[default]
    Fly,
    /// Turn around a target point.
    Orbit,
}

/// Camera navigation state.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct CameraControl {
    /// Fly or orbit.
    pub mode: CameraMode,
    /// The point orbit mode turns around.
    pub target: [f32; 3],
}

impl Default for CameraControl {
    fn default() -> Self {
        Self {
            mode: CameraMode::Fly,
            target: [0.0; 3],
        }
    }
}

/// How far ahead of the eye the orbit target is put when orbiting starts.
const ORBIT_DISTANCE: f32 = 3.0;

fn front(camera: &Camera) -> Vec3 {
    camera.front()
}

impl CameraControl {
    /// Switches mode; entering orbit puts the target a few units ahead of the eye.
    pub fn set_mode(&mut self, mode: CameraMode, camera: &Camera) {
        if mode == CameraMode::Orbit && self.mode != CameraMode::Orbit {
            self.follow(camera);
        }
        self.mode = mode;
    }

    /// The camera was set from outside (reset, a new document): orbit around the point
    /// ahead of its eye from now on.
    pub fn follow(&mut self, camera: &Camera) {
        let eye = Vec3::from(camera.position);
        self.target = (eye + front(camera) * ORBIT_DISTANCE).to_array();
    }

    /// Applies this frame's input on the viewport to `camera`. Returns (changed, animating):
    /// whether the camera moved, and whether keys are held so the next frame should come
    /// without waiting for input.
    pub fn update(&mut self, camera: &mut Camera, response: &egui::Response) -> (bool, bool) {
        if response.clicked() || response.drag_started() {
            response.request_focus();
        }
        let before = camera.clone();
        let (dt, scroll, shift) = response.ctx.input(|i| {
            (
                i.stable_dt.min(0.1),
                if response.hovered() {
                    i.smooth_scroll_delta.y
                } else {
                    0.0
                },
                i.modifiers.shift,
            )
        });
        let mut animating = false;
        match self.mode {
            CameraMode::Fly => {
                if response.has_focus() {
                    animating = Self::fly_keys(camera, response, dt);
                }
                if response.dragged_by(PointerButton::Secondary) {
                    let d = response.drag_delta();
                    look(camera, d.x, d.y);
                }
                if scroll != 0.0 {
                    camera.fov_deg =
                        (camera.fov_deg - scroll * 0.05).clamp(FOV_DEG.ui.0, FOV_DEG.ui.1);
                }
            }
            CameraMode::Orbit => {
                let target = Vec3::from(self.target);
                let mut distance = (Vec3::from(camera.position) - target).length().max(0.05);
                let panning = response.dragged_by(PointerButton::Middle)
                    || (shift && response.dragged_by(PointerButton::Primary));
                let turning = !panning
                    && (response.dragged_by(PointerButton::Primary)
                        || response.dragged_by(PointerButton::Secondary));
                if panning {
                    let d = response.drag_delta();
                    let f = front(camera);
                    let right = f.cross(Vec3::Y).normalize_or_zero();
                    let up = right.cross(f);
                    let scale = distance * 0.002;
                    let shift = (-right * d.x + up * d.y) * scale;
                    self.target = (target + shift).to_array();
                } else if turning {
                    let d = response.drag_delta();
                    look(camera, d.x, d.y);
                }
                if scroll != 0.0 {
                    distance = (distance * (-scroll * 0.002).exp()).clamp(0.1, 1.0e4);
                }
                // Only input moves the eye: a camera set from outside (reset) stays exact.
                if panning || turning || scroll != 0.0 {
                    let eye = Vec3::from(self.target) - front(camera) * distance;
                    camera.position = eye.to_array();
                }
            }
        }
        (*camera != before, animating)
    }

    /// WASD/QE movement; returns whether any key is held.
    fn fly_keys(camera: &mut Camera, response: &egui::Response, dt: f32) -> bool {
        let (fwd, back, left, right, down, up) = response.ctx.input(|i| {
            (
                i.key_down(Key::W),
                i.key_down(Key::S),
                i.key_down(Key::A),
                i.key_down(Key::D),
                i.key_down(Key::Q),
                i.key_down(Key::E),
            )
        });
        let f = front(camera);
        let r = f.cross(Vec3::Y).normalize_or_zero();
        let mut motion = Vec3::ZERO;
        let axis = |on: bool| if on { 1.0 } else { 0.0 };
        motion += f * (axis(fwd) - axis(back));
        motion += r * (axis(right) - axis(left));
        motion += Vec3::Y * (axis(up) - axis(down));
        let held = fwd || back || left || right || up || down;
        if motion != Vec3::ZERO {
            let step = motion.normalize() * camera.move_speed * dt;
            camera.position = (Vec3::from(camera.position) + step).to_array();
        }
        held
    }
}

/// Mouse look: the classic program's yaw and pitch update.
fn look(camera: &mut Camera, dx: f32, dy: f32) {
    camera.yaw_deg += dx * camera.mouse_sensitivity;
    camera.pitch_deg =
        (camera.pitch_deg - dy * camera.mouse_sensitivity).clamp(PITCH_DEG.ui.0, PITCH_DEG.ui.1);
}
