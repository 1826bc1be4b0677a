//! The editor driven through egui_kittest by accessibility labels, on a real wgpu adapter.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lightlab::app::{AppOptions, LightlabApp};
use lightlab::attenuation::{DEFAULT_THRESHOLD, coefficients_reaching, rated_range};
use lightlab::scene::MapSlot;

mod docking;
mod edits;
mod exposure;
mod lights_in_view;
mod look_dev;
mod materials;
mod new_user;
mod objects;
mod quit;
mod viewport;
mod viewport_tools;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("editor")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    dir
}

/// The editor in a harness, or None (with a printed reason) without an adapter.
fn editor() -> Option<Harness<'static, LightlabApp>> {
    editor_with(None)
}

/// The editor keeping its session and recovery files in `data_dir`, at half a pixel per
/// point: its viewport draws a quarter of the pixels a window of that size has at one (the
/// editor tests' time was mostly llvmpipe drawing their viewports: 534 frames, most of them
/// 748×838 at 4 samples). Points are the UI's and the tests' unit, as they are on a high-DPI screen at
/// two pixels per point; a test that reads the UI's drawn pixels or moves the pointer by a
/// few points takes [`editor_sharp`].
fn editor_with(data_dir: Option<std::path::PathBuf>) -> Option<Harness<'static, LightlabApp>> {
    editor_built(data_dir, 0, egui::vec2(1440.0, 900.0), 0.5)
}

/// The editor at one pixel per point: the legends' and outlines' pixels are those a user sees
/// on a common screen, and a pointer moved by one point moves by one pixel.
fn editor_sharp() -> Option<Harness<'static, LightlabApp>> {
    editor_built(None, 0, egui::vec2(1440.0, 900.0), 1.0)
}

/// The editor refining its idle view with `samples` jittered frames, in a smaller window
/// at half a pixel per point (the tests compare its frames with the f64 reference's, whose
/// cost is the frame's size).
fn editor_refining(samples: u32) -> Option<Harness<'static, LightlabApp>> {
    editor_built(None, samples, egui::vec2(1100.0, 640.0), 0.5)
}

/// Whether an adapter renders here (without one, the test says it skips; under CI it fails).
fn gpu_here() -> bool {
    crate::common::adapter()
        .map_err(|e| crate::common::skip_gpu_test(&e))
        .is_ok()
}

/// Steps the editor until `done` holds, failing with `what` after `limit`.
fn step_until(
    harness: &mut Harness<'_, LightlabApp>,
    limit: std::time::Duration,
    what: &str,
    done: impl Fn(&mut Harness<'_, LightlabApp>) -> bool,
) {
    let start = std::time::Instant::now();
    while !done(harness) {
        assert!(start.elapsed() < limit, "{what}");
        std::thread::sleep(std::time::Duration::from_millis(5));
        harness.step();
    }
}

fn editor_built(
    data_dir: Option<std::path::PathBuf>,
    refine: u32,
    size: egui::Vec2,
    ppp: f32,
) -> Option<Harness<'static, LightlabApp>> {
    if !gpu_here() {
        return None;
    }
    let mut harness = Harness::builder()
        .with_size(size)
        .with_pixels_per_point(ppp)
        // After an edit the editor repaints a few more times on its own: when the frame's
        // timing arrives and when a pipeline built in the background is ready (on lavapipe,
        // with the rest of the suite running beside it, the timing took 44 steps once).
        .with_max_steps(96)
        .wgpu()
        .build_eframe(move |cc| {
            LightlabApp::with_options(
                cc,
                AppOptions {
                    data_dir,
                    native_dialogs: Some(false),
                    // Frames drawn with the pipelines a test expects, at once (the warmer
                    // has tests of its own, and the quit stress runs with it).
                    warm_pipelines: Some(false),
                    // Idle refinement has tests of its own (editor::exposure).
                    refine_samples: Some(refine),
                },
            )
        });
    harness.run();
    Some(harness)
}

/// The viewport's device lost, as a driver reset would, and the frames that notice it.
fn lose_the_device(harness: &mut Harness<'static, LightlabApp>) {
    harness
        .state()
        .viewport()
        .expect("viewport")
        .simulate_device_loss();
    for _ in 0..3 {
        harness.step();
    }
}

