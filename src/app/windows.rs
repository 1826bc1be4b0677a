//! The editor's menus, status bar, viewport area and windows (screenshot, messages, the
//! discard and recovery prompts): the parts of [`LightlabApp`] that draw, kept apart from the
//! state and the one place edits are applied (`app/mod.rs`).

use std::path::PathBuf;

use super::messages::Level;
use super::viewport::Viewport;
use super::{LightlabApp, Purpose, Replace, camera_control};
use crate::scene::Camera;
use crate::scene::preset::BUILTIN_PRESETS;

impl LightlabApp {
    pub(super) fn recovery_window(&mut self, ctx: &egui::Context) {
        let Some(offer) = &self.recovery_offer else {
            return;
        };
        let name = offer.path.as_ref().map_or_else(
            || "an untitled scene".to_owned(),
            |p| p.display().to_string(),
        );
        let mut choice = None;
        egui::Modal::new(egui::Id::unique("recover")).show(ctx, |ui| {
            ui.heading("Recover unsaved changes?");
            ui.label(format!(
                "lightlab did not close cleanly last time. Unsaved changes to {name} were kept."
            ));
            ui.horizontal(|ui| {
                if ui.button("Recover").clicked() {
                    choice = Some(true);
                }
                if ui.button("Discard them").clicked() {
                    choice = Some(false);
                }
            });
        });
        match choice {
            Some(true) => {
                if let Some(s) = self.recovery_offer.take() {
                    self.session = s;
                    self.history.clear();
                    self.update_asset_dir();
                    self.messages
                        .info(format!("Recovered the unsaved changes to {name}"));
                }
            }
            Some(false) => {
                self.recovery_offer = None;
                if let Some(d) = &self.data {
                    d.remove_recovery();
                }
            }
            None => {}
        }
    }

