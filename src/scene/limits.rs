//! The numeric rules of the scene's fields, each written once.
//!
//! A [`Limit`] holds a field's default, the range validation accepts (each side open or
//! closed), the range the editor's widgets offer, and the range [`super::Scene::sanitized`]
//! clamps to. The constants sit next to their fields (`scene::light`, `scene::camera`,
//! `scene::material`, `scene`); `Default`, validation, sanitising and the editor's sliders all
//! read them, and a test walks every field through its limit ([`FIELDS`]).
//!
//! The clamp range may reach past the valid range: it is what the renderers can draw, and the
//! hazards between the two (shininess 0, a cutoff of 0°) are the guards' job, not the user's.

use std::ops::RangeInclusive;

/// One side of a valid range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// The value itself is allowed (`>=` or `<=`).
    Closed(f32),
    /// Only values beyond it are allowed (`>` or `<`).
    Open(f32),
    /// No bound on this side (only finiteness).
    Unbounded,
}

/// A numeric field's default and ranges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// The value `Default` gives.
    pub default: f32,
    /// The lower side of the valid range.
    pub min: Bound,
    /// The upper side of the valid range.
    pub max: Bound,
    /// What the editor's slider or drag value offers (inside the valid range).
    pub ui: (f32, f32),
    /// What sanitising clamps to (NaN becomes the default).
    pub clamp: (f32, f32),
}

impl Limit {
    /// A closed range `min..=max` that the editor and sanitising use as they are.
    #[must_use]
    pub const fn closed(default: f32, min: f32, max: f32) -> Self {
        Self {
            default,
            min: Bound::Closed(min),
            max: Bound::Closed(max),
            ui: (min, max),
            clamp: (min, max),
        }
    }

    /// The same limit with another editor range.
    #[must_use]
    pub const fn with_ui(self, lo: f32, hi: f32) -> Self {
        Self {
            ui: (lo, hi),
            ..self
        }
    }

    /// The same limit with another sanitising range.
    #[must_use]
    pub const fn with_clamp(self, lo: f32, hi: f32) -> Self {
        Self {
            clamp: (lo, hi),
            ..self
        }
    }

    /// The same limit with another default (a shared bound used for a field of its own).
    #[must_use]
    pub const fn with_default(self, default: f32) -> Self {
        Self { default, ..self }
    }

    /// The editor's range, for `Slider::new` and `DragValue::range`.
    #[must_use]
    pub const fn ui_range(&self) -> RangeInclusive<f32> {
        self.ui.0..=self.ui.1
    }

    /// The rule `x` breaks, as validation words it ("must be >= 0, got -1"); None when valid.
    #[must_use]
    pub fn problem(&self, x: f32) -> Option<String> {
        if !x.is_finite() {
            return Some(format!("must be a finite number, got {x}"));
        }
        let low = match self.min {
            Bound::Closed(m) if x < m => Some(format!(">= {m}")),
            Bound::Open(m) if x <= m => Some(format!("> {m}")),
            _ => None,
        };
        let high = match self.max {
            Bound::Closed(m) if x > m => Some(format!("<= {m}")),
            Bound::Open(m) if x >= m => Some(format!("< {m}")),
            _ => None,
        };
        low.or(high).map(|rule| format!("must be {rule}, got {x}"))
    }

    /// Whether `x` is valid.
    #[must_use]
    pub fn accepts(&self, x: f32) -> bool {
        self.problem(x).is_none()
    }

    /// `x` made drawable: NaN becomes the default, the rest is clamped (±∞ to the ends).
    #[must_use]
    pub fn sanitize(&self, x: f32) -> f32 {
        if x.is_nan() { self.default } else { x }.clamp(self.clamp.0, self.clamp.1)
    }
}

/// A field of [`super::Scene`] that a limit governs, for the test that walks them all.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    /// Its path as validation names it (`[0]`: the first light or object).
    pub path: &'static str,
    /// Its rule.
    pub limit: Limit,
    /// Whether the limit's default is this field's `Default` (false for the shared bounds of
    /// coordinates, colours and attenuation terms, whose defaults differ per field).
    pub own_default: bool,
    /// The field in a scene with a sun, a point light, a spotlight and an object.
    pub get: fn(&mut super::Scene) -> &mut f32,
}

