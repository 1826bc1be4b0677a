//! Lights in the viewport: a click on a light's cube selects it, new lights appear where the
//! view looks, "Move to view" and "Frame selected" (F).

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DVec3;
use lightlab::app::LightId;
use lightlab::app::LightlabApp;
use lightlab::app::viewport::picking::View;

use super::{editor, editor_sharp, frame, pointer_button, select};

pub(super) fn viewport_rect(harness: &Harness<'_, LightlabApp>) -> egui::Rect {
    harness
        .state()
        .viewport()
        .and_then(|v| v.shown_rect)
        .expect("the viewport was shown")
}

pub(super) fn click(harness: &mut Harness<'_, LightlabApp>, pos: egui::Pos2) {
    harness.hover_at(pos);
    harness.step();
    harness.event(pointer_button(pos, egui::PointerButton::Primary, true));
    harness.step();
    harness.event(pointer_button(pos, egui::PointerButton::Primary, false));
    harness.run();
}

pub(super) fn v3(p: [f32; 3]) -> DVec3 {
    DVec3::from(p.map(f64::from))
}

#[test]
fn clicking_a_lights_cube_selects_it() {
    let Some(mut harness) = editor() else { return };
    // Two lamps between the eye (0, 0, 3) and the first container; the others stay where
    // the classic scene has them (behind containers or off screen from here).
    let mut edited = harness.state().scene().clone();
    edited.point_lights[0].position = [-0.25, 0.2, 1.5];
    edited.point_lights[1].position = [0.3, -0.15, 1.8];
    harness
        .state_mut()
        .apply(lightlab::app::Action::Edit(Box::new(edited)));
    harness.run();
    let rect = viewport_rect(&harness);
    let scene = harness.state().render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let image = frame(&harness);
    let ppp = harness.ctx.pixels_per_point();
    // Every point light on screen: its projected centre shows its cube (flat white), and a
    // click there selects it.
    let cubes = scene.light_cubes();
    let mut picked = 0;
    for (i, light) in scene.point_lights.iter().enumerate() {
        let Some(pos) = view.project(v3(light.position)) else {
            continue;
        };
        if !rect.shrink(10.0).contains(pos) {
            continue;
        }
        let px = ((pos - rect.min) * ppp).floor();
        let texel = image.get_pixel(px.x as u32, px.y as u32);
        let (_, colour) = cubes[i];
        let shows_cube = texel.0[..3]
            .iter()
            .zip(colour)
            .all(|(&t, c)| (f32::from(t) - c.clamp(0.0, 1.0) * 255.0).abs() <= 3.0);
        if !shows_cube {
            // Behind a container: not pickable, and not what this test looks at.
            continue;
        }
        click(&mut harness, pos);
        assert_eq!(
            harness.state().document().selection().active(),
            Some(LightId::Point(i))
        );
        picked += 1;
    }
    assert_eq!(picked, 2, "the two lamps in front were clicked");
    // A lamp behind a container is picked by its icon (drawn faint over the container):
    // point light 3 sits behind the first container, right at the view's centre.
    select(&mut harness, "Point light 0");
    click(&mut harness, rect.center());
    assert_eq!(
        harness.state().document().selection().active(),
        Some(LightId::Point(3))
    );
    // Empty space (no object under it either: a click there would select that object)
    // selects nothing new.
    let before = harness.state().document().selection().clone();
    let empty = (0..20)
        .map(|k| rect.left_top() + egui::vec2(15.0, 15.0 + 20.0 * k as f32))
        .find(|&p| view.surface_under(&scene, p).is_none())
        .expect("empty space down the viewport's left edge");
    click(&mut harness, empty);
    assert_eq!(harness.state().document().selection(), &before);
}

/// The share of the viewport's pixels that show a light cube's flat white in `after` and
/// did not in `before`: what a new light's cube hides.
pub(super) fn newly_white(before: &image::RgbaImage, after: &image::RgbaImage) -> f64 {
    let white = |p: &image::Rgba<u8>| p.0[..3].iter().all(|&c| c >= 252);
    let covered = before
        .pixels()
        .zip(after.pixels())
        .filter(|(b, a)| white(a) && !white(b))
        .count();
    covered as f64 / f64::from(after.width() * after.height())
}

