//! A self-check of the real window, for CI and for measuring: with `LIGHTLAB_SMOKE_CAPTURE`
//! set to a PNG path, the editor renders `LIGHTLAB_SMOKE_FRAMES` frames (default 30) back to
//! back, then 10 window frames without a new scene frame (what egui and the window cost
//! alone), then simulates a slider drag on one light (20 edits, one per frame, as a gesture)
//! and adds a point light, prints what each cost (and one `smoke-json: {…}` line with
//! `first_frame_ms`, `window_frame_ms`, `window_frame_ms_without_scene`, `scene_ms` (the
//! median of the frames' GPU timestamps), `drag_updates_per_s`, `drag_scene_ms`,
//! `longest_frame_ms_after_add_light` and `viewport`), captures the window's own framebuffer
//! into the PNG and quits, with the scene as it was before the drag (and, with
//! `LIGHTLAB_SMOKE_SELECT_POINT=i`, point light i selected and framed: its editor, helpers
//! and gizmo).
//! The capture comes from eframe's screenshot command, so it shows exactly what a user sees.
//! `LIGHTLAB_SMOKE_WINDOW=WxH` sets the window size for measurements, and
//! `LIGHTLAB_SMOKE_SELECT_POINT=i` shows point light i (see above).

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

static LAUNCH: OnceLock<Instant> = OnceLock::new();

/// Notes the moment the program started (call first thing in `main`).
pub fn mark_launch() {
    LAUNCH.get_or_init(Instant::now);
}

fn since_launch() -> Duration {
    LAUNCH.get_or_init(Instant::now).elapsed()
}

/// What the smoke run measures, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Full frames, back to back: the window frame and the scene's share of it.
    Steady,
    /// Window frames without a new scene frame: what egui and the window cost alone.
    Still,
    /// A slider drag: one light's colour changes every frame (the editor re-shades it).
    Drag,
    /// A point light added: the frames after it, which build its pipeline.
    AddLight,
    /// Measured: the scene as it was before the drag comes back (and the light to show is
    /// selected), so the capture shows the preset.
    Restore,
    /// The selected light framed (with `LIGHTLAB_SMOKE_SELECT_POINT`), its gizmo in view.
    Frame,
    /// Capture the window and quit.
    Done,
}

/// What a smoke step asks of the editor.
#[derive(Debug, Default)]
pub struct SmokeStep {
    /// Render the viewport again.
    pub render: bool,
    /// Apply these (the drag's edit, the added light, the helpers a busy quit starts).
    pub actions: Vec<crate::app::action::Action>,
}

/// The smoke run in progress.
#[derive(Debug)]
pub struct Smoke {
    capture: PathBuf,
    frames: u64,
    first_frame: Option<Duration>,
    phase: Phase,
    /// When the phase began, and the frame count then.
    phase_start: Option<(Instant, u64)>,
    last_frame_at: Option<Instant>,
    steady_ms: f64,
    still_ms: f64,
    /// Steps (window frames) so far, and frame readings seen.
    steps: u64,
    readings_seen: u64,
    scene_ms: Vec<f64>,
    drag_scene_ms: Vec<f64>,
    drag_updates_per_s: f64,
    longest_after_add_ms: f64,
    requested: bool,
    /// The scene before the drag, restored before the capture.
    original: Option<crate::scene::Scene>,
    /// The point light to select before the capture (`LIGHTLAB_SMOKE_SELECT_POINT`).
    select: Option<usize>,
    /// `LIGHTLAB_SMOKE_QUIT_MS`: instead of measuring, start every helper and close the
    /// window this long after the first frame.
    busy_quit: Option<BusyQuit>,
}

/// The quit-while-busy run: on the first frame the scene is saved to a scratch file (so it
/// is watched) and the f64 reference, a quality report and a new spotlight's pipeline (a
/// background build) are started; the file is then rewritten (a watcher event in flight),
/// and the window is closed `after` the first frame, with all of it still running.
#[derive(Debug)]
struct BusyQuit {
    after: Duration,
    scratch: PathBuf,
    started: Option<Instant>,
    touched: bool,
}

/// Frames of the drag and of the frames after adding a light.
const DRAG_FRAMES: u64 = 20;
const AFTER_ADD_FRAMES: u64 = 6;
/// Window frames of the still phase.
const STILL_FRAMES: u64 = 10;

