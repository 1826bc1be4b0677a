//! What an applied action asks of the layers above the state: work on the GPU, on files or
//! in dialogs. `app/mod.rs` hands each effect to the layer that owns it; some answer with
//! further actions (a preset read from disk, A taken from a file the comparison showed).

use std::path::PathBuf;
use std::time::Instant;

use super::actions::{Changed, Mode, Purpose, Source};
use crate::scene::Scene;

/// Something the state cannot do itself.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Relative image paths start from another folder now (a new document, a save elsewhere).
    AssetDirChanged,
    /// A map was set to this image file: it is read again (the texture it had stays until
    /// then), in case it changed since it was read.
    TextureFileSet(PathBuf),
    /// Ask the user for a path (a dialog or the path field), starting at this one.
    AskPath(Purpose, Option<PathBuf>),
    /// Close the window: the user agreed.
    Close,
    /// The crashed session's work was turned down: remove the recovery file.
    ForgetRecovery,
    /// Render and save a screenshot of the view (None: the default folder, time-stamped).
    ExportScreenshot(Option<PathBuf>),
    /// Read the shader files again (Ctrl+R).
    ReloadShaders,
    /// Run the quick quality report of the view.
    RunQualityReport,
    /// Stop the quality report that is running.
    CancelQualityReport,
    /// Watching files was turned on (read what changed meanwhile) or off.
    WatchFiles(bool),
    /// A watched file changed: read it again.
    FileChanged(Changed),
    /// A change on disk was applied: note how long its frame takes from `since`.
    WaitForFrame {
        /// When the change was first seen.
        since: Instant,
        /// What changed, in words.
        what: String,
    },
    /// Something for the A/B comparison (which lives with the viewport).
    Compare(CompareCommand),
}

/// What the A/B comparison is asked to do.
#[derive(Clone, Debug, PartialEq)]
pub enum CompareCommand {
    /// Take A from a source.
    Take(Source),
    /// Show `scene` as A; `from_disk` is the preset's file when it is that file as changed
    /// on disk (the Compare window then offers to take it).
    WithScene {
        /// What A is called.
        label: String,
        /// A's scene.
        scene: Box<Scene>,
        /// The preset's file, when A is it as changed on disk.
        from_disk: Option<PathBuf>,
    },
    /// Stop comparing.
    Clear,
    /// Stop computing the reference; what is shown stays.
    CancelReference,
    /// Show A and B this way.
    Mode(Mode),
    /// Show the other of A and B.
    Toggle,
    /// A is the preset as changed on disk: take it.
    TakeDisk,
    /// Move the split line (a fraction of the viewport's width).
    Split(f32),
}
