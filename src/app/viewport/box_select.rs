//! Box select: where the mouse scheme leaves a left-drag free (Blender's and Godot's, and
//! every scheme in fly mode), a left-drag that starts on empty space draws a rectangle, and
//! releasing it selects the lights whose icons lie inside (Shift or Ctrl: added to the
//! selection). A box around nothing changes nothing, as a click on empty space does not (a
//! click there gives the viewport the keys). Esc or a right click during the drag drops the
//! box and changes nothing.

use super::icons;
use super::picking::View;
use crate::app::action::{Action, Editor};
use crate::app::document::Selection;

/// A box being drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxSelect {
    /// Where the drag began.
    pub from: egui::Pos2,
    /// Where the pointer is now.
    pub to: egui::Pos2,
    /// Esc or a right click dropped it (nothing happens at the release).
    pub dropped: bool,
}

impl BoxSelect {
    /// The box on screen.
    #[must_use]
    pub fn rect(&self) -> egui::Rect {
        egui::Rect::from_two_pos(self.from, self.to)
    }
}

/// Starts (a left-drag where it is free, not on a handle or an icon: the caller checked),
/// follows and ends a box; true while one is drawn (the camera then stays put).
pub fn input(
    state: &mut Option<BoxSelect>,
    editor: &Editor,
    rect: egui::Rect,
    response: &egui::Response,
    actions: &mut Vec<Action>,
) -> bool {
    let control = &editor.navigation().control;
    if state.is_none()
        && response.drag_started_by(egui::PointerButton::Primary)
        && control.scheme.left_drag_free(control.mode)
        && let Some(from) = response.ctx.input(|i| i.pointer.press_origin())
    {
        *state = Some(BoxSelect {
            from,
            to: from,
            dropped: false,
        });
    }
    let Some(b) = state else { return false };
    if let Some(pos) = response.ctx.input(|i| i.pointer.latest_pos()) {
        b.to = pos;
    }
    let cancel = response.ctx.input(|i| {
        i.key_pressed(egui::Key::Escape) || i.pointer.button_pressed(egui::PointerButton::Secondary)
    });
    b.dropped |= cancel;
    if response.dragged_by(egui::PointerButton::Primary) {
        return true;
    }
    // Released (or the drag ended): select what the box holds.
    let done = *b;
    *state = None;
    if done.dropped {
        return true;
    }
    let scene = editor.render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let inside = done.rect();
    let boxed = icons::icons(&view, &scene)
        .into_iter()
        .filter(|i| inside.contains(i.at))
        .map(|i| i.light);
    let adding = response
        .ctx
        .input(|i| i.modifiers.shift || i.modifiers.command);
    let boxed: Vec<_> = boxed.collect();
    if boxed.is_empty() {
        return true;
    }
    let selection = if adding {
        Selection::of(editor.document().selection().iter().chain(boxed))
    } else {
        // The list's order, so the last light boxed is the active one.
        let mut boxed = boxed;
        boxed.sort_by_key(|l| {
            crate::app::document::LightId::all(&scene)
                .position(|x| x == *l)
                .unwrap_or(usize::MAX)
        });
        Selection::of(boxed)
    };
    if &selection != editor.document().selection() {
        actions.push(Action::Select(selection));
    }
    true
}

/// Paints the box being drawn.
pub fn paint(painter: &egui::Painter, rect: egui::Rect, state: Option<&BoxSelect>) {
    let Some(b) = state.filter(|b| !b.dropped) else {
        return;
    };
    let painter = painter.with_clip_rect(rect);
    let r = b.rect();
    painter.rect_filled(r, 0.0, egui::Color32::from_white_alpha(18));
    painter.rect_stroke(
        r,
        0.0,
        egui::Stroke::new(1.0, egui::Color32::from_white_alpha(200)),
        egui::StrokeKind::Inside,
    );
}
