//! The 3D viewport: the scene rendered by the shared [`Renderer`] into a texture egui shows.
//!
//! The frame is drawn into our own offscreen target (MSAA colour + depth, resolved into an
//! Rgba8Unorm texture) at the panel's size in physical pixels, submitted, and shown inside
//! egui's render pass by a paint callback ([`super::composite`]): the bytes the renderer
//! wrote are the bytes the user sees, in classic and gamma-correct mode alike; it is what a
//! screenshot saves. Nothing waits for the GPU: the frame's cost comes from timestamps read
//! back on a later frame ([`FrameTimer`]). A new frame is rendered only when the scene
//! differs from the last one drawn, the size changed, or something outside the scene
//! changed (`request`: a texture or shader reload), never while idle.
//!
//! During a gesture (a slider or camera drag) on a slow adapter, when the last frame cost
//! more than [`INTERACTIVE_BUDGET`] at full resolution, frames are drawn at a reduced resolution without MSAA
//! so the viewport keeps up with the hand; the full frame follows when the gesture ends.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use eframe::egui_wgpu::{self, wgpu};

use super::composite::{Compositor, ShowFrame};
use crate::render::device::gpu::{Gpu, sample_counts};
use crate::render::tools::frame_timer::{FrameTime, FrameTimer};
use crate::render::tools::headless::render_image;
use crate::render::{RenderError, RenderTarget, Renderer, Resources, TargetKind};
use crate::scene::Scene;

/// The most a frame may cost during a gesture before the viewport draws at a reduced
/// resolution (a scene at 30 updates a second).
pub const INTERACTIVE_BUDGET: Duration = Duration::from_millis(33);

/// How the last frame was drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum DrawnWith {
    /// Its own pipelines.
    Own,
    /// The general shader, while its own are made ready.
    StandIn,
    /// The general shader smaller ([`stand_in_scale`]) and single-sampled, standing in for a frame
    /// whose own pipelines the warmer is making ready (it stays until they are).
    SmallStandIn,
    /// Not at all: nothing could draw it without a compile on the queue (the frame before
    /// stays on screen).
    Nothing,
}

/// The resolution scale of a frame the general shader draws while the scene's own
/// pipelines are made ready (with up to [`STAND_IN_LIGHTS`] lights; fewer pixels with more).
const STAND_IN_SCALE: f32 = 0.35;
/// The side of the target a frame's pipelines are first drawn into on this device (not a
/// power of two, as a viewport seldom is: passes sampling frame-sized textures compile per
/// shape).
const WARM_UP_SIDE: u32 = 18;

/// The lights a stand-in at [`STAND_IN_SCALE`] is measured for (the classic scene's six).
const STAND_IN_LIGHTS: f32 = 8.0;

/// The scale a stand-in for `scene` is drawn at: its cost grows with pixels times lights,
/// kept near the classic scene's at [`STAND_IN_SCALE`]; 0 (none: the frame on screen stays)
/// where that would be a blur of a few pixels.
fn stand_in_scale(scene: &Scene) -> f32 {
    let lights = scene.point_lights.iter().filter(|l| l.enabled).count()
        + scene.spot_lights.iter().filter(|l| l.enabled).count()
        + usize::from(scene.directional_light.as_ref().is_some_and(|s| s.enabled));
    let scale = STAND_IN_SCALE * (STAND_IN_LIGHTS / (lights as f32).max(STAND_IN_LIGHTS)).sqrt();
    if scale < 0.15 { 0.0 } else { scale }
}

/// How long the pointer rests before the idle viewport primes a pipeline.
const PRIME_WHEN_STILL: Duration = Duration::from_millis(400);

/// How many refinement samples the mean has before it replaces the live frame on screen.
pub const SHOW_REFINED_FROM: u32 = 4;

/// How long without a new frame before the overlay says "idle".
pub const IDLE_AFTER: Duration = Duration::from_secs(1);

/// The smallest resolution scale of a gesture's frames.
const MIN_SCALE: f32 = 0.25;

/// What work on another thread (the quality report) needs of the GPU that renders now.
#[derive(Clone, Debug)]
pub struct GpuHandles {
    /// The device's pipelines, textures and caches, shared with the viewport's renderer.
    pub resources: Arc<Resources>,
    /// The adapter's description.
    pub adapter: String,
}

/// A target and the bind group that composites it.
struct Shown {
    target: RenderTarget,
    bind: Option<Arc<wgpu::BindGroup>>,
}

/// A still frame the viewport can show: A of a comparison, or its difference picture.
pub struct Still {
    shown: Shown,
}

impl Still {
    /// Its size in pixels.
    #[must_use]
    pub const fn size(&self) -> (u32, u32) {
        (self.shown.target.width, self.shown.target.height)
    }
}

