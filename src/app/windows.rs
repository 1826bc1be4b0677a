//! The editor's frame, drawn: menus, status bar, side panels, the viewport area and the
//! windows (screenshot, messages, quality, the discard and recovery prompts).
//!
//! Everything here reads the document and pushes [`Action`]s; what it may change itself is
//! UI state only (which window is open, the screenshot settings, the view while navigating).

use super::action::{Action, Decision, Origin};
use super::messages::Level;
use super::panels;
use super::panels::lights::Selection;
use super::shortcuts;
use super::viewport::Viewport;
use super::{LightlabApp, Window, camera_control};
use crate::scene::preset::BUILTIN_PRESETS;

/// The side panels' widths: what they start at and how far the user may drag them.
const LEFT_WIDTH: (f32, f32, f32) = (360.0, 280.0, 560.0);
const RIGHT_WIDTH: (f32, f32, f32) = (320.0, 280.0, 560.0);

impl LightlabApp {
    /// The menu bar, the status bar and the two side panels.
    pub(super) fn side_panels(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui, actions));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        let doc = &self.doc;
        let nav = &self.nav;
        egui::Panel::left("lights")
            .resizable(true)
            .default_size(LEFT_WIDTH.0)
            .size_range(LEFT_WIDTH.1..=LEFT_WIDTH.2)
            .show(ui, |ui| {
                scroll(ui, "lights scroll", |ui| {
                    panels::lights::ui(ui, doc, &nav.view, actions);
                });
            });
        let samples: Vec<u32> = self
            .viewport
            .as_ref()
            .map_or_else(|| vec![1], |v| v.renderer.sample_counts().to_vec());
        let thumbs = &mut self.ui.thumbs;
        egui::Panel::right("material")
            .resizable(true)
            .default_size(RIGHT_WIDTH.0)
            .size_range(RIGHT_WIDTH.1..=RIGHT_WIDTH.2)
            .show(ui, |ui| {
                scroll(ui, "material scroll", |ui| {
                    panels::material::ui(ui, doc, thumbs, actions);
                    ui.separator();
                    panels::render_options::ui(ui, doc, &samples, actions);
                    ui.separator();
                    panels::render_options::camera_ui(ui, &nav.view, &nav.control, actions);
                });
            });
    }

    fn menu_ui(&self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                let item =
                    |ui: &mut egui::Ui, actions: &mut Vec<Action>, text, shortcut, action| {
                        if ui.add(shortcuts::button(ui, text, shortcut)).clicked() {
                            actions.push(action);
                        }
                    };
                item(ui, actions, "New", &shortcuts::NEW, Action::New);
                item(ui, actions, "Open…", &shortcuts::OPEN, Action::Open);
                ui.menu_button("Open recent", |ui| {
                    if self.recent.is_empty() {
                        ui.label("(none yet)");
                    }
                    for p in &self.recent {
                        if ui.button(p.display().to_string()).clicked() {
                            actions.push(Action::OpenPath(p.clone()));
                        }
                    }
                });
                item(ui, actions, "Save", &shortcuts::SAVE, Action::Save);
                item(ui, actions, "Save As…", &shortcuts::SAVE_AS, Action::SaveAs);
                ui.separator();
                item(
                    ui,
                    actions,
                    "Export screenshot…",
                    &shortcuts::SCREENSHOT,
                    Action::Show(Window::Screenshot),
                );
                let mut native = self.ui.dialogs.use_native;
                if ui
                    .checkbox(&mut native, "Use system file dialogs")
                    .changed()
                {
                    actions.push(Action::UseNativeDialogs(native));
                }
                ui.separator();
                item(ui, actions, "Quit", &shortcuts::QUIT, Action::Quit);
            });
            ui.menu_button("Edit", |ui| {
                let undo = shortcuts::button(ui, "Undo", &shortcuts::UNDO);
                if ui.add_enabled(self.doc.can_undo(), undo).clicked() {
                    actions.push(Action::Undo);
                }
                let redo = shortcuts::button(ui, "Redo", &shortcuts::REDO);
                if ui.add_enabled(self.doc.can_redo(), redo).clicked() {
                    actions.push(Action::Redo);
                }
            });
            ui.menu_button("Presets", |ui| {
                for p in &BUILTIN_PRESETS {
                    let current =
                        matches!(self.doc.origin(), Origin::Builtin(b) if b.name == p.name);
                    if ui.selectable_label(current, p.label).clicked() {
                        actions.push(Action::OpenBuiltin(p.name));
                        ui.close();
                    }
                }
            });
            ui.menu_button("View", |ui| self.view_menu(ui, actions));
            ui.separator();
            if ui
                .button("Screenshot…")
                .on_hover_text(format!(
                    "{} exports at once",
                    ui.ctx().format_shortcut(&shortcuts::SCREENSHOT)
                ))
                .clicked()
            {
                actions.push(Action::Show(Window::Screenshot));
            }
            if ui
                .button("Quality…")
                .on_hover_text(
                    "What each rendering configuration costs and how far it is from exact",
                )
                .clicked()
            {
                actions.push(Action::Show(Window::Quality));
            }
            if ui
                .button("Compare…")
                .on_hover_text(
                    "A/B: a held frame, a preset or the f64 reference beside the live frame",
                )
                .clicked()
            {
                actions.push(Action::Show(Window::Compare));
            }
            if ui
                .button("Shader…")
                .on_hover_text("The WGSL this scene runs, and what it leaves out")
                .clicked()
            {
                actions.push(Action::Show(Window::Shader));
            }
        });
    }

    fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if ui
                .button(format!("Messages ({})", self.messages.all().len()))
                .clicked()
            {
                self.ui.windows.messages = !self.ui.windows.messages;
            }
            if let Some(m) = self.messages.latest() {
                let first = m.text.lines().next().unwrap_or_default();
                let more = m.text.lines().count() > 1;
                let text = if more {
                    format!("{first} (+ more, see Messages)")
                } else {
                    first.to_owned()
                };
                ui.add(
                    egui::Label::new(egui::RichText::new(text).color(color(ui, m.level)))
                        .truncate(),
                )
                .on_hover_text(&m.text);
            }
        });
    }

    /// The viewport: navigation, the frame, its overlay.
    /// The View menu: shader reload, helpers, windows.
    fn view_menu(&self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let dir = Self::shader_dir();
        let reload = shortcuts::button(ui, "Reload shaders", &shortcuts::RELOAD_SHADERS);
        if ui
            .add_enabled(dir.is_some(), reload)
            .on_disabled_hover_text("Set LIGHTLAB_SHADER_DIR to a folder with lighting.wgsl")
            .clicked()
        {
            actions.push(Action::ReloadShaders);
        }
        let mut helpers = self.nav.show_helpers;
        if ui
            .checkbox(&mut helpers, "Light helpers")
            .on_hover_text(
                "The selected light's reach (a point light's rated-range sphere, a \
                 spotlight's cones) and its gizmo; never in screenshots",
            )
            .changed()
        {
            actions.push(Action::ShowHelpers(helpers));
        }
        let mut all = self.nav.all_helpers;
        if ui
            .add_enabled(
                self.nav.show_helpers,
                egui::Checkbox::new(&mut all, "…of every light"),
            )
            .on_hover_text(
                "Every point light's sphere and spotlight's cones, not only the selected one's",
            )
            .changed()
        {
            actions.push(Action::ShowAllHelpers(all));
        }
        let mut watching = self.live.enabled;
        if ui
            .checkbox(&mut watching, "Watch files")
            .on_hover_text(
                "Follow saves of the preset, its images and the shader made in another editor",
            )
            .changed()
        {
            actions.push(Action::WatchFiles(watching));
        }
        if ui.button("Quality…").clicked() {
            actions.push(Action::Show(Window::Quality));
        }
        if ui.button("Messages…").clicked() {
            actions.push(Action::Show(Window::Messages));
        }
    }

    pub(super) fn viewport_ui(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        // A drag on a gizmo handle moves the light, not the camera.
        let moving_light = self.gizmo_input(rect, &response, actions);
        let animating = !moving_light && self.nav.control.update(&mut self.nav.view, &response).1;
        if animating {
            ui.ctx().request_repaint();
        }
        let scene = self.render_scene();
        pick(&scene, rect, &response, actions);
        if self.viewport.is_none() {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "no wgpu renderer",
                egui::FontId::proportional(18.0),
                egui::Color32::LIGHT_RED,
            );
            return;
        }
        self.compare_clip(rect);
        let Some(v) = &mut self.viewport else { return };
        let gesture = animating
            || response.dragged()
            || ui.input(|i| i.pointer.any_down())
            || self
                .smoke
                .as_ref()
                .is_some_and(super::smoke::Smoke::in_gesture);
        if let Some(e) = v.paint(ui, rect, &scene, gesture) {
            self.messages.error(e.to_string());
        }
        for problem in v.renderer.take_texture_problems() {
            self.messages.warn(problem);
        }
        self.note_latency();
        self.compare_update(ui.ctx(), gesture);
        self.compare_paint(ui, rect, actions);
        self.shader_banner(ui.painter(), rect);
        let Some(v) = &self.viewport else { return };
        let view = super::picking::View {
            camera: &scene.camera,
            rect,
        };
        if self.nav.show_helpers {
            let selected = self.doc.selection();
            let others = (0..scene.point_lights.len())
                .map(Selection::Point)
                .chain((0..scene.spot_lights.len()).map(Selection::Spot))
                .filter(|s| self.nav.all_helpers && *s != selected)
                .filter(|s| match *s {
                    Selection::Point(i) => scene.point_lights[i].enabled,
                    Selection::Spot(i) => scene.spot_lights[i].enabled,
                    Selection::Sun => false,
                });
            for light in others.chain([selected]) {
                super::helpers::paint(ui.painter(), &view, &scene, light);
            }
        }
        super::legend::paint(ui.painter(), rect, &scene);
        if self.nav.show_helpers
            && let Some(t) = super::gizmo::target(&view, &scene, self.doc.selection())
        {
            super::gizmo::paint(ui.painter(), &view, &t, self.gizmo.map(|d| d.axis));
        }
        let info = overlay_info(v, v.renderer.supported_samples(scene.render.msaa));
        overlay_text(
            ui,
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            &info,
            egui::FontId::monospace(13.0),
        );
        let hint = match self.nav.control.mode {
            camera_control::CameraMode::Fly => {
                "click, then W A S D Q E to fly · right-drag to look · wheel zooms"
            }
            camera_control::CameraMode::Orbit => {
                "drag to orbit · Shift+drag or middle-drag to pan · wheel dollies"
            }
        };
        overlay_text(
            ui,
            rect.left_bottom() + egui::vec2(8.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            hint,
            egui::FontId::proportional(13.0),
        );
    }

    /// The windows and prompts.
    pub(super) fn windows(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        self.screenshot_window(ctx, actions);
        if let Some(e) = self.quality.poll(ctx) {
            self.messages.error(e);
        }
        if self.quality.open && self.quality.ui(ctx) {
            actions.push(Action::RunQualityReport);
        }
        self.messages_window(ctx);
        if self.shader_view.open
            && let Some(v) = &self.viewport
        {
            // The key does not depend on the camera: the document's scene, uncopied.
            let scene = self.doc.scene();
            let key = v.renderer.shader_key(scene);
            let samples = v.renderer.supported_samples(scene.render.msaa);
            let target = format!("{:?} output, MSAA {samples}", scene.render.output);
            self.shader_view
                .ui(ctx, key, v.renderer.shader_sources(), &target);
        }
        self.compare_window(ctx, actions);
        self.confirm_window(ctx, actions);
        self.disk_prompt_ui(ctx, actions);
        self.recovery_window(ctx, actions);
    }

    fn recovery_window(&self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        let Some(offer) = &self.ui.recovery_offer else {
            return;
        };
        let name = offer.path.as_ref().map_or_else(
            || "an untitled scene".to_owned(),
            |p| p.display().to_string(),
        );
        egui::Modal::new(egui::Id::unique("recover")).show(ctx, |ui| {
            ui.heading("Recover unsaved changes?");
            ui.label(format!(
                "lightlab did not close cleanly last time. Unsaved changes to {name} were kept."
            ));
            ui.horizontal(|ui| {
                if ui.button("Recover").clicked() {
                    actions.push(Action::Recover(true));
                }
                if ui.button("Discard them").clicked() {
                    actions.push(Action::Recover(false));
                }
            });
        });
    }

    fn messages_window(&mut self, ctx: &egui::Context) {
        let mut open = self.ui.windows.messages;
        egui::Window::new("Messages")
            .open(&mut open)
            .default_pos(below_menu(ctx))
            .pivot(egui::Align2::CENTER_TOP)
            .default_width(560.0)
            .show(ctx, |ui| {
                egui::ScrollArea::vertical()
                    .max_height(320.0)
                    .show(ui, |ui| {
                        egui::Grid::new("messages")
                            .num_columns(2)
                            .striped(true)
                            .show(ui, |ui| {
                                for m in self.messages.all().iter().rev() {
                                    let word = match m.level {
                                        Level::Info => "info",
                                        Level::Warning => "warning",
                                        Level::Error => "error",
                                    };
                                    ui.colored_label(color(ui, m.level), word);
                                    ui.add(egui::Label::new(&m.text).wrap());
                                    ui.end_row();
                                }
                            });
                    });
            });
        self.ui.windows.messages = open;
    }

    fn confirm_window(&self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        if self.ui.confirm.is_none() {
            return;
        }
        egui::Modal::new(egui::Id::unique("discard changes")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!("Discard the changes to {}?", self.doc.name()));
            ui.horizontal(|ui| {
                for (text, decision) in [
                    ("Save", Decision::Save),
                    ("Discard changes", Decision::Discard),
                    ("Cancel", Decision::Cancel),
                ] {
                    if ui.button(text).clicked() {
                        actions.push(Action::Confirm(decision));
                    }
                }
            });
        });
    }

    fn screenshot_window(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        if !self.ui.windows.screenshot {
            return;
        }
        let mut open = true;
        let viewport_size = self.viewport.as_ref().and_then(Viewport::size);
        let settings = &mut self.screenshot;
        egui::Window::new("Export screenshot")
            .open(&mut open)
            .default_pos(below_menu(ctx))
            .pivot(egui::Align2::CENTER_TOP)
            .resizable(false)
            .show(ctx, |ui| {
                settings.ui(ui, viewport_size);
                ui.horizontal(|ui| {
                    if ui.button("Export").clicked() {
                        actions.push(Action::ExportScreenshot(None));
                    }
                    if ui.button("Export as…").clicked() {
                        actions.push(Action::ExportScreenshotAs);
                    }
                });
                panels::note(
                    ui,
                    &format!("Default file: {}", settings.default_path().display()),
                );
            });
        self.ui.windows.screenshot = open;
    }
}

