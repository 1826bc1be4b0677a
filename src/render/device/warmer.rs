//! Pipelines made ready to draw before the viewport draws them, where the driver compiles at
//! the first draw.
//!
//! lavapipe (llvmpipe) compiles a pipeline's fragment shader for its state when the pipeline
//! is first *drawn*, not when it is created, and it does so on its queue's thread: every
//! frame queued behind that draw waits (measured here: a seven-light pipeline built in 54 ms,
//! its first draw 1.3 to 2.7 s, the viewport's frames stalled for as long, whichever thread
//! drew it). Building pipelines on a worker (`device::background`) does not help there.
//!
//! On such an adapter (a CPU device) the resources keep a *warmer*: a private device of the
//! same adapter on a thread of its own, with its own queue. Each scene the viewport needs
//! pipelines for is drawn there first, once, into a 16×16 target of the same formats and
//! samples: with back faces culled and not, each kind of light re-shaded alone, and with the
//! general shader too. That compiles every variant the viewport will draw into Mesa's shader
//! cache, which the main device's first draw then loads (its first frame with the seven-light
//! pipeline: 123 ms, 54 of them building it, against 1700 ms with the cache off). A pipeline
//! counts as ready to draw only once the warmer has drawn its key; until then the viewport
//! draws with the general pipeline, which the warmer makes ready for every output and sample
//! count at the start. The warmer's thread runs at the lowest priority (its device's threads
//! inherit it), so compiling never takes the viewport's cores.
//!
//! This file is the warmer's handle, kept by the device's resources, and its thread's side
//! (`Worker`); what the thread draws, with a renderer of its own, is `frame::warm`.

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use eframe::egui_wgpu::wgpu;

use super::lock::lock;
use super::pipeline::PipelineKey;
use super::target::{RenderTarget, TargetKind};
use super::texture::TextureShape;
use crate::render::shaders::compose::ShaderSources;
use crate::scene::{OutputEncoding, Scene, ViewTransform};

/// A pipeline the main device may draw without a compile once the warmer drew it: a
/// lighting pipeline, or the output pass of a view transform into a display format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WarmKey {
    /// A lighting pipeline and the shapes of the maps it was drawn with (diffuse, specular,
    /// emission, normal; None where unbound): llvmpipe compiles a pipeline once per shape of its
    /// textures, so a pipeline warmed with the classic look's maps is not ready for the
    /// gamma-correct look's sRGB ones.
    Lighting(PipelineKey, [Option<TextureShape>; 4]),
    /// The output pass of a transform writing a format, from a float frame of a format
    /// whose sides are (or are not) powers of two (the frame is a texture it samples: the
    /// live frame's half floats, refinement's mean in f32).
    Output(
        wgpu::TextureFormat,
        ViewTransform,
        (wgpu::TextureFormat, (bool, bool)),
    ),
}

/// Whether each side of `target` is a power of two.
#[must_use]
pub fn pot(target: &RenderTarget) -> (bool, bool) {
    (
        target.width.is_power_of_two(),
        target.height.is_power_of_two(),
    )
}

/// The side of the warmer's tiny targets: a power of two or not, as the viewport's.
pub(crate) const fn warm_side(pot: bool) -> u32 {
    if pot { 16 } else { 18 }
}

/// The scenes whose general pipelines stand in while a scene's own are made ready: the
/// default scene in both encodings, and scene-linear in both with every view transform (each
/// transform's output pass is a pipeline of its own).
#[must_use]
pub fn stand_ins() -> Vec<Scene> {
    let mut scenes = Vec::new();
    for encoding in [OutputEncoding::Classic, OutputEncoding::GammaCorrect] {
        let mut scene = crate::scene::preset::default_scene();
        scene.render.output.encoding = encoding;
        scenes.push(scene.clone());
        for transform in ViewTransform::ALL {
            let mut linear = scene.clone();
            linear.render.output.view_transform = transform;
            // Clamp is scene-linear only with an exposure.
            linear.render.output.exposure_ev = if transform == ViewTransform::Clamp {
                1.0
            } else {
                0.0
            };
            scenes.push(linear);
        }
    }
    scenes
}

/// What to make ready: a scene's frames into targets of `samples`, its images from `dir`,
/// its pipelines from `sources`.
#[derive(Clone, Debug)]
pub(crate) struct Job {
    pub(crate) scene: Scene,
    pub(crate) dir: Option<PathBuf>,
    pub(crate) samples: u32,
    /// Whether the viewport's sides are powers of two (the warmer's targets follow).
    pub(crate) pot: (bool, bool),
    /// Drawn through the float frame whatever the output (the light range measures it).
    pub(crate) always_linear: bool,
    pub(crate) sources: Arc<ShaderSources>,
    /// One of the general pipeline's jobs (never skipped for a newer one).
    pub(crate) general: bool,
}

