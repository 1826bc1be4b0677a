//! Shader validation with naga, no GPU needed: every WGSL file and every kind of
//! specialisation key parses and validates, and specialised modules leave out what a scene
//! does not use.

use lightlab::render::shaders::compose::{
    EmissionKind, MapKind, Probe, ShaderKey, ShaderMode, light_cube_source, lighting_source,
};
use lightlab::scene::{
    DebugView, MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS, Map, Scene, ShadingModel, SpecularGate,
};

fn validate(source: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok(module)
}

/// Keys covering every structural variant: each feature on and off, counts 0, 1, 2 and the
/// maximum (counts in between differ only in a literal), every shading model, gate and view.
fn keys() -> Vec<ShaderKey> {
    let mut keys = Vec::new();
    let models = [
        (ShadingModel::Phong, SpecularGate::Classic),
        (ShadingModel::Phong, SpecularGate::FacingLight),
        (ShadingModel::BlinnPhong, SpecularGate::Classic),
        (ShadingModel::BlinnPhong, SpecularGate::FacingLight),
    ];
    for mode in [ShaderMode::Specialized, ShaderMode::Overrides] {
        for dir_light in [false, true] {
            for point_lights in [0, 1, 2, MAX_POINT_LIGHTS as u32] {
                for spot_lights in [0, 1, MAX_SPOT_LIGHTS as u32] {
                    for diffuse in [MapKind::Flat, MapKind::Texture] {
                        for specular in [MapKind::Flat, MapKind::Texture] {
                            for emission in [
                                EmissionKind::None,
                                EmissionKind::Flat,
                                EmissionKind::Texture,
                            ] {
                                for (shading, gate) in models {
                                    keys.push(ShaderKey {
                                        mode,
                                        dir_light,
                                        point_lights,
                                        spot_lights,
                                        diffuse,
                                        specular,
                                        emission,
                                        // Both, without doubling the keys.
                                        normal_map: dir_light != (spot_lights == 1),
                                        shading,
                                        gate,
                                        debug_view: DebugView::Full,
                                        probe: Probe::Color,
                                        // Both ways of sampling, without doubling the keys.
                                        lod_bias: point_lights % 2 == 1,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    let base = ShaderKey::for_scene(&Scene::classic(), ShaderMode::Specialized);
    for debug_view in DebugView::ALL {
        for (shading, gate) in models {
            keys.push(ShaderKey {
                debug_view,
                shading,
                gate,
                ..base
            });
        }
    }
    for probe in [
        Probe::Position,
        Probe::Normal,
        Probe::DiffuseTexel,
        Probe::SpecularTexel,
        Probe::Emission,
    ] {
        keys.push(ShaderKey { probe, ..base });
    }
    keys.push(ShaderKey::general());
    keys
}

/// The composed WGSL of `key` (the embedded template always composes).
fn source_of(key: &ShaderKey) -> String {
    lighting_source(key).unwrap_or_else(|e| panic!("{key:?}: {e}"))
}

#[test]
fn every_specialisation_validates() {
    // Keys whose composed text is the same (in the overrides mode the counts are not
    // literals) are one shader: each text is validated once.
    let mut seen = std::collections::HashSet::new();
    for key in &keys() {
        let source = source_of(key);
        if !seen.insert(source.clone()) {
            continue;
        }
        if let Err(e) = validate(&source) {
            panic!("{key:?}:\n{e}");
        }
    }
    assert!(seen.len() > 1000, "{} distinct shaders", seen.len());
}

#[test]
fn the_light_cube_downsample_output_and_accumulate_shaders_validate() {
    validate(&light_cube_source()).unwrap_or_else(|e| panic!("{e}"));
    validate(lightlab::render::shaders::DOWNSAMPLE_WGSL).unwrap_or_else(|e| panic!("{e}"));
    validate(lightlab::render::shaders::ACCUMULATE_WGSL).unwrap_or_else(|e| panic!("{e}"));
    // One module for the seven transforms: each is a branch on the `TRANSFORM` override,
    // so validating the module validates every transform's code.
    let output = lightlab::render::shaders::output_wgsl();
    assert!(!output.contains("{{"), "unfilled constants in output.wgsl");
    let module = validate(&output).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        module
            .overrides
            .iter()
            .any(|(_, o)| o.name.as_deref() == Some("TRANSFORM")),
        "output.wgsl picks its transform by the TRANSFORM override"
    );
    // Each transform but Clamp has its function, as `reference::tonemap` has.
    let functions = function_names(&module);
    for f in [
        "learnopengl",
        "reinhard",
        "aces",
        "agx",
        "khronos_neutral",
        "false_colour",
    ] {
        assert!(
            functions.iter().any(|n| n == f),
            "{f} missing: {functions:?}"
        );
    }
}

fn function_names(module: &naga::Module) -> Vec<String> {
    module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .collect()
}

fn global_names(module: &naga::Module) -> Vec<String> {
    module
        .global_variables
        .iter()
        .filter_map(|(_, g)| g.name.clone())
        .collect()
}

#[test]
fn a_directional_only_scene_has_no_point_or_spot_code() {
    let mut scene = Scene::classic();
    scene.point_lights.clear();
    scene.spot_lights.clear();
    let source = source_of(&ShaderKey::for_scene(&scene, ShaderMode::Specialized));
    let module = validate(&source).expect("valid");
    let functions = function_names(&module);
    assert!(functions.contains(&"dir_light".to_owned()), "{functions:?}");
    for absent in ["point_light", "spot_light", "spot_intensity", "attenuation"] {
        assert!(
            !functions.contains(&absent.to_owned()),
            "{absent} in {functions:?}"
        );
    }
    for absent in ["PointLight", "SpotLight", "points", "spots"] {
        assert!(!source.contains(absent), "{absent} in the source");
    }
}

#[test]
fn disabled_lights_leave_their_code_out_too() {
    let mut scene = Scene::classic();
    for p in &mut scene.point_lights {
        p.enabled = false;
    }
    scene.spot_lights[0].enabled = false;
    if let Some(d) = &mut scene.directional_light {
        d.enabled = false;
    }
    let module = validate(&source_of(&ShaderKey::for_scene(
        &scene,
        ShaderMode::Specialized,
    )))
    .expect("valid");
    let functions = function_names(&module);
    for absent in ["dir_light", "point_light", "spot_light"] {
        assert!(
            !functions.contains(&absent.to_owned()),
            "{absent} in {functions:?}"
        );
    }
}

#[test]
fn flat_maps_bind_and_sample_no_texture() {
    let mut scene = Scene::classic();
    scene.materials[0].specular_map = Map::Flat([0.5; 3]);
    let module = validate(&source_of(&ShaderKey::for_scene(
        &scene,
        ShaderMode::Specialized,
    )))
    .expect("valid");
    let globals = global_names(&module);
    assert!(globals.contains(&"diffuse_map".to_owned()));
    assert!(!globals.contains(&"specular_map".to_owned()), "{globals:?}");
    assert!(!globals.contains(&"emission_map".to_owned()), "{globals:?}");

    scene.materials[0].diffuse_map = Map::Flat([0.5; 3]);
    let source = source_of(&ShaderKey::for_scene(&scene, ShaderMode::Specialized));
    let module = validate(&source).expect("valid");
    assert!(!source.contains("textureSample"));
    assert!(!global_names(&module).contains(&"map_sampler".to_owned()));
}

#[test]
fn the_general_shader_has_everything() {
    let module = validate(&source_of(&ShaderKey::general())).expect("valid");
    let functions = function_names(&module);
    for present in ["dir_light", "point_light", "spot_light"] {
        assert!(functions.contains(&present.to_owned()));
    }
}
