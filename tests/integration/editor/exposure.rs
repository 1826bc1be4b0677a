//! Light beyond 1.0 in the editor: the Rendering section's exposure and view transform as a
//! user sets them, the frame they give, undo, the false-colour legend, and a screenshot
//! saved as OpenEXR.

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;

use super::{editor, editor_refining, export_as, latest, screenshot_dialog, slide};
use crate::common::reference_frame;
use lightlab::reference::compare::{Region, compare_rgba8};
use lightlab::scene::{ViewTransform, preset::default_scene};

fn transform(harness: &mut egui_kittest::Harness<'_, lightlab::app::LightlabApp>, label: &str) {
    harness
        .get_by_role_and_label(Role::ComboBox, "View transform")
        .click();
    harness.run();
    harness.get_by_label(label).click();
    harness.run();
}

#[test]
fn exposure_and_transform_change_the_frame_as_the_reference_says_and_undo() {
    let Some(mut harness) = editor() else { return };
    let before = harness.state().scene().clone();
    slide(&mut harness, "Exposure", 1.5);
    transform(&mut harness, "AgX");
    let out = harness.state().scene().render.output;
    assert_eq!(
        (out.exposure_ev, out.view_transform),
        (1.5, ViewTransform::Agx)
    );
    assert!(harness.state().is_dirty());

    // The viewport shows the frame the reference computes for it.
    harness.run();
    let frame = harness.state().viewport().expect("viewport");
    let image = frame.read_pixels().expect("pixels");
    let mut scene = harness.state().render_scene();
    scene.render.msaa = 1;
    let reference = reference_frame(&scene, image.width(), image.height(), 1);
    let s = compare_rgba8(&image, &reference, Region::Interior);
    eprintln!(
        "viewport at AgX +1.5 EV against the reference: rmse {:.3}, p99 {:.2}",
        s.rmse, s.p99
    );
    assert!(s.rmse < 1.0 && s.p99 <= 3.0, "{s:?}");
    assert!(
        frame.renderer.linear_frame().is_some(),
        "the viewport drew through the float frame"
    );

    // Two edits, two undo steps, back to the classic picture.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().scene().render.output.view_transform,
        ViewTransform::Clamp
    );
    assert_eq!(harness.state().scene().render.output.exposure_ev, 1.5);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().render, before.render);
    harness.run();
    let frame = harness.state().viewport().expect("viewport");
    assert!(
        frame.renderer.linear_frame().is_none(),
        "Clamp at 0 EV draws as before, without the float frame"
    );
}

#[test]
fn false_colour_shows_its_legend_and_reinhard_its_white_point() {
    let Some(mut harness) = editor() else { return };
    assert!(harness.query_by_label("White point").is_none());
    transform(&mut harness, "Reinhard (extended)");
    slide(&mut harness, "White point", 8.0);
    assert_eq!(harness.state().scene().render.output.white, 8.0);
    transform(&mut harness, "False colour");
    assert!(harness.query_by_label("White point").is_none());
    assert!(lightlab::app::viewport::legend::shown(
        harness.state().scene()
    ));
    // The legend's grey band is middle grey: 0.18 after the exposure shows as grey.
    assert_eq!(
        lightlab::app::viewport::legend::band_colour_at(
            (0.0 - lightlab::app::viewport::legend::STOPS.0)
                / (lightlab::app::viewport::legend::STOPS.1
                    - lightlab::app::viewport::legend::STOPS.0)
        ),
        egui::Color32::from_gray(128)
    );
}

