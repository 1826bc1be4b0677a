//! Objects from a user's steps: add a sphere where the view looks, see it, turn it into a
//! plane, undo each step, remove it; frame one; click one in the view, then move, turn, scale
//! and copy it with the keys.

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use lightlab::scene::Shape;

use super::{editor, frame};

/// The editor with the material-ball preset open (a sphere, a box and a plane).
fn material_ball() -> Option<egui_kittest::Harness<'static, lightlab::app::LightlabApp>> {
    let mut harness = editor()?;
    harness
        .state_mut()
        .apply(lightlab::app::Action::OpenBuiltin("material_ball"));
    harness.run();
    Some(harness)
}

fn changed_share(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let changed = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    changed as f64 / f64::from(a.width() * a.height())
}

#[test]
fn a_sphere_added_where_the_view_looks_shows_turns_into_a_plane_and_each_step_undoes() {
    let Some(mut harness) = editor() else { return };
    let classic = harness.state().scene().clone();
    let before = frame(&harness);
    harness.get_by_label("Add a sphere").click();
    harness.run();
    let scene = harness.state().scene().clone();
    assert_eq!(scene.objects.len(), classic.objects.len() + 1);
    let sphere = scene.objects.last().expect("the new object");
    assert_eq!(sphere.shape, Shape::SPHERE);
    // The view looks from (0, 0, 3) down −Z at the first container's face (z = 0.5): the
    // sphere (diameter 1) rests on it, its centre half a unit out.
    let centre = glam::Vec3::from(sphere.position);
    assert!(
        (centre - glam::Vec3::new(0.0, 0.0, 1.0)).length() < 1e-4,
        "{centre}"
    );
    // It fills the middle of the view: a quarter of the frame or more changed.
    let with_sphere = frame(&harness);
    let share = changed_share(&before, &with_sphere);
    assert!(
        share > 0.2,
        "only {:.1}% of the frame changed",
        share * 100.0
    );
    assert!(harness.query_by_label("Object 11: Sphere").is_some());

    // Its shape, picked in the editor below the list: a plane (seen edge-on from the eye's
    // height, so most of the sphere's pixels go back to what they were).
    // Below the list, where the user scrolls the panel to.
    harness
        .get_by_role_and_label(Role::ComboBox, "Shape")
        .scroll_to_me();
    harness.run();
    harness
        .get_by_role_and_label(Role::ComboBox, "Shape")
        .click();
    harness.run();
    harness.get_by_label("Plane").click();
    harness.run();
    assert_eq!(
        harness.state().scene().objects.last().map(|o| o.shape),
        Some(Shape::PLANE)
    );
    assert!(harness.query_by_label("Tiling x").is_some());
    let with_plane = frame(&harness);
    assert!(changed_share(&before, &with_plane) < share / 4.0);

    // One undo step each: the sphere again, then the classic scene.
    harness.state_mut().apply(lightlab::app::Action::Undo);
    harness.run();
    assert_eq!(
        harness.state().scene().objects.last().map(|o| o.shape),
        Some(Shape::SPHERE)
    );
    harness.state_mut().apply(lightlab::app::Action::Undo);
    harness.run();
    assert_eq!(harness.state().scene(), &classic);
    assert_eq!(frame(&harness), before);

    // Redo brings it back; Remove takes the picked one away (one step).
    harness.state_mut().apply(lightlab::app::Action::Redo);
    harness.run();
    harness.get_by_label("Object 11: Sphere").click();
    harness.run();
    harness.get_by_label("Remove the object").scroll_to_me();
    harness.run();
    harness.get_by_label("Remove the object").click();
    harness.run();
    assert_eq!(harness.state().scene().objects, classic.objects);
}

#[test]
fn frame_turns_the_view_to_the_picked_object_and_edits_nothing() {
    let Some(mut harness) = material_ball() else {
        return;
    };
    let scene = harness.state().scene().clone();
    harness.get_by_label("Object 2: Box").click();
    harness.run();
    harness.get_by_label("Frame the object").click();
    harness.run();
    let view = harness.state().editor().navigation().view.clone();
    let b = view.basis_f64();
    let box_centre = glam::DVec3::from(scene.objects[1].position.map(f64::from));
    let to = box_centre - b.eye;
    // Straight ahead, with its bounding sphere filling the view's height and a tenth more.
    assert!(
        to.normalize().dot(b.front) > (0.1_f64).to_radians().cos(),
        "{to} {}",
        b.front
    );
    // The box's half-diagonal.
    let radius = (glam::DVec3::from(scene.objects[1].scale.map(f64::from)) * 0.5).length();
    let want = 1.1 * radius / (f64::from(view.fov_deg) / 2.0).to_radians().sin();
    assert!(
        (to.length() - want).abs() < 1e-3,
        "{} against {want}",
        to.length()
    );
    assert!(!harness.state().is_dirty() && !harness.state().document().can_undo());
}