/// The keys drawn on the private device so far, and whether a job is waiting or running.
#[derive(Debug, Default)]
struct Shared {
    ready: HashSet<WarmKey>,
    busy: usize,
    /// Draws finished since the main side last looked.
    finished: usize,
    /// Why the private device could not be made (then nothing waits for it: the main
    /// device draws every pipeline first itself, as without a warmer).
    failed: Option<String>,
    /// The failure, until the main side took it to tell the user.
    unreported: Option<String>,
}

/// Whether the warmer was told to stop (checked between draws: a quit waits for one draw's
/// compile at most, not for a whole job).
type Stop = Arc<std::sync::atomic::AtomicBool>;

/// A job's scene, image folder, (samples, power-of-two sides) and float-frame switch.
type Wanted = (Scene, Option<PathBuf>, (u32, (bool, bool)), bool);

/// The private device's thread and what it has made ready.
pub struct Warmer {
    jobs: Option<mpsc::Sender<Job>>,
    thread: Option<std::thread::JoinHandle<()>>,
    shared: Arc<Mutex<Shared>>,
    stop: Stop,
    /// The last job sent (the same scene is not sent twice in a row).
    last: Option<Wanted>,
}

impl std::fmt::Debug for Warmer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Warmer")
            .field("running", &self.thread.is_some())
            .finish_non_exhaustive()
    }
}

impl Drop for Warmer {
    fn drop(&mut self) {
        self.stop();
    }
}

/// Called when the warmer made something ready (the editor asks for a repaint).
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// The warmer thread's side: the jobs it takes and how it says what it made ready. The
/// thread's body (`frame::warm`, which draws with a renderer) gets one.
pub(crate) struct Worker {
    jobs: mpsc::Receiver<Job>,
    shared: Arc<Mutex<Shared>>,
    stop: Stop,
    wake: Option<Wake>,
}

impl Worker {
    fn wake(&self) {
        if let Some(w) = &self.wake {
            w();
        }
    }

    /// The private device could not be made: nothing waits for the warmer any more (the
    /// main device draws every pipeline first itself), and the user is told `why`.
    pub(crate) fn fail(&self, why: String) {
        let mut s = lock(&self.shared);
        s.failed = Some(why.clone());
        s.unreported = Some(why);
        s.busy = 0;
        drop(s);
        self.wake();
    }

    /// Waits for jobs and takes every one waiting: of the scenes waiting for one kind of
    /// target only the newest matters (the scene moved on); the general pipelines' jobs all
    /// do. Returns those to draw and how many were skipped; None once the warmer is dropped.
    pub(crate) fn next_jobs(&self) -> Option<(Vec<Job>, usize)> {
        let job = self.jobs.recv().ok()?;
        let mut jobs = vec![job];
        jobs.extend(self.jobs.try_iter());
        let total = jobs.len();
        let shape = |j: &Job| (j.samples, j.pot, j.always_linear);
        let superseded: Vec<bool> = (0..total)
            .map(|i| {
                !jobs[i].general
                    && jobs[i + 1..]
                        .iter()
                        .any(|later| !later.general && shape(later) == shape(&jobs[i]))
            })
            .collect();
        let mut index = 0;
        jobs.retain(|_| {
            index += 1;
            !superseded[index - 1]
        });
        let skipped = total - jobs.len();
        Some((jobs, skipped))
    }

    /// Whether the warmer was told to stop (checked between draws).
    pub(crate) fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Every key drawn so far: each counts as ready at once, so the viewport takes the first
    /// (its own frame's) without waiting for the rest of the job.
    pub(crate) fn publish(&self, ready: HashSet<WarmKey>) {
        let mut s = lock(&self.shared);
        let new = ready.difference(&s.ready).count();
        s.ready.extend(ready);
        s.finished += usize::from(new > 0);
        drop(s);
        if new > 0 {
            self.wake();
        }
    }

    /// `jobs` jobs are done (one drawn, and those it superseded).
    pub(crate) fn done(&self, jobs: usize) {
        let mut s = lock(&self.shared);
        s.busy = s.busy.saturating_sub(jobs);
        s.finished += 1;
        drop(s);
        self.wake();
    }
}