/// A press or release of `button` at `pos`.
fn pointer_button(pos: egui::Pos2, button: egui::PointerButton, pressed: bool) -> egui::Event {
    egui::Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: egui::Modifiers::NONE,
    }
}

/// Presses `button` at `from`, then moves the pointer by `by` in `moves` equal steps, a frame
/// each, the button held; returns where the pointer ends (the caller lets go).
fn press_and_move(
    harness: &mut Harness<'_, LightlabApp>,
    button: egui::PointerButton,
    from: egui::Pos2,
    by: egui::Vec2,
    moves: u32,
) -> egui::Pos2 {
    harness.hover_at(from);
    harness.step();
    harness.event(pointer_button(from, button, true));
    harness.step();
    for i in 1..=moves {
        harness.hover_at(from + by * (i as f32 / moves as f32));
        harness.step();
    }
    from + by
}

fn latest(harness: &Harness<'_, LightlabApp>) -> String {
    harness
        .state()
        .messages()
        .latest()
        .map(|m| m.text.clone())
        .unwrap_or_default()
}

fn select(harness: &mut Harness<'_, LightlabApp>, light: &str) {
    harness.get_by_label(light).click();
    harness.run();
}

/// Sets a slider through accessibility (as a screen reader would) and lets the frame run.
fn slide(harness: &mut Harness<'_, LightlabApp>, label: &str, value: f64) {
    harness
        .get_by_role_and_label(Role::Slider, label)
        .set_value_accesskit(value);
    harness.run();
}

/// Whether a pixel within 2 of the one under point `at` (an image whose top left lies at
/// point `origin`, `ppp` pixels per point) passes `test`: a line drawn there shows.
fn shows_near(
    img: &image::RgbaImage,
    at: egui::Pos2,
    origin: egui::Pos2,
    ppp: f32,
    test: impl Fn(&image::Rgba<u8>) -> bool,
) -> bool {
    let c = ((at - origin.to_vec2()) * ppp).to_vec2();
    (-2..=2).any(|dy| {
        (-2..=2).any(|dx| {
            let (x, y) = (c.x.round() as i32 + dx, c.y.round() as i32 + dy);
            x >= 0
                && y >= 0
                && (x as u32) < img.width()
                && (y as u32) < img.height()
                && test(img.get_pixel(x as u32, y as u32))
        })
    })
}

/// Runs the editor until A is a reference of the scene and size shown, and (`idle`) no
/// other is being computed; five minutes at most.
fn wait_for_reference(harness: &mut Harness<'_, LightlabApp>, idle: bool) {
    let start = std::time::Instant::now();
    loop {
        let c = harness.state().comparison();
        let done = c.a.as_ref().is_some_and(|a| !a.stale);
        if done && (!idle || c.progress().is_none()) {
            break;
        }
        assert!(
            start.elapsed() < std::time::Duration::from_mins(5),
            "no reference"
        );
        std::thread::sleep(std::time::Duration::from_millis(100));
        harness.run();
    }
    harness.run();
}

fn frame(harness: &Harness<'_, LightlabApp>) -> image::RgbaImage {
    harness
        .state()
        .viewport()
        .expect("a viewport")
        .read_pixels()
        .expect("a frame")
}

#[test]
fn diffuse_slider_changes_the_scene_and_the_frame() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 0");
    let before_frame = frame(&harness);
    let before = harness.state().scene().point_lights[0].colors.diffuse;
    slide(&mut harness, "Diffuse intensity", 5.0);
    let after = harness.state().scene().point_lights[0].colors.diffuse;
    assert_eq!(before, [0.8; 3]);
    assert!((after[0] - 5.0).abs() < 1e-4, "{after:?}");
    let after_frame = frame(&harness);
    let changed = before_frame
        .pixels()
        .zip(after_frame.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > 1000, "only {changed} pixels changed");
    assert!(harness.state().is_dirty());
    assert!(harness.state().title().contains("unsaved"));
}

