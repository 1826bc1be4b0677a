//! Materials from a user's steps, on the floor scene (ten containers sharing one material, a
//! floor with its own): click a container, change its diffuse map and see every container
//! change and the floor stay; give the floor a new material, drag it onto one container and
//! see only that one change, and onto another's row in the Objects list; undo each step. A
//! normal map on the floor: its relief, its strength and its convention, each undone.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lightlab::app::LightlabApp;
use lightlab::app::viewport::picking::View;
use lightlab::scene::{BuiltinTexture, Map};

use super::lights_in_view::{click, viewport_rect};
use super::{editor, frame};

/// Where the centre of pixel `i` of a `w`×`h` frame shown in `rect` is on the screen.
fn pixel_pos(rect: egui::Rect, i: usize, w: u32, h: u32) -> egui::Pos2 {
    let (x, y) = (i % w as usize, i / w as usize);
    rect.min
        + egui::vec2(
            (x as f32 + 0.5) / w as f32 * rect.width(),
            (y as f32 + 0.5) / h as f32 * rect.height(),
        )
}

/// Where the user sees the world point `p` in the viewport.
fn seen_at(harness: &Harness<'_, LightlabApp>, p: [f32; 3]) -> egui::Pos2 {
    let scene = harness.state().render_scene();
    let view = View {
        camera: &scene.camera,
        rect: viewport_rect(harness),
    };
    view.project(glam::DVec3::from(p.map(f64::from)))
        .expect("in view")
}

/// A drag with the primary button from `from` to `to`, in steps, as a hand makes it.
fn drag(harness: &mut Harness<'_, LightlabApp>, from: egui::Pos2, to: egui::Pos2) {
    harness.hover_at(from);
    harness.run();
    harness.drag_at(from);
    harness.run();
    for k in 1..=8 {
        harness.hover_at(from + (to - from) * (k as f32 / 8.0));
        harness.run();
    }
    harness.drop_at(to);
    harness.run();
}

/// For each pixel of the viewport's frame, the object drawn there (None: background),
/// found by the ray caster through the pixel's centre.
fn objects_at(harness: &Harness<'_, LightlabApp>, w: u32, h: u32) -> Vec<Option<usize>> {
    let scene = harness.state().render_scene();
    let rect = viewport_rect(harness);
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let eye = scene.camera.basis_f64().eye;
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let pos = pixel_pos(rect, (y * w + x) as usize, w, h);
            lightlab::raycast::first_container_hit(&scene, eye, view.ray(pos)).map(|(_, o)| o)
        })
        .collect()
}

/// Of the pixels well inside object `which` (all 8 neighbours show it too), how many
/// changed between `a` and `b`, and how many there are.
fn changed_inside(
    a: &image::RgbaImage,
    b: &image::RgbaImage,
    objects: &[Option<usize>],
    which: impl Fn(usize) -> bool,
) -> (usize, usize) {
    let (w, h) = (a.width() as usize, a.height() as usize);
    let inside = |x: usize, y: usize| {
        (y.saturating_sub(1)..=(y + 1).min(h - 1)).all(|yy| {
            (x.saturating_sub(1)..=(x + 1).min(w - 1))
                .all(|xx| objects[yy * w + xx].is_some_and(&which))
        })
    };
    let mut changed = 0;
    let mut total = 0;
    for y in 0..h {
        for x in 0..w {
            if inside(x, y) {
                total += 1;
                changed +=
                    usize::from(a.get_pixel(x as u32, y as u32) != b.get_pixel(x as u32, y as u32));
            }
        }
    }
    (changed, total)
}

/// The floor preset opened as from the Presets menu; its scene.
fn open_floor(harness: &mut Harness<'_, LightlabApp>) -> lightlab::scene::Scene {
    harness
        .state_mut()
        .apply(lightlab::app::Action::OpenBuiltin("floor"));
    harness.run();
    harness.state().scene().clone()
}