/// The viewport's measured rates, for the overlay and the smoke run.
#[derive(Debug, Default)]
pub struct Rates {
    /// When the last frames were rendered (the last second's).
    updates: VecDeque<Instant>,
    /// The pass number and time of the last render.
    last: Option<(u64, Instant)>,
    /// The time between two frames rendered in consecutive passes of the window.
    pub window_frame: Option<Duration>,
}

impl Rates {
    fn rendered(&mut self, pass: u64) {
        let now = Instant::now();
        if let Some((p, t)) = self.last
            && p + 1 == pass
        {
            self.window_frame = Some(now.duration_since(t));
        }
        self.last = Some((pass, now));
        self.updates.push_back(now);
        while self
            .updates
            .front()
            .is_some_and(|t| now.duration_since(*t) > Duration::from_secs(1))
        {
            self.updates.pop_front();
        }
    }

    /// Frames rendered in the second up to the last one (the rate of the last burst).
    #[must_use]
    pub fn updates_per_second(&self) -> usize {
        self.updates.len()
    }

    /// Whether no frame was rendered for [`IDLE_AFTER`] (or ever).
    #[must_use]
    pub fn idle(&self) -> bool {
        self.until_idle().is_none()
    }

    /// How long until the overlay turns to "idle", unless it is already.
    #[must_use]
    pub fn until_idle(&self) -> Option<Duration> {
        let (_, t) = self.last?;
        IDLE_AFTER.checked_sub(t.elapsed())
    }
}

/// After the window's device was lost: a fresh headless device whose frames reach the screen
/// through the CPU (slower, but the editor carries on).
struct Fallback {
    /// Keeps the new device alive.
    _gpu: Gpu,
    texture: Option<egui::TextureHandle>,
    image: Option<image::RgbaImage>,
}

/// The window frames after the pipelines a frame waited for became ready: each first draw on
/// this device loads a pipeline (about 100 ms here), so one a window frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum WarmUp {
    /// Nothing pending.
    Done,
    /// The lighting pipelines of a float-frame scene were drawn first: the output pass's
    /// first draw next, then the full frame.
    Output,
    /// The pipelines were drawn once: the full frame next.
    Full,
}

/// The viewport's renderer, targets and frame timer.
pub struct Viewport {
    render_state: egui_wgpu::RenderState,
    /// The renderer of the live frame (it owns the re-shade base).
    pub renderer: Renderer,
    /// A second renderer on the same resources, for whole frames drawn beside the live one
    /// (A of a comparison, screenshots): its own buffers, never the live frame's.
    exact: Option<Renderer>,
    /// The full-resolution frame.
    target: Option<Shown>,
    /// The reduced frame of a gesture.
    reduced: Option<Shown>,
    /// Whether the frame on screen is the reduced one.
    showing_reduced: bool,
    /// The resolution scale of the gesture in progress (fixed at its first frame).
    gesture_scale: Option<f32>,
    needs_render: bool,
    /// The model loads ended when the frame on screen was drawn (`models::loads_ended`).
    model_loads: u64,
    /// How the last frame was drawn: with its own pipelines, the general shader standing
    /// in, or not at all while they are made ready.
    last_drawn: DrawnWith,
    /// The pipelines the frame on screen waits for (drawn with a stand-in until they are
    /// ready).
    waiting_for: Vec<crate::render::device::warmer::WarmKey>,
    /// What the next window frame draws after a warm-up (see [`WarmUp`]).
    after_warm_up: WarmUp,
    /// The general pipelines drawn once while idle (see `Renderer::prime_general`).
    pub priming: Priming,
    /// Where the frame was last shown, in points.
    pub shown_rect: Option<egui::Rect>,
    /// The scene of the frame on screen.
    drawn: Option<Scene>,
    /// The adapter that renders now (the fallback's after a device loss).
    adapter: String,
    /// How many frames were rendered since start (an idle editor renders none).
    pub frames_rendered: u64,
    /// The last measured frame's cost (GPU timestamps where the device has them).
    pub last_frame_time: Option<Duration>,
    /// The last reading in full, and the resolution scale of its frame.
    pub last_reading: Option<(FrameTime, f32)>,
    /// How many frames were measured (each reading counts once).
    pub readings: u64,
    /// The CPU time to prepare, record and submit the last frame.
    pub last_record_time: Option<Duration>,
    timer: FrameTimer,
    /// The timed frame's resolution scale, and whether it was drawn whole (not the
    /// re-shading of one light, nor a stand-in).
    timed: (f32, bool),
    /// The last reading of a whole frame and its scale: what a gesture's frames will cost
    /// (a re-shaded frame's reading costs a fraction of it).
    whole_reading: Option<(FrameTime, f32)>,
    /// Updates per second and the window's frame time.
    pub rates: Rates,
    /// The most a frame may cost during a gesture before frames are reduced
    /// (default [`INTERACTIVE_BUDGET`]).
    pub interactive_budget: Duration,
    /// Where the live frame shows (None: the whole viewport; an A/B comparison shows it in
    /// part or not at all).
    pub live_clip: Option<egui::Rect>,
    last_error: Option<String>,
    lost: Arc<Mutex<Option<String>>>,
    fallback: Option<Fallback>,
    /// Measuring each new frame's light (the float frame read back): switched from View →
    /// Light range before each paint.
    pub light: crate::render::tools::light_range::Measuring,
    /// How many jittered frames refine an idle view (0: none; see `render::passes::accumulate`).
    pub refine_samples: u32,
    /// How many the frame on screen has (0: the live frame).
    pub refined: u32,
    /// Refinement waits while this holds (a smoke run timing the window's parts).
    pub refine_held: bool,
}

