//! The editor: an eframe app around the shared renderer.
//!
//! State is separate from UI. The [`Document`] (scene, origin, saved state, selection, undo)
//! changes only through [`action::Action`]s, which [`LightlabApp::apply`] carries out; the
//! compiler holds every other module to reading it. Each frame: shortcuts, dropped files and
//! dialog answers become actions, the side panels draw the document and add theirs, those are
//! applied, the viewport draws the result, and the windows (prompts, messages, screenshot,
//! quality) add the rest. The view camera is navigation, not an edit: flying around neither
//! marks the file unsaved nor fills the undo stack. Every error a user can cause goes to
//! [`messages`]; nothing panics, and the scene stays.

pub mod action;
pub mod camera_control;
pub mod compare;
mod compare_view;
mod compare_window;
mod composite;
mod files;
pub mod gizmo;
pub mod helpers;
pub mod history;
pub mod legend;
pub mod live;
pub mod messages;
pub mod panels;
pub mod picking;
pub mod quality;
pub mod recovery;
mod screenshot;
pub mod shader_view;
pub mod shortcuts;
pub mod smoke;
pub mod viewport;
pub mod watch;
mod windows;

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::{Deserialize, Serialize};

pub use action::{Action, Decision, Document, Origin};
use camera_control::CameraControl;
pub use files::{Chosen, Purpose};
use messages::Messages;
use panels::lights::Selection;
use panels::material::Thumbnails;
pub use screenshot::{ScreenshotSettings, ScreenshotSize};
use viewport::Viewport;

use crate::scene::preset;
use crate::scene::{Camera, Scene};

/// What survives a restart: written at exit as the document was last saved, and to the
/// recovery file with the unsaved changes.
#[derive(Clone, Debug, Serialize, Deserialize)]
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
            builtin: None,
            camera: CameraControl::default(),
            selection: Selection::default(),
            recent: Vec::new(),
            screenshot: ScreenshotSettings::default(),
        }
    }
}

/// One of the editor's windows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

/// The view: where the user looks from, and how the mouse moves it.
#[derive(Debug)]
struct Navigation {
    view: Camera,
    control: CameraControl,
    /// Draw the selected light's helpers over the viewport (View menu; default on).
    show_helpers: bool,
    /// Draw every light's helpers, not only the selected one's (View menu; default off).
    all_helpers: bool,
}

/// What only the UI needs: open windows, dialogs, prompts, thumbnails.
#[derive(Debug, Default)]
struct UiState {
    thumbs: Thumbnails,
    dialogs: files::Dialogs,
    /// What waits for "discard the unsaved changes?".
    confirm: Option<action::Replace>,
    /// What carries on once a "Save" from that prompt has written the file.
    after_save: Option<action::Replace>,
    windows: Windows,
    title: String,
    recovery_offer: Option<Session>,
}

/// Which of the editor's optional windows are open.
#[derive(Clone, Copy, Debug, Default)]
struct Windows {
    screenshot: bool,
    messages: bool,
}

/// The lightlab editor.
pub struct LightlabApp {
    doc: Document,
    nav: Navigation,
    recent: Vec<PathBuf>,
    screenshot: ScreenshotSettings,
    messages: Messages,
    /// None when eframe runs without wgpu (then only a message is shown).
    viewport: Option<Viewport>,
    ui: UiState,
    /// The user agreed to close (nothing unsaved, or discarded).
    allow_close: bool,
    /// Close the window at the end of this frame.
    close_now: bool,
    /// The last screenshot written (for tests and the status bar).
    pub last_screenshot: Option<PathBuf>,
    /// The gizmo drag in progress.
    gizmo: Option<gizmo::Drag>,
    smoke: Option<smoke::Smoke>,
    /// The Quality window (the quick accuracy/cost report).
    pub quality: quality::Quality,
    /// The Shader window (the WGSL the scene runs).
    pub shader_view: shader_view::ShaderView,
    /// Watched files and what their changes did.
    pub live: live::Live,
    /// The A/B comparison.
    compare: compare::Comparison,
    data: Option<recovery::DataDir>,
    autosaved_at: u64,
    recovery_written: bool,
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
            .field("document", &self.doc.name())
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
        // A smoke run must not take the window size the user last had, nor touch their files;
        // with LIGHTLAB_DATA_DIR the layout lives there too, beside the session.
        persistence_path: std::env::var_os("LIGHTLAB_SMOKE_CAPTURE")
            .map(|_| {
                std::env::temp_dir().join(format!("lightlab-smoke-{}.ron", std::process::id()))
            })
            .or_else(|| {
                std::env::var_os("LIGHTLAB_DATA_DIR").map(|d| PathBuf::from(d).join("app.ron"))
            }),
        wgpu_options: wgpu_options(),
        ..Default::default()
    };
    eframe::run_native(
        "lightlab",
        options,
        Box::new(|cc| Ok(Box::new(LightlabApp::new(cc)))),
    )
}

