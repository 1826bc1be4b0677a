//! Per-fragment shading in f64, function for function what `shaders/lighting.wgsl` does.
//!
//! Keep in sync with `shaders/lighting.wgsl`: the same names (`dir_light`, `point_light`,
//! `spot_light`, `incidence`, `light_terms`, `attenuation`, `spot_intensity`,
//! `specular_factor`, `shade`), the same order
//! of operations, the same guards ([`crate::guards`]). Each light returns its three terms
//! *without* the texels; `shade` multiplies the sums by the texels once (the GPU samples each
//! map once per fragment).
//!
//! Symbols: N surface normal, L unit vector to the light, V unit vector to the eye,
//! R = reflect(−L, N), H = normalize(L + V), θ = L·normalize(−spot direction), d distance to
//! the light, F_att = 1/(Kc + Kl·d + Kq·d²), I the spot's soft-edge intensity.

use glam::DVec3;

use crate::guards::{MAX_OUTPUT, MIN_FALSE_COLOR_INPUT, SPOT_MIN_EPSILON, safe_normalize};
use crate::lights::{DirLight, Lights, PointLight, SpecularParams, SpotLight};
use crate::scene::{DebugView, ShadingModel, SpecularGate};

/// The three Phong terms of one light (or their sums), before the texels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    /// Ambient colour times F_att (and I).
    pub ambient: DVec3,
    /// Diffuse colour times max(N·L, 0) times F_att (and I).
    pub diffuse: DVec3,
    /// Specular colour times the specular factor times F_att (and I).
    pub specular: DVec3,
}

impl std::ops::AddAssign for Terms {
    fn add_assign(&mut self, o: Self) {
        self.ambient += o.ambient;
        self.diffuse += o.diffuse;
        self.specular += o.specular;
    }
}

/// F_att with its guard; see [`crate::attenuation::f_att`].
#[must_use]
pub fn attenuation(k: DVec3, distance: f64) -> f64 {
    crate::attenuation::f_att(k.x, k.y, k.z, distance)
}

/// The soft-edge intensity I = clamp((θ − cos outer) / ε, 0, 1); a hard step when
/// ε < [`SPOT_MIN_EPSILON`] (inner == outer).
#[must_use]
pub fn spot_intensity(theta: f64, cos_outer: f64, epsilon: f64) -> f64 {
    if epsilon < SPOT_MIN_EPSILON {
        return if theta >= cos_outer { 1.0 } else { 0.0 };
    }
    ((theta - cos_outer) / epsilon).clamp(0.0, 1.0)
}

/// The specular factor: max(V·R, 0)^s (Phong) or max(N·H, 0)^s (Blinn-Phong), 0 when the base
/// is not positive (so pow(0, s) never runs), and 0 where N·L <= 0 if gated.
#[must_use]
pub fn specular_factor(n: DVec3, l: DVec3, v: DVec3, p: &SpecularParams) -> f64 {
    if p.gate == SpecularGate::FacingLight && n.dot(l) <= 0.0 {
        return 0.0;
    }
    let base = match p.model {
        ShadingModel::Phong => {
            let r = reflect(-l, n);
            v.dot(r).max(0.0)
        }
        ShadingModel::BlinnPhong => {
            let h = safe_normalize(l + v, DVec3::ZERO);
            n.dot(h).max(0.0)
        }
    };
    if base > 0.0 {
        base.powf(p.shininess)
    } else {
        0.0
    }
}

/// A material's normal map as the shading reads it: its sampled texel, strength and the sign
/// of its green along B (`gpu_types::normal_y`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalTexel {
    /// The map's (filtered) value, as stored: 0..1 per channel.
    pub texel: DVec3,
    /// x and y of the texel's direction are scaled by it.
    pub strength: f64,
    /// −1 (OpenGL: green up the image) or +1 (DirectX).
    pub y_sign: f64,
}

/// The normal a normal map's texel gives in the frame (T, B, N) at a fragment; not
/// normalised. `n` is the unit geometric normal, `tangent` T (any length) and its handedness
/// in w. T is made perpendicular to N first (Gram-Schmidt); where it runs along N or
/// vanishes, or the tilted normal vanishes, the surface keeps N.
#[must_use]
pub fn perturbed_normal(n: DVec3, tangent: glam::DVec4, map: &NormalTexel) -> DVec3 {
    let t3 = tangent.truncate();
    let t_along = t3 - n * n.dot(t3);
    let t_len2 = t_along.length_squared();
    if t_len2 <= crate::guards::NORMALIZE_MIN_LEN2 {
        return n;
    }
    let t = t_along / t_len2.sqrt();
    let b = n.cross(t) * if tangent.w >= 0.0 { 1.0 } else { -1.0 };
    let m = map.texel * 2.0 - DVec3::ONE;
    let tilted = t * (m.x * map.strength) + b * (m.y * map.strength * map.y_sign) + n * m.z;
    if tilted.length_squared() <= crate::guards::NORMALIZE_MIN_LEN2 {
        return n;
    }
    tilted
}

