//! The editor's one edit path, driven as a user does: each test here is a defect found by
//! using the editor, and fails on the code before its fix.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use lightlab::app::LightId;
use lightlab::app::{Action, LightlabApp};
use lightlab::scene::{INNER_CUTOFF_DEG, OUTER_CUTOFF_DEG, SHININESS};

use super::{editor, editor_with, frame, scratch, select, slide};

/// Drags with the middle button from `from` by `by` (a pan in orbit mode).
fn middle_drag(harness: &mut Harness<'_, LightlabApp>, from: egui::Pos2, by: egui::Vec2) {
    let button = egui::PointerButton::Middle;
    let to = super::press_and_move(harness, button, from, by, 5);
    harness.event(super::pointer_button(to, button, false));
    harness.run();
}

/// The centre of the viewport (between the side panels).
fn viewport_centre(harness: &Harness<'_, LightlabApp>) -> egui::Pos2 {
    let left = harness.get_by_label("Lights").rect().right();
    let right = harness.get_by_label("Material").rect().left();
    egui::pos2(f32::midpoint(left, right), 450.0)
}

#[test]
fn reset_camera_after_an_orbit_pan_restores_the_preset_camera() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("Orbit").click();
    harness.run();
    let centre = viewport_centre(&harness);
    middle_drag(&mut harness, centre, egui::vec2(80.0, 30.0));
    let preset = harness.state().scene().camera.clone();
    assert_ne!(harness.state().view(), &preset, "the pan moved the view");
    harness.get_by_label("Reset camera").click();
    harness.run();
    assert_eq!(harness.state().view(), &preset);
    // And it stays there on the frames after (orbit mode must not pull it back).
    for _ in 0..5 {
        harness.step();
    }
    assert_eq!(harness.state().view(), &preset);
}

#[test]
fn discarding_on_quit_is_not_restored_at_the_next_start() {
    let data = scratch("discard-on-quit");
    {
        let Some(mut harness) = editor_with(Some(data.clone())) else {
            return;
        };
        select(&mut harness, "Point light 0");
        slide(&mut harness, "Diffuse intensity", 7.0);
        assert!(harness.state().is_dirty());
        harness.get_by_label("File").click();
        harness.run();
        harness.get_by_label("Quit Ctrl+Q").click();
        harness.run();
        harness.get_by_label("Discard changes").click();
        harness.run();
        eframe::App::on_exit(harness.state_mut());
    }
    let Some(harness) = editor_with(Some(data)) else {
        return;
    };
    assert_eq!(
        harness.state().scene(),
        &lightlab::scene::preset::default_scene()
    );
    assert!(!harness.state().is_dirty());
    assert_eq!(
        harness.state().title(),
        "lightlab — Classic (LearnOpenGL) (built-in)"
    );
    assert!(
        harness.query_by_label("Recover").is_none(),
        "no recovery offer after a clean quit"
    );
}

#[test]
fn detaching_the_flashlight_keeps_its_pose_and_beam() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Flashlight");
    let before = frame(&harness);
    let eye = harness.state().view().position;
    harness.get_by_label("Attach to camera").click();
    harness.run();
    let spot = &harness.state().scene().spot_lights[0];
    assert!(!spot.attach_to_camera);
    assert_eq!(spot.position, eye);
    assert_eq!(
        spot.direction,
        [0.0, 0.0, -1.0],
        "no -0.000 or 6e-17 either"
    );
    // The light did not move, so neither did its beam.
    let after = frame(&harness);
    let changed = before
        .pixels()
        .zip(after.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0.iter()).any(|(x, y)| x.abs_diff(*y) > 1))
        .count();
    assert!(changed < 50, "{changed} pixels changed");
}

#[test]
fn a_typed_value_is_one_undo_step() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 0");
    harness
        .get_by_role_and_label(Role::SpinButton, "Kq (quadratic)")
        .click();
    harness.run();
    // Typed key by key, as a user does (select-all first, as a user would).
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.step();
    for text in ["0", ".", "5"] {
        harness.event(egui::Event::Text(text.to_owned()));
        harness.step();
        harness.step();
    }
    harness.key_press(egui::Key::Enter);
    harness.run();
    assert_eq!(
        harness.state().scene().point_lights[0]
            .attenuation
            .quadratic,
        0.5
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().scene().point_lights[0]
            .attenuation
            .quadratic,
        0.032,
        "one undo goes back to before the typing"
    );
    assert!(!harness.state().is_dirty());
}

