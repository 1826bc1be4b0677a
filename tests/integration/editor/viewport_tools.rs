//! The viewport's tools as a user of Blender or Godot reaches for them: light icons that a
//! press selects and drags (never the view), box select, R to turn a light's direction, and
//! a light near the eye that is no wall.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DVec3;
use lightlab::app::viewport::icons;
use lightlab::app::viewport::picking::View;
use lightlab::app::{Action, CameraMode, LightId, LightlabApp, MouseScheme};

use super::editor;
use super::lights_in_view::{drag, v3, viewport_rect};

/// Where `light`'s icon is drawn now.
fn icon_of(harness: &Harness<'_, LightlabApp>, light: LightId) -> egui::Pos2 {
    let scene = harness.state().render_scene();
    let view = View {
        camera: &scene.camera,
        rect: viewport_rect(harness),
    };
    icons::icons(&view, &scene)
        .into_iter()
        .find(|i| i.light == light)
        .map(|i| i.at)
        .expect("the light has an icon in view")
}

/// Two lamps between the eye and the first container, where nothing hides them.
fn two_lamps_ahead(harness: &mut Harness<'_, LightlabApp>) {
    let mut edited = harness.state().scene().clone();
    edited.point_lights[0].position = [-0.4, 0.25, 1.5];
    edited.point_lights[1].position = [0.35, -0.2, 1.8];
    harness.state_mut().apply(Action::Edit(Box::new(edited)));
    harness.run();
}

/// In orbit mode with the Classic scheme a left-drag turns the view, but one that starts on a
/// light's icon selects that light and moves it in the plane facing the view by the pointer's
/// distance there; the view stays, and the move is one undo step.
#[test]
fn a_press_on_a_lights_icon_selects_and_moves_it_not_the_view() {
    let Some(mut harness) = editor() else { return };
    two_lamps_ahead(&mut harness);
    harness.get_by_label("Orbit").click();
    harness.run();
    super::select(&mut harness, "Sun");
    let before = harness.state().scene().clone();
    let camera = harness.state().render_scene().camera;
    let rect = viewport_rect(&harness);
    let at = icon_of(&harness, LightId::Point(1));
    drag(
        &mut harness,
        at,
        egui::vec2(40.0, -30.0),
        egui::Modifiers::NONE,
    );
    assert_eq!(
        harness.state().document().selection().active(),
        Some(LightId::Point(1)),
        "the pressed light is selected"
    );
    assert_eq!(
        harness.state().render_scene().camera,
        camera,
        "the view stays"
    );
    let b = camera.basis_f64();
    let was = v3(before.point_lights[1].position);
    let moved = v3(harness.state().scene().point_lights[1].position) - was;
    let depth = (was - b.eye).dot(b.front);
    let per_point = 2.0 * depth * (f64::from(camera.fov_deg) / 2.0).to_radians().tan()
        / f64::from(rect.height());
    assert!(
        (moved.dot(b.right) - 40.0 * per_point).abs() <= 0.03 * 40.0 * per_point,
        "{moved}"
    );
    assert!(
        (moved.dot(b.up) - 30.0 * per_point).abs() <= 0.03 * 30.0 * per_point,
        "{moved}"
    );
    assert!(moved.dot(b.front).abs() < 1e-4 * depth, "{moved}");
    assert_eq!(
        harness.state().scene().point_lights[0],
        before.point_lights[0]
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene(), &before, "one undo step");
    // The same drag on empty space orbits (the Classic scheme's left button).
    drag(
        &mut harness,
        rect.left_top() + egui::vec2(30.0, 200.0),
        egui::vec2(40.0, -30.0),
        egui::Modifiers::NONE,
    );
    assert_ne!(harness.state().render_scene().camera, camera);
}

