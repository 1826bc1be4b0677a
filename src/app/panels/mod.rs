//! The editor's side panels and the small widgets they share.
//!
//! Every panel function reads the scene and edits a copy of it (or returns a [`Command`]);
//! the app compares, applies and records the change in one place per frame. Every input
//! widget carries an accessible name (a label it is `labelled_by`, or its own text), which
//! screen readers and the kittest UI tests both rely on.

pub mod lights;
pub mod material;
pub mod render_options;

use egui::{DragValue, Response, Ui};

use crate::scene::OutputEncoding;
use crate::texels::{linear_to_srgb, srgb_to_linear};

/// Something a panel asks the app to do beyond editing the scene.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Pick an image file for a map (`which`: 0 diffuse, 1 specular, 2 emission).
    OpenMap(usize),
    /// Reset the view to the preset's camera.
    ResetCamera,
    /// Store the view as the preset's camera.
    StoreCamera,
}

/// A widget with a visible label that is also its accessible name.
pub fn labelled(ui: &mut Ui, label: &str, add: impl FnOnce(&mut Ui) -> Response) -> Response {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        add(ui).labelled_by(l.id)
    })
    .inner
}

/// A drag value with its own accessible label.
pub fn drag(
    ui: &mut Ui,
    label: &str,
    value: &mut f32,
    speed: f64,
    range: std::ops::RangeInclusive<f32>,
) -> bool {
    labelled(ui, label, |ui| {
        ui.add(
            DragValue::new(value)
                .speed(speed)
                .range(range)
                .max_decimals(6),
        )
    })
    .changed()
}

/// Three drag values for a vector after `label`, each labelled by its axis (x, y, z).
pub fn vec3_ui(
    ui: &mut Ui,
    label: &str,
    v: &mut [f32; 3],
    speed: f64,
    range: std::ops::RangeInclusive<f32>,
) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label);
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let name = ui.label(*axis);
            let r = ui
                .add(
                    DragValue::new(&mut v[i])
                        .speed(speed)
                        .range(range.clone())
                        .max_decimals(4),
                )
                .labelled_by(name.id);
            changed |= r.changed();
        }
    });
    changed
}

/// An approximation of the colour of a black body at `kelvin` (1000 K to 40 000 K), as
/// linear RGB with its brightest channel 1 (Tanner Helland's fit, converted from sRGB).
#[must_use]
pub fn kelvin_to_rgb(kelvin: f32) -> [f32; 3] {
    let t = f64::from(kelvin.clamp(1000.0, 40_000.0)) / 100.0;
    let r = if t <= 66.0 {
        255.0
    } else {
        329.698_727_446 * (t - 60.0).powf(-0.133_204_759_2)
    };
    let g = if t <= 66.0 {
        99.470_802_586_1 * t.ln() - 161.119_568_166_1
    } else {
        288.122_169_528_3 * (t - 60.0).powf(-0.075_514_849_2)
    };
    let b = if t >= 66.0 {
        255.0
    } else if t <= 19.0 {
        0.0
    } else {
        138.517_731_223_1 * (t - 10.0).ln() - 305.044_792_730_7
    };
    let lin = [r, g, b].map(|c| srgb_to_linear((c / 255.0).clamp(0.0, 1.0)));
    let max = lin.iter().copied().fold(1e-9, f64::max);
    lin.map(|c| (c / max) as f32)
}

/// A colour as a swatch (hue, brightest channel 1) times an intensity, since egui's picker
/// stops at 1. The swatch shows what the renderer will write: in the classic look a value is
/// written as-is (so the picker treats it as sRGB-encoded), gamma-correct output treats it as
/// linear. A "K" menu sets the hue from a colour temperature. Returns whether it changed.
pub fn color_ui(
    ui: &mut Ui,
    label: &str,
    c: &mut [f32; 3],
    max_intensity: f32,
    encoding: OutputEncoding,
) -> bool {
    let intensity = c.iter().copied().fold(0.0_f32, f32::max);
    let hue = if intensity > 0.0 {
        c.map(|x| x / intensity)
    } else {
        [1.0; 3]
    };
    let to_picker = |x: f32| match encoding {
        OutputEncoding::Classic => srgb_to_linear(f64::from(x)) as f32,
        OutputEncoding::GammaCorrect => x,
    };
    let from_picker = |x: f32| match encoding {
        OutputEncoding::Classic => linear_to_srgb(f64::from(x.clamp(0.0, 1.0))) as f32,
        OutputEncoding::GammaCorrect => x,
    };
    let mut changed = false;
    let mut new_hue = hue;
    let mut new_intensity = intensity;
    ui.horizontal(|ui| {
        let l = ui.label(label);
        let mut picker = hue.map(to_picker);
        let r = ui.color_edit_button_rgb(&mut picker).labelled_by(l.id);
        if r.changed() {
            new_hue = picker.map(from_picker);
            changed = true;
        }
        let s = ui.add(
            egui::Slider::new(&mut new_intensity, 0.0..=max_intensity)
                .logarithmic(true)
                .smallest_positive(1e-3),
        );
        // Compact on screen, but with its own accessible name.
        let value = f64::from(new_intensity);
        s.widget_info(|| egui::WidgetInfo::slider(true, value, format!("{label} intensity")));
        changed |= s.changed();
        ui.menu_button("K", |ui| {
            ui.label("Set the colour by temperature");
            for (name, k) in [
                ("Candle 1900 K", 1900.0),
                ("Tungsten 2700 K", 2700.0),
                ("Halogen 3200 K", 3200.0),
                ("Daylight 5600 K", 5600.0),
                ("Overcast 6500 K", 6500.0),
                ("Blue sky 10000 K", 10_000.0),
            ] {
                if ui.button(name).clicked() {
                    new_hue = match encoding {
                        OutputEncoding::GammaCorrect => kelvin_to_rgb(k),
                        OutputEncoding::Classic => {
                            kelvin_to_rgb(k).map(|x| linear_to_srgb(f64::from(x)) as f32)
                        }
                    };
                    if new_intensity == 0.0 {
                        new_intensity = 1.0;
                    }
                    changed = true;
                    ui.close();
                }
            }
        })
        .response
        .on_hover_text("Colour temperature");
    });
    if changed {
        *c = new_hue.map(|h| h * new_intensity);
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::kelvin_to_rgb;

    #[test]
    fn kelvin_runs_from_orange_to_blue() {
        let candle = kelvin_to_rgb(1900.0);
        let sky = kelvin_to_rgb(10_000.0);
        assert_eq!(candle[0], 1.0);
        assert!(candle[2] < 0.1);
        assert_eq!(sky[2], 1.0);
        assert!(sky[0] < 0.9);
        let white = kelvin_to_rgb(6600.0);
        assert!(white.iter().all(|&c| c > 0.85), "{white:?}");
    }
}