/// What the viewport makes ready while idle: the general pipelines drawn once (see
/// `Renderer::prime_general`), the maps in the other encoding (`Renderer::prime_textures`).
#[derive(Debug, Default)]
pub struct Priming {
    done: std::collections::HashSet<(usize, u32)>,
    /// This frame drew one of them (more may follow).
    pub busy: bool,
    /// The warmer is making a gesture's pipelines ready.
    pub waiting: bool,
}

impl std::fmt::Debug for Viewport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Viewport")
            .field("frames_rendered", &self.frames_rendered)
            .finish_non_exhaustive()
    }
}

impl Viewport {
    /// A viewport on eframe's device; `ctx` is repainted when a background build is ready.
    /// `warm`: draw every pipeline first on a private device (see `render::device::warmer`); None: where
    /// the adapter is a CPU device, which compiles at the first draw.
    #[must_use]
    pub fn new(
        render_state: &egui_wgpu::RenderState,
        ctx: &egui::Context,
        warm: Option<bool>,
    ) -> Self {
        crate::render::device::gpu::install_error_handler(&render_state.device);
        let lost = Arc::new(Mutex::new(None));
        let flag = Arc::clone(&lost);
        render_state
            .device
            .set_device_lost_callback(move |reason, message| {
                if let Ok(mut l) = flag.lock() {
                    *l = Some(format!("{reason:?}: {message}"));
                }
            });
        let mut renderer = Renderer::new(
            render_state.device.clone(),
            render_state.queue.clone(),
            sample_counts(&render_state.adapter),
        );
        // A slider on one light re-shades only that light.
        renderer.reshade_edits = true;
        renderer.near_cube_share = Some(crate::render::shaders::gpu_types::NEAR_CUBE_SHARE);
        // A structural edit draws with the general shader while its pipeline builds.
        let wake = ctx.clone();
        let wake: Arc<dyn Fn() + Send + Sync> = Arc::new(move || wake.request_repaint());
        renderer.build_in_background(Some(Arc::clone(&wake)));
        let info = render_state.adapter.get_info();
        if warm.unwrap_or(info.device_type == wgpu::DeviceType::Cpu) {
            renderer.warm_on(&info.name, Some(wake));
        }
        Compositor::install(render_state);
        Self {
            render_state: render_state.clone(),
            timer: FrameTimer::new(&render_state.device, &render_state.queue),
            timed: (1.0, true),
            whole_reading: None,
            renderer,
            exact: None,
            target: None,
            reduced: None,
            showing_reduced: false,
            gesture_scale: None,
            needs_render: true,
            model_loads: 0,
            shown_rect: None,
            last_drawn: DrawnWith::Own,
            waiting_for: Vec::new(),
            after_warm_up: WarmUp::Done,
            priming: Priming::default(),
            drawn: None,
            adapter: crate::render::device::gpu::describe(&render_state.adapter.get_info()),
            frames_rendered: 0,
            last_frame_time: None,
            last_reading: None,
            readings: 0,
            last_record_time: None,
            rates: Rates::default(),
            interactive_budget: INTERACTIVE_BUDGET,
            live_clip: None,
            last_error: None,
            lost,
            fallback: None,
            light: crate::render::tools::light_range::Measuring::default(),
            refine_samples: 0,
            refined: 0,
            refine_held: false,
        }
    }

    /// If the device was lost since the last call: switches to a fresh headless device (the
    /// renderer is replaced, so screenshots and reports keep working) and returns the reason
    /// and whether the switch worked.
    pub fn take_device_loss(&mut self) -> Option<(String, Result<String, RenderError>)> {
        let reason = self.lost.lock().ok()?.take()?;
        let switched = Gpu::new(None).map(|gpu| {
            let name = crate::render::device::gpu::describe(&gpu.info);
            self.adapter.clone_from(&name);
            self.renderer = gpu.renderer();
            self.exact = None;
            self.fallback = Some(Fallback {
                _gpu: gpu,
                texture: None,
                image: None,
            });
            self.needs_render = true;
            name
        });
        Some((reason, switched))
    }