#[test]
fn undo_brings_the_selection_back() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 2");
    slide(&mut harness, "Diffuse intensity", 4.0);
    select(&mut harness, "Sun");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().document().selection().active(),
        Some(LightId::Point(2))
    );
    // The panel shows that light again.
    harness.get_by_label("Point light");
}

#[test]
fn map_changes_leave_the_panels_and_the_viewport_as_wide_as_they_were() {
    let Some(mut harness) = editor() else { return };
    let size = |h: &Harness<'_, LightlabApp>| h.state().viewport().expect("viewport").size();
    let before = size(&harness);
    for button in ["Flat", "Clear"] {
        for node in harness.query_all_by_label(button).collect::<Vec<_>>() {
            if !node.accesskit_node().is_disabled() {
                node.click();
            }
        }
        harness.run();
        harness.run();
        assert_eq!(size(&harness), before, "after {button}");
    }
    harness.get_by_label("Diffuse built-in").click();
    harness.run();
    harness.get_by_label("Container (emission)").click();
    harness.run();
    harness.run();
    assert_eq!(size(&harness), before, "after a built-in map");
    // "Clear" sits on the row of its map, not on a line of its own.
    let clear = harness
        .query_all_by_label("Clear")
        .next()
        .expect("Clear")
        .rect();
    let open = harness
        .query_all_by_label("Open…")
        .next()
        .expect("Open…")
        .rect();
    assert!(
        (clear.center().y - open.center().y).abs() < 2.0,
        "{clear:?} vs {open:?}"
    );
}

#[test]
fn a_panel_taller_than_the_window_scrolls() {
    let Some(mut harness) = editor() else { return };
    // Ten lights more, added at once (each frame between would build a scene of its own).
    for _ in 0..10 {
        harness.state_mut().apply(Action::AddPointLight);
    }
    harness.run();
    let kq = |h: &Harness<'_, LightlabApp>| {
        h.get_by_role_and_label(Role::SpinButton, "Kq (quadratic)")
            .rect()
    };
    let before = kq(&harness);
    let panel = harness.get_by_label("Lights").rect();
    harness.hover_at(panel.center() + egui::vec2(0.0, 200.0));
    harness.step();
    harness.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, -400.0),
        modifiers: egui::Modifiers::NONE,
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
    });
    harness.run();
    let after = kq(&harness);
    assert!(after.top() < before.top() - 40.0, "{before:?} → {after:?}");
}

#[test]
fn the_loaded_preset_is_named_in_the_title_and_the_menu() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("Presets").click();
    harness.run();
    harness.get_by_label("Desert").click();
    harness.run();
    assert_eq!(harness.state().title(), "lightlab — Desert (built-in)");
    let text: Vec<String> = harness
        .state()
        .messages()
        .all()
        .iter()
        .map(|m| m.text.clone())
        .collect();
    assert!(
        text.iter()
            .any(|t| t == "Loaded the built-in preset Desert"),
        "{text:?}"
    );
    harness.get_by_label("Presets").click();
    harness.run();
    assert_eq!(
        harness.get_by_label("Desert").accesskit_node().toggled(),
        Some(egui::accesskit::Toggled::True)
    );
}

#[test]
fn the_discard_prompt_names_the_document_without_its_unsaved_mark() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 0");
    slide(&mut harness, "Ambient intensity", 0.3);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::N);
    harness.run();
    harness.get_by_label("Discard the changes to Classic (LearnOpenGL) (built-in)?");
    harness.get_by_label("Cancel").click();
    harness.run();
}

