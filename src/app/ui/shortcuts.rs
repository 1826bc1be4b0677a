//! Every keyboard shortcut of the editor, defined once.
//!
//! The menus show these with `ctx.format_shortcut` (so the text matches the platform), and
//! [`pressed`] is the one place they are handled, turning key presses into actions. The
//! viewport's own keys (W A S D Q E to fly) are navigation and live in `viewport::camera_control`.

use egui::{Key, KeyboardShortcut, Modifiers};

use crate::app::action::Action;

/// Undo.
pub const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
/// Redo.
pub const REDO: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
/// Redo, the other common binding.
pub const REDO_ALT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
/// New document.
pub const NEW: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::N);
/// Open a preset.
pub const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
/// Save.
pub const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
/// Save as.
pub const SAVE_AS: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::S);
/// Quit.
pub const QUIT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Q);
/// Export a screenshot with the current settings.
pub const SCREENSHOT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F12);
/// Reload the shaders.
pub const RELOAD_SHADERS: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::R);
/// Frame the selected light.
pub const FRAME_SELECTED: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F);
/// Frame all (as in Blender and Godot).
pub const FRAME_ALL: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Home);
/// Select every light.
pub const SELECT_ALL: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::A);
/// Show A or B, in the comparison's toggle mode.
pub const TOGGLE_AB: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::T);

/// A shortcut, the action it makes, and what it does in words.
pub type Binding = (KeyboardShortcut, fn() -> Action, &'static str);

/// Every shortcut with what it does, in the order they are matched: a shortcut with Shift
/// comes before the same one without, since egui's matching ignores an extra Shift.
pub const ALL: [Binding; 14] = [
    (REDO, || Action::Redo, "redo"),
    (REDO_ALT, || Action::Redo, "redo"),
    (
        UNDO,
        || Action::Undo,
        "undo (one step per drag or typed value)",
    ),
    (SAVE_AS, || Action::SaveAs, "save as"),
    (SAVE, || Action::Save, "save"),
    (
        OPEN,
        || Action::Open,
        "open (asks before discarding changes)",
    ),
    (NEW, || Action::New, "new (asks before discarding changes)"),
    (
        QUIT,
        || Action::Quit,
        "quit (asks before discarding changes)",
    ),
    (
        SCREENSHOT,
        || Action::ExportScreenshot(None),
        "export a screenshot with the current settings",
    ),
    (
        RELOAD_SHADERS,
        || Action::ReloadShaders,
        "reload the shaders (a broken one keeps the last good one)",
    ),
    (
        FRAME_SELECTED,
        || Action::FrameSelected,
        "frame the selected light (turn to it, move to see it and its reach) or object",
    ),
    (
        FRAME_ALL,
        || Action::FrameAll,
        "frame all (the whole scene in view, orbiting its centre; F on the sun too)",
    ),
    (
        SELECT_ALL,
        || Action::SelectAllLights,
        "select every light (in a text field: all its text)",
    ),
    (
        TOGGLE_AB,
        || Action::ToggleAB,
        "show A or B of the comparison (switches to toggle mode)",
    ),
];

/// The actions of this frame's shortcuts. While a text field has focus, undo and redo are
/// the field's own.
pub fn pressed(ctx: &egui::Context, actions: &mut Vec<Action>) {
    let typing = ctx.text_edit_focused();
    for (shortcut, action, _) in ALL {
        let text_owns_it = typing
            && [
                UNDO,
                REDO,
                REDO_ALT,
                FRAME_SELECTED,
                FRAME_ALL,
                SELECT_ALL,
                TOGGLE_AB,
            ]
            .contains(&shortcut);
        if !text_owns_it && ctx.input_mut(|i| i.consume_shortcut(&shortcut)) {
            actions.push(action());
        }
    }
}

/// A menu button with its shortcut shown at the right.
pub fn button(ui: &egui::Ui, text: &str, shortcut: &KeyboardShortcut) -> egui::Button<'static> {
    egui::Button::new(text.to_owned()).shortcut_text(ui.ctx().format_shortcut(shortcut))
}
