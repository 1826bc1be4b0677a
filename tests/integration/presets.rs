//! Presets: shipped files round-trip byte-identically, random scenes round-trip, broken files
//! give precise messages, and failed saves never damage the old file.

use std::fs;
use std::path::{Path, PathBuf};

use lightlab::check::check_preset;
use lightlab::scene::preset::{self, BUILTIN_PRESETS, PresetError};
use lightlab::scene::{
    Attenuation, DirectionalLight, LightColors, Map, Object, PointLight, Scene, Shape, SpotLight,
};
use proptest::prelude::*;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("presets")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

#[test]
fn shipped_presets_round_trip_byte_identically() {
    for p in &BUILTIN_PRESETS {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("presets")
            .join(format!("{}.ron", p.name));
        let scene = preset::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let text = preset::to_ron(&scene);
        // The shipped file is already in canonical form...
        assert_eq!(text, fs::read_to_string(&path).expect("read"), "{}", p.name);
        // ...and saving, reloading and saving again changes nothing.
        let dir = scratch(&format!("round-{}", p.name));
        let out = dir.join("copy.ron");
        preset::save(&scene, &out).expect("save");
        let again = preset::load(&out).expect("reload");
        assert_eq!(again, scene);
        preset::save(&again, &out).expect("save again");
        assert_eq!(fs::read_to_string(&out).expect("read"), text);
    }
}

#[test]
fn defaults_may_be_left_out() {
    let scene = preset::parse("(version: 1)", Path::new("tiny.ron")).expect("parses");
    assert_eq!(scene, Scene::default());
    let scene = preset::parse(
        "(point_lights: [(position: (1.0, 2.0, 3.0))])",
        Path::new("tiny.ron"),
    )
    .expect("parses");
    assert_eq!(scene.point_lights[0].attenuation, Attenuation::default());
    assert_eq!(scene.point_lights[0].position, [1.0, 2.0, 3.0]);
}

#[test]
fn version_1_output_becomes_the_encoding_at_clamp_and_0_ev() {
    let old = "(version: 1, render: (output: GammaCorrect, msaa: 8))";
    let scene = preset::parse(old, Path::new("old.ron")).expect("parses");
    assert_eq!(scene.version, lightlab::scene::SCENE_VERSION);
    let out = scene.render.output;
    assert_eq!(out.encoding, lightlab::scene::OutputEncoding::GammaCorrect);
    assert_eq!(out.view_transform, lightlab::scene::ViewTransform::Clamp);
    assert_eq!(out.exposure_ev, 0.0);
    assert!(!out.is_linear());
    assert_eq!(scene.render.msaa, 8);
    // Version 2 states all three; a version 1 `output` in a version 2 file is an error
    // naming the field.
    let v2 = "(version: 2, render: (output: (encoding: Classic, exposure_ev: 1.5, view_transform: Agx)))";
    let scene = preset::parse(v2, Path::new("new.ron")).expect("parses");
    assert_eq!(scene.render.output.exposure_ev, 1.5);
    assert_eq!(
        scene.render.output.view_transform,
        lightlab::scene::ViewTransform::Agx
    );
    let err = preset::parse(
        "(version: 2, render: (output: Classic))",
        Path::new("mixed.ron"),
    )
    .expect_err("a bare encoding is version 1's");
    assert!(err.to_string().contains("mixed.ron:1:"), "{err}");
    let err = preset::parse(
        "(render: (output: (exposure_ev: 11.0)))",
        Path::new("bright.ron"),
    )
    .expect_err("out of range");
    assert!(
        err.to_string().contains("render.output.exposure_ev"),
        "{err}"
    );
}

#[test]
fn empty_light_sections_are_not_written() {
    let text = preset::to_ron(&Scene::default());
    assert!(!text.contains("point_lights"));
    assert!(!text.contains("spot_lights"));
    assert!(!text.contains("directional_light"));
}

fn colour() -> impl Strategy<Value = [f32; 3]> {
    prop::array::uniform3(0.0_f32..100.0)
}

fn position() -> impl Strategy<Value = [f32; 3]> {
    prop::array::uniform3(-1.0e4_f32..1.0e4)
}