#[test]
fn new_lights_appear_where_the_view_looks() {
    let Some(mut harness) = editor() else { return };
    let rect = viewport_rect(&harness);
    harness
        .state_mut()
        .apply(lightlab::app::Action::ShowHelpers(false));
    harness.run();
    let empty = frame(&harness);
    harness.get_by_label("+ Point light").click();
    harness.run();
    let scene = harness.state().render_scene();
    let b = scene.camera.basis_f64();
    let lamp = v3(scene.point_lights.last().expect("added").position);
    let ahead = (lamp - b.eye).dot(b.front);
    let (t, _) = lightlab::raycast::first_container_surface(&scene, b.eye, b.front)
        .expect("the classic view looks at a container");
    assert!(
        ahead >= 0.1 * t && ahead < t,
        "{ahead} units ahead, the surface {t}"
    );
    let view = View {
        camera: &scene.camera,
        rect,
    };
    // Up and to the right of the view's centre, off what the view looks at but near it.
    let on_screen = view.project(lamp).expect("in front");
    let off = on_screen - rect.center();
    assert!(
        off.x > 10.0 && off.y < -10.0 && off.length() < 0.4 * rect.height(),
        "{on_screen:?} from the centre {:?}",
        rect.center()
    );
    // Its cube is no wall: it hides a small part of the view.
    let with_point = frame(&harness);
    let hidden = newly_white(&empty, &with_point);
    assert!(
        hidden < 0.03,
        "the new point light's cube hides {hidden:.3} of the view"
    );

    // A new spotlight is aimed at the surface under the view's centre: soloed, it lights it.
    harness.get_by_label("+ Spotlight").click();
    harness.run();
    let hidden = newly_white(&with_point, &frame(&harness));
    assert!(
        hidden < 0.03,
        "the new spotlight's cube hides {hidden:.3} of the view"
    );
    let scene = harness.state().render_scene();
    let spot = scene.spot_lights.last().expect("added");
    let target = view
        .surface_under(&scene, rect.center())
        .expect("a container ahead");
    let aim = (target - v3(spot.position)).normalize();
    assert!(aim.dot(v3(spot.direction).normalize()) > 0.999);
    harness.get_by_label("Solo").click();
    harness.run();
    let image = frame(&harness);
    let (w, h) = image.dimensions();
    let centre = image.get_pixel(w / 2, h / 2);
    assert!(
        centre.0[..3].iter().map(|&c| u32::from(c)).sum::<u32>() > 60,
        "the soloed spotlight lights the view's centre: {centre:?}"
    );
}

#[test]
fn move_to_view_and_frame_selected() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 2");
    harness.get_by_label("Frame selected").click();
    harness.run();
    let scene = harness.state().render_scene();
    let b = scene.camera.basis_f64();
    let lamp = v3(scene.point_lights[2].position);
    assert!(
        b.front.dot((lamp - b.eye).normalize()) > 0.9999,
        "the view faces the light"
    );
    // And it is in the middle third of the viewport, close enough to see.
    let rect = viewport_rect(&harness);
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let seen = view.project(lamp).expect("in front");
    let third = egui::Rect::from_center_size(rect.center(), rect.size() / 3.0);
    assert!(third.contains(seen), "{seen:?} outside {third:?}");
    assert!((lamp - b.eye).length() <= 8.0 + 1e-4);
    // F frames the selection too.
    select(&mut harness, "Point light 0");
    harness.key_press(egui::Key::F);
    harness.run();
    let scene = harness.state().render_scene();
    let b = scene.camera.basis_f64();
    let lamp = v3(scene.point_lights[0].position);
    assert!(b.front.dot((lamp - b.eye).normalize()) > 0.9999);
    // Move to view: the light goes to the eye; one undo brings it back.
    let before = harness.state().scene().point_lights[0].position;
    harness.get_by_label("Move to view").click();
    harness.run();
    let moved = v3(harness.state().scene().point_lights[0].position);
    assert!((moved - b.eye).length() < 1e-5, "{moved} vs {}", b.eye);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().point_lights[0].position, before);
}

/// Where world point `p` lands in the window (points), by the pinhole model of the camera.
pub(super) fn pinhole(camera: &lightlab::scene::Camera, rect: egui::Rect, p: DVec3) -> egui::Pos2 {
    let eye = v3(camera.position);
    let yaw = f64::from(camera.yaw_deg).to_radians();
    let pitch = f64::from(camera.pitch_deg).to_radians();
    let front = DVec3::new(
        yaw.cos() * pitch.cos(),
        pitch.sin(),
        yaw.sin() * pitch.cos(),
    );
    let right = front.cross(DVec3::Y).normalize();
    let up = right.cross(front);
    let rel = p - eye;
    let z = rel.dot(front);
    let f = 1.0 / (f64::from(camera.fov_deg).to_radians() / 2.0).tan();
    let aspect = f64::from(rect.width()) / f64::from(rect.height());
    let (x, y) = (rel.dot(right) / z * f / aspect, rel.dot(up) / z * f);
    egui::pos2(
        rect.center().x + (x as f32) * rect.width() / 2.0,
        rect.center().y - (y as f32) * rect.height() / 2.0,
    )
}

