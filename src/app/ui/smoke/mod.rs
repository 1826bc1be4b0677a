//! A self-check of the real window, for CI and for measuring: with `LIGHTLAB_SMOKE_CAPTURE`
//! set to a PNG path, the editor runs the script of `tasks.rs` (what each part of the window
//! costs, three drags, every action that builds something new), prints the figures as one
//! `smoke-json: {…}` line, captures the window's own framebuffer into the PNG (eframe's
//! screenshot command: exactly what a user sees) and quits, with the scene as it was before
//! (and, with `LIGHTLAB_SMOKE_SELECT_POINT=i`, point light i selected and framed: its editor,
//! helpers and gizmo; with `LIGHTLAB_SMOKE_ADD=point|spot|duplicate`, that light added by
//! the button's action, selected, with its helpers). `LIGHTLAB_SMOKE_FRAMES` sets the steady frames (default 30),
//! `LIGHTLAB_SMOKE_WINDOW=WxH` the window size, `LIGHTLAB_SMOKE_ACTIONS=0` leaves the actions
//! out (frames and drags only; `=kinds`: one action of each kind), `LIGHTLAB_SMOKE_TRACE=1`
//! prints every frame after each
//! action, and `LIGHTLAB_SMOKE_QUIT_MS` makes it the
//! quit-while-busy run instead (`busy.rs`).
//!
//! The figures (milliseconds per window frame unless said otherwise): `first_frame_ms`
//! (launch to the first lit frame), `ready_ms` (launch until no pipeline waits), `window_frame_ms` (full frames back to back),
//! `window_frame_ms_without_scene`, `window_frame_ms_floor` (the same window drawing
//! nothing) and `window_frame_ms_parts` (floor, panels, panels and viewport, everything),
//! `scene_ms` (the median GPU time), `drag_updates_per_s` and `drag_scene_ms` per drag
//! (slider, gizmo, camera), `longest_update_ms_after` per action (the longest interval
//! between two of the program's updates, as it times them itself: a stall in the driver
//! that holds a frame back from the window is not in it), and `viewport`. Each action's
//! start and end, and those of the steady full frames (of the classic scene, `steady`, and
//! of a scene an action leaves that costs more a frame: a preset, the light range), are
//! printed as `smoke-act: NAME START END` and `smoke-steady: NAME START END` (seconds since
//! the epoch), so a probe outside the program (the window test's, watching the X server)
//! can time the frames the window really got.

pub mod busy;
pub mod step;
pub mod tasks;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use crate::app::action::{Action, Editor};
pub use step::{FrameStats, SmokeStep};
pub use tasks::Parts;
use tasks::Task;

static LAUNCH: OnceLock<Instant> = OnceLock::new();

/// Notes the moment the program started (call first thing in `main`).
pub fn mark_launch() {
    LAUNCH.get_or_init(Instant::now);
}

fn since_launch() -> Duration {
    LAUNCH.get_or_init(Instant::now).elapsed()
}

/// The most frames an action is followed for: on lavapipe about 3 s (45 made the window
/// test's actions take 53 s instead of 37). A compile on the viewport's queue, planted in
/// the scene pass, froze the actions' first frames for 1.5–11 s.
const ACT_MAX_FRAMES: u64 = 24;
/// The fewest frames an action is followed for.
const ACT_MIN_FRAMES: u64 = 8;
/// The longest wait for the pipelines at the start.
const READY_MAX: Duration = Duration::from_secs(30);
/// Frames skipped after the drawn parts change (the window settles).
const SETTLE: u64 = 2;

/// The task in progress.
#[derive(Debug)]
struct Current {
    index: usize,
    /// Window frames since it began, and frames rendered then.
    frames: u64,
    rendered_at_start: u64,
    started: Instant,
    /// The same moment on the wall clock (for probes in other processes).
    started_wall: std::time::SystemTime,
    /// The frame times seen (milliseconds).
    times: Vec<f64>,
    /// The GPU times seen (milliseconds).
    scene: Vec<f64>,
}