fn direction() -> impl Strategy<Value = [f32; 3]> {
    prop::array::uniform3(0.1_f32..1.0).prop_map(|[x, y, z]| [x, -y, z])
}

fn colours() -> impl Strategy<Value = LightColors> {
    (colour(), colour(), colour()).prop_map(|(ambient, diffuse, specular)| LightColors {
        ambient,
        diffuse,
        specular,
    })
}

fn attenuation() -> impl Strategy<Value = Attenuation> {
    (0.01_f32..10.0, 0.0_f32..2.0, 0.0_f32..2.0).prop_map(|(c, l, q)| Attenuation::new(c, l, q))
}

fn point_light() -> impl Strategy<Value = PointLight> {
    (
        "[a-zA-Z0-9 _\"\\\\é]{0,12}",
        any::<bool>(),
        position(),
        colours(),
        attenuation(),
    )
        .prop_map(
            |(name, enabled, position, colors, attenuation)| PointLight {
                name,
                enabled,
                position,
                colors,
                attenuation,
            },
        )
}

fn spot_light() -> impl Strategy<Value = SpotLight> {
    (
        point_light(),
        any::<bool>(),
        direction(),
        0.1_f32..45.0,
        0.0_f32..44.0,
    )
        .prop_map(|(p, attach_to_camera, direction, inner, extra)| SpotLight {
            name: p.name,
            enabled: p.enabled,
            attach_to_camera,
            position: p.position,
            direction,
            inner_cutoff_deg: inner,
            outer_cutoff_deg: inner + extra,
            colors: p.colors,
            attenuation: p.attenuation,
        })
}

