//! The command line as a user runs it: `check`, `reference`, `render`, `bench`.

use std::path::PathBuf;
use std::process::Command;

/// The binary run with `args`. On lavapipe its shaders compile without LLVM's optimisation
/// passes (`GALLIVM_PERF=nopt`: half the compile time, the same IEEE arithmetic, slower
/// frames): these tests check what the commands write, not how fast they draw.
fn lightlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args(args)
        .env("GALLIVM_PERF", "nopt")
        .output()
        .expect("the binary runs")
}

fn out(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).expect("dir");
    dir.join(name)
}

pub(crate) fn has_gpu() -> bool {
    // The GPU tests' own rule: skip with a reason, except under CI=true.
    match crate::common::adapter() {
        Ok(()) => true,
        Err(e) => {
            crate::common::skip_gpu_test(&e);
            false
        }
    }
}

#[test]
fn check_passes_the_shipped_presets() {
    let presets: Vec<String> = [
        "learnopengl",
        "desert",
        "factory",
        "horror",
        "biochemical_lab",
    ]
    .iter()
    .map(|p| format!("{}/presets/{p}.ron", env!("CARGO_MANIFEST_DIR")))
    .collect();
    let args: Vec<&str> = std::iter::once("check")
        .chain(presets.iter().map(String::as_str))
        .collect();
    let o = lightlab(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 5);
}

