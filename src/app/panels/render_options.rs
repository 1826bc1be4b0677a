//! The render options and camera panel: shading model, specular gate, output encoding,
//! MSAA, debug view, light cubes, background, and the camera's lens and navigation mode.

use egui::{ComboBox, Slider, Ui};

use super::{Command, color_ui};
use crate::app::camera_control::{CameraControl, CameraMode, ZOOM_RANGE};
use crate::scene::{Camera, DebugView, OutputEncoding, Scene, ShadingModel, SpecularGate};

/// The panel. `samples` are the MSAA counts the adapter offers.
pub fn ui(ui: &mut Ui, scene: &mut Scene, samples: &[u32]) {
    ui.heading("Rendering");
    let r = &mut scene.render;
    ui.horizontal(|ui| {
        ui.label("Specular model");
        ui.radio_value(&mut r.shading, ShadingModel::Phong, "Phong");
        ui.radio_value(&mut r.shading, ShadingModel::BlinnPhong, "Blinn-Phong");
    });
    let mut gated = r.specular_gate == SpecularGate::FacingLight;
    if ui
        .checkbox(&mut gated, "Specular only where lit (N·L > 0)")
        .on_hover_text("The classic shader lets grazing back faces glint; this gates the highlight")
        .changed()
    {
        r.specular_gate = if gated {
            SpecularGate::FacingLight
        } else {
            SpecularGate::Classic
        };
    }
    ui.horizontal(|ui| {
        ui.label("Output");
        ui.radio_value(&mut r.output, OutputEncoding::Classic, "Classic (no gamma)");
        ui.radio_value(&mut r.output, OutputEncoding::GammaCorrect, "Gamma-correct");
    });
    ComboBox::from_label("MSAA")
        .selected_text(format!("{}×", r.msaa))
        .show_ui(ui, |ui| {
            for &n in samples.iter().filter(|&&n| n <= crate::scene::MAX_MSAA) {
                ui.selectable_value(&mut r.msaa, n, format!("{n}×"));
            }
        });
    ComboBox::from_label("Debug view")
        .selected_text(r.debug_view.label())
        .show_ui(ui, |ui| {
            for v in DebugView::ALL {
                ui.selectable_value(&mut r.debug_view, v, v.label());
            }
        });
    ui.checkbox(&mut r.show_light_cubes, "Show light cubes");
    let encoding = r.output;
    color_ui(ui, "Background", &mut scene.background, 1.0, encoding);
}

/// The camera section: navigation mode, lens, speed, reset.
pub fn camera_ui(
    ui: &mut Ui,
    view: &mut Camera,
    control: &mut CameraControl,
    commands: &mut Vec<Command>,
) {
    ui.heading("Camera");
    ui.horizontal(|ui| {
        ui.label("Mode");
        let mut mode = control.mode;
        ui.radio_value(&mut mode, CameraMode::Fly, "Fly (WASD, right-drag)");
        ui.radio_value(&mut mode, CameraMode::Orbit, "Orbit (drag, wheel)");
        if mode != control.mode {
            control.set_mode(mode, view);
        }
    });
    ui.add(
        Slider::new(&mut view.fov_deg, ZOOM_RANGE)
            .suffix("°")
            .text("Field of view"),
    );
    ui.add(
        Slider::new(&mut view.move_speed, 0.1..=50.0)
            .logarithmic(true)
            .text("Move speed"),
    );
    ui.horizontal(|ui| {
        if ui
            .button("Reset camera")
            .on_hover_text("Back to the preset's camera")
            .clicked()
        {
            commands.push(Command::ResetCamera);
        }
        if ui
            .button("Use view as preset camera")
            .on_hover_text("Saved presets open with this view")
            .clicked()
        {
            commands.push(Command::StoreCamera);
        }
    });
}