    /// Destroys the device, as a driver reset would (for the fault-injection tests).
    pub fn simulate_device_loss(&self) {
        self.render_state.device.destroy();
        // The loss is delivered once the queue has drained.
        let _ = self
            .render_state
            .device
            .poll(wgpu::PollType::wait_indefinitely());
    }

    /// Whether frames come from the fallback device.
    #[must_use]
    pub fn on_fallback_device(&self) -> bool {
        self.fallback.is_some()
    }

    /// Replaces the shader files; on error the last good shaders stay.
    pub fn reload_shaders(
        &mut self,
        sources: crate::render::shaders::compose::ShaderSources,
        scene: &Scene,
    ) -> Result<(), RenderError> {
        let Some(shown) = &self.target else {
            return Err(RenderError::NoFrame);
        };
        self.renderer
            .set_shader_sources(sources, scene, &shown.target)?;
        self.needs_render = true;
        Ok(())
    }

    /// Relative image paths start from `dir` now: textures are read from there, a frame is
    /// drawn.
    pub fn asset_dir_changed(&mut self, dir: Option<std::path::PathBuf>) {
        self.renderer.set_asset_dir(dir);
        self.request();
    }

    /// A map was set to the image file at `path`: it is read again where a texture has it
    /// (on the renderer's worker: the texture stays until then), a frame is drawn.
    pub fn texture_file_set(&mut self, path: &std::path::Path) {
        // The file was read when the map was set; one that fails now shows its placeholder.
        let _ = self.renderer.reload_texture_file(path);
        self.request();
    }

    /// Asks for a new frame (the scene, camera or options changed).
    pub fn request(&mut self) {
        self.needs_render = true;
    }

    /// The device, queue and MSAA counts that render now (after a device loss, the
    /// fallback's), for work on another thread.
    #[must_use]
    pub fn gpu_handles(&self) -> GpuHandles {
        GpuHandles {
            resources: Arc::clone(self.renderer.resources()),
            adapter: self.adapter.clone(),
        }
    }

    /// The name and backend of the adapter that renders now.
    #[must_use]
    pub fn adapter_name(&self) -> &str {
        &self.adapter
    }

    /// A target of `size` and `samples`: the one in `slot` when it fits, else a new one.
    fn ensure(
        render_state: &egui_wgpu::RenderState,
        slot: &mut Option<Shown>,
        size: [u32; 2],
        samples: u32,
    ) -> bool {
        let fits = slot.as_ref().is_some_and(|s| {
            let t = &s.target;
            t.width == size[0] && t.height == size[1] && t.samples == samples
        });
        if !fits {
            let target = RenderTarget::new(
                &render_state.device,
                size[0],
                size[1],
                samples,
                TargetKind::Display,
            );
            let bind = Compositor::bind(render_state, &target);
            *slot = Some(Shown { target, bind });
        }
        !fits
    }

    /// Whether the frame on screen was drawn by the general shader standing in for the
    /// scene's own pipelines (smaller, until they are ready).
    #[must_use]
    pub fn standing_in(&self) -> bool {
        self.last_drawn == DrawnWith::SmallStandIn
    }

    /// Whether the last frame waits for its pipelines (the one before it stays on screen).
    #[must_use]
    pub fn waiting_for_pipelines(&self) -> bool {
        self.last_drawn == DrawnWith::Nothing
    }

    /// Whether the frame on screen is of `scene`.
    #[must_use]
    pub fn shows(&self, scene: &Scene) -> bool {
        self.drawn.as_ref() == Some(scene)
    }

    /// The resolution scale of the next frame: below 1 only during a gesture whose frames
    /// cost more than the budget at full resolution.
    fn scale(&mut self, gesture: bool) -> f32 {
        if !gesture {
            self.gesture_scale = None;
            return 1.0;
        }
        if let Some(s) = self.gesture_scale {
            return s;
        }
        let Some((reading, scale)) = self.whole_reading.or(self.last_reading) else {
            return 1.0;
        };
        let full = reading.scene().as_secs_f64() / f64::from(scale * scale);
        let budget = self.interactive_budget.as_secs_f64();
        let s = if full > budget {
            ((budget / full).sqrt() as f32).clamp(MIN_SCALE, 1.0)
        } else {
            1.0
        };
        // Fixed for the whole gesture, so its frames re-shade one target.
        self.gesture_scale = Some(s);
        s
    }