/// GLSL/WGSL reflect: i − 2·(n·i)·n.
#[must_use]
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// A light's three terms, each scaled by `k` (F_att, times I for a spotlight; 1 for the sun).
#[must_use]
pub fn light_terms(
    ambient: DVec3,
    diffuse: DVec3,
    specular: DVec3,
    diff: f64,
    spec: f64,
    k: f64,
) -> Terms {
    Terms {
        ambient: ambient * k,
        diffuse: diffuse * (diff * k),
        specular: specular * (spec * k),
    }
}

/// How light from a point reaches a fragment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incidence {
    /// Unit vector to the light (N at the light's own position).
    pub l: DVec3,
    /// Distance to the light.
    pub distance: f64,
    /// max(N·L, 0).
    pub diff: f64,
    /// The specular factor.
    pub spec: f64,
}

/// L, d, the Lambert and the specular factor for a light at `light_pos`. A fragment at the
/// light's position takes L = N.
#[must_use]
pub fn incidence(
    light_pos: DVec3,
    n: DVec3,
    frag_pos: DVec3,
    v: DVec3,
    p: &SpecularParams,
) -> Incidence {
    let to_light = light_pos - frag_pos;
    let distance = to_light.length();
    let l = safe_normalize(to_light, n);
    Incidence {
        l,
        distance,
        diff: n.dot(l).max(0.0),
        spec: specular_factor(n, l, v, p),
    }
}

/// A directional light's terms.
#[must_use]
pub fn dir_light(light: &DirLight, n: DVec3, v: DVec3, p: &SpecularParams) -> Terms {
    let l = light.to_light;
    let diff = n.dot(l).max(0.0);
    let spec = specular_factor(n, l, v, p);
    light_terms(
        light.ambient,
        light.diffuse,
        light.specular,
        diff,
        spec,
        1.0,
    )
}

/// A point light's terms and its F_att.
#[must_use]
pub fn point_light(
    light: &PointLight,
    n: DVec3,
    frag_pos: DVec3,
    v: DVec3,
    p: &SpecularParams,
) -> (Terms, f64) {
    let i = incidence(light.position, n, frag_pos, v, p);
    let att = attenuation(light.attenuation, i.distance);
    let terms = light_terms(
        light.ambient,
        light.diffuse,
        light.specular,
        i.diff,
        i.spec,
        att,
    );
    (terms, att)
}

/// A spotlight's terms, its F_att and its soft-edge intensity.
#[must_use]
pub fn spot_light(
    light: &SpotLight,
    n: DVec3,
    frag_pos: DVec3,
    v: DVec3,
    p: &SpecularParams,
) -> (Terms, f64, f64) {
    let i = incidence(light.position, n, frag_pos, v, p);
    let att = attenuation(light.attenuation, i.distance);
    let theta = i.l.dot(-light.direction);
    let intensity = spot_intensity(theta, light.cos_outer, light.epsilon);
    let terms = light_terms(
        light.ambient,
        light.diffuse,
        light.specular,
        i.diff,
        i.spec,
        att * intensity,
    );
    (terms, att, intensity)
}

/// What a fragment knows about its surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// The normal the lights see: interpolated, tilted by the normal map if any
    /// ([`perturbed_normal`]); normalised here, fallback +Z.
    pub normal: DVec3,
    /// World position.
    pub position: DVec3,
    /// The eye.
    pub view_pos: DVec3,
    /// Diffuse map value (linear).
    pub diffuse_texel: DVec3,
    /// Specular map value.
    pub specular_texel: DVec3,
    /// Emission map value (zero when the scene has none).
    pub emission: DVec3,
}

/// A ramp from blue through cyan and yellow to red for t in 0..1.
#[must_use]
pub fn false_color(t: f64) -> DVec3 {
    let t = t.clamp(0.0, 1.0) * 3.0;
    if t < 1.0 {
        DVec3::new(0.0, t, 1.0)
    } else if t < 2.0 {
        DVec3::new(t - 1.0, 1.0, 2.0 - t)
    } else {
        DVec3::new(1.0, 3.0 - t, 0.0)
    }
}

