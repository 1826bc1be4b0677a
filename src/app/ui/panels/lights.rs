//! The lights panel: the list of lights and the editor of the active one.
//!
//! The list enables, selects, adds, duplicates, removes and solos lights (each an action of
//! its own, undone in one step; Ctrl or Shift+click adds a light to the selection, and the
//! list's buttons act on every selected light); the editor below it shows every parameter of
//! the active light (its attenuation in [`super::attenuation`]).

use egui::Ui;

use crate::app::action::Action;
use crate::app::document::{Document, LightId, Selection, shared_edit};
use crate::app::ui::widgets::{
    color_row, grid, note, one_decimal, push_edit, row, slider, vec3_row, vec3_widgets, wide_slider,
};
use crate::scene::{
    COORDINATE, Camera, DirectionalLight, INNER_CUTOFF_DEG, LIGHT_COLOR, LightColors, Limit,
    MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS, OUTER_CUTOFF_DEG, OutputEncoding, PointLight, Scene,
    SpotLight,
};

/// A direction's component: any finite value (only its direction matters).
const DIRECTION: Limit = Limit::closed(0.0, -1.0e3, 1.0e3);
/// The sun's elevation as the editor offers it, just short of the poles (where the azimuth
/// would be undefined).
const ELEVATION_DEG: (f32, f32) = (-89.9, 89.9);

/// The whole panel. `view` is the camera the user looks through (where an attached
/// flashlight is).
pub fn ui(ui: &mut Ui, doc: &Document, view: &Camera, actions: &mut Vec<Action>) {
    let original = doc.scene();
    let mut scene = original.clone();
    let selection = doc.selection();
    list_ui(ui, &mut scene, selection, actions);
    ui.separator();
    let encoding = scene.render.output.encoding;
    if selection.len() > 1 {
        let mixed = shared_edit::mixed(original, selection);
        let differs = if mixed.is_empty() {
            String::new()
        } else {
            format!(" Mixed among them: {}.", mixed.join(", "))
        };
        note(
            ui,
            &format!(
                "{} lights selected: the editor shows the last one picked, and a change of a \
                 colour, the attenuation, the cutoffs or Enabled is made to all of them; \
                 Duplicate, Remove and Solo act on all.{differs}",
                selection.len()
            ),
        );
    }
    match selection.active() {
        Some(LightId::Sun) => {
            if let Some(sun) = &mut scene.directional_light {
                sun_ui(ui, sun, encoding);
            }
        }
        Some(LightId::Point(i)) => {
            if let Some(light) = scene.point_lights.get_mut(i) {
                point_ui(ui, light, encoding);
            }
        }
        Some(LightId::Spot(i)) => {
            if let Some(light) = scene.spot_lights.get_mut(i) {
                spot_ui(ui, i, light, view, encoding, actions);
            }
        }
        None => note(
            ui,
            "No light selected: click one in the list or its icon in the viewport.",
        ),
    }
    shared_edit::to_selection(original, &mut scene, selection);
    push_edit(original, scene, actions);
}

/// The list of lights with its buttons.
fn list_ui(ui: &mut Ui, scene: &mut Scene, selection: &Selection, actions: &mut Vec<Action>) {
    ui.heading("Lights");
    if let Some(sun) = &mut scene.directional_light {
        row_ui(
            ui,
            &mut sun.enabled,
            &sun.name,
            LightId::Sun,
            selection,
            actions,
        );
    } else if ui
        .button("Add a sun")
        .on_hover_text("This scene has no directional light")
        .clicked()
    {
        actions.push(Action::AddSun);
    }
    for (i, light) in scene.point_lights.iter_mut().enumerate() {
        let this = LightId::Point(i);
        row_ui(
            ui,
            &mut light.enabled,
            &light.name,
            this,
            selection,
            actions,
        );
    }
    for (i, light) in scene.spot_lights.iter_mut().enumerate() {
        let this = LightId::Spot(i);
        row_ui(
            ui,
            &mut light.enabled,
            &light.name,
            this,
            selection,
            actions,
        );
    }
    buttons_ui(ui, scene, actions);
    if scene.point_lights.len() >= MAX_POINT_LIGHTS {
        note(
            ui,
            &format!("The scene has the most point lights it can hold ({MAX_POINT_LIGHTS})."),
        );
    }
    if scene.spot_lights.len() >= MAX_SPOT_LIGHTS {
        note(
            ui,
            &format!("The scene has the most spotlights it can hold ({MAX_SPOT_LIGHTS})."),
        );
    }
}

