//! Reading presets of older versions: each old format has its types here and one explicit
//! step to the next version.
//!
//! Version 0 is the lecture's own layout, as the first lightlab prototypes wrote it: the
//! light structs of the "multiple lights" shader with their fields side by side
//! (`DirLight { direction, ambient, diffuse, specular }`, `PointLight { position, constant,
//! linear, quadratic, ambient, … }`, `SpotLight { …, cut_off_deg, outer_cut_off_deg }`),
//! under the keys `dir_light`, `point_lights` and `spot_lights`, and no names or enable flags.
//! Version 1 groups the colours (`colors`) and the terms (`attenuation`) and names every light.
//! Version 2 makes `render.output` a struct: the encoding (version 1's whole `output`), the
//! exposure and the view transform. Version 3 gives each object a `shape` (box, plane,
//! sphere); an older file's objects read as boxes (the default), so it needs no step.
//! Version 4 replaces the one `material` with a list of named `materials` that objects name;
//! an older file's material becomes the list's one (named "container"), which every object
//! takes (an object naming none takes the first).

use serde::Deserialize;

use super::{
    Attenuation, Camera, DebugView, DirectionalLight, LIGHT_CULL_STEPS, LightColors, Material,
    Object, Output, OutputEncoding, PointLight, RenderOptions, Scene, ShadingModel, SpecularGate,
    SpotLight,
};

/// A version 2 or 3 preset: today's scene but for its one material.
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields, rename = "Scene")]
pub(super) struct SceneV3 {
    version: u32,
    description: String,
    camera: Camera,
    material: Material,
    directional_light: Option<DirectionalLight>,
    point_lights: Vec<PointLight>,
    spot_lights: Vec<SpotLight>,
    objects: Vec<Object>,
    background: [f32; 3],
    render: RenderOptions,
}

impl Default for SceneV3 {
    fn default() -> Self {
        let s = Scene::default();
        Self {
            version: 3,
            description: s.description,
            camera: s.camera,
            material: Material::default(),
            directional_light: s.directional_light,
            point_lights: s.point_lights,
            spot_lights: s.spot_lights,
            objects: s.objects,
            background: s.background,
            render: s.render,
        }
    }
}

/// The one step from version 3 (or 2) to version 4: the material is the list's one, under
/// the default name (the file's own objects name no material: they take it).
pub(super) fn v3_to_v4(old: SceneV3) -> Scene {
    let SceneV3 {
        version: _,
        description,
        camera,
        material,
        directional_light,
        point_lights,
        spot_lights,
        objects,
        background,
        render,
    } = old;
    Scene {
        version: 4,
        description,
        camera,
        materials: vec![Material {
            name: super::DEFAULT_MATERIAL_NAME.to_owned(),
            ..material
        }],
        directional_light,
        point_lights,
        spot_lights,
        objects,
        background,
        render,
    }
}

/// Version 0's directional light.
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct DirLightV0 {
    direction: [f32; 3],
    ambient: [f32; 3],
    diffuse: [f32; 3],
    specular: [f32; 3],
}

impl Default for DirLightV0 {
    fn default() -> Self {
        let d = DirectionalLight::default();
        Self {
            direction: d.direction,
            ambient: d.colors.ambient,
            diffuse: d.colors.diffuse,
            specular: d.colors.specular,
        }
    }
}

/// Version 0's point light.
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct PointLightV0 {
    position: [f32; 3],
    constant: f32,
    linear: f32,
    quadratic: f32,
    ambient: [f32; 3],
    diffuse: [f32; 3],
    specular: [f32; 3],
}

impl Default for PointLightV0 {
    fn default() -> Self {
        let p = PointLight::default();
        Self {
            position: p.position,
            constant: p.attenuation.constant,
            linear: p.attenuation.linear,
            quadratic: p.attenuation.quadratic,
            ambient: p.colors.ambient,
            diffuse: p.colors.diffuse,
            specular: p.colors.specular,
        }
    }
}

/// Version 0's spotlight.
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct SpotLightV0 {
    position: [f32; 3],
    direction: [f32; 3],
    attach_to_camera: bool,
    cut_off_deg: f32,
    outer_cut_off_deg: f32,
    constant: f32,
    linear: f32,
    quadratic: f32,
    ambient: [f32; 3],
    diffuse: [f32; 3],
    specular: [f32; 3],
}

impl Default for SpotLightV0 {
    fn default() -> Self {
        let s = SpotLight::default();
        Self {
            position: s.position,
            direction: s.direction,
            attach_to_camera: s.attach_to_camera,
            cut_off_deg: s.inner_cutoff_deg,
            outer_cut_off_deg: s.outer_cutoff_deg,
            constant: s.attenuation.constant,
            linear: s.attenuation.linear,
            quadratic: s.attenuation.quadratic,
            ambient: s.colors.ambient,
            diffuse: s.colors.diffuse,
            specular: s.colors.specular,
        }
    }
}

