//! [`Action`], what the user asked for, and the values it carries: which window, what a
//! path is wanted for, the answers to the editor's questions, where A of a comparison
//! comes from.

use std::path::PathBuf;
use std::time::Instant;

use super::navigation::{CameraMode, MouseScheme, ViewFrom};
use super::session::Session;
use super::settings::ScreenshotSettings;
use crate::app::document::{LightId, Selection};
use crate::scene::preset::BuiltinPreset;
use crate::scene::{Camera, MapSlot, Scene};

/// Something the user asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Panel widgets changed values: the scene becomes this one, as part of the gesture in
    /// progress (a drag, or typing in a field, is one undo step).
    Edit(Box<Scene>),
    /// The pointer is up and no field is being typed in: the gesture in progress (if any)
    /// becomes one undo step.
    EndGesture,
    /// Select exactly these lights (none to clear the selection).
    Select(Selection),
    /// Select every light of the scene (the active one stays active when there is one).
    SelectAllLights,
    /// Add a light to the selection, or take it out (Ctrl or Shift+click).
    ToggleSelected(LightId),
    /// Add a point light and select it.
    AddPointLight,
    /// Add a spotlight and select it.
    AddSpotLight,
    /// Give the scene the default sun.
    AddSun,
    /// Copy the selected lights.
    DuplicateLight,
    /// Copy object i in its place and select the copy (one undo step).
    DuplicateObject(usize),
    /// Remove the selected lights.
    RemoveLight,
    /// Enable only the selected lights.
    SoloLight,
    /// Enable every light.
    AllLightsOn,
    /// Put the selected light at the eye, facing along the view (the sun: shining along it).
    MoveLightToView,
    /// Frame the selected light: turn the view to it and move it back so the light and its
    /// near reach fill a third of the view (navigation, not an edit).
    FrameSelected,
    /// Select object i alone (None: nothing); the lights drop out of the selection. Not an
    /// edit.
    PickObject(Option<usize>),
    /// Frame object i: turn the view to it and move back until its bounding sphere fills
    /// the view's height with a tenth to spare (navigation, not an edit).
    FrameObject(usize),
    /// Turns the view to the whole scene: every container and positioned light in view
    /// (Home).
    FrameAll,
    /// Tells the user something in the messages (a typed value outside its range, …).
    Notice(String),
    /// Draw the selected light's helpers (range sphere, cones) and gizmo, or not.
    ShowHelpers(bool),
    /// Draw every light's helpers, or only the selected one's.
    ShowAllHelpers(bool),
    /// Draw the ground grid and the world axes, or not.
    ShowGrid(bool),
    /// What to show of the light's range (histogram, clipping overlay, continuous Meter).
    ShowLightRange(super::navigation::LightRange),
    /// Attach a spotlight to the camera, or detach it where the camera puts it now.
    AttachToCamera {
        /// Which spotlight.
        spot: usize,
        /// Attach (true) or detach.
        attached: bool,
    },
    /// Use an image file for a map of material m (read first: an unreadable one leaves the
    /// map as it is).
    SetMapFile(usize, MapSlot, PathBuf),
    /// Ask for an image file for a map of material m.
    PickMap(usize, MapSlot),
    /// Add the model in this file where the view's centre meets the scene.
    AddModel(PathBuf),
    /// Ask for a model file to add.
    PickModel,
    /// Work on the scene's list of materials.
    Material(MaterialAction),
    /// Make the view the preset's camera.
    StoreCamera,
    /// Undo the last step.
    Undo,
    /// Redo the last undone step.
    Redo,
    /// A new document (asks first when there are unsaved changes).
    New,
    /// Ask for a preset file to open (asks first when there are unsaved changes).
    Open,
    /// Open this preset file (asks first when there are unsaved changes).
    OpenPath(PathBuf),
    /// Load a built-in preset by name (asks first when there are unsaved changes).
    OpenBuiltin(&'static str),
    /// Close the editor (asks first when there are unsaved changes).
    Quit,
    /// Save to the document's file, or ask for one.
    Save,
    /// Ask for a file to save to.
    SaveAs,
    /// Save to this file.
    SaveTo(PathBuf),
    /// The answer to "discard the unsaved changes?".
    Confirm(Decision),
    /// A crashed session's unsaved work was found: offer it.
    OfferRecovery(Box<Session>),
    /// The answer to "recover the unsaved changes of a crashed session?".
    Recover(bool),
    /// Back to the preset's camera.
    ResetCamera,
    /// The view changed: the mouse moved it, or its lens or speed was set (navigation, not
    /// an edit).
    SetView(Box<Camera>),
    /// The orbit's target moved (a pan).
    SetOrbitTarget([f32; 3]),
    /// A preset view: look at the pivot from a world axis (navigation, not an edit).
    ViewFrom(ViewFrom),
    /// Fly or orbit.
    SetCameraMode(CameraMode),
    /// Which mouse buttons move the view.
    SetMouseScheme(MouseScheme),
    /// Render and save a screenshot (None: to the default folder, time-stamped).
    ExportScreenshot(Option<PathBuf>),
    /// Ask where to save a screenshot.
    ExportScreenshotAs,
    /// The screenshot settings changed.
    SetScreenshotSettings(ScreenshotSettings),
    /// Reload the shader files.
    ReloadShaders,
    /// Run the quick quality report of the current view.
    RunQualityReport,
    /// Stop the quality report that is running.
    CancelQualityReport,
    /// Open or close one of the editor's windows.
    Show(Window, bool),
    /// Use the system's file dialogs (or the built-in path field).
    UseNativeDialogs(bool),
    /// A file dialog was answered.
    Chosen(Chosen),
    /// A file was dropped on the window (with Shift held: an image is the specular map).
    Dropped(PathBuf, bool),
    /// A watched file (the preset, an image it uses, the shader) changed on disk.
    FileChanged(Changed),
    /// The open preset on disk reads as this scene now (after a change on disk, or at start);
    /// `since` is when the change was first seen, for the latency to its frame.
    PresetOnDisk {
        /// The file.
        path: PathBuf,
        /// Its scene.
        scene: Box<Scene>,
        /// When its change was first seen (None at start).
        since: Option<Instant>,
    },
    /// The answer to "the preset changed on disk, and you have unsaved edits".
    DiskChoice(DiskChoice),
    /// The document becomes the file's scene, in one undo step (taking A of a comparison
    /// that showed it).
    ReloadFromDisk(PathBuf, Box<Scene>),
    /// Follow saved files, or not (Ctrl+R reloads the shader either way).
    WatchFiles(bool),
    /// Take A of the comparison from here.
    HoldAsA(Source),
    /// Stop comparing.
    ClearA,
    /// Stop computing the f64 reference (the comparison shown stays).
    CancelReference,
    /// Show A and B side by side, one at a time, or their difference.
    CompareMode(Mode),
    /// Show the other of A and B (toggle mode).
    ToggleAB,
    /// A is the preset as changed on disk: take it (a reload, one undo step).
    TakeDiskA,
    /// Move the split line (a fraction of the viewport's width).
    SetSplit(f32),
}

