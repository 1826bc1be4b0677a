//! The objects panel: the scene's objects listed with their materials (a material dragged
//! from the Material panel onto a row goes to that object), one picked for the editor below
//! (a row of the list), each added, duplicated, framed or removed by a button, and the picked one's shape
//! (box, plane with its tiling, sphere with its segments), position, rotation and scale.
//! Every change is one edit of the scene (one undo step).

use egui::Ui;

use crate::app::action::{Action, MaterialAction, MaterialDrag};
use crate::app::document::Document;
use crate::app::ui::widgets::{drag_row, grid, note, push_edit, row, vec3_row};
use crate::scene::{
    COORDINATE, Camera, DEFAULT_SEGMENTS, Limit, MAX_OBJECTS, MIN_SCALE, Object, SEGMENTS, Scene,
    Shape, TILING,
};

/// A rotation axis's component (only its direction matters).
const AXIS: Limit = Limit::closed(0.0, -1.0e3, 1.0e3);
/// An angle in degrees as the editor offers it.
const ANGLE_DEG: Limit = Limit::closed(0.0, -1.0e6, 1.0e6).with_ui(-360.0, 360.0);
/// A scale as the editor offers it (negative mirrors).
const SCALE: Limit = Limit::closed(1.0, -1.0e7, 1.0e7).with_ui(-100.0, 100.0);
/// How far ahead of the view a new object is placed.
const AHEAD: f64 = 3.0;

/// The whole panel: `doc`'s objects and its selected one, new ones placed where the centre
/// of `view` (the view the user looks through) meets the scene.
pub fn ui(ui: &mut Ui, doc: &Document, view: &Camera, actions: &mut Vec<Action>) {
    let scene = doc.scene();
    let mut edited = scene.clone();
    let count = scene.objects.len();
    let picked = doc.selection().object().filter(|&i| i < count);
    ui.heading(format!("Objects ({count})"));
    let mut pick = picked;
    let materials = scene.object_materials();
    for (i, o) in scene.objects.iter().enumerate() {
        let label = format!("Object {}: {}", i + 1, list_name(&o.shape));
        ui.horizontal(|ui| {
            let r = ui.selectable_label(picked == Some(i), label);
            if r.clicked() {
                pick = Some(i);
            }
            // A material dragged from the Material panel and let go on the row: it takes it.
            if r.dnd_hover_payload::<MaterialDrag>().is_some() {
                ui.painter().rect_stroke(
                    r.rect,
                    2.0,
                    ui.visuals().selection.stroke,
                    egui::StrokeKind::Outside,
                );
            }
            if let Some(drag) = r.dnd_release_payload::<MaterialDrag>() {
                actions.push(Action::Material(MaterialAction::Assign {
                    object: i,
                    material: drag.0,
                }));
            }
            // Its material, beside it (the Material panel edits the picked one's).
            if let Some(m) = materials.get(i).and_then(|&m| scene.materials.get(m)) {
                ui.weak(&m.name);
            }
        });
    }
    let full = count >= MAX_OBJECTS;
    ui.horizontal_wrapped(|ui| {
        if let Some(added) = add_buttons(ui, full, scene, view, actions) {
            edited.objects.push(added);
            pick = Some(edited.objects.len() - 1);
        }
        if let Some(i) = picked {
            if ui
                .add_enabled(!full, egui::Button::new("Duplicate"))
                .on_hover_text("A copy of the picked object, a little to the side")
                .accessible_name("Duplicate the object")
                .clicked()
            {
                let mut copy = scene.objects[i].clone();
                copy.position[0] += 1.0;
                edited.objects.push(copy);
                pick = Some(edited.objects.len() - 1);
            }
            if ui
                .button("Frame")
                .on_hover_text("Turn the view to the picked object and move to see all of it")
                .accessible_name("Frame the object")
                .clicked()
            {
                actions.push(Action::FrameObject(i));
            }
            if ui
                .button("Remove")
                .on_hover_text("Remove the picked object")
                .accessible_name("Remove the object")
                .clicked()
            {
                edited.objects.remove(i);
                pick = None;
            }
        }
    });
    if full {
        note(ui, &format!("A scene holds at most {MAX_OBJECTS} objects."));
    }
    if let Some(i) = picked
        && let Some(object) = edited.objects.get_mut(i)
        && pick == Some(i)
    {
        ui.separator();
        object_ui(ui, object);
        if let Shape::Model { file } = object.shape {
            its_textures_button(ui, &mut edited, i, file);
        }
    }
    push_edit(scene, edited, actions);
    if pick != picked {
        actions.push(Action::PickObject(pick));
    }
}