/// A version 0 preset.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(super) struct SceneV0 {
    version: u32,
    description: String,
    camera: Camera,
    material: Material,
    dir_light: Option<DirLightV0>,
    point_lights: Vec<PointLightV0>,
    spot_lights: Vec<SpotLightV0>,
    objects: Vec<Object>,
    background: Option<[f32; 3]>,
    render: RenderOptionsV1,
}

/// The one step from version 0 to version 1: group colours and terms, name the lights.
pub(super) fn v0_to_v1(old: SceneV0) -> SceneV1 {
    let SceneV0 {
        version: _,
        description,
        camera,
        material,
        dir_light,
        point_lights,
        spot_lights,
        objects,
        background,
        render,
    } = old;
    let colors = |ambient, diffuse, specular| LightColors {
        ambient,
        diffuse,
        specular,
    };
    SceneV1 {
        version: 1,
        description,
        camera,
        material,
        directional_light: dir_light.map(|d| DirectionalLight {
            direction: d.direction,
            colors: colors(d.ambient, d.diffuse, d.specular),
            ..DirectionalLight::default()
        }),
        point_lights: point_lights
            .into_iter()
            .enumerate()
            .map(|(i, p)| PointLight {
                name: format!("Point light {i}"),
                enabled: true,
                position: p.position,
                colors: colors(p.ambient, p.diffuse, p.specular),
                attenuation: Attenuation::new(p.constant, p.linear, p.quadratic),
            })
            .collect(),
        spot_lights: spot_lights
            .into_iter()
            .enumerate()
            .map(|(i, s)| SpotLight {
                name: if s.attach_to_camera {
                    "Flashlight".to_owned()
                } else {
                    format!("Spotlight {i}")
                },
                enabled: true,
                attach_to_camera: s.attach_to_camera,
                position: s.position,
                direction: s.direction,
                inner_cutoff_deg: s.cut_off_deg,
                outer_cutoff_deg: s.outer_cut_off_deg,
                colors: colors(s.ambient, s.diffuse, s.specular),
                attenuation: Attenuation::new(s.constant, s.linear, s.quadratic),
            })
            .collect(),
        objects,
        background: background.unwrap_or([0.1; 3]),
        render,
    }
}

/// Version 1's render options: `output` was the encoding alone.
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields, rename = "RenderOptions")]
pub(super) struct RenderOptionsV1 {
    shading: ShadingModel,
    specular_gate: SpecularGate,
    output: OutputEncoding,
    msaa: u32,
    debug_view: DebugView,
    show_light_cubes: bool,
    light_cull_steps: f32,
}

impl Default for RenderOptionsV1 {
    fn default() -> Self {
        let r = RenderOptions::default();
        Self {
            shading: r.shading,
            specular_gate: r.specular_gate,
            output: r.output.encoding,
            msaa: r.msaa,
            debug_view: r.debug_view,
            show_light_cubes: r.show_light_cubes,
            light_cull_steps: LIGHT_CULL_STEPS.default,
        }
    }
}

/// A version 1 preset: today's scene but for its render options.
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields, rename = "Scene")]
pub(super) struct SceneV1 {
    version: u32,
    description: String,
    camera: Camera,
    material: Material,
    directional_light: Option<DirectionalLight>,
    point_lights: Vec<PointLight>,
    spot_lights: Vec<SpotLight>,
    objects: Vec<Object>,
    background: [f32; 3],
    render: RenderOptionsV1,
}

impl Default for SceneV1 {
    fn default() -> Self {
        let s = Scene::default();
        Self {
            version: 1,
            description: s.description,
            camera: s.camera,
            material: Material::default(),
            directional_light: s.directional_light,
            point_lights: s.point_lights,
            spot_lights: s.spot_lights,
            objects: s.objects,
            background: s.background,
            render: RenderOptionsV1::default(),
        }
    }
}

/// The one step from version 1 to version 2: the encoding becomes `output.encoding`, at Clamp
/// and 0 EV (the picture version 1 drew).
pub(super) fn v1_to_v2(old: SceneV1) -> SceneV3 {
    let SceneV1 {
        version: _,
        description,
        camera,
        material,
        directional_light,
        point_lights,
        spot_lights,
        objects,
        background,
        render,
    } = old;
    SceneV3 {
        version: 2,
        description,
        camera,
        material,
        directional_light,
        point_lights,
        spot_lights,
        objects,
        background,
        render: RenderOptions {
            shading: render.shading,
            specular_gate: render.specular_gate,
            output: Output::from(render.output),
            msaa: render.msaa,
            debug_view: render.debug_view,
            show_light_cubes: render.show_light_cubes,
            light_cull_steps: render.light_cull_steps,
        },
    }
}
