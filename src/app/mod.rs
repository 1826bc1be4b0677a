//! The editor: an eframe app around the shared renderer.
//!
//! State is separate from UI. The document is the [`Scene`] with its file and the scene as
//! last saved (unsaved changes = they differ). Each frame the panels edit a copy of the scene
//! and return [`Command`]s; [`LightlabApp::ui`] applies both in one place, which feeds undo
//! ([`history`]), the unsaved mark and the viewport's "render again". The view camera is
//! navigation state, not an edit: flying around neither marks the file dirty nor fills the
//! undo stack, and the preset's camera changes only through "Use view as preset camera".
//! Every error a user can cause goes to [`messages`]; nothing panics, and the scene stays.

pub mod camera_control;
mod files;
pub mod history;
pub mod messages;
pub mod panels;
pub mod quality;
pub mod recovery;
mod screenshot;
pub mod smoke;
pub mod viewport;
mod windows;

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use camera_control::CameraControl;
pub use files::{Chosen, Purpose};
use history::History;
use messages::Messages;
use panels::Command;
use panels::lights::Selection;
use panels::material::Thumbnails;
pub use screenshot::{ScreenshotSettings, ScreenshotSize};
use viewport::Viewport;

use crate::scene::preset;
use crate::scene::{Camera, Map, Scene};

/// The most recent files remembered.
const RECENT: usize = 8;

/// What survives a restart (eframe persistence).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Session {
    /// The scene being edited.
    pub scene: Scene,
    /// The scene as last saved, to restore the unsaved mark.
    pub saved: Scene,
    /// Its file.
    pub path: Option<PathBuf>,
    /// The view camera.
    pub view: Camera,
    /// Navigation mode and orbit target.
    pub camera: CameraControl,
    /// The selected light.
    pub selection: Selection,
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
            scene,
            path: None,
            camera: CameraControl::default(),
            selection: Selection::default(),
            recent: Vec::new(),
            screenshot: ScreenshotSettings::default(),
        }
    }
}

/// An action that would replace the document, waiting for "discard changes?".
#[derive(Clone, Debug, PartialEq)]
enum Replace {
    New,
    Open,
    OpenPath(PathBuf),
    Builtin(&'static str),
    Quit,
}

/// The lightlab editor.
pub struct LightlabApp {
    session: Session,
    history: History,
    messages: Messages,
    /// None when eframe runs without wgpu (then only a message is shown).
    viewport: Option<Viewport>,
    thumbs: Thumbnails,
    dialogs: files::Dialogs,
    confirm: Option<Replace>,
    windows: Windows,
    title: String,
    allow_close: bool,
    /// The last screenshot written (for tests and the status bar).
    pub last_screenshot: Option<PathBuf>,
    smoke: Option<smoke::Smoke>,
    /// The Quality window (the quick accuracy/cost report).
    pub quality: quality::Quality,
    data: Option<recovery::DataDir>,
    recovery_offer: Option<Session>,
    autosaved_at: u64,
    recovery_written: bool,
}

/// Which of the editor's optional windows are open.
#[derive(Clone, Copy, Debug, Default)]
struct Windows {
    screenshot: bool,
    messages: bool,
}

/// How the editor starts.
#[derive(Clone, Debug, Default)]
pub struct AppOptions {
    /// Where the session and recovery files live (None: nowhere, nothing persists).
    pub data_dir: Option<PathBuf>,
    /// Native file dialogs (true), the path field (false), or decide by the desktop (None).
    pub native_dialogs: Option<bool>,
}

impl std::fmt::Debug for LightlabApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LightlabApp")
            .field("path", &self.session.path)
            .finish_non_exhaustive()
    }
}

/// Runs the editor window (`cargo run --release`).
pub fn run() -> eframe::Result<()> {
    // LIGHTLAB_SMOKE_WINDOW=WxH sizes the window for measurements (see `smoke`).
    let size = std::env::var("LIGHTLAB_SMOKE_WINDOW")
        .ok()
        .and_then(|s| {
            let (w, h) = s.split_once('x')?;
            Some([w.parse().ok()?, h.parse().ok()?])
        })
        .unwrap_or([1440.0, 880.0]);
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("lightlab")
            .with_inner_size(size)
            .with_min_inner_size([800.0, 500.0])
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        // A smoke run must not take the window size the user last had, nor touch their files.
        persistence_path: std::env::var_os("LIGHTLAB_SMOKE_CAPTURE").map(|_| {
            std::env::temp_dir().join(format!("lightlab-smoke-{}.ron", std::process::id()))
        }),
        ..Default::default()
    };
    eframe::run_native(
        "lightlab",
        options,
        Box::new(|cc| Ok(Box::new(LightlabApp::new(cc)))),
    )
}