    /// What an idle frame does while the pointer rests: the general pipelines and the other
    /// encoding's maps made ready first (one a frame), then refinement.
    fn use_idle(
        &mut self,
        ctx: &egui::Context,
        scene: &Scene,
        samples: u32,
        idle: bool,
    ) -> Option<RenderError> {
        // A prime's first draw loads a pipeline on the queue (about 100 ms here): only while
        // the pointer rests, when no frame is waited for.
        let still = ctx.input(|i| {
            i.pointer.time_since_last_movement() >= PRIME_WHEN_STILL.as_secs_f32()
                && i.events.is_empty()
        });
        let p = &mut self.priming;
        p.busy = idle
            && still
            && (self.renderer.prime_general(scene, &[1], &mut p.done)
                || self.renderer.prime_textures(scene));
        if idle && !still {
            ctx.request_repaint_after(PRIME_WHEN_STILL);
        }
        if idle && samples > 1 {
            // A gesture's reduced frames have one sample: their pipelines, the re-shading
            // ones too, made ready before the hand moves (the warmer's own thread does it,
            // and wakes the window when done).
            p.waiting = !self.renderer.ready_to_draw(scene, 1);
        }
        if p.busy {
            // One a frame, until every fallback is drawn once.
            ctx.request_repaint();
            None
        } else if idle && still && !self.refine_held && !self.showing_reduced {
            // Only while the pointer rests too: on a software adapter a sample costs a full
            // frame, and the window's frames would crawl while the hand looks for a control.
            self.refine_step(ctx, scene)
        } else {
            None
        }
    }

    /// One more jittered frame into the idle view's mean, while it has fewer than
    /// [`Self::refine_samples`]; asks for the next frame until the last. A failed frame
    /// ends the refinement (the live frame stays) and is returned to report.
    fn refine_step(&mut self, ctx: &egui::Context, scene: &Scene) -> Option<RenderError> {
        let goal = self.refine_samples;
        if self.refined >= goal {
            return None;
        }
        let shown = self.target.as_ref()?;
        let grid = crate::render::passes::accumulate::GRID;
        // The live frame (MSAA) stays on screen until the mean has 4 samples: one jittered
        // sample alone is coarser than it.
        let show = self.refined + 1 >= SHOW_REFINED_FROM.min(goal);
        match self
            .renderer
            .refine(scene, &shown.target, (self.refined, grid), show)
        {
            Ok(_) => {
                self.refined += 1;
                if self.refined < goal {
                    ctx.request_repaint();
                }
                None
            }
            // Its pipelines are being made ready: the next sample when the warmer wakes us.
            Err(RenderError::NotReady) => None,
            Err(e) => {
                self.refined = goal;
                Some(e)
            }
        }
    }

    /// Reads the float frame just drawn back and measures its light (see
    /// `render::tools::light_range`); a failed read leaves the last figures.
    fn measure(&mut self, scene: &Scene) {
        let device = &self.render_state.device;
        let queue = &self.render_state.queue;
        if let Some(linear) = self.renderer.linear_frame()
            && let Ok(pixels) = linear.read_f16(device, queue)
        {
            self.light.stats = Some(crate::render::tools::light_range::LightStats::measure(
                &pixels,
                scene.render.output.exposure_scale(),
            ));
        }
    }

    /// Takes a frame reading that arrived, if any.
    fn poll_timer(&mut self) {
        if let Some(t) = self.timer.poll() {
            self.last_frame_time = Some(t.scene());
            self.last_reading = Some((t, self.timed.0));
            if self.timed.1 {
                self.whole_reading = self.last_reading;
            }
            self.readings += 1;
        }
    }

