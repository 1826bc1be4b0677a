//! The one way the editor's state changes: an [`Action`], carried out by
//! [`LightlabApp::apply`].
//!
//! Panels, menus, shortcuts, dialogs, drag-and-drop and prompts never touch the document:
//! they push actions, and `apply` (this module, the only one that can call the
//! [`Document`]'s changing methods) edits the scene, records undo per action or gesture,
//! replaces documents (asking before unsaved changes are lost), saves and exports. Errors a
//! user can cause end as messages naming the file; the document stays as it was.

pub mod document;

use std::path::{Path, PathBuf};

pub use document::{Document, Origin, Snapshot};

use super::camera_control::CameraMode;
use super::files::{Chosen, Purpose};
use super::panels::lights::{self, Selection};
use super::{LightlabApp, Session, Window, recovery, screenshot};
use crate::scene::preset::{self, BuiltinPreset};
use crate::scene::{Camera, Map, MapSlot, Scene};

/// The most recent files remembered.
const RECENT: usize = 8;

/// Something the user asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Panel widgets changed values: the scene becomes this one, as part of the gesture in
    /// progress (a drag, or typing in a field, is one undo step).
    Edit(Box<Scene>),
    /// The pointer is up and no field is being typed in: the gesture in progress (if any)
    /// becomes one undo step.
    EndGesture,
    /// Show this light in the editor.
    Select(Selection),
    /// Add a point light and select it.
    AddPointLight,
    /// Add a spotlight and select it.
    AddSpotLight,
    /// Give the scene the default sun.
    AddSun,
    /// Copy the selected light.
    DuplicateLight,
    /// Remove the selected light.
    RemoveLight,
    /// Enable only the selected light.
    SoloLight,
    /// Enable every light.
    AllLightsOn,
    /// Put the selected light at the eye, facing along the view (the sun: shining along it).
    MoveLightToView,
    /// Turn the view toward the selected light (navigation, not an edit).
    FrameSelected,
    /// Draw the selected light's helpers (range sphere, cones) and gizmo, or not.
    ShowHelpers(bool),
    /// Draw every light's helpers, or only the selected one's.
    ShowAllHelpers(bool),
    /// Attach a spotlight to the camera, or detach it where the camera puts it now.
    AttachToCamera {
        /// Which spotlight.
        spot: usize,
        /// Attach (true) or detach.
        attached: bool,
    },
    /// Use an image file for a map (read first: an unreadable one leaves the map as it is).
    SetMapFile(MapSlot, PathBuf),
    /// Ask for an image file for a map.
    PickMap(MapSlot),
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
    /// The answer to "recover the unsaved changes of a crashed session?".
    Recover(bool),
    /// Back to the preset's camera.
    ResetCamera,
    /// The view's lens or speed changed (navigation, not an edit).
    SetView(Box<Camera>),
    /// Fly or orbit.
    SetCameraMode(CameraMode),
    /// Render and save a screenshot (None: to the default folder, time-stamped).
    ExportScreenshot(Option<PathBuf>),
    /// Ask where to save a screenshot.
    ExportScreenshotAs,
    /// Reload the shader files.
    ReloadShaders,
    /// Run the quick quality report of the current view.
    RunQualityReport,
    /// Open one of the editor's windows.
    Show(Window),
    /// Use the system's file dialogs (or the built-in path field).
    UseNativeDialogs(bool),
    /// A file dialog was answered.
    Chosen(Chosen),
    /// A file was dropped on the window (with Shift held: an image is the specular map).
    Dropped(PathBuf, bool),
    /// A watched file (the preset, an image it uses, the shader) changed on disk.
    FileChanged(super::watch::Changed),
    /// The answer to "the preset changed on disk, and you have unsaved edits".
    DiskChoice(super::live::DiskChoice),
    /// Follow saved files, or not (Ctrl+R reloads the shader either way).
    WatchFiles(bool),
    /// Take A of the comparison from here.
    HoldAsA(super::compare::Source),
    /// Stop comparing.
    ClearA,
    /// Show A and B side by side, one at a time, or their difference.
    CompareMode(super::compare::Mode),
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

