//! The files that keep a user's work across restarts and crashes.
//!
//! `session.ron` (the scene, its file, the view, recent files) is written atomically when
//! eframe asks the app to save and at exit; eframe's own storage keeps only the UI layout.
//! `recovery.ron` is written every [`AUTOSAVE_EVERY`] edits while there are unsaved changes
//! (and at once when the GPU device is lost) and removed at a clean exit or once the scene is
//! saved; finding it at start means the last session ended badly, and the editor offers it.

use std::path::{Path, PathBuf};

use super::Session;
use crate::atomic_write::write_atomic;

/// Edits between two autosaves.
pub const AUTOSAVE_EVERY: u64 = 5;

/// Where the files live.
#[derive(Clone, Debug)]
pub struct DataDir(pub PathBuf);

fn ron_text(session: &Session) -> Result<String, String> {
    ron::ser::to_string_pretty(session, ron::ser::PrettyConfig::new()).map_err(|e| e.to_string())
}

fn read(path: &Path) -> Result<Option<Session>, String> {
    match std::fs::read_to_string(path) {
        Ok(text) => ron::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}

impl DataDir {
    /// The data folder: `LIGHTLAB_DATA_DIR`, else the platform's (e.g. ~/.local/share/lightlab).
    #[must_use]
    pub fn from_env() -> Option<Self> {
        std::env::var_os("LIGHTLAB_DATA_DIR")
            .map(PathBuf::from)
            .or_else(|| eframe::storage_dir("lightlab"))
            .map(Self)
    }

    /// The session file.
    #[must_use]
    pub fn session_path(&self) -> PathBuf {
        self.0.join("session.ron")
    }

    /// The recovery file.
    #[must_use]
    pub fn recovery_path(&self) -> PathBuf {
        self.0.join("recovery.ron")
    }

    fn write(&self, path: &Path, session: &Session) -> Result<(), String> {
        std::fs::create_dir_all(&self.0).map_err(|e| format!("{}: {e}", self.0.display()))?;
        let text = ron_text(session)?;
        write_atomic(path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Saves the session atomically.
    pub fn save_session(&self, session: &Session) -> Result<(), String> {
        self.write(&self.session_path(), session)
    }

    /// The last session, if there is a readable one.
    pub fn load_session(&self) -> Result<Option<Session>, String> {
        read(&self.session_path())
    }

    /// Writes the recovery file.
    pub fn save_recovery(&self, session: &Session) -> Result<(), String> {
        self.write(&self.recovery_path(), session)
    }

    /// The recovery file left by a session that did not end cleanly.
    pub fn load_recovery(&self) -> Result<Option<Session>, String> {
        read(&self.recovery_path())
    }

    /// Removes the recovery file (nothing unsaved is left, or the user declined it).
    pub fn remove_recovery(&self) {
        let _ = std::fs::remove_file(self.recovery_path());
    }
}