    /// Draws the stale frame of `scene` (reduced at `scale` when `reduce`); an error to
    /// report once. Where its pipelines are not ready, nothing is drawn and the frame on
    /// screen stays until the warmer wakes the window.
    fn draw(
        &mut self,
        ctx: &egui::Context,
        scene: &Scene,
        (mut reduce, mut scale): (bool, f32),
    ) -> Option<RenderError> {
        if self.last_drawn == DrawnWith::Nothing
            && self.renderer.all_ready(&self.waiting_for)
            && self.warm_up(ctx, scene)
        {
            // The frame it waited for draws next, its pipelines loaded.
            return None;
        }
        let start = Instant::now();
        let fallbacks = self.renderer.fallback_passes;
        let reshaded = self.renderer.reshade.reshaded_frames;
        self.timer.begin();
        // Its own pipelines first; where they are not ready, the general shader stands in
        // at a quarter of the pixels and one sample (it costs a full frame several times
        // over), until they are.
        self.renderer.stand_ins = crate::render::StandIns::Refused;
        let mut result = match if reduce { &self.reduced } else { &self.target } {
            Some(shown) => self.renderer.render(scene, &shown.target),
            None => return None,
        };
        self.renderer.stand_ins = crate::render::StandIns::Allowed;
        self.waiting_for.clear();
        if matches!(result, Err(RenderError::NotReady)) {
            self.waiting_for = self.renderer.missing();
            // The general shader loops over every light: with many, even a small stand-in
            // costs more than waiting with the frame on screen.
            let stand_in = stand_in_scale(scene);
            if !reduce
                && stand_in > 0.0
                && let Some(full) = &self.target
            {
                let size = [full.target.width, full.target.height];
                scale = stand_in.min(scale);
                let small = size.map(|n| ((n as f32 * scale).round() as u32).max(1));
                Self::ensure(&self.render_state, &mut self.reduced, small, 1);
                reduce = true;
            }
            if reduce
                && stand_in > 0.0
                && let Some(small) = &self.reduced
            {
                result = self.renderer.render(scene, &small.target);
            }
        }
        self.timer.end();
        let small = !self.waiting_for.is_empty() && reduce;
        self.last_drawn = match &result {
            Err(RenderError::NotReady) => DrawnWith::Nothing,
            _ if self.renderer.fallback_passes != fallbacks && small => DrawnWith::SmallStandIn,
            _ if self.renderer.fallback_passes != fallbacks => DrawnWith::StandIn,
            _ => DrawnWith::Own,
        };
        let mut error = None;
        match result {
            Err(RenderError::NotReady) => return None,
            Ok(_) => {
                self.last_record_time = Some(start.elapsed());
                self.timed = (
                    scale,
                    self.renderer.reshade.reshaded_frames == reshaded
                        && self.last_drawn == DrawnWith::Own,
                );
                self.frames_rendered += 1;
                if self.light.on {
                    self.measure(scene);
                }
                self.rates.rendered(ctx.cumulative_pass_nr());
                self.last_error = None;
            }
            Err(e) => {
                if self.last_error.as_deref() != Some(&e.to_string()) {
                    self.last_error = Some(e.to_string());
                    error = Some(e);
                }
            }
        }
        self.needs_render = false;
        self.showing_reduced = reduce;
        self.drawn = Some(scene.clone());
        self.refined = 0;
        error
    }

    /// Where the pipelines the frame waited for are ready (the warmer drew them): draws
    /// `scene` once into a tiny target of the frame's samples, so that their first draw on
    /// this device (lavapipe loads each from its shader cache then, about 100 ms for a large
    /// one) is a window frame of its own, not one with the full frame's work too; asks for
    /// the next frame. Returns whether it drew (nothing waited: no).
    fn warm_up(&mut self, ctx: &egui::Context, scene: &Scene) -> bool {
        if self.waiting_for.is_empty() {
            return false;
        }
        self.waiting_for.clear();
        // Through the float frame: its lighting pipelines first, into a tiny float target
        // (no output pass); the output pass in the next frame (`warm_up_output`).
        let linear = scene.render.output.is_linear() || self.renderer.linear.always;
        let kind = if linear {
            TargetKind::Half
        } else {
            TargetKind::Display
        };
        let drew = self.draw_tiny(scene, kind);
        if drew {
            self.after_warm_up = if linear { WarmUp::Output } else { WarmUp::Full };
        }
        ctx.request_repaint();
        drew
    }

    /// The second step of a float frame's warm-up: the whole tiny frame, its output pass's
    /// first draw on this device.
    fn warm_up_output(&mut self, ctx: &egui::Context, scene: &Scene) {
        let _ = self.draw_tiny(scene, TargetKind::Display);
        ctx.request_repaint();
    }

    /// Draws `scene` once into a tiny target of `kind` with the frame's samples (only what
    /// the frame waited for: everything in it is ready, so nothing compiles). Whether it drew.
    fn draw_tiny(&self, scene: &Scene, kind: TargetKind) -> bool {
        let Some(full) = &self.target else {
            return false;
        };
        let tiny = RenderTarget::new(
            &self.render_state.device,
            WARM_UP_SIDE,
            WARM_UP_SIDE,
            full.target.samples,
            kind,
        );
        let mut r = self.renderer.sibling();
        r.linear.always = self.renderer.linear.always;
        r.render(scene, &tiny).is_ok()
    }

