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

/// A mouse button, as the navigation schemes name them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Button {
    /// The primary button.
    Left,
    /// The wheel button.
    Middle,
    /// The secondary button.
    Right,
}

/// A drag that moves the view: a button, with Shift held, not held, or either (None).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ViewDrag {
    /// The button dragged.
    pub button: Button,
    /// Whether Shift must be held (None: either way).
    pub shift: Option<bool>,
}

const fn drag(button: Button, shift: Option<bool>) -> ViewDrag {
    ViewDrag { button, shift }
}

/// Which mouse buttons move the view, as in the editors people know. Whatever the scheme,
/// a press on a gizmo handle moves the light, never the view.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum MouseScheme {
    /// The classic program's and lightlab's first: fly looks with the right button; orbit
    /// turns with the left, pans with the middle or Shift+left.
    #[default]
    Classic,
    /// Blender: the middle button turns (fly: looks), Shift+middle pans; the left button
    /// only selects and drags handles.
    Blender,
    /// Godot: the middle button turns, Shift+middle pans; fly looks with the right button
    /// (freelook).
    Godot,
    /// The three.js editor: the left button turns, the right pans; fly looks with the right.
    ThreeJs,
}

impl MouseScheme {
    /// All of them, in menu order.
    pub const ALL: [Self; 4] = [Self::Classic, Self::Blender, Self::Godot, Self::ThreeJs];

    /// Its name.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::Classic => "Classic",
            Self::Blender => "Blender",
            Self::Godot => "Godot",
            Self::ThreeJs => "three.js editor",
        }
    }

    /// The drags that turn the view around the target in orbit mode.
    #[must_use]
    pub const fn orbit(self) -> [ViewDrag; 2] {
        match self {
            Self::Classic => [drag(Button::Left, Some(false)), drag(Button::Right, None)],
            Self::ThreeJs => [
                drag(Button::Left, Some(false)),
                drag(Button::Left, Some(false)),
            ],
            Self::Blender | Self::Godot => [
                drag(Button::Middle, Some(false)),
                drag(Button::Middle, Some(false)),
            ],
        }
    }

    /// The drags that pan the target in orbit mode (checked before the orbit's).
    #[must_use]
    pub const fn pan(self) -> [ViewDrag; 2] {
        match self {
            Self::Classic => [drag(Button::Middle, None), drag(Button::Left, Some(true))],
            Self::Blender | Self::Godot => [
                drag(Button::Middle, Some(true)),
                drag(Button::Middle, Some(true)),
            ],
            Self::ThreeJs => [drag(Button::Right, None), drag(Button::Middle, None)],
        }
    }

    /// The button that looks around in fly mode.
    #[must_use]
    pub const fn look(self) -> Button {
        match self {
            Self::Blender => Button::Middle,
            Self::Classic | Self::Godot | Self::ThreeJs => Button::Right,
        }
    }

    /// Whether a left-drag on empty space is free in `mode` (it then selects in a box): no
    /// drag of the view uses the left button.
    #[must_use]
    pub fn left_drag_free(self, mode: CameraMode) -> bool {
        match mode {
            CameraMode::Fly => !matches!(self.look(), Button::Left),
            CameraMode::Orbit => !self
                .orbit()
                .into_iter()
                .chain(self.pan())
                .any(|d| matches!(d.button, Button::Left)),
        }
    }

    /// What the mouse does in `mode`, in a line (the viewport's hint).
    #[must_use]
    pub const fn hint(self, mode: CameraMode) -> &'static str {
        match (self, mode) {
            (Self::Blender, CameraMode::Fly) => {
                "click, then W A S D Q E to fly · middle-drag to look · wheel zooms · drag \
                 selects in a box"
            }
            (Self::Classic | Self::Godot | Self::ThreeJs, CameraMode::Fly) => {
                "click, then W A S D Q E to fly · right-drag to look · wheel zooms · drag \
                 selects in a box"
            }
            (Self::Classic, CameraMode::Orbit) => {
                "drag to orbit · Shift+drag or middle-drag to pan · wheel dollies"
            }
            (Self::Blender | Self::Godot, CameraMode::Orbit) => {
                "middle-drag to orbit · Shift+middle-drag to pan · wheel dollies · drag \
                 selects in a box"
            }
            (Self::ThreeJs, CameraMode::Orbit) => {
                "drag to orbit · right-drag to pan · wheel dollies"
            }
        }
    }
}

/// Camera navigation state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CameraControl {
    /// Fly or orbit.
    pub mode: CameraMode,
    /// The point orbit mode turns around.
    pub target: [f32; 3],
    /// Which buttons move the view (remembered in the session).
    pub scheme: MouseScheme,
}