/// The picker's "PNG, 16-bit (as shown)": the picture the 8-bit screenshot holds, from the
/// same output pass, at 16 bits (within a step of it; the exposure pushed so that the
/// picture goes through the float frame in both).
#[test]
fn a_16_bit_screenshot_is_the_8_bit_picture_at_16_bits() {
    let Some(mut harness) = editor() else { return };
    let dir = super::scratch("screenshot-16");
    slide(&mut harness, "Exposure", 1.0);
    let mut shot = |format: &str, name: &str| {
        let path = dir.join(name);
        screenshot_dialog(&mut harness, (64.0, 48.0));
        harness
            .get_by_role_and_label(Role::ComboBox, "File")
            .click();
        harness.run();
        harness.get_by_label(format).click();
        harness.run();
        export_as(&mut harness, &path);
        image::open(&path).unwrap_or_else(|e| panic!("no PNG ({e}): {}", latest(&harness)))
    };
    let deep = shot("PNG, 16-bit (as shown)", "shot16.png");
    let shallow = shot("PNG, 8-bit (as shown)", "shot8.png");
    assert!(
        matches!(deep, image::DynamicImage::ImageRgba16(_)),
        "{:?}",
        deep.color()
    );
    let (deep, shallow) = (deep.into_rgba16(), shallow.into_rgba8());
    let widest = deep
        .pixels()
        .zip(shallow.pixels())
        .flat_map(|(a, b)| (0..3).map(move |c| (f64::from(a[c]) / 257.0 - f64::from(b[c])).abs()))
        .fold(0.0, f64::max);
    assert!(widest <= 1.0, "{widest} steps from the 8-bit screenshot");
    // Not the 8-bit picture widened: values between its steps.
    assert!(deep.pixels().any(|p| p[0] % 257 != 0));
}

#[test]
fn a_screenshot_named_exr_holds_the_scene_linear_frame() {
    let Some(mut harness) = editor() else { return };
    let dir = super::scratch("screenshot-exr");
    let path = dir.join("shot.exr");
    slide(&mut harness, "Exposure", 2.0);
    screenshot_dialog(&mut harness, (64.0, 48.0));
    harness
        .get_by_role_and_label(Role::ComboBox, "File")
        .click();
    harness.run();
    harness
        .get_by_label("OpenEXR, float (scene-linear)")
        .click();
    harness.run();
    export_as(&mut harness, &path);
    let bytes =
        std::fs::read(&path).unwrap_or_else(|e| panic!("no EXR ({e}): {}", latest(&harness)));
    assert_eq!(
        &bytes[..4],
        &[0x76, 0x2f, 0x31, 0x01],
        "OpenEXR's magic number"
    );
    // 64×48 RGB floats: the pixels alone take 36 KiB; the file holds them uncompressed.
    assert!(bytes.len() > 64 * 48 * 12, "{} bytes", bytes.len());
    // The light before the exposure: the frame of the scene at 0 EV, not 2. The file is
    // its header, 48 offsets, then 48 lines of (y, size, 64 B, 64 G, 64 R floats).
    let line = 8 + 64 * 3 * 4;
    let first = bytes.len() - 48 * line;
    let mut brightest_file: f32 = 0.0;
    for y in 0..48 {
        let data = &bytes[first + y * line + 8..first + (y + 1) * line];
        for v in data.chunks_exact(4) {
            brightest_file = brightest_file.max(f32::from_le_bytes([v[0], v[1], v[2], v[3]]));
        }
    }
    let reference = reference_frame(&default_scene(), 64, 48, 1);
    let brightest = reference
        .radiance
        .iter()
        .map(|c| c.max_element())
        .fold(0.0, f64::max);
    let ratio = f64::from(brightest_file) / brightest;
    eprintln!("brightest: file {brightest_file}, reference {brightest:.3}");
    assert!(brightest > 1.0, "the classic scene has light beyond 1");
    assert!(
        (0.7..1.3).contains(&ratio),
        "ratio {ratio}: the exposure left out"
    );
    // A bad name says so and writes nothing.
    let wrong = dir.join("shot.tiff");
    export_as(&mut harness, &wrong);
    assert!(!wrong.exists());
    assert!(
        latest(&harness).contains("shot.tiff"),
        "{}",
        latest(&harness)
    );
}