/// A keyboard transform as a user types it: `key` (with `modifiers`), then the lock key
/// `then`, then the number `typed`, then Enter.
fn keys(
    harness: &mut egui_kittest::Harness<'_, lightlab::app::LightlabApp>,
    modifiers: egui::Modifiers,
    key: egui::Key,
    then: Option<egui::Key>,
    typed: &str,
) {
    harness.key_press_modifiers(modifiers, key);
    harness.run();
    if let Some(k) = then {
        harness.key_press(k);
        harness.run();
    }
    harness.event(egui::Event::Text(typed.into()));
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
}

/// Blender's grammar on an object: a click on the sphere in the view picks it for the panel,
/// one on the box picks the box (picking is not an edit); G X 1 Enter moves it exactly one
/// unit along x; R Z 90 Enter turns it a quarter about z; Shift+S (S flies back in Fly mode)
/// 2 Enter doubles it; each one undo step. Shift+D copies it and grabs the copy.
#[test]
fn a_clicked_object_moves_turns_and_scales_by_typed_amounts_one_undo_step_each() {
    let Some(mut harness) = material_ball() else {
        return;
    };
    let before = harness.state().scene().clone();
    let scene = harness.state().render_scene();
    let rect = super::lights_in_view::viewport_rect(&harness);
    let view = lightlab::app::viewport::picking::View {
        camera: &scene.camera,
        rect,
    };
    // Where the user sees the sphere (object 1) and the box (object 2).
    let at = |i: usize| {
        view.project(glam::DVec3::from(before.objects[i].position.map(f64::from)))
            .expect("in view")
    };
    let (sphere, cube) = (at(0), at(1));
    super::lights_in_view::click(&mut harness, sphere);
    assert_eq!(harness.state().document().selection().object(), Some(0));
    let segments = |h: &egui_kittest::Harness<'_, lightlab::app::LightlabApp>| {
        h.query_all_by_label("Segments").count()
    };
    assert!(segments(&harness) > 0, "the sphere's editor shows");
    super::lights_in_view::click(&mut harness, cube);
    assert_eq!(harness.state().document().selection().object(), Some(1));
    assert_eq!(harness.state().document().selection().active(), None);
    assert_eq!(segments(&harness), 0, "the box's editor has no segments");
    assert!(!harness.state().is_dirty() && !harness.state().document().can_undo());
    let none = egui::Modifiers::NONE;
    keys(&mut harness, none, egui::Key::G, Some(egui::Key::X), "1");
    let was = before.objects[1].clone();
    let now = harness.state().scene().objects[1].clone();
    assert_eq!(now.position[0], was.position[0] + 1.0, "one unit along x");
    assert_eq!(now.position[1..], was.position[1..]);
    assert_eq!(
        harness.state().scene().objects[0],
        before.objects[0],
        "the sphere stays"
    );
    assert_eq!(harness.state().render_scene().camera, before.camera);

    let moved = harness.state().scene().clone();
    keys(&mut harness, none, egui::Key::R, Some(egui::Key::Z), "90");
    let turned = &harness.state().scene().objects[1];
    let x = turned.rotation_f64() * glam::DVec3::X;
    let want = glam::DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2) * was.rotation_f64();
    assert!(
        (x - want * glam::DVec3::X).length() < 1e-6,
        "{x} against {}",
        want * glam::DVec3::X
    );
    assert_eq!(
        turned.position, moved.objects[1].position,
        "about its centre"
    );

    let shift = egui::Modifiers::SHIFT;
    keys(&mut harness, shift, egui::Key::S, None, "2");
    let scaled = &harness.state().scene().objects[1];
    assert_eq!(scaled.scale, was.scale.map(|s| s * 2.0));
    assert_eq!(harness.state().scene().objects.len(), before.objects.len());

    // A scale by the pointer that Esc cancels leaves the object and the history as they were.
    let scaled = harness.state().scene().clone();
    harness.hover_at(cube + egui::vec2(10.0, 0.0));
    harness.run();
    harness.key_press_modifiers(shift, egui::Key::S);
    harness.run();
    harness.hover_at(cube + egui::vec2(40.0, 0.0));
    harness.run();
    assert_ne!(harness.state().scene(), &scaled, "the pointer scales it");
    harness.key_press(egui::Key::Escape);
    harness.run();
    assert_eq!(harness.state().scene(), &scaled, "Esc puts it back");

    for _ in 0..3 {
        harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
        harness.run();
    }
    assert_eq!(harness.state().scene(), &before, "three undo steps");
    assert!(!harness.state().document().can_undo());

    // Shift+D: a copy in its place, grabbed; the pointer takes it away, Enter leaves it.
    harness.hover_at(cube);
    harness.run();
    harness.key_press_modifiers(shift, egui::Key::D);
    harness.run();
    harness.hover_at(cube + egui::vec2(60.0, 0.0));
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    let scene = harness.state().scene();
    assert_eq!(scene.objects.len(), before.objects.len() + 1);
    assert_eq!(scene.objects[1], before.objects[1], "the original stays");
    let copy = scene.objects.last().expect("the copy");
    assert_ne!(copy.position, was.position, "the copy moved");
    assert_eq!((copy.shape, copy.scale), (was.shape, was.scale));
    assert_eq!(
        harness.state().document().selection().object(),
        Some(scene.objects.len() - 1)
    );
}