/// The answer to "discard the unsaved changes?".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decision {
    /// Save first, then go on.
    Save,
    /// Go on without saving.
    Discard,
    /// Stay.
    Cancel,
}

/// What would replace (or close) the document, waiting for an answer about unsaved changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Replace {
    /// File > New.
    New,
    /// File > Open… (the dialog comes after the answer).
    Open,
    /// A preset file.
    OpenPath(PathBuf),
    /// A built-in preset.
    Builtin(&'static BuiltinPreset),
    /// Closing the editor.
    Quit,
}

/// One of the editor's windows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Window {
    /// Export screenshot.
    Screenshot,
    /// The message log.
    Messages,
    /// The quick accuracy/cost report.
    Quality,
    /// The WGSL the scene runs.
    Shader,
    /// The A/B comparison.
    Compare,
}

/// What to do with the scene's materials (each an undo step, but for `Show` and `Copy`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MaterialAction {
    /// Show material m in the Material panel while no object is selected (not an edit).
    Show(usize),
    /// Add a copy of the edited material under a new name and edit it; a selected object
    /// takes it.
    New,
    /// Remove material m, if no object uses it and it is not the last.
    Remove(usize),
    /// Remember material m's surface (maps and shininess) to paste.
    Copy(usize),
    /// Give material m the copied surface (its name stays).
    Paste(usize),
    /// Object `object` takes material `material`.
    Assign {
        /// Which object.
        object: usize,
        /// Which material.
        material: usize,
    },
}

/// What a drag from the Material panel carries: a material's index (let go over an object
/// in the view, that object takes it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaterialDrag(pub usize);

/// What a path is wanted for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// Open a preset.
    OpenPreset,
    /// Save the preset under a new name.
    SavePreset,
    /// Open an image for a map of material m.
    OpenMap(usize, MapSlot),
    /// Where to write a screenshot.
    Screenshot,
    /// A preset to compare with (A of the comparison).
    CompareWith,
    /// A model file to add to the scene.
    OpenModel,
}

/// A path the user chose.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chosen {
    /// What it is for.
    pub purpose: Purpose,
    /// The path.
    pub path: PathBuf,
}

/// What a watched file is to the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// The open preset.
    Preset,
    /// An image file a map uses.
    Texture,
    /// A shader file.
    Shader,
    /// A model file an object shows.
    Model,
}

/// One watched file whose changes have settled: what it is, and when its first event came
/// (for the latency from a save to the frame).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Changed {
    /// The file.
    pub path: PathBuf,
    /// What it is.
    pub kind: Kind,
    /// When the first event of this change arrived.
    pub since: Instant,
}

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

/// How the viewport shows A and B of a comparison.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mode {
    /// A left of the split line, B right of it.
    #[default]
    Split,
    /// One of them at a time (T switches).
    Toggle,
    /// Their difference in false colour.
    Difference,
}

/// Where A of a comparison comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// The frame on screen now, and its scene.
    Held,
    /// A preset file (its scene, seen through the current view).
    File(PathBuf),
    /// A built-in preset by name.
    Builtin(&'static str),
    /// The f64 reference frame of the live scene: the difference is lightlab's error.
    Reference,
    /// Ask for a preset file.
    PickFile,
}
