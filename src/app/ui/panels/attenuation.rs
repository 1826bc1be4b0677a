//! The attenuation editor of a point light or spotlight: F_att picked by distance three ways.
//!
//! The Ogre3D table's rows (a dropdown that sets the triplet exactly), a continuous range
//! slider (the foundation's coefficients for any range: a monotone curve through the table,
//! the 4.5/d and 75/d² rule beyond it), or the three terms themselves; a plot shows F_att
//! over distance with the rated range marked (where F_att falls to the table's threshold).
//! The range shows once, as the slider reads it: the caption and the plot show the same
//! value in the same frame. The plot's distance axis is logarithmic and the same for every
//! light (0.1 to 10 000 units), so two rows of the table look as far apart as they reach.

use egui::{ComboBox, Slider, Ui};

use crate::app::ui::widgets::{SLIDER_ROOM, drag_row, grid, note, one_decimal, row};
use crate::attenuation::{
    DEFAULT_THRESHOLD, OGRE_TABLE, coefficients_reaching, f_att, rated_range,
};
use crate::scene::{ATTENUATION_TERM, Attenuation};

/// The range slider's distances, in world units (the Ogre3D table spans 7 to 3250).
const RANGE_SLIDER: (f64, f64) = (1.0, 5000.0);

/// The rated range of `a`: where F_att falls to the table's threshold.
fn rated_of(a: &Attenuation) -> f64 {
    rated_range(
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
        DEFAULT_THRESHOLD,
    )
}

/// The attenuation editor: table rows, range slider, terms and plot.
pub fn ui(ui: &mut Ui, a: &mut Attenuation) {
    ui.separator();
    ui.strong("Attenuation");
    note(
        ui,
        "F_att = 1 / (Kc + Kl·d + Kq·d²), d the distance in world units",
    );
    let rated = rated_of(a);
    // Table values pass through f32 when set, so compare them as f32.
    let row_now = OGRE_TABLE.iter().find(|r| {
        (r.constant as f32, r.linear as f32, r.quadratic as f32)
            == (a.constant, a.linear, a.quadratic)
    });
    // The range the slider shows this frame, unless a term typed after it changed the light.
    let mut shown_range = None;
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
        let after_slider = *a;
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
        if *a == after_slider && rated_of(a).is_finite() {
            shown_range = Some(range);
        }
    });
    let range = shown_range.unwrap_or_else(|| rated_of(a));
    rated_note(ui, range);
    plot_ui(ui, a, range);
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

/// The plot's distances, as log10 of world units: the same axis for every light.
pub const DISTANCE_DECADES: (f64, f64) = (-1.0, 4.0);

/// F_att of `a` over the plot's distances: (log10 d, F_att) pairs.
#[must_use]
pub fn curve(a: &Attenuation) -> Vec<[f64; 2]> {
    let (c, l, q) = (
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
    );
    let (lo, hi) = DISTANCE_DECADES;
    (0..=250)
        .map(|i| {
            let x = lo + (hi - lo) * f64::from(i) / 250.0;
            [x, f_att(c, l, q, 10_f64.powf(x)).min(1.5)]
        })
        .collect()
}

/// A distance tick's label: the distance at log10 `x`, as written ("0.1", "10", "1000").
#[must_use]
pub fn distance_label(x: f64) -> String {
    let d = 10_f64.powf(x);
    if d >= 1.0 {
        format!("{d:.0}")
    } else {
        format!("{d:.1}")
    }
}

/// The distance axis's marks: a labelled one at every decade, small ones at 2 to 9 of it.
#[expect(
    clippy::needless_pass_by_value,
    reason = "egui_plot's grid spacer takes its input by value"
)]
fn distance_marks(input: egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    let mut marks = Vec::new();
    for decade in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for k in 1..10 {
            let value = f64::from(decade) + f64::from(k).log10();
            if value >= lo && value <= hi {
                let step_size = if k == 1 { 1.0 } else { 0.1 };
                marks.push(egui_plot::GridMark { value, step_size });
            }
        }
    }
    marks
}

fn plot_ui(ui: &mut Ui, a: &Attenuation, range: f64) {
    let (lo, hi) = DISTANCE_DECADES;
    egui_plot::Plot::new(ui.scope_id().with("attenuation_plot"))
        .height(130.0)
        .width(ui.available_width() - 8.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .y_axis_label("F_att")
        .x_grid_spacer(distance_marks)
        // The decades' labels are short ("1000"): shown down to 24 points apart (egui_plot
        // hides x labels closer than 60, which in a side panel hid them all).
        .custom_x_axes(vec![
            egui_plot::AxisHints::new_x()
                .label("distance (world units, log)")
                .label_spacing(24.0..=40.0)
                .formatter(|mark, _| {
                    if mark.step_size >= 1.0 {
                        distance_label(mark.value)
                    } else {
                        String::new()
                    }
                }),
        ])
        .include_x(lo)
        .include_x(hi)
        .include_y(0.0)
        .include_y(1.0)
        // The legend stands under the plot, not over it: inside, some curve always ran
        // under it (a short light's F_att lies along the bottom, a long one's along the top).
        .show(ui, |plot| {
            plot.line(
                egui_plot::Line::new("F_att", curve(a))
                    .allow_band(false)
                    .color(CURVE),
            );
            plot.hline(egui_plot::HLine::new("threshold", DEFAULT_THRESHOLD).color(THRESHOLD));
            if range.is_finite() {
                plot.vline(egui_plot::VLine::new("rated range", range.log10()).color(RATED));
            }
        });
    ui.horizontal_wrapped(|ui| {
        let key = |ui: &mut Ui, colour: egui::Color32, text: String| {
            ui.label(egui::RichText::new("—").strong().color(colour));
            ui.label(text);
        };
        key(ui, CURVE, "F_att".to_owned());
        key(
            ui,
            THRESHOLD,
            format!("threshold 1/{:.1}", 1.0 / DEFAULT_THRESHOLD),
        );
        if range.is_finite() {
            key(ui, RATED, format!("rated range {range:.1} units"));
        }
    });
}

/// The plot's colours, matched by its legend under it.
const CURVE: egui::Color32 = egui::Color32::from_rgb(110, 170, 255);
const THRESHOLD: egui::Color32 = egui::Color32::from_gray(150);
const RATED: egui::Color32 = egui::Color32::from_rgb(255, 170, 60);

#[cfg(test)]
mod tests {
    use super::*;

    /// Where a curve falls through F_att = 0.5 (log10 of the distance).
    fn half_way(points: &[[f64; 2]]) -> f64 {
        points
            .iter()
            .find(|p| p[1] < 0.5)
            .map_or(f64::INFINITY, |p| p[0])
    }

    #[test]
    fn the_table_rows_fall_off_where_they_reach_on_one_axis() {
        let row = |d: f64| {
            let r = OGRE_TABLE.iter().find(|r| r.distance == d).expect("a row");
            Attenuation::new(r.constant as f32, r.linear as f32, r.quadratic as f32)
        };
        let (near, far) = (curve(&row(7.0)), curve(&row(3250.0)));
        assert_eq!(near[0][0], far[0][0], "one axis for every light");
        let apart = half_way(&far) - half_way(&near);
        assert!(apart > 2.0, "7 and 3250 fall off {apart} decades apart");
    }

    #[test]
    fn the_distance_axis_reads_in_units_at_every_decade() {
        let labels: Vec<String> = (-1..=4).map(|x| distance_label(f64::from(x))).collect();
        assert_eq!(labels, ["0.1", "1", "10", "100", "1000", "10000"]);
    }
}