/// In the Blender scheme a left-drag on empty space draws a box: releasing selects the
/// lights whose icons are inside; Shift adds to the selection; a box around nothing and Esc
/// during the drag change nothing. The view never moves.
#[test]
fn box_select_in_the_blender_scheme() {
    let Some(mut harness) = editor() else { return };
    // Two lamps low on the left, where no other light's icon is.
    let mut edited = harness.state().scene().clone();
    edited.point_lights[0].position = [-0.6, -0.5, 1.0];
    edited.point_lights[1].position = [-0.3, -0.2, 1.0];
    harness.state_mut().apply(Action::Edit(Box::new(edited)));
    harness
        .state_mut()
        .apply(Action::SetCameraMode(CameraMode::Orbit));
    harness
        .state_mut()
        .apply(Action::SetMouseScheme(MouseScheme::Blender));
    harness.run();
    super::select(&mut harness, "Sun");
    let camera = harness.state().render_scene().camera;
    let rect = viewport_rect(&harness);
    let (a, b) = (
        icon_of(&harness, LightId::Point(0)),
        icon_of(&harness, LightId::Point(1)),
    );
    // From beyond the lamps' cubes (a press on a cube takes its light).
    let scene = harness.state().render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let eye = scene.camera.basis_f64().eye;
    let margin = 10.0
        + (0..2)
            .map(|i| view.cube_radius((v3(scene.point_lights[i].position) - eye).length()))
            .fold(0.0, f32::max);
    let corner = egui::pos2(a.x.min(b.x) - margin, a.y.min(b.y) - margin);
    let span = egui::pos2(a.x.max(b.x) + margin, a.y.max(b.y) + margin) - corner;
    drag(&mut harness, corner, span, egui::Modifiers::NONE);
    let selection = harness.state().document().selection();
    let picked: Vec<_> = selection.iter().collect();
    assert!(
        picked.contains(&LightId::Point(0)) && picked.contains(&LightId::Point(1)),
        "{picked:?}"
    );
    assert_eq!(picked.len(), 2, "{picked:?}");
    assert_eq!(harness.state().render_scene().camera, camera);
    // Shift adds the sun's icon to it.
    let boxed = picked.len();
    let sun = icon_of(&harness, LightId::Sun);
    drag(
        &mut harness,
        sun - egui::vec2(20.0, 20.0),
        egui::vec2(40.0, 40.0),
        egui::Modifiers::SHIFT,
    );
    let now: Vec<_> = harness.state().document().selection().iter().collect();
    assert_eq!(now.len(), boxed + 1, "{now:?}");
    assert_eq!(now.last(), Some(&LightId::Sun), "{now:?}");
    // Esc during a box: nothing changes.
    let before = harness.state().document().selection().clone();
    let from = rect.left_top() + egui::vec2(10.0, 120.0);
    harness.hover_at(from);
    harness.step();
    harness.event(super::pointer_button(
        from,
        egui::PointerButton::Primary,
        true,
    ));
    harness.step();
    for i in 1..=4 {
        harness.event(egui::Event::PointerMoved(
            from + egui::vec2(15.0, 10.0) * i as f32,
        ));
        harness.step();
    }
    harness.key_press(egui::Key::Escape);
    harness.step();
    harness.event(super::pointer_button(
        from + egui::vec2(60.0, 40.0),
        egui::PointerButton::Primary,
        false,
    ));
    harness.run();
    assert_eq!(harness.state().document().selection(), &before);
    // A box around nothing changes nothing (as a click on empty space does not).
    drag(
        &mut harness,
        from,
        egui::vec2(30.0, 20.0),
        egui::Modifiers::NONE,
    );
    assert_eq!(harness.state().document().selection(), &before);
    assert_eq!(harness.state().render_scene().camera, camera);
}

/// R over the viewport, a typed "90" and Enter turn a new spotlight's direction by exactly
/// 90° about the view axis (the classic view looks along -z: (x, y, z) becomes (-y, x, z)),
/// as one undo step; R, Y, "-45", Esc turns the sun not at all.
#[test]
fn r_and_a_typed_angle_turn_a_spotlight_about_the_view_axis() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("+ Spotlight").click();
    harness.run();
    let before = harness.state().scene().clone();
    let spot = before.spot_lights.len() - 1;
    let rect = viewport_rect(&harness);
    harness.hover_at(rect.center() + egui::vec2(60.0, 80.0));
    harness.run();
    harness.key_press(egui::Key::R);
    harness.run();
    harness.event(egui::Event::Text("90".into()));
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    let d0 = v3(before.spot_lights[spot].direction);
    let d1 = v3(harness.state().scene().spot_lights[spot].direction);
    let expected = DVec3::new(-d0.y, d0.x, d0.z);
    assert!((d1 - expected).length() < 1e-6, "{d0} turned to {d1}");
    assert_eq!(
        harness.state().scene().spot_lights[spot].position,
        before.spot_lights[spot].position,
        "a turn moves nothing"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene(), &before, "one undo step");

    super::select(&mut harness, "Sun");
    let before = harness.state().scene().clone();
    harness.hover_at(rect.center());
    harness.run();
    harness.key_press(egui::Key::R);
    harness.run();
    harness.key_press(egui::Key::Y);
    harness.run();
    harness.event(egui::Event::Text("-45".into()));
    harness.run();
    assert_ne!(
        harness.state().scene(),
        &before,
        "the sun turns while typing"
    );
    harness.key_press(egui::Key::Escape);
    harness.run();
    assert_eq!(harness.state().scene(), &before, "Esc puts it back");
    // ...and leaves no step: the last one is still the added spotlight's.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().scene().spot_lights.len(),
        before.spot_lights.len() - 1
    );
}

