//! Where the user looks from: the view camera, how the mouse moves it, and what is drawn
//! over the view.
//!
//! The view is navigation, not an edit: moving it neither marks the file unsaved nor fills
//! the undo stack, and the preset's camera changes only when the user says so ("Use view as
//! preset camera"). The mouse's effect on it is the viewport's (`viewport::camera_control`),
//! which pushes the new view as an action.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::scene::Camera;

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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
        self.target = (eye + camera.front() * ORBIT_DISTANCE).to_array();
    }
}

/// The view and what is drawn over it.
#[derive(Clone, Debug)]
pub struct Navigation {
    /// The camera the viewport shows (the preset's camera is the scene's).
    pub view: Camera,
    /// Fly or orbit, and the orbit's target.
    pub control: CameraControl,
    /// Draw the selected light's helpers over the viewport (View menu; default on).
    pub show_helpers: bool,
    /// Draw every light's helpers, not only the selected one's (View menu; default off).
    pub all_helpers: bool,
}

impl Navigation {
    /// Looking through `view`, orbiting (when asked to) as `control` says.
    #[must_use]
    pub const fn new(view: Camera, control: CameraControl) -> Self {
        Self {
            view,
            control,
            show_helpers: true,
            all_helpers: false,
        }
    }

    /// Looks through `camera` (a new document's, a reset): orbiting turns around the point
    /// ahead of it.
    pub fn look_through(&mut self, camera: &Camera) {
        self.view = camera.clone();
        self.control.follow(camera);
    }
}
