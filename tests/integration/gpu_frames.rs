//! Headless GPU frames against the f64 reference: the shipped presets, flat textures, the
//! stability table in a float target, every specialisation against the general shader, and
//! tiling. Pictures go to `target/tmp/gpu_frames/` (`*-diff.png` on failure).

use crate::common;

use common::{
    Shared, check_interior, gpu, gpu_float_frame, gpu_frame, out_dir, reference_frame,
    save_pictures,
};
use lightlab::reference::compare::{Region, compare_f32};
use lightlab::render::ShaderMode;
use lightlab::render::tools::headless::render_image_in_tiles;
use lightlab::scene::extremes::extreme_cases;
use lightlab::scene::preset::{BUILTIN_PRESETS, default_scene};
use lightlab::scene::{DebugView, Map, OutputEncoding, Scene, ShadingModel, SpecularGate};

fn matches_reference(
    shared: &mut Shared,
    name: &str,
    scene: &Scene,
    (w, h): (u32, u32),
    mean: f64,
    p99: f64,
) -> Result<String, String> {
    let reference = reference_frame(scene, w, h, 1);
    let actual = gpu_frame(shared, scene, w, h, 1);
    let result = check_interior(&actual, &reference, mean, p99);
    save_pictures(
        &out_dir("gpu_frames"),
        name,
        &actual,
        &reference,
        result.is_ok(),
    );
    result
        .map(|s| format!("{name}: {s}"))
        .map_err(|s| format!("{name}: {s}"))
}

