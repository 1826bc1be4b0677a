//! What a new user ran into, each from the steps that showed it: F on the sun, Home, the
//! intensity sliders' reach, a typed term out of range, Remove after Solo, the recovery of
//! the last edit, the light range with refinement, refinement while the pointer moves, a box
//! select's frames, and a saved preset's description.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lightlab::app::{Action, LightlabApp};

use super::lights_in_view::{pinhole, v3, viewport_rect};
use super::{editor, editor_refining, editor_sharp, editor_with, latest, scratch, select};

/// Every container's centre and every positioned light projects inside the viewport.
fn whole_scene_in_view(harness: &Harness<'_, LightlabApp>) -> Result<(), String> {
    let rect = viewport_rect(harness);
    let scene = harness.state().render_scene();
    let camera = &scene.camera;
    let front = camera.basis_f64().front;
    let points = scene
        .objects
        .iter()
        .map(|o| v3(o.position))
        .chain(scene.point_lights.iter().map(|l| v3(l.position)));
    for p in points {
        let ahead = (p - v3(camera.position)).dot(front);
        let at = pinhole(camera, rect, p);
        if ahead <= 0.0 || !rect.contains(at) {
            return Err(format!("{p} lands at {at:?}, outside {rect:?}"));
        }
    }
    Ok(())
}

#[test]
fn f_on_the_sun_and_home_frame_the_whole_scene_and_the_orbit_turns_around_it() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Sun");
    harness.key_press(egui::Key::F);
    harness.run();
    whole_scene_in_view(&harness).expect("F on the sun frames the scene");
    // The view looks along the sun's light: its lit faces are the ones seen.
    let sun = v3(harness
        .state()
        .scene()
        .directional_light
        .as_ref()
        .expect("a sun")
        .direction);
    let front = harness.state().view().basis_f64().front;
    assert!(front.dot(sun.normalize()) > 0.9, "{front} along {sun}");
    // 1 (look from +x) turns around the scene's centre: it stays in view.
    harness.key_press(egui::Key::Num1);
    harness.run();
    whole_scene_in_view(&harness).expect("the orbit centre is the scene's");
    // Home frames the whole scene from wherever the view is.
    let mut view = harness.state().view().clone();
    view.position = [40.0, 3.0, -20.0];
    harness.state_mut().apply(Action::SetView(Box::new(view)));
    harness.run();
    harness.key_press(egui::Key::Home);
    harness.run();
    whole_scene_in_view(&harness).expect("Home frames the scene");
}

#[test]
fn the_intensity_slider_moves_by_small_steps() {
    let Some(mut harness) = editor_sharp() else {
        return;
    };
    select(&mut harness, "Point light 0");
    let slider = harness.get_by_role_and_label(Role::Slider, "Diffuse intensity");
    let rect = slider.rect();
    assert!(
        rect.width() >= 150.0,
        "the slider is {} points wide",
        rect.width()
    );
    // A press on the slider puts the value there; the same press moved 8 points on changes
    // it by what 8 points are worth.
    let at = egui::pos2(rect.left() + 0.6 * rect.width(), rect.center().y);
    let drag = super::lights_in_view::drag;
    drag(
        &mut harness,
        at,
        egui::vec2(0.0, 0.0),
        egui::Modifiers::NONE,
    );
    let before = f64::from(harness.state().scene().point_lights[0].colors.diffuse[0]);
    drag(
        &mut harness,
        at,
        egui::vec2(8.0, 0.0),
        egui::Modifiers::NONE,
    );
    let after = f64::from(harness.state().scene().point_lights[0].colors.diffuse[0]);
    assert!(after > before, "{before} → {after}");
    assert!(after / before < 1.6, "8 points took {before} to {after}");
}

#[test]
fn a_typed_term_out_of_range_is_clamped_and_said() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 0");
    let field = harness.get_by_label("Kq (quadratic)");
    field.click();
    harness.run();
    harness.get_by_label("Kq (quadratic)").type_text("-1");
    harness.key_press(egui::Key::Enter);
    harness.run();
    assert_eq!(
        harness.state().scene().point_lights[0]
            .attenuation
            .quadratic,
        0.0
    );
    let said = latest(&harness);
    assert!(
        said.contains("Kq (quadratic)") && said.contains("-1") && said.contains("set to 0"),
        "{said}"
    );
}

#[test]
fn remove_after_solo_turns_the_other_lights_back_on() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 1");
    harness.get_by_label("Solo").click();
    harness.run();
    assert_eq!(
        harness
            .state()
            .scene()
            .point_lights
            .iter()
            .filter(|l| l.enabled)
            .count(),
        1
    );
    harness.get_by_label("Remove").click();
    harness.run();
    let scene = harness.state().scene();
    assert!(scene.point_lights.iter().all(|l| l.enabled));
    assert!(scene.spot_lights.iter().all(|l| l.enabled));
    assert!(scene.directional_light.as_ref().is_some_and(|s| s.enabled));
}

#[test]
fn the_last_edit_reaches_the_recovery_file_once_edits_pause() {
    let data = scratch("last-edit");
    let Some(mut harness) = editor_with(Some(data.clone())) else {
        return;
    };
    select(&mut harness, "Point light 0");
    super::slide(&mut harness, "Diffuse intensity", 2.5);
    std::thread::sleep(std::time::Duration::from_millis(600));
    harness.run();
    let text = std::fs::read_to_string(data.join("recovery.ron")).expect("the recovery file");
    assert!(text.contains("2.5"), "the one edit is in it");
}