impl Smoke {
    /// The smoke run the environment asks for, if any.
    #[must_use]
    pub fn from_env() -> Option<Self> {
        let capture = std::env::var_os("LIGHTLAB_SMOKE_CAPTURE")?;
        let frames = std::env::var("LIGHTLAB_SMOKE_FRAMES")
            .ok()
            .and_then(|f| f.parse().ok())
            .unwrap_or(30);
        Some(Self {
            capture: PathBuf::from(capture),
            frames,
            first_frame: None,
            phase: Phase::Steady,
            phase_start: None,
            last_frame_at: None,
            steady_ms: 0.0,
            still_ms: 0.0,
            steps: 0,
            readings_seen: 0,
            scene_ms: Vec::new(),
            drag_scene_ms: Vec::new(),
            drag_updates_per_s: 0.0,
            longest_after_add_ms: 0.0,
            requested: false,
            original: None,
            select: std::env::var("LIGHTLAB_SMOKE_SELECT_POINT")
                .ok()
                .and_then(|i| i.parse().ok()),
            busy_quit: std::env::var("LIGHTLAB_SMOKE_QUIT_MS")
                .ok()
                .and_then(|ms| ms.parse().ok())
                .map(|ms| BusyQuit {
                    after: Duration::from_millis(ms),
                    scratch: std::env::temp_dir()
                        .join(format!("lightlab-busy-quit-{}.ron", std::process::id())),
                    started: None,
                    touched: false,
                }),
        })
    }

    /// Called every frame with the frames rendered so far, the number of frame readings and
    /// the last one's scene time, the frame size and the scene; says what to do next.
    pub fn step(
        &mut self,
        ctx: &egui::Context,
        (rendered, readings, last): (u64, u64, Option<Duration>),
        size: Option<(u32, u32)>,
        scene: &crate::scene::Scene,
    ) -> SmokeStep {
        if let Some(busy) = &mut self.busy_quit {
            return busy.step(ctx, rendered);
        }
        let now = Instant::now();
        self.steps += 1;
        // Each reading once (it arrives a frame or two after its frame).
        let last =
            last.filter(|_| std::mem::replace(&mut self.readings_seen, readings) != readings);
        let frame_ms = self
            .last_frame_at
            .map_or(0.0, |t| now.duration_since(t).as_secs_f64() * 1e3);
        self.last_frame_at = Some(now);
        if rendered >= 1 && self.first_frame.is_none() {
            self.first_frame = Some(since_launch());
            self.phase_start = Some((now, rendered));
        }
        let Some((start, from)) = self.phase_start else {
            ctx.request_repaint();
            return SmokeStep {
                render: true,
                actions: Vec::new(),
            };
        };
        let done = rendered.saturating_sub(from);
        let per_frame_ms = |n: u64| start.elapsed().as_secs_f64() * 1e3 / n.max(1) as f64;
        ctx.request_repaint();
        match self.phase {
            Phase::Steady => {
                if let Some(t) = last {
                    self.scene_ms.push(t.as_secs_f64() * 1e3);
                }
                if done < self.frames {
                    return SmokeStep {
                        render: true,
                        actions: Vec::new(),
                    };
                }
                self.steady_ms = per_frame_ms(done);
                self.next(Phase::Still, now, self.steps);
                SmokeStep::default()
            }
            Phase::Still => {
                let passes = self.steps.saturating_sub(from);
                if passes < STILL_FRAMES {
                    return SmokeStep::default();
                }
                self.still_ms = per_frame_ms(passes);
                self.next(Phase::Drag, now, rendered);
                SmokeStep::default()
            }
            Phase::Drag => {
                if self.original.is_none() {
                    self.original = Some(scene.clone());
                }
                if let Some(t) = last {
                    self.drag_scene_ms.push(t.as_secs_f64() * 1e3);
                }
                if done >= DRAG_FRAMES {
                    self.drag_updates_per_s = done as f64 / start.elapsed().as_secs_f64();
                    self.next(Phase::AddLight, now, rendered);
                    return SmokeStep {
                        render: false,
                        actions: vec![crate::app::action::Action::AddPointLight],
                    };
                }
                SmokeStep {
                    render: false,
                    actions: drag_edit(scene, done).into_iter().collect(),
                }
            }
            Phase::AddLight => {
                self.longest_after_add_ms = self.longest_after_add_ms.max(frame_ms);
                if done < AFTER_ADD_FRAMES {
                    return SmokeStep {
                        render: true,
                        actions: Vec::new(),
                    };
                }
                self.next(Phase::Restore, now, rendered);
                SmokeStep {
                    render: true,
                    actions: self
                        .original
                        .take()
                        .map(|s| crate::app::action::Action::Edit(Box::new(s)))
                        .into_iter()
                        .collect(),
                }
            }
            Phase::Restore | Phase::Frame => self.show_selected(now, rendered),
            Phase::Done => {
                self.finish(ctx, size);
                SmokeStep::default()
            }
        }
    }