/// Point light 0 with F_att = 1/(1 + 20 d²) at (0, 0, 1.2), seen from (0, 0, 8), selected:
/// its half-distance sphere (F_att half its value at 1 unit) has a radius of 1.43, returned.
fn lamp_with_a_small_reach(harness: &mut Harness<'_, LightlabApp>) -> f64 {
    let mut edited = harness.state().scene().clone();
    let attenuation = lightlab::scene::Attenuation::new(1.0, 0.0, 20.0);
    edited.point_lights[0].position = [0.0, 0.0, 1.2];
    edited.point_lights[0].attenuation = attenuation;
    harness
        .state_mut()
        .apply(lightlab::app::Action::Edit(Box::new(edited)));
    let mut view = harness.state().render_scene().camera;
    view.position = [0.0, 0.0, 8.0];
    harness
        .state_mut()
        .apply(lightlab::app::Action::SetView(Box::new(view)));
    select(harness, "Point light 0");
    let half = lightlab::app::viewport::helpers::reach(&attenuation).half;
    assert!((half - (41.0_f64 / 20.0).sqrt()).abs() < 1e-5, "{half}");
    half
}

#[test]
fn the_selected_lights_range_sphere_is_drawn_where_it_is_and_not_in_screenshots() {
    let Some(mut harness) = editor_sharp() else {
        return;
    };
    let half = lamp_with_a_small_reach(&mut harness);
    let window = harness.render().expect("the window renders");
    let image = frame(&harness);
    let rect = viewport_rect(&harness);
    let ppp = harness.ctx.pixels_per_point();
    let camera = harness.state().render_scene().camera;
    // The outline of the half-distance sphere around (0, 0, 1.2) seen from the eye.
    let (centre, radius) = (DVec3::new(0.0, 0.0, 1.2), half);
    let eye = v3(camera.position);
    let to_eye = eye - centre;
    let d = to_eye.length();
    let ring_centre = centre + to_eye.normalize() * (radius * radius / d);
    let ring_radius = radius * (1.0 - (radius / d).powi(2)).sqrt();
    let helper = |p: &image::Rgba<u8>| p.0[0] > 180 && p.0[1] > 120 && p.0[1] < 230 && p.0[2] < 110;
    let near = |img: &image::RgbaImage, at: egui::Pos2, origin: egui::Pos2| {
        super::shows_near(img, at, origin, ppp, helper)
    };
    let (mut in_window, mut in_frame, mut samples) = (0, 0, 0);
    for k in 0..24 {
        let t = std::f64::consts::TAU * f64::from(k) / 24.0;
        let p = ring_centre + (DVec3::X * t.cos() + DVec3::Y * t.sin()) * ring_radius;
        let at = pinhole(&camera, rect, p);
        if !rect.shrink(4.0).contains(at) {
            continue;
        }
        samples += 1;
        in_window += usize::from(near(&window, at, egui::Pos2::ZERO));
        in_frame += usize::from(near(&image, at, rect.min));
    }
    assert!(samples >= 16, "{samples} outline samples in view");
    assert_eq!(
        in_window, samples,
        "the outline lies where the f64 projection says"
    );
    assert_eq!(
        in_frame, 0,
        "the frame (what screenshots save) has no helpers"
    );
    // Off in the View menu: the outline is gone.
    harness
        .state_mut()
        .apply(lightlab::app::Action::ShowHelpers(false));
    harness.run();
    let window = harness.render().expect("the window renders");
    let left = (0..24)
        .map(|k| {
            let t = std::f64::consts::TAU * f64::from(k) / 24.0;
            pinhole(
                &camera,
                rect,
                ring_centre + (DVec3::X * t.cos() + DVec3::Y * t.sin()) * ring_radius,
            )
        })
        .filter(|&at| rect.shrink(4.0).contains(at) && near(&window, at, egui::Pos2::ZERO))
        .count();
    assert_eq!(left, 0);

    // With another light selected its sphere is gone, until "…of every light" is on.
    harness
        .state_mut()
        .apply(lightlab::app::Action::ShowHelpers(true));
    select(&mut harness, "Point light 1");
    let count = |harness: &mut Harness<'_, LightlabApp>| {
        let window = harness.render().expect("the window renders");
        (0..24)
            .map(|k| {
                let t = std::f64::consts::TAU * f64::from(k) / 24.0;
                pinhole(
                    &camera,
                    rect,
                    ring_centre + (DVec3::X * t.cos() + DVec3::Y * t.sin()) * ring_radius,
                )
            })
            .filter(|&at| rect.shrink(4.0).contains(at) && near(&window, at, egui::Pos2::ZERO))
            .count()
    };
    assert_eq!(count(&mut harness), 0, "only the selected light's helpers");
    harness
        .state_mut()
        .apply(lightlab::app::Action::ShowAllHelpers(true));
    harness.run();
    assert_eq!(count(&mut harness), samples, "every light's helpers");
}

/// Presses at `from`, moves by `by` in five steps (with `modifiers`), releases.
pub(super) fn drag(
    harness: &mut Harness<'_, LightlabApp>,
    from: egui::Pos2,
    by: egui::Vec2,
    modifiers: egui::Modifiers,
) {
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers,
    };
    harness.hover_at(from);
    harness.step();
    harness.event(egui::Event::ModifiersChanged(modifiers));
    harness.event(button(from, true));
    harness.step();
    for i in 1..=5 {
        harness.event(egui::Event::PointerMoved(from + by * (i as f32 / 5.0)));
        harness.step();
    }
    harness.event(button(from + by, false));
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    harness.run();
}

