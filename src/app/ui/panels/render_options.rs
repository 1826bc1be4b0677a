//! The render options and camera panel: shading model, specular gate, output encoding,
//! MSAA, debug view, light cubes, background, and the view's lens and navigation mode.

use egui::{ComboBox, Ui};

use crate::app::action::{Action, CameraControl, CameraMode, MouseScheme};
use crate::app::document::Document;
use crate::app::ui::widgets::{color_row, grid, note, push_edit, row, slider, wide_slider};
use crate::scene::{
    BACKGROUND, Camera, DebugView, EXPOSURE_EV, FOV_DEG, LIGHT_CULL_STEPS, MOVE_SPEED,
    OutputEncoding, ShadingModel, SpecularGate, ViewTransform, WHITE_POINT,
};

/// The Rendering section. `samples` are the MSAA counts the adapter offers.
pub fn ui(ui: &mut Ui, doc: &Document, samples: &[u32], actions: &mut Vec<Action>) {
    let original = doc.scene();
    let mut scene = original.clone();
    ui.heading("Rendering");
    let r = &mut scene.render;
    grid(ui, "rendering", |ui| {
        ui.label("Specular");
        ui.horizontal(|ui| {
            ui.radio_value(&mut r.shading, ShadingModel::Phong, "Phong");
            ui.radio_value(&mut r.shading, ShadingModel::BlinnPhong, "Blinn-Phong");
        });
        ui.end_row();
        ui.label("");
        let mut gated = r.specular_gate == SpecularGate::FacingLight;
        if ui
            .checkbox(&mut gated, "Only where lit (N·L > 0)")
            .on_hover_text(
                "The classic shader lets grazing back faces glint; this gates the highlight",
            )
            .changed()
        {
            r.specular_gate = if gated {
                SpecularGate::FacingLight
            } else {
                SpecularGate::Classic
            };
        }
        ui.end_row();
        ui.label("Output");
        ui.horizontal(|ui| {
            ui.radio_value(&mut r.output.encoding, OutputEncoding::Classic, "Classic")
                .on_hover_text("No gamma: values are written as they are, as the lecture does");
            ui.radio_value(
                &mut r.output.encoding,
                OutputEncoding::GammaCorrect,
                "Gamma-correct",
            )
            .on_hover_text("Textures decoded from sRGB, lighting linear, output encoded");
        });
        ui.end_row();
        output_rows(ui, &mut r.output);
        row(ui, "MSAA", |ui| {
            ComboBox::from_id_salt("MSAA")
                .selected_text(format!("{}×", r.msaa))
                .show_ui(ui, |ui| {
                    for &n in samples.iter().filter(|&&n| n <= crate::scene::MAX_MSAA) {
                        ui.selectable_value(&mut r.msaa, n, format!("{n}×"));
                    }
                })
                .response
        });
        row(ui, "Debug view", |ui| {
            ComboBox::from_id_salt("Debug view")
                .selected_text(r.debug_view.label())
                .width(ui.available_width().min(200.0))
                .show_ui(ui, |ui| {
                    for v in DebugView::ALL {
                        ui.selectable_value(&mut r.debug_view, v, v.label());
                    }
                })
                .response
        });
        ui.label("");
        ui.checkbox(&mut r.show_light_cubes, "Show light cubes");
        ui.end_row();
        row(ui, "Light culling", |ui| {
            wide_slider(
                ui,
                slider(&mut r.light_cull_steps, LIGHT_CULL_STEPS.ui_range())
                    .suffix(" steps")
                    .custom_formatter(|x, _| format!("{x:.2}")),
            )
            .on_hover_text(
                "Each container is drawn only with the lights that can reach it: lights are left \
                 out, faintest first, while all they could add there stays below this many 8-bit \
                 steps (0: every light everywhere). A spotlight whose cone misses a container is \
                 always left out: it adds nothing.",
            )
        });
        let encoding = r.output.encoding;
        color_row(
            ui,
            "Background",
            &mut scene.background,
            &BACKGROUND,
            encoding,
        );
    });
    if scene.render.output.is_srgb() {
        note(
            ui,
            "The background is a linear value, like every colour: gamma-correct output \
             encodes it to sRGB (0.1 shows as 89 of 255, not 26).",
        );
    }
    push_edit(original, scene, actions);
}

