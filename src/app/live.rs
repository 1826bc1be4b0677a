//! The look-dev loop's file side: what a save in another editor does to the open scene.
//!
//! [`super::watch`] says which watched file changed; here each becomes an action and its
//! effect. A texture is read again and uploaded (a file that cannot be read, deleted or half
//! written, keeps the last good texture, with a message). The shader is rebuilt for every
//! specialisation the scene can reach and the general one, and replaces the old one only if
//! all build (else the error, with the file's line and column, shows in the messages and as
//! a banner on the viewport). The open preset is read again: if it does not parse (a save in
//! progress) nothing changes; if the document has no unsaved edits it becomes the file's
//! scene in one undo step; otherwise the user is asked: reload, keep mine, or compare (the
//! file's scene as A of the A/B comparison). Each applied change notes how long it took
//! from the save's first event to the new frame.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::watch::{Changed, Kind, Watch};
use super::{Action, LightlabApp};
use crate::scene::{Map, MapSlot, Scene, preset};

/// The answer to "the preset changed on disk, and you have unsaved edits".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiskChoice {
    /// Take the file's scene (one undo step: undo brings the edits back).
    Reload,
    /// Keep the scene as it is.
    KeepMine,
    /// Show the file's scene as A beside the edited one.
    Compare,
}

/// A preset that changed on disk while the document had unsaved edits.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskChange {
    /// The file.
    pub path: PathBuf,
    /// Its scene now.
    pub scene: Box<Scene>,
}

/// The state of the loop.
#[derive(Debug)]
pub struct Live {
    /// The watcher (None in tests built without a window).
    pub watch: Option<Watch>,
    /// Whether saved files are followed (View menu; default on). Ctrl+R works either way.
    pub enabled: bool,
    /// The question waiting for an answer.
    pub prompt: Option<DiskChange>,
    /// The file's scene the user answered "keep mine" or "compare" to: the same scene on a
    /// later event (a second event of one save, a touch) does not ask again.
    answered: Option<Scene>,
    /// The last shader error, shown as a banner until a good shader replaces it.
    pub shader_error: Option<String>,
    /// A change applied, waiting for its frame: when its first event came, the frame count
    /// then, and what changed.
    waiting: Option<(Instant, u64, String)>,
    /// The last latency from a save to its frame.
    pub last_latency: Option<Duration>,
}

impl Default for Live {
    fn default() -> Self {
        Self {
            watch: None,
            enabled: true,
            prompt: None,
            answered: None,
            shader_error: None,
            waiting: None,
            last_latency: None,
        }
    }
}

impl Live {
    /// Forgets the answer to the last prompt (after a save or a reload, the file and the
    /// document agree again, so a later change is news).
    pub fn forget_answer(&mut self) {
        self.answered = None;
    }
}

impl LightlabApp {
    /// The files the scene uses now: its preset, its image files, the shader files.
    #[must_use]
    pub fn watched_files(&self) -> Vec<(PathBuf, Kind)> {
        let mut files = Vec::new();
        if let Some(p) = self.doc.path() {
            files.push((p.to_owned(), Kind::Preset));
        }
        let dir = self.doc.asset_dir();
        for slot in MapSlot::ALL {
            if let Map::File(p) = slot.get(&self.doc.scene().material) {
                files.push((preset::resolve_map_path(p, dir.as_deref()), Kind::Texture));
            }
        }
        if let Some(dir) = Self::shader_dir() {
            for file in crate::render::shader::SourceFile::ALL {
                files.push((dir.join(file.name()), Kind::Shader));
            }
        }
        files
    }

    /// Each frame: follows the scene's files and turns settled changes into actions.
    pub(super) fn watch_files(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        if !self.live.enabled {
            return;
        }
        let files = self.watched_files();
        let Some(w) = &mut self.live.watch else {
            return;
        };
        w.set_files(&files);
        if let Some(p) = w.problem.take() {
            self.messages.warn(p);
        }
        let (ready, waiting) = w.poll(Instant::now());
        if waiting {
            ctx.request_repaint_after(super::watch::DEBOUNCE);
        }
        actions.extend(ready.into_iter().map(Action::FileChanged));
    }

    /// Watching on or off. Turned on, what changed while it was off is read now: the
    /// preset, the images, the shaders.
    pub(super) fn watch_files_on(&mut self, on: bool) {
        if on == self.live.enabled {
            return;
        }
        self.live.enabled = on;
        if !on {
            if let Some(w) = &mut self.live.watch {
                w.set_files(&[]);
            }
            self.messages
                .info("Not watching files (Ctrl+R still reloads the shaders)");
            return;
        }
        self.check_preset_on_disk();
        if let Some(v) = &mut self.viewport {
            v.renderer.reload_textures();
            v.request();
        }
        self.ui.thumbs.forget();
        if let Some(dir) = Self::shader_dir() {
            self.reload_shaders_from(&dir);
        }
        self.messages
            .info("Watching the preset, its images and the shaders");
    }