/// Point light 0 put 2 units ahead of the eye (0, 0, 3) and selected: its position, the
/// viewport's rectangle and the scene as drawn.
fn lamp_ahead(
    harness: &mut Harness<'_, LightlabApp>,
) -> ([f32; 3], egui::Rect, lightlab::scene::Scene) {
    let mut edited = harness.state().scene().clone();
    edited.point_lights[0].position = [0.1, 0.1, 1.0];
    harness
        .state_mut()
        .apply(lightlab::app::Action::Edit(Box::new(edited)));
    select(harness, "Point light 0");
    let before = harness.state().scene().point_lights[0].position;
    (
        before,
        viewport_rect(harness),
        harness.state().render_scene(),
    )
}

#[test]
fn dragging_the_x_handle_moves_the_light_along_x_by_the_pointers_distance() {
    let Some(mut harness) = editor() else { return };
    let (before, rect, scene) = lamp_ahead(&mut harness);
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let target =
        lightlab::app::viewport::gizmo::target(&view, &scene, LightId::Point(0)).expect("a gizmo");
    let handles = lightlab::app::viewport::gizmo::handles_for(&view, &target).expect("in front");
    let (_, a, b) = handles[0];
    let grip = a + (b - a) * 0.7;
    let dx = 40.0;
    drag(
        &mut harness,
        grip,
        egui::vec2(dx, 0.0),
        egui::Modifiers::NONE,
    );
    let after = harness.state().scene().point_lights[0].position;
    // The camera looks down -z, so 40 points across the screen at depth 2 are
    // 40 · (2 · 2 · tan 22.5°) / height world units along x.
    let depth = 3.0 - 1.0;
    let expected =
        f64::from(dx) * 2.0 * depth * (22.5_f64).to_radians().tan() / f64::from(rect.height());
    let moved = f64::from(after[0] - before[0]);
    assert!(
        (moved - expected).abs() <= 0.03 * expected,
        "moved {moved}, the pointer {expected}"
    );
    assert_eq!((after[1], after[2]), (before[1], before[2]), "x only");
    // One drag, one undo step, back exactly.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().point_lights[0].position, before);
    // Ctrl snaps x to 0.25 units.
    drag(
        &mut harness,
        grip,
        egui::vec2(33.0, 0.0),
        egui::Modifiers::COMMAND,
    );
    let snapped = harness.state().scene().point_lights[0].position;
    let steps = f64::from(snapped[0]) / 0.25;
    assert!((steps - steps.round()).abs() < 1e-4, "{snapped:?}");
    assert!(snapped[0] > before[0]);
    assert_eq!((snapped[1], snapped[2]), (before[1], before[2]));
    // The camera did not move with either drag.
    assert_eq!(harness.state().render_scene().camera, scene.camera);
}

#[test]
fn the_aim_handle_turns_a_spotlight_toward_the_pointer_and_alt_click_aims_it() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("+ Spotlight").click();
    harness.run();
    let rect = viewport_rect(&harness);
    let scene = harness.state().render_scene();
    let i = scene.spot_lights.len() - 1;
    let selection = harness
        .state()
        .document()
        .selection()
        .active()
        .expect("selected");
    assert_eq!(selection, LightId::Spot(i));
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let apex = v3(scene.spot_lights[i].position);
    let d0 = v3(scene.spot_lights[i].direction).normalize();
    let target = lightlab::app::viewport::gizmo::target(&view, &scene, selection).expect("a gizmo");
    let handles = lightlab::app::viewport::gizmo::handles_for(&view, &target).expect("in front");
    let &(_, _, tip) = handles
        .iter()
        .find(|h| h.0 == lightlab::app::viewport::gizmo::AIM)
        .expect("an aim handle");
    let by = egui::vec2(60.0, -30.0);
    drag(&mut harness, tip, by, egui::Modifiers::NONE);
    let d1 = v3(harness.state().scene().spot_lights[i].direction).normalize();
    assert!(d1.dot(d0) < 0.999, "the light turned");
    // It points at the pointer: the line from the apex along the new direction crosses the
    // screen where the pointer let go.
    let depth = lightlab::app::viewport::gizmo::aim_depth(&view, apex, d0);
    let b = scene.camera.basis_f64();
    let k = (depth - (apex - b.eye).dot(b.front)) / d1.dot(b.front);
    let seen = view.project(apex + d1 * k).expect("in front");
    assert!(seen.distance(tip + by) < 1.0, "{seen:?} vs {:?}", tip + by);
    // One drag is one undo step.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    let back = v3(harness.state().scene().spot_lights[i].direction).normalize();
    assert!(back.dot(d0) > 1.0 - 1e-9);
    // Ctrl snaps azimuth and elevation to 5 degrees.
    drag(&mut harness, tip, by, egui::Modifiers::COMMAND);
    let d2 = v3(harness.state().scene().spot_lights[i].direction).normalize();
    let azimuth = d2.z.atan2(d2.x).to_degrees() / 5.0;
    let elevation = d2.y.asin().to_degrees() / 5.0;
    assert!((azimuth - azimuth.round()).abs() < 1e-3, "{azimuth}");
    assert!((elevation - elevation.round()).abs() < 1e-3, "{elevation}");
    // Alt+click on a container points the light at that spot.
    let target_at = rect.center() + egui::vec2(90.0, 60.0);
    let target = view
        .surface_under(&scene, target_at)
        .expect("a container there");
    harness.hover_at(target_at);
    harness.step();
    for pressed in [true, false] {
        harness.event(egui::Event::PointerButton {
            pos: target_at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::ALT,
        });
        harness.event(egui::Event::ModifiersChanged(if pressed {
            egui::Modifiers::ALT
        } else {
            egui::Modifiers::NONE
        }));
        harness.step();
    }
    harness.run();
    let d3 = v3(harness.state().scene().spot_lights[i].direction).normalize();
    assert!(d3.dot((target - apex).normalize()) > 0.9999, "{d3}");
}