    pub(super) fn menu_ui(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Replace>) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").clicked() {
                    commands.push(Replace::New);
                }
                if ui.button("Open…  Ctrl+O").clicked() {
                    commands.push(Replace::Open);
                }
                ui.menu_button("Open recent", |ui| {
                    if self.session.recent.is_empty() {
                        ui.label("(none yet)");
                    }
                    for p in self.session.recent.clone() {
                        if ui.button(p.display().to_string()).clicked() {
                            commands.push(Replace::OpenPath(p));
                        }
                    }
                });
                if ui.button("Save  Ctrl+S").clicked() {
                    self.save();
                }
                if ui.button("Save As…  Ctrl+Shift+S").clicked() {
                    self.dialogs
                        .ask(Purpose::SavePreset, self.session.path.clone());
                }
                ui.separator();
                if ui.button("Export screenshot…").clicked() {
                    self.windows.screenshot = true;
                }
                ui.checkbox(&mut self.dialogs.use_native, "Use system file dialogs");
                ui.separator();
                if ui.button("Quit").clicked() {
                    commands.push(Replace::Quit);
                }
            });
            ui.menu_button("View", |ui| {
                let dir = Self::shader_dir();
                if ui
                    .add_enabled(dir.is_some(), egui::Button::new("Reload shaders  Ctrl+R"))
                    .on_disabled_hover_text(
                        "Set LIGHTLAB_SHADER_DIR to a folder with lighting.wgsl",
                    )
                    .clicked()
                    && let Some(d) = dir
                {
                    self.reload_shaders_from(&d);
                }
                if ui.button("Quality…").clicked() {
                    self.quality.open = true;
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(self.history.can_undo(), egui::Button::new("Undo  Ctrl+Z"))
                    .clicked()
                {
                    self.undo();
                }
                if ui
                    .add_enabled(
                        self.history.can_redo(),
                        egui::Button::new("Redo  Ctrl+Shift+Z"),
                    )
                    .clicked()
                {
                    self.redo();
                }
            });
            egui::ComboBox::from_label("Preset")
                .selected_text("built-in…")
                .show_ui(ui, |ui| {
                    for p in &BUILTIN_PRESETS {
                        if ui.selectable_label(false, p.label).clicked() {
                            commands.push(Replace::Builtin(p.name));
                        }
                    }
                });
            if ui
                .button("Screenshot…")
                .on_hover_text("F12 exports at once")
                .clicked()
            {
                self.windows.screenshot = true;
            }
            if ui
                .button("Quality…")
                .on_hover_text(
                    "What each rendering configuration costs and how far it is from exact",
                )
                .clicked()
            {
                self.quality.open = true;
            }
        });
    }

    pub(super) fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if ui
                .button(format!("Messages ({})", self.messages.all().len()))
                .clicked()
            {
                self.windows.messages = !self.windows.messages;
            }
            if let Some(m) = self.messages.latest() {
                let color = match m.level {
                    Level::Info => ui.visuals().text_color(),
                    Level::Warning => egui::Color32::from_rgb(230, 180, 60),
                    Level::Error => egui::Color32::from_rgb(240, 90, 80),
                };
                let first = m.text.lines().next().unwrap_or_default();
                let more = m.text.lines().count() > 1;
                ui.colored_label(
                    color,
                    if more {
                        format!("{first} (+ more, see Messages)")
                    } else {
                        first.to_owned()
                    },
                )
                .on_hover_text(&m.text);
            }
        });
    }

    pub(super) fn messages_window(&mut self, ctx: &egui::Context) {
        let mut open = self.windows.messages;
        egui::Window::new("Messages")
            .open(&mut open)
            .default_width(520.0)
            .show(ctx, |ui| {
                egui::ScrollArea::vertical()
                    .max_height(300.0)
                    .show(ui, |ui| {
                        for m in self.messages.all().iter().rev() {
                            let prefix = match m.level {
                                Level::Info => "ℹ",
                                Level::Warning => "⚠",
                                Level::Error => "✖",
                            };
                            ui.label(format!("{prefix} {}", m.text));
                        }
                    });
            });
        self.windows.messages = open;
    }

    pub(super) fn confirm_window(&mut self, ctx: &egui::Context) {
        let Some(action) = self.confirm.clone() else {
            return;
        };
        let mut decided: Option<bool> = None;
        let mut save_first = false;
        egui::Modal::new(egui::Id::unique("discard changes")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!(
                "Discard the changes to {}?",
                self.title().trim_start_matches("lightlab — ")
            ));
            ui.horizontal(|ui| {
                if ui.button("Save").clicked() {
                    save_first = true;
                }
                if ui.button("Discard changes").clicked() {
                    decided = Some(true);
                }
                if ui.button("Cancel").clicked() {
                    decided = Some(false);
                }
            });
        });
        if save_first {
            self.save();
            if !self.is_dirty() {
                decided = Some(true);
            }
        }
        match decided {
            Some(true) => {
                self.confirm = None;
                self.do_replace(action, ctx);
            }
            Some(false) => self.confirm = None,
            None => {}
        }
    }

    pub(super) fn viewport_ui(&mut self, ui: &mut egui::Ui, view_before: &Camera) {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        let (moved, animating) = self
            .session
            .camera
            .update(&mut self.session.view, &response);
        if moved || self.session.view != *view_before {
            self.request_render();
        }
        if animating {
            ui.ctx().request_repaint();
        }
        let scene = self.render_scene();
        if let (Some(smoke), Some(v)) = (&mut self.smoke, &mut self.viewport)
            && smoke.step(ui.ctx(), v.frames_rendered, v.last_frame_time, v.size())
        {
            v.request();
        }
        let Some(v) = &mut self.viewport else {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "no wgpu renderer",
                egui::FontId::proportional(18.0),
                egui::Color32::LIGHT_RED,
            );
            return;
        };
        if let Some(e) = v.paint(ui, rect, &scene) {
            self.messages.error(e.to_string());
        }
        for problem in v.renderer.take_texture_problems() {
            self.messages.warn(problem);
        }
        let info = match (v.last_frame_time, v.size()) {
            (Some(t), Some((w, h))) => format!(
                "{:.1} ms  ·  {w}×{h}  ·  MSAA {}",
                t.as_secs_f64() * 1e3,
                v.renderer.supported_samples(scene.render.msaa)
            ),
            _ => String::new(),
        };
        let painter = ui.painter();
        let gray = egui::Color32::from_gray(220);
        painter.text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            info,
            egui::FontId::monospace(12.0),
            gray,
        );
        let hint = match self.session.camera.mode {
            camera_control::CameraMode::Fly => {
                "click, then W A S D Q E to fly · right-drag to look · wheel zooms"
            }
            camera_control::CameraMode::Orbit => {
                "drag to orbit · Shift+drag or middle-drag to pan · wheel dollies"
            }
        };
        painter.text(
            rect.left_bottom() + egui::vec2(8.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            hint,
            egui::FontId::proportional(12.0),
            egui::Color32::from_gray(170),
        );
    }

    pub(super) fn screenshot_window(&mut self, ctx: &egui::Context) {
        if !self.windows.screenshot {
            return;
        }
        let mut open = true;
        let mut export: Option<Option<PathBuf>> = None;
        let viewport_size = self.viewport.as_ref().and_then(Viewport::size);
        egui::Window::new("Export screenshot")
            .open(&mut open)
            .resizable(false)
            .show(ctx, |ui| {
                self.session.screenshot.ui(ui, viewport_size);
                ui.horizontal(|ui| {
                    if ui.button("Export").clicked() {
                        export = Some(None);
                    }
                    if ui.button("Export as…").clicked() {
                        export = Some(Some(PathBuf::new()));
                    }
                });
                ui.small(format!(
                    "Default file: {}",
                    self.session.screenshot.default_path().display()
                ));
            });
        match export {
            Some(None) => {
                self.export_screenshot(None);
            }
            Some(Some(_)) => {
                let suggested = self.session.screenshot.default_path();
                self.dialogs.ask(Purpose::Screenshot, Some(suggested));
            }
            None => {}
        }
        self.windows.screenshot = open;
    }
}
