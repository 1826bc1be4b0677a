//! The viewport's geometry on the CPU, in f64: where a point appears on screen, the ray
//! under a pointer, the surface it meets (the scene's ray caster, [`crate::raycast`]) and a
//! light cube's size on screen. What a click picks is the icons' (`icons.rs`).

use glam::DVec3;

use crate::scene::{Camera, Scene};

/// The view of `camera` in `rect` (points).
#[derive(Clone, Copy, Debug)]
pub struct View<'a> {
    /// The camera.
    pub camera: &'a Camera,
    /// The viewport's rectangle.
    pub rect: egui::Rect,
}

#[cfg(test)]
impl<'a> View<'a> {
    /// The view of `camera` in an 800×600 viewport at the origin (the unit tests' view).
    #[must_use]
    pub fn test_800x600(camera: &'a Camera) -> Self {
        Self {
            camera,
            rect: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0)),
        }
    }
}

impl View<'_> {
    fn tan_half_y(&self) -> f64 {
        (f64::from(self.camera.fov_deg).to_radians() / 2.0).tan()
    }

    fn aspect(&self) -> f64 {
        f64::from(self.rect.width().max(1.0)) / f64::from(self.rect.height().max(1.0))
    }

    /// Where world point `p` appears, or None behind the eye.
    #[must_use]
    pub fn project(&self, p: DVec3) -> Option<egui::Pos2> {
        let b = self.camera.basis_f64();
        let rel = p - b.eye;
        let z = rel.dot(b.front);
        if z <= f64::from(self.camera.near) {
            return None;
        }
        let t = self.tan_half_y();
        let x = rel.dot(b.right) / (z * t * self.aspect());
        let y = rel.dot(b.up) / (z * t);
        let c = self.rect.center();
        Some(egui::pos2(
            c.x + (x as f32) * self.rect.width() / 2.0,
            c.y - (y as f32) * self.rect.height() / 2.0,
        ))
    }

    /// The unit direction of the ray through screen point `pos`.
    #[must_use]
    pub fn ray(&self, pos: egui::Pos2) -> DVec3 {
        let b = self.camera.basis_f64();
        let c = self.rect.center();
        let x = f64::from((pos.x - c.x) / (self.rect.width().max(1.0) / 2.0));
        let y = f64::from((c.y - pos.y) / (self.rect.height().max(1.0) / 2.0));
        let t = self.tan_half_y();
        (b.front + b.right * (x * t * self.aspect()) + b.up * (y * t)).normalize()
    }

    /// The point of a container the ray through `pos` meets first.
    #[must_use]
    pub fn surface_under(&self, scene: &Scene, pos: egui::Pos2) -> Option<DVec3> {
        let eye = self.camera.basis_f64().eye;
        let d = self.ray(pos);
        crate::raycast::first_container_hit(scene, eye, d).map(|(t, _)| eye + d * t)
    }

    /// Half a light cube's size on screen at `distance`, in points.
    #[must_use]
    pub fn cube_radius(&self, distance: f64) -> f32 {
        let half = f64::from(crate::scene::LIGHT_CUBE_SCALE) / 2.0;
        (half / (distance.max(1e-6) * self.tan_half_y()) * f64::from(self.rect.height()) / 2.0)
            as f32
    }
}
