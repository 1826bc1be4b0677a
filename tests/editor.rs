//! The editor driven through egui_kittest by accessibility labels, on a real wgpu adapter.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lightlab::app::LightlabApp;
use lightlab::attenuation::coefficients_for_range;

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
    if let Err(e) = lightlab::render::headless::Gpu::new(None) {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true and no adapter: {e}"
        );
        eprintln!("skipping editor test: {e}");
        return None;
    }
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .wgpu()
        .build_eframe(|cc| {
            let mut app = LightlabApp::new(cc);
            app.set_native_dialogs(false);
            app
        });
    harness.run();
    Some(harness)
}

fn select(harness: &mut Harness<'_, LightlabApp>, light: &str) {
    harness.get_by_label(light).click();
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
    harness
        .get_by_role_and_label(Role::Slider, "Diffuse intensity")
        .set_value_accesskit(5.0);
    harness.run();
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
    harness
        .get_by_role_and_label(Role::Slider, "Range")
        .set_value_accesskit(200.0);
    harness.run();
    let a = harness.state().scene().point_lights[1].attenuation;
    let (_, l, q) = coefficients_for_range(200.0);
    assert_eq!((a.linear, a.quadratic), (l as f32, q as f32));
    harness.get_by_label("Ogre3D range").click();
    harness.run();
    harness.get_by_label("50").click();
    harness.run();
    let a = harness.state().scene().point_lights[1].attenuation;
    assert_eq!((a.constant, a.linear, a.quadratic), (1.0, 0.09, 0.032));
}

#[test]
fn inner_cutoff_pushes_the_outer() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Flashlight");
    harness
        .get_by_role_and_label(Role::Slider, "Inner cutoff")
        .set_value_accesskit(25.0);
    harness.run();
    let spot = &harness.state().scene().spot_lights[0];
    assert_eq!(spot.inner_cutoff_deg, 25.0);
    assert_eq!(spot.outer_cutoff_deg, 25.0);
    harness
        .get_by_role_and_label(Role::Slider, "Outer cutoff")
        .set_value_accesskit(10.0);
    harness.run();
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
    harness.get_by_label("Open…  Ctrl+O").click();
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

#[test]
fn screenshot_writes_a_png_of_the_requested_size() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("screenshot");
    let path = dir.join("shot.png");
    harness.get_by_label("Screenshot…").click();
    harness.run();
    harness.get_by_label("Custom").click_accesskit();
    harness.run();
    harness
        .get_by_role_and_label(Role::SpinButton, "width")
        .set_value_accesskit(640.0);
    harness
        .get_by_role_and_label(Role::SpinButton, "height")
        .set_value_accesskit(360.0);
    harness.run();
    harness.get_by_label("Export as…").click_accesskit();
    harness.run();
    harness
        .get_by_role_and_label(Role::TextInput, "Path")
        .set_text_value_accesskit(path.to_str().expect("utf8"));
    harness.run();
    harness.get_by_label("Save").click_accesskit();
    harness.run();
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
    assert_eq!(
        harness.state().last_screenshot.as_deref(),
        Some(path.as_path())
    );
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
    // Any edit draws exactly one more frame.
    select(&mut harness, "Point light 0");
    harness.get_by_label("Point light 0").click();
    harness.run();
    harness
        .get_by_role_and_label(Role::Slider, "Ambient intensity")
        .set_value_accesskit(0.5);
    harness.run();
    for _ in 0..10 {
        harness.step();
    }
    assert_eq!(
        harness
            .state()
            .viewport()
            .expect("viewport")
            .frames_rendered,
        rendered + 1
    );
}

#[test]
fn save_and_reopen_round_trips() {
    let Some(mut harness) = editor() else { return };
    let dir = scratch("save");
    let path = dir.join("mine.ron");
    select(&mut harness, "Point light 3");
    harness
        .get_by_role_and_label(Role::Slider, "Range")
        .set_value_accesskit(13.0);
    harness.run();
    harness.state_mut().save_to(&path);
    harness.run();
    assert!(!harness.state().is_dirty());
    let saved = lightlab::scene::preset::load(&path).expect("loads");
    assert_eq!(&saved, harness.state().scene());
    assert_eq!(saved.point_lights[3].attenuation.linear, 0.35);
}

#[test]
fn the_quality_window_runs_the_quick_report_without_freezing() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("Quality…").click();
    harness.run();
    harness.get_by_label("Run the quick report").click();
    harness.step();
    assert!(harness.state().quality.running());
    let start = std::time::Instant::now();
    let mut frames_while_running = 0;
    while harness.state().quality.report().is_none() {
        assert!(start.elapsed().as_secs() < 300, "the report did not finish");
        assert!(harness.state().quality.running() || harness.state().quality.report().is_some());
        std::thread::sleep(std::time::Duration::from_millis(50));
        harness.step();
        frames_while_running += 1;
    }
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
    let report = harness.state().quality.report().expect("done");
    assert!(report.configs.len() >= 7);
}
