//! The comparison in the viewport: taking A, drawing it again for a new view, measuring it
//! against each new B frame, and showing both over the viewport.
//!
//! State lives in [`super::compare::Comparison`] (see it for what A and B are); this is
//! where the comparison's commands (`action::CompareCommand`) change it and where the
//! viewport draws it. The window that asks for it is the UI's (`ui::compare_window`).

use super::compare::{self, Comparison, HeldA, Kind, ReferenceError};
use super::frame::Viewport;
use crate::app::action::{Action, CompareCommand, Editor, Mode, Source};
use crate::scene::{Scene, preset};

/// The split line's handle on screen (width, height in points).
pub const SPLIT_HANDLE: (f32, f32) = (18.0, 44.0);

/// A frame time as the Compare window shows it: "12.3 ms GPU".
#[must_use]
pub fn ms(d: std::time::Duration, gpu: bool) -> String {
    format!(
        "{:.1} ms {}",
        d.as_secs_f64() * 1e3,
        if gpu { "GPU" } else { "wall" }
    )
}

/// The frame the comparison draws A with and shows it beside (None without wgpu).
type Frame = Option<Viewport>;

impl Comparison {
    /// Carries out a command of the comparison; the document changes only through the
    /// actions returned.
    pub fn command(
        &mut self,
        command: CompareCommand,
        frame: &mut Frame,
        editor: &mut Editor,
    ) -> Vec<Action> {
        match command {
            CompareCommand::Take(source) => self.hold_as_a(source, frame, editor),
            CompareCommand::WithScene {
                label,
                scene,
                from_disk,
            } => {
                let dir = editor.document().asset_dir();
                self.set_a(label, *scene.clone(), dir, frame, editor);
                if self.active()
                    && let Some(path) = from_disk
                {
                    // The Compare window then offers to take it.
                    self.from_disk = Some((path, scene));
                }
            }
            CompareCommand::Clear => {
                if self.active() || self.progress().is_some() {
                    editor.messages.info("Stopped comparing");
                }
                self.clear();
            }
            CompareCommand::CancelReference => {
                if self.progress().is_some() {
                    editor.messages.info("Stopped computing the f64 reference");
                }
                self.cancel_reference();
            }
            CompareCommand::Mode(mode) => {
                self.mode = mode;
                // The difference picture is made with the figures.
                self.measured_frame = None;
            }
            CompareCommand::Toggle if self.active() => {
                self.mode = Mode::Toggle;
                self.showing_a = !self.showing_a;
            }
            CompareCommand::Toggle => editor
                .messages
                .info("Nothing to toggle: hold a frame as A first (Compare…)"),
            CompareCommand::TakeDisk => {
                if let Some((path, scene)) = self.from_disk.take() {
                    self.clear();
                    return vec![Action::ReloadFromDisk(path, scene)];
                }
            }
            CompareCommand::Split(x) => self.split = x.clamp(0.0, 1.0),
        }
        Vec::new()
    }