#[test]
fn a_map_changes_every_object_of_its_material_and_a_dragged_material_only_its_target() {
    let Some(mut harness) = editor() else { return };
    let scene = open_floor(&mut harness);
    let container = scene.material_index("container");
    let floor = scene.material_index("floor");
    assert_ne!(container, floor);
    let before = frame(&harness);
    let objects = objects_at(&harness, before.width(), before.height());
    let material_of = scene.object_materials();
    let uses = |m: usize| {
        let material_of = &material_of;
        move |o: usize| material_of[o] == m
    };

    // Click the first container where the user sees it: its material is the panel's.
    let rect = viewport_rect(&harness);
    let first = scene
        .objects
        .iter()
        .position(|o| o.material.is_empty())
        .expect("a box");
    let at = seen_at(&harness, scene.objects[first].position);
    click(&mut harness, at);
    assert_eq!(harness.state().document().selection().object(), Some(first));
    assert_eq!(harness.state().document().edited_material(), container);
    let boxes = scene.material_users(container);
    assert!(boxes > 1);
    let users = format!("{boxes} objects");
    assert!(
        harness.query_by_label(&users).is_some(),
        "the panel says {users}"
    );

    // Its diffuse map becomes the green circuit: every container changes, the floor not.
    harness.get_by_label("Diffuse built-in").click();
    harness.run();
    harness.get_by_label("Container (emission)").click();
    harness.run();
    let edited = harness.state().scene().clone();
    assert_eq!(
        edited.materials[container].diffuse_map,
        Map::Builtin(BuiltinTexture::ContainerEmission)
    );
    assert_eq!(edited.materials[floor], scene.materials[floor]);
    let after = frame(&harness);
    let (on_boxes, box_px) = changed_inside(&before, &after, &objects, uses(container));
    let (on_floor, floor_px) = changed_inside(&before, &after, &objects, uses(floor));
    assert!(box_px > 1000 && floor_px > 1000, "{box_px} {floor_px}");
    assert!(
        on_boxes * 10 > box_px * 9,
        "{on_boxes} of {box_px} container pixels changed"
    );
    assert_eq!(on_floor, 0, "of {floor_px} floor pixels");

    // The floor, clicked, gets a new material of its own (a copy: it looks the same).
    let floor_object = material_of
        .iter()
        .position(|&m| m == floor)
        .expect("a floor");
    let (w, h) = (before.width(), before.height());
    let floor_at = (0..objects.len())
        .find(|&i| objects[i] == Some(floor_object) && i % w as usize > 10)
        .map(|i| pixel_pos(rect, i, w, h))
        .expect("the floor shows");
    click(&mut harness, floor_at);
    assert_eq!(
        harness.state().document().selection().object(),
        Some(floor_object)
    );
    harness.get_by_label("New material").click();
    harness.run();
    let with_new = harness.state().scene().clone();
    assert_eq!(with_new.materials.len(), scene.materials.len() + 1);
    assert_eq!(with_new.objects[floor_object].material, "floor 2");
    assert_eq!(frame(&harness), after, "a copy looks the same");

    // Dragged from the panel onto the first container: that one takes it, no other.
    let handle = harness.get_by_label("Drag").rect().center();
    drag(&mut harness, handle, at);
    let dropped = harness.state().scene().clone();
    assert_eq!(only_changed(&with_new, &dropped), [first]);
    assert_eq!(dropped.objects[first].material, "floor 2");
    let on_one = frame(&harness);
    let (first_changed, first_px) = changed_inside(&after, &on_one, &objects, |o| o == first);
    let (others, others_px) = changed_inside(&after, &on_one, &objects, |o| {
        o != first && uses(container)(o)
    });
    assert!(
        first_changed * 10 > first_px * 9,
        "{first_changed} of {first_px}"
    );
    assert_eq!(others, 0, "of {others_px} other container pixels");

    // Or onto an object's row in the Objects list.
    let last = scene.objects.len() - 1;
    drag_onto_row(&mut harness, handle, &format!("Object {}: Box", last + 1));
    let listed = harness.state().scene().clone();
    assert_eq!(only_changed(&dropped, &listed), [last]);
    assert_eq!(listed.objects[last].material, "floor 2");

    // Each step undoes: the two drops, the new material, the map.
    for want in [&dropped, &with_new, &edited, &scene] {
        harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
        harness.run();
        assert_eq!(harness.state().scene(), want);
    }
    assert_eq!(frame(&harness), before);
}

