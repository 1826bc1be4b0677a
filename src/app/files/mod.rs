//! The editor's files: dialogs, watching and the live reload, the session and recovery
//! files, screenshots.
//!
//! This layer stands above the viewport (a reloaded texture or shader goes to its renderer, a
//! screenshot is rendered by it) and below the panels and windows. It turns what the file
//! system says into actions (a dialog's answer, a dropped file, a preset changed on disk) and
//! carries out the effects about files (ask for a path, export a screenshot, reload
//! shaders, follow a watched file). Every error ends as a message naming the file; the
//! document and the files on disk stay as they were.

pub mod dialogs;
pub mod live;
pub mod recovery;
pub mod screenshot;
pub mod watch;

use std::path::PathBuf;

use crate::app::action::{Action, Editor, Messages, Session};
use crate::app::viewport::Viewport;
pub use dialogs::{Dialogs, portal_available};
pub use live::{Live, shader_dir, watched_files};
pub use recovery::DataDir;

/// The files side of the editor.
#[derive(Debug, Default)]
pub struct Files {
    /// The open dialog or path field.
    pub dialogs: Dialogs,
    /// Watched files and what their changes did.
    pub live: Live,
    /// Where the session and recovery files live (None: nowhere, nothing persists).
    pub data: Option<DataDir>,
    /// The document's step count at the last autosave.
    autosaved_at: u64,
    /// When the step count last moved past the autosaved one (None: nothing waits).
    changed_at: Option<(u64, std::time::Instant)>,
    /// Whether the recovery file holds this session's unsaved work.
    recovery_written: bool,
    /// The last screenshot written.
    pub last_screenshot: Option<PathBuf>,
}

impl Files {
    /// The files of a session kept in `data` (None: nothing persists).
    #[must_use]
    pub fn new(data: Option<DataDir>) -> Self {
        Self {
            data,
            ..Self::default()
        }
    }

    /// Each frame: answers of dialogs, files dropped on the window and settled changes of
    /// watched files, as actions.
    pub fn poll(&mut self, ctx: &egui::Context, editor: &mut Editor, actions: &mut Vec<Action>) {
        if let Some(chosen) = self.dialogs.ui(ctx) {
            actions.push(Action::Chosen(chosen));
        }
        let (dropped, shift) = ctx.input(|i| (i.raw.dropped_files.clone(), i.modifiers.shift));
        for file in dropped {
            let path = file.path().to_owned();
            if !path.as_os_str().is_empty() {
                actions.push(Action::Dropped(path, shift));
            }
        }
        self.live.poll(ctx, editor, actions);
    }

    /// Renders and saves a screenshot of the view with the settings to `path` (None: the
    /// default folder with a time-stamped name). Returns where it went.
    pub fn export_screenshot(
        &mut self,
        path: Option<PathBuf>,
        editor: &mut Editor,
        frame: Option<&mut Viewport>,
    ) -> Option<PathBuf> {
        let settings = editor.screenshot().clone();
        let path = path.unwrap_or_else(|| settings.default_path());
        let Some(v) = frame else {
            editor
                .messages
                .error("no renderer: cannot export a screenshot");
            return None;
        };
        let size = v.size();
        let scene = editor.render_scene();
        let renderer = v.exact_renderer(editor.document().asset_dir());
        match screenshot::export(renderer, &scene, &settings, size, &path) {
            Ok((w, h)) => {
                editor
                    .messages
                    .info(format!("Saved a {w}×{h} screenshot to {}", path.display()));
                self.last_screenshot = Some(path.clone());
                Some(path)
            }
            Err(e) => {
                editor.messages.error(e.to_string());
                None
            }
        }
    }

    /// Ctrl+R: the shaders read again from the shader folder.
    pub fn reload_shaders(&mut self, editor: &mut Editor, frame: Option<&mut Viewport>) {
        match (shader_dir(), frame) {
            (Some(dir), Some(v)) => {
                self.live.reload_shaders_from(&dir, editor, v);
            }
            (None, _) => editor.messages.error(
                "no shader folder to reload from: set LIGHTLAB_SHADER_DIR to a folder with \
                 lighting.wgsl",
            ),
            (Some(_), None) => editor.messages.error("no renderer: nothing to reload"),
        }
    }

    /// The recovery file, if the editor keeps one.
    #[must_use]
    pub fn recovery_path(&self) -> Option<PathBuf> {
        self.data.as_ref().map(DataDir::recovery_path)
    }