    /// Takes A from `source`.
    fn hold_as_a(&mut self, source: Source, frame: &mut Frame, editor: &mut Editor) {
        match source {
            Source::Held => self.hold_frame(frame, editor),
            Source::File(path) => match preset::load(&path) {
                Ok(scene) => {
                    let label = path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned(),
                    );
                    let dir = path.parent().map(std::path::Path::to_owned);
                    self.set_a(label, scene, dir, frame, editor);
                }
                Err(e) => editor.messages.error(format!("{e}; A was not changed")),
            },
            Source::Builtin(name) => match preset::builtin(name).map(|b| (b.label, b.scene())) {
                Some((label, Ok(scene))) => {
                    self.set_a(format!("{label} (built-in)"), scene, None, frame, editor);
                }
                Some((_, Err(e))) => editor.messages.error(e.to_string()),
                None => editor
                    .messages
                    .error(format!("there is no built-in preset named {name}")),
            },
            Source::Reference => {
                let Some(size) = frame.as_ref().and_then(Viewport::size) else {
                    return;
                };
                self.start_reference(editor.render_scene(), editor.document().asset_dir(), size);
            }
            // The action layer asks for the file; its answer comes back as `File`.
            Source::PickFile => {}
        }
    }

    /// The frame on screen becomes A, with the scene it shows.
    fn hold_frame(&mut self, frame: &mut Frame, editor: &mut Editor) {
        let scene = editor.render_scene();
        let dir = editor.document().asset_dir();
        let Some(v) = frame else { return };
        let image = match v.read_pixels() {
            Ok(i) => i,
            Err(e) => {
                editor
                    .messages
                    .error(format!("the frame could not be held: {e}"));
                return;
            }
        };
        if v.showing_reduced() || v.size() != Some(image.dimensions()) {
            // A reduced gesture frame: draw A afresh at full size.
            self.set_a("held frame".into(), scene, dir, frame, editor);
            return;
        }
        let Some(still) = v.still(&image) else {
            editor
                .messages
                .error("the comparison is not available after a device loss");
            return;
        };
        // What the scene costs: a warm frame of it (the frame on screen may be the session's
        // first, which is a cold one).
        let cost = match v.render_exact(&scene, image.dimensions(), dir.clone()) {
            Ok(f) => ms(f.median, f.gpu),
            Err(_) => "not measured".to_owned(),
        };
        self.make_way_for_a();
        self.a = Some(HeldA {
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
        editor.messages.info("Holding the frame as A");
    }

    /// A becomes `scene`, seen through the current view, drawn now.
    fn set_a(
        &mut self,
        label: String,
        scene: Scene,
        dir: Option<std::path::PathBuf>,
        frame: &mut Frame,
        editor: &mut Editor,
    ) {
        let scene = Scene {
            camera: editor.navigation().view.clone(),
            ..scene
        };
        self.make_way_for_a();
        if let Some(a) = Self::draw_a(label, scene, dir, frame, editor) {
            // B's cost is then a frame drawn now, not whatever the last one was.
            if let Some(v) = frame {
                v.request();
            }
            editor
                .messages
                .info(format!("Comparing with {} as A", a.label));
            self.a = Some(a);
        }
    }

    /// Draws A's frame at the viewport's size; None (with a message) when it cannot.
    fn draw_a(
        label: String,
        scene: Scene,
        dir: Option<std::path::PathBuf>,
        frame: &mut Frame,
        editor: &mut Editor,
    ) -> Option<HeldA> {
        let v = frame.as_mut()?;
        let size = v.size()?;
        // A's images resolve against A's folder.
        let frame = match v.render_exact(&scene, size, dir.clone()) {
            Ok(f) => f,
            Err(e) => {
                editor.messages.error(format!("A could not be drawn: {e}"));
                return None;
            }
        };
        let Some(still) = v.still(&frame.image) else {
            editor
                .messages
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
    pub fn clip(&self, frame: &mut Frame, rect: egui::Rect) {
        let Some(v) = frame else { return };
        let c = self;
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
    pub fn update(
        &mut self,
        ctx: &egui::Context,
        frame: &mut Frame,
        editor: &mut Editor,
        gesture: bool,
    ) {
        if self.progress().is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        if let Some((scene, result, seconds)) = self.poll_reference() {
            self.reference_done(scene, result, seconds, frame, editor);
            // The Compare tab may have been drawn before this, this frame.
            ctx.request_repaint();
        }
        let Some(v) = frame.as_ref() else { return };
        let Some(size) = v.size() else { return };
        if gesture || v.showing_reduced() {
            return;
        }
        // The viewport changed size under a reference being computed (the Compare tab that
        // opened with it took part of the height, or the window was resized): it starts
        // again at the size it will be shown at.
        if let Some((computing, scene)) = self.computing_size()
            && computing != size
        {
            let scene = scene.clone();
            self.start_reference(scene, editor.document().asset_dir(), size);
        }
        if !self.active() {
            // Nothing to redraw or measure (and no scene to copy on every frame).
            return;
        }
        let live = editor.render_scene();
        if self.outdated(&live.camera, size, &live)
            && let Some(a) = self.a.take()
        {
            match a.kind {
                Kind::Frame => {
                    let scene = Scene {
                        camera: live.camera.clone(),
                        ..a.scene
                    };
                    self.a = Self::draw_a(a.label, scene, a.dir, frame, editor);
                    self.measured_frame = None;
                }
                Kind::Reference => {
                    // Stale until a reference of the scene and view as they are now is
                    // ready: one is computed as soon as no gesture is going on (unless the
                    // user cancelled the one for exactly this scene).
                    self.a = Some(HeldA { stale: true, ..a });
                    if self.progress().is_none() && self.cancelled.as_ref() != Some(&live) {
                        self.start_reference(live.clone(), editor.document().asset_dir(), size);
                    }
                }
            }
        }
        self.measure(frame.as_ref(), &live);
    }

    fn reference_done(
        &mut self,
        scene: Scene,
        result: Result<compare::ReferenceImage, ReferenceError>,
        seconds: f64,
        frame: &mut Frame,
        editor: &mut Editor,
    ) {
        let (image, edges) = match result {
            Ok(i) => i,
            Err(e) => {
                editor
                    .messages
                    .error(format!("the reference could not be computed: {e}"));
                // Nothing to recompute from: a stale reference would be retried for ever.
                self.clear();
                return;
            }
        };
        let Some(still) = frame.as_ref().and_then(|v| v.still(&image)) else {
            return;
        };
        let n = compare::REFERENCE_SAMPLES;
        let recomputed = self.a.as_ref().is_some_and(|a| a.kind == Kind::Reference);
        if recomputed {
            // The same comparison, brought up to date: its mode and split stay.
            self.figures = None;
            self.measured_frame = None;
        } else {
            self.make_way_for_a();
        }
        self.a = Some(HeldA {
            label: format!("f64 reference ({n}×{n} rays per pixel)"),
            dir: editor.document().asset_dir(),
            scene,
            kind: Kind::Reference,
            image,
            still,
            cost: format!("{seconds:.1} s CPU"),
            stale: false,
            edges: Some(edges),
        });
        if !recomputed {
            editor
                .messages
                .info("The f64 reference is A: the difference is lightlab's error");
            // B's cost is then a frame drawn now, not whatever the last one was.
            if let Some(v) = frame {
                v.request();
            }
        }
    }

    /// Measures A against a new full-size B frame of `live`.
    fn measure(&mut self, frame: Option<&Viewport>, live: &Scene) {
        let Some(v) = frame else { return };
        let Some(a) = &self.a else { return };
        if self.measured_frame == Some(v.frames_rendered) {
            return;
        }
        let start = std::time::Instant::now();
        let measured = v
            .read_pixels()
            .map_err(|e| format!("B could not be read back ({e})"))
            .and_then(|b| {
                crate::ab::compare(&a.image, &b)
                    .map(|diff| (b, diff))
                    .map_err(|e| format!("A and B could not be compared ({e})"))
            });
        let (b, diff) = match measured {
            Ok(m) => m,
            Err(why) => {
                // Once per frame: the figures on screen say they are older.
                self.unmeasured = Some(why);
                self.measured_frame = Some(v.frames_rendered);
                return;
            }
        };
        self.unmeasured = None;
        let picture = if self.mode == Mode::Difference {
            crate::ab::diff_image(&a.image, &b, diff.legend_top())
                .ok()
                .and_then(|p| v.still(&p))
        } else {
            None
        };
        let interior = a.edges.as_ref().and_then(|edges| {
            crate::ab::compare_where(&a.image, &b, |i| !edges.get(i).copied().unwrap_or(true)).ok()
        });
        let params = crate::ab::differences(&a.scene, live);
        self.figures = Some(compare::Figures {
            diff,
            interior,
            params,
            picture,
            took: start.elapsed(),
        });
        self.measured_frame = Some(v.frames_rendered);
    }

    /// Where the split line over `rect` grabs the pointer (the line 12 points wide along its
    /// length and its handle, a pill at mid-height), and the handle; None when no split is
    /// shown. A press there belongs to the line, never to a light's icon or the camera under
    /// it.
    #[must_use]
    pub fn split_grip(&self, rect: egui::Rect) -> Option<(egui::Rect, egui::Rect)> {
        if self.a.is_none() || self.mode != Mode::Split {
            return None;
        }
        let x = rect.left() + self.split * rect.width();
        let line = egui::Rect::from_center_size(
            egui::pos2(x, rect.center().y),
            egui::vec2(12.0, rect.height()),
        );
        let pill = egui::Rect::from_center_size(
            egui::pos2(x, rect.center().y),
            egui::vec2(SPLIT_HANDLE.0, SPLIT_HANDLE.1),
        );
        Some((line.union(pill), pill))
    }

    /// The split line with its handle: dragging either moves it by the pointer's motion.
    fn split_line(&self, ui: &egui::Ui, rect: egui::Rect, actions: &mut Vec<Action>) {
        let Some((grip, pill)) = self.split_grip(rect) else {
            return;
        };
        let x = grip.center().x;
        let painter = ui.painter();
        // The id is the same every frame, so a drag stays on the line however far it moves.
        let response = ui
            .interact(grip, egui::Id::unique("ab split"), egui::Sense::drag())
            .on_hover_cursor(egui::CursorIcon::ResizeHorizontal);
        response.widget_info(|| {
            egui::WidgetInfo::labeled(egui::accesskit::Role::Splitter, true, "A | B split")
        });
        // Where the pointer is, less where on the line it pressed (a press beside the
        // line's centre does not make it jump); the same for every pass of a frame.
        let grip = response.id.with("grip");
        if response.drag_started()
            && let Some(p) = ui.input(|i| i.pointer.press_origin())
        {
            ui.ctx().data_mut(|d| d.insert_temp(grip, p.x - x));
        }
        if response.dragged()
            && let Some(p) = response.interact_pointer_pos()
        {
            let offset = ui.ctx().data(|d| d.get_temp::<f32>(grip)).unwrap_or(0.0);
            let split = ((p.x - offset - rect.left()) / rect.width().max(1.0)).clamp(0.0, 1.0);
            if split != self.split {
                actions.push(Action::SetSplit(split));
            }
        }
        let hot = response.hovered() || response.dragged();
        painter.line_segment(
            [egui::pos2(x, rect.top()), egui::pos2(x, rect.bottom())],
            egui::Stroke::new(if hot { 3.0 } else { 2.0 }, egui::Color32::from_gray(240)),
        );
        painter.rect_filled(
            pill,
            7.0,
            egui::Color32::from_gray(if hot { 250 } else { 225 }),
        );
        for side in [-1.0_f32, 1.0] {
            // Two small arrows: it moves sideways.
            let tip = pill.center() + egui::vec2(side * 5.0, 0.0);
            let back = tip - egui::vec2(side * 4.0, 0.0);
            painter.add(egui::Shape::convex_polygon(
                vec![
                    tip,
                    back + egui::vec2(0.0, -4.0),
                    back + egui::vec2(0.0, 4.0),
                ],
                egui::Color32::from_gray(40),
                egui::Stroke::NONE,
            ));
        }
    }

    /// Over the viewport: A, the split line (with its handle) and labels, or the difference
    /// and its legend.
    pub fn paint(&self, ui: &egui::Ui, v: &Viewport, rect: egui::Rect, actions: &mut Vec<Action>) {
        let Some(a) = &self.a else {
            return;
        };
        let painter = ui.painter();
        let label = |pos: egui::Pos2, align: egui::Align2, text: &str| {
            super::overlay::text(ui, pos, align, text, egui::FontId::proportional(13.0));
        };
        let stale = if a.stale { " (of an earlier view)" } else { "" };
        let top = rect.top() + 52.0;
        match self.mode {
            Mode::Split => {
                let x = rect.left() + self.split * rect.width();
                let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.bottom()));
                v.show_still(painter, rect, left, &a.still);
                self.split_line(ui, rect, actions);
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
                if self.showing_a {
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
                if let Some(f) = &self.figures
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
