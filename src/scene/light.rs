//! Light casters as the user edits them: a directional "sun", point lights and spotlights.
//!
//! These are the first of the three layers per light (see `ARCHITECTURE.md`): plain data in the user's
//! units (degrees, world units, linear RGB). The renderer's `to_gpu` and the reference's
//! preparation turn them into shader values; validation (`scene::validate`) states the ranges.
//! A light's `direction` always points *from the light into the scene*, as in the lecture.

use serde::{Deserialize, Serialize};

use super::limits::{Bound, Limit};

/// A spotlight's inner cutoff in degrees: above 0 and below 90 (and at most the outer).
pub const INNER_CUTOFF_DEG: Limit = Limit {
    default: 12.5,
    min: Bound::Open(0.0),
    max: Bound::Open(90.0),
    ui: (0.1, 89.9),
    clamp: (0.0, 89.99),
};
/// A spotlight's outer cutoff in degrees: above 0 and below 90 (and at least the inner).
pub const OUTER_CUTOFF_DEG: Limit = Limit {
    default: 15.0,
    ..INNER_CUTOFF_DEG
};

/// The three Phong colour terms every light carries, in linear RGB.
///
/// Each channel is a non-negative multiplier (it may exceed 1 for bright lights; the editor
/// shows it as a colour times an intensity).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightColors {
    /// Light added regardless of orientation, times the diffuse texel. Default 0.05 grey.
    pub ambient: [f32; 3],
    /// Lambert term colour, times max(N·L, 0) and the diffuse texel. Default 0.8 grey.
    pub diffuse: [f32; 3],
    /// Highlight colour, times the specular factor and the specular texel. Default 1.0 grey.
    pub specular: [f32; 3],
}

impl LightColors {
    /// Colours from three grey levels.
    #[must_use]
    pub const fn grey(ambient: f32, diffuse: f32, specular: f32) -> Self {
        Self {
            ambient: [ambient; 3],
            diffuse: [diffuse; 3],
            specular: [specular; 3],
        }
    }

    /// Colours from one hue, the way the chapter's atmospheres are built: ambient is a tenth of
    /// it, diffuse and specular are the colour itself.
    #[must_use]
    pub fn from_hue(colour: [f32; 3]) -> Self {
        Self {
            ambient: colour.map(|c| 0.1 * c),
            diffuse: colour,
            specular: colour,
        }
    }
}

impl Default for LightColors {
    fn default() -> Self {
        Self::grey(0.05, 0.8, 1.0)
    }
}

/// The constant, linear and quadratic terms of F_att = 1 / (Kc + Kl·d + Kq·d²).
///
/// Valid: each term in [`crate::scene::ATTENUATION_TERM`], not all zero.
/// Default (1, 0.09, 0.032), the Ogre3D row for a range of 50 units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Attenuation {
    /// Kc, unitless. Usually 1, which keeps F_att <= 1.
    pub constant: f32,
    /// Kl, per world unit.
    pub linear: f32,
    /// Kq, per world unit squared.
    pub quadratic: f32,
}

impl Attenuation {
    /// The triplet (Kc, Kl, Kq).
    #[must_use]
    pub const fn new(constant: f32, linear: f32, quadratic: f32) -> Self {
        Self {
            constant,
            linear,
            quadratic,
        }
    }
}

impl Default for Attenuation {
    fn default() -> Self {
        Self::new(1.0, 0.09, 0.032)
    }
}

/// A light infinitely far away: parallel rays, no attenuation (the sun).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DirectionalLight {
    /// Shown in the editor's light list. Default "Sun".
    pub name: String,
    /// A disabled light contributes nothing and its code is left out of the shader. Default true.
    pub enabled: bool,
    /// Direction the rays travel, from the light into the scene, in world space; any non-zero
    /// length (normalised on use). Default (−0.2, −1, −0.3).
    pub direction: [f32; 3],
    /// Phong colours. Default ambient 0.05, diffuse 0.4, specular 0.5 grey.
    pub colors: LightColors,
}

impl Default for DirectionalLight {
    fn default() -> Self {
        Self {
            name: "Sun".to_owned(),
            enabled: true,
            direction: [-0.2, -1.0, -0.3],
            colors: LightColors::grey(0.05, 0.4, 0.5),
        }
    }
}

/// A light at a point that shines in all directions and fades with distance (a bulb).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PointLight {
    /// Shown in the editor's light list. Default "Point light".
    pub name: String,
    /// A disabled light contributes nothing. Default true.
    pub enabled: bool,
    /// Position in world units; each coordinate within ±[`crate::scene::MAX_COORDINATE`].
    /// Default the origin.
    pub position: [f32; 3],
    /// Phong colours. Default ambient 0.05, diffuse 0.8, specular 1.0 grey.
    pub colors: LightColors,
    /// Distance fall-off; applies to all three colour terms. Default range 50 (1, 0.09, 0.032).
    pub attenuation: Attenuation,
}

impl Default for PointLight {
    fn default() -> Self {
        Self {
            name: "Point light".to_owned(),
            enabled: true,
            position: [0.0; 3],
            colors: LightColors::default(),
            attenuation: Attenuation::default(),
        }
    }
}

/// A point light restricted to a cone with a soft edge (a flashlight or a street lamp).
///
/// Inside the inner cone the intensity is 1, outside the outer cone 0, and in between
/// it falls linearly in the cosine of the angle: I = clamp((θ − cos outer)/(cos inner − cos
/// outer), 0, 1). Inner == outer gives a hard edge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpotLight {
    /// Shown in the editor's light list. Default "Flashlight".
    pub name: String,
    /// A disabled light contributes nothing. Default true.
    pub enabled: bool,
    /// When true the light sits at the camera and points along its front, and `position` and
    /// `direction` are ignored (they keep their values for when it is detached). Default false.
    pub attach_to_camera: bool,
    /// Position in world units (ignored while attached). Default the origin.
    pub position: [f32; 3],
    /// Direction the cone points, from the light into the scene; non-zero (ignored while
    /// attached). Default (0, 0, −1).
    pub direction: [f32; 3],
    /// Half-angle of the fully lit cone in degrees, at most the outer. Default and range:
    /// [`INNER_CUTOFF_DEG`].
    pub inner_cutoff_deg: f32,
    /// Half-angle where the light reaches zero in degrees, at least the inner. Default and
    /// range: [`OUTER_CUTOFF_DEG`].
    pub outer_cutoff_deg: f32,
    /// Phong colours. Default ambient 0, diffuse 1, specular 1 grey.
    pub colors: LightColors,
    /// Distance fall-off. Default range 50 (1, 0.09, 0.032).
    pub attenuation: Attenuation,
}

impl Default for SpotLight {
    fn default() -> Self {
        Self {
            name: "Flashlight".to_owned(),
            enabled: true,
            attach_to_camera: false,
            position: [0.0; 3],
            direction: [0.0, 0.0, -1.0],
            inner_cutoff_deg: INNER_CUTOFF_DEG.default,
            outer_cutoff_deg: OUTER_CUTOFF_DEG.default,
            colors: LightColors::grey(0.0, 1.0, 1.0),
            attenuation: Attenuation::default(),
        }
    }
}
