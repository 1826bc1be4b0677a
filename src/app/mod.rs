//! The editor: an eframe app around the shared renderer, in five layers that import
//! downwards only (see `ARCHITECTURE.md`):
//!
//! 1. [`document`]: the scene being edited, its selection and undo history, the light
//!    list's operations (no egui, nothing else of the editor);
//! 2. [`action`]: [`Action`] and `Editor::apply`, the one way the editor's state changes;
//! 3. [`viewport`]: the frame, what is drawn over it, the gizmo, the camera and the A/B view;
//! 4. [`files`]: dialogs, watching and the live reload, session and recovery files,
//!    screenshots;
//! 5. [`ui`]: the panels, menus and windows.
//!
//! This module wires them and holds no feature of its own. Each frame: the shortcuts, the
//! files (dialogs, drops, watched files) and the side panels push actions, which are
//! applied; the viewport takes its input (gizmo, camera, picking), which is applied too,
//! then draws; the windows push the rest, applied for the next frame. An action's
//! [`action::Effect`]s go to the layer that owns them, and what they answer is applied in
//! turn.

pub mod action;
pub mod document;
pub mod files;
pub mod ui;
pub mod viewport;

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::Duration;

pub use action::{
    Action, CameraMode, Decision, Editor, Effect, MouseScheme, Session, ViewFrom, Window,
};
pub use document::{Document, LightId, Origin, Selection};
use viewport::Viewport;

use crate::scene::{Camera, MapSlot, Scene};

/// The lightlab editor.
pub struct LightlabApp {
    editor: Editor,
    viewport: viewport::Panel,
    files: files::Files,
    ui: ui::Ui,
    /// Close the window at the end of this frame.
    close_now: bool,
}

/// How the editor starts.
#[derive(Clone, Debug, Default)]
pub struct AppOptions {
    /// Where the session and recovery files live (None: nowhere, nothing persists).
    pub data_dir: Option<PathBuf>,
    /// Native file dialogs (true), the path field (false), or decide by the desktop (None).
    pub native_dialogs: Option<bool>,
    /// Draw every pipeline first on a private device (true; see `render::device::warmer`), never
    /// (false), or where the adapter is a CPU device (None).
    pub warm_pipelines: Option<bool>,
    /// Refine the idle viewport with this many jittered frames (None: 64, see
    /// `render::passes::accumulate`; 0: never).
    pub refine_samples: Option<u32>,
}

impl std::fmt::Debug for LightlabApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LightlabApp")
            .field("document", &self.editor.document().name())
            .finish_non_exhaustive()
    }
}

