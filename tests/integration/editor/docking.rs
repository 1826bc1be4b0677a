//! The tools dock: Compare, Quality, Shader and Messages open as tabs below the viewport
//! (not over the panels), close with their tab, and the Compare split line and its Cancel
//! do what a user presses them for.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lightlab::app::{Action, CameraMode, LightlabApp};

use super::editor;
use super::lights_in_view::{click, drag, viewport_rect};

/// A tab's title, the widget a user grabs or clicks.
fn tab(harness: &Harness<'_, LightlabApp>, title: &str) -> egui::Rect {
    harness.get_by_label(title).rect()
}

#[test]
fn tools_open_as_tabs_below_the_viewport_and_close_with_their_tab() {
    let Some(mut harness) = editor() else { return };
    let full = viewport_rect(&harness);
    let panels = harness.get_by_label("Material").rect();
    harness.get_by_label("Quality…").click();
    harness.run();
    let quality = tab(&harness, "Quality");
    let viewport = viewport_rect(&harness);
    assert!(
        quality.top() >= viewport.bottom() - 1.0,
        "the tab {quality:?} is below the viewport {viewport:?}"
    );
    assert!(viewport.height() < full.height() && viewport.width() == full.width());
    assert!(
        quality.right() <= panels.left(),
        "nothing over the right panel"
    );
    harness.get_by_label("Run the quick report");
    // A second tool joins the first's group.
    harness.get_by_label("Compare…").click();
    harness.run();
    let compare = tab(&harness, "Compare");
    assert!((compare.top() - tab(&harness, "Quality").top()).abs() < 1.0);
    harness.get_by_label("Hold as A");
    // Its tab's close button (the cross at the tab's right end) closes the tool.
    let cross = egui::pos2(compare.right() - 10.0, compare.center().y);
    click(&mut harness, cross);
    assert!(
        !harness.state().editor().windows().compare,
        "Compare closed"
    );
    assert!(harness.query_by_label("Hold as A").is_none());
    assert!(harness.state().editor().windows().quality);
    // The menu closes what it opened: the viewport has its height back.
    harness
        .state_mut()
        .apply(Action::Show(lightlab::app::Window::Quality, false));
    harness.run();
    harness.run();
    assert_eq!(viewport_rect(&harness), full);
}

/// An editor in orbit mode (a left-drag elsewhere orbits) holding its frame as A, shown
/// split, as a user gets there: Compare…, then Hold as A.
fn split_in_orbit() -> Option<Harness<'static, LightlabApp>> {
    let mut harness = editor()?;
    harness
        .state_mut()
        .apply(Action::SetCameraMode(CameraMode::Orbit));
    harness.get_by_label("Compare…").click();
    harness.run();
    harness.get_by_label("Hold as A").click();
    harness.run();
    Some(harness)
}

/// Split mode: pressing on the split line (not its handle) and moving 160 points moves it
/// 160 points, and the view stays, in orbit mode where a left-drag elsewhere orbits.
#[test]
fn the_split_line_follows_a_160_point_drag() {
    let Some(mut harness) = split_in_orbit() else {
        return;
    };
    let rect = viewport_rect(&harness);
    let camera = harness.state().render_scene().camera;
    let x =
        |h: &Harness<'_, LightlabApp>| rect.left() + h.state().comparison().split * rect.width();
    let before = x(&harness);
    let from = egui::pos2(before, rect.center().y + 80.0);
    drag(
        &mut harness,
        from,
        egui::vec2(160.0, 0.0),
        egui::Modifiers::NONE,
    );
    let after = x(&harness);
    assert!(
        (after - before - 160.0).abs() <= 2.0,
        "the line moved {} points",
        after - before
    );
    assert_eq!(
        harness.state().render_scene().camera,
        camera,
        "the view stays"
    );
    // Its handle at mid-height grabs it too.
    drag(
        &mut harness,
        egui::pos2(after + 6.0, rect.center().y),
        egui::vec2(-100.0, 0.0),
        egui::Modifiers::NONE,
    );
    assert!((x(&harness) - (after - 100.0)).abs() <= 2.0);
    assert_eq!(harness.state().render_scene().camera, camera);
    // A new A in the place of the old one keeps the line where the user put it.
    let split = harness.state().comparison().split;
    harness.get_by_label("Hold as A").click();
    harness.run();
    assert_eq!(harness.state().comparison().split, split);
    // G with the pointer resting on the line's handle still grabs the selected light.
    super::select(&mut harness, "Point light 0");
    let before = harness.state().scene().point_lights[0].position;
    let handle = egui::pos2(x(&harness), rect.center().y);
    harness.hover_at(handle);
    harness.run();
    harness.key_press(egui::Key::G);
    harness.run();
    harness.hover_at(handle + egui::vec2(30.0, 0.0));
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    assert_ne!(harness.state().scene().point_lights[0].position, before);
}

