//! The camera of a scene: where the viewer stands and how the frame is projected.
//!
//! Stored the way the classic program keeps it (position, yaw, pitch in degrees, a vertical
//! field of view), so a preset reads like that program's numbers. The matrices are derived on
//! use, in f32 for the GPU ([`Camera::clip_from_world`]) and in f64 for the reference
//! ([`Camera::basis_f64`]); both start from the same degrees.

use glam::{DVec3, Mat4, Vec3};
use serde::{Deserialize, Serialize};

use super::MAX_COORDINATE;
use super::limits::{Bound, Limit};

/// Heading in degrees: any finite value (sanitising keeps it within ±1e6).
pub const YAW_DEG: Limit = Limit {
    default: -90.0,
    min: Bound::Unbounded,
    max: Bound::Unbounded,
    ui: (-180.0, 180.0),
    clamp: (-1.0e6, 1.0e6),
};
/// Elevation in degrees, ±89: keeps the view off the poles, where yaw loses its meaning.
pub const PITCH_DEG: Limit = Limit::closed(0.0, -89.0, 89.0);
/// Vertical field of view in degrees, strictly between 0 and 180; the editor's zoom keeps 1 to
/// 45 (the classic program's).
pub const FOV_DEG: Limit = Limit {
    default: 45.0,
    min: Bound::Open(0.0),
    max: Bound::Open(180.0),
    ui: (1.0, 45.0),
    clamp: (0.01, 179.0),
};
/// Near clip distance: > 0 (and below `far`). Drawn with at least 1e-6.
pub const NEAR: Limit = Limit {
    default: 0.1,
    min: Bound::Open(0.0),
    max: Bound::Unbounded,
    ui: (1.0e-6, 1.0e6),
    clamp: (1.0e-6, 1.0e6),
};
/// Far clip distance: above `near`, at most 1e9.
pub const FAR: Limit = Limit {
    default: 100.0,
    min: Bound::Unbounded,
    max: Bound::Closed(1.0e9),
    ui: (1.0, 1.0e9),
    clamp: (1.0e-6, 1.0e9),
};
/// Fly speed in world units per second; the editor offers 0.1 to 50.
pub const MOVE_SPEED: Limit = Limit::closed(2.5, 0.0, MAX_COORDINATE).with_ui(0.1, 50.0);
/// Mouse-look rate in degrees per pixel.
pub const MOUSE_SENSITIVITY: Limit = Limit::closed(0.1, 0.0, 360.0).with_ui(0.01, 1.0);

/// A perspective fly camera with world up +Y.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Camera {
    /// Eye position in world units, each coordinate in [`super::COORDINATE`]. Default (0, 0, 3).
    pub position: [f32; 3],
    /// Heading in degrees; −90 looks down −Z. Default and range: [`YAW_DEG`].
    pub yaw_deg: f32,
    /// Elevation in degrees. Default and range: [`PITCH_DEG`].
    pub pitch_deg: f32,
    /// Vertical field of view in degrees. Default and range: [`FOV_DEG`].
    pub fov_deg: f32,
    /// Near clip distance in world units, below `far`. Default and range: [`NEAR`].
    pub near: f32,
    /// Far clip distance in world units, above `near`. Default and range: [`FAR`].
    pub far: f32,
    /// Fly speed in world units per second. Default and range: [`MOVE_SPEED`].
    pub move_speed: f32,
    /// Mouse-look rate in degrees per pixel. Default and range: [`MOUSE_SENSITIVITY`].
    pub mouse_sensitivity: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            position: [0.0, 0.0, 3.0],
            yaw_deg: YAW_DEG.default,
            pitch_deg: PITCH_DEG.default,
            fov_deg: FOV_DEG.default,
            near: NEAR.default,
            far: FAR.default,
            move_speed: MOVE_SPEED.default,
            mouse_sensitivity: MOUSE_SENSITIVITY.default,
        }
    }
}

/// The camera's orthonormal frame in f64: eye, front, right and up, all in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraBasis {
    /// Eye position.
    pub eye: DVec3,
    /// Unit view direction.
    pub front: DVec3,
    /// Unit right vector (front × world up).
    pub right: DVec3,
    /// Unit up vector (right × front).
    pub up: DVec3,
}