/// A panel's content in a scroll area that fills it: taller content scrolls, and nothing
/// inside can widen the panel (a vertical-only area would grow to its widest row, and the
/// panel with it, for good).
fn scroll(ui: &mut egui::Ui, id: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::ScrollArea::both()
        .id_salt(id)
        .auto_shrink([false, false])
        .show(ui, |ui| {
            ui.set_max_width(ui.available_width());
            add(ui);
        });
}

/// Where windows first open: centred, below the menu bar (never over it).
pub(super) fn below_menu(ctx: &egui::Context) -> egui::Pos2 {
    ctx.content_rect().center_top() + egui::vec2(0.0, 60.0)
}

/// The colour of a message level.
fn color(ui: &egui::Ui, level: Level) -> egui::Color32 {
    match level {
        Level::Info => ui.visuals().text_color(),
        Level::Warning => egui::Color32::from_rgb(230, 180, 60),
        Level::Error => egui::Color32::from_rgb(240, 90, 80),
    }
}

/// Text over the viewport on a dark backing, readable on any background.
pub(super) fn overlay_text(
    ui: &egui::Ui,
    pos: egui::Pos2,
    align: egui::Align2,
    text: &str,
    font: egui::FontId,
) {
    if text.is_empty() {
        return;
    }
    let painter = ui.painter();
    let galley = painter.layout_no_wrap(text.to_owned(), font, egui::Color32::from_gray(235));
    let rect = align.anchor_size(pos, galley.size());
    painter.rect_filled(
        rect.expand2(egui::vec2(5.0, 2.0)),
        3.0,
        egui::Color32::from_black_alpha(170),
    );
    painter.galley(rect.min, galley, egui::Color32::from_gray(235));
}

