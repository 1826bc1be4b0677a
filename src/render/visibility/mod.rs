//! What a pass draws, on the CPU: which objects are in view, their order and which faces are
//! culled ([`draw_order`]), and which lights reach each object ([`light_lists`]).

pub mod draw_order;
pub mod light_lists;

use glam::{DMat4, DVec3};

use crate::scene::Scene;

/// The frame a pass draws, as culling sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The whole frame's width over its height.
    pub aspect: f64,
    /// Clip space (reversed depth) from world space relative to the eye: the tile's, where
    /// a tile of a larger frame is drawn.
    pub clip_from_rel: DMat4,
    /// The eye, in world space.
    pub eye: DVec3,
}

impl View {
    /// The view of a sanitized scene's camera into a frame of `aspect`, `tile` the part of
    /// it drawn (identity: all of it; see `render::tools::headless::tile_transform`).
    #[must_use]
    pub fn new(scene: &Scene, aspect: f64, tile: DMat4) -> Self {
        let c = &scene.camera;
        let basis = c.basis_f64();
        let fov = f64::from(c.fov_deg).to_radians();
        let view = DMat4::look_to_rh(DVec3::ZERO, basis.front, DVec3::Y);
        // Reversed depth (near → 1, far → 0), as `Camera::clip_from_view`: near and far
        // swapped.
        let proj = DMat4::perspective_rh(fov, aspect, f64::from(c.far), f64::from(c.near));
        Self {
            aspect,
            clip_from_rel: tile * proj * view,
            eye: basis.eye,
        }
    }
}