/// The smoke run in progress.
#[derive(Debug)]
pub struct Smoke {
    capture: PathBuf,
    steady_frames: u64,
    first_frame: Option<Duration>,
    tasks: Vec<Task>,
    current: Option<Current>,
    last_frame_at: Option<Instant>,
    readings_seen: u64,
    /// The scene and view before the run, restored before the capture.
    original: Option<(crate::scene::Scene, crate::scene::Camera)>,
    /// The point light to select before the capture (`LIGHTLAB_SMOKE_SELECT_POINT`).
    select: Option<usize>,
    /// The light to add before the capture (`LIGHTLAB_SMOKE_ADD`), with the button's action.
    add: Option<Action>,
    /// Figures: frame medians, updates per second, longest frames.
    frames_ms: BTreeMap<&'static str, f64>,
    steady_scene_ms: f64,
    drag_updates: BTreeMap<&'static str, f64>,
    drag_scene_ms: BTreeMap<&'static str, f64>,
    longest_after: BTreeMap<&'static str, f64>,
    finished: bool,
    /// From the launch until no pipeline waited.
    ready: Option<Duration>,
    /// The quit-while-busy run, instead of measuring.
    busy_quit: Option<busy::BusyQuit>,
}

impl Smoke {
    /// The smoke run the environment asks for, if any.
    #[must_use]
    pub fn from_env() -> Option<Self> {
        let capture = std::env::var_os("LIGHTLAB_SMOKE_CAPTURE")?;
        let steady_frames = std::env::var("LIGHTLAB_SMOKE_FRAMES")
            .ok()
            .and_then(|f| f.parse().ok())
            .unwrap_or(30);
        Some(Self {
            capture: PathBuf::from(capture),
            steady_frames,
            first_frame: None,
            tasks: Vec::new(),
            current: None,
            last_frame_at: None,
            readings_seen: 0,
            original: None,
            select: std::env::var("LIGHTLAB_SMOKE_SELECT_POINT")
                .ok()
                .and_then(|i| i.parse().ok()),
            add: std::env::var("LIGHTLAB_SMOKE_ADD")
                .ok()
                .and_then(|what| match what.as_str() {
                    "point" => Some(Action::AddPointLight),
                    "spot" => Some(Action::AddSpotLight),
                    "duplicate" => Some(Action::DuplicateLight),
                    _ => None,
                }),
            frames_ms: BTreeMap::new(),
            steady_scene_ms: 0.0,
            drag_updates: BTreeMap::new(),
            drag_scene_ms: BTreeMap::new(),
            longest_after: BTreeMap::new(),
            finished: false,
            ready: None,
            busy_quit: busy::BusyQuit::from_env(),
        })
    }

    /// What this frame draws.
    #[must_use]
    pub fn parts(&self) -> Parts {
        match self.task() {
            Some(Task::Frames { parts, .. }) => *parts,
            _ => Parts::ALL,
        }
    }

    /// Whether the run is in one of its drags (the viewport treats it as a gesture).
    #[must_use]
    pub fn in_gesture(&self) -> bool {
        matches!(self.task(), Some(Task::Drag(..)))
    }

    fn task(&self) -> Option<&Task> {
        self.current.as_ref().and_then(|c| self.tasks.get(c.index))
    }

