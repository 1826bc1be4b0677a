//! A/B comparison in the viewport: a held frame (or a preset, or the f64 reference) beside
//! the live one.
//!
//! "Hold as A" keeps the frame on screen and the scene it shows. A is then drawn again from
//! its scene whenever the view or the viewport's size changes (so orbiting keeps A and B
//! aligned); a reference A is computed on a helper thread, marked stale when the view or
//! the scene changes, and computed again once no gesture is going on (so the difference
//! stays lightlab's error, live). The viewport shows A and the live frame B side by side with a draggable split
//! line, or one of them (T toggles), or their difference in false colour with its legend
//! ([`crate::ab`], the same figures `lightlab diff` prints). The figures are measured when a
//! new full-size B frame is drawn and no gesture is going on (B is read back then).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::Instant;

use image::RgbaImage;

use super::frame::Still;
use crate::ab::{Difference, FrameDiff};
use crate::app::action::Mode;
use crate::scene::{Camera, Scene};
use crate::texels::TextureError;

/// What A is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A frame the renderer draws from A's scene.
    Frame,
    /// The f64 reference of a scene.
    Reference,
}

/// A: its scene, its frame and what the frame cost.
pub struct HeldA {
    /// "held frame", "desert (built-in)", "f64 reference".
    pub label: String,
    /// The scene A shows (its camera is the view it was drawn with).
    pub scene: Scene,
    /// Its preset's folder, for relative image paths.
    pub dir: Option<PathBuf>,
    /// A frame or a reference.
    pub kind: Kind,
    /// The frame, as shown.
    pub image: RgbaImage,
    /// The frame on the GPU, for the viewport.
    pub still: Still,
    /// What the frame cost: "12.3 ms GPU" or "8.1 s CPU (f64, 2×2 rays)".
    pub cost: String,
    /// The reference was computed for another view or size.
    pub stale: bool,
    /// For a reference: the pixels where its rays hit more than one surface (there MSAA
    /// and supersampling differ by design), so the figures can leave them out too.
    pub edges: Option<Vec<bool>>,
}

/// A finished reference frame: its image and edge mask.
pub type ReferenceImage = (RgbaImage, Vec<bool>);

/// Why the reference could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// A map of the scene could not be read.
    #[error(transparent)]
    Texture(#[from] TextureError),
    /// The helper thread ended without an answer.
    #[error("the reference thread stopped")]
    Stopped,
}

/// A reference frame being computed.
struct Job {
    rows: Arc<AtomicUsize>,
    /// Set to stop the helper thread (it checks before each row).
    cancel: Arc<AtomicBool>,
    height: u32,
    /// The frame's size (the viewport's when it started).
    size: (u32, u32),
    scene: Scene,
    started: Instant,
    answer: Receiver<Result<ReferenceImage, TextureError>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for Job {
    /// Stops the helper thread and waits for it (the rows in progress: milliseconds).
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The figures of the last comparison.
pub struct Figures {
    /// How far A and B are apart.
    pub diff: FrameDiff,
    /// The same without the reference's edge pixels (a reference A only).
    pub interior: Option<FrameDiff>,
    /// The parameters that differ between A's scene and B's.
    pub params: Vec<Difference>,
    /// The difference picture (in difference mode).
    pub picture: Option<Still>,
    /// What measuring cost: reading B back, the figures, the picture and the list.
    pub took: std::time::Duration,
}

/// The comparison's state.
#[derive(Default)]
pub struct Comparison {
    /// A, once held.
    pub a: Option<HeldA>,
    /// How A and B are shown.
    pub mode: Mode,
    /// Where the split line is, as a fraction of the viewport's width.
    pub split: f32,
    /// In toggle mode: A is shown (else B).
    pub showing_a: bool,
    /// The last figures.
    pub figures: Option<Figures>,
    /// The B frame count the figures are of.
    pub measured_frame: Option<u64>,
    /// Why the latest B frame could not be measured (the figures shown are older).
    pub unmeasured: Option<String>,
    /// The scene (and view) whose reference the user cancelled: not started again for it.
    pub cancelled: Option<Scene>,
    /// When A is the open preset as changed on disk: its file and scene (as in the file,
    /// camera included), which the user may take.
    pub from_disk: Option<(PathBuf, Box<Scene>)>,
    job: Option<Job>,
}

impl std::fmt::Debug for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Comparison")
            .field("a", &self.a.as_ref().map(|a| &a.label))
            .field("mode", &self.mode)
            .finish_non_exhaustive()
    }
}

/// Rays per pixel along each axis of the viewport's reference frame.
pub const REFERENCE_SAMPLES: u32 = 2;

impl Comparison {
    /// A new comparison state, the split in the middle.
    #[must_use]
    pub fn new() -> Self {
        Self {
            split: 0.5,
            ..Self::default()
        }
    }

    /// Whether A is being shown in any way.
    #[must_use]
    pub const fn active(&self) -> bool {
        self.a.is_some()
    }

    /// The reference's progress (0 to 1), while one is computed.
    #[must_use]
    pub fn progress(&self) -> Option<f32> {
        self.job
            .as_ref()
            .map(|j| j.rows.load(Ordering::Relaxed) as f32 / j.height.max(1) as f32)
    }