/// An edit undone before its autosave leaves nothing waiting: the editor rests (before, the
/// wait for an autosave that would never come asked for a frame after frame).
#[test]
fn an_edit_undone_before_its_autosave_lets_the_editor_rest() {
    let data = scratch("undone-edit");
    let Some(mut harness) = editor_with(Some(data)) else {
        return;
    };
    select(&mut harness, "Point light 0");
    super::slide(&mut harness, "Diffuse intensity", 2.5);
    harness.state_mut().apply(Action::Undo);
    harness.run();
    assert!(!harness.state().is_dirty());
    std::thread::sleep(std::time::Duration::from_millis(600));
    // `run` fails when the editor keeps asking for frames.
    harness.run();
}

#[test]
fn with_the_light_range_on_refinement_finishes_and_the_editor_rests() {
    let Some(mut harness) = editor_refining(8) else {
        return;
    };
    let mut range = harness.state().editor().navigation().light_range;
    range.measure = true;
    harness.state_mut().apply(Action::ShowLightRange(range));
    // The light range's read-backs come back between steps: on a loaded machine 40 steps
    // left one refinement to go. It refines to its 8 samples whatever the time it takes.
    super::step_until(
        &mut harness,
        std::time::Duration::from_mins(1),
        "refinement finished",
        |h| h.state().viewport().expect("viewport").refined >= 8,
    );
    for _ in 0..10 {
        harness.step();
    }
    let v = harness.state().viewport().expect("viewport");
    assert_eq!(v.refined, 8, "refined while idle");
    let frames = (v.frames_rendered, v.refined);
    for _ in 0..6 {
        harness.step();
    }
    let v = harness.state().viewport().expect("viewport");
    assert_eq!((v.frames_rendered, v.refined), frames, "and rests");
}

/// A user drags a slider, then looks for the next control: while the pointer moves, the view
/// does not refine (on lavapipe each sample is a whole frame: with the pointer moving after
/// an edit, the window's frames came 85–114 ms apart, and 87–181 ms, mostly over 150, while it
/// refined); once the pointer rests, it refines.
#[test]
fn after_an_edit_the_view_refines_once_the_pointer_rests() {
    let Some(mut harness) = editor_refining(8) else {
        return;
    };
    let refined = |h: &Harness<'_, LightlabApp>| h.state().viewport().expect("viewport").refined;
    super::step_until(
        &mut harness,
        std::time::Duration::from_mins(1),
        "the first refinement finished",
        |h| refined(h) >= 8,
    );
    select(&mut harness, "Point light 0");
    let diffuse = harness.state().scene().point_lights[0].colors.diffuse;
    let slider = harness
        .get_by_role_and_label(Role::Slider, "Diffuse intensity")
        .rect();
    let button = egui::PointerButton::Primary;
    let to = super::press_and_move(
        &mut harness,
        button,
        slider.center(),
        egui::vec2(20.0, 0.0),
        4,
    );
    harness.event(super::pointer_button(to, button, false));
    harness.step();
    assert_ne!(
        harness.state().scene().point_lights[0].colors.diffuse,
        diffuse,
        "the drag edited the light"
    );
    // Three seconds of the pointer moving down the panel, a step every quarter second.
    for i in 1..=12 {
        harness.hover_at(to + egui::vec2(0.0, 6.0 * i as f32));
        harness.step();
        assert_eq!(
            refined(&harness),
            0,
            "refined while the pointer moved (step {i})"
        );
    }
    super::step_until(
        &mut harness,
        std::time::Duration::from_mins(1),
        "refinement once the pointer rests",
        |h| refined(h) >= 8,
    );
    // A smoke run timing the window's parts holds it (their frames show the last frame).
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .refine_held = true;
    super::slide(&mut harness, "Diffuse intensity", 0.5);
    for _ in 0..6 {
        harness.step();
    }
    assert_eq!(refined(&harness), 0, "refined while held");
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .refine_held = false;
    super::step_until(
        &mut harness,
        std::time::Duration::from_mins(1),
        "refinement once no longer held",
        |h| refined(h) >= 8,
    );
}

#[test]
fn a_box_select_keeps_the_full_frame() {
    let Some(mut harness) = editor() else { return };
    harness
        .state_mut()
        .apply(Action::SetMouseScheme(lightlab::app::MouseScheme::Blender));
    harness.run();
    let rect = viewport_rect(&harness);
    let from = rect.left_top() + egui::vec2(40.0, 80.0);
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    harness.hover_at(from);
    harness.step();
    harness.event(button(from, true));
    harness.step();
    for i in 1..=4 {
        harness.event(egui::Event::PointerMoved(
            from + egui::vec2(30.0, 20.0) * i as f32,
        ));
        harness.step();
        let v = harness.state().viewport().expect("viewport");
        assert!(!v.showing_reduced(), "a box select changes nothing in view");
    }
    harness.event(button(from + egui::vec2(120.0, 80.0), false));
    harness.run();
}

#[test]
fn a_saved_preset_with_a_light_added_says_what_it_holds() {
    let dir = scratch("description");
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("+ Point light").click();
    harness.run();
    let path = dir.join("five.ron");
    harness.state_mut().save_to(&path);
    harness.run();
    let text = std::fs::read_to_string(&path).expect("saved");
    assert!(text.contains("5 point lights"), "{text}");
    assert!(!text.contains("four point lights"), "{text}");
    // A description the user wrote stays as written.
    let mut scene = harness.state().scene().clone();
    scene.description = "My lamp study.".to_owned();
    harness.state_mut().apply(Action::Edit(Box::new(scene)));
    harness.get_by_label("+ Point light").click();
    harness.run();
    harness.state_mut().save_to(&path);
    harness.run();
    let text = std::fs::read_to_string(&path).expect("saved");
    assert!(text.contains("My lamp study."), "{text}");
}
