//! The scene's own words: its description, saved with the preset (and rewritten at a save
//! when lights or containers came or went and the user left it as it was, see `apply`).

use egui::Ui;

use crate::app::action::Action;
use crate::app::document::Document;
use crate::app::ui::widgets::push_edit;

/// The description field; a typed change is one edit (one undo step while typing).
pub fn ui(ui: &mut Ui, doc: &Document, actions: &mut Vec<Action>) {
    let scene = doc.scene();
    let mut text = scene.description.clone();
    ui.label("Description");
    let r = ui.add(
        egui::TextEdit::multiline(&mut text)
            .desired_rows(2)
            .desired_width(f32::INFINITY)
            .hint_text("What this scene shows (saved with the preset)"),
    );
    if r.changed() {
        let mut edited = scene.clone();
        edited.description = text;
        push_edit(scene, edited, actions);
    }
}