    /// A watched file changed.
    pub(super) fn file_changed(&mut self, change: &Changed) {
        match change.kind {
            Kind::Shader => {
                let dir = change.path.parent().map(Path::to_owned).unwrap_or_default();
                if self.reload_shaders_from(&dir) {
                    self.wait_for_frame(change.since, "the shader");
                }
            }
            Kind::Texture => self.texture_changed(change),
            Kind::Preset => self.preset_changed(change),
        }
    }

    fn texture_changed(&mut self, change: &Changed) {
        let path = &change.path;
        let Some(v) = &mut self.viewport else { return };
        match v.renderer.reload_texture_file(path) {
            Ok(true) => {
                v.request();
                self.ui.thumbs.forget();
                self.wait_for_frame(change.since, &path.display().to_string());
            }
            Ok(false) => {}
            Err(e) if !path.exists() => self.messages.warn(format!(
                "{} was deleted or moved; the last good texture stays in use ({e})",
                path.display()
            )),
            Err(e) => self.messages.warn(format!(
                "{e}; the last good texture stays in use (it is read again on its next change)"
            )),
        }
    }

    /// At start: the preset may have changed on disk while the editor was closed (the
    /// session restores the scene as last saved here). Treated as a change on disk, without
    /// a latency to report.
    pub(super) fn check_preset_on_disk(&mut self) {
        if let Some(path) = self.doc.path().map(Path::to_owned)
            && path.is_file()
        {
            self.preset_changed(&Changed {
                path,
                kind: Kind::Preset,
                since: Instant::now(),
            });
            self.live.waiting = None;
        }
    }

    fn preset_changed(&mut self, change: &Changed) {
        let path = &change.path;
        if self
            .doc
            .path()
            .is_none_or(|p| !crate::render::texture::same_file(p, path))
        {
            return;
        }
        let scene = match std::fs::read_to_string(path) {
            Err(_) if !path.exists() => {
                self.messages.warn(format!(
                    "{} was deleted or moved on disk; your scene stays (Save writes it again)",
                    path.display()
                ));
                return;
            }
            Err(e) => {
                self.messages.warn(format!(
                    "{}: cannot be read: {e}; the scene stays",
                    path.display()
                ));
                return;
            }
            Ok(text) => match preset::parse(&text, path) {
                Ok(scene) => scene,
                Err(e) => {
                    self.messages.warn(format!(
                        "{e}\n(the file changed on disk but does not read as a preset, perhaps \
                         a save in progress; the scene stays, and the file is read again on its \
                         next change)"
                    ));
                    return;
                }
            },
        };
        if &scene == self.doc.saved() || self.live.answered.as_ref() == Some(&scene) {
            // Our own save, a touch, or what the user already answered: nothing new.
            return;
        }
        if self.doc.is_dirty() {
            self.live.prompt = Some(DiskChange {
                path: path.clone(),
                scene: Box::new(scene),
            });
        } else {
            self.reload_from_disk(path, scene);
            self.wait_for_frame(change.since, &path.display().to_string());
        }
    }

    /// The answer to the disk prompt.
    pub(super) fn disk_choice(&mut self, choice: DiskChoice) {
        let Some(change) = self.live.prompt.take() else {
            return;
        };
        self.live.answered = (choice != DiskChoice::Reload).then(|| (*change.scene).clone());
        match choice {
            DiskChoice::Reload => self.reload_from_disk(&change.path, *change.scene),
            DiskChoice::KeepMine => self.messages.info(format!(
                "Kept your edits; {} on disk differs (Save overwrites it)",
                change.path.display()
            )),
            DiskChoice::Compare => {
                let name = change
                    .path
                    .file_name()
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
                self.compare_with_scene(format!("{name} on disk"), (*change.scene).clone());
                // The Compare window then offers to take it.
                if self.compare.active() {
                    self.compare.from_disk = Some((change.path, change.scene));
                }
            }
        }
    }

    fn wait_for_frame(&mut self, since: Instant, what: &str) {
        let frames = self.viewport.as_ref().map_or(0, |v| v.frames_rendered);
        self.live.waiting = Some((since, frames, what.to_owned()));
    }

    /// After the viewport painted: notes the latency of a change whose frame is now drawn.
    pub(super) fn note_latency(&mut self) {
        let Some((since, frames, what)) = &self.live.waiting else {
            return;
        };
        let Some(v) = &self.viewport else { return };
        if v.frames_rendered > *frames {
            let latency = since.elapsed();
            self.messages.info(format!(
                "{what} changed on disk; its frame was drawn {:.0} ms after the save",
                latency.as_secs_f64() * 1e3
            ));
            self.live.last_latency = Some(latency);
            self.live.waiting = None;
        }
    }

    /// The prompt for a preset changed on disk while the document has unsaved edits.
    pub(super) fn disk_prompt_ui(&self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        let Some(change) = &self.live.prompt else {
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

    /// The shader error banner over the top of the viewport.
    pub(super) fn shader_banner(&self, painter: &egui::Painter, rect: egui::Rect) {
        let Some(e) = &self.live.shader_error else {
            return;
        };
        let text = format!("Shader not replaced: {e}");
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
}
