//! [`Editor::apply`]: each action carried out, the only place the editor's state changes.
//!
//! Errors a user can cause end as messages naming the file; the document stays as it was.
//! What needs the layers above comes back as [`Effect`]s.

use std::path::{Path, PathBuf};

use super::actions::{
    Action, Chosen, Decision, DiskChange, DiskChoice, Purpose, Replace, Source, Window,
};
use super::editor::Editor;
use super::effect::{CompareCommand, Effect};
use super::session::Session;
use crate::app::document::{Document, LightId, Origin, Selection, lights};
use crate::scene::preset;
use crate::scene::{Map, MapSlot, Scene};

/// The most recent files remembered.
const RECENT: usize = 8;

impl Editor {
    /// Carries out one action; returns what the layers above must do for it.
    #[must_use = "the effects must be carried out"]
    pub fn apply(&mut self, action: Action) -> Vec<Effect> {
        let mut effects = Vec::new();
        self.apply_into(action, &mut effects);
        effects
    }

    #[expect(
        clippy::too_many_lines,
        reason = "one arm per action: the whole vocabulary in one match"
    )]
    fn apply_into(&mut self, action: Action, effects: &mut Vec<Effect>) {
        match action {
            Action::Edit(scene) => self.doc.edit(*scene),
            Action::EndGesture => self.doc.settle(),
            Action::Select(selection) => self.doc.select(selection.within(self.doc.scene())),
            Action::SelectAllLights => {
                let active = self.doc.selection().active();
                let mut all = Selection::none();
                // The active light is toggled in last, so it stays the one the editor shows.
                for light in LightId::all(self.doc.scene()).filter(|l| Some(*l) != active) {
                    all.toggle(light);
                }
                if let Some(a) = active {
                    all.toggle(a);
                }
                self.doc.select(all);
            }
            Action::ToggleSelected(light) => {
                let mut selection = self.doc.selection().clone();
                selection.toggle(light);
                self.doc.select(selection.within(self.doc.scene()));
            }
            Action::AddPointLight
            | Action::AddSpotLight
            | Action::AddSun
            | Action::DuplicateLight
            | Action::RemoveLight
            | Action::SoloLight
            | Action::AllLightsOn
            | Action::MoveLightToView => self.change_list(&action),
            Action::DuplicateObject(i) => {
                let mut scene = self.doc.scene().clone();
                if let Some(o) = scene.objects.get(i).cloned()
                    && scene.objects.len() < crate::scene::MAX_OBJECTS
                {
                    scene.objects.push(o);
                    let copy = Selection::object_at(scene.objects.len() - 1);
                    self.doc.step(scene, copy);
                }
            }
            Action::FrameSelected => match self.doc.selection().object() {
                Some(i) => self.frame_object(i),
                None => self.frame_selected(),
            },
            Action::FrameObject(i) => self.frame_object(i),
            Action::PickObject(i) => self.doc.select(
                i.map_or_else(Selection::none, Selection::object_at)
                    .within(self.doc.scene()),
            ),
            Action::FrameAll => self.frame_all(),
            Action::Notice(text) => self.messages.warn(text),
            Action::ShowHelpers(on) => self.nav.show_helpers = on,
            Action::ShowAllHelpers(on) => self.nav.all_helpers = on,
            Action::ShowGrid(on) => self.nav.show_grid = on,
            Action::ShowLightRange(range) => self.nav.light_range = range,
            Action::AttachToCamera { spot, attached } => self.attach_to_camera(spot, attached),
            Action::SetMapFile(m, slot, path) => self.set_map_file(m, slot, &path, effects),
            Action::Material(action) => self.material(&action),
            Action::PickMap(m, slot) => self.ask_from_asset_dir(Purpose::OpenMap(m, slot), effects),
            Action::AddModel(path) => self.add_model(&path),
            Action::PickModel => self.ask_from_asset_dir(Purpose::OpenModel, effects),
            Action::StoreCamera => {
                let mut scene = self.doc.scene().clone();
                scene.camera = self.nav.view.clone();
                self.doc.step(scene, self.doc.selection().clone());
            }
            Action::Undo => {
                self.doc.undo();
            }
            Action::Redo => {
                self.doc.redo();
            }
            Action::New => self.request_replace(Replace::New, effects),
            Action::Open => self.request_replace(Replace::Open, effects),
            Action::OpenPath(p) => self.request_replace(Replace::OpenPath(p), effects),
            Action::OpenBuiltin(name) => match preset::builtin(name) {
                Some(b) => self.request_replace(Replace::Builtin(b), effects),
                None => self
                    .messages
                    .error(format!("there is no built-in preset named {name}")),
            },
            Action::Quit => self.request_replace(Replace::Quit, effects),
            Action::Save => match self.doc.path().map(Path::to_owned) {
                Some(p) => self.save_to(&p, effects),
                None => self.ask_save_as(effects),
            },
            Action::SaveAs => self.ask_save_as(effects),
            Action::SaveTo(p) => self.save_to(&p, effects),
            Action::Confirm(decision) => self.confirm(decision, effects),
            Action::OfferRecovery(session) => self.prompts.recovery = Some(session),
            Action::Recover(accept) => self.recover(accept, effects),
            Action::ResetCamera => {
                let camera = self.doc.scene().camera.clone();
                self.nav.look_through(&camera);
            }
            Action::SetView(view) => self.nav.view = *view,
            Action::SetOrbitTarget(target) => self.nav.control.target = target,
            Action::ViewFrom(from) => {
                let scene = self.doc.scene().clone();
                self.nav.view_from(from, &scene);
            }
            Action::SetCameraMode(mode) => self.nav.control.set_mode(mode, &self.nav.view),
            Action::SetMouseScheme(scheme) => self.nav.control.scheme = scheme,
            Action::ExportScreenshot(path) => effects.push(Effect::ExportScreenshot(path)),
            Action::ExportScreenshotAs => effects.push(Effect::AskPath(
                Purpose::Screenshot,
                Some(self.screenshot.default_path()),
            )),
            Action::SetScreenshotSettings(settings) => self.screenshot = settings,
            Action::ReloadShaders => effects.push(Effect::ReloadShaders),
            Action::RunQualityReport => effects.push(Effect::RunQualityReport),
            Action::CancelQualityReport => effects.push(Effect::CancelQualityReport),
            Action::Show(window, open) => {
                self.windows.set(window, open);
                if window == Window::Compare && !open {
                    // Closing the window ends the comparison: nothing over the viewport is
                    // left without the window that explains it.
                    effects.push(Effect::Compare(CompareCommand::Clear));
                }
            }
            Action::UseNativeDialogs(native) => self.native_dialogs = native,
            Action::Chosen(chosen) => self.chosen(chosen, effects),
            Action::Dropped(path, shift) => self.dropped(path, shift, effects),
            Action::FileChanged(change) => effects.push(Effect::FileChanged(change)),
            Action::PresetOnDisk { path, scene, since } => {
                self.preset_on_disk(path, *scene, since, effects);
            }
            Action::DiskChoice(choice) => self.disk_choice(choice, effects),
            Action::ReloadFromDisk(path, scene) => self.reload_from_disk(&path, *scene, effects),
            Action::WatchFiles(on) => self.watch_files(on, effects),
            Action::HoldAsA(Source::PickFile) => {
                let start = self
                    .doc
                    .path()
                    .and_then(Path::parent)
                    .map(Path::to_owned)
                    .or_else(|| std::env::current_dir().ok());
                effects.push(Effect::AskPath(
                    Purpose::CompareWith,
                    start.map(folder_text),
                ));
            }
            Action::HoldAsA(source) => {
                self.windows.compare = true;
                effects.push(Effect::Compare(CompareCommand::Take(source)));
            }
            Action::ClearA => effects.push(Effect::Compare(CompareCommand::Clear)),
            Action::CancelReference => {
                effects.push(Effect::Compare(CompareCommand::CancelReference));
            }
            Action::CompareMode(mode) => effects.push(Effect::Compare(CompareCommand::Mode(mode))),
            Action::ToggleAB => effects.push(Effect::Compare(CompareCommand::Toggle)),
            Action::TakeDiskA => effects.push(Effect::Compare(CompareCommand::TakeDisk)),
            Action::SetSplit(x) => effects.push(Effect::Compare(CompareCommand::Split(x))),
        }
    }

    /// A list action (add, duplicate, remove, solo, all on, move to view): one undo step.
    fn change_list(&mut self, action: &Action) {
        let mut scene = self.doc.scene().clone();
        let mut selection = self.doc.selection().clone();
        let view = &self.nav.view;
        match action {
            Action::AddPointLight => lights::add_point_light(&mut scene, &mut selection, view),
            Action::AddSpotLight => lights::add_spot_light(&mut scene, &mut selection, view),
            Action::AddSun => lights::add_sun(&mut scene, &mut selection),
            Action::DuplicateLight => lights::duplicate(&mut scene, &mut selection, view),
            Action::RemoveLight => lights::remove(&mut scene, &mut selection),
            Action::SoloLight => lights::solo(&mut scene, &selection),
            Action::AllLightsOn => lights::set_all(&mut scene, true),
            Action::MoveLightToView => lights::move_to_view(&mut scene, &selection, view),
            _ => return,
        }
        self.doc.step(scene, selection);
    }

    /// Frames the active light: the view turns to it and moves so that the light and the
    /// sphere where its F_att falls to half its value at 1 unit fill about a third of the
    /// view's height ([`framing_distance`]); orbit mode then turns around the light. The
    /// sun (and a spotlight attached to the camera) has no place to go to: the view turns
    /// toward where the sun shines from, and an attached spotlight changes nothing.
    fn frame_selected(&mut self) {
        let scene = self.doc.scene();
        let view = &self.nav.view;
        let eye = view.basis_f64().eye;
        let v = |p: [f32; 3]| glam::DVec3::from(p.map(f64::from));
        let framed = match self.doc.selection().active() {
            Some(LightId::Point(i)) => scene
                .point_lights
                .get(i)
                .map(|l| (v(l.position), Some(l.attenuation))),
            Some(LightId::Spot(i)) => scene
                .spot_lights
                .get(i)
                .filter(|l| !l.attach_to_camera)
                .map(|l| (v(l.position), Some(l.attenuation))),
            Some(LightId::Sun) => {
                // The sun has no place: the view looks along its light at the whole scene,
                // the faces it lights towards the eye.
                if let Some(sun) = &scene.directional_light
                    && let Some((yaw, pitch)) = crate::scene::look_at(
                        glam::DVec3::ZERO,
                        glam::DVec3::from(sun.direction.map(f64::from)),
                    )
                {
                    self.nav.view.yaw_deg = yaw;
                    self.nav.view.pitch_deg =
                        pitch.clamp(crate::scene::PITCH_DEG.ui.0, crate::scene::PITCH_DEG.ui.1);
                }
                self.frame_all();
                return;
            }
            None => None,
        };
        let Some((target, attenuation)) = framed else {
            return;
        };
        let Some((yaw, pitch)) = crate::scene::look_at(eye, target) else {
            return;
        };
        let pitch = pitch.clamp(crate::scene::PITCH_DEG.ui.0, crate::scene::PITCH_DEG.ui.1);
        self.nav.view.yaw_deg = yaw;
        self.nav.view.pitch_deg = pitch;
        if let Some(a) = attenuation {
            let distance = framing_distance(&a, self.nav.view.fov_deg);
            let front = self.nav.view.basis_f64().front;
            self.nav.view.position = (target - front * distance).as_vec3().to_array();
        }
        self.nav.control.target = target.as_vec3().to_array();
    }

    /// Turns the view to object `i` and moves the eye to where its bounding sphere fills the
    /// view's height with a tenth to spare; the orbit turns around it.
    fn frame_object(&mut self, i: usize) {
        let Some(o) = self.doc.scene().objects.get(i) else {
            return;
        };
        let v = |p: [f32; 3]| glam::DVec3::from(p.map(f64::from));
        let target = v(o.position);
        let radius = crate::shapes::bounding_radius(&o.shape, o.scale).max(1e-3);
        let eye = self.nav.view.basis_f64().eye;
        if let Some((yaw, pitch)) = crate::scene::look_at(eye, target) {
            self.nav.view.yaw_deg = yaw;
            self.nav.view.pitch_deg =
                pitch.clamp(crate::scene::PITCH_DEG.ui.0, crate::scene::PITCH_DEG.ui.1);
        }
        let half = (f64::from(self.nav.view.fov_deg) / 2.0).to_radians();
        let distance = 1.1 * radius / half.sin().max(1e-3);
        let front = self.nav.view.basis_f64().front;
        self.nav.view.position = (target - front * distance).as_vec3().to_array();
        self.nav.control.target = target.as_vec3().to_array();
    }

    /// Keeps the view's direction and moves the eye back (or forward) until the whole scene
    /// is in view: every container and every light with a place, within the bounding sphere
    /// of their boxes; the orbit turns around its centre.
    fn frame_all(&mut self) {
        let scene = self.doc.scene();
        let Some((centre, radius)) = scene_bounds(scene) else {
            return;
        };
        // Back from the centre along the view until every point of the scene (its boxes'
        // corners, its lights) lies inside the view's narrower (vertical) half-angle, with a
        // tenth to spare: as close as that, not the loose sphere around them.
        let b = self.nav.view.basis_f64();
        let tan = (f64::from(self.nav.view.fov_deg).to_radians() / 2.0)
            .tan()
            .max(1e-3)
            / 1.1;
        let distance = scene_points(scene)
            .into_iter()
            .map(|p| {
                let rel = p - centre;
                rel.dot(b.up).abs().max(rel.dot(b.right).abs()) / tan - rel.dot(b.front)
            })
            .fold(0.5, f64::max)
            .max(0.25 * radius);
        self.nav.view.position = (centre - b.front * distance).as_vec3().to_array();
        self.nav.control.target = centre.as_vec3().to_array();
    }

    /// Runs `replace` now, or asks first when it would lose unsaved changes.
    fn request_replace(&mut self, replace: Replace, effects: &mut Vec<Effect>) {
        if self.doc.is_dirty() && !self.allow_close {
            self.prompts.confirm = Some(replace);
        } else {
            self.replace_now(replace, effects);
        }
    }

    fn replace_now(&mut self, replace: Replace, effects: &mut Vec<Effect>) {
        match replace {
            Replace::New => {
                self.load(Document::new(preset::default_scene(), Origin::New), effects);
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
                effects.push(Effect::AskPath(Purpose::OpenPreset, start.map(folder_text)));
            }
            Replace::OpenPath(path) => match preset::load(&path) {
                Ok(scene) => {
                    self.load(Document::new(scene, Origin::File(path.clone())), effects);
                    self.remember(path.clone());
                    self.messages.info(format!("Opened {}", path.display()));
                }
                Err(e) => self.messages.error(e.to_string()),
            },
            Replace::Builtin(b) => match b.scene() {
                Ok(scene) => {
                    self.load(Document::new(scene, Origin::Builtin(b)), effects);
                    self.messages
                        .info(format!("Loaded the built-in preset {}", b.label));
                }
                Err(e) => self.messages.error(e.to_string()),
            },
            Replace::Quit => {
                // Discard means discard: the session written at exit holds the saved scene.
                self.doc.revert();
                self.allow_close = true;
                effects.push(Effect::Close);
            }
        }
    }

    /// Makes `doc` the document, with its camera as the view.
    fn load(&mut self, doc: Document, effects: &mut Vec<Effect>) {
        self.nav.look_through(&doc.scene().camera);
        self.doc.replace(doc);
        self.prompts.answered = None;
        effects.push(Effect::AssetDirChanged);
    }

    fn confirm(&mut self, decision: Decision, effects: &mut Vec<Effect>) {
        let Some(pending) = self.prompts.confirm.take() else {
            return;
        };
        match decision {
            Decision::Cancel => {}
            Decision::Discard => self.replace_now(pending, effects),
            Decision::Save => {
                if let Some(p) = self.doc.path().map(Path::to_owned) {
                    self.save_to(&p, effects);
                    if self.doc.is_dirty() {
                        // The save failed (the message says why): stay, and ask again.
                        self.prompts.confirm = Some(pending);
                    } else {
                        self.replace_now(pending, effects);
                    }
                } else {
                    // Ask for a file; once it is saved, carry on with what was asked.
                    self.prompts.after_save = Some(pending);
                    self.ask_save_as(effects);
                }
            }
        }
    }

    fn recover(&mut self, accept: bool, effects: &mut Vec<Effect>) {
        let Some(offer) = self.prompts.recovery.take() else {
            return;
        };
        if !accept {
            effects.push(Effect::ForgetRecovery);
            return;
        }
        let name = offer.path.as_ref().map_or_else(
            || "the untitled scene".to_owned(),
            |p| p.display().to_string(),
        );
        let Session {
            scene,
            saved,
            path,
            builtin,
            view,
            camera,
            selected,
            ..
        } = *offer;
        let origin = crate::app::document::origin_of(path, builtin.as_deref());
        let selection = selected.unwrap_or_else(|| crate::app::document::Selection::first(&scene));
        self.doc
            .replace(Document::restored(scene, saved, origin, selection));
        self.nav.view = view;
        self.nav.control = camera;
        effects.push(Effect::AssetDirChanged);
        self.messages
            .info(format!("Recovered the unsaved changes to {name}"));
    }

    /// Saves to `path`, rewriting relative image paths for the new folder. On failure the
    /// old file is untouched and the scene stays unsaved.
    fn save_to(&mut self, path: &Path, effects: &mut Vec<Effect>) {
        let mut scene = self.doc.scene().clone();
        // A description the user left as it came, of a scene whose lights or containers
        // were added or removed since, says what the scene now holds.
        let before = self.doc.saved_scene();
        if scene.description == before.description
            && preset::contents(&scene) != preset::contents(before)
        {
            scene.description = format!(
                "{} Edited from {}.",
                preset::contents(&scene),
                self.doc.name()
            );
        }
        let to_dir = path
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_owned);
        preset::rebase_maps(&mut scene, self.doc.asset_dir().as_deref(), &to_dir);
        match preset::save(&scene, path) {
            Ok(()) => {
                self.doc.saved_as(scene, path.to_owned());
                self.prompts.answered = None;
                self.remember(path.to_owned());
                // The maps' paths were rebased for the file's folder.
                effects.push(Effect::AssetDirChanged);
                self.messages.info(format!("Saved {}", path.display()));
                if let Some(pending) = self.prompts.after_save.take() {
                    self.replace_now(pending, effects);
                }
            }
            Err(e) => {
                self.prompts.after_save = None;
                self.messages.error(e.to_string());
            }
        }
    }

    /// "Save as" starts in the preset's folder, else the user's documents (never the
    /// folder the program happens to run in, which with `cargo run` is the source tree).
    fn ask_save_as(&self, effects: &mut Vec<Effect>) {
        let suggested = self.doc.path().map_or_else(
            || {
                let dir = self
                    .recent
                    .first()
                    .and_then(|p| p.parent().map(Path::to_owned))
                    .unwrap_or_else(documents_dir);
                dir.join(format!("{}.ron", suggested_stem(self.doc.origin())))
            },
            Path::to_owned,
        );
        effects.push(Effect::AskPath(Purpose::SavePreset, Some(suggested)));
    }

    /// The open preset reads as `scene` on disk now: nothing new (our own save, a touch, a
    /// change the user already answered), a reload (no unsaved edits), or a question.
    fn preset_on_disk(
        &mut self,
        path: PathBuf,
        scene: Scene,
        since: Option<std::time::Instant>,
        effects: &mut Vec<Effect>,
    ) {
        let ours = self
            .doc
            .path()
            .is_some_and(|p| crate::render::device::texture::same_file(p, &path));
        if !ours || &scene == self.doc.saved() || self.prompts.answered.as_ref() == Some(&scene) {
            return;
        }
        if self.doc.is_dirty() {
            self.prompts.disk = Some(DiskChange {
                path,
                scene: Box::new(scene),
            });
        } else {
            let what = path.display().to_string();
            self.reload_from_disk(&path, scene, effects);
            if let Some(since) = since {
                effects.push(Effect::WaitForFrame { since, what });
            }
        }
    }

    /// The document becomes the file's scene, in one undo step; the view follows the file's
    /// camera only when the file changed it.
    fn reload_from_disk(&mut self, path: &Path, scene: Scene, effects: &mut Vec<Effect>) {
        if scene.camera != self.doc.saved().camera {
            self.nav.look_through(&scene.camera);
        }
        self.doc.reloaded(scene);
        self.prompts.answered = None;
        effects.push(Effect::AssetDirChanged);
        self.messages
            .info(format!("Reloaded {} (changed on disk)", path.display()));
    }

    /// The answer to the disk prompt.
    fn disk_choice(&mut self, choice: DiskChoice, effects: &mut Vec<Effect>) {
        let Some(change) = self.prompts.disk.take() else {
            return;
        };
        self.prompts.answered = (choice != DiskChoice::Reload).then(|| (*change.scene).clone());
        match choice {
            DiskChoice::Reload => self.reload_from_disk(&change.path, *change.scene, effects),
            DiskChoice::KeepMine => self.messages.info(format!(
                "Kept your edits; {} on disk differs (Save overwrites it)",
                change.path.display()
            )),
            DiskChoice::Compare => {
                let name = change
                    .path
                    .file_name()
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
                self.windows.compare = true;
                effects.push(Effect::Compare(CompareCommand::WithScene {
                    label: format!("{name} on disk"),
                    scene: change.scene,
                    from_disk: Some(change.path),
                }));
            }
        }
    }

    /// Watching on or off. Turned on, what changed while it was off is read (by the files
    /// layer): the preset, the images, the shaders.
    fn watch_files(&mut self, on: bool, effects: &mut Vec<Effect>) {
        if on == self.watching {
            return;
        }
        self.watching = on;
        self.messages.info(if on {
            "Watching the preset, its images and the shaders"
        } else {
            "Not watching files (Ctrl+R still reloads the shaders)"
        });
        effects.push(Effect::WatchFiles(on));
    }

    /// Sets a map of material `m` to an image file, if its header reads as an image within
    /// the limits (the renderer decodes it, off the window's thread; should the rest of the
    /// file then fail, its map shows the magenta placeholder and says why, and undo gives
    /// the old map back); otherwise says why and keeps the old map.
    fn set_map_file(&mut self, m: usize, slot: MapSlot, path: &Path, effects: &mut Vec<Effect>) {
        let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let map = Map::File(absolute.clone());
        match crate::texels::probe(&absolute) {
            Ok(_) => {
                let mut scene = self.doc.scene().clone();
                let Some(material) = scene.materials.get_mut(m) else {
                    return;
                };
                *slot.get_mut(material) = map;
                let name = material.name.clone();
                self.doc.step(scene, self.doc.selection().clone());
                effects.push(Effect::TextureFileSet(absolute.clone()));
                self.messages.info(format!(
                    "{} of \"{name}\" set to {}",
                    slot.label(),
                    absolute.display()
                ));
            }
            Err(e) => self.messages.error(format!("{e}; the map was not changed")),
        }
    }

    /// Asks for a file for `purpose`, starting in the preset's folder (else the current one).
    fn ask_from_asset_dir(&self, purpose: Purpose, effects: &mut Vec<Effect>) {
        let start = self
            .doc
            .asset_dir()
            .or_else(|| std::env::current_dir().ok());
        effects.push(Effect::AskPath(purpose, start.map(folder_text)));
    }

    /// Adds the model in `path` standing where the view's centre meets the scene, scaled to
    /// fit in view, with a material of its own where the file names images; selected.
    fn add_model(&mut self, path: &Path) {
        let mut scene = self.doc.scene().clone();
        if scene.objects.len() >= crate::scene::MAX_OBJECTS {
            self.messages.error(format!(
                "{}: a scene holds at most {} objects",
                path.display(),
                crate::scene::MAX_OBJECTS
            ));
            return;
        }
        let file = crate::models::ModelFile::new(path);
        let object = crate::models::standing_object(file, &scene, &self.nav.view);
        scene.objects.push(object);
        let selection = Selection::object_at(scene.objects.len() - 1);
        self.doc.step(scene, selection);
        self.messages
            .info(format!("Added the model {}", file.path().display()));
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
        self.doc.step(scene, self.doc.selection().clone());
    }

    fn chosen(&mut self, chosen: Chosen, effects: &mut Vec<Effect>) {
        match chosen.purpose {
            // The unsaved-changes question was asked before the dialog opened.
            Purpose::OpenPreset => self.replace_now(Replace::OpenPath(chosen.path), effects),
            Purpose::SavePreset => self.save_to(&chosen.path, effects),
            Purpose::OpenMap(m, slot) => self.set_map_file(m, slot, &chosen.path, effects),
            Purpose::OpenModel => self.add_model(&chosen.path),
            Purpose::CompareWith => {
                self.windows.compare = true;
                effects.push(Effect::Compare(CompareCommand::Take(Source::File(
                    chosen.path,
                ))));
            }
            Purpose::Screenshot => {
                if let Some(dir) = chosen.path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    self.screenshot.folder = Some(dir.to_owned());
                }
                effects.push(Effect::ExportScreenshot(Some(chosen.path)));
            }
        }
    }

    fn dropped(&mut self, path: PathBuf, shift: bool, effects: &mut Vec<Effect>) {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "ron" => self.request_replace(Replace::OpenPath(path), effects),
            "obj" | "gltf" | "glb" => self.add_model(&path),
            "png" | "jpg" | "jpeg" => {
                let slot = if shift {
                    MapSlot::Specular
                } else if looks_like_normal_map(&path) {
                    MapSlot::Normal
                } else {
                    MapSlot::Diffuse
                };
                self.set_map_file(self.doc.edited_material(), slot, &path, effects);
            }
            _ => self.messages.error(format!(
                "{}: drop a .ron preset, a model (.obj, .gltf, .glb) or a PNG/JPEG image \
                 (Shift: as the specular map; one named like a normal map, \"…_normal.png\", \
                 goes to the normal map)",
                path.display()
            )),
        }
    }

    fn remember(&mut self, path: PathBuf) {
        self.recent.retain(|p| p != &path);
        self.recent.insert(0, path);
        self.recent.truncate(RECENT);
    }
}