#[test]
fn classic_preset_matches_the_reference() {
    let Some(mut shared) = gpu() else { return };
    let result = matches_reference(
        &mut shared,
        "classic",
        &default_scene(),
        (512, 384),
        0.5,
        2.0,
    );
    match result {
        Ok(s) => eprintln!("{s}"),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn every_shipped_preset_matches_the_reference() {
    let Some(mut shared) = gpu() else { return };
    let mut failures = Vec::new();
    for preset in &BUILTIN_PRESETS {
        let scene = preset.scene().expect("parses");
        match matches_reference(&mut shared, preset.name, &scene, (512, 384), 0.5, 2.0) {
            Ok(s) => eprintln!("{s}"),
            Err(s) => failures.push(s),
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn flat_textures_match_to_one_step() {
    let Some(mut shared) = gpu() else { return };
    let dir = out_dir("gpu_frames");
    let one = |name: &str, rgb: [u8; 3]| {
        let path = dir.join(name);
        image::RgbaImage::from_pixel(1, 1, image::Rgba([rgb[0], rgb[1], rgb[2], 255]))
            .save(&path)
            .expect("save 1×1");
        Map::File(path)
    };
    let mut scene = default_scene();
    scene.materials[0].diffuse_map = one("flat_diffuse.png", [200, 150, 100]);
    scene.materials[0].specular_map = one("flat_specular.png", [128, 128, 128]);
    let mut failures = Vec::new();
    let mut flat = scene.clone();
    flat.materials[0].diffuse_map = Map::Flat([0.8, 0.6, 0.4]);
    flat.materials[0].specular_map = Map::Flat([0.5; 3]);
    let mut gamma = scene.clone();
    gamma.render.output.encoding = OutputEncoding::GammaCorrect;
    for (name, s) in [
        ("flat-1x1", &scene),
        ("flat-uniform", &flat),
        ("flat-1x1-gamma", &gamma),
    ] {
        let reference = reference_frame(s, 512, 384, 1);
        let actual = gpu_frame(&mut shared, s, 512, 384, 1);
        let stats =
            lightlab::reference::compare::compare_rgba8(&actual, &reference, Region::Interior);
        let ok = stats.max <= 1.0;
        save_pictures(&dir, name, &actual, &reference, ok);
        eprintln!("{name}: max {:.3}, mean {:.3}", stats.max, stats.mean);
        if !ok {
            failures.push(format!("{name}: {stats:?}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The stability table, three ways. (1) Textured, into an Rgba32Float target: no NaN, no
/// Inf. (2) With flat maps, which isolates the shading arithmetic: float frames within
/// 1/255 relative, 8-bit frames within one step of the reference. (3) Textured 8-bit frames
/// within the classic bounds (mean 0.5, p99 2). Texture filtering is the only difference
/// left in (3): GPUs blend texels with 8-bit weights where the reference is exact, about
/// 1/255 per unit of light gain at high-contrast texels, so the two cases whose broad
/// highlight multiplies the specular map across whole faces get mean 0.6 and p99 3.5.
#[test]
fn extreme_scenes_stay_finite_and_match() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (192, 144);
    let mut failures = Vec::new();
    for case in extreme_cases() {
        // The float frames with every light shading every container (no culling: a light
        // that would give NaN is never left out, and every case draws the same pipelines);
        // the textured frame as the user sees it, culled by reach, against the reference.
        let mut unculled = case.scene.clone();
        unculled.render.light_cull_steps = 0.0;
        let pixels = gpu_float_frame(&mut shared, &unculled, w, h);
        let bad = pixels
            .iter()
            .filter(|p| p.iter().any(|c| !c.is_finite()))
            .count();
        if bad > 0 {
            failures.push(format!("{}: {bad} pixels NaN or Inf", case.name));
            continue;
        }
        // Every map flat, a normal map none: the shading's own error, without filtering's.
        let mut flat = unculled.clone();
        flat.materials[0].diffuse_map = Map::Flat([0.6, 0.4, 0.2]);
        flat.materials[0].specular_map = Map::Flat([0.5; 3]);
        for m in &mut flat.materials {
            m.normal_map = Map::Flat([0.0; 3]);
        }
        let flat_reference = reference_frame(&flat, w, h, 1);
        let float = compare_f32(
            &gpu_float_frame(&mut shared, &flat, w, h),
            &flat_reference,
            Region::Interior,
        );
        let flat_8bit = lightlab::reference::compare::compare_rgba8(
            &gpu_frame(&mut shared, &flat, w, h, 1),
            &flat_reference,
            Region::Interior,
        );
        let (mean, p99) = match case.name {
            "shininess_1" | "shininess_0" => (0.6, 3.5),
            // A normal map at 16 times its strength tilts the normal by 16 times the
            // difference of its filtered texels (the GPU's level of detail per 2×2 quad
            // against the reference's footprint per ray): finite, and that much apart.
            "normal_map_strength_16" => (1.5, 16.0),
            _ => (0.5, 2.0),
        };
        let textured = matches_reference(
            &mut shared,
            &format!("extreme-{}", case.name),
            &case.scene,
            (w, h),
            mean,
            p99,
        );
        eprintln!(
            "{:<22} flat: float max {:.4}, 8-bit max {:.3} | {}",
            case.name,
            float.max,
            flat_8bit.max,
            textured.as_ref().unwrap_or_else(|e| e)
        );
        if float.max > 1.0 {
            failures.push(format!(
                "{}: flat float frame max {:.4}",
                case.name, float.max
            ));
        }
        if flat_8bit.max > 1.0 {
            failures.push(format!(
                "{}: flat 8-bit frame max {:.3}",
                case.name, flat_8bit.max
            ));
        }
        if let Err(e) = textured {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Scenes that together use every kind of specialisation key: each pair of the lights'
/// counts (their code is what specialisation leaves out), each map kind of each map with
/// each of the others' at least once, and every debug view, each under one of the four
/// shading and gate pairs in turn (the four pairs each with the lit view).
fn key_scenes() -> Vec<(String, Scene)> {
    let mut base = default_scene();
    base.render.msaa = 1;
    // Every container shaded by every light: one specialised pipeline per scene, of exactly
    // its lights (the pipelines of the groups light culling makes are held to the unculled
    // frame by `light_culling_stays_within_a_step_of_the_unculled_frame`).
    base.render.light_cull_steps = 0.0;
    let mut out = Vec::new();
    // Each pair of the sun (off, on), the point lights (0, 1, 4) and the spotlights (0, 1)
    // together at least once: six scenes instead of all twelve (no lights at all among them).
    for (dir, points, spots) in [
        (false, 0, 0),
        (true, 0, 1),
        (true, 1, 0),
        (false, 1, 1),
        (false, 4, 0),
        (true, 4, 1),
    ] {
        let mut s = base.clone();
        s.directional_light.as_mut().expect("sun").enabled = dir;
        s.point_lights.truncate(points);
        s.spot_lights.truncate(spots);
        out.push((format!("dir{dir}-points{points}-spots{spots}"), s));
    }
    let maps = [
        (
            "tex",
            Map::Builtin(lightlab::scene::BuiltinTexture::ContainerDiffuse),
        ),
        ("flat", Map::Flat([0.6, 0.5, 0.4])),
    ];
    let emissions = [
        ("none", Map::Flat([0.0; 3])),
        ("flat", Map::Flat([0.1, 0.0, 0.05])),
        (
            "tex",
            Map::Builtin(lightlab::scene::BuiltinTexture::ContainerEmission),
        ),
    ];
    let mut turn = 0;
    for (dn, d) in &maps {
        for (sn, sp) in &maps {
            // Each diffuse and specular pair once; the emission kinds in turn, each twice.
            for (en, e) in [&emissions[turn % 3], &emissions[(turn + 1) % 3]] {
                let mut s = base.clone();
                s.materials[0].diffuse_map = d.clone();
                s.materials[0].specular_map = sp.clone();
                s.materials[0].emission_map = e.clone();
                out.push((format!("diffuse-{dn}-specular-{sn}-emission-{en}"), s));
            }
            turn += 1;
        }
    }
    // Three materials in one frame, each a kind of its own (textured; a flat diffuse over a
    // textured specular, sharper; all flat with emission and a DirectX normal map at twice
    // its strength, duller: the normal map the only texture): each draw's block and maps are
    // its material's, in every mode.
    let mut three = base.clone();
    three.materials.push(lightlab::scene::Material {
        name: "flat diffuse".into(),
        diffuse_map: Map::Flat([0.2, 0.5, 0.7]),
        shininess: 128.0,
        ..lightlab::scene::Material::default()
    });
    three.materials.push(lightlab::scene::Material {
        name: "all flat".into(),
        diffuse_map: Map::Flat([0.7, 0.6, 0.2]),
        specular_map: Map::Flat([0.3; 3]),
        emission_map: Map::Flat([0.05, 0.0, 0.1]),
        shininess: 4.0,
        normal_map: Map::Builtin(lightlab::scene::BuiltinTexture::BrickNormal),
        normal_strength: 2.0,
        normal_convention: lightlab::scene::NormalConvention::DirectX,
    });
    for (i, o) in three.objects.iter_mut().enumerate() {
        o.material = ["", "flat diffuse", "all flat"][i % 3].into();
    }
    out.push(("three-materials".to_owned(), three));
    let pairs = [ShadingModel::Phong, ShadingModel::BlinnPhong]
        .into_iter()
        .flat_map(|m| [SpecularGate::Classic, SpecularGate::FacingLight].map(|g| (m, g)))
        .collect::<Vec<_>>();
    let lit = DebugView::ALL[0];
    let views = pairs.iter().map(|&p| (p, lit)).chain(
        DebugView::ALL[1..]
            .iter()
            .enumerate()
            .map(|(i, &v)| (pairs[i % pairs.len()], v)),
    );
    for ((shading, gate), view) in views {
        let mut s = base.clone();
        s.render.shading = shading;
        s.render.specular_gate = gate;
        s.render.debug_view = view;
        out.push((format!("{shading:?}-{gate:?}-{view:?}"), s));
    }
    out
}

#[test]
fn every_specialisation_equals_the_general_shader() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (64, 48);
    let mut failures = Vec::new();
    let scenes = key_scenes();
    for (name, scene) in &scenes {
        shared.renderer.mode = ShaderMode::General;
        let general = gpu_frame(&mut shared, scene, w, h, 1);
        for mode in [ShaderMode::Specialized, ShaderMode::Overrides] {
            shared.renderer.mode = mode;
            let frame = gpu_frame(&mut shared, scene, w, h, 1);
            let max = frame
                .pixels()
                .zip(general.pixels())
                .flat_map(|(a, b)| (0..3).map(move |c| a[c].abs_diff(b[c])))
                .max()
                .unwrap_or(0);
            if max > 1 {
                frame
                    .save(
                        out_dir("gpu_frames")
                            .join(format!("key-{name}-{}-actual.png", mode.label())),
                    )
                    .expect("save");
                general
                    .save(out_dir("gpu_frames").join(format!("key-{name}-general.png")))
                    .expect("save");
                failures.push(format!("{name} ({}): max difference {max}", mode.label()));
            }
        }
    }
    shared.renderer.mode = ShaderMode::Specialized;
    eprintln!(
        "{} scenes, {} pipelines cached",
        scenes.len(),
        shared.renderer.cached_pipelines()
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn tiles_assemble_into_the_same_frame() {
    let Some(mut shared) = gpu() else { return };
    let scene = default_scene();
    let whole = render_image_in_tiles(
        &mut shared.renderer,
        &scene,
        (320, 200),
        1,
        4096,
        &mut |_, _| {},
    )
    .expect("whole");
    let mut tiles_done = 0;
    let tiled = render_image_in_tiles(
        &mut shared.renderer,
        &scene,
        (320, 200),
        1,
        96,
        &mut |done, total| {
            tiles_done = done;
            assert_eq!(total, 12);
        },
    )
    .expect("tiled");
    assert_eq!(tiles_done, 12);
    let differing = whole
        .pixels()
        .zip(tiled.pixels())
        .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 1))
        .count();
    tiled
        .save(out_dir("gpu_frames").join("tiled-actual.png"))
        .expect("save");
    // Only pixels exactly on a triangle edge may flip between tiles.
    assert!(differing < 40, "{differing} pixels differ");
}

#[test]
fn msaa_smooths_edges_against_the_supersampled_reference() {
    let Some(mut shared) = gpu() else { return };
    let scene = default_scene();
    let (w, h) = (256, 192);
    let reference = reference_frame(&scene, w, h, 8);
    let one = gpu_frame(&mut shared, &scene, w, h, 1);
    let four = gpu_frame(&mut shared, &scene, w, h, 4);
    let e1 = lightlab::reference::compare::compare_rgba8(&one, &reference, Region::Edges);
    let e4 = lightlab::reference::compare::compare_rgba8(&four, &reference, Region::Edges);
    eprintln!(
        "edges: MSAA 1 rmse {:.2}, MSAA 4 rmse {:.2}",
        e1.rmse, e4.rmse
    );
    assert!(e4.rmse < e1.rmse * 0.75, "MSAA 4 {e4:?} vs MSAA 1 {e1:?}");
}

/// Culling containers' back faces, drawing them front to back and leaving out objects outside
/// the view saves work and changes nothing but single samples exactly on a silhouette (where a back face's triangle covers a
/// sample its front faces leave to the background under the rasteriser's fill rule) and depth
/// ties between touching containers: on every shipped preset and every case of the stability
/// table (the eye inside a box, on its corner, 1000 containers), with MSAA 1 and 4, at most
/// 0.05% of the pixels differ.
#[test]
fn culling_and_sorting_change_no_pixel() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (160, 120);
    let mut scenes: Vec<(String, lightlab::scene::Scene)> =
        lightlab::scene::preset::BUILTIN_PRESETS
            .iter()
            .map(|p| (p.name.to_owned(), p.scene().expect("parses")))
            .collect();
    scenes.extend(
        extreme_cases()
            .into_iter()
            .map(|c| (c.name.to_owned(), c.scene)),
    );
    let mut checked = 0;
    for (name, scene) in &scenes {
        for samples in [1, 4] {
            shared.renderer.savings.cull_and_sort = false;
            let classic = gpu_frame(&mut shared, scene, w, h, samples);
            shared.renderer.savings.cull_and_sort = true;
            let optimized = gpu_frame(&mut shared, scene, w, h, samples);
            let diffs: Vec<u8> = classic
                .pixels()
                .zip(optimized.pixels())
                .map(|(a, b)| {
                    a.0.iter()
                        .zip(b.0.iter())
                        .map(|(x, y)| x.abs_diff(*y))
                        .max()
                        .unwrap_or(0)
                })
                .filter(|&d| d > 0)
                .collect();
            eprintln!(
                "{name} MSAA {samples}: {} pixels differ, max {}",
                diffs.len(),
                diffs.iter().max().copied().unwrap_or(0)
            );
            let allowed = (w * h) as usize / 2000;
            assert!(
                diffs.len() <= allowed,
                "{name}, MSAA {samples}: {} pixels differ (at most {allowed})",
                diffs.len()
            );
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked}");
}

/// The largest channel difference between two 8-bit frames.
fn max_step(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    a.pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| p.0.iter().zip(q.0.iter()).map(|(x, y)| x.abs_diff(*y)))
        .max()
        .unwrap_or(0)
}

/// Light culling by reach at its default half step leaves every preset's 8-bit frame within
/// one step of the unculled frame, in both output encodings (the many-lights preset too, where
/// it culls three quarters of the work).
#[test]
fn light_culling_stays_within_a_step_of_the_unculled_frame() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (160, 120);
    for (_, preset) in common::presets_of_their_own() {
        for output in [OutputEncoding::Classic, OutputEncoding::GammaCorrect] {
            let mut scene = preset.scene().expect("parses");
            scene.render.output.encoding = output;
            let culled = gpu_frame(&mut shared, &scene, w, h, 1);
            scene.render.light_cull_steps = 0.0;
            let unculled = gpu_frame(&mut shared, &scene, w, h, 1);
            let step = max_step(&culled, &unculled);
            eprintln!(
                "{} {output:?}: culled frame within {step} step(s)",
                preset.name
            );
            assert!(step <= 1, "{} {output:?}: {step} steps", preset.name);
        }
    }
}

/// Culling never removes a light that adds a step or more anywhere: one container and one
/// point light moved away step by step, so its bound crosses the threshold; wherever the light
/// changes the frame by a step or more, the culled frame equals the unculled one.
#[test]
fn culling_never_removes_a_light_that_contributes_a_step() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (128, 96);
    let mut base = lightlab::scene::Scene::classic();
    base.objects.truncate(1);
    base.directional_light = None;
    base.spot_lights.clear();
    base.point_lights.truncate(1);
    base.render.show_light_cubes = false;
    base.point_lights[0].attenuation = lightlab::scene::Attenuation::new(1.0, 0.7, 1.8);
    let mut dark = base.clone();
    dark.point_lights[0].enabled = false;
    let without = gpu_frame(&mut shared, &dark, w, h, 1);
    let mut kept_at_a_step = 0;
    for k in 0..24 {
        let mut scene = base.clone();
        // Beside the container, 0.5 to 30 units from its face.
        scene.point_lights[0].position = [0.0, 0.0, 0.5 + 1.25 * k as f32];
        let culled = gpu_frame(&mut shared, &scene, w, h, 1);
        scene.render.light_cull_steps = 0.0;
        let unculled = gpu_frame(&mut shared, &scene, w, h, 1);
        let adds = max_step(&unculled, &without);
        let step = max_step(&culled, &unculled);
        if adds >= 1 {
            assert_eq!(
                step, 0,
                "a light adding {adds} steps was culled at distance {k}"
            );
            kept_at_a_step += 1;
        } else {
            assert!(step <= 1);
        }
    }
    assert!(
        kept_at_a_step >= 3,
        "the sweep starts where the light shows"
    );
}

/// Re-shading only the edited light gives the frame a full render gives, within one 8-bit
/// step (at MSAA 4, two steps at no more than 0.05% of the pixels, edges): every preset, a
/// point light and a spotlight edited twice each (the first edit draws the base, the second
/// reuses it).
#[test]
fn reshading_one_light_equals_a_full_frame() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (160, 120);
    let device = shared.gpu.device.clone();
    let queue = shared.gpu.queue.clone();
    let mut reshaded_frames = 0;
    for (_, preset) in common::presets_of_their_own() {
        let scene = preset.scene().expect("parses");

        for samples in [1, 4] {
            let samples = shared.renderer.supported_samples(samples);
            let target = lightlab::render::RenderTarget::new(
                &device,
                w,
                h,
                samples,
                lightlab::render::TargetKind::Display,
            );
            let mut edits: Vec<Scene> = Vec::new();
            for k in 1..=2 {
                let mut s = scene.clone();
                if let Some(p) = s.point_lights.first_mut() {
                    p.colors.diffuse = p.colors.diffuse.map(|c| c * (1.0 + k as f32));
                    p.position[0] += 0.3 * k as f32;
                }
                edits.push(s);
            }
            for k in 1..=2 {
                let mut s = edits[1].clone();
                if let Some(l) = s.spot_lights.first_mut() {
                    l.outer_cutoff_deg += 2.0 * k as f32;
                    l.colors.specular = [0.5 * k as f32; 3];
                }
                edits.push(s);
            }
            shared.renderer.reshade_edits = true;
            shared
                .renderer
                .render(&scene, &target)
                .expect("first frame");
            for (i, edited) in edits.iter().enumerate() {
                shared.renderer.reshade_edits = true;
                shared.renderer.render(edited, &target).expect("reshaded");
                let reshaded = target.read_rgba8(&device, &queue).expect("read");
                shared.renderer.reshade_edits = false;
                shared.renderer.render(edited, &target).expect("full");
                let full = target.read_rgba8(&device, &queue).expect("read");
                let step = max_step(&reshaded, &full);
                let over: usize = reshaded
                    .pixels()
                    .zip(full.pixels())
                    .filter(|(p, q)| p.0.iter().zip(q.0.iter()).any(|(a, b)| a.abs_diff(*b) > 1))
                    .count();
                eprintln!(
                    "{} MSAA {samples} edit {i}: max {step} steps, {over} pixels over 1",
                    preset.name
                );
                // MSAA rounds each sample to 8 bits before the resolve averages them, so a
                // sample one step off (float rounding of a different sum) can put the average
                // on the other side of a rounding: two steps, at a few edge pixels.
                let (most, allowed) = if samples > 1 {
                    (2, (w * h) as usize / 2000)
                } else {
                    (1, 0)
                };
                assert!(
                    step <= most && over <= allowed,
                    "{} MSAA {samples}, edit {i}: {step} steps, {over} pixels over one step",
                    preset.name
                );
            }
            reshaded_frames = shared.renderer.reshade.reshaded_frames;
        }
    }
    // Every preset with a point light or a spotlight took the re-shading path.
    assert!(reshaded_frames >= 20, "{reshaded_frames}");
}

/// A scene-linear frame re-shades onto a half-float base: the frame after the output pass
/// (AgX at +1 EV) is the full frame's within one step, at MSAA 4, on every preset.
#[test]
fn reshading_onto_a_float_base_equals_a_full_float_frame() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (160, 120);
    let device = shared.gpu.device.clone();
    let queue = shared.gpu.queue.clone();
    let before = shared.renderer.reshade.reshaded_frames;
    let samples = shared.renderer.supported_samples(4);
    let target = lightlab::render::RenderTarget::new(
        &device,
        w,
        h,
        samples,
        lightlab::render::TargetKind::Display,
    );
    let mut exact = 0;
    let mut frames = 0;
    for (_, preset) in common::presets_of_their_own() {
        let mut scene = preset.scene().expect("parses");
        scene.render.output.view_transform = lightlab::scene::ViewTransform::Agx;
        scene.render.output.exposure_ev = 1.0;
        shared.renderer.reshade_edits = true;
        shared
            .renderer
            .render(&scene, &target)
            .expect("first frame");
        for k in 1..=3 {
            let mut s = scene.clone();
            if let Some(p) = s.point_lights.first_mut() {
                p.colors.diffuse = p.colors.diffuse.map(|c| c * (1.0 + 2.0 * k as f32));
                p.position[0] += 0.3 * k as f32;
            } else if let Some(l) = s.spot_lights.first_mut() {
                l.colors.diffuse = [3.0 * k as f32; 3];
            }
            shared.renderer.reshade_edits = true;
            shared.renderer.render(&s, &target).expect("reshaded");
            assert!(shared.renderer.linear_frame().is_some(), "the float path");
            let reshaded = target.read_rgba8(&device, &queue).expect("read");
            shared.renderer.reshade_edits = false;
            shared.renderer.render(&s, &target).expect("full");
            let full = target.read_rgba8(&device, &queue).expect("read");
            let step = max_step(&reshaded, &full);
            let differ = reshaded
                .pixels()
                .zip(full.pixels())
                .filter(|(a, b)| a != b)
                .count();
            eprintln!(
                "{} float base, edit {k}: max {step} steps, {differ} of {} pixels differ",
                preset.name,
                w * h
            );
            assert!(step <= 1, "{}: edit {k}: {step} steps", preset.name);
            exact += usize::from(reshaded == full);
            frames += 1;
        }
    }
    let reshaded = shared.renderer.reshade.reshaded_frames - before;
    eprintln!("{reshaded} of {frames} frames re-shaded onto a float base, {exact} byte-identical");
    assert!(reshaded >= 12, "{reshaded}");
}

/// A structural edit with background builds: the frame is drawn at once with the general
/// shader (nothing built in the frame), then, once the worker has built the specialised
/// pipeline, the next frame uses it; both frames agree within one 8-bit step.
#[test]
fn a_pipeline_built_in_the_background_is_used_once_ready() {
    let Some(shared) = gpu() else { return };
    let (w, h) = (160, 120);
    let device = shared.gpu.device.clone();
    let queue = shared.gpu.queue.clone();
    // A renderer of its own: the shared one's cache already holds these keys.
    let mut renderer = shared.gpu.renderer();
    drop(shared);
    renderer.build_in_background(None);
    let target = lightlab::render::RenderTarget::new(
        &device,
        w,
        h,
        1,
        lightlab::render::TargetKind::Display,
    );
    let scene = default_scene();
    let first = renderer.render(&scene, &target).expect("first frame");
    assert_eq!(
        first.key.shader.mode,
        ShaderMode::Specialized,
        "nothing to fall back on yet"
    );
    renderer.prewarm_general(&target);
    let wait = |r: &mut lightlab::render::Renderer| {
        let start = std::time::Instant::now();
        while !r.background_idle() {
            assert!(start.elapsed().as_secs() < 120, "the worker finished");
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
    };
    wait(&mut renderer);

    let mut edited = scene.clone();
    let mut lamp = edited.point_lights[0].clone();
    lamp.position = [0.5, -1.0, -2.0];
    edited.point_lights.push(lamp);
    let fallback = renderer.render(&edited, &target).expect("fallback frame");
    assert_eq!(fallback.key.shader.mode, ShaderMode::General);
    assert_eq!(fallback.pipeline_build_time, std::time::Duration::ZERO);
    let general = target.read_rgba8(&device, &queue).expect("read");
    wait(&mut renderer);
    assert!(
        renderer.take_background_ready(),
        "the worker reports its builds"
    );
    let ready = renderer
        .render(&edited, &target)
        .expect("specialised frame");
    assert_eq!(ready.key.shader.mode, ShaderMode::Specialized);
    assert_eq!(ready.key.shader.point_lights, 5);
    assert_eq!(
        ready.pipeline_build_time,
        std::time::Duration::ZERO,
        "built already"
    );
    let specialised = target.read_rgba8(&device, &queue).expect("read");
    let step = max_step(&general, &specialised);
    assert!(
        step <= 1,
        "general and specialised frames differ by {step} steps"
    );
    assert!(
        renderer.background_built() >= 2,
        "{}",
        renderer.background_built()
    );
}

#[test]
fn the_background_is_the_references_byte_even_on_a_tie() {
    let Some(mut shared) = gpu() else { return };
    // 0.3 × 255 = 76.500003: a tie in f32, which the GPU's own clear rounds down.
    for output in [OutputEncoding::Classic, OutputEncoding::GammaCorrect] {
        for bg in [[0.3, 0.52, 0.75], [0.1, 0.9, 0.002]] {
            let mut scene = default_scene();
            scene.objects.clear();
            scene.point_lights.clear();
            scene.background = bg;
            scene.render.output.encoding = output;
            let reference = reference_frame(&scene, 64, 64, 1).to_rgba8();
            let actual = gpu_frame(&mut shared, &scene, 64, 64, 1);
            assert_eq!(
                actual.get_pixel(5, 5),
                reference.get_pixel(5, 5),
                "{bg:?} in {output:?}"
            );
            assert!(actual.pixels().all(|p| p == actual.get_pixel(0, 0)));
        }
    }
}

/// A warmer whose private device cannot be made (an adapter name nothing has) says so once,
/// counts nothing as waiting, and frames are drawn on the main device as without it.
#[test]
fn a_warmer_without_its_device_says_so_and_frames_draw_without_it() {
    let Some(shared) = gpu() else { return };
    let device = shared.gpu.device.clone();
    let mut renderer = shared.gpu.renderer();
    drop(shared);
    renderer.build_in_background(None);
    renderer.warm_on("no adapter is called this", None);
    let start = std::time::Instant::now();
    let problem = loop {
        if let Some(p) = renderer.resources().take_warmer_problem() {
            break p;
        }
        assert!(start.elapsed().as_secs() < 60, "the failure was never told");
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    assert!(problem.contains("could not be made"), "{problem}");
    assert_eq!(
        renderer.resources().take_warmer_problem(),
        None,
        "told once"
    );
    let target = lightlab::render::RenderTarget::new(
        &device,
        64,
        48,
        4,
        lightlab::render::TargetKind::Display,
    );
    let mut scene = default_scene();
    renderer.render(&scene, &target).expect("the first frame");
    // A structural edit: with a working warmer this frame would wait for it.
    scene.point_lights.truncate(2);
    renderer
        .render(&scene, &target)
        .expect("drawn on the main device, not waiting");
    let start = std::time::Instant::now();
    while !renderer.background_idle() {
        assert!(
            start.elapsed().as_secs() < 60,
            "something waits for the warmer"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// Where the driver compiles at the first draw, a pipeline is drawn with only once the
/// warmer drew it on its private device: until then a frame with the viewport's samples is
/// not drawn at all (`NotReady`: the viewport keeps the frame it has), the general pipeline
/// stands in single-sampled, then the specialised one draws, one step from it at most.
#[test]
fn a_pipeline_the_warmer_made_ready_is_swapped_in_within_a_step() {
    let Some(shared) = gpu() else { return };
    let (w, h) = (160, 120);
    let device = shared.gpu.device.clone();
    let queue = shared.gpu.queue.clone();
    let adapter = shared.gpu.info.name.clone();
    let mut renderer = shared.gpu.renderer();
    drop(shared);
    renderer.build_in_background(None);
    renderer.warm_on(&adapter, None);
    let wait = |r: &mut lightlab::render::Renderer| {
        let start = std::time::Instant::now();
        while !r.background_idle() {
            assert!(start.elapsed().as_secs() < 300, "the warmer finished");
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
    };
    let target = lightlab::render::RenderTarget::new(
        &device,
        w,
        h,
        4,
        lightlab::render::TargetKind::Display,
    );
    // The first frame builds what it needs; the warmer makes the general pipelines ready.
    let scene = default_scene();
    renderer.render(&scene, &target).expect("first frame");
    renderer.prewarm_general(&target);
    wait(&mut renderer);
    let mut edited = scene.clone();
    for k in 0..2 {
        let mut lamp = edited.point_lights[0].clone();
        lamp.position = [0.5 + k as f32, -1.0, -2.0];
        edited.point_lights.push(lamp);
    }
    assert!(
        matches!(
            renderer.render(&edited, &target),
            Err(lightlab::render::RenderError::NotReady)
        ),
        "nothing stands in with four samples"
    );
    let single = lightlab::render::RenderTarget::new(
        &device,
        w,
        h,
        1,
        lightlab::render::TargetKind::Display,
    );
    let during = renderer
        .render(&edited, &single)
        .expect("a frame during the swap");
    assert_eq!(during.key.shader.mode, ShaderMode::General, "not ready yet");
    let general = single.read_rgba8(&device, &queue).expect("read");
    wait(&mut renderer);
    assert!(renderer.take_background_ready(), "the warmer says so");
    let after = renderer
        .render(&edited, &single)
        .expect("the swapped frame");
    assert_eq!(after.key.shader.mode, ShaderMode::Specialized);
    assert_eq!(after.key.shader.point_lights, 6);
    let specialised = single.read_rgba8(&device, &queue).expect("read");
    let full = renderer.render(&edited, &target);
    assert!(full.is_ok(), "{full:?}: {:?}", renderer.missing());
    let step = max_step(&general, &specialised);
    assert!(step <= 1, "the swap changed the picture by {step} steps");

    // A gesture's reduced frame (1 sample), asked for while idle: once ready, a slider's
    // edit of one light re-shades from its first frames instead of drawing whole ones.
    assert!(
        !renderer.ready_to_draw(&edited, 1),
        "nothing drew 1 sample yet"
    );
    wait(&mut renderer);
    assert!(renderer.ready_to_draw(&edited, 1), "the warmer drew it");
    let reduced = lightlab::render::RenderTarget::new(
        &device,
        w / 2,
        h / 2,
        1,
        lightlab::render::TargetKind::Display,
    );
    renderer.reshade_edits = true;
    renderer.render(&edited, &reduced).expect("a reduced frame");
    let before = renderer.reshade.reshaded_frames;
    for k in 0..3 {
        edited.point_lights[0].colors.diffuse = [0.5 + 0.1 * k as f32; 3];
        renderer
            .render(&edited, &reduced)
            .expect("a slider's frame");
    }
    assert_eq!(
        renderer.reshade.reshaded_frames - before,
        3,
        "each re-shaded"
    );
}

#[test]
fn a_map_loaded_for_the_other_output_is_cached_and_reports_nothing_twice() {
    let Some(shared) = gpu() else { return };
    let (device, queue) = (shared.gpu.device.clone(), shared.gpu.queue.clone());
    drop(shared);
    let mut cache = lightlab::render::device::texture::TextureCache::default();
    let missing = Map::File("no-such-map.png".into());
    let builtin = default_scene().materials[0].diffuse_map.clone();
    for map in [&missing, &builtin] {
        let _ = cache.get(&device, &queue, map, None, false);
        assert!(!cache.has(map, None, true), "only the encoding in use");
        cache.load_quietly(&device, &queue, map, None, true);
        assert!(cache.has(map, None, true), "the other encoding is ready");
    }
    let problems = cache.take_problems();
    assert_eq!(problems.len(), 1, "the missing file once: {problems:?}");
}

/// The classic scene with a torus from a GLB file standing where its camera looks, given the
/// brick normal map (MikkTSpace's tangents on the GPU, the same frames interpolated in the
/// reference), and a second, turned one from an OBJ, the containers' material; both flat
/// colours but for the normal map (the textures' filtering has tests of its own).
fn model_scene(normal_map: bool) -> Scene {
    use lightlab::models::{ModelFile, samples, standing_object};
    let dir = out_dir("models");
    let glb = dir.join("torus.glb");
    let obj = dir.join("torus.obj");
    std::fs::write(&glb, samples::torus_glb(48, 24)).expect("write the model");
    std::fs::write(&obj, samples::torus_obj(32, 16)).expect("write the model");
    let mut scene = default_scene();
    let mut torus = standing_object(ModelFile::new(&glb), &scene, &scene.camera);
    let mut bricks = scene.materials[0].clone();
    "bricks".clone_into(&mut bricks.name);
    bricks.normal_map = Map::Builtin(lightlab::scene::BuiltinTexture::BrickNormal);
    scene.materials.push(bricks);
    for m in &mut scene.materials {
        m.diffuse_map = Map::Flat([0.7, 0.45, 0.2]);
        m.specular_map = Map::Flat([0.6; 3]);
    }
    if normal_map {
        "bricks".clone_into(&mut torus.material);
    }
    let mut turned = torus.clone();
    turned.shape = lightlab::scene::Shape::Model {
        file: ModelFile::new(&obj),
    };
    turned.material = String::new();
    turned.position[0] += 0.9;
    turned.position[1] -= 0.5;
    turned.rotation_axis = [0.3, 1.0, 0.2];
    turned.rotation_deg = 70.0;
    scene.objects.push(torus);
    scene.objects.push(turned);
    scene
}

#[test]
fn models_match_the_reference() {
    let Some(mut shared) = gpu() else { return };
    // Plain, at the classic bounds; normal-mapped, the brick texels minified over a torus
    // that repeats them four times around: the GPU's level of detail per 2×2 quad against
    // the reference's per ray, as for the normal-mapped sphere of the stability table.
    for (normal_map, name, mean, p99) in [
        (false, "models", 0.5, 2.0),
        (true, "models-normal-map", 1.0, 6.0),
    ] {
        let scene = model_scene(normal_map);
        match matches_reference(&mut shared, name, &scene, (384, 288), mean, p99) {
            Ok(s) => eprintln!("{s}"),
            Err(e) => panic!("{e}"),
        }
    }
}