/// Every scalar field with a limit of its own, and one field of each shared bound.
pub const FIELDS: [Field; 21] = {
    use super::{
        ATTENUATION_TERM, BACKGROUND, COORDINATE, FAR, FLAT_COLOR, FOV_DEG, INNER_CUTOFF_DEG,
        LIGHT_COLOR, MOUSE_SENSITIVITY, MOVE_SPEED, NEAR, OUTER_CUTOFF_DEG, PITCH_DEG, SHININESS,
        YAW_DEG,
    };
    const fn field(
        path: &'static str,
        limit: Limit,
        own_default: bool,
        get: fn(&mut super::Scene) -> &mut f32,
    ) -> Field {
        Field {
            path,
            limit,
            own_default,
            get,
        }
    }
    [
        field("camera.yaw_deg", YAW_DEG, true, |s| &mut s.camera.yaw_deg),
        field(
            "render.light_cull_steps",
            super::LIGHT_CULL_STEPS,
            true,
            |s| &mut s.render.light_cull_steps,
        ),
        field("render.output.exposure_ev", super::EXPOSURE_EV, true, |s| {
            &mut s.render.output.exposure_ev
        }),
        field("render.output.white", super::WHITE_POINT, true, |s| {
            &mut s.render.output.white
        }),
        field("camera.pitch_deg", PITCH_DEG, true, |s| {
            &mut s.camera.pitch_deg
        }),
        field("camera.fov_deg", FOV_DEG, true, |s| &mut s.camera.fov_deg),
        field("camera.near", NEAR, true, |s| &mut s.camera.near),
        field("camera.far", FAR, true, |s| &mut s.camera.far),
        field("camera.move_speed", MOVE_SPEED, true, |s| {
            &mut s.camera.move_speed
        }),
        field("camera.mouse_sensitivity", MOUSE_SENSITIVITY, true, |s| {
            &mut s.camera.mouse_sensitivity
        }),
        field("materials[0].shininess", SHININESS, true, |s| {
            &mut s.materials[0].shininess
        }),
        field(
            "spot_lights[0].inner_cutoff_deg",
            INNER_CUTOFF_DEG,
            true,
            |s| &mut s.spot_lights[0].inner_cutoff_deg,
        ),
        field(
            "spot_lights[0].outer_cutoff_deg",
            OUTER_CUTOFF_DEG,
            true,
            |s| &mut s.spot_lights[0].outer_cutoff_deg,
        ),
        field("camera.position.x", COORDINATE, false, |s| {
            &mut s.camera.position[0]
        }),
        field("point_lights[0].position.y", COORDINATE, false, |s| {
            &mut s.point_lights[0].position[1]
        }),
        field("objects[0].position.z", COORDINATE, false, |s| {
            &mut s.objects[0].position[2]
        }),
        field("background.r", BACKGROUND, false, |s| &mut s.background[0]),
        field(
            "point_lights[0].colors.diffuse.g",
            LIGHT_COLOR,
            false,
            |s| &mut s.point_lights[0].colors.diffuse[1],
        ),
        field("materials[0].diffuse_map.Flat.b", FLAT_COLOR, false, |s| {
            if let super::Map::Flat(c) = &mut s.materials[0].diffuse_map {
                &mut c[2]
            } else {
                &mut s.background[2]
            }
        }),
        field(
            "point_lights[0].attenuation.linear",
            ATTENUATION_TERM,
            false,
            |s| &mut s.point_lights[0].attenuation.linear,
        ),
        field(
            "spot_lights[0].attenuation.quadratic",
            ATTENUATION_TERM,
            false,
            |s| &mut s.spot_lights[0].attenuation.quadratic,
        ),
    ]
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::validate::validate;
    use crate::scene::{Camera, DirectionalLight, Material, Object, PointLight, Scene, SpotLight};

    fn full_scene() -> Scene {
        Scene {
            materials: vec![Material {
                diffuse_map: crate::scene::Map::Flat([0.5; 3]),
                ..Material::default()
            }],
            directional_light: Some(DirectionalLight::default()),
            point_lights: vec![PointLight::default()],
            spot_lights: vec![SpotLight::default()],
            objects: vec![Object::default()],
            ..Scene::default()
        }
    }

    /// A value just outside a bound, on the invalid side.
    fn beyond(bound: Bound, below: bool) -> Option<f32> {
        let step = |m: f32| m.abs().max(1.0) * 1.0e-3;
        match bound {
            Bound::Closed(m) if below => Some(m - step(m)),
            Bound::Closed(m) => Some(m + step(m)),
            Bound::Open(m) => Some(m),
            Bound::Unbounded => None,
        }
    }

    #[test]
    fn every_field_follows_its_limit_in_default_validation_and_sanitising() {
        let defaults = full_scene();
        for Field {
            path,
            limit,
            own_default,
            get: field,
        } in FIELDS
        {
            // Default: the scene's Default carries the limit's default.
            let mut s = defaults.clone();
            if own_default {
                assert_eq!(*field(&mut s), limit.default, "{path}: default");
            }
            assert!(limit.accepts(limit.default), "{path}: default is valid");
            // The editor's range lies inside the valid range.
            assert!(limit.ui.0 <= limit.ui.1, "{path}");
            for end in [limit.ui.0, limit.ui.1] {
                let mut s = defaults.clone();
                *field(&mut s) = end;
                // The relational rules (near < far, inner <= outer) hold their partner.
                match path {
                    "camera.near" => s.camera.far = s.camera.far.max(end * 2.0),
                    "camera.far" => s.camera.near = s.camera.near.min(end / 2.0),
                    "spot_lights[0].inner_cutoff_deg" => {
                        let o = &mut s.spot_lights[0].outer_cutoff_deg;
                        *o = o.max(end);
                    }
                    "spot_lights[0].outer_cutoff_deg" => {
                        let i = &mut s.spot_lights[0].inner_cutoff_deg;
                        *i = i.min(end);
                    }
                    _ => {}
                }
                let problems = validate(&s);
                assert!(
                    problems.iter().all(|p| p.field != path),
                    "{path}: the editor offers {end}, which validation rejects: {problems:?}"
                );
            }
            // Past each side, validation names the field with the limit's own words.
            for (bound, below) in [(limit.min, true), (limit.max, false)] {
                let Some(x) = beyond(bound, below) else {
                    continue;
                };
                let mut s = defaults.clone();
                *field(&mut s) = x;
                let expected = limit.problem(x).expect("invalid");
                let problems = validate(&s);
                assert!(
                    problems
                        .iter()
                        .any(|p| p.field == path && p.message == expected),
                    "{path} = {x}: expected {expected:?} in {problems:?}"
                );
            }
            // Sanitising makes any value finite and within the clamp range.
            for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -1.0e30, 1.0e30] {
                let mut s = defaults.clone();
                *field(&mut s) = x;
                let mut t = s.sanitized();
                let y = *field(&mut t);
                assert!(
                    y.is_finite() && y >= limit.clamp.0 && y <= limit.clamp.1,
                    "{path}: sanitized({x}) = {y}"
                );
            }
        }
    }

    #[test]
    fn defaults_come_from_the_limits() {
        assert_eq!(SpotLight::default().inner_cutoff_deg, 12.5);
        assert_eq!(SpotLight::default().outer_cutoff_deg, 15.0);
        assert_eq!(Material::default().shininess, 32.0);
        assert_eq!(Camera::default().fov_deg, 45.0);
    }

    #[test]
    fn messages_name_the_side_crossed() {
        let l = Limit {
            default: 1.0,
            min: Bound::Open(0.0),
            max: Bound::Closed(2.0),
            ui: (0.1, 2.0),
            clamp: (0.0, 2.0),
        };
        assert_eq!(l.problem(0.0).as_deref(), Some("must be > 0, got 0"));
        assert_eq!(l.problem(3.0).as_deref(), Some("must be <= 2, got 3"));
        assert_eq!(
            l.problem(f32::NAN).as_deref(),
            Some("must be a finite number, got NaN")
        );
        assert_eq!(l.problem(2.0), None);
        assert_eq!(l.sanitize(f32::NAN), 1.0);
        assert_eq!(l.sanitize(-5.0), 0.0);
    }
}