    /// Starts the f64 reference of `scene` (with the view's camera) at `size` on a helper
    /// thread.
    pub fn start_reference(&mut self, scene: Scene, dir: Option<PathBuf>, size: (u32, u32)) {
        // A reference of an older scene is not wanted any more (dropping it stops it).
        self.job = None;
        let rows = Arc::new(AtomicUsize::new(0));
        let cancel = Arc::new(AtomicBool::new(false));
        let (tx, answer) = channel();
        let (counter, stop) = (Arc::clone(&rows), Arc::clone(&cancel));
        let job_scene = scene.clone();
        let thread = std::thread::spawn(move || {
            let frame = crate::reference::render_until(
                &job_scene,
                dir.as_deref(),
                crate::reference::FrameOptions {
                    width: size.0,
                    height: size.1,
                    samples: REFERENCE_SAMPLES,
                },
                &|_| {
                    counter.fetch_add(1, Ordering::Relaxed);
                },
                &stop,
            );
            // A cancelled frame has no answer: nobody waits for it.
            if let Some(frame) = frame.transpose() {
                let _ = tx.send(frame.map(|f| (f.to_rgba8(), f.edge)));
            }
        });
        self.job = Some(Job {
            rows,
            cancel,
            thread: Some(thread),
            height: size.1,
            size,
            scene,
            started: Instant::now(),
            answer,
        });
    }

    /// The finished reference, if it finished: (its scene, image or error, seconds).
    pub fn poll_reference(
        &mut self,
    ) -> Option<(Scene, Result<ReferenceImage, ReferenceError>, f64)> {
        let job = self.job.as_ref()?;
        let result = match job.answer.try_recv() {
            Ok(r) => r.map_err(ReferenceError::from),
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => Err(ReferenceError::Stopped),
        };
        let mut job = self.job.take()?;
        let scene = std::mem::take(&mut job.scene);
        Some((scene, result, job.started.elapsed().as_secs_f64()))
    }

    /// The size of the reference being computed, if one is.
    #[must_use]
    pub fn computing_size(&self) -> Option<((u32, u32), &Scene)> {
        self.job.as_ref().map(|j| (j.size, &j.scene))
    }

    /// Stops computing the reference: what is shown (an earlier A, stale or not) stays, and
    /// a stale reference is not computed again until the scene or view changes.
    pub fn cancel_reference(&mut self) {
        if let Some(job) = self.job.take() {
            self.cancelled = Some(job.scene.clone());
        }
    }

    /// Forgets A and its figures, and puts the split back in the middle.
    pub fn clear(&mut self) {
        self.forget_a();
        self.split = 0.5;
    }

    /// Makes way for a new A: one that replaces a shown A keeps the split where the user
    /// put it; the first starts in the middle.
    pub fn make_way_for_a(&mut self) {
        if self.a.is_some() {
            self.forget_a();
        } else {
            self.clear();
        }
    }

    /// Forgets A and its figures; the split and the mode stay.
    fn forget_a(&mut self) {
        self.a = None;
        self.from_disk = None;
        self.figures = None;
        self.measured_frame = None;
        self.cancelled = None;
        self.job = None;
    }

    /// Whether A's frame was drawn for another view or size than `view` at `size`, or, for
    /// a reference (which is of the live scene), for another scene than `live`.
    #[must_use]
    pub fn outdated(&self, view: &Camera, size: (u32, u32), live: &Scene) -> bool {
        self.a.as_ref().is_some_and(|a| {
            &a.scene.camera != view
                || a.image.dimensions() != size
                || (a.kind == Kind::Reference && !a.stale && &a.scene != live)
        })
    }
}

/// The false-colour legend of the difference view: a bar from 1 step (bottom) to `top`
/// (top) beside the viewport's right edge, and a black swatch for "equal".
pub mod legend {
    use crate::ab::false_colour;

    /// The bar's rectangle in a viewport of `rect` (points).
    #[must_use]
    pub fn bar_rect(rect: egui::Rect) -> egui::Rect {
        // Inside the frame, over the difference picture it explains (the attenuation
        // view's bar stands beside the frame instead).
        crate::app::viewport::legend::bar_rect(rect).translate(egui::vec2(-90.0, 0.0))
    }

    /// The difference in steps the bar shows at height `t` (0 bottom, 1 top).
    #[must_use]
    pub fn steps_at(t: f64, top: u8) -> u8 {
        let top = f64::from(top.max(1));
        (1.0 + t.clamp(0.0, 1.0) * (top - 1.0)).round() as u8
    }

    /// The ticks the bar labels: 1, the middle and the top.
    #[must_use]
    pub fn ticks(top: u8) -> Vec<u8> {
        let mut t = vec![top.max(1), top.max(1).div_ceil(2), 1];
        t.dedup();
        t
    }

    /// Paints the legend.
    pub fn paint(painter: &egui::Painter, rect: egui::Rect, top: u8) {
        let bar = bar_rect(rect);
        let range = f64::from(top.max(1)) - 1.0;
        let ticks: Vec<(f64, String)> = ticks(top)
            .into_iter()
            .map(|tick| {
                let t = if range > 0.0 {
                    (f64::from(tick) - 1.0) / range
                } else {
                    1.0
                };
                (t, tick.to_string())
            })
            .collect();
        let colour = |t: f64| {
            let [r, g, b] = false_colour(steps_at(t, top), top);
            egui::Color32::from_rgb(r, g, b)
        };
        crate::app::viewport::legend::paint_bar(painter, bar, colour, &ticks, "steps");
        let (text, font) = crate::app::viewport::legend::label_style();
        let swatch = egui::Rect::from_min_size(
            egui::pos2(bar.left(), bar.bottom() + 6.0),
            egui::vec2(bar.width(), 10.0),
        );
        painter.rect_filled(swatch, 0.0, egui::Color32::BLACK);
        painter.rect_stroke(
            swatch,
            0.0,
            egui::Stroke::new(1.0, text),
            egui::StrokeKind::Outside,
        );
        painter.text(
            egui::pos2(bar.right() + 6.0, swatch.center().y),
            egui::Align2::LEFT_CENTER,
            "0",
            font,
            text,
        );
    }
}