    /// Renders (when needed) and shows `scene` in `rect`; `gesture` says a drag is going on.
    /// Returns an error to report once.
    pub fn paint(
        &mut self,
        ui: &egui::Ui,
        rect: egui::Rect,
        scene: &Scene,
        gesture: bool,
    ) -> Option<RenderError> {
        let ppp = ui.ctx().pixels_per_point();
        let size = [
            ((rect.width() * ppp).round() as u32).clamp(1, 16_384),
            ((rect.height() * ppp).round() as u32).clamp(1, 16_384),
        ];
        let samples = self.renderer.supported_samples(scene.render.msaa);
        if self.fallback.is_some() {
            return self.paint_fallback(ui, rect, scene, size, samples);
        }
        // Without waiting: fires finished callbacks (timings, a device loss).
        let _ = self.render_state.device.poll(wgpu::PollType::Poll);
        self.poll_timer();
        // This frame loads the output pass: the full frame waits for the next.
        let hold = match std::mem::replace(&mut self.after_warm_up, WarmUp::Done) {
            WarmUp::Output => {
                self.warm_up_output(ui.ctx(), scene);
                self.after_warm_up = WarmUp::Full;
                true
            }
            WarmUp::Full => {
                self.needs_render = true;
                false
            }
            WarmUp::Done => false,
        };
        if self.renderer.take_background_ready()
            && matches!(
                self.last_drawn,
                DrawnWith::StandIn | DrawnWith::SmallStandIn
            )
            && self.renderer.all_ready(&self.waiting_for)
        {
            // The frame on screen is the general shader's: draw it with its own pipelines,
            // after their first draw on this device in a frame of its own.
            if !self.warm_up(ui.ctx(), scene) {
                self.needs_render = true;
            }
        }
        let new_target = Self::ensure(&self.render_state, &mut self.target, size, samples);
        self.needs_render |= new_target;
        let loads = crate::models::loads_ended();
        if loads != self.model_loads {
            // A model came in (or changed) since the frame on screen: draw it again.
            self.model_loads = loads;
            self.renderer.models_changed();
            self.needs_render = true;
        }
        // An image file came in: the frame on screen drew its stand-in.
        self.needs_render |= self.renderer.take_images_loaded();
        if self.renderer.images_loading() {
            // Its worker wakes the window when it is done; until then the frames are the
            // window's, not the viewport's (kept going so that nothing waits on a wake).
            ui.ctx().request_repaint();
        }
        let scale = self.scale(gesture);
        let reduce = scale < 1.0;
        if reduce {
            let small = size.map(|n| ((n as f32 * scale).round() as u32).max(1));
            Self::ensure(&self.render_state, &mut self.reduced, small, 1);
        }
        // A stand-in on screen for this very scene stays until its own pipelines are ready
        // (the warmer wakes the window and `needs_render` says so).
        let standing_in = self.standing_in() && self.drawn.as_ref() == Some(scene);
        let stale = !hold
            && (self.needs_render
                || self.drawn.as_ref() != Some(scene)
                || (self.showing_reduced != reduce && !standing_in));
        let mut error = if stale {
            self.draw(ui.ctx(), scene, (reduce, scale))
        } else {
            None
        };
        if new_target && let Some(shown) = &self.target {
            // After the frame, so the first frame does not share the CPU with these builds.
            self.renderer.prewarm_general(&shown.target);
        }
        let idle = !hold && !gesture && !stale && !ui.ctx().input(|i| i.pointer.any_down());
        if let Some(e) = self.use_idle(ui.ctx(), scene, samples, idle) {
            error = error.or(Some(e));
        }
        if let Some(left) = self.rates.until_idle() {
            // One window frame (no scene frame) when the overlay turns to "idle".
            ui.ctx()
                .request_repaint_after(left + Duration::from_millis(20));
        }
        if self.timer.pending() {
            // The reading arrives on a later frame.
            ui.ctx().request_repaint_after(Duration::from_millis(4));
        }
        let shown = if self.showing_reduced {
            &self.reduced
        } else {
            &self.target
        };
        self.shown_rect = Some(rect);
        if let Some(bind) = shown.as_ref().and_then(|s| s.bind.clone()) {
            let clip = self
                .live_clip
                .map_or(ui.clip_rect(), |c| c.intersect(ui.clip_rect()));
            if clip.is_positive() {
                ui.painter()
                    .with_clip_rect(clip)
                    .add(egui_wgpu::Callback::new_paint_callback(
                        rect,
                        ShowFrame(bind),
                    ));
            }
        }
        error
    }

