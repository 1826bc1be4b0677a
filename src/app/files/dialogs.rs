//! File dialogs that never freeze or trap the editor.
//!
//! With a desktop portal (a D-Bus session), rfd's native dialog runs on a helper thread and
//! the answer is picked up on a later frame. Without one (a bare X server, a test), or when
//! the user turns native dialogs off, a small window with a path field asks instead. Either
//! way the app receives a [`Chosen`] path for the purpose it asked for.

use std::path::PathBuf;
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::app::action::{Chosen, Purpose};
use crate::scene::MapSlot;

/// A dialog's window title for `purpose`.
fn title(purpose: Purpose) -> &'static str {
    match purpose {
        Purpose::OpenPreset => "Open preset",
        Purpose::SavePreset => "Save preset as",
        Purpose::OpenMap(_, MapSlot::Diffuse) => "Open diffuse map",
        Purpose::OpenMap(_, MapSlot::Specular) => "Open specular map",
        Purpose::OpenMap(_, MapSlot::Emission) => "Open emission map",
        Purpose::OpenMap(_, MapSlot::Normal) => "Open normal map",
        Purpose::Screenshot => "Save screenshot as",
        Purpose::CompareWith => "Compare with preset",
        Purpose::OpenModel => "Add a model",
    }
}

/// Whether `purpose` asks for a file to write (else one to read).
const fn saves(purpose: Purpose) -> bool {
    matches!(purpose, Purpose::SavePreset | Purpose::Screenshot)
}

/// Whether a desktop portal is likely to answer rfd's dialogs.
#[must_use]
pub fn portal_available() -> bool {
    std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some()
}

/// The open dialog, if any.
#[derive(Debug, Default)]
pub struct Dialogs {
    native: Option<(Purpose, Receiver<Option<PathBuf>>)>,
    field: Option<(Purpose, String)>,
}

impl Dialogs {
    /// Whether a dialog is open.
    #[must_use]
    pub fn busy(&self) -> bool {
        self.native.is_some() || self.field.is_some()
    }

    /// Asks for a path; `suggested` pre-fills the field or names the default file (a folder,
    /// ending with a separator, is where the dialog opens); `native`: rfd's dialog, else
    /// the path field.
    pub fn ask(&mut self, purpose: Purpose, suggested: Option<PathBuf>, native: bool) {
        if self.busy() {
            return;
        }
        if native {
            let (tx, rx) = channel();
            let saves = saves(purpose);
            let title = title(purpose);
            std::thread::spawn(move || {
                let mut dialog = rfd::FileDialog::new().set_title(title);
                dialog = match purpose {
                    Purpose::OpenPreset | Purpose::SavePreset | Purpose::CompareWith => {
                        dialog.add_filter("lightlab preset", &["ron"])
                    }
                    Purpose::OpenMap(..) => dialog.add_filter("image", &["png", "jpg", "jpeg"]),
                    Purpose::Screenshot => dialog.add_filter("PNG image", &["png"]),
                    Purpose::OpenModel => {
                        dialog.add_filter("model (OBJ, glTF)", &["obj", "gltf", "glb"])
                    }
                };
                if let Some(s) = suggested.as_ref().filter(|s| s.is_dir()) {
                    dialog = dialog.set_directory(s);
                } else if let Some(s) = &suggested {
                    if let Some(dir) = s.parent().filter(|d| d.is_dir()) {
                        dialog = dialog.set_directory(dir);
                    }
                    if let Some(name) = s.file_name() {
                        dialog = dialog.set_file_name(name.to_string_lossy());
                    }
                }
                let answer = if saves {
                    dialog.save_file()
                } else {
                    dialog.pick_file()
                };
                let _ = tx.send(answer);
            });
            self.native = Some((purpose, rx));
        } else {
            let text = suggested
                .map(|p| p.display().to_string())
                .unwrap_or_default();
            self.field = Some((purpose, text));
        }
    }

    /// Shows the path field window (if open) and collects a finished answer.
    pub fn ui(&mut self, ctx: &egui::Context) -> Option<Chosen> {
        if let Some((purpose, rx)) = &self.native {
            let purpose = *purpose;
            match rx.try_recv() {
                Ok(answer) => {
                    self.native = None;
                    return answer.map(|path| Chosen { purpose, path });
                }
                Err(TryRecvError::Empty) => {
                    ctx.request_repaint_after(std::time::Duration::from_millis(100));
                }
                Err(TryRecvError::Disconnected) => self.native = None,
            }
            return None;
        }
        let (purpose, text) = self.field.as_mut()?;
        let purpose = *purpose;
        let mut result = None;
        let mut close = false;
        // Modal: nothing behind it changes while a path is being asked for; Escape or a click
        // outside cancels.
        let modal = egui::Modal::new(egui::Id::unique("path field")).show(ctx, |ui| {
            ui.heading(title(purpose));
            let label = ui.label("Path");
            let edit = ui
                .add(egui::TextEdit::singleline(text).desired_width(480.0))
                .labelled_by(label.id);
            if !edit.has_focus() && !edit.lost_focus() && ui.memory(|m| m.focused().is_none()) {
                edit.request_focus();
            }
            let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            ui.horizontal(|ui| {
                let verb = if saves(purpose) { "Save" } else { "Open" };
                if (ui.button(verb).clicked() || enter) && !text.trim().is_empty() {
                    result = Some(Chosen {
                        purpose,
                        path: PathBuf::from(text.trim()),
                    });
                    close = true;
                }
                if ui.button("Cancel").clicked() {
                    close = true;
                }
            });
        });
        if modal.should_close() {
            close = true;
        }
        if close {
            self.field = None;
        }
        result
    }
}