#[test]
fn the_light_range_measures_meters_and_stripes_what_clips() {
    let Some(mut harness) = editor() else { return };
    assert!(
        harness
            .state()
            .viewport()
            .expect("viewport")
            .light
            .stats
            .is_none()
    );
    harness
        .get_by_role_and_label(Role::CheckBox, "Light range")
        .click();
    harness.run();
    let stats = harness
        .state()
        .viewport()
        .expect("viewport")
        .light
        .stats
        .clone()
        .expect("the frame was measured");
    eprintln!(
        "classic view: {:.2} % clipped, log-average {:.4}, Meter {:+.1} EV",
        stats.clipped * 100.0,
        stats.log_average,
        stats.meter_ev()
    );
    assert!(stats.clipped > 0.0, "the flashlight's centre burns out");
    assert_eq!(
        stats.bins.iter().map(|&n| n as usize).sum::<usize>(),
        stats.pixels
    );
    // Meter: one edit, to the exposure the figures give, and one undo back.
    harness.get_by_label("Meter").click();
    harness.run();
    assert_eq!(
        harness.state().scene().render.output.exposure_ev,
        stats.meter_ev()
    );
    // The clipping overlay stripes exactly the pixels a channel of which exceeds 1: where
    // the float frame says so, the picture is magenta or black, elsewhere never magenta.
    harness
        .get_by_role_and_label(Role::CheckBox, "Clipping overlay")
        .click();
    harness.run();
    let frame = harness.state().viewport().expect("viewport");
    let image = frame.read_pixels().expect("pixels");
    let linear = frame
        .renderer
        .linear_frame()
        .expect("the float frame")
        .read_f16(frame.renderer.device(), frame.renderer.queue())
        .expect("reads");
    let scale = harness.state().scene().render.output.exposure_scale() as f32;
    let (mut striped, mut clipped) = (0, 0);
    for (i, p) in linear.iter().enumerate() {
        let q = image.get_pixel(i as u32 % image.width(), i as u32 / image.width());
        let stripe = q.0 == [255, 0, 255, 255] || q.0 == [0, 0, 0, 255];
        if p[0].max(p[1]).max(p[2]) * scale > 1.0 {
            clipped += 1;
            striped += usize::from(stripe);
        } else {
            assert_ne!(q.0, [255, 0, 255, 255], "pixel {i} is not clipped");
        }
    }
    assert!(clipped > 0 && striped == clipped, "{striped} of {clipped}");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().render.output.exposure_ev, 0.0);
}

/// The idle view refines itself: frame after frame while nothing changes, the overlay
/// counting, the mean replacing the live frame from its 4th sample and closer to the
/// reference's supersampling than the live MSAA frame; then the editor is idle (no frames,
/// no repaints); an edit starts again from the live frame.
#[test]
fn an_idle_view_refines_toward_the_reference_then_rests() {
    let Some(mut harness) = editor_refining(16) else {
        return;
    };
    let v = harness.state().viewport().expect("viewport");
    assert_eq!(v.refined, 16, "refined while idle");
    let refined = v.read_pixels().expect("pixels");
    assert!(
        lightlab::app::viewport::overlay::info(v, 4).contains("refined 16/16"),
        "{}",
        lightlab::app::viewport::overlay::info(v, 4)
    );
    // At rest: more steps draw nothing.
    let frames = v.frames_rendered;
    for _ in 0..5 {
        harness.step();
    }
    let v = harness.state().viewport().expect("viewport");
    assert_eq!((v.frames_rendered, v.refined), (frames, 16));
    // Closer to the reference than the live frame, which an edit brings back.
    let scene = harness.state().render_scene();
    let reference = reference_frame(&scene, refined.width(), refined.height(), 4);
    let refined_error = compare_rgba8(&refined, &reference, Region::All);
    slide(&mut harness, "Exposure", 0.5);
    slide(&mut harness, "Exposure", 0.0);
    let v = harness.state().viewport().expect("viewport");
    assert_eq!(v.refined, 16, "refined again after the edit");
    let live = crate::common::gpu().map(|mut shared| {
        let image =
            crate::common::gpu_frame(&mut shared, &scene, refined.width(), refined.height(), 4);
        compare_rgba8(&image, &reference, Region::All)
    });
    eprintln!(
        "refined 16: rmse {:.3} against the 4×4 reference; the live MSAA 4 frame {:.3}",
        refined_error.rmse,
        live.map_or(f64::NAN, |l| l.rmse)
    );
    // 16 of the 8×8 grid's samples (a 4×4 grid a sixteenth of a pixel off the reference's,
    // filtering an eighth of the pixel): most of the way, not all.
    if let Some(live) = live {
        assert!(
            refined_error.rmse < 0.75 * live.rmse,
            "{refined_error:?} against {live:?}"
        );
    }
}