    /// Uploads `image` as a still the viewport can show (None on the fallback device, whose
    /// frames reach the window another way).
    #[must_use]
    pub fn still(&self, image: &image::RgbaImage) -> Option<Still> {
        if self.fallback.is_some() {
            return None;
        }
        let device = &self.render_state.device;
        let target = RenderTarget::new(
            device,
            image.width(),
            image.height(),
            1,
            TargetKind::Display,
        );
        self.render_state.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &target.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            image.as_raw(),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * image.width()),
                rows_per_image: Some(image.height()),
            },
            wgpu::Extent3d {
                width: image.width(),
                height: image.height(),
                depth_or_array_layers: 1,
            },
        );
        let bind = Compositor::bind(&self.render_state, &target);
        Some(Still {
            shown: Shown { target, bind },
        })
    }

    /// Shows `still` over `rect`, only inside `clip`.
    pub fn show_still(
        &self,
        painter: &egui::Painter,
        rect: egui::Rect,
        clip: egui::Rect,
        still: &Still,
    ) {
        let clip = clip.intersect(painter.clip_rect());
        if let Some(bind) = still.shown.bind.clone()
            && clip.is_positive()
        {
            painter
                .with_clip_rect(clip)
                .add(egui_wgpu::Callback::new_paint_callback(
                    rect,
                    ShowFrame(bind),
                ));
        }
    }

    /// The renderer for whole frames beside the live one (A of a comparison, a screenshot)
    /// on the live one's resources and with its options, its images resolved from `dir`.
    pub fn exact_renderer(&mut self, dir: Option<std::path::PathBuf>) -> &mut Renderer {
        let exact = self.exact.get_or_insert_with(|| self.renderer.sibling());
        exact.follow(&self.renderer);
        exact.set_asset_dir(dir);
        exact
    }

    /// Draws `scene` (its images resolved from `dir`) at `size` with its own pipelines (no
    /// general-shader stand-in, no re-shading), waits for it and reads it back, with its GPU
    /// (or wall) time: A of a comparison, which must be exactly what the renderer makes of
    /// its scene.
    pub fn render_exact(
        &mut self,
        scene: &Scene,
        size: (u32, u32),
        dir: Option<std::path::PathBuf>,
    ) -> Result<crate::render::tools::headless::TimedFrame, RenderError> {
        let samples = self.renderer.supported_samples(scene.render.msaa);
        let renderer = self.exact_renderer(dir);
        crate::render::tools::headless::timed_frame(renderer, scene, size, samples, 1)
    }

    /// Renders on the fallback device and shows the frame through an egui texture.
    fn paint_fallback(
        &mut self,
        ui: &egui::Ui,
        rect: egui::Rect,
        scene: &Scene,
        size: [u32; 2],
        samples: u32,
    ) -> Option<RenderError> {
        let mut error = None;
        let stale = self
            .fallback
            .as_ref()
            .and_then(|f| f.image.as_ref())
            .is_none_or(|i| i.dimensions() != (size[0], size[1]));
        if self.needs_render || stale || self.drawn.as_ref() != Some(scene) {
            let start = Instant::now();
            match render_image(
                &mut self.renderer,
                scene,
                size[0],
                size[1],
                samples,
                &mut |_, _| {},
            ) {
                Ok(image) => {
                    let color = egui::ColorImage::from_rgba_unmultiplied(
                        [image.width() as usize, image.height() as usize],
                        image.as_raw(),
                    );
                    if let Some(f) = &mut self.fallback {
                        match &mut f.texture {
                            Some(t) => t.set(color, egui::TextureOptions::LINEAR),
                            None => {
                                f.texture = Some(ui.ctx().load_texture(
                                    "lightlab fallback frame",
                                    color,
                                    egui::TextureOptions::LINEAR,
                                ));
                            }
                        }
                        f.image = Some(image);
                    }
                    self.last_frame_time = Some(start.elapsed());
                    self.frames_rendered += 1;
                }
                Err(e) => error = Some(e),
            }
            self.needs_render = false;
            self.drawn = Some(scene.clone());
        }
        if let Some(t) = self.fallback.as_ref().and_then(|f| f.texture.as_ref()) {
            ui.painter().image(
                t.id(),
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        error
    }

    /// The size of the current frame in physical pixels.
    #[must_use]
    pub fn size(&self) -> Option<(u32, u32)> {
        if let Some(image) = self.fallback.as_ref().and_then(|f| f.image.as_ref()) {
            return Some(image.dimensions());
        }
        self.target
            .as_ref()
            .map(|s| (s.target.width, s.target.height))
    }

    /// Whether the frame on screen was drawn at a reduced resolution (during a gesture).
    #[must_use]
    pub fn showing_reduced(&self) -> bool {
        self.showing_reduced
    }

    /// Whether frame times are GPU timestamps (else wall times from submission).
    #[must_use]
    pub fn has_timestamps(&self) -> bool {
        self.timer.has_timestamps()
    }

    /// Reads the last frame back (for the tests).
    pub fn read_pixels(&self) -> Result<image::RgbaImage, RenderError> {
        if let Some(f) = &self.fallback {
            return f.image.clone().ok_or(RenderError::NoFrame);
        }
        let shown = if self.showing_reduced {
            &self.reduced
        } else {
            &self.target
        };
        let target = &shown.as_ref().ok_or(RenderError::NoFrame)?.target;
        target.read_rgba8(&self.render_state.device, &self.render_state.queue)
    }
}