impl LightlabApp {
    /// Turns the view toward the selected light (for the sun, against its direction: toward
    /// where it shines from); orbiting then turns around the light.
    fn frame_selected(&mut self) {
        let scene = self.doc.scene();
        let eye = self.nav.view.basis_f64().eye;
        let target = match self.doc.selection() {
            Selection::Point(i) => scene.point_lights.get(i).map(|l| l.position),
            Selection::Spot(i) => scene.spot_lights.get(i).map(|l| l.position),
            Selection::Sun => scene.directional_light.as_ref().map(|s| {
                let d = glam::Vec3::from(s.direction).normalize_or_zero();
                (glam::Vec3::from(self.nav.view.position) - d).to_array()
            }),
        };
        let Some(target) = target.map(|t| glam::DVec3::from(t.map(f64::from))) else {
            return;
        };
        if let Some((yaw, pitch)) = super::picking::look_at(eye, target) {
            self.nav.view.yaw_deg = yaw;
            self.nav.view.pitch_deg =
                pitch.clamp(crate::scene::PITCH_DEG.ui.0, crate::scene::PITCH_DEG.ui.1);
            self.nav.control.target = target.as_vec3().to_array();
        }
    }

    /// Carries out one action: the only place the document changes.
    pub fn apply(&mut self, action: Action) {
        match action {
            Action::Edit(scene) => self.doc.edit(*scene),
            Action::EndGesture => self.doc.settle(),
            Action::Select(selection) => self.doc.select(selection),
            Action::AddPointLight
            | Action::AddSpotLight
            | Action::AddSun
            | Action::DuplicateLight
            | Action::RemoveLight
            | Action::SoloLight
            | Action::AllLightsOn
            | Action::MoveLightToView => {
                let mut scene = self.doc.scene().clone();
                let mut selection = self.doc.selection();
                lights::change_list(&action, &mut scene, &mut selection, &self.nav.view);
                self.doc.step(scene, selection);
            }
            Action::FrameSelected => self.frame_selected(),
            Action::ShowHelpers(on) => self.nav.show_helpers = on,
            Action::ShowAllHelpers(on) => self.nav.all_helpers = on,
            Action::AttachToCamera { spot, attached } => self.attach_to_camera(spot, attached),
            Action::SetMapFile(slot, path) => self.set_map_file(slot, &path),
            Action::PickMap(slot) => {
                let start = self
                    .doc
                    .asset_dir()
                    .or_else(|| std::env::current_dir().ok());
                self.ui
                    .dialogs
                    .ask(Purpose::OpenMap(slot), start.map(folder_text));
            }
            Action::StoreCamera => {
                let mut scene = self.doc.scene().clone();
                scene.camera = self.nav.view.clone();
                self.doc.step(scene, self.doc.selection());
            }
            Action::Undo => {
                self.doc.undo();
            }
            Action::Redo => {
                self.doc.redo();
            }
            Action::New => self.request_replace(Replace::New),
            Action::Open => self.request_replace(Replace::Open),
            Action::OpenPath(p) => self.request_replace(Replace::OpenPath(p)),
            Action::OpenBuiltin(name) => match preset::builtin(name) {
                Some(b) => self.request_replace(Replace::Builtin(b)),
                None => self
                    .messages
                    .error(format!("there is no built-in preset named {name}")),
            },
            Action::Quit => self.request_replace(Replace::Quit),
            Action::Save => match self.doc.path().map(Path::to_owned) {
                Some(p) => self.save_to(&p),
                None => self.apply(Action::SaveAs),
            },
            Action::SaveAs => self.ask_save_as(),
            Action::SaveTo(p) => self.save_to(&p),
            Action::Confirm(decision) => self.confirm(decision),
            Action::Recover(accept) => self.recover(accept),
            Action::ResetCamera => {
                self.nav.view = self.doc.scene().camera.clone();
                self.nav.control.follow(&self.nav.view);
            }
            Action::SetView(view) => self.nav.view = *view,
            Action::SetCameraMode(mode) => self.nav.control.set_mode(mode, &self.nav.view),
            Action::ExportScreenshot(path) => {
                self.export_screenshot(path);
            }
            Action::ExportScreenshotAs => {
                let suggested = self.screenshot.default_path();
                self.ui.dialogs.ask(Purpose::Screenshot, Some(suggested));
            }
            Action::ReloadShaders => match Self::shader_dir() {
                Some(dir) => {
                    self.reload_shaders_from(&dir);
                }
                None => self.messages.error(
                    "no shader folder to reload from: set LIGHTLAB_SHADER_DIR to a folder with \
                     lighting.wgsl",
                ),
            },
            Action::RunQualityReport => self.start_quality_report(),
            Action::Show(window) => self.show(window),
            Action::UseNativeDialogs(native) => self.ui.dialogs.use_native = native,
            Action::Chosen(chosen) => self.chosen(chosen),
            Action::Dropped(path, shift) => self.dropped(path, shift),
            Action::FileChanged(_)
            | Action::DiskChoice(_)
            | Action::WatchFiles(_)
            | Action::HoldAsA(_)
            | Action::ClearA
            | Action::CompareMode(_)
            | Action::ToggleAB
            | Action::TakeDiskA
            | Action::SetSplit(_) => self.apply_look_dev(action),
        }
    }

