//! The attenuation view's legend: a colour bar in a strip of its own beside the viewport's
//! right edge (the frame narrows by [`STRIP`] while it shows), with the Σ F_att each colour
//! stands for. The colours come from the reference's `false_color` and
//! the shader's mapping (log10(Σ F_att) / 2 + 0.5: 0.1 and less is blue, 10 and more is red), encoded
//! as the frame is (sRGB in gamma-correct output), so the bar shows the frame's own colours.

use crate::reference::shading::false_color;
use crate::scene::{DebugView, OutputEncoding, Scene};

/// The values the bar labels, from the top.
pub const TICKS: [f64; 5] = [10.0, 3.0, 1.0, 0.3, 0.1];

/// The width of the legend's strip beside the viewport (points).
pub const STRIP: f32 = 84.0;

/// Whether `scene` shows the legend (and the viewport leaves it its strip).
#[must_use]
pub fn shown(scene: &Scene) -> bool {
    scene.render.debug_view == DebugView::Attenuation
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
        let v = if scene.render.output == OutputEncoding::GammaCorrect {
            crate::texels::linear_to_srgb(v)
        } else {
            v
        };
        (v.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    egui::Color32::from_rgb(encode(c.x), encode(c.y), encode(c.z))
}

/// Paints the legend when `scene` shows the attenuation view.
pub fn paint(painter: &egui::Painter, rect: egui::Rect, scene: &Scene) {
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