/// What each view transform does, for its hover text.
const fn transform_hint(t: ViewTransform) -> &'static str {
    match t {
        ViewTransform::Clamp => {
            "Each channel clipped at 1: the lecture's picture (at 0 EV it is drawn as before, \
             without the float frame)"
        }
        ViewTransform::LearnOpenGl => "1 − e^(−x), LearnOpenGL's HDR chapter",
        ViewTransform::Reinhard => "x·(1 + x/W²)/(1 + x) per channel: the white point W maps to 1",
        ViewTransform::Aces => "Stephen Hill's fit of ACES (RRT + sRGB ODT), as three.js and Godot",
        ViewTransform::Agx => "AgX with its default contrast (Wrensch's fit), Blender 4's default",
        ViewTransform::KhronosNeutral => {
            "Khronos PBR Neutral: base colours stay true up to 0.76, then highlights compress"
        }
        ViewTransform::FalseColour => {
            "Luminance in bands of stops around middle grey (18 %), legend beside the view"
        }
    }
}

/// The exposure, view transform and (for Reinhard) white point rows.
fn output_rows(ui: &mut Ui, out: &mut crate::scene::Output) {
    row(ui, "Exposure", |ui| {
        ui.horizontal(|ui| {
            // Room for the reset button beside the value field.
            ui.spacing_mut().slider_width =
                (ui.available_width() - crate::app::ui::widgets::SLIDER_ROOM - 24.0)
                    .clamp(80.0, 320.0);
            let r = ui
                .add(
                    slider(&mut out.exposure_ev, EXPOSURE_EV.ui_range())
                        .step_by(0.1)
                        .suffix(" EV")
                        .custom_formatter(|x, _| format!("{x:+.1}")),
                )
                .on_hover_text(
                    "Stops of light: each multiplies the frame by 2 before the view transform",
                );
            if ui
                .add_enabled(out.exposure_ev != 0.0, egui::Button::new("0"))
                .on_hover_text("Back to 0 EV")
                .clicked()
            {
                out.exposure_ev = 0.0;
            }
            r
        })
        .inner
    });
    row(ui, "View transform", |ui| {
        ComboBox::from_id_salt("View transform")
            .selected_text(out.view_transform.label())
            .width(ui.available_width().min(200.0))
            .show_ui(ui, |ui| {
                for t in ViewTransform::ALL {
                    ui.selectable_value(&mut out.view_transform, t, t.label())
                        .on_hover_text(transform_hint(t));
                }
            })
            .response
            .on_hover_text(transform_hint(out.view_transform))
    });
    if out.view_transform == ViewTransform::Reinhard {
        row(ui, "White point", |ui| {
            wide_slider(
                ui,
                slider(&mut out.white, WHITE_POINT.ui_range())
                    .logarithmic(true)
                    .custom_formatter(|x, _| format!("{x:.2}")),
            )
            .on_hover_text("The light (after the exposure) that Reinhard maps to white")
        });
    }
}

/// The Camera section: navigation mode, lens, speed, reset. These change the view, which is
/// navigation, not the document; "Use view as preset camera" is the edit.
pub fn camera_ui(ui: &mut Ui, view: &Camera, control: &CameraControl, actions: &mut Vec<Action>) {
    ui.heading("Camera");
    let mut edited = view.clone();
    grid(ui, "camera", |ui| {
        ui.label("Mode");
        ui.horizontal(|ui| {
            let mut mode = control.mode;
            ui.radio_value(&mut mode, CameraMode::Fly, "Fly")
                .on_hover_text("W A S D Q E to move and a drag to look, as the classic program");
            ui.radio_value(&mut mode, CameraMode::Orbit, "Orbit")
                .on_hover_text("Turn around a point, pan it, wheel to dolly (buttons: Mouse)");
            if mode != control.mode {
                actions.push(Action::SetCameraMode(mode));
            }
        });
        ui.end_row();
        let label = ui.label("Mouse");
        let mut scheme = control.scheme;
        ComboBox::from_id_salt("mouse scheme")
            .selected_text(scheme.label())
            .show_ui(ui, |ui| {
                for s in MouseScheme::ALL {
                    ui.selectable_value(&mut scheme, s, s.label())
                        .on_hover_text(s.hint(control.mode));
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text("Which mouse buttons move the view, as in the editors you know");
        if scheme != control.scheme {
            actions.push(Action::SetMouseScheme(scheme));
        }
        ui.end_row();
        row(ui, "Field of view", |ui| {
            wide_slider(
                ui,
                slider(&mut edited.fov_deg, FOV_DEG.ui_range()).suffix("°"),
            )
        });
        row(ui, "Move speed", |ui| {
            wide_slider(
                ui,
                slider(&mut edited.move_speed, MOVE_SPEED.ui_range()).logarithmic(true),
            )
        });
    });
    ui.horizontal(|ui| {
        if ui
            .button("Reset camera")
            .on_hover_text("Back to the preset's camera")
            .clicked()
        {
            actions.push(Action::ResetCamera);
        }
        if ui
            .button("Use view as preset camera")
            .on_hover_text("Saved presets open with this view")
            .clicked()
        {
            actions.push(Action::StoreCamera);
        }
    });
    if edited != *view {
        actions.push(Action::SetView(Box::new(edited)));
    }
}
