//! The camera of a scene: where the viewer stands and how the frame is projected.
//!
//! Stored the way the classic program keeps it (position, yaw, pitch in degrees, a vertical
//! field of view), so a preset reads like that program's numbers. The matrices are derived on
//! use, in f32 for the GPU ([`Camera::clip_from_world`]) and in f64 for the reference
//! ([`Camera::basis_f64`]); both start from the same degrees.

use glam::{DVec3, Mat4, Vec3};
use serde::{Deserialize, Serialize};

/// A perspective fly camera with world up +Y.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Camera {
    /// Eye position in world units; each coordinate within ±[`crate::scene::MAX_COORDINATE`].
    /// Default (0, 0, 3).
    pub position: [f32; 3],
    /// Heading in degrees, any finite value; −90 looks down −Z. Default −90.
    pub yaw_deg: f32,
    /// Elevation in degrees, −89 to 89 (keeps the view off the poles). Default 0.
    pub pitch_deg: f32,
    /// Vertical field of view in degrees, 0 < fov < 180 (the editor's zoom keeps 1 to 45).
    /// Default 45.
    pub fov_deg: f32,
    /// Near clip distance in world units, 0 < near < far. Default 0.1.
    pub near: f32,
    /// Far clip distance in world units. Default 100.
    pub far: f32,
    /// Fly speed in world units per second, >= 0. Default 2.5.
    pub move_speed: f32,
    /// Mouse-look rate in degrees per pixel, >= 0. Default 0.1.
    pub mouse_sensitivity: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            position: [0.0, 0.0, 3.0],
            yaw_deg: -90.0,
            pitch_deg: 0.0,
            fov_deg: 45.0,
            near: 0.1,
            far: 100.0,
            move_speed: 2.5,
            mouse_sensitivity: 0.1,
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

    /// `clip_from_view` for the given aspect ratio (width / height), depth 0..1 as wgpu expects.
    #[must_use]
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_deg.to_radians(), aspect, self.near, self.far)
    }

    /// `clip_from_world` for the given aspect ratio.
    #[must_use]
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
