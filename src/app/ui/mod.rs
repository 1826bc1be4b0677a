//! The panels and windows: every widget of the editor, the top layer.
//!
//! The side panels (`panels/`: lights, material, rendering, camera), the menu and status
//! bars (`menus.rs`), the windows and prompts (`windows.rs`, `compare_window.rs`, the
//! Quality report in `quality.rs`, the Shader view in `shader_view.rs`), the keyboard
//! shortcuts (`shortcuts.rs`) and the scripted user of the smoke run (`smoke.rs`). They read
//! the editor's state, the viewport and the files, and push actions; what they keep
//! themselves is only what drawing needs (thumbnails, a running report, a cached shader
//! text).

pub mod compare_window;
pub mod dock;
pub mod menus;
pub mod panels;
pub mod quality;
pub mod shader_view;
pub mod shortcuts;
pub mod smoke;
pub mod widgets;
pub mod windows;

use crate::app::action::{Action, Editor, Window};
use crate::app::viewport::Panel;
use panels::material::Thumbnails;

/// The side panels' widths: what they start at and how far the user may drag them.
const LEFT_WIDTH: (f32, f32, f32) = (360.0, 280.0, 560.0);
const RIGHT_WIDTH: (f32, f32, f32) = (320.0, 280.0, 560.0);

/// What the widgets keep between frames.
#[derive(Debug, Default)]
pub struct Ui {
    thumbs: Thumbnails,
    /// The Quality window's report.
    pub quality: quality::Quality,
    /// The Shader window's composition.
    pub shader_view: shader_view::ShaderView,
    /// The smoke run in progress, if any.
    pub smoke: Option<smoke::Smoke>,
    /// Where the viewport and the open tools stand.
    pub layout: dock::Layout,
    /// The window title last sent.
    title: String,
}

impl Ui {
    /// The menu bar, the status bar and the two side panels.
    pub fn side_panels(
        &mut self,
        ui: &mut egui::Ui,
        editor: &Editor,
        viewport: &Panel,
        actions: &mut Vec<Action>,
    ) {
        self.shader_view.prime_font(ui);
        let frame = bare_panel(ui.style());
        egui::Panel::top("menu")
            .frame(frame)
            .show(ui, |ui| menus::menu_ui(ui, editor, actions));
        egui::Panel::bottom("status")
            .frame(frame)
            .show(ui, |ui| menus::status_ui(ui, editor, actions));
        let doc = editor.document();
        let nav = editor.navigation();
        egui::Panel::left("lights")
            .frame(frame)
            .resizable(true)
            .default_size(LEFT_WIDTH.0)
            .size_range(LEFT_WIDTH.1..=LEFT_WIDTH.2)
            .show(ui, |ui| {
                scroll(ui, "lights scroll", |ui| {
                    panels::lights::ui(ui, doc, &nav.view, actions);
                    ui.separator();
                    panels::objects::ui(ui, doc, &nav.view, actions);
                });
            });
        let renderer = viewport.frame.as_ref().map(|v| &v.renderer);
        let light_stats = viewport.frame.as_ref().and_then(|v| v.light.stats.as_ref());
        let samples: Vec<u32> = renderer.map_or_else(|| vec![1], |r| r.sample_counts().to_vec());
        if let Some(r) = renderer {
            self.thumbs.sync(r.texture_generation());
        }
        let thumbs = &mut self.thumbs;
        egui::Panel::right("material")
            .frame(frame)
            .resizable(true)
            .default_size(RIGHT_WIDTH.0)
            .size_range(RIGHT_WIDTH.1..=RIGHT_WIDTH.2)
            .show(ui, |ui| {
                scroll(ui, "material scroll", |ui| {
                    panels::material::ui(
                        ui,
                        doc,
                        editor.material_clipboard(),
                        (thumbs, renderer),
                        actions,
                    );
                    ui.separator();
                    panels::render_options::ui(ui, doc, &samples, actions);
                    panels::light_range::ui(ui, doc, nav.light_range, light_stats, actions);
                    ui.separator();
                    panels::render_options::camera_ui(ui, &nav.view, &nav.control, actions);
                    ui.separator();
                    panels::scene_info::ui(ui, doc, actions);
                });
            });
    }

    /// Every open window and prompt.
    pub fn windows(
        &mut self,
        ctx: &egui::Context,
        editor: &mut Editor,
        viewport: &Panel,
        actions: &mut Vec<Action>,
    ) {
        windows::windows(ctx, &mut self.quality, editor, viewport, actions);
    }

    /// The body of a docked tool's tab (see [`windows::tool`]).
    pub fn tool(
        &mut self,
        ui: &mut egui::Ui,
        tool: Window,
        editor: &Editor,
        viewport: &Panel,
        actions: &mut Vec<Action>,
    ) {
        windows::tool(
            ui,
            tool,
            (&mut self.quality, &mut self.shader_view),
            editor,
            viewport,
            actions,
        );
    }

    /// Names the document (and an unsaved mark) in the window's title, when that changed.
    pub fn title(&mut self, ctx: &egui::Context, editor: &Editor) {
        let title = editor.title();
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    /// Closing the window with unsaved changes asks first (a smoke run closes without).
    pub fn close_request(&self, ctx: &egui::Context, editor: &Editor, actions: &mut Vec<Action>) {
        if ctx.input(|i| i.viewport().close_requested())
            && editor.document().is_dirty()
            && !editor.allow_close()
            && self.smoke.is_none()
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            actions.push(Action::Quit);
        }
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

/// A panel's frame without its fill: the window is cleared to the panel colour
/// ([`clear_color`]), so a panel need not paint its area again. On a software adapter each
/// filled pixel costs the fragment shader; the four panels' fills were a third of the
/// window's cost above the empty window's.
fn bare_panel(style: &egui::Style) -> egui::Frame {
    egui::Frame::side_top_panel(style).fill(egui::Color32::TRANSPARENT)
}

/// The colour the window is cleared to each frame: the panels' fill.
#[must_use]
pub fn clear_color(visuals: &egui::Visuals) -> [f32; 4] {
    visuals.panel_fill.to_normalized_gamma_f32()
}