/// A click on a light's cube selects it; hovering one shows its name.
fn pick(
    scene: &crate::scene::Scene,
    rect: egui::Rect,
    response: &egui::Response,
    actions: &mut Vec<Action>,
) {
    let view = super::picking::View {
        camera: &scene.camera,
        rect,
    };
    if response.clicked()
        && let Some(pos) = response.interact_pointer_pos()
        && let Some(light) = view.light_at(scene, pos)
    {
        actions.push(Action::Select(light));
    }
    if let Some(pos) = response.hover_pos()
        && !response.dragged()
        && let Some(light) = view.light_at(scene, pos)
    {
        let name = match light {
            Selection::Point(i) => &scene.point_lights[i].name,
            Selection::Spot(i) => &scene.spot_lights[i].name,
            Selection::Sun => return,
        };
        response.clone().on_hover_text_at_pointer(name.as_str());
    }
}

/// The overlay's figures: updates per second, the scene's cost (GPU time where the device
/// has timestamps), the window's frame time, the size and MSAA.
fn overlay_info(v: &super::viewport::Viewport, samples: u32) -> String {
    let Some((w, h)) = v.size() else {
        return String::new();
    };
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let mut parts = vec![format!("{} updates/s", v.rates.updates_per_second())];
    if let Some(t) = v.last_frame_time {
        let what = if v.has_timestamps() { "GPU" } else { "wall" };
        parts.push(format!("scene {:.1} ms {what}", ms(t)));
    }
    if let Some(t) = v.rates.window_frame {
        parts.push(format!("window {:.0} ms", ms(t)));
    }
    if v.showing_reduced() {
        parts.push(format!("{w}×{h} (reduced while dragging)"));
    } else {
        parts.push(format!("{w}×{h}  ·  MSAA {samples}"));
    }
    parts.join("  ·  ")
}