#[test]
fn the_attenuation_views_legend_shows_the_frames_colours() {
    let Some(mut harness) = editor_sharp() else {
        return;
    };
    // One light whose F_att is 0.3 at every distance: every lit container shows the
    // legend's colour at its 0.3 tick.
    let mut edited = harness.state().scene().clone();
    edited.render.debug_view = lightlab::scene::DebugView::Attenuation;
    for (k, l) in edited.point_lights.iter_mut().enumerate() {
        l.enabled = k == 0;
    }
    for l in &mut edited.spot_lights {
        l.enabled = false;
    }
    edited.point_lights[0].attenuation = lightlab::scene::Attenuation::new(1.0 / 0.3, 0.0, 0.0);
    harness
        .state_mut()
        .apply(lightlab::app::Action::Edit(Box::new(edited)));
    harness
        .state_mut()
        .apply(lightlab::app::Action::ShowHelpers(false));
    harness.run();
    let scene = harness.state().render_scene();
    let rect = viewport_rect(&harness);
    let window = harness.render().expect("the window renders");
    let image = frame(&harness);
    let expected = lightlab::app::viewport::legend::colour_at(
        &scene,
        lightlab::app::viewport::legend::position(0.3),
    );
    let (w, h) = image.dimensions();
    let centre = image.get_pixel(w / 2, h / 2);
    let close = |p: &image::Rgba<u8>, c: egui::Color32| {
        p.0[..3]
            .iter()
            .zip([c.r(), c.g(), c.b()])
            .all(|(a, b)| a.abs_diff(b) <= 1)
    };
    assert!(close(centre, expected), "{centre:?} vs {expected:?}");
    // The bar shows that colour at the 0.3 tick, and blue and red at its ends.
    let ppp = harness.ctx.pixels_per_point();
    let bar = lightlab::app::viewport::legend::bar_rect(rect);
    assert!(bar.left() >= rect.right(), "beside the frame, not over it");
    let at = |t: f64| {
        let y = bar.bottom() - t as f32 * bar.height();
        let p = egui::pos2(bar.center().x, y.clamp(bar.top() + 1.0, bar.bottom() - 1.0)) * ppp;
        *window.get_pixel(p.x as u32, p.y as u32)
    };
    assert!(close(
        &at(lightlab::app::viewport::legend::position(0.3)),
        expected
    ));
    let top = at(1.0);
    let bottom = at(0.0);
    assert!(top.0[0] > 240 && top.0[2] < 15, "{top:?}");
    assert!(bottom.0[2] > 240 && bottom.0[0] < 15, "{bottom:?}");
    // Any other view: no legend.
    let mut full = harness.state().scene().clone();
    full.render.debug_view = lightlab::scene::DebugView::Full;
    harness
        .state_mut()
        .apply(lightlab::app::Action::Edit(Box::new(full)));
    harness.run();
    let window = harness.render().expect("the window renders");
    let p = egui::pos2(bar.center().x, bar.bottom() - 2.0) * ppp;
    let q = window.get_pixel(p.x as u32, p.y as u32);
    assert!(!(q.0[2] > 240 && q.0[0] < 15), "{q:?}");
}