fn scene() -> impl Strategy<Value = Scene> {
    (
        prop::option::of((direction(), colours())),
        prop::collection::vec(point_light(), 0..5),
        prop::collection::vec(spot_light(), 0..3),
        prop::collection::vec((position(), direction(), -360.0_f32..360.0), 0..6),
        (
            1.0_f32..4096.0,
            colour(),
            prop::sample::select(vec![1_u32, 2, 4, 8]),
        ),
    )
        .prop_map(
            |(sun, point_lights, spot_lights, objects, (shininess, background, msaa))| {
                let mut s = Scene {
                    directional_light: sun.map(|(direction, colors)| DirectionalLight {
                        direction,
                        colors,
                        ..DirectionalLight::default()
                    }),
                    point_lights,
                    spot_lights,
                    objects: objects
                        .into_iter()
                        .enumerate()
                        .map(|(i, (position, rotation_axis, rotation_deg))| Object {
                            // Every shape round-trips, a plane's tiling and a sphere's
                            // segments with it.
                            shape: [
                                Shape::Box,
                                Shape::Plane {
                                    tiling: [0.5, 12.0],
                                },
                                Shape::Sphere { segments: 24 },
                            ][i % 3],
                            position,
                            rotation_axis,
                            rotation_deg,
                            scale: [1.0, 2.0, 0.5],
                            // Every other object names the second material.
                            material: if i % 2 == 1 {
                                "steel".into()
                            } else {
                                String::new()
                            },
                        })
                        .collect(),
                    background,
                    ..Scene::default()
                };
                s.materials[0].shininess = shininess;
                s.materials.push(lightlab::scene::Material {
                    name: "steel".into(),
                    specular_map: Map::Flat([0.5, 0.25, 1.0]),
                    ..lightlab::scene::Material::default()
                });
                s.render.msaa = msaa;
                s
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_valid_scenes_round_trip(scene in scene()) {
        prop_assert!(lightlab::scene::validate::validate(&scene).is_empty());
        let text = preset::to_ron(&scene);
        let back = preset::parse(&text, Path::new("random.ron")).expect("parses");
        prop_assert_eq!(&back, &scene);
        prop_assert_eq!(preset::to_ron(&back), text);
    }
}

/// The classic preset's text with one edit applied.
fn classic_with(from: &str, to: &str) -> String {
    let text = BUILTIN_PRESETS[0].text;
    assert!(text.contains(from), "{from:?} is not in the preset");
    text.replacen(from, to, 1)
}

/// The line number (1-based) of the first line containing `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle present")
        + 1
}

#[test]
fn broken_presets_give_precise_messages() {
    let dir = scratch("broken");
    let many_lights = {
        let one = "(position: (0.0, 0.0, 0.0)),";
        format!("(point_lights: [{}])", one.repeat(129))
    };
    let unknown_field = classic_with("    version: 4,\n", "    version: 4,\n    colour: 3,\n");
    let first_object = "    objects: [\n        (\n";
    let shaped = |shape: &str| {
        classic_with(
            first_object,
            &format!("{first_object}            shape: {shape},\n"),
        )
    };
    let unknown_line = line_of(&unknown_field, "colour: 3");
    let wrong_type = classic_with("shininess: 32.0", "shininess: \"shiny\"");
    let wrong_type_line = line_of(&wrong_type, "shiny");
    // (file name, contents, expected fragments of the message)
    let cases: Vec<(&str, Vec<u8>, Vec<String>)> = vec![
        ("truncated", BUILTIN_PRESETS[0].text[..400].into(), vec!["truncated.ron:13:9: Expected colon".into()]),
        ("unknown_field", unknown_field.into(), vec![format!("unknown_field.ron:{unknown_line}:"), "colour".into()]),
        ("wrong_type", wrong_type.into(), vec![format!("wrong_type.ron:{wrong_type_line}:")]),
        ("nan", classic_with("shininess: 32.0", "shininess: NaN").into(), vec!["materials[0].shininess: must be a finite number, got NaN".into()]),
        ("few_segments", shaped("Sphere(segments: 3)").into(), vec!["objects[0].shape.segments: must be 8 to 512, got 3".into()]),
        ("flat_tiling", shaped("Plane(tiling: (0.0, 2.0))").into(), vec!["objects[0].shape.tiling.x: ".into()]),
        ("unknown_shape", shaped("Cone(height: 2.0)").into(), vec!["unknown_shape.ron:".into(), "Cone".into()]),
        ("inf", classic_with("position: (0.7, 0.2, 2.0)", "position: (inf, 0.2, 2.0)").into(), vec!["point_lights[0].position.x: must be a finite number, got inf".into()]),
        ("negative_quadratic", classic_with("quadratic: 0.032", "quadratic: -1.0").into(), vec!["point_lights[0].attenuation.quadratic: must be >= 0, got -1".into()]),
        ("zero_attenuation", classic_with("constant: 1.0,\n                linear: 0.09,\n                quadratic: 0.032", "constant: 0.0,\n                linear: 0.0,\n                quadratic: 0.0").into(), vec!["point_lights[0].attenuation: the constant, linear and quadratic terms must not all be 0".into()]),
        ("inner_above_outer", classic_with("inner_cutoff_deg: 12.5", "inner_cutoff_deg: 20.0").into(), vec!["spot_lights[0].inner_cutoff_deg: must be <= outer_cutoff_deg (15), got 20".into()]),
        ("inner_zero", classic_with("inner_cutoff_deg: 12.5", "inner_cutoff_deg: 0.0").into(), vec!["spot_lights[0].inner_cutoff_deg: must be > 0, got 0".into()]),
        ("outer_90", classic_with("outer_cutoff_deg: 15.0", "outer_cutoff_deg: 90.0").into(), vec!["spot_lights[0].outer_cutoff_deg: must be < 90, got 90".into()]),
        ("zero_direction", classic_with("direction: (-0.2, -1.0, -0.3)", "direction: (0.0, 0.0, 0.0)").into(), vec!["directional_light.direction: must be a non-zero direction, got (0, 0, 0)".into()]),
        ("too_many_lights", many_lights.into(), vec!["point_lights: at most 128 allowed, got 129".into()]),
        ("near_zero", classic_with("near: 0.1", "near: 0.0").into(), vec!["camera.near: must be > 0, got 0".into()]),
        ("far_below_near", classic_with("far: 100.0", "far: 0.05").into(), vec!["camera.far: must be greater than camera.near (0.1), got 0.05".into()]),
        ("fov_180", classic_with("fov_deg: 45.0", "fov_deg: 180.0").into(), vec!["camera.fov_deg: must be < 180, got 180".into()]),
        ("pitch_95", classic_with("pitch_deg: 0.0", "pitch_deg: 95.0").into(), vec!["camera.pitch_deg: must be <= 89, got 95".into()]),
        ("zero_scale", classic_with("scale: (1.0, 1.0, 1.0)", "scale: (1.0, 0.0, 1.0)").into(), vec!["objects[0].scale.y: must be non-zero".into()]),
        ("negative_colour", classic_with("diffuse: (0.4, 0.4, 0.4)", "diffuse: (0.4, -0.4, 0.4)").into(), vec!["directional_light.colors.diffuse.g: must be >= 0, got -0.4".into()]),
        ("shininess_zero", classic_with("shininess: 32.0", "shininess: 0.0").into(), vec!["materials[0].shininess: must be >= 1, got 0".into()]),
        ("msaa_3", "(render: (msaa: 3))".into(), vec!["render.msaa: must be 1, 2, 4 or 8, got 3".into()]),
        ("unknown_variant", "(render: (shading: Toon))".into(), vec!["unknown_variant.ron:1:".into(), "Toon".into()]),
        ("newer_version", "(version: 99, camera: (future_field: 1))".into(), vec!["made by a newer lightlab (preset version 99".into()]),
        ("not_utf8", vec![b'(', 0xff, 0xfe, b')'], vec!["not_utf8.ron:1:2: the file is not UTF-8 text".into()]),
        ("empty", Vec::new(), vec!["empty.ron:".into()]),
        ("empty_image_path", "(material: (diffuse_map: File(\"\")))".into(), vec!["materials[0].diffuse_map: the image path must not be empty".into()]),
        ("missing_image", "(material: (diffuse_map: File(\"no/such/wood.png\")))".into(), vec!["materials[0].diffuse_map:".into(), "no/such/wood.png: cannot read the image".into()]),
        ("not_an_image", "(material: (specular_map: File(\"not_an_image.ron\")))".into(), vec!["materials[0].specular_map:".into(), "cannot decode the image".into()]),
    ];
    assert!(cases.len() >= 20);
    for (name, contents, expected) in &cases {
        let path = dir.join(format!("{name}.ron"));
        fs::write(&path, contents).expect("write case");
        let lines = check_preset(&path);
        assert!(!lines.is_empty(), "{name}: no problem reported");
        let all = lines.join("\n");
        for line in &lines {
            assert!(
                line.starts_with(&path.display().to_string()),
                "{name}: line does not start with the path: {line}"
            );
        }
        for e in expected {
            assert!(all.contains(e.as_str()), "{name}: expected {e:?} in\n{all}");
        }
    }
}

#[test]
fn all_problems_of_a_file_are_reported() {
    let text =
        classic_with("near: 0.1", "near: -1.0").replacen("shininess: 32.0", "shininess: 0.5", 1);
    let err = preset::parse(&text, Path::new("x.ron")).expect_err("invalid");
    let PresetError::Invalid { problems, .. } = &err else {
        panic!("expected problems, got {err}");
    };
    assert_eq!(problems.len(), 2, "{err}");
    assert_eq!(err.lines().len(), 2);
}

#[test]
fn image_paths_are_relative_to_the_preset() {
    let dir = scratch("relative");
    fs::create_dir_all(dir.join("img")).expect("mkdir");
    fs::write(
        dir.join("img/wood.png"),
        lightlab::texels::builtin_png(lightlab::scene::BuiltinTexture::ContainerDiffuse),
    )
    .expect("copy image");
    let path = dir.join("mine.ron");
    fs::write(&path, "(material: (diffuse_map: File(\"img/wood.png\")))").expect("write");
    assert_eq!(check_preset(&path), Vec::<String>::new());
    let scene = preset::load(&path).expect("loads");
    let materials = lightlab::reference::Materials::load(&scene, Some(&dir)).expect("image found");
    assert!(matches!(
        materials.get(0).diffuse,
        lightlab::reference::sampling::MapSampler::Texture(_)
    ));
}

#[test]
fn a_failed_save_leaves_the_old_file_byte_identical() {
    let dir = scratch("failed-save");
    let path = dir.join("scene.ron");
    preset::save(&Scene::classic(), &path).expect("first save");
    let before = fs::read(&path).expect("read");
    let mut changed = Scene::classic();
    changed.background = [1.0, 0.0, 0.0];

    // The target is a folder.
    let folder = dir.join("folder.ron");
    fs::create_dir_all(&folder).expect("mkdir");
    let err = preset::save(&changed, &folder).expect_err("a folder is not a file");
    assert!(err.to_string().starts_with(&folder.display().to_string()));
    assert!(folder.is_dir());

    // The parent is a file.
    let below_file = path.join("inner.ron");
    let err = preset::save(&changed, &below_file).expect_err("parent is a file");
    assert!(err.to_string().contains("cannot save the preset"), "{err}");

    assert_eq!(fs::read(&path).expect("read"), before);
    let leftovers: Vec<_> = fs::read_dir(&dir)
        .expect("list")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn the_readme_names_every_built_in_preset() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md");
    for p in &BUILTIN_PRESETS {
        assert!(
            readme.contains(&format!("`{}`", p.name)),
            "README.md does not name the built-in preset `{}`",
            p.name
        );
    }
}

#[test]
fn a_version_2_file_holds_boxes_and_saves_as_version_4() {
    let v2 = "(version: 2, objects: [(position: (1.0, 2.0, 3.0)), ()])";
    let scene = preset::parse(v2, Path::new("v2.ron")).expect("parses");
    assert_eq!(scene.version, lightlab::scene::SCENE_VERSION);
    assert_eq!(lightlab::scene::SCENE_VERSION, 4);
    assert!(scene.objects.iter().all(|o| o.shape == Shape::Box));
    let text = preset::to_ron(&scene);
    assert!(text.contains("version: 4"), "{text}");
    // A box is the default shape: left out of the file, as before.
    assert!(!text.contains("shape"), "{text}");
    // A version 3 file names its shapes.
    let sphere = "(version: 3, objects: [(shape: Sphere(segments: 32))])";
    let scene = preset::parse(sphere, Path::new("v3.ron")).expect("parses");
    assert_eq!(scene.objects[0].shape, Shape::Sphere { segments: 32 });
}

#[test]
fn one_material_of_an_older_file_becomes_the_list_that_every_object_takes() {
    let v3 = "(version: 3, material: (shininess: 8.0), objects: [(), ()])";
    let versionless = "(material: (shininess: 8.0), objects: [(), ()])";
    for (text, file) in [(v3, "v3.ron"), (versionless, "mine.ron")] {
        let scene = preset::parse(text, Path::new(file)).expect("parses");
        assert_eq!(scene.materials.len(), 1, "{file}");
        assert_eq!(scene.materials[0].name, "container");
        assert_eq!(scene.materials[0].shininess, 8.0);
        assert!(scene.object_materials().iter().all(|&m| m == 0));
        let saved = preset::to_ron(&scene);
        assert!(saved.contains("materials: [") && !saved.contains("    material: ("));
    }
    // Version 4 names them; a name the scene lacks is refused with the names it has.
    let unknown = "(version: 4, materials: [(name: \"wood\")], objects: [(material: \"steel\")])";
    let err = preset::parse(unknown, Path::new("u.ron")).expect_err("refused");
    assert_eq!(
        err.to_string(),
        "u.ron: objects[0].material: no material is named \"steel\" (the scene has \"wood\")"
    );
    let twice = "(version: 4, materials: [(name: \"wood\"), (name: \"wood\")])";
    let err = preset::parse(twice, Path::new("t.ron")).expect_err("refused");
    assert!(err.to_string().contains("materials[1].name"), "{err}");
    let none = "(version: 4, materials: [])";
    let err = preset::parse(none, Path::new("n.ron")).expect_err("refused");
    assert!(err.to_string().contains("at least one material"), "{err}");
}