impl Camera {
    /// The unit view direction from yaw and pitch, in f64 (the classic program's formula).
    #[must_use]
    pub fn front_f64(&self) -> DVec3 {
        let yaw = f64::from(self.yaw_deg).to_radians();
        let pitch = f64::from(self.pitch_deg).to_radians();
        DVec3::new(
            yaw.cos() * pitch.cos(),
            pitch.sin(),
            yaw.sin() * pitch.cos(),
        )
        .normalize()
    }

    /// Eye, front, right and up in f64.
    #[must_use]
    pub fn basis_f64(&self) -> CameraBasis {
        let front = self.front_f64();
        let right = front.cross(DVec3::Y).normalize();
        let up = right.cross(front).normalize();
        CameraBasis {
            eye: DVec3::from(self.position.map(f64::from)),
            front,
            right,
            up,
        }
    }

    /// The unit view direction in f32.
    #[must_use]
    pub fn front(&self) -> Vec3 {
        self.front_f64().as_vec3()
    }

    /// `view_from_world`: a right-handed look-at along [`Camera::front`].
    #[must_use]
    pub fn view_from_world(&self) -> Mat4 {
        let eye = Vec3::from(self.position);
        Mat4::look_to_rh(eye, self.front(), Vec3::Y)
    }

    /// `clip_from_view` for the given aspect ratio (width / height), with reversed depth:
    /// the near plane maps to 1 and the far plane to 0 (the renderer clears depth to 0 and
    /// keeps the greater). With a float depth buffer this spreads precision evenly over
    /// distance, so no near/far ratio the user picks makes surfaces fight. Keep in sync with
    /// `render::shaders::gpu_types::clip_from_rel`.
    #[must_use]
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        // perspective_rh with near and far swapped is exactly the reversed projection.
        Mat4::perspective_rh(self.fov_deg.to_radians(), aspect, self.far, self.near)
    }

    /// `clip_from_world` for the given aspect ratio.
    #[must_use]
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }
}

/// The yaw and pitch (degrees) that turn a camera at `eye` toward `target` (None when they
/// are the same point): the inverse of [`Camera::front_f64`].
#[must_use]
pub fn look_at(eye: DVec3, target: DVec3) -> Option<(f32, f32)> {
    let d = (target - eye).try_normalize()?;
    let pitch = d.y.clamp(-1.0, 1.0).asin().to_degrees();
    let yaw = d.z.atan2(d.x).to_degrees();
    Some((yaw as f32, pitch as f32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn looking_at_a_point_turns_the_front_toward_it() {
        let eye = DVec3::new(1.0, 2.0, 3.0);
        let target = DVec3::new(-2.0, 0.5, 7.0);
        let (yaw_deg, pitch_deg) = look_at(eye, target).expect("distinct points");
        let camera = Camera {
            yaw_deg,
            pitch_deg,
            ..Camera::default()
        };
        let towards = (target - eye).normalize();
        assert!((camera.front_f64() - towards).length() < 1e-6);
        assert_eq!(look_at(eye, eye), None);
    }

    #[test]
    fn default_camera_looks_down_negative_z() {
        let basis = Camera::default().basis_f64();
        assert!((basis.front - DVec3::NEG_Z).length() < 1e-12);
        assert!((basis.right - DVec3::X).length() < 1e-12);
        assert!((basis.up - DVec3::Y).length() < 1e-12);
    }

    #[test]
    fn f32_and_f64_frames_agree() {
        let camera = Camera {
            yaw_deg: 33.0,
            pitch_deg: -20.0,
            ..Camera::default()
        };
        let view = camera.view_from_world();
        let basis = camera.basis_f64();
        // A point one unit in front of the eye lands on the view axis at z = -1.
        let p = (basis.eye + basis.front).as_vec3();
        let q = view.transform_point3(p);
        assert!(q.x.abs() < 1e-5 && q.y.abs() < 1e-5 && (q.z + 1.0).abs() < 1e-5);
    }
}