/// A folder as the path field's text: with a trailing separator, so typing adds a name.
fn folder_text(dir: PathBuf) -> PathBuf {
    let mut text = dir.into_os_string();
    text.push(std::path::MAIN_SEPARATOR_STR);
    PathBuf::from(text)
}

/// The user's documents folder (`~/Documents` where there is one, else home), else the
/// current folder.
fn documents_dir() -> PathBuf {
    let home = std::env::var_os("HOME").map(PathBuf::from);
    home.as_ref()
        .map(|h| h.join("Documents"))
        .filter(|d| d.is_dir())
        .or(home)
        .or_else(|| std::env::current_dir().ok())
        .unwrap_or_else(|| PathBuf::from("."))
}

/// A file name for "Save as" of a document without a file.
fn suggested_stem(origin: &Origin) -> String {
    match origin {
        Origin::Builtin(b) => format!("my-{}", b.name),
        Origin::New | Origin::File(_) => "scene".to_owned(),
    }
}

/// The centre and radius of a sphere around the scene's containers (their rotated boxes)
/// and its lights that have a place (not the sun, not a flashlight on the camera); None for
/// an empty scene.
#[must_use]
pub fn scene_bounds(scene: &crate::scene::Scene) -> Option<(glam::DVec3, f64)> {
    let points = scene_points(scene);
    let first = *points.first()?;
    let (lo, hi) = points
        .iter()
        .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let centre = (lo + hi) * 0.5;
    let radius = points
        .iter()
        .map(|p| p.distance(centre))
        .fold(0.0, f64::max)
        .max(0.5);
    Some((centre, radius))
}

