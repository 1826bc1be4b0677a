//! Bad input, faults and limits below the editor: images of every kind and size, missing
//! textures, old and new preset versions, huge frames, broken shaders, the most lights.
//! Each fault test checks that nothing that should stay changed and that the message names
//! the file.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::Instant;

use lightlab::check::check_preset;
use lightlab::reference::compare::{Region, compare_rgba8};
use lightlab::render::device::gpu::Gpu;
use lightlab::render::tools::headless::render_image;
use lightlab::scene::preset::{self, PresetError};
use lightlab::scene::{MAX_POINT_LIGHTS, Map, PointLight, Scene};
use lightlab::texels::{self, header_only_png, sample_images};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("faults")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    dir
}

#[test]
fn every_kind_of_image_loads() {
    let dir = scratch("kinds");
    let expected = [
        (1, 1),
        (3, 5),
        (7, 3),
        (5, 5),
        (4, 3),
        (9, 7),
        (6, 2),
        (8, 2),
    ];
    let images = sample_images();
    assert_eq!(images.len(), expected.len());
    for ((name, bytes), size) in images.iter().zip(expected) {
        assert!(!bytes.is_empty(), "{name} was not encoded");
        let path = dir.join(format!("{}.img", name.replace(' ', "_")));
        std::fs::write(&path, bytes).expect("write");
        let image = texels::load_map(&Map::File(path.clone()), None)
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .expect("an image");
        assert_eq!(image.dimensions(), size, "{name}");
        assert_eq!(texels::probe(&path).expect("header"), size);
        // Its mip chain goes down to 1×1.
        let chain = texels::MipChain::build(image, true);
        assert_eq!(
            chain.levels.last().map(image::RgbaImage::dimensions),
            Some((1, 1))
        );
    }
    // Palette entries come out as their colours.
    let palette = texels::decode(&images[6].1, Path::new("p.png")).expect("palette");
    assert_eq!(palette.get_pixel(0, 0).0, [255, 0, 0, 255]);
    assert_eq!(palette.get_pixel(2, 0).0, [0, 0, 255, 255]);
}

#[test]
fn forged_headers_and_bombs_fail_fast_with_the_file_named() {
    let dir = scratch("bombs");
    for (w, h, why) in [
        (100_000, 100_000, "larger than 16384×16384"),
        (16_000, 16_000, "MiB limit"),
    ] {
        let path = dir.join(format!("bomb-{w}.png"));
        std::fs::write(&path, header_only_png(w, h)).expect("write");
        let start = Instant::now();
        let err = texels::load_map(&Map::File(path.clone()), None).expect_err("refused");
        let text = err.to_string();
        assert!(text.starts_with(&path.display().to_string()), "{text}");
        assert!(text.contains(why), "{text}");
        let probe = texels::probe(&path).expect_err("the header alone is refused");
        assert!(probe.to_string().contains(why), "{probe}");
        // `check` answers from the header alone.
        let preset = dir.join(format!("uses-bomb-{w}.ron"));
        std::fs::write(
            &preset,
            format!("(material: (diffuse_map: File(\"bomb-{w}.png\")))"),
        )
        .expect("write");
        let lines = check_preset(&preset);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(
            lines[0].contains("materials[0].diffuse_map")
                && lines[0].contains(&format!("bomb-{w}.png"))
        );
        eprintln!("{w}×{h}: refused in {:?}: {text}", start.elapsed());
    }
}

#[test]
fn a_missing_texture_shows_a_placeholder_and_keeps_its_path() {
    let Some(mut shared) = common::gpu() else {
        return;
    };
    let dir = scratch("missing");
    let preset_path = dir.join("missing.ron");
    let text = preset::BUILTIN_PRESETS[0].text.replace(
        "diffuse_map: Builtin(ContainerDiffuse)",
        "diffuse_map: File(\"textures/gone.png\")",
    );
    std::fs::write(&preset_path, text).expect("write");
    let before = std::fs::read(&preset_path).expect("read");
    let scene = preset::load(&preset_path).expect("the preset itself is fine");
    shared.renderer.set_asset_dir(Some(dir.clone()));
    let image =
        render_image(&mut shared.renderer, &scene, 128, 96, 1, &mut |_, _| {}).expect("renders");
    shared.renderer.set_asset_dir(None);
    let problems = shared.renderer.take_texture_problems();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(
        problems[0].contains(&dir.join("textures/gone.png").display().to_string()),
        "{}",
        problems[0]
    );
    assert!(problems[0].contains("placeholder"));
    // The magenta checker is visible on the container.
    let magenta = image
        .pixels()
        .filter(|p| p[0] > 100 && p[2] > 100 && p[1] < 40)
        .count();
    assert!(magenta > 200, "{magenta} magenta pixels");
    // Saving keeps the reference to the missing file.
    let copy = dir.join("copy.ron");
    preset::save(&scene, &copy).expect("saves");
    assert!(
        std::fs::read_to_string(&copy)
            .expect("read")
            .contains("File(\"textures/gone.png\")")
    );
    assert_eq!(std::fs::read(&preset_path).expect("read"), before);
}