#[test]
fn ogre_dropdown_sets_the_triplet() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 1");
    // Move away from the 50-unit row first, with the range slider.
    slide(&mut harness, "Range", 200.0);
    let a = harness.state().scene().point_lights[1].attenuation;
    // The range is the rated range: the terms reach F_att = 1/80.5 at 200 units.
    let (_, l, q) = coefficients_reaching(200.0);
    assert_eq!((a.linear, a.quadratic), (l as f32, q as f32));
    let rated = rated_range(
        1.0,
        f64::from(a.linear),
        f64::from(a.quadratic),
        DEFAULT_THRESHOLD,
    );
    assert!((rated - 200.0).abs() < 0.01, "{rated}");
    harness
        .get_by_role_and_label(Role::ComboBox, "Ogre3D range")
        .click();
    harness.run();
    // The row is named by Ogre3D's distance and says how far its terms reach.
    harness.get_by_label("50 (reaches 48.5)").click();
    harness.run();
    let a = harness.state().scene().point_lights[1].attenuation;
    assert_eq!((a.constant, a.linear, a.quadratic), (1.0, 0.09, 0.032));
}

#[test]
fn the_range_shows_one_value_in_the_frame_it_is_dragged() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 1");
    // A drag is a run of frames, each with a new value: look at the frame a value arrives
    // in, where the caption was once a frame behind the slider (450.0 against 400.0).
    for value in [400.0, 450.0, 460.0] {
        harness
            .get_by_role_and_label(Role::Slider, "Range")
            .set_value_accesskit(value);
        harness.step();
        let captions = harness.query_all_by_label_contains("Rated range").count();
        assert_eq!(captions, 1, "the range is said once");
        harness.get_by_label_contains(&format!("Rated range {value:.1} units"));
    }
}

#[test]
fn inner_cutoff_pushes_the_outer() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Flashlight");
    slide(&mut harness, "Inner cutoff", 25.0);
    let spot = &harness.state().scene().spot_lights[0];
    assert_eq!(spot.inner_cutoff_deg, 25.0);
    assert_eq!(spot.outer_cutoff_deg, 25.0);
    slide(&mut harness, "Outer cutoff", 10.0);
    let spot = &harness.state().scene().spot_lights[0];
    assert_eq!((spot.inner_cutoff_deg, spot.outer_cutoff_deg), (10.0, 10.0));
}

#[test]
fn a_broken_preset_shows_its_error_and_keeps_the_scene() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("broken");
    let bad = dir.join("broken.ron");
    std::fs::write(
        &bad,
        "(\n    camera: (near: 0.1),\n    point_lights: [(attenuation: (quadratic: -1.0))],\n)\n",
    )
    .expect("write");
    let before = harness.state().scene().clone();
    harness.get_by_label("File").click();
    harness.run();
    harness.get_by_label("Open… Ctrl+O").click();
    harness.run();
    harness
        .get_by_role_and_label(Role::TextInput, "Path")
        .set_text_value_accesskit(bad.to_str().expect("utf8"));
    harness.run();
    harness.get_by_label("Open").click_accesskit();
    harness.run();
    assert_eq!(harness.state().scene(), &before);
    let latest = harness
        .state()
        .messages()
        .latest()
        .expect("a message")
        .text
        .clone();
    assert!(
        latest.contains("broken.ron: point_lights[0].attenuation.quadratic: must be >= 0, got -1"),
        "{latest}"
    );
    // The status bar shows it.
    harness.get_by_label_contains("broken.ron: point_lights[0]");
}

#[test]
fn undo_after_a_drag_restores_the_exact_value() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 2");
    let before = harness.state().scene().point_lights[2].colors.specular;
    let rect = harness
        .get_by_role_and_label(Role::Slider, "Specular intensity")
        .rect();
    let start = rect.center();
    harness.hover_at(start);
    harness.step();
    harness.drag_at(start);
    harness.step();
    for dx in [10.0, 25.0, 40.0, 55.0] {
        harness.hover_at(start + egui::vec2(dx, 0.0));
        harness.step();
    }
    harness.drop_at(start + egui::vec2(55.0, 0.0));
    harness.run();
    let dragged = harness.state().scene().point_lights[2].colors.specular;
    assert_ne!(dragged, before, "the drag moved the slider");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().scene().point_lights[2].colors.specular,
        before
    );
    assert!(!harness.state().is_dirty(), "back to the loaded scene");
    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    harness.run();
    assert_eq!(
        harness.state().scene().point_lights[2].colors.specular,
        dragged
    );
}

