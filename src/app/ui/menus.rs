//! The menu bar and the status bar: they read the editor and push actions.

use super::shortcuts;
use crate::app::action::{Action, Editor, Level, Window};
use crate::app::document::Origin;
use crate::app::files::shader_dir;
use crate::scene::preset::BUILTIN_PRESETS;

/// The menu bar: File, Edit, Presets, View and the tool windows.
pub fn menu_ui(ui: &mut egui::Ui, editor: &Editor, actions: &mut Vec<Action>) {
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| file_menu(ui, editor, actions));
        ui.menu_button("Edit", |ui| {
            let doc = editor.document();
            let undo = shortcuts::button(ui, "Undo", &shortcuts::UNDO);
            if ui.add_enabled(doc.can_undo(), undo).clicked() {
                actions.push(Action::Undo);
            }
            let redo = shortcuts::button(ui, "Redo", &shortcuts::REDO);
            if ui.add_enabled(doc.can_redo(), redo).clicked() {
                actions.push(Action::Redo);
            }
        });
        ui.menu_button("Presets", |ui| {
            for p in &BUILTIN_PRESETS {
                let current =
                    matches!(editor.document().origin(), Origin::Builtin(b) if b.name == p.name);
                if ui.selectable_label(current, p.label).clicked() {
                    actions.push(Action::OpenBuiltin(p.name));
                    ui.close();
                }
            }
        });
        ui.menu_button("View", |ui| view_menu(ui, editor, actions));
        ui.separator();
        let tools = [
            (
                "Screenshot…",
                Window::Screenshot,
                format!(
                    "{} exports at once",
                    ui.ctx().format_shortcut(&shortcuts::SCREENSHOT)
                ),
            ),
            (
                "Quality…",
                Window::Quality,
                "What each rendering configuration costs and how far it is from exact".to_owned(),
            ),
            (
                "Compare…",
                Window::Compare,
                "A/B: a held frame, a preset or the f64 reference beside the live frame".to_owned(),
            ),
            (
                "Shader…",
                Window::Shader,
                "The WGSL this scene runs, and what it leaves out".to_owned(),
            ),
        ];
        for (text, window, hint) in tools {
            if ui.button(text).on_hover_text(hint).clicked() {
                actions.push(Action::Show(window, true));
            }
        }
    });
}

fn file_menu(ui: &mut egui::Ui, editor: &Editor, actions: &mut Vec<Action>) {
    let item = |ui: &mut egui::Ui, actions: &mut Vec<Action>, text, shortcut, action| {
        if ui.add(shortcuts::button(ui, text, shortcut)).clicked() {
            actions.push(action);
        }
    };
    item(ui, actions, "New", &shortcuts::NEW, Action::New);
    item(ui, actions, "Open…", &shortcuts::OPEN, Action::Open);
    ui.menu_button("Open recent", |ui| {
        if editor.recent().is_empty() {
            ui.label("(none yet)");
        }
        for p in editor.recent() {
            if ui.button(p.display().to_string()).clicked() {
                actions.push(Action::OpenPath(p.clone()));
            }
        }
    });
    item(ui, actions, "Save", &shortcuts::SAVE, Action::Save);
    item(ui, actions, "Save As…", &shortcuts::SAVE_AS, Action::SaveAs);
    ui.separator();
    item(
        ui,
        actions,
        "Export screenshot…",
        &shortcuts::SCREENSHOT,
        Action::Show(Window::Screenshot, true),
    );
    let mut native = editor.native_dialogs();
    if ui
        .checkbox(&mut native, "Use system file dialogs")
        .changed()
    {
        actions.push(Action::UseNativeDialogs(native));
    }
    ui.separator();
    item(ui, actions, "Quit", &shortcuts::QUIT, Action::Quit);
}