#[test]
fn an_image_over_the_adapter_limit_is_scaled_down_with_a_notice() {
    let limits = lightlab::render::wgpu::Limits {
        max_texture_dimension_2d: 256,
        ..lightlab::render::wgpu::Limits::downlevel_defaults()
    };
    let gpu = match Gpu::with_limits(None, Some(limits)) {
        Ok(g) => g,
        Err(e) => {
            crate::common::skip_gpu_test(&e.to_string());
            return;
        }
    };
    let mut renderer = gpu.renderer();
    let dir = scratch("oversized");
    let big = dir.join("wide.png");
    image::RgbaImage::from_fn(1024, 64, |x, _| image::Rgba([(x / 4) as u8, 90, 30, 255]))
        .save(&big)
        .expect("save");
    let mut scene = lightlab::scene::preset::default_scene();
    scene.materials[0].diffuse_map = Map::File(big.clone());
    render_image(&mut renderer, &scene, 64, 48, 1, &mut |_, _| {}).expect("renders");
    let problems = renderer.take_texture_problems();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(problems[0].contains(&big.display().to_string()));
    assert!(
        problems[0].contains("1024×64") && problems[0].contains("256×16"),
        "{}",
        problems[0]
    );
}

#[test]
fn version_0_presets_migrate_and_newer_ones_are_refused() {
    let v0 = r"(
    version: 0,
    dir_light: (direction: (-0.2, -1.0, -0.3), ambient: (0.05, 0.05, 0.05), diffuse: (0.4, 0.4, 0.4), specular: (0.5, 0.5, 0.5)),
    point_lights: [
        (position: (0.7, 0.2, 2.0), constant: 1.0, linear: 0.09, quadratic: 0.032, ambient: (0.05, 0.05, 0.05), diffuse: (0.8, 0.8, 0.8), specular: (1.0, 1.0, 1.0)),
    ],
    spot_lights: [
        (attach_to_camera: true, cut_off_deg: 12.5, outer_cut_off_deg: 15.0, constant: 1.0, linear: 0.09, quadratic: 0.032, ambient: (0.0, 0.0, 0.0), diffuse: (1.0, 1.0, 1.0), specular: (1.0, 1.0, 1.0)),
    ],
    objects: [(position: (0.0, 0.0, 0.0))],
)";
    let dir = scratch("versions");
    let old = dir.join("old.ron");
    std::fs::write(&old, v0).expect("write");
    let before = std::fs::read(&old).expect("read");
    let scene = preset::load(&old).expect("version 0 migrates");
    let classic = Scene::classic();
    assert_eq!(scene.version, lightlab::scene::SCENE_VERSION);
    assert_eq!(
        scene.directional_light.as_ref().map(|d| d.colors),
        classic.directional_light.as_ref().map(|d| d.colors)
    );
    assert_eq!(
        scene.point_lights[0].attenuation,
        classic.point_lights[0].attenuation
    );
    assert_eq!(scene.point_lights[0].colors, classic.point_lights[0].colors);
    assert_eq!(scene.spot_lights[0].name, "Flashlight");
    assert_eq!(
        (
            scene.spot_lights[0].inner_cutoff_deg,
            scene.spot_lights[0].outer_cutoff_deg
        ),
        (12.5, 15.0)
    );
    // Loading never rewrites the old file; saving writes the current version elsewhere.
    assert_eq!(std::fs::read(&old).expect("read"), before);
    let new = dir.join("new.ron");
    preset::save(&scene, &new).expect("save");
    assert!(
        std::fs::read_to_string(&new)
            .expect("read")
            .contains("version: 4,")
    );
    assert_eq!(preset::load(&new).expect("reload"), scene);

    let future = dir.join("future.ron");
    std::fs::write(&future, "(version: 7, holograms: [])").expect("write");
    let err = preset::load(&future).expect_err("too new");
    assert!(matches!(err, PresetError::TooNew { found: 7, .. }));
    assert!(err.to_string().starts_with(&future.display().to_string()));
    assert!(err.to_string().contains("made by a newer lightlab"));
}

