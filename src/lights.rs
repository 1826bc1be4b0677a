//! The scene's lights and material as the shaders take them: the one conversion from user
//! units (degrees, unnormalised directions, flashlights on the camera) to shader values, in
//! f64.
//!
//! The GPU's `render::shaders::gpu_types::to_gpu` and the f64 reference (`reference::shading`) both
//! start from [`Lights::prepare`] and [`specular_params`], so the two renderers shade the same
//! inputs and the reference measures only what happens after this step. Beside
//! [`crate::attenuation`] and [`crate::guards`], it belongs to neither renderer.

use glam::DVec3;

use crate::guards::safe_normalize;
use crate::scene::{
    LightColors, MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS, Scene, ShadingModel, SpecularGate,
};

/// The material and model parameters that shape the specular term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularParams {
    /// The exponent (validated >= 1).
    pub shininess: f64,
    /// Phong or Blinn-Phong.
    pub model: ShadingModel,
    /// Classic or gated by N·L.
    pub gate: SpecularGate,
}

fn colors(c: &LightColors) -> (DVec3, DVec3, DVec3) {
    let v = |a: [f32; 3]| DVec3::from(a.map(f64::from));
    (v(c.ambient), v(c.diffuse), v(c.specular))
}

/// A directional light ready to shade: L is constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirLight {
    /// Unit vector towards the light: normalize(−direction).
    pub to_light: DVec3,
    /// Ambient, diffuse, specular colours.
    pub ambient: DVec3,
    /// See `ambient`.
    pub diffuse: DVec3,
    /// See `ambient`.
    pub specular: DVec3,
}

/// A point light ready to shade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// World position.
    pub position: DVec3,
    /// (Kc, Kl, Kq).
    pub attenuation: DVec3,
    /// Ambient, diffuse, specular colours.
    pub ambient: DVec3,
    /// See `ambient`.
    pub diffuse: DVec3,
    /// See `ambient`.
    pub specular: DVec3,
}

/// A spotlight ready to shade: cone cosines precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// World position (the eye when attached to the camera).
    pub position: DVec3,
    /// Unit direction the cone points.
    pub direction: DVec3,
    /// cos(outer cutoff).
    pub cos_outer: f64,
    /// max(cos(inner) − cos(outer), 0): the soft edge's width in cosine.
    pub epsilon: f64,
    /// (Kc, Kl, Kq).
    pub attenuation: DVec3,
    /// Ambient, diffuse, specular colours.
    pub ambient: DVec3,
    /// See `ambient`.
    pub diffuse: DVec3,
    /// See `ambient`.
    pub specular: DVec3,
}

/// The enabled lights of a scene, prepared in f64 (the reference's `to_gpu`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lights {
    /// The sun, if enabled.
    pub dir: Option<DirLight>,
    /// Enabled point lights.
    pub points: Vec<PointLight>,
    /// Enabled spotlights.
    pub spots: Vec<SpotLight>,
}

/// The cone cosines of a spotlight: (cos outer, max(cos inner − cos outer, 0)).
#[must_use]
pub fn spot_cone(inner_deg: f32, outer_deg: f32) -> (f64, f64) {
    let cos_inner = f64::from(inner_deg).to_radians().cos();
    let cos_outer = f64::from(outer_deg).to_radians().cos();
    (cos_outer, (cos_inner - cos_outer).max(0.0))
}

impl Lights {
    /// Prepares the enabled lights of a sanitized `scene` (at most the maximum count of each
    /// kind), normalising directions (a zero direction falls back to straight down) and
    /// resolving flashlights to the camera. The GPU's `to_gpu` starts from this too.
    #[must_use]
    pub fn prepare(scene: &Scene) -> Self {
        let att = |a: &crate::scene::Attenuation| {
            DVec3::new(
                f64::from(a.constant),
                f64::from(a.linear),
                f64::from(a.quadratic),
            )
        };
        let dir = scene.active_directional_light().map(|d| {
            let (ambient, diffuse, specular) = colors(&d.colors);
            let direction = DVec3::from(d.direction.map(f64::from));
            DirLight {
                to_light: safe_normalize(-direction, DVec3::Y),
                ambient,
                diffuse,
                specular,
            }
        });
        let points = scene
            .active_point_lights()
            .take(MAX_POINT_LIGHTS)
            .map(|p| {
                let (ambient, diffuse, specular) = colors(&p.colors);
                PointLight {
                    position: DVec3::from(p.position.map(f64::from)),
                    attenuation: att(&p.attenuation),
                    ambient,
                    diffuse,
                    specular,
                }
            })
            .collect();
        let spots = scene
            .active_spot_lights()
            .take(MAX_SPOT_LIGHTS)
            .map(|s| {
                let (ambient, diffuse, specular) = colors(&s.colors);
                let (position, direction) = scene.spot_pose_f64(s);
                let (cos_outer, epsilon) = spot_cone(s.inner_cutoff_deg, s.outer_cutoff_deg);
                SpotLight {
                    position,
                    direction: safe_normalize(direction, DVec3::NEG_Y),
                    cos_outer,
                    epsilon,
                    attenuation: att(&s.attenuation),
                    ambient,
                    diffuse,
                    specular,
                }
            })
            .collect();
        Self { dir, points, spots }
    }
}

/// The specular parameters of a scene's surfaces of exponent `shininess` (a material's).
#[must_use]
pub fn specular_params(scene: &Scene, shininess: f64) -> SpecularParams {
    SpecularParams {
        shininess,
        model: scene.render.shading,
        gate: scene.render.specular_gate,
    }
}