/// The View menu: shader reload, helpers, watching, windows.
fn view_menu(ui: &mut egui::Ui, editor: &Editor, actions: &mut Vec<Action>) {
    let reload = shortcuts::button(ui, "Reload shaders", &shortcuts::RELOAD_SHADERS);
    if ui
        .add_enabled(shader_dir().is_some(), reload)
        .on_disabled_hover_text("Set LIGHTLAB_SHADER_DIR to a folder with lighting.wgsl")
        .clicked()
    {
        actions.push(Action::ReloadShaders);
    }
    let nav = editor.navigation();
    let mut helpers = nav.show_helpers;
    if ui
        .checkbox(&mut helpers, "Light helpers")
        .on_hover_text(
            "The lights' icons, the selected light's reach (a point light's half and tenth \
             spheres, a spotlight's cones) and its gizmo; never in screenshots",
        )
        .changed()
    {
        actions.push(Action::ShowHelpers(helpers));
    }
    let mut all = nav.all_helpers;
    if ui
        .add_enabled(
            nav.show_helpers,
            egui::Checkbox::new(&mut all, "…of every light"),
        )
        .on_hover_text(
            "One compact ring for every other light too, not only the selected one's helpers",
        )
        .changed()
    {
        actions.push(Action::ShowAllHelpers(all));
    }
    let mut grid = nav.show_grid;
    if ui
        .checkbox(&mut grid, "Ground grid")
        .on_hover_text(
            "A grid on the floor under the scene and the world axes, with a drop line from \
             the selected light to the floor; its spacing is in the viewport's corner; never \
             in screenshots",
        )
        .changed()
    {
        actions.push(Action::ShowGrid(grid));
    }
    let mut range = nav.light_range;
    let measure = ui
        .checkbox(&mut range.measure, "Light range")
        .on_hover_text(
            "A histogram of the frame's luminance in stops from middle grey, the share of \
             clipped pixels and Meter, in the Rendering section; the viewport draws through \
             its float frame to measure it",
        )
        .changed();
    let clipping = ui
        .checkbox(&mut range.clipping, "Clipping overlay")
        .on_hover_text(
            "Stripes where a channel exceeds 1 after the exposure: what Clamp clips; never in \
             screenshots",
        )
        .changed();
    if measure || clipping {
        actions.push(Action::ShowLightRange(range));
    }
    if ui
        .add(egui::Button::new("Frame all").shortcut_text("Home"))
        .on_hover_text("The whole scene in view; the orbit turns around its centre")
        .clicked()
    {
        actions.push(Action::FrameAll);
    }
    ui.menu_button("Look from", |ui| {
        let keys = ["1", "Ctrl+1", "3", "Ctrl+3", "7", "Ctrl+7"];
        for (from, key) in crate::app::action::ViewFrom::ALL.into_iter().zip(keys) {
            let button = egui::Button::new(from.label()).shortcut_text(key);
            if ui.add(button).clicked() {
                actions.push(Action::ViewFrom(from));
            }
        }
    });
    let mut watching = editor.watching();
    if ui
        .checkbox(&mut watching, "Watch files")
        .on_hover_text(
            "Follow saves of the preset, its images and the shader made in another editor",
        )
        .changed()
    {
        actions.push(Action::WatchFiles(watching));
    }
    if ui.button("Quality…").clicked() {
        actions.push(Action::Show(Window::Quality, true));
    }
    if ui.button("Messages…").clicked() {
        actions.push(Action::Show(Window::Messages, true));
    }
}

/// The status bar: the Messages button and the newest message.
pub fn status_ui(ui: &mut egui::Ui, editor: &Editor, actions: &mut Vec<Action>) {
    let messages = &editor.messages;
    ui.horizontal(|ui| {
        if ui
            .button(format!("Messages ({})", messages.all().len()))
            .clicked()
        {
            let open = editor.windows().is_open(Window::Messages);
            actions.push(Action::Show(Window::Messages, !open));
        }
        if let Some(m) = messages.latest() {
            let first = m.text.lines().next().unwrap_or_default();
            let more = m.text.lines().count() > 1;
            let text = if more {
                format!("{first} (+ more, see Messages)")
            } else {
                first.to_owned()
            };
            ui.add(
                egui::Label::new(egui::RichText::new(text).color(level_colour(ui, m.level)))
                    .truncate(),
            )
            .on_hover_text(&m.text);
        }
    });
}

/// The colour of a message level.
#[must_use]
pub fn level_colour(ui: &egui::Ui, level: Level) -> egui::Color32 {
    match level {
        Level::Info => ui.visuals().text_color(),
        Level::Warning => egui::Color32::from_rgb(230, 180, 60),
        Level::Error => egui::Color32::from_rgb(240, 90, 80),
    }
}