/// The buttons that add an object: a new one of a shape, made here; a model's asks for its
/// file.
fn add_buttons(
    ui: &mut Ui,
    full: bool,
    scene: &Scene,
    view: &Camera,
    actions: &mut Vec<Action>,
) -> Option<Object> {
    let mut added = None;
    for (name, shape) in [
        ("box", Shape::Box),
        ("plane", Shape::PLANE),
        ("sphere", Shape::SPHERE),
    ] {
        if ui
            .add_enabled(!full, egui::Button::new(format!("+ {}", shape.label())))
            .on_hover_text(format!(
                "Add a {name} where the view's centre meets the scene"
            ))
            .accessible_name(format!("Add a {name}"))
            .clicked()
        {
            added = Some(new_object(shape, scene, view));
        }
    }
    if ui
        .add_enabled(!full, egui::Button::new("+ Model…"))
        .on_hover_text(
            "Add a model from a file (Wavefront OBJ, glTF 2.0, GLB), standing where the \
             view's centre meets the scene; or drop the file on the window",
        )
        .accessible_name("Add a model")
        .clicked()
    {
        actions.push(Action::PickModel);
    }
    added
}

/// A shape as the list names it: a model by its file (missing where it cannot be read).
fn list_name(shape: &Shape) -> String {
    match shape {
        Shape::Model { file } => {
            let missing = matches!(file.status(), crate::models::Status::Failed(_));
            format!("{}{}", file.name(), if missing { " (missing)" } else { "" })
        }
        _ => shape.label().to_owned(),
    }
}

/// Where object `i` shows a model whose file names images or colours: a button giving it a
/// material of them.
fn its_textures_button(ui: &mut Ui, scene: &mut Scene, i: usize, file: crate::models::ModelFile) {
    let Some(mesh) = file.mesh() else { return };
    let maps = &mesh.maps;
    let named: Vec<String> = [&maps.diffuse, &maps.specular, &maps.normal]
        .into_iter()
        .flatten()
        .map(|p| p.display().to_string())
        .chain(maps.diffuse_colour.map(|c| format!("diffuse {}", rgb(c))))
        .chain(maps.specular_colour.map(|c| format!("specular {}", rgb(c))))
        .collect();
    if !named.is_empty()
        && ui
            .button("Use its textures")
            .on_hover_text(format!(
                "A material of the images and colours the file names ({}), for this object",
                named.join(", ")
            ))
            .clicked()
    {
        crate::models::use_its_maps(scene, i, file, maps);
    }
}

/// A colour as typed: `(0.8, 0.1, 0.05)`.
fn rgb(c: [f32; 3]) -> String {
    let [r, g, b] = c.map(|x| crate::numbers::typed(f64::from(x)));
    format!("({r}, {g}, {b})")
}

/// A new object of `shape` where the view's centre meets the scene, resting on that surface
/// (its unit cube's half out along the surface's normal; a plane, 4 units wide, lying on it
/// just above), or 3 units ahead of `view` where nothing is there.
fn new_object(shape: Shape, scene: &Scene, view: &Camera) -> Object {
    let b = view.basis_f64();
    let lift = if crate::shapes::open(&shape) {
        0.01
    } else {
        0.5
    };
    let hit = crate::raycast::first_container_surface(scene, b.eye, b.front);
    let at = hit.map_or_else(
        || b.eye + b.front * AHEAD,
        |(t, normal)| b.eye + b.front * t + normal * lift,
    );
    // A plane lies on the surface: its +Y turned onto the surface's normal.
    let up = glam::DVec3::Y;
    let (axis, angle) = match hit {
        Some((_, n)) if crate::shapes::open(&shape) && up.cross(n).length() > 1e-9 => {
            (up.cross(n).normalize(), up.angle_between(n).to_degrees())
        }
        _ => (up, 0.0),
    };
    let scale = match shape {
        Shape::Plane { .. } => [4.0, 1.0, 4.0],
        Shape::Box | Shape::Sphere { .. } | Shape::Model { .. } => [1.0; 3],
    };
    Object {
        shape,
        position: at.as_vec3().to_array(),
        rotation_axis: axis.as_vec3().to_array(),
        rotation_deg: angle as f32,
        scale,
        material: String::new(),
    }
}