/// The buttons under the list, in two rows that fit the panel.
fn buttons_ui(ui: &mut Ui, scene: &Scene, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                scene.point_lights.len() < MAX_POINT_LIGHTS,
                egui::Button::new("+ Point light"),
            )
            .on_disabled_hover_text(format!(
                "A scene holds at most {MAX_POINT_LIGHTS} point lights"
            ))
            .clicked()
        {
            actions.push(Action::AddPointLight);
        }
        if ui
            .add_enabled(
                scene.spot_lights.len() < MAX_SPOT_LIGHTS,
                egui::Button::new("+ Spotlight"),
            )
            .on_disabled_hover_text(format!(
                "A scene holds at most {MAX_SPOT_LIGHTS} spotlights"
            ))
            .clicked()
        {
            actions.push(Action::AddSpotLight);
        }
    });
    ui.horizontal(|ui| {
        if ui.button("Duplicate").clicked() {
            actions.push(Action::DuplicateLight);
        }
        if ui.button("Remove").clicked() {
            actions.push(Action::RemoveLight);
        }
        if ui
            .button("Solo")
            .on_hover_text("Enable only the selected light")
            .clicked()
        {
            actions.push(Action::SoloLight);
        }
        if ui.button("All on").clicked() {
            actions.push(Action::AllLightsOn);
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("Move to view")
            .on_hover_text("Put the selected light at the eye, facing along the view")
            .clicked()
        {
            actions.push(Action::MoveLightToView);
        }
        let frame = ui
            .ctx()
            .format_shortcut(&crate::app::ui::shortcuts::FRAME_SELECTED);
        if ui
            .button("Frame selected")
            .on_hover_text(format!(
                "Turn the view to the selected light and move to see it and its reach ({frame})"
            ))
            .clicked()
        {
            actions.push(Action::FrameSelected);
        }
    });
}

/// One row: an enable checkbox and a selectable name (Ctrl or Shift+click: add it to the
/// selection, or take it out).
fn row_ui(
    ui: &mut Ui,
    enabled: &mut bool,
    name: &str,
    this: LightId,
    selection: &Selection,
    actions: &mut Vec<Action>,
) {
    ui.horizontal(|ui| {
        let on = *enabled;
        ui.checkbox(enabled, "")
            .on_hover_text("Enabled")
            .widget_info(|| {
                egui::WidgetInfo::selected(egui::Role::CheckBox, true, on, format!("Enable {name}"))
            });
        if ui
            .selectable_label(selection.contains(this), name)
            .clicked()
        {
            let adding = ui.input(|i| i.modifiers.shift || i.modifiers.command);
            actions.push(if adding {
                Action::ToggleSelected(this)
            } else {
                Action::Select(this.into())
            });
        }
    });
}

fn name_rows(ui: &mut Ui, name: &mut String, enabled: &mut bool) {
    row(ui, "Name", |ui| {
        ui.add(egui::TextEdit::singleline(name).desired_width(ui.available_width()))
    });
    ui.label("");
    ui.checkbox(enabled, "Enabled");
    ui.end_row();
}

fn color_rows(ui: &mut Ui, c: &mut LightColors, encoding: OutputEncoding) {
    color_row(ui, "Ambient", &mut c.ambient, &LIGHT_COLOR, encoding);
    color_row(ui, "Diffuse", &mut c.diffuse, &LIGHT_COLOR, encoding);
    color_row(ui, "Specular", &mut c.specular, &LIGHT_COLOR, encoding);
}

/// The sun's azimuth and elevation from its direction. The values the user set are kept
/// while the direction is the one they made, so the slider never jumps (at ±180° the
/// direction alone cannot say which end it is).
fn sun_angles(ui: &Ui, direction: [f32; 3]) -> (f32, f32) {
    let d = glam::Vec3::from(direction);
    let len = d.length().max(1e-6);
    let elevation = (-d.y / len).clamp(-1.0, 1.0).asin().to_degrees();
    let azimuth = d.z.atan2(d.x).to_degrees();
    let id = ui.scope_id().with("sun angles");
    let remembered: Option<(f32, f32)> = ui.data(|m| m.get_temp(id));
    remembered
        .filter(|&(az, el)| (direction_of(az, el, len) - d).length() <= 1e-4 * len)
        .unwrap_or((azimuth, elevation))
}

fn direction_of(azimuth_deg: f32, elevation_deg: f32, len: f32) -> glam::Vec3 {
    let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
    glam::Vec3::new(az.cos() * el.cos(), -el.sin(), az.sin() * el.cos()) * len
}