/// A light moved to 0.3 units ahead of the eye would fill 80% of the frame's height with
/// its cube; the editor draws it at a quarter, and icons and gizmo stay over it.
#[test]
fn a_light_near_the_eye_is_not_a_wall() {
    let Some(mut harness) = editor() else { return };
    harness.state_mut().apply(Action::ShowHelpers(false));
    harness.run();
    let empty = super::frame(&harness);
    let mut edited = harness.state().scene().clone();
    edited.point_lights[0].position = [0.0, 0.0, 2.7];
    harness.state_mut().apply(Action::Edit(Box::new(edited)));
    harness.run();
    let near = super::frame(&harness);
    let covered = super::lights_in_view::newly_white(&empty, &near);
    let (w, h) = near.dimensions();
    // Its centre's square is a quarter of the height high; the face toward the eye, half
    // the cube nearer, a little more.
    let tan_half = (f64::from(harness.state().render_scene().camera.fov_deg) / 2.0)
        .to_radians()
        .tan();
    let size = 0.3 * 2.0 * tan_half * lightlab::render::shaders::gpu_types::NEAR_CUBE_SHARE;
    let face = size / (2.0 * tan_half * (0.3 - size / 2.0));
    let bound = face * face * f64::from(h) / f64::from(w);
    assert!(
        (covered - bound).abs() <= 0.1 * bound,
        "the cube covers {covered:.4} of the view, its face {bound:.4}"
    );
}

/// The ground grid: seen from beside and above, the world's x axis lies on the floor under
/// the scene (red, where no container hides it), in the window but never in the frame a
/// screenshot saves; View → Ground grid takes it away.
#[test]
fn the_ground_grid_lies_on_the_floor_and_not_in_screenshots() {
    let Some(mut harness) = editor() else { return };
    super::select(&mut harness, "Sun");
    let mut camera = harness.state().render_scene().camera;
    camera.position = [7.0, 1.0, 7.0];
    camera.yaw_deg = -135.0;
    camera.pitch_deg = -12.0;
    harness.state_mut().apply(Action::SetView(Box::new(camera)));
    harness.run();
    let scene = harness.state().render_scene();
    let rect = viewport_rect(&harness);
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let g = lightlab::app::viewport::grid::grid(&scene);
    let floor = g.floor;
    // Under the lowest container: a unit box turned any way reaches between half its side
    // and half its diagonal below its centre.
    let lowest = scene
        .objects
        .iter()
        .map(|o| f64::from(o.position[1]))
        .fold(f64::INFINITY, f64::min);
    assert!(
        floor <= lowest - 0.5 && floor >= lowest - 0.5 * 3f64.sqrt(),
        "the floor at {floor} for a lowest container at {lowest}"
    );
    let containers = lightlab::raycast::Containers::of(&scene);
    let eye = scene.camera.basis_f64().eye;
    let half = f64::from(lightlab::app::viewport::grid::HALF_LINES) * g.spacing;
    let points: Vec<egui::Pos2> = (0..=40)
        .map(|k| g.centre[0] - half + 2.0 * half * f64::from(k) / 40.0)
        .map(|x| DVec3::new(x, floor, 0.0))
        .filter(|p| !containers.hides(eye, *p, 0.05))
        .filter_map(|p| view.project(p))
        .filter(|at| rect.shrink(20.0).contains(*at))
        .collect();
    assert!(
        points.len() >= 8,
        "{} points of the x axis in view",
        points.len()
    );
    let ppp = harness.ctx.pixels_per_point();
    let red = |p: &image::Rgba<u8>| p.0[0] > 140 && p.0[1] < 110 && p.0[2] < 100;
    let shown = |img: &image::RgbaImage, at: egui::Pos2, origin: egui::Pos2| {
        super::shows_near(img, at, origin, ppp, red)
    };
    let window = harness.render().expect("the window renders");
    let frame = super::frame(&harness);
    let in_window = points
        .iter()
        .filter(|at| shown(&window, **at, egui::Pos2::ZERO))
        .count();
    let in_frame = points
        .iter()
        .filter(|at| shown(&frame, **at, rect.min))
        .count();
    assert!(
        in_window * 10 >= points.len() * 9,
        "{in_window} of {} on the axis",
        points.len()
    );
    assert_eq!(in_frame, 0, "the frame has no grid");
    harness.get_by_label("View").click();
    harness.run();
    harness.get_by_label("Ground grid").click();
    harness.run();
    assert!(!harness.state().editor().navigation().show_grid);
    let window = harness.render().expect("the window renders");
    let left = points
        .iter()
        .filter(|at| shown(&window, **at, egui::Pos2::ZERO))
        .count();
    assert_eq!(left, 0, "the grid is off");
}
