//! The lights panel: the list of lights and the editor of the selected one.
//!
//! The list adds, duplicates, removes, enables, solos and renames lights; the editor below it
//! shows every parameter of the selected light. Attenuation is picked by distance three ways:
//! the Ogre3D table's rows (a dropdown that sets the triplet), a continuous range slider (the
//! foundation's coefficients-for-range), or the three terms themselves; a plot shows F_att
//! over distance with the rated range marked.

use egui::{ComboBox, Slider, Ui};
use serde::{Deserialize, Serialize};

use super::{color_ui, drag, labelled, vec3_ui};
use crate::attenuation::{
    DEFAULT_THRESHOLD, OGRE_TABLE, coefficients_for_range, f_att, rated_range,
};
use crate::scene::{
    Attenuation, DirectionalLight, LightColors, MAX_COLOR, MAX_COORDINATE, MAX_POINT_LIGHTS,
    MAX_SPOT_LIGHTS, OutputEncoding, PointLight, Scene, SpotLight,
};

/// Which light the editor shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Selection {
    /// The directional light.
    #[default]
    Sun,
    /// A point light by index.
    Point(usize),
    /// A spotlight by index.
    Spot(usize),
}

/// The whole panel.
pub fn ui(ui: &mut Ui, scene: &mut Scene, selection: &mut Selection) {
    list_ui(ui, scene, selection);
    ui.separator();
    let encoding = scene.render.output;
    match *selection {
        Selection::Sun => {
            if let Some(sun) = &mut scene.directional_light {
                sun_ui(ui, sun, encoding);
            } else {
                ui.label("This scene has no directional light.");
                if ui.button("Add a sun").clicked() {
                    scene.directional_light = Some(DirectionalLight::default());
                }
            }
        }
        Selection::Point(i) => {
            if let Some(light) = scene.point_lights.get_mut(i) {
                point_ui(ui, light, encoding);
            }
        }
        Selection::Spot(i) => {
            if let Some(light) = scene.spot_lights.get_mut(i) {
                spot_ui(ui, light, encoding);
            }
        }
    }
}

/// The list of lights with its buttons.
fn list_ui(ui: &mut Ui, scene: &mut Scene, selection: &mut Selection) {
    ui.heading("Lights");
    if let Some(sun) = &mut scene.directional_light {
        row_ui(
            ui,
            &sun.name.clone(),
            &mut sun.enabled,
            *selection == Selection::Sun,
            || {
                *selection = Selection::Sun;
            },
        );
    } else if ui
        .selectable_label(*selection == Selection::Sun, "(no sun)")
        .clicked()
    {
        *selection = Selection::Sun;
    }
    for (i, light) in scene.point_lights.iter_mut().enumerate() {
        let selected = *selection == Selection::Point(i);
        row_ui(
            ui,
            &light.name.clone(),
            &mut light.enabled,
            selected,
            || {
                *selection = Selection::Point(i);
            },
        );
    }
    for (i, light) in scene.spot_lights.iter_mut().enumerate() {
        let selected = *selection == Selection::Spot(i);
        row_ui(
            ui,
            &light.name.clone(),
            &mut light.enabled,
            selected,
            || {
                *selection = Selection::Spot(i);
            },
        );
    }
    buttons_ui(ui, scene, selection);
    if scene.point_lights.len() >= MAX_POINT_LIGHTS {
        ui.small(format!(
            "The scene has the most point lights it can hold ({MAX_POINT_LIGHTS})."
        ));
    }
    if scene.spot_lights.len() >= MAX_SPOT_LIGHTS {
        ui.small(format!(
            "The scene has the most spotlights it can hold ({MAX_SPOT_LIGHTS})."
        ));
    }
}