/// Runs the editor window (`cargo run --release`).
pub fn run() -> eframe::Result<()> {
    // LIGHTLAB_SMOKE_WINDOW=WxH sizes the window for measurements (see `ui::smoke`).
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
/// viewport times its frames with them; see `render::tools::frame_timer`).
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
        let data_dir = if ui::smoke::Smoke::from_env().is_some() {
            None
        } else {
            files::DataDir::from_env().map(|d| d.0)
        };
        Self::with_options(
            cc,
            AppOptions {
                data_dir,
                native_dialogs: None,
                // `LIGHTLAB_WARM_PIPELINES=0` turns the warmer off (to measure what it buys),
                // `=1` on for any adapter.
                warm_pipelines: std::env::var("LIGHTLAB_WARM_PIPELINES")
                    .ok()
                    .map(|v| v != "0"),
                // `LIGHTLAB_REFINE=N` refines with N frames (0: not at all).
                refine_samples: std::env::var("LIGHTLAB_REFINE")
                    .ok()
                    .and_then(|v| v.parse().ok()),
            },
        )
    }

    /// The editor with explicit options (tests use their own data folder and the path field).
    #[must_use]
    pub fn with_options(cc: &eframe::CreationContext<'_>, options: AppOptions) -> Self {
        let files = files::Files::new(options.data_dir.map(files::DataDir));
        let mut messages = action::Messages::default();
        let (session, recovery) = files.load_session(&mut messages);
        // An adapter that cannot view Rgba8Unorm as sRGB (wgpu's GL backend) draws blank
        // frames: no viewport, and a message saying why.
        let blind = cc
            .wgpu_render_state
            .as_ref()
            .filter(|rs| !crate::render::device::gpu::views_formats(&rs.adapter))
            .map(|rs| crate::render::device::gpu::describe(&rs.adapter.get_info()));
        let frame = cc
            .wgpu_render_state
            .as_ref()
            .filter(|_| blind.is_none())
            .map(|rs| {
                let mut v = Viewport::new(rs, &cc.egui_ctx, options.warm_pipelines);
                v.refine_samples = options
                    .refine_samples
                    .unwrap_or(
                        crate::render::passes::accumulate::GRID
                            * crate::render::passes::accumulate::GRID,
                    )
                    .min(
                        crate::render::passes::accumulate::GRID
                            * crate::render::passes::accumulate::GRID,
                    );
                v
            });
        let mut app = Self::assemble(Editor::restored(session), frame, files);
        app.viewport.off_because = blind
            .as_ref()
            .map(|_| "this adapter cannot draw lightlab's frames: see Messages".to_owned());
        for m in messages.all() {
            app.editor.messages.push(m.level, m.text.clone());
        }
        // The window's thread never waits for a model file: it loads in the background and
        // the object shows once it is there.
        crate::models::never_wait_on_this_thread();
        let wake = cc.egui_ctx.clone();
        crate::models::on_loaded(move || wake.request_repaint());
        let wake = cc.egui_ctx.clone();
        app.files.live.watch = Some(files::watch::Watch::new(move || wake.request_repaint()));
        app.apply(Action::UseNativeDialogs(
            options
                .native_dialogs
                .unwrap_or_else(files::portal_available),
        ));
        match &app.viewport.frame {
            Some(v) => {
                let name = v.adapter_name().to_owned();
                app.editor.messages.info(format!("Rendering on {name}"));
            }
            None => app.editor.messages.error(blind.map_or_else(
                || "lightlab needs eframe's wgpu renderer; the viewport is off.".to_owned(),
                |name| {
                    format!(
                        "{name} cannot view a texture in another format (wgpu's VIEW_FORMATS), \
                         which lightlab's frames need; the viewport is off. A Vulkan driver \
                         can (on Linux without a GPU: apt-get install mesa-vulkan-drivers)."
                    )
                },
            )),
        }
        if let Some(r) = recovery {
            app.apply(Action::OfferRecovery(Box::new(r)));
        }
        if let Some(a) = files::live::check_preset_on_disk(&mut app.editor) {
            app.apply(a);
        }
        app.ui.smoke = ui::smoke::Smoke::from_env();
        // The tools where the last session left them (a smoke run starts from the viewport
        // alone).
        if app.ui.smoke.is_none() {
            app.ui.layout = ui::dock::Layout::load(cc.storage);
            for a in app.ui.layout.opening() {
                app.apply(a);
            }
        }
        // A smoke run can show a point light's editor (for the README's screenshot).
        if let Ok(i) = std::env::var("LIGHTLAB_SMOKE_SELECT_POINT")
            && let Ok(i) = i.parse::<usize>()
            && app.ui.smoke.is_some()
        {
            app.apply(Action::Select(LightId::Point(i).into()));
        }
        app
    }

    /// The layers around `editor`, without a window (`frame`: the viewport's, if any).
    #[must_use]
    pub fn assemble(editor: Editor, frame: Option<Viewport>, files: files::Files) -> Self {
        let mut app = Self {
            editor,
            viewport: viewport::Panel::new(frame),
            files,
            ui: ui::Ui::default(),
            close_now: false,
        };
        app.apply_effect_now(Effect::AssetDirChanged);
        app
    }

    /// The editor's state.
    #[must_use]
    pub const fn editor(&self) -> &Editor {
        &self.editor
    }

    /// The document.
    #[must_use]
    pub const fn document(&self) -> &Document {
        self.editor.document()
    }

    /// The scene being edited.
    #[must_use]
    pub const fn scene(&self) -> &Scene {
        self.editor.scene()
    }

    /// The view camera (navigation; the preset's camera is the scene's).
    #[must_use]
    pub const fn view(&self) -> &Camera {
        &self.editor.navigation().view
    }

    /// The scene as drawn: the document with the view camera.
    #[must_use]
    pub fn render_scene(&self) -> Scene {
        self.editor.render_scene()
    }

    /// The preset file, if the scene has one.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.editor.document().path()
    }

    /// Whether there are unsaved changes.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.editor.document().is_dirty()
    }

    /// The messages shown so far.
    #[must_use]
    pub const fn messages(&self) -> &action::Messages {
        &self.editor.messages
    }

    /// The window title: the document's name and an unsaved mark.
    #[must_use]
    pub fn title(&self) -> String {
        self.editor.title()
    }

    /// The viewport's frame (None without wgpu).
    #[must_use]
    pub const fn viewport(&self) -> Option<&Viewport> {
        self.viewport.frame.as_ref()
    }

    /// The viewport's frame, to change (None without wgpu).
    pub const fn viewport_mut(&mut self) -> Option<&mut Viewport> {
        self.viewport.frame.as_mut()
    }

    /// The A/B comparison.
    #[must_use]
    pub const fn comparison(&self) -> &viewport::Comparison {
        &self.viewport.compare
    }

    /// The Quality window's report.
    #[must_use]
    pub const fn quality(&self) -> &ui::quality::Quality {
        &self.ui.quality
    }

    /// Watched files and what their changes did.
    #[must_use]
    pub const fn live(&self) -> &files::Live {
        &self.files.live
    }

    /// The last screenshot written.
    #[must_use]
    pub fn last_screenshot(&self) -> Option<&Path> {
        self.files.last_screenshot.as_deref()
    }

    /// The recovery file, if the editor keeps one.
    #[must_use]
    pub fn recovery_path(&self) -> Option<PathBuf> {
        self.files.recovery_path()
    }

    /// The files the scene uses now: its preset, its image files, the shader files.
    #[must_use]
    pub fn watched_files(&self) -> Vec<(PathBuf, action::Kind)> {
        files::watched_files(&self.editor)
    }

    /// Opens a preset file (asking first when there are unsaved changes); on failure the
    /// message names file, line, column or field, and the current scene stays.
    pub fn open_path(&mut self, path: &Path) {
        self.apply(Action::OpenPath(path.to_owned()));
    }

    /// Saves to `path`; on failure the old file is untouched and the scene stays unsaved.
    pub fn save_to(&mut self, path: &Path) {
        self.apply(Action::SaveTo(path.to_owned()));
    }

    /// Sets a map of the edited material to an image file, if it loads; otherwise says why
    /// and keeps the old map.
    pub fn set_map_file(&mut self, slot: MapSlot, path: &Path) {
        let m = self.editor.document().edited_material();
        self.apply(Action::SetMapFile(m, slot, path.to_owned()));
    }

    /// Renders and saves a screenshot with the current settings to `path` (None: the
    /// default folder, time-stamped), as F12 does; returns where it went.
    pub fn export_screenshot(&mut self, path: Option<PathBuf>) -> Option<PathBuf> {
        self.files
            .export_screenshot(path, &mut self.editor, self.viewport.frame.as_mut())
    }

    /// Reloads the shader files from `dir` (see `files::Live::reload_shaders_from`).
    pub fn reload_shaders_from(&mut self, dir: &Path) -> bool {
        self.viewport.frame.as_mut().is_some_and(|v| {
            self.files
                .live
                .reload_shaders_from(dir, &mut self.editor, v)
        })
    }

    /// Carries out one action, and every action its effects lead to.
    pub fn apply(&mut self, action: Action) {
        let mut queue = VecDeque::from([action]);
        while let Some(action) = queue.pop_front() {
            for effect in self.editor.apply(action) {
                queue.extend(self.carry_out(effect));
            }
        }
    }

    /// Carries out an effect that no action made (a device loss), and what it answers.
    fn apply_effect_now(&mut self, effect: Effect) {
        for a in self.carry_out(effect) {
            self.apply(a);
        }
    }

    fn apply_all(&mut self, actions: Vec<Action>) {
        for a in actions {
            self.apply(a);
        }
    }

    /// Hands an effect to the layer that owns it; returns the actions it answers with.
    fn carry_out(&mut self, effect: Effect) -> Vec<Action> {
        let editor = &mut self.editor;
        let frame = self.viewport.frame.as_mut();
        match effect {
            Effect::AssetDirChanged => {
                if let Some(v) = frame {
                    v.asset_dir_changed(editor.document().asset_dir());
                }
            }
            Effect::TextureFileSet(path) => {
                if let Some(v) = frame {
                    v.texture_file_set(&path);
                }
            }
            Effect::AskPath(purpose, start) => {
                self.files
                    .dialogs
                    .ask(purpose, start, editor.native_dialogs());
            }
            Effect::Close => self.close_now = true,
            Effect::ForgetRecovery => self.files.forget_recovery(),
            Effect::ExportScreenshot(path) => {
                self.files.export_screenshot(path, editor, frame);
            }
            Effect::ReloadShaders => self.files.reload_shaders(editor, frame),
            Effect::RunQualityReport => match frame {
                Some(v) => self.ui.quality.start(
                    v.gpu_handles(),
                    editor.render_scene(),
                    editor.document().asset_dir(),
                ),
                None => editor
                    .messages
                    .error("no renderer: cannot run the quality report"),
            },
            Effect::CancelQualityReport => self.ui.quality.cancel(),
            Effect::WatchFiles(on) => return self.files.live.watch_files(on, editor, frame),
            Effect::FileChanged(change) => {
                return self
                    .files
                    .live
                    .file_changed(&change, editor, frame)
                    .into_iter()
                    .collect();
            }
            Effect::WaitForFrame { since, what } => {
                if let Some(v) = frame {
                    self.files.live.wait_for_frame(v, since, &what);
                }
            }
            Effect::Compare(command) => return self.viewport.compare_command(command, editor),
        }
        Vec::new()
    }

    /// Stops every helper thread and waits for those on the GPU: the quality report, the f64
    /// reference, the pipeline builder, the file watcher. Called before the device and the
    /// window go: no driver work may still run for a thread while the device is destroyed
    /// and the process exits.
    pub fn stop_helpers(&mut self) {
        self.ui.quality.cancel();
        self.viewport.compare.clear();
        if let Some(v) = &self.viewport.frame {
            v.renderer.resources().stop_background();
        }
        self.files.live.watch = None;
    }

    /// A lost GPU device: the scene goes to the recovery file and rendering moves on.
    fn device_loss(&mut self) {
        let Some((reason, switched)) = self
            .viewport
            .frame
            .as_mut()
            .and_then(Viewport::take_device_loss)
        else {
            return;
        };
        self.files.device_lost(&mut self.editor, &reason, switched);
        self.apply_effect_now(Effect::AssetDirChanged);
    }

    /// The viewport's tab: its input (applied at once: the view or light the pointer moved
    /// is drawn in this very frame), then the frame and what goes over it (`overlays`);
    /// what the drawing asks for goes to `later`.
    fn viewport_tab(&mut self, ui: &mut egui::Ui, overlays: bool, later: &mut Vec<Action>) {
        let mut moved = Vec::new();
        let input = self.viewport.input(ui, &self.editor, &mut moved);
        self.apply_all(moved);
        let in_gesture = self
            .ui
            .smoke
            .as_ref()
            .is_some_and(ui::smoke::Smoke::in_gesture);
        let banner = self.files.live.shader_error.clone();
        self.viewport.paint(
            ui,
            &input,
            &mut self.editor,
            (banner.as_deref(), overlays),
            in_gesture,
            later,
        );
    }

    /// A smoke run's step: its edit is made before the viewport renders, as a slider's is.
    fn smoke_step(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        if let (Some(smoke), Some(v)) = (&mut self.ui.smoke, &mut self.viewport.frame) {
            let stats = ui::smoke::FrameStats {
                rendered: v.frames_rendered,
                readings: v.readings,
                last: v.last_frame_time,
                size: v.size(),
                idle: v.renderer.background_idle() && !v.priming.busy && !v.priming.waiting,
            };
            let step = smoke.step(ctx, stats, &self.editor);
            if step.render {
                v.request();
            }
            v.refine_held = step.hold_refinement;
            actions.extend(step.actions);
        }
    }
}