impl LightlabApp {
    /// The editor, restoring the last session when there is one.
    #[must_use]
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        // A smoke run neither restores nor overwrites the user's files.
        let data_dir = if smoke::Smoke::from_env().is_some() {
            None
        } else {
            recovery::DataDir::from_env().map(|d| d.0)
        };
        Self::with_options(
            cc,
            AppOptions {
                data_dir,
                native_dialogs: None,
            },
        )
    }

    /// The editor with explicit options (tests use their own data folder and the path field).
    #[must_use]
    pub fn with_options(cc: &eframe::CreationContext<'_>, options: AppOptions) -> Self {
        let mut messages = Messages::default();
        let data = options.data_dir.map(recovery::DataDir);
        let session = match data.as_ref().map(recovery::DataDir::load_session) {
            Some(Ok(Some(s))) => s,
            Some(Err(e)) => {
                messages.warn(format!(
                    "the last session could not be read ({e}); starting with the classic scene"
                ));
                Session::default()
            }
            _ => Session::default(),
        };
        let viewport = cc.wgpu_render_state.as_ref().map(Viewport::new);
        if viewport.is_none() {
            messages.error("lightlab needs eframe's wgpu renderer; the viewport is off.");
        }
        let mut app = Self::with_session(session, viewport, messages);
        if let Some(native) = options.native_dialogs {
            app.dialogs.use_native = native;
        }
        if let Some(v) = &app.viewport {
            let name = v.adapter_name();
            app.messages.info(format!("Rendering on {name}"));
        }
        if let Some(d) = &data {
            match d.load_recovery() {
                Ok(Some(s)) => app.recovery_offer = Some(s),
                Ok(None) => {}
                Err(e) => app.messages.warn(format!(
                    "a recovery file exists but cannot be read ({e}); it was left in place"
                )),
            }
        }
        app.data = data;
        // A smoke run can show a point light's editor (for the README's screenshot).
        if let Ok(i) = std::env::var("LIGHTLAB_SMOKE_SELECT_POINT")
            && let Ok(i) = i.parse::<usize>()
            && app.smoke.is_some()
            && i < app.session.scene.point_lights.len()
        {
            app.session.selection = Selection::Point(i);
        }
        app
    }

    fn with_session(session: Session, viewport: Option<Viewport>, messages: Messages) -> Self {
        let mut app = Self {
            session,
            history: History::default(),
            messages,
            viewport,
            thumbs: Thumbnails::default(),
            dialogs: files::Dialogs::new(),
            confirm: None,
            windows: Windows::default(),
            title: String::new(),
            allow_close: false,
            last_screenshot: None,
            smoke: smoke::Smoke::from_env(),
            quality: quality::Quality::default(),
            data: None,
            recovery_offer: None,
            autosaved_at: 0,
            recovery_written: false,
        };
        app.update_asset_dir();
        app
    }

    /// The scene being edited.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.session.scene
    }

    /// The scene as drawn: the document with the view camera.
    #[must_use]
    pub fn render_scene(&self) -> Scene {
        Scene {
            camera: self.session.view.clone(),
            ..self.session.scene.clone()
        }
    }

    /// The preset file, if the scene has one.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.session.path.as_deref()
    }

    /// Whether there are unsaved changes.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.session.scene != self.session.saved
    }

    /// The messages shown so far.
    #[must_use]
    pub fn messages(&self) -> &Messages {
        &self.messages
    }

    /// The viewport (None without wgpu).
    #[must_use]
    pub fn viewport(&self) -> Option<&Viewport> {
        self.viewport.as_ref()
    }

    /// The viewport, to change (None without wgpu).
    pub fn viewport_mut(&mut self) -> Option<&mut Viewport> {
        self.viewport.as_mut()
    }

    /// The screenshot settings, to change.
    pub fn screenshot_settings(&mut self) -> &mut ScreenshotSettings {
        &mut self.session.screenshot
    }

    /// Uses the native file dialogs (true) or the built-in path field (false).
    pub fn set_native_dialogs(&mut self, native: bool) {
        self.dialogs.use_native = native;
    }

    /// The window title: file name and an unsaved mark.
    #[must_use]
    pub fn title(&self) -> String {
        let name = self.session.path.as_ref().map_or_else(
            || "untitled".to_owned(),
            |p| {
                p.file_name().map_or_else(
                    || p.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                )
            },
        );
        let mark = if self.is_dirty() { " (unsaved)" } else { "" };
        format!("lightlab — {name}{mark}")
    }

    fn preset_dir(&self) -> Option<PathBuf> {
        self.session
            .path
            .as_ref()
            .and_then(|p| p.parent().map(Path::to_owned))
    }

    fn update_asset_dir(&mut self) {
        let dir = self.preset_dir();
        if let Some(v) = &mut self.viewport {
            v.renderer.set_asset_dir(dir);
            v.request();
        }
        self.thumbs.forget();
    }

    fn request_render(&mut self) {
        if let Some(v) = &mut self.viewport {
            v.request();
        }
    }

    /// Replaces the document with `scene` from `path` (None: built-in or new).
    fn replace_document(&mut self, scene: Scene, path: Option<PathBuf>) {
        self.session.view = scene.camera.clone();
        self.session.saved = scene.clone();
        self.session.scene = scene;
        self.session.path.clone_from(&path);
        self.session.selection = Selection::default();
        self.history.clear();
        if let Some(p) = path {
            self.remember(p);
        }
        self.update_asset_dir();
    }

    fn remember(&mut self, path: PathBuf) {
        self.session.recent.retain(|p| p != &path);
        self.session.recent.insert(0, path);
        self.session.recent.truncate(RECENT);
    }

    /// Opens a preset file; on failure the message names file, line, column or field, and
    /// the current scene stays.
    pub fn open_path(&mut self, path: &Path) {
        match preset::load(path) {
            Ok(scene) => {
                self.replace_document(scene, Some(path.to_owned()));
                self.messages.info(format!("Opened {}", path.display()));
            }
            Err(e) => self.messages.error(e.to_string()),
        }
    }

    /// Loads a built-in preset.
    pub fn open_builtin(&mut self, name: &str) {
        match preset::builtin(name).map(preset::BuiltinPreset::scene) {
            Some(Ok(scene)) => {
                self.replace_document(scene, None);
                self.messages
                    .info(format!("Loaded the built-in preset {name}"));
            }
            Some(Err(e)) => self.messages.error(e.to_string()),
            None => self
                .messages
                .error(format!("there is no built-in preset named {name}")),
        }
    }

    /// Saves to `path`, rewriting relative image paths for the new folder. On failure the
    /// old file is untouched and the scene stays unsaved.
    pub fn save_to(&mut self, path: &Path) {
        let mut scene = self.session.scene.clone();
        let to_dir = path
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_owned);
        preset::rebase_maps(&mut scene, self.preset_dir().as_deref(), &to_dir);
        match preset::save(&scene, path) {
            Ok(()) => {
                self.session.scene = scene.clone();
                self.session.saved = scene;
                self.session.path = Some(path.to_owned());
                self.remember(path.to_owned());
                self.update_asset_dir();
                self.messages.info(format!("Saved {}", path.display()));
            }
            Err(e) => self.messages.error(e.to_string()),
        }
    }

    fn save(&mut self) {
        match self.session.path.clone() {
            Some(p) => self.save_to(&p),
            None => self
                .dialogs
                .ask(Purpose::SavePreset, Some(PathBuf::from("scene.ron"))),
        }
    }

    /// Sets map `which` (0 diffuse, 1 specular, 2 emission) to an image file, if it loads;
    /// otherwise says why and keeps the old map.
    pub fn set_map_file(&mut self, which: usize, path: &Path) {
        let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let map = Map::File(absolute.clone());
        match crate::texels::load_map(&map, None) {
            Ok(_) => {
                let before = self.session.scene.clone();
                let m = &mut self.session.scene.material;
                let slot = match which {
                    0 => &mut m.diffuse_map,
                    1 => &mut m.specular_map,
                    _ => &mut m.emission_map,
                };
                *slot = map;
                self.history.record(&before);
                self.history.settle();
                if let Some(v) = &mut self.viewport {
                    v.renderer.reload_textures();
                    v.request();
                }
                self.thumbs.forget();
                self.messages.info(format!(
                    "{} set to {}",
                    panels::material::MAP_NAMES[which.min(2)],
                    absolute.display()
                ));
            }
            Err(e) => self.messages.error(format!("{e}; the map was not changed")),
        }
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        if let Some(previous) = self.history.undo(&self.session.scene) {
            self.session.scene = previous;
            self.request_render();
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if let Some(next) = self.history.redo(&self.session.scene) {
            self.session.scene = next;
            self.request_render();
        }
    }

    /// Renders and saves a screenshot of the current view with the current settings to
    /// `path` (None: the default folder with a time-stamped name). Returns where it went.
    pub fn export_screenshot(&mut self, path: Option<PathBuf>) -> Option<PathBuf> {
        let scene = self.render_scene();
        let viewport_size = self.viewport.as_ref().and_then(Viewport::size);
        let settings = self.session.screenshot.clone();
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
                self.messages.error(e);
                None
            }
        }
    }

    /// Writes the session file; a failure is reported and changes nothing else.
    fn save_session(&mut self) {
        if let Some(d) = &self.data
            && let Err(e) = d.save_session(&self.session)
        {
            self.messages
                .error(format!("the session could not be saved: {e}"));
        }
    }

    /// Every few edits with unsaved changes, writes the recovery file; once the scene is
    /// saved (or back to saved), removes it.
    fn autosave(&mut self) {
        let Some(d) = &self.data else { return };
        if !self.is_dirty() {
            if self.recovery_written {
                d.remove_recovery();
                self.recovery_written = false;
            }
            self.autosaved_at = self.history.steps();
            return;
        }
        if self.history.steps() >= self.autosaved_at + recovery::AUTOSAVE_EVERY {
            match d.save_recovery(&self.session) {
                Ok(()) => self.recovery_written = true,
                Err(e) => self.messages.error(format!("autosave failed: {e}")),
            }
            self.autosaved_at = self.history.steps();
        }
    }

    /// The recovery file, if the editor keeps one.
    #[must_use]
    pub fn recovery_path(&self) -> Option<PathBuf> {
        self.data.as_ref().map(recovery::DataDir::recovery_path)
    }

    /// Reacts to a lost GPU device: saves the scene to the recovery file at once and moves
    /// rendering to a fresh device.
    fn device_loss(&mut self) {
        let Some(v) = &mut self.viewport else { return };
        let Some((reason, switched)) = v.take_device_loss() else {
            return;
        };
        let saved = match &self.data {
            Some(d) => match d.save_recovery(&self.session) {
                Ok(()) => {
                    self.recovery_written = true;
                    format!("the scene was saved to {}", d.recovery_path().display())
                }
                Err(e) => format!("the recovery file could not be written ({e})"),
            },
            None => "the scene is kept in memory".to_owned(),
        };
        match switched {
            Ok(name) => self.messages.error(format!(
                "The GPU device was lost ({reason}); {saved}. Rendering now continues on {name}."
            )),
            Err(e) => self.messages.error(format!(
                "The GPU device was lost ({reason}) and no new one could be opened ({e}); {saved}."
            )),
        }
        self.update_asset_dir();
    }

    /// Where shaders are reloaded from: `LIGHTLAB_SHADER_DIR`, else the source tree's
    /// `shaders/` when it exists.
    #[must_use]
    pub fn shader_dir() -> Option<PathBuf> {
        std::env::var_os("LIGHTLAB_SHADER_DIR")
            .map(PathBuf::from)
            .or_else(|| Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")))
            .filter(|d| d.join("lighting.wgsl").is_file())
    }

    /// Reloads `lighting.wgsl` from `dir`; a broken shader keeps the last good one and the
    /// error (naming the file) is shown.
    pub fn reload_shaders_from(&mut self, dir: &Path) {
        let path = dir.join("lighting.wgsl");
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) => {
                self.messages
                    .error(format!("{}: cannot read the shader: {e}", path.display()));
                return;
            }
        };
        let scene = self.render_scene();
        let Some(v) = &mut self.viewport else { return };
        match v.reload_shader(text, &scene) {
            Ok(()) => self.messages.info(format!("Reloaded {}", path.display())),
            Err(e) => self.messages.error(format!(
                "{}: {e}; the last good shader stays in use",
                path.display()
            )),
        }
    }

    /// Starts the quick quality report of the current view on a helper thread.
    pub fn start_quality_report(&mut self) {
        let Some(v) = &self.viewport else {
            self.messages
                .error("no renderer: cannot run the quality report");
            return;
        };
        let handles = v.gpu_handles();
        let scene = self.render_scene();
        let dir = self.preset_dir();
        self.quality.start(handles, scene, dir);
    }

    /// Runs `action` now, or asks first when it would discard unsaved changes.
    fn replace(&mut self, action: Replace, ctx: &egui::Context) {
        if self.is_dirty() && !self.allow_close {
            self.confirm = Some(action);
        } else {
            self.do_replace(action, ctx);
        }
    }

    fn do_replace(&mut self, action: Replace, ctx: &egui::Context) {
        match action {
            Replace::New => {
                self.replace_document(preset::default_scene(), None);
                self.messages.info("New scene");
            }
            Replace::Open => self.dialogs.ask(
                Purpose::OpenPreset,
                self.preset_dir().map(|d| d.join("scene.ron")),
            ),
            Replace::OpenPath(p) => self.open_path(&p),
            Replace::Builtin(name) => self.open_builtin(name),
            Replace::Quit => {
                self.allow_close = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    fn chosen(&mut self, chosen: Chosen, ctx: &egui::Context) {
        match chosen.purpose {
            Purpose::OpenPreset => self.do_replace(Replace::OpenPath(chosen.path), ctx),
            Purpose::SavePreset => self.save_to(&chosen.path),
            Purpose::OpenMap(i) => self.set_map_file(i, &chosen.path),
            Purpose::Screenshot => {
                if let Some(dir) = chosen.path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    self.session.screenshot.folder = Some(dir.to_owned());
                }
                self.export_screenshot(Some(chosen.path));
            }
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let typing = ctx.egui_wants_keyboard_input();
        let pressed = |m: Modifiers, k: Key| {
            ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(m, k)))
        };
        let shift_cmd = Modifiers::COMMAND | Modifiers::SHIFT;
        if !typing && (pressed(shift_cmd, Key::Z) || pressed(Modifiers::COMMAND, Key::Y)) {
            self.redo();
        }
        if !typing && pressed(Modifiers::COMMAND, Key::Z) {
            self.undo();
        }
        if pressed(shift_cmd, Key::S) {
            self.dialogs
                .ask(Purpose::SavePreset, self.session.path.clone());
        }
        if pressed(Modifiers::COMMAND, Key::S) {
            self.save();
        }
        if pressed(Modifiers::COMMAND, Key::O) {
            self.replace(Replace::Open, ctx);
        }
        if pressed(Modifiers::COMMAND, Key::N) {
            self.replace(Replace::New, ctx);
        }
        if pressed(Modifiers::NONE, Key::F12) {
            self.export_screenshot(None);
        }
        if pressed(Modifiers::COMMAND, Key::R)
            && let Some(dir) = Self::shader_dir()
        {
            self.reload_shaders_from(&dir);
        }
    }

    fn dropped_files(&mut self, ctx: &egui::Context) {
        let (files, shift) = ctx.input(|i| (i.raw.dropped_files.clone(), i.modifiers.shift));
        for file in files {
            let path = file.path().to_owned();
            if path.as_os_str().is_empty() {
                continue;
            }
            let ext = path
                .extension()
                .map(|e| e.to_string_lossy().to_lowercase())
                .unwrap_or_default();
            match ext.as_str() {
                "ron" => self.replace(Replace::OpenPath(path), ctx),
                "png" | "jpg" | "jpeg" => self.set_map_file(usize::from(shift), &path),
                _ => self.messages.error(format!(
                    "{}: drop a .ron preset or a PNG/JPEG image (Shift: as the specular map)",
                    path.display()
                )),
            }
        }
    }

    fn commands(&mut self, commands: Vec<Command>) {
        for c in commands {
            match c {
                Command::OpenMap(i) => {
                    let dir = self.preset_dir();
                    self.dialogs
                        .ask(Purpose::OpenMap(i), dir.map(|d| d.join("image.png")));
                }
                Command::ResetCamera => {
                    self.session.view = self.session.scene.camera.clone();
                    self.request_render();
                }
                Command::StoreCamera => {
                    let before = self.session.scene.clone();
                    self.session.scene.camera = self.session.view.clone();
                    if self.session.scene != before {
                        self.history.record(&before);
                        self.history.settle();
                    }
                }
            }
        }
    }

    /// Closing the window with unsaved changes asks first.
    fn close_request(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && self.is_dirty() && !self.allow_close {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.confirm = Some(Replace::Quit);
        }
    }
}