    /// Runs `replace` now, or asks first when it would lose unsaved changes.
    fn request_replace(&mut self, replace: Replace) {
        if self.doc.is_dirty() && !self.allow_close {
            self.ui.confirm = Some(replace);
        } else {
            self.replace_now(replace);
        }
    }

    fn replace_now(&mut self, replace: Replace) {
        match replace {
            Replace::New => {
                self.load(Document::new(preset::default_scene(), Origin::New));
                self.messages.info("New scene");
            }
            Replace::Open => {
                let start = self
                    .doc
                    .asset_dir()
                    .or_else(|| {
                        self.recent
                            .first()
                            .and_then(|p| p.parent().map(Path::to_owned))
                    })
                    .or_else(|| std::env::current_dir().ok());
                self.ui
                    .dialogs
                    .ask(Purpose::OpenPreset, start.map(folder_text));
            }
            Replace::OpenPath(path) => match preset::load(&path) {
                Ok(scene) => {
                    self.load(Document::new(scene, Origin::File(path.clone())));
                    self.remember(path.clone());
                    self.messages.info(format!("Opened {}", path.display()));
                }
                Err(e) => self.messages.error(e.to_string()),
            },
            Replace::Builtin(b) => match b.scene() {
                Ok(scene) => {
                    self.load(Document::new(scene, Origin::Builtin(b)));
                    self.messages
                        .info(format!("Loaded the built-in preset {}", b.label));
                }
                Err(e) => self.messages.error(e.to_string()),
            },
            Replace::Quit => {
                // Discard means discard: the session written at exit holds the saved scene.
                self.doc.revert();
                self.allow_close = true;
                self.close_now = true;
            }
        }
    }

    /// Makes `doc` the document, with its camera as the view.
    fn load(&mut self, doc: Document) {
        self.nav.view = doc.scene().camera.clone();
        self.nav.control.follow(&self.nav.view);
        self.doc.replace(doc);
        self.asset_dir_changed();
    }

    fn confirm(&mut self, decision: Decision) {
        let Some(pending) = self.ui.confirm.take() else {
            return;
        };
        match decision {
            Decision::Cancel => {}
            Decision::Discard => self.replace_now(pending),
            Decision::Save => {
                if let Some(p) = self.doc.path().map(Path::to_owned) {
                    self.save_to(&p);
                    if self.doc.is_dirty() {
                        // The save failed (the message says why): stay, and ask again.
                        self.ui.confirm = Some(pending);
                    } else {
                        self.replace_now(pending);
                    }
                } else {
                    // Ask for a file; once it is saved, carry on with what was asked.
                    self.ui.after_save = Some(pending);
                    self.apply(Action::SaveAs);
                }
            }
        }
    }

    fn recover(&mut self, accept: bool) {
        let Some(offer) = self.ui.recovery_offer.take() else {
            return;
        };
        if accept {
            let name = offer.path.as_ref().map_or_else(
                || "the untitled scene".to_owned(),
                |p| p.display().to_string(),
            );
            let origin = document::origin_of(offer.path.clone(), offer.builtin.as_deref());
            let doc = Document::restored(offer.scene, offer.saved, origin, offer.selection);
            self.doc.replace(doc);
            self.nav.view = offer.view;
            self.nav.control = offer.camera;
            self.asset_dir_changed();
            self.messages
                .info(format!("Recovered the unsaved changes to {name}"));
        } else if let Some(d) = &self.data {
            d.remove_recovery();
        }
    }