/// Opens the screenshot dialog and sets a custom size, as a user does.
fn screenshot_dialog(harness: &mut Harness<'_, LightlabApp>, (w, h): (f64, f64)) {
    harness.get_by_label("Screenshot…").click();
    harness.run();
    harness.get_by_label("Custom").click_accesskit();
    harness.run();
    harness
        .get_by_role_and_label(Role::SpinButton, "width")
        .set_value_accesskit(w);
    harness
        .get_by_role_and_label(Role::SpinButton, "height")
        .set_value_accesskit(h);
    harness.run();
}

/// Export as…, the path typed into the path field, Save.
fn export_as(harness: &mut Harness<'_, LightlabApp>, path: &std::path::Path) {
    harness.get_by_label("Export as…").click_accesskit();
    harness.run();
    harness
        .get_by_role_and_label(Role::TextInput, "Path")
        .set_text_value_accesskit(path.to_str().expect("utf8"));
    harness.run();
    harness.get_by_label("Save").click_accesskit();
    harness.run();
}

#[test]
fn screenshot_writes_a_png_of_the_requested_size() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("screenshot");
    let path = dir.join("shot.png");
    screenshot_dialog(&mut harness, (640.0, 360.0));
    export_as(&mut harness, &path);
    let image = image::open(&path).unwrap_or_else(|e| {
        let log: Vec<String> = harness
            .state()
            .messages()
            .all()
            .iter()
            .map(|m| m.text.clone())
            .collect();
        panic!("no PNG ({e}); messages: {log:#?}")
    });
    assert_eq!((image.width(), image.height()), (640, 360));
    assert_eq!(harness.state().last_screenshot(), Some(path.as_path()));
}

#[test]
fn an_idle_editor_renders_no_frames() {
    let Some(mut harness) = editor() else { return };
    let rendered = harness
        .state()
        .viewport()
        .expect("viewport")
        .frames_rendered;
    assert!(rendered >= 1, "the first frame was drawn");
    for i in 0..20 {
        harness.step();
        let now = harness
            .state()
            .viewport()
            .expect("viewport")
            .frames_rendered;
        assert_eq!(now, rendered, "a frame was rendered on idle step {i}");
    }
    // An edit draws one frame, and one more when its pipelines, built in the background
    // meanwhile, are ready; then the editor is idle again.
    select(&mut harness, "Point light 0");
    harness.get_by_label("Point light 0").click();
    harness.run();
    let built = |h: &Harness<'_, LightlabApp>| {
        h.state()
            .viewport()
            .expect("viewport")
            .renderer
            .background_built()
    };
    let built_before = built(&harness);
    slide(&mut harness, "Ambient intensity", 0.5);
    step_until(
        &mut harness,
        std::time::Duration::from_mins(1),
        "the builds finished",
        |h| {
            h.state_mut()
                .viewport_mut()
                .expect("viewport")
                .renderer
                .background_idle()
        },
    );
    for _ in 0..5 {
        harness.step();
    }
    let after_edit = harness
        .state()
        .viewport()
        .expect("viewport")
        .frames_rendered;
    // At most one refinement per finished build (the builds finish one by one).
    let builds = (built(&harness) - built_before) as u64;
    assert!(
        (rendered + 1..=rendered + 1 + builds).contains(&after_edit),
        "{rendered} then {after_edit} frames, {builds} builds"
    );
    for i in 0..20 {
        harness.step();
        let now = harness
            .state()
            .viewport()
            .expect("viewport")
            .frames_rendered;
        assert_eq!(now, after_edit, "a frame was rendered on idle step {i}");
    }
}

#[test]
fn save_and_reopen_round_trips() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("save");
    let path = dir.join("mine.ron");
    select(&mut harness, "Point light 3");
    slide(&mut harness, "Range", 13.0);
    harness.state_mut().save_to(&path);
    harness.run();
    assert!(!harness.state().is_dirty());
    let saved = lightlab::scene::preset::load(&path).expect("loads");
    assert_eq!(&saved, harness.state().scene());
    let a = saved.point_lights[3].attenuation;
    let rated = rated_range(
        1.0,
        f64::from(a.linear),
        f64::from(a.quadratic),
        DEFAULT_THRESHOLD,
    );
    assert!((rated - 13.0).abs() < 0.01, "{rated}");
}