/// A drag from `handle` onto the Objects list's row labelled `row` (scrolled to first).
fn drag_onto_row(harness: &mut Harness<'_, LightlabApp>, handle: egui::Pos2, row: &str) {
    harness.get_by_label(row).scroll_to_me();
    harness.run();
    let at = harness.get_by_label(row).rect().center();
    drag(harness, handle, at);
}

/// The objects of `b` that differ from those of `a` (both of one length).
fn only_changed(a: &lightlab::scene::Scene, b: &lightlab::scene::Scene) -> Vec<usize> {
    assert_eq!(a.materials, b.materials, "the materials stay");
    (0..a.objects.len())
        .filter(|&i| a.objects[i] != b.objects[i])
        .collect()
}

/// The first pixel (away from the left edge) where `object` is drawn, on the screen.
fn first_pixel_of(harness: &Harness<'_, LightlabApp>, object: usize) -> egui::Pos2 {
    let shown = frame(harness);
    let (w, h) = (shown.width(), shown.height());
    let objects = objects_at(harness, w, h);
    (0..objects.len())
        .find(|&i| objects[i] == Some(object) && i % w as usize > 10)
        .map(|i| pixel_pos(viewport_rect(harness), i, w, h))
        .expect("the object shows")
}

#[test]
fn a_normal_map_gives_the_floor_relief_its_strength_flattens_it_and_each_step_undoes() {
    let Some(mut harness) = editor() else { return };
    let scene = open_floor(&mut harness);
    let floor = scene.material_index("floor");
    let floor_object = scene
        .object_materials()
        .iter()
        .position(|&m| m == floor)
        .expect("a floor");
    let before = frame(&harness);
    let objects = objects_at(&harness, before.width(), before.height());
    let on_floor = |o: usize| o == floor_object;
    let at = first_pixel_of(&harness, floor_object);
    click(&mut harness, at);
    assert_eq!(harness.state().document().edited_material(), floor);

    // The brick normal map from the panel's built-ins: the floor's pixels change, no box's.
    harness.get_by_label("Normal built-in").click();
    harness.run();
    harness.get_by_label("Brick wall (normal)").click();
    harness.run();
    let bumpy = harness.state().scene().clone();
    assert_eq!(
        bumpy.materials[floor].normal_map,
        Map::Builtin(BuiltinTexture::BrickNormal)
    );
    let relief = frame(&harness);
    let (changed, floor_px) = changed_inside(&before, &relief, &objects, on_floor);
    let (boxes, box_px) = changed_inside(&before, &relief, &objects, |o| o != floor_object);
    assert!(
        floor_px > 1000 && changed * 2 > floor_px,
        "{changed} of {floor_px} floor pixels changed"
    );
    assert_eq!(boxes, 0, "of {box_px} container pixels");

    // The DirectX convention: the relief is lit from the other side.
    harness.get_by_label("Green channel").click();
    harness.run();
    harness.get_by_label("DirectX (green down)").click();
    harness.run();
    let flipped_scene = harness.state().scene().clone();
    let (flipped, _) = changed_inside(&relief, &frame(&harness), &objects, on_floor);
    assert!(flipped * 4 > floor_px, "{flipped} of {floor_px}");

    // Strength 0: the flat floor again, within a rounding step.
    super::slide(&mut harness, "Normal strength", 0.0);
    assert_eq!(
        harness.state().scene().materials[floor].normal_strength,
        0.0
    );
    let steps = frame(&harness)
        .pixels()
        .zip(before.pixels())
        .flat_map(|(a, b)| (0..3).map(move |c| a[c].abs_diff(b[c])))
        .max();
    assert!(steps <= Some(1), "{steps:?}");

    // Each step undoes: the strength, the convention, the map.
    for want in [&flipped_scene, &bumpy, &scene] {
        harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
        harness.run();
        assert_eq!(harness.state().scene(), want);
    }
    assert_eq!(frame(&harness), before);
}