impl eframe::App for LightlabApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.close_request(&ctx);
        self.shortcuts(&ctx);
        self.dropped_files(&ctx);
        if let Some(chosen) = self.dialogs.ui(&ctx) {
            self.chosen(chosen, &ctx);
        }

        let before = self.session.scene.clone();
        let view_before = self.session.view.clone();
        let mut edited = before.clone();
        let mut commands = Vec::new();
        let mut replace = Vec::new();

        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui, &mut replace));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        egui::Panel::left("lights")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    panels::lights::ui(ui, &mut edited, &mut self.session.selection);
                });
            });
        let samples: Vec<u32> = self
            .viewport
            .as_ref()
            .map_or_else(|| vec![1], |v| v.renderer.sample_counts().to_vec());
        let dir = self.preset_dir();
        egui::Panel::right("material")
            .resizable(true)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    panels::material::ui(
                        ui,
                        &mut edited,
                        dir.as_deref(),
                        &mut self.thumbs,
                        &mut commands,
                    );
                    ui.separator();
                    panels::render_options::ui(ui, &mut edited, &samples);
                    ui.separator();
                    panels::render_options::camera_ui(
                        ui,
                        &mut self.session.view,
                        &mut self.session.camera,
                        &mut commands,
                    );
                });
            });

        // The one place edits land: undo, unsaved mark, new frame, autosave.
        if edited != before {
            self.history.record(&before);
            self.session.scene = edited;
            self.request_render();
        }
        if !ctx.input(|i| i.pointer.any_down()) {
            self.history.settle();
        }
        self.autosave();
        self.device_loss();
        self.commands(commands);
        for r in replace {
            self.replace(r, &ctx);
        }

        egui::CentralPanel::no_frame().show(ui, |ui| self.viewport_ui(ui, &view_before));

        self.screenshot_window(&ctx);
        if let Some(e) = self.quality.poll(&ctx) {
            self.messages.error(e);
        }
        if self.quality.open && self.quality.ui(&ctx) {
            self.start_quality_report();
        }
        self.messages_window(&ctx);
        self.confirm_window(&ctx);
        self.recovery_window(&ctx);
        let title = self.title();
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    fn save(&mut self, _storage: &mut dyn eframe::Storage) {
        // eframe's storage keeps the UI layout; the session goes to our own atomic file.
        self.save_session();
    }

    fn on_exit(&mut self) {
        self.save_session();
        // A clean exit: nothing to recover next time.
        if let Some(d) = &self.data {
            d.remove_recovery();
        }
    }

    fn auto_save_interval(&self) -> Duration {
        Duration::from_secs(30)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn title_marks_unsaved_changes() {
        let mut app = LightlabApp::with_session(Session::default(), None, Messages::default());
        assert_eq!(app.title(), "lightlab — untitled");
        app.session.scene.background = [1.0, 0.0, 0.0];
        assert!(app.is_dirty());
        assert!(app.title().ends_with("(unsaved)"));
    }

    #[test]
    fn a_broken_preset_keeps_the_scene() {
        let dir = std::env::temp_dir().join(format!("lightlab-app-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let bad = dir.join("bad.ron");
        std::fs::write(&bad, "(camera: (near: -1.0))").expect("write");
        let mut app = LightlabApp::with_session(Session::default(), None, Messages::default());
        app.session.scene.background = [0.3; 3];
        let before = app.scene().clone();
        app.open_path(&bad);
        assert_eq!(app.scene(), &before);
        let m = app.messages().latest().expect("a message");
        assert_eq!(m.level, messages::Level::Error);
        assert!(
            m.text.contains("bad.ron: camera.near: must be > 0, got -1"),
            "{}",
            m.text
        );
    }
}