#[test]
fn after_a_device_loss_the_quality_window_runs_the_quick_report_on_the_device_that_renders() {
    let Some(mut harness) = editor() else { return };
    // The viewport's device is lost: frames come from a fallback device, and so must the
    // report's (a report on the lost device fails at its first frame).
    // (The resources, not the `wgpu::Device`: a device of another instance may compare
    // equal, ids being counted per instance.)
    let lost = std::sync::Arc::clone(
        harness
            .state()
            .viewport()
            .expect("viewport")
            .renderer
            .resources(),
    );
    lose_the_device(&mut harness);
    let v = harness.state().viewport().expect("viewport");
    assert!(v.on_fallback_device());
    let handles = v.gpu_handles();
    assert!(
        !std::sync::Arc::ptr_eq(&handles.resources, &lost),
        "the report would use the lost device"
    );
    assert_eq!(handles.adapter, v.adapter_name());
    // The report of the sun alone: which device it draws on is the question here (the
    // report's own figures have `report::quick_report_has_its_invariants`); the f64
    // reference of the classic scene's six lights was two thirds of its time.
    let mut sun_only = harness.state().scene().clone();
    sun_only
        .point_lights
        .iter_mut()
        .for_each(|l| l.enabled = false);
    sun_only
        .spot_lights
        .iter_mut()
        .for_each(|l| l.enabled = false);
    harness
        .state_mut()
        .apply(lightlab::app::Action::Edit(Box::new(sun_only)));
    harness.run();
    harness.get_by_label("Quality…").click();
    harness.run();
    harness.get_by_label("Run the quick report").click();
    harness.step();
    assert!(harness.state().quality().running());
    let start = std::time::Instant::now();
    let mut frames_while_running = 0;
    while harness.state().quality().report().is_none() {
        assert!(start.elapsed().as_secs() < 300, "the report did not finish");
        assert!(
            harness.state().quality().running() || harness.state().quality().report().is_some()
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
        harness.step();
        frames_while_running += 1;
    }
    // The frame that collected it drew the tab before (with the bar): it asks for the next,
    // which shows the table, without waiting for the pointer to move.
    assert!(harness.ctx.has_requested_repaint());
    harness.run();
    // The UI kept answering while the report ran on its helper thread.
    assert!(frames_while_running > 5, "{frames_while_running}");
    // The table row (and the chart's legend entry) show it.
    assert!(
        !harness
            .query_all_by_label("supersampling 3×3")
            .collect::<Vec<_>>()
            .is_empty()
    );
    let report = harness
        .state()
        .quality()
        .report()
        .expect("the report ran on the device that renders");
    assert!(report.configs.len() >= 7);
}

#[test]
fn a_failed_save_keeps_the_old_file_and_the_unsaved_mark() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("failed-save");
    let good = dir.join("good.ron");
    harness.state_mut().save_to(&good);
    let before = std::fs::read(&good).expect("saved");
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Diffuse intensity", 3.0);
    assert!(harness.state().is_dirty());
    for bad in [good.join("below-a-file.ron"), dir.clone()] {
        harness.state_mut().save_to(&bad);
        harness.run();
        let message = latest(&harness);
        assert!(message.starts_with(&bad.display().to_string()), "{message}");
        assert!(message.contains("cannot save"), "{message}");
        assert!(
            harness.state().is_dirty(),
            "still unsaved after failing to write {}",
            bad.display()
        );
        assert_eq!(
            harness.state().path(),
            Some(good.as_path()),
            "the document still belongs to its file"
        );
    }
    assert_eq!(std::fs::read(&good).expect("read"), before);
}

#[test]
fn screenshot_failures_are_reported_and_the_editor_carries_on() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("screenshot-fail");
    // The path is a folder.
    assert!(
        harness
            .state_mut()
            .export_screenshot(Some(dir.clone()))
            .is_none()
    );
    let message = latest(&harness);
    assert!(
        message.starts_with(&dir.display().to_string()) && message.contains("cannot save"),
        "{message}"
    );
    // Larger than the memory budget (an out-of-memory stand-in).
    let big = dir.join("huge.png");
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .renderer
        .image_budget_bytes = 16 << 20;
    let settings = lightlab::app::action::ScreenshotSettings {
        size: lightlab::app::action::ScreenshotSize::UltraHd,
        ..harness.state().editor().screenshot().clone()
    };
    harness
        .state_mut()
        .apply(lightlab::app::Action::SetScreenshotSettings(settings));
    assert!(
        harness
            .state_mut()
            .export_screenshot(Some(big.clone()))
            .is_none()
    );
    let message = latest(&harness);
    assert!(
        message.contains("huge.png") && message.contains("MiB"),
        "{message}"
    );
    assert!(!big.exists());
    // The viewport still renders after an edit.
    let frames = harness
        .state()
        .viewport()
        .expect("viewport")
        .frames_rendered;
    select(&mut harness, "Point light 1");
    slide(&mut harness, "Diffuse intensity", 2.0);
    assert!(
        harness
            .state()
            .viewport()
            .expect("viewport")
            .frames_rendered
            > frames
    );
}