    /// Called every frame; says what to do next.
    pub fn step(&mut self, ctx: &egui::Context, stats: FrameStats, editor: &Editor) -> SmokeStep {
        if let Some(busy) = &mut self.busy_quit {
            return busy.step(ctx, stats.rendered);
        }
        ctx.request_repaint();
        let now = Instant::now();
        let frame_ms = self
            .last_frame_at
            .map(|t| now.duration_since(t).as_secs_f64() * 1e3);
        self.last_frame_at = Some(now);
        // Each reading once (it arrives a frame or two after its frame).
        let reading = stats
            .last
            .filter(|_| {
                std::mem::replace(&mut self.readings_seen, stats.readings) != stats.readings
            })
            .map(|t| t.as_secs_f64() * 1e3);
        if stats.rendered == 0 {
            return SmokeStep::render();
        }
        if self.first_frame.is_none() {
            self.first_frame = Some(since_launch());
            let scene = editor.scene().clone();
            let view = editor.navigation().view.clone();
            let actions = tasks::Actions::from_env();
            self.tasks = tasks::script(&scene, &view, self.steady_frames, actions);
            self.original = Some((scene, view));
            return self.begin(0, stats.rendered);
        }
        let Some(current) = &mut self.current else {
            return self.finish(ctx, stats.size);
        };
        current.frames += 1;
        // A part's frames once the window settled; an action's from its first frame on.
        let settle = match &self.tasks[current.index] {
            Task::Frames { .. } => SETTLE,
            _ => 0,
        };
        if let Some(ms) = frame_ms.filter(|_| current.frames > settle) {
            current.times.push(ms);
        }
        current.scene.extend(reading);
        let index = current.index;
        let done = match &self.tasks[index] {
            Task::Frames { frames, .. } => current.frames >= frames + SETTLE,
            Task::Drag(_, frames) => {
                stats.rendered.saturating_sub(current.rendered_at_start) >= *frames
            }
            Task::Act { .. } => {
                current.frames >= ACT_MAX_FRAMES || (current.frames >= ACT_MIN_FRAMES && stats.idle)
            }
            // What an undoing builds is made ready during the next action, whose frames
            // the probe times all the same.
            Task::Quietly(_) => current.frames >= ACT_MIN_FRAMES,
            Task::Ready => stats.idle || current.started.elapsed() > READY_MAX,
        };
        if done {
            self.record(index, stats.rendered);
            return self.begin(index + 1, stats.rendered);
        }
        self.during(index, editor)
    }

    /// The step of a task in progress.
    fn during(&self, index: usize, editor: &Editor) -> SmokeStep {
        match &self.tasks[index] {
            Task::Frames { parts, .. } => SmokeStep {
                render: parts.render_each,
                actions: Vec::new(),
                hold_refinement: !parts.render_each,
            },
            Task::Drag(drag, _) => {
                let k = self.current.as_ref().map_or(0, |c| c.frames);
                let (scene, view) = self
                    .original
                    .as_ref()
                    .map_or((editor.scene(), &editor.navigation().view), |(s, v)| (s, v));
                SmokeStep {
                    render: false,
                    actions: drag.edit(scene, view, k).into_iter().collect(),
                    hold_refinement: false,
                }
            }
            Task::Act { .. } | Task::Quietly(_) | Task::Ready => SmokeStep::default(),
        }
    }

    /// Starts task `index` (or the end of the run).
    fn begin(&mut self, index: usize, rendered: u64) -> SmokeStep {
        self.current = (index < self.tasks.len()).then(|| Current {
            index,
            frames: 0,
            rendered_at_start: rendered,
            started: Instant::now(),
            started_wall: std::time::SystemTime::now(),
            times: Vec::new(),
            scene: Vec::new(),
        });
        let actions = match self.tasks.get(index) {
            Some(Task::Act { actions, .. } | Task::Quietly(actions)) => actions.clone(),
            Some(_) => Vec::new(),
            None => self.restore(),
        };
        SmokeStep {
            actions,
            ..SmokeStep::render()
        }
    }

    /// The scene and view before the run, and the light to show.
    fn restore(&self) -> Vec<Action> {
        let mut actions = Vec::new();
        if let Some((scene, view)) = &self.original {
            actions.push(Action::Edit(Box::new(scene.clone())));
            actions.push(Action::SetView(Box::new(view.clone())));
        }
        if let Some(i) = self.select {
            actions.push(Action::Select(
                crate::app::document::LightId::Point(i).into(),
            ));
            actions.push(Action::FrameSelected);
        }
        if let Some(add) = &self.add {
            // As the button does: the new light (a duplicate: of the first point light, or
            // of the selected one) is selected, its helpers and gizmo shown.
            if *add == Action::DuplicateLight && self.select.is_none() {
                actions.push(Action::Select(
                    crate::app::document::LightId::Point(0).into(),
                ));
            }
            actions.push(add.clone());
            actions.push(Action::ShowHelpers(true));
        }
        actions
    }

