//! The false-colour legends: a colour bar in a strip of its own beside the viewport's right
//! edge (the frame narrows by [`STRIP`] while it shows).
//!
//! - The attenuation view's: the Σ F_att each colour stands for. The colours come from the
//!   reference's `false_color` and the shader's mapping (log10(Σ F_att) / 2 + 0.5: 0.1 and
//!   less is blue, 10 and more is red), encoded as the frame is (sRGB in gamma-correct
//!   output), so the bar shows the frame's own colours.
//! - The False colour view transform's: its bands of stops from middle grey
//!   (`tone::FALSE_COLOUR_BANDS`), written as they are in either encoding. It
//!   wins where both would show: the transform is the frame's last step.

use crate::reference::shading::false_color;
use crate::reference::tonemap::false_colour;
use crate::scene::{DebugView, Scene, ViewTransform};
use crate::tone::{FALSE_COLOUR_BANDS, MIDDLE_GREY};

/// The values the bar labels, from the top.
pub const TICKS: [f64; 5] = [10.0, 3.0, 1.0, 0.3, 0.1];

/// The width of the legend's strip beside the viewport (points).
pub const STRIP: f32 = 84.0;

/// Whether `scene` shows a legend (and the viewport leaves it its strip).
#[must_use]
pub fn shown(scene: &Scene) -> bool {
    scene.render.debug_view == DebugView::Attenuation || shows_stops(scene)
}

/// Whether `scene`'s legend is the False colour transform's.
fn shows_stops(scene: &Scene) -> bool {
    scene.render.output.view_transform == ViewTransform::FalseColour
}

/// The stops the False colour bar spans, bottom to top.
pub const STOPS: (f64, f64) = (-12.0, 8.5);

/// The stops from middle grey at bar position `t` of the False colour legend.
#[must_use]
pub fn stops_at(t: f64) -> f64 {
    STOPS.0 + t * (STOPS.1 - STOPS.0)
}

/// The False colour band colour at bar position `t`, as the frame shows it.
#[must_use]
pub fn band_colour_at(t: f64) -> egui::Color32 {
    let c = false_colour(glam::DVec3::splat(MIDDLE_GREY * stops_at(t).exp2()));
    let b = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    egui::Color32::from_rgb(b(c.x), b(c.y), b(c.z))
}

/// The bar's rectangle beside a viewport of `rect` (points): in the strip at its right.
#[must_use]
pub fn bar_rect(rect: egui::Rect) -> egui::Rect {
    let height = (rect.height() * 0.5).clamp(80.0, 320.0);
    egui::Rect::from_min_size(
        egui::pos2(rect.right() + 20.0, rect.center().y - height / 2.0),
        egui::vec2(14.0, height),
    )
}

/// Where in the bar (0 bottom, 1 top) Σ F_att = `value` sits.
#[must_use]
pub fn position(value: f64) -> f64 {
    (value.max(1e-30).log10() / 2.0 + 0.5).clamp(0.0, 1.0)
}

/// The 8-bit colour the frame shows at bar position `t`, for `scene`'s output encoding.
#[must_use]
pub fn colour_at(scene: &Scene, t: f64) -> egui::Color32 {
    let c = false_color(t);
    let encode = |v: f64| {
        let v = if scene.render.output.is_srgb() {
            crate::texels::linear_to_srgb(v)
        } else {
            v
        };
        (v.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    egui::Color32::from_rgb(encode(c.x), encode(c.y), encode(c.z))
}

/// Paints the legend `scene` shows, if any.
pub fn paint(painter: &egui::Painter, rect: egui::Rect, scene: &Scene) {
    if shows_stops(scene) {
        let at = |s: f64| (s - STOPS.0) / (STOPS.1 - STOPS.0);
        // The grey band (±0.5) is labelled at its middle, middle grey; the white above the
        // top edge is what clips. The labels fit the strip.
        let mut ticks: Vec<(f64, String)> = FALSE_COLOUR_BANDS
            .iter()
            .filter(|(edge, _)| edge.abs() != 0.5)
            .map(|&(edge, _)| (at(edge), format!("{edge:+}")))
            .collect();
        ticks.push((at(0.0), "0 18%".to_owned()));
        paint_bar(painter, bar_rect(rect), band_colour_at, &ticks, "stops");
        return;
    }
    if !shown(scene) {
        return;
    }
    // The ends stand for everything beyond them.
    let ticks: Vec<(f64, String)> = TICKS
        .iter()
        .map(|&v| {
            let label = if v >= TICKS[0] {
                format!("≥{v}")
            } else if v <= TICKS[TICKS.len() - 1] {
                format!("≤{v}")
            } else {
                format!("{v}")
            };
            (position(v), label)
        })
        .collect();
    paint_bar(
        painter,
        bar_rect(rect),
        |t| colour_at(scene, t),
        &ticks,
        "Σ F_att",
    );
}

/// The text colour and font of a legend's labels.
#[must_use]
pub fn label_style() -> (egui::Color32, egui::FontId) {
    (egui::Color32::from_gray(230), egui::FontId::monospace(11.0))
}

/// Paints a colour bar in `bar`: `colour(t)` for each row (t 0 at the bottom, 1 at the top),
/// a tick and its label at each (t, label) of `ticks`, and `title` above it. The attenuation
/// view's legend and the A/B difference's share it.
pub fn paint_bar(
    painter: &egui::Painter,
    bar: egui::Rect,
    colour: impl Fn(f64) -> egui::Color32,
    ticks: &[(f64, String)],
    title: &str,
) {
    let rows = bar.height().round().max(1.0) as usize;
    for k in 0..rows {
        let t = 1.0 - (k as f64 + 0.5) / rows as f64;
        let y = bar.top() + k as f32;
        painter.rect_filled(
            egui::Rect::from_min_max(egui::pos2(bar.left(), y), egui::pos2(bar.right(), y + 1.0)),
            0.0,
            colour(t),
        );
    }
    let (text, font) = label_style();
    for (t, label) in ticks {
        let y = bar.bottom() - *t as f32 * bar.height();
        painter.line_segment(
            [egui::pos2(bar.right(), y), egui::pos2(bar.right() + 4.0, y)],
            egui::Stroke::new(1.0, text),
        );
        painter.text(
            egui::pos2(bar.right() + 6.0, y),
            egui::Align2::LEFT_CENTER,
            label,
            font.clone(),
            text,
        );
    }
    painter.text(
        egui::pos2(bar.center().x, bar.top() - 6.0),
        egui::Align2::CENTER_BOTTOM,
        title,
        font,
        text,
    );
}