#[test]
fn unsaved_work_is_autosaved_and_offered_after_a_crash() {
    let data = scratch("recovery");
    let recovery = data.join("recovery.ron");
    let edited = {
        let Some(mut harness) = editor_with(Some(data.clone())) else {
            return;
        };
        select(&mut harness, "Point light 0");
        for i in 0..5 {
            slide(&mut harness, "Diffuse intensity", 1.0 + f64::from(i));
        }
        assert!(recovery.is_file(), "five edits write the recovery file");
        // Half a second after the last edit the file holds it too.
        std::thread::sleep(std::time::Duration::from_millis(600));
        harness.run();
        harness.state().scene().clone()
        // The harness is dropped here without on_exit: a crash.
    };
    let Some(mut harness) = editor_with(Some(data.clone())) else {
        return;
    };
    assert_ne!(
        harness.state().scene(),
        &edited,
        "not restored before the user says so"
    );
    harness.get_by_label("Recover").click();
    harness.run();
    assert_eq!(harness.state().scene(), &edited);
    assert!(
        harness.state().is_dirty(),
        "recovered changes are still unsaved"
    );
    // A clean exit writes the session and removes the recovery file.
    eframe::App::on_exit(harness.state_mut());
    assert!(!recovery.exists());
    let session = std::fs::read_to_string(data.join("session.ron")).expect("session written");
    assert!(session.contains("Point light 0"));

    // Declining an offer removes the file.
    std::fs::write(&recovery, &session).expect("write");
    let Some(mut harness) = editor_with(Some(data.clone())) else {
        return;
    };
    harness.get_by_label("Discard them").click();
    harness.run();
    assert!(!recovery.exists());
}

#[test]
fn a_broken_session_file_is_reported_and_left_alone() {
    let data = scratch("bad-session");
    let session = data.join("session.ron");
    std::fs::write(&session, "(scene: (camera: (near: ").expect("write");
    let Some(harness) = editor_with(Some(data.clone())) else {
        return;
    };
    let text: Vec<String> = harness
        .state()
        .messages()
        .all()
        .iter()
        .map(|m| m.text.clone())
        .collect();
    assert!(
        text.iter()
            .any(|t| t.contains(&session.display().to_string())),
        "{text:?}"
    );
    assert_eq!(
        std::fs::read_to_string(&session).expect("read"),
        "(scene: (camera: (near: "
    );
}

#[test]
fn a_preset_with_a_missing_texture_opens_with_a_warning_and_keeps_the_path() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("missing-texture");
    let path = dir.join("lost.ron");
    let text = lightlab::scene::preset::BUILTIN_PRESETS[0].text.replace(
        "specular_map: Builtin(ContainerSpecular)",
        "specular_map: File(\"maps/steel.png\")",
    );
    std::fs::write(&path, &text).expect("write");
    harness.state_mut().open_path(&path);
    harness.run();
    let all: Vec<String> = harness
        .state()
        .messages()
        .all()
        .iter()
        .map(|m| m.text.clone())
        .collect();
    let missing = dir.join("maps/steel.png").display().to_string();
    assert!(
        all.iter()
            .any(|m| m.contains(&missing) && m.contains("placeholder")),
        "{all:?}"
    );
    harness.state_mut().save_to(&path);
    assert!(
        std::fs::read_to_string(&path)
            .expect("read")
            .contains("File(\"maps/steel.png\")")
    );
}