fn sun_ui(ui: &mut Ui, sun: &mut DirectionalLight, encoding: OutputEncoding) {
    ui.heading("Directional light");
    let (mut azimuth, mut elevation) = sun_angles(ui, sun.direction);
    let id = ui.scope_id().with("sun angles");
    grid(ui, "sun", |ui| {
        name_rows(ui, &mut sun.name, &mut sun.enabled);
        let mut changed = row(ui, "Azimuth", |ui| {
            wide_slider(
                ui,
                slider(&mut azimuth, -180.0..=180.0)
                    .suffix("°")
                    .custom_formatter(one_decimal),
            )
            .on_hover_text("Compass direction the light travels towards")
        })
        .changed();
        changed |= row(ui, "Elevation", |ui| {
            wide_slider(
                ui,
                slider(&mut elevation, ELEVATION_DEG.0..=ELEVATION_DEG.1)
                    .suffix("°")
                    .custom_formatter(one_decimal),
            )
            .on_hover_text("How steeply the light comes down: 90° is straight down")
        })
        .changed();
        if changed {
            let len = glam::Vec3::from(sun.direction).length().max(1e-6);
            sun.direction = direction_of(azimuth, elevation, len).to_array();
            ui.data_mut(|m| m.insert_temp(id, (azimuth, elevation)));
        }
        vec3_row(ui, "Direction", &mut sun.direction, 0.01, &DIRECTION);
        color_rows(ui, &mut sun.colors, encoding);
    });
    note(ui, "The direction points from the light into the scene.");
}

fn point_ui(ui: &mut Ui, light: &mut PointLight, encoding: OutputEncoding) {
    ui.heading("Point light");
    grid(ui, "point light", |ui| {
        name_rows(ui, &mut light.name, &mut light.enabled);
        vec3_row(ui, "Position", &mut light.position, 0.05, &COORDINATE);
        color_rows(ui, &mut light.colors, encoding);
    });
    super::attenuation::ui(ui, &mut light.attenuation);
}

fn spot_ui(
    ui: &mut Ui,
    index: usize,
    light: &mut SpotLight,
    view: &Camera,
    encoding: OutputEncoding,
    actions: &mut Vec<Action>,
) {
    ui.heading("Spotlight");
    grid(ui, "spotlight", |ui| {
        name_rows(ui, &mut light.name, &mut light.enabled);
        ui.label("");
        // Attaching and detaching move the light (to the eye, or where the eye put it): an
        // action of its own, not a field edit.
        let mut attached = light.attach_to_camera;
        if ui
            .checkbox(&mut attached, "Attach to camera")
            .on_hover_text("A flashlight: at the eye, pointing where you look")
            .changed()
        {
            actions.push(Action::AttachToCamera {
                spot: index,
                attached,
            });
        }
        ui.end_row();
        // While attached, the fields show where the camera puts it (read-only).
        let free = !light.attach_to_camera;
        let on_camera = Scene {
            camera: view.clone(),
            ..Scene::default()
        }
        .spot_pose_f64(light);
        let mut shown = (
            on_camera.0.as_vec3().to_array(),
            on_camera.1.as_vec3().to_array(),
        );
        let (position, direction) = if free {
            (&mut light.position, &mut light.direction)
        } else {
            (&mut shown.0, &mut shown.1)
        };
        ui.add_enabled_ui(free, |ui| ui.label("Position"));
        ui.add_enabled_ui(free, |ui| {
            vec3_widgets(ui, "Position", position, 0.05, &COORDINATE);
        });
        ui.end_row();
        ui.add_enabled_ui(free, |ui| ui.label("Direction"));
        ui.add_enabled_ui(free, |ui| {
            vec3_widgets(ui, "Direction", direction, 0.01, &DIRECTION);
        });
        ui.end_row();
        cutoff_rows(ui, &mut light.inner_cutoff_deg, &mut light.outer_cutoff_deg);
        color_rows(ui, &mut light.colors, encoding);
    });
    super::attenuation::ui(ui, &mut light.attenuation);
}

/// Inner and outer cutoff sliders; the outer never goes below the inner: dragging one past
/// the other pushes it along.
pub fn cutoff_rows(ui: &mut Ui, inner: &mut f32, outer: &mut f32) {
    let inner_changed = row(ui, "Inner cutoff", |ui| {
        wide_slider(
            ui,
            slider(inner, INNER_CUTOFF_DEG.ui_range())
                .suffix("°")
                .custom_formatter(one_decimal),
        )
        .on_hover_text("Fully lit inside this half-angle")
    })
    .changed();
    let outer_changed = row(ui, "Outer cutoff", |ui| {
        wide_slider(
            ui,
            slider(outer, OUTER_CUTOFF_DEG.ui_range())
                .suffix("°")
                .custom_formatter(one_decimal),
        )
        .on_hover_text("Dark outside this half-angle; the edge fades in between")
    })
    .changed();
    if inner_changed && *inner > *outer {
        *outer = *inner;
    }
    if outer_changed && *outer < *inner {
        *inner = *outer;
    }
}