/// The dock's tabs: the viewport, and each tool's body.
struct Tabs<'a> {
    app: &'a mut LightlabApp,
    /// Draw the overlays over the viewport (a smoke run may measure without).
    overlays: bool,
    /// What the tabs ask for, applied after the frame.
    later: &'a mut Vec<Action>,
}

impl egui_dock::TabViewer for Tabs<'_> {
    type Tab = ui::dock::Tab;

    fn id(&mut self, tab: &mut Self::Tab) -> egui::Id {
        egui::Id::unique(("tab", *tab))
    }

    fn title(&mut self, tab: &mut Self::Tab) -> egui::WidgetText {
        ui::dock::tab_title(*tab).into()
    }

    fn ui(&mut self, ui: &mut egui::Ui, tab: &mut Self::Tab) {
        let app = &mut *self.app;
        match *tab {
            ui::dock::Tab::Viewport => app.viewport_tab(ui, self.overlays, self.later),
            ui::dock::Tab::Tool(tool) => {
                app.ui
                    .tool(ui, tool, &app.editor, &app.viewport, self.later);
            }
        }
    }

    fn is_closeable(&self, tab: &Self::Tab) -> bool {
        *tab != ui::dock::Tab::Viewport
    }

    fn on_close(&mut self, tab: &mut Self::Tab) -> egui_dock::tab_viewer::OnCloseResponse {
        if let ui::dock::Tab::Tool(tool) = *tab {
            // Closing the Compare tab ends the comparison, as the menu's close does.
            self.later.push(Action::Show(tool, false));
        }
        egui_dock::tab_viewer::OnCloseResponse::Close
    }

    fn allowed_in_windows(&self, tab: &mut Self::Tab) -> bool {
        *tab != ui::dock::Tab::Viewport
    }

    fn clear_background(&self, tab: &Self::Tab) -> bool {
        // The viewport paints all of its area (the window is cleared to the panel colour).
        *tab != ui::dock::Tab::Viewport
    }

    fn scroll_bars(&self, tab: &Self::Tab) -> [bool; 2] {
        [false, *tab != ui::dock::Tab::Viewport]
    }
}

