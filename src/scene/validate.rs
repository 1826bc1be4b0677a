//! Semantic rules of a scene: every number finite and in its documented range.
//!
//! Parsing (in [`super::preset`]) proves a file has the right shape; this module proves the
//! values make sense, and reports *every* problem at once, each with the field path, the rule
//! and the offending value (`point_lights[2].attenuation.quadratic: must be >= 0, got -1`).
//! The renderer and the reference still guard every hazard themselves: validation is for
//! telling the user, the guards are for never producing NaN.

use std::fmt;

use super::{
    ATTENUATION_TERM, Attenuation, BACKGROUND, COORDINATE, Camera, FAR, FLAT_COLOR, FOV_DEG,
    INNER_CUTOFF_DEG, LIGHT_COLOR, LightColors, Limit, MAX_COORDINATE, MAX_MATERIALS, MAX_OBJECTS,
    MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS, MIN_SCALE, MOUSE_SENSITIVITY, MOVE_SPEED, MSAA_COUNTS, Map,
    NEAR, OUTER_CUTOFF_DEG, PITCH_DEG, SHININESS, Scene, YAW_DEG,
};

/// One broken rule: where, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Field path in the preset, e.g. `spot_lights[0].inner_cutoff_deg`.
    pub field: String,
    /// The rule and the value, e.g. `must be >= 0, got -1`.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// Collects problems under a growing field path.
struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    fn fail(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem {
            field: field.into(),
            message: message.into(),
        });
    }

    /// Finite; returns whether it was, so range checks don't repeat the complaint.
    fn finite(&mut self, field: &str, x: f32) -> bool {
        if x.is_finite() {
            true
        } else {
            self.fail(field, format!("must be a finite number, got {x}"));
            false
        }
    }

    /// Within the field's [`Limit`]; returns whether it was.
    /// The materials: at least one, at most [`MAX_MATERIALS`], each named once, their maps
    /// and shininess.
    fn materials(&mut self, materials: &[super::Material]) {
        if materials.is_empty() {
            self.fail("materials", "a scene needs at least one material");
        }
        self.count("materials", materials.len(), MAX_MATERIALS);
        for (i, m) in materials.iter().enumerate() {
            let f = format!("materials[{i}]");
            if m.name.trim().is_empty() {
                self.fail(format!("{f}.name"), "must not be empty");
            } else if materials[..i].iter().any(|o| o.name == m.name) {
                self.fail(
                    format!("{f}.name"),
                    format!(
                        "\"{}\" names an earlier material too; names must be unique",
                        m.name
                    ),
                );
            }
            for slot in super::MapSlot::ALL {
                self.map(&format!("{f}.{}", slot.field()), slot.get(m));
            }
            self.limit(&format!("{f}.shininess"), m.shininess, &SHININESS);
            if let super::Map::Flat(c) = &m.normal_map
                && !m.normal_map.is_black()
            {
                self.fail(
                    format!("{f}.normal_map"),
                    format!(
                        "a normal map is an image (Builtin(…) or File(…)); Flat(({}, {}, {})) \
                         would tilt every point alike: leave the field out for none",
                        c[0], c[1], c[2]
                    ),
                );
            }
            self.limit(
                &format!("{f}.normal_strength"),
                m.normal_strength,
                &super::NORMAL_STRENGTH,
            );
        }
    }

    /// Each object names a material the scene has (or none: the first).
    fn object_materials(&mut self, scene: &Scene) {
        for (i, o) in scene.objects.iter().enumerate() {
            if !o.material.is_empty() && !scene.materials.iter().any(|m| m.name == o.material) {
                let names: Vec<String> = scene
                    .materials
                    .iter()
                    .map(|m| format!("\"{}\"", m.name))
                    .collect();
                self.fail(
                    format!("objects[{i}].material"),
                    format!(
                        "no material is named \"{}\" (the scene has {})",
                        o.material,
                        names.join(", ")
                    ),
                );
            }
        }
    }

    /// The objects: their count, transforms and shapes, and their meshes' size.
    fn objects(&mut self, objects: &[super::Object]) {
        self.count("objects", objects.len(), MAX_OBJECTS);
        for (i, o) in objects.iter().enumerate() {
            let f = format!("objects[{i}]");
            self.position(&format!("{f}.position"), o.position);
            self.direction(&format!("{f}.rotation_axis"), o.rotation_axis);
            self.finite(&format!("{f}.rotation_deg"), o.rotation_deg);
            self.shape(&f, &o.shape);
            for (axis, &s) in ["x", "y", "z"].iter().zip(&o.scale) {
                let field = format!("{f}.scale.{axis}");
                if self.finite(&field, s) && (s.abs() < MIN_SCALE || s.abs() > MAX_COORDINATE) {
                    self.fail(
                        field,
                        format!(
                            "must be non-zero (|s| >= {MIN_SCALE:e}) and |s| <= {MAX_COORDINATE}, got {s}"
                        ),
                    );
                }
            }
        }

        let triangles = super::mesh_triangles(objects.iter().map(|o| &o.shape));
        if triangles > super::MAX_MESH_TRIANGLES {
            self.fail(
                "objects",
                format!(
                    "the shapes' meshes (one per sphere segment count in use) need {triangles} \
                     triangles; at most {} (give the spheres fewer different segment counts)",
                    super::MAX_MESH_TRIANGLES
                ),
            );
        }
    }

    /// A plane's tiling and a sphere's segments.
    fn shape(&mut self, f: &str, shape: &super::Shape) {
        match *shape {
            // A model file that cannot be read leaves its object in place, shown as missing.
            super::Shape::Box | super::Shape::Model { .. } => {}
            super::Shape::Plane { tiling } => {
                for (axis, &t) in ["x", "z"].iter().zip(&tiling) {
                    self.limit(&format!("{f}.shape.tiling.{axis}"), t, &super::TILING);
                }
            }
            super::Shape::Sphere { segments } => {
                let (lo, hi) = super::SEGMENTS;
                if !(lo..=hi).contains(&segments) {
                    self.fail(
                        format!("{f}.shape.segments"),
                        format!("must be {lo} to {hi}, got {segments}"),
                    );
                }
            }
        }
    }

    fn limit(&mut self, field: &str, x: f32, limit: &Limit) -> bool {
        match limit.problem(x) {
            Some(message) => {
                self.fail(field, message);
                false
            }
            None => true,
        }
    }

    fn position(&mut self, field: &str, p: [f32; 3]) {
        for (axis, &x) in ["x", "y", "z"].iter().zip(&p) {
            self.limit(&format!("{field}.{axis}"), x, &COORDINATE);
        }
    }

    fn direction(&mut self, field: &str, d: [f32; 3]) {
        let mut all_finite = true;
        for (axis, &x) in ["x", "y", "z"].iter().zip(&d) {
            all_finite &= self.finite(&format!("{field}.{axis}"), x);
        }
        if all_finite {
            let len2: f64 = d.iter().map(|&x| f64::from(x) * f64::from(x)).sum();
            if len2 < 1.0e-12 {
                self.fail(
                    field,
                    format!(
                        "must be a non-zero direction, got ({}, {}, {})",
                        d[0], d[1], d[2]
                    ),
                );
            }
        }
    }

    fn color(&mut self, field: &str, c: [f32; 3], limit: &Limit) {
        for (channel, &x) in ["r", "g", "b"].iter().zip(&c) {
            self.limit(&format!("{field}.{channel}"), x, limit);
        }
    }

    fn colors(&mut self, field: &str, c: &LightColors) {
        self.color(&format!("{field}.colors.ambient"), c.ambient, &LIGHT_COLOR);
        self.color(&format!("{field}.colors.diffuse"), c.diffuse, &LIGHT_COLOR);
        self.color(
            &format!("{field}.colors.specular"),
            c.specular,
            &LIGHT_COLOR,
        );
    }

    fn attenuation(&mut self, field: &str, a: &Attenuation) {
        let terms = [
            ("constant", a.constant),
            ("linear", a.linear),
            ("quadratic", a.quadratic),
        ];
        for (name, x) in terms {
            self.limit(&format!("{field}.attenuation.{name}"), x, &ATTENUATION_TERM);
        }
        if terms.iter().all(|&(_, x)| x == 0.0) {
            self.fail(
                format!("{field}.attenuation"),
                "the constant, linear and quadratic terms must not all be 0 (F_att would divide by zero)",
            );
        }
    }

    fn map(&mut self, field: &str, map: &Map) {
        match map {
            Map::Flat(c) => self.color(&format!("{field}.Flat"), *c, &FLAT_COLOR),
            Map::File(path) if path.as_os_str().is_empty() => {
                self.fail(field, "the image path must not be empty");
            }
            Map::File(_) | Map::Builtin(_) => {}
        }
    }

    fn count(&mut self, field: &str, n: usize, max: usize) {
        if n > max {
            self.fail(field, format!("at most {max} allowed, got {n}"));
        }
    }

    fn camera(&mut self, c: &Camera) {
        self.position("camera.position", c.position);
        self.limit("camera.yaw_deg", c.yaw_deg, &YAW_DEG);
        self.limit("camera.pitch_deg", c.pitch_deg, &PITCH_DEG);
        self.limit("camera.fov_deg", c.fov_deg, &FOV_DEG);
        let near_ok = self.limit("camera.near", c.near, &NEAR);
        if self.limit("camera.far", c.far, &FAR) && near_ok && c.far <= c.near {
            self.fail(
                "camera.far",
                format!(
                    "must be greater than camera.near ({}), got {}",
                    c.near, c.far
                ),
            );
        }
        self.limit("camera.move_speed", c.move_speed, &MOVE_SPEED);
        self.limit(
            "camera.mouse_sensitivity",
            c.mouse_sensitivity,
            &MOUSE_SENSITIVITY,
        );
    }
}