#[test]
fn check_reports_every_problem_and_never_panics() {
    let bad = out("bad.ron");
    std::fs::write(
        &bad,
        "(camera: (near: -1.0, fov_deg: 200.0), material: (shininess: NaN))",
    )
    .expect("write");
    let garbage = out("garbage.ron");
    let bytes: Vec<u8> = (0..4096_u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(&garbage, bytes).expect("write");
    let missing = out("does-not-exist.ron");
    let o = lightlab(&[
        "check",
        bad.to_str().expect("utf8"),
        garbage.to_str().expect("utf8"),
        missing.to_str().expect("utf8"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(lines.len() >= 5, "{stdout}");
    for line in &lines {
        assert!(
            line.starts_with(bad.to_str().expect("utf8"))
                || line.starts_with(garbage.to_str().expect("utf8"))
                || line.starts_with(missing.to_str().expect("utf8")),
            "{line}"
        );
    }
    assert!(stdout.contains("camera.near: must be > 0, got -1"));
    assert!(stdout.contains("camera.fov_deg"));
    assert!(stdout.contains("materials[0].shininess: must be a finite number, got NaN"));
    assert!(stdout.contains("cannot read the preset"));
    assert!(
        String::from_utf8_lossy(&o.stderr).is_empty(),
        "no panic message"
    );
}

#[test]
fn reference_writes_a_png() {
    let png = out("reference.png");
    let o = lightlab(&[
        "reference",
        "learnopengl",
        "-o",
        png.to_str().expect("utf8"),
        "--size",
        "64x48",
        "--samples",
        "2",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&png).expect("a PNG");
    assert_eq!((img.width(), img.height()), (64, 48));
}

#[test]
fn render_writes_a_4k_png() {
    if !has_gpu() {
        return;
    }
    let png = out("shot-4k.png");
    let o = lightlab(&[
        "render",
        "learnopengl",
        "-o",
        png.to_str().expect("utf8"),
        "--size",
        "3840x2160",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&png).expect("a PNG").into_rgba8();
    assert_eq!(img.dimensions(), (3840, 2160));
    // The middle of the frame is container 0, lit; a corner is the clear colour.
    let centre = img.get_pixel(1920, 1080);
    assert!(centre[0] > 100, "{centre:?}");
    assert_eq!(img.get_pixel(5, 5).0, [26, 26, 26, 255]);
}

#[test]
fn render_without_a_matching_adapter_says_so() {
    let png = out("never.png");
    let o = lightlab(&[
        "render",
        "learnopengl",
        "-o",
        png.to_str().expect("utf8"),
        "--adapter",
        "no-such-gpu-anywhere",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("no GPU adapter"), "{stderr}");
    assert!(!png.exists());
}

#[test]
fn bench_prints_a_table() {
    if !has_gpu() {
        return;
    }
    // The configurations the table's kinds of row need (every configuration, crowds and
    // 128 lights included, took twice as long and proves no more about the table).
    let o = lightlab(&[
        "bench",
        "learnopengl",
        "--size",
        "64x48",
        "--frames",
        "1",
        "--config",
        "shader:",
        "--config",
        "64 point lights",
        "--config",
        "MSAA 4",
        "--config",
        "scene into",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "adapter:",
        "shader: specialised",
        "shader: general",
        "64 point lights",
        "MSAA 4",
        "scene into Rgba16Float",
        "scene into Rgba32Float",
        "median ms",
    ] {
        assert!(stdout.contains(needle), "{needle} missing in\n{stdout}");
    }
}

#[test]
fn bad_arguments_are_refused_with_what_would_be_right() {
    let png = out("refused.png");
    let png = png.to_str().expect("utf8");
    // An MSAA count no frame can have: refused, naming the counts.
    let o = lightlab(&["render", "learnopengl", "-o", png, "--msaa", "3"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("1, 2, 4 or 8"), "{err}");
    // Neither a file nor a built-in name: said once, with the built-in names.
    let o = lightlab(&["render", "nosuchpreset", "-o", png]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("nosuchpreset"), "{err}");
    assert!(err.contains("learnopengl, desert"), "{err}");
    assert!(err.contains("many_lights, floor, material_ball"), "{err}");
    assert_eq!(err.matches("os error").count(), 0, "{err}");
    // A real file that cannot be read names its cause once.
    let dir = out("a-folder.ron");
    std::fs::create_dir_all(&dir).expect("dir");
    let o = lightlab(&["render", dir.to_str().expect("utf8"), "-o", png]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.matches("os error").count() <= 1, "{err}");
    // Zero frames cannot be timed.
    let o = lightlab(&["bench", "--frames", "0"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(!String::from_utf8_lossy(&o.stdout).contains("NaN"));
    assert!(err.contains("--frames"), "{err}");
    // The window figures without a display: said before any timing starts.
    let o = Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args(["bench", "--window", "800x600"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("needs a display"), "{err}");
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn diff_exits_by_the_rmse_limit_and_writes_the_difference_picture() {
    if !has_gpu() {
        return;
    }
    let same = lightlab(&[
        "diff",
        "learnopengl",
        "learnopengl",
        "--size",
        "128x96",
        "--max-rmse",
        "0",
    ]);
    let text = String::from_utf8_lossy(&same.stdout);
    assert!(same.status.success(), "{text}");
    assert!(
        text.contains("difference: RMSE 0.000 · p99 0 · max 0 steps"),
        "{text}"
    );
    assert!(text.contains("parameters that differ: none"), "{text}");
    let picture = out("desert-horror.png");
    let _ = std::fs::remove_file(&picture);
    let apart = lightlab(&[
        "diff",
        "desert",
        "horror",
        "--size",
        "128x96",
        "--max-rmse",
        "1",
        "-o",
        picture.to_str().expect("utf8"),
    ]);
    let text = String::from_utf8_lossy(&apart.stdout);
    assert_eq!(apart.status.code(), Some(1), "{text}");
    assert!(text.contains("exceeds --max-rmse 1"), "{text}");
    assert!(
        text.contains("Point light 2 · attenuation.linear 0.09 → 0.22"),
        "{text}"
    );
    let img = image::open(&picture).expect("the picture").to_rgba8();
    assert_eq!(img.dimensions(), (128, 96));
    let missing = lightlab(&["diff", "learnopengl", "no-such-preset"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("no-such-preset"));
}

#[test]
fn diff_against_the_reference_measures_lightlabs_error() {
    if !has_gpu() {
        return;
    }
    let o = lightlab(&[
        "diff",
        "learnopengl",
        "--reference",
        "--size",
        "256x192",
        "--samples",
        "2",
        "--max-rmse",
        "4.5",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        text.contains("reference of learnopengl: 2×2 rays per pixel in f64"),
        "{text}"
    );
    let rmse: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("difference: RMSE "))
        .and_then(|r| r.split_whitespace().next())
        .and_then(|r| r.parse().ok())
        .expect("an RMSE");
    // Against the 2×2 reference the shipped scene measures 3.1 (its maps filtered
    // differently); without its specular term the GPU frame moves 8.0 from it, so at least
    // 8.0 − 3.1 = 4.9 from the reference: 4.5 holds the right frame and fails that one.
    assert!(rmse > 0.0 && rmse < 4.5, "{rmse}");
    assert!(text.contains("without edge pixels ("), "{text}");
}

/// `diff --linear` compares the light before the view transform: the same preset under two
/// transforms has the same light (median 0), and against the reference the GPU's half-float
/// light is within a few tenths of a percent where lit; the transform flags apply to both.
#[test]
fn diff_in_linear_compares_the_light_before_the_transform() {
    if !has_gpu() {
        return;
    }
    let median = |args: &[&str]| -> f64 {
        let o = lightlab(args);
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(
            o.status.success(),
            "{text}{}",
            String::from_utf8_lossy(&o.stderr)
        );
        text.lines()
            .find_map(|l| l.split("median ").nth(1))
            .and_then(|r| r.split(',').next())
            .and_then(|r| r.parse().ok())
            .unwrap_or_else(|| panic!("a median in {text}"))
    };
    let same = median(&[
        "diff",
        "learnopengl",
        "learnopengl",
        "--linear",
        "--size",
        "96x72",
        "--view-transform",
        "agx",
    ]);
    assert_eq!(same, 0.0);
    let against = median(&[
        "diff",
        "learnopengl",
        "--reference",
        "--linear",
        "--size",
        "96x72",
        "--samples",
        "1",
        "--exposure",
        "2",
    ]);
    assert!(against > 0.0 && against < 0.02, "{against}");
}

#[test]
fn diff_refuses_bad_arguments_before_rendering() {
    for (args, says) in [
        (
            &["diff", "desert", "horror", "--max-rmse", "nan"][..],
            "is not an RMSE",
        ),
        (
            &["diff", "desert", "horror", "--max-rmse", "-1"][..],
            "is not an RMSE",
        ),
        (
            &["diff", "desert", "horror", "-o", "d.jpg"][..],
            "name it *.png",
        ),
        (&["diff", "desert"][..], "or --reference"),
        (
            &["diff", "desert", "horror", "--reference"][..],
            "cannot be used with",
        ),
    ] {
        let o = lightlab(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}: nothing rendered");
    }
}

#[test]
fn diff_reads_both_presets_before_it_renders_either() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("diff-invalid-b");
    std::fs::create_dir_all(&dir).expect("dir");
    let neg = dir.join("neg.ron");
    std::fs::write(&neg, "(camera: (near: -1.0))").expect("write");
    let neg = neg.display().to_string();
    for args in [["diff", "learnopengl", &neg], ["diff", &neg, "learnopengl"]] {
        let o = lightlab(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("neg.ron: camera.near: must be > 0"), "{err}");
        assert!(
            o.stdout.is_empty(),
            "{args:?}: nothing rendered: {}",
            String::from_utf8_lossy(&o.stdout)
        );
    }
}

/// With Vulkan hidden, wgpu offers its GL backend (on a Mesa machine, llvmpipe through EGL),
/// which cannot view an Rgba8Unorm texture as sRGB: every frame would be blank. `render`
/// refuses it, says what it lacks, and writes nothing.
#[test]
fn without_vulkan_render_refuses_an_adapter_that_would_draw_blank_frames() {
    let png = out("no-vulkan.png");
    let _ = std::fs::remove_file(&png);
    let o = Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args(["render", "learnopengl", "--size", "64x48", "-o"])
        .arg(&png)
        .env("VK_ICD_FILENAMES", "/nonexistent-vulkan-driver.json")
        .env("VK_DRIVER_FILES", "/nonexistent-vulkan-driver.json")
        .output()
        .expect("the binary runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "rendered without Vulkan: {err}");
    assert!(!png.exists(), "a picture was written: {err}");
    // GL's adapter refused for what it lacks, or (no GL either) no adapter at all.
    assert!(
        err.contains("VIEW_FORMATS") || err.contains("no GPU adapter"),
        "{err}"
    );
    eprintln!("{err}");
}

/// A 16-bit PNG is the GPU's own output pass, drawn into a float target and rounded to 16
/// bits (not the light read back and tone-mapped on the CPU): within a step of the 8-bit PNG
/// (through a view transform both come from the same pass: everywhere; at Clamp and 0 EV
/// the 8-bit picture is shaded straight into the display target, whose MSAA resolve averages
/// clamped samples: all but the edges of highlights), and as close to the f64 reference's
/// 16-bit picture as the 8-bit one is. In gamma-correct output, where the pass encodes sRGB
/// itself (a float target has no sRGB view).
#[test]
fn a_16_bit_png_is_the_gpus_output_pass_at_16_bits() {
    if !has_gpu() {
        return;
    }
    let classic = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/learnopengl.ron"),
    )
    .expect("the preset");
    assert!(classic.contains("encoding: Classic"));
    let preset = out("gamma-correct.ron");
    std::fs::write(
        &preset,
        classic.replace("encoding: Classic", "encoding: GammaCorrect"),
    )
    .expect("write");
    let preset = preset.to_str().expect("utf8").to_owned();
    let steps = |a: u16| f64::from(a) / 257.0;
    for (name, look) in [
        ("gamma", &[][..]),
        ("agx", &["--view-transform", "agx", "--exposure", "1"][..]),
    ] {
        let file = |what: &str| out(&format!("{name}-{what}.png"));
        let run = |command: &str, depth: &str, what: &str| {
            let path = file(what);
            let mut args = vec![
                command,
                preset.as_str(),
                "--size",
                "96x72",
                "--depth",
                depth,
            ];
            args.extend_from_slice(look);
            args.extend_from_slice(&["-o", path.to_str().expect("utf8")]);
            let o = lightlab(&args);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            image::open(&path).expect("a PNG")
        };
        let gpu16 = run("render", "16", "gpu16").into_rgba16();
        let gpu8 = run("render", "8", "gpu8").into_rgba8();
        let reference = run("reference", "16", "reference16").into_rgba16();
        let mut widest = 0.0_f64;
        let mut apart = 0;
        let (mut sq16, mut sq8) = (0.0, 0.0);
        for ((a, b), r) in gpu16.pixels().zip(gpu8.pixels()).zip(reference.pixels()) {
            for c in 0..3 {
                let d = (steps(a[c]) - f64::from(b[c])).abs();
                widest = widest.max(d);
                apart += u32::from(d > 1.0);
                sq16 += (steps(a[c]) - steps(r[c])).powi(2);
                sq8 += (f64::from(b[c]) - steps(r[c])).powi(2);
            }
        }
        let n = f64::from(gpu16.width() * gpu16.height() * 3);
        let (rmse16, rmse8) = ((sq16 / n).sqrt(), (sq8 / n).sqrt());
        let share = f64::from(apart) / n;
        eprintln!(
            "{name}: 16-bit within {widest:.3} steps of the 8-bit PNG ({:.2}% over 1); RMSE \
             against the reference {rmse16:.3} (8-bit: {rmse8:.3})",
            share * 100.0
        );
        if look.is_empty() {
            assert!(
                share < 0.01,
                "{name}: {share} of the values over a step apart"
            );
        } else {
            assert!(widest <= 1.0, "{name}: {widest} steps from the 8-bit PNG");
        }
        assert!(rmse16 <= rmse8 + 0.05, "{name}: {rmse16} against {rmse8}");
    }
}

#[test]
fn import_writes_a_preset_with_the_model_standing_in_it_and_says_what_is_wrong_with_a_bad_one() {
    let dir = out("import");
    std::fs::create_dir_all(&dir).expect("dir");
    let model = dir.join("models").join("ring.obj");
    std::fs::create_dir_all(model.parent().expect("a folder")).expect("dir");
    std::fs::write(&model, lightlab::models::samples::torus_obj(24, 12)).expect("the model");
    let preset = dir.join("presets").join("ring.ron");
    std::fs::create_dir_all(preset.parent().expect("a folder")).expect("dir");
    // The floor scene, its camera looking down at the floor in front of the containers.
    let mut floor = lightlab::scene::preset::builtin("floor")
        .expect("floor")
        .scene()
        .expect("parses");
    floor.camera.pitch_deg = -45.0;
    let into = dir.join("floor_from_above.ron");
    lightlab::scene::preset::save(&floor, &into).expect("saved");
    let o = lightlab(&[
        "import",
        model.to_str().expect("utf8"),
        "-o",
        preset.to_str().expect("utf8"),
        "--into",
        into.to_str().expect("utf8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("576 triangles"), "{said}");
    // The path is written relative to the preset, and the preset reads back with the model
    // standing on the floor (the floor scene's camera looks down at it).
    let text = std::fs::read_to_string(&preset).expect("the preset");
    assert!(text.contains("file: \"../models/ring.obj\""), "{text}");
    let scene = lightlab::scene::preset::load(&preset).expect("it loads");
    assert_eq!(scene.objects.len(), floor.objects.len() + 1);
    let ring = scene.objects.last().expect("the ring");
    let bottom = lightlab::shapes::lowest_y(&ring.shape, &ring.world_from_model_f64());
    let floor_top = floor
        .objects
        .iter()
        .filter(|o| lightlab::shapes::open(&o.shape))
        .map(|o| f64::from(o.position[1]))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (bottom - floor_top).abs() < 1e-3,
        "{bottom} against {floor_top}"
    );

    // A broken file: refused, the file and what was wrong named, nothing written.
    let broken = dir.join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n").expect("write");
    let none = dir.join("none.ron");
    let o = lightlab(&[
        "import",
        broken.to_str().expect("utf8"),
        "-o",
        none.to_str().expect("utf8"),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("broken.obj") && err.contains("out of bounds"),
        "{err}"
    );
    assert!(!none.exists());
}

/// A GLB holding its texture, as most do: the texture is the model's material, named by the
/// file and the image's index, and `check` and `render` read it from inside the file.
#[test]
fn import_gives_a_glb_the_texture_it_holds() {
    let dir = out("import-glb");
    std::fs::create_dir_all(dir.join("models")).expect("dir");
    std::fs::create_dir_all(dir.join("presets")).expect("dir");
    let mut png = Vec::new();
    image::RgbaImage::from_pixel(8, 8, image::Rgba([230, 30, 20, 255]))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .expect("a png");
    let glb = dir.join("models").join("painted.glb");
    std::fs::write(
        &glb,
        lightlab::models::samples::torus_glb_with_image(24, 12, &png, "image/png"),
    )
    .expect("the model");
    let painted = dir.join("presets").join("painted.ron");
    let o = lightlab(&[
        "import",
        glb.to_str().expect("utf8"),
        "-o",
        painted.to_str().expect("utf8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&painted).expect("the preset");
    assert!(text.contains("painted.glb#image0\"),"), "{text}");
    let o = lightlab(&["check", painted.to_str().expect("utf8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    if !has_gpu() {
        return;
    }
    let shot = dir.join("painted.png");
    let o = lightlab(&[
        "render",
        painted.to_str().expect("utf8"),
        "-o",
        shot.to_str().expect("utf8"),
        "--size",
        "160x120",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The red torus stands in view (the containers' wood is never this red).
    let img = image::open(&shot).expect("a PNG").into_rgb8();
    let red = img
        .pixels()
        .filter(|p| p[0] > 40 && u32::from(p[0]) > 3 * u32::from(p[1]))
        .count();
    assert!(red > 160 * 120 / 50, "{red} red pixels");
}