#[test]
fn a_frame_over_the_memory_budget_is_refused_and_the_renderer_carries_on() {
    let Some(mut shared) = common::gpu() else {
        return;
    };
    let scene = lightlab::scene::preset::default_scene();
    let budget = shared.renderer.image_budget_bytes;
    shared.renderer.image_budget_bytes = 16 << 20;
    let err = render_image(&mut shared.renderer, &scene, 8192, 8192, 1, &mut |_, _| {})
        .expect_err("over budget");
    shared.renderer.image_budget_bytes = budget;
    assert!(
        err.to_string().contains("8192×8192") && err.to_string().contains("256 MiB"),
        "{err}"
    );
    // The next frame renders normally.
    let image =
        render_image(&mut shared.renderer, &scene, 64, 48, 1, &mut |_, _| {}).expect("renders");
    assert_eq!(image.dimensions(), (64, 48));
}

#[test]
fn a_broken_shader_keeps_the_last_good_pipeline() {
    let Some(mut shared) = common::gpu() else {
        return;
    };
    let scene = lightlab::scene::preset::default_scene();
    let target = lightlab::render::RenderTarget::new(
        shared.renderer.device(),
        96,
        64,
        1,
        lightlab::render::TargetKind::Display,
    );
    shared.renderer.render(&scene, &target).expect("renders");
    let before = target
        .read_rgba8(shared.renderer.device(), shared.renderer.queue())
        .expect("reads");
    let broken = lightlab::render::shaders::compose::LIGHTING_WGSL
        .replace("fn safe_normalize", "fn safe_normalise_typo");
    let err = shared
        .renderer
        .set_lighting_template(broken, &scene, &target)
        .expect_err("refused");
    assert!(err.to_string().contains("shader"), "{err}");
    let unterminated = format!(
        "{}\n//#if NEVER_CLOSED\n",
        lightlab::render::shaders::compose::LIGHTING_WGSL
    );
    assert!(
        shared
            .renderer
            .set_lighting_template(unterminated, &scene, &target)
            .is_err()
    );
    shared
        .renderer
        .render(&scene, &target)
        .expect("still renders");
    let after = target
        .read_rgba8(shared.renderer.device(), shared.renderer.queue())
        .expect("reads");
    assert_eq!(before, after, "the last good shader drew the same frame");
    // A working edit is taken: a shader that shows only normals' colour everywhere.
    let tinted = lightlab::render::shaders::compose::LIGHTING_WGSL
        .replace("return {{OUTPUT}};", "return vec4f(1.0, 0.0, 1.0, 1.0);");
    shared
        .renderer
        .set_lighting_template(tinted, &scene, &target)
        .expect("accepted");
    shared.renderer.render(&scene, &target).expect("renders");
    let magenta = target
        .read_rgba8(shared.renderer.device(), shared.renderer.queue())
        .expect("reads");
    assert!(magenta.pixels().any(|p| p.0 == [255, 0, 255, 255]));
    shared
        .renderer
        .set_lighting_template(
            lightlab::render::shaders::compose::LIGHTING_WGSL.to_owned(),
            &scene,
            &target,
        )
        .expect("restored");
}

#[test]
fn the_most_point_lights_render_and_one_more_is_refused() {
    let mut scene = lightlab::render::tools::bench::with_point_lights(
        &lightlab::scene::preset::default_scene(),
        MAX_POINT_LIGHTS,
    );
    for l in &mut scene.point_lights {
        l.colors = lightlab::scene::LightColors::grey(0.002, 0.03, 0.03);
    }
    assert!(lightlab::scene::validate::validate(&scene).is_empty());
    let mut too_many = scene.clone();
    too_many.point_lights.push(PointLight::default());
    let err =
        preset::parse(&preset::to_ron(&too_many), Path::new("crowded.ron")).expect_err("refused");
    assert!(
        err.to_string()
            .contains("crowded.ron: point_lights: at most 128 allowed, got 129"),
        "{err}"
    );

    let Some(mut shared) = common::gpu() else {
        return;
    };
    let (w, h) = (256, 192);
    let reference = common::reference_frame(&scene, w, h, 1);
    let actual = common::gpu_frame(&mut shared, &scene, w, h, 1);
    let stats = compare_rgba8(&actual, &reference, Region::Interior);
    eprintln!(
        "128 point lights: interior mean {:.3}, p99 {:.3}",
        stats.mean, stats.p99
    );
    assert!(stats.mean <= 0.5 && stats.p99 <= 2.0, "{stats:?}");
}