    /// At start: the last session, and a crashed session's unsaved work to offer back.
    #[must_use]
    pub fn load_session(&self, messages: &mut Messages) -> (Session, Option<Session>) {
        let Some(d) = &self.data else {
            return (Session::default(), None);
        };
        let session = match d.load_session() {
            Ok(Some(s)) => s,
            Ok(None) => Session::default(),
            Err(e) => {
                messages.warn(format!(
                    "the last session could not be read ({e}); starting with the classic scene"
                ));
                Session::default()
            }
        };
        let recovery = match d.load_recovery() {
            Ok(r) => r,
            Err(e) => {
                messages.warn(format!(
                    "a recovery file exists but cannot be read ({e}); it was left in place"
                ));
                None
            }
        };
        (session, recovery)
    }

    /// Writes the session file; a failure is reported and changes nothing else.
    pub fn save_session(&self, editor: &mut Editor) {
        if let Some(d) = &self.data
            && let Err(e) = d.save_session(&editor.session(false))
        {
            editor
                .messages
                .error(format!("the session could not be saved: {e}"));
        }
    }

    /// The unsaved work was turned down, or the editor closed cleanly: no recovery file.
    pub fn forget_recovery(&mut self) {
        if let Some(d) = &self.data {
            d.remove_recovery();
        }
        self.recovery_written = false;
    }

    /// Every few edits with unsaved changes (or, with `now`, on any edit not yet in it), writes
    /// the recovery file; once the scene is saved (or back to saved), removes it.
    pub fn autosave(&mut self, editor: &mut Editor, now: bool) {
        let Some(d) = &self.data else { return };
        let doc = editor.document();
        let steps = doc.steps();
        if !doc.is_dirty() {
            if self.recovery_written {
                d.remove_recovery();
                self.recovery_written = false;
            }
            self.autosaved_at = steps;
            // Nothing waits (an edit undone before it was saved): the editor may rest.
            self.changed_at = None;
            return;
        }
        // A new edit starts the wait; the file is written once edits pause for
        // AUTOSAVE_AFTER (or after AUTOSAVE_EVERY of them in a row), so a crash loses at most
        // the last moment's work.
        if steps != self.autosaved_at && self.changed_at.is_none_or(|(s, _)| s != steps) {
            self.changed_at = Some((steps, std::time::Instant::now()));
        }
        let settled = self
            .changed_at
            .is_some_and(|(_, at)| at.elapsed() >= recovery::AUTOSAVE_AFTER);
        let due = if now {
            steps > self.autosaved_at || !self.recovery_written
        } else {
            steps != self.autosaved_at
                && (settled || steps >= self.autosaved_at + recovery::AUTOSAVE_EVERY)
        };
        if due {
            match d.save_recovery(&editor.session(true)) {
                Ok(()) => self.recovery_written = true,
                Err(e) => editor.messages.error(format!("autosave failed: {e}")),
            }
            self.autosaved_at = steps;
            self.changed_at = None;
        }
    }

    /// How long until an autosave is due, if one waits (the app wakes then).
    #[must_use]
    pub fn autosave_due_in(&self) -> Option<std::time::Duration> {
        self.changed_at
            .map(|(_, at)| recovery::AUTOSAVE_AFTER.saturating_sub(at.elapsed()))
    }

    /// The GPU device was lost: the scene goes to the recovery file at once, and the message
    /// says where rendering goes on (`switched`: the new adapter, or why there is none).
    pub fn device_lost(
        &mut self,
        editor: &mut Editor,
        reason: &str,
        switched: Result<String, crate::render::RenderError>,
    ) {
        let saved = match &self.data {
            Some(d) => match d.save_recovery(&editor.session(true)) {
                Ok(()) => {
                    self.recovery_written = true;
                    format!("the scene was saved to {}", d.recovery_path().display())
                }
                Err(e) => format!("the recovery file could not be written ({e})"),
            },
            None => "the scene is kept in memory".to_owned(),
        };
        editor.messages.error(match switched {
            Ok(name) => format!(
                "The GPU device was lost ({reason}); {saved}. Rendering now continues on {name}."
            ),
            Err(e) => format!(
                "The GPU device was lost ({reason}) and no new one could be opened ({e}); {saved}."
            ),
        });
    }
}