#[test]
fn a_lost_device_is_reported_the_scene_saved_and_rendering_goes_on() {
    let data = scratch("device-lost");
    let Some(mut harness) = editor_with(Some(data.clone())) else {
        return;
    };
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Diffuse intensity", 4.0);
    lose_the_device(&mut harness);
    let all: Vec<String> = harness
        .state()
        .messages()
        .all()
        .iter()
        .map(|m| m.text.clone())
        .collect();
    assert!(all.iter().any(|m| m.contains("device was lost")), "{all:?}");
    assert!(
        data.join("recovery.ron").is_file(),
        "the scene was saved at once"
    );
    assert!(
        harness
            .state()
            .viewport()
            .expect("viewport")
            .on_fallback_device()
    );
    let frames = harness
        .state()
        .viewport()
        .expect("viewport")
        .frames_rendered;
    slide(&mut harness, "Diffuse intensity", 1.0);
    assert!(
        harness
            .state()
            .viewport()
            .expect("viewport")
            .frames_rendered
            > frames
    );
    let pixels = harness
        .state()
        .viewport()
        .expect("viewport")
        .read_pixels()
        .expect("a frame");
    assert!(pixels.pixels().any(|p| p[0] > 100));
    let shot = data.join("after-loss.png");
    assert!(
        harness
            .state_mut()
            .export_screenshot(Some(shot.clone()))
            .is_some(),
        "{}",
        latest(&harness)
    );
    assert!(shot.is_file());
}

#[test]
fn a_broken_shader_reload_keeps_the_last_good_shader() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("shaders");
    let path = dir.join("lighting.wgsl");
    std::fs::write(
        &path,
        lightlab::render::shaders::compose::LIGHTING_WGSL
            .replace("fn attenuation(", "fn attenuation((("),
    )
    .expect("write");
    let before = frame(&harness);
    harness.state_mut().reload_shaders_from(&dir);
    harness.run();
    let message = latest(&harness);
    assert!(
        message.starts_with(&path.display().to_string()) && message.contains("last good shader"),
        "{message}"
    );
    // Edits still render with the old shader.
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Diffuse intensity", 0.8);
    assert_eq!(
        frame(&harness),
        before,
        "the same shader drew the same scene"
    );
    std::fs::write(&path, lightlab::render::shaders::compose::LIGHTING_WGSL).expect("write");
    harness.state_mut().reload_shaders_from(&dir);
    harness.run();
    assert!(
        latest(&harness).starts_with("Reloaded"),
        "{}",
        latest(&harness)
    );
}

#[test]
fn the_most_point_lights_are_all_the_editor_adds() {
    let Some(mut harness) = editor() else { return };
    let full = lightlab::render::tools::bench::with_point_lights(
        harness.state().scene(),
        lightlab::scene::MAX_POINT_LIGHTS,
    );
    let dir = scratch("crowded");
    let path = dir.join("crowded.ron");
    lightlab::scene::preset::save(&full, &path).expect("save");
    harness.state_mut().open_path(&path);
    harness.run();
    assert_eq!(harness.state().scene().point_lights.len(), 128);
    harness.get_by_label("+ Point light").click();
    harness.run();
    assert_eq!(harness.state().scene().point_lights.len(), 128);
    harness.get_by_label_contains("most point lights it can hold (128)");
}

#[test]
fn replacing_an_unsaved_scene_asks_first() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Diffuse intensity", 6.0);
    let edited = harness.state().scene().clone();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::N);
    harness.run();
    harness.get_by_label("Cancel").click();
    harness.run();
    assert_eq!(harness.state().scene(), &edited, "cancel keeps the work");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::N);
    harness.run();
    harness.get_by_label("Discard changes").click();
    harness.run();
    assert_eq!(
        harness.state().scene(),
        &lightlab::scene::preset::default_scene()
    );
    assert!(!harness.state().is_dirty());
}