#[test]
fn the_centre_ring_and_plane_squares_move_a_light_and_the_sun_handle_turns_the_sun() {
    let Some(mut harness) = editor() else { return };
    let (before, rect, scene) = lamp_ahead(&mut harness);
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let centre = view.project(v3(before)).expect("in front");
    drag(
        &mut harness,
        centre,
        egui::vec2(30.0, -20.0),
        egui::Modifiers::NONE,
    );
    let after = harness.state().scene().point_lights[0].position;
    // The view looks down -z from depth 2: z stays, x and y follow the pointer.
    let per_point = 2.0 * 2.0 * (22.5_f64).to_radians().tan() / f64::from(rect.height());
    assert!((after[2] - before[2]).abs() < 1e-5, "{after:?}");
    let (dx, dy) = (
        f64::from(after[0] - before[0]),
        f64::from(after[1] - before[1]),
    );
    assert!(
        (dx - 30.0 * per_point).abs() < 0.03 * 30.0 * per_point,
        "{dx}"
    );
    assert!(
        (dy - 20.0 * per_point).abs() < 0.03 * 20.0 * per_point,
        "{dy}"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().point_lights[0].position, before);

    // The xy square moves it in the plane z = 1: here the same as the view plane.
    let square = view
        .project(lightlab::app::viewport::gizmo::plane_handle(
            &view,
            v3(before),
            2,
        ))
        .expect("in front");
    drag(
        &mut harness,
        square,
        egui::vec2(-20.0, 15.0),
        egui::Modifiers::NONE,
    );
    let after = harness.state().scene().point_lights[0].position;
    assert_eq!(after[2], before[2], "z stays");
    let (dx, dy) = (
        f64::from(after[0] - before[0]),
        f64::from(after[1] - before[1]),
    );
    assert!(
        (dx + 20.0 * per_point).abs() < 0.03 * 20.0 * per_point,
        "{dx}"
    );
    assert!(
        (dy + 15.0 * per_point).abs() < 0.03 * 15.0 * per_point,
        "{dy}"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().point_lights[0].position, before);

    // The sun: its aim handle points it at the pointer.
    select(&mut harness, "Sun");
    let scene = harness.state().render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let t = lightlab::app::viewport::gizmo::target(&view, &scene, LightId::Sun).expect("a sun");
    assert!(!t.moves);
    let handles = lightlab::app::viewport::gizmo::handles_for(&view, &t).expect("in front");
    assert_eq!(handles.len(), 1, "only the aim handle");
    let (_, _, tip) = handles[0];
    let d0 = t.aim.expect("a direction");
    let by = egui::vec2(-50.0, 40.0);
    drag(&mut harness, tip, by, egui::Modifiers::NONE);
    let sun = harness
        .state()
        .scene()
        .directional_light
        .clone()
        .expect("a sun");
    let d1 = v3(sun.direction).normalize();
    assert!(d1.dot(d0) < 0.999, "the sun turned");
    let depth = lightlab::app::viewport::gizmo::aim_depth(&view, t.at, d0);
    let b = scene.camera.basis_f64();
    let k = (depth - (t.at - b.eye).dot(b.front)) / d1.dot(b.front);
    let seen = view.project(t.at + d1 * k).expect("in front");
    assert!(seen.distance(tip + by) < 1.0, "{seen:?} vs {:?}", tip + by);
}

/// The user's steps: select Point light 1, press F, press at the gizmo's centre (where the
/// light is drawn) and drag 40 points right and 30 up.
fn framed_point_light_1(harness: &mut Harness<'_, LightlabApp>) -> (egui::Pos2, DVec3) {
    select(harness, "Point light 1");
    harness.key_press(egui::Key::F);
    harness.run();
    let scene = harness.state().render_scene();
    let view = View {
        camera: &scene.camera,
        rect: viewport_rect(harness),
    };
    let lamp = v3(scene.point_lights[1].position);
    (view.project(lamp).expect("in front after F"), lamp)
}

#[test]
fn the_centre_of_the_gizmo_moves_the_light_in_the_plane_facing_the_view() {
    let Some(mut harness) = editor() else { return };
    let (centre, before) = framed_point_light_1(&mut harness);
    let rect = viewport_rect(&harness);
    assert!(rect.contains(centre));
    let camera = harness.state().render_scene().camera;
    drag(
        &mut harness,
        centre,
        egui::vec2(40.0, -30.0),
        egui::Modifiers::NONE,
    );
    let after = v3(harness.state().scene().point_lights[1].position);
    let b = camera.basis_f64();
    let depth = (before - b.eye).dot(b.front);
    let per_point = 2.0 * depth * (f64::from(camera.fov_deg) / 2.0).to_radians().tan()
        / f64::from(rect.height());
    let moved = after - before;
    let (right, up, ahead) = (moved.dot(b.right), moved.dot(b.up), moved.dot(b.front));
    assert!(
        (right - 40.0 * per_point).abs() <= 0.03 * 40.0 * per_point,
        "right {right}, the pointer {}",
        40.0 * per_point
    );
    assert!(
        (up - 30.0 * per_point).abs() <= 0.03 * 30.0 * per_point,
        "up {up}, the pointer {}",
        30.0 * per_point
    );
    assert!(ahead.abs() < 1e-4 * depth, "depth changed by {ahead}");
    assert_eq!(
        harness.state().render_scene().camera,
        camera,
        "the view stays"
    );
    // A press anywhere inside the drawn ring grabs it too (here 9 points off its centre,
    // where the light's cube may hide the very centre).
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(v3(harness.state().scene().point_lights[1].position), before);
    drag(
        &mut harness,
        centre + egui::vec2(7.2, 5.4),
        egui::vec2(-20.0, 0.0),
        egui::Modifiers::NONE,
    );
    let moved = v3(harness.state().scene().point_lights[1].position) - before;
    assert!(moved.dot(b.right) < -0.9 * 20.0 * per_point, "{moved}");
    assert!(moved.dot(b.up).abs() < 0.03 * 20.0 * per_point, "{moved}");
    assert!(moved.dot(b.front).abs() < 1e-4 * depth);
    assert_eq!(
        harness.state().render_scene().camera,
        camera,
        "the view stays"
    );
}