impl eframe::App for LightlabApp {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        ui::clear_color(visuals)
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        // What this frame draws: everything, unless a smoke run measures a part alone.
        let parts = self
            .ui
            .smoke
            .as_ref()
            .map_or(ui::smoke::Parts::ALL, ui::smoke::Smoke::parts);
        let mut actions = Vec::new();
        self.ui.close_request(&ctx, &self.editor, &mut actions);
        ui::shortcuts::pressed(&ctx, &mut actions);
        self.files.poll(&ctx, &mut self.editor, &mut actions);
        if parts.panels {
            self.ui
                .side_panels(ui, &self.editor, &self.viewport, &mut actions);
        }
        actions.extend(
            ui::widgets::take_notices(&ctx)
                .into_iter()
                .map(Action::Notice),
        );
        self.smoke_step(&ctx, &mut actions);
        self.apply_all(actions);
        // A drag, a typed value or a keyboard grab is one undo step: it ends when the
        // pointer is up, no field is being typed in and no grab is on.
        if !ctx.input(|i| i.pointer.any_down())
            && !ctx.text_edit_focused()
            && !self.viewport.grabbing()
        {
            self.apply(Action::EndGesture);
        }
        self.files.autosave(&mut self.editor, false);
        if let Some(due) = self.files.autosave_due_in() {
            ctx.request_repaint_after(due);
        }
        self.device_loss();