/// The points that bound the scene: the corners of a cube around each object (its bounding
/// sphere's radius, whatever its rotation) and each light with a place.
fn scene_points(scene: &crate::scene::Scene) -> Vec<glam::DVec3> {
    let v = |p: [f32; 3]| glam::DVec3::from(p.map(f64::from));
    let mut points = Vec::new();
    for o in &scene.objects {
        let centre = v(o.position);
        let r = crate::shapes::bounding_radius(&o.shape, o.scale);
        for corner in 0..8 {
            let sign = |bit: u32| if corner & bit == 0 { -r } else { r };
            points.push(centre + glam::DVec3::new(sign(1), sign(2), sign(4)));
        }
    }
    points.extend(scene.point_lights.iter().map(|l| v(l.position)));
    points.extend(
        scene
            .spot_lights
            .iter()
            .filter(|l| !l.attach_to_camera)
            .map(|l| v(l.position)),
    );
    points.retain(|p| p.is_finite());
    points
}

/// How far from a light Frame selected puts the eye: where the sphere in which the light's
/// F_att stays above half its value at 1 unit fills a third of the view's height, within
/// [`FRAMING_DISTANCE`] (the classic lights' sphere, 5 units across, would need 36 units).
#[must_use]
pub fn framing_distance(a: &crate::scene::Attenuation, fov_deg: f32) -> f64 {
    let (c, l, q) = (
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
    );
    let half = 0.5 * crate::attenuation::f_att(c, l, q, 1.0);
    let reach = crate::attenuation::rated_range(c, l, q, half);
    let tan = (f64::from(fov_deg).to_radians() / 2.0).tan().max(1e-3);
    let d = 3.0 * reach / tan;
    if d.is_finite() {
        d.clamp(FRAMING_DISTANCE.0, FRAMING_DISTANCE.1)
    } else {
        FRAMING_DISTANCE.1
    }
}