#[test]
fn escape_or_a_right_click_during_a_drag_puts_the_light_back_without_an_undo_step() {
    let Some(mut harness) = editor() else { return };
    let (centre, _) = framed_point_light_1(&mut harness);
    let before = harness.state().scene().clone();
    let camera = harness.state().render_scene().camera;
    for cancel in ["Escape", "right click"] {
        let button = |pos, pressed| egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        harness.hover_at(centre);
        harness.step();
        harness.event(button(centre, true));
        harness.step();
        for i in 1..=3 {
            harness.event(egui::Event::PointerMoved(
                centre + egui::vec2(12.0, 9.0) * i as f32,
            ));
            harness.step();
        }
        assert_ne!(
            harness.state().scene(),
            &before,
            "{cancel}: the drag moved it"
        );
        if cancel == "Escape" {
            harness.key_press(egui::Key::Escape);
        } else {
            let at = centre + egui::vec2(36.0, 27.0);
            harness.event(pointer_button(at, egui::PointerButton::Secondary, true));
            harness.step();
            harness.event(pointer_button(at, egui::PointerButton::Secondary, false));
        }
        harness.step();
        // Moving on with the button still down changes nothing.
        harness.event(egui::Event::PointerMoved(centre + egui::vec2(60.0, 45.0)));
        harness.step();
        harness.event(button(centre + egui::vec2(60.0, 45.0), false));
        harness.run();
        assert_eq!(harness.state().scene(), &before, "{cancel}: back exactly");
        assert!(
            !harness.state().document().can_undo(),
            "{cancel}: no undo step"
        );
        assert_eq!(
            harness.state().render_scene().camera,
            camera,
            "{cancel}: the view stays"
        );
    }
}

/// Blender's grammar: G, X, "0.5", Enter moves the selected light by exactly 0.5 along x,
/// in one undo step; G, a pointer move, Esc leaves it exactly where it was, with no step.
#[test]
fn g_x_a_typed_distance_and_enter_move_a_light_along_x() {
    let Some(mut harness) = editor() else { return };
    select(&mut harness, "Point light 0");
    let before = harness.state().scene().clone();
    let rect = viewport_rect(&harness);
    harness.hover_at(rect.center());
    harness.run();
    harness.key_press(egui::Key::G);
    harness.run();
    harness.key_press(egui::Key::X);
    harness.run();
    harness.event(egui::Event::Text("0.5".into()));
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    let (was, now) = (
        before.point_lights[0].position,
        harness.state().scene().point_lights[0].position,
    );
    let moved = f64::from(now[0]) - f64::from(was[0]);
    assert!((moved - 0.5).abs() < 1e-6, "moved {moved} along x");
    assert_eq!((now[1], now[2]), (was[1], was[2]), "along x only");
    assert_eq!(
        harness.state().render_scene().camera,
        before.camera,
        "the view stays"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene(), &before, "one undo step");
    assert!(!harness.state().document().can_undo());

    // G, the pointer moves (the light follows), Esc: back exactly, nothing to undo.
    harness.key_press(egui::Key::G);
    harness.run();
    harness.hover_at(rect.center() + egui::vec2(50.0, -20.0));
    harness.run();
    assert_ne!(
        harness.state().scene(),
        &before,
        "the light follows the pointer"
    );
    harness.key_press(egui::Key::Escape);
    harness.run();
    assert_eq!(harness.state().scene(), &before, "back exactly");
    assert!(!harness.state().document().can_undo(), "no undo step");

    // Shift+D: a copy, grabbed; Enter leaves it where the pointer took it.
    harness.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::D);
    harness.run();
    harness.hover_at(rect.center() + egui::vec2(-40.0, 0.0));
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    let scene = harness.state().scene();
    assert_eq!(scene.point_lights.len(), before.point_lights.len() + 1);
    assert_eq!(scene.point_lights[0].position, was, "the original stays");
    assert_ne!(scene.point_lights[1].position, was, "the copy moved");
}

