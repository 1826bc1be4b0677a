//! The comparison in the editor: taking A, drawing it again for a new view, measuring it
//! against each new B frame, and showing both over the viewport.
//!
//! State lives in [`super::compare::Comparison`] (see it for what A and B are); this is
//! where actions change it and where the viewport draws it. The window that asks for it is
//! [`super::compare_window`].

use super::compare::{self, Comparison, HeldA, Kind, Mode, Source};
use super::files::Purpose;
use super::{Action, LightlabApp};
use crate::scene::{Scene, preset};

/// A frame time as the Compare window shows it: "12.3 ms GPU".
pub(super) fn ms(d: std::time::Duration, gpu: bool) -> String {
    format!(
        "{:.1} ms {}",
        d.as_secs_f64() * 1e3,
        if gpu { "GPU" } else { "wall" }
    )
}

impl LightlabApp {
    /// The comparison (for the tests).
    #[must_use]
    pub const fn comparison(&self) -> &Comparison {
        &self.compare
    }

    /// Takes A from `source`.
    pub(super) fn hold_as_a(&mut self, source: Source) {
        match source {
            Source::Held => self.hold_frame(),
            Source::File(path) => match preset::load(&path) {
                Ok(scene) => {
                    let label = path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned(),
                    );
                    let dir = path.parent().map(std::path::Path::to_owned);
                    self.set_a(label, scene, dir);
                }
                Err(e) => self.messages.error(format!("{e}; A was not changed")),
            },
            Source::Builtin(name) => match preset::builtin(name).map(|b| (b.label, b.scene())) {
                Some((label, Ok(scene))) => self.set_a(format!("{label} (built-in)"), scene, None),
                Some((_, Err(e))) => self.messages.error(e.to_string()),
                None => self
                    .messages
                    .error(format!("there is no built-in preset named {name}")),
            },
            Source::Reference => {
                let Some(size) = self.viewport_size() else {
                    return;
                };
                let scene = self.render_scene();
                self.compare
                    .start_reference(scene, self.doc.asset_dir(), size);
                self.compare.open = true;
            }
            Source::PickFile => {
                let start = self
                    .doc
                    .path()
                    .and_then(std::path::Path::parent)
                    .map(std::path::Path::to_owned)
                    .or_else(|| std::env::current_dir().ok());
                self.ui
                    .dialogs
                    .ask(Purpose::CompareWith, start.map(super::action::folder_text));
            }
        }
    }

    /// The viewport frame's size in pixels, once it has one.
    fn viewport_size(&self) -> Option<(u32, u32)> {
        self.viewport
            .as_ref()
            .and_then(super::viewport::Viewport::size)
    }

    /// Shows `scene` as A (the disk version of the preset, for one).
    pub fn compare_with_scene(&mut self, label: String, scene: Scene) {
        let dir = self.doc.asset_dir();
        self.set_a(label, scene, dir);
    }

    /// The frame on screen becomes A, with the scene it shows.
    fn hold_frame(&mut self) {
        let scene = self.render_scene();
        let dir = self.doc.asset_dir();
        let Some(v) = &self.viewport else { return };
        let image = match v.read_pixels() {
            Ok(i) => i,
            Err(e) => {
                self.messages
                    .error(format!("the frame could not be held: {e}"));
                return;
            }
        };
        if v.showing_reduced() || v.size() != Some(image.dimensions()) {
            // A reduced gesture frame: draw A afresh at full size.
            self.set_a("held frame".into(), scene, dir);
            return;
        }
        let Some(still) = v.still(&image) else {
            self.messages
                .error("the comparison is not available after a device loss");
            return;
        };
        // What the scene costs: a warm frame of it (the frame on screen may be the session's
        // first, which is a cold one).
        let size = image.dimensions();
        let cost = match self.viewport.as_mut().map(|v| v.render_exact(&scene, size)) {
            Some(Ok(f)) => ms(f.median, f.gpu),
            _ => "not measured".to_owned(),
        };
        self.compare.clear();
        self.compare.a = Some(HeldA {
            label: "held frame".into(),
            scene,
            dir,
            kind: Kind::Frame,
            image,
            still,
            cost,
            stale: false,
            edges: None,
        });
        self.compare.open = true;
        self.messages.info("Holding the frame as A");
    }

    /// A becomes `scene`, seen through the current view, drawn now.
    fn set_a(&mut self, label: String, scene: Scene, dir: Option<std::path::PathBuf>) {
        let scene = Scene {
            camera: self.nav.view.clone(),
            ..scene
        };
        self.compare.clear();
        if let Some(a) = self.draw_a(label, scene, dir) {
            // B's cost is then a frame drawn now, not whatever the last one was.
            if let Some(v) = &mut self.viewport {
                v.request();
            }
            self.messages
                .info(format!("Comparing with {} as A", a.label));
            self.compare.a = Some(a);
            self.compare.open = true;
        }
    }

    /// Draws A's frame at the viewport's size; None (with a message) when it cannot.
    fn draw_a(
        &mut self,
        label: String,
        scene: Scene,
        dir: Option<std::path::PathBuf>,
    ) -> Option<HeldA> {
        let v = self.viewport.as_mut()?;
        let size = v.size()?;
        // A's images resolve against A's folder; the live scene's folder comes back after.
        v.renderer.set_asset_dir(dir.clone());
        let frame = v.render_exact(&scene, size);
        v.renderer.set_asset_dir(self.doc.asset_dir());
        let frame = match frame {
            Ok(f) => f,
            Err(e) => {
                self.messages.error(format!("A could not be drawn: {e}"));
                return None;
            }
        };
        let Some(still) = v.still(&frame.image) else {
            self.messages
                .error("the comparison is not available after a device loss");
            return None;
        };
        Some(HeldA {
            label,
            scene,
            dir,
            kind: Kind::Frame,
            cost: ms(frame.median, frame.gpu),
            image: frame.image,
            still,
            stale: false,
            edges: None,
        })
    }

    /// Before the viewport paints: where the live frame shows.
    pub(super) fn compare_clip(&mut self, rect: egui::Rect) {
        let Some(v) = &mut self.viewport else { return };
        let c = &self.compare;
        v.live_clip = if c.a.is_none() {
            None
        } else {
            match c.mode {
                Mode::Split => {
                    let x = rect.left() + c.split * rect.width();
                    Some(egui::Rect::from_min_max(
                        egui::pos2(x, rect.top()),
                        rect.max,
                    ))
                }
                Mode::Toggle => c.showing_a.then_some(egui::Rect::NOTHING),
                Mode::Difference => c
                    .figures
                    .as_ref()
                    .and_then(|f| f.picture.as_ref())
                    .map(|_| egui::Rect::NOTHING),
            }
        };
    }

    /// After the viewport painted: the reference's progress, A redrawn for a new view or
    /// size, and the figures of a new B frame.
    pub(super) fn compare_update(&mut self, ctx: &egui::Context, gesture: bool) {
        if self.compare.progress().is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        if let Some((scene, result, seconds)) = self.compare.poll_reference() {
            self.reference_done(scene, result, seconds);
        }
        if !self.compare.active() {
            // Nothing to redraw or measure (and no scene to copy on every frame).
            return;
        }
        let Some(size) = self.viewport_size() else {
            return;
        };
        if gesture
            || self
                .viewport
                .as_ref()
                .is_some_and(super::viewport::Viewport::showing_reduced)
        {
            return;
        }
        if self
            .compare
            .outdated(&self.nav.view, size, &self.render_scene())
            && let Some(a) = self.compare.a.take()
        {
            match a.kind {
                Kind::Frame => {
                    let scene = Scene {
                        camera: self.nav.view.clone(),
                        ..a.scene
                    };
                    self.compare.a = self.draw_a(a.label, scene, a.dir);
                    self.compare.measured_frame = None;
                }
                Kind::Reference => {
                    // Stale until a reference of the scene and view as they are now is
                    // ready: one is computed as soon as no gesture is going on.
                    self.compare.a = Some(HeldA { stale: true, ..a });
                    if self.compare.progress().is_none() {
                        let live = self.render_scene();
                        self.compare
                            .start_reference(live, self.doc.asset_dir(), size);
                    }
                }
            }
        }
        self.measure();
    }

    fn reference_done(
        &mut self,
        scene: Scene,
        result: Result<compare::ReferenceImage, String>,
        seconds: f64,
    ) {
        let (image, edges) = match result {
            Ok(i) => i,
            Err(e) => {
                self.messages
                    .error(format!("the reference could not be computed: {e}"));
                // Nothing to recompute from: a stale reference would be retried for ever.
                self.compare.clear();
                return;
            }
        };
        let Some(still) = self.viewport.as_ref().and_then(|v| v.still(&image)) else {
            return;
        };
        let n = compare::REFERENCE_SAMPLES;
        let recomputed = self
            .compare
            .a
            .as_ref()
            .is_some_and(|a| a.kind == Kind::Reference);
        if recomputed {
            // The same comparison, brought up to date: its mode and split stay.
            self.compare.figures = None;
            self.compare.measured_frame = None;
        } else {
            self.compare.clear();
        }
        self.compare.a = Some(HeldA {
            label: format!("f64 reference ({n}×{n} rays per pixel)"),
            dir: self.doc.asset_dir(),
            scene,
            kind: Kind::Reference,
            image,
            still,
            cost: format!("{seconds:.1} s CPU"),
            stale: false,
            edges: Some(edges),
        });
        if !recomputed {
            self.messages
                .info("The f64 reference is A: the difference is lightlab's error");
            // B's cost is then a frame drawn now, not whatever the last one was.
            if let Some(v) = &mut self.viewport {
                v.request();
            }
        }
    }

    /// Measures A against a new full-size B frame.
    fn measure(&mut self) {
        let Some(v) = &self.viewport else { return };
        let Some(a) = &self.compare.a else { return };
        if self.compare.measured_frame == Some(v.frames_rendered) {
            return;
        }
        let start = std::time::Instant::now();
        let Ok(b) = v.read_pixels() else { return };
        let Ok(diff) = crate::ab::compare(&a.image, &b) else {
            return;
        };
        let picture = if self.compare.mode == Mode::Difference {
            crate::ab::diff_image(&a.image, &b, diff.legend_top())
                .ok()
                .and_then(|p| v.still(&p))
        } else {
            None
        };
        let interior = a.edges.as_ref().and_then(|edges| {
            crate::ab::compare_where(&a.image, &b, |i| !edges.get(i).copied().unwrap_or(true)).ok()
        });
        let params = crate::ab::differences(&a.scene, &self.render_scene());
        self.compare.figures = Some(compare::Figures {
            diff,
            interior,
            params,
            picture,
            took: start.elapsed(),
        });
        self.compare.measured_frame = Some(v.frames_rendered);
    }

    /// Over the viewport: A, the split line and labels, or the difference and its legend.
    pub(super) fn compare_paint(&self, ui: &egui::Ui, rect: egui::Rect, actions: &mut Vec<Action>) {
        let (Some(a), Some(v)) = (&self.compare.a, &self.viewport) else {
            return;
        };
        let painter = ui.painter();
        let label = |pos: egui::Pos2, align: egui::Align2, text: &str| {
            super::windows::overlay_text(ui, pos, align, text, egui::FontId::proportional(13.0));
        };
        let stale = if a.stale { " (of an earlier view)" } else { "" };
        let top = rect.top() + 52.0;
        match self.compare.mode {
            Mode::Split => {
                let x = rect.left() + self.compare.split * rect.width();
                let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.bottom()));
                v.show_still(painter, rect, left, &a.still);
                let handle = egui::Rect::from_center_size(
                    egui::pos2(x, rect.center().y),
                    egui::vec2(12.0, rect.height()),
                );
                let response = ui
                    .interact(handle, ui.scope_id().with("ab split"), egui::Sense::drag())
                    .on_hover_cursor(egui::CursorIcon::ResizeHorizontal);
                if response.dragged()
                    && let Some(p) = response.interact_pointer_pos()
                {
                    actions.push(Action::SetSplit(
                        ((p.x - rect.left()) / rect.width()).clamp(0.0, 1.0),
                    ));
                }
                let stroke = if response.hovered() || response.dragged() {
                    3.0
                } else {
                    2.0
                };
                painter.line_segment(
                    [egui::pos2(x, rect.top()), egui::pos2(x, rect.bottom())],
                    egui::Stroke::new(stroke, egui::Color32::from_gray(240)),
                );
                // Each label on its side of the line, or inside the viewport where its side
                // is too narrow for it (then a row lower, so the two never overlap).
                let a_text = format!("A · {}{stale}", a.label);
                let width = |t: &str| {
                    painter
                        .layout_no_wrap(
                            t.to_owned(),
                            egui::FontId::proportional(13.0),
                            egui::Color32::WHITE,
                        )
                        .size()
                        .x
                        + 18.0
                };
                if x - width(&a_text) >= rect.left() {
                    label(egui::pos2(x - 8.0, top), egui::Align2::RIGHT_TOP, &a_text);
                } else {
                    label(
                        egui::pos2(rect.left() + 8.0, top + 24.0),
                        egui::Align2::LEFT_TOP,
                        &a_text,
                    );
                }
                if x + width("B · live") <= rect.right() {
                    label(egui::pos2(x + 8.0, top), egui::Align2::LEFT_TOP, "B · live");
                } else {
                    label(
                        egui::pos2(rect.right() - 8.0, top + 24.0),
                        egui::Align2::RIGHT_TOP,
                        "B · live",
                    );
                }
            }
            Mode::Toggle => {
                if self.compare.showing_a {
                    v.show_still(painter, rect, rect, &a.still);
                    label(
                        egui::pos2(rect.left() + 8.0, top),
                        egui::Align2::LEFT_TOP,
                        &format!("A · {}{stale}  (T: show B)", a.label),
                    );
                } else {
                    label(
                        egui::pos2(rect.left() + 8.0, top),
                        egui::Align2::LEFT_TOP,
                        "B · live  (T: show A)",
                    );
                }
            }
            Mode::Difference => {
                if let Some(f) = &self.compare.figures
                    && let Some(p) = &f.picture
                {
                    v.show_still(painter, rect, rect, p);
                    compare::legend::paint(painter, rect, f.diff.legend_top());
                    label(
                        egui::pos2(rect.left() + 8.0, top),
                        egui::Align2::LEFT_TOP,
                        &format!("|A - B| · {}", f.diff.summary()),
                    );
                }
            }
        }
    }
}