        let mut later = Vec::new();
        // The dock changes its arrangement while it shows; the viewport tab changes the rest.
        let mut layout = std::mem::take(&mut self.ui.layout);
        layout.sync(self.editor.windows());
        egui::CentralPanel::no_frame().show(ui, |ui| {
            if parts.viewport {
                let mut tabs = Tabs {
                    app: self,
                    overlays: parts.overlays,
                    later: &mut later,
                };
                ui::dock::show(ui, &mut layout, &mut tabs);
            }
        });
        self.ui.layout = layout;
        self.files
            .live
            .note_latency(self.viewport.frame.as_ref(), &mut self.editor);
        self.ui
            .windows(&ctx, &mut self.editor, &self.viewport, &mut later);
        if !later.is_empty() {
            // Their effect shows on the next frame.
            ctx.request_repaint();
            self.apply_all(later);
        }
        if std::mem::take(&mut self.close_now) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        self.ui.title(&ctx, &self.editor);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        // eframe's storage keeps the UI layout (the panels', the dock's); the session goes to
        // our own atomic file, and
        // unsaved work not yet in the recovery file goes there: a crash loses at most the
        // last autosave interval.
        self.ui.layout.save(storage);
        self.files.save_session(&mut self.editor);
        self.files.autosave(&mut self.editor, true);
    }

    fn on_exit(&mut self) {
        self.files.save_session(&mut self.editor);
        // A clean exit: nothing to recover next time.
        self.files.forget_recovery();
        self.stop_helpers();
    }

    fn auto_save_interval(&self) -> Duration {
        Duration::from_secs(10)
    }
}