/// The colour of a fragment under `view`, clamped to [0, [`MAX_OUTPUT`]].
#[must_use]
pub fn shade(lights: &Lights, f: &Fragment, p: &SpecularParams, view: DebugView) -> DVec3 {
    let n = safe_normalize(f.normal, DVec3::Z);
    let v = safe_normalize(f.view_pos - f.position, n);
    let mut sum = Terms::default();
    let mut att_sum = 0.0;
    let mut spot_max: f64 = 0.0;
    if let Some(d) = &lights.dir {
        sum += dir_light(d, n, v, p);
    }
    for light in &lights.points {
        let (t, att) = point_light(light, n, f.position, v, p);
        sum += t;
        att_sum += att;
    }
    for light in &lights.spots {
        let (t, att, intensity) = spot_light(light, n, f.position, v, p);
        sum += t;
        att_sum += att;
        spot_max = spot_max.max(intensity);
    }
    let color = match view {
        DebugView::Full => {
            sum.ambient * f.diffuse_texel
                + sum.diffuse * f.diffuse_texel
                + sum.specular * f.specular_texel
                + f.emission
        }
        DebugView::Ambient => sum.ambient * f.diffuse_texel,
        DebugView::Diffuse => sum.diffuse * f.diffuse_texel,
        DebugView::Specular => sum.specular * f.specular_texel,
        DebugView::Attenuation => false_color(
            att_sum.max(MIN_FALSE_COLOR_INPUT).log2() * std::f64::consts::LOG10_2 / 2.0 + 0.5,
        ),
        DebugView::SpotIntensity => DVec3::splat(spot_max),
        DebugView::Normals => n * 0.5 + 0.5,
    };
    color.clamp(DVec3::ZERO, DVec3::splat(MAX_OUTPUT))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_normal_maps_texel_tilts_the_normal_in_its_frame_and_every_guard_keeps_n() {
        let n = DVec3::Z;
        let t = glam::DVec4::new(1.0, 0.0, 0.3, 1.0);
        let map = |texel: DVec3, y_sign: f64| NormalTexel {
            texel,
            strength: 1.0,
            y_sign,
        };
        // Straight out of the map: the normal itself (T's part along N is removed first).
        let flat = DVec3::new(0.5, 0.5, 1.0);
        let p = perturbed_normal(n, t, &map(flat, -1.0));
        assert!((p.normalize() - n).length() < 1e-2, "{p}");
        // Green up the image (OpenGL) tilts towards −B = −(N × T) = −Y; DirectX towards +Y.
        let green = DVec3::new(0.5, 1.0, 0.5);
        assert!(perturbed_normal(n, t, &map(green, -1.0)).y < -0.9);
        assert!(perturbed_normal(n, t, &map(green, 1.0)).y > 0.9);
        // The other handedness flips B.
        let mirrored = glam::DVec4::new(1.0, 0.0, 0.0, -1.0);
        assert!(perturbed_normal(n, mirrored, &map(green, -1.0)).y > 0.9);
        // Strength 0: N whatever the texel.
        let none = NormalTexel {
            strength: 0.0,
            ..map(DVec3::new(1.0, 0.0, 1.0), -1.0)
        };
        assert!((perturbed_normal(n, t, &none).normalize() - n).length() < 1e-12);
        // Guards: a tangent along N, a zero tangent, a texel whose direction vanishes.
        for (tangent, texel) in [
            (glam::DVec4::new(0.0, 0.0, 2.0, 1.0), green),
            (glam::DVec4::ZERO, green),
            (t, DVec3::splat(0.5)),
        ] {
            assert_eq!(perturbed_normal(n, tangent, &map(texel, 1.0)), n);
        }
    }
    use crate::lights::spot_cone;

    const PHONG: SpecularParams = SpecularParams {
        shininess: 32.0,
        model: ShadingModel::Phong,
        gate: SpecularGate::Classic,
    };

    #[test]
    fn guard_inner_equals_outer_is_a_hard_edge() {
        let (cos_outer, eps) = spot_cone(15.0, 15.0);
        assert_eq!(eps, 0.0);
        assert_eq!(spot_intensity(cos_outer + 1e-9, cos_outer, eps), 1.0);
        assert_eq!(spot_intensity(cos_outer, cos_outer, eps), 1.0);
        assert_eq!(spot_intensity(cos_outer - 1e-9, cos_outer, eps), 0.0);
    }

    #[test]
    fn guard_inner_above_outer_does_not_invert() {
        let (cos_outer, eps) = spot_cone(20.0, 10.0);
        assert_eq!(eps, 0.0);
        // Inside the outer cone fully lit, outside dark: no inverted ring.
        assert_eq!(spot_intensity(1.0, cos_outer, eps), 1.0);
        assert_eq!(spot_intensity(0.9, cos_outer, eps), 0.0);
    }

    #[test]
    fn soft_edge_is_linear_in_cosine() {
        let (cos_outer, eps) = spot_cone(12.5, 17.5);
        let mid = cos_outer + 0.5 * eps;
        assert!((spot_intensity(mid, cos_outer, eps) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn guard_pow_zero_base_is_zero() {
        // V exactly opposite R: base 0, the classic pow(0, s) never runs.
        let n = DVec3::Z;
        let l = DVec3::Z;
        let v = -DVec3::Z;
        let p = SpecularParams {
            shininess: 1.0,
            ..PHONG
        };
        assert_eq!(specular_factor(n, l, v, &p), 0.0);
    }

    #[test]
    fn guard_blinn_with_light_opposite_view_has_no_highlight() {
        let p = SpecularParams {
            model: ShadingModel::BlinnPhong,
            ..PHONG
        };
        assert_eq!(specular_factor(DVec3::Z, DVec3::X, -DVec3::X, &p), 0.0);
    }

    #[test]
    fn gated_specular_needs_the_light_in_front() {
        let p = SpecularParams {
            gate: SpecularGate::FacingLight,
            shininess: 1.0,
            ..PHONG
        };
        let l = DVec3::new(0.0, 0.6, -0.8);
        let v = reflect(-l, DVec3::Z);
        assert!(specular_factor(DVec3::Z, l, v, &PHONG) > 0.99);
        assert_eq!(specular_factor(DVec3::Z, l, v, &p), 0.0);
    }

    #[test]
    fn guard_light_at_the_fragment_lights_it_head_on() {
        let light = PointLight {
            position: DVec3::new(1.0, 2.0, 3.0),
            attenuation: DVec3::new(1.0, 0.09, 0.032),
            ambient: DVec3::ZERO,
            diffuse: DVec3::ONE,
            specular: DVec3::ZERO,
        };
        let (t, att) = point_light(&light, DVec3::Z, light.position, DVec3::Z, &PHONG);
        assert_eq!(att, 1.0);
        assert_eq!(t.diffuse, DVec3::ONE);
    }

    #[test]
    fn guard_zero_vectors_take_their_fallback() {
        assert_eq!(safe_normalize(DVec3::ZERO, DVec3::X), DVec3::X);
        assert_eq!(safe_normalize(DVec3::splat(1e-13), DVec3::X), DVec3::X);
        let v = safe_normalize(DVec3::new(3.0, 0.0, 4.0), DVec3::X);
        assert!((v - DVec3::new(0.6, 0.0, 0.8)).length() < 1e-15);
    }

    #[test]
    fn guard_output_is_clamped() {
        let lights = Lights {
            dir: Some(DirLight {
                to_light: DVec3::Z,
                ambient: DVec3::splat(1e6),
                diffuse: DVec3::splat(1e6),
                specular: DVec3::splat(1e6),
            }),
            ..Lights::default()
        };
        let f = Fragment {
            normal: DVec3::Z,
            position: DVec3::ZERO,
            view_pos: DVec3::Z,
            diffuse_texel: DVec3::ONE,
            specular_texel: DVec3::ONE,
            emission: DVec3::ZERO,
        };
        let c = shade(&lights, &f, &PHONG, DebugView::Full);
        assert_eq!(c, DVec3::splat(MAX_OUTPUT));
    }

    #[test]
    fn lambert_and_phong_closed_form() {
        let light = DirLight {
            to_light: DVec3::new(0.0, 0.6, 0.8),
            ambient: DVec3::splat(0.1),
            diffuse: DVec3::splat(0.5),
            specular: DVec3::splat(1.0),
        };
        let n = DVec3::Z;
        let v = DVec3::new(0.0, -0.6, 0.8); // the mirror direction: V·R = 1
        let t = dir_light(&light, n, v, &PHONG);
        assert!((t.diffuse.x - 0.4).abs() < 1e-15);
        assert!((t.specular.x - 1.0).abs() < 1e-12);
    }

    #[test]
    fn false_colour_ends() {
        assert_eq!(false_color(0.0), DVec3::new(0.0, 0.0, 1.0));
        assert_eq!(false_color(1.0), DVec3::new(1.0, 0.0, 0.0));
    }
}