    /// Saves to `path`, rewriting relative image paths for the new folder. On failure the
    /// old file is untouched and the scene stays unsaved.
    pub fn save_to(&mut self, path: &Path) {
        let mut scene = self.doc.scene().clone();
        let to_dir = path
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_owned);
        preset::rebase_maps(&mut scene, self.doc.asset_dir().as_deref(), &to_dir);
        match preset::save(&scene, path) {
            Ok(()) => {
                self.doc.saved_as(scene, path.to_owned());
                self.live.forget_answer();
                self.remember(path.to_owned());
                self.asset_dir_changed();
                self.messages.info(format!("Saved {}", path.display()));
                if let Some(pending) = self.ui.after_save.take() {
                    self.replace_now(pending);
                }
            }
            Err(e) => {
                self.ui.after_save = None;
                self.messages.error(e.to_string());
            }
        }
    }

    /// Opens a preset file (asking first when there are unsaved changes); on failure the
    /// message names file, line, column or field, and the current scene stays.
    pub fn open_path(&mut self, path: &Path) {
        self.apply(Action::OpenPath(path.to_owned()));
    }

    /// The document becomes the file's scene, in one undo step; the view follows the file's
    /// camera only when the file changed it.
    pub(super) fn reload_from_disk(&mut self, path: &Path, scene: Scene) {
        if scene.camera != self.doc.saved().camera {
            self.nav.view = scene.camera.clone();
            self.nav.control.follow(&self.nav.view);
        }
        self.doc.reloaded(scene);
        self.live.forget_answer();
        self.asset_dir_changed();
        self.messages
            .info(format!("Reloaded {} (changed on disk)", path.display()));
    }

    fn ask_save_as(&mut self) {
        let suggested = self.doc.path().map_or_else(
            || {
                let dir = std::env::current_dir().unwrap_or_default();
                dir.join(format!("{}.ron", suggested_stem(self.doc.origin())))
            },
            Path::to_owned,
        );
        self.ui.dialogs.ask(Purpose::SavePreset, Some(suggested));
    }

    fn show(&mut self, window: Window) {
        match window {
            Window::Screenshot => self.ui.windows.screenshot = true,
            Window::Messages => self.ui.windows.messages = true,
            Window::Quality => self.quality.open = true,
            Window::Shader => self.shader_view.open = true,
            Window::Compare => self.compare.open = true,
        }
    }

    /// The actions of the look-dev loop: watched files and the A/B comparison.
    fn apply_look_dev(&mut self, action: Action) {
        match action {
            Action::FileChanged(change) => self.file_changed(&change),
            Action::DiskChoice(choice) => self.disk_choice(choice),
            Action::WatchFiles(on) => self.watch_files_on(on),
            Action::HoldAsA(source) => self.hold_as_a(source),
            Action::ClearA => {
                if self.compare.active() || self.compare.progress().is_some() {
                    self.messages.info("Stopped comparing");
                }
                self.compare.clear();
            }
            Action::CompareMode(mode) => {
                self.compare.mode = mode;
                // The difference picture is made with the figures.
                self.compare.measured_frame = None;
            }
            Action::ToggleAB if self.compare.active() => {
                self.compare.mode = super::compare::Mode::Toggle;
                self.compare.showing_a = !self.compare.showing_a;
            }
            Action::TakeDiskA => {
                if let Some((path, scene)) = self.compare.from_disk.take() {
                    self.reload_from_disk(&path, *scene);
                    self.compare.clear();
                }
            }
            Action::ToggleAB => self
                .messages
                .info("Nothing to toggle: hold a frame as A first (Compare…)"),
            Action::SetSplit(x) => self.compare.split = x.clamp(0.0, 1.0),
            _ => {}
        }
    }

    /// Sets a map to an image file, if it loads; otherwise says why and keeps the old map.
    pub fn set_map_file(&mut self, slot: MapSlot, path: &Path) {
        let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let map = Map::File(absolute.clone());
        match crate::texels::load_map(&map, None) {
            Ok(_) => {
                let mut scene = self.doc.scene().clone();
                *slot.get_mut(&mut scene.material) = map;
                self.doc.step(scene, self.doc.selection());
                if let Some(v) = &mut self.viewport {
                    v.renderer.reload_textures();
                    v.request();
                }
                self.ui.thumbs.forget();
                self.messages
                    .info(format!("{} set to {}", slot.label(), absolute.display()));
            }
            Err(e) => self.messages.error(format!("{e}; the map was not changed")),
        }
    }

    fn attach_to_camera(&mut self, spot: usize, attached: bool) {
        let mut scene = self.doc.scene().clone();
        let Some(light) = scene.spot_lights.get_mut(spot) else {
            return;
        };
        if !attached && light.attach_to_camera {
            // Detached where it shone from: the view's eye and front.
            let view = Scene {
                camera: self.nav.view.clone(),
                ..Scene::default()
            };
            let (eye, front) = view.spot_pose_f64(light);
            light.position = eye.as_vec3().to_array();
            // cos(−90°) is 6e-17, not 0: keep the direction as clean as the user sees it.
            light.direction = front
                .as_vec3()
                .to_array()
                .map(|c| if c.abs() < 1.0e-6 { 0.0 } else { c });
        }
        light.attach_to_camera = attached;
        self.doc.step(scene, self.doc.selection());
    }

    fn chosen(&mut self, chosen: Chosen) {
        match chosen.purpose {
            // The unsaved-changes question was asked before the dialog opened.
            Purpose::OpenPreset => self.replace_now(Replace::OpenPath(chosen.path)),
            Purpose::SavePreset => self.save_to(&chosen.path),
            Purpose::OpenMap(slot) => self.set_map_file(slot, &chosen.path),
            Purpose::CompareWith => {
                self.hold_as_a(super::compare::Source::File(chosen.path));
            }
            Purpose::Screenshot => {
                if let Some(dir) = chosen.path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    self.screenshot.folder = Some(dir.to_owned());
                }
                self.export_screenshot(Some(chosen.path));
            }
        }
    }

    fn dropped(&mut self, path: PathBuf, shift: bool) {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "ron" => self.request_replace(Replace::OpenPath(path)),
            "png" | "jpg" | "jpeg" => {
                let slot = if shift {
                    MapSlot::Specular
                } else {
                    MapSlot::Diffuse
                };
                self.set_map_file(slot, &path);
            }
            _ => self.messages.error(format!(
                "{}: drop a .ron preset or a PNG/JPEG image (Shift: as the specular map)",
                path.display()
            )),
        }
    }

    fn remember(&mut self, path: PathBuf) {
        self.recent.retain(|p| p != &path);
        self.recent.insert(0, path);
        self.recent.truncate(RECENT);
    }

    /// Renders and saves a screenshot of the current view with the current settings to
    /// `path` (None: the default folder with a time-stamped name). Returns where it went.
    pub fn export_screenshot(&mut self, path: Option<PathBuf>) -> Option<PathBuf> {
        let scene = self.render_scene();
        let viewport_size = self.viewport.as_ref().and_then(super::Viewport::size);
        let settings = self.screenshot.clone();
        let path = path.unwrap_or_else(|| settings.default_path());
        let Some(v) = &mut self.viewport else {
            self.messages
                .error("no renderer: cannot export a screenshot");
            return None;
        };
        match screenshot::export(&mut v.renderer, &scene, &settings, viewport_size, &path) {
            Ok((w, h)) => {
                self.messages
                    .info(format!("Saved a {w}×{h} screenshot to {}", path.display()));
                self.last_screenshot = Some(path.clone());
                Some(path)
            }
            Err(e) => {
                self.messages.error(e.to_string());
                None
            }
        }
    }

    /// The session as it is written: the document *as last saved* (unsaved changes live only
    /// in the recovery file), its file, the view and the editor's settings.
    pub(super) fn session(&self, with_unsaved: bool) -> Session {
        Session {
            scene: if with_unsaved {
                self.doc.scene().clone()
            } else {
                self.doc.saved().clone()
            },
            saved: self.doc.saved().clone(),
            path: self.doc.path().map(Path::to_owned),
            builtin: match self.doc.origin() {
                Origin::Builtin(b) => Some(b.name.to_owned()),
                Origin::New | Origin::File(_) => None,
            },
            view: self.nav.view.clone(),
            camera: self.nav.control.clone(),
            selection: if with_unsaved {
                self.doc.selection()
            } else {
                self.doc.selection().within(self.doc.saved())
            },
            recent: self.recent.clone(),
            screenshot: self.screenshot.clone(),
        }
    }

    /// Every few edits with unsaved changes (or, with `now`, on any edit not yet in it), writes
    /// the recovery file; once the scene is saved (or back to saved), removes it.
    pub(super) fn autosave(&mut self, now: bool) {
        let Some(d) = &self.data else { return };
        let steps = self.doc.steps();
        if !self.doc.is_dirty() {
            if self.recovery_written {
                d.remove_recovery();
                self.recovery_written = false;
            }
            self.autosaved_at = steps;
            return;
        }
        let due = if now {
            steps > self.autosaved_at || !self.recovery_written
        } else {
            steps >= self.autosaved_at + recovery::AUTOSAVE_EVERY
        };
        if due {
            match d.save_recovery(&self.session(true)) {
                Ok(()) => self.recovery_written = true,
                Err(e) => self.messages.error(format!("autosave failed: {e}")),
            }
            self.autosaved_at = steps;
        }
    }
}

/// A folder as the path field's text: with a trailing separator, so typing adds a name.
pub(super) fn folder_text(dir: PathBuf) -> PathBuf {
    let mut text = dir.into_os_string();
    text.push(std::path::MAIN_SEPARATOR_STR);
    PathBuf::from(text)
}

/// A file name for "Save as" of a document without a file.
fn suggested_stem(origin: &Origin) -> String {
    match origin {
        Origin::Builtin(b) => format!("my-{}", b.name),
        Origin::New | Origin::File(_) => "scene".to_owned(),
    }
}
