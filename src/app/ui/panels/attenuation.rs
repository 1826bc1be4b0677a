//! The attenuation editor of a point light or spotlight: F_att picked by distance three ways.
//!
//! The Ogre3D table's rows (a dropdown that sets the triplet exactly), a continuous range
//! slider (the foundation's coefficients for any range: a monotone curve through the table,
//! the 4.5/d and 75/d² rule beyond it), or the three terms themselves; a plot shows F_att
//! over distance with the rated range marked (where F_att falls to the table's threshold).

use egui::{ComboBox, Slider, Ui};

use crate::app::ui::widgets::{SLIDER_ROOM, drag_row, grid, note, one_decimal, row};
use crate::attenuation::{
    DEFAULT_THRESHOLD, OGRE_TABLE, coefficients_reaching, f_att, rated_range,
};
use crate::scene::{ATTENUATION_TERM, Attenuation};

/// The range slider's distances, in world units (the Ogre3D table spans 7 to 3250).
const RANGE_SLIDER: (f64, f64) = (1.0, 5000.0);

/// The attenuation editor: table rows, range slider, terms and plot.
pub fn ui(ui: &mut Ui, a: &mut Attenuation) {
    ui.separator();
    ui.strong("Attenuation");
    note(
        ui,
        "F_att = 1 / (Kc + Kl·d + Kq·d²), d the distance in world units",
    );
    let rated = rated_range(
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
        DEFAULT_THRESHOLD,
    );
    // Table values pass through f32 when set, so compare them as f32.
    let row_now = OGRE_TABLE.iter().find(|r| {
        (r.constant as f32, r.linear as f32, r.quadratic as f32)
            == (a.constant, a.linear, a.quadratic)
    });
    grid(ui, "attenuation", |ui| {
        let label = ui.label("Ogre3D range");
        let reach = |r: &crate::attenuation::OgreRow| {
            rated_range(r.constant, r.linear, r.quadratic, DEFAULT_THRESHOLD)
        };
        let selected_text = row_now.map_or_else(
            || "custom".to_owned(),
            |r| format!("{} (reaches {:.1})", r.distance, reach(r)),
        );
        let combo = ComboBox::from_id_salt("Ogre3D range")
            .selected_text(selected_text)
            .show_ui(ui, |ui| {
                for r in &OGRE_TABLE {
                    let is = row_now.is_some_and(|x| x.distance == r.distance);
                    let text = format!("{} (reaches {:.1})", r.distance, reach(r));
                    if ui.selectable_label(is, text).clicked() {
                        *a = Attenuation::new(
                            r.constant as f32,
                            r.linear as f32,
                            r.quadratic as f32,
                        );
                    }
                }
            });
        combo.response.labelled_by(label.id).on_hover_text(
            "The Ogre3D table's tried triplets, named by Ogre3D's distance; each reaches \
             (F_att falls to 1/80.5) about that far",
        );
        ui.end_row();

        // The range is the rated range; the slider keeps the value the user chose while the
        // triplet is the one it made (the f32 terms reach a hair away from it).
        let id = ui.scope_id().with("range_slider");
        let remembered: Option<f64> = ui.data(|d| d.get_temp(id));
        let from_memory = remembered.filter(|&r| {
            let (_, l, q) = coefficients_reaching(r);
            (l as f32, q as f32) == (a.linear, a.quadratic) && a.constant == 1.0
        });
        let mut range = from_memory.unwrap_or(if rated.is_finite() {
            rated
        } else {
            RANGE_SLIDER.1
        });
        let r = row(ui, "Range", |ui| {
            // The value field reads "5000.00 units": give it more room.
            ui.spacing_mut().slider_width =
                (ui.available_width() - SLIDER_ROOM - 30.0).clamp(80.0, 320.0);
            ui.add(
                Slider::new(&mut range, RANGE_SLIDER.0..=RANGE_SLIDER.1)
                    .clamping(egui::SliderClamping::Edits)
                    .logarithmic(true)
                    .custom_formatter(one_decimal)
                    .suffix(" units"),
            )
        });
        if r.changed() {
            let (c, l, q) = coefficients_reaching(range);
            *a = Attenuation::new(c as f32, l as f32, q as f32);
            ui.data_mut(|d| d.insert_temp(id, range));
        }
        drag_row(
            ui,
            "Kc (constant)",
            &mut a.constant,
            0.005,
            &ATTENUATION_TERM,
        );
        drag_row(ui, "Kl (linear)", &mut a.linear, 0.001, &ATTENUATION_TERM);
        drag_row(
            ui,
            "Kq (quadratic)",
            &mut a.quadratic,
            0.0005,
            &ATTENUATION_TERM,
        );
    });
    rated_note(ui, rated);
    plot_ui(ui, a, rated);
}

/// What the rated range is, in one sentence.
fn rated_note(ui: &mut Ui, rated: f64) {
    if rated.is_finite() {
        note(
            ui,
            &format!(
                "Rated range {rated:.1} units: where F_att falls to 1/{:.1}, the yardstick of \
                 Ogre3D's table (its rows are named by a distance their terms reach roughly)",
                1.0 / DEFAULT_THRESHOLD
            ),
        );
    } else {
        note(
            ui,
            "Never falls below 1/80: Kl = Kq = 0 lights everything equally.",
        );
    }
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
        .width(ui.available_width() - 8.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .x_axis_label("distance (world units)")
        .y_axis_label("F_att")
        .include_y(0.0)
        .include_y(1.0)
        .legend(egui_plot::Legend::default())
        .show(ui, |plot| {
            plot.line(egui_plot::Line::new("F_att", points).allow_band(false));
            plot.hline(egui_plot::HLine::new(
                format!("threshold 1/{:.1}", 1.0 / DEFAULT_THRESHOLD),
                DEFAULT_THRESHOLD,
            ));
            if rated.is_finite() {
                plot.vline(egui_plot::VLine::new(
                    format!("rated range {rated:.1} units"),
                    rated,
                ));
            }
        });
}