#[test]
fn showing_any_control_never_edits_the_scene() {
    let Some(mut harness) = editor() else { return };
    let mut shown = Vec::new();
    for preset in lightlab::scene::preset::BUILTIN_PRESETS {
        let scene = preset.scene().expect("parses");
        // A preset with another's lights (the floor has the classic scene's) shows the same
        // editors again.
        let lights = (
            scene.directional_light.clone(),
            scene.point_lights.clone(),
            scene.spot_lights.clone(),
        );
        if shown.contains(&lights) {
            continue;
        }
        shown.push(lights);
        harness
            .state_mut()
            .apply(lightlab::app::Action::OpenBuiltin(preset.name));
        harness.run();
        let scene = harness.state().scene().clone();
        // Of many lights of a kind (many_lights has 128 lamps), the first few and the last:
        // their editors are the same; clicking all 128 took 40 s of the suite.
        let sample = |names: Vec<String>| {
            let n = names.len();
            names
                .into_iter()
                .enumerate()
                .filter(move |(i, _)| *i < 4 || *i + 1 == n)
                .map(|(_, name)| name)
        };
        let lights: Vec<String> = scene
            .directional_light
            .iter()
            .map(|l| l.name.clone())
            .chain(sample(
                scene.point_lights.iter().map(|l| l.name.clone()).collect(),
            ))
            .chain(sample(
                scene.spot_lights.iter().map(|l| l.name.clone()).collect(),
            ))
            .collect();
        for name in lights {
            harness
                .query_all_by_label(&name)
                .find(|n| n.accesskit_node().role() == Role::Button)
                .unwrap_or_else(|| panic!("{}: no button shows {name}", preset.name))
                .click();
            harness.run();
            assert!(
                !harness.state().is_dirty() && !harness.state().document().can_undo(),
                "{}: showing {name} changed the scene",
                preset.name
            );
        }
    }
}

#[test]
fn the_sliders_offer_the_ranges_validation_accepts() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Flashlight");
    slide(&mut harness, "Outer cutoff", 1000.0);
    slide(&mut harness, "Inner cutoff", 1000.0);
    let spot = &harness.state().scene().spot_lights[0];
    assert_eq!(spot.inner_cutoff_deg, INNER_CUTOFF_DEG.ui.1);
    assert_eq!(spot.outer_cutoff_deg, OUTER_CUTOFF_DEG.ui.1);
    slide(&mut harness, "Shininess", 0.0);
    assert_eq!(
        harness.state().scene().materials[0].shininess,
        SHININESS.ui.0
    );
    assert!(
        lightlab::scene::validate::validate(harness.state().scene()).is_empty(),
        "the ends of every slider are valid"
    );
}

#[test]
fn a_template_broken_where_the_scene_does_not_look_is_refused() {
    let Some(mut harness) = editor() else { return };
    // No spotlight on: the scene's own shader has no spot code.
    harness.get_by_label("Enable Flashlight").click();
    harness.run();
    assert!(!harness.state().scene().spot_lights[0].enabled);
    let dir = scratch("spot-only-broken");
    std::fs::write(
        dir.join("lighting.wgsl"),
        lightlab::render::shaders::compose::LIGHTING_WGSL
            .replace("fn spot_intensity(", "fn spot_intensity((("),
    )
    .expect("write");
    harness.state_mut().reload_shaders_from(&dir);
    harness.run();
    let message = harness
        .state()
        .messages()
        .latest()
        .map(|m| m.text.clone())
        .unwrap_or_default();
    assert!(message.contains("last good shader"), "{message}");
}

/// eframe's storage, which the editor leaves to eframe (it keeps the UI layout only).
struct NoStorage;

impl eframe::Storage for NoStorage {
    fn get_string(&self, _key: &str) -> Option<String> {
        None
    }
    fn set_string(&mut self, _key: &str, _value: String) {}
    fn remove_string(&mut self, _key: &str) {}
    fn flush(&mut self) {}
}

#[test]
fn one_edit_survives_a_crash_after_the_periodic_save() {
    let data = scratch("one-edit-crash");
    let edited = {
        let Some(mut harness) = editor_with(Some(data.clone())) else {
            return;
        };
        select(&mut harness, "Point light 0");
        slide(&mut harness, "Diffuse intensity", 9.0);
        // eframe's periodic save (every few seconds while the editor runs).
        eframe::App::save(harness.state_mut(), &mut NoStorage);
        assert!(data.join("recovery.ron").is_file());
        harness.state().scene().clone()
        // Dropped without on_exit: a crash.
    };
    let Some(mut harness) = editor_with(Some(data)) else {
        return;
    };
    assert_ne!(harness.state().scene(), &edited);
    harness.get_by_label("Recover").click();
    harness.run();
    assert_eq!(harness.state().scene(), &edited);
}

