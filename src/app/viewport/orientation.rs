//! The orientation widget in the viewport's top right corner: the world axes as the view
//! sees them (x red, y green, z blue; the positive ends filled and lettered, the negative
//! ones hollow). Clicking an end looks at the view's pivot from that axis, as Blender's and
//! Godot's widgets do. Keys, with the pointer over the viewport, on the digit row as
//! Blender's numpad: **1** front (from +z), **Ctrl+1** back, **3** right (from +x),
//! **Ctrl+3** left, **7** top (from +y), **Ctrl+7** bottom.

use crate::app::action::{Action, ViewFrom};
use crate::scene::Camera;

/// The widget's radius (points): where the axis ends sit.
const RADIUS: f32 = 30.0;
/// An end's radius (points); its hit area is the same disc.
const END: f32 = 8.0;
/// The gap between the widget and the viewport's edges (points).
const MARGIN: f32 = 14.0;

const COLOURS: [egui::Color32; 3] = [
    egui::Color32::from_rgb(230, 70, 60),
    egui::Color32::from_rgb(90, 200, 80),
    egui::Color32::from_rgb(70, 130, 240),
];

/// The widget's centre in the viewport `rect`.
#[must_use]
pub fn centre(rect: egui::Rect) -> egui::Pos2 {
    rect.right_top() + egui::vec2(-(RADIUS + END + MARGIN), RADIUS + END + MARGIN + 24.0)
}

/// The part of the viewport `rect` the widget covers.
#[must_use]
pub fn area(rect: egui::Rect) -> egui::Rect {
    egui::Rect::from_center_size(centre(rect), egui::Vec2::splat(2.0 * (RADIUS + END + 3.0)))
}

/// The six ends: (the view it gives, where it is on screen, its axis, positive, its depth
/// toward the eye), the nearest last (drawn on top, hit first).
#[must_use]
pub fn ends(rect: egui::Rect, camera: &Camera) -> Vec<(ViewFrom, egui::Pos2, usize, bool, f64)> {
    let b = camera.basis_f64();
    let c = centre(rect);
    let mut out: Vec<_> = ViewFrom::ALL
        .into_iter()
        .map(|v| {
            let a = v.axis();
            let k = (0..3).find(|&k| a[k] != 0.0).unwrap_or(0);
            let at = c + egui::vec2(a.dot(b.right) as f32, -(a.dot(b.up) as f32)) * RADIUS;
            (v, at, k, a[k] > 0.0, -a.dot(b.front))
        })
        .collect();
    out.sort_by(|x, y| x.4.total_cmp(&y.4));
    out
}

/// The preset view asked for this frame: a click on an end, or a key (only while the
/// pointer is over the viewport and no text field has focus).
pub fn input(
    ui: &egui::Ui,
    rect: egui::Rect,
    camera: &Camera,
    viewport: &egui::Response,
    actions: &mut Vec<Action>,
) {
    for (v, at, ..) in ends(rect, camera).into_iter().rev() {
        let id = ui.scope_id().with(("orientation", v.label()));
        let hit = egui::Rect::from_center_size(at, egui::Vec2::splat(2.0 * END));
        let response = ui
            .interact(hit, id, egui::Sense::click())
            .on_hover_text(v.label());
        if response.clicked() {
            actions.push(Action::ViewFrom(v));
            return;
        }
    }
    if !viewport.hovered() || ui.ctx().text_edit_focused() {
        return;
    }
    let keys = [
        (egui::Key::Num1, ViewFrom::PosZ, ViewFrom::NegZ),
        (egui::Key::Num3, ViewFrom::PosX, ViewFrom::NegX),
        (egui::Key::Num7, ViewFrom::PosY, ViewFrom::NegY),
    ];
    for (key, plain, ctrl) in keys {
        if ui.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, key)) {
            actions.push(Action::ViewFrom(ctrl));
        } else if ui.input_mut(|i| i.consume_key(egui::Modifiers::NONE, key)) {
            actions.push(Action::ViewFrom(plain));
        }
    }
}

/// Paints the widget.
pub fn paint(painter: &egui::Painter, rect: egui::Rect, camera: &Camera) {
    let c = centre(rect);
    let painter = painter.with_clip_rect(area(rect));
    painter.circle_filled(c, RADIUS + END + 2.0, egui::Color32::from_black_alpha(90));
    for (_, at, k, positive, _) in ends(rect, camera) {
        let colour = COLOURS[k];
        if positive {
            painter.line_segment([c, at], egui::Stroke::new(2.0, colour));
            painter.circle_filled(at, END, colour);
            painter.text(
                at,
                egui::Align2::CENTER_CENTER,
                ["X", "Y", "Z"][k],
                egui::FontId::monospace(11.0),
                egui::Color32::BLACK,
            );
        } else {
            painter.circle_filled(at, END, egui::Color32::from_black_alpha(160));
            painter.circle_stroke(at, END - 1.0, egui::Stroke::new(1.5, colour));
        }
    }
}