/// A file as the window system hands a dropped one to egui.
#[derive(Debug)]
struct Dropped(std::path::PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

fn drop_file(
    harness: &mut egui_kittest::Harness<'static, lightlab::app::LightlabApp>,
    path: &std::path::Path,
) {
    harness
        .input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(path.to_owned())));
}

/// Runs frames until the last object's model has loaded (or failed), at most 10 s.
fn until_loaded(harness: &mut egui_kittest::Harness<'static, lightlab::app::LightlabApp>) {
    for _ in 0..500 {
        harness.run();
        let Some(Shape::Model { file }) = harness.state().scene().objects.last().map(|o| o.shape)
        else {
            return;
        };
        if !matches!(file.status(), lightlab::models::Status::Loading) {
            harness.run();
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[test]
fn a_dropped_model_stands_in_view_a_missing_one_keeps_its_place_and_each_undoes() {
    let Some(mut harness) = editor() else { return };
    let classic = harness.state().scene().clone();
    let before = frame(&harness);
    let dir = super::scratch("dropped_model");
    let torus = dir.join("torus.glb");
    std::fs::write(&torus, lightlab::models::samples::torus_glb(48, 24)).expect("the model");
    drop_file(&mut harness, &torus);
    until_loaded(&mut harness);
    let scene = harness.state().scene().clone();
    assert_eq!(scene.objects.len(), classic.objects.len() + 1);
    let model = scene.objects.last().expect("the model");
    // Where the view's centre meets the first container's face (z = 0.5), beside it.
    assert!(model.position[2] > 0.5, "{:?}", model.position);
    let shown = frame(&harness);
    let share = changed_share(&before, &shown);
    assert!(
        share > 0.1,
        "only {:.1}% of the frame changed",
        share * 100.0
    );
    // It is picked: its list row, its file and its mesh in the panel.
    assert!(harness.query_by_label("Object 11: torus.glb").is_some());
    assert!(harness.query_by_label("torus.glb").is_some());
    assert!(
        harness
            .query_by_label("2304 triangles, 1225 vertices")
            .is_some()
    );

    // A file that is not there: the object is added all the same, listed as missing, drawn
    // as nothing; the frame is the torus's.
    drop_file(&mut harness, &dir.join("gone.obj"));
    until_loaded(&mut harness);
    assert_eq!(
        harness.state().scene().objects.len(),
        classic.objects.len() + 2
    );
    assert!(
        harness
            .query_by_label("Object 12: gone.obj (missing)")
            .is_some()
    );
    assert!(harness.query_by_label("missing").is_some());
    assert_eq!(frame(&harness), shown);

    // One undo step each.
    harness.state_mut().apply(lightlab::app::Action::Undo);
    harness.run();
    assert_eq!(harness.state().scene(), &scene);
    harness.state_mut().apply(lightlab::app::Action::Undo);
    harness.run();
    assert_eq!(harness.state().scene(), &classic);
    assert_eq!(frame(&harness), before);
}
