//! Text over the viewport: the figures (updates per second, the scene's GPU time, the
//! window's frame time, size and MSAA), the navigation hint, and the banner of a shader that
//! did not replace the last good one. Each line sits on a dark backing, readable on any
//! background.

use super::frame::Viewport;

/// Text over the viewport on a dark backing.
pub fn text(ui: &egui::Ui, pos: egui::Pos2, align: egui::Align2, text: &str, font: egui::FontId) {
    text_in(ui, pos, align, text, font, egui::Color32::from_gray(235));
}

/// [`text`] in `colour`.
pub fn text_in(
    ui: &egui::Ui,
    pos: egui::Pos2,
    align: egui::Align2,
    text: &str,
    font: egui::FontId,
    colour: egui::Color32,
) {
    on_plate(ui.painter(), pos, align, text, font, colour);
}

/// `text` in `colour` on a dark plate, readable over any frame (a white face, a bright
/// sky): the viewport's labels.
pub fn on_plate(
    painter: &egui::Painter,
    pos: egui::Pos2,
    align: egui::Align2,
    text: &str,
    font: egui::FontId,
    colour: egui::Color32,
) {
    if text.is_empty() {
        return;
    }
    let galley = painter.layout_no_wrap(text.to_owned(), font, colour);
    let rect = align.anchor_size(pos, galley.size());
    painter.rect_filled(
        rect.expand2(egui::vec2(5.0, 2.0)),
        3.0,
        egui::Color32::from_black_alpha(170),
    );
    painter.galley(rect.min, galley, colour);
}

/// The overlay's figures: updates per second, the scene's cost (GPU time where the device
/// has timestamps), the window's frame time, the size and MSAA. While no frame is being
/// drawn (none for [`super::frame::IDLE_AFTER`]) it starts with "idle" and the rate is the last burst's.
#[must_use]
pub fn info(v: &Viewport, samples: u32) -> String {
    let Some((w, h)) = v.size() else {
        return String::new();
    };
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let rate = v.rates.updates_per_second();
    let refining = v.refined > 0 && v.refined < v.refine_samples;
    let mut parts = if v.waiting_for_pipelines() {
        vec!["preparing shaders (the last frame stays)".to_owned()]
    } else if v.rates.idle() && !refining {
        vec!["idle".to_owned(), format!("last burst {rate} updates/s")]
    } else if v.rates.idle() {
        Vec::new()
    } else {
        vec![format!("{rate} updates/s")]
    };
    if let Some(t) = v.last_frame_time {
        let what = if v.has_timestamps() { "GPU" } else { "wall" };
        parts.push(format!("scene {:.1} ms {what}", ms(t)));
    }
    if let Some(t) = v.rates.window_frame {
        parts.push(format!("window {:.0} ms", ms(t)));
    }
    if v.refined > 0 {
        let verb = if v.refined < v.refine_samples {
            "refining"
        } else {
            "refined"
        };
        parts.push(format!("{verb} {}/{}", v.refined, v.refine_samples));
    }
    if v.standing_in() {
        parts.push(format!(
            "{w}×{h} (a stand-in while its shaders are made ready)"
        ));
    } else if v.showing_reduced() {
        parts.push(format!("{w}×{h} (reduced while dragging)"));
    } else {
        parts.push(format!("{w}×{h}  ·  MSAA {samples}"));
    }
    parts.join("  ·  ")
}

/// The figures' line over the top of `rect`, wrapped to its width (a narrow viewport gets
/// two lines rather than a clipped one).
pub fn info_line(ui: &egui::Ui, rect: egui::Rect, text: &str, colour: egui::Color32) {
    if text.is_empty() {
        return;
    }
    let painter = ui.painter();
    let width = (rect.width() - 16.0).max(120.0);
    let galley = painter.layout(
        text.to_owned(),
        egui::FontId::monospace(13.0),
        colour,
        width,
    );
    let at = rect.left_top() + egui::vec2(8.0, 6.0);
    painter.rect_filled(
        egui::Rect::from_min_size(at, galley.size()).expand2(egui::vec2(5.0, 2.0)),
        3.0,
        egui::Color32::from_black_alpha(170),
    );
    painter.galley(at, galley, colour);
}

/// The colour of the figures: dimmed while idle (they are the last burst's).
#[must_use]
pub fn info_colour(v: &Viewport) -> egui::Color32 {
    if v.rates.idle() {
        egui::Color32::from_gray(150)
    } else {
        egui::Color32::from_gray(235)
    }
}

/// The shader error banner over the top of the viewport.
pub fn shader_banner(painter: &egui::Painter, rect: egui::Rect, error: &str) {
    let text = format!("Shader not replaced: {error}");
    let galley = painter.layout(
        text,
        egui::FontId::proportional(13.0),
        egui::Color32::WHITE,
        rect.width() - 24.0,
    );
    let at = rect.left_top() + egui::vec2(12.0, 28.0);
    painter.rect_filled(
        egui::Rect::from_min_size(at, galley.size()).expand(5.0),
        4.0,
        egui::Color32::from_rgba_unmultiplied(150, 30, 30, 230),
    );
    painter.galley(at, galley, egui::Color32::WHITE);
}