impl Warmer {
    /// A warmer whose thread (at the lowest priority: its device's threads, the queue and
    /// the rasteriser, inherit it) runs `body`; `wake` is called when it made something
    /// ready. None when the thread cannot start.
    #[must_use]
    pub(crate) fn start(
        wake: Option<Wake>,
        body: impl FnOnce(Worker) + Send + 'static,
    ) -> Option<Self> {
        let (send, receive) = mpsc::channel::<Job>();
        let shared = Arc::new(Mutex::new(Shared::default()));
        let stop = Stop::default();
        let worker = Worker {
            jobs: receive,
            shared: Arc::clone(&shared),
            stop: Arc::clone(&stop),
            wake,
        };
        let thread = std::thread::Builder::new()
            .name("lightlab warmer".into())
            .spawn(move || {
                let _ = thread_priority::set_current_thread_priority(
                    thread_priority::ThreadPriority::Min,
                );
                body(worker);
            })
            .ok()?;
        Some(Self {
            jobs: Some(send),
            thread: Some(thread),
            shared,
            stop,
            last: None,
        })
    }

    /// Asks for `scene`'s pipelines into targets of `samples` to be made ready.
    pub fn request(
        &mut self,
        scene: &Scene,
        dir: Option<PathBuf>,
        (samples, pot): (u32, (bool, bool)),
        always_linear: bool,
        sources: &Arc<ShaderSources>,
    ) {
        let wanted = (scene.clone(), dir.clone(), (samples, pot), always_linear);
        if self.last.as_ref() == Some(&wanted) {
            return;
        }
        let Some(jobs) = &self.jobs else { return };
        let job = Job {
            scene: scene.clone(),
            dir,
            samples,
            pot,
            always_linear,
            sources: Arc::clone(sources),
            general: false,
        };
        if jobs.send(job).is_ok() {
            lock(&self.shared).busy += 1;
            self.last = Some(wanted);
        }
    }

    /// Asks for the general pipeline of every stand-in scene ([`stand_ins`]) to be made
    /// ready, single-sampled: the viewport draws a stand-in smaller and with one sample (it
    /// costs a full frame several times over).
    pub fn request_general(&mut self, sources: &Arc<ShaderSources>) {
        let Some(jobs) = &self.jobs else { return };
        for scene in stand_ins() {
            let job = Job {
                scene,
                dir: None,
                samples: 1,
                // A window's viewport is seldom a power of two wide or high.
                pot: (false, false),
                always_linear: false,
                sources: Arc::clone(sources),
                general: true,
            };
            if jobs.send(job).is_ok() {
                lock(&self.shared).busy += 1;
            }
        }
    }

    /// Whether `key` was drawn on the private device (its first draw here costs no compile),
    /// or the private device could not be made (nothing will ever be drawn there first).
    #[must_use]
    pub fn is_ready(&self, key: &WarmKey) -> bool {
        let s = lock(&self.shared);
        s.failed.is_some() || s.ready.contains(key)
    }

    /// Whether the warmer draws pipelines first (its device was made, or is being made).
    #[must_use]
    pub fn works(&self) -> bool {
        lock(&self.shared).failed.is_none()
    }

    /// Why the warmer could not start, once (for the editor's messages).
    #[must_use]
    pub fn take_problem(&self) -> Option<String> {
        lock(&self.shared).unreported.take()
    }

    /// Whether no job is waiting or running (none ever runs once the device failed, even
    /// one counted as it failed).
    #[must_use]
    pub fn idle(&self) -> bool {
        let s = lock(&self.shared);
        s.busy == 0 || s.failed.is_some()
    }

    /// How many jobs finished since the last call.
    #[must_use]
    pub fn take_finished(&self) -> usize {
        std::mem::take(&mut lock(&self.shared).finished)
    }

    /// Ends the thread after the draw in progress and waits for it.
    pub fn stop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        self.jobs = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    /// The shader files changed: what was made ready from the old ones is not.
    pub fn forget(&mut self) {
        lock(&self.shared).ready.clear();
        self.last = None;
    }
}

/// The output pass `out` draws with from a frame of `source`'s format and `pot` sides.
#[must_use]
pub fn output_key(out: &crate::scene::Output, source: TargetKind, pot: (bool, bool)) -> WarmKey {
    let srgb = out.is_srgb() && out.view_transform.is_encoded();
    WarmKey::Output(
        TargetKind::Display.format(srgb),
        out.view_transform,
        (source.format(false), pot),
    )
}
