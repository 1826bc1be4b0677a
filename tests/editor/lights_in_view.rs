//! Lights in the viewport: a click on a light's cube selects it, new lights appear where the
//! view looks, "Move to view" and "Frame selected" (F).

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DVec3;
use lightlab::app::LightlabApp;
use lightlab::app::panels::lights::Selection;
use lightlab::app::picking::View;

use super::{editor, frame, pointer_button, select};

fn viewport_rect(harness: &Harness<'_, LightlabApp>) -> egui::Rect {
    harness
        .state()
        .viewport()
        .and_then(|v| v.shown_rect)
        .expect("the viewport was shown")
}

fn click(harness: &mut Harness<'_, LightlabApp>, pos: egui::Pos2) {
    harness.hover_at(pos);
    harness.step();
    harness.event(pointer_button(pos, egui::PointerButton::Primary, true));
    harness.step();
    harness.event(pointer_button(pos, egui::PointerButton::Primary, false));
    harness.run();
}

fn v3(p: [f32; 3]) -> DVec3 {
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
        assert_eq!(harness.state().document().selection(), Selection::Point(i));
        picked += 1;
    }
    assert_eq!(picked, 2, "the two lamps in front were clicked");
    // A lamp behind a container is not picked through it: point light 3 sits behind the
    // first container, right at the view's centre.
    select(&mut harness, "Point light 0");
    click(&mut harness, rect.center());
    assert_eq!(harness.state().document().selection(), Selection::Point(0));
    // Empty space selects nothing new.
    let before = harness.state().document().selection();
    click(&mut harness, rect.left_top() + egui::vec2(15.0, 60.0));
    assert_eq!(harness.state().document().selection(), before);
}

#[test]
fn new_lights_appear_where_the_view_looks() {
    let Some(mut harness) = editor() else { return };
    let rect = viewport_rect(&harness);
    harness.get_by_label("+ Point light").click();
    harness.run();
    let scene = harness.state().render_scene();
    let eye = scene.camera.basis_f64().eye;
    let lamp = v3(scene.point_lights.last().expect("added").position);
    let ahead = (lamp - eye).dot(scene.camera.basis_f64().front);
    assert!(ahead > 0.1 && ahead <= 2.0 + 1e-6, "{ahead} units ahead");
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let on_screen = view.project(lamp).expect("in front");
    assert!(on_screen.distance(rect.center()) < 2.0, "{on_screen:?}");

    // A new spotlight is aimed at the surface under the view's centre: soloed, it lights it.
    harness.get_by_label("+ Spotlight").click();
    harness.run();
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