/// A model's file and what became of it.
fn model_rows(ui: &mut Ui, file: crate::models::ModelFile) {
    row(ui, "File", |ui| {
        ui.label(file.name())
            .on_hover_text(file.path().display().to_string())
    });
    row(ui, "Mesh", |ui| match file.status() {
        crate::models::Status::Loading => ui.spinner().on_hover_text("Loading the file"),
        crate::models::Status::Ready(mesh) => {
            let r = ui.label(format!(
                "{} triangles, {} vertices",
                mesh.triangles(),
                mesh.positions.len()
            ));
            let mut said = format!(
                "Its largest side is {} units in the file; here its scale is its size in world units",
                crate::numbers::typed(f64::from(mesh.size))
            );
            for r in &mesh.repairs {
                said.push_str("; ");
                said.push_str(r);
            }
            r.on_hover_text(said)
        }
        crate::models::Status::Failed(e) => ui
            .colored_label(ui.visuals().error_fg_color, "missing")
            .on_hover_text(e.to_string()),
    });
}

/// The picked object's editor.
fn object_ui(ui: &mut Ui, o: &mut Object) {
    grid(ui, "object", |ui| {
        row(ui, "Shape", |ui| {
            let mut shape = o.shape;
            let r = egui::ComboBox::from_id_salt("object shape")
                .selected_text(shape.label())
                .show_ui(ui, |ui| {
                    for choice in [Shape::Box, Shape::PLANE, Shape::SPHERE] {
                        // The plane keeps its tiling, the sphere its segments, when picked again.
                        let same =
                            std::mem::discriminant(&choice) == std::mem::discriminant(&shape);
                        if ui.selectable_label(same, choice.label()).clicked() && !same {
                            shape = choice;
                        }
                    }
                })
                .response;
            o.shape = shape;
            r
        });
        match &mut o.shape {
            Shape::Box => {}
            Shape::Model { file } => model_rows(ui, *file),
            Shape::Plane { tiling } => {
                drag_row(ui, "Tiling x", &mut tiling[0], 0.05, &TILING);
                drag_row(ui, "Tiling z", &mut tiling[1], 0.05, &TILING);
            }
            Shape::Sphere { segments } => {
                let gap = 100.0 * (1.0 - (std::f64::consts::PI / f64::from(*segments)).cos());
                row(ui, "Segments", |ui| {
                    ui.add(
                        egui::Slider::new(segments, SEGMENTS.0..=SEGMENTS.1)
                            .logarithmic(true)
                            .update_while_editing(false),
                    )
                    .on_hover_text(format!(
                        "Facets around the equator, half as many pole to pole: the silhouette \
                         within {gap:.2} % of the true sphere's radius (a new sphere has \
                         {DEFAULT_SEGMENTS})"
                    ))
                });
            }
        }
        vec3_row(ui, "Position", &mut o.position, 0.05, &COORDINATE);
        vec3_row(ui, "Rotation axis", &mut o.rotation_axis, 0.05, &AXIS);
        drag_row(ui, "Rotation °", &mut o.rotation_deg, 1.0, &ANGLE_DEG);
        vec3_row(ui, "Scale", &mut o.scale, 0.02, &SCALE);
    });
    // A scale typed as 0 would flatten the object away: the smallest allowed instead.
    for s in &mut o.scale {
        if s.abs() < MIN_SCALE {
            *s = MIN_SCALE.copysign(*s);
        }
    }
}
