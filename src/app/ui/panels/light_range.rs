//! The light's range, under the Rendering section: a histogram of the frame's luminance in
//! stops from middle grey (egui_plot), the share of pixels Clamp would clip, and Meter, which
//! sets the exposure so the frame's log-average luminance lands on middle grey (once, or on
//! every measured frame). The figures are the viewport's (`render::tools::light_range`), measured
//! while View → Light range is on.

use egui::Ui;
use egui_plot::{Bar, BarChart, Plot, VLine};

use crate::app::action::{Action, LightRange};
use crate::app::document::Document;
use crate::app::ui::widgets::{note, push_edit};
use crate::render::tools::light_range::{BINS_PER_STOP, LightStats, RANGE, bin_stops};

/// The section; `stats` is the viewport's last measurement.
pub fn ui(
    ui: &mut Ui,
    doc: &Document,
    range: LightRange,
    stats: Option<&LightStats>,
    actions: &mut Vec<Action>,
) {
    let mut shown = range;
    ui.horizontal(|ui| {
        ui.checkbox(&mut shown.measure, "Light range")
            .on_hover_text("Measure each frame: histogram, clipped pixels, Meter");
        ui.checkbox(&mut shown.clipping, "Clipping overlay")
            .on_hover_text("Stripes where a channel exceeds 1 after the exposure");
    });
    if !range.measure {
        if shown != range {
            actions.push(Action::ShowLightRange(shown));
        }
        return;
    }
    let Some(stats) = stats else {
        note(ui, "Measuring the next frame…");
        if shown != range {
            actions.push(Action::ShowLightRange(shown));
        }
        return;
    };
    histogram(ui, stats);
    ui.label(format!(
        "{:.1} % of pixels clip (a channel above 1 after the exposure)",
        stats.clipped * 100.0
    ));
    let metered = stats.meter_ev();
    let scene = doc.scene();
    let current = scene.render.output.exposure_ev;
    ui.horizontal(|ui| {
        let meter = ui
            .button("Meter")
            .on_hover_text(format!(
                "Set the exposure so the log-average luminance ({:.3}) maps to middle grey \
                 (0.18): {metered:+.1} EV",
                stats.log_average
            ))
            .clicked();
        ui.checkbox(&mut shown.continuous_meter, "Continuous")
            .on_hover_text("Meter again on every frame the scene changes (off by default)");
        if (meter || shown.continuous_meter) && metered != current {
            let mut edited = scene.clone();
            edited.render.output.exposure_ev = metered;
            push_edit(scene, edited, actions);
        }
    });
    if shown != range {
        actions.push(Action::ShowLightRange(shown));
    }
}

/// The histogram: pixels per half stop from middle grey after the exposure, middle grey and
/// the clipping point (1.0, +2.47 stops) marked.
fn histogram(ui: &mut Ui, stats: &LightStats) {
    let width = 1.0 / BINS_PER_STOP as f64;
    let total = stats.pixels.max(1) as f64;
    let bars: Vec<Bar> = stats
        .bins
        .iter()
        .enumerate()
        .map(|(k, &n)| {
            let x = bin_stops(k) + width / 2.0;
            let clipped = bin_stops(k) >= CLIP_STOPS;
            Bar::new(x, 100.0 * f64::from(n) / total)
                .width(width * 0.9)
                .fill(if clipped {
                    egui::Color32::from_rgb(220, 60, 200)
                } else {
                    egui::Color32::from_gray(170)
                })
        })
        .collect();
    Plot::new("light range histogram")
        .height(110.0)
        .width((ui.available_width() - 8.0).max(120.0))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .include_x(RANGE.0)
        .include_x(RANGE.1)
        .include_y(0.0)
        .x_axis_label("stops from 18 % grey (after exposure)")
        .y_axis_label("% px")
        .show(ui, |plot| {
            plot.bar_chart(BarChart::new("pixels", bars));
            plot.vline(VLine::new("middle grey", 0.0).color(egui::Color32::from_gray(120)));
            plot.vline(
                VLine::new("1.0 (clips)", CLIP_STOPS).color(egui::Color32::from_rgb(220, 60, 200)),
            );
        });
}

/// Where 1.0 lies in stops from middle grey: log2(1 / 0.18).
const CLIP_STOPS: f64 = 2.473_931_188_332_412;
