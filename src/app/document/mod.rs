//! The document: what a file is to the editor, and the lowest layer of the editor.
//!
//! A [`Document`] is the scene being edited, where it came from ([`Origin`]: new, a built-in
//! preset or a file), the scene as last saved (unsaved changes = the two differ), the
//! selected lights ([`selection`]) and the undo history ([`history`]) of (scene, selection)
//! states; [`lights`] holds the light list's operations. Nothing here knows egui or any other
//! part of the editor, so all of it is tested as plain data. Everything may read a document;
//! the action layer, which owns the one `Document` of the editor (`action::Editor`), is the
//! only one that holds it mutably, so every change goes through `apply`.

pub mod history;
pub mod lights;
pub mod selection;
pub mod shared_edit;

use std::path::{Path, PathBuf};

use crate::scene::Scene;
use crate::scene::preset::{self, BuiltinPreset};
use history::History;
pub use selection::{LightId, Selection, Subject};

/// Where a document came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// File > New (the classic scene, never saved).
    New,
    /// A built-in preset, by name (saving asks for a file).
    Builtin(&'static BuiltinPreset),
    /// A preset file.
    File(PathBuf),
}

/// What undo brings back: the scene and the selection it was edited with.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// The scene.
    pub scene: Scene,
    /// The selected lights.
    pub selection: Selection,
}

/// The document being edited.
#[derive(Debug)]
pub struct Document {
    now: Snapshot,
    saved: Scene,
    origin: Origin,
    history: History<Snapshot>,
    /// The material the Material panel shows while no object is selected (an index into
    /// the scene's materials, clamped on use; not an edit).
    shown_material: usize,
}

impl Document {
    /// A document holding `scene`, unchanged since it came from `origin`, its sun (or first
    /// light) selected.
    #[must_use]
    pub fn new(scene: Scene, origin: Origin) -> Self {
        let selection = Selection::first(&scene);
        Self::restored(scene.clone(), scene, origin, selection)
    }

    /// A document as a session left it: `scene` edited from `saved`.
    #[must_use]
    pub fn restored(scene: Scene, saved: Scene, origin: Origin, selection: Selection) -> Self {
        let selection = selection.within(&scene);
        Self {
            now: Snapshot { scene, selection },
            saved,
            origin,
            history: History::default(),
            shown_material: 0,
        }
    }

    /// The material the Material panel edits: the selected object's, else the one picked
    /// in the panel.
    #[must_use]
    pub fn edited_material(&self) -> usize {
        let scene = self.scene();
        match self.selection().object().and_then(|i| scene.objects.get(i)) {
            Some(o) => scene.material_index(&o.material),
            None => self
                .shown_material
                .min(scene.materials.len().saturating_sub(1)),
        }
    }

    /// Shows material `m` in the Material panel while no object is selected (not an edit).
    pub const fn show_material(&mut self, m: usize) {
        self.shown_material = m;
    }

    /// The scene being edited.
    #[must_use]
    pub const fn scene(&self) -> &Scene {
        &self.now.scene
    }

    /// The scene as last saved (or as loaded).
    #[must_use]
    pub const fn saved(&self) -> &Scene {
        &self.saved
    }

    /// The selected lights.
    #[must_use]
    pub const fn selection(&self) -> &Selection {
        &self.now.selection
    }

    /// Where it came from.
    #[must_use]
    pub const fn origin(&self) -> &Origin {
        &self.origin
    }

    /// Its file, if it has one.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        match &self.origin {
            Origin::File(p) => Some(p),
            Origin::New | Origin::Builtin(_) => None,
        }
    }

    /// The folder relative image paths start from (the file's folder).
    #[must_use]
    pub fn asset_dir(&self) -> Option<PathBuf> {
        self.path().and_then(|p| p.parent().map(Path::to_owned))
    }

    /// The scene as last saved (or as it came: the file, the built-in preset).
    #[must_use]
    pub const fn saved_scene(&self) -> &Scene {
        &self.saved
    }

    /// Whether there are unsaved changes.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.now.scene != self.saved
    }

    /// Its name for the title and prompts: the file name, "Desert (built-in)" or "untitled".
    #[must_use]
    pub fn name(&self) -> String {
        match &self.origin {
            Origin::New => "untitled".to_owned(),
            Origin::Builtin(p) => format!("{} (built-in)", p.label),
            Origin::File(p) => p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
        }
    }

    /// Whether there is something to undo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// Whether there is something to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// How many undo steps were made since the start (for autosave).
    #[must_use]
    pub const fn steps(&self) -> u64 {
        self.history.steps()
    }

    /// Part of the gesture in progress: the scene becomes `scene`.
    pub fn edit(&mut self, scene: Scene) {
        if scene != self.now.scene {
            self.history.record(&self.now);
            self.now.scene = scene;
        }
    }

    /// One discrete step: the state becomes (`scene`, `selection`), undone in one go.
    pub fn step(&mut self, scene: Scene, selection: Selection) {
        self.settle();
        if scene == self.now.scene {
            self.now.selection = selection;
        } else {
            self.history.record(&self.now);
            self.now = Snapshot { scene, selection };
            self.settle();
        }
    }

    /// Ends the gesture in progress, if any (a gesture that changed nothing leaves no step).
    pub fn settle(&mut self) {
        self.history.settle(&self.now, same_scene);
    }

    /// Selects a light (not an edit: no undo step, nothing unsaved).
    pub fn select(&mut self, selection: Selection) {
        self.now.selection = selection;
    }

    /// Goes back one step; returns whether there was one.
    pub fn undo(&mut self) -> bool {
        match self.history.undo(&self.now, same_scene) {
            Some(previous) => {
                self.now = previous;
                true
            }
            None => false,
        }
    }

    /// Goes forward one step; returns whether there was one.
    pub fn redo(&mut self) -> bool {
        match self.history.redo(&self.now, same_scene) {
            Some(next) => {
                self.now = next;
                true
            }
            None => false,
        }
    }

    /// Becomes another document (new, opened, recovered). The undo history starts afresh;
    /// its step count goes on, so autosave keeps counting.
    pub fn replace(&mut self, other: Self) {
        self.now = other.now;
        self.saved = other.saved;
        self.origin = other.origin;
        self.history.clear();
    }

    /// The scene was written to `path` as `scene` (its image paths rebased there).
    pub fn saved_as(&mut self, scene: Scene, path: PathBuf) {
        self.settle();
        self.now.scene = scene.clone();
        self.saved = scene;
        self.origin = Origin::File(path);
    }

    /// The file was read again after it changed on disk: one undo step to `scene`, which is
    /// now the saved state (undo brings back what was in memory, as unsaved edits).
    pub fn reloaded(&mut self, scene: Scene) {
        let selection = self.now.selection.clone().within(&scene);
        self.step(scene.clone(), selection);
        self.saved = scene;
    }

    /// Drops the unsaved changes: back to the scene as last saved.
    pub fn revert(&mut self) {
        self.settle();
        self.now.scene = self.saved.clone();
        self.history.clear();
    }
}

/// Whether two states hold the same scene (a step is a change of the scene; the selection
/// alone is not one).
fn same_scene(a: &Snapshot, b: &Snapshot) -> bool {
    a.scene == b.scene
}

/// The origin a session remembered: a file, a built-in preset's name, or neither.
#[must_use]
pub fn origin_of(path: Option<PathBuf>, builtin: Option<&str>) -> Origin {
    match (path, builtin.and_then(preset::builtin)) {
        (Some(p), _) => Origin::File(p),
        (None, Some(b)) => Origin::Builtin(b),
        (None, None) => Origin::New,
    }
}