/// Every problem of `scene`, in file order; empty when the scene is valid.
#[must_use]
pub fn validate(scene: &Scene) -> Vec<Problem> {
    let mut c = Checker {
        problems: Vec::new(),
    };
    c.camera(&scene.camera);

    c.materials(&scene.materials);

    if let Some(d) = &scene.directional_light {
        c.direction("directional_light.direction", d.direction);
        c.colors("directional_light", &d.colors);
    }

    c.count("point_lights", scene.point_lights.len(), MAX_POINT_LIGHTS);
    for (i, p) in scene.point_lights.iter().enumerate() {
        let f = format!("point_lights[{i}]");
        c.position(&format!("{f}.position"), p.position);
        c.colors(&f, &p.colors);
        c.attenuation(&f, &p.attenuation);
    }

    c.count("spot_lights", scene.spot_lights.len(), MAX_SPOT_LIGHTS);
    for (i, s) in scene.spot_lights.iter().enumerate() {
        let f = format!("spot_lights[{i}]");
        c.position(&format!("{f}.position"), s.position);
        c.direction(&format!("{f}.direction"), s.direction);
        let inner_ok = c.limit(
            &format!("{f}.inner_cutoff_deg"),
            s.inner_cutoff_deg,
            &INNER_CUTOFF_DEG,
        );
        let outer_ok = c.limit(
            &format!("{f}.outer_cutoff_deg"),
            s.outer_cutoff_deg,
            &OUTER_CUTOFF_DEG,
        );
        if inner_ok && outer_ok && s.inner_cutoff_deg > s.outer_cutoff_deg {
            c.fail(
                format!("{f}.inner_cutoff_deg"),
                format!(
                    "must be <= outer_cutoff_deg ({}), got {}",
                    s.outer_cutoff_deg, s.inner_cutoff_deg
                ),
            );
        }
        c.colors(&f, &s.colors);
        c.attenuation(&f, &s.attenuation);
    }

    c.objects(&scene.objects);
    c.object_materials(scene);

    c.color("background", scene.background, &BACKGROUND);
    c.limit(
        "render.light_cull_steps",
        scene.render.light_cull_steps,
        &super::LIGHT_CULL_STEPS,
    );
    c.limit(
        "render.output.exposure_ev",
        scene.render.output.exposure_ev,
        &super::EXPOSURE_EV,
    );
    c.limit(
        "render.output.white",
        scene.render.output.white,
        &super::WHITE_POINT,
    );
    let msaa = scene.render.msaa;
    if !MSAA_COUNTS.contains(&msaa) {
        c.fail(
            "render.msaa",
            format!("must be {}, got {msaa}", msaa_choices()),
        );
    }
    c.problems
}

/// The sample counts as words: "1, 2, 4 or 8".
#[must_use]
pub fn msaa_choices() -> String {
    let n: Vec<String> = MSAA_COUNTS.iter().map(ToString::to_string).collect();
    match n.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => n.join(""),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::SpotLight;

    #[test]
    fn classic_scene_is_valid() {
        assert_eq!(validate(&Scene::classic()), Vec::new());
    }

    #[test]
    fn a_normal_map_is_an_image_or_none_and_is_written_only_when_there_is_one() {
        let mut s = Scene::classic();
        s.materials[0].normal_map = super::super::Map::Flat([0.5, 0.5, 1.0]);
        s.materials[0].normal_strength = 5.0;
        let lines: Vec<String> = validate(&s).iter().map(ToString::to_string).collect();
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(lines[0].starts_with("materials[0].normal_map: a normal map is an image"));
        assert!(
            lines[1].starts_with("materials[0].normal_strength:"),
            "{lines:?}"
        );
        // Sanitised: none, at the largest strength the renderers draw.
        let clean = s.sanitized();
        assert!(!clean.materials[0].has_normal_map());
        assert!(clean.materials[0].normal_map.is_black());
        // A scene without one writes none of its fields; with one, the three read back.
        let text = crate::scene::preset::to_ron(&Scene::classic());
        assert!(!text.contains("normal_"), "{text}");
        let mut bricks = Scene::classic();
        bricks.materials[0].normal_map =
            super::super::Map::Builtin(super::super::BuiltinTexture::BrickNormal);
        bricks.materials[0].normal_strength = 0.5;
        bricks.materials[0].normal_convention = super::super::NormalConvention::DirectX;
        let text = crate::scene::preset::to_ron(&bricks);
        let back =
            crate::scene::preset::parse(&text, std::path::Path::new("b.ron")).expect("parses");
        assert_eq!(back.materials, bricks.materials);
        assert_eq!(validate(&back), Vec::new());
    }

    #[test]
    fn every_problem_is_reported() {
        let mut s = Scene::classic();
        s.point_lights[2].attenuation.quadratic = -1.0;
        s.camera.near = 0.0;
        s.spot_lights.push(SpotLight {
            inner_cutoff_deg: 20.0,
            outer_cutoff_deg: 10.0,
            ..SpotLight::default()
        });
        let lines: Vec<String> = validate(&s).iter().map(ToString::to_string).collect();
        assert_eq!(
            lines,
            [
                "camera.near: must be > 0, got 0",
                "point_lights[2].attenuation.quadratic: must be >= 0, got -1",
                "spot_lights[1].inner_cutoff_deg: must be <= outer_cutoff_deg (10), got 20",
            ]
        );
    }
}