/// The buttons under the list: add, duplicate, remove, solo, all on.
fn buttons_ui(ui: &mut Ui, scene: &mut Scene, selection: &mut Selection) {
    ui.horizontal_wrapped(|ui| {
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
            let n = scene.point_lights.len();
            scene.point_lights.push(PointLight {
                name: unique_name(scene, "Point light"),
                position: [0.0, 1.0, 1.0],
                ..PointLight::default()
            });
            *selection = Selection::Point(n);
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
            let n = scene.spot_lights.len();
            scene.spot_lights.push(SpotLight {
                name: unique_name(scene, "Spotlight"),
                position: [0.0, 2.0, 2.0],
                direction: [0.0, -0.6, -1.0],
                ..SpotLight::default()
            });
            *selection = Selection::Spot(n);
        }
        if ui.button("Duplicate").clicked() {
            duplicate(scene, selection);
        }
        if ui.button("Remove").clicked() {
            remove(scene, selection);
        }
        if ui
            .button("Solo")
            .on_hover_text("Enable only the selected light")
            .clicked()
        {
            solo(scene, *selection);
        }
        if ui.button("All on").clicked() {
            set_all(scene, true);
        }
    });
}

/// One row: an enable checkbox and a selectable name.
fn row_ui(ui: &mut Ui, name: &str, enabled: &mut bool, selected: bool, select: impl FnOnce()) {
    ui.horizontal(|ui| {
        let on = *enabled;
        ui.checkbox(enabled, "")
            .on_hover_text("Enabled")
            .widget_info(|| {
                egui::WidgetInfo::selected(egui::Role::CheckBox, true, on, format!("Enable {name}"))
            });
        let s = ui.selectable_label(selected, name);
        if s.clicked() {
            select();
        }
    });
}

fn unique_name(scene: &Scene, base: &str) -> String {
    let taken = |n: &str| {
        scene.point_lights.iter().any(|l| l.name == n)
            || scene.spot_lights.iter().any(|l| l.name == n)
    };
    // There are at most MAX_POINT_LIGHTS + MAX_SPOT_LIGHTS names, so one of these is free.
    (0..=MAX_POINT_LIGHTS + MAX_SPOT_LIGHTS)
        .map(|i| format!("{base} {i}"))
        .find(|n| !taken(n))
        .unwrap_or_else(|| base.to_owned())
}

fn duplicate(scene: &mut Scene, selection: &mut Selection) {
    match *selection {
        Selection::Point(i) if scene.point_lights.len() < MAX_POINT_LIGHTS => {
            if let Some(l) = scene.point_lights.get(i).cloned() {
                let name = unique_name(scene, &format!("{} copy", l.name));
                scene.point_lights.insert(i + 1, PointLight { name, ..l });
                *selection = Selection::Point(i + 1);
            }
        }
        Selection::Spot(i) if scene.spot_lights.len() < MAX_SPOT_LIGHTS => {
            if let Some(l) = scene.spot_lights.get(i).cloned() {
                let name = unique_name(scene, &format!("{} copy", l.name));
                scene.spot_lights.insert(i + 1, SpotLight { name, ..l });
                *selection = Selection::Spot(i + 1);
            }
        }
        _ => {}
    }
}

fn remove(scene: &mut Scene, selection: &mut Selection) {
    match *selection {
        Selection::Sun => scene.directional_light = None,
        Selection::Point(i) if i < scene.point_lights.len() => {
            scene.point_lights.remove(i);
            *selection = if scene.point_lights.is_empty() {
                Selection::Sun
            } else {
                Selection::Point(i.min(scene.point_lights.len() - 1))
            };
        }
        Selection::Spot(i) if i < scene.spot_lights.len() => {
            scene.spot_lights.remove(i);
            *selection = if scene.spot_lights.is_empty() {
                Selection::Sun
            } else {
                Selection::Spot(i.min(scene.spot_lights.len() - 1))
            };
        }
        _ => {}
    }
}

/// Enables the selected light and disables every other.
pub fn solo(scene: &mut Scene, selection: Selection) {
    set_all(scene, false);
    match selection {
        Selection::Sun => {
            if let Some(s) = &mut scene.directional_light {
                s.enabled = true;
            }
        }
        Selection::Point(i) => {
            if let Some(l) = scene.point_lights.get_mut(i) {
                l.enabled = true;
            }
        }
        Selection::Spot(i) => {
            if let Some(l) = scene.spot_lights.get_mut(i) {
                l.enabled = true;
            }
        }
    }
}

fn set_all(scene: &mut Scene, on: bool) {
    if let Some(s) = &mut scene.directional_light {
        s.enabled = on;
    }
    scene.point_lights.iter_mut().for_each(|l| l.enabled = on);
    scene.spot_lights.iter_mut().for_each(|l| l.enabled = on);
}

