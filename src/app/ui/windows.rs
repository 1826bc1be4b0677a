//! The editor's windows and prompts: screenshot export, the message log, the Quality,
//! Shader and Compare windows, and the questions (discard changes, recover a crashed
//! session, a preset changed on disk). Each reads the editor and pushes actions.

use super::menus::level_colour;
use super::quality::Quality;
use super::shader_view::ShaderView;
use super::widgets::below_menu;
use crate::app::action::settings::MAX_SIDE;
use crate::app::action::{
    Action, Decision, DiskChoice, Editor, Level, ScreenshotSettings, ScreenshotSize, Window,
};
use crate::app::viewport::{Panel, Viewport};

/// Every open window and prompt (the docked tools are tabs: see [`tool`]); `quality`: the
/// report, which runs whether its tab shows or not.
pub fn windows(
    ctx: &egui::Context,
    quality: &mut Quality,
    editor: &mut Editor,
    viewport: &Panel,
    actions: &mut Vec<Action>,
) {
    screenshot_window(ctx, editor, viewport, actions);
    if let Some(e) = quality.poll(ctx) {
        editor.messages.error(e);
    }
    confirm_window(ctx, editor, actions);
    disk_prompt(ctx, editor, actions);
    recovery_window(ctx, editor, actions);
}

/// The body of a docked tool's tab: Compare, Quality, Shader or Messages (`quality` and
/// `shader_view`: what those keep).
pub fn tool(
    ui: &mut egui::Ui,
    tool: Window,
    (quality, shader_view): (&mut Quality, &mut ShaderView),
    editor: &Editor,
    viewport: &Panel,
    actions: &mut Vec<Action>,
) {
    match tool {
        Window::Compare => super::compare_window::ui(ui, viewport, actions),
        Window::Quality => {
            let asks = quality.ui(ui);
            if asks.start {
                actions.push(Action::RunQualityReport);
            }
            if asks.cancel {
                actions.push(Action::CancelQualityReport);
            }
        }
        Window::Shader => match &viewport.frame {
            Some(v) => {
                // The key does not depend on the camera: the document's scene, uncopied.
                let scene = editor.scene();
                let key = v.renderer.shader_key(scene);
                let samples = v.renderer.supported_samples(scene.render.msaa);
                let target = format!("{:?} output, MSAA {samples}", scene.render.output.encoding);
                shader_view.ui(ui, key, &v.renderer.shader_sources(), &target);
            }
            None => {
                ui.label("no wgpu renderer: no shader to show");
            }
        },
        Window::Messages => messages_ui(ui, editor),
        Window::Screenshot => {}
    }
}

fn recovery_window(ctx: &egui::Context, editor: &Editor, actions: &mut Vec<Action>) {
    let Some(offer) = &editor.prompts().recovery else {
        return;
    };
    let name = offer.path.as_ref().map_or_else(
        || "an untitled scene".to_owned(),
        |p| p.display().to_string(),
    );
    egui::Modal::new(egui::Id::unique("recover")).show(ctx, |ui| {
        ui.heading("Recover unsaved changes?");
        ui.label(format!(
            "lightlab did not close cleanly last time. Unsaved changes to {name} were kept."
        ));
        ui.horizontal(|ui| {
            if ui.button("Recover").clicked() {
                actions.push(Action::Recover(true));
            }
            if ui.button("Discard them").clicked() {
                actions.push(Action::Recover(false));
            }
        });
    });
}

fn messages_ui(ui: &mut egui::Ui, editor: &Editor) {
    egui::Grid::new("messages")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            for m in editor.messages.all().iter().rev() {
                let word = match m.level {
                    Level::Info => "info",
                    Level::Warning => "warning",
                    Level::Error => "error",
                };
                ui.colored_label(level_colour(ui, m.level), word);
                ui.add(egui::Label::new(&m.text).wrap());
                ui.end_row();
            }
        });
}

fn confirm_window(ctx: &egui::Context, editor: &Editor, actions: &mut Vec<Action>) {
    if editor.prompts().confirm.is_none() {
        return;
    }
    egui::Modal::new(egui::Id::unique("discard changes")).show(ctx, |ui| {
        ui.heading("Unsaved changes");
        ui.label(format!(
            "Discard the changes to {}?",
            editor.document().name()
        ));
        ui.horizontal(|ui| {
            for (text, decision) in [
                ("Save", Decision::Save),
                ("Discard changes", Decision::Discard),
                ("Cancel", Decision::Cancel),
            ] {
                if ui.button(text).clicked() {
                    actions.push(Action::Confirm(decision));
                }
            }
        });
    });
}

