//! Making any scene drawable: every number finite and within its numeric bounds.
//!
//! Validation ([`super::validate`]) tells the user what is wrong with a file; this module is
//! for the renderers, which must draw whatever the editor holds mid-drag. Both the GPU
//! renderer and the f64 reference start from [`Scene::sanitized`], so they see the same
//! numbers. It replaces non-finite values and clamps magnitudes (coordinates, colours,
//! attenuation terms, angles); it deliberately leaves the *hazards* inside the valid ranges
//! alone (inner == outer, zero distances, zero vectors, all-zero attenuation, shininess 0):
//! those are what the shader's and the reference's guards ([`crate::guards`]) handle.

use super::{
    Attenuation, LightColors, MAX_ATTENUATION_TERM, MAX_COLOR, MAX_COORDINATE, MAX_OBJECTS,
    MAX_SHININESS, Map, Scene,
};

/// `x` (NaN replaced by `default`) clamped to `lo..=hi`; ±∞ become the bounds.
fn num(x: f32, default: f32, lo: f32, hi: f32) -> f32 {
    if x.is_nan() { default } else { x }.clamp(lo, hi)
}

fn coords(p: [f32; 3]) -> [f32; 3] {
    p.map(|x| num(x, 0.0, -MAX_COORDINATE, MAX_COORDINATE))
}

fn color(c: [f32; 3]) -> [f32; 3] {
    c.map(|x| num(x, 0.0, 0.0, MAX_COLOR))
}

fn colors(c: &LightColors) -> LightColors {
    LightColors {
        ambient: color(c.ambient),
        diffuse: color(c.diffuse),
        specular: color(c.specular),
    }
}

fn attenuation(a: &Attenuation) -> Attenuation {
    let t = |x| num(x, 0.0, 0.0, MAX_ATTENUATION_TERM);
    Attenuation::new(t(a.constant), t(a.linear), t(a.quadratic))
}

fn map(m: &Map) -> Map {
    match m {
        Map::Flat(c) => Map::Flat(color(*c)),
        other => other.clone(),
    }
}

impl Scene {
    /// A copy with every number finite and within bounds (see the module docs).
    #[must_use]
    pub fn sanitized(&self) -> Self {
        let mut s = self.clone();
        let c = &mut s.camera;
        c.position = coords(c.position);
        c.yaw_deg = num(c.yaw_deg, -90.0, -1.0e6, 1.0e6);
        c.pitch_deg = num(c.pitch_deg, 0.0, -89.9, 89.9);
        c.fov_deg = num(c.fov_deg, 45.0, 0.01, 179.0);
        c.near = num(c.near, 0.1, 1.0e-6, 1.0e6);
        c.far = num(c.far, 100.0, c.near * 1.001, 1.0e9);

        let m = &mut s.material;
        m.diffuse_map = map(&m.diffuse_map);
        m.specular_map = map(&m.specular_map);
        m.emission_map = map(&m.emission_map);
        m.shininess = num(m.shininess, 32.0, 0.0, MAX_SHININESS);

        if let Some(d) = &mut s.directional_light {
            d.direction = coords(d.direction);
            d.colors = colors(&d.colors);
        }
        for p in &mut s.point_lights {
            p.position = coords(p.position);
            p.colors = colors(&p.colors);
            p.attenuation = attenuation(&p.attenuation);
        }
        for l in &mut s.spot_lights {
            l.position = coords(l.position);
            l.direction = coords(l.direction);
            l.inner_cutoff_deg = num(l.inner_cutoff_deg, 12.5, 0.0, 89.99);
            l.outer_cutoff_deg = num(l.outer_cutoff_deg, 15.0, 0.0, 89.99);
            l.colors = colors(&l.colors);
            l.attenuation = attenuation(&l.attenuation);
        }
        s.objects.truncate(MAX_OBJECTS);
        for o in &mut s.objects {
            o.position = coords(o.position);
            o.rotation_axis = coords(o.rotation_axis);
            o.rotation_deg = num(o.rotation_deg, 0.0, -1.0e6, 1.0e6);
            o.scale = o.scale.map(|x| {
                let x = num(x, 1.0, -MAX_COORDINATE, MAX_COORDINATE);
                if x.abs() < 1.0e-6 {
                    1.0e-6_f32.copysign(x)
                } else {
                    x
                }
            });
        }
        s.background = color(s.background);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_values_become_finite() {
        let mut s = Scene::classic();
        s.camera.fov_deg = f32::NAN;
        s.camera.far = f32::NEG_INFINITY;
        s.point_lights[0].colors.diffuse = [f32::INFINITY, f32::NAN, -1.0];
        s.point_lights[1].attenuation.quadratic = f32::NAN;
        s.objects[0].scale = [0.0, -0.0, f32::NAN];
        let t = s.sanitized();
        assert_eq!(t.camera.fov_deg, 45.0);
        assert!(t.camera.far > t.camera.near);
        assert_eq!(t.point_lights[0].colors.diffuse, [MAX_COLOR, 0.0, 0.0]);
        assert_eq!(t.point_lights[1].attenuation.quadratic, 0.0);
        assert_eq!(t.objects[0].scale, [1.0e-6, -1.0e-6, 1.0]);
    }

    #[test]
    fn a_valid_scene_is_unchanged() {
        let s = Scene::classic();
        assert_eq!(s.sanitized(), s);
    }
}
