//! The small widgets the panels and windows share: two-column grids of labelled rows,
//! sliders and drag values that commit once, colour rows with an intensity, notes, and where
//! a window first opens.
//!
//! Every input widget carries an accessible name (the label it is `labelled_by`, or its own
//! text), which screen readers and the kittest UI tests both use.

use egui::{DragValue, Response, Ui};

use crate::app::action::Action;
use crate::scene::{Limit, OutputEncoding, Scene};
use crate::texels::{linear_to_srgb, srgb_to_linear};

/// Where windows first open: centred, below the menu bar (never over it).
#[must_use]
pub fn below_menu(ctx: &egui::Context) -> egui::Pos2 {
    ctx.content_rect().center_top() + egui::vec2(0.0, 60.0)
}

/// Pushes an [`Action::Edit`] when the widgets changed the copy `edited` of `original`.
pub fn push_edit(original: &Scene, edited: Scene, actions: &mut Vec<Action>) {
    if edited != *original {
        actions.push(Action::Edit(Box::new(edited)));
    }
}

/// The two-column grid every panel section uses: labels left, widgets right.
pub fn grid(ui: &mut Ui, id: &str, add: impl FnOnce(&mut Ui)) {
    egui::Grid::new(id)
        .num_columns(2)
        .spacing([8.0, 4.0])
        .min_col_width(LABEL_WIDTH)
        .show(ui, add);
}

/// The width of the grids' label column.
pub const LABEL_WIDTH: f32 = 84.0;

/// What a slider's value field and spacing take beside it.
pub const SLIDER_ROOM: f32 = 90.0;

/// A slider as wide as the grid's widget column allows, leaving room for its value field.
pub fn wide_slider(ui: &mut Ui, slider: egui::Slider<'_>) -> Response {
    ui.spacing_mut().slider_width = (ui.available_width() - SLIDER_ROOM).clamp(80.0, 320.0);
    ui.add(slider)
}

/// One grid row: `label`, then the widget `add` makes, named by the label.
pub fn row(ui: &mut Ui, label: &str, add: impl FnOnce(&mut Ui) -> Response) -> Response {
    let l = ui.label(label);
    let r = add(ui).labelled_by(l.id);
    ui.end_row();
    r
}

/// A drag value for a number: committed once when typed (Enter or leaving the field), so a
/// typed value is one undo step, never one per keystroke; the range bounds what the user
/// drags or types, never the value shown (showing a field must not edit the scene).
pub fn drag_value<'a>(value: &'a mut f32, speed: f64, limit: &Limit) -> DragValue<'a> {
    DragValue::new(value)
        .speed(speed)
        .range(limit.ui_range())
        .clamp_existing_to_range(false)
        .max_decimals(6)
        .update_while_editing(false)
}

/// A slider whose range bounds what the user drags or types, never the value shown: a value
/// outside it (from a file, or another control) stays as it is until the user moves it.
pub fn slider(value: &mut f32, range: std::ops::RangeInclusive<f32>) -> egui::Slider<'_> {
    egui::Slider::new(value, range).clamping(egui::SliderClamping::Edits)
}

/// `x` with three significant digits (0.0500, 0.800, 12.5, 100), for intensities.
#[must_use]
pub fn significant(x: f64) -> String {
    let magnitude = if x > 0.0 { x.log10().floor() } else { 0.0 };
    let decimals = (2.0 - magnitude).clamp(0.0, 6.0) as usize;
    format!("{x:.decimals$}")
}

/// `x` with one decimal, for sliders (display only: the value keeps its precision).
#[must_use]
pub fn one_decimal(x: f64, _: std::ops::RangeInclusive<usize>) -> String {
    format!("{x:.1}")
}

/// A grid row with a drag value; a typed value outside its range is clamped and said so in
/// the messages ([`notice`]).
pub fn drag_row(ui: &mut Ui, label: &str, value: &mut f32, speed: f64, limit: &Limit) -> bool {
    let typed = std::cell::Cell::new(None);
    let r = row(ui, label, |ui| {
        ui.add(drag_value(value, speed, limit).custom_parser(|t| note_typed(t, &typed)))
    });
    tell_if_clamped(ui, label, typed.get(), limit);
    r.changed()
}

/// Parses a typed number as egui does (spaces ignored, '−' for '-') and keeps it in `typed`.
fn note_typed(text: &str, typed: &std::cell::Cell<Option<f64>>) -> Option<f64> {
    let text: String = text
        .chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| if c == '−' { '-' } else { c })
        .collect();
    let v = text.parse::<f64>().ok()?;
    typed.set(Some(v));
    Some(v)
}

/// Says in the messages that a typed `value` for `label` fell outside `limit`'s range and
/// what it became.
fn tell_if_clamped(ui: &Ui, label: &str, typed: Option<f64>, limit: &Limit) {
    let Some(v) = typed else { return };
    let (lo, hi) = (f64::from(limit.ui.0), f64::from(limit.ui.1));
    let side = if v < lo {
        format!("below the least value, {}", crate::numbers::typed(lo))
    } else if v > hi {
        format!("above the most, {}", crate::numbers::typed(hi))
    } else {
        return;
    };
    notice(
        ui,
        format!(
            "{label}: {} is {side}; it was set to {}",
            crate::numbers::typed(v),
            crate::numbers::typed(v.clamp(lo, hi))
        ),
    );
}

