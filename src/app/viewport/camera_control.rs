//! Moving the view with the mouse and keys: fly like the classic program, or orbit around a
//! point.
//!
//! Fly: W/A/S/D move along the view and sideways, Q/E down and up, at the camera's move
//! speed, while the viewport has keyboard focus (click it); right-drag looks around (mouse
//! sensitivity in degrees per pixel, pitch within `scene::PITCH_DEG`); the wheel zooms the
//! field of view within `scene::FOV_DEG`'s editor range. Orbit: left-drag turns around the
//! target, middle-drag (or Shift+left-drag) pans it, the wheel dollies. Those are the
//! Classic scheme's buttons; the Blender, Godot and three.js editor schemes
//! (`action::MouseScheme`) move the view with theirs. Both act on the
//! *view* camera (`action::Navigation`), pushed as actions; the preset's camera changes only
//! when the user says so.

use egui::{Key, PointerButton};
use glam::Vec3;

use crate::app::action::{Action, Button, CameraMode, Navigation, ViewDrag};
use crate::scene::{Camera, FOV_DEG, PITCH_DEG};

/// This frame's input on the viewport, as actions that move the view (none when nothing
/// moved). Returns whether keys are held, so the next frame should come without waiting for
/// input.
pub fn navigate(nav: &Navigation, response: &egui::Response, actions: &mut Vec<Action>) -> bool {
    if response.clicked() || response.drag_started() {
        response.request_focus();
    }
    let mut camera = nav.view.clone();
    let mut target = nav.control.target;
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
    match nav.control.mode {
        CameraMode::Fly => {
            if response.has_focus() {
                animating = fly_keys(&mut camera, response, dt);
            }
            if response.dragged_by(button(nav.control.scheme.look())) {
                let d = response.drag_delta();
                look(&mut camera, d.x, d.y);
            }
            if scroll != 0.0 {
                camera.fov_deg = (camera.fov_deg - scroll * 0.05).clamp(FOV_DEG.ui.0, FOV_DEG.ui.1);
            }
        }
        CameraMode::Orbit => {
            let centre = Vec3::from(target);
            let mut distance = (Vec3::from(camera.position) - centre).length().max(0.05);
            let scheme = nav.control.scheme;
            let held = |d: ViewDrag| {
                response.dragged_by(button(d.button)) && d.shift.is_none_or(|s| s == shift)
            };
            let panning = scheme.pan().into_iter().any(held);
            let turning = !panning && scheme.orbit().into_iter().any(held);
            if panning {
                let d = response.drag_delta();
                let f = camera.front();
                let right = f.cross(Vec3::Y).normalize_or_zero();
                let up = right.cross(f);
                let scale = distance * 0.002;
                target = (centre + (-right * d.x + up * d.y) * scale).to_array();
            } else if turning {
                let d = response.drag_delta();
                look(&mut camera, d.x, d.y);
            }
            if scroll != 0.0 {
                distance = (distance * (-scroll * 0.002).exp()).clamp(0.1, 1.0e4);
            }
            // Only input moves the eye: a camera set from outside (reset) stays exact.
            if panning || turning || scroll != 0.0 {
                let eye = Vec3::from(target) - camera.front() * distance;
                camera.position = eye.to_array();
            }
        }
    }
    if target != nav.control.target {
        actions.push(Action::SetOrbitTarget(target));
    }
    if camera != nav.view {
        actions.push(Action::SetView(Box::new(camera)));
    }
    animating
}

/// The egui button of a scheme's button.
const fn button(b: Button) -> PointerButton {
    match b {
        Button::Left => PointerButton::Primary,
        Button::Middle => PointerButton::Middle,
        Button::Right => PointerButton::Secondary,
    }
}

/// WASD/QE movement; returns whether any key is held. Not with Ctrl or Shift held: those
/// are shortcuts (Ctrl+S saves, Shift+S scales, Shift+D duplicates).
fn fly_keys(camera: &mut Camera, response: &egui::Response, dt: f32) -> bool {
    let (fwd, back, left, right, down, up) = response.ctx.input(|i| {
        let plain = !(i.modifiers.command || i.modifiers.shift);
        let down = |k| plain && i.key_down(k);
        (
            down(Key::W),
            down(Key::S),
            down(Key::A),
            down(Key::D),
            down(Key::Q),
            down(Key::E),
        )
    });
    let f = camera.front();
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

/// Mouse look: the classic program's yaw and pitch update.
fn look(camera: &mut Camera, dx: f32, dy: f32) {
    camera.yaw_deg += dx * camera.mouse_sensitivity;
    camera.pitch_deg =
        (camera.pitch_deg - dy * camera.mouse_sensitivity).clamp(PITCH_DEG.ui.0, PITCH_DEG.ui.1);
}
