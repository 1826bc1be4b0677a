//! The files that keep a user's work across restarts and crashes.
//!
//! `session.ron` (the document as last saved, its file, the view, recent files) is written
//! atomically when eframe asks the app to save (every 10 s while it runs) and at exit;
//! eframe's own storage keeps only the UI layout. Unsaved changes are never in it:
//! `recovery.ron` holds them, written once edits pause for [`AUTOSAVE_AFTER`] (or after
//! [`AUTOSAVE_EVERY`] edits in a row) and at each of those 10-second saves while there are
//! unsaved changes not yet in it (and at once when the GPU device is lost), and removed at a clean exit, once the scene is saved, or when the user discards
//! them; finding it at start means the last session ended badly, and the editor offers it.

use std::path::{Path, PathBuf};

use crate::app::action::Session;
use crate::atomic_write::write_atomic;

/// Edits in a row after which the recovery file is written without waiting for a pause.
pub const AUTOSAVE_EVERY: u64 = 5;
/// How long after the last edit the recovery file is written.
pub const AUTOSAVE_AFTER: std::time::Duration = std::time::Duration::from_millis(500);

/// Where the files live.
#[derive(Clone, Debug)]
pub struct DataDir(pub PathBuf);

/// Why a session or recovery file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// Reading failed (other than the file not being there).
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a session lightlab can read.
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// RON's words, with line and column.
        message: String,
    },
    /// The session could not be put into words (nothing was written).
    #[error("{}: {message}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// RON's words.
        message: String,
    },
    /// Writing failed; the file on disk is as it was.
    #[error("{}: {source}", path.display())]
    Write {
        /// The file (or the folder that could not be made).
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

fn read(path: &Path) -> Result<Option<Session>, SessionError> {
    match std::fs::read_to_string(path) {
        Ok(text) => ron::from_str(&text)
            .map(Some)
            .map_err(|e| SessionError::Parse {
                path: path.to_owned(),
                message: e.to_string(),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(SessionError::Read {
            path: path.to_owned(),
            source,
        }),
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

    fn write(&self, path: &Path, session: &Session) -> Result<(), SessionError> {
        std::fs::create_dir_all(&self.0).map_err(|source| SessionError::Write {
            path: self.0.clone(),
            source,
        })?;
        let text =
            ron::ser::to_string_pretty(session, ron::ser::PrettyConfig::new()).map_err(|e| {
                SessionError::Encode {
                    path: path.to_owned(),
                    message: e.to_string(),
                }
            })?;
        write_atomic(path, text.as_bytes()).map_err(|source| SessionError::Write {
            path: path.to_owned(),
            source,
        })
    }

    /// Saves the session atomically.
    pub fn save_session(&self, session: &Session) -> Result<(), SessionError> {
        self.write(&self.session_path(), session)
    }

    /// The last session, if there is a readable one.
    pub fn load_session(&self) -> Result<Option<Session>, SessionError> {
        read(&self.session_path())
    }

    /// Writes the recovery file.
    pub fn save_recovery(&self, session: &Session) -> Result<(), SessionError> {
        self.write(&self.recovery_path(), session)
    }

    /// The recovery file left by a session that did not end cleanly.
    pub fn load_recovery(&self) -> Result<Option<Session>, SessionError> {
        read(&self.recovery_path())
    }

    /// Removes the recovery file (nothing unsaved is left, or the user declined it).
    pub fn remove_recovery(&self) {
        let _ = std::fs::remove_file(self.recovery_path());
    }
}