const NOTICES: &str = "lightlab notices";

/// Leaves a message for the user; the app takes these once a frame ([`take_notices`]) and
/// shows them in the messages.
pub fn notice(ui: &Ui, text: String) {
    ui.data_mut(|d| {
        d.get_temp_mut_or_default::<Vec<String>>(egui::Id::unique(NOTICES))
            .push(text);
    });
}

/// The messages left this frame by [`notice`].
#[must_use]
pub fn take_notices(ctx: &egui::Context) -> Vec<String> {
    ctx.data_mut(|d| d.remove_temp::<Vec<String>>(egui::Id::unique(NOTICES)))
        .unwrap_or_default()
}

/// `x` with three decimals and no "-0.000".
#[must_use]
pub fn three_decimals(x: f64) -> String {
    let s = format!("{x:.3}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// A grid row with three drag values for a vector.
pub fn vec3_row(ui: &mut Ui, label: &str, v: &mut [f32; 3], speed: f64, limit: &Limit) -> bool {
    ui.label(label);
    let changed = vec3_widgets(ui, label, v, speed, limit);
    ui.end_row();
    changed
}

/// Three drag values for a vector in a row, each named "`label` x" (y, z).
pub fn vec3_widgets(ui: &mut Ui, label: &str, v: &mut [f32; 3], speed: f64, limit: &Limit) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let typed = std::cell::Cell::new(None);
            let r = ui
                .add(
                    DragValue::new(&mut v[i])
                        .speed(speed)
                        .range(limit.ui_range())
                        .clamp_existing_to_range(false)
                        .custom_formatter(|x, _| three_decimals(x))
                        .custom_parser(|t| note_typed(t.trim_start_matches(axis), &typed))
                        .update_while_editing(false)
                        .prefix(format!("{axis} ")),
                )
                .accessible_name(format!("{label} {axis}"));
            tell_if_clamped(ui, &format!("{label} {axis}"), typed.get(), limit);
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

/// The colour temperatures the "K" menu offers.
const TEMPERATURES: [(&str, f32); 6] = [
    ("Candle 1900 K", 1900.0),
    ("Tungsten 2700 K", 2700.0),
    ("Halogen 3200 K", 3200.0),
    ("Daylight 5600 K", 5600.0),
    ("Overcast 6500 K", 6500.0),
    ("Blue sky 10000 K", 10_000.0),
];

/// A grid row for a colour: a swatch (hue, brightest channel 1) times an intensity, since
/// egui's picker stops at 1, and a "K" menu that sets the hue from a colour temperature. The
/// swatch shows what the renderer will write: in the classic look a value is written as-is
/// (so the picker treats it as sRGB-encoded), gamma-correct output treats it as linear.
/// The intensity slider is named "`label` intensity". Returns whether it changed.
pub fn color_row(
    ui: &mut Ui,
    label: &str,
    c: &mut [f32; 3],
    limit: &Limit,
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
    let l = ui.label(label);
    ui.horizontal(|ui| {
        let mut picker = hue.map(to_picker);
        let r = ui.color_edit_button_rgb(&mut picker).labelled_by(l.id);
        if r.changed() {
            new_hue = picker.map(from_picker);
            changed = true;
        }
        ui.menu_button("K", |ui| {
            ui.label("Set the colour by temperature");
            for (name, k) in TEMPERATURES {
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
    ui.end_row();
    // The intensity on a row of its own: a logarithmic slider over five decades needs the
    // whole column to move by small steps (in the swatch's row it had 55 points).
    ui.label("");
    ui.horizontal(|ui| {
        // Its value field needs about 60 points; four decades (0.01 to 100, less typed).
        ui.spacing_mut().slider_width = (ui.available_width() - 64.0).clamp(80.0, 360.0);
        let s = ui
            .add(
                slider(&mut new_intensity, limit.ui_range())
                    .custom_formatter(|x, _| significant(x))
                    .logarithmic(true)
                    .smallest_positive(1e-2),
            )
            .accessible_name(format!("{label} intensity"));
        changed |= s.changed();
    });
    ui.end_row();
    if changed {
        *c = new_hue.map(|h| h * new_intensity);
    }
    changed
}

/// A short explanation under a control, at the body text's size (small text is hard to read).
pub fn note(ui: &mut Ui, text: &str) {
    ui.add(egui::Label::new(egui::RichText::new(text).weak()).wrap());
}

#[cfg(test)]
mod tests {
    use super::{kelvin_to_rgb, three_decimals};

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

    #[test]
    fn intensities_show_three_significant_digits() {
        assert_eq!(super::significant(0.05), "0.0500");
        assert_eq!(super::significant(0.8), "0.800");
        assert_eq!(super::significant(1.0), "1.00");
        assert_eq!(super::significant(12.5), "12.5");
        assert_eq!(super::significant(100.0), "100");
        assert_eq!(super::significant(0.0), "0.00");
    }

    #[test]
    fn numbers_keep_three_decimals_and_no_negative_zero() {
        assert_eq!(three_decimals(-0.0001), "0.000");
        assert_eq!(three_decimals(-0.0), "0.000");
        assert_eq!(three_decimals(0.5), "0.500");
        assert_eq!(three_decimals(-0.25), "-0.250");
        assert_eq!(three_decimals(-12.0), "-12.000");
    }
}