#[test]
fn the_path_field_is_modal_and_escape_cancels_it() {
    let Some(mut harness) = editor() else { return };
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run();
    assert!(harness.query_by_label("Path").is_some());
    harness.key_press(egui::Key::Escape);
    harness.run();
    assert!(harness.query_by_label("Path").is_none());
    assert_eq!(
        harness.state().scene(),
        &lightlab::scene::preset::default_scene()
    );
}

#[test]
fn windows_open_below_the_menu_bar() {
    let Some(mut harness) = editor() else { return };
    let menu_bottom = harness.get_by_label("File").rect().bottom();
    harness.get_by_label("Screenshot…").click();
    harness.run();
    let title = harness.get_by_label("Export screenshot").rect();
    assert!(
        title.top() > menu_bottom,
        "{title:?} over the menu ({menu_bottom})"
    );
}

#[test]
fn clear_means_no_map_for_every_map() {
    let Some(mut harness) = editor() else { return };
    // One Clear at a time, as a hand clicks them: a cleared map's slot shrinks to one line
    // of buttons, so the ones below it move up.
    while harness.query_all_by_label("Clear").next().is_some() {
        if let Some(node) = harness.query_all_by_label("Clear").next() {
            node.click();
        }
        harness.run();
    }
    let m = &harness.state().scene().materials[0];
    assert!(
        m.diffuse_map.is_black() && m.specular_map.is_black() && m.emission_map.is_black(),
        "{m:?}"
    );
    // No colour rows for "no map", and Flat can give each a colour again.
    assert!(harness.query_by_label("Diffuse colour").is_none());
    let flats: Vec<_> = harness.query_all_by_label("Flat").collect();
    assert_eq!(flats.len(), 3);
    assert!(flats.iter().all(|f| !f.accesskit_node().is_disabled()));
}

#[test]
fn an_attached_flashlight_shows_where_the_camera_puts_it() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Flashlight");
    let z = harness
        .get_by_role_and_label(Role::SpinButton, "Position z")
        .value()
        .unwrap_or_default();
    assert!(z.contains("3.000"), "{z}");
}

#[test]
fn a_slider_on_one_light_re_shades_only_that_light() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 1");
    for v in [2.0, 3.0, 4.0] {
        slide(&mut harness, "Diffuse intensity", v);
    }
    let reshade = &harness
        .state()
        .viewport()
        .expect("viewport")
        .renderer
        .reshade;
    assert_eq!(reshade.bases_drawn, 1, "one base for the edited light");
    assert!(reshade.reshaded_frames >= 3, "{reshade:?}");
}

/// The user's steps: click a light, Shift+click two more, drag the diffuse slider: all
/// three lights take the value, each keeps its own position, and one undo takes it back.
#[test]
fn a_colour_edit_with_three_lights_selected_changes_all_three_as_one_step() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 0");
    for name in ["Point light 2", "Point light 3"] {
        harness
            .get_by_label(name)
            .click_modifiers(egui::Modifiers::SHIFT);
        harness.run();
    }
    assert_eq!(harness.state().document().selection().len(), 3);
    let before = harness.state().scene().clone();
    slide(&mut harness, "Diffuse intensity", 2.5);
    harness.state_mut().apply(lightlab::app::Action::EndGesture);
    let after = harness.state().scene().clone();
    for i in [0, 2, 3] {
        assert_eq!(after.point_lights[i].colors.diffuse, [2.5; 3], "light {i}");
        assert_eq!(
            after.point_lights[i].position,
            before.point_lights[i].position
        );
    }
    assert_eq!(
        after.point_lights[1], before.point_lights[1],
        "not selected"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene(), &before, "one undo step");
}

/// Ctrl+A selects every light (the one shown stays); in a text field it is the field's.
#[test]
fn ctrl_a_selects_every_light() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 2");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.run();
    let scene = harness.state().scene().clone();
    let selection = harness.state().document().selection().clone();
    assert_eq!(selection.len(), LightId::all(&scene).count());
    assert_eq!(selection.active(), Some(LightId::Point(2)));
}