fn name_ui(ui: &mut Ui, name: &mut String, enabled: &mut bool) {
    labelled(ui, "Name", |ui| ui.text_edit_singleline(name));
    ui.checkbox(enabled, "Enabled");
}

fn colors_ui(ui: &mut Ui, c: &mut LightColors, encoding: OutputEncoding) {
    color_ui(
        ui,
        "Ambient",
        &mut c.ambient,
        MAX_COLOR.min(1.0e4),
        encoding,
    );
    color_ui(
        ui,
        "Diffuse",
        &mut c.diffuse,
        MAX_COLOR.min(1.0e4),
        encoding,
    );
    color_ui(
        ui,
        "Specular",
        &mut c.specular,
        MAX_COLOR.min(1.0e4),
        encoding,
    );
}

fn sun_ui(ui: &mut Ui, sun: &mut DirectionalLight, encoding: OutputEncoding) {
    ui.heading("Directional light");
    name_ui(ui, &mut sun.name, &mut sun.enabled);
    let d = glam::Vec3::from(sun.direction);
    let len = d.length().max(1e-6);
    let mut elevation = (-d.y / len).clamp(-1.0, 1.0).asin().to_degrees();
    let mut azimuth = d.z.atan2(d.x).to_degrees();
    let mut changed = ui
        .add(
            Slider::new(&mut azimuth, -180.0..=180.0)
                .suffix("°")
                .text("Azimuth"),
        )
        .on_hover_text("Compass direction the light travels towards")
        .changed();
    changed |= ui
        .add(
            Slider::new(&mut elevation, -89.9..=89.9)
                .suffix("°")
                .text("Elevation"),
        )
        .on_hover_text("How steeply the light comes down: 90° is straight down")
        .changed();
    if changed {
        let (az, el) = (azimuth.to_radians(), elevation.to_radians());
        sun.direction = [
            az.cos() * el.cos() * len,
            -el.sin() * len,
            az.sin() * el.cos() * len,
        ];
    }
    vec3_ui(ui, "Direction", &mut sun.direction, 0.01, -1.0e3..=1.0e3);
    ui.small("Points from the light into the scene.");
    colors_ui(ui, &mut sun.colors, encoding);
}

fn point_ui(ui: &mut Ui, light: &mut PointLight, encoding: OutputEncoding) {
    ui.heading("Point light");
    name_ui(ui, &mut light.name, &mut light.enabled);
    vec3_ui(
        ui,
        "Position",
        &mut light.position,
        0.05,
        -MAX_COORDINATE..=MAX_COORDINATE,
    );
    colors_ui(ui, &mut light.colors, encoding);
    attenuation_ui(ui, &mut light.attenuation);
}

fn spot_ui(ui: &mut Ui, light: &mut SpotLight, encoding: OutputEncoding) {
    ui.heading("Spotlight");
    name_ui(ui, &mut light.name, &mut light.enabled);
    ui.checkbox(&mut light.attach_to_camera, "Attach to camera")
        .on_hover_text("A flashlight: at the eye, pointing where you look");
    ui.add_enabled_ui(!light.attach_to_camera, |ui| {
        vec3_ui(
            ui,
            "Position",
            &mut light.position,
            0.05,
            -MAX_COORDINATE..=MAX_COORDINATE,
        );
        vec3_ui(ui, "Direction", &mut light.direction, 0.01, -1.0e3..=1.0e3);
    });
    cutoffs_ui(ui, &mut light.inner_cutoff_deg, &mut light.outer_cutoff_deg);
    colors_ui(ui, &mut light.colors, encoding);
    attenuation_ui(ui, &mut light.attenuation);
}