/// The prompt for a preset changed on disk while the document has unsaved edits.
fn disk_prompt(ctx: &egui::Context, editor: &Editor, actions: &mut Vec<Action>) {
    let Some(change) = &editor.prompts().disk else {
        return;
    };
    egui::Modal::new(egui::Id::unique("changed on disk")).show(ctx, |ui| {
        ui.heading("Changed on disk");
        ui.label(format!(
            "{} changed on disk, and you have unsaved edits.",
            change.path.display()
        ));
        ui.horizontal(|ui| {
            for (text, choice, hint) in [
                (
                    "Reload",
                    DiskChoice::Reload,
                    "Take the file (Undo brings your edits back)",
                ),
                (
                    "Keep mine",
                    DiskChoice::KeepMine,
                    "Keep your edits; Save overwrites the file",
                ),
                (
                    "Compare",
                    DiskChoice::Compare,
                    "Show the file as A beside your edits",
                ),
            ] {
                if ui.button(text).on_hover_text(hint).clicked() {
                    actions.push(Action::DiskChoice(choice));
                }
            }
        });
    });
}

fn screenshot_window(
    ctx: &egui::Context,
    editor: &Editor,
    viewport: &Panel,
    actions: &mut Vec<Action>,
) {
    if !editor.windows().screenshot {
        return;
    }
    let mut open = true;
    let viewport_size = viewport.frame.as_ref().and_then(Viewport::size);
    let mut settings = editor.screenshot().clone();
    egui::Window::new("Export screenshot")
        .open(&mut open)
        .default_pos(below_menu(ctx))
        .pivot(egui::Align2::CENTER_TOP)
        .resizable(false)
        .show(ctx, |ui| {
            settings_ui(ui, &mut settings, viewport_size);
            ui.horizontal(|ui| {
                if ui.button("Export").clicked() {
                    actions.push(Action::ExportScreenshot(None));
                }
                if ui.button("Export as…").clicked() {
                    actions.push(Action::ExportScreenshotAs);
                }
            });
            super::widgets::note(
                ui,
                &format!("Default file: {}", settings.default_path().display()),
            );
        });
    if &settings != editor.screenshot() {
        // Before an export pushed in the same frame, so it uses what is shown.
        actions.insert(0, Action::SetScreenshotSettings(settings));
    }
    if !open {
        actions.push(Action::Show(Window::Screenshot, false));
    }
}

/// The screenshot settings: size (the viewport's, 1080p, 4K or custom) and MSAA.
fn settings_ui(ui: &mut egui::Ui, s: &mut ScreenshotSettings, viewport: Option<(u32, u32)>) {
    let (vw, vh) = viewport.unwrap_or((1280, 720));
    ui.radio_value(
        &mut s.size,
        ScreenshotSize::Viewport,
        format!("Viewport ({vw}×{vh})"),
    );
    ui.radio_value(&mut s.size, ScreenshotSize::FullHd, "1080p (1920×1080)");
    ui.radio_value(&mut s.size, ScreenshotSize::UltraHd, "4K (3840×2160)");
    ui.horizontal(|ui| {
        ui.radio_value(&mut s.size, ScreenshotSize::Custom, "Custom");
        let w = ui.label("width");
        ui.add(egui::DragValue::new(&mut s.custom.0).range(1..=MAX_SIDE))
            .labelled_by(w.id);
        let h = ui.label("height");
        ui.add(egui::DragValue::new(&mut s.custom.1).range(1..=MAX_SIDE))
            .labelled_by(h.id);
    });
    egui::ComboBox::from_label("Screenshot MSAA")
        .selected_text(format!("{}×", s.msaa))
        .show_ui(ui, |ui| {
            for n in crate::scene::MSAA_COUNTS {
                ui.selectable_value(&mut s.msaa, n, format!("{n}×"));
            }
        });
    egui::ComboBox::from_label("File")
        .selected_text(s.format.label())
        .show_ui(ui, |ui| {
            for f in crate::app::action::PictureFormat::ALL {
                ui.selectable_value(&mut s.format, f, f.label());
            }
        })
        .response
        .on_hover_text(
            "PNG: the picture as shown, after the exposure and view transform. OpenEXR: the \
             light before them, for compositing. A name typed in Export as… picks by its \
             extension (.png or .exr).",
        );
}