/// The nearest and farthest Frame selected puts the eye from a light (world units).
pub const FRAMING_DISTANCE: (f64, f64) = (1.5, 8.0);

/// Whether an image's file name says it is a normal map ("brick_normal.png",
/// "wall_nrm.jpg", "rock_n.png", "NormalMap.png"): a dropped one becomes the normal map.
fn looks_like_normal_map(path: &Path) -> bool {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let last = stem.rsplit(['_', '-', '.', ' ']).next().unwrap_or("");
    stem.contains("normal") || matches!(last, "n" | "nrm" | "nor" | "norm")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::document::Selection;

    #[test]
    fn an_image_named_like_a_normal_map_is_dropped_onto_the_normal_map() {
        for name in [
            "brick_normal.png",
            "wall_nrm.jpg",
            "rock_n.png",
            "NormalMap.PNG",
        ] {
            assert!(looks_like_normal_map(Path::new(name)), "{name}");
        }
        for name in ["brick.png", "container_diffuse.png", "nr.png", "sun.jpg"] {
            assert!(!looks_like_normal_map(Path::new(name)), "{name}");
        }
    }

    fn editor() -> Editor {
        Editor::restored(Session::default())
    }

    /// Applies `action`, checking it needs nothing of the layers above.
    fn apply(e: &mut Editor, action: Action) {
        let effects = e.apply(action);
        assert!(
            effects
                .iter()
                .all(|f| matches!(f, Effect::AssetDirChanged | Effect::AskPath(..))),
            "{effects:?}"
        );
    }

    fn point(i: usize) -> Selection {
        Selection::one(LightId::Point(i))
    }

    #[test]
    fn title_marks_unsaved_changes_and_names_built_in_presets() {
        let mut e = editor();
        assert_eq!(e.title(), "lightlab — Classic (LearnOpenGL) (built-in)");
        let mut scene = e.scene().clone();
        scene.background = [1.0, 0.0, 0.0];
        apply(&mut e, Action::Edit(Box::new(scene)));
        assert!(e.title().ends_with("(unsaved)"));
        apply(&mut e, Action::OpenBuiltin("desert"));
        assert_eq!(
            e.title(),
            "lightlab — Classic (LearnOpenGL) (built-in) (unsaved)",
            "asks first"
        );
        assert!(e.prompts().confirm.is_some());
        apply(&mut e, Action::Confirm(Decision::Discard));
        assert_eq!(e.title(), "lightlab — Desert (built-in)");
        assert_eq!(
            e.messages.latest().map(|m| m.text.as_str()),
            Some("Loaded the built-in preset Desert")
        );
    }

    #[test]
    fn a_broken_preset_keeps_the_scene_and_names_the_field() {
        let dir = std::env::temp_dir().join(format!("lightlab-apply-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let bad = dir.join("bad.ron");
        std::fs::write(&bad, "(camera: (near: -1.0))").expect("write");
        let mut e = editor();
        let before = e.scene().clone();
        apply(&mut e, Action::OpenPath(bad));
        assert_eq!(e.scene(), &before);
        let m = e.messages.latest().expect("a message");
        assert_eq!(m.level, crate::app::action::Level::Error);
        assert!(
            m.text.contains("bad.ron: camera.near: must be > 0, got -1"),
            "{}",
            m.text
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn select_all_lights_keeps_the_active_one_shown() {
        let mut e = editor();
        apply(&mut e, Action::Select(point(2)));
        apply(&mut e, Action::SelectAllLights);
        let s = e.document().selection();
        assert_eq!(s.len(), LightId::all(e.scene()).count());
        assert_eq!(s.active(), Some(LightId::Point(2)));
    }

    #[test]
    fn frame_selected_centres_the_light_at_its_framing_distance() {
        for orbit in [false, true] {
            let mut e = editor();
            if orbit {
                apply(
                    &mut e,
                    Action::SetCameraMode(crate::app::action::CameraMode::Orbit),
                );
            }
            apply(&mut e, Action::Select(point(1)));
            let before = e.scene().clone();
            apply(&mut e, Action::FrameSelected);
            assert_eq!(e.scene(), &before, "navigation, not an edit");
            let light = e.scene().point_lights[1].clone();
            let p = glam::DVec3::from(light.position.map(f64::from));
            let b = e.navigation().view.basis_f64();
            let to = p - b.eye;
            let want = framing_distance(&light.attenuation, e.navigation().view.fov_deg);
            assert!((to.length() - want).abs() < 1e-3, "{} from it", to.length());
            assert!(
                to.normalize().dot(b.front) > 1.0 - 1e-6,
                "in the middle of the view"
            );
            assert_eq!(e.navigation().control.target, light.position);
        }
        // The classic lights' half-reach sphere (5 units across) needs more than 8 units.
        let classic = crate::scene::Attenuation {
            constant: 1.0,
            linear: 0.09,
            quadratic: 0.032,
        };
        assert_eq!(framing_distance(&classic, 45.0), FRAMING_DISTANCE.1);
    }

    #[test]
    fn undo_and_redo_bring_back_the_selection_of_their_step() {
        let mut e = editor();
        apply(&mut e, Action::Select(point(2)));
        let mut scene = e.scene().clone();
        scene.point_lights[2].colors.diffuse = [3.0; 3];
        apply(&mut e, Action::Edit(Box::new(scene)));
        apply(&mut e, Action::EndGesture);
        apply(&mut e, Action::Select(Selection::one(LightId::Spot(0))));
        apply(&mut e, Action::Undo);
        assert_eq!(e.document().selection(), &point(2));
        assert_eq!(e.scene().point_lights[2].colors.diffuse, [0.8; 3]);
        apply(&mut e, Action::Select(Selection::one(LightId::Sun)));
        apply(&mut e, Action::Redo);
        assert_eq!(e.scene().point_lights[2].colors.diffuse, [3.0; 3]);
        assert_eq!(e.document().selection(), &point(2));
    }

    #[test]
    fn an_edit_undone_by_hand_leaves_no_undo_step() {
        let mut e = editor();
        let original = e.scene().clone();
        let mut scene = original.clone();
        scene.point_lights[0].name.push('X');
        apply(&mut e, Action::Edit(Box::new(scene)));
        apply(&mut e, Action::Edit(Box::new(original)));
        apply(&mut e, Action::EndGesture);
        assert!(!e.document().can_undo());
        assert!(!e.document().is_dirty());
    }

    #[test]
    fn the_session_never_selects_a_light_only_the_unsaved_scene_has() {
        let mut e = editor();
        apply(&mut e, Action::AddPointLight);
        assert_eq!(e.document().selection(), &point(4));
        assert_eq!(e.session(false).selected, Some(Selection::none()));
        assert_eq!(e.session(true).selected, Some(point(4)));
    }

    #[test]
    fn a_removed_light_comes_back_with_its_selection_in_one_undo() {
        let mut e = editor();
        apply(&mut e, Action::Select(point(1)));
        apply(&mut e, Action::RemoveLight);
        assert_eq!(e.scene().point_lights.len(), 3);
        apply(&mut e, Action::Undo);
        assert_eq!(e.scene().point_lights.len(), 4);
        assert_eq!(e.document().selection(), &point(1));
        assert!(!e.document().is_dirty());
    }

    #[test]
    fn ctrl_click_builds_a_selection_and_remove_takes_all_of_it() {
        let mut e = editor();
        apply(&mut e, Action::Select(point(0)));
        apply(&mut e, Action::ToggleSelected(LightId::Point(3)));
        assert_eq!(e.document().selection().len(), 2);
        apply(&mut e, Action::RemoveLight);
        assert_eq!(e.scene().point_lights.len(), 2);
        apply(&mut e, Action::Undo);
        assert_eq!(e.scene().point_lights.len(), 4);
        apply(&mut e, Action::ToggleSelected(LightId::Point(0)));
        apply(&mut e, Action::ToggleSelected(LightId::Point(3)));
        assert!(e.document().selection().is_empty(), "nothing selected");
        apply(&mut e, Action::RemoveLight);
        assert_eq!(e.scene().point_lights.len(), 4, "nothing removed");
    }

    #[test]
    fn detaching_the_flashlight_keeps_the_pose_it_had_on_the_camera() {
        let mut e = editor();
        let mut view = e.navigation().view.clone();
        view.position = [1.0, 2.0, 5.0];
        view.yaw_deg = -60.0;
        apply(&mut e, Action::SetView(Box::new(view.clone())));
        apply(
            &mut e,
            Action::AttachToCamera {
                spot: 0,
                attached: false,
            },
        );
        let spot = &e.scene().spot_lights[0];
        assert!(!spot.attach_to_camera);
        assert_eq!(spot.position, [1.0, 2.0, 5.0]);
        let front = view.front().to_array();
        for (d, f) in spot.direction.iter().zip(front) {
            assert!((d - f).abs() < 1e-6, "{:?}", spot.direction);
        }
        apply(&mut e, Action::Undo);
        assert!(e.scene().spot_lights[0].attach_to_camera);
    }

    #[test]
    fn save_as_starts_in_the_documents_folder_not_the_working_one() {
        let e = editor();
        let mut effects = Vec::new();
        e.ask_save_as(&mut effects);
        let [Effect::AskPath(Purpose::SavePreset, Some(path))] = effects.as_slice() else {
            panic!("{effects:?}");
        };
        assert_eq!(path.parent(), Some(documents_dir().as_path()));
        assert_eq!(
            path.file_name().and_then(|n| n.to_str()),
            Some("my-learnopengl.ron")
        );
    }

    #[test]
    fn a_preset_changed_on_disk_reloads_a_clean_document_and_asks_a_dirty_one() {
        let dir = std::env::temp_dir().join(format!("lightlab-disk-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("scene.ron");
        preset::save(&preset::default_scene(), &path).expect("save");
        let mut e = editor();
        apply(&mut e, Action::OpenPath(path.clone()));
        let mut on_disk = preset::default_scene();
        on_disk.materials[0].shininess = 77.0;
        let changed = |scene: &Scene| Action::PresetOnDisk {
            path: path.clone(),
            scene: Box::new(scene.clone()),
            since: None,
        };
        apply(&mut e, changed(&on_disk));
        assert_eq!(e.scene().materials[0].shininess, 77.0);
        assert!(!e.document().is_dirty());
        let mut edited = e.scene().clone();
        edited.background = [0.5; 3];
        apply(&mut e, Action::Edit(Box::new(edited)));
        on_disk.materials[0].shininess = 5.0;
        apply(&mut e, changed(&on_disk));
        assert!(e.prompts().disk.is_some(), "asks");
        apply(&mut e, Action::DiskChoice(DiskChoice::KeepMine));
        apply(&mut e, changed(&on_disk));
        assert!(
            e.prompts().disk.is_none(),
            "not asked again about the same file"
        );
        assert_eq!(e.scene().background, [0.5; 3]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