/// Inner and outer cutoff sliders; the outer never goes below the inner: dragging one past
/// the other pushes it along.
pub fn cutoffs_ui(ui: &mut Ui, inner: &mut f32, outer: &mut f32) {
    let inner_changed = ui
        .add(
            Slider::new(inner, 0.1..=89.9)
                .suffix("°")
                .text("Inner cutoff"),
        )
        .on_hover_text("Fully lit inside this half-angle")
        .changed();
    let outer_changed = ui
        .add(
            Slider::new(outer, 0.1..=89.9)
                .suffix("°")
                .text("Outer cutoff"),
        )
        .on_hover_text("Dark outside this half-angle; the edge fades in between")
        .changed();
    if inner_changed && *inner > *outer {
        *outer = *inner;
    }
    if outer_changed && *outer < *inner {
        *inner = *outer;
    }
}

/// The attenuation editor: table rows, range slider, terms and plot.
pub fn attenuation_ui(ui: &mut Ui, a: &mut Attenuation) {
    ui.separator();
    ui.label("Attenuation F_att = 1 / (Kc + Kl·d + Kq·d²)");
    let rated = rated_range(
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
        DEFAULT_THRESHOLD,
    );
    // Table values pass through f32 when set, so compare them as f32.
    let row = OGRE_TABLE.iter().find(|r| {
        (r.constant as f32, r.linear as f32, r.quadratic as f32)
            == (a.constant, a.linear, a.quadratic)
    });
    let selected_text = row.map_or_else(|| "custom".to_owned(), |r| format!("{}", r.distance));
    let combo = ComboBox::from_label("Ogre3D range")
        .selected_text(selected_text)
        .show_ui(ui, |ui| {
            for r in &OGRE_TABLE {
                let label = format!("{}", r.distance);
                let is = row.is_some_and(|x| x.distance == r.distance);
                if ui.selectable_label(is, label).clicked() {
                    *a = Attenuation::new(r.constant as f32, r.linear as f32, r.quadratic as f32);
                }
            }
        });
    combo
        .response
        .on_hover_text("The Ogre3D table's tried triplets, by the distance a light should reach");

    // The range slider keeps the value the user chose while the triplet is the one it made.
    let id = ui.scope_id().with("range_slider");
    let remembered: Option<f64> = ui.data(|d| d.get_temp(id));
    let from_memory = remembered.filter(|&r| {
        let (_, l, q) = coefficients_for_range(r);
        (l as f32, q as f32) == (a.linear, a.quadratic) && a.constant == 1.0
    });
    let mut range = from_memory.unwrap_or(if rated.is_finite() { rated } else { 5000.0 });
    let r = ui.add(
        Slider::new(&mut range, 1.0..=5000.0)
            .logarithmic(true)
            .text("Range")
            .suffix(" units"),
    );
    if r.changed() {
        let (c, l, q) = coefficients_for_range(range);
        *a = Attenuation::new(c as f32, l as f32, q as f32);
        ui.data_mut(|d| d.insert_temp(id, range));
    }
    drag(ui, "Kc (constant)", &mut a.constant, 0.005, 0.0..=1.0e6);
    drag(ui, "Kl (linear)", &mut a.linear, 0.001, 0.0..=1.0e6);
    drag(ui, "Kq (quadratic)", &mut a.quadratic, 0.0005, 0.0..=1.0e6);
    if rated.is_finite() {
        ui.label(format!(
            "Rated range {rated:.1} units (where F_att falls to 1/{:.1})",
            1.0 / DEFAULT_THRESHOLD
        ));
    } else {
        ui.label("Never falls below 1/80: Kl = Kq = 0 lights everything equally.");
    }
    plot_ui(ui, a, rated);
}

fn plot_ui(ui: &mut Ui, a: &Attenuation, rated: f64) {
    let max_d = if rated.is_finite() {
        (rated * 1.6).max(5.0)
    } else {
        100.0
    };
    let (c, l, q) = (
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
    );
    let points: Vec<[f64; 2]> = (0..=200)
        .map(|i| {
            let d = max_d * f64::from(i) / 200.0;
            [d, f_att(c, l, q, d).min(1.5)]
        })
        .collect();
    egui_plot::Plot::new(ui.scope_id().with("attenuation_plot"))
        .height(130.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .x_axis_label("distance")
        .y_axis_label("F_att")
        .include_y(0.0)
        .include_y(1.0)
        .show(ui, |plot| {
            plot.line(egui_plot::Line::new("F_att", points));
            if rated.is_finite() {
                plot.vline(egui_plot::VLine::new("rated range", rated));
            }
        });
}
