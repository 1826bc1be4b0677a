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
    ATTENUATION_TERM, Attenuation, COLOR, COORDINATE, FAR, FOV_DEG, INNER_CUTOFF_DEG, LightColors,
    MAX_MATERIALS, MAX_OBJECTS, MIN_SCALE, MOUSE_SENSITIVITY, MOVE_SPEED, Map, Material, NEAR,
    OUTER_CUTOFF_DEG, Object, PITCH_DEG, SHININESS, Scene, YAW_DEG,
};

fn coords(p: [f32; 3]) -> [f32; 3] {
    p.map(|x| COORDINATE.sanitize(x))
}

fn color(c: [f32; 3]) -> [f32; 3] {
    c.map(|x| COLOR.sanitize(x))
}

fn colors(c: &LightColors) -> LightColors {
    LightColors {
        ambient: color(c.ambient),
        diffuse: color(c.diffuse),
        specular: color(c.specular),
    }
}

fn attenuation(a: &Attenuation) -> Attenuation {
    let t = |x| ATTENUATION_TERM.sanitize(x);
    Attenuation::new(t(a.constant), t(a.linear), t(a.quadratic))
}

fn map(m: &Map) -> Map {
    match m {
        Map::Flat(c) => Map::Flat(color(*c)),
        other => other.clone(),
    }
}

impl Object {
    /// Every number finite and within its bounds (see the module docs), in place: what the
    /// renderers draw, and what the editor's transforms leave.
    pub fn sanitize(&mut self) {
        self.position = coords(self.position);
        self.rotation_axis = coords(self.rotation_axis);
        self.rotation_deg = YAW_DEG.with_default(0.0).sanitize(self.rotation_deg);
        match &mut self.shape {
            super::Shape::Box | super::Shape::Model { .. } => {}
            super::Shape::Plane { tiling } => {
                *tiling = tiling.map(|t| super::TILING.sanitize(t));
            }
            super::Shape::Sphere { segments } => {
                *segments = (*segments).clamp(super::SEGMENTS.0, super::SEGMENTS.1);
            }
        }
        self.scale = self.scale.map(|x| {
            let x = COORDINATE.with_default(1.0).sanitize(x);
            if x.abs() < MIN_SCALE {
                MIN_SCALE.copysign(x)
            } else {
                x
            }
        });
    }
}

impl Scene {
    /// A copy with every number finite and within bounds (see the module docs).
    #[must_use]
    pub fn sanitized(&self) -> Self {
        let mut s = self.clone();
        let c = &mut s.camera;
        c.position = coords(c.position);
        c.yaw_deg = YAW_DEG.sanitize(c.yaw_deg);
        c.pitch_deg = PITCH_DEG.sanitize(c.pitch_deg);
        c.fov_deg = FOV_DEG.sanitize(c.fov_deg);
        c.near = NEAR.sanitize(c.near);
        c.far = FAR.sanitize(c.far).max(c.near * 1.001);
        c.move_speed = MOVE_SPEED.sanitize(c.move_speed);
        c.mouse_sensitivity = MOUSE_SENSITIVITY.sanitize(c.mouse_sensitivity);

        s.materials.truncate(MAX_MATERIALS);
        if s.materials.is_empty() {
            s.materials.push(Material::default());
        }
        for m in &mut s.materials {
            m.diffuse_map = map(&m.diffuse_map);
            m.specular_map = map(&m.specular_map);
            m.emission_map = map(&m.emission_map);
            m.shininess = SHININESS.sanitize(m.shininess);
            m.normal_map = if m.normal_map.is_texture() {
                map(&m.normal_map)
            } else {
                Map::Flat([0.0; 3])
            };
            m.normal_strength = super::NORMAL_STRENGTH.sanitize(m.normal_strength);
        }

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
            l.inner_cutoff_deg = INNER_CUTOFF_DEG.sanitize(l.inner_cutoff_deg);
            l.outer_cutoff_deg = OUTER_CUTOFF_DEG.sanitize(l.outer_cutoff_deg);
            l.colors = colors(&l.colors);
            l.attenuation = attenuation(&l.attenuation);
        }
        s.objects.truncate(MAX_OBJECTS);
        for o in &mut s.objects {
            o.sanitize();
        }
        if super::mesh_triangles(s.objects.iter().map(|o| &o.shape)) > super::MAX_MESH_TRIANGLES {
            for o in &mut s.objects {
                if let super::Shape::Sphere { segments } = &mut o.shape {
                    *segments = super::DEFAULT_SEGMENTS;
                }
            }
        }
        s.background = color(s.background);
        s.render.light_cull_steps = super::LIGHT_CULL_STEPS.sanitize(s.render.light_cull_steps);
        let out = &mut s.render.output;
        out.exposure_ev = super::EXPOSURE_EV.sanitize(out.exposure_ev);
        out.white = super::WHITE_POINT.sanitize(out.white);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::MAX_COLOR;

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