    /// Notes what task `index` measured.
    fn record(&mut self, index: usize, rendered: u64) {
        let Some(c) = &self.current else { return };
        match &self.tasks[index] {
            Task::Frames { name, parts, .. } => {
                if parts.render_each {
                    println!(
                        "smoke-steady: {} {:.6} {:.6}",
                        name.replace(' ', "_"),
                        unix_seconds(c.started_wall),
                        unix_seconds(std::time::SystemTime::now())
                    );
                }
                let figure = if parts.render_each {
                    self.steady_scene_ms = median(&c.scene);
                    mean(&c.times)
                } else {
                    median(&c.times)
                };
                self.frames_ms.insert(name, figure);
            }
            Task::Drag(drag, _) => {
                let updates = rendered.saturating_sub(c.rendered_at_start);
                if std::env::var_os("LIGHTLAB_SMOKE_TRACE").is_some() {
                    eprintln!(
                        "smoke: {} drag: frames {:.0?} ms, scene {:.0?} ms",
                        drag.name(),
                        c.times,
                        c.scene
                    );
                }
                self.drag_updates.insert(
                    drag.name(),
                    updates as f64 / c.started.elapsed().as_secs_f64().max(1e-9),
                );
                self.drag_scene_ms.insert(drag.name(), median(&c.scene));
            }
            Task::Act { name, .. } => {
                // For a probe outside the program (the X server's frames): when the action
                // began and its frames ended, on the wall clock both processes share.
                println!(
                    "smoke-act: {} {:.6} {:.6}",
                    name.replace(' ', "_"),
                    unix_seconds(c.started_wall),
                    unix_seconds(std::time::SystemTime::now())
                );
                // The frame the action arrived in counts too.
                let longest = c.times.iter().copied().fold(0.0, f64::max);
                if std::env::var_os("LIGHTLAB_SMOKE_TRACE").is_some() {
                    eprintln!(
                        "smoke: after {name}: frames {:.0?} ms, scene {:.0?} ms",
                        c.times, c.scene
                    );
                }
                self.longest_after.insert(name, longest);
            }
            Task::Quietly(_) => {}
            Task::Ready => {
                self.ready = Some(self.first_frame.unwrap_or_default() + c.started.elapsed());
            }
        }
    }

    /// Prints the figures, captures the window and closes it.
    fn finish(&mut self, ctx: &egui::Context, size: Option<(u32, u32)>) -> SmokeStep {
        if std::mem::replace(&mut self.finished, true) {
            return SmokeStep::default();
        }
        let first_ms = self.first_frame.unwrap_or_default().as_secs_f64() * 1e3;
        let (w, h) = size.unwrap_or((0, 0));
        let f = |name: &str| self.frames_ms.get(name).copied().unwrap_or(0.0);
        println!(
            "smoke: first lit frame {first_ms:.0} ms after launch; {:.1} ms per window frame, of \
             which the scene {:.1} ms, at {w}×{h} px ({:.1} ms without a new scene frame, {:.1} \
             ms for the empty window); drags update the viewport {:?} times a second; the \
             longest interval between two of its updates after each action, as the program \
             times it, {:?} ms",
            f("steady"),
            self.steady_scene_ms,
            f("still"),
            f("floor"),
            self.drag_updates,
            self.longest_after,
        );
        let json = serde_json::json!({
            "first_frame_ms": first_ms,
            "ready_ms": self.ready.unwrap_or_default().as_secs_f64() * 1e3,
            "window_frame_ms": f("steady"),
            "window_frame_ms_without_scene": f("still"),
            "window_frame_ms_floor": f("floor"),
            "window_frame_ms_parts": {
                "floor": f("floor"),
                "panels": f("panels"),
                "panels_and_viewport": f("viewport"),
                "everything": f("still"),
            },
            "scene_ms": self.steady_scene_ms,
            "drag_updates_per_s": self.drag_updates,
            "drag_scene_ms": self.drag_scene_ms,
            "longest_update_ms_after": self.longest_after,
            "longest_update_ms_after_add_light": self.longest_after.get("add point"),
            "viewport": [w, h],
        });
        println!("smoke-json: {json}");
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
        SmokeStep::default()
    }
}

fn unix_seconds(t: std::time::SystemTime) -> f64 {
    t.duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}