/// In the default view the split line's handle lies over Point light 3's icon (both at the
/// view's centre): pressing the handle and dragging moves the line, never the light, and a
/// press on the line lower down never orbits the camera.
#[test]
fn the_split_handle_over_a_lights_icon_moves_the_line_not_the_light() {
    let Some(mut harness) = split_in_orbit() else {
        return;
    };
    let rect = viewport_rect(&harness);
    let handle = harness.get_by_label("A | B split").rect();
    let lights = harness.state().scene().point_lights.clone();
    let camera = harness.state().render_scene().camera;
    let split = harness.state().comparison().split;
    drag(
        &mut harness,
        egui::pos2(handle.center().x, rect.center().y),
        egui::vec2(120.0, 0.0),
        egui::Modifiers::NONE,
    );
    assert_eq!(
        harness.state().scene().point_lights,
        lights,
        "no light moved"
    );
    assert!(harness.state().comparison().split > split, "the line moved");
    let x = rect.left() + harness.state().comparison().split * rect.width();
    drag(
        &mut harness,
        egui::pos2(x, rect.bottom() - 60.0),
        egui::vec2(-80.0, -40.0),
        egui::Modifiers::NONE,
    );
    assert_eq!(harness.state().render_scene().camera, camera, "no orbit");
    assert_eq!(harness.state().scene().point_lights, lights);
}

/// A finished reference as A, "A = f64 reference" again, Cancel at once: the new job stops,
/// the finished reference and its figures stay, the tool stays open. With nothing running,
/// Cancel is there (nothing below it moves) but does nothing.
#[test]
fn cancel_stops_the_running_reference_and_nothing_else() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("Compare…").click();
    harness.run();
    harness.get_by_label("A = f64 reference").click();
    harness.run();
    super::wait_for_reference(&mut harness, true);
    let image = harness
        .state()
        .comparison()
        .a
        .as_ref()
        .expect("A")
        .image
        .clone();
    assert!(harness.state().comparison().figures.is_some());
    let cancel = harness.get_by_label("Cancel").rect();
    harness.get_by_label("A = f64 reference").click();
    harness.run();
    assert!(
        harness.state().comparison().progress().is_some(),
        "a new job"
    );
    assert_eq!(
        harness.get_by_label("Cancel").rect(),
        cancel,
        "Cancel stayed put"
    );
    harness.get_by_label("Cancel").click();
    harness.run();
    let c = harness.state().comparison();
    assert!(c.progress().is_none(), "the job stopped");
    assert_eq!(c.a.as_ref().map(|a| &a.image), Some(&image), "A stays");
    assert!(c.figures.is_some(), "its figures stay");
    assert!(
        harness.state().editor().windows().compare,
        "the tool stays open"
    );
    // Nothing running: a click on Cancel changes nothing.
    harness.get_by_label("Cancel").click();
    harness.run();
    let c = harness.state().comparison();
    assert_eq!(c.a.as_ref().map(|a| &a.image), Some(&image));
    assert!(harness.state().editor().windows().compare);
}