impl Default for CameraControl {
    fn default() -> Self {
        Self {
            mode: CameraMode::Fly,
            target: [0.0; 3],
            scheme: MouseScheme::Classic,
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
    /// Draw the ground grid and the world axes (View menu; default on).
    pub show_grid: bool,
    /// The light's range: histogram, clipping overlay, Meter (View menu; all off).
    pub light_range: LightRange,
}

/// What the editor shows of the light's range (none of it by default: the viewport then
/// draws Clamp at 0 EV without the float frame).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LightRange {
    /// Measure each new frame's float frame: the histogram and the clipped share in the
    /// Rendering section, and Meter.
    pub measure: bool,
    /// Stripe the pixels a channel of which exceeds 1 after the exposure.
    pub clipping: bool,
    /// Meter on every measured frame (needs `measure`).
    pub continuous_meter: bool,
}

impl LightRange {
    /// Whether the viewport draws through the float frame for it.
    #[must_use]
    pub const fn needs_float_frame(&self) -> bool {
        self.measure || self.clipping
    }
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
            show_grid: true,
            light_range: LightRange {
                measure: false,
                clipping: false,
                continuous_meter: false,
            },
        }
    }

    /// Looks through `camera` (a new document's, a reset): orbiting turns around the point
    /// ahead of it.
    pub fn look_through(&mut self, camera: &Camera) {
        self.view = camera.clone();
        self.control.follow(camera);
    }
}

/// A preset view: looking at the pivot from one world axis (Blender's numpad views, in
/// lightlab's y-up world: the front view looks from +z, the default camera's side).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewFrom {
    /// From +x (right view).
    PosX,
    /// From −x (left view).
    NegX,
    /// From +y (top view).
    PosY,
    /// From −y (bottom view).
    NegY,
    /// From +z (front view).
    PosZ,
    /// From −z (back view).
    NegZ,
}

impl ViewFrom {
    /// The unit vector from the pivot toward the eye.
    #[must_use]
    pub const fn axis(self) -> glam::DVec3 {
        match self {
            Self::PosX => glam::DVec3::X,
            Self::NegX => glam::DVec3::NEG_X,
            Self::PosY => glam::DVec3::Y,
            Self::NegY => glam::DVec3::NEG_Y,
            Self::PosZ => glam::DVec3::Z,
            Self::NegZ => glam::DVec3::NEG_Z,
        }
    }

    /// Its name in menus.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::PosX => "Right (from +x)",
            Self::NegX => "Left (from −x)",
            Self::PosY => "Top (from +y)",
            Self::NegY => "Bottom (from −y)",
            Self::PosZ => "Front (from +z)",
            Self::NegZ => "Back (from −z)",
        }
    }

    /// All six.
    pub const ALL: [Self; 6] = [
        Self::PosZ,
        Self::NegZ,
        Self::PosX,
        Self::NegX,
        Self::PosY,
        Self::NegY,
    ];
}

impl Navigation {
    /// Turns the view to look at its pivot from `from`, at the distance it has now: the
    /// orbit target in orbit mode, or in fly mode while the view still looks straight at it
    /// (one preset view after another turns around the same point); else the surface in the
    /// middle of the view (or a point 4 units ahead), which becomes the orbit target. Top
    /// and bottom are tilted by the pitch limit's last degree.
    pub fn view_from(&mut self, from: ViewFrom, scene: &crate::scene::Scene) {
        let b = self.view.basis_f64();
        let target = glam::DVec3::from(self.control.target.map(f64::from));
        let looked_at = (target - b.eye)
            .try_normalize()
            .is_some_and(|d| d.dot(b.front) > 1.0 - 1e-6);
        let pivot = match self.control.mode {
            CameraMode::Orbit => target,
            CameraMode::Fly if looked_at => target,
            CameraMode::Fly => {
                let t = crate::raycast::first_container_surface(scene, b.eye, b.front)
                    .map_or(4.0, |(t, _)| t);
                b.eye + b.front * t
            }
        };
        let distance = (b.eye - pivot).length().max(0.5);
        let Some((yaw, pitch)) = crate::scene::look_at(pivot + from.axis(), pivot) else {
            return;
        };
        // Looking straight up or down has no yaw: keep facing -z (north up on screen).
        let yaw = if matches!(from, ViewFrom::PosY | ViewFrom::NegY) {
            -90.0
        } else {
            yaw
        };
        self.view.yaw_deg = yaw;
        self.view.pitch_deg =
            pitch.clamp(crate::scene::PITCH_DEG.ui.0, crate::scene::PITCH_DEG.ui.1);
        let front = self.view.basis_f64().front;
        self.view.position = (pivot - front * distance).as_vec3().to_array();
        self.control.target = pivot.as_vec3().to_array();
    }
}