    /// Selects, then frames, the light `LIGHTLAB_SMOKE_SELECT_POINT` names.
    fn show_selected(&mut self, now: Instant, rendered: u64) -> SmokeStep {
        let (next, action) = if self.phase == Phase::Restore {
            let select = self.select.map(|i| {
                crate::app::action::Action::Select(crate::app::document::LightId::Point(i).into())
            });
            (Phase::Frame, select)
        } else {
            (
                Phase::Done,
                self.select
                    .map(|_| crate::app::action::Action::FrameSelected),
            )
        };
        self.next(next, now, rendered);
        SmokeStep {
            render: true,
            actions: action.into_iter().collect(),
        }
    }

    /// Whether the run is in its simulated drag (the viewport treats it as a gesture).
    #[must_use]
    pub fn in_gesture(&self) -> bool {
        self.phase == Phase::Drag
    }

    fn next(&mut self, phase: Phase, now: Instant, rendered: u64) {
        self.phase = phase;
        self.phase_start = Some((now, rendered));
    }

    fn finish(&mut self, ctx: &egui::Context, size: Option<(u32, u32)>) {
        if self.requested {
            return;
        }
        self.requested = true;
        let median = |v: &[f64]| {
            let mut v = v.to_vec();
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).copied().unwrap_or(0.0)
        };
        let scene_ms = median(&self.scene_ms);
        let drag_scene_ms = median(&self.drag_scene_ms);
        let first_ms = self.first_frame.unwrap_or_default().as_secs_f64() * 1e3;
        let (w, h) = size.unwrap_or((0, 0));
        println!(
            "smoke: first lit frame {first_ms:.0} ms after launch; {:.1} ms per window frame \
             ({:.1} fps), of which the scene {scene_ms:.1} ms, at {w}×{h} px ({:.1} ms without \
             a new scene frame); a drag updates the viewport {:.1} times a second; the longest \
             frame after adding a light {:.0} ms",
            self.steady_ms,
            1000.0 / self.steady_ms.max(1e-9),
            self.still_ms,
            self.drag_updates_per_s,
            self.longest_after_add_ms,
        );
        println!(
            "smoke-json: {}",
            serde_json::json!({
                "first_frame_ms": first_ms,
                "window_frame_ms": self.steady_ms,
                "window_frame_ms_without_scene": self.still_ms,
                "scene_ms": scene_ms,
                "drag_updates_per_s": self.drag_updates_per_s,
                "drag_scene_ms": drag_scene_ms,
                "longest_frame_ms_after_add_light": self.longest_after_add_ms,
                "viewport": [w, h],
            })
        );
        let path = self.capture.clone();
        let c = ctx.clone();
        ctx.request_screenshot(move |image| {
            let [w, h] = image.size;
            let bytes: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(egui::Color32::to_array)
                .collect();
            match image::RgbaImage::from_raw(w as u32, h as u32, bytes)
                .map(|img| crate::atomic_write::save_png(&path, &img))
            {
                Some(Ok(())) => println!("smoke: captured the window to {}", path.display()),
                Some(Err(e)) => eprintln!("smoke: {}: {e}", path.display()),
                None => eprintln!("smoke: the capture had the wrong size"),
            }
            c.send_viewport_cmd(egui::ViewportCommand::Close);
            c.request_repaint();
        });
    }
}

impl BusyQuit {
    fn step(&mut self, ctx: &egui::Context, rendered: u64) -> SmokeStep {
        use crate::app::action::{Action, Source};
        ctx.request_repaint();
        if rendered == 0 {
            return SmokeStep {
                render: true,
                actions: Vec::new(),
            };
        }
        let Some(started) = self.started else {
            self.started = Some(Instant::now());
            return SmokeStep {
                render: true,
                actions: vec![
                    Action::SaveTo(self.scratch.clone()),
                    Action::HoldAsA(Source::Reference),
                    Action::RunQualityReport,
                    Action::AddSpotLight,
                ],
            };
        };
        if !self.touched {
            // A save in another editor: the watcher's event is in flight at the close.
            self.touched = true;
            let mut scene = crate::scene::preset::default_scene();
            scene.material.shininess = 64.0;
            if let Err(e) = crate::scene::preset::save(&scene, &self.scratch) {
                eprintln!("smoke: {}: {e}", self.scratch.display());
            }
        }
        if started.elapsed() >= self.after {
            println!(
                "smoke: closing {:.0} ms after the first frame, with the helpers running",
                started.elapsed().as_secs_f64() * 1e3
            );
            let _ = std::fs::remove_file(&self.scratch);
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        SmokeStep::default()
    }
}

/// The drag's edit on frame `k`: the first point light's diffuse intensity up and down.
fn drag_edit(scene: &crate::scene::Scene, k: u64) -> Option<crate::app::action::Action> {
    let mut s = scene.clone();
    let light = s.point_lights.first_mut()?;
    let level = 0.5 + 0.05 * (k % 20) as f32;
    light.colors.diffuse = [level; 3];
    Some(crate::app::action::Action::Edit(Box::new(s)))
}