/// eframe's wgpu setup, asking for timestamp queries where the adapter has them (the
/// viewport times its frames with them; see `render::frame_timer`).
fn wgpu_options() -> eframe::egui_wgpu::WgpuConfiguration {
    use eframe::egui_wgpu::{WgpuConfiguration, WgpuSetup, WgpuSetupCreateNew, wgpu};
    let mut setup = WgpuSetupCreateNew::without_display_handle();
    let egui_descriptor = std::sync::Arc::clone(&setup.device_descriptor);
    setup.device_descriptor = std::sync::Arc::new(move |adapter: &wgpu::Adapter| {
        let mut descriptor = egui_descriptor(adapter);
        descriptor.required_features |= adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        descriptor
    });
    WgpuConfiguration {
        wgpu_setup: WgpuSetup::CreateNew(setup),
        ..Default::default()
    }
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
        let viewport = cc
            .wgpu_render_state
            .as_ref()
            .map(|rs| Viewport::new(rs, &cc.egui_ctx));
        if viewport.is_none() {
            messages.error("lightlab needs eframe's wgpu renderer; the viewport is off.");
        }
        let mut app = Self::with_session(session, viewport, messages);
        let wake = cc.egui_ctx.clone();
        app.live.watch = Some(watch::Watch::new(move || wake.request_repaint()));
        if let Some(native) = options.native_dialogs {
            app.ui.dialogs.use_native = native;
        }
        if let Some(v) = &app.viewport {
            let name = v.adapter_name().to_owned();
            app.messages.info(format!("Rendering on {name}"));
        }
        if let Some(d) = &data {
            match d.load_recovery() {
                Ok(Some(s)) => app.ui.recovery_offer = Some(s),
                Ok(None) => {}
                Err(e) => app.messages.warn(format!(
                    "a recovery file exists but cannot be read ({e}); it was left in place"
                )),
            }
        }
        app.data = data;
        app.check_preset_on_disk();
        // A smoke run can show a point light's editor (for the README's screenshot).
        if let Ok(i) = std::env::var("LIGHTLAB_SMOKE_SELECT_POINT")
            && let Ok(i) = i.parse::<usize>()
            && app.smoke.is_some()
            && i < app.doc.scene().point_lights.len()
        {
            app.apply(Action::Select(Selection::Point(i)));
        }
        app
    }

    fn with_session(session: Session, viewport: Option<Viewport>, messages: Messages) -> Self {
        let origin = action::document::origin_of(session.path, session.builtin.as_deref());
        let doc = Document::restored(session.scene, session.saved, origin, session.selection);
        let mut app = Self {
            doc,
            nav: Navigation {
                view: session.view,
                control: session.camera,
                show_helpers: true,
                all_helpers: false,
            },
            recent: session.recent,
            screenshot: session.screenshot,
            messages,
            viewport,
            ui: UiState {
                dialogs: files::Dialogs::new(),
                ..UiState::default()
            },
            allow_close: false,
            close_now: false,
            last_screenshot: None,
            gizmo: None,
            smoke: smoke::Smoke::from_env(),
            quality: quality::Quality::default(),
            shader_view: shader_view::ShaderView::default(),
            live: live::Live::default(),
            compare: compare::Comparison::new(),
            data: None,
            autosaved_at: 0,
            recovery_written: false,
        };
        app.asset_dir_changed();
        app
    }

    /// The document.
    #[must_use]
    pub const fn document(&self) -> &Document {
        &self.doc
    }

    /// The scene being edited.
    #[must_use]
    pub const fn scene(&self) -> &Scene {
        self.doc.scene()
    }

    /// The view camera (navigation; the preset's camera is the scene's).
    #[must_use]
    pub const fn view(&self) -> &Camera {
        &self.nav.view
    }

    /// The scene as drawn: the document with the view camera.
    #[must_use]
    pub fn render_scene(&self) -> Scene {
        Scene {
            camera: self.nav.view.clone(),
            ..self.doc.scene().clone()
        }
    }

    /// The preset file, if the scene has one.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.doc.path()
    }

    /// Whether there are unsaved changes.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.doc.is_dirty()
    }

    /// The messages shown so far.
    #[must_use]
    pub const fn messages(&self) -> &Messages {
        &self.messages
    }

    /// The viewport (None without wgpu).
    #[must_use]
    pub const fn viewport(&self) -> Option<&Viewport> {
        self.viewport.as_ref()
    }

    /// The viewport, to change (None without wgpu).
    pub const fn viewport_mut(&mut self) -> Option<&mut Viewport> {
        self.viewport.as_mut()
    }

    /// The screenshot settings, to change.
    pub const fn screenshot_settings(&mut self) -> &mut ScreenshotSettings {
        &mut self.screenshot
    }

    /// The window title: the document's name and an unsaved mark.
    #[must_use]
    pub fn title(&self) -> String {
        let mark = if self.is_dirty() { " (unsaved)" } else { "" };
        format!("lightlab — {}{mark}", self.doc.name())
    }

    /// Tells the renderer and thumbnails where relative image paths start now.
    fn asset_dir_changed(&mut self) {
        let dir = self.doc.asset_dir();
        if let Some(v) = &mut self.viewport {
            v.renderer.set_asset_dir(dir);
            v.request();
        }
        self.ui.thumbs.forget();
    }

    /// Writes the session file; a failure is reported and changes nothing else.
    fn save_session(&mut self) {
        if let Some(d) = &self.data
            && let Err(e) = d.save_session(&self.session(false))
        {
            self.messages
                .error(format!("the session could not be saved: {e}"));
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
        let session = self.session(true);
        let saved = match &self.data {
            Some(d) => match d.save_recovery(&session) {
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
        self.asset_dir_changed();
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

    /// Reloads the shader files from `dir`: `lighting.wgsl`, and `globals.wgsl` and
    /// `light_cube.wgsl` where they are there (else the ones in use stay). Every shader a
    /// scene can need must compile (see `render::shader::coverage_keys`); a broken file keeps
    /// the last good shaders, and the error, naming the file, line and column, is shown (and
    /// stays as a banner over the viewport until good shaders replace it). Returns whether
    /// the shaders were replaced.
    pub fn reload_shaders_from(&mut self, dir: &Path) -> bool {
        use crate::render::shader::SourceFile;
        let scene = self.render_scene();
        let Some(v) = &mut self.viewport else {
            return false;
        };
        let mut sources = v.renderer.shader_sources().clone();
        let mut read = Vec::new();
        for file in SourceFile::ALL {
            let path = dir.join(file.name());
            match std::fs::read_to_string(&path) {
                Ok(text) => {
                    *sources.get_mut(file) = text;
                    read.push(file.name());
                }
                Err(e) if file == SourceFile::Lighting => {
                    self.messages
                        .error(format!("{}: cannot read the shader: {e}", path.display()));
                    return false;
                }
                // The others are optional: the one in use stays.
                Err(_) => {}
            }
        }
        match v.reload_shaders(sources, &scene) {
            Ok(()) => {
                self.live.shader_error = None;
                self.messages.info(format!(
                    "Reloaded {} from {}",
                    read.join(", "),
                    dir.display()
                ));
                true
            }
            Err(e) => {
                // "…/shaders/lighting.wgsl:123:9: message": the error names its file.
                let text = match &e {
                    crate::render::RenderError::ShaderSource { .. } => {
                        format!("{}{}{e}", dir.display(), std::path::MAIN_SEPARATOR)
                    }
                    e => format!("{}: {e}", dir.join("lighting.wgsl").display()),
                };
                self.messages
                    .error(format!("{text}; the last good shader stays in use"));
                self.live.shader_error = Some(text);
                false
            }
        }
    }

    /// Starts the quick quality report of the current view on a helper thread, on the device
    /// that renders now (after a device loss, the fallback one).
    pub fn start_quality_report(&mut self) {
        let Some(v) = &self.viewport else {
            self.messages
                .error("no renderer: cannot run the quality report");
            return;
        };
        let handles = v.gpu_handles();
        let scene = self.render_scene();
        let dir = self.doc.asset_dir();
        self.quality.start(handles, scene, dir);
    }

    /// Closing the window with unsaved changes asks first.
    fn close_request(&self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        // A smoke run's edits are its own: it closes without asking.
        if ctx.input(|i| i.viewport().close_requested())
            && self.is_dirty()
            && !self.allow_close
            && self.smoke.is_none()
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            actions.push(Action::Quit);
        }
    }

    /// A smoke run's step: its edit is made before the viewport renders, as a slider's is.
    fn smoke_step(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        if let (Some(smoke), Some(v)) = (&mut self.smoke, &mut self.viewport) {
            let step = smoke.step(
                ctx,
                (v.frames_rendered, v.readings, v.last_frame_time),
                v.size(),
                self.doc.scene(),
            );
            if step.render {
                v.request();
            }
            actions.extend(step.action);
        }
    }

    fn apply_all(&mut self, actions: Vec<Action>) {
        for a in actions {
            self.apply(a);
        }
    }
}

/// Files dropped on the window this frame, as actions.
fn dropped_files(ctx: &egui::Context, actions: &mut Vec<Action>) {
    let (files, shift) = ctx.input(|i| (i.raw.dropped_files.clone(), i.modifiers.shift));
    for file in files {
        let path = file.path().to_owned();
        if !path.as_os_str().is_empty() {
            actions.push(Action::Dropped(path, shift));
        }
    }
}

impl eframe::App for LightlabApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let mut actions = Vec::new();
        self.close_request(&ctx, &mut actions);
        shortcuts::pressed(&ctx, &mut actions);
        dropped_files(&ctx, &mut actions);
        self.watch_files(&ctx, &mut actions);
        if let Some(chosen) = self.ui.dialogs.ui(&ctx) {
            actions.push(Action::Chosen(chosen));
        }
        self.side_panels(ui, &mut actions);
        self.smoke_step(&ctx, &mut actions);
        self.apply_all(actions);
        // A drag or a typed value is one undo step: it ends when the pointer is up and no
        // field is being typed in.
        if !ctx.input(|i| i.pointer.any_down()) && !ctx.text_edit_focused() {
            self.apply(Action::EndGesture);
        }
        self.autosave(false);
        self.device_loss();

        let mut later = Vec::new();
        egui::CentralPanel::no_frame().show(ui, |ui| self.viewport_ui(ui, &mut later));

        self.windows(&ctx, &mut later);
        if !later.is_empty() {
            // Their effect shows on the next frame.
            ctx.request_repaint();
            self.apply_all(later);
        }
        if self.close_now {
            self.close_now = false;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        let title = self.title();
        if title != self.ui.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.ui.title = title;
        }
    }

    fn save(&mut self, _storage: &mut dyn eframe::Storage) {
        // eframe's storage keeps the UI layout; the session goes to our own atomic file, and
        // unsaved work not yet in the recovery file goes there: a crash loses at most the
        // last autosave interval.
        self.save_session();
        self.autosave(true);
    }

    fn on_exit(&mut self) {
        self.save_session();
        // A clean exit: nothing to recover next time.
        if let Some(d) = &self.data {
            d.remove_recovery();
        }
    }

    fn auto_save_interval(&self) -> Duration {
        Duration::from_secs(10)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn app() -> LightlabApp {
        LightlabApp::with_session(Session::default(), None, Messages::default())
    }

    #[test]
    fn title_marks_unsaved_changes_and_names_built_in_presets() {
        let mut app = app();
        assert_eq!(app.title(), "lightlab — untitled");
        let mut scene = app.scene().clone();
        scene.background = [1.0, 0.0, 0.0];
        app.apply(Action::Edit(Box::new(scene)));
        assert!(app.is_dirty());
        assert!(app.title().ends_with("(unsaved)"));
        app.apply(Action::Confirm(Decision::Cancel));
        app.apply(Action::OpenBuiltin("desert"));
        assert_eq!(app.title(), "lightlab — untitled (unsaved)", "asks first");
        app.apply(Action::Confirm(Decision::Discard));
        assert_eq!(app.title(), "lightlab — Desert (built-in)");
        assert_eq!(
            app.messages().latest().map(|m| m.text.as_str()),
            Some("Loaded the built-in preset Desert")
        );
    }

    #[test]
    fn a_preset_changed_while_the_editor_was_closed_is_read_at_start() {
        let dir = std::env::temp_dir().join(format!("lightlab-start-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("scene.ron");
        let mut on_disk = preset::default_scene();
        on_disk.material.shininess = 77.0;
        preset::save(&on_disk, &path).expect("save");
        let session = Session {
            path: Some(path.clone()),
            ..Session::default()
        };
        let mut app = LightlabApp::with_session(session, None, Messages::default());
        assert_eq!(app.scene().material.shininess, 32.0);
        app.check_preset_on_disk();
        assert_eq!(app.scene().material.shininess, 77.0);
        assert!(!app.is_dirty());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_broken_preset_keeps_the_scene() {
        let dir = std::env::temp_dir().join(format!("lightlab-app-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let bad = dir.join("bad.ron");
        std::fs::write(&bad, "(camera: (near: -1.0))").expect("write");
        let mut app = app();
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

    #[test]
    fn undo_restores_the_selection_of_the_step() {
        let mut app = app();
        app.apply(Action::Select(Selection::Point(2)));
        let mut scene = app.scene().clone();
        scene.point_lights[2].colors.diffuse = [3.0; 3];
        app.apply(Action::Edit(Box::new(scene)));
        app.apply(Action::EndGesture);
        app.apply(Action::Select(Selection::Spot(0)));
        app.apply(Action::Undo);
        assert_eq!(app.document().selection(), Selection::Point(2));
        assert_eq!(app.scene().point_lights[2].colors.diffuse, [0.8; 3]);
        app.apply(Action::Redo);
        assert_eq!(app.scene().point_lights[2].colors.diffuse, [3.0; 3]);
    }

    #[test]
    fn redo_and_undo_bring_back_the_selection_of_their_step() {
        let mut app = app();
        app.apply(Action::Select(Selection::Point(0)));
        let mut scene = app.scene().clone();
        scene.point_lights[0].colors.diffuse = [2.0; 3];
        app.apply(Action::Edit(Box::new(scene)));
        app.apply(Action::EndGesture);
        app.apply(Action::Select(Selection::Point(2)));
        app.apply(Action::Undo);
        assert_eq!(app.document().selection(), Selection::Point(0));
        app.apply(Action::Select(Selection::Sun));
        app.apply(Action::Redo);
        assert_eq!(app.document().selection(), Selection::Point(0));
        app.apply(Action::Select(Selection::Point(3)));
        app.apply(Action::Undo);
        assert_eq!(app.document().selection(), Selection::Point(0));
    }

    #[test]
    fn an_edit_undone_by_hand_leaves_no_undo_step() {
        let mut app = app();
        let original = app.scene().clone();
        let mut scene = original.clone();
        scene.point_lights[0].name.push('X');
        app.apply(Action::Edit(Box::new(scene)));
        app.apply(Action::Edit(Box::new(original)));
        app.apply(Action::EndGesture);
        assert!(!app.document().can_undo());
        assert!(!app.is_dirty());
    }

    #[test]
    fn copies_are_named_after_their_light() {
        let mut app = app();
        app.apply(Action::Select(Selection::Point(1)));
        app.apply(Action::DuplicateLight);
        app.apply(Action::Select(Selection::Point(1)));
        app.apply(Action::DuplicateLight);
        let names: Vec<&str> = app.scene().point_lights[1..4]
            .iter()
            .map(|l| l.name.as_str())
            .collect();
        assert_eq!(
            names,
            [
                "Point light 1",
                "Point light 1 copy 2",
                "Point light 1 copy"
            ]
        );
    }

    #[test]
    fn the_session_never_selects_a_light_only_the_unsaved_scene_has() {
        let mut app = app();
        app.apply(Action::AddPointLight);
        assert_eq!(app.document().selection(), Selection::Point(4));
        assert_eq!(app.session(false).selection, Selection::Sun);
        assert_eq!(app.session(true).selection, Selection::Point(4));
    }

    #[test]
    fn a_removed_light_comes_back_with_its_selection_in_one_undo() {
        let mut app = app();
        app.apply(Action::Select(Selection::Point(1)));
        app.apply(Action::RemoveLight);
        assert_eq!(app.scene().point_lights.len(), 3);
        app.apply(Action::Undo);
        assert_eq!(app.scene().point_lights.len(), 4);
        assert_eq!(app.document().selection(), Selection::Point(1));
        assert!(!app.is_dirty());
    }

    #[test]
    fn detaching_the_flashlight_keeps_the_pose_it_had_on_the_camera() {
        let mut app = app();
        let mut view = app.view().clone();
        view.position = [1.0, 2.0, 5.0];
        view.yaw_deg = -60.0;
        app.apply(Action::SetView(Box::new(view.clone())));
        app.apply(Action::AttachToCamera {
            spot: 0,
            attached: false,
        });
        let spot = &app.scene().spot_lights[0];
        assert!(!spot.attach_to_camera);
        assert_eq!(spot.position, [1.0, 2.0, 5.0]);
        let front = view.front().to_array();
        for (d, f) in spot.direction.iter().zip(front) {
            assert!((d - f).abs() < 1e-6, "{:?}", spot.direction);
        }
        app.apply(Action::Undo);
        assert!(app.scene().spot_lights[0].attach_to_camera);
    }
}
