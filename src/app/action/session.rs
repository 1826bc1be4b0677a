//! What survives a restart: the document as last saved (and, in the recovery file, with its
//! unsaved changes), the view and the editor's settings. The files layer writes and reads it
//! (`files::recovery`); [`super::Editor::session`] makes one and [`super::Editor::restored`]
//! starts from one.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::navigation::CameraControl;
use super::settings::ScreenshotSettings;
use crate::app::document::Selection;
use crate::scene::preset;
use crate::scene::{Camera, Scene};

/// The editor's state as written to the session and recovery files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Session {
    /// The scene being edited.
    pub scene: Scene,
    /// The scene as last saved, to restore the unsaved mark.
    pub saved: Scene,
    /// Its file.
    pub path: Option<PathBuf>,
    /// The built-in preset it came from, by name (when it has no file).
    pub builtin: Option<String>,
    /// The view camera.
    pub view: Camera,
    /// Navigation mode and orbit target.
    pub camera: CameraControl,
    /// The selected lights or object. (Sessions before the multi-select wrote one light as
    /// `selection`; that field is ignored, and such a session opens with its first light.)
    pub selected: Option<Selection>,
    /// Recently opened or saved presets, newest first.
    pub recent: Vec<PathBuf>,
    /// Screenshot size and folder.
    pub screenshot: ScreenshotSettings,
}

impl Default for Session {
    fn default() -> Self {
        let scene = preset::default_scene();
        Self {
            view: scene.camera.clone(),
            saved: scene.clone(),
            selected: None,
            scene,
            path: None,
            // The classic scene is the first built-in preset: the title names it so.
            builtin: Some(preset::BUILTIN_PRESETS[0].name.to_owned()),
            camera: CameraControl::default(),
            recent: Vec::new(),
            screenshot: ScreenshotSettings::default(),
        }
    }
}