#[test]
fn an_unreadable_image_keeps_the_old_map() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("bad-image");
    let bad = dir.join("not-really.png");
    std::fs::write(&bad, b"\x89PNG but not at all").expect("write");
    let before = harness.state().scene().materials[0].clone();
    harness.state_mut().set_map_file(MapSlot::Diffuse, &bad);
    harness.run();
    assert_eq!(harness.state().scene().materials[0], before);
    let message = latest(&harness);
    assert!(
        message.starts_with(&bad.display().to_string())
            && message.contains("the map was not changed"),
        "{message}"
    );
    // A readable one is taken, and undo gives the old map back.
    let good = dir.join("wood.png");
    std::fs::write(
        &good,
        lightlab::texels::builtin_png(lightlab::scene::BuiltinTexture::ContainerEmission),
    )
    .expect("write");
    harness.state_mut().set_map_file(MapSlot::Diffuse, &good);
    harness.run();
    assert_eq!(
        harness.state().scene().materials[0].diffuse_map,
        lightlab::scene::Map::File(good.clone())
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().materials[0], before);
    // One whose header reads but whose pixels are cut off is taken (the header is all the
    // window's thread reads); decoding it fails on the renderer's worker: the message names
    // it, its map shows the placeholder, and undo gives the old map back.
    let cut = dir.join("cut.png");
    let png = lightlab::texels::builtin_png(lightlab::scene::BuiltinTexture::ContainerDiffuse);
    std::fs::write(&cut, &png[..png.len() / 2]).expect("write");
    harness.state_mut().set_map_file(MapSlot::Diffuse, &cut);
    let start = std::time::Instant::now();
    while !latest(&harness).contains("magenta placeholder") {
        assert!(start.elapsed().as_secs() < 10, "{}", latest(&harness));
        std::thread::sleep(std::time::Duration::from_millis(10));
        harness.run();
    }
    let message = latest(&harness);
    assert!(message.starts_with(&cut.display().to_string()), "{message}");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().materials[0], before);
}

#[test]
fn a_session_that_cannot_be_written_is_reported() {
    let dir = scratch("session-unwritable");
    let blocker = dir.join("data");
    std::fs::write(&blocker, "a file where the data folder should be").expect("write");
    let Some(mut harness) = editor_with(Some(blocker.clone())) else {
        return;
    };
    eframe::App::on_exit(harness.state_mut());
    let message = latest(&harness);
    assert!(
        message.contains("session could not be saved")
            && message.contains(&blocker.display().to_string()),
        "{message}"
    );
    assert_eq!(
        std::fs::read_to_string(&blocker).expect("read"),
        "a file where the data folder should be"
    );
}

#[test]
fn the_window_shows_the_viewport_frame_byte_for_byte() {
    let Some(mut harness) = editor() else { return };
    // The selected light's helpers are painted over the frame on purpose: off for this one.
    harness
        .state_mut()
        .apply(lightlab::app::Action::ShowHelpers(false));
    harness
        .state_mut()
        .apply(lightlab::app::Action::ShowGrid(false));
    harness.run();
    let window = harness.render().expect("the window renders");
    let frame = frame(&harness);
    let rect = harness
        .state()
        .viewport()
        .and_then(|v| v.shown_rect)
        .expect("the viewport was shown");
    let ppp = harness.ctx.pixels_per_point();
    let (x0, y0) = (
        (rect.min.x * ppp).round() as u32,
        (rect.min.y * ppp).round() as u32,
    );
    assert_eq!(
        (frame.width(), frame.height()),
        (
            (rect.width() * ppp).round() as u32,
            (rect.height() * ppp).round() as u32
        )
    );
    // The composite copies texels: every pixel of the viewport's rectangle in the window is
    // the renderer's, except where the overlay text lies on it (its top and bottom rows) and
    // under the orientation widget.
    let widget = lightlab::app::viewport::orientation::area(rect);
    let mut same = 0_u64;
    let mut lit = 0_u64;
    let mut covered = 0_u64;
    let rows = frame.height() / 8..frame.height() * 7 / 8;
    for y in rows.clone() {
        for x in 0..frame.width() {
            let at = rect.min + egui::vec2(x as f32, y as f32) / ppp;
            if widget.expand(1.0).contains(at) {
                covered += 1;
                continue;
            }
            let f = frame.get_pixel(x, y);
            let w = window.get_pixel(x0 + x, y0 + y);
            same += u64::from(f.0[..3] == w.0[..3]);
            lit += u64::from(f.0[..3].iter().map(|&c| u32::from(c)).sum::<u32>() > 150);
        }
    }
    let total = u64::from(frame.width()) * u64::from(rows.len() as u32) - covered;
    assert!(
        covered * 50 < total,
        "the widget covers a corner, {covered} pixels"
    );
    assert_eq!(same, total, "{same} of {total} pixels equal the frame");
    assert!(
        lit * 5 > total,
        "the containers are lit: {lit} of {total} bright pixels"
    );
}