/// The orientation widget: a click on its +x end looks from +x at the point the view looked
/// at (the classic view looks straight at the origin, 3 units away); "7" over the viewport
/// looks from the top; Ctrl+1 from the back.
#[test]
fn the_orientation_widget_and_the_number_keys_give_the_preset_views() {
    let Some(mut harness) = editor() else { return };
    let rect = viewport_rect(&harness);
    let before = harness.state().render_scene().camera;
    let b = before.basis_f64();
    let (pivot, t) = (DVec3::ZERO, 3.0);
    assert!((pivot - b.eye).normalize().dot(b.front) > 1.0 - 1e-9);
    let ends = lightlab::app::viewport::orientation::ends(rect, &before);
    let (_, plus_x, ..) = ends
        .iter()
        .find(|e| e.0 == lightlab::app::ViewFrom::PosX)
        .copied()
        .expect("an end for +x");
    click(&mut harness, plus_x);
    let after = harness.state().render_scene().camera.basis_f64();
    assert!(
        after.front.dot(-DVec3::X) > 0.9999,
        "looks along -x: {}",
        after.front
    );
    let to_pivot = pivot - after.eye;
    assert!((to_pivot.length() - t).abs() < 1e-4, "the same distance");
    assert!(
        to_pivot.normalize().dot(after.front) > 0.9999,
        "at the same point"
    );
    assert_eq!(
        harness.state().scene().camera,
        before,
        "navigation, not an edit"
    );

    harness.hover_at(rect.center());
    harness.run();
    harness.key_press(egui::Key::Num7);
    harness.run();
    let top = harness.state().render_scene().camera.basis_f64();
    assert!(
        top.front.dot(-DVec3::Y) > 0.999,
        "looks down: {}",
        top.front
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Num1);
    harness.run();
    let back = harness.state().render_scene().camera.basis_f64();
    assert!(
        back.front.dot(DVec3::Z) > 0.9999,
        "looks along +z: {}",
        back.front
    );
}

/// In the Blender scheme (chosen in the Camera section) the left button never moves the
/// view: a press beside a gizmo handle and a drag leave camera and light as they were; the
/// middle button orbits. In the Classic scheme the same drag orbits.
#[test]
fn in_the_blender_scheme_a_press_beside_a_handle_does_not_move_the_camera() {
    let Some(mut harness) = editor() else { return };
    harness.get_by_label("Orbit").click();
    harness.run();
    harness
        .get_by_role_and_label(egui::accesskit::Role::ComboBox, "Mouse")
        .click();
    harness.run();
    harness.get_by_label("Blender").click();
    harness.run();
    assert_eq!(
        harness.state().editor().navigation().control.scheme,
        lightlab::app::MouseScheme::Blender
    );
    let (before, rect, scene) = lamp_ahead(&mut harness);
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let target =
        lightlab::app::viewport::gizmo::target(&view, &scene, LightId::Point(0)).expect("a gizmo");
    let handles = lightlab::app::viewport::gizmo::handles_for(&view, &target).expect("in front");
    let (_, a, b) = handles[0];
    let along = (b - a).normalized();
    // Beyond the light's cube (a press on the cube takes the light), short of the tip.
    let eye = scene.camera.basis_f64().eye;
    let cube = view.cube_radius((v3(before) - eye).length());
    let f = ((cube + 6.0) / (b - a).length()).clamp(0.7, 0.85);
    let beside = a + (b - a) * f + egui::vec2(-along.y, along.x) * 9.0;
    let camera = harness.state().render_scene().camera;
    for offset in [6.0, 9.0] {
        let from = a + (b - a) * f + egui::vec2(-along.y, along.x) * offset;
        drag(
            &mut harness,
            from,
            egui::vec2(30.0, 25.0),
            egui::Modifiers::NONE,
        );
        assert_eq!(
            harness.state().render_scene().camera,
            camera,
            "{offset} px beside"
        );
        let now = harness.state().scene().point_lights[0].position;
        if offset < 7.0 {
            // 6 px is on the handle: it moved the light along x.
            assert!(now[0] != before[0] && now[1..] == before[1..], "{now:?}");
            harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
            harness.run();
        } else {
            // 9 px beside it is nothing.
            assert_eq!(now, before);
        }
    }
    // The middle button orbits.
    let button = egui::PointerButton::Middle;
    let to = super::press_and_move(&mut harness, button, beside, egui::vec2(40.0, 0.0), 5);
    harness.event(super::pointer_button(to, button, false));
    harness.run();
    assert_ne!(
        harness.state().render_scene().camera,
        camera,
        "the middle button orbits"
    );
    // Back to Classic: the same left drag beside the handle (where the orbit took it)
    // orbits.
    let camera = harness.state().render_scene().camera;
    harness
        .state_mut()
        .apply(lightlab::app::Action::SetMouseScheme(
            lightlab::app::MouseScheme::Classic,
        ));
    harness.run();
    let scene = harness.state().render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let target =
        lightlab::app::viewport::gizmo::target(&view, &scene, LightId::Point(0)).expect("a gizmo");
    let (_, a, b) =
        lightlab::app::viewport::gizmo::handles_for(&view, &target).expect("in front")[0];
    let along = (b - a).normalized();
    drag(
        &mut harness,
        a + (b - a) * f + egui::vec2(-along.y, along.x) * 9.0,
        egui::vec2(30.0, 25.0),
        egui::Modifiers::NONE,
    );
    assert_ne!(
        harness.state().render_scene().camera,
        camera,
        "Classic orbits with the left"
    );
}
